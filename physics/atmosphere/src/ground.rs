//! Ground temperature: a diurnal + seasonal stand-in for the averaged
//! Isle of Wight Met Office data of thesis §2.6.4 (hourly readings averaged
//! per hour of each month and spline-interpolated; the data are not given in
//! the thesis).
//!
//! ```text
//! s(d)   = cos(2π (d − peak_day)/365.25)                 (seasonal phase, +1 at peak)
//! A_d(d) = ½(A_summer + A_winter) + ½(A_summer − A_winter) s(d)
//! T_g    = T_mean + A_s s(d) + A_d(d) cos(2π (t_solar − peak_hour)/24)
//! ```
//! with t_solar the local mean solar time in hours (UTC + longitude/15°).
//! The defaults put the hottest hour (mid-July, 14:00 solar) at 309.82 K, the
//! Table 5.4/5.5 "hot" ground temperature, and the coldest (mid-January,
//! 02:00 solar) at 272.59 K, the Table 5.5 "cold" value: with
//! A_summer = 14 K and A_winter = 3 K, T_mean = 285.705 K and
//! A_s = 10.115 K.

use std::f64::consts::TAU;

/// Parameters of the ground-temperature model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundTemperatureModel {
    pub mean_k: f64,
    pub seasonal_amplitude_k: f64,
    pub diurnal_amplitude_summer_k: f64,
    pub diurnal_amplitude_winter_k: f64,
    /// Day of year of the seasonal maximum (1 = 1 Jan).
    pub peak_day_of_year: f64,
    /// Local solar hour of the daily maximum.
    pub peak_solar_hour: f64,
}

/// Table 5.4/5.5 maximum ground temperature, K.
pub const GROUND_T_HOT_K: f64 = 309.82;
/// Table 5.5 minimum ground temperature, K.
pub const GROUND_T_COLD_K: f64 = 272.59;

impl Default for GroundTemperatureModel {
    fn default() -> Self {
        Self::fitted_to_extremes(GROUND_T_HOT_K, GROUND_T_COLD_K, 14.0, 3.0, 196.0, 14.0)
    }
}

impl GroundTemperatureModel {
    /// Choose mean and seasonal amplitude so that the annual maximum is
    /// `t_max` and the minimum `t_min` for the given diurnal amplitudes.
    pub fn fitted_to_extremes(
        t_max: f64,
        t_min: f64,
        a_summer: f64,
        a_winter: f64,
        peak_day: f64,
        peak_hour: f64,
    ) -> Self {
        let mean = 0.5 * (t_max + t_min - a_summer + a_winter);
        let a_s = t_max - mean - a_summer;
        Self {
            mean_k: mean,
            seasonal_amplitude_k: a_s,
            diurnal_amplitude_summer_k: a_summer,
            diurnal_amplitude_winter_k: a_winter,
            peak_day_of_year: peak_day,
            peak_solar_hour: peak_hour,
        }
    }

    /// A constant ground temperature (e.g. to reproduce a Table 5.5 run).
    pub fn constant(t_k: f64) -> Self {
        Self {
            mean_k: t_k,
            seasonal_amplitude_k: 0.0,
            diurnal_amplitude_summer_k: 0.0,
            diurnal_amplitude_winter_k: 0.0,
            peak_day_of_year: 0.0,
            peak_solar_hour: 0.0,
        }
    }

    /// Ground temperature (K) at day of year `doy` and local solar hour.
    pub fn temperature(&self, doy: f64, solar_hour: f64) -> f64 {
        let s = (TAU * (doy - self.peak_day_of_year) / 365.25).cos();
        let a_d = 0.5 * (self.diurnal_amplitude_summer_k + self.diurnal_amplitude_winter_k)
            + 0.5 * (self.diurnal_amplitude_summer_k - self.diurnal_amplitude_winter_k) * s;
        self.mean_k + self.seasonal_amplitude_k * s + a_d * (TAU * (solar_hour - self.peak_solar_hour) / 24.0).cos()
    }
}

/// Local mean solar hour from UTC hours and longitude (radians, East +).
pub fn local_solar_hour(utc_hours: f64, longitude: f64) -> f64 {
    let h = utc_hours + longitude.to_degrees() / 15.0;
    h - 24.0 * (h / 24.0).floor()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extremes_reach_table_5_5_values() {
        let m = GroundTemperatureModel::default();
        assert!((m.temperature(196.0, 14.0) - GROUND_T_HOT_K).abs() < 1e-9);
        assert!((m.temperature(196.0 + 365.25 / 2.0, 2.0) - GROUND_T_COLD_K).abs() < 1e-9);
        // Dense scan: nothing outside the extremes.
        let (mut lo, mut hi) = (f64::MAX, f64::MIN);
        for k in 0..(366 * 48) {
            let t = m.temperature(1.0 + k as f64 / 48.0, (k % 48) as f64 / 2.0);
            lo = lo.min(t);
            hi = hi.max(t);
        }
        assert!(hi <= GROUND_T_HOT_K + 1e-9 && hi > GROUND_T_HOT_K - 0.05);
        assert!((GROUND_T_COLD_K - 1e-9..GROUND_T_COLD_K + 0.05).contains(&lo));
        assert_eq!(GroundTemperatureModel::constant(290.0).temperature(17.0, 5.0), 290.0);
        assert!((local_solar_hour(12.0, (-15f64).to_radians()) - 11.0).abs() < 1e-12);
    }
}
