//! FMI 3.0 C ABI (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h` of the FMI 3.0 standard), declared
//! by hand as `fmi2-abi` declares FMI 2.0: one declaration shared by the export layer and the
//! importer, no bindgen (so no libclang at build time).
//!
//! Differences from FMI 2.0 that matter at the boundary: `fmi3Boolean` is C's `bool` (one byte,
//! not an `int`); value references are `uint32_t`; every array argument carries its length as
//! `size_t` (`nValues` may exceed `nValueReferences` for array variables); `fmi3Status` has no
//! `Pending`; the logger is not variadic (the message is already formatted).
#![allow(non_camel_case_types)]

use std::os::raw::{c_char, c_void};

pub type fmi3Instance = *mut c_void;
pub type fmi3InstanceEnvironment = *mut c_void;
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3Float32 = f32;
pub type fmi3Float64 = f64;
pub type fmi3Int8 = i8;
pub type fmi3UInt8 = u8;
pub type fmi3Int16 = i16;
pub type fmi3UInt16 = u16;
pub type fmi3Int32 = i32;
pub type fmi3UInt32 = u32;
pub type fmi3Int64 = i64;
pub type fmi3UInt64 = u64;
/// C99 `bool`: one byte, 0 or 1. Read foreign values as [`fmi3BooleanRaw`] (any other byte
/// would be undefined behaviour as a Rust `bool`).
pub type fmi3Boolean = bool;
/// `fmi3Boolean` as an FMU receives it from a foreign importer.
pub type fmi3BooleanRaw = u8;
pub type fmi3Char = c_char;
pub type fmi3String = *const c_char;
pub type fmi3Byte = u8;
pub type fmi3Binary = *const u8;
pub type fmi3Clock = bool;

pub const FMI3_TRUE: fmi3Boolean = true;
pub const FMI3_FALSE: fmi3Boolean = false;
/// `fmi3Version`: the value `fmi3GetVersion` returns.
pub const FMI3_VERSION: &str = "3.0";

/// `fmi3Status`, as an FMU returns it.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum fmi3Status {
    fmi3OK = 0,
    fmi3Warning = 1,
    fmi3Discard = 2,
    fmi3Error = 3,
    fmi3Fatal = 4,
}

/// `fmi3Status` as an importer receives it: a plain integer (a foreign FMU may return a value
/// outside the enumeration).
pub type fmi3StatusRaw = i32;

impl fmi3Status {
    pub fn name(self) -> &'static str {
        match self {
            fmi3Status::fmi3OK => "fmi3OK",
            fmi3Status::fmi3Warning => "fmi3Warning",
            fmi3Status::fmi3Discard => "fmi3Discard",
            fmi3Status::fmi3Error => "fmi3Error",
            fmi3Status::fmi3Fatal => "fmi3Fatal",
        }
    }

    /// The status a raw return value stands for, `None` outside the enumeration.
    pub fn from_raw(s: fmi3StatusRaw) -> Option<fmi3Status> {
        use fmi3Status::*;
        Some(match s {
            0 => fmi3OK,
            1 => fmi3Warning,
            2 => fmi3Discard,
            3 => fmi3Error,
            4 => fmi3Fatal,
            _ => return None,
        })
    }
}

/// `fmi3DependencyKind`.
pub type fmi3DependencyKind = i32;
pub const FMI3_INDEPENDENT: fmi3DependencyKind = 0;
pub const FMI3_CONSTANT: fmi3DependencyKind = 1;
pub const FMI3_FIXED: fmi3DependencyKind = 2;
pub const FMI3_TUNABLE: fmi3DependencyKind = 3;
pub const FMI3_DISCRETE: fmi3DependencyKind = 4;
pub const FMI3_DEPENDENT: fmi3DependencyKind = 5;

/// `fmi3IntervalQualifier`.
pub type fmi3IntervalQualifier = i32;
pub const FMI3_INTERVAL_NOT_YET_KNOWN: fmi3IntervalQualifier = 0;
pub const FMI3_INTERVAL_UNCHANGED: fmi3IntervalQualifier = 1;
pub const FMI3_INTERVAL_CHANGED: fmi3IntervalQualifier = 2;

/// `fmi3LogMessageCallback`: status, category (one of the FMU's `LogCategories`) and the
/// formatted message.
pub type fmi3LogMessageCallback = Option<
    unsafe extern "C" fn(env: fmi3InstanceEnvironment, status: fmi3Status, category: fmi3String, message: fmi3String),
>;

/// `fmi3ClockUpdateCallback` (scheduled execution).
pub type fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(env: fmi3InstanceEnvironment)>;

/// `fmi3IntermediateUpdateCallback` (co-simulation with intermediate updates).
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        env: fmi3InstanceEnvironment,
        intermediate_update_time: fmi3Float64,
        intermediate_variable_set_requested: fmi3Boolean,
        intermediate_variable_get_allowed: fmi3Boolean,
        intermediate_step_finished: fmi3Boolean,
        can_return_early: fmi3Boolean,
        early_return_requested: *mut fmi3Boolean,
        early_return_time: *mut fmi3Float64,
    ),
>;

/// `fmi3LockPreemptionCallback` / `fmi3UnlockPreemptionCallback` (scheduled execution).
pub type fmi3PreemptionCallback = Option<unsafe extern "C" fn()>;

// ---- function pointer types (the `fmi3…TYPE` typedefs)

pub type fmi3GetVersionTYPE = unsafe extern "C" fn() -> *const c_char;
pub type fmi3SetDebugLoggingTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    logging_on: fmi3Boolean,
    n_categories: usize,
    categories: *const fmi3String,
) -> fmi3StatusRaw;

pub type fmi3InstantiateModelExchangeTYPE = unsafe extern "C" fn(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance;
pub type fmi3InstantiateCoSimulationTYPE = unsafe extern "C" fn(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    early_return_allowed: fmi3Boolean,
    required_intermediate_variables: *const fmi3ValueReference,
    n_required_intermediate_variables: usize,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance;
pub type fmi3InstantiateScheduledExecutionTYPE = unsafe extern "C" fn(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    clock_update: fmi3ClockUpdateCallback,
    lock_preemption: fmi3PreemptionCallback,
    unlock_preemption: fmi3PreemptionCallback,
) -> fmi3Instance;
pub type fmi3FreeInstanceTYPE = unsafe extern "C" fn(instance: fmi3Instance);

pub type fmi3EnterInitializationModeTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    tolerance_defined: fmi3Boolean,
    tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3StatusRaw;
/// `fmi3ExitInitializationMode`, `fmi3EnterEventMode`, `fmi3Terminate`, `fmi3Reset`,
/// `fmi3EnterConfigurationMode`, `fmi3ExitConfigurationMode`, `fmi3EvaluateDiscreteStates`,
/// `fmi3EnterStepMode`, `fmi3EnterContinuousTimeMode`: the instance only.
pub type fmi3InstanceOnlyTYPE = unsafe extern "C" fn(instance: fmi3Instance) -> fmi3StatusRaw;

/// `fmi3Get<Type>` for the fixed-size types `T`.
pub type fmi3GetTYPE<T> = unsafe extern "C" fn(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    values: *mut T,
    n_values: usize,
) -> fmi3StatusRaw;
/// `fmi3Set<Type>` for the fixed-size types `T`.
pub type fmi3SetTYPE<T> = unsafe extern "C" fn(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    values: *const T,
    n_values: usize,
) -> fmi3StatusRaw;
pub type fmi3GetBinaryTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    value_sizes: *mut usize,
    values: *mut fmi3Binary,
    n_values: usize,
) -> fmi3StatusRaw;
pub type fmi3SetBinaryTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    value_sizes: *const usize,
    values: *const fmi3Binary,
    n_values: usize,
) -> fmi3StatusRaw;
pub type fmi3GetClockTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    values: *mut fmi3Clock,
) -> fmi3StatusRaw;
pub type fmi3SetClockTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    values: *const fmi3Clock,
) -> fmi3StatusRaw;

pub type fmi3GetNumberOfVariableDependenciesTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    value_reference: fmi3ValueReference,
    n_dependencies: *mut usize,
) -> fmi3StatusRaw;
pub type fmi3GetVariableDependenciesTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    dependent: fmi3ValueReference,
    element_indices_of_dependent: *mut usize,
    independents: *mut fmi3ValueReference,
    element_indices_of_independents: *mut usize,
    dependency_kinds: *mut fmi3DependencyKind,
    n_dependencies: usize,
) -> fmi3StatusRaw;

pub type fmi3GetFMUStateTYPE = unsafe extern "C" fn(instance: fmi3Instance, state: *mut fmi3FMUState) -> fmi3StatusRaw;
pub type fmi3SetFMUStateTYPE = unsafe extern "C" fn(instance: fmi3Instance, state: fmi3FMUState) -> fmi3StatusRaw;
pub type fmi3FreeFMUStateTYPE = unsafe extern "C" fn(instance: fmi3Instance, state: *mut fmi3FMUState) -> fmi3StatusRaw;
pub type fmi3SerializedFMUStateSizeTYPE =
    unsafe extern "C" fn(instance: fmi3Instance, state: fmi3FMUState, size: *mut usize) -> fmi3StatusRaw;
pub type fmi3SerializeFMUStateTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut fmi3Byte,
    size: usize,
) -> fmi3StatusRaw;
pub type fmi3DeserializeFMUStateTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3StatusRaw;

/// `fmi3GetDirectionalDerivative` and `fmi3GetAdjointDerivative`.
pub type fmi3GetDerivativeTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const fmi3ValueReference,
    n_knowns: usize,
    seed: *const fmi3Float64,
    n_seed: usize,
    sensitivity: *mut fmi3Float64,
    n_sensitivity: usize,
) -> fmi3StatusRaw;

pub type fmi3GetIntervalDecimalTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    intervals: *mut fmi3Float64,
    qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3StatusRaw;
pub type fmi3GetIntervalFractionTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    counters: *mut fmi3UInt64,
    resolutions: *mut fmi3UInt64,
    qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3StatusRaw;
pub type fmi3GetShiftDecimalTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    shifts: *mut fmi3Float64,
) -> fmi3StatusRaw;
pub type fmi3GetShiftFractionTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    counters: *mut fmi3UInt64,
    resolutions: *mut fmi3UInt64,
) -> fmi3StatusRaw;
pub type fmi3SetIntervalDecimalTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    intervals: *const fmi3Float64,
) -> fmi3StatusRaw;
pub type fmi3SetIntervalFractionTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    counters: *const fmi3UInt64,
    resolutions: *const fmi3UInt64,
) -> fmi3StatusRaw;
/// `fmi3SetShiftDecimal` has the shape of [`fmi3SetIntervalDecimalTYPE`], `fmi3SetShiftFraction`
/// that of [`fmi3SetIntervalFractionTYPE`].
pub type fmi3SetShiftDecimalTYPE = fmi3SetIntervalDecimalTYPE;
pub type fmi3SetShiftFractionTYPE = fmi3SetIntervalFractionTYPE;

pub type fmi3UpdateDiscreteStatesTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    discrete_states_need_update: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    nominals_of_continuous_states_changed: *mut fmi3Boolean,
    values_of_continuous_states_changed: *mut fmi3Boolean,
    next_event_time_defined: *mut fmi3Boolean,
    next_event_time: *mut fmi3Float64,
) -> fmi3StatusRaw;

// ---- model exchange

pub type fmi3CompletedIntegratorStepTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    no_set_fmu_state_prior_to_current_point: fmi3Boolean,
    enter_event_mode: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
) -> fmi3StatusRaw;
pub type fmi3SetTimeTYPE = unsafe extern "C" fn(instance: fmi3Instance, time: fmi3Float64) -> fmi3StatusRaw;
/// `fmi3SetContinuousStates`.
pub type fmi3SetFloat64ArrayTYPE =
    unsafe extern "C" fn(instance: fmi3Instance, values: *const fmi3Float64, n: usize) -> fmi3StatusRaw;
/// `fmi3GetContinuousStateDerivatives`, `fmi3GetEventIndicators`, `fmi3GetContinuousStates`,
/// `fmi3GetNominalsOfContinuousStates`.
pub type fmi3GetFloat64ArrayTYPE =
    unsafe extern "C" fn(instance: fmi3Instance, values: *mut fmi3Float64, n: usize) -> fmi3StatusRaw;
/// `fmi3GetNumberOfEventIndicators`, `fmi3GetNumberOfContinuousStates`.
pub type fmi3GetCountTYPE = unsafe extern "C" fn(instance: fmi3Instance, n: *mut usize) -> fmi3StatusRaw;

// ---- co-simulation

pub type fmi3GetOutputDerivativesTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    orders: *const fmi3Int32,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3StatusRaw;
pub type fmi3DoStepTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    current_communication_point: fmi3Float64,
    communication_step_size: fmi3Float64,
    no_set_fmu_state_prior_to_current_point: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3StatusRaw;

// ---- scheduled execution

pub type fmi3ActivateModelPartitionTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    clock_reference: fmi3ValueReference,
    activation_time: fmi3Float64,
) -> fmi3StatusRaw;

/// Every function of the FMI 3.0 headers, which the FMU exports: the common functions and those
/// of co-simulation, and, because importers such as fmpy bind every function of the headers,
/// those of model exchange and scheduled execution too (answering fmi3Error, or NULL from their
/// instantiation), in the headers' order.
pub const ALL_FUNCTIONS: &[&str] = &[
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

#[cfg(test)]
mod tests {
    use super::*;

    /// The layouts the C headers fix: `bool` is one byte, value references four, sizes the
    /// pointer width; the status enum is an `int`.
    #[test]
    fn platform_types_have_the_c_layout() {
        assert_eq!(std::mem::size_of::<fmi3Boolean>(), 1);
        assert_eq!(std::mem::size_of::<fmi3ValueReference>(), 4);
        assert_eq!(std::mem::size_of::<fmi3Status>(), std::mem::size_of::<std::os::raw::c_int>());
        assert_eq!(std::mem::size_of::<fmi3Binary>(), std::mem::size_of::<usize>());
        assert_eq!(std::mem::size_of::<fmi3LogMessageCallback>(), std::mem::size_of::<usize>());
    }

    #[test]
    fn raw_statuses_map_onto_the_enumeration_and_nothing_else() {
        for s in 0..5 {
            assert_eq!(fmi3Status::from_raw(s).map(|x| x as i32), Some(s));
        }
        assert_eq!(fmi3Status::from_raw(5), None);
        assert_eq!(fmi3Status::from_raw(-1), None);
        assert_eq!(fmi3Status::fmi3Discard.name(), "fmi3Discard");
    }

    /// The list holds each function once.
    #[test]
    fn the_function_list_has_no_duplicates() {
        let mut names = ALL_FUNCTIONS.to_vec();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), ALL_FUNCTIONS.len());
        assert_eq!(names.len(), 75);
    }
}
