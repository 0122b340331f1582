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
//! Both follow the multirate schedule of the [`CoupledSystem`]: at macro step `k` only the
//! components with `k % period == 0` step, each by its own span
//! ([`CoupledSystem::span`]). Inputs are held constant over a communication step (zero-order hold).

use crate::component::FmuError;
use crate::execution::CoupledSystem;

/// A fixed-step coupling algorithm.
pub trait CouplingAlgorithm: Send {
    /// Called once after initialization, before the first step.
    fn prepare(&mut self, _system: &CoupledSystem) -> anyhow::Result<()> {
        Ok(())
    }
    /// Macro step `k`: exchange values and step every component in `active` (those the
    /// multirate schedule steps at `k`, in declaration order) by its span. Returns false as soon
    /// as a component did not complete its step ([`CoupledSystem::step_component`]).
    fn step(&mut self, system: &mut CoupledSystem, k: u64, active: &[usize]) -> Result<bool, FmuError>;
}

/// Gauss-Seidel: in the system's Gauss-Seidel order, each active component takes its producers'
/// latest outputs, steps, and publishes its outputs.
#[derive(Default)]
pub struct GaussSeidel {
    order: Vec<usize>,
}

impl CouplingAlgorithm for GaussSeidel {
    fn prepare(&mut self, system: &CoupledSystem) -> anyhow::Result<()> {
        self.order = system.gauss_seidel_order().to_vec();
        Ok(())
    }
    fn step(&mut self, system: &mut CoupledSystem, k: u64, _active: &[usize]) -> Result<bool, FmuError> {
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
        Jacobi { threads: 1, parallel_threshold_ns: 2.0e5 }
    }
}

impl CouplingAlgorithm for Jacobi {
    fn step(&mut self, system: &mut CoupledSystem, k: u64, active: &[usize]) -> Result<bool, FmuError> {
        for &ci in active {
            system.transfer_inputs(ci)?;
        }
        let heavy = active.iter().filter(|&&ci| system.slots[ci].step_cost_ns >= self.parallel_threshold_ns).count();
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
