//! Azimuth scenarios of thesis 4.8.1 through the packaged FMUs and the master
//! (examples/azimuth-pure-torque.ssd: Atmosphere + Controller + AzimuthDrive mode 0).

use aerostat_master::{RunOptions, Simulation};
use integration_tests::{example, fmu_dir};

struct Trace {
    time: Vec<f64>,
    error_deg: Vec<f64>,
    torque: Vec<f64>,
}

fn run(ssd: &str, step: f64, stop: Option<f64>, sets: &[&str]) -> Trace {
    let opts = RunOptions {
        step,
        stop,
        fmu_dir: fmu_dir(),
        sets: sets.iter().map(|s| s.to_string()).collect(),
        ..Default::default()
    };
    let mut sim = Simulation::load(&example(ssd), &opts).unwrap();
    sim.initialize().unwrap();
    let col = |n: &str| 1 + sim.columns.iter().position(|c| c == n).unwrap_or_else(|| panic!("no column {n}"));
    let (ce, ct) = (col("Controller.azimuth_error_deg"), col("Controller.azimuth_torque_demand"));
    let mut tr = Trace { time: vec![], error_deg: vec![], torque: vec![] };
    let mut row = Vec::new();
    loop {
        sim.record(&mut row).unwrap();
        tr.time.push(row[0]);
        tr.error_deg.push(row[ce]);
        tr.torque.push(row[ct]);
        if !sim.step().unwrap() {
            break;
        }
    }
    tr
}

const K1: [&str; 3] =
    ["Controller.azimuth_K0=13.75e6", "Controller.azimuth_K1=75.5e6", "Controller.torque_saturation=false"];
const K2: [&str; 3] =
    ["Controller.azimuth_K0=13e6", "Controller.azimuth_K1=306e6", "Controller.torque_saturation=true"];
const STEP: [&str; 3] =
    ["Controller.pointing_mode=0", "Controller.azimuth_demand_input=0", "AzimuthDrive.initial_azimuth=-3.141592653"];

fn settling(tr: &Trace, tol: f64) -> f64 {
    let i = tr.error_deg.iter().rposition(|e| e.abs() > tol).expect("starts outside");
    tr.time[i + 1]
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

#[test]
fn pure_torque_k_13_75e6_75_5e6_tracks_within_15_percent_of_0_66_deg() {
    let tr = run("azimuth-pure-torque.ssd", 0.1, None, &K1);
    let e = max_abs(&tr.error_deg);
    println!(
        "K = [13.75e6, 75.5e6]: max tracking error {e:.4} deg over {:.0} s (thesis 0.66)",
        tr.time.last().unwrap()
    );
    assert!((e / 0.66 - 1.0).abs() < 0.15, "{e}");
}

#[test]
fn pure_torque_k_13e6_306e6_saturated_tracks_within_15_percent_of_2_84_deg() {
    let tr = run("azimuth-pure-torque.ssd", 0.1, None, &K2);
    let e = max_abs(&tr.error_deg);
    println!("K = [13e6, 306e6], 71.5 kN m: max tracking error {e:.4} deg (thesis 2.84)");
    assert!((e / 2.84 - 1.0).abs() < 0.15, "{e}");
}

#[test]
fn pure_torque_step_k1_settles_in_24_s_without_overshoot_at_43_2_mn_m() {
    let sets: Vec<&str> = K1.iter().chain(STEP.iter()).cloned().collect();
    let tr = run("azimuth-pure-torque.ssd", 0.01, Some(60.0), &sets);
    assert!((tr.error_deg[0] + 180.0).abs() < 1e-6, "{}", tr.error_deg[0]);
    let ts = settling(&tr, 1.81);
    let over = tr.error_deg.iter().cloned().fold(f64::MIN, f64::max);
    let peak = max_abs(&tr.torque);
    println!(
        "K1 step: within 1.81 deg after {ts:.2} s, max error after crossing {over:.2e} deg, peak torque {peak:.4e} N m"
    );
    assert!((ts - 24.0).abs() <= 2.0, "{ts}");
    assert!(over <= 1e-3, "overshoot {over}");
    assert!((peak / 43.2e6 - 1.0).abs() < 0.005, "{peak}");
}

#[test]
fn pure_torque_step_k2_saturated_settles_in_128_s() {
    let sets: Vec<&str> = K2.iter().chain(STEP.iter()).cloned().collect();
    let tr = run("azimuth-pure-torque.ssd", 0.01, Some(300.0), &sets);
    let ts = settling(&tr, 1.81);
    let peak = max_abs(&tr.torque);
    println!("K2 step: within 1.81 deg after {ts:.2} s, peak torque {peak:.1} N m");
    assert!((ts - 128.0).abs() <= 10.0, "{ts}");
    assert!(peak <= 71.5e3 + 1e-6);
}
