//! The estimated work (`thermal_physics::work`, CPU seconds) one initialisation needs, found by
//! bisection on the work bound, next to the CPU time it takes unbounded.
//! `cargo run --release -p thermal-fmu --example init_work -- [n_elements …]` (`MIDSUMMER=1`: the
//! helium mass and first inputs of examples/thermal-midsummer.ssd)
use thermal_physics::work::thread_cpu_seconds;
use thermal_physics::{build_at_equilibrium, Config, Inputs};

fn main() {
    let ns: Vec<usize> = std::env::args().skip(1).map(|s| s.parse().expect("an element count")).collect();
    let mut inp = Inputs::default();
    let mut cfg = Config::default();
    if std::env::var_os("MIDSUMMER").is_some() {
        cfg.helium_mass = 11_386.5;
        let e: f64 = -0.27257276901203076;
        inp = Inputs {
            sun: [0.0, 0.0, 1.0],
            ground: [-e.cos(), 0.0, -e.sin()],
            t_air: 254.86063133214975,
            p_air: 48_020.822871303804,
            rh: 0.4077,
            wind: 20.1,
            t_ground: 283.4148488866583,
            ..inp
        };
    }
    println!("n_elements,unbounded_cpu_s,estimated_work_s");
    for n in ns {
        let mut c = Config { n_elements: n, ..cfg.clone() };
        let t = thread_cpu_seconds();
        build_at_equilibrium(&c, &inp).expect("unbounded");
        let cpu = thread_cpu_seconds() - t;
        let (mut lo, mut hi) = (0.0, 20.0);
        while hi - lo > 0.01 {
            let mid = 0.5 * (lo + hi);
            c.solver.equilibrium_work_limit = Some(mid);
            if build_at_equilibrium(&c, &inp).is_ok() {
                hi = mid
            } else {
                lo = mid
            }
        }
        println!("{n},{cpu:.3},{hi:.3}");
    }
}
