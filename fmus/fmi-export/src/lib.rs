//! FMI 2.0 co-simulation export layer, written once and shared by every FMU of the project.
//!
//! A model is one struct implementing [`FmuModel`]: its fields are the variables (declared once,
//! with causality, variability, unit, range and description, by [`FmuModel::variables`]), its
//! `Default` the start values, its trait methods the physics. [`export_fmu!`] then generates the
//! complete FMI 2.0 co-simulation C API for it, plus `modelDescription.xml` from the same
//! declaration.
//!
//! Behaviour common to every FMU (see `instance.rs`):
//! * the FMI 2.0 co-simulation state machine is enforced; a forbidden call returns `fmi2Error`
//!   with a message naming the call and state, and changes nothing;
//! * unknown value references, writes to outputs, calculated parameters or constants, wrong-type
//!   access, values outside `min`/`max`, NaN and infinities are rejected with `fmi2Error` and a
//!   message naming the variable and value; a rejected `fmi2Set*` call writes none of its values,
//!   so the instance stays consistent and usable;
//! * `fmi2DoStep` refuses non-positive or non-finite steps, a `currentCommunicationPoint` that is
//!   not the FMU's time (relative tolerance 1e-9) and steps past `stopTime`; a failing step leaves
//!   the last good state in place (`fmi2Discard` → StepFailed, `fmi2Error` → Error);
//! * a step whose end `t + h` is not a representable later time, or that would leave a Real
//!   variable NaN or infinite, is discarded (`fmi2Discard`, `fmi2LastSuccessfulTime` = t); a
//!   model that cannot go further ends with `fmi2Terminated` ([`ModelError::Terminated`]);
//!   models bound their work per step with [`WorkBound`];
//! * a state given to `fmi2SetFMUstate` or `fmi2DeSerializeFMUstate` is checked as `fmi2Set*`
//!   checks values (and by [`FmuModel::validate_state`]) and refused with `fmi2Error` if invalid;
//! * panics are caught at every entry point and reported as `fmi2Fatal`;
//! * instances share no mutable state, so several may run in one process on different threads;
//! * FMU states are deep copies of the instance; serialised states are bincode with a model tag;
//! * logging: `logStatusError` and `logStatusWarning` are on from instantiation, `logCalls` and
//!   `logEvents` follow `loggingOn`; `fmi2SetDebugLogging` switches any of them by name, and
//!   with no names switches all on, or the debug categories (`logCalls`, `logEvents`) off.

pub mod api;
pub mod budget;
pub mod ffi;
pub mod harness;
pub mod instance;
pub mod model;

pub use budget::WorkBound;
pub use instance::{Instance, Sink, Table};
pub use model::{FmuModel, Log, ModelError, NoLog, Var};
pub use model_description;

/// Generates the FMI 2.0 co-simulation C API for a model type.
///
/// ```ignore
/// fmi_export::export_fmu!(ElevationDrive);
/// ```
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        #[doc(hidden)]
        pub mod __fmi2_export {
            use super::*;
            use $crate::api;
            use $crate::ffi::*;
            use std::os::raw::c_char;

            static TABLE: std::sync::OnceLock<$crate::Table<$model>> = std::sync::OnceLock::new();

            /// The variable table of this FMU (built on first use).
            pub fn table() -> &'static $crate::Table<$model> {
                TABLE.get_or_init($crate::Table::<$model>::build)
            }

            #[no_mangle]
            pub extern "C" fn aerostat_model_description() -> *const c_char {
                match std::panic::catch_unwind(|| api::model_description_xml(table())) {
                    Ok(p) => p,
                    Err(_) => std::ptr::null(),
                }
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> fmi2String {
                api::get_types_platform()
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> fmi2String {
                api::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(c: fmi2Component, on: fmi2Boolean, n: usize, cats: *const fmi2String) -> fmi2Status {
                api::set_debug_logging::<$model>(c, on, n, cats)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                fmu_type: fmi2Type,
                guid: fmi2String,
                resources: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging_on: fmi2Boolean,
            ) -> fmi2Component {
                let t = match std::panic::catch_unwind(table) {
                    Ok(t) => t,
                    Err(p) => {
                        let why = api::panic_message(&*p);
                        let _ = std::panic::catch_unwind(|| {
                            api::report_invalid_declaration(<$model as $crate::FmuModel>::MODEL_IDENTIFIER, name, functions, &why)
                        });
                        return std::ptr::null_mut();
                    }
                };
                api::instantiate::<$model>(t, name, fmu_type, guid, resources, functions, visible, logging_on)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                api::free_instance::<$model>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(c: fmi2Component, tol_defined: fmi2Boolean, tol: fmi2Real, start: fmi2Real, stop_defined: fmi2Boolean, stop: fmi2Real) -> fmi2Status {
                api::setup_experiment::<$model>(c, tol_defined, tol, start, stop_defined, stop)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                api::enter_initialization_mode::<$model>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                api::exit_initialization_mode::<$model>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                api::terminate::<$model>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                api::reset::<$model>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Real) -> fmi2Status {
                api::get_real::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Integer) -> fmi2Status {
                api::get_integer::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Boolean) -> fmi2Status {
                api::get_boolean::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2String) -> fmi2Status {
                api::get_string::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Real) -> fmi2Status {
                api::set_real::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Integer) -> fmi2Status {
                api::set_integer::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Boolean) -> fmi2Status {
                api::set_boolean::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2String) -> fmi2Status {
                api::set_string::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
                api::get_fmu_state::<$model>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
                api::set_fmu_state::<$model>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
                api::free_fmu_state::<$model>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: fmi2Component, s: fmi2FMUstate, size: *mut usize) -> fmi2Status {
                api::serialized_fmu_state_size::<$model>(c, s, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(c: fmi2Component, s: fmi2FMUstate, bytes: *mut fmi2Byte, size: usize) -> fmi2Status {
                api::serialize_fmu_state::<$model>(c, s, bytes, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(c: fmi2Component, bytes: *const fmi2Byte, size: usize, s: *mut fmi2FMUstate) -> fmi2Status {
                api::deserialize_fmu_state::<$model>(c, bytes, size, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _vu: *const fmi2ValueReference,
                _nu: usize,
                _vk: *const fmi2ValueReference,
                _nk: usize,
                _dvk: *const fmi2Real,
                _dvu: *mut fmi2Real,
            ) -> fmi2Status {
                api::get_directional_derivative::<$model>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(c: fmi2Component, _vr: *const fmi2ValueReference, _n: usize, _order: *const fmi2Integer, _v: *const fmi2Real) -> fmi2Status {
                api::set_real_input_derivatives::<$model>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(c: fmi2Component, _vr: *const fmi2ValueReference, _n: usize, _order: *const fmi2Integer, _v: *mut fmi2Real) -> fmi2Status {
                api::get_real_output_derivatives::<$model>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(c: fmi2Component, t: fmi2Real, h: fmi2Real, no_prior: fmi2Boolean) -> fmi2Status {
                api::do_step::<$model>(c, t, h, no_prior)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                api::cancel_step::<$model>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Status) -> fmi2Status {
                api::get_status::<$model>(c, k, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Real) -> fmi2Status {
                api::get_real_status::<$model>(c, k, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Integer) -> fmi2Status {
                api::get_integer_status::<$model>(c, k, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Boolean) -> fmi2Status {
                api::get_boolean_status::<$model>(c, k, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2String) -> fmi2Status {
                api::get_string_status::<$model>(c, k, v)
            }
        }
    };
}
