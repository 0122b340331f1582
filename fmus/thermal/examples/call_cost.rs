//! CPU time of the Thermal FMU's expensive calls at a mesh size: initialisation (mesh, view
//! factors, equilibrium) and one long communication step, with this thread's CPU time read from
//! /proc (wall time is meaningless on the shared machine).
//! `cargo run --release -p thermal-fmu --example call_cost -- [n_elements …]` (default 20 1000 2000);
//! `MIDSUMMER=1` uses the parameters and first inputs of examples/thermal-midsummer.ssd
//! (helium 11 386.5 kg, perfect tracking, the midnight atmosphere at 6 km).
use fmi_export::{FmuModel, NoLog};
use thermal_physics::work::thread_cpu_seconds;
use Thermal::Thermal;

fn main() {
    let ns: Vec<i32> = std::env::args().skip(1).map(|s| s.parse().expect("an element count")).collect();
    let ns = if ns.is_empty() { vec![20, 1000, 2000] } else { ns };
    println!("n_elements,envelope_elements,initialise_cpu_s,status,step_1e6_cpu_s,step_status");
    for n in ns {
        let mut m = Thermal::default();
        m.n_elements = n;
        if std::env::var_os("MIDSUMMER").is_some() {
            m.helium_mass = 11_386.5;
            m.perfect_tracking = true;
            m.max_substep = 30.0;
            m.sun_elevation = -0.27257276901203076;
            m.air_temperature = 254.86063133214975;
            m.air_pressure = 48_020.822871303804;
            m.relative_humidity = 0.4077;
            m.wind_speed = 20.1;
            m.ground_temperature = 283.4148488866583;
        }
        let c = thread_cpu_seconds();
        let r = m.initialize(0.0, &mut NoLog);
        let t_init = thread_cpu_seconds() - c;
        let c = thread_cpu_seconds();
        let s = if r.is_ok() { format!("{:?}", m.do_step(0.0, 1e6, &mut NoLog).map(|_| ())) } else { "-".into() };
        let t_step = thread_cpu_seconds() - c;
        println!("{n},{},{t_init:.3},{:?},{t_step:.3},{s}", m.envelope_elements, r.map(|_| ()));
    }
}
