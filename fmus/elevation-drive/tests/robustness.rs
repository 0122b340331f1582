//! Absurd but finite steps through the FMI entry points: a 1e47 s step never returned (the matrix
//! exponential of the exact discretisation); steps beyond the stated bound are now discarded.

use fmi_export::ffi::fmi2Status::*;
use fmi_export::testing::Harness;
use ElevationDrive::ElevationDrive as Model;

#[test]
fn huge_steps_return_quickly_with_a_discard() {
    for h in [1e10, 1e20, 8.856475463665232e47, 1e300, f64::MAX] {
        let mut f = Harness::new(ElevationDrive::__fmi2_export::table());
        f.init(0.0);
        assert_eq!(f.set_real("voltage", 24.0), fmi2OK);
        assert_eq!(f.do_step(0.0, 0.01), fmi2OK);
        let a = f.real("angle");
        let s = f.do_step(0.01, h);
        assert_eq!(s, fmi2Discard, "h = {h}: {}", f.log_text());
        assert_eq!(f.last_successful_time(), (fmi2OK, 0.01));
        assert_eq!(f.real("angle"), a);
    }
}

#[test]
fn long_steps_within_the_bound_are_exact() {
    // the exact discretisation does not depend on how the time is cut into steps
    let mut a = Harness::<Model>::new(ElevationDrive::__fmi2_export::table());
    let mut b = Harness::<Model>::new(ElevationDrive::__fmi2_export::table());
    for f in [&mut a, &mut b] {
        f.init(0.0);
        assert_eq!(f.set_real("voltage", 12.0), fmi2OK);
    }
    assert_eq!(a.do_step(0.0, 1e5), fmi2OK, "{}", a.log_text());
    for k in 0..10 {
        assert_eq!(b.do_step(k as f64 * 1e4, 1e4), fmi2OK);
    }
    let (x, y) = (a.real("rate"), b.real("rate"));
    assert!((x - y).abs() <= 1e-9 * x.abs().max(1e-12), "{x} vs {y}");
}
