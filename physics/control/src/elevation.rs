//! Elevation control law (thesis 4.7.3): a gain on the angle error, saturated at the supply
//! voltage (Fig 4.17).

use serde::{Deserialize, Serialize};

/// Gain and limit of the elevation law.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ElevationLaw {
    /// Gain on the angle error K (V/rad): 1630, the fastest response without overshoot on the
    /// root locus of Fig 4.16.
    pub gain: f64,
    /// Voltage saturation (V): 48 V, the motors' design voltage.
    pub voltage_limit: f64,
}

impl Default for ElevationLaw {
    fn default() -> Self {
        ElevationLaw { gain: 1630.0, voltage_limit: 48.0 }
    }
}

impl ElevationLaw {
    /// Voltage command for a demanded and a measured elevation (rad): `sat(K (θ_d − θ))`.
    pub fn voltage(&self, demand: f64, measured: f64) -> f64 {
        (self.gain * (demand - measured)).clamp(-self.voltage_limit, self.voltage_limit)
    }

    /// True when the unsaturated command would exceed the limit.
    pub fn saturated(&self, demand: f64, measured: f64) -> bool {
        (self.gain * (demand - measured)).abs() > self.voltage_limit
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use drives::ElevationDriveParams;
    use nalgebra::{Matrix1x3, Matrix3x1};

    #[test]
    fn ninety_degree_error_would_ask_for_2_5_kv_unsaturated() {
        // 4.7.3: "If this gain was applied to an error of 90° it would attempt to power the motor
        // with 2.5 kV".
        let law = ElevationLaw::default();
        let raw = law.gain * std::f64::consts::FRAC_PI_2;
        assert!((raw - 2560.4).abs() < 0.1, "{raw}");
        assert_eq!(law.voltage(std::f64::consts::FRAC_PI_2, 0.0), 48.0);
        assert!(law.saturated(std::f64::consts::FRAC_PI_2, 0.0));
        assert!(!law.saturated(0.01, 0.0));
    }

    /// Closed-loop poles of eq 4.43 under v = K (θ_d − θ): eigenvalues of A − B_v K C.
    fn closed_loop_poles(gain: f64) -> Vec<nalgebra::Complex<f64>> {
        let p = ElevationDriveParams::default();
        let a = p.a_matrix();
        let b = p.b_matrix();
        let bv = Matrix3x1::new(b[(0, 0)], b[(1, 0)], b[(2, 0)]);
        let c = Matrix1x3::new(1.0, 0.0, 0.0);
        let acl = a - bv * c * gain;
        let mut ev: Vec<_> = acl.complex_eigenvalues().iter().cloned().collect();
        ev.sort_by(|x, y| y.re.partial_cmp(&x.re).unwrap());
        ev
    }

    #[test]
    fn dominant_closed_loop_pair_is_near_fig_4_16() {
        let ev = closed_loop_poles(1630.0);
        let dom = ev[0];
        let wn = dom.norm();
        let zeta = -dom.re / wn;
        println!("closed-loop poles at K = 1630: {ev:?}; dominant pair {dom}, ωn = {wn:.4} rad/s, ζ = {zeta:.4}");
        // Fig 4.16: −1.49 s⁻¹, damping 1. Table 4.4's motor damping is a calculated value, so
        // allow 10 % on the real part and a damping ratio above 0.9.
        assert!((dom.re + 1.49).abs() < 0.15, "dominant real part {}", dom.re);
        assert!(zeta > 0.9, "damping ratio {zeta}");
        // The third (electrical) pole is far to the left: L/R = 6.9 ms.
        assert!(ev[2].re < -100.0, "{:?}", ev[2]);
        // Stable.
        assert!(ev.iter().all(|e| e.re < 0.0));
    }

    #[test]
    fn gain_1630_is_near_the_breakaway_point() {
        // The thesis picks the gain where the pair just stays real. Find the breakaway gain of
        // our matrices and check that 1630 is within 10 % of it.
        let imag = |k: f64| closed_loop_poles(k)[0].im.abs();
        let (mut lo, mut hi) = (100.0, 5000.0);
        assert!(imag(lo) < 1e-9 && imag(hi) > 1e-3);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if imag(mid) < 1e-9 {
                lo = mid
            } else {
                hi = mid
            }
        }
        println!("breakaway gain {lo:.1} V/rad");
        assert!((lo - 1630.0).abs() / 1630.0 < 0.1, "breakaway gain {lo}");
    }
}
