//! Fixed-step co-simulation of an SSP system of FMI 2.0 co-simulation FMUs.
//!
//! * **Gauss-Seidel**: components step one after another in an order derived from the connection
//!   graph; each reads its inputs from its producers' latest outputs. Edges from outputs that
//!   have no direct feedthrough (`dependencies=""` in `ModelStructure/Outputs`) are ignored for the
//!   ordering, since such an output is already known at the start of the step; remaining cycles are
//!   broken in declaration order.
//! * **Jacobi**: all components read their inputs from the outputs gathered at the end of the
//!   previous macro step (after initialization for the first), then all step.
//!
//! Inputs are held constant over a communication step (zero-order hold).

use crate::fmu::{Fmu, FmuError, Instance};
use crate::ssp::{SystemDescription, SystemSource};
use anyhow::{anyhow, bail, Context, Result};
use model_description::{Causality, VarType};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Algorithm {
    GaussSeidel,
    Jacobi,
}

impl std::str::FromStr for Algorithm {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "gauss-seidel" | "gs" => Ok(Algorithm::GaussSeidel),
            "jacobi" => Ok(Algorithm::Jacobi),
            _ => Err(format!("unknown algorithm `{s}` (gauss-seidel or jacobi)")),
        }
    }
}

/// Options of a run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    pub start: Option<f64>,
    pub stop: Option<f64>,
    pub step: f64,
    pub algorithm: Algorithm,
    /// `Component.variable=value` overrides, applied after the SSD's parameter bindings.
    pub sets: Vec<String>,
    /// Record every `output_interval` seconds (default: every step).
    pub output_interval: Option<f64>,
    pub fmu_dir: PathBuf,
    pub echo_fmu_log: bool,
    /// Per-component communication steps `(component, step)`, each an integer multiple of
    /// `step` (multirate).
    pub component_steps: Vec<(String, f64)>,
    /// Threads for stepping components in parallel (Jacobi only; 1 = sequential).
    pub threads: usize,
    /// A macro step is run in parallel only when at least two active components took longer
    /// than this per step on average (ns): threads cost ~20 µs to start, so light FMUs step
    /// faster in sequence. 0 = always parallel.
    pub parallel_threshold_ns: f64,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            start: None,
            stop: None,
            step: 0.01,
            algorithm: Algorithm::GaussSeidel,
            sets: Vec::new(),
            output_interval: None,
            fmu_dir: PathBuf::from("target/fmu"),
            echo_fmu_log: false,
            component_steps: Vec::new(),
            threads: 1,
            parallel_threshold_ns: 2.0e5,
        }
    }
}

/// A value carried by a connection.
#[derive(Clone, Copy, Debug)]
struct Link {
    from: usize,
    from_vr: u32,
    from_ty: VarType,
    to: usize,
    to_vr: u32,
    to_ty: VarType,
    value: f64,
}

/// Outputs of one component, by type, for recording.
#[derive(Default, Clone)]
struct Outputs {
    real: Vec<u32>,
    integer: Vec<u32>,
    boolean: Vec<u32>,
}

pub struct Component {
    pub name: String,
    pub instance: Instance,
    outputs: Outputs,
    /// Links ending at this component.
    inputs: Vec<usize>,
    /// Communication step of this component in base steps (1 = every macro step).
    pub period: u64,
    /// Running mean of this component's `fmi2DoStep` wall time (ns), for the parallel decision.
    pub step_cost_ns: f64,
}

/// A loaded, instantiated system.
pub struct Simulation {
    pub source: SystemSource,
    pub description: SystemDescription,
    pub components: Vec<Component>,
    links: Vec<Link>,
    pub order: Vec<usize>,
    pub algorithm: Algorithm,
    pub time: f64,
    pub start: f64,
    pub stop: f64,
    pub step: f64,
    steps_done: u64,
    pub threads: usize,
    pub parallel_threshold_ns: f64,
    /// Column names `Component.variable`, in recording order.
    pub columns: Vec<String>,
    scratch_real: Vec<f64>,
    scratch_int: Vec<i32>,
}

fn parse_bool(s: &str) -> Option<bool> {
    match s.trim() {
        "true" | "1" => Some(true),
        "false" | "0" => Some(false),
        _ => None,
    }
}

fn to_value(ty: VarType, x: f64) -> f64 {
    match ty {
        VarType::Integer => x.round(),
        VarType::Boolean => (x != 0.0) as i32 as f64,
        _ => x,
    }
}

impl Simulation {
    /// Loads the system at `path` (`.ssd` or `.ssp`), instantiates every component and applies
    /// parameters. The system is then in the Instantiated state; call [`Self::initialize`].
    pub fn load(path: &Path, opts: &RunOptions) -> Result<Simulation> {
        let (source, description) = SystemSource::open(path, &opts.fmu_dir)?;
        let mut fmus: HashMap<PathBuf, Arc<Fmu>> = HashMap::new();
        let mut components = Vec::new();
        for c in &description.components {
            let file = source.resolve(&c.source);
            let fmu = match fmus.get(&file) {
                Some(f) => f.clone(),
                None => {
                    let f = Fmu::load(&file).with_context(|| {
                        format!("{}: component {} (source {})", path.display(), c.name, c.source)
                    })?;
                    fmus.insert(file.clone(), f.clone());
                    f
                }
            };
            let instance = Instance::new(fmu.clone(), &c.name, opts.echo_fmu_log)
                .with_context(|| format!("{}: component {}", path.display(), c.name))?;
            let mut outputs = Outputs::default();
            for v in fmu.description.variables.iter().filter(|v| v.causality == Causality::Output) {
                match v.var_type {
                    VarType::Real => outputs.real.push(v.value_reference),
                    VarType::Integer => outputs.integer.push(v.value_reference),
                    VarType::Boolean => outputs.boolean.push(v.value_reference),
                    VarType::String => {}
                }
            }
            components.push(Component { name: c.name.clone(), instance, outputs, inputs: Vec::new(), period: 1, step_cost_ns: 0.0 });
        }
        let index: HashMap<String, usize> = components.iter().enumerate().map(|(i, c)| (c.name.clone(), i)).collect();
        let mut links = Vec::new();
        for conn in &description.connections {
            let find = |elem: &str, conn_name: &str, want: Causality| -> Result<(usize, u32, VarType)> {
                let &ci = index
                    .get(elem)
                    .ok_or_else(|| anyhow!("{}: connection names unknown element `{elem}`", path.display()))?;
                let d = &components[ci].instance.fmu.description;
                let v = d.variable(conn_name).ok_or_else(|| {
                    anyhow!("{}: {elem} has no variable `{conn_name}`", path.display())
                })?;
                if v.causality != want {
                    bail!("{}: {elem}.{conn_name} is {:?}, a connection needs {:?}", path.display(), v.causality, want);
                }
                Ok((ci, v.value_reference, v.var_type))
            };
            let (from, from_vr, from_ty) = find(&conn.start_element, &conn.start_connector, Causality::Output)?;
            let (to, to_vr, to_ty) = find(&conn.end_element, &conn.end_connector, Causality::Input)?;
            components[to].inputs.push(links.len());
            links.push(Link { from, from_vr, from_ty, to, to_vr, to_ty, value: 0.0 });
        }
        let order = gauss_seidel_order(&components, &links);
        let mut columns = Vec::new();
        for c in &components {
            let d = &c.instance.fmu.description;
            for vrs in [&c.outputs.real, &c.outputs.integer, &c.outputs.boolean] {
                for vr in vrs {
                    let v = d.variables.iter().find(|v| v.value_reference == *vr && v.causality == Causality::Output).unwrap();
                    columns.push(format!("{}.{}", c.name, v.name));
                }
            }
        }
        let start = opts.start.or(description.start_time).unwrap_or(0.0);
        let stop = opts.stop.or(description.stop_time).unwrap_or(start + 1.0);
        if !(opts.step > 0.0 && opts.step.is_finite()) {
            bail!("--step {} must be positive", opts.step);
        }
        if !(stop > start) {
            bail!("stop time {stop} must be after start time {start}");
        }
        let mut sim = Simulation {
            source,
            description,
            components,
            links,
            order,
            algorithm: opts.algorithm,
            time: start,
            start,
            stop,
            step: opts.step,
            steps_done: 0,
            threads: opts.threads.max(1),
            parallel_threshold_ns: opts.parallel_threshold_ns,
            columns,
            scratch_real: Vec::new(),
            scratch_int: Vec::new(),
        };
        for (name, h) in &opts.component_steps {
            let ratio = h / sim.step;
            let period = ratio.round();
            if !(period >= 1.0 && (ratio - period).abs() <= 1e-9 * ratio.max(1.0)) {
                bail!("component step {name}={h}: must be a positive integer multiple of the base step {}", sim.step);
            }
            let c = sim
                .components
                .iter_mut()
                .find(|c| &c.name == name)
                .ok_or_else(|| anyhow!("component step {name}={h}: no component `{name}`"))?;
            c.period = period as u64;
        }
        if sim.threads > 1 && sim.algorithm != Algorithm::Jacobi {
            bail!("--threads {} needs --algorithm jacobi (Gauss-Seidel steps components in order)", sim.threads);
        }
        let mut assignments: Vec<(String, String)> =
            sim.description.parameters.iter().map(|p| (p.name.clone(), p.value.clone())).collect();
        for s in &opts.sets {
            let (k, v) = s.split_once('=').ok_or_else(|| anyhow!("--set {s}: expected Component.variable=value"))?;
            assignments.push((k.trim().to_string(), v.trim().to_string()));
        }
        for c in sim.components.iter_mut() {
            c.instance.setup_experiment(start, Some(stop))?;
        }
        for (k, v) in assignments {
            sim.assign(&k, &v)?;
        }
        Ok(sim)
    }

    /// Sets `Component.variable` to `value` (parsed by the variable's type).
    pub fn assign(&mut self, key: &str, value: &str) -> Result<()> {
        let (comp, var) = key.split_once('.').ok_or_else(|| anyhow!("`{key}`: expected Component.variable"))?;
        let c = self
            .components
            .iter()
            .find(|c| c.name == comp)
            .ok_or_else(|| anyhow!("`{key}`: no component `{comp}`"))?;
        let v = c
            .instance
            .fmu
            .description
            .variable(var)
            .ok_or_else(|| anyhow!("`{key}`: {comp} has no variable `{var}`"))?
            .clone();
        let bad = || anyhow!("`{key}={value}`: not a valid {} value", v.var_type.as_str());
        let i = &c.instance;
        match v.var_type {
            VarType::Real => i.set_real(&[v.value_reference], &[value.parse::<f64>().map_err(|_| bad())?])?,
            VarType::Integer => i.set_integer(&[v.value_reference], &[value.parse::<i32>().map_err(|_| bad())?])?,
            VarType::Boolean => i.set_boolean(&[v.value_reference], &[parse_bool(value).ok_or_else(bad)? as i32])?,
            VarType::String => i.set_string(v.value_reference, value)?,
        }
        Ok(())
    }

    fn read_link(&self, l: &Link) -> Result<f64, FmuError> {
        self.components[l.from].instance.read_numeric(l.from_ty, l.from_vr)
    }

    /// Sets the inputs of component `ci` from the links' current values.
    fn apply_inputs(&mut self, ci: usize) -> Result<(), FmuError> {
        let c = &self.components[ci];
        if c.inputs.is_empty() {
            return Ok(());
        }
        self.scratch_real.clear();
        let mut vrs = Vec::with_capacity(c.inputs.len());
        for &li in &c.inputs {
            let l = &self.links[li];
            match l.to_ty {
                VarType::Real => {
                    vrs.push(l.to_vr);
                    self.scratch_real.push(l.value);
                }
                VarType::Integer => c.instance.set_integer(&[l.to_vr], &[to_value(l.to_ty, l.value) as i32])?,
                VarType::Boolean => c.instance.set_boolean(&[l.to_vr], &[(l.value != 0.0) as i32])?,
                VarType::String => {}
            }
        }
        if !vrs.is_empty() {
            c.instance.set_real(&vrs, &self.scratch_real)?;
        }
        Ok(())
    }

    fn refresh_links_into(&mut self, ci: usize) -> Result<(), FmuError> {
        let inputs = self.components[ci].inputs.clone();
        for li in inputs {
            let v = self.read_link(&self.links[li])?;
            self.links[li].value = to_value(self.links[li].to_ty, v);
        }
        Ok(())
    }

    fn refresh_all_links(&mut self) -> Result<(), FmuError> {
        for li in 0..self.links.len() {
            let v = self.read_link(&self.links[li])?;
            self.links[li].value = to_value(self.links[li].to_ty, v);
        }
        Ok(())
    }

    /// Initialization mode with output propagation until the connected values are consistent
    /// (at most 20 sweeps in Gauss-Seidel order), then exit.
    pub fn initialize(&mut self) -> Result<()> {
        for c in self.components.iter_mut() {
            c.instance.enter_initialization_mode()?;
        }
        let order = self.order.clone();
        let mut previous: Vec<f64> = vec![f64::NAN; self.links.len()];
        for _sweep in 0..20 {
            for &ci in &order {
                self.refresh_links_into(ci)?;
                self.apply_inputs(ci)?;
            }
            let now: Vec<f64> = self.links.iter().map(|l| l.value).collect();
            let settled = now.iter().zip(&previous).all(|(a, b)| a == b || (a - b).abs() <= 1e-12 * a.abs().max(1.0));
            previous = now;
            if settled {
                break;
            }
        }
        for c in self.components.iter_mut() {
            c.instance.exit_initialization_mode()?;
        }
        self.refresh_all_links()?;
        self.time = self.start;
        Ok(())
    }

    /// Number of macro steps from start to stop (the last may be shorter).
    pub fn total_steps(&self) -> u64 {
        ((self.stop - self.start) / self.step - 1e-9).ceil().max(1.0) as u64
    }

    /// Time at base step `k` (exact multiple of the step, clamped to the stop time).
    fn time_at(&self, k: u64) -> f64 {
        (self.start + k as f64 * self.step).min(self.stop)
    }

    /// One macro step; returns false when the stop time is reached.
    ///
    /// Multirate: a component with a communication step of `p` base steps steps at the start of
    /// each of its intervals, from `t` to `t + p h`, with the inputs current at `t` held over its
    /// step; its outputs (valid at the end of its interval) are held for the other components
    /// until its next step.
    pub fn step(&mut self) -> Result<bool> {
        let total = self.total_steps();
        let k = self.steps_done;
        if k >= total {
            return Ok(false);
        }
        let t = self.time_at(k);
        let span = |c: &Component, sim: &Simulation| -> f64 { sim.time_at((k + c.period).min(total)) - t };
        let active: Vec<usize> = (0..self.components.len()).filter(|&i| k % self.components[i].period == 0).collect();
        match self.algorithm {
            Algorithm::Jacobi => {
                for &ci in &active {
                    self.apply_inputs(ci)?;
                }
                let spans: Vec<f64> = active.iter().map(|&ci| span(&self.components[ci], self)).collect();
                let heavy = active
                    .iter()
                    .filter(|&&ci| self.components[ci].step_cost_ns >= self.parallel_threshold_ns)
                    .count();
                if self.threads > 1 && active.len() > 1 && heavy >= 2 {
                    let mut jobs: Vec<(&mut Component, f64)> = Vec::new();
                    let mut it = spans.iter();
                    for (i, c) in self.components.iter_mut().enumerate() {
                        if active.contains(&i) {
                            jobs.push((c, *it.next().expect("one span per active component")));
                        }
                    }
                    // Longest first, dealt round-robin, so the heavy components land on
                    // different threads.
                    jobs.sort_by(|a, b| b.0.step_cost_ns.total_cmp(&a.0.step_cost_ns));
                    let n = self.threads.min(jobs.len());
                    let mut buckets: Vec<Vec<(&mut Component, f64)>> = (0..n).map(|_| Vec::new()).collect();
                    for (k, job) in jobs.into_iter().enumerate() {
                        buckets[k % n].push(job);
                    }
                    let results: Vec<Result<(), FmuError>> = std::thread::scope(|s| {
                        let handles: Vec<_> = buckets
                            .into_iter()
                            .map(|bucket| {
                                s.spawn(move || -> Result<(), FmuError> {
                                    for (c, h) in bucket {
                                        timed_step(c, t, h)?;
                                    }
                                    Ok(())
                                })
                            })
                            .collect();
                        handles.into_iter().map(|h| h.join().expect("stepping thread panicked")).collect()
                    });
                    for r in results {
                        r?;
                    }
                } else {
                    for (&ci, &h) in active.iter().zip(&spans) {
                        timed_step(&mut self.components[ci], t, h)?;
                    }
                }
                self.refresh_all_links()?;
            }
            Algorithm::GaussSeidel => {
                let order = std::mem::take(&mut self.order);
                let r = (|| -> Result<(), FmuError> {
                    for &ci in order.iter().filter(|ci| active.contains(ci)) {
                        self.refresh_links_into(ci)?;
                        self.apply_inputs(ci)?;
                        let h = span(&self.components[ci], self);
                        timed_step(&mut self.components[ci], t, h)?;
                    }
                    Ok(())
                })();
                self.order = order;
                r?;
            }
        }
        self.steps_done += 1;
        self.time = self.time_at(k + 1);
        Ok(true)
    }

    /// Current values of all recorded outputs, in column order.
    pub fn record(&mut self, row: &mut Vec<f64>) -> Result<(), FmuError> {
        row.clear();
        row.push(self.time);
        for c in &self.components {
            let o = &c.outputs;
            if !o.real.is_empty() {
                self.scratch_real.resize(o.real.len(), 0.0);
                c.instance.get_real(&o.real, &mut self.scratch_real)?;
                row.extend_from_slice(&self.scratch_real);
            }
            for vrs in [&o.integer, &o.boolean] {
                if !vrs.is_empty() {
                    self.scratch_int.resize(vrs.len(), 0);
                    if std::ptr::eq(vrs, &o.integer) {
                        c.instance.get_integer(vrs, &mut self.scratch_int)?;
                    } else {
                        c.instance.get_boolean(vrs, &mut self.scratch_int)?;
                    }
                    row.extend(self.scratch_int.iter().map(|&x| x as f64));
                }
            }
        }
        Ok(())
    }

    /// Saves every component's FMU state; returns a token for [`Self::restore_state`].
    pub fn save_state(&mut self) -> Result<(usize, u64, f64)> {
        let mut idx = 0;
        for c in self.components.iter_mut() {
            idx = c.instance.save()?;
        }
        Ok((idx, self.steps_done, self.time))
    }

    pub fn restore_state(&mut self, token: (usize, u64, f64)) -> Result<()> {
        let (idx, steps, time) = token;
        for c in self.components.iter_mut() {
            c.instance.restore(idx, time)?;
        }
        self.steps_done = steps;
        self.time = time;
        self.refresh_all_links()?;
        Ok(())
    }

    pub fn terminate(&mut self) -> Result<()> {
        for c in self.components.iter_mut() {
            c.instance.terminate()?;
        }
        Ok(())
    }
}

/// `fmi2DoStep` of one component, updating its running mean step cost.
fn timed_step(c: &mut Component, t: f64, h: f64) -> Result<(), FmuError> {
    let t0 = std::time::Instant::now();
    c.instance.do_step(t, h)?;
    let ns = t0.elapsed().as_nanos() as f64;
    c.step_cost_ns = if c.step_cost_ns == 0.0 { ns } else { 0.9 * c.step_cost_ns + 0.1 * ns };
    Ok(())
}

/// Gauss-Seidel order: topological order of the connection graph without the edges that carry
/// outputs with no direct feedthrough; cycles are broken in declaration order.
fn gauss_seidel_order(components: &[Component], links: &[Link]) -> Vec<usize> {
    let n = components.len();
    let mut edges = vec![Vec::new(); n];
    let mut indeg = vec![0usize; n];
    for l in links {
        if l.from == l.to {
            continue;
        }
        let d = &components[l.from].instance.fmu.description;
        let pos = d.variables.iter().position(|v| v.value_reference == l.from_vr && v.var_type == l.from_ty);
        let feedthrough = pos
            .and_then(|p| d.outputs.iter().find(|(idx, _)| *idx == p + 1))
            .map(|(_, deps)| deps.as_ref().is_none_or(|ds| !ds.is_empty()))
            .unwrap_or(true);
        if feedthrough && !edges[l.from].contains(&l.to) {
            edges[l.from].push(l.to);
            indeg[l.to] += 1;
        }
    }
    let mut done = vec![false; n];
    let mut order = Vec::with_capacity(n);
    while order.len() < n {
        let next = (0..n).find(|&i| !done[i] && indeg[i] == 0).or_else(|| (0..n).find(|&i| !done[i])).unwrap();
        done[next] = true;
        order.push(next);
        for &j in &edges[next] {
            indeg[j] = indeg[j].saturating_sub(1);
        }
    }
    order
}

/// Minimum, maximum (with their times) and final value of each recorded column.
#[derive(Clone, Debug, Default)]
pub struct ColumnStats {
    pub min: f64,
    pub min_time: f64,
    pub max: f64,
    pub max_time: f64,
    pub last: f64,
}

/// Summary of a run: the statistics of every recorded output.
#[derive(Clone, Debug, Default)]
pub struct Summary {
    pub columns: Vec<String>,
    pub stats: Vec<ColumnStats>,
    pub rows: u64,
}

impl Summary {
    fn add(&mut self, row: &[f64]) {
        let t = row[0];
        if self.stats.is_empty() {
            self.stats = row[1..]
                .iter()
                .map(|&v| ColumnStats { min: v, min_time: t, max: v, max_time: t, last: v })
                .collect();
        }
        for (s, &v) in self.stats.iter_mut().zip(&row[1..]) {
            if v < s.min {
                s.min = v;
                s.min_time = t;
            }
            if v > s.max {
                s.max = v;
                s.max_time = t;
            }
            s.last = v;
        }
        self.rows += 1;
    }

    /// The summary as a markdown table.
    pub fn markdown(&self, title: &str) -> String {
        let mut out = format!("# {title}\n\n{} rows recorded.\n\n| output | min | at t (s) | max | at t (s) | final |\n|---|---|---|---|---|---|\n", self.rows);
        for (c, s) in self.columns.iter().zip(&self.stats) {
            out.push_str(&format!(
                "| {c} | {:.6e} | {} | {:.6e} | {} | {:.6e} |\n",
                s.min, s.min_time, s.max, s.max_time, s.last
            ));
        }
        out
    }
}

/// Runs a system to its stop time, writing CSV rows to `out` (if any) as it goes. On error the
/// rows written so far are flushed and the error names the FMU, call and time.
pub fn run(path: &Path, opts: &RunOptions, out: Option<&Path>, progress: bool) -> Result<Simulation> {
    run_with_summary(path, opts, out, progress).map(|(sim, _)| sim)
}

/// [`run`], also returning the statistics of every output over the recorded rows.
pub fn run_with_summary(path: &Path, opts: &RunOptions, out: Option<&Path>, progress: bool) -> Result<(Simulation, Summary)> {
    let mut sim = Simulation::load(path, opts)?;
    let mut writer = match out {
        Some(p) => {
            if let Some(dir) = p.parent() {
                if !dir.as_os_str().is_empty() {
                    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
                }
            }
            let mut w = csv::Writer::from_path(p).with_context(|| format!("creating {}", p.display()))?;
            let mut header = vec!["time".to_string()];
            header.extend(sim.columns.iter().cloned());
            w.write_record(&header)?;
            Some(w)
        }
        None => None,
    };
    let mut summary = Summary { columns: sim.columns.clone(), ..Default::default() };
    let result = (|| -> Result<()> {
        sim.initialize().with_context(|| format!("{}: initialization", path.display()))?;
        let every = match opts.output_interval {
            Some(dt) if dt > 0.0 => ((dt / sim.step).round() as u64).max(1),
            _ => 1,
        };
        let total = sim.total_steps();
        let bar = if progress && total > 1000 {
            let b = indicatif::ProgressBar::new(total);
            b.set_style(
                indicatif::ProgressStyle::with_template("{bar:40} {percent:>3}% t = {msg} s, eta {eta}")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            Some(b)
        } else {
            None
        };
        let mut row = Vec::new();
        let mut fmt = Vec::new();
        let summary = &mut summary;
        let mut write_row = |sim: &mut Simulation, w: &mut Option<csv::Writer<std::fs::File>>| -> Result<()> {
            sim.record(&mut row)?;
            summary.add(&row);
            if let Some(w) = w.as_mut() {
                fmt.clear();
                fmt.extend(row.iter().map(|x| format!("{x:?}")));
                w.write_record(&fmt)?;
            }
            Ok(())
        };
        write_row(&mut sim, &mut writer)?;
        let mut k = 0u64;
        while sim.step().with_context(|| format!("{}: macro step from t = {} s", path.display(), sim.time))? {
            k += 1;
            if k % every == 0 || k == total {
                write_row(&mut sim, &mut writer)?;
            }
            if let Some(b) = &bar {
                if k % (total / 200).max(1) == 0 {
                    b.set_position(k);
                    b.set_message(format!("{:.1}", sim.time));
                }
            }
        }
        if let Some(b) = bar {
            b.finish_and_clear();
        }
        sim.terminate()?;
        Ok(())
    })();
    if let Some(mut w) = writer {
        let _ = w.flush();
    }
    result.map(|_| (sim, summary))
}
