//! The system: components, resolved connections and parameter values, built by the SSP loader
//! from a system description and the models it names, and loaded once so that it can be
//! instantiated many times cheaply.
//!
//! Loading one from an `.ssd`/`.ssp` is the SSP reader's job (crate `cosim-ssp`, whose crate
//! documentation shows a load-once, run-many loop); [`LoadedSystem::from_models`] builds one from
//! models in memory.

use crate::component::{Component, FmuError, Model, ModelInterface};
use crate::description::SystemDescription;
use crate::scenario::Event;
use anyhow::{anyhow, bail, Result};
use model_description::{Causality, VarType};
use std::path::PathBuf;
use std::sync::Arc;

/// The coupling algorithm of a run.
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

/// How initialization mode propagates the connected values. FMI 2.0 leaves the sequence to the
/// master; these are the three a conformant master may follow.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum InitPattern {
    /// Sweeps in the initialization order, each reading the producers' outputs and setting the
    /// connected inputs, until the inputs no longer change (this master's default).
    #[default]
    Iterate,
    /// One sweep: each component, in the initialization order, gets its connected inputs from
    /// its producers' outputs once (an early component reads outputs of producers that have not
    /// seen their own inputs yet).
    Once,
    /// No propagation: every input keeps its start value until the first step.
    None,
}

impl std::str::FromStr for InitPattern {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "iterate" => Ok(InitPattern::Iterate),
            "once" => Ok(InitPattern::Once),
            "none" => Ok(InitPattern::None),
            _ => Err(format!("unknown initialization pattern `{s}` (iterate, once or none)")),
        }
    }
}

/// The order of the components in the initialization sweeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum InitOrder {
    /// The Gauss-Seidel order from the connection graph (producers before consumers).
    #[default]
    Graph,
    /// The order the components are declared in the SSD.
    Declared,
    /// The Gauss-Seidel order reversed (consumers before their producers).
    Reverse,
}

impl std::str::FromStr for InitOrder {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "graph" => Ok(InitOrder::Graph),
            "declared" => Ok(InitOrder::Declared),
            "reverse" => Ok(InitOrder::Reverse),
            _ => Err(format!("unknown initialization order `{s}` (graph, declared or reverse)")),
        }
    }
}

/// Options of a run. Loading a system file uses `fmu_dir`; [`LoadedSystem::instantiate`] uses
/// the rest.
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
    /// Measure the wall time of every component step (clock reads per step).
    pub profile: bool,
    /// Run even when the run takes more than [`MAX_STEPS`] macro steps.
    pub force: bool,
    /// How initialization propagates the connected values.
    pub init: InitPattern,
    /// The order of the components in the initialization sweeps.
    pub init_order: InitOrder,
    /// Scenario events ([`crate::scenario`]), resolved and checked when instantiating.
    pub events: Vec<Event>,
}

/// A [`RunOptions`] field an error names. The library names it by its field, the `aerostat`
/// command line by its flag ([`OptionError::render`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunOption {
    Step,
    Threads,
    OutputInterval,
    Force,
    Sets,
    Algorithm,
}

impl RunOption {
    /// The [`RunOptions`] field.
    pub fn field(self) -> &'static str {
        match self {
            RunOption::Step => "step",
            RunOption::Threads => "threads",
            RunOption::OutputInterval => "output_interval",
            RunOption::Force => "force",
            RunOption::Sets => "sets",
            RunOption::Algorithm => "algorithm",
        }
    }
}

/// One piece of an [`OptionError`] message.
#[derive(Clone, Debug, PartialEq)]
pub enum Piece {
    Text(String),
    Option(RunOption),
}

/// An invalid combination of [`RunOptions`] values: a message whose option names are left to
/// whoever shows it (field names by default, flags on the command line).
#[derive(Clone, Debug, PartialEq)]
pub struct OptionError(pub Vec<Piece>);

impl OptionError {
    /// The message with each option named by `name`.
    pub fn render(&self, name: impl Fn(RunOption) -> String) -> String {
        self.0
            .iter()
            .map(|p| match p {
                Piece::Text(t) => t.clone(),
                Piece::Option(o) => name(*o),
            })
            .collect()
    }
}

impl std::fmt::Display for OptionError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.render(|o| o.field().to_string()))
    }
}

impl std::error::Error for OptionError {}

/// Builds an [`OptionError`] from text and options in order: `option_error!(Step, " {x} must be positive")`.
#[macro_export]
macro_rules! option_error {
    ($($piece:expr),+ $(,)?) => {
        $crate::system::OptionError(vec![$($crate::system::IntoPiece::into_piece($piece)),+])
    };
}

/// What [`option_error!`] accepts: text or a [`RunOption`].
pub trait IntoPiece {
    fn into_piece(self) -> Piece;
}
impl IntoPiece for RunOption {
    fn into_piece(self) -> Piece {
        Piece::Option(self)
    }
}
impl IntoPiece for String {
    fn into_piece(self) -> Piece {
        Piece::Text(self)
    }
}
impl IntoPiece for &str {
    fn into_piece(self) -> Piece {
        Piece::Text(self.to_string())
    }
}

/// Default [`RunOptions::parallel_threshold_ns`]: 0.2 ms, ten times the ~20 µs that starting the
/// stepping threads costs, so that a parallel step saves more than it spends.
pub const PARALLEL_THRESHOLD_NS: f64 = 2.0e5;

/// Macro steps a run may take without [`RunOptions::force`] (a step too small by mistake would
/// otherwise run for hours).
pub const MAX_STEPS: f64 = 1e8;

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
            parallel_threshold_ns: PARALLEL_THRESHOLD_NS,
            profile: false,
            force: false,
            init: InitPattern::Iterate,
            init_order: InitOrder::Graph,
            events: Vec::new(),
        }
    }
}

/// A typed value for a variable.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

fn parse_bool(s: &str) -> Option<bool> {
    match s.trim() {
        "true" | "1" => Some(true),
        "false" | "0" => Some(false),
        _ => None,
    }
}

impl Value {
    /// Parses `text` as a value of type `ty`.
    pub fn parse(ty: VarType, text: &str) -> Option<Value> {
        let t = text.trim();
        Some(match ty {
            VarType::Real => Value::Real(t.parse().ok()?),
            VarType::Integer => Value::Integer(t.parse().ok()?),
            VarType::Boolean => Value::Boolean(parse_bool(t)?),
            VarType::String => Value::String(text.to_string()),
        })
    }
}

/// Sets variable `vr` of `c` to `v` (one call of the value's type).
pub(crate) fn set_value(c: &mut dyn Component, vr: u32, v: &Value) -> Result<(), FmuError> {
    match v {
        Value::Real(x) => c.set_real(&[vr], &[*x]),
        Value::Integer(x) => c.set_integer(&[vr], &[*x]),
        Value::Boolean(x) => c.set_boolean(&[vr], &[*x]),
        Value::String(s) => c.set_string(vr, s),
    }
}

/// One component of the system: its name and which model it instantiates.
#[derive(Clone, Debug)]
pub struct ComponentDecl {
    pub name: String,
    /// Index into [`LoadedSystem::models`].
    pub model: usize,
}

/// A connection resolved to components and value references (both ends of one type).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Connection {
    pub from: usize,
    pub from_vr: u32,
    pub to: usize,
    pub to_vr: u32,
    pub var_type: VarType,
}

/// A parameter value resolved to a component and value reference.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterValue {
    pub component: usize,
    pub value_reference: u32,
    /// `Component.variable`, for messages.
    pub name: String,
    pub value: Value,
}

/// The system as a plain structure.
#[derive(Clone, Debug, Default)]
pub struct SystemStructure {
    pub name: String,
    pub components: Vec<ComponentDecl>,
    pub connections: Vec<Connection>,
    /// Parameter values of the system description, in the order they apply.
    pub parameters: Vec<ParameterValue>,
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
}

/// A system whose models are loaded (FMUs unpacked, libraries bound): instantiate it as often
/// as wanted with [`Self::instantiate`]. Shareable between threads.
pub struct LoadedSystem {
    /// The system file (or a label for one built in memory), for messages.
    pub path: PathBuf,
    pub description: SystemDescription,
    pub structure: SystemStructure,
    pub models: Vec<Arc<dyn Model>>,
}

impl LoadedSystem {
    /// A system of `models` whose components are `components` (name, index into `models`),
    /// read from `path`, with its connections and parameters not yet resolved (see
    /// [`Self::check_structure`] and [`Self::resolve`]).
    pub fn unresolved(
        path: PathBuf,
        description: SystemDescription,
        components: Vec<ComponentDecl>,
        models: Vec<Arc<dyn Model>>,
    ) -> LoadedSystem {
        LoadedSystem {
            path,
            structure: SystemStructure {
                name: description.name.clone(),
                components,
                start_time: description.start_time,
                stop_time: description.stop_time,
                ..Default::default()
            },
            description,
            models,
        }
    }

    /// A system of models already in memory (e.g. in-process Rust models): `description` names
    /// the components, connections and parameters; `models[i]` is the model of
    /// `description.components[i]` (its `source` is not read). `label` names the system in messages.
    pub fn from_models(
        label: &str,
        description: SystemDescription,
        models: Vec<Arc<dyn Model>>,
    ) -> Result<LoadedSystem> {
        if models.len() != description.components.len() {
            bail!("{label}: {} models for {} components", models.len(), description.components.len());
        }
        let components = description
            .components
            .iter()
            .enumerate()
            .map(|(i, c)| ComponentDecl { name: c.name.clone(), model: i })
            .collect();
        let mut loaded = LoadedSystem::unresolved(PathBuf::from(label), description, components, models);
        loaded.resolve()?;
        Ok(loaded)
    }

    /// The interface of component `i`'s model.
    pub fn interface(&self, i: usize) -> &ModelInterface {
        self.models[self.structure.components[i].model].interface()
    }

    /// Index of the component named `name`.
    pub fn component_index(&self, name: &str) -> Option<usize> {
        self.structure.components.iter().position(|c| c.name == name)
    }

    /// Resolves `Component.variable` and the value text to a parameter value.
    pub fn parameter(&self, key: &str, value: &str) -> Result<ParameterValue> {
        let (comp, var) = key.split_once('.').ok_or_else(|| anyhow!("`{key}`: expected Component.variable"))?;
        let ci = self.component_index(comp).ok_or_else(|| anyhow!("`{key}`: no component `{comp}`"))?;
        let v = self.interface(ci).variable(var).ok_or_else(|| anyhow!("`{key}`: {comp} has no variable `{var}`"))?;
        let value = Value::parse(v.var_type, value)
            .ok_or_else(|| anyhow!("`{key}={value}`: not a valid {} value", v.var_type.as_str()))?;
        Ok(ParameterValue { component: ci, value_reference: v.value_reference, name: key.to_string(), value })
    }

    /// Resolves the description's connections and parameters against the models; the error
    /// lists every finding of [`Self::check_structure`].
    pub fn resolve(&mut self) -> Result<()> {
        let (connections, parameters, findings) = self.check_structure();
        if !findings.is_empty() {
            bail!("{}", findings.join("\n"));
        }
        self.structure.connections = connections;
        self.structure.parameters = parameters;
        Ok(())
    }

    /// Checks the description against the loaded models (unique component names, connectors,
    /// connections, parameter bindings): the resolved connections and parameters, and every
    /// problem found, each one message naming the file and the culprit.
    pub fn check_structure(&self) -> (Vec<Connection>, Vec<ParameterValue>, Vec<String>) {
        let path = self.path.display().to_string();
        let mut findings = Vec::new();
        let mut names = std::collections::HashSet::new();
        for c in &self.description.components {
            if !names.insert(c.name.as_str()) {
                findings
                    .push(format!("{path}: two components are named `{}` (component names must be unique)", c.name));
            }
        }
        for (ci, c) in self.description.components.iter().enumerate() {
            let iface = self.interface(ci);
            for k in &c.connectors {
                let Some(v) = iface.variable(&k.name) else {
                    findings.push(format!(
                        "{path}: component {} declares connector `{}`, which {} has no variable of",
                        c.name, k.name, iface.identifier
                    ));
                    continue;
                };
                let kind_ok = match k.kind.as_str() {
                    "input" => v.causality == Causality::Input,
                    "output" => v.causality == Causality::Output,
                    "parameter" => v.causality == Causality::Parameter,
                    "calculatedParameter" => v.causality == Causality::CalculatedParameter,
                    _ => false,
                };
                if !kind_ok {
                    findings.push(format!(
                        "{path}: connector {}.{} is declared kind=\"{}\" but the FMU's variable has causality {}",
                        c.name,
                        k.name,
                        k.kind,
                        v.causality.as_str()
                    ));
                }
                if let Some(t) = &k.type_name {
                    let type_ok = t == v.var_type.as_str() || (t == "Enumeration" && v.var_type == VarType::Integer);
                    if !type_ok {
                        findings.push(format!(
                            "{path}: connector {}.{} is declared {t} but the FMU's variable is {}",
                            c.name,
                            k.name,
                            v.var_type.as_str()
                        ));
                    }
                }
            }
        }
        let mut fed = std::collections::HashSet::new();
        let mut connections = Vec::new();
        for conn in &self.description.connections {
            let find = |elem: &str, conn_name: &str, want: Causality| -> Result<(usize, u32, VarType)> {
                let ci = self
                    .component_index(elem)
                    .ok_or_else(|| anyhow!("{path}: connection names unknown element `{elem}`"))?;
                let v = self
                    .interface(ci)
                    .variable(conn_name)
                    .ok_or_else(|| anyhow!("{path}: {elem} has no variable `{conn_name}`"))?;
                if v.causality != want {
                    bail!("{path}: {elem}.{conn_name} is {:?}, a connection needs {:?}", v.causality, want);
                }
                Ok((ci, v.value_reference, v.var_type))
            };
            let ends = (
                find(&conn.start_element, &conn.start_connector, Causality::Output),
                find(&conn.end_element, &conn.end_connector, Causality::Input),
            );
            let ((from, from_vr, from_ty), (to, to_vr, to_ty)) = match ends {
                (Ok(a), Ok(b)) => (a, b),
                (a, b) => {
                    findings.extend(a.err().into_iter().chain(b.err()).map(|e| e.to_string()));
                    continue;
                }
            };
            if from_ty != to_ty {
                findings.push(format!(
                    "{path}: connection {}.{} -> {}.{} joins a {} output to a {} input",
                    conn.start_element,
                    conn.start_connector,
                    conn.end_element,
                    conn.end_connector,
                    from_ty.as_str(),
                    to_ty.as_str()
                ));
                continue;
            }
            if from_ty == VarType::String {
                findings.push(format!(
                    "{path}: connection {}.{}: String connections are not supported",
                    conn.start_element, conn.start_connector
                ));
                continue;
            }
            if !fed.insert((to, to_vr)) {
                findings.push(format!(
                    "{path}: input {}.{} has more than one incoming connection (at most one is allowed)",
                    conn.end_element, conn.end_connector
                ));
                continue;
            }
            connections.push(Connection { from, from_vr, to, to_vr, var_type: from_ty });
        }
        let mut parameters = Vec::new();
        for p in &self.description.parameters {
            match self.parameter(&p.name, &p.value) {
                Ok(v) => parameters.push(v),
                Err(e) => findings.push(format!("{path}: parameter binding: {e}")),
            }
        }
        (connections, parameters, findings)
    }

    /// Gauss-Seidel order: topological order of the connection graph without the edges that
    /// carry outputs with no direct feedthrough (known at the start of a step); cycles are
    /// broken in declaration order.
    pub fn gauss_seidel_order(&self) -> Vec<usize> {
        let n = self.structure.components.len();
        let mut edges = vec![Vec::new(); n];
        let mut indeg = vec![0usize; n];
        for l in &self.structure.connections {
            if l.from == l.to {
                continue;
            }
            let feedthrough = self
                .interface(l.from)
                .variables
                .iter()
                .find(|v| v.value_reference == l.from_vr && v.var_type == l.var_type)
                .map(|v| v.feedthrough)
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
}

// A loaded system is shared by the workers of a study.
const _: fn() = || {
    fn shared<T: Send + Sync>() {}
    shared::<LoadedSystem>();
};

#[cfg(test)]
mod tests {
    use super::RunOption::{Force, Step};
    use super::*;

    #[test]
    fn option_errors_name_fields_by_default_and_flags_when_asked() {
        let e = crate::option_error!(Step, " 1e-9 takes 1.000e9 macro steps; pass ", Force, " to run it anyway");
        assert_eq!(e.to_string(), "step 1e-9 takes 1.000e9 macro steps; pass force to run it anyway");
        let flags = e.render(|o| format!("--{}", o.field()));
        assert_eq!(flags, "--step 1e-9 takes 1.000e9 macro steps; pass --force to run it anyway");
        // Through anyhow, as the command line finds it.
        let any = anyhow::Error::from(e.clone()).context("loading");
        assert_eq!(any.chain().nth(1).and_then(|c| c.downcast_ref::<OptionError>()), Some(&e));
    }
}
