//! Tests of the Atmosphere FMU's model through the `FmuModel` trait and its public fields.
use ::Atmosphere as fmu;
use fmi_export::testing::with;
use fmi_export::{FmuModel, NoLog};
use fmu::*;

/// ISA air, the westerly and FMU time 0 at midnight: what these tests are written against
/// (the start values are the midsummer-noon operating point instead).
fn isa_midnight() -> Atmosphere {
    with(Atmosphere::default(), |it| {
        it.start_hour = 0;
        it.air_model = 0;
        it.wind_from_direction_deg = 270.0;
    })
}

fn outputs(m: &Atmosphere) -> Vec<f64> {
    vec![
        m.sun_azimuth,
        m.sun_elevation,
        m.sun_vector_x,
        m.sun_vector_y,
        m.sun_vector_z,
        m.direct_normal_irradiance,
        m.diffuse_irradiance,
        m.reflected_irradiance,
        m.extraterrestrial_irradiance,
        m.air_temperature,
        m.air_pressure,
        m.air_density,
        m.relative_humidity,
        m.wind_speed,
        m.wind_direction,
        m.dynamic_pressure,
        m.ground_temperature,
        m.ground_ir_flux,
        m.sky_temperature,
    ]
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}
#[test]
fn midsummer_noon_elevation() {
    let mut m = with(isa_midnight(), |it| {
        it.start_hour = 12;
    });
    m.initialize(0.0, &mut NoLog).unwrap();
    let el = m.sun_elevation.to_degrees();
    assert!((el - 62.5).abs() < 0.3, "elevation {el}");
    assert!(m.direct_normal_irradiance > 1000.0);
    let v = [m.sun_vector_x, m.sun_vector_y, m.sun_vector_z];
    assert!(((v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt() - 1.0).abs() < 1e-12);
    assert!((v[2] - m.sun_elevation.sin()).abs() < 1e-12);
    assert!((m.air_temperature - 249.15).abs() < 1e-9);
}

#[test]
fn steps_compose() {
    let mut a = isa_midnight();
    a.initialize(0.0, &mut NoLog).unwrap();
    let mut b = a.clone();
    a.do_step(0.0, 3600.0, &mut NoLog).unwrap();
    a.do_step(3600.0, 3600.0, &mut NoLog).unwrap();
    b.do_step(0.0, 7200.0, &mut NoLog).unwrap();
    assert_eq!(bits(&outputs(&a)), bits(&outputs(&b)));
}

#[test]
fn gust_input_feeds_through() {
    let mut m = isa_midnight();
    m.initialize(0.0, &mut NoLog).unwrap();
    let (u0, q0) = (m.wind_speed, m.dynamic_pressure);
    m.gust_speed = 3.0;
    m.update_outputs(0.0, &mut NoLog).unwrap();
    assert!((m.wind_speed - u0 - 3.0).abs() < 1e-12);
    assert!(m.dynamic_pressure > q0);
}

/// The three Sun algorithms agree to PSA's accuracy; SPA (default) is the reference.
#[test]
fn sun_algorithms_selectable() {
    let mut spa = with(isa_midnight(), |it| {
        it.start_hour = 12;
    });
    let mut psa = with(isa_midnight(), |it| {
        it.start_hour = 12;
        it.sun_algorithm = 0;
    });
    let mut psac = with(isa_midnight(), |it| {
        it.start_hour = 12;
        it.sun_algorithm = 2;
    });
    for m in [&mut spa, &mut psa, &mut psac] {
        m.initialize(0.0, &mut NoLog).unwrap();
    }
    for m in [&psa, &psac] {
        assert!((m.sun_elevation - spa.sun_elevation).abs().to_degrees() < 0.01);
        assert!((m.sun_azimuth - spa.sun_azimuth).abs().to_degrees() < 0.02);
        assert_ne!(m.sun_azimuth, spa.sun_azimuth);
    }
    // Delta T only moves SPA by ~1e-5 deg/s
    let mut dt = with(isa_midnight(), |it| {
        it.start_hour = 12;
        it.delta_t = 79.2;
    });
    dt.initialize(0.0, &mut NoLog).unwrap();
    let d = (dt.sun_azimuth - spa.sun_azimuth).abs().to_degrees();
    assert!(d > 0.0 && d < 1e-3, "{d}");
}

#[test]
fn bad_parameters_rejected() {
    let mut m = with(isa_midnight(), |it| {
        it.start_month = 2;
        it.start_day = 30;
    });
    assert!(m.initialize(0.0, &mut NoLog).is_err());
    let mut m = with(isa_midnight(), |it| {
        it.air_model = 7;
    });
    assert!(m.initialize(0.0, &mut NoLog).is_err());
    let mut m = with(isa_midnight(), |it| {
        it.sun_algorithm = 3;
    });
    assert!(m.initialize(0.0, &mut NoLog).is_err());
    // the message names the variable, the value and the variants
    let why = with(isa_midnight(), |it| {
        it.aerosol_type = 4;
    })
    .config()
    .unwrap_err();
    assert_eq!(why, "aerosol_type = 4: must be one of 0 (Rural), 1 (Urban), 2 (Maritime), 3 (Tropospheric)");
    let why = with(isa_midnight(), |it| {
        it.air_model = 1;
        it.seasonal_statistic = 2;
    })
    .config()
    .unwrap_err();
    assert_eq!(why, "seasonal_statistic = 2: must be one of -1 (Minimum), 0 (Mean), 1 (Maximum)");
}
