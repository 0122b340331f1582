//! The instantiated system: per component its instance, the value references of its connected
//! inputs and outputs and of its recorded outputs with their value buffers, all precomputed, so
//! that a macro step allocates nothing and makes one get/set call per component, type and
//! direction. Coupling algorithms drive it through [`CoupledComponents`].

use crate::algorithm::CoupledComponents;
use crate::component::{Component, FmuError, StepResult};
use crate::system::{InitPattern, Value};
use model_description::VarType;

/// Value references and value buffers of one group of variables of a component, by type.
#[derive(Clone, Debug, Default)]
pub struct Ports {
    pub real_vr: Vec<u32>,
    pub real: Vec<f64>,
    pub integer_vr: Vec<u32>,
    pub integer: Vec<i32>,
    pub boolean_vr: Vec<u32>,
    pub boolean: Vec<bool>,
}

impl Ports {
    /// Position of `vr` of type `ty`, added if new.
    pub(crate) fn slot(&mut self, ty: VarType, vr: u32) -> usize {
        let vrs = match ty {
            VarType::Real => &mut self.real_vr,
            VarType::Integer => &mut self.integer_vr,
            _ => &mut self.boolean_vr,
        };
        if let Some(p) = vrs.iter().position(|&v| v == vr) {
            return p;
        }
        vrs.push(vr);
        let p = vrs.len() - 1;
        match ty {
            VarType::Real => self.real.push(0.0),
            VarType::Integer => self.integer.push(0),
            _ => self.boolean.push(false),
        }
        p
    }
    /// Adds `vr` of type `ty` (duplicates kept: aliases are recorded under each name).
    pub(crate) fn push(&mut self, ty: VarType, vr: u32) {
        match ty {
            VarType::Real => {
                self.real_vr.push(vr);
                self.real.push(0.0)
            }
            VarType::Integer => {
                self.integer_vr.push(vr);
                self.integer.push(0)
            }
            _ => {
                self.boolean_vr.push(vr);
                self.boolean.push(false)
            }
        }
    }
    pub(crate) fn len(&self) -> usize {
        self.real.len() + self.integer.len() + self.boolean.len()
    }
    pub(crate) fn set(&self, c: &mut dyn Component) -> Result<(), FmuError> {
        if !self.real_vr.is_empty() {
            c.set_real(&self.real_vr, &self.real)?;
        }
        if !self.integer_vr.is_empty() {
            c.set_integer(&self.integer_vr, &self.integer)?;
        }
        if !self.boolean_vr.is_empty() {
            c.set_boolean(&self.boolean_vr, &self.boolean)?;
        }
        Ok(())
    }
    pub(crate) fn get(&mut self, c: &mut dyn Component) -> Result<(), FmuError> {
        if !self.real_vr.is_empty() {
            c.get_real(&self.real_vr, &mut self.real)?;
        }
        if !self.integer_vr.is_empty() {
            c.get_integer(&self.integer_vr, &mut self.integer)?;
        }
        if !self.boolean_vr.is_empty() {
            c.get_boolean(&self.boolean_vr, &mut self.boolean)?;
        }
        Ok(())
    }
    /// Values as f64 in the order reals, integers, booleans.
    pub(crate) fn write_f64(&self, out: &mut [f64]) {
        let (r, rest) = out.split_at_mut(self.real.len());
        r.copy_from_slice(&self.real);
        let (i, b) = rest.split_at_mut(self.integer.len());
        for (o, &x) in i.iter_mut().zip(&self.integer) {
            *o = x as f64;
        }
        for (o, &x) in b.iter_mut().zip(&self.boolean) {
            *o = x as i32 as f64;
        }
    }
}

/// Where a connection's value is: position in the producer's output ports and in the consumer's
/// input ports (same type at both ends).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Link {
    pub(crate) from: usize,
    pub(crate) from_pos: usize,
    pub(crate) to_pos: usize,
    pub(crate) ty: VarType,
}

/// One instantiated component with its precomputed ports.
pub struct Slot {
    pub name: String,
    pub component: Box<dyn Component>,
    /// Communication step in base steps (1 = every macro step).
    pub period: u64,
    /// Running mean of this component's step wall time (ns), measured only when needed (parallel
    /// Jacobi or a profile).
    pub step_cost_ns: f64,
    /// Total step wall time (ns) and number of steps, with a profile.
    pub profile_ns: u128,
    pub steps: u64,
    pub(crate) inputs: Ports,
    pub(crate) outputs: Ports,
    pub(crate) recorded: Ports,
    /// Links ending at this component.
    pub(crate) links_in: Vec<Link>,
    /// Producers of this component's inputs (distinct).
    pub(crate) producers: Vec<usize>,
    /// Connected inputs a scenario event overrides: (type, position in `inputs`, value), written
    /// over the connections' values at every exchange.
    pub(crate) overrides: Vec<(VarType, usize, Value)>,
}

impl Slot {
    /// Overrides the connected input at `pos` of type `ty` with `value`, or ends its override.
    pub(crate) fn set_override(&mut self, ty: VarType, pos: usize, value: Option<&Value>) {
        self.overrides.retain(|(t, p, _)| !(*t == ty && *p == pos));
        if let Some(v) = value {
            self.overrides.push((ty, pos, v.clone()));
        }
    }
}

/// Why a run ended before its stop time, as a component asked.
#[derive(Clone, Debug, PartialEq)]
pub enum Interruption {
    /// The component asked to end the simulation at `time` (FMI 2 `fmi2Terminated`).
    Terminated { component: String, time: f64, messages: Vec<String> },
    /// The component discarded the step from `time`.
    Discarded { component: String, time: f64, step: f64, last_successful_time: Option<f64>, messages: Vec<String> },
}

impl std::fmt::Display for Interruption {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let log = |m: &[String]| {
            if m.is_empty() {
                String::new()
            } else {
                format!("\n  FMU log: {}", m.join("\n  FMU log: "))
            }
        };
        match self {
            Interruption::Terminated { component, time, messages } => write!(
                f,
                "{component} asked to end the simulation at t = {time} s (fmi2DoStep returned fmi2Discard with fmi2Terminated); the run ended there{}",
                log(messages)
            ),
            Interruption::Discarded { component, time, step, last_successful_time, messages } => {
                let reached = last_successful_time.map(|t| format!(" (it reached t = {t} s)")).unwrap_or_default();
                write!(f, "{component}: fmi2DoStep returned fmi2Discard at t = {time} s for a step of {step} s{reached}{}", log(messages))
            }
        }
    }
}

/// An instantiated system: components with their ports, the connections and the fixed-step
/// schedule (base step `h`, per-component periods for multirate).
pub struct CoupledSystem {
    pub(crate) slots: Vec<Slot>,
    pub(crate) order: Vec<usize>,
    pub(crate) init: InitPattern,
    pub(crate) init_order: Vec<usize>,
    pub(crate) start: f64,
    pub(crate) stop: f64,
    pub(crate) h: f64,
    pub(crate) total: u64,
    /// Number of whole base steps from start to stop (`total`, or one less when the last step
    /// is shorter).
    pub(crate) full: u64,
    pub(crate) timed: bool,
    /// Whether a saved state may still be restored (then `fmi2DoStep` gets
    /// `noSetFMUStatePriorToCurrentPoint = fmi2False`).
    pub(crate) may_restore: bool,
    pub(crate) interruption: Option<Interruption>,
}

impl CoupledSystem {
    /// Number of components.
    pub fn len(&self) -> usize {
        self.slots.len()
    }
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }
    pub fn name(&self, ci: usize) -> &str {
        &self.slots[ci].name
    }
    /// Gauss-Seidel order of the components (see [`crate::system::LoadedSystem::gauss_seidel_order`]).
    pub fn gauss_seidel_order(&self) -> &[usize] {
        &self.order
    }
    /// Base communication step.
    pub fn base_step(&self) -> f64 {
        self.h
    }
    /// Communication step of component `ci` in base steps.
    pub fn period(&self, ci: usize) -> u64 {
        self.slots[ci].period
    }
    /// Number of macro steps from start to stop (the last may be shorter).
    pub fn total_steps(&self) -> u64 {
        self.total
    }
    /// Time at base step `k`: `start + k h` (no accumulated sum, so no drift), clamped to the
    /// stop time.
    #[inline]
    pub fn time_at(&self, k: u64) -> f64 {
        (self.start + k as f64 * self.h).min(self.stop)
    }
    /// Whether component `ci` steps at macro step `k` (multirate schedule).
    #[inline]
    pub fn is_active(&self, ci: usize, k: u64) -> bool {
        k.is_multiple_of(self.slots[ci].period)
    }
    /// Communication step of component `ci` starting at macro step `k`: exactly its period
    /// times the base step (the same value on every step, so that FMUs caching per step size
    /// hit), except a last step that ends at the stop time when the run is not a whole number
    /// of steps.
    #[inline]
    pub fn span(&self, ci: usize, k: u64) -> f64 {
        let p = self.slots[ci].period;
        if k + p <= self.full {
            p as f64 * self.h
        } else {
            self.stop - self.time_at(k)
        }
    }

    /// Copies the latest gathered outputs of `ci`'s producers into `ci`'s input buffers, then
    /// the values of the inputs a scenario overrides.
    #[inline]
    pub fn fill_inputs(&mut self, ci: usize) {
        for j in 0..self.slots[ci].links_in.len() {
            let l = self.slots[ci].links_in[j];
            let o = &self.slots[l.from].outputs;
            match l.ty {
                VarType::Real => {
                    let v = o.real[l.from_pos];
                    self.slots[ci].inputs.real[l.to_pos] = v;
                }
                VarType::Integer => {
                    let v = o.integer[l.from_pos];
                    self.slots[ci].inputs.integer[l.to_pos] = v;
                }
                _ => {
                    let v = o.boolean[l.from_pos];
                    self.slots[ci].inputs.boolean[l.to_pos] = v;
                }
            }
        }
        let s = &mut self.slots[ci];
        for (_, pos, v) in &s.overrides {
            match *v {
                Value::Real(x) => s.inputs.real[*pos] = x,
                Value::Integer(x) => s.inputs.integer[*pos] = x,
                Value::Boolean(x) => s.inputs.boolean[*pos] = x,
                // Refused when the scenario is resolved.
                Value::String(_) => {}
            }
        }
    }

    /// Sets `ci`'s input buffers on the component.
    #[inline]
    pub fn apply_inputs(&mut self, ci: usize) -> Result<(), FmuError> {
        let s = &mut self.slots[ci];
        s.inputs.set(s.component.as_mut())
    }

    /// [`Self::fill_inputs`] then [`Self::apply_inputs`].
    #[inline]
    pub fn transfer_inputs(&mut self, ci: usize) -> Result<(), FmuError> {
        self.fill_inputs(ci);
        self.apply_inputs(ci)
    }

    /// Reads `ci`'s connected outputs into its output buffers.
    #[inline]
    pub fn fetch_outputs(&mut self, ci: usize) -> Result<(), FmuError> {
        let s = &mut self.slots[ci];
        s.outputs.get(s.component.as_mut())
    }

    /// Reads every component's connected outputs.
    pub fn fetch_all_outputs(&mut self) -> Result<(), FmuError> {
        for ci in 0..self.slots.len() {
            self.fetch_outputs(ci)?;
        }
        Ok(())
    }

    /// Steps component `ci` from the time of macro step `k` by its span. Returns false when the
    /// component did not complete the step (the reason is kept for the execution: stop stepping).
    #[inline]
    pub fn step_component(&mut self, ci: usize, k: u64) -> Result<bool, FmuError> {
        let t = self.time_at(k);
        let h = self.span(ci, k);
        let no_prior = !self.may_restore;
        let timed = self.timed;
        let r = step_slot(&mut self.slots[ci], t, h, no_prior, timed)?;
        Ok(self.note(ci, t, h, r))
    }

    fn note(&mut self, ci: usize, t: f64, h: f64, r: StepResult) -> bool {
        match r {
            StepResult::Complete => true,
            StepResult::Terminated { time, messages } => {
                if self.interruption.is_none() {
                    self.interruption =
                        Some(Interruption::Terminated { component: self.slots[ci].name.clone(), time, messages });
                }
                false
            }
            StepResult::Discarded { last_successful_time, messages } => {
                if self.interruption.is_none() {
                    self.interruption = Some(Interruption::Discarded {
                        component: self.slots[ci].name.clone(),
                        time: t,
                        step: h,
                        last_successful_time,
                        messages,
                    });
                }
                false
            }
        }
    }

    /// Steps the components `active` of macro step `k` on up to `threads` threads (longest
    /// first, dealt round-robin). Returns false if one did not complete its step.
    pub fn step_parallel(&mut self, active: &[usize], k: u64, threads: usize) -> Result<bool, FmuError> {
        let t = self.time_at(k);
        let spans: Vec<f64> = (0..self.slots.len()).map(|ci| self.span(ci, k)).collect();
        let no_prior = !self.may_restore;
        let mut jobs: Vec<(usize, &mut Slot, f64)> = Vec::with_capacity(active.len());
        for (i, s) in self.slots.iter_mut().enumerate() {
            if active.contains(&i) {
                jobs.push((i, s, spans[i]));
            }
        }
        jobs.sort_by(|a, b| b.1.step_cost_ns.total_cmp(&a.1.step_cost_ns));
        let n = threads.min(jobs.len()).max(1);
        let mut buckets: Vec<Vec<(usize, &mut Slot, f64)>> = (0..n).map(|_| Vec::new()).collect();
        for (j, job) in jobs.into_iter().enumerate() {
            buckets[j % n].push(job);
        }
        type Incomplete = Vec<(usize, f64, StepResult)>;
        let results: Vec<Result<Incomplete, FmuError>> = std::thread::scope(|s| {
            let handles: Vec<_> = buckets
                .into_iter()
                .map(|bucket| {
                    s.spawn(move || {
                        let mut out = Vec::new();
                        for (i, slot, h) in bucket {
                            let r = step_slot(slot, t, h, no_prior, true)?;
                            if r != StepResult::Complete {
                                out.push((i, h, r));
                            }
                        }
                        Ok(out)
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().expect("stepping thread panicked")).collect()
        });
        let mut complete = true;
        for r in results {
            for (i, h, res) in r? {
                complete &= self.note(i, t, h, res);
            }
        }
        Ok(complete)
    }
}

/// `do_step` of one component; with `timed`, updates its running mean step cost.
#[inline]
fn step_slot(s: &mut Slot, t: f64, h: f64, no_prior: bool, timed: bool) -> Result<StepResult, FmuError> {
    s.steps += 1;
    if !timed {
        return s.component.do_step(t, h, no_prior);
    }
    let t0 = std::time::Instant::now();
    let r = s.component.do_step(t, h, no_prior);
    let ns = t0.elapsed().as_nanos();
    s.profile_ns += ns;
    let ns = ns as f64;
    s.step_cost_ns = if s.step_cost_ns == 0.0 { ns } else { 0.9 * s.step_cost_ns + 0.1 * ns };
    r
}

impl CoupledComponents for CoupledSystem {
    fn len(&self) -> usize {
        self.slots.len()
    }
    fn name(&self, ci: usize) -> &str {
        CoupledSystem::name(self, ci)
    }
    fn gauss_seidel_order(&self) -> &[usize] {
        CoupledSystem::gauss_seidel_order(self)
    }
    fn period(&self, ci: usize) -> u64 {
        CoupledSystem::period(self, ci)
    }
    fn is_active(&self, ci: usize, k: u64) -> bool {
        CoupledSystem::is_active(self, ci, k)
    }
    fn time_at(&self, k: u64) -> f64 {
        CoupledSystem::time_at(self, k)
    }
    fn span(&self, ci: usize, k: u64) -> f64 {
        CoupledSystem::span(self, ci, k)
    }
    fn step_cost_ns(&self, ci: usize) -> f64 {
        self.slots[ci].step_cost_ns
    }
    fn fill_inputs(&mut self, ci: usize) {
        CoupledSystem::fill_inputs(self, ci)
    }
    fn apply_inputs(&mut self, ci: usize) -> Result<(), FmuError> {
        CoupledSystem::apply_inputs(self, ci)
    }
    fn transfer_inputs(&mut self, ci: usize) -> Result<(), FmuError> {
        CoupledSystem::transfer_inputs(self, ci)
    }
    fn fetch_outputs(&mut self, ci: usize) -> Result<(), FmuError> {
        CoupledSystem::fetch_outputs(self, ci)
    }
    fn step_component(&mut self, ci: usize, k: u64) -> Result<bool, FmuError> {
        CoupledSystem::step_component(self, ci, k)
    }
    fn step_parallel(&mut self, active: &[usize], k: u64, threads: usize) -> Result<bool, FmuError> {
        CoupledSystem::step_parallel(self, active, k, threads)
    }
}
