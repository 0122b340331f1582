//! An execution: one instantiated system ([`CoupledSystem`]), one coupling algorithm and a list
//! of observers.

use crate::algorithm::{CouplingAlgorithm, GaussSeidel, Jacobi};
use crate::component::{Component, FmuError};
use crate::coupled::Link;
pub use crate::coupled::{CoupledSystem, Interruption, Ports, Slot};
use crate::manipulator::Scenario;
use crate::observer::{Observer, Row, TypedValues};
use crate::option_error;
use crate::scenario::FiredEvent;
use crate::system::RunOption::{Algorithm as AlgorithmOption, Force, OutputInterval, Sets, Step, Threads};
use crate::system::{set_value, Algorithm, InitOrder, InitPattern, LoadedSystem, RunOptions, MAX_STEPS};
use crate::time::to_ticks;
use anyhow::{anyhow, bail, Context, Result};
use model_description::VarType;

/// Most initialization sweeps of [`InitPattern::Iterate`]: the project's systems settle in 2–7.
pub const INIT_SWEEPS: usize = 20;
/// Initialization has settled when no connected input moved by more than this, relative to its
/// size (absolute below 1), in the last sweep.
pub const INIT_TOLERANCE: f64 = 1e-12;

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub struct RunEnd {
    /// Last simulated time reached.
    pub time: f64,
    pub steps: u64,
    /// Set when a component ended the run early (FMI 2 `fmi2Terminated`).
    pub early_end: Option<Interruption>,
}

/// A token for [`Execution::restore_state`]: `(state index, macro steps done, time)`.
pub type StateToken = (usize, u64, f64);

/// The whole state of an execution as plain data ([`Execution::save_serialized`]): the schedule
/// position (macro steps done, time, whether a component ended the run) and every component's
/// serialised state, in component order. The outputs the components hold between their steps
/// (multirate) are read back from the restored components.
#[derive(Clone, Debug, PartialEq)]
pub struct SerializedExecution {
    pub steps_done: u64,
    pub time: f64,
    pub ended: bool,
    pub components: Vec<Vec<u8>>,
}

/// One system, one algorithm, a list of observers.
pub struct Execution {
    system: CoupledSystem,
    algorithm: Box<dyn CouplingAlgorithm>,
    observers: Vec<Box<dyn Observer>>,
    intervals: Vec<u64>,
    /// The last step each observer was given.
    notified: Vec<u64>,
    columns: Vec<String>,
    values: Vec<f64>,
    /// The recorded values by type (what observers read through [`Row::value`]).
    typed: TypedValues,
    active: Vec<usize>,
    steps_done: u64,
    time: f64,
    state: Phase,
    early_end: Option<Interruption>,
    /// The scenario events of the run (none: nothing to check per step).
    scenario: Option<Scenario>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    Instantiated,
    Running,
    Ended,
    Terminated,
}

impl LoadedSystem {
    /// Fresh instances of every component, set up for the run of `opts`, with the system's
    /// parameters and `opts.sets` applied: an [`Execution`] in the Instantiated state with the
    /// algorithm `opts` asks for and no observers.
    pub fn instantiate(&self, opts: &RunOptions) -> Result<Execution> {
        Execution::new(self, opts)
    }
}

// An execution moves to a worker thread.
const _: fn() = || {
    fn movable<T: Send>() {}
    movable::<Execution>();
};

impl Execution {
    pub(crate) fn new(sys: &LoadedSystem, opts: &RunOptions) -> Result<Execution> {
        let st = &sys.structure;
        let start = opts.start.or(st.start_time).unwrap_or(0.0);
        let stop = opts.stop.or(st.stop_time).unwrap_or(start + 1.0);
        if !(opts.step > 0.0 && opts.step.is_finite()) {
            return Err(option_error!(Step, format!(" {} must be positive", opts.step)).into());
        }
        if stop.partial_cmp(&start) != Some(std::cmp::Ordering::Greater) {
            bail!("stop time {stop} must be after start time {start}");
        }
        if opts.threads == 0 {
            return Err(option_error!(Threads, " 0: at least one thread is needed").into());
        }
        if let Some(dt) = opts.output_interval {
            if !(dt > 0.0 && dt.is_finite()) {
                return Err(option_error!(OutputInterval, format!(" {dt} must be positive")).into());
            }
        }
        if !start.is_finite() || !stop.is_finite() {
            bail!("start {start} and stop {stop} must be finite");
        }
        // The schedule in ticks; the options must be whole nanoseconds apart.
        let (start_ticks, stop_ticks, h_ticks) = match (to_ticks(start), to_ticks(stop), to_ticks(opts.step)) {
            (Some(a), Some(b), Some(h)) if h > 0 && b > a => (a, b, h),
            _ => bail!(
                "start {start}, stop {stop} and step {} s must be within ±292 years, the step and the run at least 1 ns",
                opts.step
            ),
        };
        let run_ticks = stop_ticks - start_ticks;
        let steps = run_ticks as f64 / h_ticks as f64;
        if steps > MAX_STEPS && !opts.force {
            return Err(option_error!(
                Step,
                format!(
                    " {} from {start} to {stop} s takes {steps:.3e} macro steps, more than {MAX_STEPS:.0e}; pass ",
                    opts.step
                ),
                Force,
                " to run it anyway"
            )
            .into());
        }
        if opts.threads > 1 && opts.algorithm != Algorithm::Jacobi {
            return Err(option_error!(
                Threads,
                format!(" {} needs ", opts.threads),
                AlgorithmOption,
                " jacobi (Gauss-Seidel steps components in order)"
            )
            .into());
        }
        let mut periods = vec![1u64; st.components.len()];
        for (name, h) in &opts.component_steps {
            let period = match to_ticks(*h) {
                Some(t) if t >= h_ticks && t % h_ticks == 0 => t / h_ticks,
                _ => bail!(
                    "component step {name}={h}: must be a positive integer multiple of the base step {}",
                    opts.step
                ),
            };
            let ci =
                sys.component_index(name).ok_or_else(|| anyhow!("component step {name}={h}: no component `{name}`"))?;
            if period * h_ticks > run_ticks {
                bail!("component step {name}={h} is longer than the run ({start} to {stop} s)");
            }
            periods[ci] = period as u64;
        }
        let mut sets = Vec::new();
        for s in &opts.sets {
            let (k, v) = s.split_once('=').ok_or_else(|| {
                anyhow::Error::from(option_error!(Sets, format!(" {s}: expected Component.variable=value")))
            })?;
            sets.push(sys.parameter(k.trim(), v.trim())?);
        }
        let mut slots = Vec::with_capacity(st.components.len());
        let mut columns = Vec::new();
        for (ci, decl) in st.components.iter().enumerate() {
            let model = &sys.models[decl.model];
            let component = model
                .instantiate(&decl.name, opts.echo_fmu_log)
                .with_context(|| format!("{}: component {}", sys.path.display(), decl.name))?;
            let mut recorded = Ports::default();
            let iface = model.interface();
            for ty in [VarType::Real, VarType::Integer, VarType::Boolean] {
                for v in iface.outputs().filter(|v| v.var_type == ty) {
                    recorded.push(ty, v.value_reference);
                    columns.push(format!("{}.{}", decl.name, v.name));
                }
            }
            slots.push(Slot {
                name: decl.name.clone(),
                component,
                period: periods[ci],
                step_cost_ns: 0.0,
                profile_ns: 0,
                steps: 0,
                inputs: Ports::default(),
                outputs: Ports::default(),
                recorded,
                links_in: Vec::new(),
                producers: Vec::new(),
                overrides: Vec::new(),
            });
        }
        for c in &st.connections {
            let from_pos = slots[c.from].outputs.slot(c.var_type, c.from_vr);
            let to = &mut slots[c.to];
            let to_pos = to.inputs.slot(c.var_type, c.to_vr);
            to.links_in.push(Link { from: c.from, from_pos, to_pos, ty: c.var_type });
            if !to.producers.contains(&c.from) {
                to.producers.push(c.from);
            }
        }
        // Whole base steps, and one shorter step to the stop time when they do not reach it.
        let full = (run_ticks / h_ticks) as u64;
        let total = full + u64::from(run_ticks % h_ticks != 0);
        let threads = opts.threads.max(1);
        let order = sys.gauss_seidel_order();
        let init_order = match opts.init_order {
            InitOrder::Graph => order.clone(),
            InitOrder::Declared => (0..order.len()).collect(),
            InitOrder::Reverse => order.iter().rev().copied().collect(),
        };
        let mut typed = TypedValues::default();
        for s in &slots {
            let (r, i, b) = (typed.reals.len(), typed.integers.len(), typed.booleans.len());
            typed.columns.extend((0..s.recorded.real.len()).map(|k| (VarType::Real, r + k)));
            typed.columns.extend((0..s.recorded.integer.len()).map(|k| (VarType::Integer, i + k)));
            typed.columns.extend((0..s.recorded.boolean.len()).map(|k| (VarType::Boolean, b + k)));
            typed.reals.resize(r + s.recorded.real.len(), 0.0);
            typed.integers.resize(i + s.recorded.integer.len(), 0);
            typed.booleans.resize(b + s.recorded.boolean.len(), false);
        }
        let mut system = CoupledSystem {
            slots,
            order,
            init: opts.init,
            init_order,
            start,
            stop,
            h: opts.step,
            total,
            full,
            timed: opts.profile || (threads > 1 && opts.parallel_threshold_ns > 0.0),
            may_restore: false,
            interruption: None,
        };
        let scenario = if opts.events.is_empty() {
            None
        } else {
            Some(Scenario::resolve(&opts.events, sys, &mut system).context("scenario")?)
        };
        let algorithm: Box<dyn CouplingAlgorithm> = match opts.algorithm {
            Algorithm::GaussSeidel => Box::new(GaussSeidel::default()),
            Algorithm::Jacobi => Box::new(Jacobi { threads, parallel_threshold_ns: opts.parallel_threshold_ns }),
        };
        let n_values = columns.len();
        let mut e = Execution {
            system,
            algorithm,
            observers: Vec::new(),
            intervals: Vec::new(),
            notified: Vec::new(),
            columns,
            values: vec![0.0; n_values],
            typed,
            active: Vec::with_capacity(st.components.len()),
            steps_done: 0,
            time: start,
            state: Phase::Instantiated,
            early_end: None,
            scenario,
        };
        for s in e.system.slots.iter_mut() {
            s.component.setup_experiment(start, Some(stop))?;
        }
        for p in st.parameters.iter().chain(&sets) {
            let c = e.system.slots[p.component].component.as_mut();
            set_value(c, p.value_reference, &p.value).with_context(|| format!("setting {}", p.name))?;
        }
        Ok(e)
    }

    /// Replaces the coupling algorithm (before [`Self::initialize`]).
    pub fn set_algorithm(&mut self, algorithm: Box<dyn CouplingAlgorithm>) {
        self.algorithm = algorithm;
    }
    /// Adds an observer (before [`Self::initialize`], or it misses the initial values).
    pub fn add_observer(&mut self, observer: Box<dyn Observer>) {
        self.observers.push(observer);
    }
    /// Takes the observers back (e.g. after a run).
    pub fn take_observers(&mut self) -> Vec<Box<dyn Observer>> {
        self.intervals.clear();
        std::mem::take(&mut self.observers)
    }
    /// Column names `Component.variable` of the recorded outputs, in value order.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }
    /// The instantiated system.
    pub fn system(&self) -> &CoupledSystem {
        &self.system
    }
    pub fn system_mut(&mut self) -> &mut CoupledSystem {
        &mut self.system
    }
    /// Current simulated time.
    pub fn time(&self) -> f64 {
        self.time
    }
    pub fn start(&self) -> f64 {
        self.system.start
    }
    pub fn stop(&self) -> f64 {
        self.system.stop
    }
    pub fn step_size(&self) -> f64 {
        self.system.h
    }
    pub fn total_steps(&self) -> u64 {
        self.system.total
    }
    pub fn steps_done(&self) -> u64 {
        self.steps_done
    }
    /// Set when a component ended the run before the stop time.
    pub fn early_end(&self) -> Option<&Interruption> {
        self.early_end.as_ref()
    }
    /// The scenario events fired so far ([`RunOptions::events`]), in firing order.
    pub fn fired_events(&self) -> &[FiredEvent] {
        self.scenario.as_ref().map_or(&[], |s| s.log())
    }

    /// Sets `Component.variable` to `value` (parsed by the variable's type).
    pub fn assign(&mut self, loaded: &LoadedSystem, key: &str, value: &str) -> Result<()> {
        let p = loaded.parameter(key, value)?;
        set_value(self.system.slots[p.component].component.as_mut(), p.value_reference, &p.value)?;
        Ok(())
    }

    /// Gathers every recorded output into `self.values`.
    fn gather(&mut self) -> Result<(), FmuError> {
        let mut at = 0;
        let (mut r, mut i, mut b) = (0, 0, 0);
        let t = &mut self.typed;
        for s in self.system.slots.iter_mut() {
            let n = s.recorded.len();
            if n > 0 {
                s.recorded.get(s.component.as_mut())?;
                s.recorded.write_f64(&mut self.values[at..at + n]);
                at += n;
                let p = &s.recorded;
                t.reals[r..r + p.real.len()].copy_from_slice(&p.real);
                t.integers[i..i + p.integer.len()].copy_from_slice(&p.integer);
                t.booleans[b..b + p.boolean.len()].copy_from_slice(&p.boolean);
                (r, i, b) = (r + p.real.len(), i + p.integer.len(), b + p.boolean.len());
            }
        }
        Ok(())
    }

    /// Current values of all recorded outputs, `row[0]` being the time.
    pub fn record(&mut self, row: &mut Vec<f64>) -> Result<(), FmuError> {
        self.gather()?;
        row.clear();
        row.push(self.time);
        row.extend_from_slice(&self.values);
        Ok(())
    }

    /// Initialization mode with output propagation as [`RunOptions::init`] says (by default until
    /// the connected values are consistent: at most [`INIT_SWEEPS`] sweeps in the initialization
    /// order, settled when no input moves by more than [`INIT_TOLERANCE`] relative), then exit;
    /// the observers see the initial values.
    pub fn initialize(&mut self) -> Result<()> {
        if self.state != Phase::Instantiated {
            bail!("initialize: the system is already initialized");
        }
        let sys = &mut self.system;
        for s in sys.slots.iter_mut() {
            s.component.enter_initialization_mode()?;
        }
        let order = sys.init_order.clone();
        let sweeps = match sys.init {
            InitPattern::Iterate => INIT_SWEEPS,
            InitPattern::Once => 1,
            InitPattern::None => 0,
        };
        let snapshot = |sys: &CoupledSystem| -> Vec<f64> {
            let mut v = Vec::new();
            for s in &sys.slots {
                let mut buf = vec![0.0; s.inputs.len()];
                s.inputs.write_f64(&mut buf);
                v.extend(buf);
            }
            v
        };
        let mut previous = vec![f64::NAN; snapshot(sys).len()];
        for _sweep in 0..sweeps {
            for &ci in &order {
                for pi in 0..sys.slots[ci].producers.len() {
                    let p = sys.slots[ci].producers[pi];
                    sys.fetch_outputs(p)?;
                }
                sys.transfer_inputs(ci)?;
            }
            let now = snapshot(sys);
            let settled =
                now.iter().zip(&previous).all(|(a, b)| a == b || (a - b).abs() <= INIT_TOLERANCE * a.abs().max(1.0));
            previous = now;
            if settled {
                break;
            }
        }
        for s in sys.slots.iter_mut() {
            s.component.exit_initialization_mode()?;
        }
        sys.fetch_all_outputs()?;
        self.algorithm.prepare(&self.system)?;
        self.time = self.system.start;
        self.state = Phase::Running;
        self.intervals = self.observers.iter().map(|o| o.interval().max(1)).collect();
        self.notified = vec![0; self.observers.len()];
        if !self.observers.is_empty() {
            self.gather()?;
            for o in self.observers.iter_mut() {
                let row = Row { time: self.time, columns: &self.columns, values: &self.values, typed: &self.typed };
                o.initialized_row(&row)?;
            }
        }
        Ok(())
    }

    /// One macro step; returns false when the stop time was reached before, or a component
    /// ended the run early during this step (see [`Self::early_end`]).
    ///
    /// Multirate: a component with a communication step of `p` base steps steps at the start of
    /// each of its intervals, from `t` to `t + p h`, with the inputs current at `t` held over its
    /// step; its outputs (valid at the end of its interval) are held for the other components
    /// until its next step.
    pub fn step(&mut self) -> Result<bool> {
        if self.state != Phase::Running {
            return Ok(false);
        }
        let k = self.steps_done;
        if k >= self.system.total {
            return Ok(false);
        }
        if let Some(sc) = self.scenario.as_mut() {
            sc.fire(&mut self.system, k)?;
        }
        let mut active = std::mem::take(&mut self.active);
        active.clear();
        active.extend((0..self.system.slots.len()).filter(|&ci| k.is_multiple_of(self.system.slots[ci].period)));
        let r = self.algorithm.step(&mut self.system, k, &active);
        self.active = active;
        let complete = r?;
        if !complete {
            return self.interrupted(k);
        }
        self.steps_done += 1;
        self.time = self.system.time_at(k + 1);
        let last = self.steps_done == self.system.total;
        self.notify(last)?;
        Ok(true)
    }

    fn notify(&mut self, last: bool) -> Result<()> {
        let n = self.steps_done;
        if self.observers.is_empty() || !(last || self.intervals.iter().any(|&i| n.is_multiple_of(i))) {
            return Ok(());
        }
        self.gather()?;
        for ((o, &i), seen) in self.observers.iter_mut().zip(&self.intervals).zip(self.notified.iter_mut()) {
            if *seen != n && (last || n.is_multiple_of(i)) {
                let row = Row { time: self.time, columns: &self.columns, values: &self.values, typed: &self.typed };
                o.step_row(n, &row)?;
                *seen = n;
            }
        }
        Ok(())
    }

    fn interrupted(&mut self, k: u64) -> Result<bool> {
        let what = self.system.interruption.take().expect("a component that did not complete its step");
        match &what {
            Interruption::Terminated { time, .. } => {
                // Ended within the step: a last row at that time; ended at its start: the run
                // ends with the step before (its row is given to observers that missed it).
                if *time > self.system.time_at(k) {
                    self.time = *time;
                    self.steps_done = k + 1;
                } else {
                    self.time = self.system.time_at(k);
                    self.steps_done = k;
                }
                self.state = Phase::Ended;
                self.early_end = Some(what);
                self.notify(true)?;
                Ok(false)
            }
            Interruption::Discarded { .. } => {
                self.time = self.system.time_at(k);
                bail!("{what}")
            }
        }
    }

    /// Runs to the stop time (initializing first if needed), then terminates the components;
    /// every observer's [`Observer::finished`] is called, also when the run fails.
    pub fn run(&mut self) -> Result<RunEnd> {
        let r = (|| -> Result<()> {
            if self.state == Phase::Instantiated {
                self.initialize().context("initialization")?;
            }
            while self.step().with_context(|| format!("macro step from t = {} s", self.time))? {}
            self.terminate()
        })();
        let t = self.time;
        let mut fin = Ok(());
        for o in self.observers.iter_mut() {
            let f = o.finished(t);
            if fin.is_ok() {
                fin = f;
            }
        }
        r?;
        fin?;
        Ok(RunEnd { time: self.time, steps: self.steps_done, early_end: self.early_end.clone() })
    }

    /// Saves every component's state; returns a token for [`Self::restore_state`]. From now on
    /// components step with `noSetFMUStatePriorToCurrentPoint = fmi2False`.
    pub fn save_state(&mut self) -> Result<StateToken> {
        self.system.may_restore = true;
        let mut idx = 0;
        for s in self.system.slots.iter_mut() {
            idx = s.component.save_state()?;
        }
        Ok((idx, self.steps_done, self.time))
    }

    /// Restores the state saved under `token`; the observers are told.
    pub fn restore_state(&mut self, token: StateToken) -> Result<()> {
        let (idx, steps, time) = token;
        for s in self.system.slots.iter_mut() {
            s.component.restore_state(idx, time)?;
        }
        self.steps_done = steps;
        self.time = time;
        if let Some(sc) = self.scenario.as_mut() {
            sc.rewind(&mut self.system, steps);
        }
        for seen in self.notified.iter_mut() {
            *seen = (*seen).min(steps);
        }
        self.system.fetch_all_outputs()?;
        if self.state == Phase::Ended {
            self.state = Phase::Running;
            self.early_end = None;
        }
        for o in self.observers.iter_mut() {
            o.state_restored(time)?;
        }
        Ok(())
    }

    /// The state of the running execution as bytes per component ([`SerializedExecution`]);
    /// from now on components step with `noSetFMUStatePriorToCurrentPoint = fmi2False`.
    pub fn save_serialized(&mut self) -> Result<SerializedExecution> {
        if !matches!(self.state, Phase::Running | Phase::Ended) {
            bail!("save_serialized: the system is not initialized (or already terminated)");
        }
        self.system.may_restore = true;
        let mut components = Vec::with_capacity(self.system.slots.len());
        for s in self.system.slots.iter_mut() {
            components.push(s.component.serialize_state()?);
        }
        Ok(SerializedExecution {
            steps_done: self.steps_done,
            time: self.time,
            ended: self.state == Phase::Ended,
            components,
        })
    }

    /// Makes a state from [`Self::save_serialized`] of an execution of the same system and
    /// options current; the observers are told.
    pub fn restore_serialized(&mut self, saved: &SerializedExecution) -> Result<()> {
        if !matches!(self.state, Phase::Running | Phase::Ended) {
            bail!("restore_serialized: the system is not initialized (or already terminated)");
        }
        if saved.components.len() != self.system.slots.len() {
            bail!(
                "restore_serialized: the state holds {} components, the system has {}",
                saved.components.len(),
                self.system.slots.len()
            );
        }
        if saved.steps_done > self.system.total {
            bail!("restore_serialized: {} macro steps done, the run has {}", saved.steps_done, self.system.total);
        }
        for (s, bytes) in self.system.slots.iter_mut().zip(&saved.components) {
            s.component.deserialize_state(bytes, saved.time)?;
        }
        self.steps_done = saved.steps_done;
        self.time = saved.time;
        for seen in self.notified.iter_mut() {
            *seen = (*seen).min(saved.steps_done);
        }
        self.system.fetch_all_outputs()?;
        self.state = if saved.ended { Phase::Ended } else { Phase::Running };
        if !saved.ended {
            self.early_end = None;
        }
        for o in self.observers.iter_mut() {
            o.state_restored(saved.time)?;
        }
        Ok(())
    }

    /// Component `ci` (in the order of [`LoadedSystem::structure`]'s components), e.g. to set an
    /// input no connection feeds.
    pub fn component_mut(&mut self, ci: usize) -> Option<&mut dyn Component> {
        self.system.slots.get_mut(ci).map(|s| s.component.as_mut() as &mut dyn Component)
    }

    /// `fmi2Terminate` of every component (once).
    pub fn terminate(&mut self) -> Result<()> {
        if self.state == Phase::Terminated {
            return Ok(());
        }
        self.state = Phase::Terminated;
        for s in self.system.slots.iter_mut() {
            s.component.terminate()?;
        }
        Ok(())
    }

    /// Per component: name, steps taken, total step wall time (ns; measured only with
    /// [`RunOptions::profile`]).
    pub fn profile(&self) -> Vec<(String, u64, u128)> {
        self.system.slots.iter().map(|s| (s.name.clone(), s.steps, s.profile_ns)).collect()
    }
}
