//! The FMI 3.0 co-simulation C API over the same instance as the FMI 2.0 one ([`crate::api`]):
//! one model, one state machine, one set of checks, two standards. [`export_fmu!`](crate::export_fmu)
//! instantiates these functions under their `fmi3…` names beside the `fmi2…` ones, so one shared
//! library serves the FMI 2.0 and the FMI 3.0 archive.
//!
//! Mapping: `fmi3EnterInitializationMode` = FMI 2.0's setup + enter; the FMU has no event mode,
//! clocks, configuration mode or derivatives (the description says so), and those functions
//! answer fmi3Error naming why; `fmi3DoStep` reports `terminateSimulation` from the model and
//! `lastSuccessfulTime`; the independent variable `time` reads the instance's time.

use crate::api::{cstr, slice, slice_mut};
use crate::ffi::fmi2Status;
use crate::instance::*;
use crate::model::{Field, FmuModel};
use fmi3_abi::*;
use model_description::{VarType, TIME_VALUE_REFERENCE};
use std::ffi::CString;
use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

type Inst<M> = Instance<M>;

fn raw(s: fmi2Status) -> fmi3StatusRaw {
    status3(s) as fmi3StatusRaw
}

/// Runs `f` on the instance behind `c`, catching panics (a caught panic is fmi3Fatal).
///
/// # Safety
/// `c` must be null or a pointer returned by [`instantiate_co_simulation`] for the same `M` and
/// not yet freed.
unsafe fn with<M: FmuModel>(c: fmi3Instance, fname: &str, f: impl FnOnce(&mut Inst<M>) -> fmi2Status) -> fmi3StatusRaw {
    unsafe {
        if c.is_null() {
            return fmi3Status::fmi3Error as fmi3StatusRaw;
        }
        let inst = &mut *(c as *mut Inst<M>);
        if inst.state() == FsmState::Fatal {
            return fmi3Status::fmi3Error as fmi3StatusRaw;
        }
        match catch_unwind(AssertUnwindSafe(|| f(&mut *inst))) {
            Ok(s) => raw(s),
            Err(p) => {
                let msg = format!("{fname}: internal error (panic): {}", crate::api::panic_message(&*p));
                let _ = catch_unwind(AssertUnwindSafe(|| inst.fatal(&msg)));
                fmi3Status::fmi3Fatal as fmi3StatusRaw
            }
        }
    }
}

pub fn get_version() -> *const c_char {
    c"3.0".as_ptr()
}

/// `fmi3InstantiateCoSimulation`: checks the name and the instantiation token; event mode and
/// early return are refused (the description declares neither).
///
/// # Safety
/// Pointer arguments must be null or valid C strings; `log_message` a valid callback or null.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: FmuModel>(
    table: &'static Table<M>,
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3BooleanRaw,
    logging_on: fmi3BooleanRaw,
    event_mode_used: fmi3BooleanRaw,
    early_return_allowed: fmi3BooleanRaw,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    unsafe {
        let r = catch_unwind(AssertUnwindSafe(|| {
            let name = cstr(instance_name);
            let mut inst = Inst::<M>::new(
                table,
                name.as_deref().unwrap_or("?"),
                Sink::Callback3(Callbacks3 { logger: log_message, env }),
                logging_on != 0,
            );
            let refuse = |inst: &mut Inst<M>, why: String| {
                inst.error(&format!("fmi3InstantiateCoSimulation: {why}"));
                std::ptr::null_mut()
            };
            match &name {
                None => return refuse(&mut inst, "instanceName is NULL".into()),
                Some(n) if n.is_empty() => return refuse(&mut inst, "instanceName is empty".into()),
                _ => {}
            }
            match cstr(instantiation_token) {
                Some(t) if t == table.token3 => {}
                other => {
                    return refuse(
                        &mut inst,
                        format!(
                            "instantiationToken {:?} does not match this FMU's {}",
                            other.unwrap_or_default(),
                            table.token3
                        ),
                    )
                }
            }
            if event_mode_used != 0 {
                return refuse(
                    &mut inst,
                    "eventModeUsed = true, but the FMU has no event mode (hasEventMode = false)".into(),
                );
            }
            if early_return_allowed != 0 {
                inst.trace(|| "earlyReturnAllowed = true: the FMU never returns early".into());
            }
            inst.trace(|| format!("fmi3InstantiateCoSimulation(\"{}\")", name.as_deref().unwrap_or_default()));
            Box::into_raw(Box::new(inst)) as fmi3Instance
        }));
        r.unwrap_or(std::ptr::null_mut())
    }
}

/// `fmi3InstantiateModelExchange` / `fmi3InstantiateScheduledExecution`: not offered.
pub fn instantiate_other(kind: &str) -> fmi3Instance {
    let _ = kind;
    std::ptr::null_mut()
}

/// # Safety
/// `c` must be null or an instance of `M` not yet freed; it is invalid afterwards.
pub unsafe fn free_instance<M: FmuModel>(c: fmi3Instance) {
    unsafe { crate::api::free_instance::<M>(c) }
}

/// # Safety
/// See the private `with`; `categories` must hold `n` valid C strings.
pub unsafe fn set_debug_logging<M: FmuModel>(
    c: fmi3Instance,
    on: fmi3BooleanRaw,
    n: usize,
    categories: *const fmi3String,
) -> fmi3StatusRaw {
    unsafe {
        with::<M>(c, "fmi3SetDebugLogging", |i| {
            let Some(cats) = slice(categories, n) else {
                return i.error("fmi3SetDebugLogging: categories is NULL but nCategories > 0");
            };
            let mut names = Vec::with_capacity(n);
            for &p in cats {
                match cstr(p) {
                    Some(s) => names.push(s),
                    None => return i.error("fmi3SetDebugLogging: a category name is NULL"),
                }
            }
            i.set_debug_logging(on != 0, &names)
        })
    }
}

/// # Safety
/// See the private `with`.
pub unsafe fn enter_initialization_mode<M: FmuModel>(
    c: fmi3Instance,
    tolerance_defined: fmi3BooleanRaw,
    tolerance: f64,
    start: f64,
    stop_defined: fmi3BooleanRaw,
    stop: f64,
) -> fmi3StatusRaw {
    unsafe {
        with::<M>(c, "fmi3EnterInitializationMode", |i| {
            i.trace(|| {
                format!("fmi3EnterInitializationMode(start = {start}, stop = {stop}, stopDefined = {stop_defined})")
            });
            let s = i.setup_experiment(
                (tolerance_defined != 0).then_some(tolerance),
                start,
                (stop_defined != 0).then_some(stop),
            );
            if s != fmi2Status::fmi2OK {
                return s;
            }
            i.enter_initialization_mode()
        })
    }
}

/// `fmi3ExitInitializationMode` (into step mode: no event mode), `fmi3Terminate`, `fmi3Reset`.
///
/// # Safety
/// See the private `with`.
pub unsafe fn exit_initialization_mode<M: FmuModel>(c: fmi3Instance) -> fmi3StatusRaw {
    unsafe { with::<M>(c, "fmi3ExitInitializationMode", |i| i.exit_initialization_mode()) }
}
/// # Safety
/// See the private `with`.
pub unsafe fn terminate<M: FmuModel>(c: fmi3Instance) -> fmi3StatusRaw {
    unsafe { with::<M>(c, "fmi3Terminate", |i| i.terminate()) }
}
/// # Safety
/// See the private `with`.
pub unsafe fn reset<M: FmuModel>(c: fmi3Instance) -> fmi3StatusRaw {
    unsafe { with::<M>(c, "fmi3Reset", |i| i.reset()) }
}

/// A function the FMU exports but does not offer, with the description's reason.
///
/// # Safety
/// See the private `with`.
pub unsafe fn unsupported<M: FmuModel>(c: fmi3Instance, fname: &str, why: &str) -> fmi3StatusRaw {
    unsafe { with::<M>(c, fname, |i| i.error(&format!("{fname}: not supported ({why})"))) }
}

fn scalar_counts(fname: &str, nvr: usize, nv: usize) -> Result<(), String> {
    if nvr == nv {
        Ok(())
    } else {
        Err(format!("{fname}: {nvr} value references but nValues = {nv} (every variable is a scalar)"))
    }
}

/// # Safety
/// See the private `with`; the arrays must hold `nvr` and `nv` elements.
pub unsafe fn get_float64<M: FmuModel>(
    c: fmi3Instance,
    vr: *const u32,
    nvr: usize,
    v: *mut f64,
    nv: usize,
) -> fmi3StatusRaw {
    unsafe {
        with::<M>(c, "fmi3GetFloat64", |i| {
            if let Err(why) = scalar_counts("fmi3GetFloat64", nvr, nv) {
                return i.error(&why);
            }
            let (Some(vr), Some(v)) = (slice(vr, nvr), slice_mut(v, nv)) else {
                return i.error("fmi3GetFloat64: NULL array with nValueReferences > 0");
            };
            for (k, &r) in vr.iter().enumerate() {
                if r == TIME_VALUE_REFERENCE {
                    v[k] = i.time();
                    continue;
                }
                let s = i.get(std::slice::from_ref(&r), VarType::Real, "fmi3GetFloat64", read_real, &mut v[k..k + 1]);
                if s != fmi2Status::fmi2OK {
                    return s;
                }
                if !v[k].is_finite() {
                    let name = i.table.vars[r as usize].meta.name.clone();
                    let st = i.state();
                    return i.error(&format!("fmi3GetFloat64: `{name}` = {} has no valid value (state {st:?})", v[k]));
                }
            }
            fmi2Status::fmi2OK
        })
    }
}
/// # Safety
/// See the private `with`; the arrays must hold `nvr` and `nv` elements.
pub unsafe fn get_int32<M: FmuModel>(
    c: fmi3Instance,
    vr: *const u32,
    nvr: usize,
    v: *mut i32,
    nv: usize,
) -> fmi3StatusRaw {
    unsafe {
        with::<M>(c, "fmi3GetInt32", |i| {
            if let Err(why) = scalar_counts("fmi3GetInt32", nvr, nv) {
                return i.error(&why);
            }
            match (slice(vr, nvr), slice_mut(v, nv)) {
                (Some(vr), Some(v)) => i.get(vr, VarType::Integer, "fmi3GetInt32", read_integer, v),
                _ => i.error("fmi3GetInt32: NULL array with nValueReferences > 0"),
            }
        })
    }
}
/// # Safety
/// See the private `with`; the arrays must hold `nvr` and `nv` elements.
pub unsafe fn get_boolean<M: FmuModel>(
    c: fmi3Instance,
    vr: *const u32,
    nvr: usize,
    v: *mut u8,
    nv: usize,
) -> fmi3StatusRaw {
    unsafe {
        with::<M>(c, "fmi3GetBoolean", |i| {
            if let Err(why) = scalar_counts("fmi3GetBoolean", nvr, nv) {
                return i.error(&why);
            }
            match (slice(vr, nvr), slice_mut(v, nv)) {
                (Some(vr), Some(v)) => {
                    i.get(vr, VarType::Boolean, "fmi3GetBoolean", |f, m| read_boolean(f, m) as u8, v)
                }
                _ => i.error("fmi3GetBoolean: NULL array with nValueReferences > 0"),
            }
        })
    }
}
/// # Safety
/// See the private `with`; the arrays must hold `nvr` and `nv` elements. The strings live until
/// the next call.
pub unsafe fn get_string<M: FmuModel>(
    c: fmi3Instance,
    vr: *const u32,
    nvr: usize,
    v: *mut fmi3String,
    nv: usize,
) -> fmi3StatusRaw {
    unsafe {
        with::<M>(c, "fmi3GetString", |i| {
            if let Err(why) = scalar_counts("fmi3GetString", nvr, nv) {
                return i.error(&why);
            }
            let (Some(vr), Some(v)) = (slice(vr, nvr), slice_mut(v, nv)) else {
                return i.error("fmi3GetString: NULL array with nValueReferences > 0");
            };
            let mut tmp: Vec<String> = vec![String::new(); nvr];
            let read = |f: &Field<M>, m: &mut M| match f {
                Field::String(g) => g(m).clone(),
                _ => String::new(),
            };
            let s = i.get(vr, VarType::String, "fmi3GetString", read, &mut tmp);
            if s == fmi2Status::fmi2OK {
                i.string_buffer =
                    tmp.into_iter().map(|t| CString::new(t.replace('\0', " ")).unwrap_or_default()).collect();
                for (k, cs) in i.string_buffer.iter().enumerate() {
                    v[k] = cs.as_ptr();
                }
            }
            s
        })
    }
}

/// The setters refuse the independent variable `time` by name.
fn refuse_time<M: FmuModel>(i: &mut Inst<M>, fname: &str, vr: &[u32]) -> Option<fmi2Status> {
    vr.contains(&TIME_VALUE_REFERENCE).then(|| {
        i.error(&format!(
            "{fname}: `time` (value reference {TIME_VALUE_REFERENCE}) is the independent variable and cannot be set"
        ))
    })
}

/// # Safety
/// See the private `with`; the arrays must hold `nvr` and `nv` elements.
pub unsafe fn set_float64<M: FmuModel>(
    c: fmi3Instance,
    vr: *const u32,
    nvr: usize,
    v: *const f64,
    nv: usize,
) -> fmi3StatusRaw {
    unsafe {
        with::<M>(c, "fmi3SetFloat64", |i| {
            if let Err(why) = scalar_counts("fmi3SetFloat64", nvr, nv) {
                return i.error(&why);
            }
            match (slice(vr, nvr), slice(v, nv)) {
                (Some(vr), Some(v)) => {
                    if let Some(s) = refuse_time(i, "fmi3SetFloat64", vr) {
                        return s;
                    }
                    i.trace(|| format!("fmi3SetFloat64(vr = {vr:?}, values = {v:?})"));
                    i.set(vr, v, VarType::Real, "fmi3SetFloat64", validate_real, write_real)
                }
                _ => i.error("fmi3SetFloat64: NULL array with nValueReferences > 0"),
            }
        })
    }
}
/// # Safety
/// See the private `with`; the arrays must hold `nvr` and `nv` elements.
pub unsafe fn set_int32<M: FmuModel>(
    c: fmi3Instance,
    vr: *const u32,
    nvr: usize,
    v: *const i32,
    nv: usize,
) -> fmi3StatusRaw {
    unsafe {
        with::<M>(c, "fmi3SetInt32", |i| {
            if let Err(why) = scalar_counts("fmi3SetInt32", nvr, nv) {
                return i.error(&why);
            }
            match (slice(vr, nvr), slice(v, nv)) {
                (Some(vr), Some(v)) => i.set(vr, v, VarType::Integer, "fmi3SetInt32", validate_integer, write_integer),
                _ => i.error("fmi3SetInt32: NULL array with nValueReferences > 0"),
            }
        })
    }
}
/// # Safety
/// See the private `with`; the arrays must hold `nvr` and `nv` elements (C `bool`s, read as bytes).
pub unsafe fn set_boolean<M: FmuModel>(
    c: fmi3Instance,
    vr: *const u32,
    nvr: usize,
    v: *const u8,
    nv: usize,
) -> fmi3StatusRaw {
    unsafe {
        with::<M>(c, "fmi3SetBoolean", |i| {
            if let Err(why) = scalar_counts("fmi3SetBoolean", nvr, nv) {
                return i.error(&why);
            }
            match (slice(vr, nvr), slice(v, nv)) {
                (Some(vr), Some(v)) => i.set(
                    vr,
                    v,
                    VarType::Boolean,
                    "fmi3SetBoolean",
                    |_, x| if x <= 1 { Ok(()) } else { Err("not a C bool (0 or 1)".into()) },
                    |f, m, x| write_boolean(f, m, x == 1),
                ),
                _ => i.error("fmi3SetBoolean: NULL array with nValueReferences > 0"),
            }
        })
    }
}
/// # Safety
/// See the private `with`; the arrays must hold `nvr` and `nv` elements.
pub unsafe fn set_string<M: FmuModel>(
    c: fmi3Instance,
    vr: *const u32,
    nvr: usize,
    v: *const fmi3String,
    nv: usize,
) -> fmi3StatusRaw {
    unsafe {
        with::<M>(c, "fmi3SetString", |i| {
            if let Err(why) = scalar_counts("fmi3SetString", nvr, nv) {
                return i.error(&why);
            }
            let (Some(vr), Some(v)) = (slice(vr, nvr), slice(v, nv)) else {
                return i.error("fmi3SetString: NULL array with nValueReferences > 0");
            };
            let mut values = Vec::with_capacity(nv);
            for &p in v {
                match cstr(p) {
                    Some(s) => values.push(s),
                    None => return i.error("fmi3SetString: a value is NULL"),
                }
            }
            let idx: Vec<usize> = (0..values.len()).collect();
            i.set(
                vr,
                &idx,
                VarType::String,
                "fmi3SetString",
                |_, _| Ok(()),
                |f, m, k| {
                    if let Field::String(g) = f {
                        *g(m) = values[k].clone();
                    }
                },
            )
        })
    }
}

/// A getter or setter of a type the FMU declares no variable of.
///
/// # Safety
/// See the private `with`.
pub unsafe fn no_variables_of_type<M: FmuModel>(c: fmi3Instance, fname: &str, nvr: usize) -> fmi3StatusRaw {
    unsafe {
        with::<M>(c, fname, |i| {
            if nvr == 0 {
                fmi2Status::fmi2OK
            } else {
                i.error(&format!(
                    "{fname}: the FMU has no variable of this type (Float64, Int32, Boolean, String only)"
                ))
            }
        })
    }
}

/// # Safety
/// See the private `with`; `state` must be valid to write, `*state` null or a state of this model.
pub unsafe fn get_fmu_state<M: FmuModel>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3StatusRaw {
    unsafe { with::<M>(c, "fmi3GetFMUState", |i| snapshot::get_state(i, "fmi3GetFMUState", state)) }
}
/// # Safety
/// See the private `with`; `state` must be a state of this model.
pub unsafe fn set_fmu_state<M: FmuModel>(c: fmi3Instance, state: fmi3FMUState) -> fmi3StatusRaw {
    unsafe { with::<M>(c, "fmi3SetFMUState", |i| snapshot::set_state(i, "fmi3SetFMUState", state)) }
}
/// # Safety
/// See the private `with`; `*state` null or a state of this model; invalid afterwards.
pub unsafe fn free_fmu_state<M: FmuModel>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3StatusRaw {
    unsafe { with::<M>(c, "fmi3FreeFMUState", |i| snapshot::free_state(i, "fmi3FreeFMUState", state)) }
}
/// # Safety
/// See the private `with`; `state` a state of this model, `size` writable.
pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3StatusRaw {
    unsafe {
        with::<M>(c, "fmi3SerializedFMUStateSize", |i| {
            snapshot::serialized_size(i, "fmi3SerializedFMUStateSize", state, size)
        })
    }
}
/// # Safety
/// See the private `with`; `bytes` must hold `size` bytes.
pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut u8,
    size: usize,
) -> fmi3StatusRaw {
    unsafe {
        with::<M>(c, "fmi3SerializeFMUState", |i| {
            snapshot::serialize_state(i, "fmi3SerializeFMUState", state, bytes, size)
        })
    }
}
/// # Safety
/// See the private `with`; `bytes` must hold `size` bytes, `state` writable.
pub unsafe fn deserialize_fmu_state<M: FmuModel>(
    c: fmi3Instance,
    bytes: *const u8,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3StatusRaw {
    unsafe {
        with::<M>(c, "fmi3DeserializeFMUState", |i| {
            snapshot::deserialize_state(i, "fmi3DeserializeFMUState", bytes, size, state)
        })
    }
}

/// `fmi3DoStep`: the FMI 2.0 step, with its results in the out-arguments (no event handling, no
/// early return; `terminateSimulation` when the model asked to end; `lastSuccessfulTime`).
///
/// # Safety
/// See the private `with`; the out-pointers must be null or writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: FmuModel>(
    c: fmi3Instance,
    t: f64,
    h: f64,
    _no_set_fmu_state_prior: fmi3BooleanRaw,
    event_handling_needed: *mut u8,
    terminate_simulation: *mut u8,
    early_return: *mut u8,
    last_successful_time: *mut f64,
) -> fmi3StatusRaw {
    unsafe {
        with::<M>(c, "fmi3DoStep", |i| {
            if event_handling_needed.is_null()
                || terminate_simulation.is_null()
                || early_return.is_null()
                || last_successful_time.is_null()
            {
                return i.error("fmi3DoStep: an out-argument pointer is NULL");
            }
            i.trace(|| format!("fmi3DoStep(t = {t}, h = {h})"));
            let s = i.do_step(t, h);
            *event_handling_needed = 0;
            *early_return = 0;
            *terminate_simulation = i.snap.terminated as u8;
            *last_successful_time = i.snap.last_successful_time;
            s
        })
    }
}

/// The FMI 3.0 description, for the packager (`aerostat_model_description_fmi3`).
pub fn model_description_xml<M: FmuModel>(table: &'static Table<M>) -> *const c_char {
    table.xml3_c.as_ptr()
}

/// The `fmi3…` entry points of a model (invoked by [`export_fmu!`](crate::export_fmu), beside the
/// `fmi2…` ones; the table is the FMI 2.0 module's).
#[doc(hidden)]
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        #[doc(hidden)]
        pub mod __fmi3_export {
            use super::*;
            use std::os::raw::c_char;
            use $crate::api3;
            use $crate::fmi3_abi::*;

            type M = $model;
            fn table() -> &'static $crate::Table<M> {
                super::__fmi2_export::table()
            }

            #[no_mangle]
            pub extern "C" fn aerostat_model_description_fmi3() -> *const c_char {
                std::panic::catch_unwind(|| api3::model_description_xml(table())).unwrap_or(std::ptr::null())
            }
            #[no_mangle]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                api3::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(c: fmi3Instance, on: u8, n: usize, cats: *const fmi3String) -> fmi3StatusRaw {
                api3::set_debug_logging::<M>(c, on, n, cats)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                _name: fmi3String,
                _token: fmi3String,
                _resources: fmi3String,
                _visible: u8,
                _logging_on: u8,
                _env: fmi3InstanceEnvironment,
                _log: fmi3LogMessageCallback,
            ) -> fmi3Instance {
                api3::instantiate_other("model exchange")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                name: fmi3String,
                token: fmi3String,
                resources: fmi3String,
                visible: u8,
                logging_on: u8,
                event_mode_used: u8,
                early_return_allowed: u8,
                _required_intermediate: *const fmi3ValueReference,
                _n_required_intermediate: usize,
                env: fmi3InstanceEnvironment,
                log: fmi3LogMessageCallback,
                _intermediate_update: fmi3IntermediateUpdateCallback,
            ) -> fmi3Instance {
                // a model declared at run time reads its variables from its resources first; a
                // table that cannot be built fails the instantiation (no panic crosses the boundary)
                let location = $crate::api::cstr_lossy(resources);
                match std::panic::catch_unwind(|| <M as $crate::FmuModel>::prepare(location.as_deref())) {
                    Ok(Ok(())) => {}
                    _ => return std::ptr::null_mut(),
                }
                let Ok(t) = std::panic::catch_unwind(table) else {
                    return std::ptr::null_mut();
                };
                api3::instantiate_co_simulation::<M>(
                    t,
                    name,
                    token,
                    resources,
                    visible,
                    logging_on,
                    event_mode_used,
                    early_return_allowed,
                    env,
                    log,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                _name: fmi3String,
                _token: fmi3String,
                _resources: fmi3String,
                _visible: u8,
                _logging_on: u8,
                _env: fmi3InstanceEnvironment,
                _log: fmi3LogMessageCallback,
                _clock_update: fmi3ClockUpdateCallback,
                _lock: fmi3PreemptionCallback,
                _unlock: fmi3PreemptionCallback,
            ) -> fmi3Instance {
                api3::instantiate_other("scheduled execution")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeInstance(c: fmi3Instance) {
                api3::free_instance::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                c: fmi3Instance,
                tol_defined: u8,
                tol: f64,
                start: f64,
                stop_defined: u8,
                stop: f64,
            ) -> fmi3StatusRaw {
                api3::enter_initialization_mode::<M>(c, tol_defined, tol, start, stop_defined, stop)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(c: fmi3Instance) -> fmi3StatusRaw {
                api3::exit_initialization_mode::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Terminate(c: fmi3Instance) -> fmi3StatusRaw {
                api3::terminate::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Reset(c: fmi3Instance) -> fmi3StatusRaw {
                api3::reset::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterEventMode(c: fmi3Instance) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3EnterEventMode", "hasEventMode = false")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterStepMode(c: fmi3Instance) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3EnterStepMode", "no event mode: exit initialization mode enters step mode")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(c: fmi3Instance) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3EnterConfigurationMode", "the FMU has no structural parameters")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(c: fmi3Instance) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3ExitConfigurationMode", "the FMU has no structural parameters")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(c: fmi3Instance) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3EvaluateDiscreteStates", "providesEvaluateDiscreteStates = false")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                c: fmi3Instance,
                _needs_update: *mut u8,
                _terminate: *mut u8,
                _nominals_changed: *mut u8,
                _values_changed: *mut u8,
                _next_time_defined: *mut u8,
                _next_time: *mut f64,
            ) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3UpdateDiscreteStates", "hasEventMode = false")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat64(c: fmi3Instance, vr: *const u32, nvr: usize, v: *mut f64, nv: usize) -> fmi3StatusRaw {
                api3::get_float64::<M>(c, vr, nvr, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt32(c: fmi3Instance, vr: *const u32, nvr: usize, v: *mut i32, nv: usize) -> fmi3StatusRaw {
                api3::get_int32::<M>(c, vr, nvr, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBoolean(c: fmi3Instance, vr: *const u32, nvr: usize, v: *mut u8, nv: usize) -> fmi3StatusRaw {
                api3::get_boolean::<M>(c, vr, nvr, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetString(c: fmi3Instance, vr: *const u32, nvr: usize, v: *mut fmi3String, nv: usize) -> fmi3StatusRaw {
                api3::get_string::<M>(c, vr, nvr, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat64(c: fmi3Instance, vr: *const u32, nvr: usize, v: *const f64, nv: usize) -> fmi3StatusRaw {
                api3::set_float64::<M>(c, vr, nvr, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt32(c: fmi3Instance, vr: *const u32, nvr: usize, v: *const i32, nv: usize) -> fmi3StatusRaw {
                api3::set_int32::<M>(c, vr, nvr, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBoolean(c: fmi3Instance, vr: *const u32, nvr: usize, v: *const u8, nv: usize) -> fmi3StatusRaw {
                api3::set_boolean::<M>(c, vr, nvr, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetString(c: fmi3Instance, vr: *const u32, nvr: usize, v: *const fmi3String, nv: usize) -> fmi3StatusRaw {
                api3::set_string::<M>(c, vr, nvr, v, nv)
            }
            $crate::export_fmi3!(@none_of_type $model;
                fmi3GetFloat32 mut f32, fmi3GetInt8 mut i8, fmi3GetUInt8 mut u8, fmi3GetInt16 mut i16,
                fmi3GetUInt16 mut u16, fmi3GetUInt32 mut u32, fmi3GetInt64 mut i64, fmi3GetUInt64 mut u64,
                fmi3SetFloat32 const f32, fmi3SetInt8 const i8, fmi3SetUInt8 const u8, fmi3SetInt16 const i16,
                fmi3SetUInt16 const u16, fmi3SetUInt32 const u32, fmi3SetInt64 const i64, fmi3SetUInt64 const u64);
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBinary(c: fmi3Instance, _vr: *const u32, nvr: usize, _s: *mut usize, _v: *mut fmi3Binary, _nv: usize) -> fmi3StatusRaw {
                api3::no_variables_of_type::<M>(c, "fmi3GetBinary", nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBinary(c: fmi3Instance, _vr: *const u32, nvr: usize, _s: *const usize, _v: *const fmi3Binary, _nv: usize) -> fmi3StatusRaw {
                api3::no_variables_of_type::<M>(c, "fmi3SetBinary", nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetClock(c: fmi3Instance, _vr: *const u32, nvr: usize, _v: *mut u8) -> fmi3StatusRaw {
                api3::no_variables_of_type::<M>(c, "fmi3GetClock", nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetClock(c: fmi3Instance, _vr: *const u32, nvr: usize, _v: *const u8) -> fmi3StatusRaw {
                api3::no_variables_of_type::<M>(c, "fmi3SetClock", nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(c: fmi3Instance, _vr: u32, _n: *mut usize) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3GetNumberOfVariableDependencies", "the dependencies are in modelDescription.xml")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(
                c: fmi3Instance,
                _d: u32,
                _a: *mut usize,
                _b: *mut u32,
                _e: *mut usize,
                _k: *mut fmi3DependencyKind,
                _n: usize,
            ) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3GetVariableDependencies", "the dependencies are in modelDescription.xml")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFMUState(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3StatusRaw {
                api3::get_fmu_state::<M>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFMUState(c: fmi3Instance, s: fmi3FMUState) -> fmi3StatusRaw {
                api3::set_fmu_state::<M>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeFMUState(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3StatusRaw {
                api3::free_fmu_state::<M>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(c: fmi3Instance, s: fmi3FMUState, n: *mut usize) -> fmi3StatusRaw {
                api3::serialized_fmu_state_size::<M>(c, s, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializeFMUState(c: fmi3Instance, s: fmi3FMUState, b: *mut u8, n: usize) -> fmi3StatusRaw {
                api3::serialize_fmu_state::<M>(c, s, b, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(c: fmi3Instance, b: *const u8, n: usize, s: *mut fmi3FMUState) -> fmi3StatusRaw {
                api3::deserialize_fmu_state::<M>(c, b, n, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
                c: fmi3Instance,
                _u: *const u32,
                _nu: usize,
                _k: *const u32,
                _nk: usize,
                _s: *const f64,
                _ns: usize,
                _o: *mut f64,
                _no: usize,
            ) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3GetDirectionalDerivative", "providesDirectionalDerivatives = false")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
                c: fmi3Instance,
                _u: *const u32,
                _nu: usize,
                _k: *const u32,
                _nk: usize,
                _s: *const f64,
                _ns: usize,
                _o: *mut f64,
                _no: usize,
            ) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3GetAdjointDerivative", "providesAdjointDerivatives = false")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalDecimal(c: fmi3Instance, _vr: *const u32, _n: usize, _i: *mut f64, _q: *mut i32) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3GetIntervalDecimal", "the FMU has no clocks")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalFraction(c: fmi3Instance, _vr: *const u32, _n: usize, _a: *mut u64, _b: *mut u64, _q: *mut i32) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3GetIntervalFraction", "the FMU has no clocks")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftDecimal(c: fmi3Instance, _vr: *const u32, _n: usize, _s: *mut f64) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3GetShiftDecimal", "the FMU has no clocks")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftFraction(c: fmi3Instance, _vr: *const u32, _n: usize, _a: *mut u64, _b: *mut u64) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3GetShiftFraction", "the FMU has no clocks")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalDecimal(c: fmi3Instance, _vr: *const u32, _n: usize, _i: *const f64) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3SetIntervalDecimal", "the FMU has no clocks")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalFraction(c: fmi3Instance, _vr: *const u32, _n: usize, _a: *const u64, _b: *const u64) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3SetIntervalFraction", "the FMU has no clocks")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftDecimal(c: fmi3Instance, _vr: *const u32, _n: usize, _s: *const f64) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3SetShiftDecimal", "the FMU has no clocks")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftFraction(c: fmi3Instance, _vr: *const u32, _n: usize, _a: *const u64, _b: *const u64) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3SetShiftFraction", "the FMU has no clocks")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(
                c: fmi3Instance,
                _vr: *const u32,
                _n: usize,
                _o: *const i32,
                _v: *mut f64,
                _nv: usize,
            ) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3GetOutputDerivatives", "maxOutputDerivativeOrder = 0")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(c: fmi3Instance) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3EnterContinuousTimeMode", "no model exchange")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(c: fmi3Instance, _n: u8, _e: *mut u8, _t: *mut u8) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3CompletedIntegratorStep", "no model exchange")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetTime(c: fmi3Instance, _t: f64) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3SetTime", "no model exchange")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetContinuousStates(c: fmi3Instance, _x: *const f64, _n: usize) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3SetContinuousStates", "no model exchange")
            }
            $crate::export_fmi3!(@no_model_exchange $model;
                fmi3GetContinuousStateDerivatives, fmi3GetEventIndicators, fmi3GetContinuousStates,
                fmi3GetNominalsOfContinuousStates);
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(c: fmi3Instance, _n: *mut usize) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3GetNumberOfEventIndicators", "no model exchange")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(c: fmi3Instance, _n: *mut usize) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3GetNumberOfContinuousStates", "no model exchange")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(c: fmi3Instance, _clock: u32, _t: f64) -> fmi3StatusRaw {
                api3::unsupported::<M>(c, "fmi3ActivateModelPartition", "no scheduled execution")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(
                c: fmi3Instance,
                t: f64,
                h: f64,
                no_prior: u8,
                event_handling_needed: *mut u8,
                terminate_simulation: *mut u8,
                early_return: *mut u8,
                last_successful_time: *mut f64,
            ) -> fmi3StatusRaw {
                api3::do_step::<M>(c, t, h, no_prior, event_handling_needed, terminate_simulation, early_return, last_successful_time)
            }
        }
    };
    (@no_model_exchange $model:ty; $($name:ident),* $(,)?) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $name(c: fmi3Instance, _x: *mut f64, _n: usize) -> fmi3StatusRaw {
                api3::unsupported::<$model>(c, stringify!($name), "no model exchange")
            }
        )*
    };
    (@none_of_type $model:ty; $($name:ident $m:ident $t:ty),* $(,)?) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $name(c: fmi3Instance, _vr: *const u32, nvr: usize, _v: *$m $t, _nv: usize) -> fmi3StatusRaw {
                api3::no_variables_of_type::<$model>(c, stringify!($name), nvr)
            }
        )*
    };
}
