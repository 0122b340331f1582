//! Drive physics of the aerostat's pointing actuators (Greenhalgh 2017, sections 4.6–4.8).
//!
//! * [`DcMotor`]: the armature and shaft equations 4.31–4.36 with the motor data of Tables 4.4
//!   (elevation), 4.5 (fans) and 4.6 (reaction wheel).
//! * [`ElevationDrive`]: two geared motors turning the aerostat about the elevation axis, the
//!   combined linear state-space model of eq 4.43, integrated exactly over a step by zero-order-hold
//!   discretisation ([`Zoh`]).
//! * [`AzimuthDrive`]: rotation about the tether axis by two ducted fans ([`fan`]) and a
//!   reaction wheel ([`wheel`]) with the torque allocation of Fig 4.36 ([`allocation`]), or the
//!   ideal torque actuator of Fig 4.21 (thesis 4.3, 4.8).
//!
//! SI units throughout; angles in radians.

pub mod allocation;
pub mod azimuth;
pub mod elevation;
pub mod fan;
pub mod wheel;
pub mod zoh;

pub use allocation::{allocate, fan_setpoints, split_torque, AllocationParams, AzimuthCommand};
pub use azimuth::{AzimuthDrive, AzimuthDriveParams, AzimuthMode, AzimuthState};
pub use fan::{FanParams, FanState, PidGains, Propeller, RPM};
pub use wheel::WheelParams;

pub use elevation::{ElevationDrive, ElevationDriveParams, ElevationState};
pub use zoh::Zoh;

use serde::{Deserialize, Serialize};

/// A brushless DC motor modelled as a brushed DC motor with ideal commutation (thesis 4.6,
/// after Miller 1989): `L di/dt + R i = v − K_ε ω` (4.31, 4.33) and `J dω/dt = K_m i − b ω`
/// (4.32, 4.34).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DcMotor {
    /// Armature resistance R (Ω).
    pub resistance: f64,
    /// Armature inductance L (H).
    pub inductance: f64,
    /// Torque constant K_m (N m/A); in SI the back-emf constant K_ε (V s/rad) has the same value.
    pub torque_constant: f64,
    /// Back-emf constant K_ε (V s/rad).
    pub emf_constant: f64,
    /// Rotor inertia J (kg m²).
    pub inertia: f64,
    /// Viscous friction b (N m s/rad).
    pub damping: f64,
    /// Rated supply voltage (V).
    pub rated_voltage: f64,
}

impl DcMotor {
    /// Allied Motion MF0310025-A00 BLDC motor, thesis Table 4.4 (the damping is the thesis'
    /// calculated value).
    pub fn allied_mf0310025() -> Self {
        DcMotor {
            resistance: 0.1,
            inductance: 0.69e-3,
            torque_constant: 1.268,
            emf_constant: 1.268,
            inertia: 0.018,
            damping: 0.156,
            rated_voltage: 48.0,
        }
    }

    /// Electrical time constant L/R (s).
    pub fn electrical_time_constant(&self) -> f64 {
        self.inductance / self.resistance
    }

    /// Steady-state speed at voltage `v` with no load torque (rad/s): from 4.35–4.36 with
    /// di/dt = dω/dt = 0, ω = K_m v / (R b + K_m K_ε).
    pub fn no_load_speed(&self, v: f64) -> f64 {
        self.torque_constant * v / (self.resistance * self.damping + self.torque_constant * self.emf_constant)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_4_4_motor_constants() {
        let m = DcMotor::allied_mf0310025();
        // L/R = 6.9 ms: the electrical pole at −145 s⁻¹ is what makes the model stiff.
        assert!((m.electrical_time_constant() - 6.9e-3).abs() < 1e-12);
        // Rated speed 341 rpm at 48 V is below the no-load speed (load torque 43.6 N m).
        let rated = 341.0 * 2.0 * std::f64::consts::PI / 60.0;
        let no_load = m.no_load_speed(48.0);
        assert!(no_load > rated, "no-load {no_load} rad/s vs rated {rated}");
        // And at rated torque the speed drop i R / K_ε matches the rated point within 10 %:
        // ω = (v − R τ/K_m)/K_ε − (b-term, small).
        let i_rated = 43.6 / m.torque_constant;
        let w = (48.0 - m.resistance * i_rated) / m.emf_constant;
        assert!((w - rated).abs() / rated < 0.1, "{w} vs {rated}");
    }
}
