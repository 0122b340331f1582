//! Reaction wheel of the azimuth drive (thesis 4.8.3, Table 4.6, Fig 4.35): a 310.63 kg m²
//! wheel on the direct-drive Allied Motion MF0310075-A BLDC motor, driven by a voltage.

use crate::fan::RPM;
use crate::DcMotor;
use serde::{Deserialize, Serialize};

impl DcMotor {
    /// Allied Motion MF0310075-A, thesis Table 4.6 (reaction wheel).
    pub fn allied_mf0310075() -> Self {
        DcMotor {
            resistance: 0.096,
            inductance: 0.989e-3,
            torque_constant: 2.745,
            emf_constant: 2.745,
            inertia: 0.053,
            damping: 0.1564,
            rated_voltage: 48.0,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WheelParams {
    /// Motor data (Table 4.6).
    pub motor: DcMotor,
    /// Wheel inertia (kg m²): 310.63, sized for 4880 N m s at 150 rpm (4.8.3). The motor rotor
    /// (0.053 kg m²) turns with it.
    pub wheel_inertia: f64,
    /// Supply voltage (V): the applied voltage is clipped to ±this (48 V, Fig 4.35).
    pub supply_voltage: f64,
    /// Peak motor torque (N m): 725 (Table 4.6). The drive limits the armature current to
    /// peak torque / K_m, which is what bounds the braking torque when the wheel is unloaded
    /// ("a large torque of 725 Nm", 4.8.4).
    pub peak_torque: f64,
    /// Speed at which the wheel counts as saturated (rad/s): the rated 150 rpm, where it stores
    /// 4880 N m s (4.8.3).
    pub max_speed: f64,
    /// Speed below which an unloading wheel counts as stopped and may restart (rad/s).
    pub stop_speed: f64,
}

impl Default for WheelParams {
    fn default() -> Self {
        WheelParams {
            motor: DcMotor::allied_mf0310075(),
            wheel_inertia: 310.63,
            supply_voltage: 48.0,
            peak_torque: 725.0,
            max_speed: 150.0 * RPM,
            stop_speed: 0.1 * RPM,
        }
    }
}

impl WheelParams {
    /// Rotating inertia: wheel + motor rotor (kg m²).
    pub fn rotating_inertia(&self) -> f64 {
        self.wheel_inertia + self.motor.inertia
    }

    /// Angular momentum stored at wheel speed `w` relative to the aerostat (N m s).
    pub fn momentum(&self, w: f64) -> f64 {
        self.rotating_inertia() * w
    }

    /// Armature current limit (A): peak torque / K_m = 264 A (the table's peak current is 280.5 A).
    pub fn current_limit(&self) -> f64 {
        self.peak_torque / self.motor.torque_constant
    }

    /// Torque the wheel assembly exerts on the aerostat (N m) with armature current `i` at
    /// relative speed `w`: the reaction −(K_m i − b w) to the torque that accelerates the wheel.
    pub fn reaction_torque(&self, i: f64, w: f64) -> f64 {
        -(self.motor.torque_constant * i - self.motor.damping * w)
    }

    /// Voltage that makes the wheel exert `torque` on the aerostat at relative speed `w`
    /// once the armature current has settled (L/R = 10.3 ms): the current
    /// i = (b w − τ)/K_m plus the back-emf, v = R i + K_ε w (Fig 4.35: torque demand through
    /// 1/K, back-emf compensated by the measured wheel speed). Not clipped.
    pub fn voltage_for_torque(&self, torque: f64, w: f64) -> f64 {
        let m = &self.motor;
        let i = (m.damping * w - torque) / m.torque_constant;
        m.resistance * i + m.emf_constant * w
    }

    /// The voltage the drive applies for a command `v` at speed `w`: within the current-limit
    /// window [K_ε w − R i_max, K_ε w + R i_max] and the supply ±V.
    pub fn applied_voltage(&self, v: f64, w: f64) -> f64 {
        let m = &self.motor;
        let emf = m.emf_constant * w;
        let d = m.resistance * self.current_limit();
        let (lo, hi) = (emf - d, emf + d);
        // a non-finite speed (a diverged state) gives no window: NaN, never a panic in `clamp`
        if !(lo <= hi) {
            return f64::NAN;
        }
        v.clamp(lo, hi).clamp(-self.supply_voltage, self.supply_voltage)
    }

    pub fn validate(&self) -> Result<(), String> {
        let m = &self.motor;
        for (name, v) in [
            ("wheel motor resistance", m.resistance),
            ("wheel motor inductance", m.inductance),
            ("wheel motor torque constant", m.torque_constant),
            ("wheel motor emf constant", m.emf_constant),
            ("wheel inertia", self.wheel_inertia),
            ("wheel supply voltage", self.supply_voltage),
            ("wheel peak torque", self.peak_torque),
            ("wheel max speed", self.max_speed),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} = {v} must be positive"));
            }
        }
        for (name, v) in [
            ("wheel motor inertia", m.inertia),
            ("wheel motor damping", m.damping),
            ("wheel stop speed", self.stop_speed),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} = {v} must be non-negative"));
            }
        }
        if self.stop_speed >= self.max_speed {
            return Err("wheel stop speed must be below the max speed".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn momentum_at_150_rpm_is_4880() {
        let w = WheelParams::default();
        let h = w.momentum(150.0 * RPM);
        assert!((h - 4880.0).abs() < 2.0, "{h}");
        // the inertia of 4.8.3 is the ISS-CMG figure over 150 rpm
        assert!((4880.0 / (150.0 * RPM) - w.wheel_inertia).abs() < 0.1);
    }

    #[test]
    fn torque_command_is_consistent() {
        let w = WheelParams::default();
        for (tau, speed) in [(100.0, 0.0), (-50.0, 10.0), (110.0, -15.0)] {
            let v = w.voltage_for_torque(tau, speed);
            let m = w.motor;
            let i = (v - m.emf_constant * speed) / m.resistance;
            assert!((w.reaction_torque(i, speed) - tau).abs() < 1e-9);
            // within the supply at all these points
            assert!(v.abs() < w.supply_voltage, "{v}");
        }
        // current limit window: at 150 rpm with v = 0 the drive brakes at peak torque
        let s = 150.0 * RPM;
        let v = w.applied_voltage(0.0, s);
        let i = (v - w.motor.emf_constant * s) / w.motor.resistance;
        assert!((w.motor.torque_constant * i + w.peak_torque).abs() < 1e-9, "{i}");
    }
}
