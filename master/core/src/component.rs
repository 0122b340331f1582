//! The component seam: what the master needs of a model, whatever implements it.
//!
//! A [`Model`] is loaded once (for FMI 2.0: the FMU unpacked and its library bound) and
//! instantiated as often as wanted; each instance is a [`Component`]. Crate `fmi-import` gives
//! two kinds ([`ModelKind`]): FMI 2.0 (`Fmi2Model`, `Instance`) and FMI 3.0 (`Fmi3Model`,
//! `Instance3`); an in-process Rust model plugs in by implementing the two traits.

use model_description::{Causality, VarType, Variability};
use std::path::PathBuf;

/// An error from a component call, naming the component, the call and the simulated time.
#[derive(Debug, thiserror::Error)]
pub enum FmuError {
    /// A call returned an error status (`status`: its name, e.g. `fmi2Error`).
    #[error("{fmu}: {call} returned {status} at t = {time} s{}", fmt_messages(.messages))]
    Call { fmu: String, call: String, status: &'static str, time: f64, messages: Vec<String> },
    #[error("{0}")]
    Load(String),
}

fn fmt_messages(m: &[String]) -> String {
    if m.is_empty() {
        String::new()
    } else {
        format!("\n  FMU log: {}", m.join("\n  FMU log: "))
    }
}

/// How a component's step ended.
#[derive(Clone, Debug, PartialEq)]
pub enum StepResult {
    /// The step reached `t + h`.
    Complete,
    /// The component asks to end the simulation at `time` (FMI 2: `fmi2Discard` with
    /// `fmi2Terminated` true); its outputs at `time` are valid.
    Terminated { time: f64, messages: Vec<String> },
    /// The step was discarded; `last_successful_time` tells how far the component got, if it says.
    Discarded { last_successful_time: Option<f64>, messages: Vec<String> },
}

/// One variable of a model, as the master sees it.
#[derive(Clone, Debug, PartialEq)]
pub struct VariableInfo {
    pub name: String,
    pub value_reference: u32,
    pub causality: Causality,
    pub var_type: VarType,
    /// For an output: whether it depends directly on inputs within a step (false when the
    /// model declares no dependencies, i.e. the output is known at the start of the step).
    pub feedthrough: bool,
}

/// The interface of a model: its variables and capabilities.
#[derive(Clone, Debug)]
pub struct ModelInterface {
    /// Model identifier (for FMI: `modelIdentifier`).
    pub identifier: String,
    /// Where the model came from (for messages).
    pub source: PathBuf,
    pub variables: Vec<VariableInfo>,
    /// Whether instances can save and restore their state.
    pub can_save_state: bool,
}

impl ModelInterface {
    pub fn variable(&self, name: &str) -> Option<&VariableInfo> {
        self.variables.iter().find(|v| v.name == name)
    }
    /// Outputs in declaration order.
    pub fn outputs(&self) -> impl Iterator<Item = &VariableInfo> {
        self.variables.iter().filter(|v| v.causality == Causality::Output)
    }
}

/// Which kind of model implements [`Model`]: the standard an FMU follows, or none.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelKind {
    Fmi2,
    Fmi3,
    /// Anything else (e.g. a Rust model in the master's process).
    Other,
}

impl ModelKind {
    /// The name shown to users (`FMI 2.0`, `FMI 3.0`, `other`).
    pub fn label(self) -> &'static str {
        match self {
            ModelKind::Fmi2 => "FMI 2.0",
            ModelKind::Fmi3 => "FMI 3.0",
            ModelKind::Other => "other",
        }
    }
}

/// A loaded model that can be instantiated many times.
pub trait Model: Send + Sync {
    fn interface(&self) -> &ModelInterface;
    /// The kind of model (for FMUs: the FMI version of its description).
    fn kind(&self) -> ModelKind {
        ModelKind::Other
    }
    /// A fresh instance named `name` (in the Instantiated state).
    fn instantiate(&self, name: &str, echo_log: bool) -> Result<Box<dyn Component>, FmuError>;
    /// The unit of variable `name` (for column headers), when the model declares one.
    fn unit(&self, _name: &str) -> Option<String> {
        None
    }
    /// The variability of variable `name`, when the model declares one (scenario events change
    /// only inputs and `tunable` parameters; a model that says nothing has no tunable ones).
    fn variability(&self, _name: &str) -> Option<Variability> {
        None
    }
    /// The model as [`std::any::Any`], for callers that need the concrete importer (e.g. the
    /// bench's bare loop over FMI 2.0 instances); `None` when it does not offer that.
    fn as_any(&self) -> Option<&dyn std::any::Any> {
        None
    }
}

/// One instance of a model, driven through the FMI co-simulation life cycle: set up,
/// enter/exit initialization, step, get/set by type, save/restore state, terminate.
///
/// Errors name the component, the call and the simulated time ([`FmuError`]).
pub trait Component: Send {
    fn name(&self) -> &str;
    fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), FmuError>;
    fn enter_initialization_mode(&mut self) -> Result<(), FmuError>;
    fn exit_initialization_mode(&mut self) -> Result<(), FmuError>;
    /// Advances from `t` by `h`. `no_set_state_prior`: the master promises not to restore a state
    /// saved before `t` (FMI 2 `noSetFMUStatePriorToCurrentPoint`).
    fn do_step(&mut self, t: f64, h: f64, no_set_state_prior: bool) -> Result<StepResult, FmuError>;
    fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<(), FmuError>;
    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), FmuError>;
    // The other types default to "not supported", for in-process models with Real variables only.
    fn get_integer(&mut self, _vr: &[u32], _out: &mut [i32]) -> Result<(), FmuError> {
        Err(self.not_supported("fmi2GetInteger"))
    }
    fn set_integer(&mut self, _vr: &[u32], _values: &[i32]) -> Result<(), FmuError> {
        Err(self.not_supported("fmi2SetInteger"))
    }
    fn get_boolean(&mut self, _vr: &[u32], _out: &mut [bool]) -> Result<(), FmuError> {
        Err(self.not_supported("fmi2GetBoolean"))
    }
    fn set_boolean(&mut self, _vr: &[u32], _values: &[bool]) -> Result<(), FmuError> {
        Err(self.not_supported("fmi2SetBoolean"))
    }
    fn get_string(&mut self, _vr: u32) -> Result<String, FmuError> {
        Err(self.not_supported("fmi2GetString"))
    }
    fn set_string(&mut self, _vr: u32, _value: &str) -> Result<(), FmuError> {
        Err(self.not_supported("fmi2SetString"))
    }
    /// The error of a call this component does not support.
    fn not_supported(&self, call: &str) -> FmuError {
        FmuError::Load(format!("{}: {call} is not supported", self.name()))
    }
    /// Saves the state; returns an index for [`Self::restore_state`].
    fn save_state(&mut self) -> Result<usize, FmuError>;
    /// Restores the state saved under `index`; `time` is the simulated time it was saved at.
    fn restore_state(&mut self, index: usize, time: f64) -> Result<(), FmuError>;
    /// The current state as bytes (FMI 2 `fmi2GetFMUstate` + `fmi2SerializeFMUstate`), if
    /// supported: what an enclosing FMU (the system FMU) keeps in its own serialised state.
    fn serialize_state(&mut self) -> Result<Vec<u8>, FmuError> {
        Err(self.not_supported("fmi2SerializeFMUstate"))
    }
    /// Makes the state in `bytes` (from [`Self::serialize_state`] of an instance of the same
    /// model) current; `time` is the simulated time it was saved at.
    fn deserialize_state(&mut self, _bytes: &[u8], _time: f64) -> Result<(), FmuError> {
        Err(self.not_supported("fmi2DeSerializeFMUstate"))
    }
    /// Back to the state after instantiation (FMI 2 `fmi2Reset`), if supported.
    fn reset(&mut self) -> Result<(), FmuError> {
        Err(self.not_supported("fmi2Reset"))
    }
    fn terminate(&mut self) -> Result<(), FmuError>;
}
