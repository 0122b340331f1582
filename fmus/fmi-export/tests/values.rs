//! Value access: value references, types, causality/variability rules, ranges, non-finite
//! values, atomicity of rejected multi-value sets, Booleans, Strings and NULL arrays.

mod model;

use fmi_export::ffi::*;
use model::*;

#[test]
fn start_values_are_readable_in_initialization_mode() {
    let mut f = Fmu::new("a");
    assert_eq!(f.enter_init(), fmi2OK);
    let (s, v) = f.get_reals(&[vr::K, vr::GAIN, vr::U, vr::PI, vr::X0, vr::TAU, vr::X, vr::Y]);
    assert_eq!(s, fmi2OK, "{}", f.log.dump());
    assert_eq!(
        v,
        vec![
            DEFAULT_K,
            DEFAULT_GAIN,
            0.0,
            PI_VALUE,
            DEFAULT_X0,
            1.0 / DEFAULT_K,
            DEFAULT_X0,
            DEFAULT_GAIN * DEFAULT_X0
        ]
    );
    assert_eq!(f.get_integers(&[vr::MODE, vr::STEPS]), (fmi2OK, vec![0, 0]));
    assert_eq!(f.get_booleans(&[vr::ENABLED]), (fmi2OK, vec![FMI2_TRUE]));
    assert_eq!(f.get_strings(&[vr::LABEL]), (fmi2OK, vec![Some(DEFAULT_LABEL.to_string())]));
}

#[test]
fn unknown_value_reference_is_error_naming_it() {
    let mut f = Fmu::initialized("a");
    let (s, _) = f.get_reals(&[vr::Y, 999]);
    assert_eq!(s, fmi2Error);
    f.log.expect(fmi2Error, &["fmi2GetReal", "unknown value reference 999"]);
    assert_eq!(f.set_real(12345, 1.0), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetReal", "unknown value reference 12345"]);
    assert_eq!(f.set_integer(unknown_vr(), 1), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetInteger", &format!("unknown value reference {}", unknown_vr())]);
    // The instance is still fine.
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
}

#[test]
fn wrong_type_access_is_error_naming_variable_and_types() {
    let mut f = Fmu::initialized("a");
    let (s, _) = f.get_integers(&[vr::Y]);
    assert_eq!(s, fmi2Error);
    f.log.expect(fmi2Error, &["fmi2GetInteger", "`y`", "Real", "Integer"]);
    let (s, _) = f.get_reals(&[vr::MODE]);
    assert_eq!(s, fmi2Error);
    f.log.expect(fmi2Error, &["fmi2GetReal", "`mode`", "Integer"]);
    let (s, _) = f.get_booleans(&[vr::U]);
    assert_eq!(s, fmi2Error);
    f.log.expect(fmi2Error, &["fmi2GetBoolean", "`u`"]);
    let (s, _) = f.get_strings(&[vr::K]);
    assert_eq!(s, fmi2Error);
    f.log.expect(fmi2Error, &["fmi2GetString", "`k`"]);
    assert_eq!(f.set_integer(vr::U, 1), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetInteger", "`u`", "Real"]);
    assert_eq!(f.set_real(vr::ENABLED, 1.0), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetReal", "`enabled`", "Boolean"]);
    assert_eq!(f.set_strings(&[vr::GAIN], &["2"]), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetString", "`gain`"]);
    assert_eq!(f.real(vr::GAIN), DEFAULT_GAIN);
}

#[test]
fn write_to_output_is_error_naming_variable() {
    let mut f = Fmu::new("a");
    assert_eq!(f.set_real(vr::Y, 1.0), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetReal", "`y`", "output"]);
    f.init(0.0, None);
    assert_eq!(f.set_real(vr::Y, 1.0), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetReal", "`y`", "output"]);
    assert_eq!(f.set_integer(vr::STEPS, 10), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetInteger", "`steps`", "output"]);
    assert_eq!(f.real(vr::Y), DEFAULT_GAIN * DEFAULT_X0);
    assert_eq!(f.integer(vr::STEPS), 0);
}

#[test]
fn write_to_calculated_parameter_is_error_naming_variable() {
    let mut f = Fmu::new("a");
    assert_eq!(f.set_real(vr::TAU, 3.0), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetReal", "`tau`", "calculatedParameter"]);
    f.init(0.0, None);
    assert_eq!(f.real(vr::TAU), 1.0 / DEFAULT_K);
}

#[test]
fn write_to_constant_is_error_naming_variable() {
    let mut f = Fmu::new("a");
    assert_eq!(f.set_real(vr::PI, 3.0), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetReal", "`pi`", "constant"]);
    f.init(0.0, None);
    assert_eq!(f.set_real(vr::PI, 3.0), fmi2Error);
    assert_eq!(f.real(vr::PI), PI_VALUE);
}

#[test]
fn write_to_calculated_local_state_is_error_naming_variable() {
    let mut f = Fmu::new("a");
    assert_eq!(f.set_real(vr::X, 3.0), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetReal", "`x`", "Instantiated"]);
}

#[test]
fn real_input_outside_min_max_is_error_with_name_and_value() {
    let mut f = Fmu::initialized("a");
    assert_eq!(f.set_real(vr::U, 5.5), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetReal", "u = 5.5", "above max = 5"]);
    assert_eq!(f.set_real(vr::U, -7.25), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetReal", "u = -7.25", "below min = -5"]);
    assert_eq!(f.real(vr::U), 0.0);
    // Bounds are inclusive.
    assert_eq!(f.set_real(vr::U, 5.0), fmi2OK);
    assert_eq!(f.set_real(vr::U, -5.0), fmi2OK);
    assert_eq!(f.real(vr::U), -5.0);
}

#[test]
fn parameter_outside_min_max_is_error_with_name_and_value() {
    let mut f = Fmu::new("a");
    assert_eq!(f.set_real(vr::K, 0.0), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetReal", "k = 0.0", "below min = 0.01"]);
    assert_eq!(f.set_real(vr::K, 1e3), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetReal", "k = 1000.0", "above max = 100"]);
    f.init(0.0, None);
    assert_eq!(f.set_real(vr::GAIN, 10.5), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetReal", "gain = 10.5", "above max = 10"]);
    assert_eq!(f.real(vr::K), DEFAULT_K);
    assert_eq!(f.real(vr::GAIN), DEFAULT_GAIN);
}

#[test]
fn nan_and_infinities_are_rejected_with_name_and_value() {
    let mut f = Fmu::initialized("a");
    assert_eq!(f.set_real(vr::U, f64::NAN), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetReal", "u = NaN", "not finite"]);
    assert_eq!(f.set_real(vr::U, f64::INFINITY), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetReal", "u = inf", "not finite"]);
    assert_eq!(f.set_real(vr::GAIN, f64::NEG_INFINITY), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetReal", "gain = -inf", "not finite"]);
    assert_eq!(f.real(vr::U), 0.0);
    assert_eq!(f.real(vr::GAIN), DEFAULT_GAIN);
    // Outputs stayed finite and stepping works.
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
    assert!(f.real(vr::Y).is_finite());
}

#[test]
fn multi_value_set_real_with_one_bad_value_writes_none_of_them() {
    let mut f = Fmu::new("a");
    // Last value bad: the earlier, valid ones must not be written either.
    let s = f.set_reals(&[vr::K, vr::GAIN, vr::X0, vr::U], &[3.0, 4.0, 5.0, f64::NAN]);
    assert_eq!(s, fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetReal", "u = NaN"]);
    // Bad value in the middle.
    let s = f.set_reals(&[vr::K, vr::GAIN, vr::X0], &[3.0, 99.0, 5.0]);
    assert_eq!(s, fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetReal", "gain = 99.0", "above max"]);
    // Forbidden variable at the end.
    let s = f.set_reals(&[vr::K, vr::Y], &[3.0, 1.0]);
    assert_eq!(s, fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetReal", "`y`"]);
    // Unknown vr at the end.
    let s = f.set_reals(&[vr::K, 777], &[3.0, 1.0]);
    assert_eq!(s, fmi2Error);

    f.init(0.0, None);
    let (s, v) = f.get_reals(&[vr::K, vr::GAIN, vr::X0, vr::U]);
    assert_eq!(s, fmi2OK);
    assert_eq!(v, vec![DEFAULT_K, DEFAULT_GAIN, DEFAULT_X0, 0.0]);

    // The same after initialization, for inputs and tunables.
    let s = f.set_reals(&[vr::U, vr::GAIN, vr::U], &[1.0, 2.5, f64::INFINITY]);
    assert_eq!(s, fmi2Error);
    let (_, v) = f.get_reals(&[vr::U, vr::GAIN]);
    assert_eq!(v, vec![0.0, DEFAULT_GAIN]);
    // A good multi-value set writes all.
    assert_eq!(f.set_reals(&[vr::U, vr::GAIN], &[1.0, 2.5]), fmi2OK);
    let (_, v) = f.get_reals(&[vr::U, vr::GAIN]);
    assert_eq!(v, vec![1.0, 2.5]);
}

#[test]
fn set_value_count_zero_is_ok_and_null_arrays_with_n_zero_are_accepted() {
    let f = Fmu::initialized("a");
    unsafe {
        assert_eq!(api::fmi2SetReal(f.c, std::ptr::null(), 0, std::ptr::null()), fmi2OK);
        assert_eq!(api::fmi2GetReal(f.c, std::ptr::null(), 0, std::ptr::null_mut()), fmi2OK);
        assert_eq!(api::fmi2GetString(f.c, std::ptr::null(), 0, std::ptr::null_mut()), fmi2OK);
    }
}

#[test]
fn null_arrays_with_n_greater_than_zero_are_rejected() {
    let f = Fmu::initialized("a");
    let vr = [vr::U];
    let r = [1.0];
    let mut ro = [0.0];
    let i = [1];
    let mut io = [0];
    let mut so: [fmi2String; 1] = [std::ptr::null()];
    use std::ptr::{null, null_mut as nullm};
    unsafe {
        assert_eq!(api::fmi2SetReal(f.c, null(), 1, r.as_ptr()), fmi2Error);
        assert_eq!(api::fmi2SetReal(f.c, vr.as_ptr(), 1, null()), fmi2Error);
        f.log.expect(fmi2Error, &["fmi2SetReal", "NULL array"]);
        assert_eq!(api::fmi2GetReal(f.c, null(), 1, ro.as_mut_ptr()), fmi2Error);
        assert_eq!(api::fmi2GetReal(f.c, vr.as_ptr(), 1, nullm()), fmi2Error);
        f.log.expect(fmi2Error, &["fmi2GetReal", "NULL array"]);
        assert_eq!(api::fmi2SetInteger(f.c, vr.as_ptr(), 1, null()), fmi2Error);
        f.log.expect(fmi2Error, &["fmi2SetInteger", "NULL array"]);
        assert_eq!(api::fmi2GetInteger(f.c, null(), 1, io.as_mut_ptr()), fmi2Error);
        f.log.expect(fmi2Error, &["fmi2GetInteger", "NULL array"]);
        assert_eq!(api::fmi2SetBoolean(f.c, null(), 1, i.as_ptr()), fmi2Error);
        f.log.expect(fmi2Error, &["fmi2SetBoolean", "NULL array"]);
        assert_eq!(api::fmi2GetBoolean(f.c, vr.as_ptr(), 1, nullm()), fmi2Error);
        f.log.expect(fmi2Error, &["fmi2GetBoolean", "NULL array"]);
        assert_eq!(api::fmi2SetString(f.c, vr.as_ptr(), 1, null()), fmi2Error);
        f.log.expect(fmi2Error, &["fmi2SetString", "NULL array"]);
        assert_eq!(api::fmi2GetString(f.c, null(), 1, so.as_mut_ptr()), fmi2Error);
        f.log.expect(fmi2Error, &["fmi2GetString", "NULL array"]);
    }
}

#[test]
fn integer_input_round_trips() {
    let mut f = Fmu::initialized("a");
    assert_eq!(f.set_integer(vr::MODE, -42), fmi2OK);
    assert_eq!(f.integer(vr::MODE), -42);
    assert_eq!(f.set_integer(vr::MODE, i32::MAX), fmi2OK);
    assert_eq!(f.integer(vr::MODE), i32::MAX);
}

#[test]
fn boolean_other_than_zero_or_one_is_rejected() {
    let mut f = Fmu::initialized("a");
    assert_eq!(f.set_boolean_raw(vr::ENABLED, 2), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetBoolean", "enabled = 2", "fmi2True"]);
    assert_eq!(f.set_boolean_raw(vr::ENABLED, -1), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetBoolean", "enabled = -1"]);
    assert_eq!(f.get_booleans(&[vr::ENABLED]), (fmi2OK, vec![FMI2_TRUE]));
    assert_eq!(f.set_boolean_raw(vr::ENABLED, FMI2_FALSE), fmi2OK);
    assert_eq!(f.get_booleans(&[vr::ENABLED]), (fmi2OK, vec![FMI2_FALSE]));
    assert_eq!(f.set_boolean_raw(vr::ENABLED, FMI2_TRUE), fmi2OK);
    assert_eq!(f.get_booleans(&[vr::ENABLED]), (fmi2OK, vec![FMI2_TRUE]));
}

#[test]
fn boolean_input_affects_outputs_immediately() {
    let mut f = Fmu::initialized("a");
    assert_eq!(f.set_real(vr::U, 2.0), fmi2OK);
    assert_eq!(f.real(vr::Y), DEFAULT_GAIN * DEFAULT_X0 + 2.0);
    assert_eq!(f.set_boolean_raw(vr::ENABLED, FMI2_FALSE), fmi2OK);
    assert_eq!(f.real(vr::Y), DEFAULT_GAIN * DEFAULT_X0);
}

#[test]
fn strings_round_trip_through_set_string_and_get_string() {
    let mut f = Fmu::new("a");
    for s in ["hello", "", "Ünïcødé ✓ 100% \"quoted\"", &"long".repeat(1000)] {
        assert_eq!(f.set_strings(&[vr::LABEL], &[s]), fmi2OK, "{}", f.log.dump());
        assert_eq!(f.enter_init(), fmi2OK);
        assert_eq!(f.get_strings(&[vr::LABEL]), (fmi2OK, vec![Some(s.to_string())]));
        assert_eq!(f.reset(), fmi2OK);
    }
    assert_eq!(f.set_strings(&[vr::LABEL], &["final"]), fmi2OK);
    f.init(0.0, None);
    // The same vr twice in one call; both pointers valid at once.
    assert_eq!(f.get_strings(&[vr::LABEL, vr::LABEL]), (fmi2OK, vec![Some("final".into()), Some("final".into())]));
}

#[test]
fn set_string_with_null_element_is_rejected_and_writes_nothing() {
    let mut f = Fmu::new("a");
    let vrs = [vr::LABEL, vr::LABEL];
    let vals: [fmi2String; 2] = [c"first".as_ptr(), std::ptr::null()];
    assert_eq!(unsafe { api::fmi2SetString(f.c, vrs.as_ptr(), 2, vals.as_ptr()) }, fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetString", "NULL"]);
    f.init(0.0, None);
    assert_eq!(f.get_strings(&[vr::LABEL]).1[0].as_deref(), Some(DEFAULT_LABEL));
}

#[test]
fn input_set_in_initialization_mode_is_used_at_exit() {
    let mut f = Fmu::new("a");
    assert_eq!(f.set_real(vr::X0, 3.0), fmi2OK);
    assert_eq!(f.enter_init(), fmi2OK);
    assert_eq!(f.set_real(vr::U, 1.0), fmi2OK);
    assert_eq!(f.set_real(vr::GAIN, 0.5), fmi2OK);
    assert_eq!(f.exit_init(), fmi2OK);
    assert_eq!(f.real(vr::X), 3.0);
    assert_eq!(f.real(vr::Y), 0.5 * 3.0 + 1.0);
}
