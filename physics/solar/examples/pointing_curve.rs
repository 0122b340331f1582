//! Direct-beam power against pointing error, 0–90°, for the three §3.4
//! configurations and the cosine law (the data behind thesis Fig 3.7), as CSV.
//!
//! `cargo run -p solar --example pointing_curve [step_deg] [irradiance_W_m2]`
//! (defaults 1° and 1000 W/m², cells at T0 = 298.15 K). Percent columns are
//! relative to the (common) zero-error power `I η π r² sin²a`.

use solar::{ArrayConfig, ArrayGeometry, T0_K};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let step: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let irr: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1000.0);
    let cfgs = [ArrayConfig::cap(), ArrayConfig::aglietti(), ArrayConfig::redi()];
    let geos: Vec<ArrayGeometry> = cfgs.iter().map(|c| ArrayGeometry::new(c).expect("valid config")).collect();
    let p0 = geos[0].power(irr, 0.0, 0.0, 0.0, 0.0, T0_K).direct_w;
    println!("beta_deg,cap_w,aglietti_w,redi_w,cosine_w,cap_pct,aglietti_pct,redi_pct,cosine_pct");
    let n = (90.0 / step).round() as usize;
    for k in 0..=n {
        let deg = (k as f64 * step).min(90.0);
        let b = deg.to_radians();
        let p: Vec<f64> = geos.iter().map(|g| g.power(irr, 0.0, 0.0, b, 0.0, T0_K).direct_w).collect();
        let cosine = p0 * b.cos().max(0.0);
        println!(
            "{deg},{:.3},{:.3},{:.3},{:.3},{:.6},{:.6},{:.6},{:.6}",
            p[0],
            p[1],
            p[2],
            cosine,
            100.0 * p[0] / p0,
            100.0 * p[1] / p0,
            100.0 * p[2] / p0,
            100.0 * cosine / p0
        );
    }
}
