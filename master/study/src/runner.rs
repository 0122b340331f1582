//! Runs a study: generates its cases (or drives its search), skips those already done when
//! resuming, hands the rest to an executor (threads on this machine, or a Dask cluster), and
//! appends each finished case to the results table as it arrives.

use super::case::{CaseOutcome, CaseRunner};
use super::cases::{case_seed, generate, Case};
use super::results::{ResultsDir, Row, TableSummary};
use super::search::{bisection, complete_pattern_search, nelder_mead, pattern_search, Box_, PollStop};
use super::spec::StudySpec;
use anyhow::{anyhow, bail, Context, Result};
use std::collections::HashMap;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// Runs cases somewhere and reports each as it finishes.
pub trait Executor {
    fn name(&self) -> String;
    /// Runs `cases`, calling `done` once per case as it finishes (in any order).
    fn run(&mut self, cases: Vec<Case>, done: &mut dyn FnMut(Case, CaseOutcome) -> Result<()>) -> Result<()>;
}

/// Threads on this machine, each with its own [`CaseRunner`] kept for the whole study.
pub struct Embedded {
    jobs: Option<mpsc::Sender<Case>>,
    results: mpsc::Receiver<(Case, CaseOutcome)>,
    workers: Vec<std::thread::JoinHandle<()>>,
    n: usize,
}

impl Embedded {
    pub fn new(spec: &StudySpec, jobs: usize, timeseries_dir: Option<PathBuf>) -> Result<Embedded> {
        let n = jobs.max(1);
        let (job_tx, job_rx) = mpsc::channel::<Case>();
        let job_rx = Arc::new(Mutex::new(job_rx));
        let (res_tx, res_rx) = mpsc::channel();
        let mut workers = Vec::new();
        for _ in 0..n {
            let mut runner = CaseRunner::new(spec)?;
            runner.timeseries_dir = timeseries_dir.clone();
            let rx = job_rx.clone();
            let tx = res_tx.clone();
            workers.push(std::thread::spawn(move || loop {
                let case = match rx.lock() {
                    Ok(r) => match r.recv() {
                        Ok(c) => c,
                        Err(_) => break,
                    },
                    Err(_) => break,
                };
                let out = runner.run(&case);
                if tx.send((case, out)).is_err() {
                    break;
                }
            }));
        }
        Ok(Embedded { jobs: Some(job_tx), results: res_rx, workers, n })
    }
}

impl Drop for Embedded {
    fn drop(&mut self) {
        self.jobs.take();
        for w in self.workers.drain(..) {
            let _ = w.join();
        }
    }
}

impl Executor for Embedded {
    fn name(&self) -> String {
        format!("embedded ({} thread{})", self.n, if self.n == 1 { "" } else { "s" })
    }
    fn run(&mut self, cases: Vec<Case>, done: &mut dyn FnMut(Case, CaseOutcome) -> Result<()>) -> Result<()> {
        let n = cases.len();
        let tx = self.jobs.as_ref().expect("executor open");
        for c in cases {
            tx.send(c).map_err(|_| anyhow!("the worker threads stopped"))?;
        }
        for _ in 0..n {
            let (c, o) = self.results.recv().map_err(|_| anyhow!("the worker threads stopped"))?;
            done(c, o)?;
        }
        Ok(())
    }
}

/// A case on the wire (JSON lines between the driver, the Dask bridge and `aerostat study serve`).
#[derive(serde::Serialize, serde::Deserialize)]
pub struct WireCase {
    pub id: usize,
    pub values: Vec<Option<f64>>,
    pub seed: u64,
}

#[derive(serde::Serialize, serde::Deserialize)]
pub struct WireOutcome {
    pub id: usize,
    /// `null` for NaN (JSON has no NaN).
    pub metrics: Vec<Option<f64>>,
    pub error: Option<String>,
    pub wall_s: f64,
    #[serde(default)]
    pub load_s: f64,
    #[serde(default)]
    pub init_s: f64,
    #[serde(default)]
    pub step_s: f64,
}

fn to_wire(x: &[f64]) -> Vec<Option<f64>> {
    x.iter().map(|&v| if v.is_nan() { None } else { Some(v) }).collect()
}
fn from_wire(x: &[Option<f64>]) -> Vec<f64> {
    x.iter().map(|v| v.unwrap_or(f64::NAN)).collect()
}

impl WireCase {
    pub fn from_case(c: &Case) -> Self {
        WireCase { id: c.id, values: to_wire(&c.values), seed: c.seed }
    }
    pub fn to_case(&self) -> Case {
        Case { id: self.id, values: from_wire(&self.values), seed: self.seed }
    }
}

impl WireOutcome {
    pub fn from_outcome(id: usize, o: &CaseOutcome) -> Self {
        WireOutcome {
            id,
            metrics: to_wire(&o.metrics),
            error: o.error.clone(),
            wall_s: o.wall_s,
            load_s: o.load_s,
            init_s: o.init_s,
            step_s: o.step_s,
        }
    }
    pub fn to_outcome(&self) -> CaseOutcome {
        CaseOutcome {
            metrics: from_wire(&self.metrics),
            error: self.error.clone(),
            wall_s: self.wall_s,
            load_s: self.load_s,
            init_s: self.init_s,
            step_s: self.step_s,
        }
    }
}

/// `aerostat study serve`: reads cases as JSON lines on stdin, runs each with one
/// [`CaseRunner`] kept for the process's life, and writes one JSON line per outcome to stdout.
pub fn serve(spec: &StudySpec) -> Result<()> {
    let mut runner = CaseRunner::new(spec)?;
    let stdin = std::io::stdin();
    let mut out = std::io::stdout().lock();
    for line in stdin.lock().lines() {
        let line = line?;
        if line.trim().is_empty() {
            continue;
        }
        let wc: WireCase = serde_json::from_str(&line).with_context(|| format!("bad case line `{line}`"))?;
        let o = runner.run(&wc.to_case());
        serde_json::to_writer(&mut out, &WireOutcome::from_outcome(wc.id, &o))?;
        out.write_all(b"\n")?;
        out.flush()?;
    }
    Ok(())
}

/// A Dask cluster, through the Python bridge `python -m aerostat.study_bridge`, which submits
/// each case to the scheduler; on each worker a long-lived `aerostat study serve` runs them.
pub struct Dask {
    pub scheduler: String,
    n_metrics: usize,
    child: std::process::Child,
    stdin: Option<std::process::ChildStdin>,
    stdout: BufReader<std::process::ChildStdout>,
}

/// The folder holding the `aerostat` Python package: `$AEROSTAT_PYTHONPATH`, else `python/`
/// of the first ancestor of `start` that has `python/aerostat/__init__.py`.
pub fn python_dir(start: &Path) -> Option<PathBuf> {
    if let Ok(p) = std::env::var("AEROSTAT_PYTHONPATH") {
        return Some(PathBuf::from(p));
    }
    let start = std::fs::canonicalize(start).ok()?;
    start.ancestors().map(|a| a.join("python")).find(|p| p.join("aerostat").join("__init__.py").is_file())
}

impl Dask {
    pub fn connect(spec: &StudySpec, scheduler: &str) -> Result<Dask> {
        let exe = std::env::current_exe()?;
        let study = std::fs::canonicalize(&spec.source_path)
            .with_context(|| format!("study file {}", spec.source_path.display()))?;
        let py = std::env::var("AEROSTAT_PYTHON").unwrap_or_else(|_| "python3".into());
        let pydir = python_dir(&study).or_else(|| python_dir(&exe)).ok_or_else(|| {
            anyhow!("cannot find the aerostat Python package (python/aerostat): set AEROSTAT_PYTHONPATH")
        })?;
        let mut pythonpath = pydir.display().to_string();
        if let Ok(old) = std::env::var("PYTHONPATH") {
            pythonpath = format!("{pythonpath}:{old}");
        }
        let mut cmd = std::process::Command::new(&py);
        cmd.args(["-m", "aerostat.study_bridge", "--scheduler", scheduler, "--study"])
            .arg(&study)
            .arg("--aerostat")
            .arg(&exe);
        // An .ssp carries its FMUs: the bridge sends it and the study file to every worker, so
        // the workers need not see this machine's files.
        let system = spec.system_path();
        if system.extension().is_some_and(|e| e.eq_ignore_ascii_case("ssp")) {
            let system = std::fs::canonicalize(&system).with_context(|| format!("system {}", system.display()))?;
            cmd.arg("--ship").arg(system);
        }
        let mut child = cmd
            .env("PYTHONPATH", pythonpath)
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .spawn()
            .with_context(|| {
                format!(
                    "starting the Dask bridge with `{py}` (set AEROSTAT_PYTHON to a Python that has dask.distributed)"
                )
            })?;
        let stdin = child.stdin.take();
        let mut stdout = BufReader::new(child.stdout.take().expect("piped"));
        // The bridge says when it is connected (and the study shipped), before any case.
        let mut line = String::new();
        loop {
            line.clear();
            if stdout.read_line(&mut line)? == 0 {
                let status = child.wait().ok();
                bail!(
                    "the Dask bridge (`{py} -m aerostat.study_bridge`) ended before it was connected to {scheduler} \
                     ({status:?}; its messages are above)"
                );
            }
            match serde_json::from_str::<serde_json::Value>(line.trim()) {
                Ok(v) if v.get("ready").is_some() => break,
                // The bridge's own checks (dask.distributed, the scheduler, the workers' imports).
                Ok(v) if v.get("fatal").is_some() => {
                    let _ = child.wait();
                    bail!("Dask: {}", v["fatal"].as_str().unwrap_or("the bridge failed"));
                }
                _ => eprintln!("dask bridge: {}", line.trim_end()),
            }
        }
        Ok(Dask { scheduler: scheduler.to_string(), n_metrics: spec.metrics.len(), child, stdin, stdout })
    }
}

impl Drop for Dask {
    fn drop(&mut self) {
        self.stdin.take();
        let _ = self.child.wait();
    }
}

impl Executor for Dask {
    fn name(&self) -> String {
        format!("dask ({})", self.scheduler)
    }
    fn run(&mut self, cases: Vec<Case>, done: &mut dyn FnMut(Case, CaseOutcome) -> Result<()>) -> Result<()> {
        let mut pending: HashMap<usize, Case> = cases.iter().map(|c| (c.id, c.clone())).collect();
        let stdin = self.stdin.as_mut().ok_or_else(|| anyhow!("the Dask bridge is closed"))?;
        // Written from a thread so that a full pipe in either direction cannot dead-lock.
        let lines: Vec<String> =
            cases.iter().map(|c| serde_json::to_string(&WireCase::from_case(c))).collect::<Result<_, _>>()?;
        let mut w = stdin.try_clone_fd()?;
        let writer = std::thread::spawn(move || -> std::io::Result<()> {
            for l in lines {
                w.write_all(l.as_bytes())?;
                w.write_all(b"\n")?;
            }
            w.flush()
        });
        let mut line = String::new();
        while !pending.is_empty() {
            line.clear();
            if self.stdout.read_line(&mut line)? == 0 {
                let status = self.child.wait().ok();
                bail!("the Dask bridge ended with {} cases unfinished ({status:?})", pending.len());
            }
            let wo: WireOutcome = match serde_json::from_str(line.trim()) {
                Ok(w) => w,
                Err(_) => {
                    eprintln!("dask bridge: {}", line.trim_end());
                    continue;
                }
            };
            if let Some(c) = pending.remove(&wo.id) {
                let mut o = wo.to_outcome();
                // A case lost by Dask comes back with an error and no metrics.
                o.metrics.resize(self.n_metrics, f64::NAN);
                done(c, o)?;
            }
        }
        writer.join().map_err(|_| anyhow!("writer thread panicked"))??;
        Ok(())
    }
}

/// Duplicates a pipe's file descriptor so a thread can write while this one reads.
trait TryCloneFd {
    fn try_clone_fd(&self) -> Result<std::fs::File>;
}
impl TryCloneFd for std::process::ChildStdin {
    #[cfg(unix)]
    fn try_clone_fd(&self) -> Result<std::fs::File> {
        use std::os::fd::AsFd;
        Ok(std::fs::File::from(self.as_fd().try_clone_to_owned()?))
    }
    #[cfg(windows)]
    fn try_clone_fd(&self) -> Result<std::fs::File> {
        use std::os::windows::io::AsHandle;
        Ok(std::fs::File::from(self.as_handle().try_clone_to_owned()?))
    }
}

/// How a study is run.
pub struct RunStudy {
    pub out: PathBuf,
    pub resume: bool,
    pub force: bool,
    pub progress: bool,
    /// Stop after this many new cases (to test interruption); `None` = all.
    pub max_cases: Option<usize>,
    /// Return the final table's rows in the report (else only its summary: a study of any
    /// size runs in flat memory).
    pub keep_rows: bool,
}

/// What a run did.
#[derive(Debug)]
pub struct StudyReport {
    /// The final table's rows if [`RunStudy::keep_rows`], else empty.
    pub rows: Vec<Row>,
    /// Cases in the final table, failures, metric statistics.
    pub table: TableSummary,
    pub ran: usize,
    pub skipped: usize,
    pub failed: usize,
    pub wall_s: f64,
    pub load_s: f64,
    pub init_s: f64,
    pub step_s: f64,
    pub search: Option<String>,
}

struct Sink<'a> {
    dir: &'a mut ResultsDir,
    bar: Option<indicatif::ProgressBar>,
    ran: usize,
    failed: usize,
    split: [f64; 3],
}

impl Sink<'_> {
    fn take(&mut self, c: &Case, o: &CaseOutcome) -> Result<()> {
        self.dir.append(&Row::new(c, o))?;
        self.ran += 1;
        self.split[0] += o.load_s;
        self.split[1] += o.init_s;
        self.split[2] += o.step_s;
        if o.error.is_some() {
            self.failed += 1;
        }
        if let Some(b) = &self.bar {
            b.inc(1);
            b.set_message(format!("{} failed", self.failed));
        }
        Ok(())
    }
}

fn bar(len: u64, show: bool) -> Option<indicatif::ProgressBar> {
    if !show {
        return None;
    }
    let b = indicatif::ProgressBar::new(len);
    b.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} cases, {msg}, {elapsed} elapsed, eta {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    b.set_message("0 failed");
    Some(b)
}

pub fn run_study(spec: &StudySpec, exec: &mut dyn Executor, how: &RunStudy) -> Result<StudyReport> {
    let t0 = Instant::now();
    let (mut dir, previous) = ResultsDir::open(&how.out, spec, how.resume, how.force)?;
    let mut report_search = None;
    let (ran, failed, split) = if spec.search.is_some() {
        let mut sink = Sink {
            dir: &mut dir,
            bar: bar(spec.search.as_ref().map(|s| s.max_evaluations).unwrap_or(0) as u64, how.progress),
            ran: 0,
            failed: 0,
            split: [0.0; 3],
        };
        report_search = Some(run_search(spec, exec, &previous, &mut sink)?);
        if let Some(b) = sink.bar.take() {
            b.finish_and_clear();
        }
        (sink.ran, sink.failed, sink.split)
    } else {
        let cases = generate(spec)?;
        let done: HashMap<usize, &Row> = previous.iter().filter(|r| r.ok).map(|r| (r.case, r)).collect();
        let mut todo: Vec<Case> = cases
            .into_iter()
            .filter(|c| match done.get(&c.id) {
                Some(r) => !same_values(&r.values, &c.values),
                None => true,
            })
            .collect();
        if let Some(m) = how.max_cases {
            todo.truncate(m);
        }
        let mut sink =
            Sink { dir: &mut dir, bar: bar(todo.len() as u64, how.progress), ran: 0, failed: 0, split: [0.0; 3] };
        exec.run(todo, &mut |c, o| sink.take(&c, &o))?;
        if let Some(b) = sink.bar.take() {
            b.finish_and_clear();
        }
        (sink.ran, sink.failed, sink.split)
    };
    let wall = t0.elapsed().as_secs_f64();
    let extra = serde_json::json!({ "wall_s": wall, "ran": ran, "failed_now": failed, "search": report_search });
    let (table, rows) = dir.finish(spec, &exec.name(), extra, how.keep_rows)?;
    let skipped = table.cases.saturating_sub(ran);
    Ok(StudyReport {
        rows,
        table,
        ran,
        skipped,
        failed,
        wall_s: wall,
        load_s: split[0],
        init_s: split[1],
        step_s: split[2],
        search: report_search,
    })
}

fn same_values(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()))
}

/// Drives the study's search; every evaluation is a case (a point already in the results when
/// resuming is read back instead of run again, so the search retraces its path).
fn run_search(spec: &StudySpec, exec: &mut dyn Executor, previous: &[Row], sink: &mut Sink) -> Result<String> {
    let s = spec.search.as_ref().expect("search");
    if spec.factors.iter().any(|f| f.bounds.is_none()) {
        bail!("a search study's factors must all have `bounds`");
    }
    let mi = spec.metric_names().iter().position(|m| m == &s.metric).expect("checked");
    let low: Vec<f64> = spec.factors.iter().map(|f| f.bounds.expect("bounds")[0]).collect();
    let high: Vec<f64> = spec.factors.iter().map(|f| f.bounds.expect("bounds")[1]).collect();
    let x0: Vec<f64> =
        spec.factors.iter().map(|f| f.initial.unwrap_or(0.5 * (f.bounds.unwrap()[0] + f.bounds.unwrap()[1]))).collect();
    let step: Vec<f64> = spec
        .factors
        .iter()
        .map(|f| f.initial_step.unwrap_or(0.1 * (f.bounds.unwrap()[1] - f.bounds.unwrap()[0])))
        .collect();
    let mut cache: HashMap<Vec<u64>, (usize, f64)> = HashMap::new();
    for r in previous.iter().filter(|r| r.ok) {
        cache.insert(r.values.iter().map(|x| x.to_bits()).collect(), (r.case, r.metrics[mi]));
    }
    let target = s.target.value()?;
    let mut next_id = previous.iter().map(|r| r.case + 1).max().unwrap_or(0);
    // Each batch of points is one call of the executor, so the points of a complete poll run in
    // parallel; a point already evaluated (or in the results) is not run again.
    let mut eval_batch = |xs: &[Vec<f64>]| -> Result<Vec<f64>> {
        let keys: Vec<Vec<u64>> = xs.iter().map(|x| x.iter().map(|v| v.to_bits()).collect()).collect();
        let mut cases = Vec::new();
        let mut ids: HashMap<Vec<u64>, usize> = HashMap::new();
        for (x, k) in xs.iter().zip(&keys) {
            if cache.contains_key(k) || ids.contains_key(k) {
                continue;
            }
            let id = next_id;
            next_id += 1;
            ids.insert(k.clone(), id);
            cases.push(Case { id, values: x.clone(), seed: case_seed(spec.design.seed, id) });
        }
        let mut got: HashMap<usize, f64> = HashMap::new();
        exec.run(cases, &mut |c, o| {
            got.insert(c.id, o.metrics.get(mi).copied().unwrap_or(f64::NAN));
            sink.take(&c, &o)
        })?;
        for (k, id) in ids {
            cache.insert(k, (id, got.get(&id).copied().unwrap_or(f64::NAN)));
        }
        Ok(keys.iter().map(|k| cache[k].1 - target).collect())
    };
    let mut eval = |x: &[f64]| -> Result<f64> { Ok(eval_batch(&[x.to_vec()])?[0]) };
    let bounds = Box_ { low: low.clone(), high: high.clone() };
    let r = match s.method.as_str() {
        "nelder-mead" => nelder_mead(&mut eval, &x0, &step, &bounds, s.tolerance, s.max_evaluations)?,
        "pattern" => match s.poll.as_deref().unwrap_or("first") {
            "first" => pattern_search(&mut eval, &x0, &step, &bounds, s.tolerance, s.max_evaluations)?,
            "complete" => {
                let stop = PollStop {
                    tol: s.tolerance,
                    halvings: s.halvings,
                    max_iterations: s.max_iterations.unwrap_or(usize::MAX),
                    max_eval: s.max_evaluations,
                };
                complete_pattern_search(&mut eval_batch, &x0, &step, &bounds, stop)?
            }
            p => bail!("search.poll `{p}`: first or complete"),
        },
        "bisection" => {
            if spec.factors.len() != 1 {
                bail!("bisection searches one factor");
            }
            bisection(&mut |x| eval(&[x]), low[0], high[0], s.tolerance, s.max_evaluations)?
        }
        m => bail!("search.method `{m}`: nelder-mead, pattern or bisection"),
    };
    let names: Vec<String> = spec.factors.iter().zip(&r.x).map(|(f, x)| format!("{} = {x}", f.name)).collect();
    Ok(format!(
        "{} {}: {} ({} {} = {}), {} evaluations",
        s.method,
        if r.converged { "converged" } else { "stopped (max_evaluations or max_iterations)" },
        names.join(", "),
        s.metric,
        if s.method == "bisection" { "- target" } else { "" },
        r.f,
        r.evaluations
    ))
}
