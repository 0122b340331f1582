//! Interpolated slow ephemeris: the quantities that change on time scales of days (NREL SPA's
//! geocentric right ascension, declination, equation of the equinoxes and distance, and the
//! eq 2.34–2.38 inverse-square distance factor (a/r)² with its Kepler solve) are evaluated exactly
//! at nodes every [`NODE_STEP_DAYS`] (1 h) on a grid anchored at J2000.0 and interpolated in
//! between by the 4-point (cubic) Lagrange formula on the nodes k−1, k, k+1, k+2 around the
//! interval [k, k+1] holding the instant. The fast part (Earth rotation: sidereal time, hour
//! angle, parallax, horizon coordinates) is evaluated exactly at every instant by
//! [`crate::spa::spa_topocentric`].
//!
//! The interpolated value depends only on the instant (the node values are a pure function of
//! the node index), never on the call history, so outputs are reproducible bit for bit whatever
//! the step sequence. The four node values around the last instant are kept in a small
//! `Mutex`-protected window (one full SPA evaluation per simulated hour when stepping forward).
//!
//! Error bound: for u ∈ [0, 1] in the interval, the 4-point Lagrange error is
//! f⁗(ξ)/24 · (u+1)u(u−1)(u−2) h⁴, at most (3/128) h⁴ max|f⁗|. For a periodic term of amplitude
//! A and period P that is (3/128) A (2π h/P)⁴: with h = 1 h, the year (A ≈ 2.5° in α) gives
//! 1e-13°, the 27.3 d / 29.5 d lunar terms (≤ 6.4″) 3e-11″, the shortest nutation terms
//! (≈ 5.6 d, < 0.01″) 1e-10″, and (a/r)² (2e ≈ 0.033 yearly) 2e-15 relative; so the errors are at
//! rounding level. The tests check against the full evaluation: < 1e-9° in α, δ, Δψ cos ε and the
//! topocentric Sun position, < 1e-12 relative in (a/r)²
//! (the bound for cached quantities is 0.1 %).

use crate::spa::{spa_geocentric, SpaSlow};
use crate::{orbit, time};
use physics_core::wrap_pi;
use std::sync::Mutex;

/// Node spacing, days (1 h).
pub const NODE_STEP_DAYS: f64 = 1.0 / 24.0;

/// Interpolated values at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlowEphemeris {
    /// SPA geocentric quantities (`None` unless the ephemeris was built for SPA).
    pub spa: Option<SpaSlow>,
    /// Inverse-square distance factor (a/r)² of eqs 2.34–2.38 (thesis orbit model).
    pub distance_factor: f64,
}

/// Per-node values: [α, δ, Δψ cos ε, R, (a/r)²].
type Node = [f64; 5];

#[derive(Debug, Clone, Copy)]
struct Window {
    k: i64,
    nodes: [Node; 4],
}

/// The interpolating ephemeris (see the module documentation).
#[derive(Debug)]
pub struct Ephemeris {
    /// ΔT for SPA's ephemeris time, s; `None`: only the distance factor is tabulated.
    spa_delta_t_s: Option<f64>,
    window: Mutex<Option<Window>>,
}

impl Clone for Ephemeris {
    fn clone(&self) -> Self {
        let w = *self.window.lock().unwrap_or_else(|e| e.into_inner());
        Self { spa_delta_t_s: self.spa_delta_t_s, window: Mutex::new(w) }
    }
}

impl Ephemeris {
    /// `spa_delta_t_s`: `Some(ΔT)` to tabulate SPA's geocentric quantities as well.
    pub fn new(spa_delta_t_s: Option<f64>) -> Self {
        Self { spa_delta_t_s, window: Mutex::new(None) }
    }

    fn node_jd(k: i64) -> f64 {
        time::JD_J2000 + k as f64 * NODE_STEP_DAYS
    }

    /// Exact values at node `k`.
    fn node(&self, k: i64) -> Node {
        let jd = Self::node_jd(k);
        let df = orbit::distance_factor(orbit::mean_anomaly_eq_2_38(jd - time::JD_J2000), orbit::ECCENTRICITY);
        match self.spa_delta_t_s {
            Some(dt) => {
                let g = spa_geocentric(jd, dt);
                [g.right_ascension, g.declination, g.equation_of_equinoxes, g.radius_au, df]
            }
            None => [0.0, 0.0, 0.0, 0.0, df],
        }
    }

    fn window_for(&self, k: i64) -> [Node; 4] {
        let mut guard = self.window.lock().unwrap_or_else(|e| e.into_inner());
        let nodes = match *guard {
            Some(w) if w.k == k => return w.nodes,
            Some(w) if w.k + 1 == k => [w.nodes[1], w.nodes[2], w.nodes[3], self.node(k + 2)],
            _ => [self.node(k - 1), self.node(k), self.node(k + 1), self.node(k + 2)],
        };
        *guard = Some(Window { k, nodes });
        nodes
    }

    /// Interpolated values at Julian date `jd` (UT).
    pub fn at(&self, jd: f64) -> SlowEphemeris {
        let x = (jd - time::JD_J2000) / NODE_STEP_DAYS;
        let kf = x.floor();
        let u = x - kf;
        let nodes = self.window_for(kf as i64);
        // 4-point Lagrange weights for nodes at −1, 0, 1, 2.
        let (um1, up1, um2) = (u - 1.0, u + 1.0, u - 2.0);
        let w = [-u * um1 * um2 / 6.0, up1 * um1 * um2 / 2.0, -up1 * u * um2 / 2.0, up1 * u * um1 / 6.0];
        let interp = |i: usize| w[0] * nodes[0][i] + w[1] * nodes[1][i] + w[2] * nodes[2][i] + w[3] * nodes[3][i];
        let distance_factor = interp(4);
        let spa = self.spa_delta_t_s.map(|_| {
            // right ascension: unwrap the nodes around node k before interpolating
            let a1 = nodes[1][0];
            let a =
                [a1 + wrap_pi(nodes[0][0] - a1), a1, a1 + wrap_pi(nodes[2][0] - a1), a1 + wrap_pi(nodes[3][0] - a1)];
            SpaSlow {
                right_ascension: w[0] * a[0] + w[1] * a[1] + w[2] * a[2] + w[3] * a[3],
                declination: interp(1),
                equation_of_equinoxes: interp(2),
                radius_au: interp(3),
            }
        });
        SlowEphemeris { spa, distance_factor }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spa::{spa_topocentric, sun_position_spa, SpaObserver};
    use crate::time::UtcDateTime;

    /// Interpolated vs full evaluation over a year at irregular instants (including steps
    /// backwards and jumps, which must not change the values).
    #[test]
    fn interpolation_error_bound() {
        let e = Ephemeris::new(Some(69.2));
        let obs = SpaObserver::new(50.93f64.to_radians(), (-1.40f64).to_radians(), 6000.0);
        let jd0 = UtcDateTime::new(2026, 1, 1, 0, 0, 0.0).julian_date();
        let (mut worst_ang, mut worst_df, mut worst_pos) = (0.0f64, 0.0f64, 0.0f64);
        for k in 0..1500 {
            // ≈ 5.84 h apart, pseudo-random sub-hour phases, every 7th sample stepped back
            let jd = jd0 + k as f64 * 0.243_217 + if k % 7 == 0 { -3.1 } else { 0.0 };
            let s = e.at(jd);
            let g = spa_geocentric(jd, 69.2);
            let sp = s.spa.unwrap();
            worst_ang = worst_ang
                .max(wrap_pi(sp.right_ascension - g.right_ascension).abs())
                .max((sp.declination - g.declination).abs())
                .max((sp.equation_of_equinoxes - g.equation_of_equinoxes).abs());
            let df = orbit::distance_factor(orbit::mean_anomaly_eq_2_38(jd - time::JD_J2000), orbit::ECCENTRICITY);
            worst_df = worst_df.max((s.distance_factor / df - 1.0).abs());
            let p = spa_topocentric(&sp, jd, &obs);
            let q = sun_position_spa(jd, &obs, 69.2);
            worst_pos = worst_pos
                .max((p.elevation - q.elevation).abs())
                .max(wrap_pi(p.azimuth - q.azimuth).abs() * q.zenith.sin());
        }
        assert!(worst_ang.to_degrees() < 1e-9, "alpha/delta/eqeq {:.3e} deg", worst_ang.to_degrees());
        assert!(worst_pos.to_degrees() < 1e-9, "position {:.3e} deg", worst_pos.to_degrees());
        assert!(worst_df < 1e-12, "distance factor {worst_df:.3e}");
    }

    #[test]
    fn value_independent_of_call_history() {
        let jd = UtcDateTime::new(2026, 6, 21, 12, 34, 56.7).julian_date();
        let a = Ephemeris::new(Some(69.2));
        let fresh = a.at(jd);
        let b = Ephemeris::new(Some(69.2));
        for k in 0..100 {
            b.at(jd - 5.0 + k as f64 * 0.05);
        }
        let c = b.clone();
        assert_eq!(fresh, b.at(jd));
        assert_eq!(fresh, c.at(jd));
        // distance-factor-only ephemeris gives the same distance factor
        assert_eq!(Ephemeris::new(None).at(jd).distance_factor, fresh.distance_factor);
    }
}
