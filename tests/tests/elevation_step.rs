//! The elevation-step scenario through the packaged FMUs and the master (thesis 4.7.3,
//! Fig 4.18): the 90° initial error is corrected within 1.81° in under 120 s, with no overshoot
//! past 1.81° and the command saturated at 48 V meanwhile.

use aerostat_master::fmu::{Fmu, Instance};
use aerostat_master::{Algorithm, RunOptions, Simulation};
use integration_tests::{example, fmu_dir};

struct Trace {
    time: Vec<f64>,
    error_deg: Vec<f64>,
    voltage: Vec<f64>,
    saturated: Vec<f64>,
}

fn run(step: f64, algorithm: Algorithm) -> Trace {
    let opts = RunOptions { step, algorithm, stop: Some(150.0), fmu_dir: fmu_dir(), ..Default::default() };
    let mut sim = Simulation::load(&example("elevation-step.ssd"), &opts).unwrap();
    sim.initialize().unwrap();
    let col = |n: &str| 1 + sim.columns.iter().position(|c| c == n).unwrap_or_else(|| panic!("no column {n}"));
    let (ce, cv, cs) = (
        col("Controller.elevation_error_deg"),
        col("Controller.elevation_voltage"),
        col("Controller.elevation_saturated"),
    );
    let mut tr = Trace { time: vec![], error_deg: vec![], voltage: vec![], saturated: vec![] };
    let mut row = Vec::new();
    loop {
        sim.record(&mut row).unwrap();
        tr.time.push(row[0]);
        tr.error_deg.push(row[ce]);
        tr.voltage.push(row[cv]);
        tr.saturated.push(row[cs]);
        if !sim.step().unwrap() {
            break;
        }
    }
    tr
}

/// First time after which |error| stays within `tol` degrees.
fn settling_time(tr: &Trace, tol: f64) -> f64 {
    let last_out = tr.error_deg.iter().rposition(|e| e.abs() > tol).expect("starts outside");
    tr.time[last_out + 1]
}

#[test]
fn ninety_degree_error_settles_within_1_81_deg_in_under_120_s_without_overshoot() {
    let tr = run(0.01, Algorithm::GaussSeidel);
    assert_eq!(tr.error_deg[0], 90.0);
    let ts = settling_time(&tr, 1.81);
    println!(
        "settling time to 1.81 deg: {ts:.2} s; min error {:.3e} deg",
        tr.error_deg.iter().cloned().fold(f64::MAX, f64::min)
    );
    assert!(ts < 120.0, "settling time {ts}");
    // The error starts at +90°: an overshoot would make it negative.
    assert!(tr.error_deg.iter().all(|&e| e > -1.81), "overshoot past 1.81 deg");
    // While saturated the command sits at the 48 V limit.
    let sat: Vec<_> = tr.saturated.iter().zip(&tr.voltage).filter(|(s, _)| **s == 1.0).collect();
    assert!(sat.len() > 5000, "saturated for {} samples", sat.len());
    assert!(sat.iter().all(|(_, v)| **v == 48.0));
    // and the unsaturated tail has |v| < 48
    assert!(tr.voltage.last().unwrap().abs() < 48.0);
}

#[test]
fn settling_time_agrees_within_1_s_at_steps_of_0_01_and_0_1_s() {
    let a = settling_time(&run(0.01, Algorithm::GaussSeidel), 1.81);
    let b = settling_time(&run(0.1, Algorithm::GaussSeidel), 1.81);
    println!("settling time: {a:.2} s at h = 0.01 s, {b:.2} s at h = 0.1 s");
    assert!((a - b).abs() < 1.0, "{a} vs {b}");
}

#[test]
fn jacobi_also_settles_and_stays_close_to_gauss_seidel() {
    let gs = settling_time(&run(0.01, Algorithm::GaussSeidel), 1.81);
    let j = settling_time(&run(0.01, Algorithm::Jacobi), 1.81);
    println!("settling time: Gauss-Seidel {gs:.2} s, Jacobi {j:.2} s");
    // Jacobi adds one step of delay in the loop.
    assert!((gs - j).abs() < 0.1, "{gs} vs {j}");
}

#[test]
fn gauss_seidel_runs_the_controller_before_the_drive() {
    // The drive's outputs have no direct feedthrough, so the controller (declared first) uses
    // the drive's angle at the start of the step: no delay in the loop.
    let opts = RunOptions { fmu_dir: fmu_dir(), ..Default::default() };
    let sim = Simulation::load(&example("elevation-step.ssd"), &opts).unwrap();
    assert_eq!(sim.gauss_seidel_order(), ["Controller", "ElevationDrive"]);
}

/// Standalone drive, voltage changing on a 0.1 s grid: steps of 0.01 s and 0.1 s give the same
/// states to 1e-9 relative (the drive is exact between communication points).
#[test]
fn drive_fmu_is_exact_between_communication_points() {
    let fmu = Fmu::load(&fmu_dir().join("ElevationDrive.fmu")).unwrap();
    let vr = |n: &str| fmu.description.variable(n).unwrap().value_reference;
    let (v_in, ang, rate, cur) = (vr("voltage"), vr("angle"), vr("rate"), vr("current"));
    let run = |h: f64| -> Vec<[f64; 3]> {
        let mut inst = Instance::new(fmu.clone(), "drive", false).unwrap();
        inst.setup_experiment(0.0, None).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.exit_initialization_mode().unwrap();
        let per = (0.1 / h).round() as usize;
        let mut out = Vec::new();
        for k in 0..300 {
            let v = 48.0 * (0.37 * k as f64).sin();
            inst.set_real(&[v_in], &[v]).unwrap();
            for j in 0..per {
                let t = (k * per + j) as f64 * h;
                inst.do_step(t, h).unwrap();
            }
            let mut x = [0.0; 3];
            inst.get_real(&[ang, rate, cur], &mut x).unwrap();
            out.push(x);
        }
        out
    };
    let fine = run(0.01);
    let coarse = run(0.1);
    let mut worst: f64 = 0.0;
    for (a, b) in fine.iter().zip(&coarse) {
        for i in 0..3 {
            let scale = a[i].abs().max(b[i].abs()).max(1e-300);
            worst = worst.max((a[i] - b[i]).abs() / scale);
        }
    }
    println!("largest relative difference between h = 0.01 s and h = 0.1 s: {worst:.3e}");
    assert!(worst < 1e-9, "{worst}");
}

/// Saving the whole system state and restoring it reproduces the following steps bit for bit.
#[test]
fn restored_system_state_reproduces_the_run_bit_for_bit() {
    let opts = RunOptions { step: 0.05, stop: Some(60.0), fmu_dir: fmu_dir(), ..Default::default() };
    let mut sim = Simulation::load(&example("elevation-step.ssd"), &opts).unwrap();
    sim.initialize().unwrap();
    for _ in 0..200 {
        sim.step().unwrap();
    }
    let token = sim.save_state().unwrap();
    let mut row = Vec::new();
    let mut first = Vec::new();
    for _ in 0..300 {
        sim.step().unwrap();
        sim.record(&mut row).unwrap();
        first.push(row.iter().map(|x| x.to_bits()).collect::<Vec<_>>());
    }
    sim.restore_state(token).unwrap();
    for (k, expect) in first.iter().enumerate() {
        sim.step().unwrap();
        sim.record(&mut row).unwrap();
        let got: Vec<_> = row.iter().map(|x| x.to_bits()).collect();
        assert_eq!(&got, expect, "row {k} after restore differs");
    }
}

/// Bad input through the master: a rejected parameter names the FMU, the call and the variable.
#[test]
fn rejected_parameter_is_reported_with_fmu_call_and_variable() {
    let opts =
        RunOptions { fmu_dir: fmu_dir(), sets: vec!["ElevationDrive.gear_ratio=-5".into()], ..Default::default() };
    let err = match Simulation::load(&example("elevation-step.ssd"), &opts) {
        Ok(_) => panic!("a negative gear ratio must be rejected"),
        Err(e) => format!("{e:#}"),
    };
    println!("{err}");
    for needle in ["ElevationDrive", "fmi2SetReal", "gear_ratio", "-5", "min"] {
        assert!(err.contains(needle), "`{needle}` missing from: {err}");
    }
}
