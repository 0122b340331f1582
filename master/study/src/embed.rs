//! Entry points for embedding the master in another program (the Python package `aerostat`,
//! crate `aerostat-py`): a run recorded in memory with the CLI's rows, the units of its columns,
//! and a study file given as data instead of a path.
//!
//! A recorded run sees exactly the rows `aerostat run --output` writes (same observers'
//! interval, same values), so the two compare bit for bit.

use crate::case::{CaseOutcome, CaseRunner};
use crate::{Case, Executor, StudySpec};
use anyhow::{Context, Result};
use cosim_core::observer::Observer;
use cosim_core::system::{LoadedSystem, RunOptions};
use cosim_ssp::simulation::output_every;
use cosim_ssp::LoadSystem;
use std::collections::VecDeque;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc, Mutex};

/// Rows of a run as the CLI's CSV has them: `rows` is row-major, each row `time` then one value
/// per column of `columns`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RecordedRun {
    /// `Component.variable` of every output, in the CSV's column order (without `time`).
    pub columns: Vec<String>,
    /// Unit of each column (empty when the model gives none).
    pub units: Vec<String>,
    /// `rows.len() == n_rows * (1 + columns.len())`.
    pub rows: Vec<f64>,
    /// Why the run ended before its stop time, if a component ended it (FMI 2 `fmi2Terminated`).
    pub early_end: Option<String>,
    /// Start, last time reached, base step and macro steps done.
    pub start: f64,
    pub end: f64,
    pub step: f64,
    pub steps: u64,
}

impl RecordedRun {
    /// Number of rows.
    pub fn n_rows(&self) -> usize {
        self.rows.len() / (1 + self.columns.len())
    }
}

/// Keeps every row it is given, as [`cosim_core::observer::CsvWriter`] writes them.
struct RowRecorder {
    every: u64,
    columns: Arc<Mutex<Vec<String>>>,
    rows: Arc<Mutex<Vec<f64>>>,
}

impl RowRecorder {
    fn push(&mut self, time: f64, values: &[f64]) -> Result<()> {
        let mut rows = self.rows.lock().map_err(|_| anyhow::anyhow!("recorded rows poisoned"))?;
        rows.push(time);
        rows.extend_from_slice(values);
        Ok(())
    }
}

impl Observer for RowRecorder {
    fn initialized(&mut self, columns: &[String], time: f64, values: &[f64]) -> Result<()> {
        *self.columns.lock().map_err(|_| anyhow::anyhow!("recorded columns poisoned"))? = columns.to_vec();
        self.push(time, values)
    }
    fn step_complete(&mut self, _step: u64, time: f64, values: &[f64]) -> Result<()> {
        self.push(time, values)
    }
    fn interval(&self) -> u64 {
        self.every
    }
}

/// Calls `report(steps done, total steps, time)` about `calls` times a run (and after the last
/// step); an error from it stops the run (e.g. an interrupt from the embedding program).
pub struct ProgressCallback<F: FnMut(u64, u64, f64) -> Result<()> + Send> {
    report: F,
    total: u64,
    every: u64,
}

impl<F: FnMut(u64, u64, f64) -> Result<()> + Send> ProgressCallback<F> {
    pub fn new(total_steps: u64, calls: u64, report: F) -> Self {
        ProgressCallback { report, total: total_steps, every: (total_steps / calls.max(1)).max(1) }
    }
}

impl<F: FnMut(u64, u64, f64) -> Result<()> + Send> Observer for ProgressCallback<F> {
    fn initialized(&mut self, _columns: &[String], time: f64, _values: &[f64]) -> Result<()> {
        (self.report)(0, self.total, time)
    }
    fn step_complete(&mut self, step: u64, time: f64, _values: &[f64]) -> Result<()> {
        (self.report)(step, self.total, time)
    }
    fn interval(&self) -> u64 {
        self.every
    }
}

/// The unit of every output column of `execution` (`Component.variable`), from the FMUs'
/// models ([`cosim_core::component::Model::unit`]; for an FMU its variable's `unit`, else its
/// declared type's unit in this project's unit table), else empty.
pub fn column_units(loaded: &LoadedSystem, columns: &[String]) -> Vec<String> {
    columns
        .iter()
        .map(|col| {
            let Some((comp, var)) = col.split_once('.') else { return String::new() };
            let Some(ci) = loaded.component_index(comp) else { return String::new() };
            let model = loaded.structure.components[ci].model;
            loaded.models[model].unit(var).unwrap_or_default()
        })
        .collect()
}

/// A progress report `(steps done, total steps, time)`; an error stops the run.
pub type ProgressFn = Box<dyn FnMut(u64, u64, f64) -> Result<()> + Send>;

/// Runs the system at `path` with `opts`, recording the rows `aerostat run` would write to its
/// CSV (every `output_every(opts)` macro steps, and the last). `progress`, if given, is called
/// about 500 times a run and may stop it by returning an error; the error is returned as is
/// (its message or downcast tells the caller why).
pub fn run_recorded(path: &Path, opts: &RunOptions, progress: Option<ProgressFn>) -> Result<RecordedRun> {
    let loaded = LoadedSystem::load(path, opts)?;
    let mut execution = loaded.instantiate(opts)?;
    let recorder = RowRecorder { every: output_every(opts), columns: Arc::default(), rows: Arc::default() };
    let (columns, rows) = (recorder.columns.clone(), recorder.rows.clone());
    execution.add_observer(Box::new(recorder));
    if let Some(report) = progress {
        let total = execution.total_steps();
        execution.add_observer(Box::new(ProgressCallback::new(total, 500, report)));
    }
    let end = execution.run().with_context(|| path.display().to_string())?;
    execution.take_observers();
    let columns = std::mem::take(&mut *columns.lock().map_err(|_| anyhow::anyhow!("recorded columns poisoned"))?);
    let rows = std::mem::take(&mut *rows.lock().map_err(|_| anyhow::anyhow!("recorded rows poisoned"))?);
    Ok(RecordedRun {
        units: column_units(&loaded, &columns),
        columns,
        rows,
        early_end: end.early_end.map(|e| e.to_string()),
        start: execution.start(),
        end: end.time,
        step: execution.step_size(),
        steps: end.steps,
    })
}

/// A study given as JSON text (the study file's TOML as a JSON object, e.g. a Python dict),
/// its relative paths resolved against `base_dir`; `name` defaults to `default_name`. The text is
/// converted to TOML first, so it is read by exactly the rules of a study file; the TOML is what
/// the results folder keeps as `study.toml`.
pub fn study_from_json(json: &str, base_dir: &Path, default_name: &str) -> Result<StudySpec> {
    let value: toml::Value = serde_json::from_str(json).context("the study is not a JSON object of TOML values")?;
    if !value.is_table() {
        anyhow::bail!("the study must be a table (a dict of the study file's keys), not {}", value.type_str());
    }
    let text = toml::to_string(&value).context("the study cannot be written as TOML")?;
    let mut spec = StudySpec::from_str(&text, base_dir)?;
    if spec.name.is_empty() {
        spec.name = default_name.to_string();
    }
    Ok(spec)
}

/// Threads on this machine, like [`crate::Embedded`], that take cases from a shared queue
/// and call `on_case(done, total)` as each finishes; when `on_case` fails (e.g. an interrupt from
/// the embedding program) no new case starts, the running ones finish and are recorded, and the
/// error is returned.
pub struct Interruptible<F: FnMut(usize, usize) -> Result<()>> {
    spec: StudySpec,
    jobs: usize,
    timeseries_dir: Option<std::path::PathBuf>,
    on_case: F,
}

impl<F: FnMut(usize, usize) -> Result<()>> Interruptible<F> {
    pub fn new(spec: &StudySpec, jobs: usize, timeseries_dir: Option<std::path::PathBuf>, on_case: F) -> Self {
        Interruptible { spec: spec.clone(), jobs: jobs.max(1), timeseries_dir, on_case }
    }
}

impl<F: FnMut(usize, usize) -> Result<()>> Executor for Interruptible<F> {
    fn name(&self) -> String {
        // The same executor as the CLI's `--jobs N`: one CaseRunner per thread.
        format!("embedded ({} thread{})", self.jobs, if self.jobs == 1 { "" } else { "s" })
    }
    fn run(&mut self, cases: Vec<Case>, done: &mut dyn FnMut(Case, CaseOutcome) -> Result<()>) -> Result<()> {
        let total = cases.len();
        let queue = Arc::new(Mutex::new(VecDeque::from(cases)));
        let stop = Arc::new(AtomicBool::new(false));
        let (tx, rx) = mpsc::channel::<(Case, CaseOutcome)>();
        let mut runners = Vec::new();
        for _ in 0..self.jobs.min(total.max(1)) {
            let mut runner = CaseRunner::new(&self.spec)?;
            runner.timeseries_dir = self.timeseries_dir.clone();
            runners.push(runner);
        }
        std::thread::scope(|scope| -> Result<()> {
            for mut runner in runners {
                let (queue, stop, tx) = (queue.clone(), stop.clone(), tx.clone());
                scope.spawn(move || {
                    while !stop.load(Ordering::SeqCst) {
                        let next = queue.lock().ok().and_then(|mut q| q.pop_front());
                        let Some(case) = next else { break };
                        let outcome = runner.run(&case);
                        if tx.send((case, outcome)).is_err() {
                            break;
                        }
                    }
                });
            }
            drop(tx);
            let mut finished = 0;
            let mut failure = None;
            // Every case a thread finished is recorded, also after an interrupt.
            for (case, outcome) in rx {
                finished += 1;
                if let Err(e) = done(case, outcome) {
                    stop.store(true, Ordering::SeqCst);
                    failure.get_or_insert(e);
                    continue;
                }
                if failure.is_none() {
                    if let Err(e) = (self.on_case)(finished, total) {
                        stop.store(true, Ordering::SeqCst);
                        failure = Some(e);
                    }
                }
            }
            failure.map_or(Ok(()), Err)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_study_as_json_reads_as_its_toml_file() {
        let toml_text = r#"
name = "sweep"
[system]
path = "x.ssd"
stop = 10.0
step = 0.5
[[factor]]
name = "g"
set = "C.gain"
values = [1, 2.5]
[metrics]
peak = { expr = "max(C.y)", unit = "m" }
last = { expr = "final(C.y)" }
"#;
        let from_toml = StudySpec::from_str(toml_text, Path::new("/base")).unwrap();
        let json = r#"{"name": "sweep", "system": {"path": "x.ssd", "stop": 10.0, "step": 0.5},
            "factor": [{"name": "g", "set": "C.gain", "values": [1, 2.5]}],
            "metrics": {"peak": {"expr": "max(C.y)", "unit": "m"}, "last": {"expr": "final(C.y)"}}}"#;
        let from_json = study_from_json(json, Path::new("/base"), "unused").unwrap();
        assert_eq!(from_json.name, "sweep");
        assert_eq!(from_json.metric_names(), ["peak", "last"], "metric order is the dict's");
        assert_eq!(from_json.system_path(), from_toml.system_path());
        assert_eq!(from_json.factors.len(), 1);
        assert_eq!(from_json.factors[0].values, from_toml.factors[0].values);
        assert_eq!(from_json.system.step, 0.5);
    }

    #[test]
    fn a_study_that_is_not_a_table_is_refused_by_name() {
        let e = study_from_json("[1, 2]", Path::new("."), "s").unwrap_err();
        assert!(format!("{e:#}").contains("must be a table"), "{e:#}");
        let e = study_from_json(r#"{"system": {"path": "x.ssd", "step": -1.0}}"#, Path::new("."), "s").unwrap_err();
        assert!(format!("{e:#}").contains("system.step"), "{e:#}");
    }
}
