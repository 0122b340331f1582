//! The conformance wrapper: drives one instance through the `fmi2*` symbols that
//! [`export_fmu!`](crate::export_fmu) generated for an in-process model, by value reference,
//! exactly as an importer that loaded the shared library would (real callbacks, the logger
//! writing into a [`LogSink`]). Unlike [`Harness`](super::Harness), which calls the generic entry
//! points of [`crate::api`], this goes through the exported symbols themselves, so it also sees
//! what they add (the run-time `prepare`, the panic guards around the table).
//!
//! ```ignore
//! fmi_export::export_fmu!(TestModel);
//! fmi_export::conformance_functions!(TestModel);
//! type Fmu = fmi_export::testing::conformance::Fmu<TestModel>;
//! let mut f = Fmu::initialized("a");
//! assert_eq!(f.do_step(0.0, 0.1), fmi2Status::fmi2OK);
//! ```

use super::{callbacks, lossy, value_reference, LogSink};
use crate::ffi::*;
use crate::instance::Table;
use crate::model::FmuModel;
use std::ffi::{CStr, CString};
use std::marker::PhantomData;

/// The FMI 2.0 co-simulation entry points of one exported model, as an importer resolves them.
#[allow(missing_docs)]
#[derive(Clone, Copy)]
pub struct Fmi2Functions {
    pub get_types_platform: unsafe extern "C" fn() -> fmi2String,
    pub get_version: unsafe extern "C" fn() -> fmi2String,
    pub set_debug_logging: unsafe extern "C" fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> fmi2Status,
    pub instantiate: unsafe extern "C" fn(
        fmi2String,
        fmi2Type,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component,
    pub free_instance: unsafe extern "C" fn(fmi2Component),
    pub setup_experiment:
        unsafe extern "C" fn(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> fmi2Status,
    pub enter_initialization_mode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub exit_initialization_mode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub terminate: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub reset: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub get_real: unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Real) -> fmi2Status,
    pub get_integer:
        unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Integer) -> fmi2Status,
    pub get_boolean:
        unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Boolean) -> fmi2Status,
    pub get_string:
        unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2String) -> fmi2Status,
    pub set_real: unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Real) -> fmi2Status,
    pub set_integer:
        unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer) -> fmi2Status,
    pub set_boolean:
        unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Boolean) -> fmi2Status,
    pub set_string:
        unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2String) -> fmi2Status,
    pub get_fmu_state: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status,
    pub set_fmu_state: unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status,
    pub free_fmu_state: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status,
    pub serialized_fmu_state_size: unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status,
    pub serialize_fmu_state: unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2Status,
    pub deserialize_fmu_state:
        unsafe extern "C" fn(fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate) -> fmi2Status,
    pub do_step: unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status,
    pub cancel_step: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub get_status: unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Status) -> fmi2Status,
    pub get_real_status: unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Real) -> fmi2Status,
    pub get_integer_status: unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Integer) -> fmi2Status,
    pub get_boolean_status: unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Boolean) -> fmi2Status,
    pub get_string_status: unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2String) -> fmi2Status,
}

/// A model exported in this binary: its variable table and its `fmi2*` symbols. Implemented by
/// [`conformance_functions!`](crate::conformance_functions) next to the `export_fmu!` call.
pub trait Exported: FmuModel {
    /// The variable table the exported symbols use.
    fn table() -> &'static Table<Self>;
    /// The exported entry points.
    fn functions() -> Fmi2Functions;
}

/// Implements [`Exported`] for a model exported (by `export_fmu!`) in the same module.
#[macro_export]
macro_rules! conformance_functions {
    ($model:ty) => {
        impl $crate::testing::conformance::Exported for $model {
            fn table() -> &'static $crate::Table<Self> {
                __fmi2_export::table()
            }
            fn functions() -> $crate::testing::conformance::Fmi2Functions {
                use __fmi2_export as e;
                $crate::testing::conformance::Fmi2Functions {
                    get_types_platform: e::fmi2GetTypesPlatform,
                    get_version: e::fmi2GetVersion,
                    set_debug_logging: e::fmi2SetDebugLogging,
                    instantiate: e::fmi2Instantiate,
                    free_instance: e::fmi2FreeInstance,
                    setup_experiment: e::fmi2SetupExperiment,
                    enter_initialization_mode: e::fmi2EnterInitializationMode,
                    exit_initialization_mode: e::fmi2ExitInitializationMode,
                    terminate: e::fmi2Terminate,
                    reset: e::fmi2Reset,
                    get_real: e::fmi2GetReal,
                    get_integer: e::fmi2GetInteger,
                    get_boolean: e::fmi2GetBoolean,
                    get_string: e::fmi2GetString,
                    set_real: e::fmi2SetReal,
                    set_integer: e::fmi2SetInteger,
                    set_boolean: e::fmi2SetBoolean,
                    set_string: e::fmi2SetString,
                    get_fmu_state: e::fmi2GetFMUstate,
                    set_fmu_state: e::fmi2SetFMUstate,
                    free_fmu_state: e::fmi2FreeFMUstate,
                    serialized_fmu_state_size: e::fmi2SerializedFMUstateSize,
                    serialize_fmu_state: e::fmi2SerializeFMUstate,
                    deserialize_fmu_state: e::fmi2DeSerializeFMUstate,
                    do_step: e::fmi2DoStep,
                    cancel_step: e::fmi2CancelStep,
                    get_status: e::fmi2GetStatus,
                    get_real_status: e::fmi2GetRealStatus,
                    get_integer_status: e::fmi2GetIntegerStatus,
                    get_boolean_status: e::fmi2GetBooleanStatus,
                    get_string_status: e::fmi2GetStringStatus,
                }
            }
        }
    };
}

/// The GUID of the exported model `M`.
pub fn guid<M: Exported>() -> String {
    M::table().guid.clone()
}

/// Raw `fmi2Instantiate` of `M` (for the instantiation tests); returns the component, maybe NULL.
pub fn instantiate_raw<M: Exported>(
    name: Option<&str>,
    fmu_type: fmi2Type,
    guid: Option<&str>,
    sink: &LogSink,
    logging_on: bool,
) -> fmi2Component {
    let name_c = name.map(|n| CString::new(n).expect("instance name without NUL"));
    let guid_c = guid.map(|g| CString::new(g).expect("GUID without NUL"));
    let cb = callbacks(sink);
    // SAFETY: valid or null strings, callbacks that outlive the call (the sink is the caller's).
    unsafe {
        (M::functions().instantiate)(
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

/// One co-simulation instance of `M`, freed on drop.
pub struct Fmu<M: Exported> {
    /// The component (for raw calls that bypass the wrapper).
    pub c: fmi2Component,
    /// What the instance logged.
    pub log: Box<LogSink>,
    api: Fmi2Functions,
    /// Strings that must outlive a `fmi2SetString` call.
    keep: Vec<CString>,
    _m: PhantomData<M>,
}

// SAFETY: FMI 2.0 lets an instance move between threads (one call at a time), and the export
// layer's instances share no mutable state.
unsafe impl<M: Exported> Send for Fmu<M> {}

// The state handles passed in are ones the instance handed out, or deliberately foreign ones that
// the export layer must refuse: a conformance test wrapper, not an API for arbitrary pointers.
#[allow(clippy::not_unsafe_ptr_arg_deref, missing_docs)]
impl<M: Exported> Fmu<M> {
    /// Instantiates with the right GUID, `loggingOn` false.
    pub fn new(name: &str) -> Self {
        Self::with_logging(name, false)
    }

    /// Instantiates with the right GUID and the given `loggingOn` (panics if that fails).
    pub fn with_logging(name: &str, logging_on: bool) -> Self {
        let log = Box::<LogSink>::default();
        let c = instantiate_raw::<M>(Some(name), FMI2_CO_SIMULATION, Some(&guid::<M>()), &log, logging_on);
        assert!(!c.is_null(), "fmi2Instantiate failed:\n{}", log.dump());
        Fmu { c, log, api: M::functions(), keep: Vec::new(), _m: PhantomData }
    }

    /// Value reference of the variable `name` (panics if unknown).
    #[track_caller]
    pub fn vr(&self, name: &str) -> u32 {
        value_reference(M::table(), name)
    }

    /// `fmi2SetupExperiment(start, stop?)`, enter and exit initialization mode, asserting OK.
    #[track_caller]
    pub fn init(&mut self, start: f64, stop: Option<f64>) {
        assert_eq!(self.setup(start, stop), fmi2Status::fmi2OK, "{}", self.log.dump());
        assert_eq!(self.enter_init(), fmi2Status::fmi2OK, "{}", self.log.dump());
        assert_eq!(self.exit_init(), fmi2Status::fmi2OK, "{}", self.log.dump());
    }

    /// A new instance initialized at t = 0 with no stop time.
    pub fn initialized(name: &str) -> Self {
        let mut f = Self::new(name);
        f.init(0.0, None);
        f
    }

    pub fn setup(&mut self, start: f64, stop: Option<f64>) -> fmi2Status {
        let stop_defined = if stop.is_some() { FMI2_TRUE } else { FMI2_FALSE };
        unsafe { (self.api.setup_experiment)(self.c, FMI2_FALSE, 0.0, start, stop_defined, stop.unwrap_or(0.0)) }
    }
    pub fn enter_init(&mut self) -> fmi2Status {
        unsafe { (self.api.enter_initialization_mode)(self.c) }
    }
    pub fn exit_init(&mut self) -> fmi2Status {
        unsafe { (self.api.exit_initialization_mode)(self.c) }
    }
    pub fn terminate(&mut self) -> fmi2Status {
        unsafe { (self.api.terminate)(self.c) }
    }
    pub fn reset(&mut self) -> fmi2Status {
        unsafe { (self.api.reset)(self.c) }
    }
    pub fn do_step(&mut self, t: f64, h: f64) -> fmi2Status {
        unsafe { (self.api.do_step)(self.c, t, h, FMI2_TRUE) }
    }
    pub fn cancel_step(&mut self) -> fmi2Status {
        unsafe { (self.api.cancel_step)(self.c) }
    }

    /// `fmi2SetDebugLogging(on, categories)`; no categories passes a null array.
    pub fn set_debug_logging(&mut self, on: bool, cats: &[&str]) -> fmi2Status {
        let cs: Vec<CString> = cats.iter().map(|c| CString::new(*c).expect("category without NUL")).collect();
        let ptrs: Vec<fmi2String> = cs.iter().map(|c| c.as_ptr()).collect();
        let p = if ptrs.is_empty() { std::ptr::null() } else { ptrs.as_ptr() };
        unsafe { (self.api.set_debug_logging)(self.c, if on { FMI2_TRUE } else { FMI2_FALSE }, ptrs.len(), p) }
    }

    // --- values ---------------------------------------------------------------------------------

    /// `fmi2GetReal`; entries the FMU leaves unwritten keep a recognisable NaN.
    pub fn get_reals(&mut self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut out = vec![f64::from_bits(0x7ff8_dead_beef_0000); vrs.len()];
        let s = unsafe { (self.api.get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }
    /// One Real, asserting OK.
    #[track_caller]
    pub fn real(&mut self, vr: u32) -> f64 {
        let (s, v) = self.get_reals(&[vr]);
        assert_eq!(s, fmi2Status::fmi2OK, "fmi2GetReal({vr}):\n{}", self.log.dump());
        v[0]
    }
    pub fn set_reals(&mut self, vrs: &[u32], vals: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), vals.len(), "as many values as value references");
        unsafe { (self.api.set_real)(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) }
    }
    pub fn set_real(&mut self, vr: u32, v: f64) -> fmi2Status {
        self.set_reals(&[vr], &[v])
    }

    /// `fmi2GetInteger`; entries the FMU leaves unwritten keep `i32::MIN`.
    pub fn get_integers(&mut self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut out = vec![i32::MIN; vrs.len()];
        let s = unsafe { (self.api.get_integer)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }
    /// One Integer, asserting OK.
    #[track_caller]
    pub fn integer(&mut self, vr: u32) -> i32 {
        let (s, v) = self.get_integers(&[vr]);
        assert_eq!(s, fmi2Status::fmi2OK, "fmi2GetInteger({vr}):\n{}", self.log.dump());
        v[0]
    }
    pub fn set_integer(&mut self, vr: u32, v: i32) -> fmi2Status {
        unsafe { (self.api.set_integer)(self.c, &vr, 1, &v) }
    }

    /// `fmi2GetBoolean`; entries the FMU leaves unwritten keep -7.
    pub fn get_booleans(&mut self, vrs: &[u32]) -> (fmi2Status, Vec<fmi2Boolean>) {
        let mut out = vec![-7; vrs.len()];
        let s = unsafe { (self.api.get_boolean)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }
    /// `fmi2SetBoolean` with a raw value (any integer, not only 0 and 1).
    pub fn set_boolean_raw(&mut self, vr: u32, v: fmi2Boolean) -> fmi2Status {
        unsafe { (self.api.set_boolean)(self.c, &vr, 1, &v) }
    }

    /// `fmi2GetString`; a null result is `None`.
    pub fn get_strings(&mut self, vrs: &[u32]) -> (fmi2Status, Vec<Option<String>>) {
        let mut out: Vec<fmi2String> = vec![std::ptr::null(); vrs.len()];
        let s = unsafe { (self.api.get_string)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        let strings = out
            .iter()
            .map(
                |&p| {
                    if p.is_null() {
                        None
                    } else {
                        Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
                    }
                },
            )
            .collect();
        (s, strings)
    }
    pub fn set_strings(&mut self, vrs: &[u32], vals: &[&str]) -> fmi2Status {
        let cs: Vec<CString> = vals.iter().map(|v| CString::new(*v).expect("string without NUL")).collect();
        let ptrs: Vec<fmi2String> = cs.iter().map(|c| c.as_ptr()).collect();
        let s = unsafe { (self.api.set_string)(self.c, vrs.as_ptr(), vrs.len(), ptrs.as_ptr()) };
        // Kept alive anyway, as a careless importer might expect.
        self.keep.extend(cs);
        s
    }

    // --- status ---------------------------------------------------------------------------------

    pub fn get_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, fmi2Status) {
        let mut v = fmi2Status::fmi2Pending;
        let s = unsafe { (self.api.get_status)(self.c, kind, &mut v) };
        (s, v)
    }
    pub fn get_real_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, f64) {
        let mut v = f64::NAN;
        let s = unsafe { (self.api.get_real_status)(self.c, kind, &mut v) };
        (s, v)
    }
    pub fn get_integer_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, i32) {
        let mut v = -1;
        let s = unsafe { (self.api.get_integer_status)(self.c, kind, &mut v) };
        (s, v)
    }
    pub fn get_boolean_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, fmi2Boolean) {
        let mut v = -1;
        let s = unsafe { (self.api.get_boolean_status)(self.c, kind, &mut v) };
        (s, v)
    }
    pub fn get_string_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, Option<String>) {
        let mut v: fmi2String = std::ptr::null();
        let s = unsafe { (self.api.get_string_status)(self.c, kind, &mut v) };
        (s, if v.is_null() { None } else { Some(unsafe { lossy(v) }) })
    }

    // --- FMU state ------------------------------------------------------------------------------

    pub fn get_state(&mut self, state: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { (self.api.get_fmu_state)(self.c, state) }
    }
    pub fn set_state(&mut self, state: fmi2FMUstate) -> fmi2Status {
        unsafe { (self.api.set_fmu_state)(self.c, state) }
    }
    pub fn free_state(&mut self, state: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { (self.api.free_fmu_state)(self.c, state) }
    }
    pub fn serialized_size(&mut self, state: fmi2FMUstate) -> (fmi2Status, usize) {
        let mut n = usize::MAX;
        let s = unsafe { (self.api.serialized_fmu_state_size)(self.c, state, &mut n) };
        (s, n)
    }
    pub fn serialize_into(&mut self, state: fmi2FMUstate, buf: &mut [u8]) -> fmi2Status {
        unsafe { (self.api.serialize_fmu_state)(self.c, state, buf.as_mut_ptr() as *mut fmi2Byte, buf.len()) }
    }
    /// Size query + serialisation, asserting OK.
    #[track_caller]
    pub fn serialize(&mut self, state: fmi2FMUstate) -> Vec<u8> {
        let (s, n) = self.serialized_size(state);
        assert_eq!(s, fmi2Status::fmi2OK, "{}", self.log.dump());
        let mut buf = vec![0u8; n];
        assert_eq!(self.serialize_into(state, &mut buf), fmi2Status::fmi2OK, "{}", self.log.dump());
        buf
    }
    pub fn deserialize(&mut self, bytes: &[u8], state: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { (self.api.deserialize_fmu_state)(self.c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), state) }
    }

    // --- helpers --------------------------------------------------------------------------------

    /// Runs `n` steps of `h` from the current time `t0`, asserting OK; returns the bit patterns of
    /// the Reals `vrs` after each step.
    #[track_caller]
    pub fn run_reading<const N: usize>(&mut self, t0: f64, h: f64, n: usize, vrs: [u32; N]) -> Vec<[u64; N]> {
        let mut out = Vec::with_capacity(n);
        let mut t = t0;
        for _ in 0..n {
            assert_eq!(self.do_step(t, h), fmi2Status::fmi2OK, "step at t = {t}:\n{}", self.log.dump());
            t += h;
            let (s, v) = self.get_reals(&vrs);
            assert_eq!(s, fmi2Status::fmi2OK, "{}", self.log.dump());
            out.push(std::array::from_fn(|i| v[i].to_bits()));
        }
        out
    }
}

impl<M: Exported> Drop for Fmu<M> {
    fn drop(&mut self) {
        if !self.c.is_null() {
            unsafe { (self.api.free_instance)(self.c) };
            self.c = std::ptr::null_mut();
        }
    }
}
