//! `Controller` FMU, first version: the elevation law of thesis 4.7.3 (gain 1630 V/rad on the
//! angle error, command saturated at 48 V). The interface is laid out for the later azimuth law
//! and pointing geometry: those add variables at the end, so existing value references stay.
#![allow(non_snake_case)]

use control::elevation::ElevationLaw;
use fmi_export::model_description::DefaultExperiment;
use fmi_export::{FmuModel, Log, ModelError, Var};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Controller {
    // parameters
    pub elevation_gain: f64,
    pub elevation_voltage_limit: f64,
    // inputs
    pub elevation_demand: f64,
    pub elevation_measured: f64,
    pub elevation_rate_measured: f64,
    // outputs
    pub elevation_voltage: f64,
    pub elevation_error: f64,
    pub elevation_error_deg: f64,
    pub elevation_saturated: bool,
}

impl Default for Controller {
    fn default() -> Self {
        let law = ElevationLaw::default();
        Controller {
            elevation_gain: law.gain,
            elevation_voltage_limit: law.voltage_limit,
            elevation_demand: 0.0,
            elevation_measured: 0.0,
            elevation_rate_measured: 0.0,
            elevation_voltage: 0.0,
            elevation_error: 0.0,
            elevation_error_deg: 0.0,
            elevation_saturated: false,
        }
    }
}

impl Controller {
    fn evaluate(&mut self) {
        let law = ElevationLaw { gain: self.elevation_gain, voltage_limit: self.elevation_voltage_limit };
        self.elevation_error = self.elevation_demand - self.elevation_measured;
        self.elevation_error_deg = self.elevation_error.to_degrees();
        self.elevation_voltage = law.voltage(self.elevation_demand, self.elevation_measured);
        self.elevation_saturated = law.saturated(self.elevation_demand, self.elevation_measured);
    }
}

impl FmuModel for Controller {
    const MODEL_IDENTIFIER: &'static str = "Controller";
    const DESCRIPTION: &'static str =
        "Pointing controller of the solar aerostat: elevation law of Greenhalgh (2017) 4.7.3";

    fn variables() -> Vec<Var<Self>> {
        const EL_INPUTS: &[&str] = &["elevation_demand", "elevation_measured"];
        vec![
            Var::<Self>::real("elevation_gain", |m| &mut m.elevation_gain).tunable().unit("V/rad").range(0.0, 1e6)
                .describe("Gain K on the elevation angle error (Fig 4.16: 1630)"),
            Var::<Self>::real("elevation_voltage_limit", |m| &mut m.elevation_voltage_limit).tunable().of_type("Voltage").range(0.0, 1000.0)
                .describe("Saturation of the elevation voltage command (4.7.3: 48 V)"),
            Var::<Self>::real("elevation_demand", |m| &mut m.elevation_demand).input().of_type("Angle").range(-10.0, 10.0)
                .describe("Demanded elevation angle theta_e"),
            Var::<Self>::real("elevation_measured", |m| &mut m.elevation_measured).input().of_type("Angle").range(-1e3, 1e3)
                .describe("Measured elevation angle (from ElevationDrive.angle)"),
            Var::<Self>::real("elevation_rate_measured", |m| &mut m.elevation_rate_measured).input().of_type("AngularVelocity").range(-100.0, 100.0)
                .describe("Measured elevation rate (from ElevationDrive.rate; unused by the proportional law)"),
            Var::<Self>::real("elevation_voltage", |m| &mut m.elevation_voltage).output().of_type("Voltage").depends_on(EL_INPUTS)
                .describe("Elevation motor voltage command sat(K (demand - measured))"),
            Var::<Self>::real("elevation_error", |m| &mut m.elevation_error).output().of_type("Angle").depends_on(EL_INPUTS)
                .describe("Elevation error demand - measured"),
            Var::<Self>::real("elevation_error_deg", |m| &mut m.elevation_error_deg).output().unit("deg").depends_on(EL_INPUTS)
                .describe("Elevation error in degrees (as plotted in Fig 4.18)"),
            Var::<Self>::boolean("elevation_saturated", |m| &mut m.elevation_saturated).output().discrete().depends_on(EL_INPUTS)
                .describe("True while the voltage command is saturated"),
        ]
    }

    fn default_experiment() -> DefaultExperiment {
        DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 0.01, tolerance: None }
    }

    fn initialize(&mut self, _t0: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        self.evaluate();
        Ok(())
    }

    fn update_outputs(&mut self, _t: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        self.evaluate();
        Ok(())
    }

    fn do_step(&mut self, _t: f64, _h: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        // Algebraic law: outputs follow the inputs held over the step.
        self.evaluate();
        Ok(())
    }
}

fmi_export::export_fmu!(Controller);
