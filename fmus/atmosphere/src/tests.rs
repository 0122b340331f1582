//! The tests that read the environment cache, which no output shows; the rest are in
//! tests/model.rs.
use super::*;
use fmi_export::NoLog;

/// ISA air, the westerly and FMU time 0 at midnight: what these tests are written against
/// (the start values are the midsummer-noon operating point instead).
fn isa_midnight() -> Atmosphere {
    Atmosphere { start_hour: 0, air_model: 0, wind_from_direction_deg: 270.0, ..Default::default() }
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
// In src/: asserts that the (unserialised) environment cache is dropped and rebuilt.
#[test]
fn state_round_trip_bit_for_bit() {
    let mut a = Atmosphere { wind_model: 2, gust_amplitude: 5.0, gust_onset: 100.0, air_model: 1, ..isa_midnight() };
    a.initialize(0.0, &mut NoLog).unwrap();
    a.do_step(0.0, 43_210.5, &mut NoLog).unwrap();
    // FMU state via Clone
    let saved = a.clone();
    // serialised state (as fmi2SerializeFMUstate does): bincode
    let bytes = bincode::serialize(&a).unwrap();
    let mut c: Atmosphere = bincode::deserialize(&bytes).unwrap();
    assert!(c.env.is_none());
    assert_eq!(bits(&outputs(&a)), bits(&outputs(&c)));
    let mut b = saved;
    for m in [&mut a, &mut b, &mut c] {
        m.gust_speed = 1.5;
        m.update_outputs(43_210.5, &mut NoLog).unwrap();
        m.do_step(43_210.5, 17.25, &mut NoLog).unwrap();
    }
    assert_eq!(bits(&outputs(&a)), bits(&outputs(&b)));
    assert_eq!(bits(&outputs(&a)), bits(&outputs(&c)));
}

// In src/: asserts that the environment cache is shared, not rebuilt (Arc identity).
#[test]
fn environment_built_once() {
    let mut m = isa_midnight();
    m.initialize(0.0, &mut NoLog).unwrap();
    let p = Arc::as_ptr(m.env.as_ref().unwrap());
    m.initialize(0.0, &mut NoLog).unwrap();
    m.do_step(0.0, 1.0, &mut NoLog).unwrap();
    assert_eq!(p, Arc::as_ptr(m.env.as_ref().unwrap()));
    m.albedo = 0.3;
    m.initialize(0.0, &mut NoLog).unwrap();
    assert_ne!(p, Arc::as_ptr(m.env.as_ref().unwrap()));
}
