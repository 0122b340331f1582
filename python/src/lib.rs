//! `aerostat._aerostat`: the master, in-process, for the Python package `aerostat`
//! (python/aerostat/__init__.py shapes the arguments and builds the DataFrames).
//!
//! Every entry point releases the GIL while it simulates, takes it back about 500 times a run
//! to check for Ctrl-C and to report progress, and turns errors and panics into a Python
//! `aerostat.AerostatError` carrying the master's message (FMU, call, simulated time): no
//! panic unwinds into the interpreter.
//!
//! Empty unless built with the `python` feature (maturin enables it), so that the workspace
//! builds, tests and lints without a Python installation.
#![cfg(feature = "python")]

use aerostat_master::embed::{run_recorded, study_from_json, Interruptible, ProgressFn, RecordedRun};
use aerostat_master::study::{run_study, RunStudy, StudySpec};
use aerostat_master::{Algorithm, RunOptions};
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

create_exception!(
    aerostat,
    AerostatError,
    PyException,
    "An error of the aerostat master (its message names the file, FMU, call and simulated time)."
);

/// A Python error raised inside a callback (Ctrl-C, or the progress function failing), kept to
/// be raised again as itself once the master has stopped.
type Pending = Arc<Mutex<Option<PyErr>>>;

fn panic_message(p: Box<dyn std::any::Any + Send>) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Runs `f` without the GIL, catching panics; a pending Python error (Ctrl-C) wins over the
/// master's error it caused.
fn detached<T: Send>(py: Python<'_>, pending: &Pending, f: impl FnOnce() -> anyhow::Result<T> + Send) -> PyResult<T> {
    let r = py.detach(|| catch_unwind(AssertUnwindSafe(f)));
    if let Some(e) = pending.lock().ok().and_then(|mut p| p.take()) {
        return Err(e);
    }
    match r {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(e)) => Err(AerostatError::new_err(format!("{e:#}"))),
        Err(p) => {
            Err(AerostatError::new_err(format!("internal error in the aerostat master (panic): {}", panic_message(p))))
        }
    }
}

/// Takes the GIL, checks for Ctrl-C and calls `callback`; a Python error is kept in `pending`
/// and stops the master.
fn call_back(pending: &Pending, callback: impl FnOnce(Python<'_>) -> PyResult<()>) -> anyhow::Result<()> {
    Python::attach(|py| {
        py.check_signals().and_then(|_| callback(py)).map_err(|e| {
            let msg = e.to_string();
            if let Ok(mut p) = pending.lock() {
                p.get_or_insert(e);
            }
            anyhow::anyhow!("stopped from Python: {msg}")
        })
    })
}

/// Calls `progress(*args)` if there is one.
fn report<'py, A: pyo3::call::PyCallArgs<'py>>(py: Python<'py>, progress: Option<&Py<PyAny>>, args: A) -> PyResult<()> {
    match progress {
        Some(cb) => cb.call1(py, args).map(|_| ()),
        None => Ok(()),
    }
}

/// One run, recorded as `aerostat run --output` writes it. Returns `(columns, units, rows,
/// early_end, start, end, step, steps)` with `rows` the row-major float64 matrix (time first)
/// as bytes.
#[pyfunction]
#[pyo3(signature = (system, *, stop, step, start, algorithm, sets, component_steps, output_interval, fmu_dir, threads, force, progress))]
#[allow(clippy::type_complexity)]
fn run<'py>(
    py: Python<'py>,
    system: PathBuf,
    stop: Option<f64>,
    step: f64,
    start: Option<f64>,
    algorithm: &str,
    sets: Vec<String>,
    component_steps: Vec<(String, f64)>,
    output_interval: Option<f64>,
    fmu_dir: PathBuf,
    threads: usize,
    force: bool,
    progress: Option<Py<PyAny>>,
) -> PyResult<(Vec<String>, Vec<String>, Bound<'py, PyBytes>, Option<String>, f64, f64, f64, u64)> {
    let algorithm: Algorithm =
        algorithm.parse().map_err(|e: String| AerostatError::new_err(format!("algorithm: {e}")))?;
    let opts = RunOptions {
        start,
        stop,
        step,
        algorithm,
        sets,
        output_interval,
        fmu_dir,
        component_steps,
        threads,
        force,
        ..Default::default()
    };
    let pending: Pending = Arc::default();
    let p = pending.clone();
    let report: ProgressFn =
        Box::new(move |done, total, time| call_back(&p, |py| report(py, progress.as_ref(), (done, total, time))));
    let r: RecordedRun = detached(py, &pending, || run_recorded(&system, &opts, Some(report)))?;
    let bytes: Vec<u8> = r.rows.iter().flat_map(|x| x.to_le_bytes()).collect();
    Ok((r.columns, r.units, PyBytes::new(py, &bytes), r.early_end, r.start, r.end, r.step, r.steps))
}

/// `(name, TOML text)` of a study file (`path`) or of a study given as JSON (a dict, its paths
/// relative to `base_dir`); errors name the key.
#[pyfunction]
#[pyo3(signature = (path, json, base_dir))]
fn study_spec(path: Option<PathBuf>, json: Option<String>, base_dir: PathBuf) -> PyResult<(String, String)> {
    let spec =
        load_spec(path.as_deref(), json.as_deref(), &base_dir).map_err(|e| AerostatError::new_err(format!("{e:#}")))?;
    Ok((spec.name, spec.source_text))
}

fn load_spec(path: Option<&Path>, json: Option<&str>, base_dir: &Path) -> anyhow::Result<StudySpec> {
    match (path, json) {
        (_, Some(j)) => study_from_json(j, base_dir, "study"),
        (Some(p), None) => StudySpec::from_file(p),
        (None, None) => anyhow::bail!("give a study file or a study dict"),
    }
}

/// Runs a study with the embedded executor (`jobs` threads) into `out`, as `aerostat study run
/// --out OUT --jobs N [--resume] [--force]` does; `progress(done, total)` is called as each case
/// finishes. `json` (a dict's JSON) replaces the file when given, its paths relative to
/// `base_dir`. Returns `(out folder, summary text, failed cases)`.
#[pyfunction]
#[pyo3(signature = (path, json, base_dir, out, jobs, resume, force, progress))]
#[allow(clippy::too_many_arguments)]
fn study(
    py: Python<'_>,
    path: Option<PathBuf>,
    json: Option<String>,
    base_dir: PathBuf,
    out: Option<PathBuf>,
    jobs: usize,
    resume: bool,
    force: bool,
    progress: Option<Py<PyAny>>,
) -> PyResult<(String, String, usize)> {
    let pending: Pending = Arc::default();
    let p = pending.clone();
    detached(py, &pending, move || {
        let spec = load_spec(path.as_deref(), json.as_deref(), &base_dir)?;
        let out = out.unwrap_or_else(|| Path::new("results").join("studies").join(&spec.name));
        let timeseries = spec.timeseries.as_ref().map(|_| out.join("timeseries"));
        let mut exec = Interruptible::new(&spec, jobs, timeseries, |done, total| {
            call_back(&p, |py| report(py, progress.as_ref(), (done, total)))
        });
        let how = RunStudy { out: out.clone(), resume, force, progress: false, max_cases: None, keep_rows: false };
        let report = run_study(&spec, &mut exec, &how)?;
        let summary = aerostat_master::study::cli::summary(&spec, &report);
        Ok((out.display().to_string(), summary, report.table.failed))
    })
}

#[pymodule]
fn _aerostat(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(study, m)?)?;
    m.add_function(wrap_pyfunction!(study_spec, m)?)?;
    m.add("AerostatError", m.py().get_type::<AerostatError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
