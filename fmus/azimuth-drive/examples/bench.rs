//! Per-step cost of the AzimuthDrive model (`FmuModel::do_step`, no FFI), both modes, with a
//! demand cycling through all allocation regions, and in mode 1 also a demand that stays in the
//! wheel band (the tracking day: the linear regime, advanced by the exact multi-sub-step map):
//! `cargo run --release -p azimuth-drive-fmu --example bench`
use fmi_export::{FmuModel, NoLog};
use std::time::Instant;
use AzimuthDrive::AzimuthDrive as Model;

fn main() {
    for (mode, label) in [(0, "pure torque"), (1, "fans + wheel")] {
        for h in [0.01, 0.1] {
            let mut m = Model::default();
            m.mode = mode;
            m.initialize(0.0, &mut NoLog).unwrap();
            let steps = if mode == 0 {
                2_000_000
            } else if h < 0.05 {
                200_000
            } else {
                20_000
            };
            let mut t = 0.0;
            let start = Instant::now();
            for k in 0..steps {
                // a demand that visits all allocation regions: wheel, blend, fans
                m.torque_demand = [80.0, 165.0, 500.0, -3000.0][(k / 500) % 4];
                m.do_step(t, h, &mut NoLog).unwrap();
                t += h;
            }
            let ns = start.elapsed().as_secs_f64() / steps as f64 * 1e9;
            let inner =
                if mode == 1 { format!(" ({:.1} ns per 1 ms internal step)", ns / (h / 1e-3)) } else { String::new() };
            println!(
                "{label:13} h = {h:4} s: {ns:9.1} ns per do_step{inner}  [{} steps, azimuth {:.3e} rad]",
                steps, m.azimuth
            );
        }
    }
    for h in [0.01, 0.05, 0.1] {
        let mut m = Model::default();
        m.initialize(0.0, &mut NoLog).unwrap();
        let steps = 200_000;
        let mut t = 0.0f64;
        let start = Instant::now();
        for _ in 0..steps {
            // wheel band only: a swing of ±90 N m (period 63 s, the wheel stays below 3 rad/s) with a ripple
            m.torque_demand = 90.0 * (0.1 * t).sin() + 5.0 * (3.0 * t).sin();
            m.do_step(t, h, &mut NoLog).unwrap();
            t += h;
        }
        let ns = start.elapsed().as_secs_f64() / steps as f64 * 1e9;
        println!(
            "wheel band    h = {h:4} s: {ns:9.1} ns per do_step ({:.1} ns per 1 ms internal step)  [{} steps, azimuth {:.3e} rad]",
            ns / (h / 1e-3),
            steps,
            m.azimuth
        );
    }
}
