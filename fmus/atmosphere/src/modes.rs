//! The values of the FMU's Integer mode parameters (FMI Integers, `#[derive(FmuEnum)]`), each
//! converted to the library's configuration in [`crate::Atmosphere::config`].

use fmi_export::FmuEnum;

/// `sun_algorithm`: the Sun-position algorithm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, FmuEnum)]
pub enum SunAlgorithm {
    /// PSA (Blanco-Muriel 2001 with the 2020 coefficients), the thesis' algorithm.
    Psa = 0,
    /// NREL SPA (Reda & Andreas 2004).
    Spa = 1,
    /// PSA with apparent sidereal time and the Earth-Moon barycentre term.
    PsaCorrected = 2,
}

/// `aerosol_type`: the aerosol model of Table 2.5 for the Ångström exponents.
#[derive(Clone, Copy, Debug, PartialEq, Eq, FmuEnum)]
pub enum AerosolType {
    Rural = 0,
    Urban = 1,
    Maritime = 2,
    Tropospheric = 3,
}

/// `air_model`: where air temperature and pressure come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, FmuEnum)]
pub enum AirModel {
    /// ISA (eqs 2.65–2.66).
    Isa = 0,
    /// The seasonal site model (§2.6.2, eq 2.68).
    Seasonal = 1,
    /// `fixed_air_temperature` and `fixed_air_pressure`.
    Fixed = 2,
}

/// `seasonal_statistic`: the statistic of the seasonal site model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, FmuEnum)]
pub enum SeasonalStatistic {
    Minimum = -1,
    Mean = 0,
    Maximum = 1,
}

/// `wind_model`: the wind speed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, FmuEnum)]
pub enum WindModel {
    /// The mean profile speed at the altitude (§2.6.3).
    Mean = 0,
    /// `fixed_wind_speed`.
    Fixed = 1,
    /// Weibull samples (seed `wind_seed`).
    Weibull = 2,
}

/// `ground_model`: the ground temperature.
#[derive(Clone, Copy, Debug, PartialEq, Eq, FmuEnum)]
pub enum GroundModel {
    /// Seasonal + diurnal cosines fitted to the extremes.
    SeasonalDiurnal = 0,
    /// `ground_temperature_fixed`.
    Constant = 1,
}

/// `airmass_model`: the airmass of the clear-sky model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, FmuEnum)]
pub enum AirmassModel {
    /// Thesis eq 2.42 sea-level fits (Sun set at true elevation 0).
    Eq242 = 0,
    /// Slant path of a spherical atmosphere from the aerostat altitude (Sun visible to the
    /// horizon dip).
    SlantPath = 1,
}
