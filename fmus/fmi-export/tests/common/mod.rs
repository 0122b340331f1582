//! Shared part of the conformance suite: a small test model exported with
//! `fmi_export::export_fmu!`, and a thin safe wrapper that calls the generated C functions
//! exactly as an importer would (real `fmi2CallbackFunctions`, logger writing to a
//! `Mutex<Vec<..>>` reached through `componentEnvironment`).
//!
//! Each integration-test file is its own binary and includes this module once (`mod common;`),
//! so `export_fmu!` is invoked exactly once per binary.
#![allow(dead_code, non_snake_case)]

use fmi_export::ffi::*;
use fmi_export::{FmuModel, FmuVariables, Log, ModelError};
use serde::{Deserialize, Serialize};
use std::ffi::{CStr, CString};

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

pub use __fmi2_export as api;

// ------------------------------------------------------------------------------------------------
// Logger
// ------------------------------------------------------------------------------------------------

// One implementation, shared with the in-process harness of the FMU crates' tests.
#[allow(unused_imports)]
pub use fmi_export::testing::{callbacks, lossy, Entry, LogSink};

// ------------------------------------------------------------------------------------------------
// Safe wrapper around one instance
// ------------------------------------------------------------------------------------------------

pub fn guid() -> String {
    api::table().guid.clone()
}

/// Raw instantiate, for the instantiation tests. Returns the component (maybe NULL).
pub fn instantiate_raw(
    name: Option<&str>,
    fmu_type: fmi2Type,
    guid: Option<&str>,
    sink: &LogSink,
    logging_on: bool,
) -> fmi2Component {
    let name_c = name.map(|n| CString::new(n).unwrap());
    let guid_c = guid.map(|g| CString::new(g).unwrap());
    let cb = callbacks(sink);
    unsafe {
        api::fmi2Instantiate(
            name_c.as_ref().map_or(std::ptr::null(), |c| c.as_ptr()),
            fmu_type,
            guid_c.as_ref().map_or(std::ptr::null(), |c| c.as_ptr()),
            c"file:///nonexistent".as_ptr(),
            &cb,
            FMI2_FALSE,
            if logging_on { FMI2_TRUE } else { FMI2_FALSE },
        )
    }
}

pub struct Fmu {
    pub c: fmi2Component,
    pub log: Box<LogSink>,
    /// Strings that must outlive a `fmi2SetString` call.
    keep: Vec<CString>,
}

// FMI 2.0 lets an instance move between threads (one call at a time).
unsafe impl Send for Fmu {}

impl Fmu {
    pub fn new(name: &str) -> Fmu {
        Self::with_logging(name, false)
    }

    pub fn with_logging(name: &str, logging_on: bool) -> Fmu {
        let log = Box::<LogSink>::default();
        let c = instantiate_raw(Some(name), FMI2_CO_SIMULATION, Some(&guid()), &log, logging_on);
        assert!(!c.is_null(), "fmi2Instantiate failed:\n{}", log.dump());
        Fmu { c, log, keep: Vec::new() }
    }

    /// `fmi2SetupExperiment(start, stop?)`, enter and exit initialization mode, asserting OK.
    pub fn init(&mut self, start: f64, stop: Option<f64>) {
        assert_eq!(self.setup(start, stop), fmi2OK, "{}", self.log.dump());
        assert_eq!(self.enter_init(), fmi2OK, "{}", self.log.dump());
        assert_eq!(self.exit_init(), fmi2OK, "{}", self.log.dump());
    }

    pub fn initialized(name: &str) -> Fmu {
        let mut f = Fmu::new(name);
        f.init(0.0, None);
        f
    }

    pub fn setup(&mut self, start: f64, stop: Option<f64>) -> fmi2Status {
        unsafe {
            api::fmi2SetupExperiment(
                self.c,
                FMI2_FALSE,
                0.0,
                start,
                if stop.is_some() { FMI2_TRUE } else { FMI2_FALSE },
                stop.unwrap_or(0.0),
            )
        }
    }
    pub fn enter_init(&mut self) -> fmi2Status {
        unsafe { api::fmi2EnterInitializationMode(self.c) }
    }
    pub fn exit_init(&mut self) -> fmi2Status {
        unsafe { api::fmi2ExitInitializationMode(self.c) }
    }
    pub fn terminate(&mut self) -> fmi2Status {
        unsafe { api::fmi2Terminate(self.c) }
    }
    pub fn reset(&mut self) -> fmi2Status {
        unsafe { api::fmi2Reset(self.c) }
    }
    pub fn do_step(&mut self, t: f64, h: f64) -> fmi2Status {
        unsafe { api::fmi2DoStep(self.c, t, h, FMI2_TRUE) }
    }
    pub fn cancel_step(&mut self) -> fmi2Status {
        unsafe { api::fmi2CancelStep(self.c) }
    }

    pub fn set_debug_logging(&mut self, on: bool, cats: &[&str]) -> fmi2Status {
        let cs: Vec<CString> = cats.iter().map(|c| CString::new(*c).unwrap()).collect();
        let ptrs: Vec<fmi2String> = cs.iter().map(|c| c.as_ptr()).collect();
        let p = if ptrs.is_empty() { std::ptr::null() } else { ptrs.as_ptr() };
        unsafe { api::fmi2SetDebugLogging(self.c, if on { FMI2_TRUE } else { FMI2_FALSE }, ptrs.len(), p) }
    }

    // --- values ---------------------------------------------------------------------------------

    pub fn get_reals(&mut self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut out = vec![f64::from_bits(0x7ff8_dead_beef_0000); vrs.len()];
        let s = unsafe { api::fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }
    /// One Real, asserting OK.
    #[track_caller]
    pub fn real(&mut self, vr: u32) -> f64 {
        let (s, v) = self.get_reals(&[vr]);
        assert_eq!(s, fmi2OK, "fmi2GetReal({vr}):\n{}", self.log.dump());
        v[0]
    }
    pub fn set_reals(&mut self, vrs: &[u32], vals: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), vals.len());
        unsafe { api::fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) }
    }
    pub fn set_real(&mut self, vr: u32, v: f64) -> fmi2Status {
        self.set_reals(&[vr], &[v])
    }

    pub fn get_integers(&mut self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut out = vec![i32::MIN; vrs.len()];
        let s = unsafe { api::fmi2GetInteger(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }
    #[track_caller]
    pub fn integer(&mut self, vr: u32) -> i32 {
        let (s, v) = self.get_integers(&[vr]);
        assert_eq!(s, fmi2OK, "fmi2GetInteger({vr}):\n{}", self.log.dump());
        v[0]
    }
    pub fn set_integer(&mut self, vr: u32, v: i32) -> fmi2Status {
        unsafe { api::fmi2SetInteger(self.c, &vr, 1, &v) }
    }

    pub fn get_booleans(&mut self, vrs: &[u32]) -> (fmi2Status, Vec<fmi2Boolean>) {
        let mut out = vec![-7; vrs.len()];
        let s = unsafe { api::fmi2GetBoolean(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }
    pub fn set_boolean_raw(&mut self, vr: u32, v: fmi2Boolean) -> fmi2Status {
        unsafe { api::fmi2SetBoolean(self.c, &vr, 1, &v) }
    }

    pub fn get_strings(&mut self, vrs: &[u32]) -> (fmi2Status, Vec<Option<String>>) {
        let mut out: Vec<fmi2String> = vec![std::ptr::null(); vrs.len()];
        let s = unsafe { api::fmi2GetString(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        let strings = out
            .iter()
            .map(|&p| if p.is_null() { None } else { Some(unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_string()) })
            .collect();
        (s, strings)
    }
    pub fn set_strings(&mut self, vrs: &[u32], vals: &[&str]) -> fmi2Status {
        let cs: Vec<CString> = vals.iter().map(|v| CString::new(*v).unwrap()).collect();
        let ptrs: Vec<fmi2String> = cs.iter().map(|c| c.as_ptr()).collect();
        let s = unsafe { api::fmi2SetString(self.c, vrs.as_ptr(), vrs.len(), ptrs.as_ptr()) };
        // Keep them alive anyway, as a careless importer might expect.
        self.keep.extend(cs);
        s
    }

    // --- status ---------------------------------------------------------------------------------

    pub fn get_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, fmi2Status) {
        let mut v = fmi2Pending;
        let s = unsafe { api::fmi2GetStatus(self.c, kind, &mut v) };
        (s, v)
    }
    pub fn get_real_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, f64) {
        let mut v = f64::NAN;
        let s = unsafe { api::fmi2GetRealStatus(self.c, kind, &mut v) };
        (s, v)
    }
    pub fn get_integer_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, i32) {
        let mut v = -1;
        let s = unsafe { api::fmi2GetIntegerStatus(self.c, kind, &mut v) };
        (s, v)
    }
    pub fn get_boolean_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, fmi2Boolean) {
        let mut v = -1;
        let s = unsafe { api::fmi2GetBooleanStatus(self.c, kind, &mut v) };
        (s, v)
    }
    pub fn get_string_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, Option<String>) {
        let mut v: fmi2String = std::ptr::null();
        let s = unsafe { api::fmi2GetStringStatus(self.c, kind, &mut v) };
        (s, if v.is_null() { None } else { Some(unsafe { lossy(v) }) })
    }

    // --- FMU state ------------------------------------------------------------------------------

    pub fn get_state(&mut self, state: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { api::fmi2GetFMUstate(self.c, state) }
    }
    pub fn set_state(&mut self, state: fmi2FMUstate) -> fmi2Status {
        unsafe { api::fmi2SetFMUstate(self.c, state) }
    }
    pub fn free_state(&mut self, state: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { api::fmi2FreeFMUstate(self.c, state) }
    }
    pub fn serialized_size(&mut self, state: fmi2FMUstate) -> (fmi2Status, usize) {
        let mut n = usize::MAX;
        let s = unsafe { api::fmi2SerializedFMUstateSize(self.c, state, &mut n) };
        (s, n)
    }
    pub fn serialize_into(&mut self, state: fmi2FMUstate, buf: &mut [u8]) -> fmi2Status {
        unsafe { api::fmi2SerializeFMUstate(self.c, state, buf.as_mut_ptr() as *mut fmi2Byte, buf.len()) }
    }
    /// Size query + serialisation, asserting OK.
    #[track_caller]
    pub fn serialize(&mut self, state: fmi2FMUstate) -> Vec<u8> {
        let (s, n) = self.serialized_size(state);
        assert_eq!(s, fmi2OK, "{}", self.log.dump());
        let mut buf = vec![0u8; n];
        assert_eq!(self.serialize_into(state, &mut buf), fmi2OK, "{}", self.log.dump());
        buf
    }
    pub fn deserialize(&mut self, bytes: &[u8], state: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { api::fmi2DeSerializeFMUstate(self.c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), state) }
    }

    // --- helpers --------------------------------------------------------------------------------

    /// Runs `n` steps of `h` from the current time `t0`, asserting OK; returns the bit patterns of
    /// (y, x) after each step.
    #[track_caller]
    pub fn run(&mut self, t0: f64, h: f64, n: usize) -> Vec<(u64, u64)> {
        let mut out = Vec::with_capacity(n);
        let mut t = t0;
        for _ in 0..n {
            assert_eq!(self.do_step(t, h), fmi2OK, "step at t = {t}:\n{}", self.log.dump());
            t += h;
            let (s, v) = self.get_reals(&[vr::Y, vr::X]);
            assert_eq!(s, fmi2OK);
            out.push((v[0].to_bits(), v[1].to_bits()));
        }
        out
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        if !self.c.is_null() {
            unsafe { api::fmi2FreeInstance(self.c) };
            self.c = std::ptr::null_mut();
        }
    }
}

/// Exact solution of the test model for a constant input (the model is integrated exactly, so
/// the FMU must agree to rounding).
pub fn exact_x(x0: f64, k: f64, u: f64, t: f64) -> f64 {
    u / k + (x0 - u / k) * (-k * t).exp()
}
