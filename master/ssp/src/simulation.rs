//! [`Simulation`]: the step-by-step facade over a [`LoadedSystem`] and its [`Execution`] that
//! tests and tools drive directly, and [`run`] / [`run_with_summary`], the CLI's runs.

use crate::LoadSystem;
use anyhow::{Context, Result};
use cosim_core::execution::{Execution, StateToken};
use cosim_core::observer::{CsvWriter, ProgressBar, Summary, SummaryObserver};
use cosim_core::system::{Algorithm, LoadedSystem, RunOptions};
use std::path::Path;

/// A loaded, instantiated system driven step by step. `time`, `start`, `stop`, `step` and
/// `columns` mirror the execution (read them, don't write them).
pub struct Simulation {
    pub loaded: LoadedSystem,
    pub execution: Execution,
    /// Column names `Component.variable`, in recording order (`row[1..]` of [`Self::record`]).
    pub columns: Vec<String>,
    pub time: f64,
    pub start: f64,
    pub stop: f64,
    /// Base communication step.
    pub step: f64,
    pub algorithm: Algorithm,
}

impl Simulation {
    /// Loads the system at `path` (`.ssd` or `.ssp`), instantiates every component and applies
    /// parameters. The system is then in the Instantiated state; call [`Self::initialize`].
    pub fn load(path: &Path, opts: &RunOptions) -> Result<Simulation> {
        let loaded = LoadedSystem::load(path, opts)?;
        let execution = loaded.instantiate(opts)?;
        Ok(Simulation::new(loaded, execution, opts.algorithm))
    }

    fn new(loaded: LoadedSystem, execution: Execution, algorithm: Algorithm) -> Simulation {
        Simulation {
            columns: execution.columns().to_vec(),
            time: execution.time(),
            start: execution.start(),
            stop: execution.stop(),
            step: execution.step_size(),
            algorithm,
            loaded,
            execution,
        }
    }

    /// Component names in the Gauss-Seidel order.
    pub fn gauss_seidel_order(&self) -> Vec<&str> {
        let sys = self.execution.system();
        sys.gauss_seidel_order().iter().map(|&i| sys.name(i)).collect()
    }

    /// Number of components.
    pub fn component_count(&self) -> usize {
        self.execution.system().len()
    }

    /// Sets `Component.variable` to `value` (parsed by the variable's type).
    pub fn assign(&mut self, key: &str, value: &str) -> Result<()> {
        self.execution.assign(&self.loaded, key, value)
    }

    pub fn initialize(&mut self) -> Result<()> {
        self.execution.initialize()?;
        self.time = self.execution.time();
        Ok(())
    }

    /// Number of macro steps from start to stop (the last may be shorter).
    pub fn total_steps(&self) -> u64 {
        self.execution.total_steps()
    }

    /// One macro step; returns false when the stop time is reached (or a component ended the
    /// run early).
    pub fn step(&mut self) -> Result<bool> {
        let r = self.execution.step();
        self.time = self.execution.time();
        r
    }

    /// Current values of all recorded outputs, `row[0]` being the time.
    pub fn record(&mut self, row: &mut Vec<f64>) -> Result<()> {
        Ok(self.execution.record(row)?)
    }

    /// Saves every component's FMU state; returns a token for [`Self::restore_state`].
    pub fn save_state(&mut self) -> Result<StateToken> {
        self.execution.save_state()
    }

    pub fn restore_state(&mut self, token: StateToken) -> Result<()> {
        self.execution.restore_state(token)?;
        self.time = self.execution.time();
        Ok(())
    }

    pub fn terminate(&mut self) -> Result<()> {
        self.execution.terminate()
    }
}

/// Runs a system to its stop time, writing CSV rows to `out` (if any) as it goes. On error the
/// rows written so far are flushed and the error names the FMU, call and time.
pub fn run(path: &Path, opts: &RunOptions, out: Option<&Path>, progress: bool) -> Result<Simulation> {
    run_with_summary(path, opts, out, progress).map(|(sim, _)| sim)
}

/// Rows every how many macro steps for `--output-interval`.
pub fn output_every(opts: &RunOptions) -> u64 {
    match opts.output_interval {
        Some(dt) if dt > 0.0 => ((dt / opts.step).round() as u64).max(1),
        _ => 1,
    }
}

/// [`run`], also returning the statistics of every output over the recorded rows.
pub fn run_with_summary(
    path: &Path,
    opts: &RunOptions,
    out: Option<&Path>,
    progress: bool,
) -> Result<(Simulation, Summary)> {
    let loaded = LoadedSystem::load(path, opts)?;
    let mut execution = loaded.instantiate(opts)?;
    let every = output_every(opts);
    if let Some(p) = out {
        if let Some(dir) = p.parent() {
            if !dir.as_os_str().is_empty() && !dir.is_dir() {
                anyhow::bail!("the output folder {} does not exist (create it first)", dir.display());
            }
        }
        execution.add_observer(Box::new(CsvWriter::create(p, every)?));
    }
    let summary = SummaryObserver::new(every);
    let stats = summary.summary();
    execution.add_observer(Box::new(summary));
    if progress {
        execution.add_observer(Box::new(ProgressBar::new(execution.total_steps())));
    }
    execution.run().with_context(|| path.display().to_string())?;
    execution.take_observers();
    let summary = stats.lock().map(|s| s.clone()).unwrap_or_default();
    Ok((Simulation::new(loaded, execution, opts.algorithm), summary))
}

/// Per-component step counts and times of a profiled run, as a table.
pub fn profile_table(e: &Execution) -> String {
    let rows = e.profile();
    let total: u128 = rows.iter().map(|r| r.2).sum::<u128>().max(1);
    let mut out =
        String::from("| component | steps | step time (s) | per step (µs) | share |\n|---|---|---|---|---|\n");
    for (name, steps, ns) in rows {
        out.push_str(&format!(
            "| {name} | {steps} | {:.3} | {:.2} | {:.1} % |\n",
            ns as f64 * 1e-9,
            if steps > 0 { ns as f64 / steps as f64 * 1e-3 } else { 0.0 },
            100.0 * ns as f64 / total as f64
        ));
    }
    out
}
