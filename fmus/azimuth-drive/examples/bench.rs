//! Per-step cost of the AzimuthDrive model (`FmuModel::do_step`, no FFI), both modes:
//! `cargo run --release -p azimuth-drive-fmu --example bench`
use std::time::Instant;
use AzimuthDrive::AzimuthDrive as Model;
use fmi_export::{FmuModel, NoLog};

fn main() {
    for (mode, label) in [(0, "pure torque"), (1, "fans + wheel")] {
        for h in [0.01, 0.1] {
            let mut m = Model::default();
            m.mode = mode;
            m.initialize(0.0, &mut NoLog).unwrap();
            let steps = if mode == 0 { 2_000_000 } else if h < 0.05 { 200_000 } else { 20_000 };
            let mut t = 0.0;
            let start = Instant::now();
            for k in 0..steps {
                // a demand that visits all allocation regions: wheel, blend, fans
                m.torque_demand = [80.0, 165.0, 500.0, -3000.0][(k / 500) % 4];
                m.do_step(t, h, &mut NoLog).unwrap();
                t += h;
            }
            let ns = start.elapsed().as_secs_f64() / steps as f64 * 1e9;
            let inner = if mode == 1 { format!(" ({:.1} ns per 1 ms internal step)", ns / (h / 1e-3)) } else { String::new() };
            println!("{label:13} h = {h:4} s: {ns:9.1} ns per do_step{inner}  [{} steps, azimuth {:.3e} rad]", steps, m.azimuth);
        }
    }
}
