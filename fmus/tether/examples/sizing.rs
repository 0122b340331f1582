//! Tether sizing (thesis 2.2.6.2): conductor area (eq 2.25) and weight (eq 2.31), composite area
//! (eq 2.33).
//!
//! `cargo run -p tether-fmu --example sizing -- --power 500e3 --length 12000 --voltage 1000`
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let i = match Tether::sizing::parse_args(&args) {
        Ok(i) => i,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(if args.iter().any(|a| a == "-h" || a == "--help") { 0 } else { 2 });
        }
    };
    let r = Tether::sizing::size(&i);
    println!(
        "power {:.4e} W, circuit length {} m, voltage {} V, efficiency {}",
        i.power_w, i.length_m, i.voltage_v, i.efficiency
    );
    println!("conductor area (eq 2.25)   A = {:.4e} m2  ({:.1} mm2)", r.conductor_area_m2, r.conductor_area_m2 * 1e6);
    println!(
        "conductor weight (eq 2.31) w = {:.4e} N  ({:.2} kN, over {} m, {} kg/m3, g = {})",
        r.conductor_weight_n,
        r.conductor_weight_n / 1e3,
        i.length_m,
        i.conductor_density_kg_m3,
        i.gravity_m_s2
    );
    println!(
        "composite area (eq 2.33)   A = {:.4e} m2  ({:.1} mm2; f_s = {}, S_max = {} N, s_U = {:.4e} Pa)",
        r.composite_area_m2,
        r.composite_area_m2 * 1e6,
        i.safety_factor,
        i.max_tension_n,
        i.composite_strength_pa
    );
    println!(
        "composite weight over {} m: {:.2} kN ({} kg/m3)",
        0.5 * i.length_m,
        r.composite_weight_n / 1e3,
        i.composite_density_kg_m3
    );
}
