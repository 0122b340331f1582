//! `ElevationDrive` FMU: two BLDC motors (modelled as DC motors, eqs 4.35–4.36, Table 4.4)
//! geared 1686:1 to the aerostat's elevation axis, the combined state-space model of eq 4.43,
//! integrated exactly between communication points (zero-order hold on the inputs).
#![allow(non_snake_case)]

use drives::{ElevationDrive as Drive, ElevationDriveParams, ElevationState};
use fmi_export::{FmuModel, FmuVariables, Log, ModelError};
use serde::{Deserialize, Serialize};

/// The FMU's variables (fields) and state.
#[derive(Clone, Debug, Serialize, Deserialize, FmuVariables)]
#[fmu(
    identifier = "ElevationDrive",
    description = "Elevation drive of the solar aerostat: two geared DC motors, eq 4.43 of Greenhalgh (2017), exact ZOH integration",
    default_experiment(start = 0.0, stop = 120.0, step = 0.01),
    params = ElevationDriveParams,
)]
pub struct ElevationDrive {
    // parameters
    /// Gear ratio K_G motor:load (4.7.1)
    #[var(parameter, unit = "1", range = 1.0..=1e5, maps_to = gear_ratio)]
    pub gear_ratio: f64,
    /// Number of motors on the elevation axis (eq 4.37)
    #[var(parameter, unit = "1", range = 1.0..=8.0, maps_to = motor_count)]
    pub motor_count: f64,
    /// Aerostat inertia about the elevation axis J_2 (eq 4.29)
    #[var(parameter, unit = "kg.m2", range = 1.0..=1e10, maps_to = load_inertia)]
    pub load_inertia: f64,
    /// Viscous friction of the load b_2 (not given by the thesis)
    #[var(parameter, unit = "N.m.s/rad", range = 0.0..=1e10, maps_to = load_damping)]
    pub load_damping: f64,
    /// Supply limit: applied voltage is clipped to +-this (4.7.3)
    #[var(parameter, ty = Voltage, range = 1.0..=1000.0, maps_to = [supply_voltage, motor.rated_voltage])]
    pub supply_voltage: f64,
    /// Armature resistance R (Table 4.4)
    #[var(parameter, unit = "Ohm", range = 1e-6..=1e3, maps_to = motor.resistance)]
    pub motor_resistance: f64,
    /// Armature inductance L (Table 4.4)
    #[var(parameter, unit = "H", range = 1e-9..=10.0, maps_to = motor.inductance)]
    pub motor_inductance: f64,
    /// Motor torque constant K_m (Table 4.4)
    #[var(parameter, unit = "N.m/A", range = 1e-6..=1e3, maps_to = motor.torque_constant)]
    pub motor_torque_constant: f64,
    /// Back-emf constant K_e (equal to K_m in SI, eq 4.33)
    #[var(parameter, unit = "V.s/rad", range = 1e-6..=1e3, maps_to = motor.emf_constant)]
    pub motor_emf_constant: f64,
    /// Rotor inertia J_1 (Table 4.4)
    #[var(parameter, unit = "kg.m2", range = 0.0..=1e3, maps_to = motor.inertia)]
    pub motor_inertia: f64,
    /// Rotor viscous friction b_1 (Table 4.4, calculated value)
    #[var(parameter, unit = "N.m.s/rad", range = 0.0..=1e3, maps_to = motor.damping)]
    pub motor_damping: f64,
    /// Elevation angle at the start time (default: the array on the Sun at the operating point, physics_core::operating_point)
    #[var(parameter, ty = Angle, range = -10.0..=10.0, start = physics_core::operating_point::ELEVATION)]
    pub initial_angle: f64,
    /// Elevation rate at the start time
    #[var(parameter, ty = AngularVelocity, range = -1.0..=1.0)]
    pub initial_rate: f64,
    // inputs
    /// Commanded motor voltage (clipped to the supply)
    #[var(input, ty = Voltage, range = -1e4..=1e4)]
    pub voltage: f64,
    /// External torque on the load, positive in +angle direction (eq 4.43; Table 4.3)
    #[var(input, ty = Torque, range = -1e7..=1e7)]
    pub disturbance_torque: f64,
    // outputs
    /// Elevation angle of the aerostat theta_2
    #[var(output, ty = Angle, depends_on = [])]
    pub angle: f64,
    /// Elevation rate omega_2
    #[var(output, ty = AngularVelocity, depends_on = [])]
    pub rate: f64,
    /// Armature current of each motor
    #[var(output, ty = Current, depends_on = [])]
    pub current: f64,
    /// Motor shaft speed omega_1 = K_G omega_2 (eq 4.41)
    #[var(output, ty = AngularVelocity, depends_on = [])]
    pub motor_speed: f64,
    /// Torque of each motor K_m i (eq 4.34)
    #[var(output, ty = Torque, depends_on = [])]
    pub motor_torque: f64,
    /// Voltage applied after the supply limit
    #[var(output, ty = Voltage, depends_on = [voltage])]
    pub applied_voltage: f64,
    /// Electrical power drawn by all motors n v i
    #[var(output, ty = Power, depends_on = [voltage])]
    pub electrical_power: f64,
    /// Electrical energy drawn since the start time (exact for ZOH inputs to first order in the step)
    #[var(output, unit = "J", depends_on = [])]
    pub electrical_energy: f64,
    // fault inputs (scenario events)
    /// Number of motors lost (disconnected: no torque, no current) from the next step; 0 = none
    #[var(input, discrete, range = 0..=8)]
    pub lost_motors: i32,
    // internal
    drive: Option<Drive>,
}

impl ElevationDrive {
    fn params(&self) -> ElevationDriveParams {
        self.mapped_params()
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
    fn initialize(&mut self, _t0: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        let p = self.params();
        p.validate().map_err(ModelError::Error)?;
        self.drive =
            Some(Drive::new(p, ElevationState { angle: self.initial_angle, rate: self.initial_rate, current: 0.0 }));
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
        if !(h.is_finite() && h > 0.0) {
            return Err(ModelError::Discard(format!("communication step {h} s must be positive and finite")));
        }
        if h > MAX_STEP {
            return Err(ModelError::Discard(format!(
                "communicationStepSize = {h:e} s is longer than the {MAX_STEP:e} s up to which the exact discretisation is computed"
            )));
        }
        let Some(d) = self.drive.as_mut() else {
            return Err(ModelError::Error("the drive is not initialized".into()));
        };
        let lost = self.lost_motors.max(0) as u32;
        if lost != d.lost_motors() {
            log.event(&format!("{lost} motor(s) lost"));
            d.set_lost_motors(lost);
        }
        let p0 = d.electrical_power(d.applied_voltage(v));
        let was_clipped = d.clipped();
        let va = d.step(h, v, tau);
        // logged when clipping starts (a message per clipped step would allocate every step)
        if va != v && !was_clipped {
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
