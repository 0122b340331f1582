//! Where the Thermal initialisation's CPU time goes at a mesh size: `Model::new` (mesh, view
//! factors, radiosity operators) and the equilibrium solve, with the solver's counters.
//! `cargo run --release -p thermal-fmu --example init_split -- [n_elements …]`
use thermal_physics::{Config, Inputs, Model, Workspace};

/// CPU time of the calling thread, s (Linux `/proc/thread-self/schedstat`; 0 elsewhere).
fn thread_cpu() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|x| x.parse::<f64>().ok()))
        .map_or(0.0, |ns| ns * 1e-9)
}

fn main() {
    let ns: Vec<usize> = std::env::args().skip(1).map(|s| s.parse().expect("an element count")).collect();
    let inp = Inputs::default();
    println!("n,ne,nm,unknowns,model_new_cpu_s,equilibrium_cpu_s,factorisations,newton_iterations,residuals,t_jacobian,t_update,t_residual");
    for n in ns {
        let cfg = Config { n_elements: n, ..Config::default() };
        let vb = 0.1 * 4.0 / 3.0 * std::f64::consts::PI * cfg.radius.powi(3);
        let c = thread_cpu();
        let m = Model::new(&cfg, vb);
        let t1 = thread_cpu() - c;
        let mut ws = Workspace::default();
        let c = thread_cpu();
        let r = m.equilibrium(&mut ws, &inp, None);
        let t2 = thread_cpu() - c;
        println!(
            "{n},{},{},{},{t1:.3},{t2:.3},{},{},{},{:.3},{:.3},{:.3} {:?}",
            m.ne,
            m.nm,
            m.n(),
            ws.factorizations,
            ws.newton_iterations,
            ws.residuals,
            ws.t_jacobian,
            ws.t_update,
            ws.t_residual,
            r.err()
        );
    }
}
