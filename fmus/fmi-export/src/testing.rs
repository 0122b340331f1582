//! An in-process importer for tests: drives a model through the same generic C entry points
//! ([`crate::api`]) that `export_fmu!` exports, with a real logger callback, so that a test sees
//! exactly the statuses, messages and panic handling an importer would (without loading a
//! shared library).
//!
//! ```ignore
//! let mut f = Harness::new(Tether::__fmi2_export::table());
//! f.init(0.0);
//! assert_eq!(f.do_step(0.0, 1e10), fmi2Status::fmi2Discard);
//! ```
//!
//! [`conformance`] is the other way in: through the `fmi2*` symbols an `export_fmu!` generated.

pub mod conformance;

use crate::api;
use crate::ffi::*;
use crate::instance::{Snapshot, Table};
use crate::model::FmuModel;
use std::ffi::{CStr, CString};
use std::marker::PhantomData;
use std::os::raw::c_char;
use std::sync::Mutex;

/// One logged message.
#[derive(Clone, Debug)]
pub struct Entry {
    pub instance: String,
    pub status: fmi2Status,
    pub category: String,
    pub message: String,
}

/// What `componentEnvironment` points to: the messages logged through [`callbacks`].
#[derive(Default)]
pub struct LogSink {
    entries: Mutex<Vec<Entry>>,
}

impl LogSink {
    pub fn all(&self) -> Vec<Entry> {
        self.entries.lock().unwrap_or_else(|p| p.into_inner()).clone()
    }
    pub fn clear(&self) {
        self.entries.lock().unwrap_or_else(|p| p.into_inner()).clear();
    }
    /// The log as text, one message a line.
    pub fn dump(&self) -> String {
        self.all()
            .iter()
            .map(|e| format!("  [{} {} {}] {}\n", e.status.name(), e.instance, e.category, e.message))
            .collect()
    }
    /// Entries whose message contains every needle.
    pub fn find(&self, needles: &[&str]) -> Vec<Entry> {
        self.all().into_iter().filter(|e| needles.iter().all(|n| e.message.contains(n))).collect()
    }
    /// Asserts that some entry has `status` and contains all `needles`; returns it.
    #[track_caller]
    pub fn expect(&self, status: fmi2Status, needles: &[&str]) -> Entry {
        match self.find(needles).into_iter().find(|e| e.status == status) {
            Some(e) => e,
            None => panic!("no {status:?} log entry containing {needles:?}; log:\n{}", self.dump()),
        }
    }
    pub fn count_category(&self, cat: &str) -> usize {
        self.all().iter().filter(|e| e.category == cat).count()
    }
}

/// A C string as text (`<NULL>` for a null pointer).
///
/// # Safety
/// `p` is null or points to a NUL-terminated string.
pub unsafe fn lossy(p: *const c_char) -> String {
    unsafe {
        if p.is_null() {
            "<NULL>".to_string()
        } else {
            CStr::from_ptr(p).to_string_lossy().into_owned()
        }
    }
}

/// Logger with the five fixed arguments, called through the variadic pointer type (ABI
/// compatible on x86-64 SysV; what ctypes-based importers such as fmpy do too).
unsafe extern "C" fn sink_logger(
    env: fmi2ComponentEnvironment,
    instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    unsafe {
        if env.is_null() {
            return;
        }
        let sink = &*(env as *const LogSink);
        let e = Entry { instance: lossy(instance_name), status, category: lossy(category), message: lossy(message) };
        sink.entries.lock().unwrap_or_else(|p| p.into_inner()).push(e);
    }
}

type FixedLogger = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String);
type VariadicLogger =
    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);

/// Callbacks that log into `sink` (which must outlive every instance given them).
pub fn callbacks(sink: &LogSink) -> fmi2CallbackFunctions {
    let f: FixedLogger = sink_logger;
    // SAFETY: see `sink_logger`.
    let logger: fmi2CallbackLogger = Some(unsafe { std::mem::transmute::<FixedLogger, VariadicLogger>(f) });
    fmi2CallbackFunctions {
        logger,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: sink as *const LogSink as *mut _,
    }
}

/// `model` with `set` applied: the struct update `M { field: v, ..model }` for tests outside the
/// model's crate, where the private fields of a model forbid that syntax.
pub fn with<M>(mut model: M, set: impl FnOnce(&mut M)) -> M {
    set(&mut model);
    model
}

/// Value reference of the variable `name` in `table` (panics if unknown).
#[track_caller]
pub fn value_reference<M: FmuModel>(table: &Table<M>, name: &str) -> u32 {
    table.vars.iter().find(|v| v.meta.name == name).unwrap_or_else(|| panic!("no variable {name}")).meta.value_reference
}

/// One instance of `M`, freed on drop.
pub struct Harness<M: FmuModel> {
    pub c: fmi2Component,
    table: &'static Table<M>,
    log: Box<LogSink>,
    _m: PhantomData<M>,
}

// The state handles the harness takes are the ones it handed out (or deliberately foreign ones,
// which the export layer must refuse): a test harness, not an API for arbitrary pointers.
#[allow(clippy::not_unsafe_ptr_arg_deref)]
impl<M: FmuModel> Harness<M> {
    /// Instantiates with the right GUID, debug logging off.
    pub fn new(table: &'static Table<M>) -> Self {
        let log = Box::<LogSink>::default();
        let cb = callbacks(&log);
        let name = CString::new("harness").expect("no NUL");
        let guid = CString::new(table.guid.clone()).expect("no NUL");
        // SAFETY: valid strings and callbacks; the sink outlives the instance (freed in drop).
        let c = unsafe {
            api::instantiate::<M>(
                table,
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                std::ptr::null(),
                &cb,
                FMI2_FALSE,
                FMI2_FALSE,
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate failed");
        Harness { c, table, log, _m: PhantomData }
    }

    /// Every message logged so far.
    pub fn log(&self) -> Vec<Entry> {
        self.log.all()
    }

    /// The log as text, one message a line.
    pub fn log_text(&self) -> String {
        self.log().iter().map(|e| format!("[{} {}] {}\n", e.status.name(), e.category, e.message)).collect()
    }

    pub fn clear_log(&self) {
        self.log.clear();
    }

    /// Value reference of the variable `name` (panics if unknown).
    pub fn vr(&self, name: &str) -> u32 {
        value_reference(self.table, name)
    }

    pub fn setup(&mut self, start: f64, stop: Option<f64>) -> fmi2Status {
        unsafe {
            api::setup_experiment::<M>(
                self.c,
                FMI2_FALSE,
                0.0,
                start,
                stop.is_some() as fmi2Boolean,
                stop.unwrap_or(0.0),
            )
        }
    }
    pub fn enter_init(&mut self) -> fmi2Status {
        unsafe { api::enter_initialization_mode::<M>(self.c) }
    }
    pub fn exit_init(&mut self) -> fmi2Status {
        unsafe { api::exit_initialization_mode::<M>(self.c) }
    }
    /// Setup at `start` (no stop time), enter and exit initialization, asserting OK.
    #[track_caller]
    pub fn init(&mut self, start: f64) {
        assert_eq!(self.setup(start, None), fmi2Status::fmi2OK, "{}", self.log_text());
        assert_eq!(self.enter_init(), fmi2Status::fmi2OK, "{}", self.log_text());
        assert_eq!(self.exit_init(), fmi2Status::fmi2OK, "{}", self.log_text());
    }
    pub fn do_step(&mut self, t: f64, h: f64) -> fmi2Status {
        unsafe { api::do_step::<M>(self.c, t, h, FMI2_TRUE) }
    }
    pub fn reset(&mut self) -> fmi2Status {
        unsafe { api::reset::<M>(self.c) }
    }
    pub fn terminate(&mut self) -> fmi2Status {
        unsafe { api::terminate::<M>(self.c) }
    }
    pub fn set_debug_logging(&mut self, on: bool) -> fmi2Status {
        unsafe { api::set_debug_logging::<M>(self.c, on as fmi2Boolean, 0, std::ptr::null()) }
    }

    pub fn get_real(&mut self, name: &str) -> (fmi2Status, f64) {
        let vr = self.vr(name);
        let mut v = f64::NAN;
        let s = unsafe { api::get_real::<M>(self.c, &vr, 1, &mut v) };
        (s, v)
    }
    /// A Real, asserting OK.
    #[track_caller]
    pub fn real(&mut self, name: &str) -> f64 {
        let (s, v) = self.get_real(name);
        assert_eq!(s, fmi2Status::fmi2OK, "fmi2GetReal({name}):\n{}", self.log_text());
        v
    }
    pub fn set_real(&mut self, name: &str, x: f64) -> fmi2Status {
        let vr = self.vr(name);
        unsafe { api::set_real::<M>(self.c, &vr, 1, &x) }
    }
    pub fn set_integer(&mut self, name: &str, x: i32) -> fmi2Status {
        let vr = self.vr(name);
        unsafe { api::set_integer::<M>(self.c, &vr, 1, &x) }
    }
    pub fn set_boolean(&mut self, name: &str, x: bool) -> fmi2Status {
        let vr = self.vr(name);
        let v = x as fmi2Boolean;
        unsafe { api::set_boolean::<M>(self.c, &vr, 1, &v) }
    }

    pub fn last_successful_time(&mut self) -> (fmi2Status, f64) {
        let mut v = f64::NAN;
        let s = unsafe { api::get_real_status::<M>(self.c, FMI2_LAST_SUCCESSFUL_TIME, &mut v) };
        (s, v)
    }
    pub fn terminated(&mut self) -> (fmi2Status, bool) {
        let mut v = -1;
        let s = unsafe { api::get_boolean_status::<M>(self.c, FMI2_TERMINATED, &mut v) };
        (s, v == FMI2_TRUE)
    }

    /// `fmi2GetFMUstate` into a new state (asserting OK).
    #[track_caller]
    pub fn get_state(&mut self) -> fmi2FMUstate {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(unsafe { api::get_fmu_state::<M>(self.c, &mut st) }, fmi2Status::fmi2OK, "{}", self.log_text());
        st
    }
    /// The model inside a state from [`Self::get_state`] or [`Self::deserialize`], for tests
    /// that corrupt it.
    ///
    /// # Safety
    /// `st` must be a live state of this model.
    pub unsafe fn state_model(st: fmi2FMUstate) -> &'static mut M {
        unsafe { &mut (*(st as *mut Snapshot<M>)).model }
    }
    pub fn set_state(&mut self, st: fmi2FMUstate) -> fmi2Status {
        unsafe { api::set_fmu_state::<M>(self.c, st) }
    }
    pub fn free_state(&mut self, mut st: fmi2FMUstate) -> fmi2Status {
        unsafe { api::free_fmu_state::<M>(self.c, &mut st) }
    }
    /// Serialized bytes of a state (asserting OK).
    #[track_caller]
    pub fn serialize(&mut self, st: fmi2FMUstate) -> Vec<u8> {
        let mut n = 0usize;
        assert_eq!(unsafe { api::serialized_fmu_state_size::<M>(self.c, st, &mut n) }, fmi2Status::fmi2OK);
        let mut buf = vec![0u8; n];
        assert_eq!(
            unsafe { api::serialize_fmu_state::<M>(self.c, st, buf.as_mut_ptr() as *mut fmi2Byte, n) },
            fmi2Status::fmi2OK
        );
        buf
    }
    /// `fmi2DeSerializeFMUstate` into a new state.
    pub fn deserialize(&mut self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        let s =
            unsafe { api::deserialize_fmu_state::<M>(self.c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut st) };
        (s, st)
    }
}

impl<M: FmuModel> Drop for Harness<M> {
    fn drop(&mut self) {
        unsafe { api::free_instance::<M>(self.c) };
    }
}
