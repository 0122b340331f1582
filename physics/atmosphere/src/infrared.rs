//! Infrared environment, thesis §5.2.4.7, eqs 5.20–5.21 and 5.24–5.26.

/// Stefan–Boltzmann constant, W/(m²·K⁴).
pub use physics_core::constants::STEFAN_BOLTZMANN;
/// Eqs 5.21, 5.25 and 5.26, shared with the thermal model through the physics core.
pub use physics_core::infrared::{ir_transmittance_eq_5_21, sky_temperature, vapour_pressure_kpa};
/// Ground emissivity ε_g (thesis §5.2.4.7).
pub const GROUND_EMISSIVITY: f64 = 0.95;

/// Eq 5.21 clamped to [0, 1].
pub fn ir_transmittance_clamped(pressure_ratio: f64) -> f64 {
    ir_transmittance_eq_5_21(pressure_ratio).clamp(0.0, 1.0)
}

/// Ground IR flux reaching altitude, eq 5.20: `q_IR,g = ε_g σ T_g⁴ τ` (W/m²).
pub fn ground_ir_flux(ground_temperature_k: f64, emissivity: f64, transmittance: f64) -> f64 {
    emissivity * STEFAN_BOLTZMANN * ground_temperature_k.powi(4) * transmittance
}

/// Sky IR flux, eq 5.24: `q_IR,s = σ T_sky⁴`.
pub fn sky_ir_flux(sky_temperature_k: f64) -> f64 {
    STEFAN_BOLTZMANN * sky_temperature_k.powi(4)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transmittance_values() {
        // Hand evaluation of eq 5.21.
        assert!((ir_transmittance_eq_5_21(1.0) - (1.716 - 0.5 * ((-0.65f64).exp() + (-0.95f64).exp()))).abs() < 1e-15);
        assert!((ir_transmittance_eq_5_21(1.0) - 1.26164).abs() < 1e-4);
        assert!((ir_transmittance_eq_5_21(0.0) - 0.716).abs() < 1e-12);
        let r6 = crate::air::isa_pressure(6000.0) / crate::air::ISA_P0;
        assert!((ir_transmittance_eq_5_21(r6) - 1.0253).abs() < 1e-3);
        assert_eq!(ir_transmittance_clamped(1.0), 1.0);
    }

    #[test]
    fn table_5_4_infrared() {
        // Table 5.4: T_g = 309.82 K, T_air = 267.5 K, p = 46776 Pa, RH = 100 %.
        let tau = ir_transmittance_eq_5_21(46_776.0 / 101_325.0);
        let q = ground_ir_flux(309.82, GROUND_EMISSIVITY, tau);
        let expected = 0.95 * STEFAN_BOLTZMANN * 309.82f64.powi(4) * tau;
        assert!((q - expected).abs() < 1e-9);
        assert!((q - 507.8).abs() < 0.5, "{q}");
        // p_w at −5.65 °C, RH 1: 0.611·10^(7.5·(−5.65)/232.05) = 0.4012 kPa.
        let pw = vapour_pressure_kpa(267.5, 1.0);
        assert!((pw - 0.4012).abs() < 5e-4, "{pw}");
        let ts = sky_temperature(267.5, 1.0);
        assert!((ts - 267.5 * (0.51 + 0.208 * pw.sqrt()).powf(0.25)).abs() < 1e-12);
        assert!((ts - 239.4).abs() < 0.2, "{ts}");
        // Dry air: T_sky = T_air · 0.51^0.25.
        assert!((sky_temperature(250.0, 0.0) - 250.0 * 0.51f64.powf(0.25)).abs() < 1e-12);
        assert!((sky_ir_flux(ts) - STEFAN_BOLTZMANN * ts.powi(4)).abs() < 1e-12);
    }
}
