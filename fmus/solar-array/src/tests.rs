//! The tests that read the geometry cache, which no output shows; the rest are in tests/model.rs.
use super::*;
use fmi_export::NoLog;

/// No Sun, the array axis vertical and the cells at 25 °C: the inputs these tests set from
/// (the start values are the midsummer-noon operating point instead).
fn in_the_dark() -> SolarArray {
    SolarArray {
        direct_irradiance: 0.0,
        diffuse_irradiance: 0.0,
        reflected_irradiance: 0.0,
        ground_angle: PI,
        sun_elevation: 0.0,
        cell_temperature: solar::T0_K,
        sun_azimuth: 0.0,
        ..Default::default()
    }
}

fn model(configuration: i32) -> SolarArray {
    let mut m = SolarArray { configuration, ..in_the_dark() };
    m.initialize(0.0, &mut NoLog).expect("initialise");
    m
}

fn outputs(m: &SolarArray) -> Vec<u64> {
    [
        m.array_area,
        m.direct_power,
        m.diffuse_reflected_power,
        m.total_power,
        m.lit_area,
        m.efficiency,
        m.energy,
        m.applied_pointing_error,
        m.applied_ground_angle,
        m.power_at_last_point,
    ]
    .iter()
    .map(|x| x.to_bits())
    .collect()
}

// In src/: asserts that the (unserialised) geometry cache is dropped and rebuilt.
#[test]
fn state_round_trip_bit_for_bit() {
    let mut a =
        SolarArray { configuration: CONFIG_REDI, perfect_tracking: true, pointing_error_offset: 0.1, ..in_the_dark() };
    a.initialize(0.0, &mut NoLog).unwrap();
    a.direct_irradiance = 1100.0;
    a.diffuse_irradiance = 50.0;
    a.reflected_irradiance = 30.0;
    a.sun_elevation = 0.9;
    a.do_step(0.0, 60.0, &mut NoLog).unwrap();
    let bytes = bincode::serialize(&a).unwrap();
    let mut c: SolarArray = bincode::deserialize(&bytes).unwrap();
    assert!(c.geometry.is_none());
    assert_eq!(outputs(&a), outputs(&c));
    let mut b = a.clone();
    for m in [&mut a, &mut b, &mut c] {
        m.sun_elevation = 1.0;
        m.update_outputs(60.0, &mut NoLog).unwrap();
        m.do_step(60.0, 30.0, &mut NoLog).unwrap();
    }
    assert_eq!(outputs(&a), outputs(&b));
    assert_eq!(outputs(&a), outputs(&c));
    assert!(c.geometry.is_some());
}

// In src/: asserts that the geometry cache is shared, not rebuilt (Arc identity).
#[test]
fn geometry_built_once() {
    let mut m = model(CONFIG_REDI);
    let p = Arc::as_ptr(m.geometry.as_ref().unwrap());
    m.initialize(0.0, &mut NoLog).unwrap();
    m.do_step(0.0, 1.0, &mut NoLog).unwrap();
    let c = m.clone();
    assert_eq!(p, Arc::as_ptr(m.geometry.as_ref().unwrap()));
    assert_eq!(p, Arc::as_ptr(c.geometry.as_ref().unwrap()));
    m.configuration = CONFIG_CAP;
    m.initialize(0.0, &mut NoLog).unwrap();
    assert_ne!(p, Arc::as_ptr(m.geometry.as_ref().unwrap()));
    assert_eq!(m.array_area.round(), 3318.0);
}
