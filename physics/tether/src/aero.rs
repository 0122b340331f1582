//! Aerodynamic forces of the aerostat (eq 2.12) and of a tether element (eq 2.17), and the wind
//! field built from an [`AirProfile`] and the [`TetherInputs`].
use crate::air::AirProfile;
use crate::params::{TetherInputs, TetherParams};
use crate::vec3::V3;

/// Aerostat drag, eq 2.12: D0 = ½ ρ C_DB π r² |u| u, with u the (relative) wind.
#[inline]
pub(crate) fn aerostat_drag(p: &TetherParams, rho: f64, u: V3) -> V3 {
    u * (0.5 * rho * p.aerostat_drag_coeff * p.aerostat_area_m2() * u.norm())
}

/// Aerodynamic force on a tether element, eq 2.17 (weight excluded):
///
/// * L = ½ ρ C_L ∅ l (u × (u × Ŝ)),   C_L = C_n cosθ sinθ,
/// * D = ½ ρ C_D ∅ l |u| u,           C_D = C_f + C_n sin³θ,
///
/// with θ = arccos(û·Ŝ) (eq 2.16), C_n = 1.1, C_f = 0.02. Note u × (u × Ŝ) = u(u·Ŝ) − Ŝ|u|² is
/// *not* normalised (magnitude |u|² sinθ), so |L| = ½ρ∅l C_n sin²θ cosθ |u|² — the classical
/// cross-flow (Hoerner) lift; L lies in the plane of u and Ŝ, normal to u. The expression is
/// invariant under Ŝ → −Ŝ.
#[inline]
pub(crate) fn element_aero(p: &TetherParams, rho: f64, u: V3, s_hat: V3, len: f64) -> V3 {
    let u2 = u.dot(u);
    if u2 <= 1e-24 {
        return V3::ZERO;
    }
    let umag = u2.sqrt();
    let us = u.dot(s_hat);
    let cos_t = (us / umag).clamp(-1.0, 1.0);
    let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
    let k = 0.5 * rho * p.diameter_m * len;
    let cd = p.friction_drag_coeff + p.normal_drag_coeff * sin_t * sin_t * sin_t;
    let cl = p.normal_drag_coeff * cos_t * sin_t;
    // u × (u × Ŝ) = u (u·Ŝ) − Ŝ |u|²
    let uxuxs = u * us - s_hat * u2;
    u * (k * cd * umag) + uxuxs * (k * cl)
}

/// Wind field u_w(h) = (s·profile(h) + gust)·x̂_at (see [`TetherInputs`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct WindField {
    pub along: V3,
    pub scale: f64,
    pub gust: f64,
}

impl WindField {
    pub fn new<A: AirProfile + ?Sized>(p: &TetherParams, air: &A, inp: &TetherInputs) -> WindField {
        let u_ref = air.wind_speed(p.wind_ref_altitude_m);
        let scale = if u_ref.abs() > 1e-12 { inp.wind_speed_ref_m_s / u_ref } else { 0.0 };
        WindField { along: inp.along_hat(), scale, gust: inp.gust_along_m_s }
    }
    /// Wind vector at altitude h.
    #[inline]
    pub fn at<A: AirProfile + ?Sized>(&self, air: &A, h: f64) -> V3 {
        self.along * (self.scale * air.wind_speed(h) + self.gust)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn element_force_coefficients() {
        let p = TetherParams::baseline();
        let u = V3::new(10.0, 0.0, 0.0);
        // perpendicular element: pure drag with C_D = 0.02 + 1.1
        let f = element_aero(&p, 1.0, u, V3::Z, 1.0);
        let q = 0.5 * 1.0 * p.diameter_m * 100.0;
        assert!((f.x - q * 1.12).abs() < 1e-12 && f.z.abs() < 1e-12);
        // 45° element: drag C_D = 0.02 + 1.1 sin³, lift magnitude 1.1 sin² cos, lift ⟂ u
        let s = V3::new(1.0, 0.0, 1.0).unit();
        let f = element_aero(&p, 1.0, u, s, 1.0);
        let st = std::f64::consts::FRAC_1_SQRT_2;
        assert!((f.x - q * (0.02 + 1.1 * st.powi(3))).abs() < 1e-12);
        assert!((f.z.abs() - q * 1.1 * st.powi(3)).abs() < 1e-12);
        // cross-flow principle: the normal force on an element leaning downwind (top downwind of
        // bottom) points along u_n = u − (u·Ŝ)Ŝ, i.e. downwind *and down* → "lift" is negative
        assert!(f.z < 0.0);
        // invariance under S → −S
        let g = element_aero(&p, 1.0, u, -s, 1.0);
        assert!((f - g).norm() < 1e-12);
    }
}
