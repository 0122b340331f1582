//! Logging: the FMI log categories, the importer's callback (or a vector in Rust tests) and the
//! model-side adapter.

use crate::ffi::fmi2Status::{self, *};
use crate::ffi::{fmi2CallbackLogger, fmi2ComponentEnvironment};
use crate::model::Log;
use std::ffi::CString;

/// Log categories, in the order of `model_description::standard_log_categories`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Error = 0,
    Warning = 1,
    Calls = 2,
    Events = 3,
}

pub const CATEGORY_NAMES: [&str; 4] = ["logStatusError", "logStatusWarning", "logCalls", "logEvents"];

/// The importer's logger.
#[derive(Clone, Copy)]
pub struct Callbacks {
    pub logger: fmi2CallbackLogger,
    pub env: fmi2ComponentEnvironment,
}

// The callbacks are plain C function pointers and an opaque environment pointer that the
// importer hands us; FMI 2.0 lets an instance be used from any thread (one call at a time).
unsafe impl Send for Callbacks {}

/// The FMI 3.0 importer's logger.
#[derive(Clone, Copy)]
pub struct Callbacks3 {
    pub logger: fmi3_abi::fmi3LogMessageCallback,
    pub env: fmi3_abi::fmi3InstanceEnvironment,
}

// As `Callbacks`: a C function pointer and the importer's opaque environment.
unsafe impl Send for Callbacks3 {}

/// Where log messages go: the importer's callback (FMI 2.0 or 3.0), or (in Rust tests) a vector.
pub enum Sink {
    Callback(Callbacks),
    Callback3(Callbacks3),
    Memory(Vec<(fmi2Status, String, String)>),
}

/// The FMI 3.0 status of an FMI 2.0 one (same values; `fmi2Pending` is never logged).
pub fn status3(s: fmi2Status) -> fmi3_abi::fmi3Status {
    use fmi3_abi::fmi3Status::*;
    match s {
        fmi2OK => fmi3OK,
        fmi2Warning => fmi3Warning,
        fmi2Discard => fmi3Discard,
        fmi2Error | fmi2Pending => fmi3Error,
        fmi2Fatal => fmi3Fatal,
    }
}

/// Logging state of an instance.
pub struct Logger {
    pub instance_name: CString,
    pub sink: Sink,
    /// Enabled categories. Errors and warnings are on from instantiation; debug categories follow
    /// `loggingOn` and `fmi2SetDebugLogging`.
    pub enabled: [bool; 4],
}

impl Logger {
    pub fn log(&mut self, category: Category, status: fmi2Status, msg: &str) {
        if !self.enabled[category as usize] {
            return;
        }
        let cat = CATEGORY_NAMES[category as usize];
        match &mut self.sink {
            Sink::Memory(v) => v.push((status, cat.to_string(), msg.to_string())),
            Sink::Callback3(cb) => {
                let Some(f) = cb.logger else { return };
                // FMI 3.0's logger takes the formatted message (no printf conversion)
                let c_msg = CString::new(msg.replace('\0', " ")).unwrap_or_default();
                let c_cat = CString::new(cat).unwrap_or_default();
                // SAFETY: the importer promised a valid logger for the lifetime of the instance.
                unsafe {
                    f(cb.env, status3(status), c_cat.as_ptr(), c_msg.as_ptr());
                }
            }
            Sink::Callback(cb) => {
                let Some(f) = cb.logger else { return };
                // The message is passed as the format string: '%' would be read as a
                // conversion by printf-style loggers, so it is spelled out.
                let text = msg.replace('%', " percent").replace('\0', " ");
                let c_msg = CString::new(text).unwrap_or_default();
                let c_cat = CString::new(cat).unwrap_or_default();
                // SAFETY: the importer promised a valid logger for the lifetime of the instance.
                unsafe {
                    f(cb.env, self.instance_name.as_ptr(), status, c_cat.as_ptr(), c_msg.as_ptr());
                }
            }
        }
    }
}

/// Model-side logging adapter.
pub(crate) struct ModelLog<'a>(pub(crate) &'a mut Logger);
impl Log for ModelLog<'_> {
    fn event(&mut self, msg: &str) {
        self.0.log(Category::Events, fmi2OK, msg);
    }
    fn warning(&mut self, msg: &str) {
        self.0.log(Category::Warning, fmi2Warning, msg);
    }
}
