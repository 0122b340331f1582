//! `aerostat bench`: the master's overhead per FMU step, measured against a bare loop that makes
//! the same FMI calls (set inputs, doStep, get outputs) with no master around them.

use crate::execution::Execution;
use crate::fmu::{Fmu, Instance};
use crate::observer::{CsvWriter, Observer};
use crate::system::{Algorithm, LoadedSystem, RunOptions};
use anyhow::{bail, Context, Result};
use model_description::VarType;
use std::sync::Arc;
use std::time::Instant;

/// Figures of one benchmark.
#[derive(Clone, Debug)]
pub struct BenchReport {
    pub components: usize,
    pub steps: u64,
    /// Wall time per FMU step of the master (ns), best of the rounds.
    pub master_ns: f64,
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
        let fmu: Arc<Fmu> = loaded.fmus[loaded.structure.components[i].model].clone().context("bench needs FMI 2.0 FMUs")?;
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
        comps.push(BareComponent { inst, in_vr: vec![], inputs: vec![], out_vr: vec![], outputs: vec![], links: vec![] });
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
fn bare_run(comps: &mut [BareComponent], order: &[usize], start: f64, h: f64, steps: u64, drifting: bool) -> Result<f64> {
    let t0 = Instant::now();
    for k in 0..steps {
        let t = start + k as f64 * h;
        let step = if drifting { (start + (k + 1) as f64 * h) - t } else { h };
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
    }
    Ok(t0.elapsed().as_secs_f64())
}

fn master_run(loaded: &LoadedSystem, opts: &RunOptions) -> Result<(f64, u64, Execution)> {
    let mut e = loaded.instantiate(opts)?;
    e.initialize()?;
    let t0 = Instant::now();
    let mut k = 0u64;
    while e.step()? {
        k += 1;
    }
    Ok((t0.elapsed().as_secs_f64(), k, e))
}

/// Runs the benchmark: `rounds` alternating rounds of the master and the bare loop.
pub fn bench(system: &std::path::Path, step: f64, steps: u64, algorithm: Algorithm, fmu_dir: &std::path::Path, rounds: usize) -> Result<BenchReport> {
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
    let (mut master, mut bare, mut drift) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
    let mut last = None;
    let bare_ok = algorithm == Algorithm::GaussSeidel && loaded.structure.connections.iter().all(|c| c.var_type == VarType::Real);
    for _ in 0..rounds.max(1) {
        if bare_ok {
            let (mut comps, order) = bare_system(&loaded, &opts)?;
            bare = bare.min(bare_run(&mut comps, &order, 0.0, step, steps, false)? / (steps as f64 * n) * 1e9);
            drop(comps);
            let (mut comps, order) = bare_system(&loaded, &opts)?;
            drift = drift.min(bare_run(&mut comps, &order, 0.0, step, steps, true)? / (steps as f64 * n) * 1e9);
        }
        let (dt, k, e) = master_run(&loaded, &opts)?;
        master = master.min(dt / (k as f64 * n) * 1e9);
        last = Some((k, e));
    }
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
        master_ns: master,
        bare_ns: bare,
        bare_drifting_ns: drift,
        record_ns,
        csv_row_ns,
        csv_fmt_row_ns,
        columns: e.columns().len(),
    })
}
