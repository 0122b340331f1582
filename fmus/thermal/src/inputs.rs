//! The environment inputs handed to the model: the body-frame vectors (or perfect tracking), the
//! check that they are usable, and the inputs held while an unusable initialisation falls back.

use crate::{Thermal, ValveFault};
use thermal_physics::{Inputs, ValveState};

/// Lowest usable environment inputs (Pa, K, K). The declared ranges start at the physical bound 0
/// because importers such as fmpy's `simulate_ssp` set unpropagated inputs to 0; real air and
/// ground stay far above these (the ISA's coldest layer is 186.9 K, 0.37 Pa at 84.9 km lies above
/// any aerostat), so a value below them is an unset input or a unit error, not weather, and is
/// refused by name instead of being fed to the gas laws and the equilibrium search.
const MIN_AIR_PRESSURE_PA: f64 = 100.0;
const MIN_AIR_TEMPERATURE_K: f64 = 100.0;
const MIN_GROUND_TEMPERATURE_K: f64 = 150.0;

impl Thermal {
    /// The model's inputs from the FMU's (with `perfect_tracking`, the Sun on the array axis and
    /// the ground below it at the Sun's elevation).
    pub fn inputs(&self) -> Inputs {
        let (sun, ground) = if self.perfect_tracking {
            let e = self.sun_elevation.max(self.min_tracking_elevation);
            ([0.0, 0.0, 1.0], [-e.cos(), 0.0, -e.sin()])
        } else {
            (
                [self.sun_body_x, self.sun_body_y, self.sun_body_z],
                [self.ground_body_x, self.ground_body_y, self.ground_body_z],
            )
        };
        Inputs {
            direct: self.direct_normal_irradiance,
            diffuse: self.diffuse_irradiance,
            reflected: self.reflected_irradiance,
            sun,
            ground,
            t_air: self.air_temperature,
            p_air: self.air_pressure,
            rh: self.relative_humidity,
            wind: self.wind_speed,
            t_ground: self.ground_temperature,
            // an out-of-range value is refused by `unusable_input` before a step uses it
            valve: match fmi_export::mode::<ValveFault>("valve_fault", self.valve_fault) {
                Ok(ValveFault::StuckClosed) => ValveState::StuckClosed,
                Ok(ValveFault::StuckOpen) => ValveState::StuckOpen,
                Ok(ValveFault::Regulating) | Err(_) => ValveState::Regulating,
            },
        }
    }

    /// The first environment input the model cannot use, with why. The declared ranges of
    /// `air_pressure`, `air_temperature` and `ground_temperature` start at the physical bound 0
    /// (importers such as fmpy's `simulate_ssp` set unpropagated inputs to 0); the model needs
    /// p_air ≥ 100 Pa, T_air ≥ 100 K, T_ground ≥ 150 K, and unit Sun / ground vectors.
    pub fn unusable_input(&self) -> Option<String> {
        let checks = [
            ("air_pressure", self.air_pressure, self.air_pressure >= MIN_AIR_PRESSURE_PA, "at least 100 Pa"),
            ("air_temperature", self.air_temperature, self.air_temperature >= MIN_AIR_TEMPERATURE_K, "at least 100 K"),
            (
                "ground_temperature",
                self.ground_temperature,
                self.ground_temperature >= MIN_GROUND_TEMPERATURE_K,
                "at least 150 K",
            ),
        ];
        for (name, v, ok, need) in checks {
            if !(ok && v.is_finite()) {
                return Some(format!("{name} = {v} is not usable (the model needs {need})"));
            }
        }
        if let Err(why) = fmi_export::mode::<ValveFault>("valve_fault", self.valve_fault) {
            return Some(why);
        }
        if !self.perfect_tracking {
            let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            for (name, v) in [
                ("sun_body", [self.sun_body_x, self.sun_body_y, self.sun_body_z]),
                ("ground_body", [self.ground_body_x, self.ground_body_y, self.ground_body_z]),
            ] {
                let n = norm(v);
                if !(n > 0.5 && n < 2.0) {
                    return Some(format!("{name}_x/y/z = {v:?} is not usable (the model needs a unit vector)"));
                }
            }
        }
        None
    }

    /// The inputs for the model: the current ones if usable, else the last usable ones (outputs
    /// stay finite while an importer has not yet propagated its connections).
    pub(crate) fn effective_inputs(&self) -> Inputs {
        match (self.unusable_input(), self.usable_inputs) {
            (Some(_), Some(held)) => held,
            _ => self.inputs(),
        }
    }
}
