//! Build cost: mesh + view factors + radiosity operators (`Model::new`) and the initial
//! equilibrium, timed separately, per element count.
//! `cargo run --release -p thermal-physics --example build -- [n1 n2 …]` (default 300 1200)
use thermal_physics::*;

fn main() {
    let ns: Vec<usize> = std::env::args().skip(1).map(|s| s.parse().unwrap()).collect();
    let ns = if ns.is_empty() { vec![300, 1200] } else { ns };
    let inp = Inputs::default();
    println!("target,elements,model_new_s,equilibrium_s,factorisations");
    for n in ns {
        let cfg = Config { n_elements: n, helium_mass: 11_386.5, ..Config::default() };
        let t0 = std::time::Instant::now();
        let m = Model::new(&cfg, 0.1 * 4.0 / 3.0 * std::f64::consts::PI * cfg.radius.powi(3));
        let t1 = t0.elapsed().as_secs_f64();
        let mut ws = Workspace::default();
        let t0 = std::time::Instant::now();
        m.equilibrium(&mut ws, &inp, None).unwrap();
        let t2 = t0.elapsed().as_secs_f64();
        println!("{n},{},{t1:.3},{t2:.3},{}", m.ne, ws.factorizations);
        for e in &m.encl {
            let k = e.n();
            let big = e.r.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let mut asym = 0.0f64;
            for i in 0..k {
                for j in 0..k {
                    asym = asym.max((e.r[i * k + j] - e.r[j * k + i]).abs());
                }
            }
            println!("  enclosure of {k}: max |R - R^T| {asym:.3e} of max |R| {big:.3e}");
        }
    }
}

#[allow(dead_code)]
fn symmetry() {}
