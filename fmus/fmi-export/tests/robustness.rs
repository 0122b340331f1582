//! Robustness of the export layer against absurd but finite input: corrupted FMU states (set and
//! deserialized), steps that do not give a representable later time, and errors/warnings after
//! `fmi2SetDebugLogging(false, 0, NULL)`.

mod model;

use fmi_export::ffi::*;
use fmi_export::instance::Snapshot;
use model::*;

/// Serialized state of an initialized instance; the model struct's first field `k` sits right
/// after the 8-byte tag (bincode writes fields in order, f64 little-endian).
fn blob_and_instance() -> (Fmu, Vec<u8>) {
    let mut f = Fmu::initialized("a");
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(f.get_state(&mut st), fmi2OK);
    let bytes = f.serialize(st);
    assert_eq!(f.free_state(&mut st), fmi2OK);
    assert_eq!(f64::from_le_bytes(bytes[8..16].try_into().unwrap()), DEFAULT_K);
    (f, bytes)
}

#[test]
fn deserializing_a_state_with_a_nan_or_out_of_range_parameter_is_refused_naming_it() {
    let (mut f, bytes) = blob_and_instance();
    for (bad, needle) in [(f64::NAN, "`k` = NaN"), (1e6, "`k` = 1000000"), (f64::INFINITY, "`k` = inf")] {
        let mut b = bytes.clone();
        b[8..16].copy_from_slice(&bad.to_le_bytes());
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(f.deserialize(&b, &mut st), fmi2Error, "{bad}");
        assert!(st.is_null());
        f.log.expect(fmi2Error, &["fmi2DeSerializeFMUstate", needle]);
    }
    // the intact blob still restores, and the instance still steps
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(f.deserialize(&bytes, &mut st), fmi2OK, "{}", f.log.dump());
    assert_eq!(f.set_state(st), fmi2OK);
    assert_eq!(f.do_step(0.1, 0.1), fmi2OK);
    assert_eq!(f.free_state(&mut st), fmi2OK);
}

#[test]
fn deserializing_a_state_with_a_non_finite_time_or_local_is_refused() {
    let (mut f, bytes) = blob_and_instance();
    // `x` (a local, no range) and the time: find them by value in the blob
    let x = f.real(vr::X);
    for (value, needle) in [(x, "`x` = NaN"), (0.1, "time = NaN")] {
        let pat = value.to_le_bytes();
        let at = (8..bytes.len() - 8).find(|&i| bytes[i..i + 8] == pat).expect("value in blob");
        let mut b = bytes.clone();
        b[at..at + 8].copy_from_slice(&f64::NAN.to_le_bytes());
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(f.deserialize(&b, &mut st), fmi2Error);
        f.log.expect(fmi2Error, &[needle]);
    }
}

#[test]
fn setting_a_corrupted_state_is_refused_and_leaves_the_instance_as_it_was() {
    let mut f = Fmu::initialized("a");
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(f.get_state(&mut st), fmi2OK);
    // corrupt the state in memory, as a stray write by the importer would
    unsafe { (*(st as *mut Snapshot<TestModel>)).model.gain = f64::NAN };
    assert_eq!(f.set_state(st), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetFMUstate", "`gain` = NaN"]);
    unsafe { (*(st as *mut Snapshot<TestModel>)).model.gain = 11.0 };
    assert_eq!(f.set_state(st), fmi2Error);
    f.log.expect(fmi2Error, &["`gain` = 11", "above max = 10"]);
    assert_eq!(f.real(vr::GAIN), DEFAULT_GAIN);
    assert_eq!(f.do_step(0.1, 0.1), fmi2OK);
    assert_eq!(f.free_state(&mut st), fmi2OK);
}

#[test]
fn a_step_too_small_to_advance_the_time_is_discarded_with_last_successful_time() {
    let mut f = Fmu::new("a");
    f.init(1e17, None);
    // 1e17 + 1 == 1e17 in f64
    assert_eq!(f.do_step(1e17, 1.0), fmi2Discard);
    f.log.expect(fmi2Discard, &["communicationStepSize = 1", "representable"]);
    assert_eq!(f.get_real_status(FMI2_LAST_SUCCESSFUL_TIME), (fmi2OK, 1e17));
    assert_eq!(f.get_boolean_status(FMI2_TERMINATED), (fmi2OK, FMI2_FALSE));
    // and an overflowing end time
    let mut g = Fmu::new("b");
    g.init(1e308, None);
    assert_eq!(g.do_step(1e308, 1e308), fmi2Discard);
    g.log.expect(fmi2Discard, &["t + h = inf"]);
}

#[test]
fn errors_and_warnings_reach_the_logger_after_debug_logging_is_switched_off() {
    let mut f = Fmu::with_logging("a", true);
    f.init(0.0, None);
    assert_eq!(f.set_debug_logging(false, &[]), fmi2OK);
    f.log.clear();
    assert_eq!(f.set_real(vr::U, f64::NAN), fmi2Error);
    assert_eq!(f.log.expect(fmi2Error, &["u = NaN"]).category, "logStatusError");
    assert_eq!(f.set_integer(vr::MODE, MODE_DISCARD), fmi2OK);
    assert_eq!(f.do_step(0.0, 0.1), fmi2Discard);
    assert_eq!(f.log.expect(fmi2Discard, &["magic mode 13"]).category, "logStatusWarning");
    assert_eq!(f.log.count_category("logCalls") + f.log.count_category("logEvents"), 0, "{}", f.log.dump());
    // switching them off by name is still possible
    assert_eq!(f.set_debug_logging(false, &["logStatusError"]), fmi2OK);
    f.log.clear();
    assert_eq!(f.set_real(vr::U, 99.0), fmi2Error);
    assert!(f.log.all().is_empty(), "{}", f.log.dump());
}

#[test]
fn get_real_never_returns_nan_with_ok() {
    let mut f = Fmu::initialized("a");
    // what a failed initialization or evaluation can leave behind in the Error state
    unsafe {
        let inst = &mut *(f.c as *mut fmi_export::Instance<TestModel>);
        inst.snap.model.x = f64::NAN;
        inst.snap.state = fmi_export::instance::FsmState::Error;
    }
    let (s, _) = f.get_reals(&[vr::Y, vr::X]);
    assert_eq!(s, fmi2Error);
    f.log.expect(fmi2Error, &["fmi2GetReal", "`x` = NaN"]);
    // finite values are still readable in the Error state
    assert_eq!(f.get_reals(&[vr::Y]).0, fmi2OK);
}
