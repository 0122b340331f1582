//! Discrete along-track gust shapes (input helpers for the dynamic model).
//!
//! The thesis (2.3, 4.5.2, Figs 2.10/4.8) gives only the gust's peak, 10.5 m/s along-track, for
//! Redi et al. (2011)'s case; its time history is not given. The standard discrete-gust shape of
//! the airworthiness specs (MIL-F-8785C / CS-25 "1 − cosine") is used here, optionally with a hold
//! at the peak: v(t) = V/2 (1 − cos(π τ/T_r)) on the rise, V during the hold, and the mirror image
//! on the fall. The default example case is documented in the README together with the
//! sensitivity of the peak inclination to the rise time.

/// 1 − cosine ramp-up / hold / 1 − cosine ramp-down gust.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiscreteGust {
    /// Peak gust velocity V (m/s).
    pub peak_m_s: f64,
    /// Gust onset time (s).
    pub start_s: f64,
    /// Rise time T_r from 0 to V (s).
    pub rise_s: f64,
    /// Time held at V (s).
    pub hold_s: f64,
    /// Fall time from V to 0 (s).
    pub fall_s: f64,
}

impl DiscreteGust {
    /// Symmetric "1 − cos" gust of total duration `duration_s` (rise = fall = duration/2, no hold).
    pub fn one_minus_cosine(peak_m_s: f64, start_s: f64, duration_s: f64) -> DiscreteGust {
        DiscreteGust { peak_m_s, start_s, rise_s: 0.5 * duration_s, hold_s: 0.0, fall_s: 0.5 * duration_s }
    }

    /// Gust velocity at time `t` (s).
    pub fn velocity(&self, t: f64) -> f64 {
        use std::f64::consts::PI;
        let tau = t - self.start_s;
        if tau <= 0.0 {
            0.0
        } else if tau < self.rise_s {
            0.5 * self.peak_m_s * (1.0 - (PI * tau / self.rise_s).cos())
        } else if tau < self.rise_s + self.hold_s {
            self.peak_m_s
        } else if tau < self.rise_s + self.hold_s + self.fall_s {
            let tf = tau - self.rise_s - self.hold_s;
            0.5 * self.peak_m_s * (1.0 + (PI * tf / self.fall_s).cos())
        } else {
            0.0
        }
    }

    /// Time at which the gust has died out (s).
    pub fn end_s(&self) -> f64 {
        self.start_s + self.rise_s + self.hold_s + self.fall_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn shape() {
        let g = DiscreteGust::one_minus_cosine(10.5, 10.0, 40.0);
        assert_eq!(g.velocity(5.0), 0.0);
        assert!((g.velocity(30.0) - 10.5).abs() < 1e-12);
        assert!((g.velocity(20.0) - 5.25).abs() < 1e-12);
        assert_eq!(g.velocity(60.0), 0.0);
    }
}
