//! Master features: multirate communication steps, parallel Jacobi, run summaries.

use aerostat_master::algorithm::CoupledComponents;
use aerostat_master::observer::{Row, Value};
use aerostat_master::{run_with_summary, Algorithm, LoadSystem, RunOptions, Simulation};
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
    let bits =
        |r: &Vec<Vec<f64>>| r.iter().map(|x| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>()).collect::<Vec<_>>();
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

/// An observer defined outside the master crate: keeps every row it is given.
struct Rows {
    rows: std::sync::Arc<std::sync::Mutex<Vec<Vec<f64>>>>,
    columns: std::sync::Arc<std::sync::Mutex<Vec<String>>>,
}

impl aerostat_master::Observer for Rows {
    fn initialized(&mut self, columns: &[String], time: f64, values: &[f64]) -> anyhow::Result<()> {
        *self.columns.lock().unwrap() = columns.to_vec();
        self.step_complete(0, time, values)
    }
    fn step_complete(&mut self, _step: u64, time: f64, values: &[f64]) -> anyhow::Result<()> {
        let mut row = vec![time];
        row.extend_from_slice(values);
        self.rows.lock().unwrap().push(row);
        Ok(())
    }
}

/// A coupling algorithm defined outside the master crate, through the public system API only:
/// Gauss-Seidel, written again.
struct MyGaussSeidel {
    order: Vec<usize>,
    macro_steps: u64,
}

impl aerostat_master::algorithm::CouplingAlgorithm for MyGaussSeidel {
    fn prepare(&mut self, system: &dyn CoupledComponents) -> anyhow::Result<()> {
        self.order = system.gauss_seidel_order().to_vec();
        Ok(())
    }
    fn step(
        &mut self,
        system: &mut dyn CoupledComponents,
        k: u64,
        _active: &[usize],
    ) -> Result<bool, aerostat_master::fmu::FmuError> {
        self.macro_steps += 1;
        for &ci in &self.order {
            if system.is_active(ci, k) {
                system.transfer_inputs(ci)?;
                if !system.step_component(ci, k)? {
                    return Ok(false);
                }
                system.fetch_outputs(ci)?;
            }
        }
        Ok(true)
    }
}

/// A coupling algorithm defined outside the master crate that steps on threads: Jacobi with
/// every active component stepped through the system's parallel stepping.
struct MyParallelJacobi {
    threads: usize,
}

impl aerostat_master::algorithm::CouplingAlgorithm for MyParallelJacobi {
    fn step(
        &mut self,
        system: &mut dyn CoupledComponents,
        k: u64,
        active: &[usize],
    ) -> Result<bool, aerostat_master::fmu::FmuError> {
        for &ci in active {
            system.transfer_inputs(ci)?;
        }
        if !system.step_parallel(active, k, self.threads)? {
            return Ok(false);
        }
        for &ci in active {
            system.fetch_outputs(ci)?;
        }
        Ok(true)
    }
}

fn observed(o: &RunOptions, custom: bool) -> (Vec<String>, Vec<Vec<f64>>) {
    observed_with(o, custom.then(|| Box::new(MyGaussSeidel { order: vec![], macro_steps: 0 }) as _))
}

fn observed_with(
    o: &RunOptions,
    algorithm: Option<Box<dyn aerostat_master::algorithm::CouplingAlgorithm>>,
) -> (Vec<String>, Vec<Vec<f64>>) {
    let loaded = aerostat_master::LoadedSystem::load(&example("elevation-step.ssd"), o).unwrap();
    let mut exec = loaded.instantiate(o).unwrap();
    if let Some(a) = algorithm {
        exec.set_algorithm(a);
    }
    let rows = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let columns = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    exec.add_observer(Box::new(Rows { rows: rows.clone(), columns: columns.clone() }));
    let end = exec.run().unwrap();
    assert_eq!(end.time, 120.0);
    assert!(end.early_end.is_none());
    let c = columns.lock().unwrap().clone();
    let r = rows.lock().unwrap().clone();
    (c, r)
}

#[test]
fn observer_and_algorithm_from_outside_the_crate_reproduce_gauss_seidel_bit_for_bit() {
    let o = opts(0.02);
    let (cols, builtin) = observed(&o, false);
    let (cols2, custom) = observed(&o, true);
    assert_eq!(cols, cols2);
    // One row after initialization and one per macro step.
    assert_eq!(builtin.len(), 6001);
    let bits =
        |r: &Vec<Vec<f64>>| r.iter().map(|x| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>()).collect::<Vec<_>>();
    assert_eq!(bits(&builtin), bits(&custom));
    // ... and the rows are the facade's rows.
    assert_eq!(bits(&builtin), bits(&trajectory(&o)));
    // The run itself: the 90° elevation error (thesis Fig 4.18) is corrected within 1.81°.
    let e = 1 + cols.iter().position(|c| c == "Controller.elevation_error_deg").unwrap();
    assert_eq!(custom[0][e], 90.0);
    assert!(custom.last().unwrap()[e].abs() < 1.81, "{}", custom.last().unwrap()[e]);
}

#[test]
fn parallel_stepping_from_outside_the_crate_reproduces_sequential_jacobi_bit_for_bit() {
    let o = RunOptions { algorithm: Algorithm::Jacobi, ..opts(0.02) };
    let (cols, sequential) = observed_with(&o, None);
    let (cols2, parallel) = observed_with(&o, Some(Box::new(MyParallelJacobi { threads: 2 })));
    assert_eq!(cols, cols2);
    assert_eq!(sequential.len(), 6001);
    let bits =
        |r: &Vec<Vec<f64>>| r.iter().map(|x| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>()).collect::<Vec<_>>();
    assert_eq!(bits(&sequential), bits(&parallel));
    // Jacobi is not Gauss-Seidel: the controller sees the drive's angle one step late.
    let (_, gauss_seidel) = observed(&opts(0.02), false);
    assert_ne!(bits(&sequential), bits(&gauss_seidel));
}

/// Per row, each column's typed value and its f64 value.
type TypedLog = std::sync::Arc<std::sync::Mutex<Vec<Vec<(Value, f64)>>>>;

/// An observer defined outside the master crate that reads the typed values.
struct TypedRows {
    rows: TypedLog,
}

impl aerostat_master::Observer for TypedRows {
    fn initialized_row(&mut self, row: &Row<'_>) -> anyhow::Result<()> {
        self.step_row(0, row)
    }
    fn step_row(&mut self, _step: u64, row: &Row<'_>) -> anyhow::Result<()> {
        let typed = (0..row.columns.len()).map(|i| (row.value(i).unwrap(), row.values[i])).collect();
        self.rows.lock().unwrap().push(typed);
        Ok(())
    }
}

#[test]
fn observers_read_booleans_as_booleans_and_the_same_values_as_the_f64_columns() {
    let o = opts(0.02);
    let loaded = aerostat_master::LoadedSystem::load(&example("elevation-step.ssd"), &o).unwrap();
    let mut exec = loaded.instantiate(&o).unwrap();
    let rows = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    exec.add_observer(Box::new(TypedRows { rows: rows.clone() }));
    exec.run().unwrap();
    let columns = exec.columns().to_vec();
    let rows = rows.lock().unwrap().clone();
    assert_eq!(rows.len(), 6001);
    let sat = columns.iter().position(|c| c == "Controller.elevation_saturated").unwrap();
    let angle = columns.iter().position(|c| c == "ElevationDrive.angle").unwrap();
    for row in &rows {
        assert!(matches!(row[sat].0, Value::Boolean(_)), "{:?}", row[sat]);
        assert!(matches!(row[angle].0, Value::Real(_)), "{:?}", row[angle]);
        for (typed, as_f64) in row {
            let back = match *typed {
                Value::Real(x) => x,
                Value::Integer(n) => n as f64,
                Value::Boolean(b) => b as i32 as f64,
            };
            assert_eq!(back.to_bits(), as_f64.to_bits());
        }
    }
    // The 90° step saturates the voltage at first; the drive is within 1.81° at the end.
    assert_eq!(rows[0][sat].0, Value::Boolean(true));
    assert_eq!(rows.last().unwrap()[sat].0, Value::Boolean(false));
}

#[test]
fn one_loaded_system_instantiated_twice_runs_the_same_case_twice() {
    let o = opts(0.05);
    let loaded = aerostat_master::LoadedSystem::load(&example("elevation-step.ssd"), &o).unwrap();
    let run = |sets: Vec<String>| {
        let mut exec = loaded.instantiate(&RunOptions { sets, ..o.clone() }).unwrap();
        let rec = aerostat_master::observer::TimeSeriesRecorder::columns(&["ElevationDrive.angle"], 20);
        let series = rec.series();
        exec.add_observer(Box::new(rec));
        exec.run().unwrap();
        let s = series.lock().unwrap().clone();
        s
    };
    let a = run(vec![]);
    let b = run(vec![]);
    assert_eq!(a, b);
    // every 20 steps of 0.05 s = 1 s: 0, 1, ..., 120 s
    assert_eq!(a.times.len(), 121);
    assert_eq!(a.times[7], 7.0);
    // A different case on the same loaded system: a halved voltage limit slows the slew.
    let c = run(vec!["Controller.elevation_voltage_limit=24".into()]);
    let angle = |s: &aerostat_master::observer::TimeSeries, i: usize| s.column("ElevationDrive.angle").unwrap()[i];
    assert!((angle(&c, 10) - angle(&c, 0)).abs() < (angle(&a, 10) - angle(&a, 0)).abs());
}
