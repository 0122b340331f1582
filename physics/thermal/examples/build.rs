//! Build cost per element count: the view factors of both enclosures integrated directly (every
//! envelope element) and with the rotation shortcut (one element per band and sub-triangle, the
//! default), then `Model::new` (mesh, view factors, radiosity operators) and the initial
//! equilibrium. Wall times of one run (the two view-factor builds side by side, so their ratio
//! is meaningful on a loaded machine).
//! `cargo run --release -p thermal-physics --example build -- [n1 n2 …]` (default 300 1200)
use std::f64::consts::PI;
use thermal_physics::mesh::membrane_height;
use thermal_physics::viewfactor::Enclosure;
use thermal_physics::*;

fn main() {
    let ns: Vec<usize> = std::env::args().skip(1).map(|s| s.parse().unwrap()).collect();
    let ns = if ns.is_empty() { vec![300, 1200] } else { ns };
    let inp = Inputs::default();
    println!("target,elements,view_factors_direct_s,view_factors_symmetric_s,speed_up,largest_phi_difference,model_new_s,equilibrium_s,factorisations");
    for n in ns {
        let cfg = Config { n_elements: n, helium_mass: 11_386.5, ..Config::default() };
        let vb = 0.1 * 4.0 / 3.0 * PI * cfg.radius.powi(3);
        let g = Geometry::new(cfg.radius, n, cfg.cap_half_angle, membrane_height(cfg.radius, vb));
        let t = std::time::Instant::now();
        let direct = [true, false].map(|upper| Enclosure::build_with(&g, upper, 0.9, 0.9, true));
        let t_direct = t.elapsed().as_secs_f64();
        let t = std::time::Instant::now();
        let sym = [true, false].map(|upper| Enclosure::build(&g, upper, 0.9, 0.9));
        let t_sym = t.elapsed().as_secs_f64();
        let dphi = direct
            .iter()
            .zip(&sym)
            .flat_map(|(a, b)| a.phi.iter().zip(&b.phi).map(|(x, y)| (x - y).abs()))
            .fold(0.0, f64::max);
        let t0 = std::time::Instant::now();
        let m = Model::new(&cfg, vb);
        let t1 = t0.elapsed().as_secs_f64();
        let mut ws = Workspace::default();
        let t0 = std::time::Instant::now();
        m.equilibrium(&mut ws, &inp, None).unwrap();
        let t2 = t0.elapsed().as_secs_f64();
        println!(
            "{n},{},{t_direct:.3},{t_sym:.3},{:.1},{dphi:.2e},{t1:.3},{t2:.3},{}",
            m.ne,
            t_direct / t_sym,
            ws.factorizations
        );
    }
}
