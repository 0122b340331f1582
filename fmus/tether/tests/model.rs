//! Tests of the model through the `FmuModel` trait and its public fields (debug-cheap; the
//! hour-long checks run in tests/python/test_tether.py against the release FMU).
use ::Tether as fmu;
use fmi_export::testing::with;
use fmi_export::{FmuModel, ModelError, NoLog};
use fmu::*;

/// Table 2.1's mean-wind case: net lift 319.2 kN as the input, the wind from the South (the
/// start values are the coupled midsummer-noon operating point instead).
fn table_2_1_case() -> Tether {
    with(Tether::default(), |it| {
        it.net_lift = tether::table_2_1::net_lift_n();
        it.wind_direction = std::f64::consts::PI;
        it.lift_offset = 0.0;
    })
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
#[test]
fn baseline_static_through_the_fmu() {
    for profile in [0, 1] {
        let mut m = with(table_2_1_case(), |it| {
            it.mode = 0;
            it.wind_profile = profile;
        });
        init(&mut m);
        let incl = m.inclination_deg;
        assert!((incl - 15.25).abs() < 2.0, "profile {profile}: inclination {incl}");
        assert!((m.tension_top - 336e3).abs() < 0.1 * 336e3, "T_top {}", m.tension_top);
        assert!(m.tension_ground < m.tension_top && m.tension_ground > 250e3);
        // wind from the South: aerostat North (+x) of the anchor, no lateral offset
        assert!(m.along_track > 1500.0 && m.along_track < 2200.0, "along {}", m.along_track);
        assert!((m.position_x - m.along_track).abs() < 1e-9 && m.lateral.abs() < 1e-6);
        assert!(m.altitude > 5600.0 && m.altitude < 5900.0);
        let n = (m.top_vector_x.powi(2) + m.top_vector_y.powi(2) + m.top_vector_z.powi(2)).sqrt();
        assert!((n - 1.0).abs() < 1e-12);
        assert!((m.top_vector_z.acos() - m.inclination).abs() < 1e-12);
    }
}

#[test]
fn wind_profile_sensitivity() {
    let solve = |p| {
        let mut m = with(table_2_1_case(), |it| {
            it.mode = 0;
            it.wind_profile = p;
        });
        init(&mut m);
        (m.inclination_deg, m.along_track)
    };
    let (i0, a0) = solve(0); // shared atmosphere, power 0.3
    let (i1, a1) = solve(1); // tether crate, power 1/7
    let (i2, a2) = solve(2); // uniform
    eprintln!("power 0.3: {i0:.3} deg {a0:.1} m; power 1/7: {i1:.3} deg {a1:.1} m; uniform: {i2:.3} deg {a2:.1} m");
    // more shear (0.3) -> less wind below 6 km -> slightly less inclined, less offset
    assert!(i0 < i1 && i1 < i2, "{i0} {i1} {i2}");
    assert!(a0 < a1 && a1 < a2, "{a0} {a1} {a2}");
    assert!(i1 - i0 > 0.05 && i1 - i0 < 1.0);
    assert!((a1 - a0) / a1 > 0.005 && (a1 - a0) / a1 < 0.1);
}

#[test]
fn lateral_wind_tilts_the_tether_west_east() {
    // wind from the West (3 pi / 2) blows East = -y
    let mut m = with(table_2_1_case(), |it| {
        it.mode = 0;
        it.wind_direction = 1.5 * std::f64::consts::PI;
    });
    init(&mut m);
    assert!(m.position_y < -1500.0 && m.position_x.abs() < 1e-6, "{} {}", m.position_x, m.position_y);
    assert!(m.top_vector_y < -0.2 && m.along_track > 1500.0);
    // turning the wind by 0.3 rad in dynamic mode: the aerostat, first to the left of the new
    // downwind direction (lateral > 0), swings East (-y) towards it (3-D model)
    let mut d = with(table_2_1_case(), |it| {
        it.mode = 1;
        it.element_count = 10;
    });
    init(&mut d);
    // one step at the initial wind (a change before the first step is no change: the tether then
    // starts at rest in the new wind, see `an_input_change_before_the_first_step_restarts_at_rest`)
    d.do_step(0.0, 0.1, &mut NoLog).unwrap();
    d.wind_direction = std::f64::consts::PI + 0.3;
    d.update_outputs(0.1, &mut NoLog).unwrap();
    d.do_step(0.1, 0.1, &mut NoLog).unwrap();
    let lat0 = d.lateral;
    assert!((lat0 - d.position_x * 0.3f64.sin()).abs() < 1.0, "lateral {lat0}");
    for k in 2..300 {
        d.do_step(k as f64 * 0.1, 0.1, &mut NoLog).unwrap();
    }
    for k in 30..300 {
        d.do_step(k as f64, 1.0, &mut NoLog).unwrap();
    }
    assert!(d.position_y < -300.0 && d.top_vector_y < -0.05, "y {} a_y {}", d.position_y, d.top_vector_y);
    assert!(d.lateral.abs() < 0.5 * lat0, "lateral {} from {lat0}", d.lateral);
}

#[test]
fn builtin_gust_shape() {
    let m = with(table_2_1_case(), |it| {
        it.gust_amplitude = 10.5;
        it.gust_onset = 60.0;
        it.gust_speed = 1.0;
    });
    assert_eq!(m.gust_at(59.0), 1.0);
    assert!((m.gust_at(360.0) - 11.5).abs() < 1e-12);
    assert!((m.gust_at(210.0) - 6.25).abs() < 1e-12);
    assert_eq!(m.gust_at(700.0), 1.0);
    assert_eq!(table_2_1_case().gust_at(360.0), 0.0);
}

#[test]
fn invalid_parameters_are_refused() {
    for m in [
        with(table_2_1_case(), |it| {
            it.mode = 2;
        }),
        with(table_2_1_case(), |it| {
            it.element_count = 1;
        }),
        with(table_2_1_case(), |it| {
            it.length = -1.0;
        }),
        with(table_2_1_case(), |it| {
            it.wind_profile = 7;
        }),
        with(table_2_1_case(), |it| {
            it.gust_amplitude = 1.0;
            it.gust_rise = 0.0;
        }),
    ] {
        let mut m = m;
        assert!(matches!(m.initialize(0.0, &mut NoLog), Err(ModelError::Error(_))));
    }
}

/// A net lift too small to hold the tether up at initialisation (a master that has not yet
/// propagated the Thermal FMU's net buoyancy): a warning naming it, the start values' state, and
/// an error (static: discard) at the first step if the inputs are still unusable then; usable
/// inputs at the first step start the run at rest on their equilibrium.
#[test]
fn slack_inputs_at_initialisation_fall_back_to_the_start_values() {
    for mode in [0, 1] {
        let mut m = with(table_2_1_case(), |it| {
            it.mode = mode;
            it.element_count = 10;
            it.net_lift = 10e3;
        });
        let mut log = Warnings::default();
        m.initialize(0.0, &mut log).unwrap();
        assert!(log.0.len() == 1 && log.0[0].contains("net_lift = 10000 N"), "{:?}", log.0);
        // the fallback: the FMU's start values for the inputs, with the same lift offset
        let fallback = with(Tether::default(), |it| {
            it.mode = mode;
            it.element_count = 10;
            it.lift_offset = 0.0;
        });
        let mut f = fallback.clone();
        init(&mut f);
        assert_eq!(m.tension_top.to_bits(), f.tension_top.to_bits(), "mode {mode}");
        m.update_outputs(0.0, &mut NoLog).unwrap();
        let mut still_slack = m.clone();
        match still_slack.do_step(0.0, 0.1, &mut NoLog) {
            Err(ModelError::Error(msg)) | Err(ModelError::Discard(msg)) => assert!(msg.contains("slack"), "{msg}"),
            other => panic!("mode {mode}: {:?}", other.map(|_| ())),
        }
        m.net_lift = fallback.net_lift * 1.01;
        m.do_step(0.0, 0.1, &mut NoLog).unwrap();
        let mut direct = with(fallback.clone(), |it| {
            it.net_lift = m.net_lift;
            it.wind_speed = m.wind_speed;
            it.wind_direction = m.wind_direction;
        });
        init(&mut direct);
        direct.do_step(0.0, 0.1, &mut NoLog).unwrap();
        assert_eq!(m.tension_top.to_bits(), direct.tension_top.to_bits(), "mode {mode}");
        assert_eq!(m.position_x.to_bits(), direct.position_x.to_bits(), "mode {mode}");
    }
}

#[test]
fn model_description_declares_the_interface() {
    let xml = &fmu::__fmi2_export::table().xml;
    for name in [
        "mode",
        "element_count",
        "net_lift",
        "wind_speed",
        "wind_direction",
        "gust_speed",
        "top_vector_x",
        "inclination",
        "tension_top",
        "tension_ground",
        "along_track",
        "lateral",
        "altitude",
    ] {
        assert!(xml.contains(&format!("name=\"{name}\"")), "{name}");
    }
}

/// Collects the warnings a model logs.
#[derive(Default)]
struct Warnings(Vec<String>);
impl fmi_export::Log for Warnings {
    fn event(&mut self, _msg: &str) {}
    fn warning(&mut self, msg: &str) {
        self.0.push(msg.to_string());
    }
}

#[test]
fn static_step_with_unpropagated_zero_inputs_keeps_the_equilibrium_and_warns() {
    // fmpy's SSP loop steps once with every connected input at 0 before it propagates outputs
    let mut m = with(table_2_1_case(), |it| {
        it.mode = 0;
        it.lift_offset = 348288.6;
        it.net_lift = 319200.0 + 348288.6;
    });
    init(&mut m);
    let before = outputs(&m);
    assert!((m.tension_top - 336e3).abs() < 0.1 * 336e3, "T_top {}", m.tension_top);
    (m.net_lift, m.wind_speed, m.wind_direction) = (0.0, 0.0, 0.0);
    let mut log = Warnings::default();
    m.do_step(0.0, 0.0625, &mut log).unwrap();
    assert_eq!(bits(&outputs(&m)), bits(&before));
    assert_eq!(log.0.len(), 1, "{:?}", log.0);
    assert!(log.0[0].contains("net_lift = 0") && log.0[0].contains("slack"), "{}", log.0[0]);
    // the propagated inputs give the equilibrium again, without a warning
    (m.net_lift, m.wind_speed, m.wind_direction) = (319200.0 + 348288.6, 20.1, std::f64::consts::PI);
    let mut log = Warnings::default();
    m.do_step(0.0625, 0.0625, &mut log).unwrap();
    assert!(log.0.is_empty(), "{:?}", log.0);
    let mut again = with(table_2_1_case(), |it| {
        it.mode = 0;
    });
    init(&mut again);
    for (a, b) in outputs(&m).iter().zip(outputs(&again)) {
        assert!((a - b).abs() <= 1e-9 * b.abs().max(1.0), "{a} vs {b}");
    }
    // at initialisation a slack tether is still an error when the start values are slack too
    let mut m = with(table_2_1_case(), |it| {
        it.mode = 0;
        it.lift_offset = 1e6;
    });
    assert!(m.initialize(0.0, &mut NoLog).is_err());
}
