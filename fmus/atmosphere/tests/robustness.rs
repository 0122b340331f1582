//! Absurd but finite steps through the FMI entry points: a 1e300 s step returned fmi2OK with NaN
//! Sun outputs; now the FMU goes to the end of the defined time range and ends there
//! (fmi2Discard, fmi2Terminated, fmi2LastSuccessfulTime at the end of year 6000).

use fmi_export::ffi::fmi2Status::*;
use fmi_export::testing::Harness;
use Atmosphere::Atmosphere as Model;

const OUTPUTS: [&str; 6] =
    ["sun_azimuth", "sun_elevation", "sun_vector_z", "direct_normal_irradiance", "air_density", "ground_temperature"];

#[test]
fn a_step_past_the_defined_time_range_ends_the_simulation_at_its_end() {
    let (_, hi) = Model::default().valid_time_range().unwrap();
    // 2026-06-21 to 6001-01-01: 3974.5 years of 365.2425 days
    assert!((hi / 86400.0 / 365.2425 - 3974.53).abs() < 0.01, "{hi}");
    for h in [1e12, 1e300, f64::MAX] {
        let mut f = Harness::new(Atmosphere::__fmi2_export::table());
        f.init(0.0);
        assert_eq!(f.do_step(0.0, 60.0), fmi2OK);
        assert_eq!(f.do_step(60.0, h), fmi2Discard, "{}", f.log_text());
        assert!(f.log_text().contains("Sun position is not defined"), "{}", f.log_text());
        assert_eq!(f.terminated(), (fmi2OK, true));
        assert_eq!(f.last_successful_time(), (fmi2OK, hi));
        for n in OUTPUTS {
            let x = f.real(n);
            assert!(x.is_finite(), "{n} = {x}");
        }
        assert_eq!(f.terminate(), fmi2OK);
    }
}

#[test]
fn long_steps_inside_the_range_stay_finite_and_match_the_same_time_reached_in_steps() {
    let mut a = Harness::new(Atmosphere::__fmi2_export::table());
    a.init(0.0);
    assert_eq!(a.do_step(0.0, 1e10), fmi2OK, "{}", a.log_text());
    let mut b = Harness::new(Atmosphere::__fmi2_export::table());
    b.init(0.0);
    assert_eq!(b.do_step(0.0, 5e9), fmi2OK);
    assert_eq!(b.do_step(5e9, 5e9), fmi2OK);
    for n in OUTPUTS {
        let (x, y) = (a.real(n), b.real(n));
        assert!(x.is_finite() && x == y, "{n}: {x} vs {y}");
    }
    assert_eq!(a.terminated(), (fmi2OK, false));
}

#[test]
fn a_start_time_outside_the_range_is_refused_at_initialization() {
    let mut f = Harness::new(Atmosphere::__fmi2_export::table());
    assert_eq!(f.setup(1e300, None), fmi2OK);
    assert_eq!(f.enter_init(), fmi2OK);
    assert_eq!(f.exit_init(), fmi2Error);
    assert!(f.log_text().contains("start time 1e300 s is outside the years -2000 to 6000"), "{}", f.log_text());
}
