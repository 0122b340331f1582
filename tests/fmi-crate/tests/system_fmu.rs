//! The whole aerostat as one FMU (`cargo xtask package-system examples/aerostat-midsummer.ssd`)
//! through the `fmi` crate, against `aerostat run` of the same SSD with the same rates: 0–400 s
//! (sunrise at 300 s), communication step 1 s, every system output bit for bit; then the FMU state
//! saved at 250 s and restored reproduces the last 150 s bit for bit.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::{FmiImport, FmiStatus};
use fmi_crate_interop::{read_csv, root};
use std::path::PathBuf;

const STOP: f64 = 400.0;
const H: f64 = 1.0;
/// system output -> the component output it reads (the SSD's system interface)
const OUTPUTS: [(&str, &str); 9] = [
    ("array_power", "SolarArray.total_power"),
    ("array_energy", "SolarArray.energy"),
    ("actuator_power", "AzimuthDrive.total_power"),
    ("actuator_energy", "AzimuthDrive.energy"),
    ("elevation_power", "ElevationDrive.electrical_power"),
    ("pointing_error_deg", "Controller.pointing_error_deg"),
    ("superpressure", "Thermal.superpressure"),
    ("tension_top", "Tether.tension_top"),
    ("tether_inclination_deg", "Tether.inclination_deg"),
];

fn target() -> PathBuf {
    std::env::var("AEROSTAT_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root().join("target"))
}

#[test]
fn the_system_fmu_runs_as_aerostat_run_bit_for_bit_and_restores_its_state() {
    let fmu = target().join("fmu-system").join("aerostat-midsummer.fmu");
    assert!(
        fmu.exists(),
        "{} missing: run `cargo xtask package-system examples/aerostat-midsummer.ssd`",
        fmu.display()
    );
    // the reference: aerostat run, a row per second
    let csv = std::env::temp_dir().join(format!("system-fmu-ref-{}.csv", std::process::id()));
    let out = std::process::Command::new(target().join("release").join("aerostat"))
        .current_dir(root())
        .args(["run", "examples/aerostat-midsummer.ssd", "--fmu-dir"])
        .arg(target().join("fmu"))
        .args(["--step", "0.05", "--component-step", "SolarArray=1", "--component-step", "Tether=1"])
        .args(["--component-step", "Thermal=20", "--stop", "400", "--output-interval", "1", "--output"])
        .arg(&csv)
        .output()
        .expect("running target/release/aerostat");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let reference = read_csv(&csv).unwrap();
    let _ = std::fs::remove_file(&csv);
    let col = |name: &str| reference.names.iter().position(|n| n == name).unwrap_or_else(|| panic!("{name}"));

    let import: Fmi2Import = fmi::import::from_path(&fmu).expect("import");
    let md = import.model_description();
    let vrs: Vec<u32> = OUTPUTS
        .iter()
        .map(|(o, _)| {
            md.model_variables.variables.iter().find(|v| v.name == *o).unwrap_or_else(|| panic!("{o}")).value_reference
        })
        .collect();
    let mut inst = import.instantiate_cs("system", false, false).expect("instantiate");
    inst.setup_experiment(None, 0.0, Some(STOP)).expect("fmi2SetupExperiment");
    inst.enter_initialization_mode().expect("fmi2EnterInitializationMode");
    inst.exit_initialization_mode().expect("fmi2ExitInitializationMode");
    let read = |inst: &mut fmi::fmi2::instance::InstanceCS| {
        let mut v = vec![0.0; vrs.len()];
        inst.get_real(&vrs, &mut v).expect("fmi2GetReal");
        v
    };
    let mut rows = vec![read(&mut inst)];
    let n = (STOP / H) as usize;
    let mut saved = None;
    for k in 0..n {
        if k == 250 {
            saved = Some(inst.get_fmu_state().expect("fmi2GetFMUstate"));
        }
        inst.do_step(k as f64 * H, H, false).unwrap_or_else(|e| panic!("fmi2DoStep at {k} s: {e}"));
        rows.push(read(&mut inst));
    }
    assert_eq!(rows.len(), reference.rows.len());
    for (k, (got, want)) in rows.iter().zip(&reference.rows).enumerate() {
        for (j, (o, c)) in OUTPUTS.iter().enumerate() {
            assert_eq!(got[j].to_bits(), want[col(c)].to_bits(), "{o} at t = {k} s: {} vs {}", got[j], want[col(c)]);
        }
    }
    // the window is not trivial: the array lit up after sunrise
    assert!(rows.last().unwrap()[0] > 1e3);
    inst.set_fmu_state(saved.as_ref().unwrap()).ok().expect("fmi2SetFMUstate");
    for k in 250..n {
        inst.do_step(k as f64 * H, H, false).expect("fmi2DoStep after the restore");
        assert_eq!(read(&mut inst), rows[k + 1], "after the restore, t = {} s", k + 1);
    }
    inst.terminate().expect("fmi2Terminate");
    println!("aerostat-midsummer system FMU: fmi crate bit for bit with aerostat run, {} rows x 9 outputs; restore at 250 s bit for bit", rows.len());
}
