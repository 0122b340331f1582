//! Ducted fans of the azimuth drive (thesis 4.3, 4.8.2, eqs 4.47–4.49, Table 4.5, Fig 4.33).
//!
//! Each fan is a 3-blade shrouded propeller (radius 3.45 m) driven by the 54 kW DC motor of
//! Table 4.5 through an 83:10 gear. The propeller load is the thesis' model of 4.8.2.2: the
//! motor's viscous loss factor b is increased until the model produces 184.5 N m at 1600 rpm
//! (a linear load). The motor speed is closed by a digital PID per fan (the cascade of Fig 4.33).

use crate::DcMotor;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// rpm → rad/s.
pub const RPM: f64 = 2.0 * PI / 60.0;

/// Propeller thrust model of eqs 4.48–4.49: `F_T = K_T ω² C_T(ω)` with
/// `K_T = 4 ρ r⁴ / π²` (Adkins & Liebeck 1994, `T = C_T ρ n² D⁴` with n = ω/2π, D = 2r) and the
/// constant-wind fit `C_T = c₁ − c₀/ω` (eq 4.48, 120–200 rpm at u_w = 20.1 m/s).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Propeller {
    /// Propeller radius r (m): 6.9 m diameter (4.8.2.1).
    pub radius: f64,
    /// Air density ρ (kg/m³): 0.674, the value the thesis uses at the operating altitude (4.8, fan
    /// sizing).
    pub air_density: f64,
    /// c₁ of eq 4.48 (dimensionless): 0.322.
    pub ct_constant: f64,
    /// c₀ of eq 4.48 (rad/s): 4.020.
    pub ct_inverse_speed: f64,
}

impl Default for Propeller {
    fn default() -> Self {
        Propeller { radius: 3.45, air_density: 0.674, ct_constant: 0.322, ct_inverse_speed: 4.020 }
    }
}

impl Propeller {
    /// K_T = 4 ρ r⁴ / π² (kg m) of eq 4.49.
    pub fn thrust_gain(&self) -> f64 {
        4.0 / (PI * PI) * self.air_density * self.radius.powi(4)
    }

    /// Thrust coefficient of eq 4.48 at propeller speed ω (rad/s).
    pub fn thrust_coefficient(&self, w: f64) -> f64 {
        self.ct_constant - self.ct_inverse_speed / w
    }

    /// Speed below which the fan gives no thrust, c₀/c₁ (rad/s): 12.48 rad/s = 119.2 rpm.
    pub fn cut_in_speed(&self) -> f64 {
        self.ct_inverse_speed / self.ct_constant
    }

    /// Thrust (N) at propeller speed ω (rad/s), eq 4.49; zero below the cut-in speed (the fan
    /// "just spins in the wind") and for reverse rotation.
    pub fn thrust(&self, w: f64) -> f64 {
        if w <= self.cut_in_speed() {
            return 0.0;
        }
        self.thrust_gain() * w * (self.ct_constant * w - self.ct_inverse_speed)
    }

    /// Inverse of [`Propeller::thrust`] on its rising branch: the speed (rad/s) giving thrust
    /// `f` (N); the cut-in speed for `f <= 0`.
    pub fn speed_for_thrust(&self, f: f64) -> f64 {
        let (c1, c0) = (self.ct_constant, self.ct_inverse_speed);
        let f = f.max(0.0) / self.thrust_gain();
        // c1 ω² − c0 ω − f = 0
        (c0 + (c0 * c0 + 4.0 * c1 * f).sqrt()) / (2.0 * c1)
    }
}

/// Gains of the digital speed loop of each fan motor (Fig 4.33): `v = Kp e + Ki ∫e − Kd dω/dt`
/// on the motor-shaft speed error e (rad/s), output clipped to [0, supply]; derivative on the
/// measurement through a first-order filter; integration stops while the output is clipped in the
/// direction of the error (anti-windup). The thesis tuned its PID with Simulink's tuner without
/// publishing the gains; the defaults here (Kp 2 V s/rad, Ki 40 V/rad, Kd 0) give a 0→200 rpm
/// spin-up in 0.16 s to 90 % and 0.39 s to 1 % without overshoot, an order of magnitude faster
/// than the azimuth loop (4.8.2.3).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PidGains {
    /// Proportional gain (V s/rad).
    pub kp: f64,
    /// Integral gain (V/rad).
    pub ki: f64,
    /// Derivative gain (V s²/rad).
    pub kd: f64,
    /// Time constant of the derivative filter (s).
    pub derivative_filter: f64,
}

impl Default for PidGains {
    fn default() -> Self {
        PidGains { kp: 2.0, ki: 40.0, kd: 0.0, derivative_filter: 0.01 }
    }
}

/// One fan: motor, gear, propeller, moment arm, speed loop.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FanParams {
    /// Motor data (Table 4.5). Its `damping` is the motor's own loss factor 0.995 N m s/rad.
    pub motor: DcMotor,
    /// Extra viscous loss on the motor shaft that models the propeller (N m s/rad, motor side):
    /// the thesis raises b "until the model produces 184.5 Nm at 1600 rpm" (4.8.2.2), so
    /// b + b_load = 184.5 / (1600 rpm) = 1.1012 N m s/rad.
    pub load_damping: f64,
    /// Rotating inertia added to the motor's (propeller reflected through the gear, kg m²,
    /// motor side); the thesis gives none: 0.
    pub load_inertia: f64,
    /// Gear ratio motor:propeller (83:10 = 8.3).
    pub gear_ratio: f64,
    pub propeller: Propeller,
    /// Moment arm of each fan's thrust about the tether axis (m): 32.5 (2200 N ↔ 71.5 kN m).
    pub moment_arm: f64,
    /// Supply voltage (V): the PID output is clipped to [0, this] (forward rotation only).
    pub supply_voltage: f64,
    /// Armature current limit of the drive (A); `0` or non-finite: none (the thesis gives none).
    pub current_limit: f64,
    /// Lowest running propeller speed (rad/s): 60 % of the maximum, 120 rpm (4.8.2.2).
    pub min_speed: f64,
    /// Highest propeller speed set-point (rad/s): 200 rpm, the design point.
    pub max_speed: f64,
    pub pid: PidGains,
}

impl DcMotor {
    /// The representative 54 kW BLDC fan motor of thesis Table 4.5.
    pub fn fan_54kw() -> Self {
        DcMotor {
            resistance: 0.252,
            inductance: 2.7e-3,
            torque_constant: 2.1479,
            emf_constant: 2.1479,
            inertia: 0.32,
            damping: 0.995,
            rated_voltage: 420.0,
        }
    }
}

impl Default for FanParams {
    fn default() -> Self {
        let motor = DcMotor::fan_54kw();
        FanParams {
            motor,
            load_damping: 184.5 / (1600.0 * RPM) - motor.damping,
            load_inertia: 0.0,
            gear_ratio: 8.3,
            propeller: Propeller::default(),
            moment_arm: 32.5,
            supply_voltage: 420.0,
            current_limit: 0.0,
            min_speed: 120.0 * RPM,
            max_speed: 200.0 * RPM,
            pid: PidGains::default(),
        }
    }
}

impl FanParams {
    /// Total viscous loss on the motor shaft (N m s/rad).
    pub fn total_damping(&self) -> f64 {
        self.motor.damping + self.load_damping
    }

    /// Total rotating inertia on the motor shaft (kg m²).
    pub fn total_inertia(&self) -> f64 {
        self.motor.inertia + self.load_inertia
    }

    /// Linear motor model x = \[ω_motor, i\], u = \[v\]: eqs 4.35–4.36 with the propeller load.
    pub fn a_matrix(&self) -> nalgebra::Matrix2<f64> {
        let m = &self.motor;
        let j = self.total_inertia();
        nalgebra::Matrix2::new(
            -self.total_damping() / j,
            m.torque_constant / j,
            -m.emf_constant / m.inductance,
            -m.resistance / m.inductance,
        )
    }

    pub fn b_matrix(&self) -> nalgebra::Matrix2x1<f64> {
        nalgebra::Matrix2x1::new(0.0, 1.0 / self.motor.inductance)
    }

    /// Thrust at the lowest running speed (N): 12.8 N at 120 rpm by eq 4.49 (the thesis quotes
    /// 10.7 N; see the crate README).
    pub fn min_thrust(&self) -> f64 {
        self.propeller.thrust(self.min_speed)
    }

    /// Thrust at the highest speed (N): 2208 N at 200 rpm.
    pub fn max_thrust(&self) -> f64 {
        self.propeller.thrust(self.max_speed)
    }

    /// The voltage window [lo, hi] the drive may apply at motor speed `w`: the supply [0, V]
    /// intersected with the current limit (steady-state current within ±limit).
    pub fn voltage_window(&self, w: f64) -> (f64, f64) {
        let mut lo = 0.0;
        let mut hi = self.supply_voltage;
        if self.current_limit.is_finite() && self.current_limit > 0.0 {
            let emf = self.motor.emf_constant * w;
            let d = self.motor.resistance * self.current_limit;
            lo = f64::max(lo, emf - d).min(hi);
            hi = f64::min(hi, emf + d).max(lo);
        }
        (lo, hi)
    }

    pub fn validate(&self) -> Result<(), String> {
        let m = &self.motor;
        for (name, v) in [
            ("fan motor resistance", m.resistance),
            ("fan motor inductance", m.inductance),
            ("fan motor torque constant", m.torque_constant),
            ("fan motor emf constant", m.emf_constant),
            ("fan inertia", self.total_inertia()),
            ("fan gear ratio", self.gear_ratio),
            ("propeller radius", self.propeller.radius),
            ("air density", self.propeller.air_density),
            ("fan ct constant", self.propeller.ct_constant),
            ("fan moment arm", self.moment_arm),
            ("fan supply voltage", self.supply_voltage),
            ("fan max speed", self.max_speed),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} = {v} must be positive"));
            }
        }
        for (name, v) in [
            ("fan motor damping", m.damping),
            ("fan load damping", self.load_damping),
            ("fan load inertia", self.load_inertia),
            ("fan min speed", self.min_speed),
            ("fan kp", self.pid.kp),
            ("fan ki", self.pid.ki),
            ("fan kd", self.pid.kd),
            ("fan derivative filter", self.pid.derivative_filter),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} = {v} must be non-negative"));
            }
        }
        if self.min_speed > self.max_speed {
            return Err(format!("fan min speed {} > max speed {}", self.min_speed, self.max_speed));
        }
        if self.total_damping() <= 0.0 {
            return Err("fan total damping must be positive".into());
        }
        Ok(())
    }
}

/// State of one fan: motor and digital speed loop.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FanState {
    /// Motor shaft speed (rad/s).
    pub motor_speed: f64,
    /// Armature current (A).
    pub current: f64,
    /// PID integral of the speed error (rad).
    pub integral: f64,
    /// Filtered derivative of the motor speed (rad/s²).
    pub derivative: f64,
    /// Voltage applied over the last internal step (V).
    pub voltage: f64,
}

impl FanState {
    /// Propeller speed (rad/s).
    pub fn propeller_speed(&self, p: &FanParams) -> f64 {
        self.motor_speed / p.gear_ratio
    }

    /// Thrust (N).
    pub fn thrust(&self, p: &FanParams) -> f64 {
        p.propeller.thrust(self.propeller_speed(p))
    }

    /// Electrical power drawn (W): v i.
    pub fn power(&self) -> f64 {
        self.voltage * self.current
    }

    /// The digital speed loop for one internal step of `h` s with propeller-speed set-point
    /// `setpoint` (rad/s): sets and returns the voltage to hold over the step. A zero set-point
    /// switches the fan off (voltage 0, integrator reset).
    pub fn control(&mut self, p: &FanParams, setpoint: f64, h: f64) -> f64 {
        let (lo, hi) = p.voltage_window(self.motor_speed);
        if setpoint <= 0.0 {
            self.integral = 0.0;
            self.voltage = 0.0f64.clamp(lo, hi);
            return self.voltage;
        }
        let e = setpoint * p.gear_ratio - self.motor_speed;
        let g = &p.pid;
        let v = g.kp * e + g.ki * self.integral - g.kd * self.derivative;
        let vc = v.clamp(lo, hi);
        // conditional integration: not while clipped and the error pushes further out
        if !((v > hi && e > 0.0) || (v < lo && e < 0.0)) {
            self.integral += e * h;
        }
        self.voltage = vc;
        vc
    }

    /// Updates the derivative filter after a step from `w0` to the current speed.
    pub fn update_derivative(&mut self, p: &FanParams, w0: f64, h: f64) {
        let tf = p.pid.derivative_filter;
        self.derivative = (tf * self.derivative + (self.motor_speed - w0)) / (tf + h);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thrust_at_200_and_120_rpm() {
        let p = Propeller::default();
        // 4.8.2.1: 2200 N at the 200 rpm design point (C_T 0.1296 by JavaProp, 0.130 by eq 4.48).
        let f200 = p.thrust(200.0 * RPM);
        assert!((f200 - 2200.0).abs() < 0.01 * 2200.0, "{f200}");
        assert!((p.thrust_coefficient(200.0 * RPM) - 0.1296).abs() < 0.001);
        // 4.8.2.2: "about 10.7 N" at 120 rpm; eq 4.49 with the published coefficients gives 12.8 N
        // (C_T = 0.0021 there, so a 0.1 % change in c₀ moves it by 2 N).
        let f120 = p.thrust(120.0 * RPM);
        assert!((f120 - 10.7).abs() < 2.5, "{f120}");
        assert!((f120 - 12.8).abs() < 0.05, "{f120}");
        // torque range 348 N m (quoted) .. 71.5 kN m about the aerostat with the 32.5 m arm
        let fan = FanParams::default();
        assert!((fan.max_thrust() * fan.moment_arm - 71_500.0).abs() < 0.01 * 71_500.0);
        // no thrust below about 119 rpm, none in reverse
        assert!((p.cut_in_speed() / RPM - 119.2).abs() < 0.1, "{}", p.cut_in_speed() / RPM);
        assert_eq!(p.thrust(119.0 * RPM), 0.0);
        assert_eq!(p.thrust(-200.0 * RPM), 0.0);
    }

    #[test]
    fn speed_for_thrust_inverts_thrust() {
        let p = Propeller::default();
        for f in [1.0, 10.7, 100.0, 1000.0, 2200.0] {
            let w = p.speed_for_thrust(f);
            assert!((p.thrust(w) - f).abs() < 1e-9 * f.max(1.0), "{f}");
        }
        assert_eq!(p.speed_for_thrust(0.0), p.cut_in_speed());
    }

    #[test]
    fn propeller_load_matches_the_thesis_point() {
        let f = FanParams::default();
        assert!((f.total_damping() * 1600.0 * RPM - 184.5).abs() < 1e-9);
        // full supply reaches beyond the 200 rpm design speed
        let m = f.motor;
        let w_max = m.torque_constant * f.supply_voltage
            / (m.resistance * f.total_damping() + m.torque_constant * m.emf_constant);
        assert!(w_max / f.gear_ratio > f.max_speed, "{} rpm", w_max / f.gear_ratio / RPM);
    }
}
