//! Isotropic diffuse-sky and ground-reflected light (thesis eqs 3.10–3.16, A.10–A.17, §3.3.2 and
//! the thermal loads of eqs 5.14–5.16): the one implementation shared by the solar array and the
//! thermal model.
//!
//! A plane element whose outward normal `n` makes the angle `ψ_g` with the **downward** vertical
//! `g` (`cosψ_g = n·g`, eq 3.14) sees, under an isotropic sky of horizontal irradiance `I_S` and an
//! isotropic ground of downward-facing irradiance `I_R`, the view factors (eqs 3.10–3.11)
//!
//! ```text
//! F_sky = (1 − cosψ_g)/2,   F_ground = (1 + cosψ_g)/2,   F_sky + F_ground = 1,
//! E = I_S F_sky + I_R F_ground = ½[(I_S + I_R) + (I_R − I_S) cosψ_g]              (3.12)
//! ```
//!
//! These are exact for every `ψ_g` as long as nothing else obstructs the element's hemisphere; on
//! a convex body (the cap, the sphere) nothing does. Integrated over a cap of half-angle `a` on the
//! unit sphere with its axis at `β_g` from the downward vertical, `∫ cosψ_g dA = π sin²a cosβ_g`
//! (the projected rim disc, exact: the flux of the constant field `g` through the cap), so
//!
//! ```text
//! sky area    S(a, β_g) = ½[2π(1 − cos a) − π sin²a cosβ_g]
//! ground area G(a, β_g) = ½[2π(1 − cos a) + π sin²a cosβ_g]
//! ```
//!
//! [`DiffuseModel::ViewFactor`] (the default) is this exact form. [`DiffuseModel::Thesis`] is eq A.17
//! as printed: the `(I_R − I_S) cosψ_g` term is kept only where `cosψ_g > 0` (the clipping of eqs
//! 3.12/3.16 and of the "cos φ = 0 outside ±90°" sentence of §5.2.4.6), which credits a sky-facing
//! element with `(I_S + I_R)/2`: half of the ground light it cannot see. Kept for reproducing the
//! thesis' numbers. The two coincide wherever every element faces the ground (`cosψ_g ≥ 0`
//! everywhere, i.e. `β_g ≤ π/2 − a` for a cap).

use crate::cap;
use std::f64::consts::PI;

/// Diffuse-sky / ground-reflected model for curved surfaces (cap, sphere, thermal mesh).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DiffuseModel {
    /// Eq A.17 as printed (reproduction option): the `(I_R − I_S) cosψ_g` term is integrated only
    /// over elements facing the ground (`cosψ_g > 0`):
    /// `P_D = ηr²/2 [2π(I_S+I_R)(1−cos a) + (I_R−I_S) F(a, β_g)]`, `F` the clipped integral A.10.
    Thesis,
    /// Exact isotropic view factors, eq 3.12 unclipped on every element (**default**):
    /// `P_D = ηr²/2 [2π(I_S+I_R)(1−cos a) + (I_R−I_S) π sin²a cosβ_g]`.
    #[default]
    ViewFactor,
}

/// View factors `(F_sky, F_ground)` of an unobstructed plane element (eqs 3.10–3.11);
/// `cos_psi_g` = normal · downward vertical, clamped to `[-1, 1]`.
#[inline]
pub fn element_view_factors(cos_psi_g: f64) -> (f64, f64) {
    let c = cos_psi_g.clamp(-1.0, 1.0);
    (0.5 * (1.0 - c), 0.5 * (1.0 + c))
}

/// Diffuse + reflected irradiance on a plane element (W/m²), eq 3.12 per `model`:
/// `½[(I_S + I_R) + (I_R − I_S) c]` with `c = cosψ_g` ([`DiffuseModel::ViewFactor`]) or
/// `c = max(cosψ_g, 0)` ([`DiffuseModel::Thesis`]). The per-element law used by the thermal mesh
/// (eqs 5.14–5.16) and by the flat treads of a stepped array.
#[inline]
pub fn element_irradiance(model: DiffuseModel, i_diffuse: f64, i_reflected: f64, cos_psi_g: f64) -> f64 {
    let c = cos_psi_g.clamp(-1.0, 1.0);
    let c = match model {
        DiffuseModel::ViewFactor => c,
        DiffuseModel::Thesis => c.max(0.0),
    };
    0.5 * ((i_diffuse + i_reflected) + (i_reflected - i_diffuse) * c)
}

/// `∫ cosψ_g dA` over a cap of half-angle `a` on the unit sphere whose axis is at `beta_g` (rad,
/// `[0, π]`) from the downward vertical, per `model`: `π sin²a cosβ_g` (exact) or the clipped
/// `F(a, β_g)` of eq A.10 (closed form of [`cap::projected_lit_area`]).
#[inline]
pub fn cap_cosine_integral(model: DiffuseModel, a: f64, beta_g: f64) -> f64 {
    match model {
        DiffuseModel::ViewFactor => PI * a.sin().powi(2) * beta_g.cos(),
        DiffuseModel::Thesis => cap::projected_lit_area(a, beta_g),
    }
}

/// Exact sky and ground view areas `(S, G)` of a cap on the unit sphere (multiply by `r²`):
/// `S + G = 2π(1 − cos a)`; the irradiance-weighted area is `I_S S + I_R G`.
pub fn cap_view_areas(a: f64, beta_g: f64) -> (f64, f64) {
    let area = cap::surface_area(a);
    let c = cap_cosine_integral(DiffuseModel::ViewFactor, a, beta_g);
    (0.5 * (area - c), 0.5 * (area + c))
}

/// Diffuse + reflected irradiance integrated over a cap of half-angle `a` on the unit sphere
/// (W per unit η per r²), eqs 3.16 / A.17 per `model`, with the cosine integral `cos_term`
/// (from [`cap_cosine_integral`]) supplied so that a caller with its own A.10 evaluator
/// (e.g. Appendix A quadrature) can use it.
#[inline]
pub fn cap_irradiance_with(a: f64, i_diffuse: f64, i_reflected: f64, cos_term: f64) -> f64 {
    0.5 * ((i_diffuse + i_reflected) * cap::surface_area(a) + (i_reflected - i_diffuse) * cos_term)
}

/// As [`cap_irradiance_with`] with the cosine integral of `model`.
#[inline]
pub fn cap_irradiance(model: DiffuseModel, a: f64, beta_g: f64, i_diffuse: f64, i_reflected: f64) -> f64 {
    cap_irradiance_with(a, i_diffuse, i_reflected, cap_cosine_integral(model, a, beta_g))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn element_view_factors_sum_to_one_and_limits() {
        for c in [-1.0, -0.3, 0.0, 0.7, 1.0] {
            let (s, g) = element_view_factors(c);
            assert!((s + g - 1.0).abs() < 1e-15);
        }
        assert_eq!(element_view_factors(-1.0), (1.0, 0.0)); // facing up: all sky
        assert_eq!(element_view_factors(1.0), (0.0, 1.0)); // facing down: all ground
        assert_eq!(element_view_factors(0.0), (0.5, 0.5)); // vertical wall
                                                           // Thesis clipping credits an up-facing element with half the ground light.
        assert_eq!(element_irradiance(DiffuseModel::ViewFactor, 30.0, 100.0, -1.0), 30.0);
        assert_eq!(element_irradiance(DiffuseModel::Thesis, 30.0, 100.0, -1.0), 65.0);
        assert_eq!(
            element_irradiance(DiffuseModel::Thesis, 30.0, 100.0, 0.4),
            element_irradiance(DiffuseModel::ViewFactor, 30.0, 100.0, 0.4)
        );
    }

    #[test]
    fn hemisphere_and_sphere_view_factor_limits() {
        // A dome (a = 90°) facing up sees 3/4 sky, 1/4 ground; facing down the reverse.
        let (s, g) = cap_view_areas(FRAC_PI_2, PI);
        assert!((s / (2.0 * PI) - 0.75).abs() < 1e-15 && (g / (2.0 * PI) - 0.25).abs() < 1e-15);
        // Its side-on (β_g = 90°) dome sees half and half.
        let (s, g) = cap_view_areas(FRAC_PI_2, FRAC_PI_2);
        assert!((s - g).abs() < 1e-14);
        // The whole sphere (two opposite hemispheres) sees sky and ground equally, whatever axis.
        for b in [0.0, 0.4, 1.3, 2.0] {
            let (s1, _) = cap_view_areas(FRAC_PI_2, b);
            let (s2, _) = cap_view_areas(FRAC_PI_2, PI - b);
            assert!((s1 + s2 - 2.0 * PI).abs() < 1e-13, "{b}");
        }
        // A tiny cap is a flat plate: sky fraction (1 − cosψ_g)/2 with ψ_g = β_g.
        let a = 1e-4;
        for b in [0.0, 1.0, 2.0, PI] {
            let (s, _) = cap_view_areas(a, b);
            assert!((s / cap::surface_area(a) - 0.5 * (1.0 - b.cos())).abs() < 1e-7, "{b}");
        }
    }

    /// Brute force: midpoint rule over the cap of (1 − n·g)/2 sinθ, no closed form used.
    fn sky_area_numeric(a: f64, beta_g: f64, clipped: bool) -> f64 {
        let (nt, np) = (400, 800);
        let (sb, cb) = beta_g.sin_cos();
        let mut sum = 0.0;
        for i in 0..nt {
            let th = (i as f64 + 0.5) * a / nt as f64;
            let (st, ct) = th.sin_cos();
            for j in 0..np {
                let ph = -PI + (j as f64 + 0.5) * 2.0 * PI / np as f64;
                let c = sb * ph.cos() * st + cb * ct;
                let c = if clipped { c.max(0.0) } else { c };
                sum += 0.5 * (1.0 - c) * st;
            }
        }
        sum * (a / nt as f64) * (2.0 * PI / np as f64)
    }

    #[test]
    fn cap_view_areas_match_direct_integration_both_models() {
        let a = 60f64.to_radians();
        for b in [0.1, 0.5, 1.2, FRAC_PI_2, 2.0, 2.6, PI] {
            let exact = cap_view_areas(a, b).0;
            let num = sky_area_numeric(a, b, false);
            assert!((exact - num).abs() < 2e-5 * cap::surface_area(a), "{b}: {exact} vs {num}");
            // Sky part of the thesis model (I_R = 0): ½(A − F) equals the clipped integral.
            let thesis = cap_irradiance(DiffuseModel::Thesis, a, b, 1.0, 0.0);
            let num_c = sky_area_numeric(a, b, true);
            assert!((thesis - num_c).abs() < 2e-5 * cap::surface_area(a), "{b}: {thesis} vs {num_c}");
        }
    }

    #[test]
    fn models_agree_exactly_when_the_whole_cap_faces_the_ground() {
        // β_g ≤ π/2 − a: every element has cosψ_g ≥ 0 (A.10 case 1, F = π sin²a cosβ_g).
        let a = 60f64.to_radians();
        for b in [0.0, 0.2, 0.5, FRAC_PI_2 - a] {
            for (is, ir) in [(30.0, 160.0), (40.0, 0.0), (0.0, 17.0)] {
                let t = cap_irradiance(DiffuseModel::Thesis, a, b, is, ir);
                let v = cap_irradiance(DiffuseModel::ViewFactor, a, b, is, ir);
                assert!((t - v).abs() <= 1e-13 * v.abs(), "{b}: {t} vs {v}");
            }
        }
        // Beyond it they differ, the thesis model always crediting more light when I_R > I_S.
        let b = FRAC_PI_2 - a + 0.05;
        assert!(
            cap_irradiance(DiffuseModel::Thesis, a, b, 30.0, 160.0)
                > cap_irradiance(DiffuseModel::ViewFactor, a, b, 30.0, 160.0)
        );
    }
}
