//! fmi2DoStep: step size and communication point checks, stopTime, the model's Discard and
//! Error, panics caught as fmi2Fatal, and the exactness of the test model.

mod model;

use fmi_export::ffi::*;
use model::*;

#[test]
fn steps_follow_the_exact_solution() {
    let mut f = Fmu::initialized("a");
    assert_eq!(f.set_real(vr::U, 2.0), fmi2OK);
    let mut t = 0.0;
    for _ in 0..20 {
        assert_eq!(f.do_step(t, 0.05), fmi2OK);
        t += 0.05;
    }
    let x = f.real(vr::X);
    assert!((x - exact_x(DEFAULT_X0, DEFAULT_K, 2.0, 1.0)).abs() < 1e-13, "x = {x}");
    assert_eq!(f.real(vr::Y), DEFAULT_GAIN * x + 2.0);
    assert_eq!(f.integer(vr::STEPS), 20);
}

#[test]
fn negative_zero_nan_and_infinite_step_sizes_are_errors() {
    let mut f = Fmu::initialized("a");
    for h in [-0.1, 0.0, -0.0, f64::NAN, f64::INFINITY] {
        f.log.clear();
        assert_eq!(f.do_step(0.0, h), fmi2Error, "h = {h}");
        f.log.expect(fmi2Error, &["fmi2DoStep", &format!("communicationStepSize = {h}"), "positive"]);
    }
    // None of them changed the state or time.
    assert_eq!(f.integer(vr::STEPS), 0);
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
}

#[test]
fn communication_point_not_matching_fmu_time_is_error() {
    let mut f = Fmu::initialized("a");
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
    assert_eq!(f.do_step(0.2, 0.1), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2DoStep", "currentCommunicationPoint = 0.2", "FMU time 0.1"]);
    assert_eq!(f.do_step(0.0, 0.1), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2DoStep", "currentCommunicationPoint = 0", "FMU time 0.1"]);
    assert_eq!(f.do_step(f64::NAN, 0.1), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2DoStep", "currentCommunicationPoint = NaN"]);
    assert_eq!(f.integer(vr::STEPS), 1);
    assert_eq!(f.do_step(0.1, 0.1), fmi2OK, "{}", f.log.dump());
}

#[test]
fn communication_point_with_one_ulp_rounding_noise_is_accepted() {
    let mut f = Fmu::initialized("a");
    // After one step of 0.1 the FMU time is exactly 0.1; the importer may have 0.1 +/- 1 ulp.
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
    let up = f64::from_bits(0.1f64.to_bits() + 1);
    assert_eq!(f.do_step(up, 0.1), fmi2OK, "{}", f.log.dump());
    // FMU time is now up + 0.1; the importer's accumulated sum differs by rounding.
    let (_, t) = f.get_real_status(FMI2_LAST_SUCCESSFUL_TIME);
    let down = f64::from_bits(t.to_bits() - 1);
    assert_eq!(f.do_step(down, 0.1), fmi2OK, "{}", f.log.dump());
    // Ten times 0.1 accumulated != 1.0 exactly, but must be accepted against a t = 1.0 grid.
    let mut g = Fmu::initialized("b");
    let mut t = 0.0;
    for i in 0..10 {
        assert_eq!(g.do_step(t, 0.1), fmi2OK, "step {i}");
        t += 0.1;
    }
    assert_ne!(t, 1.0);
    assert_eq!(g.do_step(1.0, 0.1), fmi2OK, "{}", g.log.dump());
}

#[test]
fn step_past_stop_time_is_error_when_stop_time_defined() {
    let mut f = Fmu::new("a");
    f.init(0.0, Some(0.25));
    assert_eq!(f.do_step(0.0, 0.2), fmi2OK);
    assert_eq!(f.do_step(0.2, 0.1), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2DoStep", "past the stopTime 0.25"]);
    // Landing exactly on stopTime (with rounding) is fine.
    assert_eq!(f.do_step(0.2, 0.05), fmi2OK, "{}", f.log.dump());
    assert_eq!(f.do_step(0.25, 0.01), fmi2Error);
}

#[test]
fn no_stop_time_means_no_limit() {
    let mut f = Fmu::new("a");
    f.init(0.0, None);
    assert_eq!(f.do_step(0.0, 1e6), fmi2OK);
}

#[test]
fn model_discard_gives_discard_and_step_failed_state() {
    let mut f = Fmu::initialized("a");
    assert_eq!(f.set_real(vr::U, 1.0), fmi2OK);
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
    assert_eq!(f.do_step(0.1, 0.1), fmi2OK);
    let good = f.get_reals(&[vr::X, vr::Y]).1;
    assert_eq!(f.set_integer(vr::MODE, MODE_DISCARD), fmi2OK);
    assert_eq!(f.do_step(0.2, 0.1), fmi2Discard);
    f.log.expect(fmi2Discard, &["fmi2DoStep", "t = 0.2", "magic mode 13"]);

    // Last successful time is the end of the last good step.
    let (s, t) = f.get_real_status(FMI2_LAST_SUCCESSFUL_TIME);
    assert_eq!(s, fmi2OK);
    assert!((t - 0.2).abs() < 1e-15, "t = {t}");
    assert_eq!(f.get_status(FMI2_DO_STEP_STATUS), (fmi2OK, fmi2Discard));
    // The failed step left the last good state in place.
    assert_eq!(f.get_reals(&[vr::X, vr::Y]).1, good);
    assert_eq!(f.integer(vr::STEPS), 2);
    // StepFailed: DoStep and Set forbidden.
    assert_eq!(f.do_step(0.2, 0.1), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2DoStep", "not allowed", "StepFailed"]);
    assert_eq!(f.set_integer(vr::MODE, 0), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetInteger", "not allowed", "StepFailed"]);
    // Terminate allowed.
    assert_eq!(f.terminate(), fmi2OK, "{}", f.log.dump());
}

#[test]
fn model_discard_state_can_be_left_by_restoring_an_fmu_state() {
    let mut f = Fmu::initialized("a");
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(f.get_state(&mut st), fmi2OK);
    assert_eq!(f.set_integer(vr::MODE, MODE_DISCARD), fmi2OK);
    assert_eq!(f.do_step(0.0, 0.1), fmi2Discard);
    assert_eq!(f.set_state(st), fmi2OK);
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
    assert_eq!(f.free_state(&mut st), fmi2OK);
}

#[test]
fn model_error_gives_error_and_error_state() {
    let mut f = Fmu::initialized("a");
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
    let good = f.real(vr::X);
    assert_eq!(f.set_integer(vr::MODE, MODE_ERROR), fmi2OK);
    assert_eq!(f.do_step(0.1, 0.1), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2DoStep", "t = 0.1", "magic mode 99", "model broken"]);
    // Error state: Get allowed, DoStep/Set not, Reset allowed.
    assert_eq!(f.real(vr::X), good);
    assert_eq!(f.do_step(0.2, 0.1), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2DoStep", "not allowed", "Error"]);
    assert_eq!(f.set_real(vr::U, 1.0), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetReal", "not allowed", "Error"]);
    assert_eq!(f.reset(), fmi2OK);
    f.init(0.0, None);
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
}

#[test]
fn panic_in_do_step_gives_fatal_then_every_call_is_error_and_free_works() {
    let mut f = Fmu::initialized("panicky");
    assert_eq!(f.set_integer(vr::MODE, MODE_PANIC), fmi2OK);
    assert_eq!(f.do_step(0.0, 0.1), fmi2Fatal);
    let e = f.log.expect(fmi2Fatal, &["fmi2DoStep", "panic", "magic mode 666"]);
    assert_eq!(e.instance, "panicky");
    assert_eq!(e.category, "logStatusError");

    // Nothing but fmi2FreeInstance is allowed after fmi2Fatal.
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(f.do_step(0.0, 0.1), fmi2Error);
    assert_eq!(f.get_reals(&[vr::X]).0, fmi2Error);
    assert_eq!(f.set_integer(vr::MODE, 0), fmi2Error);
    assert_eq!(f.get_status(FMI2_DO_STEP_STATUS).0, fmi2Error);
    assert_eq!(f.get_real_status(FMI2_LAST_SUCCESSFUL_TIME).0, fmi2Error);
    assert_eq!(f.get_state(&mut st), fmi2Error);
    assert!(st.is_null());
    assert_eq!(f.set_debug_logging(true, &[]), fmi2Error);
    assert_eq!(f.terminate(), fmi2Error);
    assert_eq!(f.reset(), fmi2Error);
    assert_eq!(f.cancel_step(), fmi2Error);
    // Drop calls fmi2FreeInstance.
    drop(f);
    // Other instances are not affected.
    let mut g = Fmu::initialized("healthy");
    assert_eq!(g.do_step(0.0, 0.1), fmi2OK);
}
