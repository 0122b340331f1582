//! `control-design`: azimuth control design of the aerostat (thesis 4.8.1). See README.md.

use clap::{Parser, Subcommand};
use control::azimuth::{lqr_double_integrator, AzimuthLaw, K_CONSTRAINED, K_UNCONSTRAINED, TORQUE_LIMIT};
use control::tracking::{
    azimuth_requirement_for_pass, requirement_from_series, AEROSTAT_INERTIA, EARTH_ROTATION_RATE, TRACKING_TOLERANCE,
};
use control_design::*;
use std::f64::consts::PI;
use std::io::Write;
use std::path::PathBuf;

#[derive(Parser)]
#[command(about = "Azimuth control design of the aerostat (Greenhalgh 2017, 4.8.1)")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// LQR gain of the Fig 4.21 model (J θ̈ = τ) for Q = diag(Q0, Q1), R: closed form and Kleinman.
    Lqr {
        #[arg(long, default_value_t = 1e5)]
        q0: f64,
        #[arg(long, default_value_t = 1e7)]
        q1: f64,
        #[arg(long, default_value_t = 1e-9)]
        r: f64,
    },
    /// Table 4.1 recomputed for the limit condition (midsummer, tether 27.47° South).
    Table41,
    /// Tracking, 180° step and gust metrics for a gain (default: both thesis gains).
    Evaluate {
        #[arg(long)]
        k0: Option<f64>,
        #[arg(long)]
        k1: Option<f64>,
        /// Saturate at 71.5 kN m.
        #[arg(long)]
        saturate: bool,
        /// Write traces (CSV) to this directory.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Pattern search of 4.8.1 over (Q0, Q1, R).
    Search {
        /// With the constraints of 4.8.1 (saturation, 5 % overshoot, gust budget).
        #[arg(long)]
        constrained: bool,
        #[arg(long, default_value_t = 1e5)]
        q0: f64,
        #[arg(long, default_value_t = 1e7)]
        q1: f64,
        #[arg(long, default_value_t = 1e-9)]
        r: f64,
        /// Initial deltas as fractions of the start values.
        #[arg(long, default_value_t = 0.5)]
        delta: f64,
        #[arg(long, default_value_t = 150)]
        max_iterations: usize,
    },
    /// Demand and Sun path of the limit-condition day as CSV (time in s after 00:00 UTC).
    Demand {
        #[arg(long, default_value_t = 27.47)]
        inclination_deg: f64,
        #[arg(long, default_value = "results/azimuth-demand.csv")]
        out: PathBuf,
    },
    /// Azimuth demand at a time of the midsummer day (for scenario initial conditions).
    DemandAt {
        /// Seconds after 00:00 UTC.
        #[arg(long)]
        t: f64,
        #[arg(long, default_value_t = 27.47)]
        inclination_deg: f64,
    },
}

fn evaluate(label: &str, law: &AzimuthLaw, day: &SunDay, gust: &Gust, out: Option<&PathBuf>) {
    let r = simulate(law, &Reference::Day(&day.azimuth, day.dt), day.azimuth[0], 0.0, day.duration(), 0.1, 100);
    let (m, step) = step_response(law, -PI, TRACKING_TOLERANCE, 600.0);
    let (fan, loss, g) = gust.correction_energy(law);
    println!("{label}: K = [{:.4e}, {:.4e}], saturation {:?}", law.k0, law.k1, law.torque_limit);
    println!("  midsummer limit-condition tracking: max |azimuth error| {:.3} deg, energy lost {:.1} kJ, peak torque {:.1} N m",
        r.max_error.to_degrees(), r.energy_lost / 1e3, r.peak_torque);
    println!(
        "  180 deg step: within 1.81 deg after {:.2} s, overshoot {:.2} %, peak torque {:.4e} N m",
        m.settling_time,
        100.0 * m.overshoot,
        m.peak_torque
    );
    println!("  gust (stand-in: -29.9 deg, rise {:.1} s, return {:.1} s): peak torque {:.3e} N m, max error {:.2} deg, fan energy {:.3} MJ + pointing loss {:.3} MJ = {:.3} MJ (uncorrected {:.2} MJ)",
        gust.rise, gust.decay, g.peak_torque, g.max_error.to_degrees(), fan / 1e6, loss / 1e6, (fan + loss) / 1e6, gust.uncorrected_loss / 1e6);
    if let Some(dir) = out {
        std::fs::create_dir_all(dir).unwrap();
        let tag = label.replace(' ', "-");
        let write = |name: &str, res: &SimResult, t0: f64| {
            let mut f = std::fs::File::create(dir.join(format!("{tag}-{name}.csv"))).unwrap();
            writeln!(f, "time,error_deg,torque").unwrap();
            for i in 0..res.time.len() {
                writeln!(f, "{},{},{}", res.time[i] + t0, res.error[i].to_degrees(), res.torque[i]).unwrap();
            }
        };
        write("tracking", &r, day.t0);
        write("step", &step, 0.0);
        write("gust", &g, 0.0);
    }
}

fn main() {
    let cli = Cli::parse();
    match cli.cmd {
        Cmd::Lqr { q0, q1, r } => {
            let a = lqr_double_integrator(AEROSTAT_INERTIA, q0, q1, r);
            let b = lqr_numeric(AEROSTAT_INERTIA, q0, q1, r);
            println!("Q0 = {q0:e}, Q1 = {q1:e}, R = {r:e}, J = {AEROSTAT_INERTIA:e}");
            println!("  closed form      K = {a:?}");
            println!("  Newton-Kleinman  K = {b:?}");
        }
        Cmd::Table41 => {
            let day = SunDay::limit_condition();
            let exact = SunDay::new((2026, 6, 21), LIMIT_INCLINATION_DEG, 180.0, 0.0, 1.0);
            let max_el = day.sun_elevation.iter().cloned().fold(f64::MIN, f64::max);
            let miss = (90.0 - LIMIT_INCLINATION_DEG) - max_el.to_degrees();
            println!("Midsummer 2026-06-21 at {LATITUDE_DEG} N {LONGITUDE_DEG} E, tether {LIMIT_INCLINATION_DEG} deg South: max solar elevation {:.3} deg (pass misses the tether axis by about {:.3} deg)", max_el.to_degrees(), miss);
            let v = EARTH_ROTATION_RATE * 23.44f64.to_radians().cos();
            let an = azimuth_requirement_for_pass(v, TRACKING_TOLERANCE, AEROSTAT_INERTIA);
            let az = requirement_from_series(&day.time, &day.azimuth, AEROSTAT_INERTIA);
            let el = requirement_from_series(&day.time, &day.elevation, AEROSTAT_INERTIA);
            let azx = requirement_from_series(&exact.time, &exact.exact_azimuth, AEROSTAT_INERTIA);
            let elx = requirement_from_series(&exact.time, &exact.exact_elevation, AEROSTAT_INERTIA);
            println!("| | ω (deg/s) | ω̇ (deg/s²) | τ (N m) | P (mW) |");
            println!("|---|---|---|---|---|");
            println!("| Table 4.1 azimuth | 1.22e-1 | 1.67e-4 | 93.6 | 200 |");
            let row = |n: &str, r: &control::tracking::TrackingRequirement| {
                println!(
                    "| {n} | {:.3e} | {:.3e} | {:.1} | {:.1} |",
                    r.rate.to_degrees(),
                    r.acceleration.to_degrees(),
                    r.torque * PI / PI,
                    r.power * 1e3
                );
            };
            row("azimuth, analytic pass on 1.81°", &an);
            row("azimuth, demand on 1.81° (1 s samples)", &az);
            row("azimuth, exact demand (1 s samples)", &azx);
            println!("| Table 4.1 elevation | 3.77e-3 | 7.98e-6 | 4.5 | 0.3 |");
            row("elevation, demand on 1.81°", &el);
            row("elevation, exact demand", &elx);
            println!("(τ = J ω̇, eq 4.29, J = 3.21e7 kg m²; P = peak |τ ω| over the day, eq 4.30)");
        }
        Cmd::Evaluate { k0, k1, saturate, out } => {
            let day = SunDay::limit_condition();
            let gust = Gust::thesis_stand_in();
            match (k0, k1) {
                (Some(k0), Some(k1)) => {
                    let law = AzimuthLaw { k0, k1, torque_limit: saturate.then_some(TORQUE_LIMIT) };
                    evaluate("custom", &law, &day, &gust, out.as_ref());
                }
                _ => {
                    let a = AzimuthLaw { k0: K_UNCONSTRAINED[0], k1: K_UNCONSTRAINED[1], torque_limit: None };
                    evaluate("K1375-755 unsaturated", &a, &day, &gust, out.as_ref());
                    let a2 = AzimuthLaw { torque_limit: Some(TORQUE_LIMIT), ..a };
                    evaluate("K1375-755 saturated", &a2, &day, &gust, out.as_ref());
                    let b = AzimuthLaw { k0: K_CONSTRAINED[0], k1: K_CONSTRAINED[1], torque_limit: Some(TORQUE_LIMIT) };
                    evaluate("K13-306 saturated", &b, &day, &gust, out.as_ref());
                }
            }
        }
        Cmd::Search { constrained, q0, q1, r, delta, max_iterations } => {
            let day = SunDay::limit_condition();
            let gust = Gust::thesis_stand_in();
            let c = Constraints::thesis();
            let mut start = [q0, q1, r];
            let eval = |k: [f64; 2]| cost(k, &day, if constrained { Some((&c, &gust)) } else { None });
            if constrained {
                // A feasible start: raise Q1 by ×4 until the constraints hold (documented).
                let mut tries = 0;
                while eval(lqr_double_integrator(AEROSTAT_INERTIA, start[0], start[1], start[2]).unwrap()).is_infinite()
                    && tries < 20
                {
                    start[1] *= 4.0;
                    tries += 1;
                }
                println!("feasible start after {tries} x4 steps of Q1: {start:?}");
            }
            let t = std::time::Instant::now();
            let res =
                pattern_search(start, [start[0] * delta, start[1] * delta, start[2] * delta], eval, max_iterations);
            println!("pattern search ({}): Q0 = {:.4e}, Q1 = {:.4e}, R = {:.4e} -> K = [{:.4e}, {:.4e}], energy lost {:.2} kJ; {} iterations, {} evaluations, converged {} ({:.1} s)",
                if constrained { "constrained" } else { "unconstrained" },
                res.q[0], res.q[1], res.q[2], res.k[0], res.k[1], res.cost / 1e3, res.iterations, res.evaluations, res.converged, t.elapsed().as_secs_f64());
            println!("thesis: K = [13.75e6, 75.5e6] (unconstrained), [13e6, 306e6] (constrained)");
            let law = AzimuthLaw { k0: res.k[0], k1: res.k[1], torque_limit: constrained.then_some(TORQUE_LIMIT) };
            evaluate("search result", &law, &day, &gust, None);
        }
        Cmd::Demand { inclination_deg, out } => {
            let day = SunDay::new((2026, 6, 21), inclination_deg, 180.0, TRACKING_TOLERANCE, 1.0);
            if let Some(p) = out.parent() {
                std::fs::create_dir_all(p).unwrap();
            }
            let mut f = std::fs::File::create(&out).unwrap();
            writeln!(f, "time,sun_azimuth_deg,sun_elevation_deg,azimuth_demand_deg,elevation_demand_deg,exact_azimuth_deg,exact_elevation_deg").unwrap();
            for i in 0..day.time.len() {
                writeln!(
                    f,
                    "{},{},{},{},{},{},{}",
                    day.time[i],
                    day.sun_azimuth[i].to_degrees(),
                    day.sun_elevation[i].to_degrees(),
                    day.azimuth[i].to_degrees(),
                    day.elevation[i].to_degrees(),
                    day.exact_azimuth[i].to_degrees(),
                    day.exact_elevation[i].to_degrees()
                )
                .unwrap();
            }
            println!(
                "wrote {} ({} rows, sunrise {:.0} s, sunset {:.0} s UTC)",
                out.display(),
                day.time.len(),
                day.t0,
                day.time.last().unwrap()
            );
        }
        Cmd::DemandAt { t, inclination_deg } => {
            let day = SunDay::new((2026, 6, 21), inclination_deg, 180.0, TRACKING_TOLERANCE, 1.0);
            let i = (((t - day.t0) / day.dt).round().max(0.0) as usize).min(day.time.len() - 1);
            println!(
                "t = {} s: azimuth demand {:.12} rad, elevation demand {:.12} rad (sunrise {:.1} s, sunset {:.1} s)",
                day.time[i],
                control::geometry::wrap_pi(day.azimuth[i]),
                day.elevation[i],
                day.t0,
                day.time.last().unwrap()
            );
        }
    }
}
