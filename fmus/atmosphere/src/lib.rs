//! `Atmosphere` FMU: the environment of the tethered solar aerostat of Greenhalgh (2017) at one
//! site and altitude — Sun position (NREL SPA by default, the thesis' PSA selectable),
//! clear-sky direct/diffuse/reflected irradiance (thesis §2.5), air temperature, pressure, density and humidity, wind and gust (§2.6),
//! ground temperature, ground infrared flux and sky temperature (§5.2.4.7).
//!
//! A thin wrapper of the `atmosphere` library (`physics/atmosphere`): the parameters build an
//! [`atmosphere::EnvironmentConfig`] and a UTC epoch; the [`Environment`] (≈ 50 ms to build: the
//! spectral clear-sky cache) is built once at initialisation and evaluated at the FMU's time
//! (seconds after the UTC start date-time) at initialisation and at the end of every step.
//! The model has no state besides its parameters: outputs are a pure function of (parameters,
//! time, `gust_speed`).
#![allow(non_snake_case)]

pub mod modes;

use std::sync::Arc;

use atmosphere::air::{SeasonalAirTemperature, TemperatureStatistic};
use atmosphere::ground::GroundTemperatureModel;
use atmosphere::wind::Gust;
use atmosphere::{
    AerosolType, AirModel, ClearSkyParams, Environment, EnvironmentConfig, EnvironmentOutputs, SunAlgorithm,
    UtcDateTime, WindModel, PSA_2020,
};
use fmi_export::{mode, FmuModel, FmuVariables, Log, ModelError};
use serde::{Deserialize, Serialize};

/// The FMU's variables (fields). Everything that determines the outputs is a parameter, an input
/// or the FMU time, so the environment itself is not serialised: it is rebuilt from the
/// parameters when missing (e.g. after `fmi2DeSerializeFMUstate`).
#[derive(Clone, Debug, Serialize, Deserialize, FmuVariables)]
#[fmu(
    identifier = "Atmosphere",
    description = "Environment of the solar aerostat (Greenhalgh 2017 2.5, 2.6, 5.2.4.7): Sun position (NREL SPA default, PSA selectable), clear-sky spectral irradiance at altitude, air, wind, ground and sky temperatures",
    default_experiment(start = 0.0, stop = 86400.0, step = 60.0),
    params = EnvironmentConfig,
    start_bindings(c = EnvironmentConfig::default(), cs = ClearSkyParams::default(), g = GroundTemperatureModel::default(), gust = Gust::default(), seasonal = SeasonalAirTemperature::default()),
    dependency_set(GUST = [gust_speed]),
)]
pub struct Atmosphere {
    // ---- parameters: site and time
    /// Geodetic latitude of the site, degrees North
    #[var(parameter, unit = "deg", range = -90.0..=90.0, maps_to = site.latitude_deg)]
    pub latitude_deg: f64,
    /// Longitude of the site, degrees East
    #[var(parameter, unit = "deg", range = -180.0..=180.0, maps_to = site.longitude_deg)]
    pub longitude_deg: f64,
    /// Aerostat altitude above sea level (ISA troposphere, eq 2.65, valid to 11 km)
    #[var(parameter, unit = "m", range = 0.0..=11000.0, maps_to = site.altitude_m)]
    pub altitude: f64,
    /// UTC year of FMU time 0 (the PSA 2020 coefficients of sun_algorithm 0 and 2 are fitted for 2020-2050)
    #[var(parameter, range = 1950..=2100, start = 2026)]
    pub start_year: i32,
    /// UTC month of FMU time 0
    #[var(parameter, range = 1..=12, start = 6)]
    pub start_month: i32,
    /// UTC day of month of FMU time 0
    #[var(parameter, range = 1..=31, start = 21)]
    pub start_day: i32,
    /// UTC hour of FMU time 0 (default noon: the operating point of the start values, physics_core::operating_point)
    #[var(parameter, range = 0..=23, start = physics_core::operating_point::START_HOUR_UTC)]
    pub start_hour: i32,
    /// UTC minute of FMU time 0
    #[var(parameter, range = 0..=59)]
    pub start_minute: i32,
    /// UTC second of FMU time 0 (FMU time is seconds after this instant, UT1 = UTC)
    #[var(parameter, unit = "s", range = 0.0..=60.0)]
    pub start_second: f64,
    // ---- parameters: Sun and clear sky
    /// Sun position: 0 PSA (Blanco-Muriel 2001 with 2020 coefficients, the thesis' algorithm), 1 NREL SPA (Reda & Andreas 2004, default), 2 PSA + apparent sidereal time + Earth-Moon barycentre term
    #[var(parameter, enumeration = modes::SunAlgorithm, start = modes::SunAlgorithm::Spa)]
    pub sun_algorithm: i32,
    /// Delta T = TT - UT1 for SPA's ephemeris time (69.2 s in 2025-2026, IERS); unused by PSA
    #[var(parameter, unit = "s", range = -100.0..=300.0, start = atmosphere::spa::DEFAULT_DELTA_T_S)]
    pub delta_t: f64,
    /// Add Saemundsson refraction to the reported sun_elevation and sun vector, and refract the slant path (first-order ray bending through the ISA; the Sun then stays visible ~0.9 deg longer below the 6 km horizon)
    #[var(parameter, maps_to = [apply_refraction, clear_sky.refraction])]
    pub refraction: bool,
    /// Broadband ground albedo (4.10.1.3) for the reflected irradiance I_R
    #[var(parameter, unit = "1", range = 0.0..=1.0, maps_to = clear_sky.ground_albedo)]
    pub albedo: f64,
    /// Mean extraterrestrial irradiance I_ave at 1 AU (2.5.2) to which the ASTM G173 spectrum is scaled
    #[var(parameter, ty = Irradiance, range = 1300.0..=1400.0, maps_to = clear_sky.solar_constant)]
    pub solar_constant: f64,
    /// Ground altitude above sea level (bottom of the atmospheric column)
    #[var(parameter, unit = "m", range = 0.0..=5000.0, maps_to = clear_sky.ground_altitude_m)]
    pub ground_altitude: f64,
    /// Precipitable water above the ground (0.014164 m = 1.4164 cm, U.S. Standard Atmosphere); scale height 2 km
    #[var(parameter, unit = "m", range = 0.0..=0.1, start = cs.precipitable_water_cm * 1e-2)]
    pub precipitable_water: f64,
    /// Total ozone column at STP (0.003438 m = 0.3438 atm-cm), all above the aerostat
    #[var(parameter, unit = "m", range = 0.0..=0.01, start = cs.ozone_atm_cm * 1e-2)]
    pub ozone_column: f64,
    /// Aerosol model of Table 2.5 for the Angstrom exponents: 0 rural, 1 urban, 2 maritime, 3 tropospheric
    #[var(parameter, enumeration = modes::AerosolType, start = modes::AerosolType::Tropospheric)]
    pub aerosol_type: i32,
    // ---- parameters: air
    /// Air temperature/pressure: 0 ISA (eqs 2.65-2.66), 1 seasonal site model (2.6.2, eq 2.68; default), 2 fixed values
    #[var(parameter, enumeration = modes::AirModel, start = modes::AirModel::Seasonal)]
    pub air_model: i32,
    /// Seasonal site model statistic: -1 daily minimum, 0 mean, 1 daily maximum
    #[var(parameter, enumeration = modes::SeasonalStatistic, start = modes::SeasonalStatistic::Mean)]
    pub seasonal_statistic: i32,
    /// Air temperature for air_model = 2 (default 267.5 K, Table 5.4)
    #[var(parameter, ty = Temperature, range = 150.0..=350.0, start = seasonal.annual_mean_k + seasonal.amplitude_k + seasonal.upper_band_k)]
    pub fixed_air_temperature: f64,
    /// Air pressure for air_model = 2 (default ISA at 6 km)
    #[var(parameter, ty = Pressure, range = 1000.0..=110000.0, start = atmosphere::air::isa_pressure(6000.0))]
    pub fixed_air_pressure: f64,
    /// Relative humidity at the aerostat as a FRACTION (default 0.4077 = 40.77 %, 2.6.2); also selects the Table 2.5 Angstrom exponents
    #[var(parameter, unit = "1", range = 0.0..=1.0, maps_to = relative_humidity)]
    pub site_relative_humidity: f64,
    // ---- parameters: wind
    /// Wind speed: 0 mean profile speed at the altitude (2.6.3), 1 fixed_wind_speed, 2 Weibull samples (seed wind_seed)
    #[var(parameter, enumeration = modes::WindModel, start = modes::WindModel::Mean)]
    pub wind_model: i32,
    /// Wind speed for wind_model = 1
    #[var(parameter, unit = "m/s", range = 0.0..=150.0, start = atmosphere::wind::MEAN_WIND_6KM)]
    pub fixed_wind_speed: f64,
    /// Seed of the Weibull wind samples (wind_model = 2)
    #[var(parameter, range = 0..=2147483647, start = 1)]
    pub wind_seed: i32,
    /// Interval between Weibull samples, linearly interpolated (wind_model = 2)
    #[var(parameter, unit = "s", range = 1e-3..=1e6, start = 60.0)]
    pub wind_sample_interval: f64,
    /// Direction the wind blows FROM, degrees clockwise from North (default 0: the midsummer day's northerly, physics_core::operating_point)
    #[var(parameter, unit = "deg", range = -360.0..=360.0, start = physics_core::operating_point::WIND_FROM_AZIMUTH.to_degrees())]
    pub wind_from_direction_deg: f64,
    /// Peak speed of a discrete 1-cos gust added to the wind speed (0 = no gust; 10.5 m/s in 4.5.2)
    #[var(parameter, unit = "m/s", range = -100.0..=100.0)]
    pub gust_amplitude: f64,
    /// FMU time at which the gust starts
    #[var(parameter, unit = "s", range = -1e9..=1e9, start = gust.onset_s)]
    pub gust_onset: f64,
    /// Duration of the 1-cos gust (not given by the thesis)
    #[var(parameter, unit = "s", range = 1e-3..=1e6, start = gust.duration_s)]
    pub gust_duration: f64,
    // ---- parameters: ground and infrared
    /// Ground temperature: 0 seasonal + diurnal cosines fitted to the extremes, 1 constant ground_temperature_fixed
    #[var(parameter, enumeration = modes::GroundModel, start = modes::GroundModel::SeasonalDiurnal)]
    pub ground_model: i32,
    /// Annual maximum ground temperature (Tables 5.4-5.5: 309.82 K)
    #[var(parameter, ty = Temperature, range = 200.0..=350.0, start = atmosphere::ground::GROUND_T_HOT_K)]
    pub ground_temperature_max: f64,
    /// Annual minimum ground temperature (Table 5.5: 272.59 K)
    #[var(parameter, ty = Temperature, range = 200.0..=350.0, start = atmosphere::ground::GROUND_T_COLD_K)]
    pub ground_temperature_min: f64,
    /// Diurnal amplitude of the ground temperature at the seasonal peak
    #[var(parameter, unit = "K", range = 0.0..=50.0, start = g.diurnal_amplitude_summer_k)]
    pub ground_diurnal_amplitude_summer: f64,
    /// Diurnal amplitude of the ground temperature at the seasonal minimum
    #[var(parameter, unit = "K", range = 0.0..=50.0, start = g.diurnal_amplitude_winter_k)]
    pub ground_diurnal_amplitude_winter: f64,
    /// Day of year of the seasonal ground temperature maximum
    #[var(parameter, unit = "1", range = 1.0..=366.0, start = g.peak_day_of_year)]
    pub ground_peak_day: f64,
    /// Local solar hour of the daily ground temperature maximum
    #[var(parameter, unit = "1", range = 0.0..=24.0, start = g.peak_solar_hour)]
    pub ground_peak_solar_hour: f64,
    /// Ground temperature for ground_model = 1
    #[var(parameter, ty = Temperature, range = 200.0..=350.0, start = g.mean_k)]
    pub ground_temperature_fixed: f64,
    /// Ground infrared emissivity (eq 5.20)
    #[var(parameter, unit = "1", range = 0.0..=1.0, maps_to = ground_emissivity)]
    pub ground_emissivity: f64,
    /// Clamp the IR transmittance of eq 5.21 to [0, 1] (false: thesis-faithful, exceeds 1 above ~0.4 p0)
    #[var(parameter, maps_to = clamp_ir_transmittance)]
    pub clamp_ir_transmittance: bool,
    // ---- inputs
    /// External gust speed added to the wind speed along the wind direction
    #[var(input, unit = "m/s", range = -200.0..=200.0)]
    pub gust_speed: f64,
    // ---- outputs
    /// Solar azimuth alpha_s, clockwise from North (0..2 pi)
    #[var(output, ty = Angle, depends_on = [])]
    pub sun_azimuth: f64,
    /// Solar elevation epsilon_s, topocentric, true (apparent if refraction)
    #[var(output, ty = Angle, depends_on = [])]
    pub sun_elevation: f64,
    /// Sun unit vector, North component (global axes x North, y West, z up; eqs 4.1-4.2)
    #[var(output, unit = "1", depends_on = [])]
    pub sun_vector_x: f64,
    /// Sun unit vector, West component
    #[var(output, unit = "1", depends_on = [])]
    pub sun_vector_y: f64,
    /// Sun unit vector, up component
    #[var(output, unit = "1", depends_on = [])]
    pub sun_vector_z: f64,
    /// Clear-sky direct normal irradiance I_D at the aerostat (2.5.3)
    #[var(output, ty = Irradiance, depends_on = [])]
    pub direct_normal_irradiance: f64,
    /// Diffuse sky irradiance I_S on an upward horizontal surface (2.5.4)
    #[var(output, ty = Irradiance, depends_on = [])]
    pub diffuse_irradiance: f64,
    /// Ground-reflected irradiance I_R on a downward horizontal surface at the aerostat
    #[var(output, ty = Irradiance, depends_on = [])]
    pub reflected_irradiance: f64,
    /// Extraterrestrial irradiance I_0 (eq 2.35)
    #[var(output, ty = Irradiance, depends_on = [])]
    pub extraterrestrial_irradiance: f64,
    /// Air temperature at the aerostat
    #[var(output, ty = Temperature, depends_on = [])]
    pub air_temperature: f64,
    /// Air pressure at the aerostat
    #[var(output, ty = Pressure, depends_on = [])]
    pub air_pressure: f64,
    /// Dry-air density p/(R T), eq 2.67
    #[var(output, unit = "kg/m3", depends_on = [])]
    pub air_density: f64,
    /// Relative humidity at the aerostat, fraction 0-1
    #[var(output, unit = "1", depends_on = [])]
    pub relative_humidity: f64,
    /// Horizontal wind speed (model speed + parameter gust + gust_speed input)
    #[var(output, unit = "m/s", depends_on = [GUST])]
    pub wind_speed: f64,
    /// Direction the wind blows FROM, clockwise from North
    #[var(output, ty = Angle, depends_on = [])]
    pub wind_direction: f64,
    /// Dynamic pressure rho u^2 / 2 of the wind
    #[var(output, ty = Pressure, depends_on = [GUST])]
    pub dynamic_pressure: f64,
    /// Ground surface temperature (2.6.4 stand-in)
    #[var(output, ty = Temperature, depends_on = [])]
    pub ground_temperature: f64,
    /// Ground infrared flux at the aerostat q_IR,g (eqs 5.20-5.21)
    #[var(output, ty = Irradiance, depends_on = [])]
    pub ground_ir_flux: f64,
    /// Effective sky temperature T_sky (eq 5.25)
    #[var(output, ty = Temperature, depends_on = [])]
    pub sky_temperature: f64,
    // ---- appended after the original interface (value references of the above unchanged)
    /// 0 thesis eq 2.42 sea-level airmass fits (Sun set at true elevation 0); 1 slant path of a spherical atmosphere from the aerostat altitude (default: beam down to the horizon dip, scaled by the visible solar-disc fraction)
    #[var(parameter, enumeration = modes::AirmassModel, start = modes::AirmassModel::SlantPath)]
    pub airmass_model: i32,
    /// Add the ground-sky multiple reflection (SPECTRL2 Ig, with albedo) to the diffuse irradiance I_S
    #[var(parameter, start = true)]
    pub multiple_reflection: bool,
    /// Fraction of the solar disc above the aerostat's horizon (factor on the direct irradiance)
    #[var(output, unit = "1", depends_on = [])]
    pub sun_visible_fraction: f64,
    /// Depression of the horizon below the horizontal at the aerostat (0 with airmass_model = 0)
    #[var(output, ty = Angle, depends_on = [])]
    pub horizon_dip: f64,
    // ---- internal (not serialised: a pure function of the parameters)
    #[serde(skip)]
    env: Option<Arc<Environment>>,
}

fn days_in_month(y: i32, m: i32) -> i32 {
    match m {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        _ => {
            if (y % 4 == 0 && y % 100 != 0) || y % 400 == 0 {
                29
            } else {
                28
            }
        }
    }
}

impl Atmosphere {
    /// The UTC epoch (FMU time 0) from the start parameters.
    pub fn epoch(&self) -> Result<UtcDateTime, String> {
        let dim = days_in_month(self.start_year, self.start_month);
        if !(1..=12).contains(&self.start_month) || !(1..=dim).contains(&self.start_day) {
            return Err(format!(
                "start date {:04}-{:02}-{:02} does not exist",
                self.start_year, self.start_month, self.start_day
            ));
        }
        Ok(UtcDateTime::new(
            self.start_year,
            self.start_month as u32,
            self.start_day as u32,
            self.start_hour as u32,
            self.start_minute as u32,
            self.start_second,
        ))
    }

    /// The library configuration described by the parameters.
    #[allow(clippy::field_reassign_with_default)]
    pub fn config(&self) -> Result<EnvironmentConfig, String> {
        let mut c = self.mapped_params();
        c.sun_algorithm = match mode("sun_algorithm", self.sun_algorithm)? {
            modes::SunAlgorithm::Psa => SunAlgorithm::Psa(PSA_2020),
            modes::SunAlgorithm::Spa => SunAlgorithm::Spa { delta_t_s: self.delta_t },
            modes::SunAlgorithm::PsaCorrected => SunAlgorithm::PsaCorrected(PSA_2020),
        };
        let aerosol = match mode("aerosol_type", self.aerosol_type)? {
            modes::AerosolType::Rural => AerosolType::Rural,
            modes::AerosolType::Urban => AerosolType::Urban,
            modes::AerosolType::Maritime => AerosolType::Maritime,
            modes::AerosolType::Tropospheric => AerosolType::Tropospheric,
        };
        c.clear_sky = ClearSkyParams {
            precipitable_water_cm: self.precipitable_water * 1e2,
            ozone_atm_cm: self.ozone_column * 1e2,
            aerosol,
            aerosol_relative_humidity_percent: self.site_relative_humidity * 100.0,
            sky_ground_multiple_reflection: self.multiple_reflection,
            airmass: match mode("airmass_model", self.airmass_model)? {
                modes::AirmassModel::Eq242 => atmosphere::AirmassModel::Eq242,
                modes::AirmassModel::SlantPath => atmosphere::AirmassModel::SlantPath,
            },
            ..c.clear_sky
        };
        if self.ground_altitude > self.altitude {
            return Err(format!(
                "ground_altitude = {} m is above the aerostat altitude = {} m",
                self.ground_altitude, self.altitude
            ));
        }
        c.air = match mode("air_model", self.air_model)? {
            modes::AirModel::Isa => AirModel::Isa,
            modes::AirModel::Seasonal => AirModel::Seasonal {
                model: SeasonalAirTemperature::default(),
                statistic: match mode("seasonal_statistic", self.seasonal_statistic)? {
                    modes::SeasonalStatistic::Minimum => TemperatureStatistic::Minimum,
                    modes::SeasonalStatistic::Mean => TemperatureStatistic::Mean,
                    modes::SeasonalStatistic::Maximum => TemperatureStatistic::Maximum,
                },
            },
            modes::AirModel::Fixed => {
                AirModel::Fixed { temperature_k: self.fixed_air_temperature, pressure_pa: self.fixed_air_pressure }
            }
        };
        c.wind = match mode("wind_model", self.wind_model)? {
            modes::WindModel::Mean => WindModel::Mean,
            modes::WindModel::Fixed => WindModel::Fixed(self.fixed_wind_speed),
            modes::WindModel::Weibull => {
                WindModel::Weibull { seed: self.wind_seed as u64, interval_s: self.wind_sample_interval }
            }
        };
        c.wind_from_direction = self.wind_from_direction_deg.to_radians();
        c.gust = (self.gust_amplitude != 0.0).then_some(Gust {
            onset_s: self.gust_onset,
            duration_s: self.gust_duration,
            amplitude: self.gust_amplitude,
        });
        c.ground = match mode("ground_model", self.ground_model)? {
            modes::GroundModel::SeasonalDiurnal => {
                if self.ground_temperature_max - self.ground_temperature_min
                    < self.ground_diurnal_amplitude_summer + self.ground_diurnal_amplitude_winter
                {
                    return Err("ground_temperature_max - ground_temperature_min must be at least the sum of the diurnal amplitudes".into());
                }
                GroundTemperatureModel::fitted_to_extremes(
                    self.ground_temperature_max,
                    self.ground_temperature_min,
                    self.ground_diurnal_amplitude_summer,
                    self.ground_diurnal_amplitude_winter,
                    self.ground_peak_day,
                    self.ground_peak_solar_hour,
                )
            }
            modes::GroundModel::Constant => GroundTemperatureModel::constant(self.ground_temperature_fixed),
        };
        Ok(c)
    }

    /// Builds the environment unless the one held was built from the same parameters.
    fn ensure_env(&mut self) -> Result<&Environment, ModelError> {
        let config = self.config().map_err(ModelError::Error)?;
        let epoch = self.epoch().map_err(ModelError::Error)?;
        let fresh = match &self.env {
            Some(e) => e.config == config && e.epoch == epoch,
            None => false,
        };
        if !fresh {
            self.env = Some(Arc::new(Environment::new(config, epoch)));
        }
        Ok(self.env.as_deref().expect("just built"))
    }

    /// Evaluates the environment at FMU time `t` (s after the epoch) and publishes the outputs.
    fn evaluate(&mut self, t: f64) -> Result<(), ModelError> {
        let env = match &self.env {
            Some(e) => e.clone(),
            None => {
                self.ensure_env()?;
                self.env.clone().expect("built")
            }
        };
        let o = env.evaluate(t);
        self.publish(&o);
        Ok(())
    }

    fn publish(&mut self, o: &EnvironmentOutputs) {
        self.sun_azimuth = o.sun_azimuth;
        self.sun_elevation = o.sun_elevation;
        [self.sun_vector_x, self.sun_vector_y, self.sun_vector_z] = o.sun_vector;
        self.direct_normal_irradiance = o.direct_normal;
        self.diffuse_irradiance = o.diffuse;
        self.reflected_irradiance = o.reflected;
        self.extraterrestrial_irradiance = o.extraterrestrial;
        self.air_temperature = o.air_temperature_k;
        self.air_pressure = o.air_pressure_pa;
        self.air_density = o.air_density;
        self.relative_humidity = o.relative_humidity;
        self.wind_speed = o.wind_speed + self.gust_speed;
        self.wind_direction = o.wind_direction;
        self.dynamic_pressure = atmosphere::air::dynamic_pressure(o.air_density, self.wind_speed);
        self.ground_temperature = o.ground_temperature_k;
        self.ground_ir_flux = o.q_ir_ground;
        self.sky_temperature = o.sky_temperature_k;
        self.sun_visible_fraction = o.sun_visible_fraction;
        self.horizon_dip = o.horizon_dip;
    }
}

/// First and last year of the stated validity of NREL SPA (Reda & Andreas 2004: −2000 to 6000),
/// applied to every Sun algorithm: outside, the Sun position (and everything computed from it)
/// is not defined by this FMU.
pub const VALID_YEARS: (i32, i32) = (-2000, 6000);

impl Atmosphere {
    /// The FMU times (s after the start date-time) of [`VALID_YEARS`].
    pub fn valid_time_range(&self) -> Result<(f64, f64), ModelError> {
        let jd0 = self.epoch().map_err(ModelError::Error)?.julian_date();
        let jd = |y: i32| UtcDateTime::new(y, 1, 1, 0, 0, 0.0).julian_date();
        let s = |j: f64| (j - jd0) * atmosphere::time::SECONDS_PER_DAY;
        Ok((s(jd(VALID_YEARS.0)), s(jd(VALID_YEARS.1 + 1))))
    }
}

impl FmuModel for Atmosphere {
    fn initialize(&mut self, t0: f64, log: &mut dyn Log) -> Result<(), ModelError> {
        if self.sun_algorithm != i32::from(modes::SunAlgorithm::Spa) && !(2020..=2050).contains(&self.start_year) {
            log.warning(&format!(
                "start_year = {}: the PSA 2020 Sun-position coefficients are fitted for 2020-2050",
                self.start_year
            ));
        }
        let (lo, hi) = self.valid_time_range()?;
        if !(lo..=hi).contains(&t0) {
            return Err(ModelError::Error(format!(
                "start time {t0:e} s is outside the years {} to {} (FMU times {lo:.6e} to {hi:.6e} s) for which the Sun position is defined",
                VALID_YEARS.0, VALID_YEARS.1
            )));
        }
        self.ensure_env()?;
        self.evaluate(t0)
    }

    fn update_outputs(&mut self, t: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        self.evaluate(t)
    }

    fn do_step(&mut self, t: f64, h: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        let (_, hi) = self.valid_time_range()?;
        if t + h > hi {
            // Go to the end of the defined range and stop there (fmi2Terminated).
            let reached = hi.max(t);
            self.evaluate(reached)?;
            return Err(ModelError::Terminated {
                reached,
                message: format!(
                    "t + h = {:e} s is after the end of year {} (t = {hi:.6e} s), beyond which the Sun position is not defined",
                    t + h,
                    VALID_YEARS.1
                ),
            });
        }
        self.evaluate(t + h)
    }
}

fmi_export::export_fmu!(Atmosphere);

#[cfg(test)]
mod tests;
