//! The infrared environment's closed forms that both the atmosphere and the thermal model use
//! (thesis §5.2.4.7, eqs 5.21, 5.25, 5.26), written once here because the thermal crate does not
//! depend on the atmosphere crate.

/// Saturation vapour pressure (Pa) over water at `temperature_k`, the Magnus–Tetens form of
/// thesis eq 5.26: `e_s = 611 · 10^(7.5 T/(237.7 + T))`, T in °C.
pub fn saturation_vapour_pressure(temperature_k: f64) -> f64 {
    let t = temperature_k - 273.15;
    611.0 * 10f64.powf(7.5 * t / (237.7 + t))
}

/// Water-vapour pressure p_w in kPa, thesis eq 5.26:
/// `p_w = 0.1 (6.11 × 10^(7.5T/(237.7+T))) · RH`, T in °C, RH a fraction (the 0.1 converts hPa
/// to kPa).
///
/// RH is clamped to [0, 1]: eq 5.26 is a fraction of saturation, a supersaturated value has no
/// meaning in it, and a negative one would make eq 5.25's `√p_w` NaN.
pub fn vapour_pressure_kpa(temperature_k: f64, relative_humidity: f64) -> f64 {
    saturation_vapour_pressure(temperature_k) * 1e-3 * relative_humidity.clamp(0.0, 1.0)
}

/// Effective sky temperature (K), thesis eq 5.25 (Dai et al. 2012):
/// `T_sky = T_air (0.51 + 0.208 √p_w)^0.25`, p_w in kPa from eq 5.26, RH a fraction.
pub fn sky_temperature(air_temperature_k: f64, relative_humidity: f64) -> f64 {
    let pw = vapour_pressure_kpa(air_temperature_k, relative_humidity);
    air_temperature_k * (0.51 + 0.208 * pw.sqrt()).powf(0.25)
}

/// Atmospheric infrared transmittance between the ground and altitude, thesis eq 5.21 (Farley
/// 2005) as printed: `τ = 1.716 − 0.5 (exp(−0.65 p/p0) + exp(−0.95 p/p0))`, `pressure_ratio` =
/// p/p0 with p0 the ISA sea-level pressure. It exceeds 1 for p/p0 ≳ 0.4 (1.262 at sea level,
/// 1.025 at 6 km ISA); callers that want a physical bound clamp it to [0, 1].
pub fn ir_transmittance_eq_5_21(pressure_ratio: f64) -> f64 {
    1.716 - 0.5 * ((-0.65 * pressure_ratio).exp() + (-0.95 * pressure_ratio).exp())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq_5_21_by_hand_and_its_limits() {
        assert!((ir_transmittance_eq_5_21(1.0) - 1.26164).abs() < 1e-4);
        assert!((ir_transmittance_eq_5_21(0.0) - 0.716).abs() < 1e-12);
    }

    #[test]
    fn eq_5_26_magnus_values_and_the_rh_clamp() {
        // Magnus: e_s(0 °C) = 611 Pa; 20 °C ≈ 2339 Pa (steam tables 2339 Pa).
        assert!((saturation_vapour_pressure(273.15) - 611.0).abs() < 1e-9);
        assert!((saturation_vapour_pressure(293.15) - 2339.0).abs() < 10.0);
        // Table 5.4's −5.65 °C at RH 1: 0.611·10^(7.5·(−5.65)/232.05) = 0.4012 kPa.
        assert!((vapour_pressure_kpa(267.5, 1.0) - 0.4012).abs() < 5e-4);
        assert_eq!(vapour_pressure_kpa(267.5, 1.7), vapour_pressure_kpa(267.5, 1.0));
        assert_eq!(vapour_pressure_kpa(267.5, -0.2), 0.0);
    }

    #[test]
    fn eq_5_25_dry_limit_and_table_5_4() {
        // Dry air: T_sky = T_air · 0.51^0.25; Table 5.4 (267.5 K, RH 1): ≈ 239.4 K.
        assert!((sky_temperature(250.0, 0.0) - 250.0 * 0.51f64.powf(0.25)).abs() < 1e-12);
        assert!((sky_temperature(267.5, 1.0) - 239.4).abs() < 0.2);
        assert!(sky_temperature(267.5, -1.0).is_finite());
    }
}
