//! Tests of the model through the `FmuModel` trait and its public fields (no shared library).
use ::SolarArray as fmu;
use fmi_export::testing::with;
use fmi_export::{FmuModel, ModelError, NoLog};
use fmu::*;
use solar::{ArrayConfig, ArrayGeometry};
use std::f64::consts::{FRAC_PI_2, PI};

/// No Sun, the array axis vertical and the cells at 25 °C: the inputs these tests set from
/// (the start values are the midsummer-noon operating point instead).
fn in_the_dark() -> SolarArray {
    with(SolarArray::default(), |it| {
        it.direct_irradiance = 0.0;
        it.diffuse_irradiance = 0.0;
        it.reflected_irradiance = 0.0;
        it.ground_angle = PI;
        it.sun_elevation = 0.0;
        it.cell_temperature = solar::T0_K;
        it.sun_azimuth = 0.0;
    })
}

const ETA0: f64 = 0.152;

fn model(configuration: i32) -> SolarArray {
    let mut m = with(in_the_dark(), |it| {
        it.configuration = configuration;
    });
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

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn zero_error_gives_projected_rim_disc_for_all_configurations() {
    // eqs 3.9 and 3.19: I eta pi r^2 sin^2 a for the cap and both stepped arrays
    let r: f64 = 32.5;
    let expected = 1000.0 * ETA0 * PI * r * r * 60f64.to_radians().sin().powi(2);
    for c in [CONFIG_CAP, CONFIG_AGLIETTI, CONFIG_REDI] {
        let mut m = model(c);
        m.direct_irradiance = 1000.0;
        m.pointing_error = 0.0;
        m.update_outputs(0.0, &mut NoLog).unwrap();
        assert!(rel(m.direct_power, expected) < 1e-13, "config {c}: {} vs {expected}", m.direct_power);
        assert_eq!(m.diffuse_reflected_power, 0.0);
        assert_eq!(m.total_power, m.direct_power);
        assert!((m.efficiency - ETA0).abs() < 1e-15);
    }
    // ~378 kW
    assert!((expected - 378_287.03).abs() < 0.01, "{expected}");
}

#[test]
fn array_areas_eqs_3_28_and_3_29() {
    let cap = model(CONFIG_CAP);
    let redi = model(CONFIG_REDI);
    let agl = model(CONFIG_AGLIETTI);
    assert_eq!(cap.array_area.round(), 3318.0);
    assert_eq!(redi.array_area.round(), 2493.0);
    let r2 = 32.5f64 * 32.5;
    let (a, ac) = (60f64.to_radians(), 15f64.to_radians());
    assert!(rel(cap.array_area, 2.0 * PI * r2 * (1.0 - a.cos())) < 1e-14);
    assert!(
        rel(redi.array_area, 2.0 * PI * r2 * (1.0 - ac.cos()) + PI * r2 * (a.sin().powi(2) - ac.sin().powi(2))) < 1e-13
    );
    assert!((agl.array_area - 2548.29).abs() < 0.01, "{}", agl.array_area);
    // lit area at zero error: the whole array
    for m in [cap, redi] {
        let mut m = m;
        m.update_outputs(0.0, &mut NoLog).unwrap();
        assert!(rel(m.lit_area, m.array_area) < 1e-12);
    }
}

#[test]
fn custom_stepped_equals_redi_and_cap_half_angle_applies() {
    let mut c = with(in_the_dark(), |it| {
        it.configuration = CONFIG_CUSTOM_STEPPED;
        it.central_cap_angle = 15f64.to_radians();
        it.step_count = 10;
    });
    c.initialize(0.0, &mut NoLog).unwrap();
    let mut r = model(CONFIG_REDI);
    for m in [&mut c, &mut r] {
        m.direct_irradiance = 1100.0;
        m.pointing_error = 7f64.to_radians();
        m.update_outputs(0.0, &mut NoLog).unwrap();
    }
    assert_eq!(outputs(&c), outputs(&r));
    // a 30 deg cap: area 2 pi r^2 (1 - cos 30)
    let mut m = with(in_the_dark(), |it| {
        it.cap_half_angle = 30f64.to_radians();
        it.sphere_radius = 10.0;
    });
    m.initialize(0.0, &mut NoLog).unwrap();
    assert!(rel(m.array_area, 2.0 * PI * 100.0 * (1.0 - 30f64.to_radians().cos())) < 1e-14);
}

#[test]
fn temperature_dependence_eq_5_42() {
    let mut m = model(CONFIG_REDI);
    m.direct_irradiance = 1000.0;
    m.diffuse_irradiance = 60.0;
    m.reflected_irradiance = 40.0;
    m.pointing_error = 0.1;
    m.ground_angle = 2.5;
    m.update_outputs(0.0, &mut NoLog).unwrap();
    let p0 = m.total_power;
    for t in [250.0, 298.15, 323.15, 348.15, 400.0] {
        m.cell_temperature = t;
        m.update_outputs(0.0, &mut NoLog).unwrap();
        let f = 1.0 - 1e-3 * (t - 298.15);
        assert!((m.efficiency - ETA0 * f).abs() < 1e-15, "{t}");
        assert!(rel(m.total_power, p0 * f) < 1e-13, "{t}");
    }
    // floored at zero (T > T0 + 1/C_t)
    let mut m = with(m, |it| {
        it.configuration = CONFIG_REDI;
        it.temperature_coefficient = 0.01;
    });
    m.initialize(0.0, &mut NoLog).unwrap();
    m.cell_temperature = 500.0;
    m.update_outputs(0.0, &mut NoLog).unwrap();
    assert_eq!(m.efficiency, 0.0);
    assert_eq!(m.total_power, 0.0);
}

#[test]
fn outputs_match_library() {
    let cfg = ArrayConfig::aglietti();
    let g = ArrayGeometry::new(&cfg).unwrap();
    let mut m = model(CONFIG_AGLIETTI);
    m.direct_irradiance = 1050.0;
    m.diffuse_irradiance = 55.0;
    m.reflected_irradiance = 35.0;
    m.pointing_error = 0.4;
    m.ground_angle = 2.2;
    m.cell_temperature = 310.0;
    m.update_outputs(0.0, &mut NoLog).unwrap();
    let p = g.power(1050.0, 55.0, 35.0, 0.4, 2.2, 310.0);
    assert_eq!(m.direct_power, p.direct_w);
    assert_eq!(m.diffuse_reflected_power, p.diffuse_reflected_w);
    assert_eq!(m.total_power, p.total_w);
    assert_eq!(m.lit_area, p.lit_area_m2);
}

#[test]
fn fig_3_7_shape_through_the_fmu() {
    let mut ms: Vec<SolarArray> = [CONFIG_CAP, CONFIG_AGLIETTI, CONFIG_REDI].into_iter().map(model).collect();
    let p = |m: &mut SolarArray, deg: f64| {
        m.direct_irradiance = 1000.0;
        m.pointing_error = deg.to_radians();
        m.update_outputs(0.0, &mut NoLog).unwrap();
        m.direct_power
    };
    let p0 = p(&mut ms[0], 0.0);
    for deg in [1.0, 5.0, 10.0, 20.0, 30.0] {
        let cosine = p0 * f64::to_radians(deg).cos();
        let cap = p(&mut ms[0], deg);
        assert!(rel(cap, cosine) < 1e-12, "cap at {deg}");
        let agl = p(&mut ms[1], deg);
        let redi = p(&mut ms[2], deg);
        assert!(redi < agl && agl < cosine, "{deg}: {redi} {agl} {cosine}");
    }
    for deg in [45.0, 60.0, 80.0] {
        assert!(p(&mut ms[0], deg) > p0 * f64::to_radians(deg).cos(), "cap above the cosine law at {deg}");
    }
    assert_eq!(p(&mut ms[0], 150.0), 0.0); // case 4: beta_s >= pi/2 + a
}

#[test]
fn perfect_tracking_angles() {
    let mut m = with(in_the_dark(), |it| {
        it.perfect_tracking = true;
    });
    m.initialize(0.0, &mut NoLog).unwrap();
    m.direct_irradiance = 1000.0;
    m.pointing_error = 1.0; // ignored
    m.ground_angle = 0.3; // ignored
    m.sun_elevation = 40f64.to_radians();
    m.update_outputs(0.0, &mut NoLog).unwrap();
    assert_eq!(m.applied_pointing_error, 0.0);
    assert!((m.applied_ground_angle - 130f64.to_radians()).abs() < 1e-15);
    let expected = 1000.0 * ETA0 * PI * 32.5f64.powi(2) * 0.75;
    assert!(rel(m.direct_power, expected) < 1e-13);
    // constant pointing error in elevation
    let mut e = with(in_the_dark(), |it| {
        it.perfect_tracking = true;
        it.pointing_error_offset = -10f64.to_radians();
    });
    e.initialize(0.0, &mut NoLog).unwrap();
    e.sun_elevation = 40f64.to_radians();
    e.update_outputs(0.0, &mut NoLog).unwrap();
    assert!((e.applied_pointing_error - 10f64.to_radians()).abs() < 1e-15);
    assert!((e.applied_ground_angle - 120f64.to_radians()).abs() < 1e-14);
    // past the zenith: axis at elevation 100 deg = 80 deg the other way, 170 deg from down
    e.pointing_error_offset = 30f64.to_radians();
    e.sun_elevation = 70f64.to_radians();
    e.update_outputs(0.0, &mut NoLog).unwrap();
    assert!((e.applied_ground_angle - 170f64.to_radians()).abs() < 1e-14);
    assert!((reflect_angle(-0.25) - 0.25).abs() < 1e-16);
    assert!((reflect_angle(PI + 0.25) - (PI - 0.25)).abs() < 1e-15);
}

#[test]
fn diffuse_only_sky_facing_and_ground_facing() {
    // axis straight up (beta_g = pi): cap elements all face the sky; thesis model A.17 (option 0)
    let mut m = with(in_the_dark(), |it| {
        it.diffuse_model = 0;
    });
    m.initialize(0.0, &mut NoLog).unwrap();
    m.diffuse_irradiance = 100.0;
    m.reflected_irradiance = 0.0;
    m.ground_angle = PI;
    m.update_outputs(0.0, &mut NoLog).unwrap();
    let r2 = 32.5f64 * 32.5;
    let a = 60f64.to_radians();
    let thesis = ETA0 * r2 / 2.0 * (2.0 * PI * 100.0 * (1.0 - a.cos()));
    assert!(rel(m.diffuse_reflected_power, thesis) < 1e-12, "{} vs {thesis}", m.diffuse_reflected_power);
    let mut v = in_the_dark();
    assert_eq!(v.diffuse_model, 1, "exact view factors are the default");
    v.initialize(0.0, &mut NoLog).unwrap();
    v.diffuse_irradiance = 100.0;
    v.ground_angle = PI;
    v.update_outputs(0.0, &mut NoLog).unwrap();
    let vf = ETA0 * r2 / 2.0 * (2.0 * PI * 100.0 * (1.0 - a.cos()) + 100.0 * PI * a.sin().powi(2));
    assert!(rel(v.diffuse_reflected_power, vf) < 1e-12);
    assert!(v.diffuse_reflected_power > m.diffuse_reflected_power);
    // axis straight down (beta_g = 0): both models agree, reflected light only on a full cap
    for mm in [&mut m, &mut v] {
        mm.diffuse_irradiance = 0.0;
        mm.reflected_irradiance = 50.0;
        mm.ground_angle = 0.0;
        mm.update_outputs(0.0, &mut NoLog).unwrap();
    }
    assert!(rel(m.diffuse_reflected_power, v.diffuse_reflected_power) < 1e-12);
}

#[test]
fn energy_is_trapezium_of_published_power() {
    let mut m = model(CONFIG_CAP);
    assert_eq!(m.energy, 0.0);
    let mut t = 0.0;
    let mut expected = 0.0;
    let mut prev = m.total_power;
    let h = 60.0;
    for k in 0..50 {
        m.direct_irradiance = 20.0 * k as f64;
        m.pointing_error = 0.01 * k as f64;
        m.update_outputs(t, &mut NoLog).unwrap();
        let mut next = m.clone();
        next.do_step(t, h, &mut NoLog).unwrap();
        m = next;
        t += h;
        expected += 0.5 * h * (prev + m.total_power);
        prev = m.total_power;
    }
    assert!(rel(m.energy, expected) < 1e-14, "{} vs {expected}", m.energy);
    // constant inputs: energy = P T whatever the steps
    let mut a = model(CONFIG_REDI);
    a.direct_irradiance = 900.0;
    a.initialize(0.0, &mut NoLog).unwrap();
    let mut b = a.clone();
    for k in 0..10 {
        a.do_step(k as f64 * 360.0, 360.0, &mut NoLog).unwrap();
    }
    b.do_step(0.0, 3600.0, &mut NoLog).unwrap();
    assert!(rel(a.energy, b.total_power * 3600.0) < 1e-14);
    assert!(rel(b.energy, b.total_power * 3600.0) < 1e-15);
    // initialisation resets the integral
    a.initialize(3600.0, &mut NoLog).unwrap();
    assert_eq!(a.energy, 0.0);
}

#[test]
fn bad_parameters_rejected() {
    for m in [
        with(in_the_dark(), |it| {
            it.configuration = 7;
        }),
        with(in_the_dark(), |it| {
            it.configuration = CONFIG_CUSTOM_STEPPED;
            it.central_cap_angle = 1.2;
        }),
        with(in_the_dark(), |it| {
            it.configuration = CONFIG_CUSTOM_STEPPED;
            it.step_count = 0;
        }),
        with(in_the_dark(), |it| {
            it.diffuse_model = 2;
        }),
        with(in_the_dark(), |it| {
            it.step_layout = 3;
        }),
        with(in_the_dark(), |it| {
            it.cap_method = 5;
        }),
        with(in_the_dark(), |it| {
            it.cap_half_angle = 2.0;
        }),
        with(in_the_dark(), |it| {
            it.sphere_radius = -1.0;
        }),
    ] {
        let mut m = m;
        assert!(matches!(m.initialize(0.0, &mut NoLog), Err(ModelError::Error(_))), "{m:?}");
    }
}

#[test]
fn quadrature_method_agrees_with_closed_form() {
    let mut a = model(CONFIG_REDI);
    let mut b = with(in_the_dark(), |it| {
        it.configuration = CONFIG_REDI;
        it.cap_method = 1;
    });
    b.initialize(0.0, &mut NoLog).unwrap();
    for deg in [0.0, 10.0, 29.0, 31.0, 60.0, 75.0, 89.0, 91.0, 120.0, 149.0] {
        for m in [&mut a, &mut b] {
            m.direct_irradiance = 1000.0;
            m.diffuse_irradiance = 50.0;
            m.reflected_irradiance = 30.0;
            m.pointing_error = f64::to_radians(deg);
            m.ground_angle = f64::to_radians(180.0 - deg);
            m.update_outputs(0.0, &mut NoLog).unwrap();
        }
        assert!((a.total_power - b.total_power).abs() <= 1e-9 * a.total_power.abs().max(1.0), "{deg}");
    }
}

#[test]
fn model_description_declares_feedthrough() {
    let t = fmu::__fmi2_export::table();
    let xml = &t.xml;
    assert!(xml.contains("modelIdentifier=\"SolarArray\""));
    let var = |name: &str| t.vars.iter().find(|v| v.meta.name == name).unwrap_or_else(|| panic!("{name}"));
    let deps = |name: &str| var(name).meta.dependencies.clone().unwrap();
    assert_eq!(deps("energy"), Vec::<String>::new());
    assert!(deps("total_power").contains(&"direct_irradiance".to_string()));
    assert!(deps("total_power").contains(&"cell_temperature".to_string()));
    assert!(deps("diffuse_reflected_power").contains(&"sun_elevation".to_string()));
    assert_eq!(deps("efficiency"), vec!["cell_temperature".to_string()]);
    assert_eq!(var("array_area").meta.causality, fmi_export::model_description::Causality::CalculatedParameter);
}

#[test]
fn do_step_evaluates_changed_inputs_without_update_outputs() {
    let g = ArrayGeometry::new(&ArrayConfig::redi()).unwrap();
    let mut m = model(CONFIG_REDI);
    for (k, b) in [0.0, 0.2, 0.2, 0.7].into_iter().enumerate() {
        m.direct_irradiance = 1000.0;
        m.diffuse_irradiance = 40.0;
        m.pointing_error = b;
        m.do_step(k as f64, 1.0, &mut NoLog).unwrap();
        let p = g.power(1000.0, 40.0, 0.0, b, PI, solar::T0_K);
        assert_eq!(m.total_power, p.total_w, "{k}");
        assert_eq!(m.applied_pointing_error, b);
    }
}

#[test]
fn appended_variables_keep_the_value_references() {
    // The interface before axis_mode was added, in declaration (= value reference) order.
    let original = [
        "configuration",
        "sphere_radius",
        "cap_half_angle",
        "central_cap_angle",
        "step_count",
        "step_layout",
        "cell_efficiency",
        "cover_transmittance",
        "temperature_coefficient",
        "reference_temperature",
        "diffuse_model",
        "cap_method",
        "perfect_tracking",
        "pointing_error_offset",
        "direct_irradiance",
        "diffuse_irradiance",
        "reflected_irradiance",
        "pointing_error",
        "ground_angle",
        "sun_elevation",
        "cell_temperature",
        "array_area",
        "direct_power",
        "diffuse_reflected_power",
        "total_power",
        "lit_area",
        "efficiency",
        "energy",
        "applied_pointing_error",
        "applied_ground_angle",
    ];
    let t = fmu::__fmi2_export::table();
    let names: Vec<&str> = t.vars.iter().map(|v| v.meta.name.as_str()).collect();
    assert_eq!(&names[..original.len()], &original[..]);
    assert_eq!(&names[original.len()..], &["axis_mode", "axis_azimuth", "axis_elevation", "sun_azimuth"]);
    for (i, v) in t.vars.iter().enumerate() {
        assert_eq!(v.meta.value_reference, i as u32, "{}", v.meta.name);
    }
    // the generated constants name the same references
    assert_eq!(vr::AXIS_MODE as usize, original.len());
    assert_eq!(vr::APPLIED_GROUND_ANGLE as usize, original.len() - 1);
    let var = |vr: u32| &t.vars[vr as usize];
    assert_eq!(var(vr::SUN_AZIMUTH).meta.causality, fmi_export::model_description::Causality::Input);
    assert_eq!(var(vr::AXIS_MODE).meta.causality, fmi_export::model_description::Causality::Parameter);
    let deps = |vr: u32| var(vr).meta.dependencies.clone().unwrap();
    for (o, vr) in [
        ("direct_power", vr::DIRECT_POWER),
        ("total_power", vr::TOTAL_POWER),
        ("applied_pointing_error", vr::APPLIED_POINTING_ERROR),
    ] {
        assert!(deps(vr).contains(&"sun_azimuth".to_string()), "{o}");
        assert!(deps(vr).contains(&"sun_elevation".to_string()), "{o}");
    }
}

#[test]
fn axis_mode_1_is_perfect_tracking_bit_for_bit() {
    let mut a = with(in_the_dark(), |it| {
        it.configuration = CONFIG_REDI;
        it.perfect_tracking = true;
        it.pointing_error_offset = 0.07;
    });
    let mut b = with(in_the_dark(), |it| {
        it.configuration = CONFIG_REDI;
        it.axis_mode = AXIS_TRACKING;
        it.pointing_error_offset = 0.07;
    });
    for m in [&mut a, &mut b] {
        m.initialize(0.0, &mut NoLog).unwrap();
    }
    for k in 0..20 {
        for m in [&mut a, &mut b] {
            m.direct_irradiance = 50.0 * k as f64;
            m.diffuse_irradiance = 2.0 * k as f64;
            m.reflected_irradiance = 8.0 * k as f64;
            m.sun_elevation = 0.07 * k as f64 - 0.2;
            m.sun_azimuth = 0.3 * k as f64; // ignored in both
            m.pointing_error = 1.0; // ignored in both
            m.do_step(60.0 * k as f64, 60.0, &mut NoLog).unwrap();
        }
        assert_eq!(outputs(&a), outputs(&b), "{k}");
    }
    // axis_mode = 1 wins over perfect_tracking = false; the Boolean alone still works
    assert_eq!(b.effective_axis_mode(), AXIS_TRACKING);
    assert_eq!(a.effective_axis_mode(), AXIS_TRACKING);
    assert_eq!(in_the_dark().effective_axis_mode(), AXIS_INPUTS);
}

#[test]
fn fixed_vertical_axis_sees_the_sun_at_its_zenith_angle() {
    // thesis 4.2: an array always facing vertical (axis at the zenith)
    let mut m = with(in_the_dark(), |it| {
        it.axis_mode = AXIS_FIXED;
        it.axis_elevation = FRAC_PI_2;
    });
    m.initialize(0.0, &mut NoLog).unwrap();
    m.pointing_error = 0.3; // ignored
    m.ground_angle = 0.3; // ignored
    m.direct_irradiance = 1000.0;
    for (el_deg, az_deg) in [(62.5, 180.0), (30.0, 95.0), (5.0, 300.0), (0.0, 45.0), (-10.0, 10.0)] {
        m.sun_elevation = f64::to_radians(el_deg);
        m.sun_azimuth = f64::to_radians(az_deg);
        m.update_outputs(0.0, &mut NoLog).unwrap();
        let zenith = FRAC_PI_2 - m.sun_elevation;
        assert!((m.applied_pointing_error - zenith).abs() < 1e-15, "{el_deg}: {}", m.applied_pointing_error);
        assert_eq!(m.applied_ground_angle, PI);
        // the same as the inputs mode with beta_s = zenith angle, beta_g = pi
        let mut i = model(CONFIG_CAP);
        i.direct_irradiance = 1000.0;
        i.pointing_error = m.applied_pointing_error;
        i.ground_angle = PI;
        i.update_outputs(0.0, &mut NoLog).unwrap();
        assert_eq!(i.total_power, m.total_power, "{el_deg}");
    }
    // cap: cosine law while the whole cap is lit (zenith angle <= 30 deg)
    m.sun_elevation = 70f64.to_radians();
    m.update_outputs(0.0, &mut NoLog).unwrap();
    let p0 = 1000.0 * ETA0 * PI * 32.5f64.powi(2) * 0.75;
    assert!(rel(m.direct_power, p0 * 20f64.to_radians().cos()) < 1e-12);
}

#[test]
fn fixed_tilted_axis_geometry() {
    // axis 30 deg up, facing South: the Sun due South at 30 deg is on the axis; due North at 30 deg
    // is 120 deg off; due East on the horizon is 90 deg off
    let mut m = with(in_the_dark(), |it| {
        it.axis_mode = AXIS_FIXED;
        it.axis_azimuth = PI;
        it.axis_elevation = 30f64.to_radians();
    });
    m.initialize(0.0, &mut NoLog).unwrap();
    m.direct_irradiance = 1000.0;
    let mut check = |az: f64, el: f64, want_deg: f64| {
        m.sun_azimuth = f64::to_radians(az);
        m.sun_elevation = f64::to_radians(el);
        m.update_outputs(0.0, &mut NoLog).unwrap();
        assert!(
            (m.applied_pointing_error - want_deg.to_radians()).abs() < 1e-14,
            "{az} {el}: {}",
            m.applied_pointing_error.to_degrees()
        );
        assert!((m.applied_ground_angle - 120f64.to_radians()).abs() < 1e-15);
    };
    check(180.0, 30.0, 0.0);
    check(0.0, 30.0, 120.0);
    check(90.0, 0.0, 90.0);
    check(-180.0, 30.0, 0.0);
    assert!(angle_between(0.3, 0.2, 0.3, 0.2) == 0.0);
    assert!((angle_between(0.0, 0.0, PI, 0.0) - PI).abs() < 1e-15);
    // do_step notices a changed sun_azimuth (input bits include it)
    m.sun_azimuth = PI;
    m.sun_elevation = 30f64.to_radians();
    m.do_step(0.0, 1.0, &mut NoLog).unwrap();
    assert!(m.applied_pointing_error.abs() < 1e-14);
}

#[test]
fn bad_axis_parameters_rejected() {
    for m in [
        with(in_the_dark(), |it| {
            it.axis_mode = 3;
        }),
        with(in_the_dark(), |it| {
            it.axis_mode = -1;
        }),
        with(in_the_dark(), |it| {
            it.axis_mode = AXIS_FIXED;
            it.perfect_tracking = true;
        }),
        with(in_the_dark(), |it| {
            it.axis_mode = AXIS_FIXED;
            it.axis_elevation = 2.0;
        }),
    ] {
        let mut m = m;
        assert!(matches!(m.initialize(0.0, &mut NoLog), Err(ModelError::Error(_))), "{m:?}");
    }
}

/// A master may initialise with inputs it has not propagated (fmpy's `simulate_ssp` leaves them at
/// their start values, the noon operating point) and hand the first step others (0 at night): the
/// energy integral starts from the power of the first step's inputs, not from the initialisation's.
#[test]
fn the_first_trapezium_starts_from_the_first_steps_inputs() {
    let h = 0.05;
    let mut m = SolarArray::default();
    m.initialize(0.0, &mut NoLog).unwrap();
    assert!(m.total_power > 4e5, "the start values are the noon point: {} W", m.total_power);
    (m.direct_irradiance, m.diffuse_irradiance, m.reflected_irradiance) = (0.0, 0.0, 0.0);
    m.do_step(0.0, h, &mut NoLog).unwrap();
    assert_eq!(m.total_power, 0.0);
    assert_eq!(m.energy, 0.0, "the initialisation's power entered the integral");
    // The same inputs at initialisation and at the first step: the first step's power for the
    // whole step, as the trapezium of a constant power.
    let mut lit = SolarArray::default();
    lit.initialize(0.0, &mut NoLog).unwrap();
    let p = lit.total_power;
    lit.do_step(0.0, h, &mut NoLog).unwrap();
    assert_eq!(lit.energy, 0.5 * h * (p + p));
    // Restored mid-run, the flag comes with the state.
    let saved = lit.clone();
    lit.do_step(h, h, &mut NoLog).unwrap();
    let mut again = saved;
    again.do_step(h, h, &mut NoLog).unwrap();
    assert_eq!(again.energy.to_bits(), lit.energy.to_bits());
}
