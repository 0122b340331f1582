//! Benchmark: wall time of the 24 h midsummer day (replayed Atmosphere inputs, 60 s
//! communication steps, 30 s internal steps) per element count.
//! `cargo run --release -p thermal-physics --example bench -- [n1 n2 …]` (default 500 1000 2000)
#[path = "day.rs"]
mod day;

fn main() {
    let ns: Vec<usize> = std::env::args().skip(1).map(|s| s.parse().unwrap()).collect();
    let ns = if ns.is_empty() { vec![500, 1000, 2000] } else { ns };
    // floor: per Newton iteration one residual evaluation (the local terms and one product with
    // the radiosity operators), timed in the same run: floor_s = iterations × residual_s / residuals
    println!("target,elements,build_s,run_s,total_s,steps,newton_iterations,factorisations,krylov_iterations,residual_s,newton_solve_s,jacobian_s,floor_s,run_over_floor,per_comm_step_ms,estimated_run_s");
    for n in ns {
        let d = day::run(n, 30.0, 11_386.5, 1430.0, None, true);
        let w = &d.ws;
        let floor = w.newton_iterations as f64 * w.t_residual / w.residuals.max(1) as f64;
        println!(
            "{n},{},{:.2},{:.2},{:.2},{},{},{},{},{:.2},{:.2},{:.2},{:.2},{:.2},{:.2},{:.2}",
            d.elements,
            d.t_build,
            d.t_run,
            d.t_build + d.t_run,
            w.steps,
            w.newton_iterations,
            w.factorizations,
            w.krylov_iterations,
            w.t_residual,
            w.t_update,
            w.t_jacobian,
            floor,
            d.t_run / floor,
            1e3 * d.t_run / (d.rows.len() - 1) as f64,
            d.estimated_run
        );
    }
}
