//! Sizes, operation counts, estimated costs and operator memory of the structured solver per
//! element count (and of the dense one's operator, as it would be): the inputs of `work.rs`.
//! `cargo run --release -p thermal-physics --example costs -- [n1 n2 …]` (default 300 1200 4800)
use thermal_physics::work::thread_cpu_seconds;
use thermal_physics::{Config, Model};

fn main() {
    let ns: Vec<usize> = std::env::args().skip(1).map(|s| s.parse().expect("an element count")).collect();
    let ns = if ns.is_empty() { vec![300, 1200, 4800] } else { ns };
    println!("target,envelope,membrane,unknowns,meridians,classes_gas,classes_ballonet,residual_ops,gmres_ops,jacobian_ops,build_ops,build_cpu_s,estimated_build_s,estimated_substep_s,operator_bytes,operator_bytes_per_element,dense_operator_bytes");
    for n in ns {
        let cfg = Config { n_elements: n, ..Config::default() };
        let t = thread_cpu_seconds();
        let m = Model::new(&cfg, 0.2 * 4.0 / 3.0 * std::f64::consts::PI * cfg.radius.powi(3));
        let cpu = thread_cpu_seconds() - t;
        let ops = m.operation_counts();
        let cls = |i: usize| m.encl[i].circ.as_ref().map_or(0, |c| c.n_classes);
        let bytes: usize = m.encl.iter().map(|e| e.operator_bytes()).sum();
        // dense: Φ and R in f64 and the f32 upper triangle of R, per enclosure
        let dense: usize = m.encl.iter().map(|e| 16 * e.n() * e.n() + 2 * e.n() * e.n()).sum();
        println!(
            "{n},{},{},{},{},{},{},{:.3e},{:.3e},{:.3e},{:.3e},{cpu:.3},{:.3},{:.3e},{bytes},{:.0},{dense}",
            m.ne,
            m.nm,
            m.n(),
            m.geom.n_meridians,
            cls(0),
            cls(1),
            ops[0],
            ops[1],
            ops[2],
            ops[3],
            m.build_cost(),
            m.substep_cost(),
            bytes as f64 / (m.ne + m.nm) as f64
        );
    }
}
