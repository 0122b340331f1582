//! Release-mode timing of one `ArrayGeometry::power` evaluation.
//! `cargo run -p solar --release --example timing`

use solar::{ArrayConfig, ArrayGeometry, CapMethod, T0_K};
use std::hint::black_box;
use std::time::Instant;

fn time(name: &str, cfg: ArrayConfig) {
    let g = ArrayGeometry::new(&cfg).unwrap();
    let n = 200_000;
    let mut acc = 0.0;
    let t = Instant::now();
    for k in 0..n {
        // Sweep β_s over [0, π] so every lighting case and shadow branch is hit.
        let b = std::f64::consts::PI * (k % 1000) as f64 / 999.0;
        let p = g.power(
            black_box(1000.0),
            black_box(80.0),
            black_box(30.0),
            black_box(b),
            black_box(std::f64::consts::PI - b),
            T0_K,
        );
        acc += p.total_w;
    }
    let dt = t.elapsed().as_secs_f64() / n as f64;
    black_box(acc);
    // Only the pointing-error range 0–90° (all steps lit and shadowing).
    let t = Instant::now();
    for k in 0..n {
        let b = std::f64::consts::FRAC_PI_2 * (k % 1000) as f64 / 1000.0;
        acc += g.power(black_box(1000.0), 80.0, 30.0, black_box(b), 2.0, T0_K).total_w;
    }
    let dt90 = t.elapsed().as_secs_f64() / n as f64;
    black_box(acc);
    println!("{name:40} {:8.3} µs/eval (β 0–180°)  {:8.3} µs/eval (β 0–90°)", dt * 1e6, dt90 * 1e6);
}

fn main() {
    time("cap (closed form)", ArrayConfig::cap());
    time("aglietti (closed form cap)", ArrayConfig::aglietti());
    time("redi (closed form cap)", ArrayConfig::redi());
    let q = CapMethod::AppendixQuadrature { rel_tol: 1e-10 };
    time("cap (Appendix A + adaptive GK)", ArrayConfig { cap_method: q, ..ArrayConfig::cap() });
    time("redi (Appendix A + adaptive GK)", ArrayConfig { cap_method: q, ..ArrayConfig::redi() });
}
