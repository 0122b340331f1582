//! `aerostat bench`: the master's overhead per FMU step, measured against a bare loop that makes
//! the same FMI calls (set inputs, doStep, get outputs) with no master around them.

use crate::execution::Execution;
use crate::fmu::{Fmi2Model, Fmu, Instance};
use crate::observer::{CsvWriter, Observer};
use crate::system::{Algorithm, LoadedSystem, RunOptions};
use crate::LoadSystem;
use anyhow::{bail, Context, Result};
use model_description::VarType;
use std::sync::Arc;
use std::time::Instant;

/// Figures of one benchmark.
#[derive(Clone, Debug)]
pub struct BenchReport {
    pub components: usize,
    pub steps: u64,
    /// Wall time per FMU step of the master (ns), in the best window of 10 000 macro steps over
    /// the rounds (the other figures likewise).
    pub master_ns: f64,
    /// Median over paired windows of 1000 macro steps (master, then the bare loop over the same
    /// times) of the difference per FMU step: the master's overhead.
    pub overhead_paired_ns: f64,
    /// Mean over the whole run instead of the best window (best of the rounds), likewise below.
    pub master_mean_ns: f64,
    pub bare_mean_ns: f64,
    pub bare_drifting_mean_ns: f64,
    /// Wall time per FMU step of the bare loop (ns), best of the rounds.
    pub bare_ns: f64,
    /// Same, with the drifting step `t(k+1) - t(k)` an accumulating master would pass.
    pub bare_drifting_ns: f64,
    /// Gathering one row of all recorded outputs (ns).
    pub record_ns: f64,
    /// Writing one CSV row (ns).
    pub csv_row_ns: f64,
    /// Writing one CSV row the previous way (`format!("{x:?}")` per value, csv crate).
    pub csv_fmt_row_ns: f64,
    pub columns: usize,
}

struct BareComponent {
    inst: Instance,
    in_vr: Vec<u32>,
    inputs: Vec<f64>,
    out_vr: Vec<u32>,
    outputs: Vec<f64>,
    /// (producer, position in its outputs, position in this component's inputs)
    links: Vec<(usize, usize, usize)>,
}

fn bare_system(loaded: &LoadedSystem, opts: &RunOptions) -> Result<(Vec<BareComponent>, Vec<usize>)> {
    let mut comps = Vec::new();
    for (i, c) in loaded.description.components.iter().enumerate() {
        // The master's own copy of the library (a second dlopen'ed copy may be slower, e.g.
        // through dynamic thread-local storage).
        let model = &loaded.models[loaded.structure.components[i].model];
        let fmu: Arc<Fmu> = model
            .as_any()
            .and_then(|m| m.downcast_ref::<Fmi2Model>())
            .map(|m| m.fmu.clone())
            .context("bench needs FMI 2.0 FMUs")?;
        let mut inst = Instance::new(fmu, &c.name, false)?;
        inst.setup_experiment(opts.start.unwrap_or(0.0), opts.stop)?;
        for p in loaded.structure.parameters.iter().filter(|p| p.component == i) {
            match &p.value {
                crate::system::Value::Real(x) => inst.set_real(&[p.value_reference], &[*x])?,
                crate::system::Value::Integer(x) => inst.set_integer(&[p.value_reference], &[*x])?,
                crate::system::Value::Boolean(x) => inst.set_boolean(&[p.value_reference], &[*x as i32])?,
                crate::system::Value::String(s) => inst.set_string(p.value_reference, s)?,
            }
        }
        comps.push(BareComponent {
            inst,
            in_vr: vec![],
            inputs: vec![],
            out_vr: vec![],
            outputs: vec![],
            links: vec![],
        });
    }
    for l in &loaded.structure.connections {
        if l.var_type != VarType::Real {
            bail!("the bare loop handles Real connections only");
        }
        let from_pos = match comps[l.from].out_vr.iter().position(|&v| v == l.from_vr) {
            Some(p) => p,
            None => {
                comps[l.from].out_vr.push(l.from_vr);
                comps[l.from].outputs.push(0.0);
                comps[l.from].out_vr.len() - 1
            }
        };
        let to = &mut comps[l.to];
        to.in_vr.push(l.to_vr);
        to.inputs.push(0.0);
        let to_pos = to.in_vr.len() - 1;
        to.links.push((l.from, from_pos, to_pos));
    }
    for c in comps.iter_mut() {
        c.inst.enter_initialization_mode()?;
    }
    for c in comps.iter_mut() {
        c.inst.exit_initialization_mode()?;
        c.inst.get_real(&c.out_vr, &mut c.outputs)?;
    }
    Ok((comps, loaded.gauss_seidel_order()))
}

/// Gauss-Seidel steps of the bare loop; `drifting`: pass `t(k+1) - t(k)` as the step.
/// (best window, mean) seconds per macro step.
fn bare_run(
    comps: &mut [BareComponent],
    order: &[usize],
    start: f64,
    h: f64,
    steps: u64,
    drifting: bool,
) -> Result<(f64, f64)> {
    let all = Instant::now();
    let mut best = f64::INFINITY;
    let mut t0 = Instant::now();
    for k in 0..steps {
        if k.is_multiple_of(CHUNK) && k > 0 {
            best = best.min(t0.elapsed().as_secs_f64() / CHUNK as f64);
            t0 = Instant::now();
        }
        let t = start + k as f64 * h;
        let step = if drifting { (start + (k + 1) as f64 * h) - t } else { h };
        bare_macro_step(comps, order, t, step)?;
    }
    Ok((best, all.elapsed().as_secs_f64() / steps as f64))
}

/// One Gauss-Seidel macro step of the bare loop from `t` with step `step`: copy the connected
/// values, set the inputs, step, read the outputs.
#[inline]
fn bare_macro_step(comps: &mut [BareComponent], order: &[usize], t: f64, step: f64) -> Result<()> {
    for &ci in order {
        for j in 0..comps[ci].links.len() {
            let (from, fp, tp) = comps[ci].links[j];
            comps[ci].inputs[tp] = comps[from].outputs[fp];
        }
        let c = &mut comps[ci];
        if !c.in_vr.is_empty() {
            c.inst.set_real(&c.in_vr, &c.inputs)?;
        }
        c.inst.do_step_with(t, step, true)?;
        if !c.out_vr.is_empty() {
            c.inst.get_real(&c.out_vr, &mut c.outputs)?;
        }
    }
    Ok(())
}

/// Gauss-Seidel macro steps `k0..k1` of the bare loop at the nominal step.
fn bare_steps(comps: &mut [BareComponent], order: &[usize], start: f64, h: f64, k0: u64, k1: u64) -> Result<()> {
    for k in k0..k1 {
        let t = start + k as f64 * h;
        bare_macro_step(comps, order, t, h)?;
    }
    Ok(())
}

/// Master and bare loop in alternating windows of `PAIR` macro steps over the same simulated
/// times; returns the per-window differences (master − bare, seconds per macro step). Paired
/// windows see the same load, so the median difference is the overhead.
fn paired(loaded: &LoadedSystem, opts: &RunOptions, steps: u64) -> Result<Vec<f64>> {
    let mut e = loaded.instantiate(opts)?;
    e.initialize()?;
    let (mut comps, order) = bare_system(loaded, opts)?;
    let (start, h) = (opts.start.unwrap_or(0.0), opts.step);
    let mut diffs = Vec::new();
    let mut k = 0;
    while k + PAIR <= steps {
        let t0 = Instant::now();
        for _ in 0..PAIR {
            e.step()?;
        }
        let a = t0.elapsed().as_secs_f64();
        let t1 = Instant::now();
        bare_steps(&mut comps, &order, start, h, k, k + PAIR)?;
        let b = t1.elapsed().as_secs_f64();
        diffs.push((a - b) / PAIR as f64);
        k += PAIR;
    }
    Ok(diffs)
}
const PAIR: u64 = 1000;

/// Steps per timed window: the best window is the cost without preemption by other processes.
const CHUNK: u64 = 10_000;

/// (best window, mean) seconds per macro step, steps, the execution.
fn master_run(loaded: &LoadedSystem, opts: &RunOptions) -> Result<((f64, f64), u64, Execution)> {
    let mut e = loaded.instantiate(opts)?;
    e.initialize()?;
    let all = Instant::now();
    let mut best = f64::INFINITY;
    let mut t0 = Instant::now();
    let mut k = 0u64;
    while e.step()? {
        k += 1;
        if k.is_multiple_of(CHUNK) {
            best = best.min(t0.elapsed().as_secs_f64() / CHUNK as f64);
            t0 = Instant::now();
        }
    }
    let mean = all.elapsed().as_secs_f64() / k as f64;
    Ok(((best, mean), k, e))
}

/// Runs the benchmark: `rounds` alternating rounds of the master and the bare loop.
pub fn bench(
    system: &std::path::Path,
    step: f64,
    steps: u64,
    algorithm: Algorithm,
    fmu_dir: &std::path::Path,
    rounds: usize,
) -> Result<BenchReport> {
    if steps < 2 * CHUNK {
        bail!("--steps {steps}: at least {} (timed in windows of {CHUNK})", 2 * CHUNK);
    }
    let opts = RunOptions {
        start: Some(0.0),
        stop: Some(step * steps as f64),
        step,
        algorithm,
        fmu_dir: fmu_dir.to_path_buf(),
        ..Default::default()
    };
    let loaded = LoadedSystem::load(system, &opts)?;
    let n = loaded.structure.components.len() as f64;
    let inf = (f64::INFINITY, f64::INFINITY);
    let (mut master, mut bare, mut drift) = (inf, inf, inf);
    let min2 = |a: (f64, f64), b: (f64, f64)| (a.0.min(b.0 / n * 1e9), a.1.min(b.1 / n * 1e9));
    let mut last = None;
    let mut diffs = Vec::new();
    let bare_ok =
        algorithm == Algorithm::GaussSeidel && loaded.structure.connections.iter().all(|c| c.var_type == VarType::Real);
    for _ in 0..rounds.max(1) {
        if bare_ok {
            let (mut comps, order) = bare_system(&loaded, &opts)?;
            bare = min2(bare, bare_run(&mut comps, &order, 0.0, step, steps, false)?);
            drop(comps);
            let (mut comps, order) = bare_system(&loaded, &opts)?;
            drift = min2(drift, bare_run(&mut comps, &order, 0.0, step, steps, true)?);
        }
        let (dt, k, e) = master_run(&loaded, &opts)?;
        master = min2(master, dt);
        last = Some((k, e));
        if bare_ok {
            diffs.extend(paired(&loaded, &opts, steps)?);
        }
    }
    diffs.sort_by(f64::total_cmp);
    let overhead_paired_ns = if diffs.is_empty() { f64::NAN } else { diffs[diffs.len() / 2] / n * 1e9 };
    let (k, mut e) = last.expect("one round");
    let reps = steps.clamp(1, 100_000);
    let mut row = Vec::new();
    let t1 = Instant::now();
    for _ in 0..reps {
        e.record(&mut row)?;
    }
    let record_ns = t1.elapsed().as_secs_f64() / reps as f64 * 1e9;
    let dir = tempfile::tempdir()?;
    let mut csv = CsvWriter::create(&dir.path().join("bench.csv"), 1)?;
    csv.initialized(e.columns(), row[0], &row[1..])?;
    let t2 = Instant::now();
    for i in 0..reps {
        csv.step_complete(i, row[0], &row[1..])?;
    }
    csv.finished(row[0])?;
    let csv_row_ns = t2.elapsed().as_secs_f64() / reps as f64 * 1e9;
    // The previous writer, for comparison: `format!("{x:?}")` per value into the csv crate.
    let mut w = csv::Writer::from_path(dir.path().join("bench-fmt.csv"))?;
    let mut fields: Vec<String> = Vec::new();
    let t3 = Instant::now();
    for _ in 0..reps {
        fields.clear();
        fields.extend(row.iter().map(|x| format!("{x:?}")));
        w.write_record(&fields)?;
    }
    w.flush()?;
    let csv_fmt_row_ns = t3.elapsed().as_secs_f64() / reps as f64 * 1e9;
    Ok(BenchReport {
        components: n as usize,
        steps: k,
        overhead_paired_ns,
        master_ns: master.0,
        bare_ns: bare.0,
        bare_drifting_ns: drift.0,
        master_mean_ns: master.1,
        bare_mean_ns: bare.1,
        bare_drifting_mean_ns: drift.1,
        record_ns,
        csv_row_ns,
        csv_fmt_row_ns,
        columns: e.columns().len(),
    })
}
