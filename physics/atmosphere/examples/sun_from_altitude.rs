//! Sunrise and sunset seen from an altitude (default 6 km) on a date (default 21 June 2026) at the
//! default site: the instants the Sun's upper limb crosses the dipped horizon, with and without
//! refraction of the slant path (k = 0.13), against the sea-level times (upper limb at the
//! horizontal, no refraction) and the thesis' reading (centre at true elevation 0).
//!
//! `cargo run --release -p atmosphere --example sun_from_altitude -- [altitude_m] [yyyy-mm-dd]`
use atmosphere::horizon::{grazing_apparent_zenith, horizon_dip, refraction_bending};
use atmosphere::{ClearSkyParams, Environment, EnvironmentConfig, UtcDateTime};

fn crossing(lo: f64, hi: f64, f: &dyn Fn(f64) -> bool) -> f64 {
    let (mut a, mut b) = (lo, hi);
    let fa = f(a);
    for _ in 0..50 {
        let m = 0.5 * (a + b);
        if f(m) == fa {
            a = m
        } else {
            b = m
        }
    }
    0.5 * (a + b)
}

fn hms(t: f64) -> String {
    let s = t.round() as i64;
    format!("{:02}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let h: f64 = args.first().map(|s| s.parse().expect("altitude in m")).unwrap_or(6000.0);
    let (y, mo, d) = match args.get(1) {
        Some(s) => {
            let p: Vec<i32> = s.split('-').map(|x| x.parse().expect("yyyy-mm-dd")).collect();
            (p[0], p[1] as u32, p[2] as u32)
        }
        None => (2026, 6, 21),
    };
    let mk = |refraction: bool| {
        let mut c = EnvironmentConfig::default();
        c.site.altitude_m = h;
        c.clear_sky = ClearSkyParams { refraction, ..c.clear_sky };
        Environment::new(c, UtcDateTime::new(y, mo, d, 0, 0, 0.0))
    };
    println!("| case | sunrise UTC | sunset UTC | day length |");
    println!("|---|---|---|---|");
    for (name, k) in
        [("upper limb on the geometric horizon from altitude", false), ("same, refracted slant path", true)]
    {
        let e = mk(k);
        let vis = |t: f64| e.evaluate(t).sun_visible_fraction > 0.0;
        let (r, s) = (crossing(0.0, 43_200.0, &vis), crossing(43_200.0, 86_399.0, &vis));
        println!("| {name} | {} | {} | {} |", hms(r), hms(s), hms(s - r));
    }
    let e = mk(false);
    let rs = atmosphere::horizon::SOLAR_ANGULAR_RADIUS;
    for (name, el) in [("sea level: upper limb at the horizontal", -rs), ("thesis: centre at true elevation 0", 0.0)] {
        let up = |t: f64| e.evaluate(t).sun_elevation > el;
        let (r, s) = (crossing(0.0, 43_200.0, &up), crossing(43_200.0, 86_399.0, &up));
        println!("| {name} | {} | {} | {} |", hms(r), hms(s), hms(s - r));
    }
    println!();
    println!(
        "Horizon dip at {h} m: {:.3}° geometric; refraction of the grazing ray {:.3}°; the direct beam is scaled by the visible fraction of the solar disc.",
        horizon_dip(h, 0.0).to_degrees(),
        refraction_bending(h, grazing_apparent_zenith(h)).unwrap_or(0.0).to_degrees()
    );
}
