//! Air properties seen by the tether: density and mean horizontal wind speed vs altitude.
//!
//! The tether only needs two scalar fields of altitude, so it talks to the atmosphere through the
//! small [`AirProfile`] trait. [`IsaAir`] is the stand-alone default (ISA troposphere, thesis
//! eqs 2.65–2.67, plus a documented mean-wind profile); it can be swapped for the shared
//! `physics/atmosphere` profile later by implementing the trait for it.

/// Standard gravity used by the ISA (m/s²).
pub const G0: f64 = 9.80665;
/// Specific gas constant of air, thesis 2.6.1 (J/(kg·K)).
pub const R_AIR: f64 = 287.053;
/// ISA sea-level temperature T0 (K).
pub const T0: f64 = 288.15;
/// ISA sea-level pressure p0 (Pa).
pub const P0: f64 = 101_325.0;
/// ISA tropospheric lapse rate Λ (K/m).
pub const LAPSE: f64 = 6.5e-3;
/// Tropopause altitude, upper validity limit of eqs 2.65–2.66 (m).
pub const H_TROPOPAUSE: f64 = 11_000.0;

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

/// ISA temperature (K), eq 2.65: T = T0 − hΛ (isothermal above 11 km).
pub fn isa_temperature(altitude_m: f64) -> f64 {
    T0 - LAPSE * altitude_m.min(H_TROPOPAUSE)
}

/// ISA pressure (Pa), eq 2.66: p = p0 (T0/T)^(g/(−R Λ)) = p0 (T/T0)^(g/(R Λ)).
/// Above 11 km the isothermal-layer exponential is used (outside the thesis' range; only for robustness).
pub fn isa_pressure(altitude_m: f64) -> f64 {
    let h = altitude_m.min(H_TROPOPAUSE);
    let t = T0 - LAPSE * h;
    let p = P0 * (t / T0).powf(G0 / (R_AIR * LAPSE));
    if altitude_m > H_TROPOPAUSE {
        p * (-G0 * (altitude_m - H_TROPOPAUSE) / (R_AIR * t)).exp()
    } else {
        p
    }
}

/// ISA density (kg/m³), eq 2.67 (ideal gas): ρ = p / (R T).
pub fn isa_density(altitude_m: f64) -> f64 {
    isa_pressure(altitude_m) / (R_AIR * isa_temperature(altitude_m))
}

/// Mean-wind speed profile shapes.
///
/// The thesis (2.6.3, Fig 2.23) uses Redi's Weibull fit of Aberystwyth MST-radar data; the only
/// number quoted in the text is the mean at the operating altitude, **20.1 m/s at 6 km** (sec. 4.8.2,
/// "20.1 m/s which is the mean wind speed at 6 km altitude"). The curve itself cannot be recovered
/// from the text, so a power law anchored at that point is the default; the exponent is a
/// documented assumption (1/7, the classical neutral-boundary-layer value, giving ≈ 15.5 m/s at
/// 1 km and ≈ 11 m/s at 100 m). The tether solution's sensitivity to this choice is reported in
/// the README.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WindProfile {
    /// u(h) = u_ref (max(h, h_min)/h_ref)^α.
    PowerLaw { ref_speed_m_s: f64, ref_altitude_m: f64, exponent: f64, min_altitude_m: f64 },
    /// u(h) = u_0 + (u_ref − u_0) h / h_ref (clamped at 0 below ground).
    Linear { ground_speed_m_s: f64, ref_speed_m_s: f64, ref_altitude_m: f64 },
    /// u(h) = u_ref everywhere.
    Uniform { speed_m_s: f64 },
}

impl WindProfile {
    /// Default: power law, 20.1 m/s at 6000 m, α = 1/7, h_min = 10 m.
    pub const fn thesis_mean() -> WindProfile {
        WindProfile::PowerLaw {
            ref_speed_m_s: 20.1,
            ref_altitude_m: 6000.0,
            exponent: 1.0 / 7.0,
            min_altitude_m: 10.0,
        }
    }

    /// Wind speed (m/s) at `altitude_m`.
    pub fn speed(&self, altitude_m: f64) -> f64 {
        match *self {
            WindProfile::PowerLaw { ref_speed_m_s, ref_altitude_m, exponent, min_altitude_m } => {
                ref_speed_m_s * (altitude_m.max(min_altitude_m) / ref_altitude_m).powf(exponent)
            }
            WindProfile::Linear { ground_speed_m_s, ref_speed_m_s, ref_altitude_m } => {
                ground_speed_m_s
                    + (ref_speed_m_s - ground_speed_m_s) * altitude_m.max(0.0) / ref_altitude_m
            }
            WindProfile::Uniform { speed_m_s } => speed_m_s,
        }
    }
}

/// Default stand-alone air: ISA troposphere density (eqs 2.65–2.67) and a [`WindProfile`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IsaAir {
    pub wind: WindProfile,
}

impl Default for IsaAir {
    fn default() -> Self {
        IsaAir { wind: WindProfile::thesis_mean() }
    }
}

impl AirProfile for IsaAir {
    fn density(&self, altitude_m: f64) -> f64 {
        isa_density(altitude_m)
    }
    fn wind_speed(&self, altitude_m: f64) -> f64 {
        self.wind.speed(altitude_m)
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
