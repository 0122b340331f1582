//! Static model: catenary check (eq 2.11), baseline mean-wind case (4.5.1, 2.2.6.2.2), scheme
//! convergence and 3-D wind direction handling.
use tether::*;

fn baseline() -> (TetherParams, TetherInputs, IsaAir) {
    (TetherParams::baseline(), TetherInputs::baseline(), IsaAir::default())
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

#[test]
fn baseline_is_table_2_1() {
    let p = TetherParams::baseline();
    // radius, not diameter: π r² = 3318 m² (Table 2.1 projected area)
    assert!((p.aerostat_area_m2() - table_2_1::PROJECTED_AREA_M2).abs() / 3318.0 < 1e-3);
    assert_eq!(p.length_m, 6000.0);
    assert!((p.weight_per_length_n_m() * p.length_m - 34.2e3).abs() < 1e-6);
    assert!((table_2_1::net_lift_n() - 319.2e3).abs() < 1e-6);
    // sized cross-section: ~21 mm, Y·A ~ 36 MN
    assert!(p.diameter_m > 0.019 && p.diameter_m < 0.023, "d = {}", p.diameter_m);
}

/// With tether aerodynamics and stretching switched off the discretised solver must reproduce
/// the closed-form catenary of eq 2.11 within 0.1 % in position.
#[test]
fn reproduces_catenary_eq_2_11() {
    let (p, inp, air) = baseline();
    for scheme in [StaticScheme::Rk4, StaticScheme::ThesisEuler] {
        let n = if scheme == StaticScheme::Rk4 { 50 } else { 2000 };
        let so = StaticOptions { tether_aero: false, stretching: false, scheme, n_elements: n, ..Default::default() };
        let s = solve_static(&p, &air, &inp, &so).unwrap();
        assert!(s.ground_residual_m <= so.tolerance_m);
        let d = s.aerostat_drag;
        let cat = Catenary {
            drag_n: (d[0] * d[0] + d[1] * d[1]).sqrt(),
            lift_n: inp.net_lift_n,
            weight_per_length_n_m: p.weight_per_length_n_m(),
            length_m: p.length_m,
        };
        let at = s.along_track;
        let mut worst: f64 = 0.0;
        for (i, r) in s.nodes.iter().enumerate() {
            let s_from_ground = p.length_m - i as f64 * s.element_length_m;
            let (xc, yc) = cat.point_at_arclength(s_from_ground);
            let x = r[0] * at[0] + r[1] * at[1];
            let err = ((x - xc).powi(2) + (r[2] - yc).powi(2)).sqrt();
            let scale = (xc * xc + yc * yc).sqrt().max(1.0);
            if i < n {
                worst = worst.max(err / scale);
            }
            // also eq 2.11 directly: y(x)
            assert!((cat.height_at(x) - r[2]).abs() < 1e-3 * p.length_m);
        }
        assert!(worst < 1e-3, "{scheme:?}: worst relative position error {worst}");
        let (xt, yt) = cat.top();
        let o = s.outputs();
        assert!((o.along_track_m - xt).abs() / xt < 1e-3);
        assert!((o.altitude_m - yt).abs() / yt < 1e-3);
        if scheme == StaticScheme::Rk4 {
            assert!(worst < 1e-6, "RK4 should be essentially exact: {worst}");
        }
    }
}

/// Baseline in the mean wind: top-segment inclination 15.25° ± 2° (4.5.1) and aerostat tension
/// within 10 % of 336 kN (2.2.6.2.2).
#[test]
fn baseline_mean_wind() {
    let (p, inp, air) = baseline();
    let s = solve_static(&p, &air, &inp, &StaticOptions::default()).unwrap();
    let o = s.outputs();
    let inc = o.inclination_rad.to_degrees();
    let inc_t = s.top_tangent_inclination_rad().to_degrees();
    assert!((inc - 15.25).abs() < 2.0, "top chord inclination {inc}");
    assert!((inc_t - 15.25).abs() < 2.0, "top tangent inclination {inc_t}");
    assert!((o.tension_top_n - 336e3).abs() / 336e3 < 0.10, "T_top {}", o.tension_top_n);
    // eq 2.13: the top tension is the aerostat lift + drag
    let l = s.aerostat_lift;
    let d = s.aerostat_drag;
    let s1 = [l[0] + d[0], l[1] + d[1], l[2] + d[2]];
    assert!((norm(s1) - o.tension_top_n).abs() < 1e-6);
    // geometry: downwind (wind from the South → +x North), in the wind plane, below l_teth
    assert!(o.along_track_m > 1000.0 && o.along_track_m < 3000.0, "along {}", o.along_track_m);
    assert!(o.aerostat_position_m[0] > 0.0 && o.lateral_m.abs() < 1e-6);
    assert!(o.altitude_m < p.length_m && o.altitude_m > 5000.0);
    // the anchor carries less than the aerostat pull (tether weight is carried on the way down)
    assert!(o.tension_ground_n < o.tension_top_n);
    // a points up towards the aerostat, unit length
    assert!((norm(o.top_unit) - 1.0).abs() < 1e-12 && o.top_unit[2] > 0.9);
}

#[test]
fn hooke_stretching_eq_2_14() {
    let (p, inp, air) = baseline();
    let s = solve_static(&p, &air, &inp, &StaticOptions { scheme: StaticScheme::ThesisEuler, ..Default::default() })
        .unwrap();
    let ea = p.axial_stiffness_n();
    for i in 1..s.nodes.len() {
        let a = s.nodes[i - 1];
        let b = s.nodes[i];
        let l = norm([a[0] - b[0], a[1] - b[1], a[2] - b[2]]);
        let t = norm(s.tensions[i - 1]);
        assert!((l - (t / (ea / s.element_length_m) + s.element_length_m)).abs() < 1e-9);
    }
}

#[test]
fn schemes_converge() {
    let (p, inp, air) = baseline();
    let rk =
        |n| solve_static(&p, &air, &inp, &StaticOptions { n_elements: n, ..Default::default() }).unwrap().outputs();
    let eu = |n| {
        solve_static(
            &p,
            &air,
            &inp,
            &StaticOptions { n_elements: n, scheme: StaticScheme::ThesisEuler, ..Default::default() },
        )
        .unwrap()
        .outputs()
    };
    let (a, b) = (rk(50), rk(400));
    assert!((a.along_track_m - b.along_track_m).abs() < 1e-2);
    assert!((a.altitude_m - b.altitude_m).abs() < 1e-2);
    // thesis-Euler march is first order: error shrinks ~N
    let e50 = (eu(50).along_track_m - b.along_track_m).abs();
    let e400 = (eu(400).along_track_m - b.along_track_m).abs();
    assert!(e400 < e50 / 4.0, "e50 {e50}, e400 {e400}");
}

/// The static solution is 3-D: it lies in the vertical plane of the wind, for any direction.
#[test]
fn wind_direction_3d() {
    let (p, inp, air) = baseline();
    let from_east = TetherInputs { wind_from_azimuth_rad: std::f64::consts::FRAC_PI_2, ..inp };
    let a = solve_static(&p, &air, &inp, &StaticOptions::default()).unwrap().outputs();
    let b = solve_static(&p, &air, &from_east, &StaticOptions::default()).unwrap().outputs();
    // wind from the East blows towards the West = +y
    assert!(b.aerostat_position_m[1] > 1000.0 && b.aerostat_position_m[0].abs() < 1e-6);
    assert!((a.along_track_m - b.along_track_m).abs() < 1e-6);
    assert!((a.inclination_rad - b.inclination_rad).abs() < 1e-12);
}

/// More wind → more inclination and tension; no wind → vertical.
#[test]
fn wind_speed_trend() {
    let (p, inp, air) = baseline();
    let run = |u| {
        solve_static(&p, &air, &TetherInputs { wind_speed_ref_m_s: u, ..inp }, &StaticOptions::default())
            .unwrap()
            .outputs()
    };
    let (a, b, c) = (run(0.0), run(20.1), run(30.0));
    assert!(a.inclination_rad < 1e-9 && (a.altitude_m - 6000.0) > 0.0);
    assert!(a.inclination_rad < b.inclination_rad && b.inclination_rad < c.inclination_rad);
    assert!(b.tension_top_n < c.tension_top_n);
}

#[test]
fn slack_is_reported() {
    let (p, inp, air) = baseline();
    let r = solve_static(
        &p,
        &air,
        &TetherInputs { net_lift_n: 10e3, wind_speed_ref_m_s: 0.0, ..inp },
        &StaticOptions::default(),
    );
    assert!(matches!(r, Err(TetherError::Slack)), "{r:?}");
}
