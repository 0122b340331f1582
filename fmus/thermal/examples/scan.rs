//! Each real parameter of the Thermal FMU at its declared minimum and maximum in turn (the
//! others at their defaults): CPU time and outcome of the initialisation, to find the costly
//! corners of the parameter space. `cargo run --release -p thermal-fmu --example scan -- [n_elements]`
use fmi_export::{FmuModel, NoLog};
use Thermal::Thermal;

fn thread_cpu() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|x| x.parse::<f64>().ok()))
        .map_or(0.0, |ns| ns * 1e-9)
}

type Setter = fn(&mut Thermal, f64);

fn main() {
    let n: i32 = std::env::args().nth(1).map_or(300, |s| s.parse().expect("an element count"));
    let params: [(&str, f64, f64, Setter); 20] = [
        ("helium_mass", 1.0, 1e6, |m, v| m.helium_mass = v),
        ("required_superpressure", 0.0, 1e5, |m, v| m.required_superpressure = v),
        ("valve_area", 0.0, 10.0, |m, v| m.valve_area = v),
        ("valve_discharge_coefficient", 0.0, 2.0, |m, v| m.valve_discharge_coefficient = v),
        ("membrane_volume", 0.0, 2e5, |m, v| m.membrane_volume = v),
        ("radius", 1.0, 100.0, |m, v| m.radius = v),
        ("cap_half_angle", 0.0, 3.1416, |m, v| m.cap_half_angle = v),
        ("alpha_envelope", 0.0, 1.0, |m, v| m.alpha_envelope = v),
        ("eps_envelope_external", 0.0, 1.0, |m, v| m.eps_envelope_external = v),
        ("eps_envelope_internal", 0.01, 0.999, |m, v| m.eps_envelope_internal = v),
        ("envelope_thickness", 1e-6, 0.01, |m, v| m.envelope_thickness = v),
        ("alpha_glass", 0.0, 1.0, |m, v| m.alpha_glass = v),
        ("eps_glass", 0.0, 1.0, |m, v| m.eps_glass = v),
        ("alpha_cells", 0.0, 1.0, |m, v| m.alpha_cells = v),
        ("cell_efficiency", 0.0, 1.0, |m, v| m.cell_efficiency = v),
        ("direct_normal_irradiance", 0.0, 2000.0, |m, v| m.direct_normal_irradiance = v),
        ("air_temperature", 100.0, 400.0, |m, v| m.air_temperature = v),
        ("air_pressure", 100.0, 2e5, |m, v| m.air_pressure = v),
        ("wind_speed", 0.0, 200.0, |m, v| m.wind_speed = v),
        ("ground_temperature", 150.0, 400.0, |m, v| m.ground_temperature = v),
    ];
    println!("parameter,value,cpu_s,outcome");
    for (name, lo, hi, set) in params {
        for v in [lo, hi] {
            let mut m = Thermal::default();
            m.n_elements = n;
            set(&mut m, v);
            let c = thread_cpu();
            let r = m.initialize(0.0, &mut NoLog);
            let t = thread_cpu() - c;
            let out = match r {
                Ok(()) => "ok".to_string(),
                Err(e) => format!("{e:?}").chars().take(160).collect(),
            };
            println!("{name},{v},{t:.3},{out}");
        }
    }
}
