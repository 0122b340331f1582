//! The coupling-algorithm seam: how the components of a macro step exchange values and step.
//!
//! * [`GaussSeidel`]: components step one after another in an order derived from the connection
//!   graph; each reads its inputs from its producers' latest outputs. Edges from outputs that
//!   have no direct feedthrough (`dependencies=""` in `ModelStructure/Outputs`) are ignored for
//!   the ordering, since such an output is already known at the start of the step; remaining
//!   cycles are broken in declaration order.
//! * [`Jacobi`]: all components read their inputs from the outputs gathered at the end of the
//!   previous macro step (after initialization for the first), then all step, optionally on
//!   several threads.
//!
//! Both follow the multirate schedule of the instantiated system: at macro step `k` only the
//! components with `k % period == 0` step, each by its own span
//! ([`CoupledComponents::span`]). Inputs are held constant over a communication step (zero-order
//! hold).
//!
//! An algorithm sees the system only through [`CoupledComponents`], so one written outside this
//! crate has the same means as these two, parallel stepping included.

use crate::component::FmuError;
use crate::system::PARALLEL_THRESHOLD_NS;

/// What a coupling algorithm sees of the instantiated system: the schedule, and per component
/// the value exchange and the step. Components are numbered in declaration order.
pub trait CoupledComponents {
    /// Number of components.
    fn len(&self) -> usize;
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    fn name(&self, ci: usize) -> &str;
    /// The components in Gauss-Seidel order (producers before consumers, feedthrough-free
    /// edges ignored, cycles broken in declaration order).
    fn gauss_seidel_order(&self) -> &[usize];
    /// Communication step of component `ci` in base steps.
    fn period(&self, ci: usize) -> u64;
    /// Whether component `ci` steps at macro step `k` (multirate schedule).
    fn is_active(&self, ci: usize, k: u64) -> bool;
    /// Time at macro step `k`.
    fn time_at(&self, k: u64) -> f64;
    /// Communication step of component `ci` starting at macro step `k`.
    fn span(&self, ci: usize, k: u64) -> f64;
    /// Running mean wall time of one step of `ci` (ns; 0 when steps are not timed).
    fn step_cost_ns(&self, ci: usize) -> f64;
    /// Copies the latest gathered outputs of `ci`'s producers into `ci`'s input buffers.
    fn fill_inputs(&mut self, ci: usize);
    /// Sets `ci`'s input buffers on the component.
    fn apply_inputs(&mut self, ci: usize) -> Result<(), FmuError>;
    /// [`Self::fill_inputs`] then [`Self::apply_inputs`].
    fn transfer_inputs(&mut self, ci: usize) -> Result<(), FmuError>;
    /// Reads `ci`'s connected outputs into its output buffers.
    fn fetch_outputs(&mut self, ci: usize) -> Result<(), FmuError>;
    /// Steps `ci` from the time of macro step `k` by its span; false when it did not complete
    /// the step (the execution then stops stepping and reports why).
    fn step_component(&mut self, ci: usize, k: u64) -> Result<bool, FmuError>;
    /// Steps the components `active` of macro step `k` on up to `threads` threads; false when
    /// one did not complete its step.
    fn step_parallel(&mut self, active: &[usize], k: u64, threads: usize) -> Result<bool, FmuError>;
}

/// A fixed-step coupling algorithm.
pub trait CouplingAlgorithm: Send {
    /// Called once after initialization, before the first step.
    fn prepare(&mut self, _system: &dyn CoupledComponents) -> anyhow::Result<()> {
        Ok(())
    }
    /// Macro step `k`: exchange values and step every component in `active` (those the
    /// multirate schedule steps at `k`, in declaration order) by its span. Returns false as soon
    /// as a component did not complete its step ([`CoupledComponents::step_component`]).
    fn step(&mut self, system: &mut dyn CoupledComponents, k: u64, active: &[usize]) -> Result<bool, FmuError>;
}

/// Gauss-Seidel: in the system's Gauss-Seidel order, each active component takes its producers'
/// latest outputs, steps, and publishes its outputs.
#[derive(Default)]
pub struct GaussSeidel {
    order: Vec<usize>,
}

impl CouplingAlgorithm for GaussSeidel {
    fn prepare(&mut self, system: &dyn CoupledComponents) -> anyhow::Result<()> {
        self.order = system.gauss_seidel_order().to_vec();
        Ok(())
    }
    fn step(&mut self, system: &mut dyn CoupledComponents, k: u64, _active: &[usize]) -> Result<bool, FmuError> {
        for &ci in &self.order {
            if !system.is_active(ci, k) {
                continue;
            }
            system.transfer_inputs(ci)?;
            if !system.step_component(ci, k)? {
                return Ok(false);
            }
            system.fetch_outputs(ci)?;
        }
        Ok(true)
    }
}

/// Jacobi: every active component takes the outputs of the end of the previous macro step,
/// then all step; on `threads` > 1 threads when at least two of them are heavier than
/// `parallel_threshold_ns` per step on average (starting threads costs ~20 µs).
pub struct Jacobi {
    pub threads: usize,
    pub parallel_threshold_ns: f64,
}

impl Default for Jacobi {
    fn default() -> Self {
        Jacobi { threads: 1, parallel_threshold_ns: PARALLEL_THRESHOLD_NS }
    }
}

impl CouplingAlgorithm for Jacobi {
    fn step(&mut self, system: &mut dyn CoupledComponents, k: u64, active: &[usize]) -> Result<bool, FmuError> {
        for &ci in active {
            system.transfer_inputs(ci)?;
        }
        let heavy = active.iter().filter(|&&ci| system.step_cost_ns(ci) >= self.parallel_threshold_ns).count();
        if self.threads > 1 && active.len() > 1 && heavy >= 2 {
            if !system.step_parallel(active, k, self.threads)? {
                return Ok(false);
            }
        } else {
            for &ci in active {
                if !system.step_component(ci, k)? {
                    return Ok(false);
                }
            }
        }
        for &ci in active {
            system.fetch_outputs(ci)?;
        }
        Ok(true)
    }
}
