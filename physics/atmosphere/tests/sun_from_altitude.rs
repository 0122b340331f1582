//! The Sun seen from 6 km through sunrise and sunset on the midsummer day: continuity of the
//! irradiances and rise/set times against the horizon-dip formula.

use atmosphere::horizon::{horizon_dip, SOLAR_ANGULAR_RADIUS};
use atmosphere::{AirmassModel, ClearSkyParams, Environment, EnvironmentConfig, UtcDateTime};

fn env(airmass: AirmassModel) -> Environment {
    env_r(airmass, false)
}

fn env_r(airmass: AirmassModel, refraction: bool) -> Environment {
    let mut c = EnvironmentConfig::default();
    c.clear_sky = ClearSkyParams { airmass, refraction, ..c.clear_sky };
    Environment::new(c, UtcDateTime::new(2026, 6, 21, 0, 0, 0.0))
}

/// Largest change per minute of (I_D, I_S, I_R) over [t0, t1] sampled every 10 s.
fn max_rates(e: &Environment, t0: f64, t1: f64) -> [f64; 3] {
    let mut worst = [0.0f64; 3];
    let step = 10.0;
    let n = ((t1 - t0) / step) as usize;
    let v = |t: f64| {
        let o = e.evaluate(t);
        [o.direct_normal, o.diffuse, o.reflected]
    };
    for k in 0..n.saturating_sub(6) {
        let (a, b) = (v(t0 + k as f64 * step), v(t0 + k as f64 * step + 60.0));
        for i in 0..3 {
            worst[i] = worst[i].max((b[i] - a[i]).abs());
        }
    }
    worst
}

/// First instant in [lo, hi] (s) at which `f` changes from its value at `lo`, by bisection.
fn crossing(lo: f64, hi: f64, f: impl Fn(f64) -> bool) -> f64 {
    let (mut a, mut b) = (lo, hi);
    let fa = f(a);
    assert_ne!(fa, f(b), "no crossing in [{lo}, {hi}]");
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        if f(m) == fa {
            a = m
        } else {
            b = m
        }
    }
    0.5 * (a + b)
}

#[test]
fn direct_diffuse_and_reflected_fall_to_zero_continuously_at_sunset_and_sunrise() {
    let e = env(AirmassModel::SlantPath);
    let thesis = env(AirmassModel::Eq242);
    let refracted = env_r(AirmassModel::SlantPath, true);
    // Sunrise ≈ 03:43 UTC, sunset ≈ 20:20 UTC at sea level; windows of 1 h around each.
    for (t0, t1) in [(2.5 * 3600.0, 4.5 * 3600.0), (19.5 * 3600.0, 21.5 * 3600.0)] {
        let r = max_rates(&e, t0, t1);
        let rt = max_rates(&thesis, t0, t1);
        eprintln!("max change per minute (W/m²): slant path {r:?}, eq 2.42 {rt:?}");
        // The thesis' model steps by ~250–350 W/m² at true elevation 0; from 6 km the beam
        // fades over the last ~2.5° and the disc sets over ~2 min.
        assert!(rt[0] > 200.0, "{rt:?}");
        assert!(r[0] < 40.0, "direct {r:?}");
        assert!(r[1] < 2.0 && r[2] < 5.0, "diffuse/reflected {r:?}");
        let rr = max_rates(&refracted, t0, t1);
        assert!(rr[0] < 40.0 && rr[1] < 2.0 && rr[2] < 5.0, "refracted {rr:?}");
    }
}

#[test]
fn sunrise_and_sunset_from_6km_match_the_dip_formula() {
    let e = env(AirmassModel::SlantPath);
    let lat = EnvironmentConfig::default().site.latitude_deg.to_radians();
    let dip = horizon_dip(6000.0, 0.0);
    let visible = |t: f64| e.evaluate(t).sun_visible_fraction > 0.0;
    let set = crossing(19.0 * 3600.0, 23.0 * 3600.0, visible);
    let rise = crossing(1.0 * 3600.0, 5.0 * 3600.0, visible);
    // At each computed instant the upper limb is on the dipped horizon: true elevation
    // −(dip + R_sun), to within the 1 ms bisection tolerance and the distance-factor scaling.
    for t in [rise, set] {
        let o = e.evaluate(t);
        let r_sun = SOLAR_ANGULAR_RADIUS * (o.extraterrestrial / atmosphere::orbit::I_AVE).sqrt();
        assert!((o.sun_elevation + dip + r_sun).abs() < 1e-6, "{t}: {}", o.sun_elevation.to_degrees());
    }
    // Against the spherical-astronomy formula: the hour angle of elevation ε at declination δ,
    // cos H = (sin ε − sin φ sin δ)/(cos φ cos δ), with the day's δ; the 6 km day is longer
    // than the sea-level one (upper limb at −R_sun, no refraction) by 2ΔH/Ω.
    let dec = 23.436f64.to_radians();
    let h_of = |el: f64| ((el.sin() - lat.sin() * dec.sin()) / (lat.cos() * dec.cos())).acos();
    let day_sea = crossing(1.0 * 3600.0, 5.0 * 3600.0, |t| e.evaluate(t).sun_elevation > -SOLAR_ANGULAR_RADIUS);
    let set_sea = crossing(19.0 * 3600.0, 23.0 * 3600.0, |t| e.evaluate(t).sun_elevation > -SOLAR_ANGULAR_RADIUS);
    let gain = (set - rise) - (set_sea - day_sea);
    // Hour angle advances 360° per (solar) day.
    let expected =
        2.0 * (h_of(-dip - SOLAR_ANGULAR_RADIUS) - h_of(-SOLAR_ANGULAR_RADIUS)) / (std::f64::consts::TAU / 86_400.0);
    eprintln!(
        "6 km: sunrise {:.0} s ({}), sunset {:.0} s ({}), day longer by {:.0} s (formula {:.0} s)",
        rise,
        hms(rise),
        set,
        hms(set),
        gain,
        expected
    );
    assert!((gain - expected).abs() < 30.0, "{gain} vs {expected}");
    assert!(gain > 20.0 * 60.0, "{gain}");
}

fn hms(t: f64) -> String {
    let s = t.round() as i64;
    format!("{:02}:{:02}:{:02} UTC", s / 3600, (s / 60) % 60, s % 60)
}
