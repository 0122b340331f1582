//! Absurd but finite input through the FMI entry points: huge steps and corrupted serialized
//! states give fmi2Discard / fmi2Error, never fmi2Fatal (a 1e300 step panicked in `f64::clamp`).

use fmi_export::ffi::fmi2Status::*;
use fmi_export::testing::Harness;
use AzimuthDrive::AzimuthDrive as Model;

fn started(mode: i32) -> Harness<Model> {
    let mut f = Harness::new(AzimuthDrive::__fmi2_export::table());
    assert_eq!(f.set_integer("mode", mode), fmi2OK);
    f.init(0.0);
    f
}

#[test]
fn huge_steps_are_discarded_in_both_modes() {
    for mode in [0, 1] {
        for h in [1e4, 1e10, 1e300, f64::MAX] {
            let mut f = started(mode);
            assert_eq!(f.set_real("torque_demand", 1e4), fmi2OK);
            assert_eq!(f.do_step(0.0, 0.01), fmi2OK, "{}", f.log_text());
            let az = f.real("azimuth");
            let s = f.do_step(0.01, h);
            if mode == 0 && h <= 1e4 {
                // the closed form of the pure-torque model is O(1) work
                assert_eq!(s, fmi2OK, "{}", f.log_text());
                continue;
            }
            assert_eq!(s, fmi2Discard, "mode {mode}, h = {h}: {}", f.log_text());
            assert_eq!(f.last_successful_time(), (fmi2OK, 0.01));
            assert_eq!(f.real("azimuth"), az);
            if mode == 1 {
                assert!(f.log_text().contains("internal steps"), "{}", f.log_text());
            }
        }
    }
}

#[test]
fn corrupted_serialized_states_are_refused() {
    let mut f = Harness::new(AzimuthDrive::__fmi2_export::table());
    assert_eq!(f.set_real("inertia", 3.25e7), fmi2OK);
    f.init(0.0);
    assert_eq!(f.set_real("torque_demand", 5e3), fmi2OK);
    assert_eq!(f.do_step(0.0, 0.05), fmi2OK);
    let st = f.get_state();
    let blob = f.serialize(st);
    f.free_state(st);
    let pat = 3.25e7f64.to_le_bytes();
    let hits: Vec<usize> = (8..blob.len() - 8).filter(|&i| blob[i..i + 8] == pat).collect();
    // the declared parameter and the drive's copy of it
    assert_eq!(hits.len(), 2, "{hits:?}");
    for (k, &at) in hits.iter().enumerate() {
        for bad in [f64::NAN, -1.0, 0.0] {
            let mut b = blob.clone();
            b[at..at + 8].copy_from_slice(&bad.to_le_bytes());
            f.clear_log();
            let (s, _) = f.deserialize(&b);
            assert_eq!(s, fmi2Error, "copy {k}, {bad}: {}", f.log_text());
            let needle = if k == 0 { "`inertia`" } else { "internal drive parameters" };
            assert!(f.log_text().contains(needle), "{}", f.log_text());
        }
    }
    // a NaN in the drive state (the last f64 before the trailing fields is hard to find by value;
    // set the azimuth through a state pointer instead)
    let st = f.get_state();
    let mut b = f.serialize(st);
    let az = f.real("azimuth");
    let pat = az.to_le_bytes();
    let hits: Vec<usize> = (8..b.len() - 8).filter(|&i| b[i..i + 8] == pat).collect();
    let at = *hits.last().unwrap();
    b[at..at + 8].copy_from_slice(&f64::NAN.to_le_bytes());
    let (s, _) = f.deserialize(&b);
    assert_eq!(s, fmi2Error, "{}", f.log_text());
    f.free_state(st);
    // the instance is untouched and still steps
    assert_eq!(f.do_step(0.05, 0.05), fmi2OK, "{}", f.log_text());
}

/// `mode` is an FMI Integer whose values are `DriveMode`'s: a value outside them is refused by
/// `fmi2SetInteger` with a message naming the variable, the value and the variants.
#[test]
fn a_mode_outside_the_variants_is_refused_naming_them() {
    let mut f = Harness::new(AzimuthDrive::__fmi2_export::table());
    assert_eq!(f.set_integer("mode", 2), fmi2Error);
    let log = f.log_text();
    assert!(log.contains("mode = 2") && log.contains("the variants: 0 (PureTorque), 1 (FansAndWheel)"), "{log}");
}
