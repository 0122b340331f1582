//! What an FMU author writes: one struct whose fields are the variables, declared once by
//! `#[derive(FmuVariables)]` (which generates [`FmuVariables`]: the [`Var`] table, the start values
//! as `Default`, and a `vr` module of value references), and the physics in one trait impl
//! ([`FmuModel`]).

use model_description::{
    Capabilities, Causality, DefaultExperiment, Initial, ModelInfo, Start, VarType, Variability, Variable,
};
use serde::{de::DeserializeOwned, Deserialize, Serialize};

/// Accessor to the struct field behind a variable.
pub enum Field<M> {
    Real(fn(&mut M) -> &mut f64),
    Integer(fn(&mut M) -> &mut i32),
    Boolean(fn(&mut M) -> &mut bool),
    String(fn(&mut M) -> &mut String),
    /// A variable declared at run time: element `i` of the model's [`Slots`] of its type
    /// (`Var::meta.var_type`; Real, Integer or Boolean), for models whose variables are known
    /// only when they are instantiated (the system FMU reads them from its resources).
    Slot(usize),
}

/// The values of the variables a model declares at run time ([`Field::Slot`]), by type.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Slots {
    pub reals: Vec<f64>,
    pub integers: Vec<i32>,
    pub booleans: Vec<bool>,
}

impl<M: FmuVariables> Field<M> {
    /// The Real this field accesses in `m` (`None`: not a Real, or a slot the model lacks).
    pub fn real<'a>(&self, m: &'a mut M) -> Option<&'a mut f64> {
        match self {
            Field::Real(g) => Some(g(m)),
            Field::Slot(i) => m.slots().and_then(|s| s.reals.get_mut(*i)),
            _ => None,
        }
    }
    pub fn integer<'a>(&self, m: &'a mut M) -> Option<&'a mut i32> {
        match self {
            Field::Integer(g) => Some(g(m)),
            Field::Slot(i) => m.slots().and_then(|s| s.integers.get_mut(*i)),
            _ => None,
        }
    }
    pub fn boolean<'a>(&self, m: &'a mut M) -> Option<&'a mut bool> {
        match self {
            Field::Boolean(g) => Some(g(m)),
            Field::Slot(i) => m.slots().and_then(|s| s.booleans.get_mut(*i)),
            _ => None,
        }
    }
}

impl<M> Clone for Field<M> {
    fn clone(&self) -> Self {
        match self {
            Field::Real(f) => Field::Real(*f),
            Field::Integer(f) => Field::Integer(*f),
            Field::Boolean(f) => Field::Boolean(*f),
            Field::String(f) => Field::String(*f),
            Field::Slot(i) => Field::Slot(*i),
        }
    }
}

/// One variable declaration: metadata plus the field it lives in. The value reference of a
/// variable is its position in the list returned by [`FmuVariables::variables`] (the derive
/// orders the list by value reference and rejects gaps and duplicates). Start values are read from
/// the field in `M::default()`.
pub struct Var<M> {
    pub meta: Variable,
    pub field: Field<M>,
    /// The variants (name, value) of an [`FmuEnum`] mode variable, named in the message that
    /// rejects a value outside them.
    pub variants: Option<&'static [(&'static str, i32)]>,
}

impl<M> Var<M> {
    fn new(name: &str, var_type: VarType, field: Field<M>) -> Self {
        Var {
            meta: Variable {
                name: name.to_string(),
                value_reference: 0,
                causality: Causality::Local,
                variability: if var_type == VarType::Real { Variability::Continuous } else { Variability::Discrete },
                initial: None,
                var_type,
                start: None,
                unit: None,
                declared_type: None,
                min: None,
                max: None,
                description: String::new(),
                dependencies: None,
            },
            field,
            variants: None,
        }
    }
    pub fn real(name: &str, f: fn(&mut M) -> &mut f64) -> Self {
        Self::new(name, VarType::Real, Field::Real(f))
    }
    pub fn integer(name: &str, f: fn(&mut M) -> &mut i32) -> Self {
        Self::new(name, VarType::Integer, Field::Integer(f))
    }
    pub fn boolean(name: &str, f: fn(&mut M) -> &mut bool) -> Self {
        Self::new(name, VarType::Boolean, Field::Boolean(f))
    }
    pub fn string(name: &str, f: fn(&mut M) -> &mut String) -> Self {
        Self::new(name, VarType::String, Field::String(f))
    }
    /// A variable declared at run time, held in element `index` of the model's [`Slots`] of
    /// `var_type` (Real, Integer or Boolean).
    pub fn slot(name: &str, var_type: VarType, index: usize) -> Self {
        Self::new(name, var_type, Field::Slot(index))
    }
    /// A fixed parameter (set before initialization only).
    pub fn parameter(mut self) -> Self {
        self.meta.causality = Causality::Parameter;
        self.meta.variability = Variability::Fixed;
        self
    }
    /// A tunable parameter (may also be set between steps).
    pub fn tunable(mut self) -> Self {
        self.meta.causality = Causality::Parameter;
        self.meta.variability = Variability::Tunable;
        self
    }
    pub fn input(mut self) -> Self {
        self.meta.causality = Causality::Input;
        self
    }
    pub fn output(mut self) -> Self {
        self.meta.causality = Causality::Output;
        self
    }
    pub fn local(mut self) -> Self {
        self.meta.causality = Causality::Local;
        self
    }
    /// A parameter computed from other parameters at initialization.
    pub fn calculated_parameter(mut self) -> Self {
        self.meta.causality = Causality::CalculatedParameter;
        self.meta.variability = Variability::Fixed;
        self
    }
    /// A constant (its start value never changes).
    pub fn constant(mut self) -> Self {
        self.meta.variability = Variability::Constant;
        self
    }
    pub fn discrete(mut self) -> Self {
        self.meta.variability = Variability::Discrete;
        self
    }
    pub fn initial(mut self, i: Initial) -> Self {
        self.meta.initial = Some(i);
        self
    }
    /// An Integer mode variable whose values are the variants of `E` (the range `E::MIN..=E::MAX`).
    pub fn enumeration<E: FmuEnum>(mut self) -> Self {
        self.meta.min = Some(f64::from(E::MIN));
        self.meta.max = Some(f64::from(E::MAX));
        self.variants = Some(E::ITEMS);
        self
    }
    pub fn unit(mut self, u: &str) -> Self {
        self.meta.unit = Some(u.to_string());
        self
    }
    /// Uses one of the simple types of `model_description::units::SIMPLE_TYPES` (sets the unit).
    pub fn of_type(mut self, t: &str) -> Self {
        let st = model_description::units::find_simple_type(t).unwrap_or_else(|| panic!("unknown simple type {t}"));
        self.meta.declared_type = Some(t.to_string());
        self.meta.unit = Some(st.unit.to_string());
        self
    }
    pub fn min(mut self, x: f64) -> Self {
        self.meta.min = Some(x);
        self
    }
    pub fn max(mut self, x: f64) -> Self {
        self.meta.max = Some(x);
        self
    }
    pub fn range(self, lo: f64, hi: f64) -> Self {
        self.min(lo).max(hi)
    }
    pub fn describe(mut self, d: &str) -> Self {
        self.meta.description = d.to_string();
        self
    }
    /// Inputs (and parameters) this output or calculated parameter depends on directly.
    pub fn depends_on(mut self, names: &[&str]) -> Self {
        self.meta.dependencies = Some(names.iter().map(|s| s.to_string()).collect());
        self
    }
}

/// Error reported by model code; the export layer logs it and maps it to a status.
#[derive(Debug, Clone, PartialEq)]
pub enum ModelError {
    /// The step (or evaluation) cannot be done as asked, but the instance is intact
    /// (`fmi2Discard`).
    Discard(String),
    /// The instance cannot continue (`fmi2Error`).
    Error(String),
    /// From `do_step`: the model advanced only to `reached` (`time <= reached < time + step`,
    /// the struct holding the state at `reached`) and cannot go further, e.g. past the end of
    /// the range of validity of its data: `fmi2Discard`, `fmi2LastSuccessfulTime = reached` and
    /// `fmi2Terminated = true` (FMI 2.0, 4.2.3).
    Terminated { reached: f64, message: String },
}

/// Messages from the model to the importer's logger (category `logEvents` or
/// `logStatusWarning`).
pub trait Log {
    fn event(&mut self, msg: &str);
    fn warning(&mut self, msg: &str);
}

/// A logger that drops everything (for unit tests of model code).
pub struct NoLog;
impl Log for NoLog {
    fn event(&mut self, _msg: &str) {}
    fn warning(&mut self, _msg: &str) {}
}

/// The interface of a model: identifier, description, default experiment and variables.
/// Generated by `#[derive(FmuVariables)]` from the struct's fields and attributes (see the
/// crate documentation); it can also be written by hand.
pub trait FmuVariables: Sized {
    /// Model name and identifier.
    const MODEL_IDENTIFIER: &'static str;
    /// One-line description for `modelDescription.xml`.
    const DESCRIPTION: &'static str;

    /// The variable declarations, in value-reference order (value reference = position).
    fn variables() -> Vec<Var<Self>>;

    /// The default experiment (start, stop, step).
    fn default_experiment() -> DefaultExperiment {
        DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 0.01, tolerance: None }
    }

    /// The description text, when it is known only at run time (default: [`Self::DESCRIPTION`]).
    fn description() -> String {
        Self::DESCRIPTION.to_string()
    }

    /// The co-simulation capabilities (default: [`Capabilities::default`]).
    fn capabilities() -> Capabilities {
        Capabilities::default()
    }

    /// The storage of the [`Field::Slot`] variables (models declared at run time only).
    fn slots(&mut self) -> Option<&mut Slots> {
        None
    }
}

/// A Rust enum behind an FMI Integer mode variable, from `#[derive(FmuEnum)]` (which also gives
/// `TryFrom<i32>`, with an error naming the valid values, and `From<Self> for i32`). A field
/// `#[var(parameter, enumeration = E, start = E::Variant)]` stays an `i32` FMI Integer with the
/// range `E::MIN..=E::MAX`; the model converts with `E::try_from(self.field)`.
pub trait FmuEnum: Sized {
    /// Variant names and values.
    const ITEMS: &'static [(&'static str, i32)];
    const MIN: i32;
    const MAX: i32;
}

/// The variants of a mode variable as `0 (Name), 1 (Other)`, for messages.
pub fn variants_text(items: &[(&str, i32)]) -> String {
    items.iter().map(|(n, v)| format!("{v} ({n})")).collect::<Vec<_>>().join(", ")
}

/// The mode `E` that the Integer variable `name` holds as `value`, or a message naming the
/// variable, the value and the variants (what a model's `initialize` returns as its error).
pub fn mode<E: FmuEnum + TryFrom<i32>>(name: &str, value: i32) -> Result<E, String> {
    E::try_from(value).map_err(|_| format!("{name} = {value}: must be one of {}", variants_text(E::ITEMS)))
}

/// A co-simulation model. The struct's fields hold parameters, inputs, outputs and internal state
/// (declared by [`FmuVariables`]); `Default` gives the start values; `Clone` + serde give FMU state
/// save/restore and serialisation, so every field that influences future steps must be part of
/// the struct.
pub trait FmuModel: FmuVariables + Default + Clone + Send + Serialize + DeserializeOwned + 'static {
    /// Computes the initial state and calculated parameters from the parameters and start values.
    /// Called in initialization mode whenever values were set, and at exit from it.
    fn initialize(&mut self, start_time: f64, log: &mut dyn Log) -> Result<(), ModelError>;

    /// Recomputes outputs from the current state and inputs (direct feedthrough). Called before
    /// outputs are read when inputs changed since the last evaluation.
    fn update_outputs(&mut self, _time: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        Ok(())
    }

    /// Advances the model from `time` to `time + step`, with the inputs held constant, and leaves
    /// outputs consistent with the new time.
    fn do_step(&mut self, time: f64, step: f64, log: &mut dyn Log) -> Result<(), ModelError>;

    /// Checks the fields not declared as variables (internal state) of a state restored by
    /// `fmi2SetFMUstate` or `fmi2DeSerializeFMUstate`, after the export layer has checked every
    /// declared variable as `fmi2Set*` would. An `Err` refuses the state (`fmi2Error`) with its
    /// message, which should name the field and value.
    fn validate_state(&self) -> Result<(), ModelError> {
        Ok(())
    }

    /// Called by `fmi2Instantiate` with the resource location (a `file://` URI or a path, as the
    /// importer gave it) before the variable table is first used: a model whose variables are
    /// known only at run time (the system FMU) reads them here. An `Err` fails the instantiation
    /// with its message.
    fn prepare(_resource_location: Option<&str>) -> Result<(), String> {
        Ok(())
    }

    /// The model as `fmi2GetFMUstate` saves it (default: a clone). A model whose state lives
    /// outside the struct (the system FMU: the inner FMUs' states) copies that state in here.
    fn capture(&self) -> Result<Self, ModelError> {
        Ok(self.clone())
    }

    /// Makes a state restored by `fmi2SetFMUstate`/`fmi2DeSerializeFMUstate` (`self`, already
    /// checked) the live one; `current` is the instance's model before the restore (default:
    /// nothing to do).
    fn reinstate(&mut self, _current: &Self) -> Result<(), ModelError> {
        Ok(())
    }
}

/// Model info as written to the description.
pub fn model_info<M: FmuModel>() -> ModelInfo {
    ModelInfo {
        model_identifier: M::MODEL_IDENTIFIER.to_string(),
        description: M::description(),
        author: "aerostat-fmi contributors".to_string(),
        version: env!("CARGO_PKG_VERSION").to_string(),
        generation_tool: concat!("aerostat fmi-export ", env!("CARGO_PKG_VERSION")).to_string(),
        default_experiment: M::default_experiment(),
        log_categories: model_description::standard_log_categories(),
        capabilities: M::capabilities(),
    }
}

/// The declarations of `M` with value references assigned and start values read from
/// `M::default()`.
pub fn declared_variables<M: FmuModel>() -> Vec<Var<M>> {
    let mut vars = M::variables();
    let mut defaults = M::default();
    for (i, v) in vars.iter_mut().enumerate() {
        v.meta.value_reference = i as u32;
        let needs_start = v.meta.causality == Causality::Input
            || matches!(v.meta.effective_initial(), Some(Initial::Exact) | Some(Initial::Approx));
        if needs_start {
            v.meta.start = match (&v.field, v.meta.var_type) {
                (Field::String(f), _) => Some(Start::String(f(&mut defaults).clone())),
                (f, VarType::Real) => f.real(&mut defaults).map(|x| Start::Real(*x)),
                (f, VarType::Integer) => f.integer(&mut defaults).map(|x| Start::Integer(*x)),
                (f, VarType::Boolean) => f.boolean(&mut defaults).map(|x| Start::Boolean(*x)),
                (_, VarType::String) => None,
            };
        }
    }
    vars
}
