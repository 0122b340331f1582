//! Angle wrapping. One convention for the whole suite: [`wrap_pi`] maps to (−π, π],
//! [`wrap_two_pi`] to [0, 2π).

use std::f64::consts::{PI, TAU};

/// Wraps an angle (rad) to (−π, π]. Non-finite input stays non-finite.
pub fn wrap_pi(x: f64) -> f64 {
    let y = (x + PI).rem_euclid(TAU) - PI;
    if y <= -PI {
        y + TAU
    } else {
        y
    }
}

/// Wraps an angle (rad) to [0, 2π).
pub fn wrap_two_pi(x: f64) -> f64 {
    let y = x.rem_euclid(TAU);
    // rem_euclid can round up to exactly 2π for tiny negative x.
    if y >= TAU {
        0.0
    } else {
        y
    }
}

/// `x + 2πk` nearest to `reference` (ties resolved towards `reference + π`).
pub fn unwrap_near(x: f64, reference: f64) -> f64 {
    reference + wrap_pi(x - reference)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_pi_half_open_interval() {
        assert_eq!(wrap_pi(PI), PI);
        assert_eq!(wrap_pi(-PI), PI);
        assert!((wrap_pi(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_pi(-0.5) + 0.5).abs() < 1e-15);
        for k in -20..=20 {
            let x = 0.3 + k as f64 * TAU;
            assert!((wrap_pi(x) - 0.3).abs() < 1e-12, "{k}");
            let w = wrap_pi(k as f64 * 0.77);
            assert!(w > -PI && w <= PI);
        }
        assert!(wrap_pi(f64::NAN).is_nan());
    }

    #[test]
    fn wrap_two_pi_interval() {
        assert_eq!(wrap_two_pi(0.0), 0.0);
        assert_eq!(wrap_two_pi(TAU), 0.0);
        assert!(wrap_two_pi(-1e-18) < TAU);
        assert!((wrap_two_pi(-0.5) - (TAU - 0.5)).abs() < 1e-15);
    }

    #[test]
    fn unwrap_near_stays_within_pi() {
        let r = 10.0;
        for k in -5..=5 {
            let x = 1.0 + k as f64 * TAU;
            let u = unwrap_near(x, r);
            assert!((u - r).abs() <= PI);
            assert!(((u - x) / TAU - ((u - x) / TAU).round()).abs() < 1e-12);
        }
    }
}
