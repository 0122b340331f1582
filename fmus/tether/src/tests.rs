//! The tests that read the model's internal state (the static-solution cache, the dynamic node
//! state), which no output shows; the rest are in tests/model.rs.
use super::*;
use fmi_export::NoLog;

/// Table 2.1's mean-wind case: net lift 319.2 kN as the input, the wind from the South (the
/// start values are the coupled midsummer-noon operating point instead).
fn table_2_1_case() -> Tether {
    Tether {
        net_lift: tether::table_2_1::net_lift_n(),
        wind_direction: std::f64::consts::PI,
        lift_offset: 0.0,
        ..Default::default()
    }
}

fn init(m: &mut Tether) {
    m.initialize(0.0, &mut NoLog).unwrap();
    m.update_outputs(0.0, &mut NoLog).unwrap();
}

fn outputs(m: &Tether) -> Vec<f64> {
    vec![
        m.top_vector_x,
        m.top_vector_y,
        m.top_vector_z,
        m.inclination,
        m.tension_top,
        m.tension_ground,
        m.along_track,
        m.lateral,
        m.altitude,
        m.position_x,
        m.position_y,
        m.position_z,
        m.gust_total,
    ]
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}
// In src/: reads the static-solution cache key, which no output shows.
#[test]
fn static_cache_resolves_only_on_input_change() {
    let mut m = Tether { mode: 0, ..table_2_1_case() };
    init(&mut m);
    let k = m.static_key;
    let i = m.inclination;
    m.do_step(0.0, 1.0, &mut NoLog).unwrap();
    assert_eq!(m.static_key, k);
    assert_eq!(m.inclination.to_bits(), i.to_bits());
    m.wind_speed = 25.0;
    m.update_outputs(1.0, &mut NoLog).unwrap();
    assert_ne!(m.static_key, k);
    assert!(m.inclination_deg > 20.0, "{}", m.inclination_deg);
    m.gust_speed = 0.0;
    m.wind_speed = 20.1;
    m.update_outputs(1.0, &mut NoLog).unwrap();
    assert_eq!(m.inclination.to_bits(), i.to_bits());
}

// In src/: reads the size of the dynamic node state, which no output shows.
#[test]
fn dynamic_starts_at_the_static_solution_and_holds() {
    let mut s = Tether { mode: 0, element_count: 20, ..table_2_1_case() };
    init(&mut s);
    let mut d = Tether { mode: 1, element_count: 20, ..table_2_1_case() };
    init(&mut d);
    assert!((d.inclination_deg - s.inclination_deg).abs() < 1e-9);
    assert!(d.internal_step == 0.0);
    let mut t = 0.0;
    let mut worst: f64 = 0.0;
    while t < 120.0 {
        d.do_step(t, 0.5, &mut NoLog).unwrap();
        t += 0.5;
        worst = worst.max((d.inclination_deg - s.inclination_deg).abs());
    }
    assert!(worst < 0.1, "drift {worst} deg");
    assert!(d.internal_step > 0.0 && d.internal_step < 0.05, "h = {}", d.internal_step);
    assert_eq!(d.dynamic_state.len(), 3 + 6 * 21);
}

// In src/: asserts that the (unserialised) dynamic model is rebuilt and the node state restored.
#[test]
fn state_round_trip_bit_for_bit() {
    let mut a = Tether {
        element_count: 10,
        gust_amplitude: 10.5,
        gust_onset: 5.0,
        gust_rise: 20.0,
        gust_fall: 20.0,
        ..table_2_1_case()
    };
    init(&mut a);
    for k in 0..30 {
        a.do_step(k as f64 * 0.25, 0.25, &mut NoLog).unwrap();
    }
    let saved = a.clone();
    let bytes = bincode::serialize(&a).unwrap();
    let mut c: Tether = bincode::deserialize(&bytes).unwrap();
    assert!(c.dynamic.is_none());
    c.update_outputs(7.5, &mut NoLog).unwrap();
    assert_eq!(bits(&outputs(&a)), bits(&outputs(&c)));
    let mut b = saved;
    for m in [&mut a, &mut b, &mut c] {
        m.gust_speed = 0.7;
        for k in 0..40 {
            m.do_step(7.5 + k as f64 * 0.3, 0.3, &mut NoLog).unwrap();
        }
    }
    assert!(a.gust_total > 5.0);
    assert_eq!(bits(&outputs(&a)), bits(&outputs(&b)));
    assert_eq!(bits(&outputs(&a)), bits(&outputs(&c)));
    assert_eq!(bits(&a.dynamic_state), bits(&c.dynamic_state));
}

// In src/: compares the dynamic node states of two runs, which no output shows.
#[test]
fn steps_are_chunked_at_0_1_s() {
    // one 1 s step = ten 0.1 s steps exactly (same chunks, same inputs)
    let mut a = Tether {
        element_count: 10,
        gust_amplitude: 10.5,
        gust_onset: 0.0,
        gust_rise: 5.0,
        gust_fall: 5.0,
        ..table_2_1_case()
    };
    init(&mut a);
    let mut b = a.clone();
    a.do_step(0.0, 1.0, &mut NoLog).unwrap();
    let mut t = 0.0;
    for _ in 0..10 {
        b.do_step(t, 0.1, &mut NoLog).unwrap();
        t += 0.1;
    }
    for (x, y) in a.dynamic_state[3..].iter().zip(&b.dynamic_state[3..]) {
        assert!((x - y).abs() <= 1e-9 * x.abs().max(1.0), "{x} {y}");
    }
}
