//! The observer interface the study's metrics and time series are written against: the
//! master's `Observer` (same signatures). Until the master's execution module provides it, it
//! is declared here; `case.rs` drives a run and calls it.

/// Sees a run: the recorded columns once, then the values after initialization and after each
/// completed macro step. Values are f64 (Integer/Boolean outputs converted), one per column, in
/// column order; `time` is the simulated time of the values.
pub trait Observer: Send {
    /// Called once, after initialization, before the first step.
    fn initialized(&mut self, columns: &[String], time: f64, values: &[f64]) -> anyhow::Result<()>;
    /// Called after every completed macro step `step` (1-based count of macro steps done).
    fn step_complete(&mut self, step: u64, time: f64, values: &[f64]) -> anyhow::Result<()>;
    /// Called after the system was restored to an earlier saved state at `time`.
    fn state_restored(&mut self, _time: f64) -> anyhow::Result<()> {
        Ok(())
    }
    /// Called once at the end of the run; `time` is the last time reached.
    fn finished(&mut self, _time: f64) -> anyhow::Result<()> {
        Ok(())
    }
    /// Every how many macro steps this observer needs values (1 = every step).
    fn interval(&self) -> u64 {
        1
    }
}
