//! One FMU instance: the FMI 2.0 co-simulation state machine, value access with validation,
//! logging, state save/restore. Everything here is safe Rust; `crate::api` adapts it to the C ABI.
//!
//! By concern: [`state_machine`] (the table of allowed calls), [`logging`] (categories, the
//! importer's callback), this module (the instance, its life cycle and `fmi2DoStep`), `access`
//! (`fmi2Get*`/`fmi2Set*` and the field accessors), `snapshot` (FMU states: save, restore,
//! serialise, and the checks a restored state must pass) and [`validation`] (value ranges).

mod access;
pub mod logging;
pub mod snapshot;
pub mod state_machine;
pub mod validation;

pub use access::{read_boolean, read_integer, read_real, write_boolean, write_integer, write_real};
pub use logging::{status3, Callbacks, Callbacks3, Category, Logger, Sink, CATEGORY_NAMES};
pub use snapshot::validate_snapshot;
pub use state_machine::{allowed, Call, FsmState};
pub use validation::{validate_integer, validate_real};

use crate::ffi::fmi2Status::{self, *};
use crate::model::{declared_variables, model_info, FmuModel, ModelError, Var};
use logging::ModelLog;
use serde::{Deserialize, Serialize};
use std::ffi::CString;
use validation::non_finite_real;
use FsmState::*;

/// Relative tolerance (of max(|t|, 1 s)) within which a communication point matches the FMU's
/// time and a step may reach past the stop time: masters that accumulate `t += h` in floating
/// point arrive a few ulps off the exact sum, and such a master must still be served.
pub const TIME_TOLERANCE: f64 = 1e-9;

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
    /// The FMI 3.0 description of the same declarations, and its instantiation token.
    pub xml3: String,
    pub xml3_c: CString,
    pub token3: String,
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
        let xml3 = model_description::generate3(&info, &metas)
            .unwrap_or_else(|e| panic!("invalid FMI 3.0 declaration of {}: {e}", M::MODEL_IDENTIFIER));
        let token3 = model_description::instantiation_token_of(&info, &metas).expect("checked above");
        let xml3_c = CString::new(xml3.clone()).expect("XML has no NUL");
        Table { vars, xml, xml_c, guid, xml3, xml3_c, token3 }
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

    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        if let Err(s) = self.check(Call::DoStep, "fmi2DoStep") {
            return s;
        }
        if !(h.is_finite() && h > 0.0) {
            return self.error(&format!("fmi2DoStep: communicationStepSize = {h} must be positive and finite"));
        }
        let now = self.snap.time;
        let tol = TIME_TOLERANCE * now.abs().max(1.0);
        if !t.is_finite() || (t - now).abs() > tol {
            return self
                .error(&format!("fmi2DoStep: currentCommunicationPoint = {t} does not match the FMU time {now}"));
        }
        if let Some(stop) = self.snap.stop_time {
            if t + h > stop + TIME_TOLERANCE * stop.abs().max(1.0) {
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
