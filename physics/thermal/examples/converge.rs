//! Convergence of the 24 h midsummer day (5.6): halving the element size (n → 2n target
//! elements) and halving the internal step (30 → 15 s); reports the largest differences over the
//! day of the gas temperature (K) and the super-pressure (% of its range and Pa) and of the cell
//! maximum. Also the valve case (13 000 kg) whose ballonet empties and refills.
//! `cargo run --release -p thermal-physics --example converge -- [n] [helium_mass]` (default 1000)
#[path = "day.rs"]
mod day;

fn diff(a: &day::Day, b: &day::Day) -> (f64, f64, f64, f64) {
    let (mut dt, mut dp, mut dpr, mut dc) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (x, y) in a.rows.iter().zip(&b.rows) {
        dt = dt.max((x.o.t_gas - y.o.t_gas).abs());
        let d = (x.o.superpressure - y.o.superpressure).abs();
        dp = dp.max(d);
        dpr = dpr.max(d / y.o.superpressure.abs().max(1.0));
        dc = dc.max((x.o.cell_max - y.o.cell_max).abs());
    }
    (dt, dp, 100.0 * dpr, dc)
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let n: usize = a.get(1).map(|s| s.parse().unwrap()).unwrap_or(1000);
    let mhe: f64 = a.get(2).map(|s| s.parse().unwrap()).unwrap_or(11_386.5);
    let base = day::run(n, 30.0, mhe, 1430.0, None, true);
    let fine = day::run(2 * n, 30.0, mhe, 1430.0, None, true);
    let half = day::run(n, 15.0, mhe, 1430.0, None, true);
    let (t1, p1, r1, c1) = diff(&base, &fine);
    let (t2, p2, r2, c2) = diff(&base, &half);
    println!("m_He {mhe} kg, 24 h, 60 s samples; base {} elements / 30 s", base.elements);
    println!("elements {} -> {}: max |dT_gas| {t1:.4} K, max |d super-pressure| {p1:.2} Pa ({r1:.3} %), max |d cell max| {c1:.3} K", base.elements, fine.elements);
    println!("internal step 30 -> 15 s: max |dT_gas| {t2:.4} K, max |d super-pressure| {p2:.2} Pa ({r2:.3} %), max |d cell max| {c2:.3} K");
    assert!(t1 < 0.5 && t2 < 0.5 && r1 < 1.0 && r2 < 1.0, "not converged");
}
