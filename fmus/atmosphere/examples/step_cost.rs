//! Per-step cost of the Atmosphere model called directly through its Rust trait (no FMI layer,
//! no shared library): a 24 h run at a 0.1 s communication step (864 000 `do_step` calls), with
//! the model cloned before every step exactly as the export layer does (`fmi2DoStep` works on a
//! copy so that a failed step leaves the last good state).
//!
//! `CARGO_TARGET_DIR=/work/target-atmfmu cargo run --release -p atmosphere-fmu --example step_cost`
use std::time::Instant;

use fmi_export::{FmuModel, NoLog};
use Atmosphere::Atmosphere as Model;

fn main() {
    let t_init = Instant::now();
    let mut m = Model::default();
    m.initialize(0.0, &mut NoLog).expect("initialise");
    let init = t_init.elapsed();

    let h = 0.1;
    let n = 864_000usize;
    let mut acc = 0.0;
    let t = Instant::now();
    for k in 0..n {
        let mut next = m.clone();
        next.do_step(k as f64 * h, h, &mut NoLog).expect("step");
        m = next;
        acc += m.direct_normal_irradiance;
    }
    let run = t.elapsed();

    let mut p = Model::default();
    p.initialize(0.0, &mut NoLog).unwrap();
    let t2 = Instant::now();
    for k in 0..n {
        p.do_step(k as f64 * h, h, &mut NoLog).unwrap();
    }
    let run_noclone = t2.elapsed();

    println!("initialisation (environment build): {init:?}");
    println!(
        "24 h at 0.1 s = {n} steps: {run:?} with clone per step ({:.3} us/step), {run_noclone:?} without ({:.3} us/step)",
        run.as_secs_f64() / n as f64 * 1e6,
        run_noclone.as_secs_f64() / n as f64 * 1e6
    );
    println!("mean I_D over the day {:.1} W/m2", acc / n as f64);

    let mut noon = Model::default();
    noon.start_hour = 12;
    noon.start_minute = 6;
    noon.initialize(0.0, &mut NoLog).unwrap();
    println!(
        "2026-06-21 12:06 UTC, 6 km: elevation {:.3} deg, I_D {:.1}, I_S {:.1}, I_R {:.1}, I_0 {:.1} W/m2, T {:.2} K, p {:.0} Pa, rho {:.4}, u {:.2} m/s, T_g {:.2} K, q_IR {:.1} W/m2, T_sky {:.2} K",
        noon.sun_elevation.to_degrees(),
        noon.direct_normal_irradiance,
        noon.diffuse_irradiance,
        noon.reflected_irradiance,
        noon.extraterrestrial_irradiance,
        noon.air_temperature,
        noon.air_pressure,
        noon.air_density,
        noon.wind_speed,
        noon.ground_temperature,
        noon.ground_ir_flux,
        noon.sky_temperature
    );
}
