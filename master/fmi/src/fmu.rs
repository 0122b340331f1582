//! Loading an FMI 2.0 co-simulation FMU: unpack, parse the description, bind the C API.

use model_description::{ParsedDescription, VarType};
use std::ffi::{c_char, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use crate::raw::Library;
use fmi2_abi::*;

pub type Status = fmi2StatusRaw;

pub const OK: Status = fmi2Status::fmi2OK as Status;
pub const WARNING: Status = fmi2Status::fmi2Warning as Status;
pub const DISCARD: Status = fmi2Status::fmi2Discard as Status;
pub const ERROR: Status = fmi2Status::fmi2Error as Status;
pub const FATAL: Status = fmi2Status::fmi2Fatal as Status;

pub fn status_name(s: Status) -> &'static str {
    fmi2Status::from_raw(s).map(fmi2Status::name).unwrap_or("invalid status")
}

use cosim_core::component::{Component, Model, ModelInterface, VariableInfo};
pub use cosim_core::component::{FmuError, StepResult};

/// The master's logger: non-variadic (a Rust function cannot be variadic), it prints the format
/// string as is; this project's FMUs pass fully formatted messages.
type Logger = unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char);

/// The bound C API of one FMU binary.
struct Api {
    instantiate: fmi2InstantiateTYPE,
    free_instance: fmi2FreeInstanceTYPE,
    setup_experiment: fmi2SetupExperimentTYPE,
    enter_init: fmi2EnterInitializationModeTYPE,
    exit_init: fmi2ExitInitializationModeTYPE,
    terminate: fmi2TerminateTYPE,
    reset: Option<fmi2ResetTYPE>,
    get_real: fmi2GetRealTYPE,
    set_real: fmi2SetRealTYPE,
    get_integer: fmi2GetIntegerTYPE,
    set_integer: fmi2SetIntegerTYPE,
    get_boolean: fmi2GetBooleanTYPE,
    set_boolean: fmi2SetBooleanTYPE,
    get_string: fmi2GetStringTYPE,
    set_string: fmi2SetStringTYPE,
    do_step: fmi2DoStepTYPE,
    get_real_status: Option<fmi2GetRealStatusTYPE>,
    get_boolean_status: Option<fmi2GetBooleanStatusTYPE>,
    get_state: Option<fmi2GetFMUstateTYPE>,
    set_state: Option<fmi2SetFMUstateTYPE>,
    free_state: Option<fmi2FreeFMUstateTYPE>,
    serialized_size: Option<fmi2SerializedFMUstateSizeTYPE>,
    serialize: Option<fmi2SerializeFMUstateTYPE>,
    deserialize: Option<fmi2DeSerializeFMUstateTYPE>,
}

/// A loaded FMU: description, unpacked files, library.
pub struct Fmu {
    pub path: PathBuf,
    pub description: ParsedDescription,
    pub unpacked: crate::cleanup::TempFolder,
    api: Api,
    _lib: Library,
}

/// Log messages of one instance, collected by the logger callback.
#[derive(Default)]
pub struct LogBuffer {
    pub messages: Vec<String>,
    pub echo: bool,
}

unsafe extern "C" fn logger(
    env: *mut c_void,
    name: *const c_char,
    status: Status,
    category: *const c_char,
    message: *const c_char,
) {
    unsafe {
        if env.is_null() {
            return;
        }
        let s = |p: *const c_char| {
            if p.is_null() {
                String::new()
            } else {
                CStr::from_ptr(p).to_string_lossy().into_owned()
            }
        };
        let text = format!("[{}] {} {}: {}", s(name), status_name(status), s(category), s(message));
        let buf = &*(env as *const Mutex<LogBuffer>);
        if let Ok(mut b) = buf.lock() {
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
}

/// The FMI 2.0 platform folder under `binaries/` and the shared-library suffix of this build.
pub const PLATFORM: (&str, &str) = if cfg!(target_os = "windows") {
    ("win64", "dll")
} else if cfg!(target_os = "macos") {
    ("darwin64", "dylib")
} else {
    ("linux64", "so")
};

impl Fmu {
    /// Unpacks `path` (a `.fmu` archive) and binds its binary for this platform
    /// (`binaries/linux64/*.so`, `binaries/win64/*.dll` or `binaries/darwin64/*.dylib`).
    pub fn load(path: &Path) -> Result<Arc<Fmu>, FmuError> {
        let (unpacked, xml) = unpack(path)?;
        Fmu::from_unpacked(path, unpacked, &xml)
    }

    /// As [`Self::load`], from an archive already unpacked into `unpacked` whose
    /// `modelDescription.xml` is `xml`.
    pub fn from_unpacked(path: &Path, unpacked: crate::cleanup::TempFolder, xml: &str) -> Result<Arc<Fmu>, FmuError> {
        let err = |m: String| FmuError::Load(format!("{}: {m}", path.display()));
        let description = model_description::parse(xml).map_err(|e| err(format!("modelDescription.xml: {e}")))?;
        let id = description
            .cs_model_identifier
            .clone()
            .ok_or_else(|| err("the FMU does not support co-simulation".into()))?;
        let (platform, suffix) = PLATFORM;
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
        let lib = unsafe { Library::open(&so) }.map_err(err)?;
        macro_rules! sym {
            ($name:literal) => {
                // SAFETY: the FMI 2.0 standard fixes these symbols' signatures.
                unsafe { lib.required($name) }.map_err(err)?
            };
        }
        macro_rules! opt {
            ($name:literal) => {
                unsafe { lib.symbol($name) }
            };
        }
        let api = Api {
            instantiate: sym!("fmi2Instantiate"),
            free_instance: sym!("fmi2FreeInstance"),
            setup_experiment: sym!("fmi2SetupExperiment"),
            enter_init: sym!("fmi2EnterInitializationMode"),
            exit_init: sym!("fmi2ExitInitializationMode"),
            terminate: sym!("fmi2Terminate"),
            reset: opt!("fmi2Reset"),
            get_real: sym!("fmi2GetReal"),
            set_real: sym!("fmi2SetReal"),
            get_integer: sym!("fmi2GetInteger"),
            set_integer: sym!("fmi2SetInteger"),
            get_boolean: sym!("fmi2GetBoolean"),
            set_boolean: sym!("fmi2SetBoolean"),
            get_string: sym!("fmi2GetString"),
            set_string: sym!("fmi2SetString"),
            do_step: sym!("fmi2DoStep"),
            get_real_status: opt!("fmi2GetRealStatus"),
            get_boolean_status: opt!("fmi2GetBooleanStatus"),
            get_state: opt!("fmi2GetFMUstate"),
            set_state: opt!("fmi2SetFMUstate"),
            free_state: opt!("fmi2FreeFMUstate"),
            serialized_size: opt!("fmi2SerializedFMUstateSize"),
            serialize: opt!("fmi2SerializeFMUstate"),
            deserialize: opt!("fmi2DeSerializeFMUstate"),
        };
        Ok(Arc::new(Fmu { path: path.to_path_buf(), description, unpacked, api, _lib: lib }))
    }

    pub fn model_identifier(&self) -> &str {
        self.description.cs_model_identifier.as_deref().unwrap_or("?")
    }
}

/// Unpacks the archive at `path` (under the size bound of [`crate::archive::max_unpacked_bytes`])
/// into a temporary folder and reads its `modelDescription.xml`; errors name the file.
pub fn unpack(path: &Path) -> Result<(crate::cleanup::TempFolder, String), FmuError> {
    let err = |m: String| FmuError::Load(format!("{}: {m}", path.display()));
    let unpacked = crate::cleanup::TempFolder::new("aerostat-fmu-").map_err(|e| err(e.to_string()))?;
    let bound = crate::archive::max_unpacked_bytes().map_err(err)?;
    crate::archive::unpack(path, unpacked.path(), bound).map_err(|e| err(format!("cannot unpack: {e}")))?;
    let xml = std::fs::read_to_string(unpacked.path().join("modelDescription.xml"))
        .map_err(|e| err(format!("no modelDescription.xml: {e}")))?;
    Ok((unpacked, xml))
}

/// A saved FMU state (freed with its instance).
pub struct SavedState(fmi2FMUstate);
// SAFETY: an FMU state is an opaque handle used only through its instance's calls.
unsafe impl Send for SavedState {}

/// One instance of an FMU.
pub struct Instance {
    pub name: String,
    pub fmu: Arc<Fmu>,
    c: fmi2Component,
    log: Box<Mutex<LogBuffer>>,
    /// The callbacks, kept alive for the instance's life (FMUs may keep the pointer).
    _callbacks: Box<fmi2CallbackFunctions>,
    /// Simulated time, for error messages.
    pub time: f64,
    saved: Vec<SavedState>,
    /// Booleans as FMI 2 integers, reused across calls.
    bool_scratch: Vec<fmi2Boolean>,
}

// SAFETY: an instance is used by one thread at a time (FMI 2.0 allows any thread).
unsafe impl Send for Instance {}

impl Instance {
    pub fn new(fmu: Arc<Fmu>, name: &str, echo_log: bool) -> Result<Instance, FmuError> {
        let log = Box::new(Mutex::new(LogBuffer { messages: Vec::new(), echo: echo_log }));
        // SAFETY: the master's logger ignores variadic arguments; on the C ABIs FMUs are built
        // for, a non-variadic function is called correctly through a variadic pointer.
        let logger_fn: fmi2CallbackLogger =
            unsafe { std::mem::transmute::<Option<Logger>, fmi2CallbackLogger>(Some(logger)) };
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: logger_fn,
            allocate_memory: Some(alloc_memory),
            free_memory: Some(free_memory),
            step_finished: None,
            component_environment: &*log as *const Mutex<LogBuffer> as *mut c_void,
        });
        let c_name = CString::new(name).map_err(|_| FmuError::Load(format!("bad instance name {name:?}")))?;
        let guid = CString::new(fmu.description.guid.clone()).unwrap_or_default();
        let resources = format!("file://{}/resources", fmu.unpacked.path().display());
        let c_res = CString::new(resources).unwrap_or_default();
        let c = unsafe {
            (fmu.api.instantiate)(
                c_name.as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                c_res.as_ptr(),
                &*callbacks,
                FMI2_FALSE,
                echo_log as fmi2Boolean,
            )
        };
        let msgs = log.lock().map(|b| b.messages.clone()).unwrap_or_default();
        if c.is_null() {
            return Err(FmuError::Call {
                fmu: format!("{name} ({})", fmu.path.display()),
                call: "fmi2Instantiate".into(),
                status: status_name(ERROR),
                time: 0.0,
                messages: msgs,
            });
        }
        Ok(Instance {
            name: name.to_string(),
            fmu,
            c,
            log,
            _callbacks: callbacks,
            time: 0.0,
            saved: Vec::new(),
            bool_scratch: Vec::new(),
        })
    }

    fn failure(&self, call: &str, s: Status) -> FmuError {
        let messages = self.log.lock().map(|mut b| std::mem::take(&mut b.messages)).unwrap_or_default();
        FmuError::Call {
            fmu: format!("{} ({})", self.name, self.fmu.path.display()),
            call: call.to_string(),
            status: status_name(s),
            time: self.time,
            messages,
        }
    }

    #[inline]
    fn check(&self, call: &str, s: Status) -> Result<Status, FmuError> {
        if s == OK || s == WARNING {
            return Ok(s);
        }
        Err(self.failure(call, s))
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), FmuError> {
        self.time = start;
        let s = unsafe {
            (self.fmu.api.setup_experiment)(
                self.c,
                FMI2_FALSE,
                0.0,
                start,
                stop.is_some() as fmi2Boolean,
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi2SetupExperiment", s).map(|_| ())
    }
    pub fn enter_initialization_mode(&mut self) -> Result<(), FmuError> {
        let s = unsafe { (self.fmu.api.enter_init)(self.c) };
        self.check("fmi2EnterInitializationMode", s).map(|_| ())
    }
    pub fn exit_initialization_mode(&mut self) -> Result<(), FmuError> {
        let s = unsafe { (self.fmu.api.exit_init)(self.c) };
        self.check("fmi2ExitInitializationMode", s).map(|_| ())
    }
    pub fn terminate(&mut self) -> Result<(), FmuError> {
        let s = unsafe { (self.fmu.api.terminate)(self.c) };
        self.check("fmi2Terminate", s).map(|_| ())
    }
    /// `fmi2Reset`: back to the state after instantiation (saved states are freed).
    pub fn reset(&mut self) -> Result<(), FmuError> {
        let f = self.fmu.api.reset.ok_or_else(|| FmuError::Load(format!("{}: no fmi2Reset", self.name)))?;
        self.free_saved_states();
        let s = unsafe { f(self.c) };
        self.check("fmi2Reset", s).map(|_| ())
    }
    #[inline]
    pub fn get_real(&self, vr: &[u32], out: &mut [f64]) -> Result<(), FmuError> {
        debug_assert_eq!(vr.len(), out.len());
        let s = unsafe { (self.fmu.api.get_real)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        self.check("fmi2GetReal", s).map(|_| ())
    }
    #[inline]
    pub fn set_real(&self, vr: &[u32], v: &[f64]) -> Result<(), FmuError> {
        debug_assert_eq!(vr.len(), v.len());
        let s = unsafe { (self.fmu.api.set_real)(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) };
        self.check("fmi2SetReal", s).map(|_| ())
    }
    pub fn get_integer(&self, vr: &[u32], out: &mut [i32]) -> Result<(), FmuError> {
        let s = unsafe { (self.fmu.api.get_integer)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        self.check("fmi2GetInteger", s).map(|_| ())
    }
    pub fn set_integer(&self, vr: &[u32], v: &[i32]) -> Result<(), FmuError> {
        let s = unsafe { (self.fmu.api.set_integer)(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) };
        self.check("fmi2SetInteger", s).map(|_| ())
    }
    /// `fmi2GetBoolean` (FMI 2 integers, 0 = false).
    pub fn get_boolean(&self, vr: &[u32], out: &mut [i32]) -> Result<(), FmuError> {
        let s = unsafe { (self.fmu.api.get_boolean)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        self.check("fmi2GetBoolean", s).map(|_| ())
    }
    /// `fmi2SetBoolean` (FMI 2 integers, 0 = false).
    pub fn set_boolean(&self, vr: &[u32], v: &[i32]) -> Result<(), FmuError> {
        let s = unsafe { (self.fmu.api.set_boolean)(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) };
        self.check("fmi2SetBoolean", s).map(|_| ())
    }
    pub fn get_string(&self, vr: u32) -> Result<String, FmuError> {
        let mut p: *const c_char = std::ptr::null();
        let s = unsafe { (self.fmu.api.get_string)(self.c, &vr, 1, &mut p) };
        self.check("fmi2GetString", s)?;
        Ok(if p.is_null() { String::new() } else { unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned() })
    }
    pub fn set_string(&self, vr: u32, v: &str) -> Result<(), FmuError> {
        let cs = CString::new(v).map_err(|_| FmuError::Load(format!("string value {v:?} contains NUL")))?;
        let p = cs.as_ptr();
        let s = unsafe { (self.fmu.api.set_string)(self.c, &vr, 1, &p) };
        self.check("fmi2SetString", s).map(|_| ())
    }

    /// `fmi2DoStep` with `noSetFMUStatePriorToCurrentPoint = fmi2False` (the master may restore
    /// an earlier state); see [`Self::do_step_with`].
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), FmuError> {
        match self.do_step_with(t, h, false)? {
            StepResult::Complete => Ok(()),
            StepResult::Terminated { messages, .. } | StepResult::Discarded { messages, .. } => Err(FmuError::Call {
                fmu: format!("{} ({})", self.name, self.fmu.path.display()),
                call: "fmi2DoStep".into(),
                status: status_name(DISCARD),
                time: t,
                messages,
            }),
        }
    }

    /// `fmi2DoStep`; `no_set_state_prior` is passed as `noSetFMUStatePriorToCurrentPoint` (true
    /// only when no state saved before `t` will be restored). A step the FMU discards is reported
    /// as [`StepResult::Terminated`] when `fmi2GetBooleanStatus(fmi2Terminated)` says it wants to
    /// end, otherwise as [`StepResult::Discarded`] with `fmi2LastSuccessfulTime` if it tells it.
    #[inline]
    pub fn do_step_with(&mut self, t: f64, h: f64, no_set_state_prior: bool) -> Result<StepResult, FmuError> {
        self.time = t;
        let s = unsafe { (self.fmu.api.do_step)(self.c, t, h, no_set_state_prior as fmi2Boolean) };
        if s == OK || s == WARNING {
            self.time = t + h;
            return Ok(StepResult::Complete);
        }
        if s != DISCARD {
            return Err(self.failure("fmi2DoStep", s));
        }
        let mut terminated: fmi2Boolean = FMI2_FALSE;
        let asked = self
            .fmu
            .api
            .get_boolean_status
            .map(|f| unsafe { f(self.c, FMI2_TERMINATED, &mut terminated) })
            .unwrap_or(ERROR);
        let mut last = f64::NAN;
        let told = self
            .fmu
            .api
            .get_real_status
            .map(|f| unsafe { f(self.c, FMI2_LAST_SUCCESSFUL_TIME, &mut last) })
            .unwrap_or(ERROR);
        let last_successful_time = (told == OK && last.is_finite()).then_some(last);
        let messages = self.log.lock().map(|mut b| std::mem::take(&mut b.messages)).unwrap_or_default();
        if asked == OK && terminated != FMI2_FALSE {
            let time = last_successful_time.unwrap_or(t);
            self.time = time;
            return Ok(StepResult::Terminated { time, messages });
        }
        Ok(StepResult::Discarded { last_successful_time, messages })
    }

    /// Saves the instance state (`fmi2GetFMUstate`); returns its index for [`Self::restore`].
    pub fn save(&mut self) -> Result<usize, FmuError> {
        let f = self.fmu.api.get_state.ok_or_else(|| FmuError::Load(format!("{}: no fmi2GetFMUstate", self.name)))?;
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        let s = unsafe { f(self.c, &mut st) };
        self.check("fmi2GetFMUstate", s)?;
        self.saved.push(SavedState(st));
        Ok(self.saved.len() - 1)
    }

    pub fn restore(&mut self, index: usize, time: f64) -> Result<(), FmuError> {
        let f = self.fmu.api.set_state.ok_or_else(|| FmuError::Load(format!("{}: no fmi2SetFMUstate", self.name)))?;
        let st = self
            .saved
            .get(index)
            .map(|s| s.0)
            .ok_or_else(|| FmuError::Load(format!("{}: no saved state {index}", self.name)))?;
        let s = unsafe { f(self.c, st) };
        self.check("fmi2SetFMUstate", s)?;
        self.time = time;
        Ok(())
    }

    /// The current state as bytes: `fmi2GetFMUstate`, `fmi2SerializedFMUstateSize`,
    /// `fmi2SerializeFMUstate`, then the state freed.
    pub fn serialize_current(&mut self) -> Result<Vec<u8>, FmuError> {
        let api = &self.fmu.api;
        let (Some(get), Some(free), Some(size_of), Some(serialize)) =
            (api.get_state, api.free_state, api.serialized_size, api.serialize)
        else {
            return Err(FmuError::Load(format!("{}: the FMU does not serialise its state", self.name)));
        };
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        self.check("fmi2GetFMUstate", unsafe { get(self.c, &mut st) })?;
        let mut size = 0usize;
        let r = self.check("fmi2SerializedFMUstateSize", unsafe { size_of(self.c, st, &mut size) });
        let r = r.and_then(|_| {
            // a state larger than the unpacking bound is not a state this master keeps
            let bound = crate::archive::max_unpacked_bytes().map_err(FmuError::Load)?;
            if size as u64 > bound {
                return Err(FmuError::Load(format!("{}: serialized state of {size} bytes", self.name)));
            }
            let mut bytes = vec![0u8; size];
            self.check("fmi2SerializeFMUstate", unsafe {
                serialize(self.c, st, bytes.as_mut_ptr() as *mut fmi2Byte, size)
            })?;
            Ok(bytes)
        });
        unsafe { free(self.c, &mut st) };
        r
    }

    /// Makes the serialised state `bytes` current: `fmi2DeSerializeFMUstate`, `fmi2SetFMUstate`,
    /// then the state freed.
    pub fn deserialize_current(&mut self, bytes: &[u8], time: f64) -> Result<(), FmuError> {
        let api = &self.fmu.api;
        let (Some(set), Some(free), Some(deserialize)) = (api.set_state, api.free_state, api.deserialize) else {
            return Err(FmuError::Load(format!("{}: the FMU does not deserialise states", self.name)));
        };
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        self.check("fmi2DeSerializeFMUstate", unsafe {
            deserialize(self.c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut st)
        })?;
        let r = self.check("fmi2SetFMUstate", unsafe { set(self.c, st) });
        unsafe { free(self.c, &mut st) };
        r?;
        self.time = time;
        Ok(())
    }

    fn free_saved_states(&mut self) {
        if let Some(free) = self.fmu.api.free_state {
            for mut s in self.saved.drain(..) {
                unsafe { free(self.c, &mut s.0) };
            }
        }
        self.saved.clear();
    }

    /// Reads a variable of any type as f64 (Booleans as 0/1) for recording.
    pub fn read_numeric(&self, ty: VarType, vr: u32) -> Result<f64, FmuError> {
        Ok(match ty {
            VarType::Real => {
                let mut v = [0.0];
                self.get_real(&[vr], &mut v)?;
                v[0]
            }
            VarType::Integer => {
                let mut v = [0];
                self.get_integer(&[vr], &mut v)?;
                v[0] as f64
            }
            VarType::Boolean => {
                let mut v = [0];
                self.get_boolean(&[vr], &mut v)?;
                (v[0] != 0) as i32 as f64
            }
            VarType::String => f64::NAN,
        })
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        self.free_saved_states();
        unsafe { (self.fmu.api.free_instance)(self.c) };
    }
}

impl Component for Instance {
    fn name(&self) -> &str {
        &self.name
    }
    fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), FmuError> {
        Instance::setup_experiment(self, start, stop)
    }
    fn enter_initialization_mode(&mut self) -> Result<(), FmuError> {
        Instance::enter_initialization_mode(self)
    }
    fn exit_initialization_mode(&mut self) -> Result<(), FmuError> {
        Instance::exit_initialization_mode(self)
    }
    #[inline]
    fn do_step(&mut self, t: f64, h: f64, no_set_state_prior: bool) -> Result<StepResult, FmuError> {
        self.do_step_with(t, h, no_set_state_prior)
    }
    #[inline]
    fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<(), FmuError> {
        Instance::get_real(self, vr, out)
    }
    #[inline]
    fn set_real(&mut self, vr: &[u32], v: &[f64]) -> Result<(), FmuError> {
        Instance::set_real(self, vr, v)
    }
    fn get_integer(&mut self, vr: &[u32], out: &mut [i32]) -> Result<(), FmuError> {
        Instance::get_integer(self, vr, out)
    }
    fn set_integer(&mut self, vr: &[u32], v: &[i32]) -> Result<(), FmuError> {
        Instance::set_integer(self, vr, v)
    }
    fn get_boolean(&mut self, vr: &[u32], out: &mut [bool]) -> Result<(), FmuError> {
        let mut buf = std::mem::take(&mut self.bool_scratch);
        buf.clear();
        buf.resize(vr.len(), 0);
        let r = Instance::get_boolean(self, vr, &mut buf);
        for (o, b) in out.iter_mut().zip(&buf) {
            *o = *b != FMI2_FALSE;
        }
        self.bool_scratch = buf;
        r
    }
    fn set_boolean(&mut self, vr: &[u32], v: &[bool]) -> Result<(), FmuError> {
        let mut buf = std::mem::take(&mut self.bool_scratch);
        buf.clear();
        buf.extend(v.iter().map(|&b| b as fmi2Boolean));
        let r = Instance::set_boolean(self, vr, &buf);
        self.bool_scratch = buf;
        r
    }
    fn get_string(&mut self, vr: u32) -> Result<String, FmuError> {
        Instance::get_string(self, vr)
    }
    fn set_string(&mut self, vr: u32, v: &str) -> Result<(), FmuError> {
        Instance::set_string(self, vr, v)
    }
    fn save_state(&mut self) -> Result<usize, FmuError> {
        self.save()
    }
    fn restore_state(&mut self, index: usize, time: f64) -> Result<(), FmuError> {
        self.restore(index, time)
    }
    fn serialize_state(&mut self) -> Result<Vec<u8>, FmuError> {
        self.serialize_current()
    }
    fn deserialize_state(&mut self, bytes: &[u8], time: f64) -> Result<(), FmuError> {
        self.deserialize_current(bytes, time)
    }
    fn reset(&mut self) -> Result<(), FmuError> {
        Instance::reset(self)
    }
    fn terminate(&mut self) -> Result<(), FmuError> {
        Instance::terminate(self)
    }
}

/// An FMI 2.0 co-simulation FMU as a [`Model`]: loaded once, instantiated
/// as often as wanted.
pub struct Fmi2Model {
    pub fmu: Arc<Fmu>,
    interface: ModelInterface,
}

impl Fmi2Model {
    pub fn new(fmu: Arc<Fmu>) -> Fmi2Model {
        let d = &fmu.description;
        let variables = variable_infos(d);
        let interface = ModelInterface {
            identifier: fmu.model_identifier().to_string(),
            source: fmu.path.clone(),
            variables,
            can_save_state: d.can_get_and_set_fmu_state && fmu.api.get_state.is_some() && fmu.api.set_state.is_some(),
        };
        Fmi2Model { fmu, interface }
    }
}

/// The core's view of a parsed description's variables (FMI 2.0 and 3.0 alike): an output whose
/// `dependencies` list is empty has no direct feedthrough.
pub(crate) fn variable_infos(d: &ParsedDescription) -> Vec<VariableInfo> {
    d.variables
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let feedthrough = d
                .outputs
                .iter()
                .find(|(idx, _)| *idx == i + 1)
                .map(|(_, deps)| deps.as_ref().is_none_or(|ds| !ds.is_empty()))
                .unwrap_or(true);
            VariableInfo {
                name: v.name.clone(),
                value_reference: v.value_reference,
                causality: v.causality,
                var_type: v.var_type,
                feedthrough,
            }
        })
        .collect()
}

/// The variable's `unit`, else its declared type's unit in this project's unit table.
pub(crate) fn unit_of(d: &ParsedDescription, name: &str) -> Option<String> {
    let v = d.variable(name)?;
    v.unit.clone().or_else(|| {
        v.declared_type.as_deref().and_then(model_description::units::find_simple_type).map(|t| t.unit.to_string())
    })
}

impl Model for Fmi2Model {
    fn interface(&self) -> &ModelInterface {
        &self.interface
    }
    fn instantiate(&self, name: &str, echo_log: bool) -> Result<Box<dyn Component>, FmuError> {
        Ok(Box::new(Instance::new(self.fmu.clone(), name, echo_log)?))
    }
    fn kind(&self) -> cosim_core::component::ModelKind {
        cosim_core::component::ModelKind::Fmi2
    }
    fn unit(&self, name: &str) -> Option<String> {
        unit_of(&self.fmu.description, name)
    }
    fn variability(&self, name: &str) -> Option<model_description::Variability> {
        Some(self.fmu.description.variable(name)?.variability)
    }
    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }
}

unsafe extern "C" fn alloc_memory(n: usize, size: usize) -> *mut c_void {
    unsafe {
        extern "C" {
            fn calloc(n: usize, size: usize) -> *mut c_void;
        }
        calloc(n, size)
    }
}

unsafe extern "C" fn free_memory(p: *mut c_void) {
    unsafe {
        extern "C" {
            fn free(p: *mut c_void);
        }
        free(p)
    }
}
