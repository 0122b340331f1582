//! The azimuth drive: rotation θ_a of the aerostat about the tether axis (inertia 3.21e7 kg m²,
//! 4.5.1) under the torque of two opposing ducted fans and a reaction wheel (4.3, 4.8.2–4.8.4),
//! or, in [`AzimuthMode::PureTorque`], the ideal actuator of Fig 4.21 (J θ̈ = τ − b θ̇).
//!
//! Integration (mode fans + wheel): a fixed internal step h_i (default 1 ms, the rate of the
//! digital drive electronics) cuts each communication step into n = ⌈h/h_i⌉ equal sub-steps. Per
//! sub-step the allocation (Fig 4.36), the unloading rule (4.8.4), the fan PIDs and the drive
//! limits are evaluated once and their voltages held; the linear parts are then advanced exactly
//! by zero-order-hold discretisation ([`Zoh`]): each fan motor [ω_m, i] (2 states), and the
//! aerostat with the wheel [θ_a, ω_a, ω_w, i_w] (4 states, inputs wheel voltage and external
//! torque). The fan thrust, nonlinear in the fan speed, enters the aerostat as the mean of its
//! values at the two ends of the sub-step (the fans do not depend on the aerostat, so this is
//! explicit). Motor poles (L/R ≈ 10 ms, the fan's ≈ 75 rad/s pair) are integrated exactly, so
//! there is no stability limit; results depend on the communication step only through where the
//! inputs change.

use crate::allocation::{allocate, AllocationParams, AzimuthCommand};
use crate::fan::{FanParams, FanState};
use crate::wheel::WheelParams;
use crate::Zoh;
use nalgebra::{Matrix2, Matrix2x1, Matrix4, Matrix4x2, Vector1, Vector2, Vector4};
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum AzimuthMode {
    /// Fig 4.21: the applied torque equals the demand.
    PureTorque,
    /// Two fans and a reaction wheel with the allocation of Fig 4.36.
    FansAndWheel,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AzimuthDriveParams {
    pub mode: AzimuthMode,
    /// Aerostat inertia about the tether axis (kg m²): 3.21e7 (4.5.1).
    pub inertia: f64,
    /// Viscous damping of the aerostat's rotation (N m s/rad): 0 (Fig 4.21, "b is assumed to be 0").
    pub damping: f64,
    pub wheel: WheelParams,
    pub fan: FanParams,
    pub allocation: AllocationParams,
    /// Internal step of the drive electronics and integration (s): 1 ms.
    pub internal_step: f64,
}

impl Default for AzimuthDriveParams {
    fn default() -> Self {
        AzimuthDriveParams {
            mode: AzimuthMode::FansAndWheel,
            inertia: 3.21e7,
            damping: 0.0,
            wheel: WheelParams::default(),
            fan: FanParams::default(),
            allocation: AllocationParams::default(),
            internal_step: 1e-3,
        }
    }
}

impl AzimuthDriveParams {
    pub fn validate(&self) -> Result<(), String> {
        if !(self.inertia.is_finite() && self.inertia > 0.0) {
            return Err(format!("inertia = {} must be positive", self.inertia));
        }
        if !(self.damping.is_finite() && self.damping >= 0.0) {
            return Err(format!("damping = {} must be non-negative", self.damping));
        }
        if !(self.internal_step.is_finite() && self.internal_step > 0.0) {
            return Err(format!("internal_step = {} must be positive", self.internal_step));
        }
        self.wheel.validate()?;
        self.fan.validate()?;
        self.allocation.validate()
    }

    /// Pure-torque model x = [θ_a, ω_a], u = [τ]: Fig 4.21 with damping b.
    pub fn rigid_matrices(&self) -> (Matrix2<f64>, Matrix2x1<f64>) {
        let j = self.inertia;
        (Matrix2::new(0.0, 1.0, 0.0, -self.damping / j), Matrix2x1::new(0.0, 1.0 / j))
    }

    /// Aerostat + wheel, x = [θ_a, ω_a, ω_w, i_w] with ω_w the wheel speed relative to the
    /// aerostat, u = [v_w, τ_ext]:
    /// J_w (ω̇_a + ω̇_w) = K_m i − b_w ω_w (the wheel, Fig 4.35),
    /// J ω̇_a = −(K_m i − b_w ω_w) + τ_ext − b ω_a (the reaction on the aerostat),
    /// L i̇ = v − R i − K_ε ω_w.
    pub fn wheel_matrices(&self) -> (Matrix4<f64>, Matrix4x2<f64>) {
        let m = &self.wheel.motor;
        let (j, jw) = (self.inertia, self.wheel.rotating_inertia());
        let (km, bw, b) = (m.torque_constant, m.damping, self.damping);
        let s = 1.0 / jw + 1.0 / j;
        let a = Matrix4::new(
            0.0, 1.0, 0.0, 0.0,
            0.0, -b / j, bw / j, -km / j,
            0.0, b / j, -bw * s, km * s,
            0.0, 0.0, -m.emf_constant / m.inductance, -m.resistance / m.inductance,
        );
        let bm = Matrix4x2::new(
            0.0, 0.0,
            0.0, 1.0 / j,
            0.0, -1.0 / j,
            1.0 / m.inductance, 0.0,
        );
        (a, bm)
    }
}

/// The full state of the drive.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AzimuthState {
    /// θ_a (rad), not wrapped.
    pub azimuth: f64,
    /// ω_a (rad/s).
    pub rate: f64,
    /// Wheel speed relative to the aerostat (rad/s).
    pub wheel_speed: f64,
    /// Wheel armature current (A).
    pub wheel_current: f64,
    /// Wheel voltage applied over the last internal step (V).
    pub wheel_voltage: f64,
    /// Unloading in progress (4.8.4).
    pub unloading: bool,
    pub fans: [FanState; 2],
    /// Electrical energy drawn by all actuators since the start (J; regeneration counts negative).
    pub energy: f64,
    /// Number of unloading cycles started.
    pub unload_count: u32,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Caches {
    rigid: Option<Zoh<2, 1>>,
    wheel: Option<Zoh<4, 2>>,
    fan: Option<Zoh<2, 1>>,
}

/// The azimuth drive with its discretisations cached for the last (sub-)step size.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AzimuthDrive {
    pub params: AzimuthDriveParams,
    pub state: AzimuthState,
    /// The allocation of the last internal step.
    pub command: AzimuthCommand,
    caches: Caches,
}

impl AzimuthDrive {
    pub fn new(params: AzimuthDriveParams, state: AzimuthState) -> Self {
        AzimuthDrive { params, state, command: AzimuthCommand::default(), caches: Caches { rigid: None, wheel: None, fan: None } }
    }

    /// Number of internal sub-steps for a communication step `h`.
    pub fn substeps(&self, h: f64) -> usize {
        ((h / self.params.internal_step) * (1.0 - 1e-12)).ceil().max(1.0) as usize
    }

    /// Advances by `h` s with `demand` (the torque asked for) and the external `disturbance`
    /// torque held over the step.
    pub fn step(&mut self, h: f64, demand: f64, disturbance: f64) {
        match self.params.mode {
            AzimuthMode::PureTorque => self.step_pure(h, demand + disturbance),
            AzimuthMode::FansAndWheel => {
                let n = self.substeps(h);
                let hs = h / n as f64;
                for _ in 0..n {
                    self.substep(hs, demand, disturbance);
                }
            }
        }
    }

    fn step_pure(&mut self, h: f64, tau: f64) {
        let p = &self.params;
        if p.damping == 0.0 {
            // J θ̈ = τ with τ held: the closed form (what the ZOH gives, without its rounding)
            let acc = tau / p.inertia;
            self.state.azimuth += self.state.rate * h + 0.5 * acc * h * h;
            self.state.rate += acc * h;
            return;
        }
        let z = match &self.caches.rigid {
            Some(z) if z.step == h => z,
            _ => {
                let (a, b) = p.rigid_matrices();
                self.caches.rigid.insert(Zoh::new(&a, &b, h))
            }
        };
        let x = z.apply(&Vector2::new(self.state.azimuth, self.state.rate), &Vector1::new(tau));
        self.state.azimuth = x[0];
        self.state.rate = x[1];
    }

    fn substep(&mut self, hs: f64, demand: f64, disturbance: f64) {
        let p = self.params;
        let s = &mut self.state;
        // unloading rule of 4.8.4
        if !s.unloading && s.wheel_speed.abs() >= p.wheel.max_speed {
            s.unloading = true;
            s.unload_count += 1;
        } else if s.unloading && s.wheel_speed.abs() <= p.wheel.stop_speed {
            s.unloading = false;
        }
        let cmd = allocate(demand, s.wheel_speed, s.unloading, &p.allocation, &p.wheel, &p.fan);
        // fans: PID, then exact motor step
        let fz = match &self.caches.fan {
            Some(z) if z.step == hs => z,
            _ => self.caches.fan.insert(Zoh::new(&p.fan.a_matrix(), &p.fan.b_matrix(), hs)),
        };
        let mut fan_torque = 0.0;
        let mut energy = 0.0;
        for (k, sp) in [cmd.fan1_setpoint, cmd.fan2_setpoint].into_iter().enumerate() {
            let f = &mut s.fans[k];
            let sign = if k == 0 { 1.0 } else { -1.0 };
            let thrust0 = f.thrust(&p.fan);
            let v = f.control(&p.fan, sp, hs);
            let (w0, i0) = (f.motor_speed, f.current);
            let x = fz.apply(&Vector2::new(w0, i0), &Vector1::new(v));
            f.motor_speed = x[0];
            f.current = x[1];
            f.update_derivative(&p.fan, w0, hs);
            let thrust1 = f.thrust(&p.fan);
            fan_torque += sign * p.fan.moment_arm * 0.5 * (thrust0 + thrust1);
            energy += v * 0.5 * (i0 + f.current) * hs;
        }
        // aerostat + wheel: exact step
        let vw = p.wheel.applied_voltage(cmd.wheel_voltage, s.wheel_speed);
        let wz = match &self.caches.wheel {
            Some(z) if z.step == hs => z,
            _ => {
                let (a, b) = p.wheel_matrices();
                self.caches.wheel.insert(Zoh::new(&a, &b, hs))
            }
        };
        let i0 = s.wheel_current;
        let x = wz.apply(
            &Vector4::new(s.azimuth, s.rate, s.wheel_speed, s.wheel_current),
            &Vector2::new(vw, fan_torque + disturbance),
        );
        s.azimuth = x[0];
        s.rate = x[1];
        s.wheel_speed = x[2];
        s.wheel_current = x[3];
        s.wheel_voltage = vw;
        energy += vw * 0.5 * (i0 + s.wheel_current) * hs;
        s.energy += energy;
        self.command = cmd;
    }

    /// Thrust of each fan (N).
    pub fn fan_thrusts(&self) -> [f64; 2] {
        let f = &self.params.fan;
        [self.state.fans[0].thrust(f), self.state.fans[1].thrust(f)]
    }

    /// Torque of the fans on the aerostat (N m).
    pub fn fan_torque(&self) -> f64 {
        let [a, b] = self.fan_thrusts();
        self.params.fan.moment_arm * (a - b)
    }

    /// Torque of the wheel on the aerostat (N m).
    pub fn wheel_torque(&self) -> f64 {
        self.params.wheel.reaction_torque(self.state.wheel_current, self.state.wheel_speed)
    }

    /// Total actuator torque on the aerostat (N m) in fans + wheel mode, from the state.
    pub fn actuator_torque(&self) -> f64 {
        self.fan_torque() + self.wheel_torque()
    }

    /// Wheel angular momentum relative to the aerostat (N m s).
    pub fn wheel_momentum(&self) -> f64 {
        self.params.wheel.momentum(self.state.wheel_speed)
    }

    /// Electrical power of the wheel and each fan (W): voltage held over the last internal step
    /// times the current at its end.
    pub fn powers(&self) -> [f64; 3] {
        let s = &self.state;
        [s.wheel_voltage * s.wheel_current, s.fans[0].power(), s.fans[1].power()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fan::RPM;

    fn drive(mode: AzimuthMode) -> AzimuthDrive {
        AzimuthDrive::new(AzimuthDriveParams { mode, ..Default::default() }, AzimuthState::default())
    }

    fn run(d: &mut AzimuthDrive, t: f64, h: f64, demand: f64) {
        let n = (t / h).round() as usize;
        for _ in 0..n {
            d.step(h, demand, 0.0);
        }
    }

    #[test]
    fn pure_torque_is_j_theta_ddot_equals_tau() {
        let j = 3.21e7;
        for h in [0.01, 0.1] {
            let mut d = drive(AzimuthMode::PureTorque);
            d.state.rate = 1e-3;
            // piecewise-constant torque: 43.2 MN m for 2 s, then -1e6 for 3 s
            run(&mut d, 2.0, h, 43.2e6);
            let (a1, w1) = (43.2e6 / j, 1e-3 + 43.2e6 / j * 2.0);
            let th1 = 1e-3 * 2.0 + 0.5 * a1 * 4.0;
            assert!((d.state.azimuth - th1).abs() < 1e-12 * th1, "{} vs {th1}", d.state.azimuth);
            assert!((d.state.rate - w1).abs() < 1e-12 * w1);
            run(&mut d, 3.0, h, -1e6);
            let a2 = -1e6 / j;
            let th2 = th1 + w1 * 3.0 + 0.5 * a2 * 9.0;
            assert!((d.state.azimuth - th2).abs() < 1e-12 * th2, "{} vs {th2}", d.state.azimuth);
            assert!((d.state.rate - (w1 + a2 * 3.0)).abs() < 1e-12 * w1);
        }
        // the disturbance adds to the demand
        let mut d = drive(AzimuthMode::PureTorque);
        d.step(1.0, 2e6, -1e6);
        assert!((d.state.rate - 1e6 / j).abs() < 1e-15);
        // with damping: the ZOH against the closed form ω = τ/b (1 − e^{−bt/J})
        let mut d = AzimuthDrive::new(
            AzimuthDriveParams { mode: AzimuthMode::PureTorque, damping: 1e6, ..Default::default() },
            AzimuthState::default(),
        );
        run(&mut d, 50.0, 0.1, 1e5);
        let w = 1e5 / 1e6 * (1.0 - (-1e6 * 50.0 / j).exp());
        assert!((d.state.rate - w).abs() < 1e-10 * w, "{} vs {w}", d.state.rate);
    }

    #[test]
    fn wheel_step_below_110_is_delivered_by_the_wheel_within_its_time_constant() {
        let mut d = drive(AzimuthMode::FansAndWheel);
        let m = d.params.wheel.motor;
        let tau_e = m.inductance / m.resistance; // 10.3 ms
        let h = 0.001;
        let mut t63 = None;
        for k in 1..=200 {
            d.step(h, 100.0, 0.0);
            if t63.is_none() && d.actuator_torque() >= 63.2 {
                t63 = Some(k as f64 * h);
            }
        }
        let t63 = t63.expect("reached 63 %");
        // first-order electrical response (one internal step of command latency)
        assert!(t63 <= tau_e + 2e-3, "t63 {t63} vs L/R {tau_e}");
        assert!((d.actuator_torque() - 100.0).abs() < 0.1, "{}", d.actuator_torque());
        assert_eq!(d.fan_torque(), 0.0);
        assert_eq!(d.state.fans[0].motor_speed, 0.0);
        // the wheel is accelerating in the opposite sense to the torque it gives the aerostat
        assert!(d.state.wheel_speed < 0.0);
        // the aerostat's rate follows the delivered impulse: J ω_a + J_w (ω_a + ω_w) = ∫τ_ext = 0
        let l = d.params.inertia * d.state.rate + d.params.wheel.rotating_inertia() * (d.state.rate + d.state.wheel_speed);
        assert!(l.abs() < 1e-9 * d.params.inertia * d.state.rate.abs(), "{l}");
    }

    #[test]
    fn wheel_saturates_then_unloads_and_restarts() {
        let mut d = drive(AzimuthMode::FansAndWheel);
        let wp = d.params.wheel;
        let h = 0.05;
        let demand = 100.0;
        let mut t = 0.0;
        while !d.state.unloading {
            d.step(h, demand, 0.0);
            t += h;
            assert!(t < 100.0, "never saturated");
        }
        // J_w ω_max / τ = 48.8 s
        let expect = wp.rotating_inertia() * wp.max_speed / demand;
        assert!((t - expect).abs() < 0.02 * expect, "saturated at {t} s, expected {expect}");
        let t_unload = t;
        assert!((d.state.wheel_speed + wp.max_speed).abs() < 0.01 * wp.max_speed, "{}", d.state.wheel_speed);
        assert!((d.wheel_momentum() + 4880.0).abs() < 0.01 * 4880.0, "{}", d.wheel_momentum());
        // braking: within a second the wheel gives the aerostat the peak torque the other way
        run(&mut d, 0.5, h, demand);
        assert!((d.wheel_torque() + wp.peak_torque).abs() < 0.01 * wp.peak_torque, "{}", d.wheel_torque());
        assert!(d.state.wheel_voltage.abs() < wp.supply_voltage);
        // and the fans take the whole demand meanwhile (running against each other below 348 N m)
        run(&mut d, 2.0, h, demand);
        assert!((d.fan_torque() - demand).abs() < 1.0, "fans {}", d.fan_torque());
        assert!(d.state.fans[1].propeller_speed(&d.params.fan) > 119.0 * RPM);
        t += 2.5;
        while d.state.unloading {
            d.step(h, demand, 0.0);
            t += h;
            assert!(t - t_unload < 120.0, "never stopped");
        }
        // stopped (the restart within the same step has moved it by at most τ h / J_w)
        assert!(d.state.wheel_speed.abs() <= wp.stop_speed + demand * h / wp.rotating_inertia(), "{}", d.state.wheel_speed);
        let stop_time = t - t_unload;
        assert!(stop_time > 5.0 && stop_time < 60.0, "{stop_time}");
        // restart: the wheel takes the demand back and spins up again
        run(&mut d, 5.0, h, demand);
        assert!(!d.state.unloading && d.state.unload_count == 1);
        assert!(d.state.wheel_speed < -0.5, "{}", d.state.wheel_speed);
        assert!((d.actuator_torque() - demand).abs() < 2.0, "{}", d.actuator_torque());
        assert!(d.fan_torque().abs() < 1.0);
        eprintln!("saturated at {t_unload:.2} s, stopped after {stop_time:.2} s");
    }

    #[test]
    fn fans_deliver_500_and_saturate_at_71_5_kn_m() {
        let mut d = drive(AzimuthMode::FansAndWheel);
        run(&mut d, 3.0, 0.1, 500.0);
        assert!((d.actuator_torque() - 500.0).abs() < 0.5, "{}", d.actuator_torque());
        assert!(d.wheel_torque().abs() < 1e-6, "{}", d.wheel_torque());
        assert_eq!(d.state.fans[1].motor_speed, 0.0);
        let mut d = drive(AzimuthMode::FansAndWheel);
        run(&mut d, 3.0, 0.1, -1e6);
        let f = &d.params.fan;
        assert!((d.state.fans[1].propeller_speed(f) - 200.0 * RPM).abs() < 1e-3);
        assert!((d.actuator_torque() + 71_500.0).abs() < 0.01 * 71_500.0, "{}", d.actuator_torque());
        // steady power of a fan at 200 rpm
        let p = d.powers()[2];
        assert!(p > 30e3 && p < 40e3, "{p}");
    }

    #[test]
    fn blend_region_shares_between_wheel_and_fans() {
        let mut d = drive(AzimuthMode::FansAndWheel);
        run(&mut d, 3.0, 0.1, 165.0);
        assert!((d.wheel_torque() - 55.0).abs() < 0.5, "{}", d.wheel_torque());
        assert!((d.fan_torque() - 110.0).abs() < 0.5, "{}", d.fan_torque());
    }

    #[test]
    fn communication_step_does_not_matter() {
        let mut a = drive(AzimuthMode::FansAndWheel);
        let mut b = a.clone();
        let schedule = |t: f64| if t < 5.0 { 5000.0 } else if t < 10.0 { 165.0 } else if t < 20.0 { -60.0 } else { -400.0 };
        for k in 0..300 {
            let t = k as f64 * 0.1;
            let tau = schedule(t);
            a.step(0.1, tau, 50.0);
            for _ in 0..10 {
                b.step(0.01, tau, 50.0);
            }
            let (x, y) = (a.state, b.state);
            for (u, v, scale) in [
                (x.azimuth, y.azimuth, 1e-6),
                (x.rate, y.rate, 1e-8),
                (x.wheel_speed, y.wheel_speed, 1e-6),
                (x.fans[0].motor_speed, y.fans[0].motor_speed, 1e-3),
                (x.energy, y.energy, 1.0),
            ] {
                assert!((u - v).abs() <= 1e-9 * u.abs().max(scale), "t {t}: {u} vs {v}");
            }
        }
    }
}
