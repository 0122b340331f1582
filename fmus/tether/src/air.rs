//! Air seen by the tether: the adapter that plugs the shared `atmosphere` library (the one behind
//! the `Atmosphere` FMU) into `tether::AirProfile`, and the profile choice of the FMU.
//!
//! The tether only needs ρ(h) and the mean-wind *shape* |u|(h): the FMU's `wind_speed` input is
//! the speed at `wind_reference_altitude`, and the tether library scales the profile so that
//! u(h) = wind_speed · profile(h) / profile(h_ref) (+ gust along-track).

use tether::{AirProfile, IsaAir, WindProfile};

/// ISA density (`atmosphere::air::isa_density`, eqs 2.65–2.67) and the mean-wind profile of
/// the shared `atmosphere` crate (`atmosphere::wind::WindProfile::mean_speed`: power law α = 0.3
/// through 20.1 m/s at 6 km, jet at 11 km, 10 m surface height) — the same air and wind the
/// `Atmosphere` FMU reports with its default `air_model = 0`, `wind_model = 0`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SharedAtmosphereAir {
    pub wind: atmosphere::wind::WindProfile,
}

impl AirProfile for SharedAtmosphereAir {
    fn density(&self, altitude_m: f64) -> f64 {
        atmosphere::air::isa_density(altitude_m)
    }
    fn wind_speed(&self, altitude_m: f64) -> f64 {
        self.wind.mean_speed(altitude_m)
    }
}

/// The values of the FMU's `wind_profile` parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, fmi_export::FmuEnum)]
pub enum WindProfileChoice {
    /// The shared atmosphere library: ISA + α = 0.3 power law, as the `Atmosphere` FMU.
    SharedAtmosphere = 0,
    /// The tether crate's `IsaAir`: ISA + α = 1/7 power law.
    TetherCrate = 1,
    /// ISA with the same speed (`wind_speed`) at every altitude.
    Uniform = 2,
}

/// The air chosen by the FMU's `wind_profile` parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Air {
    /// 0: shared atmosphere library (ISA + α = 0.3 power law) — default, consistent with the
    /// `Atmosphere` FMU.
    Shared(SharedAtmosphereAir),
    /// 1: the tether crate's stand-alone `IsaAir` (ISA + α = 1/7 power law);
    /// 2: the same ISA with a uniform wind (the speed at every altitude = `wind_speed`).
    TetherCrate(IsaAir),
}

impl Air {
    /// Names of the choices, index = parameter value.
    pub const CHOICES: [&'static str; 3] =
        ["shared atmosphere (ISA, power law 0.3)", "tether crate (ISA, power law 1/7)", "uniform"];

    /// The air of `wind_profile = choice`, or a message naming the value and the variants.
    pub fn from_choice(choice: i32) -> Result<Air, String> {
        Ok(match fmi_export::mode::<WindProfileChoice>("wind_profile", choice)? {
            WindProfileChoice::SharedAtmosphere => Air::Shared(SharedAtmosphereAir::default()),
            WindProfileChoice::TetherCrate => Air::TetherCrate(IsaAir::default()),
            WindProfileChoice::Uniform => Air::TetherCrate(IsaAir { wind: WindProfile::uniform(1.0) }),
        })
    }
}

impl AirProfile for Air {
    #[inline]
    fn density(&self, h: f64) -> f64 {
        match self {
            Air::Shared(a) => a.density(h),
            Air::TetherCrate(a) => a.density(h),
        }
    }
    #[inline]
    fn wind_speed(&self, h: f64) -> f64 {
        match self {
            Air::Shared(a) => a.wind_speed(h),
            Air::TetherCrate(a) => a.wind_speed(h),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_adapter_is_the_atmosphere_crate() {
        let a = SharedAtmosphereAir::default();
        for h in [0.0, 10.0, 1000.0, 3000.0, 6000.0, 9000.0] {
            assert_eq!(a.density(h), atmosphere::air::isa_density(h));
            assert_eq!(a.wind_speed(h), atmosphere::wind::mean_wind_speed(h));
        }
        assert!((a.wind_speed(6000.0) - 20.1).abs() < 1e-12);
        // 0.3 power law: u(3000) = 20.1 * 0.5^0.3
        assert!((a.wind_speed(3000.0) - 20.1 * 0.5f64.powf(0.3)).abs() < 1e-9);
    }

    #[test]
    fn choices() {
        assert!(matches!(Air::from_choice(0), Ok(Air::Shared(_))));
        let one = Air::from_choice(1).unwrap();
        assert!((one.wind_speed(3000.0) - 20.1 * 0.5f64.powf(1.0 / 7.0)).abs() < 1e-9);
        let two = Air::from_choice(2).unwrap();
        assert_eq!(two.wind_speed(10.0), two.wind_speed(6000.0));
        assert!(Air::from_choice(3).is_err());
    }
}
