//! FMI 2.0 model descriptions, declared once in Rust.
//!
//! Every FMU of the project declares its variables as a list of [`Variable`]s (name, value
//! reference, causality, variability, initial, type, unit, start, min/max, description and, for
//! outputs and calculated parameters, the inputs/parameters they depend on). From that one
//! declaration this crate
//!
//! * generates `modelDescription.xml` ([`generate`]) with `UnitDefinitions`, `TypeDefinitions`,
//!   `LogCategories`, `DefaultExperiment` and a complete `ModelStructure`, and a GUID derived from
//!   the description itself (a changed interface gets a new GUID), and
//! * parses any FMI 2.0 `modelDescription.xml` (this project's or another tool's) for the master
//!   ([`parse`]).
//!
//! Writing uses `quick-xml` directly rather than `fmi-schema`'s serialiser because the latter
//! writes the children of `fmiModelDescription` in an order that the FMI 2.0 XSD rejects
//! (`LogCategories`/`DefaultExperiment` before `UnitDefinitions`) and emits empty
//! `ModelStructure` lists; parsing uses `fmi-schema`, which reads the standard's schema faithfully.
//! A round-trip test checks that what we write `fmi-schema` reads back unchanged.

mod generate;
mod generate3;
mod parse;
pub mod units;
mod xmlw;

pub use generate::{generate, guid_of};
pub use generate3::{element_name, generate3, instantiation_token_of, TIME_VALUE_REFERENCE};
pub use parse::{parse, ParseError, ParsedDescription, ParsedVariable};

/// FMI 2.0 causality (spec 2.2.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

impl Causality {
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

/// FMI 2.0 variability (spec 2.2.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    pub fn as_str(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// FMI 2.0 `initial` attribute (spec 2.2.7, table of allowed combinations).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Initial {
    pub fn as_str(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// Scalar type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

impl VarType {
    pub fn as_str(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
}

/// A start value, typed.
#[derive(Clone, Debug, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

/// One scalar variable as declared by an FMU. The export layer validates values against
/// `min`/`max`; the generator writes it to `modelDescription.xml`.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` lets the standard's default apply (and is required for inputs and independents).
    pub initial: Option<Initial>,
    pub var_type: VarType,
    pub start: Option<Start>,
    pub unit: Option<String>,
    /// Name of a simple type from [`units::SIMPLE_TYPES`].
    pub declared_type: Option<String>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: String,
    /// For outputs and calculated parameters: names of the inputs (and, in initialization mode,
    /// parameters) the value depends on. `None` means "may depend on everything" (no attribute).
    pub dependencies: Option<Vec<String>>,
}

impl Variable {
    /// The `initial` value in force: the declared one or the FMI 2.0 default for the
    /// causality/variability combination (spec 2.2.7).
    pub fn effective_initial(&self) -> Option<Initial> {
        if self.initial.is_some() {
            return self.initial;
        }
        match (self.causality, self.variability) {
            (Causality::Input, _) | (Causality::Independent, _) => None,
            (_, Variability::Constant) => Some(Initial::Exact),
            (Causality::Parameter, _) => Some(Initial::Exact),
            (Causality::CalculatedParameter, _) => Some(Initial::Calculated),
            (Causality::Output, _) | (Causality::Local, _) => Some(Initial::Calculated),
        }
    }

    /// True if the variable is an unknown in initialization mode (spec 2.2.8, InitialUnknowns).
    pub fn is_initial_unknown(&self) -> bool {
        match self.causality {
            Causality::Output => matches!(self.effective_initial(), Some(Initial::Approx) | Some(Initial::Calculated)),
            Causality::CalculatedParameter => true,
            _ => false,
        }
    }
}

/// Optional co-simulation capability flags written to `<CoSimulation>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Capabilities {
    pub can_handle_variable_communication_step_size: bool,
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: u32,
    pub can_run_asynchronuously: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_not_use_memory_management_functions: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
}

impl Default for Capabilities {
    fn default() -> Self {
        Capabilities {
            can_handle_variable_communication_step_size: true,
            can_interpolate_inputs: false,
            max_output_derivative_order: 0,
            can_run_asynchronuously: false,
            can_be_instantiated_only_once_per_process: false,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: false,
        }
    }
}

/// `<DefaultExperiment>`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    pub tolerance: Option<f64>,
}

/// A log category (`<LogCategories>`).
#[derive(Clone, Debug, PartialEq)]
pub struct LogCategory {
    pub name: String,
    pub description: String,
}

/// The categories every FMU of this project declares; the export layer logs under these names.
pub fn standard_log_categories() -> Vec<LogCategory> {
    [
        ("logStatusError", "Errors: invalid calls, rejected values, failed steps"),
        ("logStatusWarning", "Warnings: values clamped or suspicious but accepted"),
        ("logCalls", "Every FMI function call with its arguments"),
        ("logEvents", "Model events: saturation, mode switches, internal sub-steps"),
    ]
    .iter()
    .map(|(n, d)| LogCategory { name: n.to_string(), description: d.to_string() })
    .collect()
}

/// Everything about a model that is not a variable.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelInfo {
    /// Model name and model identifier (the shared library's file stem).
    pub model_identifier: String,
    pub description: String,
    pub author: String,
    pub version: String,
    pub generation_tool: String,
    pub default_experiment: DefaultExperiment,
    pub log_categories: Vec<LogCategory>,
    pub capabilities: Capabilities,
}

/// A declaration error found while generating a description.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum DeclarationError {
    #[error("variable `{0}` is declared twice")]
    DuplicateName(String),
    #[error("value reference {vr} is used by both `{a}` and `{b}` of the same type")]
    DuplicateValueReference { vr: u32, a: String, b: String },
    #[error("variable `{name}`: unit `{unit}` is not in the unit table (model-description/src/units.rs)")]
    UnknownUnit { name: String, unit: String },
    #[error("variable `{name}`: declared type `{ty}` is not in the simple-type table")]
    UnknownType { name: String, ty: String },
    #[error("variable `{name}`: {why}")]
    Invalid { name: String, why: String },
}

/// Checks one declaration against the FMI 2.0 rules the generator relies on.
pub fn check_declarations(vars: &[Variable]) -> Result<(), DeclarationError> {
    use std::collections::HashMap;
    let mut names = HashMap::new();
    let mut vrs: HashMap<(VarType, u32), &str> = HashMap::new();
    for v in vars {
        if names.insert(v.name.as_str(), ()).is_some() {
            return Err(DeclarationError::DuplicateName(v.name.clone()));
        }
        if let Some(other) = vrs.insert((v.var_type, v.value_reference), &v.name) {
            return Err(DeclarationError::DuplicateValueReference {
                vr: v.value_reference,
                a: other.to_string(),
                b: v.name.clone(),
            });
        }
        let invalid = |why: &str| DeclarationError::Invalid { name: v.name.clone(), why: why.to_string() };
        if let Some(u) = &v.unit {
            if units::find_unit(u).is_none() {
                return Err(DeclarationError::UnknownUnit { name: v.name.clone(), unit: u.clone() });
            }
        }
        if let Some(t) = &v.declared_type {
            if units::find_simple_type(t).is_none() {
                return Err(DeclarationError::UnknownType { name: v.name.clone(), ty: t.clone() });
            }
        }
        let needs_start = v.causality == Causality::Input
            || matches!(v.effective_initial(), Some(Initial::Exact) | Some(Initial::Approx));
        if needs_start && v.start.is_none() {
            return Err(invalid("needs a start value (input, or initial exact/approx)"));
        }
        if v.effective_initial() == Some(Initial::Calculated) && v.start.is_some() {
            return Err(invalid("initial=calculated must not have a start value"));
        }
        if v.var_type != VarType::Real && v.variability == Variability::Continuous {
            return Err(invalid("only Real variables may be continuous"));
        }
        if matches!(v.causality, Causality::Parameter)
            && !matches!(v.variability, Variability::Fixed | Variability::Tunable)
        {
            return Err(invalid("parameters must be fixed or tunable"));
        }
        if let (Some(lo), Some(hi)) = (v.min, v.max) {
            if lo > hi {
                return Err(invalid("min > max"));
            }
        }
        if let Some(Start::Real(s)) = &v.start {
            if !s.is_finite() {
                return Err(invalid("start value is not finite"));
            }
            if v.min.is_some_and(|lo| *s < lo) || v.max.is_some_and(|hi| *s > hi) {
                return Err(invalid("start value outside [min, max]"));
            }
        }
        let type_ok = matches!(
            (&v.start, v.var_type),
            (None, _)
                | (Some(Start::Real(_)), VarType::Real)
                | (Some(Start::Integer(_)), VarType::Integer)
                | (Some(Start::Boolean(_)), VarType::Boolean)
                | (Some(Start::String(_)), VarType::String)
        );
        if !type_ok {
            return Err(invalid("start value has the wrong type"));
        }
    }
    // dependencies must name inputs or parameters that exist
    for v in vars {
        for d in v.dependencies.iter().flatten() {
            let Some(dep) = vars.iter().find(|x| &x.name == d) else {
                return Err(DeclarationError::Invalid {
                    name: v.name.clone(),
                    why: format!("depends on unknown variable `{d}`"),
                });
            };
            if !matches!(dep.causality, Causality::Input | Causality::Parameter) {
                return Err(DeclarationError::Invalid {
                    name: v.name.clone(),
                    why: format!("dependency `{d}` is neither an input nor a parameter"),
                });
            }
        }
    }
    Ok(())
}
