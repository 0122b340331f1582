//! Spherical cap, Appendix A: closed form and typo-corrected A.7/A.9 (1-D
//! adaptive quadrature) against brute-force 2-D quadrature of max(0, n·s).

use solar::cap::{self, LightingCase};
use std::f64::consts::{FRAC_PI_2, PI};

const TOL: f64 = 1e-6;
const BF_TOL: f64 = 1e-8;

fn a60() -> f64 {
    60f64.to_radians()
}

/// Check both implementations against brute force at `beta`, return the worst relative error.
fn check(a: f64, beta: f64, expect: LightingCase) -> f64 {
    assert_eq!(cap::lighting_case(a, beta), expect, "case at a={a} beta={beta}");
    let bf = cap::projected_lit_area_bruteforce(a, beta, BF_TOL, 16);
    let cf = cap::projected_lit_area(a, beta);
    // The tolerance applies to the O(u) remainder integral, not to F ~ u⁵ near
    // the dark boundary, hence tighter than the 1e-9 a power evaluation needs.
    let ap = cap::projected_lit_area_appendix(a, beta, 1e-13);
    if expect == LightingCase::Dark {
        assert_eq!(cf, 0.0);
        assert_eq!(ap, 0.0);
        assert_eq!(bf, 0.0, "brute force should find nothing lit at beta={beta}");
        return 0.0;
    }
    assert!(bf > 0.0, "brute force found nothing lit at beta={beta}");
    let e1 = ((cf - bf) / bf).abs();
    let e2 = ((ap - bf) / bf).abs();
    assert!(e1 < TOL, "closed form {cf} vs brute force {bf} at beta={beta} (rel {e1:e})");
    if bf > 1e-9 {
        assert!(e2 < TOL, "appendix {ap} vs brute force {bf} at beta={beta} (rel {e2:e})");
    } else {
        // Within ~1e-5 rad of β = π/2 + a, F ~ 1e-13 results from cancelling
        // O(1e-2) terms in eq A.9 itself: only absolute accuracy is possible.
        assert!((ap - bf).abs() < 1e-16, "appendix {ap} vs brute force {bf} at beta={beta}");
    }
    e1
}

/// Offsets either side of each boundary: 1e-5 rad, 1e-3 rad and 0.5°.
const OFFSETS: [f64; 3] = [1e-5, 1e-3, 0.008_726_646_259_971_648];

#[test]
fn case1_and_boundary_pi2_minus_a() {
    let a = a60();
    let b0 = FRAC_PI_2 - a;
    check(a, 0.0, LightingCase::FullyLit);
    check(a, 10f64.to_radians(), LightingCase::FullyLit);
    check(a, b0, LightingCase::FullyLit);
    for d in OFFSETS {
        check(a, b0 - d, LightingCase::FullyLit);
        check(a, b0 + d, LightingCase::FarSideDark);
    }
}

#[test]
fn case2_and_boundary_pi2() {
    let a = a60();
    check(a, 45f64.to_radians(), LightingCase::FarSideDark);
    check(a, 70f64.to_radians(), LightingCase::FarSideDark);
    check(a, FRAC_PI_2, LightingCase::FarSideDark);
    for d in OFFSETS {
        check(a, FRAC_PI_2 - d, LightingCase::FarSideDark);
        check(a, FRAC_PI_2 + d, LightingCase::NearSideLit);
    }
}

#[test]
fn case3_case4_and_boundary_pi2_plus_a() {
    let a = a60();
    let b0 = FRAC_PI_2 + a;
    check(a, 110f64.to_radians(), LightingCase::NearSideLit);
    check(a, 135f64.to_radians(), LightingCase::NearSideLit);
    check(a, b0, LightingCase::Dark);
    for d in OFFSETS {
        check(a, b0 - d, LightingCase::NearSideLit);
        check(a, b0 + d, LightingCase::Dark);
    }
    check(a, 170f64.to_radians(), LightingCase::Dark);
    check(a, PI, LightingCase::Dark);
    // Closer than 1e-5 rad to the dark boundary F ~ u⁵ is below the rounding
    // of the O(u) terms: only absolute accuracy is meaningful (1e-16 of r²,
    // i.e. < 1e-10 W at 1 kW/m² on r = 32.5 m). Both forms stay in [0, 1e-16].
    for d in [1e-7, 1e-9, 1e-12] {
        let cf = cap::projected_lit_area(a, b0 - d);
        let ap = cap::projected_lit_area_appendix(a, b0 - d, 1e-10);
        assert!((0.0..1e-16).contains(&cf), "{cf}");
        assert!((ap - cf).abs() < 1e-16, "{ap} vs {cf}");
    }
}

#[test]
fn other_cap_angles_match_bruteforce() {
    // Central caps of the stepped arrays (15°, 30°) and a near-hemisphere.
    for a_deg in [15.0f64, 30.0, 85.0] {
        let a = a_deg.to_radians();
        for b_deg in [5.0, 80.0, 100.0] {
            let b = f64::to_radians(b_deg);
            let case = cap::lighting_case(a, b);
            check(a, b, case);
        }
    }
}

#[test]
fn hemisphere_limit_is_half_disc_plus_half_ellipse() {
    // a = π/2: the projection is a half disc plus a half ellipse, (π/2)(1 + cosβ).
    for k in 0..=36 {
        let b = PI * k as f64 / 36.0;
        let f = cap::projected_lit_area(FRAC_PI_2, b);
        let exact = 0.5 * PI * (1.0 + b.cos());
        assert!((f - exact).abs() < 1e-13, "beta={b}: {f} vs {exact}");
    }
}

#[test]
fn closed_form_equals_appendix_quadrature_on_dense_grid() {
    let a = a60();
    let mut worst = 0.0f64;
    for k in 0..=1800 {
        let b = PI * k as f64 / 1800.0;
        let cf = cap::projected_lit_area(a, b);
        let ap = cap::projected_lit_area_appendix(a, b, 1e-10);
        let scale = cf.abs().max(1e-3);
        worst = worst.max((cf - ap).abs() / scale);
    }
    assert!(worst < 1e-9, "worst relative difference {worst:e}");
}

#[test]
fn remainder_integral_matches_its_antiderivative() {
    // sinβ ∫ cosφ atan(cotβ secφ) dφ = [sinβ sinφ atan(cotβ secφ) − atan(cosβ tanφ) + cosβ φ]
    let anti = |b: f64, p: f64| {
        b.sin() * p.sin() * (b.cos() / b.sin() / p.cos()).atan() - (b.cos() * p.tan()).atan() + b.cos() * p
    };
    for (b_deg, lo, hi) in [(40.0f64, 2.5, 3.9), (100.0, -1.2, 1.2), (85.0, 1.7, 4.5)] {
        let b = b_deg.to_radians();
        let q = b.sin() * cap::remainder_integral(b, lo, hi, 1e-12);
        let e = anti(b, hi) - anti(b, lo);
        assert!((q - e).abs() < 1e-11 * e.abs().max(1.0), "beta={b_deg}: {q} vs {e}");
    }
}

#[test]
fn lit_surface_area_matches_bruteforce() {
    let a = a60();
    for b_deg in [30.5f64, 89.9, 90.1, 149.5, 150.5] {
        let b = b_deg.to_radians();
        let la = cap::lit_surface_area(a, b);
        let bf = cap::lit_surface_area_bruteforce(a, b, 1e-9, 16);
        if bf == 0.0 {
            assert_eq!(la, 0.0, "beta={b_deg}");
        } else {
            assert!(((la - bf) / bf).abs() < 1e-6, "beta={b_deg}: {la} vs {bf}");
        }
    }
    // Sanity: half the cap is lit at β = π/2, all at β = 0.
    assert!((cap::lit_surface_area(a, FRAC_PI_2) - PI * (1.0 - a.cos())).abs() < 1e-14);
    assert!((cap::lit_surface_area(a, 0.0) - 2.0 * PI * (1.0 - a.cos())).abs() < 1e-14);
}

#[test]
fn projected_area_is_continuous_and_monotone() {
    let a = a60();
    let mut prev = cap::projected_lit_area(a, 0.0);
    for k in 1..=18_000 {
        let b = PI * k as f64 / 18_000.0;
        let f = cap::projected_lit_area(a, b);
        assert!(f <= prev + 1e-15, "not non-increasing at beta={b}");
        assert!(prev - f < 2e-3, "jump at beta={b}");
        prev = f;
    }
}
