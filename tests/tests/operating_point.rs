//! Every FMU's start values describe one consistent operating point of the coupled aerostat
//! (midsummer noon in the mean wind, `physics_core::operating_point`): the whole aerostat of
//! `examples/aerostat-midsummer.ssd`, with every parameter its SSD binds reset to the FMU's own
//! default, initialised by iteration to a fixed point, hands each connected input the value the
//! input's start value already holds. So one FMU alone, or a master that leaves every input at
//! its start value (fmpy's `simulate_ssp`), starts from the coupled physics.

use std::collections::HashMap;

use aerostat_master::description::SystemDescription;
use aerostat_master::fmu::Fmu;
use aerostat_master::{RunOptions, Simulation};
use integration_tests::{example, fmu_dir};
use model_description::{Causality, ParsedVariable};

/// Relative agreement of an input's start value with its producer's coupled output (the
/// constants carry 10 significant digits).
const RELATIVE: f64 = 1e-8;

/// Absolute agreement for values that vanish at the operating point, in the unit's natural scale:
/// 1e-6 rad (0.2 arcsec), 0.1 N·m of the 71.5 kN·m torque limit, 1e-4 V of 48 V, 1e-8 for
/// unit-vector components. Measured: the largest residual is the azimuth torque demand, 6.6e-3
/// N·m: the gain K0 = 13.75e6 N·m/rad times the rounding of the angles to 10 digits.
fn absolute(unit: Option<&str>) -> f64 {
    match unit {
        Some("rad") => 1e-6,
        Some("N.m") => 0.1,
        Some("V") => 1e-4,
        Some("rad/s") => 1e-9,
        _ => 1e-8,
    }
}

fn variables(path: &std::path::Path) -> HashMap<String, ParsedVariable> {
    let fmu = Fmu::load(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    fmu.description.variables.iter().map(|v| (v.name.clone(), v.clone())).collect()
}

/// The declared variables of each component of the midsummer SSD.
type Declared = HashMap<String, HashMap<String, ParsedVariable>>;

/// The coupled aerostat of `examples/aerostat-midsummer.ssd` with every parameter its SSD binds reset
/// to the FMU's own default, initialised: its description, the components' declared variables, and
/// every output by column name.
fn at_the_start_values() -> (SystemDescription, Declared, HashMap<String, f64>) {
    let opts = RunOptions { start: Some(0.0), stop: Some(0.05), step: 0.05, fmu_dir: fmu_dir(), ..Default::default() };
    let mut sim = Simulation::load(&example("aerostat-midsummer.ssd"), &opts).expect("load");
    let description = sim.loaded.description.clone();
    let mut declared: Declared = HashMap::new();
    for c in &description.components {
        let file = std::path::Path::new(&c.source).file_name().expect("FMU file name").to_owned();
        declared.insert(c.name.clone(), variables(&fmu_dir().join(file)));
    }
    // Undo the SSD's bindings: every parameter back at its FMU default.
    let mut reset = 0;
    for p in &description.parameters {
        let (component, name) = p.name.split_once('.').expect("Component.variable");
        let v = &declared[component][name];
        if v.causality == Causality::Parameter {
            let start = v.start.as_deref().unwrap_or_else(|| panic!("{} has no start value", p.name));
            sim.assign(&p.name, start).unwrap_or_else(|e| panic!("{} = {start}: {e:#}", p.name));
            reset += 1;
        }
    }
    assert!(reset >= 20, "only {reset} bindings reset: the SSD changed");
    sim.initialize().expect("initialize");
    let mut row = Vec::new();
    sim.record(&mut row).expect("record");
    // row[0] is the time.
    let outputs = sim.columns.iter().cloned().zip(row[1..].iter().copied()).collect();
    (description, declared, outputs)
}

#[test]
fn every_input_start_value_is_its_producers_output_at_the_operating_point() {
    let (description, declared, outputs) = at_the_start_values();

    let mut failures = Vec::new();
    for c in &description.connections {
        let input = &declared[&c.end_element][&c.end_connector];
        let start: f64 = input.start.as_deref().map_or(0.0, |s| s.parse().expect("a Real start value"));
        let coupled = outputs[&format!("{}.{}", c.start_element, c.start_connector)];
        let tolerance = (RELATIVE * coupled.abs()).max(absolute(input.unit.as_deref()));
        if (start - coupled).abs() > tolerance {
            failures.push(format!(
                "{}.{} starts at {start}, but {}.{} is {coupled} at the operating point (tolerance {tolerance:e})",
                c.end_element, c.end_connector, c.start_element, c.start_connector
            ));
        }
    }
    assert!(description.connections.len() >= 35, "{} connections", description.connections.len());
    assert!(failures.is_empty(), "start values off the operating point:\n{}", failures.join("\n"));
}

/// At the operating point the aerostat does what the thesis' design point says it does: the
/// array on the Sun, the helium at the super-pressure the valve holds, a tether that neither
/// stands vertical nor lies down.
#[test]
fn the_operating_point_is_the_tracking_aerostat() {
    let (_, _, outputs) = at_the_start_values();
    let get = |k: &str| *outputs.get(k).unwrap_or_else(|| panic!("no column {k}"));
    // On the Sun: the pointing error is the rounding of the angles.
    assert!(get("Controller.pointing_error_deg") < 1e-3, "{}", get("Controller.pointing_error_deg"));
    // The valve holds the required super-pressure (Table 5.4's 1430 Pa) by day.
    assert!((get("Thermal.superpressure") - 1430.0).abs() < 1.0, "{}", get("Thermal.superpressure"));
    // The ballonet neither empty nor full.
    let ballonet = get("Thermal.ballonet_volume");
    assert!(ballonet > 1000.0 && ballonet < 30_000.0, "{ballonet}");
    // The tether leans downwind by 5-30 degrees (Table 2.1's mean-wind case: 15.6 at 03:30).
    let inclination = get("Tether.inclination_deg");
    assert!((5.0..30.0).contains(&inclination), "{inclination}");
    // The array converts: power = efficiency x absorbed irradiance, positive and below the
    // irradiance on the lit area.
    let power = get("SolarArray.total_power");
    let area = get("SolarArray.lit_area");
    assert!(power > 0.0 && power < 1400.0 * area, "{power} W on {area} m2");
}
