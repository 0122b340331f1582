//! The whole aerostat through the master library: multirate against single-rate runs of
//! `examples/aerostat-midsummer.ssd`, and a run restored from a saved system state reproducing
//! the original bit for bit. Windows are short (CI): the sunrise acquisition, 03:56:40–04:01:40 UTC.

use aerostat_master::{Algorithm, RunOptions, Simulation};
use integration_tests::{example, fmu_dir};

const SSD: &str = "aerostat-midsummer.ssd";
/// Window: t = 1600 s (03:56:40 UTC, 96 s before sunrise) to 1900 s: tracking starts at sunrise
/// with a ~52° pointing error and acquires the Sun.
const START: f64 = 1600.0;
const STOP: f64 = 1900.0;
/// Coarser Thermal mesh than the scenario (1200) to keep the single-rate run (Thermal every 0.05 s) short.
const THERMAL_MESH: &str = "Thermal.n_elements=300";

fn opts(component_steps: &[(&str, f64)]) -> RunOptions {
    RunOptions {
        start: Some(START),
        stop: Some(STOP),
        step: 0.05,
        sets: vec![THERMAL_MESH.into()],
        component_steps: component_steps.iter().map(|(c, h)| (c.to_string(), *h)).collect(),
        fmu_dir: fmu_dir(),
        ..Default::default()
    }
}

/// Rows every `every` base steps, from the initialized state to the stop time.
fn trajectory(sim: &mut Simulation, every: u64) -> Vec<Vec<f64>> {
    let mut rows = Vec::new();
    let mut row = Vec::new();
    let mut k = 0u64;
    loop {
        if k.is_multiple_of(every) {
            sim.record(&mut row).unwrap();
            rows.push(row.clone());
        }
        if !sim.step().unwrap() {
            break;
        }
        k += 1;
    }
    sim.record(&mut row).unwrap();
    if rows.last().map(|r| r[0]) != Some(row[0]) {
        rows.push(row.clone());
    }
    rows
}

fn col(sim: &Simulation, name: &str) -> usize {
    1 + sim.columns.iter().position(|c| c == name).unwrap_or_else(|| panic!("no column {name}"))
}

const MULTIRATE: &[(&str, f64)] = &[("SolarArray", 1.0), ("Tether", 1.0), ("Thermal", 20.0)];

#[test]
fn multirate_midsummer_agrees_with_single_rate_over_the_sunrise_acquisition() {
    let mut single = Simulation::load(&example(SSD), &opts(&[])).unwrap();
    single.initialize().unwrap();
    let mut multi = Simulation::load(&example(SSD), &opts(MULTIRATE)).unwrap();
    multi.initialize().unwrap();
    let a = trajectory(&mut single, 20);
    let b = trajectory(&mut multi, 20);
    assert_eq!(a.len(), b.len());
    let worst = |name: &str| {
        let c = col(&single, name);
        a.iter().zip(&b).map(|(x, y)| (x[c] - y[c]).abs()).fold(0.0, f64::max)
    };
    let rel = |name: &str| {
        let c = col(&single, name);
        let scale = a.iter().map(|x| x[c].abs()).fold(0.0, f64::max).max(1e-300);
        worst(name) / scale
    };
    let late_rel = |name: &str| {
        let c = col(&single, name);
        let scale = a.iter().map(|x| x[c].abs()).fold(0.0, f64::max).max(1e-300);
        a.iter().zip(&b).filter(|(x, _)| x[0] >= STOP - 120.0).map(|(x, y)| (x[c] - y[c]).abs()).fold(0.0, f64::max)
            / scale
    };
    // Pointing error after acquisition (the last 120 s of the window).
    let c = col(&single, "Controller.pointing_error_deg");
    let late =
        a.iter().zip(&b).filter(|(x, _)| x[0] >= STOP - 120.0).map(|(x, y)| (x[c] - y[c]).abs()).fold(0.0, f64::max);
    let report = [
        ("Controller.pointing_error_deg (deg, whole window)", worst("Controller.pointing_error_deg")),
        ("Controller.pointing_error_deg (deg, last 120 s)", late),
        ("AzimuthDrive.azimuth (rad)", worst("AzimuthDrive.azimuth")),
        ("ElevationDrive.angle (rad)", worst("ElevationDrive.angle")),
        ("SolarArray.energy at the end (relative)", rel("SolarArray.energy")),
        ("SolarArray.total_power, last 120 s (relative to its max)", late_rel("SolarArray.total_power")),
        ("Thermal.gas_temperature (K)", worst("Thermal.gas_temperature")),
        ("Thermal.cell_temperature_max (K)", worst("Thermal.cell_temperature_max")),
        ("Tether.inclination_deg (deg)", worst("Tether.inclination_deg")),
    ];
    for (n, v) in &report {
        println!("multirate vs single-rate, largest difference {n}: {v:.3e}");
    }
    // Tolerances (multirate: SolarArray and the static Tether every 1 s, Thermal every 20 s; the
    // rest every 0.05 s): the control loop sees the same Sun; it differs only through the tether
    // vector, which follows Thermal's net buoyancy 20 s late at most (a few 1e-4 deg of
    // inclination), and SolarArray's power is sampled 1 s late during the acquisition slew; Thermal's
    // implicit Euler at 20 s instead of 0.05 s moves the hottest cell by up to ~0.7 K at sunrise.
    // Measured (2026-12-12): pointing error 6.4e-5 deg, azimuth 1.8e-6 rad, elevation 1.3e-5 rad,
    // array energy 0.6 %, power after acquisition 7e-4, gas 0.021 K, hottest cell 0.65 K, tether 1.3e-3 deg.
    assert!(worst("Controller.pointing_error_deg") < 1e-3, "{report:?}");
    assert!(late < 1e-3, "{report:?}");
    assert!(worst("AzimuthDrive.azimuth") < 1e-4, "{report:?}");
    assert!(worst("ElevationDrive.angle") < 1e-4, "{report:?}");
    assert!(rel("SolarArray.energy") < 0.02, "{report:?}");
    assert!(late_rel("SolarArray.total_power") < 1e-3, "{report:?}");
    assert!(worst("Thermal.gas_temperature") < 0.05, "{report:?}");
    assert!(worst("Thermal.cell_temperature_max") < 1.0, "{report:?}");
    assert!(worst("Tether.inclination_deg") < 5e-3, "{report:?}");
}

#[test]
fn run_restored_from_a_saved_system_state_reproduces_the_original_bit_for_bit() {
    for algorithm in [Algorithm::GaussSeidel, Algorithm::Jacobi] {
        let mut o = opts(MULTIRATE);
        o.algorithm = algorithm;
        let mut sim = Simulation::load(&example(SSD), &o).unwrap();
        sim.initialize().unwrap();
        // Run into the acquisition, save between two Thermal steps (1700 and 1720 s), run on to the end.
        while sim.time < 1710.0 - 1e-9 {
            assert!(sim.step().unwrap());
        }
        let token = sim.save_state().unwrap();
        let original = trajectory(&mut sim, 1);
        sim.restore_state(token).unwrap();
        assert_eq!(sim.time, token.2);
        let again = trajectory(&mut sim, 1);
        assert_eq!(original.len(), again.len());
        assert_eq!(original.len() as f64, (STOP - 1710.0) / 0.05 + 1.0);
        let bits =
            |r: &Vec<Vec<f64>>| r.iter().map(|x| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>()).collect::<Vec<_>>();
        if bits(&original) != bits(&again) {
            let (i, j) = original
                .iter()
                .zip(&again)
                .enumerate()
                .find_map(|(i, (a, b))| a.iter().zip(b).position(|(x, y)| x.to_bits() != y.to_bits()).map(|j| (i, j)))
                .unwrap();
            let differing: Vec<&str> = (1..original[i].len())
                .filter(|&k| original[i][k].to_bits() != again[i][k].to_bits())
                .map(|k| sim.columns[k - 1].as_str())
                .collect();
            panic!(
                "{algorithm:?}: restored run differs first at t = {} in {:?}: {} vs {}",
                original[i][0], differing, original[i][j], again[i][j]
            );
        }
        println!(
            "{algorithm:?}: {} rows x {} columns reproduced bit for bit after restore at t = {}",
            again.len(),
            again[0].len(),
            token.2
        );
    }
}
