//! UTC date-time and Julian dates.
//!
//! Time is represented either as a [`UtcDateTime`] (calendar fields, UTC) or
//! as a Julian date (days, UT). The algorithms in this crate take UT1 ≈ UTC
//! (|UT1 − UTC| < 0.9 s, i.e. < 0.004° of Sun hour angle).

/// Julian date of the Unix epoch 1970-01-01T00:00:00 UTC.
pub const JD_UNIX_EPOCH: f64 = 2_440_587.5;
/// Julian date of J2000.0 (2000-01-01T12:00:00), the origin of the PSA
/// elapsed-day count `n` (thesis eq 2.38 `N_J`).
pub const JD_J2000: f64 = 2_451_545.0;
/// Seconds per day.
pub const SECONDS_PER_DAY: f64 = 86_400.0;

/// A UTC calendar date-time (proleptic Gregorian calendar).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UtcDateTime {
    pub year: i32,
    /// 1..=12
    pub month: u32,
    /// 1..=31
    pub day: u32,
    pub hour: u32,
    pub minute: u32,
    /// Seconds including fraction, 0 ≤ s < 60.
    pub second: f64,
}

impl UtcDateTime {
    pub fn new(year: i32, month: u32, day: u32, hour: u32, minute: u32, second: f64) -> Self {
        Self { year, month, day, hour, minute, second }
    }

    /// Integer Julian day number of the calendar date (the Julian date at
    /// 12:00 UTC that day), using the integer formula of Fliegel & Van
    /// Flandern (1968) as used in the PSA reference code (Blanco-Muriel et
    /// al. 2001).
    pub fn julian_day_number(&self) -> i64 {
        let y = self.year as i64;
        let m = self.month as i64;
        let d = self.day as i64;
        let a = (m - 14) / 12; // truncating division, as in C
        (1461 * (y + 4800 + a)) / 4 + (367 * (m - 2 - 12 * a)) / 12 - (3 * ((y + 4900 + a) / 100)) / 4 + d - 32075
    }

    /// Decimal hours of the day (UTC).
    pub fn decimal_hours(&self) -> f64 {
        self.hour as f64 + (self.minute as f64 + self.second / 60.0) / 60.0
    }

    /// Julian date (days, UT).
    pub fn julian_date(&self) -> f64 {
        self.julian_day_number() as f64 - 0.5 + self.decimal_hours() / 24.0
    }

    /// Seconds since the Unix epoch (no leap seconds, as POSIX time).
    pub fn unix_seconds(&self) -> f64 {
        (self.julian_date() - JD_UNIX_EPOCH) * SECONDS_PER_DAY
    }

    /// Day of year, 1 = 1 January, as a real number including the time of day
    /// (1.0 at 00:00 on 1 January).
    pub fn day_of_year_f64(&self) -> f64 {
        let jan1 = UtcDateTime::new(self.year, 1, 1, 0, 0, 0.0).julian_date();
        self.julian_date() - jan1 + 1.0
    }
}

/// Julian date from Unix seconds.
pub fn julian_date_from_unix(unix_seconds: f64) -> f64 {
    JD_UNIX_EPOCH + unix_seconds / SECONDS_PER_DAY
}

/// Days elapsed since J2000.0 (PSA `n`, thesis eq 2.38 `N_J`).
pub fn days_since_j2000(jd: f64) -> f64 {
    jd - JD_J2000
}

/// Gregorian calendar (year, month, day, fraction of day) of a Julian date
/// (Meeus 1998, ch. 7).
pub fn calendar_from_julian_date(jd: f64) -> (i32, u32, u32, f64) {
    let z = (jd + 0.5).floor();
    let f = jd + 0.5 - z;
    let alpha = ((z - 1_867_216.25) / 36_524.25).floor();
    let a = z + 1.0 + alpha - (alpha / 4.0).floor();
    let b = a + 1524.0;
    let c = ((b - 122.1) / 365.25).floor();
    let d = (365.25 * c).floor();
    let e = ((b - d) / 30.6001).floor();
    let day = (b - d - (30.6001 * e).floor()) as u32;
    let month = if e < 14.0 { e - 1.0 } else { e - 13.0 } as u32;
    let year = if month > 2 { c - 4716.0 } else { c - 4715.0 } as i32;
    (year, month, day, f)
}

/// Day of year (1.0 = 00:00 UTC 1 January) of a Julian date.
pub fn day_of_year_from_julian_date(jd: f64) -> f64 {
    let (year, _, _, _) = calendar_from_julian_date(jd);
    let jan1 = UtcDateTime::new(year, 1, 1, 0, 0, 0.0).julian_date();
    jd - jan1 + 1.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn julian_date_reference_values() {
        // Meeus (1998) example 7.a: 1957-10-04.81 = JD 2436116.31
        let t = UtcDateTime::new(1957, 10, 4, 19, 26, 24.0);
        assert!((t.julian_date() - 2_436_116.31).abs() < 1e-6);
        // J2000.0
        let t = UtcDateTime::new(2000, 1, 1, 12, 0, 0.0);
        assert_eq!(t.julian_date(), JD_J2000);
        // Unix epoch
        assert_eq!(UtcDateTime::new(1970, 1, 1, 0, 0, 0.0).unix_seconds(), 0.0);
    }

    #[test]
    fn calendar_round_trip_and_day_of_year() {
        let t = UtcDateTime::new(2026, 6, 21, 12, 0, 0.0);
        let (y, m, d, f) = calendar_from_julian_date(t.julian_date());
        assert_eq!((y, m, d), (2026, 6, 21));
        assert!((f - 0.5).abs() < 1e-9);
        // 2026 is not a leap year: 21 June is day 172.
        assert!((t.day_of_year_f64() - 172.5).abs() < 1e-9);
        assert!((day_of_year_from_julian_date(t.julian_date()) - 172.5).abs() < 1e-9);
    }
}
