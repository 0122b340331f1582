//! The main scenario (`scripts/aerostat-midsummer.sh`, `examples/aerostat-midsummer.ssd` at its
//! default experiment) covers the whole day at 6 km: the Sun is below the horizon seen from 6 km
//! at both ends, so the day's energy and the sunset super-pressure are inside the run.

use aerostat_master::{RunOptions, Simulation};
use integration_tests::{example, fmu_dir, root};

const SSD: &str = "aerostat-midsummer.ssd";
/// A short window at each end of the default experiment (s).
const WINDOW: f64 = 1.0;

/// Simulation of the scenario over `[start, stop]` (None: the SSD's default experiment).
fn window(start: Option<f64>, stop: Option<f64>) -> Simulation {
    let opts = RunOptions {
        start,
        stop,
        step: 0.05,
        sets: vec!["Thermal.n_elements=300".into()],
        fmu_dir: fmu_dir(),
        ..Default::default()
    };
    Simulation::load(&example(SSD), &opts).unwrap()
}

fn value(sim: &mut Simulation, name: &str) -> f64 {
    let mut row = Vec::new();
    sim.record(&mut row).unwrap();
    row[1 + sim.columns.iter().position(|c| c == name).unwrap_or_else(|| panic!("no column {name}"))]
}

#[test]
fn the_main_scenario_runs_from_before_sunrise_to_after_sunset_at_6_km() {
    let default = window(None, None);
    let (t0, t1) = (default.start, default.stop);
    drop(default);
    for (start, at) in [(t0, "start"), (t1 - WINDOW, "stop")] {
        let mut sim = window(Some(start), Some(start + WINDOW));
        sim.initialize().unwrap();
        while sim.step().unwrap() {}
        let dni = value(&mut sim, "Atmosphere.direct_normal_irradiance");
        let power = value(&mut sim, "SolarArray.total_power");
        let elevation = value(&mut sim, "Atmosphere.sun_elevation");
        // Below the geometric horizon seen from 6 km (dip 2.49°): no direct beam, no array power.
        assert_eq!(dni, 0.0, "direct irradiance {dni} W/m2 at the {at} (t = {}): the Sun is up", sim.time);
        assert!(power < 1.0, "array power {power} W at the {at}");
        assert!(elevation < 0.0, "Sun elevation {elevation} rad at the {at}");
    }
    // The script runs the SSD's default experiment: it sets no start or stop of its own.
    let script = std::fs::read_to_string(root().join("scripts/aerostat-midsummer.sh")).unwrap();
    let run_lines: Vec<&str> = script.lines().filter(|l| l.contains("examples/aerostat-midsummer")).collect();
    assert!(!run_lines.is_empty());
    assert!(run_lines.iter().all(|l| !l.contains("--stop") && !l.contains("--start")), "{run_lines:?}");
}
