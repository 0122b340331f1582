//! `AzimuthDrive` FMU: rotation θ_a of the aerostat about the tether axis (inertia 3.21e7 kg m²,
//! thesis 4.5.1), either by the ideal torque actuator of Fig 4.21 (`mode` 0) or by two opposing
//! ducted fans and a reaction wheel with the torque allocation of Fig 4.36 and the unloading rule
//! of 4.8.4 (`mode` 1). The physics is in the `drives` crate (`drives::azimuth`).
#![allow(non_snake_case)]

use drives::{
    AllocationParams, AzimuthDrive as Drive, AzimuthDriveParams, AzimuthMode, AzimuthState, DcMotor,
    FanParams, FanState, PidGains, Propeller, WheelParams,
};
use fmi_export::model_description::DefaultExperiment;
use fmi_export::{FmuModel, Log, ModelError, Var};
use serde::{Deserialize, Serialize};

/// The FMU's variables (fields) and state.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct AzimuthDrive {
    // parameters: aerostat
    pub mode: i32,
    pub inertia: f64,
    pub damping: f64,
    pub initial_azimuth: f64,
    pub initial_rate: f64,
    pub initial_wheel_speed: f64,
    pub internal_step: f64,
    // parameters: wheel
    pub wheel_inertia: f64,
    pub wheel_supply_voltage: f64,
    pub wheel_peak_torque: f64,
    pub wheel_max_speed: f64,
    pub wheel_stop_speed: f64,
    pub wheel_motor_resistance: f64,
    pub wheel_motor_inductance: f64,
    pub wheel_motor_torque_constant: f64,
    pub wheel_motor_emf_constant: f64,
    pub wheel_motor_inertia: f64,
    pub wheel_motor_damping: f64,
    // parameters: fans
    pub fan_motor_resistance: f64,
    pub fan_motor_inductance: f64,
    pub fan_motor_torque_constant: f64,
    pub fan_motor_emf_constant: f64,
    pub fan_motor_inertia: f64,
    pub fan_motor_damping: f64,
    pub fan_load_damping: f64,
    pub fan_load_inertia: f64,
    pub fan_gear_ratio: f64,
    pub fan_supply_voltage: f64,
    pub fan_current_limit: f64,
    pub fan_min_speed: f64,
    pub fan_max_speed: f64,
    pub fan_moment_arm: f64,
    pub propeller_radius: f64,
    pub air_density: f64,
    pub thrust_coefficient_constant: f64,
    pub thrust_coefficient_speed: f64,
    pub fan_kp: f64,
    pub fan_ki: f64,
    pub fan_kd: f64,
    pub fan_derivative_filter: f64,
    // parameters: allocation
    pub wheel_only_below: f64,
    pub fans_only_above: f64,
    // inputs
    pub torque_demand: f64,
    pub disturbance_torque: f64,
    // outputs (the interface of issue 6)
    pub azimuth: f64,
    pub azimuth_rate: f64,
    pub applied_torque: f64,
    pub wheel_speed: f64,
    pub wheel_momentum: f64,
    pub wheel_unloading: bool,
    pub fan1_speed: f64,
    pub fan2_speed: f64,
    pub fan1_thrust: f64,
    pub fan2_thrust: f64,
    pub wheel_power: f64,
    pub fan1_power: f64,
    pub fan2_power: f64,
    pub total_power: f64,
    pub energy: f64,
    // further outputs
    pub wheel_torque: f64,
    pub fan_torque: f64,
    pub wheel_voltage: f64,
    pub wheel_current: f64,
    pub fan1_setpoint: f64,
    pub fan2_setpoint: f64,
    pub fan1_current: f64,
    pub fan2_current: f64,
    pub unload_count: i32,
    // internal
    #[serde(with = "drive_state")]
    drive: Option<Drive>,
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

impl Default for AzimuthDrive {
    fn default() -> Self {
        let p = AzimuthDriveParams::default();
        let (w, f, a) = (p.wheel, p.fan, p.allocation);
        AzimuthDrive {
            mode: 1,
            inertia: p.inertia,
            damping: p.damping,
            initial_azimuth: 0.0,
            initial_rate: 0.0,
            initial_wheel_speed: 0.0,
            internal_step: p.internal_step,
            wheel_inertia: w.wheel_inertia,
            wheel_supply_voltage: w.supply_voltage,
            wheel_peak_torque: w.peak_torque,
            wheel_max_speed: w.max_speed,
            wheel_stop_speed: w.stop_speed,
            wheel_motor_resistance: w.motor.resistance,
            wheel_motor_inductance: w.motor.inductance,
            wheel_motor_torque_constant: w.motor.torque_constant,
            wheel_motor_emf_constant: w.motor.emf_constant,
            wheel_motor_inertia: w.motor.inertia,
            wheel_motor_damping: w.motor.damping,
            fan_motor_resistance: f.motor.resistance,
            fan_motor_inductance: f.motor.inductance,
            fan_motor_torque_constant: f.motor.torque_constant,
            fan_motor_emf_constant: f.motor.emf_constant,
            fan_motor_inertia: f.motor.inertia,
            fan_motor_damping: f.motor.damping,
            fan_load_damping: f.load_damping,
            fan_load_inertia: f.load_inertia,
            fan_gear_ratio: f.gear_ratio,
            fan_supply_voltage: f.supply_voltage,
            fan_current_limit: f.current_limit,
            fan_min_speed: f.min_speed,
            fan_max_speed: f.max_speed,
            fan_moment_arm: f.moment_arm,
            propeller_radius: f.propeller.radius,
            air_density: f.propeller.air_density,
            thrust_coefficient_constant: f.propeller.ct_constant,
            thrust_coefficient_speed: f.propeller.ct_inverse_speed,
            fan_kp: f.pid.kp,
            fan_ki: f.pid.ki,
            fan_kd: f.pid.kd,
            fan_derivative_filter: f.pid.derivative_filter,
            wheel_only_below: a.wheel_only_below,
            fans_only_above: a.fans_only_above,
            torque_demand: 0.0,
            disturbance_torque: 0.0,
            azimuth: 0.0,
            azimuth_rate: 0.0,
            applied_torque: 0.0,
            wheel_speed: 0.0,
            wheel_momentum: 0.0,
            wheel_unloading: false,
            fan1_speed: 0.0,
            fan2_speed: 0.0,
            fan1_thrust: 0.0,
            fan2_thrust: 0.0,
            wheel_power: 0.0,
            fan1_power: 0.0,
            fan2_power: 0.0,
            total_power: 0.0,
            energy: 0.0,
            wheel_torque: 0.0,
            fan_torque: 0.0,
            wheel_voltage: 0.0,
            wheel_current: 0.0,
            fan1_setpoint: 0.0,
            fan2_setpoint: 0.0,
            fan1_current: 0.0,
            fan2_current: 0.0,
            unload_count: 0,
            drive: None,
        }
    }
}

impl AzimuthDrive {
    /// The physics parameters from the FMU parameters.
    pub fn params(&self) -> Result<AzimuthDriveParams, String> {
        let mode = match self.mode {
            0 => AzimuthMode::PureTorque,
            1 => AzimuthMode::FansAndWheel,
            m => return Err(format!("mode = {m}: must be 0 (pure torque) or 1 (fans + reaction wheel)")),
        };
        let p = AzimuthDriveParams {
            mode,
            inertia: self.inertia,
            damping: self.damping,
            internal_step: self.internal_step,
            wheel: WheelParams {
                motor: DcMotor {
                    resistance: self.wheel_motor_resistance,
                    inductance: self.wheel_motor_inductance,
                    torque_constant: self.wheel_motor_torque_constant,
                    emf_constant: self.wheel_motor_emf_constant,
                    inertia: self.wheel_motor_inertia,
                    damping: self.wheel_motor_damping,
                    rated_voltage: self.wheel_supply_voltage,
                },
                wheel_inertia: self.wheel_inertia,
                supply_voltage: self.wheel_supply_voltage,
                peak_torque: self.wheel_peak_torque,
                max_speed: self.wheel_max_speed,
                stop_speed: self.wheel_stop_speed,
            },
            fan: FanParams {
                motor: DcMotor {
                    resistance: self.fan_motor_resistance,
                    inductance: self.fan_motor_inductance,
                    torque_constant: self.fan_motor_torque_constant,
                    emf_constant: self.fan_motor_emf_constant,
                    inertia: self.fan_motor_inertia,
                    damping: self.fan_motor_damping,
                    rated_voltage: self.fan_supply_voltage,
                },
                load_damping: self.fan_load_damping,
                load_inertia: self.fan_load_inertia,
                gear_ratio: self.fan_gear_ratio,
                propeller: Propeller {
                    radius: self.propeller_radius,
                    air_density: self.air_density,
                    ct_constant: self.thrust_coefficient_constant,
                    ct_inverse_speed: self.thrust_coefficient_speed,
                },
                moment_arm: self.fan_moment_arm,
                supply_voltage: self.fan_supply_voltage,
                current_limit: self.fan_current_limit,
                min_speed: self.fan_min_speed,
                max_speed: self.fan_max_speed,
                pid: PidGains { kp: self.fan_kp, ki: self.fan_ki, kd: self.fan_kd, derivative_filter: self.fan_derivative_filter },
            },
            allocation: AllocationParams { wheel_only_below: self.wheel_only_below, fans_only_above: self.fans_only_above },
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
    const MODEL_IDENTIFIER: &'static str = "AzimuthDrive";
    const DESCRIPTION: &'static str = "Azimuth drive of the solar aerostat: ideal torque (Fig 4.21) or two ducted fans + reaction wheel with the allocation of Fig 4.36 (Greenhalgh 2017, 4.3, 4.8); exact ZOH on 1 ms internal steps";

    fn variables() -> Vec<Var<Self>> {
        type V = Var<AzimuthDrive>;
        vec![
            // aerostat
            V::integer("mode", |m| &mut m.mode).parameter().range(0.0, 1.0)
                .describe("0: pure torque, applied torque = demand (Fig 4.21); 1: two fans + reaction wheel (4.8.2-4.8.4)"),
            V::real("inertia", |m| &mut m.inertia).parameter().unit("kg.m2").range(1.0, 1e12)
                .describe("Aerostat inertia about the tether axis J (4.5.1)"),
            V::real("damping", |m| &mut m.damping).parameter().unit("N.m.s/rad").range(0.0, 1e12)
                .describe("Viscous damping of the aerostat's azimuth rotation b (0 in Fig 4.21)"),
            V::real("initial_azimuth", |m| &mut m.initial_azimuth).parameter().of_type("Angle").range(-1e3, 1e3)
                .describe("Azimuth angle theta_a at the start time"),
            V::real("initial_rate", |m| &mut m.initial_rate).parameter().of_type("AngularVelocity").range(-10.0, 10.0)
                .describe("Azimuth rate at the start time"),
            V::real("initial_wheel_speed", |m| &mut m.initial_wheel_speed).parameter().unit("rad/s").range(-100.0, 100.0)
                .describe("Reaction wheel speed relative to the aerostat at the start time (mode 1)"),
            V::real("internal_step", |m| &mut m.internal_step).parameter().unit("s").range(1e-6, 1.0)
                .describe("Internal step of the drive electronics and exact-ZOH integration (mode 1)"),
            // wheel
            V::real("wheel_inertia", |m| &mut m.wheel_inertia).parameter().unit("kg.m2").range(1e-6, 1e6)
                .describe("Reaction wheel inertia (4.8.3); the motor rotor inertia is added"),
            V::real("wheel_supply_voltage", |m| &mut m.wheel_supply_voltage).parameter().of_type("Voltage").range(1.0, 1e4)
                .describe("Wheel motor supply: voltage clipped to +-this (Fig 4.35)"),
            V::real("wheel_peak_torque", |m| &mut m.wheel_peak_torque).parameter().of_type("Torque").range(1e-3, 1e6)
                .describe("Wheel motor peak torque; the drive limits the current to this / K_m (Table 4.6, 4.8.4)"),
            V::real("wheel_max_speed", |m| &mut m.wheel_max_speed).parameter().unit("rad/s").range(1e-3, 1e4)
                .describe("Wheel speed at which it counts as saturated and is unloaded (150 rpm, 4.8.3-4.8.4)"),
            V::real("wheel_stop_speed", |m| &mut m.wheel_stop_speed).parameter().unit("rad/s").range(0.0, 1e4)
                .describe("Speed below which an unloading wheel counts as stopped and restarts (4.8.4)"),
            V::real("wheel_motor_resistance", |m| &mut m.wheel_motor_resistance).parameter().unit("Ohm").range(1e-6, 1e3)
                .describe("Wheel motor armature resistance R (Table 4.6)"),
            V::real("wheel_motor_inductance", |m| &mut m.wheel_motor_inductance).parameter().unit("H").range(1e-9, 10.0)
                .describe("Wheel motor armature inductance L (Table 4.6)"),
            V::real("wheel_motor_torque_constant", |m| &mut m.wheel_motor_torque_constant).parameter().unit("N.m/A").range(1e-6, 1e3)
                .describe("Wheel motor torque constant K_m (Table 4.6)"),
            V::real("wheel_motor_emf_constant", |m| &mut m.wheel_motor_emf_constant).parameter().unit("V.s/rad").range(1e-6, 1e3)
                .describe("Wheel motor back-emf constant (= K_m in SI)"),
            V::real("wheel_motor_inertia", |m| &mut m.wheel_motor_inertia).parameter().unit("kg.m2").range(0.0, 1e3)
                .describe("Wheel motor rotor inertia (Table 4.6)"),
            V::real("wheel_motor_damping", |m| &mut m.wheel_motor_damping).parameter().unit("N.m.s/rad").range(0.0, 1e3)
                .describe("Wheel motor viscous friction b (Table 4.6)"),
            // fans
            V::real("fan_motor_resistance", |m| &mut m.fan_motor_resistance).parameter().unit("Ohm").range(1e-6, 1e3)
                .describe("Fan motor armature resistance R (Table 4.5)"),
            V::real("fan_motor_inductance", |m| &mut m.fan_motor_inductance).parameter().unit("H").range(1e-9, 10.0)
                .describe("Fan motor armature inductance L (Table 4.5)"),
            V::real("fan_motor_torque_constant", |m| &mut m.fan_motor_torque_constant).parameter().unit("N.m/A").range(1e-6, 1e3)
                .describe("Fan motor torque constant K_m (Table 4.5)"),
            V::real("fan_motor_emf_constant", |m| &mut m.fan_motor_emf_constant).parameter().unit("V.s/rad").range(1e-6, 1e3)
                .describe("Fan motor back-emf constant (= K_m in SI)"),
            V::real("fan_motor_inertia", |m| &mut m.fan_motor_inertia).parameter().unit("kg.m2").range(1e-9, 1e3)
                .describe("Fan motor rotor inertia (Table 4.5)"),
            V::real("fan_motor_damping", |m| &mut m.fan_motor_damping).parameter().unit("N.m.s/rad").range(0.0, 1e3)
                .describe("Fan motor loss factor b (Table 4.5)"),
            V::real("fan_load_damping", |m| &mut m.fan_load_damping).parameter().unit("N.m.s/rad").range(0.0, 1e3)
                .describe("Propeller load as extra loss on the motor shaft: b + this = 184.5 N m / 1600 rpm (4.8.2.2)"),
            V::real("fan_load_inertia", |m| &mut m.fan_load_inertia).parameter().unit("kg.m2").range(0.0, 1e4)
                .describe("Propeller inertia reflected to the motor shaft (not given by the thesis: 0)"),
            V::real("fan_gear_ratio", |m| &mut m.fan_gear_ratio).parameter().unit("1").range(1e-3, 1e3)
                .describe("Gear ratio motor:propeller (83:10, 4.8.2.2)"),
            V::real("fan_supply_voltage", |m| &mut m.fan_supply_voltage).parameter().of_type("Voltage").range(1.0, 1e4)
                .describe("Fan motor supply: PID output clipped to [0, this] (forward rotation only; Table 4.5)"),
            V::real("fan_current_limit", |m| &mut m.fan_current_limit).parameter().of_type("Current").range(0.0, 1e5)
                .describe("Fan drive armature current limit; 0 = none (the thesis gives none)"),
            V::real("fan_min_speed", |m| &mut m.fan_min_speed).parameter().unit("rad/s").range(0.0, 1e3)
                .describe("Lowest running propeller speed, 60 % of the maximum (120 rpm, 4.8.2.2)"),
            V::real("fan_max_speed", |m| &mut m.fan_max_speed).parameter().unit("rad/s").range(1e-3, 1e3)
                .describe("Highest propeller speed set-point (200 rpm, 4.8.2.1)"),
            V::real("fan_moment_arm", |m| &mut m.fan_moment_arm).parameter().unit("m").range(1e-3, 1e3)
                .describe("Moment arm of each fan's thrust about the tether axis (32.5 m)"),
            V::real("propeller_radius", |m| &mut m.propeller_radius).parameter().unit("m").range(1e-3, 100.0)
                .describe("Propeller radius r (3.45 m, 4.8.2.1)"),
            V::real("air_density", |m| &mut m.air_density).parameter().unit("kg/m3").range(1e-6, 2.0)
                .describe("Air density in the thrust law of eq 4.49 (0.674, the thesis' value at altitude)"),
            V::real("thrust_coefficient_constant", |m| &mut m.thrust_coefficient_constant).parameter().unit("1").range(1e-6, 10.0)
                .describe("c1 of eq 4.48, C_T = c1 - c0/omega (0.322)"),
            V::real("thrust_coefficient_speed", |m| &mut m.thrust_coefficient_speed).parameter().unit("rad/s").range(0.0, 1e3)
                .describe("c0 of eq 4.48, C_T = c1 - c0/omega (4.020 rad/s)"),
            V::real("fan_kp", |m| &mut m.fan_kp).parameter().unit("V.s/rad").range(0.0, 1e4)
                .describe("Fan speed PID proportional gain on the motor-shaft speed error (Fig 4.33)"),
            V::real("fan_ki", |m| &mut m.fan_ki).parameter().unit("V/rad").range(0.0, 1e6)
                .describe("Fan speed PID integral gain"),
            V::real("fan_kd", |m| &mut m.fan_kd).parameter().unit("V.s2/rad").range(0.0, 1e3)
                .describe("Fan speed PID derivative gain (on the measured speed, filtered)"),
            V::real("fan_derivative_filter", |m| &mut m.fan_derivative_filter).parameter().unit("s").range(0.0, 10.0)
                .describe("Time constant of the PID derivative filter"),
            // allocation
            V::real("wheel_only_below", |m| &mut m.wheel_only_below).parameter().of_type("Torque").range(0.0, 1e6)
                .describe("Demand below which the wheel alone acts (110 N m, Fig 4.36)"),
            V::real("fans_only_above", |m| &mut m.fans_only_above).parameter().of_type("Torque").range(0.0, 1e6)
                .describe("Demand above which the fans alone act (220 N m, Fig 4.36)"),
            // inputs
            V::real("torque_demand", |m| &mut m.torque_demand).input().of_type("Torque").range(-1e9, 1e9)
                .describe("Azimuth torque the controller asks for, positive in +theta_a"),
            V::real("disturbance_torque", |m| &mut m.disturbance_torque).input().of_type("Torque").range(-1e9, 1e9)
                .describe("External torque on the aerostat about the tether axis, positive in +theta_a"),
            // outputs
            V::real("azimuth", |m| &mut m.azimuth).output().of_type("Angle").depends_on(&[])
                .describe("Azimuth theta_a: rotation of the aerostat about the tether axis (not wrapped)"),
            V::real("azimuth_rate", |m| &mut m.azimuth_rate).output().of_type("AngularVelocity").depends_on(&[])
                .describe("Azimuth rate d theta_a/dt"),
            V::real("applied_torque", |m| &mut m.applied_torque).output().of_type("Torque").depends_on(&["torque_demand"])
                .describe("Total actuator torque on the aerostat (mode 0: the demand; mode 1: wheel reaction + fans)"),
            V::real("wheel_speed", |m| &mut m.wheel_speed).output().unit("rad/s").depends_on(&[])
                .describe("Reaction wheel speed relative to the aerostat (0 in mode 0)"),
            V::real("wheel_momentum", |m| &mut m.wheel_momentum).output().unit("N.m.s").depends_on(&[])
                .describe("Angular momentum stored in the wheel relative to the aerostat"),
            V::boolean("wheel_unloading", |m| &mut m.wheel_unloading).output().depends_on(&[])
                .describe("Wheel saturated and being stopped (4.8.4)"),
            V::real("fan1_speed", |m| &mut m.fan1_speed).output().unit("rad/s").depends_on(&[])
                .describe("Propeller speed of fan 1 (thrust turns the aerostat in +theta_a)"),
            V::real("fan2_speed", |m| &mut m.fan2_speed).output().unit("rad/s").depends_on(&[])
                .describe("Propeller speed of fan 2 (thrust turns the aerostat in -theta_a)"),
            V::real("fan1_thrust", |m| &mut m.fan1_thrust).output().unit("N").depends_on(&[])
                .describe("Thrust of fan 1 (eq 4.49)"),
            V::real("fan2_thrust", |m| &mut m.fan2_thrust).output().unit("N").depends_on(&[])
                .describe("Thrust of fan 2 (eq 4.49)"),
            V::real("wheel_power", |m| &mut m.wheel_power).output().of_type("Power").depends_on(&[])
                .describe("Electrical power of the wheel motor v i (negative when regenerating)"),
            V::real("fan1_power", |m| &mut m.fan1_power).output().of_type("Power").depends_on(&[])
                .describe("Electrical power of fan 1's motor v i"),
            V::real("fan2_power", |m| &mut m.fan2_power).output().of_type("Power").depends_on(&[])
                .describe("Electrical power of fan 2's motor v i"),
            V::real("total_power", |m| &mut m.total_power).output().of_type("Power").depends_on(&[])
                .describe("Sum of the three actuator powers (0 in mode 0)"),
            V::real("energy", |m| &mut m.energy).output().unit("J").depends_on(&[])
                .describe("Electrical energy drawn by the actuators since the start time"),
            V::real("wheel_torque", |m| &mut m.wheel_torque).output().of_type("Torque").depends_on(&[])
                .describe("Reaction torque of the wheel on the aerostat -(K_m i - b omega_w)"),
            V::real("fan_torque", |m| &mut m.fan_torque).output().of_type("Torque").depends_on(&[])
                .describe("Torque of the two fans on the aerostat"),
            V::real("wheel_voltage", |m| &mut m.wheel_voltage).output().of_type("Voltage").depends_on(&[])
                .describe("Wheel motor voltage applied over the last internal step"),
            V::real("wheel_current", |m| &mut m.wheel_current).output().of_type("Current").depends_on(&[])
                .describe("Wheel motor armature current"),
            V::real("fan1_setpoint", |m| &mut m.fan1_setpoint).output().unit("rad/s").depends_on(&[])
                .describe("Propeller speed set-point of fan 1 from the allocation"),
            V::real("fan2_setpoint", |m| &mut m.fan2_setpoint).output().unit("rad/s").depends_on(&[])
                .describe("Propeller speed set-point of fan 2 from the allocation"),
            V::real("fan1_current", |m| &mut m.fan1_current).output().of_type("Current").depends_on(&[])
                .describe("Fan 1 motor armature current"),
            V::real("fan2_current", |m| &mut m.fan2_current).output().of_type("Current").depends_on(&[])
                .describe("Fan 2 motor armature current"),
            V::integer("unload_count", |m| &mut m.unload_count).output().depends_on(&[])
                .describe("Number of wheel unloading cycles started"),
        ]
    }

    fn default_experiment() -> DefaultExperiment {
        DefaultExperiment { start_time: 0.0, stop_time: 60.0, step_size: 0.01, tolerance: None }
    }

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
