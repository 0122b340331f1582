//! The 24 h midsummer day of 5.6 without the FMU layer: replays the Atmosphere outputs of a
//! `thermal-midsummer` run (CSV, linearly interpolated) with perfect tracking, 60 s
//! communication steps, and reports wall time, solver counters and the daily figures.
//! `cargo run --release -p thermal-physics --example day -- [n_elements] [max_substep] [helium_mass]
//!  [required_superpressure] [out.csv]`
//! (input: physics/thermal/data/midsummer-atmosphere.csv; env THERMAL_DAY_INPUT overrides).
use std::io::Write;
use thermal_physics::*;

/// One sampled row of the day (every 60 s communication point).
#[derive(Clone, Copy, Debug)]
#[allow(dead_code)]
pub struct Row {
    pub t: f64,
    pub o: Outputs,
    pub empty: bool,
    pub p_crit: f64,
}

#[allow(dead_code)]
pub struct Day {
    pub rows: Vec<Row>,
    pub elements: usize,
    pub t_build: f64,
    pub t_run: f64,
    /// The work model's estimate of the run (`Model::work_done`), CPU-s.
    pub estimated_run: f64,
    pub ws: Workspace,
    pub residual: f64,
}

/// Runs the 24 h day: `n` target elements, internal step ≤ `h`, helium mass, required
/// super-pressure; optional CSV output.
#[allow(dead_code)]
pub fn run(n: usize, h: f64, mhe: f64, dpr: f64, out: Option<&str>, quiet: bool) -> Day {
    let d = Config::default();
    run_valve(n, h, mhe, dpr, d.valve_area, d.valve_cd, out, quiet)
}

/// As [`run`] with the valve area (m²) and discharge coefficient of eq 5.45.
#[allow(dead_code, clippy::too_many_arguments)]
pub fn run_valve(
    n: usize,
    h: f64,
    mhe: f64,
    dpr: f64,
    valve_area: f64,
    valve_cd: f64,
    out: Option<&str>,
    quiet: bool,
) -> Day {
    let input =
        std::env::var("THERMAL_DAY_INPUT").unwrap_or_else(|_| "physics/thermal/data/midsummer-atmosphere.csv".into());
    let text = std::fs::read_to_string(&input).expect("input CSV");
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |k: &str| head.iter().position(|h| *h == k).unwrap_or_else(|| panic!("column {k}"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    let ci = [
        "time",
        "direct_normal_irradiance",
        "diffuse_irradiance",
        "reflected_irradiance",
        "sun_elevation",
        "air_temperature",
        "air_pressure",
        "relative_humidity",
        "wind_speed",
        "ground_temperature",
    ]
    .map(col);
    let stop = rows.last().unwrap()[ci[0]];
    let at = |t: f64| -> Inputs {
        let k = rows.partition_point(|r| r[ci[0]] <= t).clamp(1, rows.len() - 1);
        let (r0, r1) = (&rows[k - 1], &rows[k]);
        let w = ((t - r0[ci[0]]) / (r1[ci[0]] - r0[ci[0]])).clamp(0.0, 1.0);
        let v = |j: usize| r0[ci[j]] + w * (r1[ci[j]] - r0[ci[j]]);
        let e = v(4).max(0.0);
        Inputs {
            direct: v(1),
            diffuse: v(2),
            reflected: v(3),
            sun: [0.0, 0.0, 1.0],
            ground: [-e.cos(), 0.0, -e.sin()],
            t_air: v(5),
            p_air: v(6),
            rh: v(7),
            wind: v(8),
            t_ground: v(9),
            valve: thermal_physics::ValveState::Regulating,
        }
    };
    let cfg = Config {
        n_elements: n,
        max_substep: h,
        helium_mass: mhe,
        required_superpressure: dpr,
        valve_area,
        valve_cd,
        ..Config::default()
    };
    let mut cfg = cfg;
    // THERMAL_SOLVER=dense: the dense reference solver; THERMAL_KRYLOV_TOL: the GMRES tolerance
    if std::env::var("THERMAL_SOLVER").is_ok_and(|v| v == "dense") {
        cfg.solver.radiosity = Radiosity::Dense;
    }
    if let Some(t) = std::env::var("THERMAL_KRYLOV_TOL").ok().and_then(|v| v.parse().ok()) {
        cfg.solver.krylov_tolerance = t;
    }
    if std::env::var("THERMAL_KRYLOV_TRANSIENT").is_ok() {
        cfg.solver.krylov_transient = true;
    }
    if let Some(t) = std::env::var("THERMAL_REFRESH").ok().and_then(|v| v.parse().ok()) {
        cfg.solver.refresh_contraction = t;
    }
    if let Some(t) = std::env::var("THERMAL_KRYLOV_MAX").ok().and_then(|v| v.parse().ok()) {
        cfg.solver.krylov_max_iterations = t;
    }
    // thread CPU time: wall time on the shared machine measures its load
    let t0 = thermal_physics::work::thread_cpu_seconds();
    let (m, mut s, mut ws) = build_at_equilibrium(&cfg, &at(0.0)).unwrap();
    let t_build = thermal_physics::work::thread_cpu_seconds() - t0;
    let mut f = out.map(|p| std::fs::File::create(p).unwrap());
    if let Some(f) = f.as_mut() {
        writeln!(f, "time,gas_temperature,ballonet_temperature,superpressure,ballonet_volume,ballonet_air_mass,valve_mass_flow,envelope_temperature_min,envelope_temperature_mean,envelope_temperature_max,cell_temperature_min,cell_temperature_mean,cell_temperature_max,electrical_power,net_buoyancy,empty").unwrap();
    }
    let comm = 60.0;
    let mut t = 0.0;
    let mut out_rows = vec![];
    let t1 = thermal_physics::work::thread_cpu_seconds();
    let w1 = m.work_done(&ws);
    loop {
        // inputs sampled at the start of the step (as a co-simulation master does)
        let inp = at(t);
        let o = m.outputs(&inp, &s);
        out_rows.push(Row { t, o, empty: s.empty, p_crit: inp.p_air + dpr });
        if let Some(f) = f.as_mut() {
            writeln!(
                f,
                "{t},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                o.t_gas,
                o.t_ballonet,
                o.superpressure,
                o.ballonet_volume,
                o.ballonet_mass,
                o.valve_flow,
                o.env_min,
                o.env_mean,
                o.env_max,
                o.cell_min,
                o.cell_mean,
                o.cell_max,
                o.power,
                o.net_buoyancy,
                s.empty as u8
            )
            .unwrap();
        }
        if t >= stop - 1e-9 {
            break;
        }
        s = m.advance(&mut ws, &inp, &s, comm).unwrap_or_else(|e| panic!("t = {t}: {e}"));
        t += comm;
    }
    let t_run = thermal_physics::work::thread_cpu_seconds() - t1;
    let estimated_run = m.work_done(&ws) - w1;
    let (tg, sp, cmax) =
        out_rows.iter().fold(((f64::MAX, f64::MIN), (f64::MAX, f64::MIN), f64::MIN), |(a, b, c), r| {
            (
                (a.0.min(r.o.t_gas), a.1.max(r.o.t_gas)),
                (b.0.min(r.o.superpressure), b.1.max(r.o.superpressure)),
                c.max(r.o.cell_max),
            )
        });
    if !quiet {
        println!(
            "elements {} (+{} membrane, {} array), substep {h} s: build+equilibrium {t_build:.2} s, 24 h run {t_run:.2} s, total {:.2} s; {} steps, {} Newton iterations, {} factorisations",
            m.ne, m.nm, m.na, t_build + t_run, ws.steps, ws.newton_iterations, ws.factorizations
        );
        println!(
            "time in residual {:.2} s ({} evaluations), Newton solves {:.2} s, Jacobian+LU {:.2} s",
            ws.t_residual, ws.residuals, ws.t_update, ws.t_jacobian
        );
        println!(
            "gas {:.3} .. {:.3} K, super-pressure {:.2} .. {:.2} Pa, max cell {:.2} K, energy residual {:.2e}",
            tg.0,
            tg.1,
            sp.0,
            sp.1,
            cmax,
            s.ledger.relative_residual()
        );
    }
    Day { rows: out_rows, elements: m.ne, t_build, t_run, estimated_run, residual: s.ledger.relative_residual(), ws }
}

#[allow(dead_code)]
pub fn main() {
    let a: Vec<String> = std::env::args().collect();
    let n: usize = a.get(1).map(|s| s.parse().unwrap()).unwrap_or(1000);
    let h: f64 = a.get(2).map(|s| s.parse().unwrap()).unwrap_or(30.0);
    let mhe: f64 = a.get(3).map(|s| s.parse().unwrap()).unwrap_or(11_386.5);
    let dpr: f64 = a.get(4).map(|s| s.parse().unwrap()).unwrap_or(1430.0);
    run(n, h, mhe, dpr, a.get(5).map(|s| s.as_str()), false);
}
