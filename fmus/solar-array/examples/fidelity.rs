//! Table 3.1 (thesis §3.4) with the thesis' radiation model and with the exact one, side by side,
//! through the `aerostat` master library on the packaged FMUs and `examples/solar-midsummer.ssd`
//! (21 June 2026, 6 km, perfect tracking with a constant elevation error, 60 s steps):
//!
//! * thesis: `SolarArray.diffuse_model = 0` (eq A.17, clipped cosine term) and
//!   `Atmosphere.airmass_model = 0` (eq 2.42 sea-level airmass, Sun set at true elevation 0);
//! * exact (the defaults): `diffuse_model = 1` (isotropic view factors) and `airmass_model = 1`
//!   (slant path from 6 km, beam down to the horizon dip).
//!
//! ```sh
//! cargo xtask package
//! cargo run --release -p solar-array-fmu --example fidelity -- [--fmu-dir target/fmu]
//! ```
//! Prints a markdown table (used by `scripts/fidelity-report.sh`).
use std::path::{Path, PathBuf};

use aerostat_master::{Algorithm, RunOptions, Simulation};
use anyhow::{bail, Context, Result};

/// (peak kW, daily kWh, diffuse + reflected kWh) of one day.
fn day(ssd: &Path, fmu_dir: &Path, configuration: i32, error_deg: f64, model: &[&str]) -> Result<(f64, f64, f64)> {
    let opts = RunOptions {
        step: 60.0,
        algorithm: Algorithm::GaussSeidel,
        sets: [
            format!("SolarArray.configuration={configuration}"),
            format!("SolarArray.pointing_error_offset={:?}", error_deg.to_radians()),
        ]
        .into_iter()
        .chain(model.iter().map(|s| s.to_string()))
        .collect(),
        fmu_dir: fmu_dir.to_path_buf(),
        ..Default::default()
    };
    let mut sim = Simulation::load(ssd, &opts).with_context(|| format!("loading {}", ssd.display()))?;
    let col = |name: &str| -> Result<usize> {
        match sim.columns.iter().position(|c| c == name) {
            Some(i) => Ok(i + 1),
            None => bail!("column {name} missing"),
        }
    };
    let (ct, cf) = (col("SolarArray.total_power")?, col("SolarArray.diffuse_reflected_power")?);
    sim.initialize()?;
    let (mut peak, mut e, mut ed) = (0.0f64, 0.0, 0.0);
    let mut prev: Option<(f64, f64, f64)> = None;
    let mut row = Vec::new();
    loop {
        sim.record(&mut row)?;
        let (t, p, d) = (row[0], row[ct], row[cf]);
        peak = peak.max(p);
        if let Some((t0, p0, d0)) = prev {
            e += 0.5 * (t - t0) * (p + p0);
            ed += 0.5 * (t - t0) * (d + d0);
        }
        prev = Some((t, p, d));
        if !sim.step()? {
            break;
        }
    }
    sim.terminate()?;
    Ok((peak / 1e3, e / 3.6e6, ed / 3.6e6))
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |name: &str| args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).cloned();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let default_fmu_dir = match std::env::var_os("CARGO_TARGET_DIR") {
        Some(t) => PathBuf::from(t).join("fmu"),
        None => root.join("target/fmu"),
    };
    let fmu_dir = arg("--fmu-dir").map(PathBuf::from).unwrap_or(default_fmu_dir);
    let ssd = root.join("examples/solar-midsummer.ssd");
    let thesis = ["SolarArray.diffuse_model=0", "Atmosphere.airmass_model=0"];
    let exact = ["SolarArray.diffuse_model=1", "Atmosphere.airmass_model=1"];
    println!("| array | error | peak kW (thesis / exact) | daily kWh (thesis / exact) | ratio to 0° (thesis / exact) | diffuse+reflected kWh (thesis / exact) |");
    println!("|---|---|---|---|---|---|");
    for (name, cfg) in [("cap", 0), ("Redi", 2)] {
        let mut base = (0.0, 0.0);
        for err in [0.0, 1.0, 5.0, 10.0, 20.0] {
            let t = day(&ssd, &fmu_dir, cfg, err, &thesis)?;
            let x = day(&ssd, &fmu_dir, cfg, err, &exact)?;
            if err == 0.0 {
                base = (t.1, x.1);
            }
            println!(
                "| {name} | {err}° | {:.1} / {:.1} | {:.0} / {:.0} | {:.4} / {:.4} | {:.0} / {:.0} |",
                t.0,
                x.0,
                t.1,
                x.1,
                t.1 / base.0,
                x.1 / base.1,
                t.2,
                x.2
            );
        }
    }
    Ok(())
}
