//! SolarArray and Thermal use one definition of the converted power (cell efficiency of the
//! flux transmitted by the cover glass, eq 3.1 / eq 5.42 with the cell temperature), so over the
//! midsummer day with perfect tracking their electrical powers agree within 2 %.

use aerostat_master::{RunOptions, Simulation};
use integration_tests::{example, fmu_dir};

#[test]
fn solar_array_and_thermal_agree_on_converted_power_through_the_midsummer_day() {
    let opts = RunOptions {
        step: 60.0,
        stop: Some(86_400.0),
        fmu_dir: fmu_dir(),
        sets: vec!["Thermal.n_elements=400".into()],
        ..Default::default()
    };
    let mut sim = Simulation::load(&example("thermal-midsummer.ssd"), &opts).unwrap();
    sim.initialize().unwrap();
    let col = |n: &str| 1 + sim.columns.iter().position(|c| c == n).unwrap_or_else(|| panic!("no column {n}"));
    let (ps, pt) = (col("SolarArray.total_power"), col("Thermal.electrical_power"));
    let mut row = Vec::new();
    let (mut worst, mut at, mut n, mut e_s, mut e_t) = (0.0f64, 0.0, 0, 0.0, 0.0);
    while sim.step().unwrap() {
        sim.record(&mut row).unwrap();
        e_s += row[ps] * 60.0;
        e_t += row[pt] * 60.0;
        // compare whenever the array makes more than 1 % of its peak (the thermal step holds
        // the Sun for 60 s, so at sunrise and sunset both are tiny and the relative error is
        // meaningless)
        if row[ps] > 5.0e3 {
            let rel = (row[pt] - row[ps]).abs() / row[ps];
            if rel > worst {
                worst = rel;
                at = row[0];
            }
            n += 1;
        }
    }
    println!(
        "SolarArray vs Thermal converted power over {n} samples: largest relative difference {worst:.4} at t = {at} s; daily energy {:.1} vs {:.1} kWh",
        e_s / 3.6e6,
        e_t / 3.6e6
    );
    assert!(n > 800, "{n} daylight samples");
    assert!(worst < 0.02, "largest relative difference {worst} at t = {at} s");
    assert!((e_s - e_t).abs() / e_s < 0.02);
}
