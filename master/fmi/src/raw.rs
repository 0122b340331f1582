//! The unchecked layer under [`crate::fmu`]: an FMI 2.0 binary opened once and its functions
//! bound by name with the C types of crate `fmi2-abi`, called with whatever arguments the
//! caller passes (NULL pointers, out-of-range enums, wrong states). The typed importer binds its
//! functions through [`Library`]; the fuzzer calls [`Functions`] directly; the packager reads
//! the description a binary embeds ([`Library::embedded_model_description`]).

use fmi2_abi::*;
use std::ffi::{c_char, CStr};
use std::path::{Path, PathBuf};

// The three derivative calls of co-simulation, which `fmi2-abi` (exporter and typed importer
// only) does not declare; named as in `fmi2FunctionTypes.h`.
/// `fmi2GetDirectionalDerivative`.
#[allow(non_camel_case_types)]
pub type fmi2GetDirectionalDerivativeTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2ValueReference,
    usize,
    *const fmi2Real,
    *mut fmi2Real,
) -> fmi2StatusRaw;
/// `fmi2SetRealInputDerivatives`.
#[allow(non_camel_case_types)]
pub type fmi2SetRealInputDerivativesTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Integer,
    *const fmi2Real,
) -> fmi2StatusRaw;
/// `fmi2GetRealOutputDerivatives`.
#[allow(non_camel_case_types)]
pub type fmi2GetRealOutputDerivativesTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Integer,
    *mut fmi2Real,
) -> fmi2StatusRaw;

/// The symbol this project's FMUs export besides FMI: their `modelDescription.xml` as a C string.
pub const MODEL_DESCRIPTION_SYMBOL: &str = "aerostat_model_description";
/// The same for the FMI 3.0 description of the same declarations.
pub const MODEL_DESCRIPTION_FMI3_SYMBOL: &str = "aerostat_model_description_fmi3";

/// A loaded FMU binary (a shared library), unloaded when dropped.
pub struct Library {
    lib: libloading::Library,
    path: PathBuf,
}

impl Library {
    /// Loads the shared library at `path`.
    ///
    /// # Safety
    /// Loading a library runs its initialisers: `path` must be trusted code.
    pub unsafe fn open(path: &Path) -> Result<Library, String> {
        let lib =
            unsafe { libloading::Library::new(path) }.map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        Ok(Library { lib, path: path.to_path_buf() })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The symbol `name`, if the library exports it.
    ///
    /// # Safety
    /// `T` must be the symbol's true type (for FMI functions, fixed by the standard); the value
    /// is valid while `self` is loaded.
    pub unsafe fn symbol<T: Copy>(&self, name: &str) -> Option<T> {
        let mut c_name = name.as_bytes().to_vec();
        c_name.push(0);
        unsafe { self.lib.get::<T>(&c_name) }.ok().map(|s| *s)
    }

    /// The symbol `name`; the error names it and the library.
    ///
    /// # Safety
    /// As [`Self::symbol`].
    pub unsafe fn required<T: Copy>(&self, name: &str) -> Result<T, String> {
        unsafe { self.symbol(name) }.ok_or_else(|| format!("{}: missing symbol {name}", self.path.display()))
    }

    /// The `modelDescription.xml` the binary embeds ([`MODEL_DESCRIPTION_SYMBOL`]): `None` when
    /// it exports no such symbol, an error when the symbol returns NULL.
    pub fn embedded_model_description(&self) -> Result<Option<String>, String> {
        self.embedded_text(MODEL_DESCRIPTION_SYMBOL)
    }

    /// The FMI 3.0 description the binary embeds ([`MODEL_DESCRIPTION_FMI3_SYMBOL`]).
    pub fn embedded_model_description_fmi3(&self) -> Result<Option<String>, String> {
        self.embedded_text(MODEL_DESCRIPTION_FMI3_SYMBOL)
    }

    fn embedded_text(&self, symbol: &str) -> Result<Option<String>, String> {
        // SAFETY: this project's FMUs declare these symbols as `extern "C" fn() -> *const c_char`
        // returning a static string.
        let Some(f) = (unsafe { self.symbol::<unsafe extern "C" fn() -> *const c_char>(symbol) }) else {
            return Ok(None);
        };
        let p = unsafe { f() };
        if p.is_null() {
            return Err(format!("{}: {symbol} returned NULL", self.path.display()));
        }
        // SAFETY: a NUL-terminated static string (see above).
        Ok(Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()))
    }
}

/// Every function of the FMI 2.0 co-simulation API (all of which a binary must export), bound
/// from one [`Library`]; the pointers are valid while that library is loaded.
#[derive(Clone, Copy)]
pub struct Functions {
    pub instantiate: fmi2InstantiateTYPE,
    pub free_instance: fmi2FreeInstanceTYPE,
    pub set_debug_logging: fmi2SetDebugLoggingTYPE,
    pub setup_experiment: fmi2SetupExperimentTYPE,
    pub enter_init: fmi2EnterInitializationModeTYPE,
    pub exit_init: fmi2ExitInitializationModeTYPE,
    pub terminate: fmi2TerminateTYPE,
    pub reset: fmi2ResetTYPE,
    pub get_real: fmi2GetRealTYPE,
    pub get_integer: fmi2GetIntegerTYPE,
    pub get_boolean: fmi2GetBooleanTYPE,
    pub get_string: fmi2GetStringTYPE,
    pub set_real: fmi2SetRealTYPE,
    pub set_integer: fmi2SetIntegerTYPE,
    pub set_boolean: fmi2SetBooleanTYPE,
    pub set_string: fmi2SetStringTYPE,
    pub get_state: fmi2GetFMUstateTYPE,
    pub set_state: fmi2SetFMUstateTYPE,
    pub free_state: fmi2FreeFMUstateTYPE,
    pub serialized_size: fmi2SerializedFMUstateSizeTYPE,
    pub serialize: fmi2SerializeFMUstateTYPE,
    pub deserialize: fmi2DeSerializeFMUstateTYPE,
    pub get_directional_derivative: fmi2GetDirectionalDerivativeTYPE,
    pub set_real_input_derivatives: fmi2SetRealInputDerivativesTYPE,
    pub get_real_output_derivatives: fmi2GetRealOutputDerivativesTYPE,
    pub do_step: fmi2DoStepTYPE,
    pub cancel_step: fmi2CancelStepTYPE,
    pub get_status: fmi2GetStatusTYPE,
    pub get_real_status: fmi2GetRealStatusTYPE,
    pub get_integer_status: fmi2GetIntegerStatusTYPE,
    pub get_boolean_status: fmi2GetBooleanStatusTYPE,
    pub get_string_status: fmi2GetStringStatusTYPE,
}

impl Functions {
    /// Binds every FMI 2.0 co-simulation function of `lib`; the error names the first missing one.
    ///
    /// # Safety
    /// `lib` must be an FMI 2.0 co-simulation binary (the standard fixes the signatures).
    pub unsafe fn bind(lib: &Library) -> Result<Functions, String> {
        unsafe {
            Ok(Functions {
                instantiate: lib.required("fmi2Instantiate")?,
                free_instance: lib.required("fmi2FreeInstance")?,
                set_debug_logging: lib.required("fmi2SetDebugLogging")?,
                setup_experiment: lib.required("fmi2SetupExperiment")?,
                enter_init: lib.required("fmi2EnterInitializationMode")?,
                exit_init: lib.required("fmi2ExitInitializationMode")?,
                terminate: lib.required("fmi2Terminate")?,
                reset: lib.required("fmi2Reset")?,
                get_real: lib.required("fmi2GetReal")?,
                get_integer: lib.required("fmi2GetInteger")?,
                get_boolean: lib.required("fmi2GetBoolean")?,
                get_string: lib.required("fmi2GetString")?,
                set_real: lib.required("fmi2SetReal")?,
                set_integer: lib.required("fmi2SetInteger")?,
                set_boolean: lib.required("fmi2SetBoolean")?,
                set_string: lib.required("fmi2SetString")?,
                get_state: lib.required("fmi2GetFMUstate")?,
                set_state: lib.required("fmi2SetFMUstate")?,
                free_state: lib.required("fmi2FreeFMUstate")?,
                serialized_size: lib.required("fmi2SerializedFMUstateSize")?,
                serialize: lib.required("fmi2SerializeFMUstate")?,
                deserialize: lib.required("fmi2DeSerializeFMUstate")?,
                get_directional_derivative: lib.required("fmi2GetDirectionalDerivative")?,
                set_real_input_derivatives: lib.required("fmi2SetRealInputDerivatives")?,
                get_real_output_derivatives: lib.required("fmi2GetRealOutputDerivatives")?,
                do_step: lib.required("fmi2DoStep")?,
                cancel_step: lib.required("fmi2CancelStep")?,
                get_status: lib.required("fmi2GetStatus")?,
                get_real_status: lib.required("fmi2GetRealStatus")?,
                get_integer_status: lib.required("fmi2GetIntegerStatus")?,
                get_boolean_status: lib.required("fmi2GetBooleanStatus")?,
                get_string_status: lib.required("fmi2GetStringStatus")?,
            })
        }
    }
}
