#![allow(non_snake_case)] // the library is named by its FMI model identifier
//! A whole SSP system — the aerostat of `examples/aerostat-*.ssd` — as one FMI 2.0 co-simulation
//! FMU. `cargo xtask package-system <ssd>` writes `target/fmu-system/<ssd stem>.fmu`: this library
//! (model identifier `AerostatSystem`), and under `resources/` the SSD ([`SSD_FILE`]), its FMUs
//! ([`FMU_DIR`]) and the run configuration ([`RUN_FILE`]: base step, per-component steps,
//! algorithm).
//!
//! At `fmi2Instantiate` the FMU loads that system with `cosim-ssp` (the loader `aerostat run` uses)
//! and builds its variable table from it ([`SystemInterface::build`]), the same function that wrote
//! the packaged `modelDescription.xml` (the GUID check at instantiation holds them together).
//! `fmi2DoStep` runs the system's [`Execution`] — the same algorithm, multirate schedule and
//! initialisation iteration as `aerostat run` — over as many macro steps as the communication
//! step holds.
//!
//! Interface:
//! * the system's connectors (`ssd:System/ssd:Connectors`): inputs set the component inputs they
//!   are connected to before every step; outputs read the component output they are connected to;
//! * every parameter of every component as `Component.parameter`, its start value the SSD's binding
//!   (else the FMU's start); fixed ones apply at initialisation, tunable ones also between steps.
//!
//! Communication steps: any positive integer multiple of the base step (in whole nanoseconds);
//! another step is refused with `fmi2Discard` and a message naming both. A run lasts at most
//! [`HORIZON`] from its start time.
//!
//! FMI 3.0: the same library exports the `fmi3…` functions over the same model (`fmi-export`'s
//! `api3`); `cargo xtask package-system` also writes the FMI 3.0 twin, `<ssd stem>-fmi3.fmu`.
//!
//! FMU state: `fmi2GetFMUstate` saves every inner FMU's serialised state and the schedule position
//! (macro steps done, time); the held outputs of multirate components are read back from the
//! restored components. `canGetAndSetFMUstate` is true only if every inner FMU can serialise its
//! state.

use anyhow::{anyhow, bail, Context, Result};
use cosim_core::component::FmuError;
use cosim_core::execution::{Execution, SerializedExecution};
use cosim_core::system::{Algorithm, LoadedSystem, RunOptions, Value};
use cosim_core::time::to_ticks;
use cosim_ssp::ssd::{system_interface, SystemConnector};
use cosim_ssp::LoadSystem;
use fmi_export::model_description::{
    units, Capabilities, Causality, DefaultExperiment, Initial, VarType, Variability, Variable,
};
use fmi_export::{FmuModel, FmuVariables, Log, ModelError, Slots, Var};
use fmi_import::Fmi2Model;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};

/// The model identifier (and binary name) of every system FMU.
pub const MODEL_IDENTIFIER: &str = "AerostatSystem";
/// The system description inside `resources/`.
pub const SSD_FILE: &str = "system.ssd";
/// The folder of the system's FMUs inside `resources/`.
pub const FMU_DIR: &str = "fmus";
/// The run configuration inside `resources/` (`key = value` lines: `step`, `component_step`,
/// `algorithm`).
pub const RUN_FILE: &str = "run.txt";
/// The longest run from the start time (s): the inner FMUs are set up with stop time
/// `start + HORIZON`, the importer's stop time being unknown to them.
pub const HORIZON: f64 = 366.0 * 86400.0;

/// How the system runs: what `aerostat run`'s `--step`, `--component-step` and `--algorithm`
/// would say, fixed when the FMU is packaged.
#[derive(Clone, Debug, PartialEq)]
pub struct RunConfig {
    pub step: f64,
    pub component_steps: Vec<(String, f64)>,
    pub algorithm: Algorithm,
}

impl RunConfig {
    /// Reads `key = value` lines (`#` comments).
    pub fn parse(text: &str, file: &str) -> Result<RunConfig> {
        let mut c = RunConfig { step: f64::NAN, component_steps: Vec::new(), algorithm: Algorithm::GaussSeidel };
        for (n, line) in text.lines().enumerate() {
            let line = line.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let at = || format!("{file}:{}", n + 1);
            let (k, v) = line.split_once('=').ok_or_else(|| anyhow!("{}: expected key = value: {line}", at()))?;
            let (k, v) = (k.trim(), v.trim());
            match k {
                "step" => c.step = v.parse().map_err(|_| anyhow!("{}: step = {v} is not a number", at()))?,
                "component_step" => {
                    let (name, h) = v
                        .split_once('=')
                        .ok_or_else(|| anyhow!("{}: component_step = {v}: expected Component=seconds", at()))?;
                    let h: f64 = h.trim().parse().map_err(|_| anyhow!("{}: component_step {v}: not a number", at()))?;
                    c.component_steps.push((name.trim().to_string(), h));
                }
                "algorithm" => c.algorithm = v.parse().map_err(|e: String| anyhow!("{}: {e}", at()))?,
                _ => bail!("{}: unknown key `{k}` (step, component_step, algorithm)", at()),
            }
        }
        if !(c.step.is_finite() && c.step > 0.0) {
            bail!("{file}: no positive `step = <seconds>`");
        }
        Ok(c)
    }

    /// The file [`Self::parse`] reads back.
    pub fn to_text(&self) -> String {
        let mut s =
            format!("# the system's run: base step (s), per-component steps (s), algorithm\nstep = {}\n", self.step);
        for (c, h) in &self.component_steps {
            s.push_str(&format!("component_step = {c}={h}\n"));
        }
        let a = match self.algorithm {
            Algorithm::GaussSeidel => "gauss-seidel",
            Algorithm::Jacobi => "jacobi",
        };
        s.push_str(&format!("algorithm = {a}\n"));
        s
    }

    /// The options of `aerostat run` with this configuration, from `start` for [`HORIZON`].
    pub fn run_options(&self, fmu_dir: &Path, start: f64) -> RunOptions {
        RunOptions {
            start: Some(start),
            stop: Some(start + HORIZON),
            step: self.step,
            algorithm: self.algorithm,
            component_steps: self.component_steps.clone(),
            fmu_dir: fmu_dir.to_path_buf(),
            force: true,
            ..Default::default()
        }
    }
}

/// What a variable of the system FMU is bound to inside the system.
#[derive(Clone, Debug, PartialEq)]
pub enum Binding {
    /// A system input: the component inputs `(component, value reference)` it sets.
    Input(Vec<(usize, u32)>),
    /// A system output: the component output it reads.
    Output(usize, u32),
    /// A component parameter.
    Parameter(usize, u32),
}

/// One variable of the system FMU: its declaration, where its value is held ([`Slots`] of its
/// type, element `slot`) and what it is bound to.
#[derive(Clone, Debug)]
pub struct SystemVariable {
    pub meta: Variable,
    pub slot: usize,
    pub binding: Binding,
}

/// The interface of a system FMU, from its SSD and the FMUs it names.
#[derive(Clone, Debug)]
pub struct SystemInterface {
    pub name: String,
    pub description: String,
    pub variables: Vec<SystemVariable>,
    /// The start values, by type (what `SystemModel::default()` holds).
    pub starts: Slots,
    pub default_experiment: DefaultExperiment,
    pub capabilities: Capabilities,
    pub run: RunConfig,
}

fn start_value(ty: VarType, text: Option<&str>) -> Option<Value> {
    Value::parse(ty, text?)
}

fn push_start(starts: &mut Slots, v: &Value) -> usize {
    match v {
        Value::Real(x) => {
            starts.reals.push(*x);
            starts.reals.len() - 1
        }
        Value::Integer(x) => {
            starts.integers.push(*x);
            starts.integers.len() - 1
        }
        Value::Boolean(x) => {
            starts.booleans.push(*x);
            starts.booleans.len() - 1
        }
        Value::String(_) => unreachable!("String variables are not exposed"),
    }
}

impl SystemInterface {
    /// The interface of `loaded` (an SSD whose text is `ssd_xml`) run as `run`. Errors name the
    /// SSD and the connector, component or variable.
    pub fn build(loaded: &LoadedSystem, ssd_xml: &str, run: RunConfig) -> Result<SystemInterface> {
        let file = loaded.path.display().to_string();
        let declared = system_interface(ssd_xml, &file)?;
        let mut variables = Vec::new();
        let mut starts = Slots::default();
        let mut names = std::collections::HashSet::new();
        let mut descriptions = Vec::new();
        for c in &loaded.structure.components {
            let fmu = loaded.models[c.model]
                .as_any()
                .and_then(|a| a.downcast_ref::<Fmi2Model>())
                .ok_or_else(|| anyhow!("{file}: component {} is not an FMI 2.0 FMU", c.name))?;
            descriptions.push(&fmu.fmu.description);
        }
        // the value a component variable starts at in the system: the SSD's binding, else the FMU's start
        let start_of = |ci: usize, vr: u32, ty: VarType, own: Option<&str>| -> Option<Value> {
            loaded
                .structure
                .parameters
                .iter()
                .rev()
                .find(|p| p.component == ci && p.value_reference == vr)
                .map(|p| p.value.clone())
                .or_else(|| start_value(ty, own))
        };
        let inner = |ci: usize, name: &str| {
            descriptions[ci].variables.iter().find(|v| v.name == name).ok_or_else(|| {
                anyhow!("{file}: component {} has no variable `{name}`", loaded.structure.components[ci].name)
            })
        };
        let component = |name: &str| {
            loaded
                .component_index(name)
                .ok_or_else(|| anyhow!("{file}: a system connection names no component `{name}`"))
        };
        let unit_of = |unit: &Option<String>, declared: &Option<String>| -> (Option<String>, Option<String>) {
            match declared {
                Some(t) if units::find_simple_type(t).is_some() => (unit.clone(), Some(t.clone())),
                _ => (unit.clone().filter(|u| units::find_unit(u).is_some()), None),
            }
        };
        for (k, ends) in &declared.connectors {
            let SystemConnector { name, kind, description, .. } = k;
            if !names.insert(name.clone()) {
                bail!("{file}: two system connectors are named `{name}`");
            }
            let mut targets = Vec::new();
            let mut first = None;
            for (el, conn) in ends {
                let ci = component(el)?;
                let v = inner(ci, conn)?;
                let want = if kind == "input" { Causality::Input } else { Causality::Output };
                if v.causality != want {
                    bail!(
                        "{file}: system {kind} `{name}` is connected to {el}.{conn}, which is {}",
                        v.causality.as_str()
                    );
                }
                if v.var_type == VarType::String {
                    bail!("{file}: system connector `{name}`: String connectors are not supported");
                }
                if let Some((_, ty)) = first {
                    if ty != v.var_type {
                        bail!("{file}: system input `{name}` feeds inputs of different types");
                    }
                }
                first.get_or_insert((ci, v.var_type));
                targets.push((ci, v.value_reference, v));
            }
            let (ci, vr, v) = targets[0];
            let (unit, declared_type) = unit_of(&v.unit, &v.declared_type);
            let mut meta = Variable {
                name: name.clone(),
                value_reference: 0,
                causality: if kind == "input" { Causality::Input } else { Causality::Output },
                variability: v.variability,
                initial: None,
                var_type: v.var_type,
                start: None,
                unit,
                declared_type,
                min: v.min,
                max: v.max,
                description: description.clone().or_else(|| v.description.clone()).unwrap_or_default(),
                dependencies: None,
            };
            let (binding, start) = if kind == "input" {
                let start = start_of(ci, vr, v.var_type, v.start.as_deref()).ok_or_else(|| {
                    anyhow!("{file}: system input `{name}`: {}.{} has no start value", ends[0].0, v.name)
                })?;
                (Binding::Input(targets.iter().map(|t| (t.0, t.1)).collect()), start)
            } else {
                // outputs change only in fmi2DoStep and initialisation: no direct feedthrough
                meta.dependencies = Some(Vec::new());
                meta.min = None;
                meta.max = None;
                let zero = match v.var_type {
                    VarType::Real => Value::Real(0.0),
                    VarType::Integer => Value::Integer(0),
                    _ => Value::Boolean(false),
                };
                (Binding::Output(ci, vr), zero)
            };
            let slot = push_start(&mut starts, &start);
            variables.push(SystemVariable { meta, slot, binding });
        }
        for (ci, c) in loaded.structure.components.iter().enumerate() {
            for v in descriptions[ci].variables.iter().filter(|v| v.causality == Causality::Parameter) {
                if v.var_type == VarType::String {
                    continue; // not exposed: a String parameter keeps its SSD binding
                }
                let name = format!("{}.{}", c.name, v.name);
                if !names.insert(name.clone()) {
                    bail!("{file}: the parameter `{name}` has the name of a system connector");
                }
                let start = start_of(ci, v.value_reference, v.var_type, v.start.as_deref())
                    .ok_or_else(|| anyhow!("{file}: parameter {name} has no start value"))?;
                let (unit, declared_type) = unit_of(&v.unit, &v.declared_type);
                let meta = Variable {
                    name,
                    value_reference: 0,
                    causality: Causality::Parameter,
                    variability: if v.variability == Variability::Tunable {
                        Variability::Tunable
                    } else {
                        Variability::Fixed
                    },
                    initial: Some(Initial::Exact),
                    var_type: v.var_type,
                    start: None,
                    unit,
                    declared_type,
                    min: v.min,
                    max: v.max,
                    description: v.description.clone().unwrap_or_default(),
                    dependencies: None,
                };
                let slot = push_start(&mut starts, &start);
                variables.push(SystemVariable { meta, slot, binding: Binding::Parameter(ci, v.value_reference) });
            }
        }
        let serialisable = descriptions.iter().all(|d| d.can_get_and_set_fmu_state && d.can_serialize_fmu_state);
        let capabilities = Capabilities {
            can_get_and_set_fmu_state: serialisable,
            can_serialize_fmu_state: serialisable,
            ..Capabilities::default()
        };
        let d = &loaded.description;
        let start = d.start_time.unwrap_or(0.0);
        let default_experiment = DefaultExperiment {
            start_time: start,
            stop_time: d.stop_time.unwrap_or(start + 1.0),
            step_size: run.step,
            tolerance: None,
        };
        let description = format!(
            "{} as one FMU: {} components run by the aerostat master ({:?}, base step {} s{}) inside fmi2DoStep",
            d.name,
            loaded.structure.components.len(),
            run.algorithm,
            run.step,
            run.component_steps.iter().map(|(c, h)| format!(", {c} {h} s")).collect::<String>()
        );
        Ok(SystemInterface {
            name: d.name.clone(),
            description,
            variables,
            starts,
            default_experiment,
            capabilities,
            run,
        })
    }

    /// The variable declarations with value references assigned (0, 1, …) and start values.
    pub fn declarations(&self) -> Vec<Variable> {
        let m = SystemModel { slots: self.starts.clone(), applied: self.starts.clone(), live: None, saved: None };
        self.variables
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let mut meta = v.meta.clone();
                meta.value_reference = i as u32;
                let needs_start = meta.causality == Causality::Input
                    || matches!(meta.effective_initial(), Some(Initial::Exact) | Some(Initial::Approx));
                if needs_start {
                    meta.start = Some(match meta.var_type {
                        VarType::Real => fmi_export::model_description::Start::Real(m.slots.reals[v.slot]),
                        VarType::Integer => fmi_export::model_description::Start::Integer(m.slots.integers[v.slot]),
                        _ => fmi_export::model_description::Start::Boolean(m.slots.booleans[v.slot]),
                    });
                }
                meta
            })
            .collect()
    }
}

/// The system a packaged FMU holds: its interface and its loaded FMUs, read once per process from
/// the resources of the first instantiation.
pub struct PackagedSystem {
    pub resources: PathBuf,
    pub interface: SystemInterface,
    pub loaded: LoadedSystem,
}

impl PackagedSystem {
    /// Loads the system under `resources` ([`SSD_FILE`], [`FMU_DIR`], [`RUN_FILE`]).
    pub fn load(resources: &Path) -> Result<PackagedSystem> {
        let ssd = resources.join(SSD_FILE);
        let run_file = resources.join(RUN_FILE);
        let run_text = std::fs::read_to_string(&run_file).with_context(|| run_file.display().to_string())?;
        let run = RunConfig::parse(&run_text, &run_file.display().to_string())?;
        let xml = std::fs::read_to_string(&ssd).with_context(|| ssd.display().to_string())?;
        let fmu_dir = resources.join(FMU_DIR);
        let opts = RunOptions { fmu_dir, ..Default::default() };
        let loaded = LoadedSystem::load(&ssd, &opts)?;
        let interface = SystemInterface::build(&loaded, &xml, run)?;
        Ok(PackagedSystem { resources: resources.to_path_buf(), interface, loaded })
    }
}

static SYSTEM: OnceLock<PackagedSystem> = OnceLock::new();

/// The inner FMUs are unpacked into temporary folders owned by [`SYSTEM`], a static that is never
/// dropped: they are removed when the library is unloaded or the process exits.
#[cfg(target_os = "linux")]
#[used]
#[link_section = ".fini_array"]
static REMOVE_UNPACKED_AT_UNLOAD: extern "C" fn() = remove_unpacked;

#[cfg(target_os = "linux")]
extern "C" fn remove_unpacked() {
    let _ = std::panic::catch_unwind(fmi_import::cleanup::remove_all);
}

/// Keeps this library loaded until the process ends (`RTLD_NODELETE` on itself): the Rust runtime
/// and the inner FMUs register thread-exit destructors in the threads that call the FMU, and an
/// importer that unloads the library before such a thread ends (the `fmi` crate does) would have
/// them called into unmapped code.
#[cfg(target_os = "linux")]
fn pin_library() {
    use std::os::raw::{c_char, c_int, c_void};
    #[repr(C)]
    struct DlInfo {
        dli_fname: *const c_char,
        dli_fbase: *mut c_void,
        dli_sname: *const c_char,
        dli_saddr: *mut c_void,
    }
    extern "C" {
        fn dladdr(addr: *const c_void, info: *mut DlInfo) -> c_int;
        fn dlopen(filename: *const c_char, flags: c_int) -> *mut c_void;
    }
    const RTLD_NOW: c_int = 2;
    const RTLD_NODELETE: c_int = 0x1000;
    let mut info = DlInfo {
        dli_fname: std::ptr::null(),
        dli_fbase: std::ptr::null_mut(),
        dli_sname: std::ptr::null(),
        dli_saddr: std::ptr::null_mut(),
    };
    // SAFETY: dladdr writes `info` for an address inside this library; dlopen of the file it names
    // (already loaded) only raises its reference count and sets NODELETE.
    unsafe {
        if dladdr(pin_library as *const c_void, &mut info) != 0 && !info.dli_fname.is_null() {
            dlopen(info.dli_fname, RTLD_NOW | RTLD_NODELETE);
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn pin_library() {}
static LOADING: Mutex<()> = Mutex::new(());

/// The resources folder of a `fmi2Instantiate` resource location (`file:///…`, `file:/…` or a
/// plain path; `%xx` escapes decoded).
pub fn resources_path(location: &str) -> PathBuf {
    let rest = location
        .strip_prefix("file://localhost")
        .or_else(|| location.strip_prefix("file://"))
        .or_else(|| location.strip_prefix("file:"))
        .unwrap_or(location);
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            if let Ok(b) = u8::from_str_radix(&rest[i + 1..i + 3], 16) {
                out.push(b);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    PathBuf::from(String::from_utf8_lossy(&out).into_owned())
}

fn system() -> Option<&'static PackagedSystem> {
    SYSTEM.get()
}

/// The live system of one instance: its execution, from initialisation on.
pub struct Live {
    pub execution: Execution,
    /// Base step in ns.
    pub base_ticks: i64,
}

/// A saved state of the system ([`SerializedExecution`] as plain serde data).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SavedSystem {
    pub steps_done: u64,
    pub time: f64,
    pub ended: bool,
    pub components: Vec<Vec<u8>>,
}

/// The model behind the C API: the variables' values ([`Slots`]), the live system (shared by the
/// copies the export layer makes of the model around a step) and, in a saved FMU state, the
/// system's serialised state.
#[derive(Clone, Serialize, Deserialize)]
pub struct SystemModel {
    slots: Slots,
    /// The parameter values the inner FMUs hold (the SSD's bindings until one is changed).
    applied: Slots,
    #[serde(skip)]
    live: Option<Arc<Mutex<Live>>>,
    saved: Option<SavedSystem>,
}

impl Default for SystemModel {
    fn default() -> Self {
        let starts = system().map(|s| s.interface.starts.clone()).unwrap_or_default();
        SystemModel { slots: starts.clone(), applied: starts, live: None, saved: None }
    }
}

impl FmuVariables for SystemModel {
    const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;
    const DESCRIPTION: &'static str = "A whole SSP system as one FMU";

    fn variables() -> Vec<Var<Self>> {
        let s = system().expect("the system FMU reads its variables from its resources at fmi2Instantiate");
        s.interface
            .declarations()
            .into_iter()
            .zip(&s.interface.variables)
            .map(|(meta, v)| {
                let mut var = Var::slot(&meta.name, meta.var_type, v.slot);
                var.meta = meta;
                var
            })
            .collect()
    }

    fn default_experiment() -> DefaultExperiment {
        system().map(|s| s.interface.default_experiment).unwrap_or(DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            step_size: 1.0,
            tolerance: None,
        })
    }

    fn description() -> String {
        system().map(|s| s.interface.description.clone()).unwrap_or_else(|| Self::DESCRIPTION.to_string())
    }

    fn capabilities() -> Capabilities {
        system().map(|s| s.interface.capabilities.clone()).unwrap_or_default()
    }

    fn slots(&mut self) -> Option<&mut Slots> {
        Some(&mut self.slots)
    }
}

/// A core error as the model's: a discarded inner step stays a discard (the master may restore a
/// state and retry), anything else is an error; the text names the component, call and time.
fn model_error(e: anyhow::Error) -> ModelError {
    let text = format!("{e:#}");
    let discarded = e.chain().any(|c| {
        c.downcast_ref::<FmuError>().is_some_and(|f| matches!(f, FmuError::Call { status: "fmi2Discard", .. }))
    }) || text.contains("returned fmi2Discard");
    if discarded {
        ModelError::Discard(text)
    } else {
        ModelError::Error(text)
    }
}

impl SystemModel {
    fn live(&self) -> Result<std::sync::MutexGuard<'_, Live>, ModelError> {
        let live = self.live.as_ref().ok_or_else(|| ModelError::Error("the system is not initialized".into()))?;
        live.lock().map_err(|_| ModelError::Error("the system's lock is poisoned (an earlier call panicked)".into()))
    }

    /// Sets the system inputs on the inner components, and the parameters whose value differs
    /// from the one the inner FMUs hold (`self.applied`): at initialisation every parameter,
    /// between steps (`tunable_only`) the tunable ones.
    fn apply(&mut self, e: &mut Execution, s: &PackagedSystem, tunable_only: bool) -> Result<()> {
        for v in &s.interface.variables {
            let i = v.slot;
            let targets: Vec<(usize, u32)> = match &v.binding {
                Binding::Input(t) => t.clone(),
                Binding::Parameter(ci, vr) => {
                    if tunable_only && v.meta.variability != Variability::Tunable {
                        continue;
                    }
                    let (a, b) = (&self.slots, &self.applied);
                    let same = match v.meta.var_type {
                        VarType::Real => a.reals[i].to_bits() == b.reals[i].to_bits(),
                        VarType::Integer => a.integers[i] == b.integers[i],
                        _ => a.booleans[i] == b.booleans[i],
                    };
                    if same {
                        continue;
                    }
                    vec![(*ci, *vr)]
                }
                Binding::Output(..) => continue,
            };
            for (ci, vr) in targets {
                let c = e.component_mut(ci).ok_or_else(|| anyhow!("no component {ci}"))?;
                match v.meta.var_type {
                    VarType::Real => c.set_real(&[vr], &[self.slots.reals[i]])?,
                    VarType::Integer => c.set_integer(&[vr], &[self.slots.integers[i]])?,
                    _ => c.set_boolean(&[vr], &[self.slots.booleans[i]])?,
                }
            }
            if matches!(v.binding, Binding::Parameter(..)) {
                match v.meta.var_type {
                    VarType::Real => self.applied.reals[i] = self.slots.reals[i],
                    VarType::Integer => self.applied.integers[i] = self.slots.integers[i],
                    _ => self.applied.booleans[i] = self.slots.booleans[i],
                }
            }
        }
        Ok(())
    }

    /// Reads the system outputs from the inner components.
    fn read_outputs(&mut self, e: &mut Execution, s: &PackagedSystem) -> Result<()> {
        for v in &s.interface.variables {
            if let Binding::Output(ci, vr) = v.binding {
                let c = e.component_mut(ci).ok_or_else(|| anyhow!("no component {ci}"))?;
                match v.meta.var_type {
                    VarType::Real => c.get_real(&[vr], &mut self.slots.reals[v.slot..v.slot + 1])?,
                    VarType::Integer => c.get_integer(&[vr], &mut self.slots.integers[v.slot..v.slot + 1])?,
                    _ => c.get_boolean(&[vr], &mut self.slots.booleans[v.slot..v.slot + 1])?,
                }
            }
        }
        Ok(())
    }
}

impl FmuModel for SystemModel {
    fn prepare(resource_location: Option<&str>) -> Result<(), String> {
        let location = resource_location.ok_or("fmuResourceLocation is NULL: the system is in the FMU's resources")?;
        let resources = resources_path(location);
        let _guard = LOADING.lock().map_err(|_| "an earlier instantiation panicked".to_string())?;
        if let Some(s) = SYSTEM.get() {
            if s.resources != resources {
                // one library file serves one FMU: its system is loaded once per process
                return Err(format!(
                    "this library already runs the system of {} (resources {} asked for)",
                    s.resources.display(),
                    resources.display()
                ));
            }
            return Ok(());
        }
        pin_library();
        let s = PackagedSystem::load(&resources).map_err(|e| format!("loading the system: {e:#}"))?;
        let _ = SYSTEM.set(s);
        Ok(())
    }

    fn initialize(&mut self, start_time: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        let s = system().ok_or_else(|| ModelError::Error("the system is not loaded".into()))?;
        let opts = s.interface.run.run_options(&s.resources.join(FMU_DIR), start_time);
        let base_ticks = to_ticks(opts.step)
            .filter(|&t| t > 0)
            .ok_or_else(|| ModelError::Error(format!("base step {} s is not a whole number of ns", opts.step)))?;
        // a fresh execution each time: initialisation may be re-run after parameters changed
        let mut execution = s.loaded.instantiate(&opts).map_err(model_error)?;
        // a fresh execution holds the SSD's bindings
        self.applied = s.interface.starts.clone();
        self.apply(&mut execution, s, false).map_err(model_error)?;
        execution.initialize().map_err(model_error)?;
        self.read_outputs(&mut execution, s).map_err(model_error)?;
        self.live = Some(Arc::new(Mutex::new(Live { execution, base_ticks })));
        self.saved = None;
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        let s = system().ok_or_else(|| ModelError::Error("the system is not loaded".into()))?;
        let live = self.live.clone().ok_or_else(|| ModelError::Error("the system is not initialized".into()))?;
        let mut live = live.lock().map_err(|_| ModelError::Error("the system's lock is poisoned".into()))?;
        let base = live.base_ticks;
        let n = match to_ticks(step) {
            Some(t) if t > 0 && t % base == 0 => (t / base) as u64,
            _ => {
                return Err(ModelError::Discard(format!(
                "communicationStepSize = {step} s is not a positive integer multiple of the system's base step {} s",
                s.interface.run.step
            )))
            }
        };
        let e = &mut live.execution;
        if e.steps_done() + n > e.total_steps() {
            return Err(ModelError::Discard(format!(
                "the step from t = {time} s by {step} s goes past the system FMU's horizon of {HORIZON} s from its start"
            )));
        }
        self.apply(e, s, true).map_err(model_error)?;
        for _ in 0..n {
            let more =
                e.step().map_err(|err| model_error(err.context(format!("system step from t = {} s", e.time()))))?;
            if !more {
                let reached = e.time();
                let why = e.early_end().map(|i| i.to_string()).unwrap_or_else(|| "the run ended".into());
                self.read_outputs(e, s).map_err(model_error)?;
                return Err(ModelError::Terminated { reached, message: why });
            }
        }
        self.read_outputs(e, s).map_err(model_error)?;
        Ok(())
    }

    fn validate_state(&self) -> Result<(), ModelError> {
        if let Some(s) = system() {
            let st = &s.interface.starts;
            let shaped = |a: &Slots| {
                a.reals.len() == st.reals.len()
                    && a.integers.len() == st.integers.len()
                    && a.booleans.len() == st.booleans.len()
            };
            if !shaped(&self.slots) || !shaped(&self.applied) {
                return Err(ModelError::Error("the state holds the values of another system's variables".into()));
            }
            if let Some(saved) = &self.saved {
                if saved.components.len() != s.loaded.structure.components.len() {
                    return Err(ModelError::Error(format!(
                        "the state holds {} components, the system has {}",
                        saved.components.len(),
                        s.loaded.structure.components.len()
                    )));
                }
            }
        }
        Ok(())
    }

    fn capture(&self) -> Result<Self, ModelError> {
        let saved = match &self.live {
            None => None,
            Some(_) => {
                let mut live = self.live()?;
                let e = live.execution.save_serialized().map_err(model_error)?;
                Some(SavedSystem { steps_done: e.steps_done, time: e.time, ended: e.ended, components: e.components })
            }
        };
        Ok(SystemModel { slots: self.slots.clone(), applied: self.applied.clone(), live: self.live.clone(), saved })
    }

    fn reinstate(&mut self, current: &Self) -> Result<(), ModelError> {
        self.live = current.live.clone();
        // the live model keeps no copy of the bytes (the importer's state does)
        match self.saved.take() {
            // a state from before initialisation: the next initialisation starts a new system
            None => self.live = None,
            Some(saved) => {
                let mut live = self.live()?;
                let e = SerializedExecution {
                    steps_done: saved.steps_done,
                    time: saved.time,
                    ended: saved.ended,
                    components: saved.components,
                };
                live.execution.restore_serialized(&e).map_err(model_error)?;
            }
        }
        Ok(())
    }
}

fmi_export::export_fmu!(SystemModel, runtime_table);

/// The FMI 2.0 and FMI 3.0 `modelDescription.xml` of the system under `resources` — what the
/// FMU's binary declares when instantiated from there (the same table, built by `fmi-export`).
/// For `cargo xtask package-system`; one system per process (the table is built once).
pub fn model_descriptions(resources: &Path) -> Result<(String, String)> {
    SystemModel::prepare(Some(&resources.display().to_string())).map_err(|e| anyhow!("{e}"))?;
    std::panic::catch_unwind(|| {
        let t = __fmi2_export::table();
        (t.xml.clone(), t.xml3.clone())
    })
    .map_err(|p| {
        anyhow!("the system's variables are not a valid FMI interface: {}", fmi_export::api::panic_message(&*p))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_run_configuration_reads_back_what_it_writes() {
        let c = RunConfig {
            step: 0.05,
            component_steps: vec![("Thermal".into(), 20.0), ("Tether".into(), 0.1)],
            algorithm: Algorithm::Jacobi,
        };
        assert_eq!(RunConfig::parse(&c.to_text(), "run.txt").unwrap(), c);
        let o = c.run_options(Path::new("/r/fmus"), 100.0);
        assert_eq!((o.start, o.stop, o.step, o.force), (Some(100.0), Some(100.0 + HORIZON), 0.05, true));
    }

    #[test]
    fn a_bad_run_configuration_is_named_by_file_line_and_key() {
        let e = RunConfig::parse("step = 0.05\nstride = 2\n", "run.txt").unwrap_err().to_string();
        assert!(e.contains("run.txt:2") && e.contains("`stride`"), "{e}");
        let e = RunConfig::parse("step = fast\n", "run.txt").unwrap_err().to_string();
        assert!(e.contains("run.txt:1") && e.contains("fast"), "{e}");
        let e = RunConfig::parse("# nothing\n", "run.txt").unwrap_err().to_string();
        assert!(e.contains("no positive `step"), "{e}");
    }

    #[test]
    fn resource_locations_become_paths() {
        assert_eq!(resources_path("file:///tmp/a%20b/resources"), PathBuf::from("/tmp/a b/resources"));
        assert_eq!(resources_path("file://localhost/x/resources/"), PathBuf::from("/x/resources/"));
        assert_eq!(resources_path("file:/x/resources"), PathBuf::from("/x/resources"));
        // FMI 3.0 passes a plain path
        assert_eq!(resources_path("/x/resources/"), PathBuf::from("/x/resources"));
    }
}
