//! The midsummer day through the Thermal model (150 target elements, 60 s communication steps,
//! 30 s internal steps, the Atmosphere outputs of `physics/thermal/data/midsummer-atmosphere.csv`)
//! against references written by the solver as it was before the kept-workspace / LU rework
//! (`cargo run --release -p thermal-fmu --example reference -- 150 <m_He> 60 0 86400 1 5 <csv>`:
//! a fresh Jacobian factorisation at every communication step). Tolerances: temperatures 1e-5 K,
//! pressures 1e-3 Pa, ballonet volume 1e-3 m³ and air mass 1e-3 kg, valve flow 1e-6 kg/s,
//! power 0.1 W, net buoyancy 0.01 N, energy totals 1e-6 relative; the regime (empty or holding
//! air) identical at every row.

mod common;

fn tolerance(name: &str, reference: f64) -> f64 {
    match name {
        n if n.contains("temperature") => 1e-5,
        "gas_pressure" | "superpressure" => 1e-3,
        "ballonet_volume" | "ballonet_air_mass" => 1e-3,
        "valve_mass_flow" => 1e-6,
        "electrical_power" => 0.1,
        "net_buoyancy" | "stress_resultant" | "stress_margin" => 0.01,
        "energy_residual" => 1e-6 * 4.3e11,
        "energy_residual_relative" => 1e-9,
        _ => 1e-6 * reference.abs().max(1.0),
    }
}

fn check(helium_mass: f64, file: &str) {
    let path = format!("{}/tests/data/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let reference: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    let rows = common::run_day(150, helium_mass, 60.0, 0.0, 86_400.0, false);
    let rows: Vec<_> = rows.iter().step_by(5).collect();
    assert_eq!(rows.len(), reference.len());
    let mut worst = vec![0.0f64; head.len()];
    for (r, (t, v)) in reference.iter().zip(rows) {
        assert_eq!(r[0], *t);
        // the regime: no ballonet air exactly when empty
        assert_eq!(r[6] == 0.0, v[5] == 0.0, "regime differs at t = {t}");
        for (j, name) in head.iter().enumerate().skip(1) {
            let d = (r[j] - v[j - 1]).abs();
            worst[j] = worst[j].max(d);
            assert!(d <= tolerance(name, r[j]), "{file}: {name} at t = {t}: {} vs reference {}", v[j - 1], r[j]);
        }
    }
    for (j, name) in head.iter().enumerate().skip(1) {
        println!("{file}: {name} largest difference {:.3e}", worst[j]);
    }
}

#[test]
fn midsummer_day_matches_the_reference() {
    check(11_386.5, "day-150-reference.csv");
}

#[test]
fn valve_day_with_emptying_and_refilling_matches_the_reference() {
    check(13_000.0, "valve-day-150-reference.csv");
}
