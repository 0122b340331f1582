//! `ElevationDrive` FMU: two BLDC motors (modelled as DC motors, eqs 4.35–4.36, Table 4.4)
//! geared 1686:1 to the aerostat's elevation axis, the combined state-space model of eq 4.43,
//! integrated exactly between communication points (zero-order hold on the inputs).
#![allow(non_snake_case)]

use drives::{DcMotor, ElevationDrive as Drive, ElevationDriveParams, ElevationState};
use fmi_export::{FmuModel, Log, ModelError, Var};
use fmi_export::model_description::DefaultExperiment;
use serde::{Deserialize, Serialize};

/// The FMU's variables (fields) and state.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ElevationDrive {
    // parameters
    pub gear_ratio: f64,
    pub motor_count: f64,
    pub load_inertia: f64,
    pub load_damping: f64,
    pub supply_voltage: f64,
    pub motor_resistance: f64,
    pub motor_inductance: f64,
    pub motor_torque_constant: f64,
    pub motor_emf_constant: f64,
    pub motor_inertia: f64,
    pub motor_damping: f64,
    pub initial_angle: f64,
    pub initial_rate: f64,
    // inputs
    pub voltage: f64,
    pub disturbance_torque: f64,
    // outputs
    pub angle: f64,
    pub rate: f64,
    pub current: f64,
    pub motor_speed: f64,
    pub motor_torque: f64,
    pub applied_voltage: f64,
    pub electrical_power: f64,
    pub electrical_energy: f64,
    // internal
    drive: Option<Drive>,
}

impl Default for ElevationDrive {
    fn default() -> Self {
        let p = ElevationDriveParams::default();
        let m = p.motor;
        ElevationDrive {
            gear_ratio: p.gear_ratio,
            motor_count: p.motor_count,
            load_inertia: p.load_inertia,
            load_damping: p.load_damping,
            supply_voltage: p.supply_voltage,
            motor_resistance: m.resistance,
            motor_inductance: m.inductance,
            motor_torque_constant: m.torque_constant,
            motor_emf_constant: m.emf_constant,
            motor_inertia: m.inertia,
            motor_damping: m.damping,
            initial_angle: 0.0,
            initial_rate: 0.0,
            voltage: 0.0,
            disturbance_torque: 0.0,
            angle: 0.0,
            rate: 0.0,
            current: 0.0,
            motor_speed: 0.0,
            motor_torque: 0.0,
            applied_voltage: 0.0,
            electrical_power: 0.0,
            electrical_energy: 0.0,
            drive: None,
        }
    }
}

impl ElevationDrive {
    fn params(&self) -> ElevationDriveParams {
        ElevationDriveParams {
            motor: DcMotor {
                resistance: self.motor_resistance,
                inductance: self.motor_inductance,
                torque_constant: self.motor_torque_constant,
                emf_constant: self.motor_emf_constant,
                inertia: self.motor_inertia,
                damping: self.motor_damping,
                rated_voltage: self.supply_voltage,
            },
            motor_count: self.motor_count,
            gear_ratio: self.gear_ratio,
            load_inertia: self.load_inertia,
            load_damping: self.load_damping,
            supply_voltage: self.supply_voltage,
        }
    }

    fn publish(&mut self) {
        let d = self.drive.as_ref().expect("initialized");
        self.angle = d.state.angle;
        self.rate = d.state.rate;
        self.current = d.state.current;
        self.motor_speed = d.motor_speed();
        self.motor_torque = d.motor_torque();
        self.applied_voltage = d.applied_voltage(self.voltage);
        self.electrical_power = d.electrical_power(self.applied_voltage);
    }
}

impl FmuModel for ElevationDrive {
    const MODEL_IDENTIFIER: &'static str = "ElevationDrive";
    const DESCRIPTION: &'static str =
        "Elevation drive of the solar aerostat: two geared DC motors, eq 4.43 of Greenhalgh (2017), exact ZOH integration";

    fn variables() -> Vec<Var<Self>> {
        vec![
            Var::<Self>::real("gear_ratio", |m| &mut m.gear_ratio).parameter().unit("1").range(1.0, 1e5)
                .describe("Gear ratio K_G motor:load (4.7.1)"),
            Var::<Self>::real("motor_count", |m| &mut m.motor_count).parameter().unit("1").range(1.0, 8.0)
                .describe("Number of motors on the elevation axis (eq 4.37)"),
            Var::<Self>::real("load_inertia", |m| &mut m.load_inertia).parameter().unit("kg.m2").range(1.0, 1e10)
                .describe("Aerostat inertia about the elevation axis J_2 (eq 4.29)"),
            Var::<Self>::real("load_damping", |m| &mut m.load_damping).parameter().unit("N.m.s/rad").range(0.0, 1e10)
                .describe("Viscous friction of the load b_2 (not given by the thesis)"),
            Var::<Self>::real("supply_voltage", |m| &mut m.supply_voltage).parameter().of_type("Voltage").range(1.0, 1000.0)
                .describe("Supply limit: applied voltage is clipped to +-this (4.7.3)"),
            Var::<Self>::real("motor_resistance", |m| &mut m.motor_resistance).parameter().unit("Ohm").range(1e-6, 1e3)
                .describe("Armature resistance R (Table 4.4)"),
            Var::<Self>::real("motor_inductance", |m| &mut m.motor_inductance).parameter().unit("H").range(1e-9, 10.0)
                .describe("Armature inductance L (Table 4.4)"),
            Var::<Self>::real("motor_torque_constant", |m| &mut m.motor_torque_constant).parameter().unit("N.m/A").range(1e-6, 1e3)
                .describe("Motor torque constant K_m (Table 4.4)"),
            Var::<Self>::real("motor_emf_constant", |m| &mut m.motor_emf_constant).parameter().unit("V.s/rad").range(1e-6, 1e3)
                .describe("Back-emf constant K_e (equal to K_m in SI, eq 4.33)"),
            Var::<Self>::real("motor_inertia", |m| &mut m.motor_inertia).parameter().unit("kg.m2").range(0.0, 1e3)
                .describe("Rotor inertia J_1 (Table 4.4)"),
            Var::<Self>::real("motor_damping", |m| &mut m.motor_damping).parameter().unit("N.m.s/rad").range(0.0, 1e3)
                .describe("Rotor viscous friction b_1 (Table 4.4, calculated value)"),
            Var::<Self>::real("initial_angle", |m| &mut m.initial_angle).parameter().of_type("Angle").range(-10.0, 10.0)
                .describe("Elevation angle at the start time"),
            Var::<Self>::real("initial_rate", |m| &mut m.initial_rate).parameter().of_type("AngularVelocity").range(-1.0, 1.0)
                .describe("Elevation rate at the start time"),
            Var::<Self>::real("voltage", |m| &mut m.voltage).input().of_type("Voltage").range(-1e4, 1e4)
                .describe("Commanded motor voltage (clipped to the supply)"),
            Var::<Self>::real("disturbance_torque", |m| &mut m.disturbance_torque).input().of_type("Torque").range(-1e7, 1e7)
                .describe("External torque on the load, positive in +angle direction (eq 4.43; Table 4.3)"),
            Var::<Self>::real("angle", |m| &mut m.angle).output().of_type("Angle").depends_on(&[])
                .describe("Elevation angle of the aerostat theta_2"),
            Var::<Self>::real("rate", |m| &mut m.rate).output().of_type("AngularVelocity").depends_on(&[])
                .describe("Elevation rate omega_2"),
            Var::<Self>::real("current", |m| &mut m.current).output().of_type("Current").depends_on(&[])
                .describe("Armature current of each motor"),
            Var::<Self>::real("motor_speed", |m| &mut m.motor_speed).output().of_type("AngularVelocity").depends_on(&[])
                .describe("Motor shaft speed omega_1 = K_G omega_2 (eq 4.41)"),
            Var::<Self>::real("motor_torque", |m| &mut m.motor_torque).output().of_type("Torque").depends_on(&[])
                .describe("Torque of each motor K_m i (eq 4.34)"),
            Var::<Self>::real("applied_voltage", |m| &mut m.applied_voltage).output().of_type("Voltage").depends_on(&["voltage"])
                .describe("Voltage applied after the supply limit"),
            Var::<Self>::real("electrical_power", |m| &mut m.electrical_power).output().of_type("Power").depends_on(&["voltage"])
                .describe("Electrical power drawn by all motors n v i"),
            Var::<Self>::real("electrical_energy", |m| &mut m.electrical_energy).output().unit("J").depends_on(&[])
                .describe("Electrical energy drawn since the start time (exact for ZOH inputs to first order in the step)"),
        ]
    }

    fn default_experiment() -> DefaultExperiment {
        DefaultExperiment { start_time: 0.0, stop_time: 120.0, step_size: 0.01, tolerance: None }
    }

    fn initialize(&mut self, _t0: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        let p = self.params();
        p.validate().map_err(ModelError::Error)?;
        self.drive = Some(Drive::new(
            p,
            ElevationState { angle: self.initial_angle, rate: self.initial_rate, current: 0.0 },
        ));
        self.electrical_energy = 0.0;
        self.publish();
        Ok(())
    }

    fn update_outputs(&mut self, _t: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        if self.drive.is_none() {
            return Err(ModelError::Error("the drive is not initialized".into()));
        }
        self.publish();
        Ok(())
    }

    /// The internal drive: built from the declared parameters, and finite.
    fn validate_state(&self) -> Result<(), ModelError> {
        let Some(d) = &self.drive else { return Ok(()) };
        if d.params != self.params() {
            return Err(ModelError::Error("internal drive parameters differ from the declared parameters".into()));
        }
        let s = &d.state;
        match [("angle", s.angle), ("rate", s.rate), ("current", s.current)].into_iter().find(|(_, x)| !x.is_finite()) {
            Some((n, x)) => Err(ModelError::Error(format!("internal drive state {n} = {x}"))),
            None => Ok(()),
        }
    }

    fn do_step(&mut self, _t: f64, h: f64, log: &mut dyn Log) -> Result<(), ModelError> {
        let (v, tau) = (self.voltage, self.disturbance_torque);
        if h > MAX_STEP {
            return Err(ModelError::Discard(format!(
                "communicationStepSize = {h:e} s is longer than the {MAX_STEP:e} s up to which the exact discretisation is computed"
            )));
        }
        let Some(d) = self.drive.as_mut() else {
            return Err(ModelError::Error("the drive is not initialized".into()));
        };
        let p0 = d.electrical_power(d.applied_voltage(v));
        let va = d.step(h, v, tau);
        if va != v {
            log.event(&format!("voltage command {v} V clipped to the supply {va} V"));
        }
        let p1 = d.electrical_power(va);
        // trapezium rule on the power over the step
        self.electrical_energy += 0.5 * (p0 + p1) * h;
        self.publish();
        if !(self.angle.is_finite() && self.rate.is_finite() && self.current.is_finite()) {
            return Err(ModelError::Error("state became non-finite".into()));
        }
        Ok(())
    }
}

/// Longest communication step (s, ≈ 32 years): the exact discretisation e^{A h} is computed by
/// scaling and squaring, which does not terminate when A h nears overflow (h ≈ 1e47 s).
pub const MAX_STEP: f64 = 1e9;

fmi_export::export_fmu!(ElevationDrive);
