//! Physical constants, SI units, each with its source.

/// Standard acceleration of gravity g₀ (m/s²): 3rd CGPM (1901), the value of ISO 2533 (ISA)
/// and of the thesis (2.6.1).
pub const G0: f64 = 9.80665;

/// Specific gas constant of dry air R (J/(kg·K)), thesis 2.6.1 (ISO 2533: 287.05287).
pub const R_AIR: f64 = 287.053;

/// Specific gas constant of water vapour (J/(kg·K)): R / M_w with M_w = 18.015 g/mol.
pub const R_VAPOUR: f64 = 461.5;

/// Stefan–Boltzmann constant σ (W/(m²·K⁴)), CODATA 2018 (exact in the 2019 SI).
pub const STEFAN_BOLTZMANN: f64 = 5.670374419e-8;

/// ISA sea-level temperature T₀ (K), ISO 2533; thesis eq 2.65.
pub const ISA_T0: f64 = 288.15;

/// ISA sea-level pressure p₀ (Pa), ISO 2533; thesis eq 2.66.
pub const ISA_P0: f64 = 101_325.0;

/// ISA tropospheric lapse rate Λ (K/m), ISO 2533; thesis eq 2.65.
pub const ISA_LAPSE: f64 = 6.5e-3;

/// Tropopause altitude (m), ISO 2533: the upper limit of eqs 2.65–2.66.
pub const ISA_TROPOPAUSE: f64 = 11_000.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ideal_gas_sea_level_density_is_the_isa_value() {
        // ISO 2533 tabulates ρ₀ = 1.2250 kg/m³ at T₀, p₀.
        assert!((ISA_P0 / (R_AIR * ISA_T0) - 1.2250).abs() < 5e-5);
    }

    #[test]
    fn stefan_boltzmann_from_fundamental_constants() {
        // σ = 2π⁵k⁴ / (15 h³ c²) with the exact 2019-SI k, h, c.
        let (k, h, c) = (1.380649e-23_f64, 6.62607015e-34_f64, 299_792_458.0_f64);
        let sigma = 2.0 * std::f64::consts::PI.powi(5) * k.powi(4) / (15.0 * h.powi(3) * c * c);
        assert!((sigma - STEFAN_BOLTZMANN).abs() < 1e-17);
    }
}
