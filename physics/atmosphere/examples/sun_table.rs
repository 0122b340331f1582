//! Prints hourly Sun positions as CSV for tools/compare_spa.py:
//! `cargo run --release -p atmosphere --example sun_table -- YEAR LAT LON [2001|2020|psac|spa|spa-interp] [ALT_M] [DELTA_T]`
//! (`2001`/`2020`: PSA with those coefficients; `psac`: corrected PSA (2020 coefficients);
//! `spa`: full NREL SPA at every sample; `spa-interp`: through `Environment`, as the FMU does).
use atmosphere::{
    sun_position_psa, sun_position_psa_corrected, sun_position_spa, Environment, EnvironmentConfig, Site, SpaObserver,
    SunAlgorithm, UtcDateTime, PSA_2001, PSA_2020,
};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let year: i32 = a.get(1).map_or(2026, |s| s.parse().unwrap());
    let lat: f64 = a.get(2).map_or(50.93, |s| s.parse().unwrap());
    let lon: f64 = a.get(3).map_or(-1.40, |s| s.parse().unwrap());
    let alg = a.get(4).map_or("2020", String::as_str).to_string();
    let alt: f64 = a.get(5).map_or(0.0, |s| s.parse().unwrap());
    let delta_t: f64 = a.get(6).map_or(atmosphere::spa::DEFAULT_DELTA_T_S, |s| s.parse().unwrap());
    let epoch = UtcDateTime::new(year, 1, 1, 0, 0, 0.0);
    let jd0 = epoch.julian_date();
    let jd1 = UtcDateTime::new(year + 1, 1, 1, 0, 0, 0.0).julian_date();
    let obs = SpaObserver::new(lat.to_radians(), lon.to_radians(), alt);
    let env = Environment::new(
        EnvironmentConfig {
            site: Site { latitude_deg: lat, longitude_deg: lon, altitude_m: alt },
            sun_algorithm: SunAlgorithm::Spa { delta_t_s: delta_t },
            ..EnvironmentConfig::default()
        },
        epoch,
    );
    println!("unix_s,zenith_deg,azimuth_deg");
    let mut k = 0;
    loop {
        let jd = jd0 + k as f64 / 24.0;
        if jd >= jd1 {
            break;
        }
        let (z, az) = match alg.as_str() {
            "2001" => {
                let p = sun_position_psa(jd, lat.to_radians(), lon.to_radians(), &PSA_2001);
                (p.zenith, p.azimuth)
            }
            "psac" => {
                let p = sun_position_psa_corrected(jd, lat.to_radians(), lon.to_radians(), &PSA_2020);
                (p.zenith, p.azimuth)
            }
            "spa" => {
                let p = sun_position_spa(jd, &obs, delta_t);
                (p.zenith, p.azimuth)
            }
            "spa-interp" => {
                let o = env.evaluate(k as f64 * 3600.0);
                (std::f64::consts::FRAC_PI_2 - o.sun_elevation, o.sun_azimuth)
            }
            _ => {
                let p = sun_position_psa(jd, lat.to_radians(), lon.to_radians(), &PSA_2020);
                (p.zenith, p.azimuth)
            }
        };
        println!("{},{:.9},{:.9}", (jd - 2_440_587.5) * 86_400.0, z.to_degrees(), az.to_degrees());
        k += 1;
    }
}
