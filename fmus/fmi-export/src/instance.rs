//! One FMU instance: the FMI 2.0 co-simulation state machine, value access with validation,
//! logging, state save/restore. Everything here is safe Rust; `crate::api` adapts it to the C ABI.

use crate::ffi::fmi2Status::{self, *};
use crate::ffi::{fmi2CallbackLogger, fmi2ComponentEnvironment};
use crate::model::{declared_variables, model_info, Field, FmuModel, Log, ModelError, Var};
use bincode::Options;
use model_description::{Causality, Initial, VarType, Variability};
use serde::{Deserialize, Serialize};
use std::ffi::CString;

/// Co-simulation states of FMI 2.0 (spec 4.2.4). `StepInProgress` never occurs: steps are
/// synchronous.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FsmState {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

use FsmState::*;

/// FMI functions, for the state table and for messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    Get,
    Set,
    FmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
}

/// May `call` be made in `state`? (FMI 2.0 spec, section 4.2.4, table of allowed calls.)
pub fn allowed(call: Call, state: FsmState) -> bool {
    use Call::*;
    let after_init = matches!(state, StepComplete | StepFailed | StepCanceled | Terminated | Error);
    match call {
        SetDebugLogging | Reset | FmuState => state != Fatal,
        SetupExperiment | EnterInitializationMode => state == Instantiated,
        ExitInitializationMode => state == InitializationMode,
        Terminate => matches!(state, StepComplete | StepFailed | StepCanceled | Error),
        Get | GetDirectionalDerivative => state == InitializationMode || after_init,
        Set | SetRealInputDerivatives => {
            matches!(state, Instantiated | InitializationMode | StepComplete)
        }
        GetRealOutputDerivatives => after_init,
        DoStep => state == StepComplete,
        CancelStep => false,
        GetStatus => matches!(state, StepComplete | StepFailed | StepCanceled | Terminated),
    }
}

/// Log categories, in the order of `model_description::standard_log_categories`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Error = 0,
    Warning = 1,
    Calls = 2,
    Events = 3,
}

pub const CATEGORY_NAMES: [&str; 4] = ["logStatusError", "logStatusWarning", "logCalls", "logEvents"];

/// The importer's logger.
#[derive(Clone, Copy)]
pub struct Callbacks {
    pub logger: fmi2CallbackLogger,
    pub env: fmi2ComponentEnvironment,
}

// The callbacks are plain C function pointers and an opaque environment pointer that the
// importer hands us; FMI 2.0 lets an instance be used from any thread (one call at a time).
unsafe impl Send for Callbacks {}

/// Where log messages go: the importer's callback, or (in Rust tests) a vector.
pub enum Sink {
    Callback(Callbacks),
    Memory(Vec<(fmi2Status, String, String)>),
}

/// Logging state of an instance.
pub struct Logger {
    pub instance_name: CString,
    pub sink: Sink,
    /// Enabled categories. Errors and warnings are on from instantiation; debug categories follow
    /// `loggingOn` and `fmi2SetDebugLogging`.
    pub enabled: [bool; 4],
}

impl Logger {
    pub fn log(&mut self, category: Category, status: fmi2Status, msg: &str) {
        if !self.enabled[category as usize] {
            return;
        }
        let cat = CATEGORY_NAMES[category as usize];
        match &mut self.sink {
            Sink::Memory(v) => v.push((status, cat.to_string(), msg.to_string())),
            Sink::Callback(cb) => {
                let Some(f) = cb.logger else { return };
                // The message is passed as the format string: '%' would be read as a
                // conversion by printf-style loggers, so it is spelled out.
                let text = msg.replace('%', " percent").replace('\0', " ");
                let c_msg = CString::new(text).unwrap_or_default();
                let c_cat = CString::new(cat).unwrap_or_default();
                // SAFETY: the importer promised a valid logger for the lifetime of the instance.
                unsafe {
                    f(cb.env, self.instance_name.as_ptr(), status, c_cat.as_ptr(), c_msg.as_ptr());
                }
            }
        }
    }
}

/// Model-side logging adapter.
struct ModelLog<'a>(&'a mut Logger);
impl Log for ModelLog<'_> {
    fn event(&mut self, msg: &str) {
        self.0.log(Category::Events, fmi2OK, msg);
    }
    fn warning(&mut self, msg: &str) {
        self.0.log(Category::Warning, fmi2Warning, msg);
    }
}

/// What `fmi2GetFMUstate` saves and `fmi2SetFMUstate` restores: everything that determines the
/// following steps.
#[derive(Clone, Serialize, Deserialize)]
pub struct Snapshot<M> {
    pub model: M,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub state: FsmState,
    pub outputs_stale: bool,
    pub last_successful_time: f64,
    /// The model asked to end the simulation (`fmi2GetBooleanStatus(fmi2Terminated)`).
    pub terminated: bool,
}

/// The variable table of a model, built once per model type.
pub struct Table<M> {
    pub vars: Vec<Var<M>>,
    pub xml: String,
    pub xml_c: CString,
    pub guid: String,
}

impl<M: FmuModel> Table<M> {
    pub fn build() -> Self {
        let vars = declared_variables::<M>();
        let metas: Vec<_> = vars.iter().map(|v| v.meta.clone()).collect();
        let info = model_info::<M>();
        let xml = model_description::generate(&info, &metas)
            .unwrap_or_else(|e| panic!("invalid declaration of {}: {e}", M::MODEL_IDENTIFIER));
        let guid = model_description::guid_of(&info, &metas).expect("checked above");
        let xml_c = CString::new(xml.clone()).expect("XML has no NUL");
        Table { vars, xml, xml_c, guid }
    }
}

/// An FMU instance.
pub struct Instance<M: 'static> {
    pub table: &'static Table<M>,
    pub logger: Logger,
    pub snap: Snapshot<M>,
    /// Strings handed out by `fmi2GetString`, valid until the next call.
    pub string_buffer: Vec<CString>,
}

/// Result of an instance method: a status, with the message already logged.
pub type Status = fmi2Status;

impl<M: FmuModel> Instance<M> {
    pub fn new(table: &'static Table<M>, name: &str, sink: Sink, logging_on: bool) -> Self {
        let logger = Logger {
            instance_name: CString::new(name.replace('\0', " ")).unwrap_or_default(),
            sink,
            enabled: [true, true, logging_on, logging_on],
        };
        Instance { table, logger, snap: Self::fresh_snapshot(), string_buffer: Vec::new() }
    }

    fn fresh_snapshot() -> Snapshot<M> {
        Snapshot {
            model: M::default(),
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            state: Instantiated,
            outputs_stale: true,
            last_successful_time: 0.0,
            terminated: false,
        }
    }

    pub fn state(&self) -> FsmState {
        self.snap.state
    }

    pub fn time(&self) -> f64 {
        self.snap.time
    }

    pub fn model(&self) -> &M {
        &self.snap.model
    }

    pub fn error(&mut self, msg: &str) -> Status {
        self.logger.log(Category::Error, fmi2Error, msg);
        fmi2Error
    }

    fn discard(&mut self, msg: &str) -> Status {
        self.logger.log(Category::Warning, fmi2Discard, msg);
        fmi2Discard
    }

    pub fn trace(&mut self, msg: impl FnOnce() -> String) {
        if self.logger.enabled[Category::Calls as usize] {
            let m = msg();
            self.logger.log(Category::Calls, fmi2OK, &m);
        }
    }

    /// Checks the state table; logs and returns `Err(fmi2Error)` if the call is not allowed.
    pub fn check(&mut self, call: Call, fname: &str) -> Result<(), Status> {
        if allowed(call, self.snap.state) {
            Ok(())
        } else {
            let st = self.snap.state;
            Err(self.error(&format!("{fname}: not allowed in state {st:?}")))
        }
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status {
        if let Err(s) = self.check(Call::SetDebugLogging, "fmi2SetDebugLogging") {
            return s;
        }
        if categories.is_empty() {
            // All categories on, or all *debug* categories off: errors and warnings are reported
            // regardless unless switched off by name.
            if on {
                self.logger.enabled = [true; 4];
            } else {
                self.logger.enabled[Category::Calls as usize] = false;
                self.logger.enabled[Category::Events as usize] = false;
            }
            return fmi2OK;
        }
        for c in categories {
            if !CATEGORY_NAMES.contains(&c.as_str()) {
                return self.error(&format!(
                    "fmi2SetDebugLogging: unknown log category \"{c}\" (declared: {})",
                    CATEGORY_NAMES.join(", ")
                ));
            }
        }
        for c in categories {
            let i = CATEGORY_NAMES.iter().position(|n| n == c).expect("checked");
            self.logger.enabled[i] = on;
        }
        fmi2OK
    }

    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Status {
        if let Err(s) = self.check(Call::SetupExperiment, "fmi2SetupExperiment") {
            return s;
        }
        if !start.is_finite() {
            return self.error(&format!("fmi2SetupExperiment: startTime = {start} is not finite"));
        }
        if let Some(t) = stop {
            if !t.is_finite() || t < start {
                return self.error(&format!(
                    "fmi2SetupExperiment: stopTime = {t} is not a finite time after startTime = {start}"
                ));
            }
        }
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0) {
                return self.error(&format!("fmi2SetupExperiment: tolerance = {tol} must be positive"));
            }
        }
        self.snap.start_time = start;
        self.snap.time = start;
        self.snap.last_successful_time = start;
        self.snap.stop_time = stop;
        fmi2OK
    }

    fn run_initialize(&mut self) -> Result<(), Status> {
        let t = self.snap.start_time;
        let mut log = ModelLog(&mut self.logger);
        let r =
            self.snap.model.initialize(t, &mut log).and_then(|_| self.snap.model.update_outputs(t, &mut log)).and_then(
                |_| match non_finite_real(self.table, &mut self.snap.model) {
                    Some(why) => Err(ModelError::Error(format!("it produced {why}"))),
                    None => Ok(()),
                },
            );
        match r {
            Ok(()) => {
                self.snap.outputs_stale = false;
                Ok(())
            }
            Err(ModelError::Discard(m))
            | Err(ModelError::Error(m))
            | Err(ModelError::Terminated { message: m, .. }) => Err(self.error(&format!("initialization failed: {m}"))),
        }
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.check(Call::EnterInitializationMode, "fmi2EnterInitializationMode") {
            return s;
        }
        self.snap.state = InitializationMode;
        self.snap.outputs_stale = true;
        fmi2OK
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.check(Call::ExitInitializationMode, "fmi2ExitInitializationMode") {
            return s;
        }
        match self.run_initialize() {
            Ok(()) => {
                self.snap.state = StepComplete;
                fmi2OK
            }
            Err(s) => {
                self.snap.state = Error;
                s
            }
        }
    }

    pub fn terminate(&mut self) -> Status {
        if let Err(s) = self.check(Call::Terminate, "fmi2Terminate") {
            return s;
        }
        self.snap.state = Terminated;
        fmi2OK
    }

    pub fn reset(&mut self) -> Status {
        if let Err(s) = self.check(Call::Reset, "fmi2Reset") {
            return s;
        }
        self.snap = Self::fresh_snapshot();
        self.string_buffer.clear();
        fmi2OK
    }

    /// Brings outputs up to date with the inputs before they are read.
    fn refresh(&mut self) -> Result<(), Status> {
        if !self.snap.outputs_stale {
            return Ok(());
        }
        match self.snap.state {
            InitializationMode => self.run_initialize(),
            StepComplete => {
                let t = self.snap.time;
                let mut log = ModelLog(&mut self.logger);
                let r = self.snap.model.update_outputs(t, &mut log).and_then(|_| {
                    match non_finite_real(self.table, &mut self.snap.model) {
                        Some(why) => Err(ModelError::Discard(format!("it produced {why}"))),
                        None => Ok(()),
                    }
                });
                match r {
                    Ok(()) => {
                        self.snap.outputs_stale = false;
                        Ok(())
                    }
                    Err(ModelError::Discard(m)) | Err(ModelError::Terminated { message: m, .. }) => {
                        Err(self.discard(&format!("output evaluation: {m}")))
                    }
                    Err(ModelError::Error(m)) => {
                        self.snap.state = Error;
                        Err(self.error(&format!("output evaluation: {m}")))
                    }
                }
            }
            _ => Ok(()),
        }
    }

    fn lookup(&mut self, vr: u32, ty: VarType, fname: &str) -> Result<usize, Status> {
        let table = self.table;
        match table.vars.get(vr as usize) {
            Some(v) if v.meta.var_type == ty => Ok(vr as usize),
            Some(v) => Err(self.error(&format!(
                "{fname}: value reference {vr} is `{}` of type {}, not {}",
                v.meta.name,
                v.meta.var_type.as_str(),
                ty.as_str()
            ))),
            None => Err(self.error(&format!(
                "{fname}: unknown value reference {vr} (this FMU has {} variables)",
                table.vars.len()
            ))),
        }
    }

    /// Reads values of type `ty` into `out` through `read`.
    pub fn get<T>(
        &mut self,
        vrs: &[u32],
        ty: VarType,
        fname: &str,
        mut read: impl FnMut(&Field<M>, &mut M) -> T,
        out: &mut [T],
    ) -> Status {
        if let Err(s) = self.check(Call::Get, fname) {
            return s;
        }
        if vrs.len() != out.len() {
            return self.error(&format!("{fname}: {} value references but {} values", vrs.len(), out.len()));
        }
        // parameters and inputs read back what was set: only computed values need the model
        // brought up to date (in initialization mode that is a whole initialisation)
        let computed = vrs.iter().any(|&vr| {
            self.table
                .vars
                .get(vr as usize)
                .is_some_and(|v| !matches!(v.meta.causality, Causality::Parameter | Causality::Input))
        });
        if computed {
            if let Err(s) = self.refresh() {
                return s;
            }
        }
        for (k, &vr) in vrs.iter().enumerate() {
            let i = match self.lookup(vr, ty, fname) {
                Ok(i) => i,
                Err(s) => return s,
            };
            out[k] = read(&self.table.vars[i].field, &mut self.snap.model);
        }
        fmi2OK
    }

    /// Why `var` cannot be set in the current state, if it cannot.
    fn set_forbidden(&self, var: &model_description::Variable) -> Option<String> {
        let name = &var.name;
        match var.causality {
            Causality::Output | Causality::CalculatedParameter | Causality::Independent => {
                return Some(format!("`{name}` is {} and cannot be set", var.causality.as_str()))
            }
            _ => {}
        }
        if var.variability == Variability::Constant {
            return Some(format!("`{name}` is a constant and cannot be set"));
        }
        let initial = var.effective_initial();
        let ok = match self.snap.state {
            Instantiated => {
                var.causality == Causality::Input || matches!(initial, Some(Initial::Exact) | Some(Initial::Approx))
            }
            InitializationMode => var.causality == Causality::Input || initial == Some(Initial::Exact),
            StepComplete => {
                var.causality == Causality::Input
                    || (var.causality == Causality::Parameter && var.variability == Variability::Tunable)
            }
            _ => false,
        };
        if ok {
            None
        } else {
            Some(format!(
                "`{name}` ({} {}) cannot be set in state {:?}",
                var.variability.as_str(),
                var.causality.as_str(),
                self.snap.state
            ))
        }
    }

    /// Validates all values first, then writes them: a rejected call changes nothing.
    pub fn set<T: Copy + std::fmt::Debug>(
        &mut self,
        vrs: &[u32],
        values: &[T],
        ty: VarType,
        fname: &str,
        validate: impl Fn(&model_description::Variable, T) -> Result<(), String>,
        mut write: impl FnMut(&Field<M>, &mut M, T),
    ) -> Status {
        if let Err(s) = self.check(Call::Set, fname) {
            return s;
        }
        if vrs.len() != values.len() {
            return self.error(&format!("{fname}: {} value references but {} values", vrs.len(), values.len()));
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            let i = match self.lookup(vr, ty, fname) {
                Ok(i) => i,
                Err(s) => return s,
            };
            let meta = &self.table.vars[i].meta;
            if let Some(why) = self.set_forbidden(meta) {
                return self.error(&format!("{fname}: {why}"));
            }
            if let Err(why) = validate(meta, x) {
                let name = meta.name.clone();
                let allowed = self.table.vars[i]
                    .variants
                    .map(|v| format!(" (the variants: {})", crate::model::variants_text(v)))
                    .unwrap_or_default();
                return self.error(&format!("{fname}: rejected {name} = {x:?}: {why}{allowed}"));
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            write(&self.table.vars[vr as usize].field, &mut self.snap.model, x);
        }
        self.snap.outputs_stale = true;
        fmi2OK
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        if let Err(s) = self.check(Call::DoStep, "fmi2DoStep") {
            return s;
        }
        if !(h.is_finite() && h > 0.0) {
            return self.error(&format!("fmi2DoStep: communicationStepSize = {h} must be positive and finite"));
        }
        let now = self.snap.time;
        let tol = 1e-9 * now.abs().max(1.0);
        if !t.is_finite() || (t - now).abs() > tol {
            return self
                .error(&format!("fmi2DoStep: currentCommunicationPoint = {t} does not match the FMU time {now}"));
        }
        if let Some(stop) = self.snap.stop_time {
            if t + h > stop + 1e-9 * stop.abs().max(1.0) {
                return self.error(&format!(
                    "fmi2DoStep: step to {} goes past the stopTime {stop} given to fmi2SetupExperiment",
                    t + h
                ));
            }
        }
        // A step whose end is not a finite time after `t` cannot be represented (h below the
        // resolution of t, or t + h overflowing): refused without touching the instance.
        let end = t + h;
        if !(end.is_finite() && end > t) {
            self.snap.state = StepFailed;
            self.snap.last_successful_time = now;
            return self.discard(&format!(
                "fmi2DoStep: communicationStepSize = {h} from t = {t} does not give a representable later time (t + h = {end})"
            ));
        }
        if let Err(s) = self.refresh() {
            return s;
        }
        let mut log = ModelLog(&mut self.logger);
        // Work on a copy so that a failed step leaves the last good state in place.
        let mut next = self.snap.model.clone();
        let r = next.do_step(t, h, &mut log);
        // Never hand out NaN or infinities: a step that produced one is discarded.
        let r = r.and_then(|()| match non_finite_real(self.table, &mut next) {
            Some(why) => Err(ModelError::Discard(format!("the step produced {why}"))),
            None => Ok(()),
        });
        match r {
            Ok(()) => {
                self.snap.model = next;
                self.snap.time = end;
                self.snap.last_successful_time = end;
                self.snap.outputs_stale = false;
                fmi2OK
            }
            Err(ModelError::Discard(m)) => {
                self.snap.state = StepFailed;
                self.snap.last_successful_time = now;
                self.discard(&format!("fmi2DoStep from t = {t} by {h}: {m}"))
            }
            Err(ModelError::Terminated { reached, message }) => {
                // The model went as far as it can: keep that state if it is a valid partial step.
                self.snap.state = StepFailed;
                self.snap.terminated = true;
                if reached > t && reached <= end && non_finite_real(self.table, &mut next).is_none() {
                    self.snap.model = next;
                    self.snap.time = reached;
                    self.snap.outputs_stale = false;
                }
                self.snap.last_successful_time = self.snap.time;
                let at = self.snap.time;
                self.discard(&format!(
                    "fmi2DoStep from t = {t} by {h}: {message}; simulation ended at t = {at} (fmi2Terminated)"
                ))
            }
            Err(ModelError::Error(m)) => {
                self.snap.state = Error;
                self.error(&format!("fmi2DoStep from t = {t} by {h}: {m}"))
            }
        }
    }

    pub fn save(&mut self) -> Result<Snapshot<M>, Status> {
        self.check(Call::FmuState, "fmi2GetFMUstate")?;
        Ok(self.snap.clone())
    }

    pub fn restore(&mut self, s: &Snapshot<M>) -> Status {
        if let Err(st) = self.check(Call::FmuState, "fmi2SetFMUstate") {
            return st;
        }
        let mut s = s.clone();
        if let Err(why) = validate_snapshot(self.table, &mut s) {
            return self.error(&format!("fmi2SetFMUstate: refused state: {why}"));
        }
        self.snap = s;
        fmi2OK
    }

    pub fn serialize(&self, s: &Snapshot<M>) -> Vec<u8> {
        let mut out = Vec::with_capacity(64);
        out.extend_from_slice(&self.state_tag());
        bincode::serialize_into(&mut out, s).expect("serialising to memory cannot fail");
        out
    }

    /// A tag derived from the FMU's GUID, so that a state of another FMU or of another interface
    /// version is refused.
    fn state_tag(&self) -> [u8; 8] {
        // FNV-1a, 64 bit, of the GUID
        let mut h: u64 = 0xcbf29ce484222325;
        for b in self.table.guid.bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x100000001b3);
        }
        h.to_le_bytes()
    }

    pub fn deserialize(&mut self, bytes: &[u8]) -> Result<Snapshot<M>, Status> {
        self.check(Call::FmuState, "fmi2DeSerializeFMUstate")?;
        if bytes.len() < 8 || bytes[..8] != self.state_tag() {
            return Err(self.error(&format!(
                "fmi2DeSerializeFMUstate: {} bytes are not a serialized state of {}",
                bytes.len(),
                M::MODEL_IDENTIFIER
            )));
        }
        let body = &bytes[8..];
        // A corrupt length prefix must not make bincode allocate gigabytes: no valid state is
        // larger than the blob that holds it.
        let opts = bincode::DefaultOptions::new()
            .with_fixint_encoding()
            .allow_trailing_bytes()
            .with_limit(body.len() as u64 + 64);
        match opts.deserialize::<Snapshot<M>>(body) {
            Ok(s) if bincode::serialized_size(&s).ok() != Some(body.len() as u64) => Err(self.error(&format!(
                "fmi2DeSerializeFMUstate: {} bytes do not hold exactly one state of {}",
                bytes.len(),
                M::MODEL_IDENTIFIER
            ))),
            Ok(mut s) => match validate_snapshot(self.table, &mut s) {
                Ok(()) => Ok(s),
                Err(why) => Err(self.error(&format!("fmi2DeSerializeFMUstate: refused state: {why}"))),
            },
            Err(e) => Err(self.error(&format!("fmi2DeSerializeFMUstate: corrupt state: {e}"))),
        }
    }

    pub fn unsupported(&mut self, call: Call, fname: &str, why: &str) -> Status {
        if let Err(s) = self.check(call, fname) {
            return s;
        }
        self.error(&format!("{fname}: not supported ({why})"))
    }

    pub fn fatal(&mut self, msg: &str) -> Status {
        self.snap.state = Fatal;
        self.logger.log(Category::Error, fmi2Fatal, msg);
        fmi2Fatal
    }
}

/// The first Real variable of `m` that is NaN or infinite, as "`name` = value".
fn non_finite_real<M>(table: &Table<M>, m: &mut M) -> Option<String> {
    for v in &table.vars {
        if let Field::Real(g) = &v.field {
            let x = *g(m);
            if !x.is_finite() {
                return Some(format!("`{}` = {x}", v.meta.name));
            }
        }
    }
    None
}

/// Checks a state before it replaces the instance's (`fmi2SetFMUstate`, `fmi2DeSerializeFMUstate`):
/// times finite and ordered, every variable as `fmi2Set*` would accept it (parameters and inputs
/// within their type's range and min/max, every Real finite), then the model's internal state
/// ([`FmuModel::validate_state`]).
pub fn validate_snapshot<M: FmuModel>(table: &Table<M>, s: &mut Snapshot<M>) -> Result<(), String> {
    for (name, x) in [("time", s.time), ("start time", s.start_time), ("last successful time", s.last_successful_time)]
    {
        if !x.is_finite() {
            return Err(format!("{name} = {x} is not finite"));
        }
    }
    if let Some(stop) = s.stop_time {
        if !stop.is_finite() || stop < s.start_time {
            return Err(format!("stop time = {stop} is not a finite time after the start time {}", s.start_time));
        }
        if s.time > stop + 1e-9 * stop.abs().max(1.0) {
            return Err(format!("time = {} is after the stop time {stop}", s.time));
        }
    }
    if s.time < s.start_time - 1e-9 * s.start_time.abs().max(1.0) {
        return Err(format!("time = {} is before the start time {}", s.time, s.start_time));
    }
    if s.state == Fatal {
        return Err("it is the state of an instance that had a fatal error".into());
    }
    for v in &table.vars {
        let meta = &v.meta;
        let ranged = matches!(meta.causality, Causality::Parameter | Causality::Input);
        let why = match &v.field {
            Field::Real(g) => {
                let x = *g(&mut s.model);
                if ranged {
                    validate_real(meta, x).err().map(|w| format!("`{}` = {x}: {w}", meta.name))
                } else if !x.is_finite() {
                    Some(format!("`{}` = {x}: value is not finite", meta.name))
                } else {
                    None
                }
            }
            Field::Integer(g) => {
                let x = *g(&mut s.model);
                ranged.then(|| validate_integer(meta, x).err().map(|w| format!("`{}` = {x}: {w}", meta.name))).flatten()
            }
            Field::Boolean(_) | Field::String(_) => None,
        };
        if let Some(why) = why {
            return Err(why);
        }
    }
    s.model.validate_state().map_err(|e| match e {
        ModelError::Discard(m) | ModelError::Error(m) | ModelError::Terminated { message: m, .. } => m,
    })
}

/// Range and finiteness check applied to every Real that is set.
pub fn validate_real(v: &model_description::Variable, x: f64) -> Result<(), String> {
    if !x.is_finite() {
        return Err("value is not finite".into());
    }
    if let Some(lo) = v.min {
        if x < lo {
            return Err(format!("below min = {lo}"));
        }
    }
    if let Some(hi) = v.max {
        if x > hi {
            return Err(format!("above max = {hi}"));
        }
    }
    Ok(())
}

pub fn validate_integer(v: &model_description::Variable, x: i32) -> Result<(), String> {
    validate_real(v, x as f64)
}

pub fn read_real<M>(f: &Field<M>, m: &mut M) -> f64 {
    match f {
        Field::Real(g) => *g(m),
        _ => unreachable!("type checked by lookup"),
    }
}
pub fn write_real<M>(f: &Field<M>, m: &mut M, x: f64) {
    if let Field::Real(g) = f {
        *g(m) = x;
    }
}
pub fn read_integer<M>(f: &Field<M>, m: &mut M) -> i32 {
    match f {
        Field::Integer(g) => *g(m),
        _ => unreachable!("type checked by lookup"),
    }
}
pub fn write_integer<M>(f: &Field<M>, m: &mut M, x: i32) {
    if let Field::Integer(g) = f {
        *g(m) = x;
    }
}
pub fn read_boolean<M>(f: &Field<M>, m: &mut M) -> bool {
    match f {
        Field::Boolean(g) => *g(m),
        _ => unreachable!("type checked by lookup"),
    }
}
pub fn write_boolean<M>(f: &Field<M>, m: &mut M, x: bool) {
    if let Field::Boolean(g) = f {
        *g(m) = x;
    }
}
