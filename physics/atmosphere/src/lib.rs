//! `atmosphere` — pure-physics environment library for the tethered
//! Sun-tracking solar aerostat of Greenhalgh (2017): Sun position, clear-sky
//! spectral irradiance at altitude, air, wind, ground temperature and
//! infrared. SI units, angles in radians (a `_deg` suffix marks degrees).
//!
//! Top-level use (setup once, then one cheap call per step):
//! ```
//! use atmosphere::{Environment, EnvironmentConfig, UtcDateTime};
//! let env = Environment::new(EnvironmentConfig::default(), UtcDateTime::new(2026, 6, 21, 0, 0, 0.0));
//! let out = env.evaluate(12.0 * 3600.0 + 6.0 * 60.0); // seconds after the epoch
//! assert!(out.sun_elevation > 1.0 && out.direct_normal > 1000.0);
//! ```

pub mod air;
pub mod ephemeris;
pub mod ground;
pub mod horizon;
pub mod infrared;
pub mod orbit;
pub mod rng;
pub mod sky_cache;
pub mod spa;
#[rustfmt::skip]
pub mod spa_tables;
pub mod spectrum;
pub mod sun;
pub mod time;
pub mod wind;

pub use spa::{sun_position_spa, SpaObserver};
pub use spectrum::{AerosolType, AirmassModel, CachedClearSky, ClearSkyIrradiance, ClearSkyModel, ClearSkyParams};
pub use sun::{
    sun_position_psa, sun_position_psa_corrected, sun_vector_global, PsaCoefficients, SunAlgorithm, SunPosition,
    PSA_2001, PSA_2020,
};
pub use time::UtcDateTime;

use air::{AirState, SeasonalAirTemperature, TemperatureStatistic};
use ground::GroundTemperatureModel;
use wind::{Gust, WeibullWind, WindProfile};

/// Observer site. Defaults: 50.93 N, 1.40 W (near Southampton), 6 km.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Site {
    pub latitude_deg: f64,
    pub longitude_deg: f64,
    /// Aerostat altitude above sea level, m.
    pub altitude_m: f64,
}

impl Default for Site {
    fn default() -> Self {
        Self { latitude_deg: 50.93, longitude_deg: -1.40, altitude_m: 6000.0 }
    }
}

/// How air temperature and pressure at the aerostat are obtained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AirModel {
    /// ISA, eqs 2.65–2.67.
    Isa,
    /// Site model of §2.6.2: seasonal temperature at 6 km (Fig 2.20 fit),
    /// pressure from regression eq 2.68, extrapolated to other altitudes with
    /// the ISA lapse rate.
    Seasonal { model: SeasonalAirTemperature, statistic: TemperatureStatistic },
    /// Fixed values (e.g. Table 5.4/5.5 runs).
    Fixed { temperature_k: f64, pressure_pa: f64 },
}

/// How the wind speed is obtained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WindModel {
    /// Mean profile speed at the site altitude.
    Mean,
    /// Constant speed.
    Fixed(f64),
    /// Weibull-sampled speed with the profile's local mean and σ.
    Weibull { seed: u64, interval_s: f64 },
}

/// Full configuration (every quantity overridable).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvironmentConfig {
    pub site: Site,
    pub clear_sky: ClearSkyParams,
    /// Sun-position algorithm: NREL SPA by default (`SunAlgorithm::Spa { delta_t_s: 69.2 }`);
    /// the thesis' PSA (`SunAlgorithm::Psa(PSA_2020)`) and corrected PSA are selectable.
    pub sun_algorithm: SunAlgorithm,
    /// Apply Saemundsson refraction to the reported elevation and Sun vector
    /// (off by default; the irradiance model always uses the true elevation).
    pub apply_refraction: bool,
    pub air: AirModel,
    /// Relative humidity at the aerostat, fraction 0–1 (default 0.4077).
    pub relative_humidity: f64,
    pub wind_profile: WindProfile,
    pub wind: WindModel,
    /// Meteorological wind direction (from), rad clockwise from North.
    pub wind_from_direction: f64,
    pub gust: Option<Gust>,
    pub ground: GroundTemperatureModel,
    pub ground_emissivity: f64,
    /// Clamp eq 5.21's transmittance to ≤ 1 (off: thesis-faithful).
    pub clamp_ir_transmittance: bool,
    /// Zenith step of the cached irradiance table, degrees.
    pub cache_step_deg: f64,
}

impl Default for EnvironmentConfig {
    fn default() -> Self {
        Self {
            site: Site::default(),
            clear_sky: ClearSkyParams::default(),
            sun_algorithm: SunAlgorithm::default(),
            apply_refraction: false,
            air: AirModel::Isa,
            relative_humidity: air::MEAN_RH_6KM_PERCENT / 100.0,
            wind_profile: WindProfile::default(),
            wind: WindModel::Mean,
            wind_from_direction: 270f64.to_radians(),
            gust: None,
            ground: GroundTemperatureModel::default(),
            ground_emissivity: infrared::GROUND_EMISSIVITY,
            clamp_ir_transmittance: false,
            cache_step_deg: CachedClearSky::DEFAULT_STEP_DEG,
        }
    }
}

/// Everything the FMU needs at one instant. Angles in radians.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EnvironmentOutputs {
    pub julian_date: f64,
    /// Sun azimuth α_s, clockwise from North.
    pub sun_azimuth: f64,
    /// Sun elevation ε_s (true, or apparent if refraction is enabled).
    pub sun_elevation: f64,
    /// Sun unit vector in global axes (x North, y West, z up), eqs 4.1–4.2.
    pub sun_vector: [f64; 3],
    /// Direct normal irradiance I_D, W/m².
    pub direct_normal: f64,
    /// Diffuse sky irradiance I_S, W/m².
    pub diffuse: f64,
    /// Ground-reflected irradiance I_R, W/m².
    pub reflected: f64,
    /// Extraterrestrial irradiance I_0, eq 2.35, W/m².
    pub extraterrestrial: f64,
    pub air_temperature_k: f64,
    pub air_pressure_pa: f64,
    pub air_density: f64,
    /// Relative humidity, fraction.
    pub relative_humidity: f64,
    pub wind_speed: f64,
    /// Wind from-direction, rad clockwise from North.
    pub wind_direction: f64,
    pub wind_velocity: [f64; 3],
    pub dynamic_pressure: f64,
    pub ground_temperature_k: f64,
    /// Ground IR flux at altitude q_IR,g, eq 5.20, W/m².
    pub q_ir_ground: f64,
    /// Effective sky temperature T_sky, eq 5.25, K.
    pub sky_temperature_k: f64,
    /// Fraction (0…1) of the solar disc above the observer's horizon (the factor applied to
    /// `direct_normal`); with the thesis' eq 2.42 airmass 1 above true elevation 0, else 0.
    pub sun_visible_fraction: f64,
    /// Depression below the horizontal of the lowest true solar elevation whose beam reaches the
    /// observer (the horizon dip, plus the grazing ray's bending if the slant path is refracted),
    /// rad (0 with eq 2.42).
    pub horizon_dip: f64,
}

/// Precomputed environment: `new` does the expensive setup (spectral model
/// and cache, ~0.1 s release), `evaluate` is the cheap per-step call.
#[derive(Debug, Clone)]
pub struct Environment {
    pub config: EnvironmentConfig,
    pub epoch: UtcDateTime,
    epoch_jd: f64,
    sky: std::sync::Arc<CachedClearSky>,
    lat: f64,
    lon: f64,
    observer: SpaObserver,
    /// Interpolated SPA geocentric quantities and (a/r)² (see [`ephemeris`]).
    ephemeris: ephemeris::Ephemeris,
    /// Julian dates of 1 January 00:00 of the epoch's year and the next (fast day of year).
    year_bounds: (f64, f64),
    /// (cos, sin) of the wind from-direction.
    wind_from_cos_sin: (f64, f64),
    weibull: Option<WeibullWind>,
    /// Air state at the site when it does not depend on time (ISA / fixed),
    /// with its sky temperature and IR transmittance (per-step savings).
    const_air: Option<(AirState, f64, f64)>,
    site_mean_wind: f64,
    /// Horizon dip (rad) and the largest true zenith the beam reaches (rad).
    horizon: (f64, f64),
}

impl Environment {
    pub fn new(config: EnvironmentConfig, epoch: UtcDateTime) -> Self {
        let sky = sky_cache::shared_clear_sky(config.clear_sky, config.site.altitude_m, config.cache_step_deg);
        let h = config.site.altitude_m;
        let weibull = match config.wind {
            WindModel::Weibull { seed, interval_s } => Some(WeibullWind::new(
                seed,
                config.wind_profile.mean_speed(h),
                config.wind_profile.sigma(h),
                interval_s,
            )),
            _ => None,
        };
        let mut env = Self {
            config,
            epoch,
            epoch_jd: epoch.julian_date(),
            sky,
            lat: config.site.latitude_deg.to_radians(),
            lon: config.site.longitude_deg.to_radians(),
            observer: SpaObserver::new(
                config.site.latitude_deg.to_radians(),
                config.site.longitude_deg.to_radians(),
                config.site.altitude_m,
            ),
            ephemeris: ephemeris::Ephemeris::new(match config.sun_algorithm {
                SunAlgorithm::Spa { delta_t_s } => Some(delta_t_s),
                _ => None,
            }),
            year_bounds: (
                UtcDateTime::new(epoch.year, 1, 1, 0, 0, 0.0).julian_date(),
                UtcDateTime::new(epoch.year + 1, 1, 1, 0, 0, 0.0).julian_date(),
            ),
            wind_from_cos_sin: {
                let (s, c) = config.wind_from_direction.sin_cos();
                (c, s)
            },
            weibull,
            const_air: None,
            site_mean_wind: config.wind_profile.mean_speed(h),
            horizon: match config.clear_sky.airmass {
                spectrum::AirmassModel::Eq242 => (0.0, std::f64::consts::FRAC_PI_2),
                spectrum::AirmassModel::SlantPath => {
                    let z = horizon::true_zenith_limit(h, config.clear_sky.refraction);
                    (z - std::f64::consts::FRAC_PI_2, z)
                }
            },
        };
        if !matches!(config.air, AirModel::Seasonal { .. }) {
            let a = env.air_at(h, 1.0);
            env.const_air = Some((
                a,
                infrared::sky_temperature(a.temperature_k, a.relative_humidity),
                env.ir_transmittance(a.pressure_pa),
            ));
        }
        env
    }

    fn ir_transmittance(&self, pressure_pa: f64) -> f64 {
        let pr = pressure_pa / air::ISA_P0;
        if self.config.clamp_ir_transmittance {
            infrared::ir_transmittance_clamped(pr)
        } else {
            infrared::ir_transmittance_eq_5_21(pr)
        }
    }

    /// Air state at altitude `h` on day of year `doy` (also for the tether).
    pub fn air_at(&self, altitude_m: f64, doy: f64) -> AirState {
        let (t, p) = match self.config.air {
            AirModel::Isa => (air::isa_temperature(altitude_m), air::isa_pressure(altitude_m)),
            AirModel::Seasonal { model, statistic } => {
                let t6 = model.temperature(doy, statistic);
                let p6 = air::pressure_from_temperature_eq_2_68(t6);
                air::air_at_altitude_from_reference(t6, p6, model.reference_altitude_m, altitude_m)
            }
            AirModel::Fixed { temperature_k, pressure_pa } => (temperature_k, pressure_pa),
        };
        AirState {
            temperature_k: t,
            pressure_pa: p,
            density: air::air_density(p, t),
            relative_humidity: self.config.relative_humidity,
        }
    }

    /// Wind speed (m/s) at altitude and time (s after the epoch).
    pub fn wind_speed_at(&self, altitude_m: f64, t_s: f64) -> f64 {
        let prof = &self.config.wind_profile;
        let at_site = altitude_m == self.config.site.altitude_m;
        let mean = if at_site { self.site_mean_wind } else { prof.mean_speed(altitude_m) };
        let base = match (self.config.wind, &self.weibull) {
            (WindModel::Fixed(u), _) => u,
            (WindModel::Weibull { .. }, Some(w)) => w.speed(t_s) * mean / self.site_mean_wind,
            _ => mean,
        };
        base + self.config.gust.map_or(0.0, |g| g.speed(t_s))
    }

    /// Evaluate at `t_s` seconds after the epoch.
    pub fn evaluate(&self, t_s: f64) -> EnvironmentOutputs {
        self.evaluate_jd(self.epoch_jd + t_s / time::SECONDS_PER_DAY, t_s)
    }

    /// Evaluate at a Unix time (s since 1970-01-01 UTC).
    pub fn evaluate_unix(&self, unix_s: f64) -> EnvironmentOutputs {
        let jd = time::julian_date_from_unix(unix_s);
        self.evaluate_jd(jd, (jd - self.epoch_jd) * time::SECONDS_PER_DAY)
    }

    fn evaluate_jd(&self, jd: f64, t_s: f64) -> EnvironmentOutputs {
        let c = &self.config;
        let slow = self.ephemeris.at(jd);
        let (sun, vector) = match c.sun_algorithm {
            SunAlgorithm::Psa(k) => (sun_position_psa(jd, self.lat, self.lon, &k), None),
            SunAlgorithm::PsaCorrected(k) => (sun_position_psa_corrected(jd, self.lat, self.lon, &k), None),
            SunAlgorithm::Spa { .. } => {
                let (p, v) = spa::spa_topocentric_with_vector(&slow.spa.expect("SPA ephemeris"), jd, &self.observer);
                (p, Some(v))
            }
        };
        let df = slow.distance_factor;
        // Visible part of the solar disc above the (dipped) horizon; its beam is that of the
        // lowest visible ray, so the direct irradiance falls to zero continuously.
        let (dip, z_lim) = self.horizon;
        let (z_eval, visible) = if dip == 0.0 {
            (sun.zenith, if sun.zenith < z_lim { 1.0 } else { 0.0 })
        } else {
            let f = horizon::disc_visible_fraction(z_lim - sun.zenith, horizon::SOLAR_ANGULAR_RADIUS * df.sqrt());
            (sun.zenith.min(z_lim - 1e-7), f)
        };
        let mut irr = self.sky.evaluate(z_eval, df);
        irr.direct_normal *= visible;
        let doy = if jd >= self.year_bounds.0 && jd < self.year_bounds.1 {
            jd - self.year_bounds.0 + 1.0
        } else {
            time::day_of_year_from_julian_date(jd)
        };
        let h = c.site.altitude_m;
        let (a, t_sky, tau) = match self.const_air {
            Some(c) => c,
            None => {
                let a = self.air_at(h, doy);
                (
                    a,
                    infrared::sky_temperature(a.temperature_k, a.relative_humidity),
                    self.ir_transmittance(a.pressure_pa),
                )
            }
        };
        let mut elevation = sun.elevation;
        let mut vector = vector;
        if c.apply_refraction {
            elevation += sun::refraction_saemundsson(elevation, a.pressure_pa, a.temperature_k);
            vector = None;
        }
        let speed = self.wind_speed_at(h, t_s);
        let utc_hours = (jd - 0.5 - (jd - 0.5).floor()) * 24.0;
        let tg = c.ground.temperature(doy, ground::local_solar_hour(utc_hours, self.lon));
        EnvironmentOutputs {
            julian_date: jd,
            sun_azimuth: sun.azimuth,
            sun_elevation: elevation,
            sun_vector: vector.unwrap_or_else(|| sun_vector_global(sun.azimuth, elevation)),
            direct_normal: irr.direct_normal,
            diffuse: irr.diffuse,
            reflected: irr.reflected,
            extraterrestrial: orbit::I_AVE * df,
            air_temperature_k: a.temperature_k,
            air_pressure_pa: a.pressure_pa,
            air_density: a.density,
            relative_humidity: a.relative_humidity,
            wind_speed: speed,
            wind_direction: c.wind_from_direction,
            // = wind::wind_velocity_global(speed, c.wind_from_direction), sin/cos precomputed
            wind_velocity: [-speed * self.wind_from_cos_sin.0, speed * self.wind_from_cos_sin.1, 0.0],
            dynamic_pressure: air::dynamic_pressure(a.density, speed),
            ground_temperature_k: tg,
            q_ir_ground: infrared::ground_ir_flux(tg, c.ground_emissivity, tau),
            sky_temperature_k: t_sky,
            sun_visible_fraction: visible,
            horizon_dip: dip,
        }
    }
}
