//! FMI 2.0 C ABI (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`), declared by hand.
//!
//! One declaration of the types, enums, callback struct and function pointer types, shared by the
//! export layer (the FMUs) and the importer (the master). Written here instead of taken from the
//! `fmi` crate because `fmi-sys` runs bindgen, which needs libclang at build time; these few
//! declarations are the whole ABI a co-simulation FMU and its importer need.
#![allow(non_camel_case_types)]

use std::os::raw::{c_char, c_int, c_uint, c_void};

pub type fmi2Component = *mut c_void;
pub type fmi2ComponentEnvironment = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2Char = c_char;
pub type fmi2String = *const c_char;
pub type fmi2Byte = c_char;

pub const FMI2_TRUE: fmi2Boolean = 1;
pub const FMI2_FALSE: fmi2Boolean = 0;

/// `fmi2Status`, as an FMU returns it.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum fmi2Status {
    fmi2OK = 0,
    fmi2Warning = 1,
    fmi2Discard = 2,
    fmi2Error = 3,
    fmi2Fatal = 4,
    fmi2Pending = 5,
}

/// `fmi2Status` as an importer receives it: a plain integer, since a foreign FMU may return a
/// value outside the enumeration (reading that into [`fmi2Status`] would be undefined behaviour).
pub type fmi2StatusRaw = c_int;

impl fmi2Status {
    pub fn name(self) -> &'static str {
        match self {
            fmi2Status::fmi2OK => "fmi2OK",
            fmi2Status::fmi2Warning => "fmi2Warning",
            fmi2Status::fmi2Discard => "fmi2Discard",
            fmi2Status::fmi2Error => "fmi2Error",
            fmi2Status::fmi2Fatal => "fmi2Fatal",
            fmi2Status::fmi2Pending => "fmi2Pending",
        }
    }

    /// The status a raw return value stands for, `None` outside the enumeration.
    pub fn from_raw(s: fmi2StatusRaw) -> Option<fmi2Status> {
        use fmi2Status::*;
        Some(match s {
            0 => fmi2OK,
            1 => fmi2Warning,
            2 => fmi2Discard,
            3 => fmi2Error,
            4 => fmi2Fatal,
            5 => fmi2Pending,
            _ => return None,
        })
    }
}

/// `fmi2Type`.
pub type fmi2Type = c_int;
pub const FMI2_MODEL_EXCHANGE: fmi2Type = 0;
pub const FMI2_CO_SIMULATION: fmi2Type = 1;

/// `fmi2StatusKind`.
pub type fmi2StatusKind = c_int;
pub const FMI2_DO_STEP_STATUS: fmi2StatusKind = 0;
pub const FMI2_PENDING_STATUS: fmi2StatusKind = 1;
pub const FMI2_LAST_SUCCESSFUL_TIME: fmi2StatusKind = 2;
pub const FMI2_TERMINATED: fmi2StatusKind = 3;

/// `fmi2CallbackLogger` (variadic: the message is a printf format).
pub type fmi2CallbackLogger =
    Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...)>;
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
pub type fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>;

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct fmi2CallbackFunctions {
    pub logger: fmi2CallbackLogger,
    pub allocate_memory: fmi2CallbackAllocateMemory,
    pub free_memory: fmi2CallbackFreeMemory,
    pub step_finished: fmi2StepFinished,
    pub component_environment: fmi2ComponentEnvironment,
}

// Function pointer types of `fmi2FunctionTypes.h` used by a co-simulation importer. Status
// returns are `fmi2StatusRaw` (see there).
pub type fmi2GetTypesPlatformTYPE = unsafe extern "C" fn() -> *const c_char;
pub type fmi2GetVersionTYPE = unsafe extern "C" fn() -> *const c_char;
pub type fmi2SetDebugLoggingTYPE =
    unsafe extern "C" fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> fmi2StatusRaw;
pub type fmi2InstantiateTYPE = unsafe extern "C" fn(
    fmi2String,
    fmi2Type,
    fmi2String,
    fmi2String,
    *const fmi2CallbackFunctions,
    fmi2Boolean,
    fmi2Boolean,
) -> fmi2Component;
pub type fmi2FreeInstanceTYPE = unsafe extern "C" fn(fmi2Component);
pub type fmi2SetupExperimentTYPE =
    unsafe extern "C" fn(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> fmi2StatusRaw;
pub type fmi2EnterInitializationModeTYPE = unsafe extern "C" fn(fmi2Component) -> fmi2StatusRaw;
pub type fmi2ExitInitializationModeTYPE = unsafe extern "C" fn(fmi2Component) -> fmi2StatusRaw;
pub type fmi2TerminateTYPE = unsafe extern "C" fn(fmi2Component) -> fmi2StatusRaw;
pub type fmi2ResetTYPE = unsafe extern "C" fn(fmi2Component) -> fmi2StatusRaw;
pub type fmi2GetRealTYPE =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Real) -> fmi2StatusRaw;
pub type fmi2GetIntegerTYPE =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Integer) -> fmi2StatusRaw;
pub type fmi2GetBooleanTYPE =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Boolean) -> fmi2StatusRaw;
pub type fmi2GetStringTYPE =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2String) -> fmi2StatusRaw;
pub type fmi2SetRealTYPE =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Real) -> fmi2StatusRaw;
pub type fmi2SetIntegerTYPE =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer) -> fmi2StatusRaw;
pub type fmi2SetBooleanTYPE =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Boolean) -> fmi2StatusRaw;
pub type fmi2SetStringTYPE =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2String) -> fmi2StatusRaw;
pub type fmi2GetFMUstateTYPE = unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2StatusRaw;
pub type fmi2SetFMUstateTYPE = unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2StatusRaw;
pub type fmi2FreeFMUstateTYPE = unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2StatusRaw;
pub type fmi2SerializedFMUstateSizeTYPE =
    unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2StatusRaw;
pub type fmi2SerializeFMUstateTYPE =
    unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2StatusRaw;
pub type fmi2DeSerializeFMUstateTYPE =
    unsafe extern "C" fn(fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate) -> fmi2StatusRaw;
pub type fmi2DoStepTYPE = unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2StatusRaw;
pub type fmi2CancelStepTYPE = unsafe extern "C" fn(fmi2Component) -> fmi2StatusRaw;
pub type fmi2GetStatusTYPE = unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2StatusRaw) -> fmi2StatusRaw;
pub type fmi2GetRealStatusTYPE = unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Real) -> fmi2StatusRaw;
pub type fmi2GetIntegerStatusTYPE =
    unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Integer) -> fmi2StatusRaw;
pub type fmi2GetBooleanStatusTYPE =
    unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Boolean) -> fmi2StatusRaw;
pub type fmi2GetStringStatusTYPE =
    unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2String) -> fmi2StatusRaw;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn status_round_trips_through_its_raw_value_and_rejects_others() {
        for s in 0..6 {
            assert_eq!(fmi2Status::from_raw(s).map(|x| x as c_int), Some(s));
        }
        assert_eq!(fmi2Status::from_raw(6), None);
        assert_eq!(fmi2Status::from_raw(-1), None);
        assert_eq!(fmi2Status::fmi2Discard.name(), "fmi2Discard");
    }

    #[test]
    fn callback_struct_has_the_c_layout() {
        // Five pointers, no padding (fmi2FunctionTypes.h).
        assert_eq!(std::mem::size_of::<fmi2CallbackFunctions>(), 5 * std::mem::size_of::<*const c_void>());
    }
}
