//! Master features: multirate communication steps, parallel Jacobi, run summaries.

use aerostat_master::{run_with_summary, Algorithm, RunOptions, Simulation};
use integration_tests::{example, fmu_dir};

fn trajectory(opts: &RunOptions) -> Vec<Vec<f64>> {
    let mut sim = Simulation::load(&example("elevation-step.ssd"), opts).unwrap();
    sim.initialize().unwrap();
    let mut rows = Vec::new();
    let mut row = Vec::new();
    loop {
        sim.record(&mut row).unwrap();
        rows.push(row.clone());
        if !sim.step().unwrap() {
            break;
        }
    }
    rows
}

fn opts(step: f64) -> RunOptions {
    RunOptions { step, stop: Some(120.0), fmu_dir: fmu_dir(), ..Default::default() }
}

#[test]
fn component_steps_equal_to_the_base_step_change_nothing() {
    let single = trajectory(&opts(0.02));
    let mut o = opts(0.02);
    o.component_steps = vec![("Controller".into(), 0.02), ("ElevationDrive".into(), 0.02)];
    assert_eq!(single, trajectory(&o));
}

#[test]
fn multirate_controller_at_0_1_s_with_drive_at_0_01_s_agrees_with_single_rate() {
    let angle_col = |sim_cols: &[String]| 1 + sim_cols.iter().position(|c| c == "ElevationDrive.angle").unwrap();
    let probe = Simulation::load(&example("elevation-step.ssd"), &opts(0.01)).unwrap();
    let col = angle_col(&probe.columns);
    let single = trajectory(&opts(0.01));
    let mut o = opts(0.01);
    o.component_steps = vec![("Controller".into(), 0.1)];
    let multi = trajectory(&o);
    assert_eq!(single.len(), multi.len());
    // The controller holds its command for 0.1 s: at most a 0.1 s lag at the saturated rate
    // (0.0224 rad/s), i.e. 2.3e-3 rad.
    let worst = single.iter().zip(&multi).map(|(a, b)| (a[col] - b[col]).abs()).fold(0.0, f64::max);
    println!("largest angle difference multirate vs single-rate: {worst:.3e} rad");
    assert!(worst < 2.3e-3, "{worst}");
    assert!((single.last().unwrap()[col] - multi.last().unwrap()[col]).abs() < 1e-6);
}

#[test]
fn components_with_a_step_that_is_not_a_multiple_are_refused() {
    let mut o = opts(0.01);
    o.component_steps = vec![("Controller".into(), 0.015)];
    let err = Simulation::load(&example("elevation-step.ssd"), &o).err().expect("must fail").to_string();
    assert!(err.contains("Controller") && err.contains("multiple"), "{err}");
}

#[test]
fn parallel_jacobi_reproduces_sequential_jacobi_bit_for_bit() {
    let mut seq = opts(0.05);
    seq.algorithm = Algorithm::Jacobi;
    let mut par = seq.clone();
    par.threads = 2;
    // Light FMUs: force the parallel path so that it is exercised.
    par.parallel_threshold_ns = 0.0;
    let a = trajectory(&seq);
    let b = trajectory(&par);
    let bits = |r: &Vec<Vec<f64>>| r.iter().map(|x| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>()).collect::<Vec<_>>();
    assert_eq!(bits(&a), bits(&b));
}

#[test]
fn threads_need_jacobi() {
    let mut o = opts(0.05);
    o.threads = 2;
    assert!(Simulation::load(&example("elevation-step.ssd"), &o).is_err());
}

#[test]
fn summary_reports_extremes_of_the_recorded_rows() {
    let dir = tempfile_dir();
    let csv = dir.join("s.csv");
    let (_, summary) = run_with_summary(&example("elevation-step.ssd"), &opts(0.05), Some(&csv), false).unwrap();
    let i = summary.columns.iter().position(|c| c == "Controller.elevation_error_deg").unwrap();
    let s = &summary.stats[i];
    assert_eq!(s.max, 90.0);
    assert_eq!(s.max_time, 0.0);
    assert_eq!(summary.rows, 2401);
    // the same extremes from the CSV
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "Controller.elevation_error_deg").unwrap();
    let vals: Vec<f64> = lines.map(|l| l.split(',').nth(col).unwrap().parse().unwrap()).collect();
    assert_eq!(vals.iter().cloned().fold(f64::MIN, f64::max), s.max);
    assert_eq!(vals.iter().cloned().fold(f64::MAX, f64::min), s.min);
    assert_eq!(*vals.last().unwrap(), s.last);
    assert!(summary.markdown("t").contains("| Controller.elevation_error_deg |"));
}

fn tempfile_dir() -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("aerostat-test-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}
