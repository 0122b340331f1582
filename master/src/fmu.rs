//! Loading an FMI 2.0 co-simulation FMU: unpack, parse the description, bind the C API.

use model_description::{ParsedDescription, VarType};
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

pub type Component = *mut c_void;
pub type Status = c_int;

pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;
pub const FATAL: Status = 4;

pub fn status_name(s: Status) -> &'static str {
    match s {
        0 => "fmi2OK",
        1 => "fmi2Warning",
        2 => "fmi2Discard",
        3 => "fmi2Error",
        4 => "fmi2Fatal",
        5 => "fmi2Pending",
        _ => "invalid status",
    }
}

/// An error from an FMU call, naming the FMU, the call and the simulated time.
#[derive(Debug, thiserror::Error)]
pub enum FmuError {
    #[error("{fmu}: {call} returned {} at t = {time} s{}", status_name(*.status), fmt_messages(.messages))]
    Call { fmu: String, call: String, status: Status, time: f64, messages: Vec<String> },
    #[error("{0}")]
    Load(String),
}

fn fmt_messages(m: &[String]) -> String {
    if m.is_empty() {
        String::new()
    } else {
        format!("\n  FMU log: {}", m.join("\n  FMU log: "))
    }
}

// C function-pointer types of the FMI 2.0 API used by the master.
type Logger = unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char);
#[repr(C)]
struct CallbackFunctions {
    logger: Option<Logger>,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    component_environment: *mut c_void,
}
type FInstantiate = unsafe extern "C" fn(*const c_char, c_int, *const c_char, *const c_char, *const CallbackFunctions, c_int, c_int) -> Component;
type FComp = unsafe extern "C" fn(Component) -> Status;
type FFree = unsafe extern "C" fn(Component);
type FSetup = unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> Status;
type FGetR = unsafe extern "C" fn(Component, *const u32, usize, *mut f64) -> Status;
type FSetR = unsafe extern "C" fn(Component, *const u32, usize, *const f64) -> Status;
type FGetI = unsafe extern "C" fn(Component, *const u32, usize, *mut c_int) -> Status;
type FSetI = unsafe extern "C" fn(Component, *const u32, usize, *const c_int) -> Status;
type FGetS = unsafe extern "C" fn(Component, *const u32, usize, *mut *const c_char) -> Status;
type FSetS = unsafe extern "C" fn(Component, *const u32, usize, *const *const c_char) -> Status;
type FDoStep = unsafe extern "C" fn(Component, f64, f64, c_int) -> Status;
type FGetState = unsafe extern "C" fn(Component, *mut *mut c_void) -> Status;
type FSetState = unsafe extern "C" fn(Component, *mut c_void) -> Status;
type FFreeState = unsafe extern "C" fn(Component, *mut *mut c_void) -> Status;

/// The bound C API of one FMU binary.
struct Api {
    instantiate: FInstantiate,
    free_instance: FFree,
    setup_experiment: FSetup,
    enter_init: FComp,
    exit_init: FComp,
    terminate: FComp,
    get_real: FGetR,
    set_real: FSetR,
    get_integer: FGetI,
    set_integer: FSetI,
    get_boolean: FGetI,
    set_boolean: FSetI,
    get_string: FGetS,
    set_string: FSetS,
    do_step: FDoStep,
    get_state: Option<FGetState>,
    set_state: Option<FSetState>,
    free_state: Option<FFreeState>,
}

/// A loaded FMU: description, unpacked files, library.
pub struct Fmu {
    pub path: PathBuf,
    pub description: ParsedDescription,
    pub unpacked: tempfile::TempDir,
    api: Api,
    _lib: libloading::Library,
}

/// Log messages of one instance, collected by the logger callback.
#[derive(Default)]
pub struct LogBuffer {
    pub messages: Vec<String>,
    pub echo: bool,
}

unsafe extern "C" fn logger(env: *mut c_void, name: *const c_char, status: Status, category: *const c_char, message: *const c_char) {
    if env.is_null() {
        return;
    }
    let s = |p: *const c_char| if p.is_null() { String::new() } else { CStr::from_ptr(p).to_string_lossy().into_owned() };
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

impl Fmu {
    /// Unpacks `path` (a `.fmu` archive) and binds its linux64 binary.
    pub fn load(path: &Path) -> Result<Arc<Fmu>, FmuError> {
        let err = |m: String| FmuError::Load(format!("{}: {m}", path.display()));
        let file = std::fs::File::open(path).map_err(|e| err(format!("cannot open: {e}")))?;
        let mut zip = zip::ZipArchive::new(file).map_err(|e| err(format!("not a zip archive: {e}")))?;
        let unpacked = tempfile::Builder::new().prefix("aerostat-fmu-").tempdir().map_err(|e| err(e.to_string()))?;
        zip.extract(unpacked.path()).map_err(|e| err(format!("cannot unpack: {e}")))?;
        let xml = std::fs::read_to_string(unpacked.path().join("modelDescription.xml"))
            .map_err(|e| err(format!("no modelDescription.xml: {e}")))?;
        let description = model_description::parse(&xml).map_err(|e| err(format!("modelDescription.xml: {e}")))?;
        let id = description
            .cs_model_identifier
            .clone()
            .ok_or_else(|| err("the FMU does not support co-simulation".into()))?;
        let so = unpacked.path().join("binaries").join("linux64").join(format!("{id}.so"));
        // SAFETY: loading a shared library runs its initialisers; FMUs are trusted code here.
        let lib = unsafe { libloading::Library::new(&so) }.map_err(|e| err(format!("cannot load {}: {e}", so.display())))?;
        macro_rules! sym {
            ($name:literal) => {
                // SAFETY: the FMI 2.0 standard fixes these symbols' signatures.
                *unsafe { lib.get(concat!($name, "\0").as_bytes()) }
                    .map_err(|e| err(format!("missing symbol {}: {e}", $name)))?
            };
        }
        macro_rules! opt {
            ($name:literal) => {
                unsafe { lib.get(concat!($name, "\0").as_bytes()) }.ok().map(|s| *s)
            };
        }
        let api = Api {
            instantiate: sym!("fmi2Instantiate"),
            free_instance: sym!("fmi2FreeInstance"),
            setup_experiment: sym!("fmi2SetupExperiment"),
            enter_init: sym!("fmi2EnterInitializationMode"),
            exit_init: sym!("fmi2ExitInitializationMode"),
            terminate: sym!("fmi2Terminate"),
            get_real: sym!("fmi2GetReal"),
            set_real: sym!("fmi2SetReal"),
            get_integer: sym!("fmi2GetInteger"),
            set_integer: sym!("fmi2SetInteger"),
            get_boolean: sym!("fmi2GetBoolean"),
            set_boolean: sym!("fmi2SetBoolean"),
            get_string: sym!("fmi2GetString"),
            set_string: sym!("fmi2SetString"),
            do_step: sym!("fmi2DoStep"),
            get_state: opt!("fmi2GetFMUstate"),
            set_state: opt!("fmi2SetFMUstate"),
            free_state: opt!("fmi2FreeFMUstate"),
        };
        Ok(Arc::new(Fmu { path: path.to_path_buf(), description, unpacked, api, _lib: lib }))
    }

    pub fn model_identifier(&self) -> &str {
        self.description.cs_model_identifier.as_deref().unwrap_or("?")
    }
}

/// A saved FMU state (freed with its instance).
pub struct SavedState(*mut c_void);
unsafe impl Send for SavedState {}

/// One instance of an FMU.
pub struct Instance {
    pub name: String,
    pub fmu: Arc<Fmu>,
    c: Component,
    log: Box<Mutex<LogBuffer>>,
    /// Simulated time, for error messages.
    pub time: f64,
    saved: Vec<SavedState>,
}

// An instance is used by one thread at a time (FMI 2.0 allows any thread).
unsafe impl Send for Instance {}

impl Instance {
    pub fn new(fmu: Arc<Fmu>, name: &str, echo_log: bool) -> Result<Instance, FmuError> {
        let log = Box::new(Mutex::new(LogBuffer { messages: Vec::new(), echo: echo_log }));
        let callbacks = CallbackFunctions {
            logger: Some(logger),
            allocate_memory: Some(alloc_memory),
            free_memory: Some(free_memory),
            step_finished: None,
            component_environment: &*log as *const Mutex<LogBuffer> as *mut c_void,
        };
        let c_name = CString::new(name).map_err(|_| FmuError::Load(format!("bad instance name {name:?}")))?;
        let guid = CString::new(fmu.description.guid.clone()).unwrap_or_default();
        let resources = format!("file://{}/resources", fmu.unpacked.path().display());
        let c_res = CString::new(resources).unwrap_or_default();
        // The callbacks struct must outlive the instance for FMUs that keep the pointer.
        let callbacks = Box::leak(Box::new(callbacks));
        let c = unsafe {
            (fmu.api.instantiate)(c_name.as_ptr(), 1, guid.as_ptr(), c_res.as_ptr(), callbacks, 0, echo_log as c_int)
        };
        let msgs = log.lock().map(|b| b.messages.clone()).unwrap_or_default();
        if c.is_null() {
            return Err(FmuError::Call {
                fmu: format!("{name} ({})", fmu.path.display()),
                call: "fmi2Instantiate".into(),
                status: ERROR,
                time: 0.0,
                messages: msgs,
            });
        }
        Ok(Instance { name: name.to_string(), fmu, c, log, time: 0.0, saved: Vec::new() })
    }

    fn check(&self, call: &str, s: Status) -> Result<Status, FmuError> {
        if s == OK || s == WARNING {
            return Ok(s);
        }
        let messages = self.log.lock().map(|mut b| std::mem::take(&mut b.messages)).unwrap_or_default();
        Err(FmuError::Call {
            fmu: format!("{} ({})", self.name, self.fmu.path.display()),
            call: call.to_string(),
            status: s,
            time: self.time,
            messages,
        })
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), FmuError> {
        self.time = start;
        let s = unsafe { (self.fmu.api.setup_experiment)(self.c, 0, 0.0, start, stop.is_some() as c_int, stop.unwrap_or(0.0)) };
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
    pub fn get_real(&self, vr: &[u32], out: &mut [f64]) -> Result<(), FmuError> {
        let s = unsafe { (self.fmu.api.get_real)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        self.check("fmi2GetReal", s).map(|_| ())
    }
    pub fn set_real(&self, vr: &[u32], v: &[f64]) -> Result<(), FmuError> {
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
    pub fn get_boolean(&self, vr: &[u32], out: &mut [i32]) -> Result<(), FmuError> {
        let s = unsafe { (self.fmu.api.get_boolean)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        self.check("fmi2GetBoolean", s).map(|_| ())
    }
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
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), FmuError> {
        self.time = t;
        let s = unsafe { (self.fmu.api.do_step)(self.c, t, h, 1) };
        self.check("fmi2DoStep", s)?;
        self.time = t + h;
        Ok(())
    }

    /// Saves the instance state (`fmi2GetFMUstate`); returns its index for [`Self::restore`].
    pub fn save(&mut self) -> Result<usize, FmuError> {
        let f = self.fmu.api.get_state.ok_or_else(|| FmuError::Load(format!("{}: no fmi2GetFMUstate", self.name)))?;
        let mut st: *mut c_void = std::ptr::null_mut();
        let s = unsafe { f(self.c, &mut st) };
        self.check("fmi2GetFMUstate", s)?;
        self.saved.push(SavedState(st));
        Ok(self.saved.len() - 1)
    }

    pub fn restore(&mut self, index: usize, time: f64) -> Result<(), FmuError> {
        let f = self.fmu.api.set_state.ok_or_else(|| FmuError::Load(format!("{}: no fmi2SetFMUstate", self.name)))?;
        let st = self.saved.get(index).map(|s| s.0).ok_or_else(|| FmuError::Load(format!("{}: no saved state {index}", self.name)))?;
        let s = unsafe { f(self.c, st) };
        self.check("fmi2SetFMUstate", s)?;
        self.time = time;
        Ok(())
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
        unsafe {
            if let Some(free) = self.fmu.api.free_state {
                for mut s in self.saved.drain(..) {
                    free(self.c, &mut s.0);
                }
            }
            (self.fmu.api.free_instance)(self.c);
        }
    }
}

unsafe extern "C" fn alloc_memory(n: usize, size: usize) -> *mut c_void {
    extern "C" {
        fn calloc(n: usize, size: usize) -> *mut c_void;
    }
    calloc(n, size)
}

unsafe extern "C" fn free_memory(p: *mut c_void) {
    extern "C" {
        fn free(p: *mut c_void);
    }
    free(p)
}
