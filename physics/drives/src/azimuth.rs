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
//!
//! While the drive is linear — demand in the wheel-only band, no unloading, the wheel voltage
//! inside its current and supply window, both fans off and unable to reach thrust — the
//! sub-step loop is itself a linear map of [θ_a, ω_a, ω_w, i_w] and the held demand and
//! disturbance, so a run of sub-steps is advanced at once by the power of that map (cached per
//! sub-step length and count), its energy by a quadratic form, and the regime is checked at the
//! start of every sub-step from precomputed rows of the map; otherwise, or if a check fails, the
//! loop runs. The two agree to rounding (`linear_map_matches_the_substep_loop`).

use crate::allocation::{allocate, AllocationParams, AzimuthCommand};
use crate::fan::{FanParams, FanState};
use crate::wheel::WheelParams;
use crate::zoh::{Zoh, ZohCache};
use nalgebra::{Matrix2, Matrix2x1, Matrix3, Matrix4, Matrix4x2, SMatrix, SVector, Vector1, Vector2, Vector3, Vector4};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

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

    /// Pure-torque model x = \[θ_a, ω_a\], u = \[τ\]: Fig 4.21 with damping b.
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
            0.0,
            1.0,
            0.0,
            0.0,
            0.0,
            -b / j,
            bw / j,
            -km / j,
            0.0,
            b / j,
            -bw * s,
            km * s,
            0.0,
            0.0,
            -m.emf_constant / m.inductance,
            -m.resistance / m.inductance,
        );
        let bm = Matrix4x2::new(0.0, 0.0, 0.0, 1.0 / j, 0.0, -1.0 / j, 1.0 / m.inductance, 0.0);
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
    #[serde(skip)]
    rigid: ZohCache<2, 1>,
    #[serde(skip)]
    wheel: ZohCache<4, 2>,
    #[serde(skip)]
    fan: ZohCache<2, 1>,
    /// Multi-sub-step maps of the linear regime, built from `wheel` and `fan`; derived data, so
    /// not part of a saved state (rebuilt on demand after a restore).
    #[serde(skip)]
    linear: LinearMaps,
}

/// Most sub-steps one [`LinearBlock`] covers (longer steps chain blocks).
const LINEAR_BLOCK_MAX: usize = 4096;
/// Most distinct (sub-step, length) blocks kept.
const LINEAR_CACHE_SIZE: usize = 4;

/// The exact map of `len` consecutive sub-steps of length `hs` while the drive is linear: the
/// demand in the wheel-only band of Fig 4.36, no unloading, the wheel voltage inside its current
/// and supply window, the fans commanded off with no thrust. Then each sub-step is
/// z ← M z for z = [θ_a, ω_a, ω_w, i_w, τ, τ_ext] (the wheel voltage of Fig 4.35 being affine in
/// ω_w and τ), the energy drawn per sub-step is the quadratic form zᵀ E z, and each idle fan's
/// [ω_m, i, derivative filter] evolves by a fixed 3 × 3 map.
#[derive(Clone, Debug)]
struct LinearBlock {
    hs: f64,
    len: usize,
    /// M^len.
    map: SMatrix<f64, 6, 6>,
    /// Σ_{k<len} (M^k)ᵀ E M^k: the energy of the block is zᵀ S z.
    energy: SMatrix<f64, 6, 6>,
    /// Row k: ω_w at the start of sub-step k as a function of z (for the regime checks).
    wheel_speed_rows: Vec<[f64; 6]>,
    /// An idle fan's 3 × 3 map to the power len.
    fan: Matrix3<f64>,
}

/// A small cache of [`LinearBlock`]s keyed by (sub-step, length); equal whatever it holds (it is
/// derived from the parameters and changes no result beyond rounding).
#[derive(Clone, Debug, Default)]
struct LinearMaps {
    blocks: Vec<Arc<LinearBlock>>,
    next: usize,
}

impl PartialEq for LinearMaps {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// The azimuth drive with its discretisations cached for the last (sub-)step size.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AzimuthDrive {
    pub params: AzimuthDriveParams,
    pub state: AzimuthState,
    /// The allocation of the last internal step.
    pub command: AzimuthCommand,
    caches: Caches,
    /// Advance linear stretches by the exact multi-sub-step map (default) instead of looping.
    #[serde(default = "yes")]
    linear_map: bool,
    /// Matrix exponentials computed so far by this instance (diagnostics: not saved with the state).
    #[serde(skip)]
    exponentials: u64,
    /// Internal sub-steps advanced by the linear map so far (diagnostics: not saved).
    #[serde(skip)]
    linear_substeps: u64,
    /// Failed fans (fan 1, fan 2): a fault input, set before each step by its owner (the FMU's
    /// `fan1_failed`/`fan2_failed`), so not part of the saved state.
    #[serde(skip)]
    failed_fans: [bool; 2],
}

fn yes() -> bool {
    true
}

/// Most internal sub-steps one communication step may take (10⁷, 10⁴ s at the 1 ms default):
/// bounds the work of a step.
pub const MAX_SUBSTEPS: f64 = 1e7;

impl AzimuthDrive {
    pub fn new(params: AzimuthDriveParams, state: AzimuthState) -> Self {
        AzimuthDrive {
            params,
            state,
            command: AzimuthCommand::default(),
            caches: Caches {
                rigid: ZohCache::default(),
                wheel: ZohCache::default(),
                fan: ZohCache::default(),
                linear: LinearMaps::default(),
            },
            linear_map: true,
            exponentials: 0,
            linear_substeps: 0,
            failed_fans: [false; 2],
        }
    }

    /// Marks fan 1 and fan 2 failed or working. A failed fan is modelled as seized (a jammed
    /// propeller or a drive that locks its rotor; the thesis has no fault model): from the next
    /// step on it is at rest, gets no voltage, gives no thrust and draws no power, while the
    /// allocation of Fig 4.36 still commands both fans as if they worked, so the working fan's
    /// law is unchanged and the failed one's share of the demand is simply missing.
    pub fn set_failed_fans(&mut self, failed: [bool; 2]) {
        self.failed_fans = failed;
    }

    /// The fans marked failed (fan 1, fan 2).
    pub fn failed_fans(&self) -> [bool; 2] {
        self.failed_fans
    }

    /// Chooses between the exact multi-sub-step map of linear stretches (`true`, the default)
    /// and the plain loop over every internal sub-step (`false`); the two agree to rounding.
    pub fn set_linear_map(&mut self, on: bool) {
        self.linear_map = on;
    }

    /// Matrix exponentials computed so far.
    pub fn exponentials_computed(&self) -> u64 {
        self.exponentials
    }

    /// Internal sub-steps advanced by the linear map (rather than the loop) so far.
    pub fn linear_substeps(&self) -> u64 {
        self.linear_substeps
    }

    /// Checks that a communication step `h` is positive, finite and within [`MAX_SUBSTEPS`]
    /// internal sub-steps.
    pub fn check_step(&self, h: f64) -> Result<(), String> {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!("communication step {h} s must be positive and finite"));
        }
        if self.params.mode == AzimuthMode::FansAndWheel && h / self.params.internal_step > MAX_SUBSTEPS {
            return Err(format!(
                "communication step {h} s is more than {MAX_SUBSTEPS:e} internal steps of {} s",
                self.params.internal_step
            ));
        }
        Ok(())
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
                for (f, failed) in self.state.fans.iter_mut().zip(self.failed_fans) {
                    if failed {
                        *f = FanState::default();
                    }
                }
                let n = self.substeps(h);
                let hs = h / n as f64;
                let mut left = n;
                // Linear stretches by the exact map; the last sub-step always by the loop so that
                // the held voltages and the allocation of the last sub-step are what it sets.
                if self.linear_map && self.linear_regime(demand) {
                    while left > 1 {
                        let len = (left - 1).min(LINEAR_BLOCK_MAX);
                        if !self.advance_linear(hs, len, demand, disturbance) {
                            break;
                        }
                        left -= len;
                    }
                }
                for _ in 0..left {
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
        let (z, computed) = self.caches.rigid.get(h, || p.rigid_matrices());
        self.exponentials += computed as u64;
        let x = z.apply(&Vector2::new(self.state.azimuth, self.state.rate), &Vector1::new(tau));
        self.state.azimuth = x[0];
        self.state.rate = x[1];
    }

    fn fan_zoh(&mut self, hs: f64) -> &Zoh<2, 1> {
        let p = &self.params.fan;
        let (z, computed) = self.caches.fan.get(hs, || (p.a_matrix(), p.b_matrix()));
        self.exponentials += computed as u64;
        z
    }

    fn wheel_zoh(&mut self, hs: f64) -> &Zoh<4, 2> {
        let p = &self.params;
        let (z, computed) = self.caches.wheel.get(hs, || p.wheel_matrices());
        self.exponentials += computed as u64;
        z
    }

    /// The conditions of the linear regime that hold for a whole communication step if they
    /// hold at its start: no unloading in progress, the demand in the wheel-only band (so both
    /// fan set-points are 0) and each fan unable to reach thrust or a non-zero voltage window.
    fn linear_regime(&self, demand: f64) -> bool {
        let p = &self.params;
        !self.state.unloading
            && demand.abs() <= p.allocation.wheel_only_below
            && self.state.fans.iter().all(|f| fan_stays_idle(f, &p.fan))
    }

    /// The wheel speeds (rad/s) at which the linear regime holds for demand `tau`: below the
    /// unloading speed, and with the wheel voltage of the allocation inside the current-limit
    /// window and the supply (Fig 4.35). Bounds pulled in by a relative 1e-9 so that rounding
    /// differences between the map and the loop cannot cross a switch.
    fn linear_wheel_speeds(&self, tau: f64) -> (f64, f64) {
        let w = &self.params.wheel;
        let m = &w.motor;
        let shrink = 1.0 - 1e-9;
        let mut lo = -w.max_speed * shrink;
        let mut hi = w.max_speed * shrink;
        // |b ω − τ| ≤ K i_max = peak torque (the window of `applied_voltage`)
        let peak = w.peak_torque * shrink;
        if m.damping > 0.0 {
            lo = lo.max((tau - peak) / m.damping);
            hi = hi.min((tau + peak) / m.damping);
        } else if tau.abs() > peak {
            return (1.0, -1.0);
        }
        // |v| ≤ V with v = c_ω ω + c_τ τ
        let (cw, ct) = wheel_voltage_coefficients(w);
        let v = w.supply_voltage * shrink;
        lo = lo.max((-v - ct * tau) / cw);
        hi = hi.min((v - ct * tau) / cw);
        (lo, hi)
    }

    /// Advances `len` sub-steps of `hs` by the exact map if the wheel speed stays inside the
    /// linear window at the start of each of them; otherwise changes nothing and returns false.
    fn advance_linear(&mut self, hs: f64, len: usize, demand: f64, disturbance: f64) -> bool {
        let (lo, hi) = self.linear_wheel_speeds(demand);
        let s = &self.state;
        let z = SVector::<f64, 6>::from([s.azimuth, s.rate, s.wheel_speed, s.wheel_current, demand, disturbance]);
        let b = self.linear_block(hs, len);
        for r in &b.wheel_speed_rows {
            let w = r[0] * z[0] + r[1] * z[1] + r[2] * z[2] + r[3] * z[3] + r[4] * z[4] + r[5] * z[5];
            if !(w >= lo && w <= hi) {
                return false;
            }
        }
        let z1 = b.map * z;
        let energy = z.dot(&(b.energy * z));
        let s = &mut self.state;
        s.azimuth = z1[0];
        s.rate = z1[1];
        s.wheel_speed = z1[2];
        s.wheel_current = z1[3];
        s.energy += energy;
        self.linear_substeps += len as u64;
        for f in s.fans.iter_mut() {
            if !(f.motor_speed == 0.0 && f.current == 0.0 && f.derivative == 0.0) {
                let x = b.fan * Vector3::new(f.motor_speed, f.current, f.derivative);
                f.motor_speed = x[0];
                f.current = x[1];
                f.derivative = x[2];
            }
            // what the speed loop does with a zero set-point
            f.integral = 0.0;
            f.voltage = 0.0;
        }
        true
    }

    /// The [`LinearBlock`] for (`hs`, `len`), from the cache or built (from the cached ZOHs).
    fn linear_block(&mut self, hs: f64, len: usize) -> Arc<LinearBlock> {
        if let Some(b) = self.caches.linear.blocks.iter().find(|b| b.hs == hs && b.len == len) {
            return b.clone();
        }
        let fz = *self.fan_zoh(hs);
        let wz = *self.wheel_zoh(hs);
        let (cw, ct) = wheel_voltage_coefficients(&self.params.wheel);
        // one sub-step: x ← Φ x + Γ [v, τ_ext], v = c_ω ω_w + c_τ τ; τ and τ_ext held
        let mut m = SMatrix::<f64, 6, 6>::identity();
        for i in 0..4 {
            for j in 0..4 {
                m[(i, j)] = wz.phi[(i, j)];
            }
            m[(i, 2)] += wz.gamma[(i, 0)] * cw;
            m[(i, 4)] = wz.gamma[(i, 0)] * ct;
            m[(i, 5)] = wz.gamma[(i, 1)];
        }
        // energy of one sub-step: v (i₀ + i₁)/2 h = (a z)(q z) with a z = v, q z = (i₀ + i₁) h/2
        let mut a = SMatrix::<f64, 1, 6>::zeros();
        a[2] = cw;
        a[4] = ct;
        let mut q = m.row(3).into_owned();
        q[3] += 1.0;
        q *= 0.5 * hs;
        let mut pw = SMatrix::<f64, 6, 6>::identity();
        let mut energy = SMatrix::<f64, 6, 6>::zeros();
        let mut rows = Vec::with_capacity(len);
        for _ in 0..len {
            let r = pw.row(2);
            rows.push([r[0], r[1], r[2], r[3], r[4], r[5]]);
            let (ap, qp) = (a * pw, q * pw);
            energy += 0.5 * (ap.transpose() * qp + qp.transpose() * ap);
            pw = m * pw;
        }
        // an idle fan: [ω, i] ← Φ [ω, i] (v = 0), d ← (t_f d + ω₁ − ω₀)/(t_f + h)
        let tf = self.params.fan.pid.derivative_filter;
        let g = 1.0 / (tf + hs);
        let fp = fz.phi;
        let step = Matrix3::new(
            fp[(0, 0)],
            fp[(0, 1)],
            0.0,
            fp[(1, 0)],
            fp[(1, 1)],
            0.0,
            (fp[(0, 0)] - 1.0) * g,
            fp[(0, 1)] * g,
            tf * g,
        );
        let mut fan = Matrix3::identity();
        for _ in 0..len {
            fan = step * fan;
        }
        let b = Arc::new(LinearBlock { hs, len, map: pw, energy, wheel_speed_rows: rows, fan });
        let c = &mut self.caches.linear;
        if c.blocks.len() < LINEAR_CACHE_SIZE {
            c.blocks.push(b.clone());
        } else {
            c.blocks[c.next] = b.clone();
            c.next = (c.next + 1) % LINEAR_CACHE_SIZE;
        }
        b
    }

    fn substep(&mut self, hs: f64, demand: f64, disturbance: f64) {
        let p = self.params;
        // unloading rule of 4.8.4
        {
            let s = &mut self.state;
            if !s.unloading && s.wheel_speed.abs() >= p.wheel.max_speed {
                s.unloading = true;
                s.unload_count += 1;
            } else if s.unloading && s.wheel_speed.abs() <= p.wheel.stop_speed {
                s.unloading = false;
            }
        }
        let cmd = allocate(demand, self.state.wheel_speed, self.state.unloading, &p.allocation, &p.wheel, &p.fan);
        // fans: PID, then exact motor step
        self.fan_zoh(hs);
        self.wheel_zoh(hs);
        let (fz, wz) = (self.caches.fan.peek(hs).expect("cached"), self.caches.wheel.peek(hs).expect("cached"));
        let s = &mut self.state;
        let mut fan_torque = 0.0;
        let mut energy = 0.0;
        for (k, sp) in [cmd.fan1_setpoint, cmd.fan2_setpoint].into_iter().enumerate() {
            let f = &mut s.fans[k];
            // a failed fan stays at rest (set so at the start of the step)
            if self.failed_fans[k] || sp <= 0.0 && f.motor_speed == 0.0 && f.current == 0.0 && f.derivative == 0.0 {
                // an idle fan at rest stays so: what the speed loop and the motor step give
                f.integral = 0.0;
                f.voltage = 0.0;
                continue;
            }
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

/// The wheel voltage of the allocation (`WheelParams::voltage_for_torque`) as c_ω ω + c_τ τ:
/// c_ω = R b/K_m + K_ε, c_τ = −R/K_m.
fn wheel_voltage_coefficients(w: &WheelParams) -> (f64, f64) {
    let m = &w.motor;
    (m.resistance * m.damping / m.torque_constant + m.emf_constant, -m.resistance / m.torque_constant)
}

/// Whether a fan commanded off (speed loop output 0) can neither give thrust nor be given a
/// voltage for as long as it stays off: with v = 0 the weighted energy
/// α J ω²/2 + L i²/2 (α = K_ε/K_m) does not grow (its rate is −α b ω² − R i²), so
/// |ω| ≤ √(ω₀² + L i₀²/(α J)) from now on; that bound must be below the cut-in speed of the
/// propeller and, with a current limit, below the speed where the window's lower edge
/// K_ε ω − R i_max leaves 0.
fn fan_stays_idle(f: &FanState, p: &FanParams) -> bool {
    let m = &p.motor;
    let alpha = m.emf_constant / m.torque_constant;
    let bound = (f.motor_speed * f.motor_speed + m.inductance * f.current * f.current / (alpha * p.total_inertia()))
        .sqrt()
        * (1.0 + 1e-9);
    let no_thrust = bound / p.gear_ratio < p.propeller.cut_in_speed();
    let limited = p.current_limit.is_finite() && p.current_limit > 0.0;
    let no_voltage = !limited || m.emf_constant * bound <= m.resistance * p.current_limit;
    no_thrust && no_voltage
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
    fn a_failed_fan_gives_no_thrust_and_draws_no_power_and_the_other_fan_is_unchanged() {
        // 120 N m: in the blend band of Fig 4.36, the fans' 20 N m is below the smallest running
        // thrust, so both fans run against each other (fan 1 pushing, fan 2 at 120 rpm)
        let mut ok = drive(AzimuthMode::FansAndWheel);
        let mut faulty = drive(AzimuthMode::FansAndWheel);
        run(&mut ok, 2.0, 0.01, 120.0);
        run(&mut faulty, 2.0, 0.01, 120.0);
        assert!(faulty.fan_thrusts()[1] > 0.0 && faulty.powers()[2] > 0.0, "fan 2 runs before its failure");
        faulty.set_failed_fans([false, true]);
        for _ in 0..300 {
            ok.step(0.01, 120.0, 0.0);
            faulty.step(0.01, 120.0, 0.0);
            assert_eq!(faulty.fan_thrusts()[1], 0.0);
            assert_eq!(faulty.powers()[2], 0.0);
            // the set-points do not depend on the aerostat's state: fan 1 follows the same law
            assert_eq!(faulty.state.fans[0], ok.state.fans[0]);
        }
        assert!(ok.powers()[2] > 0.0 && ok.fan_thrusts()[1] > 0.0);
        assert_eq!(faulty.state.fans[1], FanState::default());
        // without fan 2 opposing, the fans' torque on the aerostat is fan 1's alone
        assert_eq!(faulty.fan_torque(), faulty.params.fan.moment_arm * ok.fan_thrusts()[0]);
        assert!(faulty.fan_torque() > ok.fan_torque());
        // repaired: fan 2 starts again from rest
        faulty.set_failed_fans([false, false]);
        run(&mut faulty, 5.0, 0.01, 120.0);
        assert!(faulty.fan_thrusts()[1] > 0.0);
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
        let l =
            d.params.inertia * d.state.rate + d.params.wheel.rotating_inertia() * (d.state.rate + d.state.wheel_speed);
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
        assert!(
            d.state.wheel_speed.abs() <= wp.stop_speed + demand * h / wp.rotating_inertia(),
            "{}",
            d.state.wheel_speed
        );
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
        let schedule = |t: f64| {
            if t < 5.0 {
                5000.0
            } else if t < 10.0 {
                165.0
            } else if t < 20.0 {
                -60.0
            } else {
                -400.0
            }
        };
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
    /// A realistic demand: a slow sinusoid inside the wheel band with a disturbance, steps into
    /// the blend band and to the fans, a long push that saturates the wheel (unloading), and the
    /// return to the band while the fans spin down.
    fn realistic_demand(t: f64) -> (f64, f64) {
        let base = 80.0 * (0.07 * t).sin() + 15.0 * (0.9 * t).sin();
        let tau = if (40.0..43.0).contains(&t) {
            165.0
        } else if (60.0..61.5).contains(&t) {
            -900.0
        } else if (80.0..150.0).contains(&t) {
            105.0
        } else {
            base
        };
        (tau, 30.0 * (0.2 * t).cos())
    }

    #[test]
    fn linear_map_matches_the_substep_loop() {
        let mut fast = drive(AzimuthMode::FansAndWheel);
        fast.state.wheel_speed = -12.0;
        let mut slow = fast.clone();
        slow.set_linear_map(false);
        let h = 0.05;
        let mut max_rel = 0.0f64;
        for k in 0..4000 {
            let t = k as f64 * h;
            let (tau, dist) = realistic_demand(t);
            // also a step that is not a whole number of internal steps, now and then
            let hk = if k % 97 == 13 { 0.0371 } else { h };
            fast.step(hk, tau, dist);
            slow.step(hk, tau, dist);
            let (x, y) = (fast.state, slow.state);
            assert_eq!(x.unloading, y.unloading, "t {t}");
            assert_eq!(x.unload_count, y.unload_count, "t {t}");
            let (c, e) = (fast.command, slow.command);
            assert_eq!(
                (c.wheel_torque, c.fan_torque, c.fan1_setpoint, c.fan2_setpoint),
                (e.wheel_torque, e.fan_torque, e.fan1_setpoint, e.fan2_setpoint),
                "t {t}"
            );
            assert!((c.wheel_voltage - e.wheel_voltage).abs() <= 1e-9 * e.wheel_voltage.abs().max(1.0), "t {t}");
            for (u, v, scale) in [
                (x.azimuth, y.azimuth, 1.0),
                (x.rate, y.rate, 1e-4),
                (x.wheel_speed, y.wheel_speed, 1.0),
                (x.wheel_current, y.wheel_current, 1.0),
                (x.wheel_voltage, y.wheel_voltage, 1.0),
                (x.energy, y.energy, 1e3),
                (x.fans[0].motor_speed, y.fans[0].motor_speed, 1.0),
                (x.fans[1].motor_speed, y.fans[1].motor_speed, 1.0),
                (x.fans[0].derivative, y.fans[0].derivative, 1.0),
                (x.fans[1].current, y.fans[1].current, 1.0),
            ] {
                let rel = (u - v).abs() / u.abs().max(scale);
                max_rel = max_rel.max(rel);
                assert!(rel <= 1e-9, "t {t}: {u} vs {v}");
            }
        }
        // both regimes were visited: the wheel unloaded once, the fans ran, and most sub-steps
        // went by the map
        assert!(fast.state.unload_count >= 1, "{}", fast.state.unload_count);
        let total = 4000.0 * 50.0;
        let share = fast.linear_substeps() as f64 / total;
        assert!(share > 0.5 && share < 0.98, "linear share {share}");
        assert_eq!(slow.linear_substeps(), 0);
        eprintln!("linear share {share:.3}, largest relative difference {max_rel:.2e}");
    }

    #[test]
    fn linear_map_covers_long_steps_and_spin_down() {
        // a fan spinning down below cut-in is linear too; steps longer than one block chain blocks
        let mut fast = drive(AzimuthMode::FansAndWheel);
        fast.state.fans[0].motor_speed = 100.0;
        fast.state.fans[0].current = 20.0;
        fast.state.fans[1].derivative = -3.0;
        let mut slow = fast.clone();
        slow.set_linear_map(false);
        for k in 0..12 {
            let tau = if k % 2 == 0 { 60.0 } else { -40.0 };
            fast.step(5.0, tau, -10.0);
            slow.step(5.0, tau, -10.0);
            for (u, v) in [
                (fast.state.azimuth, slow.state.azimuth),
                (fast.state.wheel_speed, slow.state.wheel_speed),
                (fast.state.energy, slow.state.energy),
                (fast.state.fans[0].motor_speed, slow.state.fans[0].motor_speed),
                (fast.state.fans[0].current, slow.state.fans[0].current),
                (fast.state.fans[1].derivative, slow.state.fans[1].derivative),
            ] {
                assert!((u - v).abs() <= 1e-9 * u.abs().max(1e-6), "step {k}: {u} vs {v}");
            }
        }
        assert_eq!(fast.linear_substeps(), 12 * 4999);
        // ZOHs: one fan and one wheel exponential for the single sub-step length
        assert_eq!(fast.exponentials_computed(), 2);
    }

    #[test]
    fn absurd_steps_are_refused_and_a_nan_speed_does_not_panic() {
        let d = drive(AzimuthMode::FansAndWheel);
        assert!(d.check_step(1e300).is_err());
        assert!(d.check_step(f64::NAN).is_err());
        assert!(d.check_step(0.0).is_err());
        assert!(d.check_step(0.05).is_ok());
        assert!(d.params.wheel.applied_voltage(10.0, f64::NAN).is_nan());
        let mut d = d;
        d.state.wheel_speed = f64::NAN;
        d.step(0.01, 50.0, 0.0);
        assert!(d.state.azimuth.is_nan() || d.state.rate.is_nan() || d.state.wheel_speed.is_nan());
    }
}
