//! Mesh convergence of the 24 h midsummer day (5.6): the day's figures at each element count,
//! the observed order of convergence from the three finest meshes (element size h ∝ n^-1/2),
//! the Richardson-extrapolated value and each mesh's error against it.
//! `cargo run --release -p thermal-physics --example mesh_study -- [n1 n2 …]`
//! (default 300 600 1200 2400 4800 9600 19200; the counts should double)
#[path = "day.rs"]
mod day;

/// The day's figures: gas temperature min and max (K), super-pressure min and max (Pa), hottest
/// cell (K), net buoyancy min and max (N), converted electrical energy (kWh).
const NAMES: [&str; 8] = [
    "gas_temperature_min_K",
    "gas_temperature_max_K",
    "superpressure_min_Pa",
    "superpressure_max_Pa",
    "hottest_cell_K",
    "net_buoyancy_min_N",
    "net_buoyancy_max_N",
    "electrical_energy_kWh",
];

fn figures(d: &day::Day) -> [f64; 8] {
    let mut f = [f64::MAX, f64::MIN, f64::MAX, f64::MIN, f64::MIN, f64::MAX, f64::MIN, 0.0];
    for (k, r) in d.rows.iter().enumerate() {
        f[0] = f[0].min(r.o.t_gas);
        f[1] = f[1].max(r.o.t_gas);
        f[2] = f[2].min(r.o.superpressure);
        f[3] = f[3].max(r.o.superpressure);
        f[4] = f[4].max(r.o.cell_max);
        f[5] = f[5].min(r.o.net_buoyancy);
        f[6] = f[6].max(r.o.net_buoyancy);
        // trapezoidal rule over the 60 s samples
        if k > 0 {
            f[7] += 0.5 * (r.o.power + d.rows[k - 1].o.power) * (r.t - d.rows[k - 1].t) / 3.6e6;
        }
    }
    f
}

fn main() {
    let ns: Vec<usize> = std::env::args().skip(1).map(|s| s.parse().expect("an element count")).collect();
    let ns = if ns.is_empty() { vec![300, 600, 1200, 2400, 4800, 9600, 19200] } else { ns };
    let mut rows = Vec::new();
    println!("target,elements,cpu_s,{}", NAMES.join(","));
    for &n in &ns {
        let d = day::run(n, 30.0, 11_386.5, 1430.0, None, true);
        let f = figures(&d);
        let v: Vec<String> = f.iter().map(|x| format!("{x:.6}")).collect();
        println!("{n},{},{:.2},{}", d.elements, d.t_build + d.t_run, v.join(","));
        rows.push((d.elements, f));
    }
    if rows.len() < 3 {
        return;
    }
    // Richardson from the three finest meshes; h ∝ 1/√(elements), so the ratio of successive
    // element sizes is √(n_fine/n_coarse)
    let k = rows.len();
    let (n1, f1) = rows[k - 1];
    let (n2, f2) = rows[k - 2];
    let (n3, f3) = rows[k - 3];
    let r12 = (n1 as f64 / n2 as f64).sqrt();
    let r23 = (n2 as f64 / n3 as f64).sqrt();
    println!();
    println!(
        "figure,observed_order,extrapolated,{}",
        rows.iter().map(|r| format!("error_{}", r.0)).collect::<Vec<_>>().join(",")
    );
    for (i, name) in NAMES.iter().enumerate() {
        let (d12, d23) = (f1[i] - f2[i], f2[i] - f3[i]);
        // the order from the two differences (equal refinement ratios assumed: r12 ≈ r23)
        let p = if d12 != 0.0 && d23 != 0.0 && d12 / d23 > 0.0 { (d23 / d12).ln() / r12.ln() } else { f64::NAN };
        let _ = r23;
        let ext = if p.is_finite() && p > 0.0 { f1[i] + d12 / (r12.powf(p) - 1.0) } else { f1[i] };
        let errs: Vec<String> = rows.iter().map(|r| format!("{:.4}", r.1[i] - ext)).collect();
        println!("{name},{p:.2},{ext:.4},{}", errs.join(","));
    }
}
