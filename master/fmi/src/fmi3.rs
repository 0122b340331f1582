//! The FMI 3.0 co-simulation importer beside the FMI 2.0 one ([`crate::fmu`]): the same
//! unpacking and error rules (status name, instance, call and simulated time; the FMU's log
//! kept with the error), over the FMI 3.0 C API declared once in crate `fmi3-abi`.
//!
//! What differs from FMI 2.0 at the master's seam: no `fmi2SetupExperiment` (start and stop go to
//! `fmi3EnterInitializationMode`, so [`Component::setup_experiment`] only records them);
//! `fmi3DoStep` reports termination itself (`terminateSimulation`, `lastSuccessfulTime`), also
//! with status OK; Booleans are one byte; the integer types and Float32 are converted to the
//! master's `i32`/`f64` (an out-of-range value is an error naming the variable). Event mode,
//! early return and intermediate updates are not used (the instance is created without them).

use crate::description3::{parse3, Description3, Fmi3Type};
use crate::fmu::{unit_of, variable_infos, LogBuffer};
use cosim_core::component::{Component, FmuError, Model, ModelInterface, StepResult};
use fmi3_abi::*;
use std::ffi::{c_char, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// The FMI 3.0 platform tuple of this build (the folder under `binaries/`) and the library suffix.
pub const PLATFORM3: (&str, &str) = (
    if cfg!(all(target_arch = "aarch64", target_os = "linux")) {
        "aarch64-linux"
    } else if cfg!(all(target_arch = "aarch64", target_os = "macos")) {
        "aarch64-darwin"
    } else if cfg!(target_os = "macos") {
        "x86_64-darwin"
    } else if cfg!(target_os = "windows") {
        "x86_64-windows"
    } else {
        "x86_64-linux"
    },
    if cfg!(target_os = "windows") {
        "dll"
    } else if cfg!(target_os = "macos") {
        "dylib"
    } else {
        "so"
    },
);

fn status_name(s: fmi3StatusRaw) -> &'static str {
    fmi3Status::from_raw(s).map(fmi3Status::name).unwrap_or("invalid status")
}
const OK: fmi3StatusRaw = fmi3Status::fmi3OK as fmi3StatusRaw;
const WARNING: fmi3StatusRaw = fmi3Status::fmi3Warning as fmi3StatusRaw;
const DISCARD: fmi3StatusRaw = fmi3Status::fmi3Discard as fmi3StatusRaw;

/// The bound C API of one FMI 3.0 binary. Booleans are bound as bytes ([`fmi3BooleanRaw`]):
/// a foreign FMU's byte is not trusted to be 0 or 1.
struct Api3 {
    instantiate: fmi3InstantiateCoSimulationTYPE,
    free_instance: fmi3FreeInstanceTYPE,
    enter_init: fmi3EnterInitializationModeTYPE,
    exit_init: fmi3InstanceOnlyTYPE,
    terminate: fmi3InstanceOnlyTYPE,
    reset: Option<fmi3InstanceOnlyTYPE>,
    do_step: fmi3DoStepTYPE,
    get_float64: fmi3GetTYPE<f64>,
    set_float64: fmi3SetTYPE<f64>,
    get_float32: Option<fmi3GetTYPE<f32>>,
    set_float32: Option<fmi3SetTYPE<f32>>,
    get_int8: Option<fmi3GetTYPE<i8>>,
    set_int8: Option<fmi3SetTYPE<i8>>,
    get_uint8: Option<fmi3GetTYPE<u8>>,
    set_uint8: Option<fmi3SetTYPE<u8>>,
    get_int16: Option<fmi3GetTYPE<i16>>,
    set_int16: Option<fmi3SetTYPE<i16>>,
    get_uint16: Option<fmi3GetTYPE<u16>>,
    set_uint16: Option<fmi3SetTYPE<u16>>,
    get_int32: Option<fmi3GetTYPE<i32>>,
    set_int32: Option<fmi3SetTYPE<i32>>,
    get_uint32: Option<fmi3GetTYPE<u32>>,
    set_uint32: Option<fmi3SetTYPE<u32>>,
    get_int64: Option<fmi3GetTYPE<i64>>,
    set_int64: Option<fmi3SetTYPE<i64>>,
    get_uint64: Option<fmi3GetTYPE<u64>>,
    set_uint64: Option<fmi3SetTYPE<u64>>,
    get_boolean: Option<fmi3GetTYPE<fmi3BooleanRaw>>,
    set_boolean: Option<fmi3SetTYPE<fmi3BooleanRaw>>,
    get_string: Option<fmi3GetTYPE<fmi3String>>,
    set_string: Option<fmi3SetTYPE<fmi3String>>,
    get_state: Option<fmi3GetFMUStateTYPE>,
    set_state: Option<fmi3SetFMUStateTYPE>,
    free_state: Option<fmi3FreeFMUStateTYPE>,
}

/// A loaded FMI 3.0 FMU: description, unpacked files, library.
pub struct Fmu3 {
    pub path: PathBuf,
    pub description: Description3,
    pub unpacked: crate::cleanup::TempFolder,
    api: Api3,
    /// Every Real variable is a Float64 and every Integer an Int32: reads and writes go through
    /// one call, without conversion (this project's FMUs).
    reals_are_float64: bool,
    integers_are_int32: bool,
    _lib: crate::raw::Library,
}

impl Fmu3 {
    /// Unpacks `path` and binds its binary for this platform (`binaries/<PLATFORM3.0>/<Id>.<suffix>`).
    pub fn load(path: &Path) -> Result<Arc<Fmu3>, FmuError> {
        let (unpacked, xml) = crate::fmu::unpack(path)?;
        Fmu3::from_unpacked(path, unpacked, &xml)
    }

    /// As [`Self::load`], from an archive already unpacked whose `modelDescription.xml` is `xml`.
    pub fn from_unpacked(path: &Path, unpacked: crate::cleanup::TempFolder, xml: &str) -> Result<Arc<Fmu3>, FmuError> {
        let err = |m: String| FmuError::Load(format!("{}: {m}", path.display()));
        let description = parse3(xml).map_err(|e| err(format!("modelDescription.xml: {e}")))?;
        let id = description
            .parsed
            .cs_model_identifier
            .clone()
            .ok_or_else(|| err("the FMU does not support co-simulation".into()))?;
        let (platform, suffix) = PLATFORM3;
        let so = unpacked.path().join("binaries").join(platform).join(format!("{id}.{suffix}"));
        if !so.exists() {
            let have: Vec<String> = std::fs::read_dir(unpacked.path().join("binaries"))
                .map(|d| d.filter_map(|e| e.ok()).map(|e| e.file_name().to_string_lossy().into_owned()).collect())
                .unwrap_or_default();
            return Err(err(format!(
                "no binary for this platform: binaries/{platform}/{id}.{suffix} missing (the FMU has binaries for: {})",
                if have.is_empty() { "none".to_string() } else { have.join(", ") }
            )));
        }
        // SAFETY: loading a shared library runs its initialisers; FMUs are trusted code here.
        let lib = unsafe { crate::raw::Library::open(&so) }.map_err(err)?;
        macro_rules! sym {
            ($name:literal) => {
                // SAFETY: the FMI 3.0 standard fixes these symbols' signatures (fmi3-abi).
                unsafe { lib.required($name) }.map_err(err)?
            };
        }
        macro_rules! opt {
            ($name:literal) => {
                unsafe { lib.symbol($name) }
            };
        }
        let api = Api3 {
            instantiate: sym!("fmi3InstantiateCoSimulation"),
            free_instance: sym!("fmi3FreeInstance"),
            enter_init: sym!("fmi3EnterInitializationMode"),
            exit_init: sym!("fmi3ExitInitializationMode"),
            terminate: sym!("fmi3Terminate"),
            reset: opt!("fmi3Reset"),
            do_step: sym!("fmi3DoStep"),
            get_float64: sym!("fmi3GetFloat64"),
            set_float64: sym!("fmi3SetFloat64"),
            get_float32: opt!("fmi3GetFloat32"),
            set_float32: opt!("fmi3SetFloat32"),
            get_int8: opt!("fmi3GetInt8"),
            set_int8: opt!("fmi3SetInt8"),
            get_uint8: opt!("fmi3GetUInt8"),
            set_uint8: opt!("fmi3SetUInt8"),
            get_int16: opt!("fmi3GetInt16"),
            set_int16: opt!("fmi3SetInt16"),
            get_uint16: opt!("fmi3GetUInt16"),
            set_uint16: opt!("fmi3SetUInt16"),
            get_int32: opt!("fmi3GetInt32"),
            set_int32: opt!("fmi3SetInt32"),
            get_uint32: opt!("fmi3GetUInt32"),
            set_uint32: opt!("fmi3SetUInt32"),
            get_int64: opt!("fmi3GetInt64"),
            set_int64: opt!("fmi3SetInt64"),
            get_uint64: opt!("fmi3GetUInt64"),
            set_uint64: opt!("fmi3SetUInt64"),
            get_boolean: opt!("fmi3GetBoolean"),
            set_boolean: opt!("fmi3SetBoolean"),
            get_string: opt!("fmi3GetString"),
            set_string: opt!("fmi3SetString"),
            get_state: opt!("fmi3GetFMUState"),
            set_state: opt!("fmi3SetFMUState"),
            free_state: opt!("fmi3FreeFMUState"),
        };
        let of = |vt: model_description::VarType| description.types.iter().filter(move |t| t.var_type() == vt);
        let reals_are_float64 = of(model_description::VarType::Real).all(|t| *t == Fmi3Type::Float64);
        let integers_are_int32 = of(model_description::VarType::Integer).all(|t| *t == Fmi3Type::Int32);
        Ok(Arc::new(Fmu3 {
            path: path.to_path_buf(),
            description,
            unpacked,
            api,
            reals_are_float64,
            integers_are_int32,
            _lib: lib,
        }))
    }

    pub fn model_identifier(&self) -> &str {
        self.description.parsed.cs_model_identifier.as_deref().unwrap_or("?")
    }
}

/// What the logger callback receives as its environment: the instance's name (the FMI 3
/// logger is not told it) and its log.
struct LogEnv {
    name: String,
    buffer: Mutex<LogBuffer>,
}

/// The logger as bound: the status as a plain integer (a foreign FMU may pass any value).
type Logger3 = unsafe extern "C" fn(*mut c_void, fmi3StatusRaw, *const c_char, *const c_char);

unsafe extern "C" fn logger3(env: *mut c_void, status: fmi3StatusRaw, category: *const c_char, message: *const c_char) {
    // No panic may unwind into the FMU's C frames (it would abort the process).
    let _ = std::panic::catch_unwind(|| unsafe { log3(env, status, category, message) });
}

unsafe fn log3(env: *mut c_void, status: fmi3StatusRaw, category: *const c_char, message: *const c_char) {
    if env.is_null() {
        return;
    }
    let s = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: the FMU passes NUL-terminated strings valid for the call.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    // SAFETY: `env` is the `LogEnv` the instance owns for its whole life.
    let env = unsafe { &*(env as *const LogEnv) };
    let text = format!("[{}] {} {}: {}", env.name, status_name(status), s(category), s(message));
    if let Ok(mut b) = env.buffer.lock() {
        if b.echo || status >= WARNING {
            eprintln!("{text}");
        }
        b.messages.push(text);
        let n = b.messages.len();
        if n > 200 {
            b.messages.drain(..n - 100);
        }
    }
}

/// A saved FMU state (freed with its instance).
struct SavedState3(fmi3FMUState);

/// One instance of an FMI 3.0 FMU.
pub struct Instance3 {
    pub name: String,
    pub fmu: Arc<Fmu3>,
    c: fmi3Instance,
    log: Box<LogEnv>,
    /// Simulated time, for error messages.
    pub time: f64,
    start: f64,
    stop: Option<f64>,
    saved: Vec<SavedState3>,
    bool_scratch: Vec<fmi3BooleanRaw>,
}

// SAFETY: an instance is used by one thread at a time (FMI 3.0 allows any thread).
unsafe impl Send for Instance3 {}

impl Instance3 {
    pub fn new(fmu: Arc<Fmu3>, name: &str, echo_log: bool) -> Result<Instance3, FmuError> {
        let log = Box::new(LogEnv {
            name: name.to_string(),
            buffer: Mutex::new(LogBuffer { messages: Vec::new(), echo: echo_log }),
        });
        let c_name = CString::new(name).map_err(|_| FmuError::Load(format!("bad instance name {name:?}")))?;
        let token = CString::new(fmu.description.parsed.guid.clone()).unwrap_or_default();
        // FMI 3.0: a native path of the resources folder, with a trailing separator.
        let resources = format!("{}{}", fmu.unpacked.path().join("resources").display(), std::path::MAIN_SEPARATOR);
        let c_res = CString::new(resources).unwrap_or_default();
        // SAFETY: `logger3` differs from the declared callback only in taking the status as a
        // plain `int`, which is how the C ABI passes the enum.
        let logger: fmi3LogMessageCallback =
            unsafe { std::mem::transmute::<Option<Logger3>, fmi3LogMessageCallback>(Some(logger3)) };
        let c = unsafe {
            (fmu.api.instantiate)(
                c_name.as_ptr(),
                token.as_ptr(),
                c_res.as_ptr(),
                FMI3_FALSE,
                echo_log,
                FMI3_FALSE,
                FMI3_FALSE,
                std::ptr::null(),
                0,
                &*log as *const LogEnv as *mut c_void,
                logger,
                None,
            )
        };
        if c.is_null() {
            let messages = log.buffer.lock().map(|b| b.messages.clone()).unwrap_or_default();
            return Err(FmuError::Call {
                fmu: format!("{name} ({})", fmu.path.display()),
                call: "fmi3InstantiateCoSimulation".into(),
                status: "NULL",
                time: 0.0,
                messages,
            });
        }
        Ok(Instance3 {
            name: name.to_string(),
            fmu,
            c,
            log,
            time: 0.0,
            start: 0.0,
            stop: None,
            saved: Vec::new(),
            bool_scratch: Vec::new(),
        })
    }

    fn failure(&self, call: &str, status: &'static str) -> FmuError {
        let messages = self.log.buffer.lock().map(|mut b| std::mem::take(&mut b.messages)).unwrap_or_default();
        FmuError::Call {
            fmu: format!("{} ({})", self.name, self.fmu.path.display()),
            call: call.to_string(),
            status,
            time: self.time,
            messages,
        }
    }

    #[inline]
    fn check(&self, call: &str, s: fmi3StatusRaw) -> Result<(), FmuError> {
        if s == OK || s == WARNING {
            Ok(())
        } else {
            Err(self.failure(call, status_name(s)))
        }
    }

    /// An error about a variable (conversion, unknown reference, missing function).
    fn variable_error(&self, call: &str, what: String) -> FmuError {
        FmuError::Load(format!("{} ({}): {call} at t = {} s: {what}", self.name, self.fmu.path.display(), self.time))
    }

    fn type_of(&self, call: &str, vr: u32) -> Result<Fmi3Type, FmuError> {
        self.fmu
            .description
            .type_of(vr)
            .ok_or_else(|| self.variable_error(call, format!("no variable with value reference {vr}")))
    }

    fn variable_name(&self, vr: u32) -> String {
        let d = &self.fmu.description.parsed;
        d.variables.iter().find(|v| v.value_reference == vr).map(|v| v.name.clone()).unwrap_or_else(|| vr.to_string())
    }

    fn messages(&self) -> Vec<String> {
        self.log.buffer.lock().map(|mut b| std::mem::take(&mut b.messages)).unwrap_or_default()
    }

    fn free_saved_states(&mut self) {
        if let Some(free) = self.fmu.api.free_state {
            for mut s in self.saved.drain(..) {
                unsafe { free(self.c, &mut s.0) };
            }
        }
        self.saved.clear();
    }
}

/// Reads one variable of integer type `T` and converts it to the master's `O` (`i32`, `f64`).
macro_rules! get_one {
    ($self:ident, $f:ident, $t:ty, $vr:expr, $call:literal) => {{
        let f = $self.fmu.api.$f.ok_or_else(|| $self.variable_error($call, "the FMU does not export it".into()))?;
        let mut v: $t = Default::default();
        let s = unsafe { f($self.c, &$vr, 1, &mut v, 1) };
        $self.check($call, s)?;
        v
    }};
}
macro_rules! set_one {
    ($self:ident, $f:ident, $v:expr, $vr:expr, $call:literal) => {{
        let f = $self.fmu.api.$f.ok_or_else(|| $self.variable_error($call, "the FMU does not export it".into()))?;
        let v = $v;
        let s = unsafe { f($self.c, &$vr, 1, &v, 1) };
        $self.check($call, s)?;
    }};
}

impl Instance3 {
    fn get_integer_one(&self, vr: u32) -> Result<i32, FmuError> {
        let wide: i64 = match self.type_of("fmi3GetInt32", vr)? {
            Fmi3Type::Int8 => get_one!(self, get_int8, i8, vr, "fmi3GetInt8").into(),
            Fmi3Type::UInt8 => get_one!(self, get_uint8, u8, vr, "fmi3GetUInt8").into(),
            Fmi3Type::Int16 => get_one!(self, get_int16, i16, vr, "fmi3GetInt16").into(),
            Fmi3Type::UInt16 => get_one!(self, get_uint16, u16, vr, "fmi3GetUInt16").into(),
            Fmi3Type::Int32 => get_one!(self, get_int32, i32, vr, "fmi3GetInt32").into(),
            Fmi3Type::UInt32 => get_one!(self, get_uint32, u32, vr, "fmi3GetUInt32").into(),
            Fmi3Type::Int64 | Fmi3Type::Enumeration => get_one!(self, get_int64, i64, vr, "fmi3GetInt64"),
            Fmi3Type::UInt64 => {
                let v = get_one!(self, get_uint64, u64, vr, "fmi3GetUInt64");
                i64::try_from(v).unwrap_or(i64::MAX)
            }
            t => return Err(self.variable_error("fmi3GetInt32", format!("{} is a {t:?}", self.variable_name(vr)))),
        };
        i32::try_from(wide).map_err(|_| {
            self.variable_error(
                "fmi3GetInt64",
                format!("{} = {wide} does not fit the master's 32-bit integers", self.variable_name(vr)),
            )
        })
    }

    fn set_integer_one(&self, vr: u32, v: i32) -> Result<(), FmuError> {
        let range = |call: &'static str| {
            move |_| {
                self.variable_error(
                    call,
                    format!("{} = {v} is out of the variable's type range", self.variable_name(vr)),
                )
            }
        };
        match self.type_of("fmi3SetInt32", vr)? {
            Fmi3Type::Int8 => {
                set_one!(self, set_int8, i8::try_from(v).map_err(range("fmi3SetInt8"))?, vr, "fmi3SetInt8")
            }
            Fmi3Type::UInt8 => {
                set_one!(self, set_uint8, u8::try_from(v).map_err(range("fmi3SetUInt8"))?, vr, "fmi3SetUInt8")
            }
            Fmi3Type::Int16 => {
                set_one!(self, set_int16, i16::try_from(v).map_err(range("fmi3SetInt16"))?, vr, "fmi3SetInt16")
            }
            Fmi3Type::UInt16 => {
                set_one!(self, set_uint16, u16::try_from(v).map_err(range("fmi3SetUInt16"))?, vr, "fmi3SetUInt16")
            }
            Fmi3Type::Int32 => set_one!(self, set_int32, v, vr, "fmi3SetInt32"),
            Fmi3Type::UInt32 => {
                set_one!(self, set_uint32, u32::try_from(v).map_err(range("fmi3SetUInt32"))?, vr, "fmi3SetUInt32")
            }
            Fmi3Type::Int64 | Fmi3Type::Enumeration => set_one!(self, set_int64, i64::from(v), vr, "fmi3SetInt64"),
            Fmi3Type::UInt64 => {
                set_one!(self, set_uint64, u64::try_from(v).map_err(range("fmi3SetUInt64"))?, vr, "fmi3SetUInt64")
            }
            t => return Err(self.variable_error("fmi3SetInt32", format!("{} is a {t:?}", self.variable_name(vr)))),
        }
        Ok(())
    }
}

impl Drop for Instance3 {
    fn drop(&mut self) {
        self.free_saved_states();
        unsafe { (self.fmu.api.free_instance)(self.c) };
    }
}

impl Component for Instance3 {
    fn name(&self) -> &str {
        &self.name
    }
    /// FMI 3.0 has no setup call: start and stop are handed to `fmi3EnterInitializationMode`.
    fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), FmuError> {
        self.time = start;
        self.start = start;
        self.stop = stop;
        Ok(())
    }
    fn enter_initialization_mode(&mut self) -> Result<(), FmuError> {
        let s = unsafe {
            (self.fmu.api.enter_init)(
                self.c,
                FMI3_FALSE,
                0.0,
                self.start,
                self.stop.is_some(),
                self.stop.unwrap_or(0.0),
            )
        };
        self.check("fmi3EnterInitializationMode", s)
    }
    fn exit_initialization_mode(&mut self) -> Result<(), FmuError> {
        let s = unsafe { (self.fmu.api.exit_init)(self.c) };
        self.check("fmi3ExitInitializationMode", s)
    }
    /// `fmi3DoStep`. Termination (`terminateSimulation`) ends the run at `lastSuccessfulTime`
    /// whatever the status below fmi3Error; a discard without it is [`StepResult::Discarded`].
    #[inline]
    fn do_step(&mut self, t: f64, h: f64, no_set_state_prior: bool) -> Result<StepResult, FmuError> {
        self.time = t;
        let mut event_handling_needed: fmi3BooleanRaw = 0;
        let mut terminate: fmi3BooleanRaw = 0;
        let mut early_return: fmi3BooleanRaw = 0;
        let mut last = f64::NAN;
        // SAFETY: the out-arguments are bytes (bound as `bool` in fmi3-abi: same size and
        // alignment), so whatever byte the FMU writes is read without undefined behaviour.
        let s = unsafe {
            (self.fmu.api.do_step)(
                self.c,
                t,
                h,
                no_set_state_prior,
                &mut event_handling_needed as *mut u8 as *mut bool,
                &mut terminate as *mut u8 as *mut bool,
                &mut early_return as *mut u8 as *mut bool,
                &mut last,
            )
        };
        if s != OK && s != WARNING && s != DISCARD {
            return Err(self.failure("fmi3DoStep", status_name(s)));
        }
        let last_successful_time = last.is_finite().then_some(last);
        if terminate != 0 {
            let time = last_successful_time.unwrap_or(t);
            self.time = time;
            return Ok(StepResult::Terminated { time, messages: self.messages() });
        }
        if s == DISCARD {
            return Ok(StepResult::Discarded { last_successful_time, messages: self.messages() });
        }
        self.time = t + h;
        Ok(StepResult::Complete)
    }
    #[inline]
    fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<(), FmuError> {
        if vr.len() != out.len() {
            return Err(self.variable_error("fmi3GetFloat64", format!("{} references, {} values", vr.len(), out.len())));
        }
        if self.fmu.reals_are_float64 {
            let s = unsafe { (self.fmu.api.get_float64)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr(), out.len()) };
            return self.check("fmi3GetFloat64", s);
        }
        for (r, o) in vr.iter().zip(out.iter_mut()) {
            *o = match self.type_of("fmi3GetFloat64", *r)? {
                Fmi3Type::Float32 => f64::from(get_one!(self, get_float32, f32, *r, "fmi3GetFloat32")),
                _ => {
                    let mut v = 0.0;
                    let s = unsafe { (self.fmu.api.get_float64)(self.c, r, 1, &mut v, 1) };
                    self.check("fmi3GetFloat64", s)?;
                    v
                }
            };
        }
        Ok(())
    }
    #[inline]
    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), FmuError> {
        if vr.len() != values.len() {
            return Err(
                self.variable_error("fmi3SetFloat64", format!("{} references, {} values", vr.len(), values.len()))
            );
        }
        if self.fmu.reals_are_float64 {
            let s = unsafe { (self.fmu.api.set_float64)(self.c, vr.as_ptr(), vr.len(), values.as_ptr(), values.len()) };
            return self.check("fmi3SetFloat64", s);
        }
        for (r, v) in vr.iter().zip(values) {
            match self.type_of("fmi3SetFloat64", *r)? {
                // Narrowing to the variable's own precision, as any FMI 3 importer does.
                Fmi3Type::Float32 => set_one!(self, set_float32, *v as f32, *r, "fmi3SetFloat32"),
                _ => {
                    let s = unsafe { (self.fmu.api.set_float64)(self.c, r, 1, v, 1) };
                    self.check("fmi3SetFloat64", s)?;
                }
            }
        }
        Ok(())
    }
    fn get_integer(&mut self, vr: &[u32], out: &mut [i32]) -> Result<(), FmuError> {
        if self.fmu.integers_are_int32 && vr.len() == out.len() {
            if let Some(f) = self.fmu.api.get_int32 {
                let s = unsafe { f(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr(), out.len()) };
                return self.check("fmi3GetInt32", s);
            }
        }
        for (r, o) in vr.iter().zip(out.iter_mut()) {
            *o = self.get_integer_one(*r)?;
        }
        Ok(())
    }
    fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<(), FmuError> {
        if self.fmu.integers_are_int32 && vr.len() == values.len() {
            if let Some(f) = self.fmu.api.set_int32 {
                let s = unsafe { f(self.c, vr.as_ptr(), vr.len(), values.as_ptr(), values.len()) };
                return self.check("fmi3SetInt32", s);
            }
        }
        for (r, v) in vr.iter().zip(values) {
            self.set_integer_one(*r, *v)?;
        }
        Ok(())
    }
    fn get_boolean(&mut self, vr: &[u32], out: &mut [bool]) -> Result<(), FmuError> {
        let f = self.fmu.api.get_boolean.ok_or_else(|| self.not_supported("fmi3GetBoolean"))?;
        let mut buf = std::mem::take(&mut self.bool_scratch);
        buf.clear();
        buf.resize(vr.len(), 0);
        let s = unsafe { f(self.c, vr.as_ptr(), vr.len(), buf.as_mut_ptr(), buf.len()) };
        for (o, b) in out.iter_mut().zip(&buf) {
            *o = *b != 0;
        }
        self.bool_scratch = buf;
        self.check("fmi3GetBoolean", s)
    }
    fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> Result<(), FmuError> {
        let f = self.fmu.api.set_boolean.ok_or_else(|| self.not_supported("fmi3SetBoolean"))?;
        let mut buf = std::mem::take(&mut self.bool_scratch);
        buf.clear();
        buf.extend(values.iter().map(|&b| b as fmi3BooleanRaw));
        let s = unsafe { f(self.c, vr.as_ptr(), vr.len(), buf.as_ptr(), buf.len()) };
        self.bool_scratch = buf;
        self.check("fmi3SetBoolean", s)
    }
    fn get_string(&mut self, vr: u32) -> Result<String, FmuError> {
        let f = self.fmu.api.get_string.ok_or_else(|| self.not_supported("fmi3GetString"))?;
        let mut p: fmi3String = std::ptr::null();
        let s = unsafe { f(self.c, &vr, 1, &mut p, 1) };
        self.check("fmi3GetString", s)?;
        Ok(if p.is_null() { String::new() } else { unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned() })
    }
    fn set_string(&mut self, vr: u32, value: &str) -> Result<(), FmuError> {
        let f = self.fmu.api.set_string.ok_or_else(|| self.not_supported("fmi3SetString"))?;
        let cs = CString::new(value).map_err(|_| {
            self.variable_error("fmi3SetString", format!("{} = {value:?} contains NUL", self.variable_name(vr)))
        })?;
        let p = cs.as_ptr();
        let s = unsafe { f(self.c, &vr, 1, &p, 1) };
        self.check("fmi3SetString", s)
    }
    fn save_state(&mut self) -> Result<usize, FmuError> {
        let f = self.fmu.api.get_state.ok_or_else(|| self.not_supported("fmi3GetFMUState"))?;
        let mut st: fmi3FMUState = std::ptr::null_mut();
        let s = unsafe { f(self.c, &mut st) };
        self.check("fmi3GetFMUState", s)?;
        self.saved.push(SavedState3(st));
        Ok(self.saved.len() - 1)
    }
    fn restore_state(&mut self, index: usize, time: f64) -> Result<(), FmuError> {
        let f = self.fmu.api.set_state.ok_or_else(|| self.not_supported("fmi3SetFMUState"))?;
        let st = self
            .saved
            .get(index)
            .map(|s| s.0)
            .ok_or_else(|| self.variable_error("fmi3SetFMUState", format!("no saved state {index}")))?;
        let s = unsafe { f(self.c, st) };
        self.check("fmi3SetFMUState", s)?;
        self.time = time;
        Ok(())
    }
    fn reset(&mut self) -> Result<(), FmuError> {
        let f = self.fmu.api.reset.ok_or_else(|| self.not_supported("fmi3Reset"))?;
        self.free_saved_states();
        let s = unsafe { f(self.c) };
        self.check("fmi3Reset", s)
    }
    fn terminate(&mut self) -> Result<(), FmuError> {
        let s = unsafe { (self.fmu.api.terminate)(self.c) };
        self.check("fmi3Terminate", s)
    }
}

/// An FMI 3.0 co-simulation FMU as a [`Model`]: loaded once, instantiated as often as wanted.
pub struct Fmi3Model {
    pub fmu: Arc<Fmu3>,
    interface: ModelInterface,
}

impl Fmi3Model {
    pub fn new(fmu: Arc<Fmu3>) -> Fmi3Model {
        let d = &fmu.description.parsed;
        let variables = variable_infos(d);
        let interface = ModelInterface {
            identifier: fmu.model_identifier().to_string(),
            source: fmu.path.clone(),
            variables,
            can_save_state: d.can_get_and_set_fmu_state && fmu.api.get_state.is_some() && fmu.api.set_state.is_some(),
        };
        Fmi3Model { fmu, interface }
    }
}

impl Model for Fmi3Model {
    fn interface(&self) -> &ModelInterface {
        &self.interface
    }
    fn instantiate(&self, name: &str, echo_log: bool) -> Result<Box<dyn Component>, FmuError> {
        Ok(Box::new(Instance3::new(self.fmu.clone(), name, echo_log)?))
    }
    fn kind(&self) -> cosim_core::component::ModelKind {
        cosim_core::component::ModelKind::Fmi3
    }
    fn unit(&self, name: &str) -> Option<String> {
        unit_of(&self.fmu.description.parsed, name)
    }
    fn variability(&self, name: &str) -> Option<model_description::Variability> {
        Some(self.fmu.description.parsed.variable(name)?.variability)
    }
    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }
}
