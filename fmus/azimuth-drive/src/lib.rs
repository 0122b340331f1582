//! `AzimuthDrive` FMU: rotation θ_a of the aerostat about the tether axis (inertia 3.21e7 kg m²,
//! thesis 4.5.1), either by the ideal torque actuator of Fig 4.21 (`mode` 0) or by two opposing
//! ducted fans and a reaction wheel with the torque allocation of Fig 4.36 and the unloading rule
//! of 4.8.4 (`mode` 1). The physics is in the `drives` crate (`drives::azimuth`).
#![allow(non_snake_case)]

use drives::{AzimuthDrive as Drive, AzimuthDriveParams, AzimuthMode, AzimuthState, FanState};
use fmi_export::{FmuModel, FmuVariables, Log, ModelError};
use serde::{Deserialize, Serialize};

/// The FMU's variables (fields) and state.
#[derive(Clone, Debug, Serialize, Deserialize, FmuVariables)]
#[fmu(
    identifier = "AzimuthDrive",
    description = "Azimuth drive of the solar aerostat: ideal torque (Fig 4.21) or two ducted fans + reaction wheel with the allocation of Fig 4.36 (Greenhalgh 2017, 4.3, 4.8); exact ZOH on 1 ms internal steps",
    default_experiment(start = 0.0, stop = 60.0, step = 0.01),
    params = AzimuthDriveParams,
)]
pub struct AzimuthDrive {
    // parameters: aerostat
    /// 0: pure torque, applied torque = demand (Fig 4.21); 1: two fans + reaction wheel (4.8.2-4.8.4)
    #[var(parameter, enumeration = DriveMode, start = DriveMode::FansAndWheel)]
    pub mode: i32,
    /// Aerostat inertia about the tether axis J (4.5.1)
    #[var(parameter, unit = "kg.m2", range = 1.0..=1e12, maps_to = inertia)]
    pub inertia: f64,
    /// Viscous damping of the aerostat's azimuth rotation b (0 in Fig 4.21)
    #[var(parameter, unit = "N.m.s/rad", range = 0.0..=1e12, maps_to = damping)]
    pub damping: f64,
    /// Azimuth angle theta_a at the start time (default: the array on the Sun at the operating point, physics_core::operating_point)
    #[var(parameter, ty = Angle, range = -1e3..=1e3, start = physics_core::operating_point::AZIMUTH)]
    pub initial_azimuth: f64,
    /// Azimuth rate at the start time
    #[var(parameter, ty = AngularVelocity, range = -10.0..=10.0)]
    pub initial_rate: f64,
    /// Reaction wheel speed relative to the aerostat at the start time (mode 1)
    #[var(parameter, unit = "rad/s", range = -100.0..=100.0)]
    pub initial_wheel_speed: f64,
    /// Internal step of the drive electronics and exact-ZOH integration (mode 1)
    #[var(parameter, unit = "s", range = 1e-6..=1.0, maps_to = internal_step)]
    pub internal_step: f64,
    // parameters: wheel
    /// Reaction wheel inertia (4.8.3); the motor rotor inertia is added
    #[var(parameter, unit = "kg.m2", range = 1e-6..=1e6, maps_to = wheel.wheel_inertia)]
    pub wheel_inertia: f64,
    /// Wheel motor supply: voltage clipped to +-this (Fig 4.35)
    #[var(parameter, ty = Voltage, range = 1.0..=1e4, maps_to = [wheel.supply_voltage, wheel.motor.rated_voltage])]
    pub wheel_supply_voltage: f64,
    /// Wheel motor peak torque; the drive limits the current to this / K_m (Table 4.6, 4.8.4)
    #[var(parameter, ty = Torque, range = 1e-3..=1e6, maps_to = wheel.peak_torque)]
    pub wheel_peak_torque: f64,
    /// Wheel speed at which it counts as saturated and is unloaded (150 rpm, 4.8.3-4.8.4)
    #[var(parameter, unit = "rad/s", range = 1e-3..=1e4, maps_to = wheel.max_speed)]
    pub wheel_max_speed: f64,
    /// Speed below which an unloading wheel counts as stopped and restarts (4.8.4)
    #[var(parameter, unit = "rad/s", range = 0.0..=1e4, maps_to = wheel.stop_speed)]
    pub wheel_stop_speed: f64,
    /// Wheel motor armature resistance R (Table 4.6)
    #[var(parameter, unit = "Ohm", range = 1e-6..=1e3, maps_to = wheel.motor.resistance)]
    pub wheel_motor_resistance: f64,
    /// Wheel motor armature inductance L (Table 4.6)
    #[var(parameter, unit = "H", range = 1e-9..=10.0, maps_to = wheel.motor.inductance)]
    pub wheel_motor_inductance: f64,
    /// Wheel motor torque constant K_m (Table 4.6)
    #[var(parameter, unit = "N.m/A", range = 1e-6..=1e3, maps_to = wheel.motor.torque_constant)]
    pub wheel_motor_torque_constant: f64,
    /// Wheel motor back-emf constant (= K_m in SI)
    #[var(parameter, unit = "V.s/rad", range = 1e-6..=1e3, maps_to = wheel.motor.emf_constant)]
    pub wheel_motor_emf_constant: f64,
    /// Wheel motor rotor inertia (Table 4.6)
    #[var(parameter, unit = "kg.m2", range = 0.0..=1e3, maps_to = wheel.motor.inertia)]
    pub wheel_motor_inertia: f64,
    /// Wheel motor viscous friction b (Table 4.6)
    #[var(parameter, unit = "N.m.s/rad", range = 0.0..=1e3, maps_to = wheel.motor.damping)]
    pub wheel_motor_damping: f64,
    // parameters: fans
    /// Fan motor armature resistance R (Table 4.5)
    #[var(parameter, unit = "Ohm", range = 1e-6..=1e3, maps_to = fan.motor.resistance)]
    pub fan_motor_resistance: f64,
    /// Fan motor armature inductance L (Table 4.5)
    #[var(parameter, unit = "H", range = 1e-9..=10.0, maps_to = fan.motor.inductance)]
    pub fan_motor_inductance: f64,
    /// Fan motor torque constant K_m (Table 4.5)
    #[var(parameter, unit = "N.m/A", range = 1e-6..=1e3, maps_to = fan.motor.torque_constant)]
    pub fan_motor_torque_constant: f64,
    /// Fan motor back-emf constant (= K_m in SI)
    #[var(parameter, unit = "V.s/rad", range = 1e-6..=1e3, maps_to = fan.motor.emf_constant)]
    pub fan_motor_emf_constant: f64,
    /// Fan motor rotor inertia (Table 4.5)
    #[var(parameter, unit = "kg.m2", range = 1e-9..=1e3, maps_to = fan.motor.inertia)]
    pub fan_motor_inertia: f64,
    /// Fan motor loss factor b (Table 4.5)
    #[var(parameter, unit = "N.m.s/rad", range = 0.0..=1e3, maps_to = fan.motor.damping)]
    pub fan_motor_damping: f64,
    /// Propeller load as extra loss on the motor shaft: b + this = 184.5 N m / 1600 rpm (4.8.2.2)
    #[var(parameter, unit = "N.m.s/rad", range = 0.0..=1e3, maps_to = fan.load_damping)]
    pub fan_load_damping: f64,
    /// Propeller inertia reflected to the motor shaft (not given by the thesis: 0)
    #[var(parameter, unit = "kg.m2", range = 0.0..=1e4, maps_to = fan.load_inertia)]
    pub fan_load_inertia: f64,
    /// Gear ratio motor:propeller (83:10, 4.8.2.2)
    #[var(parameter, unit = "1", range = 1e-3..=1e3, maps_to = fan.gear_ratio)]
    pub fan_gear_ratio: f64,
    /// Fan motor supply: PID output clipped to [0, this] (forward rotation only; Table 4.5)
    #[var(parameter, ty = Voltage, range = 1.0..=1e4, maps_to = [fan.supply_voltage, fan.motor.rated_voltage])]
    pub fan_supply_voltage: f64,
    /// Fan drive armature current limit; 0 = none (the thesis gives none)
    #[var(parameter, ty = Current, range = 0.0..=1e5, maps_to = fan.current_limit)]
    pub fan_current_limit: f64,
    /// Lowest running propeller speed, 60 % of the maximum (120 rpm, 4.8.2.2)
    #[var(parameter, unit = "rad/s", range = 0.0..=1e3, maps_to = fan.min_speed)]
    pub fan_min_speed: f64,
    /// Highest propeller speed set-point (200 rpm, 4.8.2.1)
    #[var(parameter, unit = "rad/s", range = 1e-3..=1e3, maps_to = fan.max_speed)]
    pub fan_max_speed: f64,
    /// Moment arm of each fan's thrust about the tether axis (32.5 m)
    #[var(parameter, unit = "m", range = 1e-3..=1e3, maps_to = fan.moment_arm)]
    pub fan_moment_arm: f64,
    /// Propeller radius r (3.45 m, 4.8.2.1)
    #[var(parameter, unit = "m", range = 1e-3..=100.0, maps_to = fan.propeller.radius)]
    pub propeller_radius: f64,
    /// Air density in the thrust law of eq 4.49 (0.674, the thesis' value at altitude)
    #[var(parameter, unit = "kg/m3", range = 1e-6..=2.0, maps_to = fan.propeller.air_density)]
    pub air_density: f64,
    /// c1 of eq 4.48, C_T = c1 - c0/omega (0.322)
    #[var(parameter, unit = "1", range = 1e-6..=10.0, maps_to = fan.propeller.ct_constant)]
    pub thrust_coefficient_constant: f64,
    /// c0 of eq 4.48, C_T = c1 - c0/omega (4.020 rad/s)
    #[var(parameter, unit = "rad/s", range = 0.0..=1e3, maps_to = fan.propeller.ct_inverse_speed)]
    pub thrust_coefficient_speed: f64,
    /// Fan speed PID proportional gain on the motor-shaft speed error (Fig 4.33)
    #[var(parameter, unit = "V.s/rad", range = 0.0..=1e4, maps_to = fan.pid.kp)]
    pub fan_kp: f64,
    /// Fan speed PID integral gain
    #[var(parameter, unit = "V/rad", range = 0.0..=1e6, maps_to = fan.pid.ki)]
    pub fan_ki: f64,
    /// Fan speed PID derivative gain (on the measured speed, filtered)
    #[var(parameter, unit = "V.s2/rad", range = 0.0..=1e3, maps_to = fan.pid.kd)]
    pub fan_kd: f64,
    /// Time constant of the PID derivative filter
    #[var(parameter, unit = "s", range = 0.0..=10.0, maps_to = fan.pid.derivative_filter)]
    pub fan_derivative_filter: f64,
    // parameters: allocation
    /// Demand below which the wheel alone acts (110 N m, Fig 4.36)
    #[var(parameter, ty = Torque, range = 0.0..=1e6, maps_to = allocation.wheel_only_below)]
    pub wheel_only_below: f64,
    /// Demand above which the fans alone act (220 N m, Fig 4.36)
    #[var(parameter, ty = Torque, range = 0.0..=1e6, maps_to = allocation.fans_only_above)]
    pub fans_only_above: f64,
    // inputs
    /// Azimuth torque the controller asks for, positive in +theta_a
    #[var(input, ty = Torque, range = -1e9..=1e9)]
    pub torque_demand: f64,
    /// External torque on the aerostat about the tether axis, positive in +theta_a
    #[var(input, ty = Torque, range = -1e9..=1e9)]
    pub disturbance_torque: f64,
    // outputs
    /// Azimuth theta_a: rotation of the aerostat about the tether axis (not wrapped)
    #[var(output, ty = Angle, depends_on = [])]
    pub azimuth: f64,
    /// Azimuth rate d theta_a/dt
    #[var(output, ty = AngularVelocity, depends_on = [])]
    pub azimuth_rate: f64,
    /// Total actuator torque on the aerostat (mode 0: the demand; mode 1: wheel reaction + fans)
    #[var(output, ty = Torque, depends_on = [torque_demand])]
    pub applied_torque: f64,
    /// Reaction wheel speed relative to the aerostat (0 in mode 0)
    #[var(output, unit = "rad/s", depends_on = [])]
    pub wheel_speed: f64,
    /// Angular momentum stored in the wheel relative to the aerostat
    #[var(output, unit = "N.m.s", depends_on = [])]
    pub wheel_momentum: f64,
    /// Wheel saturated and being stopped (4.8.4)
    #[var(output, depends_on = [])]
    pub wheel_unloading: bool,
    /// Propeller speed of fan 1 (thrust turns the aerostat in +theta_a)
    #[var(output, unit = "rad/s", depends_on = [])]
    pub fan1_speed: f64,
    /// Propeller speed of fan 2 (thrust turns the aerostat in -theta_a)
    #[var(output, unit = "rad/s", depends_on = [])]
    pub fan2_speed: f64,
    /// Thrust of fan 1 (eq 4.49)
    #[var(output, unit = "N", depends_on = [])]
    pub fan1_thrust: f64,
    /// Thrust of fan 2 (eq 4.49)
    #[var(output, unit = "N", depends_on = [])]
    pub fan2_thrust: f64,
    /// Electrical power of the wheel motor v i (negative when regenerating)
    #[var(output, ty = Power, depends_on = [])]
    pub wheel_power: f64,
    /// Electrical power of fan 1's motor v i
    #[var(output, ty = Power, depends_on = [])]
    pub fan1_power: f64,
    /// Electrical power of fan 2's motor v i
    #[var(output, ty = Power, depends_on = [])]
    pub fan2_power: f64,
    /// Sum of the three actuator powers (0 in mode 0)
    #[var(output, ty = Power, depends_on = [])]
    pub total_power: f64,
    /// Electrical energy drawn by the actuators since the start time
    #[var(output, unit = "J", depends_on = [])]
    pub energy: f64,
    // further outputs
    /// Reaction torque of the wheel on the aerostat -(K_m i - b omega_w)
    #[var(output, ty = Torque, depends_on = [])]
    pub wheel_torque: f64,
    /// Torque of the two fans on the aerostat
    #[var(output, ty = Torque, depends_on = [])]
    pub fan_torque: f64,
    /// Wheel motor voltage applied over the last internal step
    #[var(output, ty = Voltage, depends_on = [])]
    pub wheel_voltage: f64,
    /// Wheel motor armature current
    #[var(output, ty = Current, depends_on = [])]
    pub wheel_current: f64,
    /// Propeller speed set-point of fan 1 from the allocation
    #[var(output, unit = "rad/s", depends_on = [])]
    pub fan1_setpoint: f64,
    /// Propeller speed set-point of fan 2 from the allocation
    #[var(output, unit = "rad/s", depends_on = [])]
    pub fan2_setpoint: f64,
    /// Fan 1 motor armature current
    #[var(output, ty = Current, depends_on = [])]
    pub fan1_current: f64,
    /// Fan 2 motor armature current
    #[var(output, ty = Current, depends_on = [])]
    pub fan2_current: f64,
    /// Number of wheel unloading cycles started
    #[var(output, depends_on = [])]
    pub unload_count: i32,
    // fault inputs (scenario events)
    /// Fan 1 failed: seized, no thrust, no power, from the next step (mode 1; default false)
    #[var(input, discrete)]
    pub fan1_failed: bool,
    /// Fan 2 failed: seized, no thrust, no power, from the next step (mode 1; default false)
    #[var(input, discrete)]
    pub fan2_failed: bool,
    // internal
    #[serde(with = "drive_state")]
    drive: Option<Drive>,
}

/// `mode`: the actuator of the azimuth drive.
#[derive(Clone, Copy, Debug, PartialEq, Eq, fmi_export::FmuEnum)]
pub enum DriveMode {
    /// The ideal torque actuator of Fig 4.21: applied torque = demand.
    PureTorque = 0,
    /// Two ducted fans and a reaction wheel (4.8.2–4.8.4).
    FansAndWheel = 1,
}

/// Most internal steps one `fmi2DoStep` may take in mode 1 (≈ 0.3 s of computing; 1000 s of
/// simulated time at the default 1 ms internal step); longer steps are discarded with the
/// largest step that fits.
pub const STEP_WORK: fmi_export::WorkBound = fmi_export::WorkBound::new(1.0e6, "internal steps");

/// Longest communication step (s, ≈ 32 years; mode 0 with damping): the exact discretisation
/// e^{A h} is computed by scaling and squaring, which does not terminate when A h nears overflow.
pub const MAX_STEP: f64 = 1e9;

/// The drive is saved as (parameters, state, last allocation) only: its cached discretisations
/// are rebuilt on the next step, so a serialized state cannot carry a corrupt cache.
mod drive_state {
    use drives::{AzimuthCommand, AzimuthDrive as Drive, AzimuthDriveParams, AzimuthState};
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(d: &Option<Drive>, s: S) -> Result<S::Ok, S::Error> {
        d.as_ref().map(|d| (d.params, d.state, d.command)).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Drive>, D::Error> {
        let v: Option<(AzimuthDriveParams, AzimuthState, AzimuthCommand)> = Deserialize::deserialize(d)?;
        Ok(v.map(|(p, s, c)| {
            let mut drive = Drive::new(p, s);
            drive.command = c;
            drive
        }))
    }
}

impl AzimuthDrive {
    /// The physics parameters from the FMU parameters: the `maps_to` fields copied by the derive
    /// ([`AzimuthDrive::write_params`]), the mode converted here.
    pub fn params(&self) -> Result<AzimuthDriveParams, String> {
        let mut p = self.mapped_params();
        p.mode = match fmi_export::mode("mode", self.mode)? {
            DriveMode::PureTorque => AzimuthMode::PureTorque,
            DriveMode::FansAndWheel => AzimuthMode::FansAndWheel,
        };
        p.validate()?;
        Ok(p)
    }

    /// The physics object (after initialization).
    pub fn drive(&self) -> Option<&Drive> {
        self.drive.as_ref()
    }

    fn publish(&mut self) {
        let d = self.drive.as_ref().expect("initialized");
        let s = &d.state;
        self.azimuth = s.azimuth;
        self.azimuth_rate = s.rate;
        self.energy = s.energy;
        match d.params.mode {
            AzimuthMode::PureTorque => {
                self.applied_torque = self.torque_demand;
                self.wheel_torque = 0.0;
                self.fan_torque = 0.0;
            }
            AzimuthMode::FansAndWheel => {
                let f = &d.params.fan;
                self.wheel_torque = d.wheel_torque();
                self.fan_torque = d.fan_torque();
                self.applied_torque = self.wheel_torque + self.fan_torque;
                self.wheel_speed = s.wheel_speed;
                self.wheel_momentum = d.wheel_momentum();
                self.wheel_unloading = s.unloading;
                self.wheel_voltage = s.wheel_voltage;
                self.wheel_current = s.wheel_current;
                let [t1, t2] = d.fan_thrusts();
                self.fan1_thrust = t1;
                self.fan2_thrust = t2;
                self.fan1_speed = s.fans[0].propeller_speed(f);
                self.fan2_speed = s.fans[1].propeller_speed(f);
                self.fan1_current = s.fans[0].current;
                self.fan2_current = s.fans[1].current;
                self.fan1_setpoint = d.command.fan1_setpoint;
                self.fan2_setpoint = d.command.fan2_setpoint;
                let [pw, p1, p2] = d.powers();
                self.wheel_power = pw;
                self.fan1_power = p1;
                self.fan2_power = p2;
                self.total_power = pw + p1 + p2;
                self.unload_count = s.unload_count.min(i32::MAX as u32) as i32;
            }
        }
    }
}

impl FmuModel for AzimuthDrive {
    fn initialize(&mut self, _t0: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        let p = self.params().map_err(ModelError::Error)?;
        let mut state = AzimuthState {
            azimuth: self.initial_azimuth,
            rate: self.initial_rate,
            fans: [FanState::default(); 2],
            ..Default::default()
        };
        if p.mode == AzimuthMode::FansAndWheel {
            state.wheel_speed = self.initial_wheel_speed;
        }
        self.drive = Some(Drive::new(p, state));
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

    /// The internal drive: built from the same parameters as the declared ones, and finite.
    fn validate_state(&self) -> Result<(), ModelError> {
        let Some(d) = &self.drive else { return Ok(()) };
        let p = self.params().map_err(ModelError::Error)?;
        if d.params != p {
            return Err(ModelError::Error("internal drive parameters differ from the declared parameters".into()));
        }
        let s = &d.state;
        let mut values = vec![
            ("azimuth", s.azimuth),
            ("rate", s.rate),
            ("wheel_speed", s.wheel_speed),
            ("wheel_current", s.wheel_current),
            ("wheel_voltage", s.wheel_voltage),
            ("energy", s.energy),
        ];
        for f in &s.fans {
            values.extend([
                ("fan motor_speed", f.motor_speed),
                ("fan current", f.current),
                ("fan integral", f.integral),
                ("fan derivative", f.derivative),
                ("fan voltage", f.voltage),
            ]);
        }
        match values.into_iter().find(|(_, x)| !x.is_finite()) {
            Some((n, x)) => Err(ModelError::Error(format!("internal drive state {n} = {x}"))),
            None => Ok(()),
        }
    }

    fn do_step(&mut self, _t: f64, h: f64, log: &mut dyn Log) -> Result<(), ModelError> {
        let (tau, dist) = (self.torque_demand, self.disturbance_torque);
        if !(tau.is_finite() && dist.is_finite()) {
            return Err(ModelError::Error(format!("non-finite input: torque_demand {tau}, disturbance_torque {dist}")));
        }
        let Some(d) = self.drive.as_mut() else {
            return Err(ModelError::Error("the drive is not initialized".into()));
        };
        if d.params.mode == AzimuthMode::FansAndWheel {
            // Bounded work, checked before any of it is done.
            STEP_WORK.check_step(h, 1.0 / d.params.internal_step)?;
        } else if h > MAX_STEP {
            return Err(ModelError::Discard(format!(
                "communicationStepSize = {h:e} s is longer than the {MAX_STEP:e} s up to which the exact discretisation is computed"
            )));
        }
        d.check_step(h).map_err(ModelError::Discard)?;
        let failed = [self.fan1_failed, self.fan2_failed];
        if failed != d.failed_fans() {
            log.event(&format!("fan 1 failed: {}, fan 2 failed: {}", failed[0], failed[1]));
        }
        d.set_failed_fans(failed);
        let (was_unloading, n0) = (d.state.unloading, d.state.unload_count);
        d.step(h, tau, dist);
        if d.state.unload_count != n0 {
            log.event(&format!("reaction wheel saturated at {:.3} rad/s: unloading", d.state.wheel_speed));
        } else if was_unloading && !d.state.unloading {
            log.event("reaction wheel stopped: restarting");
        }
        self.publish();
        if !(self.azimuth.is_finite() && self.azimuth_rate.is_finite() && self.applied_torque.is_finite()) {
            // e.g. a pure-torque step so long that theta_a overflows: the instance is intact
            return Err(ModelError::Discard(format!("a step of {h} s makes the state non-finite")));
        }
        Ok(())
    }
}

fmi_export::export_fmu!(AzimuthDrive);
