//! Integration tests of the top-level `Environment` API.
use atmosphere::air::{self, SeasonalAirTemperature, TemperatureStatistic};
use atmosphere::ground::GroundTemperatureModel;
use atmosphere::wind::Gust;
use atmosphere::*;

fn epoch() -> UtcDateTime {
    UtcDateTime::new(2026, 6, 21, 0, 0, 0.0)
}

#[test]
fn default_environment_at_midsummer_noon() {
    let env = Environment::new(EnvironmentConfig::default(), epoch());
    // Solar noon at 1.40 W on 21 June 2026 ≈ 12:07 UTC.
    let o = env.evaluate((12.0 * 60.0 + 7.0) * 60.0);
    assert!((o.sun_elevation.to_degrees() - 62.51).abs() < 0.05, "{}", o.sun_elevation.to_degrees());
    assert!((o.sun_azimuth.to_degrees() - 180.0).abs() < 1.0);
    let n: f64 = o.sun_vector.iter().map(|v| v * v).sum();
    assert!((n - 1.0).abs() < 1e-12);
    assert!(o.sun_vector[0] < 0.0 && (o.sun_vector[2] - o.sun_elevation.sin()).abs() < 1e-12);
    assert!((o.direct_normal / 1163.25 - 1.0).abs() < 0.03);
    // I_0 near aphelion: 1367.1/(1+e)² < I_0 < I_ave.
    assert!(o.extraterrestrial > 1367.1 / (1.0 + 0.01671123f64).powi(2) && o.extraterrestrial < 1367.1);
    // ISA air at 6 km, mean wind 20.1 m/s from the West.
    assert!((o.air_temperature_k - 249.15).abs() < 1e-9);
    assert!((o.air_density - 0.6596).abs() < 2e-4);
    assert!((o.wind_speed - 20.1).abs() < 1e-12);
    assert!((o.dynamic_pressure - 0.5 * o.air_density * 20.1 * 20.1).abs() < 1e-9);
    assert!((o.wind_velocity[1] + 20.1).abs() < 1e-9);
    assert!((o.relative_humidity - 0.4077).abs() < 1e-12);
    assert!(o.sky_temperature_k < o.air_temperature_k && o.sky_temperature_k > 0.8 * o.air_temperature_k);
    // Night: no sunlight, ground IR still there.
    let night = env.evaluate(0.5 * 3600.0);
    assert!(night.sun_elevation < 0.0);
    assert_eq!((night.direct_normal, night.diffuse, night.reflected), (0.0, 0.0, 0.0));
    assert!(night.q_ir_ground > 300.0);
    // Unix-time entry point agrees.
    let u = env.evaluate_unix(epoch().unix_seconds() + 43_620.0);
    let v = env.evaluate(43_620.0);
    assert!((u.sun_elevation - v.sun_elevation).abs() < 1e-9 && (u.direct_normal - v.direct_normal).abs() < 1e-6);
}

#[test]
fn table_5_4_fixed_inputs() {
    let cfg = EnvironmentConfig {
        air: AirModel::Fixed { temperature_k: 267.5, pressure_pa: 46_776.0 },
        relative_humidity: 1.0,
        wind: WindModel::Fixed(0.0),
        ground: GroundTemperatureModel::constant(309.82),
        ..Default::default()
    };
    let o = Environment::new(cfg, epoch()).evaluate(43_620.0);
    assert_eq!(o.wind_speed, 0.0);
    assert_eq!(o.dynamic_pressure, 0.0);
    assert!((o.air_density - 46_776.0 / (287.053 * 267.5)).abs() < 1e-12);
    assert!((o.ground_temperature_k - 309.82).abs() < 1e-12);
    assert!((o.q_ir_ground - 507.8).abs() < 0.5, "{}", o.q_ir_ground);
    assert!((o.sky_temperature_k - 239.42).abs() < 0.05, "{}", o.sky_temperature_k);
}

#[test]
fn seasonal_air_and_variable_wind_options() {
    let cfg = EnvironmentConfig {
        air: AirModel::Seasonal { model: SeasonalAirTemperature::default(), statistic: TemperatureStatistic::Maximum },
        wind: WindModel::Weibull { seed: 7, interval_s: 60.0 },
        gust: Some(Gust { onset_s: 1000.0, duration_s: 120.0, amplitude: 10.5 }),
        apply_refraction: true,
        ..Default::default()
    };
    let env = Environment::new(cfg, UtcDateTime::new(2026, 8, 1, 0, 0, 0.0));
    let o = env.evaluate(43_200.0);
    // 1 August 12:00 is the seasonal peak (day 213.5): T ≈ 267.5 K, p from eq 2.68.
    assert!((o.air_temperature_k - 267.5).abs() < 0.01);
    assert!((o.air_pressure_pa - air::pressure_from_temperature_eq_2_68(o.air_temperature_k)).abs() < 1e-6);
    // Reproducible random wind; gust adds exactly its 1−cos increment.
    let env2 = Environment::new(cfg, UtcDateTime::new(2026, 8, 1, 0, 0, 0.0));
    assert_eq!(env.wind_speed_at(6000.0, 1060.0), env2.wind_speed_at(6000.0, 1060.0));
    let no_gust = Environment::new(EnvironmentConfig { gust: None, ..cfg }, UtcDateTime::new(2026, 8, 1, 0, 0, 0.0));
    assert!((env.wind_speed_at(6000.0, 1060.0) - no_gust.wind_speed_at(6000.0, 1060.0) - 10.5).abs() < 1e-9);
    // Refraction raises the reported elevation by ~0.5'/ at high sun at 6 km.
    let plain =
        Environment::new(EnvironmentConfig { apply_refraction: false, ..cfg }, UtcDateTime::new(2026, 8, 1, 0, 0, 0.0));
    let d = (o.sun_elevation - plain.evaluate(43_200.0).sun_elevation).to_degrees();
    assert!(d > 0.0 && d < 0.01, "{d}");
    // Air along the tether: density decreases with altitude.
    assert!(env.air_at(1000.0, 213.0).density > env.air_at(6000.0, 213.0).density);
}
