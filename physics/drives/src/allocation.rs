//! Torque allocation between the reaction wheel and the fans (thesis 4.8.4, Fig 4.36), as pure
//! functions so that the AzimuthDrive FMU and the Controller use the same rule.
//!
//! Fig 4.36, for |τ| (the sign carried through): the wheel alone below 110 N m; between 110 and
//! 220 N m the wheel's share falls linearly from 110 to 0 (τ_w = 220 − |τ|) while the fans take
//! the rest (τ_f = 2|τ| − 220, from 0 to 220); above 220 N m the fans alone. While the wheel is
//! being unloaded (4.8.4) the fans take the whole demand.
//!
//! The fan torque becomes two propeller-speed set-points: one fan pushes, the other is off; below
//! the smallest thrust a running fan gives (120 rpm, 4.8.2.2) the two fans run against each other,
//! the opposing one at 120 rpm ("the two opposing fans can run against each other", 4.8.2.2).

use crate::fan::FanParams;
use crate::wheel::WheelParams;
use serde::{Deserialize, Serialize};

/// Thresholds of Fig 4.36 (N m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AllocationParams {
    /// Below this the wheel alone: 110 N m.
    pub wheel_only_below: f64,
    /// Above this the fans alone: 220 N m.
    pub fans_only_above: f64,
}

impl Default for AllocationParams {
    fn default() -> Self {
        AllocationParams { wheel_only_below: 110.0, fans_only_above: 220.0 }
    }
}

impl AllocationParams {
    pub fn validate(&self) -> Result<(), String> {
        if !(self.wheel_only_below.is_finite()
            && self.fans_only_above.is_finite()
            && self.wheel_only_below >= 0.0
            && self.fans_only_above > self.wheel_only_below)
        {
            return Err(format!(
                "allocation thresholds {} / {} N m must satisfy 0 <= wheel_only_below < fans_only_above",
                self.wheel_only_below, self.fans_only_above
            ));
        }
        Ok(())
    }
}

/// Fig 4.36: (wheel torque, fan torque) for a demand `tau` (N m); the two always add to `tau`.
pub fn split_torque(tau: f64, p: &AllocationParams) -> (f64, f64) {
    let a = tau.abs();
    let (lo, hi) = (p.wheel_only_below, p.fans_only_above);
    let wheel = if a <= lo {
        a
    } else if a < hi {
        // linear from lo at |τ| = lo to 0 at |τ| = hi
        lo * (hi - a) / (hi - lo)
    } else {
        0.0
    };
    let s = tau.signum();
    let wheel = s * wheel;
    (wheel, tau - wheel)
}

/// Propeller-speed set-points (rad/s) of (fan 1, fan 2) for a fan torque `tau` (N m). Fan 1's
/// thrust turns the aerostat in +θ_a, fan 2's in −θ_a. Zero torque: both off.
pub fn fan_setpoints(tau: f64, fan: &FanParams) -> (f64, f64) {
    if tau == 0.0 || !tau.is_finite() {
        return (0.0, 0.0);
    }
    let f = tau.abs() / fan.moment_arm;
    let f_min = fan.min_thrust();
    let (push, oppose) = if f >= f_min {
        (fan.propeller.speed_for_thrust(f).min(fan.max_speed), 0.0)
    } else {
        (fan.propeller.speed_for_thrust(f_min + f).min(fan.max_speed), fan.min_speed)
    };
    if tau > 0.0 {
        (push, oppose)
    } else {
        (oppose, push)
    }
}

/// Everything the allocation decides for one demand.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AzimuthCommand {
    /// Torque asked of the wheel (N m, on the aerostat).
    pub wheel_torque: f64,
    /// Torque asked of the fans (N m).
    pub fan_torque: f64,
    /// Wheel motor voltage command (V, before the drive's current and supply limits).
    pub wheel_voltage: f64,
    /// Propeller speed set-points (rad/s).
    pub fan1_setpoint: f64,
    pub fan2_setpoint: f64,
}

/// The complete allocation: Fig 4.36 split, the wheel voltage for its share at the measured
/// wheel speed `wheel_speed` (rad/s, relative to the aerostat), the fan set-points. While
/// `unloading`, the wheel voltage is 0 (4.8.4) and the fans take the whole demand.
pub fn allocate(
    tau: f64,
    wheel_speed: f64,
    unloading: bool,
    alloc: &AllocationParams,
    wheel: &WheelParams,
    fan: &FanParams,
) -> AzimuthCommand {
    let (wheel_torque, fan_torque, wheel_voltage) = if unloading {
        (0.0, tau, 0.0)
    } else {
        let (w, f) = split_torque(tau, alloc);
        (w, f, wheel.voltage_for_torque(w, wheel_speed))
    };
    let (fan1_setpoint, fan2_setpoint) = fan_setpoints(fan_torque, fan);
    AzimuthCommand { wheel_torque, fan_torque, wheel_voltage, fan1_setpoint, fan2_setpoint }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fan::RPM;

    #[test]
    fn fig_4_36_switches_at_110_and_220() {
        let p = AllocationParams::default();
        assert_eq!(split_torque(50.0, &p), (50.0, 0.0));
        assert_eq!(split_torque(110.0, &p), (110.0, 0.0));
        let (w, f) = split_torque(165.0, &p);
        assert!((w - 55.0).abs() < 1e-12 && (f - 110.0).abs() < 1e-12, "{w} {f}");
        assert_eq!(split_torque(220.0, &p), (0.0, 220.0));
        assert_eq!(split_torque(300.0, &p), (0.0, 300.0));
        assert_eq!(split_torque(-300.0, &p), (0.0, -300.0));
        let (w, f) = split_torque(-165.0, &p);
        assert!((w + 55.0).abs() < 1e-12 && (f + 110.0).abs() < 1e-12);
        // continuous across both thresholds, sum always the demand
        for k in 0..=3000 {
            let t = -300.0 + 0.2 * k as f64;
            let (w, f) = split_torque(t, &p);
            assert!((w + f - t).abs() < 1e-12);
            let (w2, _) = split_torque(t + 1e-9, &p);
            assert!((w2 - w).abs() < 1e-6);
        }
    }

    #[test]
    fn fan_setpoints_deliver_the_torque() {
        let fan = FanParams::default();
        for tau in [5.0, 110.0, 348.0, 500.0, 5000.0, 71_000.0, -500.0, -20.0] {
            let (s1, s2) = fan_setpoints(tau, &fan);
            let t = fan.moment_arm * (fan.propeller.thrust(s1) - fan.propeller.thrust(s2));
            assert!((t - tau).abs() < 1e-6 * tau.abs().max(1.0), "{tau}: {t} ({s1}, {s2})");
            for s in [s1, s2] {
                assert!(s == 0.0 || (s >= fan.min_speed - 1e-12 && s <= fan.max_speed + 1e-12), "{s}");
            }
        }
        // beyond 71.8 kN m: saturated at 200 rpm
        assert_eq!(fan_setpoints(1e6, &fan), (200.0 * RPM, 0.0));
        assert_eq!(fan_setpoints(0.0, &fan), (0.0, 0.0));
    }

    #[test]
    fn allocate_unloading_hands_everything_to_the_fans() {
        let (a, w, f) = (AllocationParams::default(), WheelParams::default(), FanParams::default());
        let c = allocate(50.0, 3.0, false, &a, &w, &f);
        assert_eq!((c.wheel_torque, c.fan_torque, c.fan1_setpoint, c.fan2_setpoint), (50.0, 0.0, 0.0, 0.0));
        assert!((c.wheel_voltage - w.voltage_for_torque(50.0, 3.0)).abs() < 1e-15);
        let c = allocate(50.0, 3.0, true, &a, &w, &f);
        assert_eq!((c.wheel_torque, c.fan_torque, c.wheel_voltage), (0.0, 50.0, 0.0));
        assert!(c.fan1_setpoint > c.fan2_setpoint && c.fan2_setpoint == f.min_speed);
    }
}
