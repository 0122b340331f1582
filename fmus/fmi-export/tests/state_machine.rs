//! FMI 2.0 co-simulation state machine (spec 4.2.4), instantiation, NULL components, the
//! unsupported optional functions and the status inquiry functions.

mod model;

use fmi_export::ffi::*;
use model::*;
use std::ffi::CStr;

#[track_caller]
fn assert_forbidden(f: &Fmu, status: fmi2Status, call: &str, state: &str) {
    assert_eq!(status, fmi2Error, "{call} in {state} should be fmi2Error; log:\n{}", f.log.dump());
    f.log.expect(fmi2Error, &[call, "not allowed", state]);
}

/// A reference trajectory: fresh instance, initialized at 0, 10 steps of 0.1 with u = 1.
fn reference_run() -> Vec<(u64, u64)> {
    let mut r = Fmu::initialized("reference");
    assert_eq!(r.set_real(vr::U, 1.0), fmi2OK);
    r.run(0.0, 0.1, 10)
}

// --- instantiation ------------------------------------------------------------------------------

#[test]
fn instantiate_succeeds_with_matching_guid_and_co_simulation_type() {
    let log = LogSink::default();
    let c = instantiate_raw(Some("ok"), FMI2_CO_SIMULATION, Some(&guid()), &log, false);
    assert!(!c.is_null());
    unsafe { api::fmi2FreeInstance(c) };
    assert!(!guid().is_empty());
}

#[test]
fn instantiate_with_wrong_guid_returns_null_and_logs_both_guids() {
    let log = LogSink::default();
    let c = instantiate_raw(Some("bad-guid"), FMI2_CO_SIMULATION, Some("{not-the-guid}"), &log, false);
    assert!(c.is_null());
    let e = log.expect(fmi2Error, &["fmi2Instantiate", "GUID", "{not-the-guid}", &guid()]);
    assert_eq!(e.instance, "bad-guid");
    assert_eq!(e.category, "logStatusError");
}

#[test]
fn instantiate_with_null_guid_returns_null_and_logs() {
    let log = LogSink::default();
    let c = instantiate_raw(Some("null-guid"), FMI2_CO_SIMULATION, None, &log, false);
    assert!(c.is_null());
    log.expect(fmi2Error, &["fmi2Instantiate", "GUID", &guid()]);
}

#[test]
fn instantiate_as_model_exchange_returns_null_and_logs_fmu_type() {
    let log = LogSink::default();
    let c = instantiate_raw(Some("me"), FMI2_MODEL_EXCHANGE, Some(&guid()), &log, false);
    assert!(c.is_null());
    log.expect(fmi2Error, &["fmi2Instantiate", "fmuType = 0", "co-simulation"]);
}

#[test]
fn instantiate_with_null_instance_name_returns_null_and_logs() {
    let log = LogSink::default();
    let c = instantiate_raw(None, FMI2_CO_SIMULATION, Some(&guid()), &log, false);
    assert!(c.is_null());
    log.expect(fmi2Error, &["fmi2Instantiate", "instanceName is NULL"]);
}

#[test]
fn instantiate_with_empty_instance_name_returns_null_and_logs() {
    let log = LogSink::default();
    let c = instantiate_raw(Some(""), FMI2_CO_SIMULATION, Some(&guid()), &log, false);
    assert!(c.is_null());
    log.expect(fmi2Error, &["fmi2Instantiate", "instanceName is empty"]);
}

#[test]
fn instantiate_with_null_callback_struct_works_without_logging() {
    let name = c"no-callbacks";
    let g = std::ffi::CString::new(guid()).unwrap();
    let c = unsafe {
        api::fmi2Instantiate(name.as_ptr(), FMI2_CO_SIMULATION, g.as_ptr(), std::ptr::null(), std::ptr::null(), 0, 1)
    };
    assert!(!c.is_null());
    unsafe {
        // An error with no logger to report to must not crash.
        assert_eq!(api::fmi2DoStep(c, 0.0, 0.1, 0), fmi2Error);
        assert_eq!(api::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(api::fmi2EnterInitializationMode(c), fmi2OK);
        assert_eq!(api::fmi2ExitInitializationMode(c), fmi2OK);
        assert_eq!(api::fmi2DoStep(c, 0.0, 0.1, 0), fmi2OK);
        api::fmi2FreeInstance(c);
    }
}

#[test]
fn instantiate_logs_the_call_when_logging_on() {
    let f = Fmu::with_logging("traced", true);
    let e = f.log.expect(fmi2OK, &["fmi2Instantiate", "traced"]);
    assert_eq!(e.category, "logCalls");
}

#[test]
fn types_platform_and_version_are_default_and_2_0() {
    unsafe {
        assert_eq!(CStr::from_ptr(api::fmi2GetTypesPlatform()).to_str().unwrap(), "default");
        assert_eq!(CStr::from_ptr(api::fmi2GetVersion()).to_str().unwrap(), "2.0");
    }
}

#[test]
fn null_component_is_rejected_by_every_function_without_crashing() {
    let n: fmi2Component = std::ptr::null_mut();
    let vr = [0u32];
    let mut r = [0.0f64];
    let mut i = [0i32];
    let mut s: [fmi2String; 1] = [std::ptr::null()];
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    let mut size = 0usize;
    let mut buf = [0 as fmi2Byte; 16];
    let mut status = fmi2OK;
    let order = [1i32];
    unsafe {
        assert_eq!(api::fmi2SetDebugLogging(n, 1, 0, std::ptr::null()), fmi2Error);
        assert_eq!(api::fmi2SetupExperiment(n, 0, 0.0, 0.0, 0, 0.0), fmi2Error);
        assert_eq!(api::fmi2EnterInitializationMode(n), fmi2Error);
        assert_eq!(api::fmi2ExitInitializationMode(n), fmi2Error);
        assert_eq!(api::fmi2Terminate(n), fmi2Error);
        assert_eq!(api::fmi2Reset(n), fmi2Error);
        assert_eq!(api::fmi2GetReal(n, vr.as_ptr(), 1, r.as_mut_ptr()), fmi2Error);
        assert_eq!(api::fmi2GetInteger(n, vr.as_ptr(), 1, i.as_mut_ptr()), fmi2Error);
        assert_eq!(api::fmi2GetBoolean(n, vr.as_ptr(), 1, i.as_mut_ptr()), fmi2Error);
        assert_eq!(api::fmi2GetString(n, vr.as_ptr(), 1, s.as_mut_ptr()), fmi2Error);
        assert_eq!(api::fmi2SetReal(n, vr.as_ptr(), 1, r.as_ptr()), fmi2Error);
        assert_eq!(api::fmi2SetInteger(n, vr.as_ptr(), 1, i.as_ptr()), fmi2Error);
        assert_eq!(api::fmi2SetBoolean(n, vr.as_ptr(), 1, i.as_ptr()), fmi2Error);
        assert_eq!(api::fmi2SetString(n, vr.as_ptr(), 1, s.as_ptr()), fmi2Error);
        assert_eq!(api::fmi2GetFMUstate(n, &mut st), fmi2Error);
        assert!(st.is_null());
        assert_eq!(api::fmi2SetFMUstate(n, st), fmi2Error);
        assert_eq!(api::fmi2FreeFMUstate(n, &mut st), fmi2Error);
        assert_eq!(api::fmi2SerializedFMUstateSize(n, st, &mut size), fmi2Error);
        assert_eq!(api::fmi2SerializeFMUstate(n, st, buf.as_mut_ptr(), buf.len()), fmi2Error);
        assert_eq!(api::fmi2DeSerializeFMUstate(n, buf.as_ptr(), buf.len(), &mut st), fmi2Error);
        assert_eq!(
            api::fmi2GetDirectionalDerivative(n, vr.as_ptr(), 1, vr.as_ptr(), 1, r.as_ptr(), r.as_mut_ptr()),
            fmi2Error
        );
        assert_eq!(api::fmi2SetRealInputDerivatives(n, vr.as_ptr(), 1, order.as_ptr(), r.as_ptr()), fmi2Error);
        assert_eq!(api::fmi2GetRealOutputDerivatives(n, vr.as_ptr(), 1, order.as_ptr(), r.as_mut_ptr()), fmi2Error);
        assert_eq!(api::fmi2DoStep(n, 0.0, 0.1, 0), fmi2Error);
        assert_eq!(api::fmi2CancelStep(n), fmi2Error);
        assert_eq!(api::fmi2GetStatus(n, FMI2_DO_STEP_STATUS, &mut status), fmi2Error);
        assert_eq!(api::fmi2GetRealStatus(n, FMI2_LAST_SUCCESSFUL_TIME, r.as_mut_ptr()), fmi2Error);
        assert_eq!(api::fmi2GetIntegerStatus(n, FMI2_DO_STEP_STATUS, i.as_mut_ptr()), fmi2Error);
        assert_eq!(api::fmi2GetBooleanStatus(n, FMI2_TERMINATED, i.as_mut_ptr()), fmi2Error);
        assert_eq!(api::fmi2GetStringStatus(n, FMI2_PENDING_STATUS, s.as_mut_ptr()), fmi2Error);
        api::fmi2FreeInstance(n);
    }
}

// --- forbidden calls ----------------------------------------------------------------------------

#[test]
fn do_step_before_initialization_is_error_naming_call_and_state() {
    let mut f = Fmu::new("a");
    let s = f.do_step(0.0, 0.1);
    assert_forbidden(&f, s, "fmi2DoStep", "Instantiated");
    f.enter_init();
    let s = f.do_step(0.0, 0.1);
    assert_forbidden(&f, s, "fmi2DoStep", "InitializationMode");
}

#[test]
fn get_real_in_instantiated_state_is_error() {
    let mut f = Fmu::new("a");
    let (s, _) = f.get_reals(&[vr::Y]);
    assert_forbidden(&f, s, "fmi2GetReal", "Instantiated");
    let (s, _) = f.get_integers(&[vr::STEPS]);
    assert_forbidden(&f, s, "fmi2GetInteger", "Instantiated");
    let (s, _) = f.get_booleans(&[vr::ENABLED]);
    assert_forbidden(&f, s, "fmi2GetBoolean", "Instantiated");
    let (s, _) = f.get_strings(&[vr::LABEL]);
    assert_forbidden(&f, s, "fmi2GetString", "Instantiated");
}

#[test]
fn exit_initialization_mode_twice_is_error() {
    let mut f = Fmu::initialized("a");
    let s = f.exit_init();
    assert_forbidden(&f, s, "fmi2ExitInitializationMode", "StepComplete");
}

#[test]
fn exit_initialization_mode_without_enter_is_error() {
    let mut f = Fmu::new("a");
    let s = f.exit_init();
    assert_forbidden(&f, s, "fmi2ExitInitializationMode", "Instantiated");
}

#[test]
fn enter_initialization_mode_twice_is_error() {
    let mut f = Fmu::new("a");
    assert_eq!(f.enter_init(), fmi2OK);
    let s = f.enter_init();
    assert_forbidden(&f, s, "fmi2EnterInitializationMode", "InitializationMode");
}

#[test]
fn setup_experiment_after_enter_initialization_mode_is_error() {
    let mut f = Fmu::new("a");
    assert_eq!(f.setup(0.0, None), fmi2OK);
    assert_eq!(f.enter_init(), fmi2OK);
    let s = f.setup(5.0, None);
    assert_forbidden(&f, s, "fmi2SetupExperiment", "InitializationMode");
    // The rejected call did not move the start time: stepping from 0 works.
    assert_eq!(f.exit_init(), fmi2OK);
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK, "{}", f.log.dump());
}

#[test]
fn setup_experiment_after_initialization_is_error() {
    let mut f = Fmu::initialized("a");
    let s = f.setup(0.0, None);
    assert_forbidden(&f, s, "fmi2SetupExperiment", "StepComplete");
}

#[test]
fn setup_experiment_rejects_stop_before_start_and_non_finite_start() {
    let mut f = Fmu::new("a");
    assert_eq!(f.setup(2.0, Some(1.0)), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetupExperiment", "stopTime = 1", "startTime = 2"]);
    assert_eq!(f.setup(f64::NAN, None), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetupExperiment", "startTime = NaN"]);
    // Still in Instantiated and usable.
    f.init(0.0, Some(1.0));
}

#[test]
fn terminate_before_initialization_is_error() {
    let mut f = Fmu::new("a");
    let s = f.terminate();
    assert_forbidden(&f, s, "fmi2Terminate", "Instantiated");
}

#[test]
fn terminate_twice_is_error() {
    let mut f = Fmu::initialized("a");
    assert_eq!(f.terminate(), fmi2OK);
    let s = f.terminate();
    assert_forbidden(&f, s, "fmi2Terminate", "Terminated");
}

#[test]
fn calls_after_terminate_are_errors_except_get_and_reset() {
    let mut f = Fmu::initialized("a");
    assert_eq!(f.do_step(0.0, 0.5), fmi2OK);
    assert_eq!(f.terminate(), fmi2OK);
    let s = f.do_step(0.5, 0.5);
    assert_forbidden(&f, s, "fmi2DoStep", "Terminated");
    let s = f.set_real(vr::U, 1.0);
    assert_forbidden(&f, s, "fmi2SetReal", "Terminated");
    let s = f.set_integer(vr::MODE, 1);
    assert_forbidden(&f, s, "fmi2SetInteger", "Terminated");
    let s = f.setup(0.0, None);
    assert_forbidden(&f, s, "fmi2SetupExperiment", "Terminated");
    let s = f.enter_init();
    assert_forbidden(&f, s, "fmi2EnterInitializationMode", "Terminated");
    // Reading final values is allowed after fmi2Terminate.
    let x = f.real(vr::X);
    assert!((x - exact_x(DEFAULT_X0, DEFAULT_K, 0.0, 0.5)).abs() < 1e-15);
    assert_eq!(f.integer(vr::STEPS), 1);
    // Reset is allowed and brings the instance back.
    assert_eq!(f.reset(), fmi2OK);
    f.init(0.0, None);
    assert_eq!(f.do_step(0.0, 0.5), fmi2OK);
}

#[test]
fn fixed_parameter_set_after_initialization_is_error_and_tunable_is_ok() {
    let mut f = Fmu::initialized("a");
    let s = f.set_real(vr::K, 2.0);
    assert_eq!(s, fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetReal", "`k`", "fixed parameter", "StepComplete"]);
    assert_eq!(f.real(vr::K), DEFAULT_K);
    let s = f.set_strings(&[vr::LABEL], &["late"]);
    assert_eq!(s, fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetString", "`label`", "StepComplete"]);

    assert_eq!(f.set_real(vr::GAIN, -3.0), fmi2OK, "{}", f.log.dump());
    assert_eq!(f.real(vr::GAIN), -3.0);
    // The new gain is used by the outputs at once (direct feedthrough of the tunable parameter).
    assert_eq!(f.real(vr::Y), -3.0 * f.real(vr::X));
}

#[test]
fn fixed_parameter_may_be_set_in_instantiated_and_initialization_mode() {
    let mut f = Fmu::new("a");
    assert_eq!(f.set_real(vr::K, 2.0), fmi2OK);
    assert_eq!(f.enter_init(), fmi2OK);
    assert_eq!(f.set_real(vr::K, 4.0), fmi2OK);
    // Calculated parameter follows in initialization mode.
    assert_eq!(f.real(vr::TAU), 0.25);
    assert_eq!(f.exit_init(), fmi2OK);
    assert_eq!(f.real(vr::TAU), 0.25);
}

#[test]
fn forbidden_calls_change_nothing_and_instance_continues_identically() {
    let reference = reference_run();

    let mut f = Fmu::new("victim");
    // Forbidden before initialization.
    assert_eq!(f.do_step(0.0, 0.1), fmi2Error);
    assert_eq!(f.exit_init(), fmi2Error);
    assert_eq!(f.terminate(), fmi2Error);
    assert_eq!(f.get_reals(&[vr::Y]).0, fmi2Error);
    f.init(0.0, None);
    // Forbidden after initialization.
    assert_eq!(f.setup(7.0, Some(8.0)), fmi2Error);
    assert_eq!(f.enter_init(), fmi2Error);
    assert_eq!(f.exit_init(), fmi2Error);
    assert_eq!(f.set_real(vr::K, 50.0), fmi2Error);
    assert_eq!(f.set_real(vr::X0, 50.0), fmi2Error);
    assert_eq!(f.set_real(vr::X, 50.0), fmi2Error);
    assert_eq!(f.cancel_step(), fmi2Error);
    assert_eq!(f.do_step(3.0, 0.1), fmi2Error);
    assert_eq!(f.set_real(vr::U, 1.0), fmi2OK);
    let got = f.run(0.0, 0.1, 10);
    assert_eq!(got, reference);
}

#[test]
fn reset_returns_to_instantiated_with_default_start_values() {
    let mut f = Fmu::new("a");
    assert_eq!(f.set_real(vr::K, 5.0), fmi2OK);
    assert_eq!(f.set_real(vr::X0, -2.0), fmi2OK);
    assert_eq!(f.set_strings(&[vr::LABEL], &["changed"]), fmi2OK);
    f.init(0.0, None);
    assert_eq!(f.set_real(vr::GAIN, 7.0), fmi2OK);
    assert_eq!(f.set_real(vr::U, 1.5), fmi2OK);
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
    assert_eq!(f.real(vr::K), 5.0);

    assert_eq!(f.reset(), fmi2OK);
    // Instantiated again: Get is forbidden, SetupExperiment allowed.
    let (s, _) = f.get_reals(&[vr::K]);
    assert_forbidden(&f, s, "fmi2GetReal", "Instantiated");
    f.init(0.0, None);
    assert_eq!(f.real(vr::K), DEFAULT_K);
    assert_eq!(f.real(vr::X0), DEFAULT_X0);
    assert_eq!(f.real(vr::GAIN), DEFAULT_GAIN);
    assert_eq!(f.real(vr::U), 0.0);
    assert_eq!(f.real(vr::X), DEFAULT_X0);
    assert_eq!(f.real(vr::TAU), 1.0 / DEFAULT_K);
    assert_eq!(f.integer(vr::STEPS), 0);
    assert_eq!(f.get_strings(&[vr::LABEL]).1[0].as_deref(), Some(DEFAULT_LABEL));
    // And time is back at the start.
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK, "{}", f.log.dump());
}

#[test]
fn reset_after_reset_and_from_initialization_mode_is_ok() {
    let mut f = Fmu::new("a");
    assert_eq!(f.reset(), fmi2OK);
    assert_eq!(f.enter_init(), fmi2OK);
    assert_eq!(f.reset(), fmi2OK);
    f.init(0.0, None);
}

#[test]
fn cancel_step_is_error_because_steps_are_synchronous() {
    let mut f = Fmu::initialized("a");
    assert_eq!(f.cancel_step(), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2CancelStep", "StepComplete"]);
    // Nothing changed.
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
}

#[test]
fn unsupported_optional_functions_return_error_with_message() {
    let f = Fmu::initialized("a");
    let vr = [vr::Y];
    let kv = [vr::U];
    let dv = [1.0];
    let mut out = [0.0];
    let order = [1];
    unsafe {
        assert_eq!(
            api::fmi2GetDirectionalDerivative(f.c, vr.as_ptr(), 1, kv.as_ptr(), 1, dv.as_ptr(), out.as_mut_ptr()),
            fmi2Error
        );
        f.log.expect(fmi2Error, &["fmi2GetDirectionalDerivative", "not supported"]);
        assert_eq!(api::fmi2SetRealInputDerivatives(f.c, kv.as_ptr(), 1, order.as_ptr(), dv.as_ptr()), fmi2Error);
        f.log.expect(fmi2Error, &["fmi2SetRealInputDerivatives", "not supported", "canInterpolateInputs"]);
        assert_eq!(api::fmi2GetRealOutputDerivatives(f.c, vr.as_ptr(), 1, order.as_ptr(), out.as_mut_ptr()), fmi2Error);
        f.log.expect(fmi2Error, &["fmi2GetRealOutputDerivatives", "not supported", "maxOutputDerivativeOrder"]);
    }
}

// --- status inquiry -----------------------------------------------------------------------------

#[test]
fn get_status_do_step_status_is_ok_after_a_completed_step() {
    let mut f = Fmu::initialized("a");
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
    assert_eq!(f.get_status(FMI2_DO_STEP_STATUS), (fmi2OK, fmi2OK));
    // Not a kind of fmi2GetStatus.
    assert_eq!(f.get_status(FMI2_LAST_SUCCESSFUL_TIME).0, fmi2Error);
    f.log.expect(fmi2Error, &["fmi2GetStatus", "status kind 2"]);
}

#[test]
fn get_real_status_last_successful_time_follows_steps() {
    let mut f = Fmu::new("a");
    f.init(1.0, None);
    assert_eq!(f.get_real_status(FMI2_LAST_SUCCESSFUL_TIME), (fmi2OK, 1.0));
    assert_eq!(f.do_step(1.0, 0.25), fmi2OK);
    assert_eq!(f.get_real_status(FMI2_LAST_SUCCESSFUL_TIME), (fmi2OK, 1.25));
}

#[test]
fn get_boolean_status_terminated_is_false() {
    let mut f = Fmu::initialized("a");
    assert_eq!(f.get_boolean_status(FMI2_TERMINATED), (fmi2OK, FMI2_FALSE));
}

#[test]
fn get_integer_status_is_error_as_fmi2_defines_none() {
    let mut f = Fmu::initialized("a");
    assert_eq!(f.get_integer_status(FMI2_DO_STEP_STATUS).0, fmi2Error);
    f.log.expect(fmi2Error, &["fmi2GetIntegerStatus", "no Integer status"]);
}

#[test]
fn get_string_status_pending_status_is_discard() {
    let mut f = Fmu::initialized("a");
    let (s, v) = f.get_string_status(FMI2_PENDING_STATUS);
    assert_eq!(s, fmi2Discard);
    assert!(v.is_some());
}

#[test]
fn status_functions_before_initialization_are_errors() {
    let mut f = Fmu::new("a");
    let s = f.get_status(FMI2_DO_STEP_STATUS).0;
    assert_forbidden(&f, s, "fmi2GetStatus", "Instantiated");
    let s = f.get_real_status(FMI2_LAST_SUCCESSFUL_TIME).0;
    assert_forbidden(&f, s, "fmi2GetRealStatus", "Instantiated");
    let s = f.get_boolean_status(FMI2_TERMINATED).0;
    assert_forbidden(&f, s, "fmi2GetBooleanStatus", "Instantiated");
}

#[test]
fn status_functions_are_allowed_after_terminate() {
    // FMI 2.0 state table: fmi2Get*Status is allowed in stepComplete, stepFailed and terminated.
    let mut f = Fmu::initialized("a");
    assert_eq!(f.do_step(0.0, 0.5), fmi2OK);
    assert_eq!(f.terminate(), fmi2OK);
    assert_eq!(f.get_real_status(FMI2_LAST_SUCCESSFUL_TIME), (fmi2OK, 0.5), "{}", f.log.dump());
    assert_eq!(f.get_boolean_status(FMI2_TERMINATED), (fmi2OK, FMI2_FALSE));
    assert_eq!(f.get_status(FMI2_DO_STEP_STATUS).0, fmi2OK);
}

#[test]
fn status_functions_reject_null_value_pointer() {
    let f = Fmu::initialized("a");
    unsafe {
        assert_eq!(api::fmi2GetStatus(f.c, FMI2_DO_STEP_STATUS, std::ptr::null_mut()), fmi2Error);
        assert_eq!(api::fmi2GetRealStatus(f.c, FMI2_LAST_SUCCESSFUL_TIME, std::ptr::null_mut()), fmi2Error);
        assert_eq!(api::fmi2GetBooleanStatus(f.c, FMI2_TERMINATED, std::ptr::null_mut()), fmi2Error);
        assert_eq!(api::fmi2GetStringStatus(f.c, FMI2_PENDING_STATUS, std::ptr::null_mut()), fmi2Error);
    }
    f.log.expect(fmi2Error, &["fmi2GetRealStatus", "NULL"]);
}
