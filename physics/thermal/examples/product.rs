//! Thread CPU time of one radiosity product (both enclosures' [`thermal_physics::viewfactor::Enclosure::absorbed`])
//! per element count, and the mode blocks' kept fraction.
//! `cargo run --release -p thermal-physics --example product -- [n1 n2 …]` (default 1200 4800 19200)
use thermal_physics::work::thread_cpu_seconds;
use thermal_physics::{Config, Model};

fn main() {
    let ns: Vec<usize> = std::env::args().skip(1).map(|s| s.parse().expect("an element count")).collect();
    let ns = if ns.is_empty() { vec![1200, 4800, 19200] } else { ns };
    println!("target,elements,meridians,classes_gas,classes_ballonet,kept_gas,kept_ballonet,products,us_per_product,ns_per_element");
    for n in ns {
        let cfg = Config { n_elements: n, ..Config::default() };
        let m = Model::new(&cfg, 0.2 * 4.0 / 3.0 * std::f64::consts::PI * cfg.radius.powi(3));
        let es: Vec<Vec<f64>> =
            m.encl.iter().map(|e| (0..e.n()).map(|i| 400.0 + 50.0 * (i as f64 * 0.37).sin()).collect()).collect();
        let mut qs: Vec<Vec<f64>> = m.encl.iter().map(|e| vec![0.0; e.n()]).collect();
        let reps = (5e9 / (m.n() as f64).powf(1.5)).ceil() as usize;
        let t = thread_cpu_seconds();
        for _ in 0..reps {
            for ((e, ev), q) in m.encl.iter().zip(&es).zip(&mut qs) {
                e.absorbed(ev, q);
            }
        }
        let cpu = thread_cpu_seconds() - t;
        let circ = |i: usize| m.encl[i].circ.as_ref().map_or((0, 1.0), |c| (c.n_classes, c.kept_fraction));
        let elements = m.ne + m.nm;
        println!(
            "{n},{elements},{},{},{},{:.3},{:.3},{reps},{:.1},{:.1}",
            m.geom.n_meridians,
            circ(0).0,
            circ(1).0,
            circ(0).1,
            circ(1).1,
            1e6 * cpu / reps as f64,
            1e9 * cpu / reps as f64 / elements as f64
        );
        std::hint::black_box(&qs);
    }
}
