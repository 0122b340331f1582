//! Shared by the tests and the `reference` example: the midsummer day through the FMU model.
#![allow(dead_code)]
use fmi_export::{FmuModel, NoLog};
use Thermal::Thermal;

/// The Atmosphere outputs of the midsummer day (300 s rows), the Thermal inputs' source.
pub const DAY_INPUT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../physics/thermal/data/midsummer-atmosphere.csv");

/// The outputs written per communication point.
pub const OUTPUTS: [&str; 20] = [
    "gas_temperature",
    "ballonet_temperature",
    "gas_pressure",
    "superpressure",
    "ballonet_volume",
    "ballonet_air_mass",
    "valve_mass_flow",
    "net_buoyancy",
    "envelope_temperature_min",
    "envelope_temperature_mean",
    "envelope_temperature_max",
    "cell_temperature_min",
    "cell_temperature_mean",
    "cell_temperature_max",
    "electrical_power",
    "stress_resultant",
    "stress_margin",
    "energy_residual",
    "energy_residual_relative",
    "absorbed_energy",
];

pub fn outputs(m: &Thermal) -> Vec<f64> {
    vec![
        m.gas_temperature,
        m.ballonet_temperature,
        m.gas_pressure,
        m.superpressure,
        m.ballonet_volume,
        m.ballonet_air_mass,
        m.valve_mass_flow,
        m.net_buoyancy,
        m.envelope_temperature_min,
        m.envelope_temperature_mean,
        m.envelope_temperature_max,
        m.cell_temperature_min,
        m.cell_temperature_mean,
        m.cell_temperature_max,
        m.electrical_power,
        m.stress_resultant,
        m.stress_margin,
        m.energy_residual,
        m.energy_residual_relative,
        m.absorbed_energy,
    ]
}

/// The day's input table: sets the model's inputs at time `t` (linear interpolation).
pub struct DayInput {
    rows: Vec<Vec<f64>>,
    cols: [usize; 10],
}

impl DayInput {
    pub fn load() -> DayInput {
        let text = std::fs::read_to_string(DAY_INPUT).expect("day input CSV");
        let mut lines = text.lines();
        let head: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |k: &str| head.iter().position(|h| *h == k).unwrap_or_else(|| panic!("column {k}"));
        let cols = [
            "time",
            "direct_normal_irradiance",
            "diffuse_irradiance",
            "reflected_irradiance",
            "sun_elevation",
            "air_temperature",
            "air_pressure",
            "relative_humidity",
            "wind_speed",
            "ground_temperature",
        ]
        .map(col);
        let rows = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
        DayInput { rows, cols }
    }

    pub fn set(&self, m: &mut Thermal, t: f64) {
        let (rows, ci) = (&self.rows, &self.cols);
        let k = rows.partition_point(|r| r[ci[0]] <= t).clamp(1, rows.len() - 1);
        let (r0, r1) = (&rows[k - 1], &rows[k]);
        let w = ((t - r0[ci[0]]) / (r1[ci[0]] - r0[ci[0]])).clamp(0.0, 1.0);
        let v = |j: usize| r0[ci[j]] + w * (r1[ci[j]] - r0[ci[j]]);
        m.direct_normal_irradiance = v(1);
        m.diffuse_irradiance = v(2);
        m.reflected_irradiance = v(3);
        m.sun_elevation = v(4);
        m.air_temperature = v(5);
        m.air_pressure = v(6);
        m.relative_humidity = v(7);
        m.wind_speed = v(8);
        m.ground_temperature = v(9);
    }
}

/// The model as the midsummer systems configure it (perfect tracking here): `n` target elements,
/// 30 s internal steps; 11 386.5 kg of helium is the 5.4 study's mass (the ballonet holds air all
/// day), 13 000 kg the valve study's (it empties in the morning and refills in the evening).
pub fn day_model(n: i32, helium_mass: f64, reset: bool) -> Thermal {
    let mut m = Thermal::default();
    m.n_elements = n;
    m.perfect_tracking = true;
    m.helium_mass = helium_mass;
    m.max_substep = 30.0;
    m.reset_solver_each_step = reset;
    // the references were written with the former default
    m.valve_discharge_coefficient = 0.6;
    m
}

/// Runs from `start` to `stop` in steps of `h`; rows (time, outputs) at every communication point.
pub fn run_day(n: i32, helium_mass: f64, h: f64, start: f64, stop: f64, reset: bool) -> Vec<(f64, Vec<f64>)> {
    let input = DayInput::load();
    let mut m = day_model(n, helium_mass, reset);
    input.set(&mut m, start);
    m.initialize(start, &mut NoLog).unwrap();
    let mut rows = vec![(start, outputs(&m))];
    let steps = ((stop - start) / h).round() as usize;
    for k in 0..steps {
        let t = start + k as f64 * h;
        input.set(&mut m, t);
        m.do_step(t, h, &mut NoLog).unwrap_or_else(|e| panic!("t = {t}: {e:?}"));
        rows.push((t + h, outputs(&m)));
    }
    rows
}
