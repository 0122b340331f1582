//! Air properties seen by the tether: density and mean horizontal wind speed vs altitude.
//!
//! The tether only needs two scalar fields of altitude, so it talks to the atmosphere through the
//! small [`AirProfile`] trait. [`IsaAir`] is the stand-alone default: the ISA of the shared
//! `atmosphere` crate (thesis eqs 2.65–2.67) plus a documented mean-wind profile.

/// The ISA of the shared atmosphere crate (thesis eqs 2.65–2.67; the 1976 layers above 11 km).
pub use atmosphere::air::{isa_density, isa_pressure, isa_temperature};
/// Standard gravity and the specific gas constant of air (thesis 2.6.1), shared by the suite.
pub use physics_core::constants::{G0, R_AIR};

/// Vertical profile of the air: density and mean (horizontal) wind speed.
pub trait AirProfile {
    /// Air density ρ (kg/m³) at geometric altitude `altitude_m` (m above the anchor / sea level).
    fn density(&self, altitude_m: f64) -> f64;
    /// Mean horizontal wind speed |u_w| (m/s) at `altitude_m`. The direction is supplied separately
    /// (see `WindInput`); the profile only gives the magnitude.
    fn wind_speed(&self, altitude_m: f64) -> f64;
}

impl<T: AirProfile + ?Sized> AirProfile for &T {
    fn density(&self, h: f64) -> f64 {
        (**self).density(h)
    }
    fn wind_speed(&self, h: f64) -> f64 {
        (**self).wind_speed(h)
    }
}

/// The suite's one mean-wind profile (`atmosphere::wind::WindProfile`).
pub use atmosphere::wind::WindProfile;

/// Power-law exponent of the tether crate's stand-alone air, 1/7.
///
/// The thesis (2.6.3, Fig 2.23) uses Redi's Weibull fit of Aberystwyth MST-radar data; the only
/// number quoted in the text is the mean at the operating altitude, **20.1 m/s at 6 km** (sec. 4.8.2,
/// "20.1 m/s which is the mean wind speed at 6 km altitude"). The curve itself cannot be recovered
/// from the text, so the exponent is a documented assumption: 1/7, the classical
/// neutral-boundary-layer value, giving ≈ 15.5 m/s at 1 km and ≈ 11 m/s at 100 m (the atmosphere
/// crate's default is 0.3). The tether solution's sensitivity to this choice is reported in the
/// README.
pub const TETHER_WIND_EXPONENT: f64 = 1.0 / 7.0;

/// Default stand-alone air: the ISA density (eqs 2.65–2.67) and a [`WindProfile`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IsaAir {
    pub wind: WindProfile,
}

impl Default for IsaAir {
    /// ISA and the shared profile with exponent [`TETHER_WIND_EXPONENT`] (20.1 m/s at 6 km).
    fn default() -> Self {
        IsaAir { wind: WindProfile::power_law(TETHER_WIND_EXPONENT) }
    }
}

impl AirProfile for IsaAir {
    fn density(&self, altitude_m: f64) -> f64 {
        isa_density(altitude_m)
    }
    fn wind_speed(&self, altitude_m: f64) -> f64 {
        self.wind.mean_speed(altitude_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn isa_values() {
        assert!((isa_density(0.0) - 1.2250).abs() < 1e-3);
        assert!((isa_temperature(6000.0) - 249.15).abs() < 1e-9);
        // ISA tables: 6 km → 47 181 Pa, 0.6601 kg/m³
        assert!((isa_pressure(6000.0) - 47_181.0).abs() < 30.0);
        assert!((isa_density(6000.0) - 0.6601).abs() < 1e-3);
    }

    #[test]
    fn wind_profile_anchor() {
        let a = IsaAir::default();
        assert!((a.wind_speed(6000.0) - 20.1).abs() < 1e-12);
        assert!(a.wind_speed(1000.0) < a.wind_speed(5000.0));
    }
}
