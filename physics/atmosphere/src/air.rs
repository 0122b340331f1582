//! Ambient air: ISA (thesis §2.6.1, eqs 2.65–2.67, with the layers of the 1976 standard above 11 km), the south-of-England
//! site model at 6 km (§2.6.2, Fig 2.20, eq 2.68), humidity, density and
//! dynamic pressure (eq 2.69). Every function takes its parameters
//! explicitly so any quantity can be overridden.

use std::f64::consts::TAU;

pub use physics_core::constants::{G0, ISA_LAPSE, ISA_P0, ISA_T0, ISA_TROPOPAUSE, R_AIR, R_VAPOUR};

/// The layers of the International Standard Atmosphere to 84.852 km (U.S. Standard Atmosphere
/// 1976 = ISO 2533:1975, Table 4; geometric altitude taken as geopotential): base altitude (m),
/// base temperature (K) and lapse rate Λ = −dT/dh (K/m), the sign of thesis eq 2.65.
pub const ISA_LAYERS: [(f64, f64, f64); 7] = [
    (0.0, ISA_T0, ISA_LAPSE),
    (ISA_TROPOPAUSE, 216.65, 0.0),
    (20_000.0, 216.65, -1.0e-3),
    (32_000.0, 228.65, -2.8e-3),
    (47_000.0, 270.65, 0.0),
    (51_000.0, 270.65, 2.8e-3),
    (71_000.0, 214.65, 2.0e-3),
];

/// Top of the tabulated ISA layers, m (86 km geometric in the 1976 tables).
pub const ISA_TOP_M: f64 = 84_852.0;

/// ISA temperature (K) and pressure (Pa) at `altitude_m`: eqs 2.65–2.66 (`T = T_b − Λ(h − h_b)`,
/// `p = p_b (T_b/T)^(−g/(R_air Λ))`) in each constant-lapse layer of [`ISA_LAYERS`], and
/// `p = p_b exp(−g (h − h_b)/(R_air T_b))` in the isothermal ones. Below sea level the first layer
/// continues (the 1976 tables start at −5 km); above [`ISA_TOP_M`] the air is taken isothermal
/// at the top temperature so that any altitude gives finite, decreasing pressure.
pub fn isa_temperature_pressure(altitude_m: f64) -> (f64, f64) {
    let mut p = ISA_P0;
    for (i, &(h_base, t_base, lapse)) in ISA_LAYERS.iter().enumerate() {
        let h_top = ISA_LAYERS.get(i + 1).map_or(ISA_TOP_M, |next| next.0);
        let dh = altitude_m.min(h_top) - h_base;
        let t = t_base - lapse * dh;
        let p_here =
            if lapse == 0.0 { p * (-G0 * dh / (R_AIR * t_base)).exp() } else { lapse_pressure(p, t_base, t, lapse) };
        if altitude_m <= h_top {
            return (t, p_here);
        }
        if i + 1 == ISA_LAYERS.len() {
            return (t, p_here * (-G0 * (altitude_m - h_top) / (R_AIR * t)).exp());
        }
        p = p_here;
    }
    unreachable!("ISA_LAYERS is not empty")
}

/// ISA temperature (K), eq 2.65 in the troposphere and the 1976 layers above
/// ([`isa_temperature_pressure`]).
pub fn isa_temperature(altitude_m: f64) -> f64 {
    isa_temperature_pressure(altitude_m).0
}

/// Pressure of a constant-lapse-rate layer, eq 2.66 generalised to any base:
/// `p = p_b (T_b/T)^(−g/(R Λ))`.
pub fn lapse_pressure(p_base: f64, t_base: f64, t: f64, lapse: f64) -> f64 {
    p_base * (t_base / t).powf(-G0 / (R_AIR * lapse))
}

/// ISA pressure (Pa), eq 2.66 in the troposphere and the 1976 layers above
/// ([`isa_temperature_pressure`]).
pub fn isa_pressure(altitude_m: f64) -> f64 {
    isa_temperature_pressure(altitude_m).1
}

/// Dry-air density from the ideal gas law, eq 2.67: `ρ = p/(R_air T)`.
pub fn air_density(pressure_pa: f64, temperature_k: f64) -> f64 {
    pressure_pa / (R_AIR * temperature_k)
}

/// ISA density at altitude (eqs 2.65–2.67).
pub fn isa_density(altitude_m: f64) -> f64 {
    let (t, p) = isa_temperature_pressure(altitude_m);
    air_density(p, t)
}

/// Eq 5.26's saturation and vapour pressures (the physics core's, shared with the thermal model).
pub use physics_core::infrared::{saturation_vapour_pressure, vapour_pressure_kpa};

/// Humid-air density (kg/m³): dry-air partial pressure plus vapour,
/// `ρ = (p − e)/(R_d T) + e/(R_v T)`. The thesis itself uses the dry form
/// (eqs 2.67, 5.68); this is offered for sensitivity studies.
pub fn humid_air_density(pressure_pa: f64, temperature_k: f64, relative_humidity: f64) -> f64 {
    let e = vapour_pressure_kpa(temperature_k, relative_humidity) * 1e3;
    (pressure_pa - e) / (R_AIR * temperature_k) + e / (R_VAPOUR * temperature_k)
}

/// Dynamic pressure, eq 2.69: `q = ½ ρ u_w²`.
pub fn dynamic_pressure(density: f64, speed: f64) -> f64 {
    0.5 * density * speed * speed
}

/// Air pressure at 6 km from air temperature, thesis regression eq 2.68
/// (Camborne soundings, r = 0.89, 28 601 points): `p = 137.6 T + 12952.0`.
pub fn pressure_from_temperature_eq_2_68(temperature_k: f64) -> f64 {
    137.6 * temperature_k + 12_952.0
}

/// Mean relative humidity at 6 km over the Camborne data set (§2.6.2), %.
pub const MEAN_RH_6KM_PERCENT: f64 = 40.77;

/// Seasonal air-temperature model at 6 km for the south of England,
/// standing in for the Camborne sounding statistics of thesis Fig 2.20.
///
/// Form (T in K, d day of year, 1 = 1 Jan):
/// ```text
/// T_mean(d) = annual_mean + amplitude · cos(2π (d − peak_day)/365.25)
/// T_max(d)  = T_mean(d) + upper_band,   T_min(d) = T_mean(d) − lower_band
/// ```
/// Fig 2.20 itself is not machine-readable; the defaults are chosen so that
/// the stated numbers are reproduced: the annual mean is the ISA value at
/// 6 km (249.15 K), the maximum summer temperature is 267.5 K (Table 5.4),
/// the overall max-summer − min-winter spread is 44.1 K (§2.6.2 text, so
/// T_min = 223.4 K), and the max–min band is 29.1 K wide (text: "up to
/// 32 K on any given day", mean 21 K). The seasonal amplitude 7.5 K with a
/// peak on 1 August (upper-troposphere lag) is a 500 hPa mid-latitude
/// climatology assumption, not a thesis number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeasonalAirTemperature {
    pub annual_mean_k: f64,
    pub amplitude_k: f64,
    pub peak_day_of_year: f64,
    pub upper_band_k: f64,
    pub lower_band_k: f64,
    /// Altitude the model refers to, m.
    pub reference_altitude_m: f64,
}

impl Default for SeasonalAirTemperature {
    fn default() -> Self {
        // 249.15 + 7.5 + 10.85 = 267.5 ; 249.15 − 7.5 − 18.25 = 223.4
        Self {
            annual_mean_k: 249.15,
            amplitude_k: 7.5,
            peak_day_of_year: 213.0,
            upper_band_k: 10.85,
            lower_band_k: 18.25,
            reference_altitude_m: 6000.0,
        }
    }
}

/// Which statistic of the seasonal temperature distribution to return.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TemperatureStatistic {
    Minimum,
    Mean,
    Maximum,
}

impl SeasonalAirTemperature {
    /// Temperature (K) at the reference altitude for day of year `doy`.
    pub fn temperature(&self, doy: f64, stat: TemperatureStatistic) -> f64 {
        let mean = self.annual_mean_k + self.amplitude_k * (TAU * (doy - self.peak_day_of_year) / 365.25).cos();
        match stat {
            TemperatureStatistic::Mean => mean,
            TemperatureStatistic::Maximum => mean + self.upper_band_k,
            TemperatureStatistic::Minimum => mean - self.lower_band_k,
        }
    }
}

/// Air state at a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirState {
    pub temperature_k: f64,
    pub pressure_pa: f64,
    pub density: f64,
    /// Relative humidity as a fraction 0–1.
    pub relative_humidity: f64,
}

/// Extrapolate an air state known at `h_ref` to altitude `h` with the ISA
/// lapse rate (eq 2.65) and the hydrostatic lapse-layer pressure (eq 2.66).
/// Used to give the tether model air properties along its length when the
/// 6 km site model is in use.
pub fn air_at_altitude_from_reference(t_ref: f64, p_ref: f64, h_ref: f64, h: f64) -> (f64, f64) {
    let t = t_ref - ISA_LAPSE * (h - h_ref);
    (t, lapse_pressure(p_ref, t_ref, t, ISA_LAPSE))
}

#[cfg(test)]
mod tests {
    #[test]
    fn isa_is_isothermal_above_the_tropopause() {
        // ISO 2533 / US Standard Atmosphere 1976: 11 km 22 632 Pa, 216.65 K; 15 km 12 044.6 Pa.
        assert!((isa_temperature(15_000.0) - 216.65).abs() < 1e-9);
        assert!((isa_pressure(11_000.0) - 22_632.0).abs() < 5.0);
        assert!((isa_pressure(15_000.0) - 12_044.6).abs() < 5.0);
        // continuous at the tropopause: |dp/dh| = ρg ≈ 3.5 Pa/m there, so 2 µm apart ≈ 7 µPa
        let (a, b) = (isa_pressure(ISA_TROPOPAUSE - 1e-6), isa_pressure(ISA_TROPOPAUSE + 1e-6));
        assert!((a - b).abs() < 2e-5);
    }

    use super::*;

    #[test]
    fn isa_above_20km_follows_the_1976_tables() {
        // U.S. Standard Atmosphere 1976 (geopotential): 20 km 216.65 K, 5474.89 Pa; 32 km
        // 228.65 K, 868.019 Pa; 47 km 270.65 K, 110.906 Pa; 71 km 214.65 K, 3.95642 Pa.
        for (h, t_table, p_table) in [
            (20_000.0, 216.65, 5474.89),
            (32_000.0, 228.65, 868.019),
            (47_000.0, 270.65, 110.906),
            (71_000.0, 214.65, 3.95642),
        ] {
            let (t, p) = isa_temperature_pressure(h);
            assert!((t - t_table).abs() < 1e-9, "{h}: {t}");
            assert!((p / p_table - 1.0).abs() < 2e-4, "{h}: {p}");
        }
        // 25 km lies in the +1 K/km layer: 221.65 K (not the 216.65 K of an isothermal extrapolation).
        assert!((isa_temperature(25_000.0) - 221.65).abs() < 1e-9);
        // Above the table: isothermal, pressure still falling and finite.
        assert_eq!(isa_temperature(100_000.0), isa_temperature(ISA_TOP_M));
        assert!(isa_pressure(100_000.0) < isa_pressure(ISA_TOP_M) && isa_pressure(1e7) >= 0.0);
        // Continuous at every layer boundary.
        for &(h, _, _) in &ISA_LAYERS[1..] {
            let (a, b) = (isa_pressure(h - 1e-6), isa_pressure(h + 1e-6));
            assert!((a - b).abs() < 1e-4 * a.max(1.0), "{h}");
        }
    }

    #[test]
    fn isa_at_6km_matches_thesis() {
        // Thesis §5.4: "ISA temperature of 249.15 K at 6 km" (§2.4's 248.15 K is a typo).
        assert!((isa_temperature(6000.0) - 249.15).abs() < 1e-12);
        let p = isa_pressure(6000.0);
        assert!((p - 47_181.6).abs() < 1.0, "{p}");
        assert!((p - 47_180.0).abs() < 5.0);
        // 0.6596 kg/m³ (§5.5.2's 0.6959 is a typo).
        let rho = isa_density(6000.0);
        assert!((rho - 0.6596).abs() < 2e-4, "{rho}");
        // Sea level: 1.225 kg/m³.
        assert!((isa_density(0.0) - 1.2250).abs() < 1e-3);
        // 11 km tropopause: 216.65 K, 22632 Pa.
        assert!((isa_temperature(11_000.0) - 216.65).abs() < 1e-9);
        assert!((isa_pressure(11_000.0) - 22_632.0).abs() < 5.0);
    }

    #[test]
    fn regression_and_site_model() {
        // eq 2.68 at the ISA 6 km temperature is close to the ISA pressure.
        let p = pressure_from_temperature_eq_2_68(249.15);
        assert!((p - 47_235.04).abs() < 0.01);
        let m = SeasonalAirTemperature::default();
        let tmax = m.temperature(213.0, TemperatureStatistic::Maximum);
        let tmin = m.temperature(213.0 + 365.25 / 2.0, TemperatureStatistic::Minimum);
        assert!((tmax - 267.5).abs() < 1e-9);
        assert!((tmax - tmin - 44.1).abs() < 1e-9);
        // Annual mean equals ISA at 6 km.
        let mean: f64 =
            (0..365).map(|d| m.temperature(d as f64 + 0.5, TemperatureStatistic::Mean)).sum::<f64>() / 365.0;
        assert!((mean - 249.15).abs() < 0.01);
    }

    #[test]
    fn humidity_and_dynamic_pressure() {
        // Magnus: e_s(0 °C) = 611 Pa, e_s(20 °C) ≈ 2339 Pa (tables 2339 Pa).
        assert!((saturation_vapour_pressure(273.15) - 611.0).abs() < 1e-9);
        assert!((saturation_vapour_pressure(293.15) - 2339.0).abs() < 10.0);
        // Humid air is lighter than dry air at the same p, T.
        let dry = air_density(47_000.0, 260.0);
        let wet = humid_air_density(47_000.0, 260.0, 1.0);
        assert!(wet < dry && dry - wet < 2e-3);
        assert_eq!(humid_air_density(47_000.0, 260.0, 0.0), dry);
        // q at the 3σ wind 57 m/s and ISA 6 km density.
        let q = dynamic_pressure(isa_density(6000.0), 57.0);
        assert!((q - 0.5 * 0.65970 * 57.0 * 57.0).abs() < 0.5, "{q}");
    }

    #[test]
    fn extrapolation_reproduces_isa() {
        let (t, p) = air_at_altitude_from_reference(isa_temperature(6000.0), isa_pressure(6000.0), 6000.0, 1000.0);
        assert!((t - isa_temperature(1000.0)).abs() < 1e-9);
        assert!((p - isa_pressure(1000.0)).abs() < 1e-6);
    }
}
