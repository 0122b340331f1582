//! FMI 2.0 co-simulation export layer, written once and shared by every FMU of the project.
//!
//! A model is one struct: its fields are the variables, each declared once, on the field, by
//! `#[derive(FmuVariables)]`; the physics is one `impl` [`FmuModel`]. [`export_fmu!`] then
//! generates the complete FMI 2.0 co-simulation C API for it, plus `modelDescription.xml` from the
//! same declaration.
//!
//! ```
//! use fmi_export::{FmuModel, FmuVariables, Log, ModelError};
//! use serde::{Deserialize, Serialize};
//!
//! #[derive(Clone, Serialize, Deserialize, FmuVariables)]
//! #[fmu(identifier = "Decay", description = "x' = -k x", default_experiment(stop = 5.0, step = 0.1))]
//! pub struct Decay {
//!     /// Decay rate
//!     #[var(parameter, unit = "1", range = 0.0..=100.0, start = 1.0)]
//!     pub k: f64,
//!     /// Forcing
//!     #[var(input, ty = Torque)]
//!     pub u: f64,
//!     /// State
//!     #[var(output, depends_on = [])]
//!     pub x: f64,
//!     steps: u64, // internal state: Default::default()
//! }
//!
//! impl FmuModel for Decay {
//!     fn initialize(&mut self, _t0: f64, _log: &mut dyn Log) -> Result<(), ModelError> { Ok(()) }
//!     fn do_step(&mut self, _t: f64, h: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
//!         self.x += h * (self.u - self.k * self.x);
//!         self.steps += 1;
//!         Ok(())
//!     }
//! }
//!
//! assert_eq!((vr::K, vr::U, vr::X), (0, 1, 2));
//! assert_eq!(Decay::default().k, 1.0);
//! assert_eq!(Decay::variables()[2].meta.name, "x");
//! ```
//!
//! ## `#[derive(FmuVariables)]`
//!
//! Struct attribute `#[fmu(...)]`:
//! * `identifier = "Id"` (default: the struct name) and `description = "..."`;
//! * `default_experiment(start = .., stop = .., step = .., tolerance = ..)` (defaults 0, 10, 0.01,
//!   none);
//! * `start_bindings(p = Params::default(), m = p.motor)`: `let` bindings the `start` expressions
//!   may use (evaluated in order, once per `Default::default()`);
//! * `dependency_set(NAME = [field, ...])`: a named list usable inside `depends_on`;
//! * `params = T` (`T: Default`, the physics parameter struct): enables `maps_to` and generates
//!   `fn write_params(&self, &mut T)` / `fn mapped_params(&self) -> T`, which copy every `maps_to`
//!   variable into its field(s) of `T` (the others keep `T::default()`);
//! * `vr_module = name`: name of the generated value-reference module (default `vr`).
//!
//! Field attribute `#[var(...)]`; the field's doc comment (lines joined by a space) is the
//! description:
//! * causality: `parameter` (fixed), `tunable` (tunable parameter), `input`, `output`,
//!   `calculated_parameter`, `local` or `constant`; `discrete` makes a Real discrete;
//!   `initial = exact | approx | calculated` overrides the FMI default;
//! * `unit = "kg"` or `ty = Temperature` (a simple type of `model_description::units`, which sets
//!   the unit); both are checked against the known units and types at compile time;
//! * `range = min..=max`, or `min = ..` / `max = ..` (Real and Integer);
//! * `start = expr`: the field's value in the generated `Default` (and so the start value in the
//!   description); without it the field starts at `Default::default()` of its type;
//! * `depends_on = [field, SET, ...]` (outputs and calculated parameters): each name must be a
//!   variable field or a dependency set; `[]` declares no direct feedthrough, no `depends_on`
//!   "may depend on everything";
//! * `vr = N` pins a value reference; the other variables take the lowest free numbers in
//!   declaration order (so without `vr` they are numbered 0, 1, 2, … as declared). Duplicates and
//!   gaps (references must be 0..n) are compile errors;
//! * `name = "..."` overrides the variable name (default: the field name);
//! * `maps_to = a.b` or `maps_to = [a.b, c.d]` (with `#[fmu(params = T)]`): the variable is the
//!   field `a.b` of `T` (and `c.d`): its start is `T::default().a.b` (so give no `start`) and
//!   `write_params` copies it there — the parameter is spelled once, on its field;
//! * field types: `f64` (Real), `i32` (Integer), `bool` (Boolean), `String`, and `[f64; 3]`, which
//!   becomes three Reals `<name>_x`, `_y`, `_z` (descriptions "`<doc>`, x" … or
//!   `components = ["..", "..", ".."]`; a `vr` pins `_x`, the others follow). Other types are a
//!   compile error naming the accepted ones.
//!
//! A field without `#[var]` is internal state and starts at `Default::default()` of its type;
//! `#[var(skip, default = expr)]` gives another start.
//!
//! Mode selectors: `#[derive(FmuEnum)]` on a `#[repr(i32)]`-style enum with explicit values, and
//! `#[var(parameter, enumeration = PointingMode, start = PointingMode::Manual)]` on an `i32`
//! field. The variable stays an FMI `Integer` whose range is that of the variants (an FMI
//! `Enumeration` type would change the published `modelDescription.xml`, so every SSP and importer
//! that sets these integers today); the model reads it with [`mode`]`::<PointingMode>("field",
//! self.field)`, whose error names the variable, the value and the variants (as does
//! `fmi2SetInteger`'s for a value outside them).
//!
//! Besides `impl FmuVariables` and `impl Default`, the derive writes `pub mod vr` with one `u32`
//! constant per variable (the variable name in upper case, e.g. `vr::SUN_AZIMUTH`), for tests and
//! Rust importers instead of hand-kept tables.
//!
//! Behaviour common to every FMU (see [`instance`]):
//! * the FMI 2.0 co-simulation state machine is enforced; a forbidden call returns `fmi2Error`
//!   with a message naming the call and state, and changes nothing;
//! * unknown value references, writes to outputs, calculated parameters or constants, wrong-type
//!   access, values outside `min`/`max`, NaN and infinities are rejected with `fmi2Error` and a
//!   message naming the variable and value; a rejected `fmi2Set*` call writes none of its values,
//!   so the instance stays consistent and usable;
//! * `fmi2DoStep` refuses non-positive or non-finite steps, a `currentCommunicationPoint` that is
//!   not the FMU's time (relative tolerance [`instance::TIME_TOLERANCE`]) and steps past `stopTime`; a failing step leaves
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
pub mod api3;
pub mod budget;
pub mod ffi;
pub mod golden;
pub mod instance;
pub mod model;
pub mod testing;

pub use budget::WorkBound;
pub use fmi3_abi;
pub use fmi_export_derive::{FmuEnum, FmuVariables};
pub use instance::{Instance, Sink, Table};
pub use model::{mode, variants_text, FmuEnum, FmuModel, FmuVariables, Log, ModelError, NoLog, Slots, Var};
pub use model_description;

/// Generates the FMI 2.0 co-simulation C API for a model type.
///
/// ```ignore
/// fmi_export::export_fmu!(ElevationDrive);
/// ```
///
/// A model whose variables are read at run time (the system FMU, [`FmuModel::prepare`]) has no
/// golden description: `export_fmu!(Model, runtime_table)`.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        $crate::export_fmu!(@api $model, golden);
    };
    ($model:ty, runtime_table) => {
        $crate::export_fmu!(@api $model, runtime_table);
    };
    (@golden golden, $model:ty) => {
        /// The description must stay byte-identical to the golden file (see `fmi_export::golden`).
        #[cfg(test)]
        #[test]
        fn model_description_equals_its_golden_file() {
            $crate::golden::assert_model_description(
                &table().xml,
                <$model as $crate::FmuVariables>::MODEL_IDENTIFIER,
                env!("CARGO_MANIFEST_DIR"),
            );
        }
    };
    (@golden runtime_table, $model:ty) => {};
    (@api $model:ty, $golden:tt) => {
        #[doc(hidden)]
        pub mod __fmi2_export {
            use super::*;
            use std::os::raw::c_char;
            use $crate::api;
            use $crate::ffi::*;

            static TABLE: std::sync::OnceLock<$crate::Table<$model>> = std::sync::OnceLock::new();

            /// The variable table of this FMU (built on first use).
            pub fn table() -> &'static $crate::Table<$model> {
                TABLE.get_or_init($crate::Table::<$model>::build)
            }

            $crate::export_fmu!(@golden $golden, $model);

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
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                cats: *const fmi2String,
            ) -> fmi2Status {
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
                // a model declared at run time reads its variables from its resources first
                let location = api::cstr_lossy(resources);
                match std::panic::catch_unwind(|| <$model as $crate::FmuModel>::prepare(location.as_deref())) {
                    Ok(Ok(())) => {}
                    Ok(Err(why)) => {
                        let _ = std::panic::catch_unwind(|| {
                            api::report_instantiation_error(
                                <$model as $crate::FmuVariables>::MODEL_IDENTIFIER,
                                name,
                                functions,
                                &why,
                            )
                        });
                        return std::ptr::null_mut();
                    }
                    Err(_) => return std::ptr::null_mut(),
                }
                let t = match std::panic::catch_unwind(table) {
                    Ok(t) => t,
                    Err(p) => {
                        let why = api::panic_message(&*p);
                        let _ = std::panic::catch_unwind(|| {
                            api::report_invalid_declaration(
                                <$model as $crate::FmuVariables>::MODEL_IDENTIFIER,
                                name,
                                functions,
                                &why,
                            )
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
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                tol_defined: fmi2Boolean,
                tol: fmi2Real,
                start: fmi2Real,
                stop_defined: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2Status {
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
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                api::get_real::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                api::get_integer::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                api::get_boolean::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2String,
            ) -> fmi2Status {
                api::get_string::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Real,
            ) -> fmi2Status {
                api::set_real::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Integer,
            ) -> fmi2Status {
                api::set_integer::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Boolean,
            ) -> fmi2Status {
                api::set_boolean::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2String,
            ) -> fmi2Status {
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
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                s: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                api::serialized_fmu_state_size::<$model>(c, s, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
                bytes: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                api::serialize_fmu_state::<$model>(c, s, bytes, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                bytes: *const fmi2Byte,
                size: usize,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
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
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _v: *const fmi2Real,
            ) -> fmi2Status {
                api::set_real_input_derivatives::<$model>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _v: *mut fmi2Real,
            ) -> fmi2Status {
                api::get_real_output_derivatives::<$model>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                no_prior: fmi2Boolean,
            ) -> fmi2Status {
                api::do_step::<$model>(c, t, h, no_prior)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                api::cancel_step::<$model>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Status,
            ) -> fmi2Status {
                api::get_status::<$model>(c, k, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                api::get_real_status::<$model>(c, k, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                api::get_integer_status::<$model>(c, k, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                api::get_boolean_status::<$model>(c, k, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2String,
            ) -> fmi2Status {
                api::get_string_status::<$model>(c, k, v)
            }
        }
        $crate::export_fmi3!($model);
    };
}
