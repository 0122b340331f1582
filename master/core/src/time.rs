//! Simulation time as integer ticks of 1 ns (as libcosim), so that the schedule — how many macro
//! steps a run has, whether a component's step is a whole number of base steps, whether the
//! last step is shorter — is integer arithmetic without tolerances. The times handed to
//! components stay f64 seconds, `start + k·h` from the f64 options.

/// A time or duration in ticks.
pub type Ticks = i64;

/// Ticks per second.
pub const TICKS_PER_SECOND: i64 = 1_000_000_000;

/// `seconds` as ticks, rounded to the nearest; `None` when not finite or beyond ±292 years.
pub fn to_ticks(seconds: f64) -> Option<Ticks> {
    let t = (seconds * TICKS_PER_SECOND as f64).round();
    // i64::MAX is 9.22e18 ticks; stay clear of the conversion's saturation.
    (t.is_finite() && t.abs() < 9.0e18).then_some(t as i64)
}

/// `ticks` in seconds.
pub fn to_seconds(ticks: Ticks) -> f64 {
    ticks as f64 / TICKS_PER_SECOND as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimal_steps_divide_a_day_exactly_in_ticks_where_f64_does_not() {
        // 0.3 / 0.1 is 2.9999999999999996 in f64; in ticks it is 3 with no remainder.
        assert_ne!(0.3 / 0.1, 3.0);
        assert_eq!(to_ticks(0.3).unwrap() % to_ticks(0.1).unwrap(), 0);
        assert_eq!(to_ticks(0.3).unwrap() / to_ticks(0.1).unwrap(), 3);
        // A day of 0.01 s steps: 8 640 000 whole steps.
        assert_eq!(to_ticks(86_400.0).unwrap() / to_ticks(0.01).unwrap(), 8_640_000);
        assert_eq!(to_ticks(86_400.0).unwrap() % to_ticks(0.01).unwrap(), 0);
        assert_eq!(to_seconds(to_ticks(12.5).unwrap()), 12.5);
        assert_eq!(to_ticks(f64::NAN), None);
        assert_eq!(to_ticks(1e12), None);
        assert_eq!(to_ticks(-1e-9), Some(-1));
    }
}
