//! The FMI 2.0 co-simulation C API, generic over the model. [`export_fmu!`](crate::export_fmu)
//! instantiates these functions under their `fmi2…` names. Every entry point checks its pointers,
//! and catches panics so that none crosses the C boundary (a caught panic returns `fmi2Fatal`).

use crate::ffi::*;
use crate::instance::*;
use crate::model::{Field, FmuModel};
use model_description::VarType;
use std::ffi::{CStr, CString};
use std::os::raw::{c_char, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};

type Inst<M> = Instance<M>;

pub fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}

/// Runs `f` on the instance behind `c`, catching panics.
///
/// # Safety
/// `c` must be null or a pointer returned by [`instantiate`] for the same `M` and not yet freed.
unsafe fn with<M: FmuModel>(c: fmi2Component, fname: &str, f: impl FnOnce(&mut Inst<M>) -> fmi2Status) -> fmi2Status {
    unsafe {
        if c.is_null() {
            return fmi2Status::fmi2Error;
        }
        let inst = &mut *(c as *mut Inst<M>);
        if inst.state() == FsmState::Fatal {
            // Nothing but fmi2FreeInstance is allowed after a fatal error.
            return fmi2Status::fmi2Error;
        }
        match catch_unwind(AssertUnwindSafe(|| f(&mut *inst))) {
            Ok(s) => s,
            Err(p) => {
                let msg = format!("{fname}: internal error (panic): {}", panic_message(&*p));
                // Logging itself could panic only on a broken logger; guard it too.
                let _ = catch_unwind(AssertUnwindSafe(|| inst.fatal(&msg)));
                fmi2Status::fmi2Fatal
            }
        }
    }
}

pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    unsafe {
        if n == 0 {
            Some(&[])
        } else if p.is_null() {
            None
        } else {
            Some(std::slice::from_raw_parts(p, n))
        }
    }
}

pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    unsafe {
        if n == 0 {
            Some(&mut [])
        } else if p.is_null() {
            None
        } else {
            Some(std::slice::from_raw_parts_mut(p, n))
        }
    }
}

pub(crate) unsafe fn cstr(p: fmi2String) -> Option<String> {
    unsafe {
        if p.is_null() {
            None
        } else {
            Some(CStr::from_ptr(p).to_string_lossy().into_owned())
        }
    }
}

pub fn get_types_platform() -> fmi2String {
    c"default".as_ptr()
}

pub fn get_version() -> fmi2String {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`.
///
/// # Safety
/// Pointer arguments must be null or valid C strings / a valid callback struct.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: FmuModel>(
    table: &'static Table<M>,
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    _resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    unsafe {
        let r = catch_unwind(AssertUnwindSafe(|| {
            let callbacks = if functions.is_null() {
                Callbacks { logger: None, env: std::ptr::null_mut() }
            } else {
                let f = &*functions;
                Callbacks { logger: f.logger, env: f.component_environment }
            };
            let name = cstr(instance_name);
            let mut inst = Inst::<M>::new(
                table,
                name.as_deref().unwrap_or("?"),
                Sink::Callback(callbacks),
                logging_on != FMI2_FALSE,
            );
            let Some(name) = name else {
                inst.error("fmi2Instantiate: instanceName is NULL");
                return std::ptr::null_mut();
            };
            if name.is_empty() {
                inst.error("fmi2Instantiate: instanceName is empty");
                return std::ptr::null_mut();
            }
            if fmu_type != FMI2_CO_SIMULATION {
                inst.error(&format!(
                "fmi2Instantiate: fmuType = {fmu_type} requested, but {} supports co-simulation (fmi2CoSimulation = 1) only",
                M::MODEL_IDENTIFIER
            ));
                return std::ptr::null_mut();
            }
            match cstr(guid) {
                Some(g) if g == table.guid => {}
                other => {
                    inst.error(&format!(
                        "fmi2Instantiate: GUID {:?} does not match this FMU's {}",
                        other.unwrap_or_default(),
                        table.guid
                    ));
                    return std::ptr::null_mut();
                }
            }
            inst.trace(|| format!("fmi2Instantiate(\"{name}\")"));
            Box::into_raw(Box::new(inst)) as fmi2Component
        }));
        r.unwrap_or(std::ptr::null_mut())
    }
}

/// # Safety
/// `c` must be null or an instance of `M` not yet freed; it is invalid afterwards.
pub unsafe fn free_instance<M: FmuModel>(c: fmi2Component) {
    unsafe {
        if c.is_null() {
            return;
        }
        let _ = catch_unwind(AssertUnwindSafe(|| {
            let inst = Box::from_raw(c as *mut Inst<M>);
            drop(inst);
        }));
    }
}

/// # Safety
/// See the private `with`; `categories` must hold `n` valid C strings.
pub unsafe fn set_debug_logging<M: FmuModel>(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2SetDebugLogging", |i| {
            let Some(cats) = slice(categories, n) else {
                return i.error("fmi2SetDebugLogging: categories is NULL but nCategories > 0");
            };
            let mut names = Vec::with_capacity(n);
            for &p in cats {
                match cstr(p) {
                    Some(s) => names.push(s),
                    None => return i.error("fmi2SetDebugLogging: a category name is NULL"),
                }
            }
            i.set_debug_logging(on != FMI2_FALSE, &names)
        })
    }
}

/// # Safety
/// See the private `with`.
pub unsafe fn setup_experiment<M: FmuModel>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: f64,
    start: f64,
    stop_defined: fmi2Boolean,
    stop: f64,
) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2SetupExperiment", |i| {
            i.trace(|| format!("fmi2SetupExperiment(start = {start}, stop = {stop}, stopDefined = {stop_defined})"));
            i.setup_experiment(
                (tolerance_defined != FMI2_FALSE).then_some(tolerance),
                start,
                (stop_defined != FMI2_FALSE).then_some(stop),
            )
        })
    }
}

/// # Safety
/// See the private `with`.
pub unsafe fn enter_initialization_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    unsafe { with::<M>(c, "fmi2EnterInitializationMode", |i| i.enter_initialization_mode()) }
}
/// # Safety
/// See the private `with`.
pub unsafe fn exit_initialization_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    unsafe { with::<M>(c, "fmi2ExitInitializationMode", |i| i.exit_initialization_mode()) }
}
/// # Safety
/// See the private `with`.
pub unsafe fn terminate<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    unsafe { with::<M>(c, "fmi2Terminate", |i| i.terminate()) }
}
/// # Safety
/// See the private `with`.
pub unsafe fn reset<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    unsafe { with::<M>(c, "fmi2Reset", |i| i.reset()) }
}

/// # Safety
/// See the private `with`; arrays must hold `n` elements.
pub unsafe fn get_real<M: FmuModel>(c: fmi2Component, vr: *const u32, n: usize, v: *mut f64) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2GetReal", |i| match (slice(vr, n), slice_mut(v, n)) {
            (Some(vr), Some(v)) => {
                let s = i.get(vr, VarType::Real, "fmi2GetReal", read_real, v);
                // Never hand out NaN or infinities as valid values (a failed initialization or
                // evaluation can leave them in an instance in the Error state).
                if s == fmi2Status::fmi2OK {
                    if let Some(k) = v.iter().position(|x| !x.is_finite()) {
                        let name = i.table.vars[vr[k] as usize].meta.name.clone();
                        let st = i.state();
                        return i.error(&format!("fmi2GetReal: `{name}` = {} has no valid value (state {st:?})", v[k]));
                    }
                }
                s
            }
            _ => i.error("fmi2GetReal: NULL array with nvr > 0"),
        })
    }
}
/// # Safety
/// See the private `with`; arrays must hold `n` elements.
pub unsafe fn get_integer<M: FmuModel>(c: fmi2Component, vr: *const u32, n: usize, v: *mut i32) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2GetInteger", |i| match (slice(vr, n), slice_mut(v, n)) {
            (Some(vr), Some(v)) => i.get(vr, VarType::Integer, "fmi2GetInteger", read_integer, v),
            _ => i.error("fmi2GetInteger: NULL array with nvr > 0"),
        })
    }
}
/// # Safety
/// See the private `with`; arrays must hold `n` elements.
pub unsafe fn get_boolean<M: FmuModel>(c: fmi2Component, vr: *const u32, n: usize, v: *mut fmi2Boolean) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2GetBoolean", |i| match (slice(vr, n), slice_mut(v, n)) {
            (Some(vr), Some(v)) => i.get(
                vr,
                VarType::Boolean,
                "fmi2GetBoolean",
                |f, m| if read_boolean(f, m) { FMI2_TRUE } else { FMI2_FALSE },
                v,
            ),
            _ => i.error("fmi2GetBoolean: NULL array with nvr > 0"),
        })
    }
}
/// # Safety
/// See the private `with`; arrays must hold `n` elements. Returned strings live until the next call.
pub unsafe fn get_string<M: FmuModel>(c: fmi2Component, vr: *const u32, n: usize, v: *mut fmi2String) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2GetString", |i| match (slice(vr, n), slice_mut(v, n)) {
            (Some(vr), Some(v)) => {
                let mut tmp: Vec<String> = vec![String::new(); n];
                let s = i.get(
                    vr,
                    VarType::String,
                    "fmi2GetString",
                    |f, m| match f {
                        Field::String(g) => g(m).clone(),
                        _ => String::new(),
                    },
                    &mut tmp,
                );
                if s == fmi2Status::fmi2OK {
                    i.string_buffer =
                        tmp.into_iter().map(|t| CString::new(t.replace('\0', " ")).unwrap_or_default()).collect();
                    for (k, cs) in i.string_buffer.iter().enumerate() {
                        v[k] = cs.as_ptr();
                    }
                }
                s
            }
            _ => i.error("fmi2GetString: NULL array with nvr > 0"),
        })
    }
}

/// # Safety
/// See the private `with`; arrays must hold `n` elements.
pub unsafe fn set_real<M: FmuModel>(c: fmi2Component, vr: *const u32, n: usize, v: *const f64) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2SetReal", |i| match (slice(vr, n), slice(v, n)) {
            (Some(vr), Some(v)) => {
                i.trace(|| format!("fmi2SetReal(vr = {vr:?}, values = {v:?})"));
                i.set(vr, v, VarType::Real, "fmi2SetReal", validate_real, write_real)
            }
            _ => i.error("fmi2SetReal: NULL array with nvr > 0"),
        })
    }
}
/// # Safety
/// See the private `with`; arrays must hold `n` elements.
pub unsafe fn set_integer<M: FmuModel>(c: fmi2Component, vr: *const u32, n: usize, v: *const i32) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2SetInteger", |i| match (slice(vr, n), slice(v, n)) {
            (Some(vr), Some(v)) => i.set(vr, v, VarType::Integer, "fmi2SetInteger", validate_integer, write_integer),
            _ => i.error("fmi2SetInteger: NULL array with nvr > 0"),
        })
    }
}
/// # Safety
/// See the private `with`; arrays must hold `n` elements.
pub unsafe fn set_boolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const u32,
    n: usize,
    v: *const fmi2Boolean,
) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2SetBoolean", |i| match (slice(vr, n), slice(v, n)) {
            (Some(vr), Some(v)) => i.set(
                vr,
                v,
                VarType::Boolean,
                "fmi2SetBoolean",
                |_, x| {
                    if x == FMI2_TRUE || x == FMI2_FALSE {
                        Ok(())
                    } else {
                        Err("not fmi2True (1) or fmi2False (0)".into())
                    }
                },
                |f, m, x| write_boolean(f, m, x != FMI2_FALSE),
            ),
            _ => i.error("fmi2SetBoolean: NULL array with nvr > 0"),
        })
    }
}
/// # Safety
/// See the private `with`; arrays must hold `n` elements.
pub unsafe fn set_string<M: FmuModel>(c: fmi2Component, vr: *const u32, n: usize, v: *const fmi2String) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2SetString", |i| match (slice(vr, n), slice(v, n)) {
            (Some(vr), Some(v)) => {
                if v.iter().any(|p| p.is_null()) {
                    return i.error("fmi2SetString: a string value is NULL");
                }
                let idx: Vec<usize> = (0..n).collect();
                i.set(
                    vr,
                    &idx,
                    VarType::String,
                    "fmi2SetString",
                    |_, _| Ok(()),
                    |f, m, k| {
                        if let Field::String(g) = f {
                            *g(m) = cstr(v[k]).unwrap_or_default();
                        }
                    },
                )
            }
            _ => i.error("fmi2SetString: NULL array with nvr > 0"),
        })
    }
}

/// # Safety
/// See the private `with`; `state` must be valid to write, and `*state` null or a state of this model.
pub unsafe fn get_fmu_state<M: FmuModel>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    unsafe { with::<M>(c, "fmi2GetFMUstate", |i| snapshot::get_state(i, "fmi2GetFMUstate", state)) }
}
/// # Safety
/// See the private `with`; `state` must be a state of this model.
pub unsafe fn set_fmu_state<M: FmuModel>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    unsafe { with::<M>(c, "fmi2SetFMUstate", |i| snapshot::set_state(i, "fmi2SetFMUstate", state)) }
}
/// # Safety
/// See the private `with`; `*state` must be null or a state of this model; it is invalid afterwards.
pub unsafe fn free_fmu_state<M: FmuModel>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    unsafe { with::<M>(c, "fmi2FreeFMUstate", |i| snapshot::free_state(i, "fmi2FreeFMUstate", state)) }
}
/// # Safety
/// See the private `with`; `state` a state of this model, `size` writable.
pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2SerializedFMUstateSize", |i| {
            snapshot::serialized_size(i, "fmi2SerializedFMUstateSize", state, size)
        })
    }
}
/// # Safety
/// See the private `with`; `bytes` must hold `size` bytes.
pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2SerializeFMUstate", |i| {
            snapshot::serialize_state(i, "fmi2SerializeFMUstate", state, bytes as *mut u8, size)
        })
    }
}
/// # Safety
/// See the private `with`; `bytes` must hold `size` bytes, `state` writable.
pub unsafe fn deserialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2DeSerializeFMUstate", |i| {
            snapshot::deserialize_state(i, "fmi2DeSerializeFMUstate", bytes as *const u8, size, state)
        })
    }
}

/// # Safety
/// See the private `with`.
pub unsafe fn get_directional_derivative<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2GetDirectionalDerivative", |i| {
            i.unsupported(
                Call::GetDirectionalDerivative,
                "fmi2GetDirectionalDerivative",
                "providesDirectionalDerivative = false",
            )
        })
    }
}
/// # Safety
/// See the private `with`.
pub unsafe fn set_real_input_derivatives<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2SetRealInputDerivatives", |i| {
            i.unsupported(Call::SetRealInputDerivatives, "fmi2SetRealInputDerivatives", "canInterpolateInputs = false")
        })
    }
}
/// # Safety
/// See the private `with`.
pub unsafe fn get_real_output_derivatives<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2GetRealOutputDerivatives", |i| {
            i.unsupported(
                Call::GetRealOutputDerivatives,
                "fmi2GetRealOutputDerivatives",
                "maxOutputDerivativeOrder = 0",
            )
        })
    }
}

/// # Safety
/// See the private `with`.
pub unsafe fn do_step<M: FmuModel>(c: fmi2Component, t: f64, h: f64, _no_prior: fmi2Boolean) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2DoStep", |i| {
            i.trace(|| format!("fmi2DoStep(t = {t}, h = {h})"));
            i.do_step(t, h)
        })
    }
}
/// # Safety
/// See the private `with`.
pub unsafe fn cancel_step<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2CancelStep", |i| {
            let st = i.state();
            i.error(&format!(
                "fmi2CancelStep: no asynchronous step is in progress (state {st:?}); steps are synchronous"
            ))
        })
    }
}

/// # Safety
/// See the private `with`; `out` writable.
pub unsafe fn get_status<M: FmuModel>(c: fmi2Component, kind: fmi2StatusKind, out: *mut fmi2Status) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2GetStatus", |i| {
            if let Err(s) = i.check(Call::GetStatus, "fmi2GetStatus") {
                return s;
            }
            if out.is_null() {
                return i.error("fmi2GetStatus: value pointer is NULL");
            }
            if kind == FMI2_DO_STEP_STATUS {
                *out = if i.state() == FsmState::StepComplete { fmi2Status::fmi2OK } else { fmi2Status::fmi2Discard };
                fmi2Status::fmi2OK
            } else {
                i.error(&format!("fmi2GetStatus: status kind {kind} is not an fmi2Status kind"))
            }
        })
    }
}
/// # Safety
/// See the private `with`; `out` writable.
pub unsafe fn get_real_status<M: FmuModel>(c: fmi2Component, kind: fmi2StatusKind, out: *mut f64) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2GetRealStatus", |i| {
            if let Err(s) = i.check(Call::GetStatus, "fmi2GetRealStatus") {
                return s;
            }
            if out.is_null() {
                return i.error("fmi2GetRealStatus: value pointer is NULL");
            }
            if kind == FMI2_LAST_SUCCESSFUL_TIME {
                *out = i.snap.last_successful_time;
                fmi2Status::fmi2OK
            } else {
                i.error(&format!("fmi2GetRealStatus: status kind {kind} is not a Real status kind"))
            }
        })
    }
}
/// # Safety
/// See the private `with`.
pub unsafe fn get_integer_status<M: FmuModel>(c: fmi2Component, kind: fmi2StatusKind, _out: *mut i32) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2GetIntegerStatus", |i| {
            if let Err(s) = i.check(Call::GetStatus, "fmi2GetIntegerStatus") {
                return s;
            }
            i.error(&format!("fmi2GetIntegerStatus: FMI 2.0 defines no Integer status (kind {kind})"))
        })
    }
}
/// # Safety
/// See the private `with`; `out` writable.
pub unsafe fn get_boolean_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    out: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2GetBooleanStatus", |i| {
            if let Err(s) = i.check(Call::GetStatus, "fmi2GetBooleanStatus") {
                return s;
            }
            if out.is_null() {
                return i.error("fmi2GetBooleanStatus: value pointer is NULL");
            }
            if kind == FMI2_TERMINATED {
                // True after a step the model could not complete because it cannot go further.
                *out = if i.snap.terminated { FMI2_TRUE } else { FMI2_FALSE };
                fmi2Status::fmi2OK
            } else {
                i.error(&format!("fmi2GetBooleanStatus: status kind {kind} is not a Boolean status kind"))
            }
        })
    }
}
/// # Safety
/// See the private `with`; `out` writable.
pub unsafe fn get_string_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    out: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2GetStringStatus", |i| {
            if let Err(s) = i.check(Call::GetStatus, "fmi2GetStringStatus") {
                return s;
            }
            if out.is_null() {
                return i.error("fmi2GetStringStatus: value pointer is NULL");
            }
            if kind == FMI2_PENDING_STATUS {
                *out = c"no asynchronous step".as_ptr();
                fmi2Status::fmi2Discard
            } else {
                i.error(&format!("fmi2GetStringStatus: status kind {kind} is not a String status kind"))
            }
        })
    }
}

/// Reports a model whose declaration is invalid (the variable table could not be built) through
/// the importer's logger, since no instance exists to log through.
///
/// # Safety
/// `functions` must be null or a valid callback struct; `name` null or a C string.
pub unsafe fn report_invalid_declaration(
    identifier: &str,
    name: fmi2String,
    functions: *const fmi2CallbackFunctions,
    why: &str,
) {
    unsafe {
        if functions.is_null() {
            return;
        }
        let f = &*functions;
        let Some(logger) = f.logger else { return };
        let msg = CString::new(
            format!("fmi2Instantiate: the model declaration of {identifier} is invalid: {why}")
                .replace('%', " percent"),
        )
        .unwrap_or_default();
        let fallback = CString::new(identifier).unwrap_or_default();
        let name = if name.is_null() { fallback.as_ptr() } else { name };
        logger(f.component_environment, name, fmi2Status::fmi2Fatal, c"logStatusError".as_ptr(), msg.as_ptr());
    }
}

/// A C string argument as text (`None` for NULL), for the code [`export_fmu!`](crate::export_fmu) generates.
///
/// # Safety
/// `p` must be null or a valid C string.
pub unsafe fn cstr_lossy(p: fmi2String) -> Option<String> {
    unsafe { cstr(p) }
}

/// Reports through the importer's logger that `fmi2Instantiate` failed before an instance
/// existed (the model's [`FmuModel::prepare`] refused), with `why`.
///
/// # Safety
/// As [`report_invalid_declaration`].
pub unsafe fn report_instantiation_error(
    identifier: &str,
    name: fmi2String,
    functions: *const fmi2CallbackFunctions,
    why: &str,
) {
    unsafe {
        if functions.is_null() {
            return;
        }
        let f = &*functions;
        let Some(logger) = f.logger else { return };
        let msg =
            CString::new(format!("fmi2Instantiate: {identifier}: {why}").replace('%', " percent")).unwrap_or_default();
        let fallback = CString::new(identifier).unwrap_or_default();
        let name = if name.is_null() { fallback.as_ptr() } else { name };
        logger(f.component_environment, name, fmi2Status::fmi2Error, c"logStatusError".as_ptr(), msg.as_ptr());
    }
}

/// Not part of FMI: returns the model description, so that packaging writes exactly what the
/// binary declares.
pub fn model_description_xml<M: FmuModel>(table: &'static Table<M>) -> *const c_char {
    table.xml_c.as_ptr()
}

#[doc(hidden)]
pub fn _unused(_: *mut c_void) {}
