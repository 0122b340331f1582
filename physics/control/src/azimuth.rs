//! Azimuth law of 4.8.1 (Fig 4.21): full-state feedback `τ = −K x` with `x = [θ − θ_d, ω]`
//! (azimuth error, aerostat rate) on the double integrator `J θ̈ = τ`, saturated at the fans'
//! 71.5 kN m; the LQR gain of that model in closed form.

use serde::{Deserialize, Serialize};

/// Torque limit of 4.8.1: 2200 N of fan thrust at 50 kW on a 32.5 m arm.
pub const TORQUE_LIMIT: f64 = 71.5e3;

/// Gains of the first pattern search (no constraints), 4.8.1.
pub const K_UNCONSTRAINED: [f64; 2] = [13.75e6, 75.5e6];
/// Gains of the constrained pattern search, 4.8.1.
pub const K_CONSTRAINED: [f64; 2] = [13e6, 306e6];

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AzimuthLaw {
    /// K0 (N m/rad) on the azimuth error.
    pub k0: f64,
    /// K1 (N m s/rad) on the aerostat rate.
    pub k1: f64,
    /// Saturation |τ| ≤ limit; `None` for none.
    pub torque_limit: Option<f64>,
}

impl Default for AzimuthLaw {
    fn default() -> Self {
        AzimuthLaw { k0: K_UNCONSTRAINED[0], k1: K_UNCONSTRAINED[1], torque_limit: Some(TORQUE_LIMIT) }
    }
}

impl AzimuthLaw {
    /// Unsaturated `−K x`.
    pub fn raw_torque(&self, error: f64, rate: f64) -> f64 {
        -(self.k0 * error + self.k1 * rate)
    }

    /// `sat(−K x)`.
    pub fn torque(&self, error: f64, rate: f64) -> f64 {
        let t = self.raw_torque(error, rate);
        match self.torque_limit {
            Some(l) => t.clamp(-l, l),
            None => t,
        }
    }
}

/// LQR gain for `J θ̈ = τ` (A = [[0, 1], [0, 0]], B = [0, 1/J]) with Q = diag(Q0, Q1) and R:
/// the stabilising solution of the continuous algebraic Riccati equation in closed form gives
/// `K0 = √(Q0/R)`, `K1 = √(Q1/R + 2 J √(Q0/R))`. `None` unless Q0 > 0, Q1 ≥ 0, R > 0
/// (an invalid input to the LQR method in the pattern search of 4.8.1).
pub fn lqr_double_integrator(inertia: f64, q0: f64, q1: f64, r: f64) -> Option<[f64; 2]> {
    if !(q0 > 0.0 && q1 >= 0.0 && r > 0.0 && inertia > 0.0) || !(q0.is_finite() && q1.is_finite() && r.is_finite()) {
        return None;
    }
    let k0 = (q0 / r).sqrt();
    let k1 = (q1 / r + 2.0 * inertia * k0).sqrt();
    Some([k0, k1])
}

/// Riccati solution P (row-major [p11, p12, p22]) for the same problem.
pub fn riccati_double_integrator(inertia: f64, q0: f64, q1: f64, r: f64) -> Option<[f64; 3]> {
    let [k0, k1] = lqr_double_integrator(inertia, q0, q1, r)?;
    // K = R⁻¹ Bᵀ P = (1/(R J)) [p12, p22]; p11 = p12 p22 /(R J²).
    let p12 = k0 * r * inertia;
    let p22 = k1 * r * inertia;
    Some([p12 * p22 / (r * inertia * inertia), p12, p22])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn riccati_residual_is_zero_and_closed_loop_is_stable() {
        for &(q0, q1, r) in &[(1e5, 1e7, 1e-9), (3.0, 0.0, 2.0), (1e2, 1e12, 1e-6)] {
            let j = 3.21e7;
            let [p11, p12, p22] = riccati_double_integrator(j, q0, q1, r).unwrap();
            let b = 1.0 / j;
            // AᵀP + PA − P B R⁻¹ Bᵀ P + Q
            let r11 = -b * b * p12 * p12 / r + q0;
            let r12 = p11 - b * b * p12 * p22 / r;
            let r22 = 2.0 * p12 - b * b * p22 * p22 / r + q1;
            let sc = q0.max(q1).max(p11.abs());
            assert!(r11.abs() / sc < 1e-9 && r12.abs() / sc < 1e-9 && r22.abs() / sc < 1e-9, "{r11} {r12} {r22}");
            // P positive definite
            assert!(p11 > 0.0 && p11 * p22 - p12 * p12 > 0.0);
            let [k0, k1] = lqr_double_integrator(j, q0, q1, r).unwrap();
            assert!(k0 > 0.0 && k1 > 0.0); // s² + (K1/J) s + K0/J: stable
        }
        assert!(lqr_double_integrator(3.21e7, -1.0, 1.0, 1.0).is_none());
        assert!(lqr_double_integrator(3.21e7, 1.0, 1.0, 0.0).is_none());
    }

    #[test]
    fn thesis_initial_guess_is_near_the_published_gain() {
        let k = lqr_double_integrator(3.21e7, 1e5, 1e7, 1e-9).unwrap();
        println!("LQR(1e5, 1e7, 1e-9) = {k:?}");
        assert!((k[0] - 1e7).abs() < 1.0);
        assert!((k[1] - 1.0316e8).abs() / 1.0316e8 < 1e-3);
    }

    #[test]
    fn saturation() {
        let law = AzimuthLaw { k0: 13e6, k1: 306e6, torque_limit: Some(TORQUE_LIMIT) };
        assert_eq!(law.torque(std::f64::consts::PI, 0.0), -TORQUE_LIMIT);
        let free = AzimuthLaw { torque_limit: None, ..AzimuthLaw { k0: 13.75e6, k1: 75.5e6, torque_limit: None } };
        // Peak torque of the 180° step: K0 π = 43.2 MN m (4.8.1).
        assert!((free.torque(std::f64::consts::PI, 0.0).abs() / 43.2e6 - 1.0).abs() < 0.001);
    }
}
