//! Elevation drive: two geared DC motors turning the aerostat about its elevation axis
//! (thesis 4.7.1–4.7.2, eqs 4.37–4.43, Table 4.4).

use crate::zoh::ZohCache;
use crate::DcMotor;
use nalgebra::{Matrix3, Matrix3x2, Vector2, Vector3};
use serde::{Deserialize, Serialize};

/// Parameters of the elevation drive.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ElevationDriveParams {
    /// Motor data (Table 4.4).
    pub motor: DcMotor,
    /// Number of motors on the elevation axis (2, 4.7.1); it multiplies the motor torque as in
    /// eq 4.37 (2τ₁).
    pub motor_count: f64,
    /// Gear ratio K_G = θ₁/θ₂ (1686, 4.7.1).
    pub gear_ratio: f64,
    /// Inertia J₂ of the load (the aerostat) about the elevation axis (kg m²): 3.21e7, the
    /// aerostat inertia of eq 4.29.
    pub load_inertia: f64,
    /// Viscous friction b₂ of the load (N m s/rad); the thesis gives none, default 0.
    pub load_damping: f64,
    /// Supply voltage limit (V): the applied voltage is clipped to ±this (48 V bus, 4.7.3).
    pub supply_voltage: f64,
}

impl Default for ElevationDriveParams {
    fn default() -> Self {
        ElevationDriveParams {
            motor: DcMotor::allied_mf0310025(),
            motor_count: 2.0,
            gear_ratio: 1686.0,
            load_inertia: 3.21e7,
            load_damping: 0.0,
            supply_voltage: 48.0,
        }
    }
}

impl ElevationDriveParams {
    /// Inertia reflected to the load side, J₂ + J₁K_G² (eq 4.42). Eq 4.37 counts the motor
    /// inertia and friction once although two motors turn; the model follows the thesis (the
    /// difference is 0.16 % of J and 0.5 % of the damping).
    pub fn equivalent_inertia(&self) -> f64 {
        self.load_inertia + self.motor.inertia * self.gear_ratio.powi(2)
    }

    /// Friction reflected to the load side, b₂ + b₁K_G² (eq 4.42).
    pub fn equivalent_damping(&self) -> f64 {
        self.load_damping + self.motor.damping * self.gear_ratio.powi(2)
    }

    /// State matrix A of eq 4.43 for x = [θ₂, ω₂, i].
    pub fn a_matrix(&self) -> Matrix3<f64> {
        let j = self.equivalent_inertia();
        let m = &self.motor;
        Matrix3::new(
            0.0,
            1.0,
            0.0,
            0.0,
            -self.equivalent_damping() / j,
            self.motor_count * self.gear_ratio * m.torque_constant / j,
            0.0,
            -self.gear_ratio * m.emf_constant / m.inductance,
            -m.resistance / m.inductance,
        )
    }

    /// Input matrix of eq 4.43 for u = [v, τ_E]: the voltage drives the armature current, the
    /// external torque τ_E acts on the load in the +θ direction (the sign of eq 4.43).
    pub fn b_matrix(&self) -> Matrix3x2<f64> {
        Matrix3x2::new(0.0, 0.0, 0.0, 1.0 / self.equivalent_inertia(), 1.0 / self.motor.inductance, 0.0)
    }

    /// Checks that the parameters describe a physical drive.
    pub fn validate(&self) -> Result<(), String> {
        let m = &self.motor;
        for (name, v) in [
            ("resistance", m.resistance),
            ("inductance", m.inductance),
            ("torque_constant", m.torque_constant),
            ("emf_constant", m.emf_constant),
            ("gear_ratio", self.gear_ratio),
            ("load_inertia", self.load_inertia),
            ("supply_voltage", self.supply_voltage),
            ("motor_count", self.motor_count),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} = {v} must be positive"));
            }
        }
        for (name, v) in
            [("motor inertia", m.inertia), ("motor damping", m.damping), ("load_damping", self.load_damping)]
        {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} = {v} must be non-negative"));
            }
        }
        Ok(())
    }
}

/// State x = [θ₂, ω₂, i] of eq 4.43.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ElevationState {
    /// Elevation angle of the load θ₂ (rad).
    pub angle: f64,
    /// Elevation rate ω₂ (rad/s).
    pub rate: f64,
    /// Armature current of each motor i (A).
    pub current: f64,
}

/// The elevation drive with its exact discretisation cached for the last step size.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ElevationDrive {
    pub params: ElevationDriveParams,
    pub state: ElevationState,
    #[serde(skip)]
    zoh: ZohCache<3, 2>,
    /// Matrix exponentials computed so far: one per distinct step size while at most
    /// `ZOH_CACHE_SIZE` are in use (the cache is reused only for an exactly equal step, since
    /// any other step needs its own Φ and Γ).
    #[serde(skip)]
    exponentials: u64,
    /// Whether the last step's voltage command was clipped to the supply.
    #[serde(default)]
    clipped: bool,
    /// Motors lost (a fault input, set before each step by its owner; not saved).
    #[serde(skip)]
    lost_motors: u32,
}

impl ElevationDrive {
    pub fn new(params: ElevationDriveParams, state: ElevationState) -> Self {
        ElevationDrive { params, state, zoh: ZohCache::default(), exponentials: 0, clipped: false, lost_motors: 0 }
    }

    /// Marks `lost` of the motors lost (at most all of them). A lost motor is disconnected: it
    /// gives no torque and draws no current, while its rotor still turns with the gear, which
    /// eq 4.37 counts once anyway. The torque term n K_G K_m i of eq 4.43 then counts the
    /// working motors only: one of the two lost halves the stall torque n K_G K_m V/R.
    pub fn set_lost_motors(&mut self, lost: u32) {
        let lost = lost.min(self.params.motor_count.floor().max(0.0) as u32);
        if lost != self.lost_motors {
            self.lost_motors = lost;
            // the cached discretisation is of the other motor count
            self.zoh = ZohCache::default();
        }
    }

    /// The motors marked lost.
    pub fn lost_motors(&self) -> u32 {
        self.lost_motors
    }

    /// The parameters with the working motors only.
    pub fn working_params(&self) -> ElevationDriveParams {
        ElevationDriveParams { motor_count: self.params.motor_count - self.lost_motors as f64, ..self.params }
    }

    /// Matrix exponentials computed so far.
    pub fn exponentials_computed(&self) -> u64 {
        self.exponentials
    }

    /// Whether the last step clipped its voltage command to the supply.
    pub fn clipped(&self) -> bool {
        self.clipped
    }

    /// The voltage actually applied for a commanded `v`: clipped to the supply.
    pub fn applied_voltage(&self, v: f64) -> f64 {
        v.clamp(-self.params.supply_voltage, self.params.supply_voltage)
    }

    /// Advances the drive by `h` seconds with the commanded voltage `v` and external torque
    /// `tau_e` held constant; exact for the linear model (no dependence on how a time span is cut
    /// into steps). Returns the applied voltage.
    pub fn step(&mut self, h: f64, v: f64, tau_e: f64) -> f64 {
        let va = self.applied_voltage(v);
        self.clipped = va != v;
        let p = self.working_params();
        let (zoh, computed) = self.zoh.get(h, || (p.a_matrix(), p.b_matrix()));
        self.exponentials += computed as u64;
        let x = Vector3::new(self.state.angle, self.state.rate, self.state.current);
        let x1 = zoh.apply(&x, &Vector2::new(va, tau_e));
        self.state = ElevationState { angle: x1[0], rate: x1[1], current: x1[2] };
        va
    }

    /// Motor shaft speed ω₁ = K_G ω₂ (eq 4.41) (rad/s).
    pub fn motor_speed(&self) -> f64 {
        self.params.gear_ratio * self.state.rate
    }

    /// Torque of each motor K_m i (N m, eq 4.34).
    pub fn motor_torque(&self) -> f64 {
        self.params.motor.torque_constant * self.state.current
    }

    /// Electrical power drawn by all working motors at applied voltage `v`: n v i (W).
    pub fn electrical_power(&self, v: f64) -> f64 {
        self.working_params().motor_count * v * self.state.current
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_splitting_does_not_change_the_result() {
        let mut a = ElevationDrive::new(ElevationDriveParams::default(), ElevationState::default());
        let mut b = a.clone();
        for k in 0..50 {
            let v = 48.0 * ((k as f64) * 0.3).sin();
            a.step(0.1, v, 1.0e4);
            for _ in 0..10 {
                b.step(0.01, v, 1.0e4);
            }
        }
        for (x, y) in [(a.state.angle, b.state.angle), (a.state.rate, b.state.rate), (a.state.current, b.state.current)]
        {
            assert!((x - y).abs() <= 1e-9 * x.abs().max(1e-12), "{x} vs {y}");
        }
    }

    #[test]
    fn steady_speed_matches_the_dc_balance() {
        // With v held, the drive settles where K_G K_ε ω + R i = v and n K_G K_m i = b_eq ω.
        let p = ElevationDriveParams::default();
        let mut d = ElevationDrive::new(p, ElevationState::default());
        for _ in 0..200 {
            d.step(0.5, 48.0, 0.0);
        }
        let m = p.motor;
        let kg = p.gear_ratio;
        let w = 48.0
            / (kg * m.emf_constant + m.resistance * p.equivalent_damping() / (p.motor_count * kg * m.torque_constant));
        assert!((d.state.rate - w).abs() / w < 1e-9, "{} vs {w}", d.state.rate);
        // about 1.28 deg/s at the load
        assert!((w.to_degrees() - 1.28).abs() < 0.02, "{}", w.to_degrees());
    }

    #[test]
    fn a_lost_motor_halves_the_stall_torque() {
        // Steady state of eq 4.43 with v and τ_E held: i = (v − K_G K_ε ω)/R and
        // b_eq ω = n K_G K_m i + τ_E, so ω = (n K_G K_m v/R + τ_E) / (b_eq + n K_G² K_m K_ε/R).
        let p = ElevationDriveParams::default();
        let m = p.motor;
        let kg = p.gear_ratio;
        let stall = |n: f64| n * kg * m.torque_constant * 48.0 / m.resistance;
        // a load of 3/4 of the two motors' stall torque: two motors lift it, one cannot
        let tau_e = -0.75 * stall(2.0);
        assert_eq!(stall(1.0), 0.5 * stall(2.0));
        for (lost, n) in [(0, 2.0), (1, 1.0)] {
            let mut d = ElevationDrive::new(p, ElevationState::default());
            d.set_lost_motors(lost);
            for _ in 0..400 {
                d.step(0.5, 48.0, tau_e);
            }
            let w = (stall(n) + tau_e)
                / (p.equivalent_damping() + n * kg * kg * m.torque_constant * m.emf_constant / m.resistance);
            assert!((d.state.rate - w).abs() <= 1e-9 * w.abs(), "lost {lost}: {} vs {w}", d.state.rate);
            assert_eq!(d.electrical_power(48.0), n * 48.0 * d.state.current);
            if lost == 0 {
                assert!(w > 0.0, "two motors lift the load");
            } else {
                assert!(w < 0.0, "one motor is back-driven");
            }
        }
        // more lost than there are: all of them, the load coasts under τ_E alone
        let mut d = ElevationDrive::new(p, ElevationState::default());
        d.set_lost_motors(5);
        assert_eq!((d.lost_motors(), d.working_params().motor_count), (2, 0.0));
        d.step(1e-3, 48.0, 0.0);
        assert_eq!(d.state.rate, 0.0);
    }

    #[test]
    fn supply_limit_clips_the_voltage() {
        let d = ElevationDrive::new(ElevationDriveParams::default(), ElevationState::default());
        assert_eq!(d.applied_voltage(2560.0), 48.0);
        assert_eq!(d.applied_voltage(-100.0), -48.0);
        assert_eq!(d.applied_voltage(12.5), 12.5);
    }

    #[test]
    fn disturbance_torque_accelerates_the_load_by_tau_over_j() {
        // Motors unpowered and at rest: the initial acceleration is τ_E / J_eq (eq 4.43).
        let p = ElevationDriveParams::default();
        let mut d = ElevationDrive::new(p, ElevationState::default());
        let h = 1e-4;
        d.step(h, 0.0, 5.0e4);
        let expect = 5.0e4 / p.equivalent_inertia() * h;
        assert!((d.state.rate - expect).abs() / expect < 1e-2, "{} vs {expect}", d.state.rate);
    }
    #[test]
    fn one_exponential_per_distinct_step() {
        let mut d = ElevationDrive::new(ElevationDriveParams::default(), ElevationState::default());
        // a fixed-step run computes Φ and Γ once
        for k in 0..1000 {
            d.step(0.05, 10.0 * (k as f64 * 0.01).sin(), 0.0);
        }
        assert_eq!(d.exponentials_computed(), 1);
        // a shorter last step: one more; back to the first: cached
        d.step(0.02, 1.0, 0.0);
        assert_eq!(d.exponentials_computed(), 2);
        d.step(0.05, 1.0, 0.0);
        assert_eq!(d.exponentials_computed(), 2);
        // a step one ulp away is a different step: computed, not reused
        d.step(0.05f64.next_up(), 1.0, 0.0);
        assert_eq!(d.exponentials_computed(), 3);
        // a master's t(k+1) − t(k) over the 1650-1950 s window: two distinct values, two exponentials
        let mut d = ElevationDrive::new(ElevationDriveParams::default(), ElevationState::default());
        let t = |k: u64| 1650.0 + k as f64 * 0.05;
        let steps: std::collections::BTreeSet<u64> = (0..6000).map(|k| (t(k + 1) - t(k)).to_bits()).collect();
        for k in 0..6000 {
            d.step(t(k + 1) - t(k), 5.0, 0.0);
        }
        assert_eq!(d.exponentials_computed(), steps.len() as u64);
        assert_eq!(steps.len(), 2);
        // the nominal step k·h of a master (`(k + 1) h − k h` drifts, `h` does not)
        let h = 0.05;
        let distinct: std::collections::BTreeSet<u64> =
            (0..1_224_000u64).map(|k| ((k + 1) as f64 * h - k as f64 * h).to_bits()).collect();
        assert!(distinct.len() > 1, "time differences take {} values", distinct.len());
    }
}
