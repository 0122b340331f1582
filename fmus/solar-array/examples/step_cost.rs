//! Cost of one communication step of the SolarArray FMU, release build, for the cap, Aglietti's
//! and Redi's stepped arrays:
//!
//! 1. through the Rust trait: set the inputs, clone the model (as the export layer does before
//!    every `fmi2DoStep`), `do_step`;
//! 2. through the exported FMI 2.0 C API of the same library (what an importer calls per step):
//!    `fmi2SetReal` of the 7 inputs, `fmi2DoStep`, `fmi2GetReal` of the 3 power outputs. With
//!    changed inputs `fmi2DoStep` first brings the outputs up to date (one evaluation); the
//!    model's `do_step` then reuses them (inputs held, powers independent of time).
//!
//! The inputs change every step: β_s sweeps 0–90° (every lighting and shadow branch of the
//! direct beam), β_g and the irradiances vary too, so nothing is cached between steps.
//!
//! `cargo run --release -p solar-array-fmu --example step_cost [steps]`
use std::ffi::CString;
use std::hint::black_box;
use std::time::Instant;

use fmi_export::ffi::*;
use fmi_export::{FmuModel, NoLog};
use SolarArray::__fmi2_export as api;
use SolarArray::{SolarArray as Model, CONFIG_AGLIETTI, CONFIG_CAP, CONFIG_REDI};

fn inputs(k: usize) -> [f64; 7] {
    let x = (k % 1000) as f64 / 1000.0;
    let beta_s = std::f64::consts::FRAC_PI_2 * x;
    [1000.0 + 100.0 * x, 40.0 + 10.0 * x, 150.0 - 20.0 * x, beta_s, 2.0 + 0.5 * x, 0.0, 290.0 + 20.0 * x]
}

fn trait_cost(configuration: i32, n: usize) -> f64 {
    let mut m = Model::default();
    m.configuration = configuration;
    m.initialize(0.0, &mut NoLog).expect("initialise");
    let h = 1.0;
    let t = Instant::now();
    for k in 0..n {
        let u = inputs(k);
        m.direct_irradiance = u[0];
        m.diffuse_irradiance = u[1];
        m.reflected_irradiance = u[2];
        m.pointing_error = u[3];
        m.ground_angle = u[4];
        m.cell_temperature = u[6];
        let mut next = m.clone();
        next.do_step(k as f64 * h, h, &mut NoLog).expect("step");
        m = black_box(next);
    }
    let dt = t.elapsed().as_secs_f64() / n as f64;
    black_box(m.energy);
    dt
}

fn c_api_cost(configuration: i32, n: usize) -> f64 {
    let table = api::table();
    let vr = |name: &str| table.vars.iter().position(|v| v.meta.name == name).expect(name) as fmi2ValueReference;
    let input_vrs: Vec<fmi2ValueReference> = [
        "direct_irradiance",
        "diffuse_irradiance",
        "reflected_irradiance",
        "pointing_error",
        "ground_angle",
        "sun_elevation",
        "cell_temperature",
    ]
    .iter()
    .map(|s| vr(s))
    .collect();
    let output_vrs: Vec<fmi2ValueReference> =
        ["direct_power", "diffuse_reflected_power", "total_power"].iter().map(|s| vr(s)).collect();
    let name = CString::new("bench").unwrap();
    let guid = CString::new(table.guid.clone()).unwrap();
    let h = 1.0;
    unsafe {
        let c = api::fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), std::ptr::null(), std::ptr::null(), 0, 0);
        assert!(!c.is_null(), "fmi2Instantiate");
        let cfg_vr = [vr("configuration")];
        assert_eq!(api::fmi2SetInteger(c, cfg_vr.as_ptr(), 1, [configuration].as_ptr()) as i32, 0);
        assert_eq!(api::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) as i32, 0);
        assert_eq!(api::fmi2EnterInitializationMode(c) as i32, 0);
        assert_eq!(api::fmi2ExitInitializationMode(c) as i32, 0);
        let mut out = [0.0; 3];
        let mut acc = 0.0;
        let t = Instant::now();
        for k in 0..n {
            let u = inputs(k);
            assert_eq!(api::fmi2SetReal(c, input_vrs.as_ptr(), 7, u.as_ptr()) as i32, 0);
            assert_eq!(api::fmi2DoStep(c, k as f64 * h, h, 1) as i32, 0);
            assert_eq!(api::fmi2GetReal(c, output_vrs.as_ptr(), 3, out.as_mut_ptr()) as i32, 0);
            acc += out[2];
        }
        let dt = t.elapsed().as_secs_f64() / n as f64;
        black_box(acc);
        api::fmi2Terminate(c);
        api::fmi2FreeInstance(c);
        dt
    }
}

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(400_000);
    println!("SolarArray step cost, {n} steps each, inputs changing every step (beta_s 0-90 deg)");
    println!("{:34} {:>22} {:>32}", "configuration", "trait do_step (+clone)", "C API SetReal+DoStep+GetReal");
    for (name, cfg, limit) in [
        ("0 spherical cap (a = 60 deg)", CONFIG_CAP, 5.0),
        ("1 Aglietti (a_c = 30 deg, N = 4)", CONFIG_AGLIETTI, 20.0),
        ("2 Redi (a_c = 15 deg, N = 10)", CONFIG_REDI, 20.0),
    ] {
        // warm-up
        trait_cost(cfg, n / 10);
        let a = trait_cost(cfg, n);
        let b = c_api_cost(cfg, n);
        println!("{name:34} {:>17.3} us/step {:>27.3} us/step   (target < {limit} us)", a * 1e6, b * 1e6);
    }
}
