//! Quick release-mode measurement: `cargo run --release -p atmosphere --example bench`.
//! Prints setup cost, per-step cost of `Environment::evaluate` and of the
//! cached irradiance alone, the cached-vs-full error, and the midsummer
//! 6 km noon irradiances.
use atmosphere::{orbit, CachedClearSky, ClearSkyModel, ClearSkyParams, Environment, EnvironmentConfig, UtcDateTime};
use std::time::Instant;

fn main() {
    let t0 = Instant::now();
    let model = ClearSkyModel::new(ClearSkyParams::default(), 6000.0);
    let t_model = t0.elapsed();
    let t1 = Instant::now();
    let n_full = 200;
    let mut acc = 0.0;
    for k in 0..n_full {
        acc += model.evaluate((k as f64 * 0.4).to_radians(), 1.0).direct_normal;
    }
    let t_full = t1.elapsed() / n_full;
    let t2 = Instant::now();
    let cache = CachedClearSky::new(&model, CachedClearSky::DEFAULT_STEP_DEG);
    let t_cache = t2.elapsed();
    println!("model setup {t_model:?}, full evaluation {t_full:?}, cache build {t_cache:?} ({acc:.0})");

    // error of the cache
    let mut worst = [0.0f64; 3];
    let mut worst_abs = [0.0f64; 3];
    let zen0 = model.evaluate(0.0, 1.0);
    for k in 0..8900 {
        let z = (k as f64 * 0.01 + 0.0037).to_radians();
        let f = model.evaluate(z, 1.0);
        let c = cache.evaluate(z, 1.0);
        let e = [(c.direct_normal - f.direct_normal), (c.diffuse - f.diffuse), (c.reflected - f.reflected)];
        let v = [f.direct_normal, f.diffuse, f.reflected];
        let v0 = [zen0.direct_normal, zen0.diffuse, zen0.reflected];
        for i in 0..3 {
            worst[i] = worst[i].max((e[i] / v[i]).abs());
            worst_abs[i] = worst_abs[i].max((e[i] / v0[i]).abs());
        }
    }
    println!(
        "cache max rel err (Z ≤ 89°) D/S/R = {:.2e} {:.2e} {:.2e}; max err / zenith value = {:.2e} {:.2e} {:.2e}",
        worst[0], worst[1], worst[2], worst_abs[0], worst_abs[1], worst_abs[2]
    );

    let t3 = Instant::now();
    let env = Environment::new(EnvironmentConfig::default(), UtcDateTime::new(2026, 6, 21, 0, 0, 0.0));
    let t_env = t3.elapsed();
    let n = 864_000;
    let t4 = Instant::now();
    let mut s = 0.0;
    for k in 0..n {
        let o = env.evaluate(k as f64 * 0.1);
        s += o.direct_normal + o.sun_vector[2] + o.q_ir_ground;
    }
    let t_run = t4.elapsed();
    let t5 = Instant::now();
    let mut s2 = 0.0;
    for k in 0..n {
        s2 += cache.evaluate((k as f64 * 1e-4).rem_euclid(1.6), 1.0).diffuse;
    }
    let t_c = t5.elapsed();
    println!("Environment::new {t_env:?}; 24 h at 0.1 s: {t_run:?} total = {:.0} ns/step; cached irradiance alone {:.1} ns/eval ({s:.0} {s2:.0})",
        t_run.as_nanos() as f64 / n as f64, t_c.as_nanos() as f64 / n as f64);

    let t6 = Instant::now();
    let mut s3 = 0.0;
    let jd0 = UtcDateTime::new(2026, 6, 21, 0, 0, 0.0).julian_date();
    for k in 0..n {
        s3 += atmosphere::sun_position_psa(jd0 + k as f64 * 0.1 / 86400.0, 0.9, -0.02, &atmosphere::PSA_2020).zenith;
    }
    let t7 = Instant::now();
    for k in 0..n {
        s3 += atmosphere::time::day_of_year_from_julian_date(jd0 + k as f64 * 0.1 / 86400.0);
    }
    println!(
        "PSA alone {:.0} ns/eval, day-of-year {:.0} ns ({s3:.0})",
        (t7 - t6).as_nanos() as f64 / n as f64,
        t7.elapsed().as_nanos() as f64 / n as f64
    );
    // NREL SPA: full evaluation vs interpolated geocentric part + exact topocentric part
    let obs = atmosphere::SpaObserver::new(0.9, -0.02, 6000.0);
    let n_spa = 20_000;
    let t8 = Instant::now();
    let mut s4 = 0.0;
    for k in 0..n_spa {
        s4 += atmosphere::sun_position_spa(jd0 + k as f64 * 0.1 / 86400.0, &obs, 69.2).zenith;
    }
    let t_spa = t8.elapsed().as_nanos() as f64 / n_spa as f64;
    let eph = atmosphere::ephemeris::Ephemeris::new(Some(69.2));
    let t9 = Instant::now();
    for k in 0..n {
        let jd = jd0 + k as f64 * 0.1 / 86400.0;
        s4 += atmosphere::spa::spa_topocentric(&eph.at(jd).spa.unwrap(), jd, &obs).zenith;
    }
    println!(
        "SPA full {t_spa:.0} ns/eval; interpolated geocentric + topocentric {:.0} ns/eval ({s4:.0})",
        t9.elapsed().as_nanos() as f64 / n as f64
    );
    // midsummer noon at 6 km
    let site = atmosphere::Site::default();
    let jd0 = UtcDateTime::new(2026, 6, 21, 0, 0, 0.0).julian_date();
    let (mut best, mut jdb) = (f64::MIN, 0.0);
    for m in 0..1440 * 6 {
        let jd = jd0 + m as f64 / (1440.0 * 6.0);
        let p = atmosphere::sun_position_psa(
            jd,
            site.latitude_deg.to_radians(),
            site.longitude_deg.to_radians(),
            &atmosphere::PSA_2020,
        );
        if p.elevation > best {
            best = p.elevation;
            jdb = jd;
        }
    }
    let p = atmosphere::sun_position_psa(
        jdb,
        site.latitude_deg.to_radians(),
        site.longitude_deg.to_radians(),
        &atmosphere::PSA_2020,
    );
    let df = orbit::distance_factor(orbit::mean_anomaly_eq_2_38(jdb - 2451545.0), orbit::ECCENTRICITY);
    let r = model.evaluate(p.zenith, df);
    println!(
        "21 Jun 2026 solar noon (elev {:.3}°): I_D {:.2} I_S {:.2} I_R {:.2} ETR band {:.2} I0 {:.2}",
        p.elevation.to_degrees(),
        r.direct_normal,
        r.diffuse,
        r.reflected,
        r.extraterrestrial_band,
        orbit::I_AVE * df
    );
    for h in [0.0, 2000.0, 4000.0, 6000.0, 8000.0, 12000.0, 20000.0] {
        let m = ClearSkyModel::new(ClearSkyParams::default(), h);
        let r = m.evaluate(p.zenith, df);
        println!("  h {h:>6} m: I_D {:.2} I_S {:.2} I_R {:.2}", r.direct_normal, r.diffuse, r.reflected);
    }
}
