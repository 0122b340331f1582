//! Runs one case of a study: the system is loaded once per [`CaseRunner`] (FMUs unpacked and
//! bound once) and instantiated afresh for every case, with the metrics (and optional time
//! series) as observers of the execution; the only file that knows how a case is executed.

use super::cases::{case_sets, Case};
use super::metrics::{MetricObserver, MetricSet};
use super::observer::Observer;
use super::scenario;
use super::spec::StudySpec;
use anyhow::{anyhow, Context, Result};
use cosim_core::scenario::Event;
use cosim_core::{Algorithm, LoadedSystem, RunOptions};
use cosim_ssp::LoadSystem;
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

/// What a case gave.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseOutcome {
    pub metrics: Vec<f64>,
    /// `None` when the case succeeded, else the error message.
    pub error: Option<String>,
    pub wall_s: f64,
    /// Wall time split: loading + instantiation, initialization, stepping (s).
    pub load_s: f64,
    pub init_s: f64,
    pub step_s: f64,
}

/// Writes chosen columns every so many steps to a CSV file.
pub struct TimeseriesObserver {
    names: Vec<String>,
    idx: Vec<usize>,
    every: u64,
    out: std::io::BufWriter<std::fs::File>,
    path: PathBuf,
}

impl TimeseriesObserver {
    pub fn create(path: PathBuf, names: Vec<String>, every: u64) -> Result<Self> {
        if let Some(d) = path.parent() {
            std::fs::create_dir_all(d)?;
        }
        let f = std::fs::File::create(&path).with_context(|| format!("creating {}", path.display()))?;
        Ok(TimeseriesObserver { names, idx: Vec::new(), every: every.max(1), out: std::io::BufWriter::new(f), path })
    }
    fn row(&mut self, time: f64, values: &[f64]) -> Result<()> {
        write!(self.out, "{time:?}")?;
        for &i in &self.idx {
            write!(self.out, ",{:?}", values[i])?;
        }
        writeln!(self.out)?;
        Ok(())
    }
}

impl Observer for TimeseriesObserver {
    fn initialized(&mut self, columns: &[String], time: f64, values: &[f64]) -> Result<()> {
        self.idx = self
            .names
            .iter()
            .map(|n| {
                columns
                    .iter()
                    .position(|c| c == n)
                    .ok_or_else(|| anyhow!("timeseries: `{n}` is not an output of the system"))
            })
            .collect::<Result<_>>()?;
        writeln!(self.out, "time,{}", self.names.join(","))?;
        self.row(time, values)
    }
    fn step_complete(&mut self, _step: u64, time: f64, values: &[f64]) -> Result<()> {
        self.row(time, values)
    }
    fn finished(&mut self, _time: f64) -> Result<()> {
        self.out.flush().with_context(|| format!("writing {}", self.path.display()))
    }
    fn interval(&self) -> u64 {
        self.every
    }
}

/// Runs cases of one study; one per worker thread or process.
pub struct CaseRunner {
    pub spec: StudySpec,
    base: RunOptions,
    system: PathBuf,
    /// Folder for per-case time series (if the study asks for them).
    pub timeseries_dir: Option<PathBuf>,
    /// The system, loaded at the first case and kept.
    loaded: Option<LoadedSystem>,
}

fn steps_every(interval: Option<f64>, step: f64) -> u64 {
    match interval {
        Some(dt) if dt > 0.0 => ((dt / step).round() as u64).max(1),
        _ => 1,
    }
}

impl CaseRunner {
    pub fn new(spec: &StudySpec) -> Result<CaseRunner> {
        let s = &spec.system;
        let algorithm: Algorithm = s.algorithm.parse().map_err(|e: String| anyhow!("system.algorithm: {e}"))?;
        let base = RunOptions {
            start: s.start,
            stop: s.stop,
            step: s.step,
            algorithm,
            fmu_dir: spec.fmu_dir(),
            component_steps: s.component_steps.iter().map(|(k, v)| (k.clone(), *v)).collect(),
            events: study_events(spec)?,
            ..Default::default()
        };
        Ok(CaseRunner { spec: spec.clone(), base, system: spec.system_path(), timeseries_dir: None, loaded: None })
    }

    /// Runs `case`; never fails: errors and panics become the outcome's error.
    pub fn run(&mut self, case: &Case) -> CaseOutcome {
        let t0 = Instant::now();
        let mut split = [0.0; 3];
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| self.run_inner(case, &mut split)));
        let (metrics, error) = match r {
            Ok(Ok(m)) => (m, None),
            Ok(Err(e)) => (vec![f64::NAN; self.spec.metrics.len()], Some(format!("{e:#}"))),
            Err(p) => {
                let msg =
                    p.downcast_ref::<String>().cloned().or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()));
                (vec![f64::NAN; self.spec.metrics.len()], Some(format!("panic: {}", msg.unwrap_or_default())))
            }
        };
        CaseOutcome {
            metrics,
            error,
            wall_s: t0.elapsed().as_secs_f64(),
            load_s: split[0],
            init_s: split[1],
            step_s: split[2],
        }
    }

    fn run_inner(&mut self, case: &Case, split: &mut [f64; 3]) -> Result<Vec<f64>> {
        let t0 = Instant::now();
        let spec = &self.spec;
        let mut opts = self.base.clone();
        opts.sets = case_sets(spec, &case.values, case.seed)?;
        let metrics = MetricSet::for_study(spec, &case.values)?;
        let every = steps_every(spec.system.output_interval, opts.step);
        let metric_obs = MetricObserver::new(metrics, every, spec.timeout);
        let mut ts_obs = match (&spec.timeseries, &self.timeseries_dir) {
            (Some(ts), Some(dir)) => Some(TimeseriesObserver::create(
                dir.join(format!("case-{:06}.csv", case.id)),
                ts.variables.clone(),
                ts.interval.map(|i| steps_every(Some(i), opts.step)).unwrap_or(every),
            )?),
            _ => None,
        };
        if self.loaded.is_none() {
            let l = LoadedSystem::load(&self.system, &opts)
                .with_context(|| format!("loading {}", self.system.display()))?;
            self.loaded = Some(l);
            split[0] = t0.elapsed().as_secs_f64();
        }
        let t1 = Instant::now();
        let loaded = self.loaded.as_ref().expect("loaded");
        let mut exec = loaded.instantiate(&opts)?;
        let result = metric_obs.result.clone();
        exec.add_observer(Box::new(metric_obs));
        if let Some(o) = ts_obs.take() {
            exec.add_observer(Box::new(o));
        }
        exec.initialize().with_context(|| format!("initialization at t = {} s", exec.time()))?;
        split[1] = t1.elapsed().as_secs_f64();
        let t2 = Instant::now();
        exec.run()?;
        split[2] = t2.elapsed().as_secs_f64();
        let values = result.lock().map_err(|_| anyhow!("metrics lock poisoned"))?.take();
        values.ok_or_else(|| anyhow!("the run ended without metrics"))
    }
}

/// The events of a study: those of its `scenario` file, then its own `[[event]]` tables.
pub fn study_events(spec: &StudySpec) -> Result<Vec<Event>> {
    let mut out = match &spec.scenario {
        Some(p) => scenario::load(&spec.base_dir.join(p)).context("study key `scenario`")?,
        None => Vec::new(),
    };
    out.extend(scenario::events(&spec.events, &spec.source_path.display().to_string())?);
    Ok(out)
}
