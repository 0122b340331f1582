//! Mesh convergence of the 24 h midsummer day (5.6): the day's figures at each element count,
//! the observed order of convergence from the three finest meshes (element size h ∝ n^-1/2),
//! the Richardson-extrapolated value and each mesh's error against it.
//! `cargo run --release -p thermal-physics --example mesh_study -- [n1 n2 …]`
//! (default 300 600 1200 2400 4800 9600 19200; the counts should double);
//! `… --example mesh_study -- equilibrium [n1 n2 …]`: the same for the equilibrium studies of
//! `examples/studies.rs` (the 5.4 hot case at 13 368 kg, the helium mass whose equilibrium
//! reaches the allowable super-pressure of eq 5.66, the eight Table 5.5 cases' net buoyancy);
//! `… -- --from study.csv` / `… -- equilibrium --from study.csv`: the analysis of a saved run.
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

/// The equilibrium studies' figures (see [`equilibrium_figures`]).
const EQUILIBRIUM_NAMES: [&str; 8] = [
    "hot_gas_temperature_K",
    "hot_superpressure_Pa",
    "hot_hottest_cell_K",
    "allowable_helium_mass_kg",
    "table55_net_buoyancy_min_kN",
    "table55_net_buoyancy_max_kN",
    "table55_run1_gas_temperature_K",
    "table55_run5_gas_temperature_K",
];

/// Inputs of a steady case of §5.4–5.5 (as `examples/studies.rs`): air temperature, pressure,
/// wind, relative humidity, ground temperature, Sun up (the midsummer-noon irradiances) or not,
/// Sun elevation.
fn steady_inputs(
    t_air: f64,
    p_air: f64,
    wind: f64,
    rh: f64,
    tg: f64,
    sun: bool,
    elev_deg: f64,
) -> thermal_physics::Inputs {
    let e = elev_deg.to_radians();
    thermal_physics::Inputs {
        direct: if sun { 1163.25 } else { 0.0 },
        diffuse: if sun { 26.34 } else { 0.0 },
        reflected: if sun { 17.42 } else { 0.0 },
        sun: [0.0, 0.0, 1.0],
        ground: [-e.cos(), 0.0, -e.sin()],
        t_air,
        p_air,
        rh,
        wind,
        t_ground: tg,
        valve: thermal_physics::ValveState::Regulating,
    }
}

/// The equilibrium studies at `n` target elements: the 5.4 hot case (13 368 kg) — gas
/// temperature, super-pressure, hottest cell; the helium mass whose hot equilibrium reaches the
/// allowable super-pressure (eq 5.66; fixed point m = (p + Δp_allow) V / (R_He T_gas(m)) to
/// 0.01 Pa); the Table 5.5 cases at that mass — smallest and largest net buoyancy, the gas
/// temperature of run 1 (Sun, cold air, no wind) and run 5 (night). Returns the element count too.
fn equilibrium_figures(n: usize) -> (usize, [f64; 8]) {
    use thermal_physics::props::{allowable_super_pressure, R_HE};
    use thermal_physics::{build_at_equilibrium, Config};
    let elev = 62.5;
    let hot = steady_inputs(267.5, 46776.0, 0.0, 1.0, 309.82, true, elev);
    let cfg = Config { n_elements: n, helium_mass: 13_368.0, ..Config::default() };
    let (m, s, _) = build_at_equilibrium(&cfg, &hot).expect("the 5.4 equilibrium");
    let o = m.outputs(&hot, &s);
    let dp_allow = allowable_super_pressure(15.88e3 / 0.05, 4.0, 32.5);
    let mut mhe = (hot.p_air + dp_allow) * m.volume / (R_HE * o.t_gas);
    for _ in 0..20 {
        let (m2, s2, _) = build_at_equilibrium(&Config { helium_mass: mhe, ..cfg.clone() }, &hot).expect("5.4 root");
        let t = m2.outputs(&hot, &s2);
        if (t.superpressure - dp_allow).abs() < 0.01 {
            break;
        }
        mhe = (hot.p_air + dp_allow) * m.volume / (R_HE * t.t_gas);
    }
    let runs = [
        (255.34, 44726.0, 0.0, 1.0, 309.82, true),
        (255.34, 44726.0, 57.0, 1.0, 309.82, true),
        (237.93, 48403.0, 0.0, 1.0, 309.82, true),
        (237.93, 48403.0, 57.0, 1.0, 309.82, true),
        (255.34, 44726.0, 0.0, 0.0, 272.59, false),
        (255.34, 44726.0, 57.0, 0.0, 272.59, false),
        (237.93, 48403.0, 0.0, 0.0, 272.59, false),
        (237.93, 48403.0, 57.0, 0.0, 272.59, false),
    ];
    let (mut lo, mut hi, mut tg) = (f64::MAX, f64::MIN, [0.0; 8]);
    for (k, r) in runs.iter().enumerate() {
        let inp = steady_inputs(r.0, r.1, r.2, r.3, r.4, r.5, elev);
        let (m5, s5, _) = build_at_equilibrium(&Config { helium_mass: mhe, ..cfg.clone() }, &inp).expect("Table 5.5");
        let o5 = m5.outputs(&inp, &s5);
        lo = lo.min(o5.net_buoyancy / 1e3);
        hi = hi.max(o5.net_buoyancy / 1e3);
        tg[k] = o5.t_gas;
    }
    (m.ne, [o.t_gas, o.superpressure, o.cell_max, mhe, lo, hi, tg[0], tg[4]])
}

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

/// The observed order p of f(h) = f∞ + C h^p through three meshes of sizes h1 < h2 < h3 (any
/// ratios): the root of (f2 − f3)/(f1 − f2) = (h2^p − h3^p)/(h1^p − h2^p), by bisection on
/// 0.05 … 8; None when the differences do not shrink (not in the asymptotic range).
fn observed_order(h: [f64; 3], f: [f64; 3]) -> Option<f64> {
    let (d12, d23) = (f[0] - f[1], f[1] - f[2]);
    if d12 == 0.0 || d23 / d12 <= 0.0 {
        return None;
    }
    let target = d23 / d12;
    let g = |p: f64| (h[1].powf(p) - h[2].powf(p)) / (h[0].powf(p) - h[1].powf(p)) - target;
    let (mut lo, mut hi) = (0.05, 8.0);
    if g(lo) * g(hi) > 0.0 {
        return None;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if g(lo) * g(mid) <= 0.0 {
            hi = mid
        } else {
            lo = mid
        }
    }
    Some(0.5 * (lo + hi))
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let equilibrium = args.first().map(String::as_str) == Some("equilibrium");
    if equilibrium {
        args.remove(0);
    }
    let names = if equilibrium { EQUILIBRIUM_NAMES } else { NAMES };
    // `--from study.csv`: the analysis of a saved run's first table
    let mut rows: Vec<(usize, [f64; 8])> = Vec::new();
    if args.first().map(String::as_str) == Some("--from") {
        let text = std::fs::read_to_string(args.get(1).expect("a CSV file")).expect("the CSV file");
        for line in text.lines().skip(1).take_while(|l| !l.trim().is_empty()) {
            let v: Vec<f64> = line.split(',').map(|x| x.parse().expect("a number")).collect();
            let mut f = [0.0; 8];
            f.copy_from_slice(&v[3..11]);
            rows.push((v[1] as usize, f));
        }
    } else {
        let ns: Vec<usize> = args.iter().map(|s| s.parse().expect("an element count")).collect();
        let ns = if ns.is_empty() { vec![300, 600, 1200, 2400, 4800, 9600, 19200] } else { ns };
        println!("target,elements,cpu_s,{}", names.join(","));
        for &n in &ns {
            let t0 = thermal_physics::work::thread_cpu_seconds();
            let (elements, f) = if equilibrium {
                equilibrium_figures(n)
            } else {
                let d = day::run(n, 30.0, 11_386.5, 1430.0, None, true);
                (d.elements, figures(&d))
            };
            let cpu = thermal_physics::work::thread_cpu_seconds() - t0;
            let v: Vec<String> = f.iter().map(|x| format!("{x:.6}")).collect();
            println!("{n},{elements},{cpu:.2},{}", v.join(","));
            rows.push((elements, f));
        }
    }
    if rows.len() < 3 {
        return;
    }
    // generalised Richardson from the three finest meshes, element size h ∝ 1/√(elements);
    // outside the asymptotic range the finest mesh is the estimate
    let k = rows.len();
    let h = |i: usize| 1.0 / (rows[i].0 as f64).sqrt();
    println!();
    println!(
        "figure,observed_order,extrapolated,{}",
        rows.iter().map(|r| format!("error_{}", r.0)).collect::<Vec<_>>().join(",")
    );
    for (i, name) in names.iter().enumerate() {
        let f = [rows[k - 1].1[i], rows[k - 2].1[i], rows[k - 3].1[i]];
        let hs = [h(k - 1), h(k - 2), h(k - 3)];
        let p = observed_order(hs, f);
        let ext = match p {
            Some(p) => f[0] + (f[0] - f[1]) * hs[0].powf(p) / (hs[1].powf(p) - hs[0].powf(p)),
            None => f[0],
        };
        let errs: Vec<String> = rows.iter().map(|r| format!("{:.4}", r.1[i] - ext)).collect();
        let ps = p.map_or("n/a".to_string(), |p| format!("{p:.2}"));
        println!("{name},{ps},{ext:.4},{}", errs.join(","));
    }
}
