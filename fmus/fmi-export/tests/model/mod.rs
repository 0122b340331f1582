//! The model of the conformance suite, exported with `fmi_export::export_fmu!` and driven
//! through its `fmi2*` symbols by `fmi_export::testing::conformance::Fmu`.
//!
//! Each integration-test file is its own binary and includes this module once (`mod model;`),
//! so `export_fmu!` is invoked exactly once per binary.
#![allow(dead_code, non_snake_case)]

use fmi_export::ffi::*;
use fmi_export::{FmuModel, FmuVariables, Log, ModelError};
use serde::{Deserialize, Serialize};

pub use fmi_export::ffi::fmi2Status::{self, *};

// ------------------------------------------------------------------------------------------------
// Test model: x' = -k x + u_eff, integrated exactly over each step; y = gain * x + u_eff.
// ------------------------------------------------------------------------------------------------

/// One past the last value reference of the test model (an unknown reference).
pub fn unknown_vr() -> u32 {
    <TestModel as FmuVariables>::variables().len() as u32
}

/// `mode` input values that make `do_step` misbehave.
pub const MODE_DISCARD: i32 = 13;
pub const MODE_ERROR: i32 = 99;
pub const MODE_PANIC: i32 = 666;

pub const DEFAULT_K: f64 = 1.0;
pub const DEFAULT_GAIN: f64 = 2.0;
pub const DEFAULT_X0: f64 = 1.0;
pub const DEFAULT_LABEL: &str = "default-label";
pub const PI_VALUE: f64 = 3.25;

/// The test model; `vr` (generated) holds its value references.
#[derive(Clone, Debug, Serialize, Deserialize, FmuVariables)]
#[fmu(identifier = "ConformanceTestModel", description = "First-order test model of the fmi-export conformance suite")]
pub struct TestModel {
    /// Decay rate (fixed)
    #[var(parameter, unit = "rad/s", range = 0.01..=100.0, start = DEFAULT_K)]
    pub k: f64,
    /// Output gain (tunable)
    #[var(tunable, range = -10.0..=10.0, start = DEFAULT_GAIN)]
    pub gain: f64,
    /// Forcing input
    #[var(input, range = -5.0..=5.0)]
    pub u: f64,
    /// Magic: 13 discard, 99 error, 666 panic
    #[var(input)]
    pub mode: i32,
    /// Forcing enabled
    #[var(input, start = true)]
    pub enabled: bool,
    /// A string parameter
    #[var(parameter, start = DEFAULT_LABEL.to_string())]
    pub label: String,
    /// gain * x + u
    #[var(output, depends_on = [u, gain])]
    pub y: f64,
    /// State
    #[var(local)]
    pub x: f64,
    /// A constant
    #[var(constant, start = PI_VALUE)]
    pub pi: f64,
    /// Time constant 1/k
    #[var(calculated_parameter, unit = "s")]
    pub tau: f64,
    /// Initial state
    #[var(parameter, range = -100.0..=100.0, start = DEFAULT_X0)]
    pub x0: f64,
    /// Successful steps
    #[var(output)]
    pub steps: i32,
}

impl TestModel {
    fn u_eff(&self) -> f64 {
        if self.enabled {
            self.u
        } else {
            0.0
        }
    }
    fn outputs(&mut self) {
        self.y = self.gain * self.x + self.u_eff();
    }
}

impl FmuModel for TestModel {
    fn initialize(&mut self, _t0: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        self.x = self.x0;
        self.tau = 1.0 / self.k;
        self.steps = 0;
        self.outputs();
        Ok(())
    }

    fn update_outputs(&mut self, _t: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        self.outputs();
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn Log) -> Result<(), ModelError> {
        let e = (-self.k * h).exp();
        let u = self.u_eff();
        self.x = self.x * e + u / self.k * (1.0 - e);
        self.steps += 1;
        self.outputs();
        // The magic modes fail *after* the state was changed: the export layer must step a copy
        // and keep the last good state.
        match self.mode {
            MODE_DISCARD => return Err(ModelError::Discard(format!("magic mode {MODE_DISCARD}: step refused"))),
            MODE_ERROR => return Err(ModelError::Error(format!("magic mode {MODE_ERROR}: model broken"))),
            MODE_PANIC => panic!("magic mode {MODE_PANIC}: test panic in do_step"),
            _ => {}
        }
        log.event(&format!("stepped to t = {} (x = {}, label = {})", t + h, self.x, self.label));
        Ok(())
    }
}

fmi_export::export_fmu!(TestModel);

fmi_export::conformance_functions!(TestModel);

// Not every test binary uses every one of these.
#[allow(unused_imports)]
pub use __fmi2_export as api;
#[allow(unused_imports)]
pub use fmi_export::testing::{callbacks, lossy, Entry, LogSink};

/// One instance of the test model, called through its exported symbols.
pub type Fmu = fmi_export::testing::conformance::Fmu<TestModel>;

pub fn guid() -> String {
    fmi_export::testing::conformance::guid::<TestModel>()
}

/// Raw instantiate, for the instantiation tests. Returns the component (maybe NULL).
pub fn instantiate_raw(
    name: Option<&str>,
    fmu_type: fmi2Type,
    guid: Option<&str>,
    sink: &LogSink,
    logging_on: bool,
) -> fmi2Component {
    fmi_export::testing::conformance::instantiate_raw::<TestModel>(name, fmu_type, guid, sink, logging_on)
}

/// Steps that record the test model's (y, x).
pub trait Run {
    /// Runs `n` steps of `h` from the current time `t0`, asserting OK; returns the bit patterns
    /// of (y, x) after each step.
    fn run(&mut self, t0: f64, h: f64, n: usize) -> Vec<(u64, u64)>;
}

impl Run for Fmu {
    #[track_caller]
    fn run(&mut self, t0: f64, h: f64, n: usize) -> Vec<(u64, u64)> {
        self.run_reading(t0, h, n, [vr::Y, vr::X]).into_iter().map(|[y, x]| (y, x)).collect()
    }
}

/// Exact solution of the test model for a constant input (the model is integrated exactly, so
/// the FMU must agree to rounding).
pub fn exact_x(x0: f64, k: f64, u: f64, t: f64) -> f64 {
    u / k + (x0 - u / k) * (-k * t).exp()
}
