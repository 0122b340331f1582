//! The FMI 2.0 co-simulation functions of one shared library, bound with libloading. Types are
//! declared here (plain C ints for statuses, so that an out-of-range status is seen as such).

use std::os::raw::{c_char, c_int, c_uint, c_void};

pub type Component = *mut c_void;
pub type State = *mut c_void;
pub type Status = c_int;
pub type Vr = c_uint;
pub type Str = *const c_char;

pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;
pub const FATAL: Status = 4;
pub const PENDING: Status = 5;

pub type Logger = unsafe extern "C" fn(*mut c_void, Str, Status, Str, Str, ...);

#[repr(C)]
pub struct Callbacks {
    pub logger: Option<Logger>,
    pub allocate: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    pub env: *mut c_void,
}

pub struct Api {
    pub instantiate: unsafe extern "C" fn(Str, c_int, Str, Str, *const Callbacks, c_int, c_int) -> Component,
    pub free_instance: unsafe extern "C" fn(Component),
    pub set_debug_logging: unsafe extern "C" fn(Component, c_int, usize, *const Str) -> Status,
    pub setup_experiment: unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> Status,
    pub enter_init: unsafe extern "C" fn(Component) -> Status,
    pub exit_init: unsafe extern "C" fn(Component) -> Status,
    pub terminate: unsafe extern "C" fn(Component) -> Status,
    pub reset: unsafe extern "C" fn(Component) -> Status,
    pub get_real: unsafe extern "C" fn(Component, *const Vr, usize, *mut f64) -> Status,
    pub get_integer: unsafe extern "C" fn(Component, *const Vr, usize, *mut c_int) -> Status,
    pub get_boolean: unsafe extern "C" fn(Component, *const Vr, usize, *mut c_int) -> Status,
    pub get_string: unsafe extern "C" fn(Component, *const Vr, usize, *mut Str) -> Status,
    pub set_real: unsafe extern "C" fn(Component, *const Vr, usize, *const f64) -> Status,
    pub set_integer: unsafe extern "C" fn(Component, *const Vr, usize, *const c_int) -> Status,
    pub set_boolean: unsafe extern "C" fn(Component, *const Vr, usize, *const c_int) -> Status,
    pub set_string: unsafe extern "C" fn(Component, *const Vr, usize, *const Str) -> Status,
    pub get_state: unsafe extern "C" fn(Component, *mut State) -> Status,
    pub set_state: unsafe extern "C" fn(Component, State) -> Status,
    pub free_state: unsafe extern "C" fn(Component, *mut State) -> Status,
    pub serialized_size: unsafe extern "C" fn(Component, State, *mut usize) -> Status,
    pub serialize: unsafe extern "C" fn(Component, State, *mut c_char, usize) -> Status,
    pub deserialize: unsafe extern "C" fn(Component, *const c_char, usize, *mut State) -> Status,
    pub get_directional_derivative:
        unsafe extern "C" fn(Component, *const Vr, usize, *const Vr, usize, *const f64, *mut f64) -> Status,
    pub set_real_input_derivatives:
        unsafe extern "C" fn(Component, *const Vr, usize, *const c_int, *const f64) -> Status,
    pub get_real_output_derivatives:
        unsafe extern "C" fn(Component, *const Vr, usize, *const c_int, *mut f64) -> Status,
    pub do_step: unsafe extern "C" fn(Component, f64, f64, c_int) -> Status,
    pub cancel_step: unsafe extern "C" fn(Component) -> Status,
    pub get_status: unsafe extern "C" fn(Component, c_int, *mut Status) -> Status,
    pub get_real_status: unsafe extern "C" fn(Component, c_int, *mut f64) -> Status,
    pub get_integer_status: unsafe extern "C" fn(Component, c_int, *mut c_int) -> Status,
    pub get_boolean_status: unsafe extern "C" fn(Component, c_int, *mut c_int) -> Status,
    pub get_string_status: unsafe extern "C" fn(Component, c_int, *mut Str) -> Status,
    /// Not FMI: the model description compiled into this project's FMUs.
    pub model_description: Option<unsafe extern "C" fn() -> Str>,
}

impl Api {
    /// Binds every FMI 2.0 co-simulation function of `lib`.
    ///
    /// # Safety
    /// `lib` must be an FMI 2.0 co-simulation binary (the symbols' signatures are fixed by the
    /// standard); the returned pointers are valid while `lib` is loaded.
    pub unsafe fn bind(lib: &libloading::Library) -> anyhow::Result<Api> {
        unsafe {
            macro_rules! sym {
                ($name:literal) => {
                    *lib.get(concat!($name, "\0").as_bytes()).map_err(|e| anyhow::anyhow!("missing {}: {e}", $name))?
                };
            }
            Ok(Api {
                instantiate: sym!("fmi2Instantiate"),
                free_instance: sym!("fmi2FreeInstance"),
                set_debug_logging: sym!("fmi2SetDebugLogging"),
                setup_experiment: sym!("fmi2SetupExperiment"),
                enter_init: sym!("fmi2EnterInitializationMode"),
                exit_init: sym!("fmi2ExitInitializationMode"),
                terminate: sym!("fmi2Terminate"),
                reset: sym!("fmi2Reset"),
                get_real: sym!("fmi2GetReal"),
                get_integer: sym!("fmi2GetInteger"),
                get_boolean: sym!("fmi2GetBoolean"),
                get_string: sym!("fmi2GetString"),
                set_real: sym!("fmi2SetReal"),
                set_integer: sym!("fmi2SetInteger"),
                set_boolean: sym!("fmi2SetBoolean"),
                set_string: sym!("fmi2SetString"),
                get_state: sym!("fmi2GetFMUstate"),
                set_state: sym!("fmi2SetFMUstate"),
                free_state: sym!("fmi2FreeFMUstate"),
                serialized_size: sym!("fmi2SerializedFMUstateSize"),
                serialize: sym!("fmi2SerializeFMUstate"),
                deserialize: sym!("fmi2DeSerializeFMUstate"),
                get_directional_derivative: sym!("fmi2GetDirectionalDerivative"),
                set_real_input_derivatives: sym!("fmi2SetRealInputDerivatives"),
                get_real_output_derivatives: sym!("fmi2GetRealOutputDerivatives"),
                do_step: sym!("fmi2DoStep"),
                cancel_step: sym!("fmi2CancelStep"),
                get_status: sym!("fmi2GetStatus"),
                get_real_status: sym!("fmi2GetRealStatus"),
                get_integer_status: sym!("fmi2GetIntegerStatus"),
                get_boolean_status: sym!("fmi2GetBooleanStatus"),
                get_string_status: sym!("fmi2GetStringStatus"),
                model_description: lib.get(b"aerostat_model_description\0").ok().map(|s| *s),
            })
        }
    }
}
