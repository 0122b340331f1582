//! Array power of a Sun-tracking cap at 6 km through sunrise and sunset on the midsummer day:
//! with the slant-path atmosphere it changes continuously; with the thesis' eq 2.42 airmass it
//! steps at true elevation 0.

use atmosphere::{AirmassModel, ClearSkyParams, Environment, EnvironmentConfig, UtcDateTime};
use solar::{ArrayConfig, ArrayGeometry, DiffuseModel, T0_K};
use std::f64::consts::FRAC_PI_2;

fn largest_change_per_minute(airmass: AirmassModel, diffuse: DiffuseModel) -> f64 {
    let mut c = EnvironmentConfig::default();
    c.clear_sky = ClearSkyParams { airmass, ..c.clear_sky };
    let env = Environment::new(c, UtcDateTime::new(2026, 6, 21, 0, 0, 0.0));
    let g = ArrayGeometry::new(&ArrayConfig { diffuse_model: diffuse, ..ArrayConfig::cap() }).unwrap();
    let power = |t: f64| {
        let o = env.evaluate(t);
        // Perfect tracking: β_s = 0, β_g = 90° + elevation (the Sun may be below the horizontal).
        g.power(o.direct_normal, o.diffuse, o.reflected, 0.0, FRAC_PI_2 + o.sun_elevation, T0_K).total_w
    };
    let mut worst = 0.0f64;
    for (t0, t1) in [(2.5 * 3600.0, 4.5 * 3600.0), (19.5 * 3600.0, 21.5 * 3600.0)] {
        let mut t = t0;
        while t + 60.0 <= t1 {
            worst = worst.max((power(t + 60.0) - power(t)).abs());
            t += 10.0;
        }
    }
    worst
}

#[test]
fn tracking_cap_power_has_no_step_at_sunrise_or_sunset() {
    let exact = largest_change_per_minute(AirmassModel::SlantPath, DiffuseModel::ViewFactor);
    let thesis = largest_change_per_minute(AirmassModel::Eq242, DiffuseModel::Thesis);
    eprintln!(
        "largest change of array power in one minute: slant path {:.1} kW, eq 2.42 {:.1} kW",
        exact / 1e3,
        thesis / 1e3
    );
    // Eq 2.42: the beam (~330 W/m²) switches off at once, ~130 kW on the 2500 m² projected cap.
    assert!(thesis > 100e3, "{thesis}");
    // Slant path: no more than the ordinary morning rise of the power (≈ 31 W/m² of DNI per minute).
    assert!(exact < 15e3, "{exact}");
}
