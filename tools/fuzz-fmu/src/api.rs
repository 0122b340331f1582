//! The FMI 2.0 functions the fuzzer calls: the importer's unchecked layer
//! (`fmi_import::raw`), with the fuzzer's own callback declarations (statuses as plain C ints,
//! so that an out-of-range status from an FMU is seen as such rather than as an invalid enum).

use std::os::raw::{c_char, c_int, c_uint, c_void};

pub use fmi_import::raw::{Functions as Api, Library};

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

/// `fmi2CallbackFunctions` with the logger's status as a C int (same layout).
#[repr(C)]
pub struct Callbacks {
    pub logger: Option<Logger>,
    pub allocate: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    pub env: *mut c_void,
}
