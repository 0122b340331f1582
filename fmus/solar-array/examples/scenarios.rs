//! The §3.4 scenarios of the SolarArray FMU, run through the `aerostat` master library on the
//! packaged FMUs (`Atmosphere.fmu`, `SolarArray.fmu`) and `examples/solar-midsummer.ssd`:
//!
//! * Table 3.1: peak power and daily energy on 21 June 2026 (6 km, Southampton, clear sky) for the
//!   spherical cap and Redi's stepped array at constant pointing errors 0, 1, 5, 10, 20°, with the
//!   ratio to 0° → `results/solar-table-3-1.csv` and `.md` (also printed);
//! * Figs 3.8–3.9: the midsummer total / direct / diffuse+reflected power curves of both arrays
//!   with perfect tracking → `results/solar-midsummer-power.csv`;
//! * Fig 3.7: direct power against pointing error 0–90° for the three configurations and the
//!   cosine law, evaluated through the FMU model (1000 W/m², 298.15 K) →
//!   `results/solar-pointing-curve.csv`.
//!
//! ```sh
//! cargo xtask package            # FMUs and SSPs
//! cargo run --release -p solar-array-fmu --example scenarios -- \
//!     [--fmu-dir target/fmu] [--out-dir results] [--step 60] [--sign 1]
//! ```
//! `--sign -1` puts the constant error below the Sun instead of above it (the table's β_g
//! changes, β_s does not). `scripts/solar-scenarios.sh` runs all of it and draws the PNGs.
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use aerostat_master::{Algorithm, RunOptions, Simulation};
use anyhow::{bail, Context, Result};
use fmi_export::{FmuModel, NoLog};
use SolarArray::{SolarArray as Model, CONFIG_AGLIETTI, CONFIG_CAP, CONFIG_REDI};

const ERRORS_DEG: [f64; 5] = [0.0, 1.0, 5.0, 10.0, 20.0];

struct DayRun {
    time: Vec<f64>,
    total: Vec<f64>,
    direct: Vec<f64>,
    diffuse: Vec<f64>,
    elevation: Vec<f64>,
    i_s: Vec<f64>,
    i_r: Vec<f64>,
    energy_out: f64,
}

impl DayRun {
    fn peak(&self) -> (f64, f64) {
        let (i, p) = self.total.iter().enumerate().fold((0, f64::MIN), |a, (i, &p)| if p > a.1 { (i, p) } else { a });
        (p, self.time[i])
    }
}

fn trapz(t: &[f64], y: &[f64]) -> f64 {
    t.windows(2).zip(y.windows(2)).map(|(t, y)| 0.5 * (t[1] - t[0]) * (y[0] + y[1])).sum()
}

fn run_day(
    ssd: &Path,
    fmu_dir: &Path,
    step: f64,
    configuration: i32,
    error_rad: f64,
    extra: &[&str],
) -> Result<DayRun> {
    let opts = RunOptions {
        step,
        algorithm: Algorithm::GaussSeidel,
        sets: vec![
            format!("SolarArray.configuration={configuration}"),
            format!("SolarArray.pointing_error_offset={error_rad:?}"),
        ]
        .into_iter()
        .chain(extra.iter().map(|s| s.to_string()))
        .collect(),
        fmu_dir: fmu_dir.to_path_buf(),
        ..Default::default()
    };
    let mut sim = Simulation::load(ssd, &opts).with_context(|| format!("loading {}", ssd.display()))?;
    let col = |name: &str| -> Result<usize> {
        // row[0] is time
        match sim.columns.iter().position(|c| c == name) {
            Some(i) => Ok(i + 1),
            None => bail!("column {name} not in {:?}", sim.columns),
        }
    };
    let (cs, cr) = (col("Atmosphere.diffuse_irradiance")?, col("Atmosphere.reflected_irradiance")?);
    let (ct, cd, cf, ce, cel) = (
        col("SolarArray.total_power")?,
        col("SolarArray.direct_power")?,
        col("SolarArray.diffuse_reflected_power")?,
        col("SolarArray.energy")?,
        col("Atmosphere.sun_elevation")?,
    );
    sim.initialize()?;
    let mut r = DayRun {
        time: vec![],
        total: vec![],
        direct: vec![],
        diffuse: vec![],
        elevation: vec![],
        i_s: vec![],
        i_r: vec![],
        energy_out: 0.0,
    };
    let mut row = Vec::new();
    loop {
        sim.record(&mut row)?;
        r.time.push(row[0]);
        r.total.push(row[ct]);
        r.direct.push(row[cd]);
        r.diffuse.push(row[cf]);
        r.elevation.push(row[cel]);
        r.i_s.push(row[cs]);
        r.i_r.push(row[cr]);
        r.energy_out = row[ce];
        if !sim.step()? {
            break;
        }
    }
    sim.terminate()?;
    Ok(r)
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
    let out_dir = arg("--out-dir").map(PathBuf::from).unwrap_or_else(|| root.join("results"));
    let step: f64 = arg("--step").map(|s| s.parse()).transpose()?.unwrap_or(60.0);
    let sign: f64 = arg("--sign").map(|s| s.parse()).transpose()?.unwrap_or(1.0);
    let ssd = root.join("examples/solar-midsummer.ssd");
    std::fs::create_dir_all(&out_dir)?;
    let suffix = if sign < 0.0 { "-below" } else { "" };

    // ---- Table 3.1
    let mut csv = String::from("configuration,pointing_error_deg,peak_power_kw,peak_time_h,daily_energy_kwh,ratio_to_0deg,peak_ratio_to_0deg,direct_energy_kwh,diffuse_reflected_energy_kwh\n");
    let mut md = format!(
        "Table 3.1 (computed): 21 June 2026, 6 km, 50.93 N 1.40 W, clear sky, constant pointing error {} the Sun in elevation, step {step} s\n\n\
         | Configuration | Pointing error (°) | Peak power (kW) | Total energy (kWh) | Ratio |\n|---|---|---|---|---|\n",
        if sign < 0.0 { "below" } else { "above" }
    );
    let mut midsummer: Vec<(&str, DayRun)> = Vec::new();
    for (name, cfg) in [("Spherical cap", CONFIG_CAP), ("Stepped array (Redi)", CONFIG_REDI)] {
        let mut e0 = f64::NAN;
        let mut p0 = f64::NAN;
        for (k, deg) in ERRORS_DEG.iter().enumerate() {
            let r = run_day(&ssd, &fmu_dir, step, cfg, sign * deg.to_radians(), &[])?;
            let (peak, t_peak) = r.peak();
            let e = r.energy_out / 3.6e6;
            let e_trapz = trapz(&r.time, &r.total) / 3.6e6;
            if (e - e_trapz).abs() > 1e-9 * e.abs().max(1.0) {
                bail!(
                    "{name} {deg}°: FMU energy {e} kWh differs from the trapezium of the recorded power {e_trapz} kWh"
                );
            }
            if k == 0 {
                e0 = e;
                p0 = peak;
            }
            let ed = trapz(&r.time, &r.direct) / 3.6e6;
            let ef = trapz(&r.time, &r.diffuse) / 3.6e6;
            writeln!(
                csv,
                "{name},{deg},{:.4},{:.4},{:.4},{:.6},{:.6},{:.4},{:.4}",
                peak / 1e3,
                t_peak / 3600.0,
                e,
                e / e0,
                peak / p0,
                ed,
                ef
            )?;
            let label = if k == 0 { name } else { "" };
            writeln!(md, "| {label} | {deg} | {:.1} | {:.0} | {:.4} |", peak / 1e3, e, e / e0)?;
            if k == 0 {
                midsummer.push((if cfg == CONFIG_CAP { "cap" } else { "redi" }, r));
            }
        }
    }
    std::fs::write(out_dir.join(format!("solar-table-3-1{suffix}.csv")), &csv)?;
    std::fs::write(out_dir.join(format!("solar-table-3-1{suffix}.md")), &md)?;
    println!("{md}");

    // ---- Figs 3.8-3.9
    // Sky-diffuse-only power (I_R = 0) through the FMU model from the recorded Atmosphere
    // outputs, to separate sky and ground light (Fig 3.9 is labelled "diffuse radiation").
    let sky_only = |cfg: i32, r: &DayRun| -> Vec<f64> {
        let mut m = Model::default();
        m.configuration = cfg;
        m.perfect_tracking = true;
        m.initialize(0.0, &mut NoLog).expect("valid configuration");
        (0..r.time.len())
            .map(|i| {
                m.diffuse_irradiance = r.i_s[i];
                m.reflected_irradiance = 0.0;
                m.sun_elevation = r.elevation[i];
                m.update_outputs(r.time[i], &mut NoLog).expect("evaluate");
                m.diffuse_reflected_power
            })
            .collect()
    };
    let (cap, redi) = (&midsummer[0].1, &midsummer[1].1);
    let (cap_sky, redi_sky) = (sky_only(CONFIG_CAP, cap), sky_only(CONFIG_REDI, redi));
    let mut s = String::from(
        "time_h,sun_elevation_deg,cap_total_kw,cap_direct_kw,cap_diffuse_kw,redi_total_kw,redi_direct_kw,redi_diffuse_kw,cap_sky_diffuse_kw,redi_sky_diffuse_kw\n",
    );
    for i in 0..cap.time.len() {
        writeln!(
            s,
            "{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}",
            cap.time[i] / 3600.0,
            cap.elevation[i].to_degrees(),
            cap.total[i] / 1e3,
            cap.direct[i] / 1e3,
            cap.diffuse[i] / 1e3,
            redi.total[i] / 1e3,
            redi.direct[i] / 1e3,
            redi.diffuse[i] / 1e3,
            cap_sky[i] / 1e3,
            redi_sky[i] / 1e3
        )?;
    }
    if sign > 0.0 {
        std::fs::write(out_dir.join("solar-midsummer-power.csv"), &s)?;
    }
    let maxf = |v: &[f64]| v.iter().cloned().fold(f64::MIN, f64::max);
    for ((name, r), sky) in midsummer.iter().zip([&cap_sky, &redi_sky]) {
        let (p, t) = r.peak();
        println!(
            "midsummer, perfect tracking, {name}: peak {:.2} kW at {:.3} h UTC (max sun elevation {:.2}°), daily energy {:.1} kWh \
             (direct {:.1}, diffuse+reflected {:.1} kWh, of which sky diffuse {:.1} kWh); peak diffuse+reflected {:.3} kW, peak sky diffuse {:.3} kW",
            p / 1e3,
            t / 3600.0,
            maxf(&r.elevation).to_degrees(),
            r.energy_out / 3.6e6,
            trapz(&r.time, &r.direct) / 3.6e6,
            trapz(&r.time, &r.diffuse) / 3.6e6,
            trapz(&r.time, sky) / 3.6e6,
            maxf(&r.diffuse) / 1e3,
            maxf(sky) / 1e3
        );
    }
    // The same day with the view-factor diffuse model (diffuse_model = 1), for comparison.
    for (name, cfg) in [("cap", CONFIG_CAP), ("redi", CONFIG_REDI)] {
        let r = run_day(&ssd, &fmu_dir, step, cfg, 0.0, &["SolarArray.diffuse_model=1"])?;
        let (p, _) = r.peak();
        println!(
            "midsummer, diffuse_model = 1 (view factors), {name}: peak {:.2} kW, daily energy {:.1} kWh (diffuse+reflected {:.1} kWh)",
            p / 1e3,
            r.energy_out / 3.6e6,
            trapz(&r.time, &r.diffuse) / 3.6e6
        );
    }

    // ---- Fig 3.7 through the FMU model
    let mut models: Vec<Model> = [CONFIG_CAP, CONFIG_AGLIETTI, CONFIG_REDI]
        .into_iter()
        .map(|c| {
            let mut m = Model::default();
            m.configuration = c;
            m.initialize(0.0, &mut NoLog).expect("valid configuration");
            m.direct_irradiance = 1000.0;
            m
        })
        .collect();
    let power = |m: &mut Model, b: f64| {
        m.pointing_error = b;
        m.update_outputs(0.0, &mut NoLog).expect("evaluate");
        m.direct_power
    };
    let p0 = power(&mut models[0], 0.0);
    let mut s =
        String::from("beta_deg,cap_kw,aglietti_kw,redi_kw,cosine_kw,cap_pct,aglietti_pct,redi_pct,cosine_pct\n");
    for k in 0..=180 {
        let deg = k as f64 * 0.5;
        let b = deg.to_radians();
        let p: Vec<f64> = models.iter_mut().map(|m| power(m, b)).collect();
        let c = p0 * b.cos().max(0.0);
        writeln!(
            s,
            "{deg},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}",
            p[0] / 1e3,
            p[1] / 1e3,
            p[2] / 1e3,
            c / 1e3,
            100.0 * p[0] / p0,
            100.0 * p[1] / p0,
            100.0 * p[2] / p0,
            100.0 * c / p0
        )?;
    }
    if sign > 0.0 {
        std::fs::write(out_dir.join("solar-pointing-curve.csv"), &s)?;
    }
    let areas: Vec<f64> = models.iter().map(|m| m.array_area).collect();
    println!(
        "areas: cap {:.2} m2, Aglietti {:.2} m2, Redi {:.2} m2; zero-error direct power at 1000 W/m2: {:.3} kW",
        areas[0],
        areas[1],
        areas[2],
        p0 / 1e3
    );
    println!("wrote {}", out_dir.display());
    Ok(())
}
