//! Configurations, stepped-array shading, Fig 3.7 shape, diffuse light,
//! cell temperature and the public API.

use solar::quadrature::{integrate, integrate_partitioned};
use solar::stepped::{self, StepLayout};
use solar::{cap, ArrayConfig, ArrayGeometry, ArrayKind, CapMethod, DiffuseModel, GeometryError, T0_K};
use std::f64::consts::{FRAC_PI_2, PI};

fn geo(c: ArrayConfig) -> ArrayGeometry {
    ArrayGeometry::new(&c).unwrap()
}
fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}
const I: f64 = 1000.0;

#[test]
fn zero_pointing_error_gives_projected_disc_power() {
    // Eqs 3.9 and 3.19: P = I η π r² sin²a for cap and both stepped arrays.
    for c in [ArrayConfig::cap(), ArrayConfig::aglietti(), ArrayConfig::redi()] {
        let g = geo(c);
        let expect = I * 0.152 * PI * 32.5f64.powi(2) * 60f64.to_radians().sin().powi(2);
        let p = g.power(I, 0.0, 0.0, 0.0, FRAC_PI_2, T0_K);
        assert!(rel(p.direct_w, expect) < 1e-12, "{:?}: {} vs {expect}", c.kind, p.direct_w);
        assert_eq!(p.diffuse_reflected_w, 0.0);
        assert_eq!(p.total_w, p.direct_w);
        // Everything is lit.
        assert!(rel(p.lit_area_m2, g.area_m2()) < 1e-12);
    }
}

#[test]
fn array_areas_eq_3_28_and_3_29() {
    let cap = geo(ArrayConfig::cap()).area_m2();
    let redi = geo(ArrayConfig::redi()).area_m2();
    assert_eq!(cap.round(), 3318.0, "cap area {cap}");
    assert_eq!(redi.round(), 2493.0, "Redi area {redi}");
    // Closed forms of eqs 3.28/3.29.
    let (r, a, ac) = (32.5f64, 60f64.to_radians(), 15f64.to_radians());
    assert!(rel(cap, 2.0 * PI * r * r * (1.0 - a.cos())) < 1e-13);
    let e329 = 2.0 * PI * r * r * (1.0 - ac.cos()) + PI * r * r * (a.sin().powi(2) - ac.sin().powi(2));
    assert!(rel(redi, e329) < 1e-13);
    // §3.4 quotes the difference of the rounded areas, 825 m² (unrounded: 825.7).
    assert_eq!(cap.round() - redi.round(), 825.0);
    assert!((cap - redi - 825.7).abs() < 0.05, "{}", cap - redi);
}

#[test]
fn step_geometry_follows_the_sphere() {
    for c in [ArrayConfig::aglietti(), ArrayConfig::redi()] {
        let ArrayKind::Stepped { a_c, n } = c.kind else { unreachable!() };
        for layout in [StepLayout::OuterEdgeOnSphere, StepLayout::InnerEdgeOnSphere] {
            let steps = stepped::build_steps(32.5, c.cap_half_angle, a_c, n, layout);
            assert_eq!(steps.len(), n);
            assert!(rel(steps[0].inner_radius_m, 32.5 * a_c.sin()) < 1e-15);
            assert!(rel(steps[n - 1].outer_radius_m, 32.5 * c.cap_half_angle.sin()) < 1e-15);
            for w in steps.windows(2) {
                assert_eq!(w[0].outer_radius_m, w[1].inner_radius_m);
                assert!(w[1].depth_m > w[0].depth_m, "risers deepen towards the edge");
            }
            let total: f64 = steps.iter().map(|s| s.area_m2).sum();
            let e317 = PI * 32.5f64.powi(2) * (c.cap_half_angle.sin().powi(2) - a_c.sin().powi(2));
            assert!(rel(total, e317) < 1e-13);
            let depth: f64 = steps.iter().map(|s| s.depth_m).sum();
            let expect = match layout {
                StepLayout::OuterEdgeOnSphere => 32.5 * (a_c.cos() - c.cap_half_angle.cos()),
                StepLayout::InnerEdgeOnSphere => {
                    32.5 * (a_c.cos() - (a_c + (c.cap_half_angle - a_c) * (n - 1) as f64 / n as f64).cos())
                }
            };
            assert!(rel(depth, expect) < 1e-12);
        }
    }
}

#[test]
fn newton_phi0_solves_eq_3_25() {
    for (ri, li, rn) in [(5.0f64, 3.0f64, 7.0f64), (10.0, 0.01, 10.005), (8.0, 1e6, 9.0), (8.0, 1.0001, 9.0)] {
        let p = stepped::phi0_newton(ri, li, rn);
        let closed = stepped::phi0_closed(ri, li, rn);
        assert!((p - closed).abs() < 1e-12, "{p} vs {closed}");
        let a = ri + li;
        let r_ellip = ri * a / ((a * p.sin()).powi(2) + (ri * p.cos()).powi(2)).sqrt();
        assert!(rel(r_ellip, rn) < 1e-12, "eq 3.25 residual");
    }
}

#[test]
fn eq_3_22_sector_area_and_tail_form() {
    let (ri, li) = (7.0f64, 2.5f64);
    let (a, b) = (ri + li, ri);
    for k in 0..=20 {
        let phi = FRAC_PI_2 * k as f64 / 20.0;
        // Direct polar quadrature ½∫ r(φ)² dφ.
        let q = integrate(
            |t: f64| 0.5 * (a * b).powi(2) / ((a * t.sin()).powi(2) + (b * t.cos()).powi(2)),
            0.0,
            phi,
            1e-14,
            1e-14,
            100,
        )
        .value;
        assert!((stepped::ellipse_sector_area(ri, li, phi) - q).abs() < 1e-11);
        if k > 0 {
            let tail = stepped::ellipse_sector_area(ri, li, FRAC_PI_2) - stepped::ellipse_sector_area(ri, li, phi);
            assert!((stepped::ellipse_tail_area(ri, li, phi) - tail).abs() < 1e-11);
        }
    }
    assert!(rel(stepped::ellipse_sector_area(ri, li, FRAC_PI_2), PI * a * b / 4.0) < 1e-15);
}

/// Shadow area on the tread by direct polar quadrature of the half-ellipse ∩ annulus.
fn shadow_quadrature(ri: f64, rn: f64, li: f64) -> f64 {
    let a = ri + li;
    // Kinks at ±φ0: start from 64 panels so no kink hides inside one panel.
    integrate_partitioned(
        |t: f64| {
            let re = a * ri / ((a * t.sin()).powi(2) + (ri * t.cos()).powi(2)).sqrt();
            0.5 * (re.min(rn).powi(2) - ri * ri).max(0.0)
        },
        -FRAC_PI_2,
        FRAC_PI_2,
        64,
        1e-12,
        1e-12,
        4000,
    )
    .value
}

#[test]
fn shadow_area_eq_3_26_matches_its_geometric_definition() {
    let (ri, rn) = (10.0f64, 12.0f64);
    let mut prev = 0.0;
    for k in 1..=60 {
        let li = 0.1 * k as f64; // crosses r_{i+1} − r_i = 2 at k = 20
        let s = stepped::shadow_area(ri, rn, li);
        let q = shadow_quadrature(ri, rn, li);
        assert!(rel(s, q) < 1e-8, "l={li}: {s} vs {q}");
        assert!(s > prev, "shadow must grow with l");
        prev = s;
    }
    // Continuity at the branch switch l = r_{i+1} − r_i.
    let l0 = rn - ri;
    let below = stepped::shadow_area(ri, rn, l0 * (1.0 - 1e-12));
    let above = stepped::shadow_area(ri, rn, l0 * (1.0 + 1e-12));
    assert!((below - above).abs() < 1e-9);
    // l → ∞ limit (strip |y| < r_i behind the inner disc) and large finite l agree.
    let inf = stepped::shadow_area(ri, rn, f64::INFINITY);
    assert!(rel(stepped::shadow_area(ri, rn, 1e9), inf) < 1e-8);
    assert!(inf < PI * (rn * rn - ri * ri) / 2.0 + 1e-9);
}

fn direct(g: &ArrayGeometry, deg: f64) -> f64 {
    g.power(I, 0.0, 0.0, deg.to_radians(), 0.0, T0_K).direct_w
}

#[test]
fn fig_3_7_cap_follows_cosine_law_then_lies_above() {
    let g = geo(ArrayConfig::cap());
    let p0 = direct(&g, 0.0);
    // Whole cap lit (β ≤ 90° − a = 30°): exactly the cosine law (eq A.2).
    for k in 0..=300 {
        let d = 0.1 * k as f64;
        let cosine = p0 * d.to_radians().cos();
        assert!(rel(direct(&g, d), cosine) < 1e-13, "beta={d}");
    }
    // Beyond: strictly above the cosine law (checked well clear of rounding).
    for k in 1..=600 {
        let d = 30.0 + 0.1 * k as f64;
        let cosine = p0 * d.to_radians().cos().max(0.0);
        let p = direct(&g, d);
        assert!(p > cosine + 1e-9 * p0, "beta={d}: {p} vs {cosine}");
    }
}

/// Angle above which a stepped array's central cap lifts it over the cosine law.
fn crossing_deg(g: &ArrayGeometry, p0: f64) -> f64 {
    let mut k = 1;
    while k <= 9000 {
        let d = 0.01 * k as f64;
        if direct(g, d) >= p0 * d.to_radians().cos() {
            return d;
        }
        k += 1;
    }
    90.0
}

#[test]
fn fig_3_7_stepped_arrays_below_cosine_law_and_redi_below_aglietti() {
    let cap = geo(ArrayConfig::cap());
    let ag = geo(ArrayConfig::aglietti());
    let redi = geo(ArrayConfig::redi());
    let p0 = direct(&cap, 0.0);
    // Below the cosine law from the smallest error up to where the central
    // cap's own above-cosine gain outweighs the residual step power (the
    // cosine law reaches 0 at 90° while the cap still produces power).
    let x_ag = crossing_deg(&ag, p0);
    let x_redi = crossing_deg(&redi, p0);
    eprintln!("cosine-law crossings: Aglietti {x_ag}°, Redi {x_redi}°");
    assert!(x_ag > 80.0 && x_redi > x_ag, "crossings {x_ag} {x_redi}");
    for k in 1..=8000 {
        let d = 0.01 * k as f64;
        let cosine = p0 * d.to_radians().cos();
        let (pa, pr) = (direct(&ag, d), direct(&redi, d));
        if d < x_ag {
            assert!(pa < cosine, "Aglietti at {d}: {pa} vs {cosine}");
        }
        if d < x_redi {
            assert!(pr < cosine, "Redi at {d}: {pr} vs {cosine}");
        }
        assert!(pr < pa, "Redi must lie below Aglietti at {d}: {pr} vs {pa}");
        assert!(pa < direct(&cap, d), "stepped below the cap at {d}");
    }
    // Very small errors already lose power to shading (loss is linear in β).
    let d = 0.01;
    assert!(direct(&redi, d) < p0 * d.to_radians().cos() * (1.0 - 1e-5));
}

#[test]
fn stepped_power_is_cap_plus_unshaded_steps_eq_3_27() {
    let g = geo(ArrayConfig::redi());
    let b = 12f64.to_radians();
    let eta = 0.152;
    let ac = 15f64.to_radians();
    let pcap = I * eta * 32.5f64.powi(2) * cap::projected_lit_area(ac, b);
    let mut steps = 0.0;
    for s in g.steps() {
        steps += s.area_m2 - stepped::shadow_area(s.inner_radius_m, s.outer_radius_m, s.depth_m * b.tan());
    }
    let expect = pcap + I * eta * b.cos() * steps;
    assert!(rel(g.power(I, 0.0, 0.0, b, 0.0, T0_K).direct_w, expect) < 1e-13);
    // Treads face away for β ≥ 90°: only the central cap (up to 90° + a_c).
    let p = g.power(I, 0.0, 0.0, 100f64.to_radians(), 0.0, T0_K).direct_w;
    assert!(rel(p, I * eta * 32.5f64.powi(2) * cap::projected_lit_area(ac, 100f64.to_radians())) < 1e-13);
    assert_eq!(g.power(I, 0.0, 0.0, 106f64.to_radians(), 0.0, T0_K).direct_w, 0.0);
}

#[test]
fn cell_temperature_eq_5_42() {
    let c = ArrayConfig::cap();
    assert!((c.module_efficiency() - 0.152).abs() < 1e-15);
    assert!((c.efficiency(T0_K) - 0.152).abs() < 1e-15);
    assert!((c.efficiency(T0_K + 50.0) - 0.152 * 0.95).abs() < 1e-15);
    assert!((c.efficiency(T0_K - 40.0) - 0.152 * 1.04).abs() < 1e-15);
    assert_eq!(c.efficiency(T0_K + 2000.0), 0.0, "floored at zero");
    let g = geo(c);
    let hot = g.power(I, 100.0, 50.0, 0.3, 2.0, 348.15);
    let cold = g.power(I, 100.0, 50.0, 0.3, 2.0, T0_K);
    assert!(rel(hot.total_w, 0.95 * cold.total_w) < 1e-14);
    assert_eq!(hot.lit_area_m2, cold.lit_area_m2);
}

#[test]
fn diffuse_cap_thesis_model_cases_a11_to_a17() {
    // Eq A.17 is the reproduction option (the default is the exact view-factor model).
    let g = geo(ArrayConfig { diffuse_model: DiffuseModel::Thesis, ..ArrayConfig::cap() });
    let (is, ir) = (80.0, 30.0);
    let (r, a, eta) = (32.5f64, 60f64.to_radians(), 0.152);
    let pd = |bg: f64| g.power(0.0, is, ir, 0.0, bg, T0_K).diffuse_reflected_w;
    // Case 1 (A.11).
    for bg in [0.0, 0.3, FRAC_PI_2 - a] {
        let e = PI * eta * r * r / 2.0 * (2.0 * (is + ir) * (1.0 - a.cos()) + (ir - is) * a.sin().powi(2) * bg.cos());
        assert!(rel(pd(bg), e) < 1e-12);
    }
    // Case 4 (A.17): array facing the sky, cosine term clipped to zero.
    for bg in [FRAC_PI_2 + a, 2.8, PI] {
        let e = PI * eta * r * r * (is + ir) * (1.0 - a.cos());
        assert!(rel(pd(bg), e) < 1e-12);
    }
    // Cases 2/3 (A.14/A.16): the clipped integral equals brute force.
    for bg in [1.2f64, 2.2] {
        let f = cap::projected_lit_area_bruteforce(a, bg, 1e-8, 16);
        let e = eta * r * r / 2.0 * (2.0 * PI * (is + ir) * (1.0 - a.cos()) + (ir - is) * f);
        assert!(rel(pd(bg), e) < 1e-6);
    }
}

#[test]
fn diffuse_view_factor_model_and_flat_plate_limit() {
    let mut c = ArrayConfig::cap();
    c.diffuse_model = DiffuseModel::ViewFactor;
    let (is, ir) = (80.0, 30.0);
    // Tiny cap facing the sky (β_g = π) behaves as a flat plate: I_S η A.
    c.cap_half_angle = 1e-3;
    let g = geo(c);
    let p = g.power(0.0, is, ir, 0.0, PI, T0_K).diffuse_reflected_w;
    assert!(rel(p, is * 0.152 * g.area_m2()) < 1e-6);
    let p = g.power(0.0, is, ir, 0.0, 0.0, T0_K).diffuse_reflected_w;
    assert!(rel(p, ir * 0.152 * g.area_m2()) < 1e-6);
    // The two models agree when the whole cap faces the ground (case 1).
    let mut t = ArrayConfig::cap();
    let mut v = t;
    v.diffuse_model = DiffuseModel::ViewFactor;
    t.diffuse_model = DiffuseModel::Thesis;
    let (gt, gv) = (geo(t), geo(v));
    let pt = gt.power(0.0, is, ir, 0.0, 0.2, T0_K).diffuse_reflected_w;
    let pv = gv.power(0.0, is, ir, 0.0, 0.2, T0_K).diffuse_reflected_w;
    assert!(rel(pt, pv) < 1e-13);
    // Facing the sky with I_S > I_R, the thesis clipping gives sky-facing
    // elements (I_S + I_R)/2 instead of (1 − cosψ_g)/2·I_S + (1 + cosψ_g)/2·I_R,
    // i.e. it under-counts the sky.
    let pt = gt.power(0.0, is, ir, 0.0, 2.5, T0_K).diffuse_reflected_w;
    let pv = gv.power(0.0, is, ir, 0.0, 2.5, T0_K).diffuse_reflected_w;
    assert!(pt < pv, "{pt} vs {pv}");
}

#[test]
fn diffuse_stepped_is_cap_eq_3_16_plus_steps_eq_3_12() {
    let g = geo(ArrayConfig { diffuse_model: DiffuseModel::Thesis, ..ArrayConfig::redi() });
    let (is, ir, bg) = (80.0, 30.0, 2.4f64);
    let (r, ac, eta) = (32.5f64, 15f64.to_radians(), 0.152);
    let cap_part =
        eta * r * r / 2.0 * (2.0 * PI * (is + ir) * (1.0 - ac.cos()) + (ir - is) * cap::projected_lit_area(ac, bg));
    let a_steps = g.steps_area_m2();
    let steps = (is + ir) * eta / 2.0 * a_steps + (ir - is) * eta / 2.0 * a_steps * bg.cos();
    let p = g.power(0.0, is, ir, 0.0, bg, T0_K).diffuse_reflected_w;
    assert!(rel(p, cap_part + steps) < 1e-13);
    // The cap array collects more diffuse light than Redi's (larger, curved area; §3.4).
    let pc = geo(ArrayConfig { diffuse_model: DiffuseModel::Thesis, ..ArrayConfig::cap() })
        .power(0.0, is, ir, 0.0, bg, T0_K)
        .diffuse_reflected_w;
    assert!(pc > p);
    // Default (exact view factors): cap part π sin²a_c cosβ_g, treads unchanged.
    let gv = geo(ArrayConfig::redi());
    assert_eq!(gv.config().diffuse_model, DiffuseModel::ViewFactor);
    let cap_vf =
        eta * r * r / 2.0 * (2.0 * PI * (is + ir) * (1.0 - ac.cos()) + (ir - is) * PI * ac.sin().powi(2) * bg.cos());
    let pv = gv.power(0.0, is, ir, 0.0, bg, T0_K).diffuse_reflected_w;
    assert!(rel(pv, cap_vf + steps) < 1e-13);
}

#[test]
fn sun_tracking_cap_sky_diffuse_models_agree_while_the_cap_faces_the_ground() {
    // Sky diffuse only (I_R = 0): the models coincide for β_g ≤ π/2 − a = 30°, where every
    // element faces the ground; for a Sun-pointing cap (β_g = 90° + e) they differ at all
    // elevations, by at most the up-facing elements' share.
    let t = geo(ArrayConfig { diffuse_model: DiffuseModel::Thesis, ..ArrayConfig::cap() });
    let v = geo(ArrayConfig::cap());
    for bg_deg in [0.0f64, 10.0, 20.0, 29.9, 30.0] {
        let b = bg_deg.to_radians();
        let (pt, pv) = (
            t.power(0.0, 40.0, 0.0, 0.0, b, T0_K).diffuse_reflected_w,
            v.power(0.0, 40.0, 0.0, 0.0, b, T0_K).diffuse_reflected_w,
        );
        assert!(rel(pt, pv) < 1e-12, "{bg_deg}: {pt} {pv}");
    }
    for bg_deg in [31.0f64, 90.0, 150.0] {
        let b = bg_deg.to_radians();
        let (pt, pv) = (
            t.power(0.0, 40.0, 0.0, 0.0, b, T0_K).diffuse_reflected_w,
            v.power(0.0, 40.0, 0.0, 0.0, b, T0_K).diffuse_reflected_w,
        );
        assert!(pt < pv, "{bg_deg}: clipping must under-count the sky, {pt} {pv}");
    }
    // A cap facing straight up (β_g = 180°) with realistic I_R: A.17 credits (I_R + I_S)/2 to
    // every element; the exact model gives the sky view area S and the ground view area
    // G = ½[2π(1 − cos a) − π sin²a] (the rim tilted 60° sees some ground).
    let up = PI;
    let (is, ir) = (39.0, 164.0);
    let k = 0.152 * 32.5f64.powi(2);
    let dt = t.power(0.0, is, ir, 0.0, up, T0_K).diffuse_reflected_w;
    let dv = v.power(0.0, is, ir, 0.0, up, T0_K).diffuse_reflected_w;
    let (s_area, g_area) = solar::diffuse::cap_view_areas(60f64.to_radians(), up);
    assert!(rel(g_area, PI / 8.0) < 1e-14);
    assert!(rel(dv, k * (is * s_area + ir * g_area)) < 1e-13);
    assert!(rel(dt, k * 0.5 * (is + ir) * (s_area + g_area)) < 1e-13);
    // Difference (I_R − I_S)/2 · π sin²a · ηr² = 23.6 kW of ground light it cannot see.
    assert!(rel(dt - dv, k * 0.5 * (ir - is) * PI * 0.75) < 1e-12, "{}", dt - dv);
}

#[test]
fn appendix_quadrature_method_matches_closed_form_through_the_api() {
    let mut c = ArrayConfig::redi();
    c.cap_method = CapMethod::AppendixQuadrature { rel_tol: 1e-10 };
    let q = geo(c);
    let f = geo(ArrayConfig::redi());
    for k in 0..=180 {
        let b = PI * k as f64 / 180.0;
        let (pq, pf) = (q.power(I, 10.0, 5.0, b, PI - b, T0_K), f.power(I, 10.0, 5.0, b, PI - b, T0_K));
        assert!((pq.direct_w - pf.direct_w).abs() <= 1e-9 * pf.direct_w.abs().max(1.0), "beta={b}");
    }
}

#[test]
fn lit_area_and_angle_folding() {
    let g = geo(ArrayConfig::cap());
    let p = g.power(I, 0.0, 0.0, FRAC_PI_2, 0.0, T0_K);
    assert!(rel(p.lit_area_m2, g.area_m2() / 2.0) < 1e-13, "half the cap lit at 90°");
    assert_eq!(g.power(I, 0.0, 0.0, 2.7, 0.0, T0_K).lit_area_m2, 0.0);
    // Negative angles fold onto |β|; > π is clamped.
    assert_eq!(g.power(I, 1.0, 2.0, -0.4, -1.0, T0_K), g.power(I, 1.0, 2.0, 0.4, 1.0, T0_K));
    assert_eq!(g.power(I, 1.0, 2.0, 4.0, 4.0, T0_K), g.power(I, 1.0, 2.0, PI, PI, T0_K));
    let s = geo(ArrayConfig::aglietti());
    let p = s.power(I, 0.0, 0.0, 0.2, 0.0, T0_K);
    assert!(p.lit_area_m2 < s.area_m2() && p.lit_area_m2 > 0.9 * s.area_m2());
}

#[test]
fn invalid_configurations_are_rejected() {
    let mut c = ArrayConfig::cap();
    c.sphere_radius_m = -1.0;
    assert!(matches!(ArrayGeometry::new(&c), Err(GeometryError::InvalidRadius(_))));
    let mut c = ArrayConfig::cap();
    c.cap_half_angle = 2.0;
    assert!(matches!(ArrayGeometry::new(&c), Err(GeometryError::InvalidHalfAngle(_))));
    let mut c = ArrayConfig::redi();
    c.kind = ArrayKind::Stepped { a_c: 1.2, n: 3 };
    assert!(matches!(ArrayGeometry::new(&c), Err(GeometryError::InvalidCentralCap(_))));
    c.kind = ArrayKind::Stepped { a_c: 0.2, n: 0 };
    assert_eq!(ArrayGeometry::new(&c), Err(GeometryError::NoSteps));
    let mut c = ArrayConfig::cap();
    c.cell_efficiency = f64::NAN;
    assert_eq!(ArrayGeometry::new(&c), Err(GeometryError::InvalidEfficiency));
}
