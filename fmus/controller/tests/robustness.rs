//! Corrupted serialized states through the FMI entry points: a NaN or out-of-range parameter in
//! a blob made the next step panic (`f64::clamp` with a NaN or inverted bound, fmi2Fatal); the
//! state is now refused with fmi2Error naming the variable and value.

use fmi_export::ffi::fmi2Status::*;
use fmi_export::testing::Harness;

#[test]
fn corrupted_parameters_in_a_serialized_state_are_refused() {
    let mut f = Harness::new(Controller::__fmi2_export::table());
    assert_eq!(f.set_real("torque_limit", 71_234.5), fmi2OK);
    assert_eq!(f.set_real("elevation_voltage_limit", 47.125), fmi2OK);
    f.init(0.0);
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
    let st = f.get_state();
    let blob = f.serialize(st);
    f.free_state(st);
    let find = |x: f64| {
        let p = x.to_le_bytes();
        (8..blob.len() - 8).find(|&i| blob[i..i + 8] == p).unwrap()
    };
    for (value, bad, needle) in [
        (71_234.5, f64::NAN, "`torque_limit` = NaN"),
        (71_234.5, -5.0, "`torque_limit` = -5"),
        (47.125, f64::NAN, "`elevation_voltage_limit` = NaN"),
        (47.125, -1.0, "`elevation_voltage_limit` = -1"),
    ] {
        let at = find(value);
        let mut b = blob.clone();
        b[at..at + 8].copy_from_slice(&bad.to_le_bytes());
        f.clear_log();
        let (s, st) = f.deserialize(&b);
        assert_eq!(s, fmi2Error, "{needle}: {}", f.log_text());
        assert!(st.is_null());
        assert!(f.log_text().contains(needle), "{needle}: {}", f.log_text());
    }
    assert_eq!(f.do_step(0.1, 0.1), fmi2OK, "{}", f.log_text());
}
