//! Azimuth control design of the aerostat (Greenhalgh 2017, 4.8.1), run by the `control-design`
//! binary (see README):
//!
//! * [`lqr_kleinman`]: the LQR gain of the Fig 4.21 model by Newton–Kleinman iteration on the
//!   continuous algebraic Riccati equation (nalgebra), cross-checked against the closed form
//!   [`control::azimuth::lqr_double_integrator`];
//! * [`SunDay`]: the midsummer Sun path (PSA, `atmosphere`) and the tracking demand of
//!   `control::tracking` for a fixed tether (limit condition: 27.47° South), on a 1 s grid;
//! * [`simulate`]: the pure-torque loop `J θ̈ = sat(−K [θ − θ_d, ω])` (RK4), with the day's
//!   demand, a 180° step or the gust disturbance;
//! * [`pattern_search`]: the pattern search of 4.8.1 over (Q0, Q1, R).

use atmosphere::{sun_position_psa, UtcDateTime, PSA_2020};
use control::azimuth::{lqr_double_integrator, AzimuthLaw, TORQUE_LIMIT};
use control::geometry::{exact_actuation, sun_vector, tether_vector, Actuation, LocalAxes};
use control::tracking::{tracking_demand, AEROSTAT_INERTIA, TRACKING_TOLERANCE};
use nalgebra::{Matrix2, Matrix4, Vector2, Vector4};
use std::f64::consts::PI;
use study_search::{poll_search, Box_, Poll, PollStop};

/// Solar-array power at zero pointing error (4.8.1), W.
pub const P0: f64 = 450e3;
/// Site (Table 5.4 / atmosphere defaults).
pub const LATITUDE_DEG: f64 = 50.93;
pub const LONGITUDE_DEG: f64 = -1.40;
/// Limit-condition tether inclination (4.5.1).
pub const LIMIT_INCLINATION_DEG: f64 = 27.47;
/// Mean-wind tether inclination (4.5.1).
pub const MEAN_WIND_INCLINATION_DEG: f64 = 15.25;

/// LQR by Newton–Kleinman: from a stabilising K, solve the Lyapunov equation
/// `(A − BK)ᵀP + P(A − BK) + Q + KᵀRK = 0` (Kronecker form, 4×4 LU) and update `K = R⁻¹BᵀP`,
/// until K stops changing. Returns (K, P).
pub fn lqr_kleinman(
    a: Matrix2<f64>,
    b: Vector2<f64>,
    q: Matrix2<f64>,
    r: f64,
    k_init: [f64; 2],
) -> Option<([f64; 2], Matrix2<f64>)> {
    let mut k = nalgebra::RowVector2::new(k_init[0], k_init[1]);
    let mut p = Matrix2::zeros();
    for _ in 0..200 {
        let acl = a - b * k;
        let rhs = -(q + k.transpose() * k * r);
        // vec(AclᵀP + PAcl) = (I ⊗ Aclᵀ + Aclᵀ ⊗ I) vec(P), column-major vec.
        let at = acl.transpose();
        let mut m = Matrix4::zeros();
        for i in 0..2 {
            for j in 0..2 {
                for kk in 0..2 {
                    for l in 0..2 {
                        // (I ⊗ Aᵀ)[(j,i),(l,kk)] = δ_jl Aᵀ[i,kk]; (Aᵀ ⊗ I)[(j,i),(l,kk)] = Aᵀ[j,l] δ_ik
                        let row = j * 2 + i;
                        let col = l * 2 + kk;
                        let mut v = 0.0;
                        if j == l {
                            v += at[(i, kk)];
                        }
                        if i == kk {
                            v += at[(j, l)];
                        }
                        m[(row, col)] += v;
                    }
                }
            }
        }
        let vr = Vector4::new(rhs[(0, 0)], rhs[(1, 0)], rhs[(0, 1)], rhs[(1, 1)]);
        let x = m.lu().solve(&vr)?;
        p = Matrix2::new(x[0], x[2], x[1], x[3]);
        p = (p + p.transpose()) * 0.5;
        let k_new = (b.transpose() * p) / r;
        let change = ((k_new - k).norm()) / k_new.norm().max(1e-300);
        k = k_new;
        if change < 1e-14 {
            break;
        }
    }
    Some(([k[0], k[1]], p))
}

/// LQR gain of Fig 4.21 (J θ̈ = τ) by Kleinman iteration.
pub fn lqr_numeric(inertia: f64, q0: f64, q1: f64, r: f64) -> Option<[f64; 2]> {
    if !(q0 > 0.0 && q1 >= 0.0 && r > 0.0) {
        return None;
    }
    let a = Matrix2::new(0.0, 1.0, 0.0, 0.0);
    let b = Vector2::new(0.0, 1.0 / inertia);
    let q = Matrix2::new(q0, 0.0, 0.0, q1);
    // Stabilising start: poles of s² + 2s + 1 scaled to the closed form's magnitude.
    let k0 = (q0 / r).sqrt();
    let wn = (k0 / inertia).sqrt();
    lqr_kleinman(a, b, q, r, [k0, 4.0 * wn * inertia]).map(|(k, _)| k)
}

/// The Sun's path over one UTC day and the tracking demand for a fixed tether, on a grid.
pub struct SunDay {
    pub t0: f64,
    pub dt: f64,
    /// Seconds after 00:00 UTC of the day.
    pub time: Vec<f64>,
    pub sun_azimuth: Vec<f64>,
    pub sun_elevation: Vec<f64>,
    /// Tracking demand (unwrapped continuously).
    pub azimuth: Vec<f64>,
    pub elevation: Vec<f64>,
    /// Exact demand (tolerance 0).
    pub exact_azimuth: Vec<f64>,
    pub exact_elevation: Vec<f64>,
    pub axes: LocalAxes,
}

impl SunDay {
    /// Sun above the true horizon on `date` (y, m, d) at the site, sampled every `dt` seconds,
    /// for a tether inclined `inclination_deg` towards compass azimuth `lean_deg`.
    pub fn new(date: (i32, u32, u32), inclination_deg: f64, lean_deg: f64, tol: f64, dt: f64) -> Self {
        let jd0 = UtcDateTime::new(date.0, date.1, date.2, 0, 0, 0.0).julian_date();
        let (lat, lon) = (LATITUDE_DEG.to_radians(), LONGITUDE_DEG.to_radians());
        let axes = LocalAxes::from_tether(tether_vector(inclination_deg.to_radians(), lean_deg.to_radians()));
        let sun = |t: f64| sun_position_psa(jd0 + t / 86400.0, lat, lon, &PSA_2020);
        // Sunrise/sunset by scanning + bisection.
        let find = |mut lo: f64, mut hi: f64| {
            let up_lo = sun(lo).elevation > 0.0;
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if (sun(mid).elevation > 0.0) == up_lo {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            hi
        };
        let mut rise = 0.0;
        let mut set = 86400.0;
        let mut prev = sun(0.0).elevation > 0.0;
        let mut t = 60.0;
        while t <= 86400.0 {
            let up = sun(t).elevation > 0.0;
            if up && !prev {
                rise = find(t - 60.0, t);
            }
            if !up && prev {
                set = find(t - 60.0, t) - 1e-6;
            }
            prev = up;
            t += 60.0;
        }
        let n = ((set - rise) / dt).floor() as usize + 1;
        let mut d = SunDay {
            t0: rise,
            dt,
            time: Vec::with_capacity(n),
            sun_azimuth: vec![],
            sun_elevation: vec![],
            azimuth: vec![],
            elevation: vec![],
            exact_azimuth: vec![],
            exact_elevation: vec![],
            axes,
        };
        let mut reference: Option<Actuation> = None;
        let mut exact_ref: Option<Actuation> = None;
        for k in 0..n {
            let t = rise + k as f64 * dt;
            let sp = sun(t);
            let s = sun_vector(sp.azimuth, sp.elevation);
            let r = reference.unwrap_or_else(|| exact_actuation(&axes, s));
            let dm = tracking_demand(&axes, s, lat, tol, r);
            let er = exact_ref.unwrap_or_else(|| exact_actuation(&axes, s));
            let ex = control::geometry::exact_actuation_near(&axes, s, er, false);
            reference = Some(dm.demand);
            exact_ref = Some(ex);
            d.time.push(t);
            d.sun_azimuth.push(sp.azimuth);
            d.sun_elevation.push(sp.elevation);
            d.azimuth.push(dm.demand.azimuth);
            d.elevation.push(dm.demand.elevation);
            d.exact_azimuth.push(ex.azimuth);
            d.exact_elevation.push(ex.elevation);
        }
        d
    }

    /// Midsummer 2026 in the limit condition (tether 27.47° South), tolerance 1.81°, 1 s grid.
    pub fn limit_condition() -> Self {
        SunDay::new((2026, 6, 21), LIMIT_INCLINATION_DEG, 180.0, TRACKING_TOLERANCE, 1.0)
    }

    pub fn duration(&self) -> f64 {
        *self.time.last().unwrap() - self.t0
    }
}

/// The reference θ_d(t) and its rate for the simulation (t from 0).
pub enum Reference<'a> {
    /// Demand of a day (t from sunrise), linear between samples.
    Day(&'a [f64], f64),
    /// Constant (step input).
    Constant(f64),
    /// Gust disturbance: the reference moves by Δ(t), see [`gust_change`].
    Gust { amplitude: f64, rise: f64, decay: f64 },
}

impl Reference<'_> {
    fn at(&self, t: f64) -> f64 {
        match self {
            Reference::Day(v, dt) => {
                let x = (t / dt).max(0.0);
                let i = (x.floor() as usize).min(v.len() - 2);
                let f = x - i as f64;
                v[i] + (v[i + 1] - v[i]) * f
            }
            Reference::Constant(c) => *c,
            Reference::Gust { amplitude, rise, decay } => gust_change(t, *amplitude, *rise, *decay),
        }
    }
}

/// Gust stand-in: a half-cosine rise to `A` over `rise` seconds, then a half-cosine return over
/// `decay` seconds: `A (1 − cos(π t/T_r))/2`, then `A (1 + cos(π (t − T_r)/T_d))/2`.
pub fn gust_change(t: f64, amplitude: f64, rise: f64, decay: f64) -> f64 {
    if t <= 0.0 || t >= rise + decay {
        0.0
    } else if t < rise {
        amplitude * 0.5 * (1.0 - (PI * t / rise).cos())
    } else {
        amplitude * 0.5 * (1.0 + (PI * (t - rise) / decay).cos())
    }
}

/// Fan propulsive power for a thrust F by actuator-disk theory, eq 4.46
/// (r = 3.45 m, u0 = 20.1 m/s, ρ = 0.674 kg/m³ as in 4.8.1).
pub fn fan_power(thrust: f64) -> f64 {
    let (r, u0, rho) = (3.45, 20.1, 0.674);
    let f = thrust.abs();
    if f == 0.0 {
        return 0.0;
    }
    0.5 * f * u0 * ((f / (0.5 * PI * r * r * u0 * u0 * rho) + 1.0).sqrt() + 1.0)
}

/// Moment arm of the fans (4.8.1), m.
pub const FAN_ARM: f64 = 32.5;
/// Propeller × motor efficiency for the gust energy (4.8.1: 80 % × 90 %).
pub const FAN_EFFICIENCY: f64 = 0.8 * 0.9;

#[derive(Clone, Debug, Default)]
pub struct SimResult {
    pub time: Vec<f64>,
    pub error: Vec<f64>,
    pub torque: Vec<f64>,
    /// max |θ − θ_d| (rad).
    pub max_error: f64,
    /// ∫ P0 (1 − cos e) dt (J): energy lost to the (azimuth) error.
    pub energy_lost: f64,
    /// ∫ P_fan(|τ|/arm)/η dt (J): fan electrical energy.
    pub fan_energy: f64,
    pub peak_torque: f64,
}

/// Simulate `J θ̈ = sat(−K0 (θ − θ_d) − K1 ω)` from (θ0, ω0) for `duration` s with RK4 at
/// step ≤ `h` (reduced to keep |λ| h ≤ 0.5 for large gains); records every `record_every` steps.
pub fn simulate(
    law: &AzimuthLaw,
    reference: &Reference,
    theta0: f64,
    omega0: f64,
    duration: f64,
    h: f64,
    record_every: usize,
) -> SimResult {
    let j = AEROSTAT_INERTIA;
    let lam = law.k1 / j + (law.k0 / j).sqrt();
    let h = h.min(0.5 / lam.max(1e-12));
    let n = (duration / h).ceil() as usize;
    let h = duration / n as f64;
    let f = |t: f64, th: f64, w: f64| -> (f64, f64, f64) {
        let e = th - reference.at(t);
        let tau = law.torque(e, w);
        (w, tau / j, tau)
    };
    let mut res = SimResult::default();
    let (mut th, mut w) = (theta0, omega0);
    let mut loss_prev = P0 * (1.0 - (th - reference.at(0.0)).cos());
    let tau0 = f(0.0, th, w).2;
    let mut fan_prev = fan_power(tau0 / FAN_ARM) / FAN_EFFICIENCY;
    res.peak_torque = tau0.abs();
    res.max_error = (th - reference.at(0.0)).abs();
    for k in 0..n {
        let t = k as f64 * h;
        if k % record_every == 0 {
            let e = th - reference.at(t);
            res.time.push(t);
            res.error.push(e);
            res.torque.push(f(t, th, w).2);
        }
        let (a1, b1, _) = f(t, th, w);
        let (a2, b2, _) = f(t + 0.5 * h, th + 0.5 * h * a1, w + 0.5 * h * b1);
        let (a3, b3, _) = f(t + 0.5 * h, th + 0.5 * h * a2, w + 0.5 * h * b2);
        let (a4, b4, _) = f(t + h, th + h * a3, w + h * b3);
        th += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
        w += h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
        let e = th - reference.at(t + h);
        let tau = f(t + h, th, w).2;
        let loss = P0 * (1.0 - e.cos());
        let fan = fan_power(tau / FAN_ARM) / FAN_EFFICIENCY;
        res.energy_lost += 0.5 * h * (loss + loss_prev);
        res.fan_energy += 0.5 * h * (fan + fan_prev);
        loss_prev = loss;
        fan_prev = fan;
        res.max_error = res.max_error.max(e.abs());
        res.peak_torque = res.peak_torque.max(tau.abs());
    }
    res
}

/// Step response metrics for an initial error `e0` (rad, θ_d = 0).
#[derive(Clone, Copy, Debug)]
pub struct StepMetrics {
    /// First time after which |e| stays within `tol`.
    pub settling_time: f64,
    /// Largest error of the opposite sign to e0, as a fraction of |e0|.
    pub overshoot: f64,
    pub peak_torque: f64,
}

pub fn step_response(law: &AzimuthLaw, e0: f64, tol: f64, duration: f64) -> (StepMetrics, SimResult) {
    let r = simulate(law, &Reference::Constant(0.0), e0, 0.0, duration, 0.01, 1);
    let last_out = r.error.iter().rposition(|e| e.abs() > tol);
    let settling_time = match last_out {
        Some(i) if i + 1 < r.time.len() => r.time[i + 1],
        Some(_) => f64::INFINITY,
        None => 0.0,
    };
    let overshoot = r.error.iter().map(|e| -e * e0.signum()).fold(0.0f64, f64::max) / e0.abs();
    (StepMetrics { settling_time, overshoot, peak_torque: r.peak_torque }, r)
}

/// The gust stand-in (the tether-driven azimuth disturbance of Figs 4.11 and 4.29 is not
/// digitised): the reference moves by −29.9° (the uncorrected maximum error of 4.8.1); the rise
/// takes 19.5 s, which gives Table 4.2's peak disturbance rate 2.43 °/s and acceleration 0.37 °/s²
/// (2.41 and 0.39); the return lasts so that the uncorrected loss is the thesis' 2.5 MJ.
pub struct Gust {
    pub amplitude: f64,
    pub rise: f64,
    pub decay: f64,
    pub uncorrected_loss: f64,
}

impl Gust {
    pub fn thesis_stand_in() -> Self {
        let amplitude = -29.9f64.to_radians();
        let rise = 19.5;
        let loss = |decay: f64| {
            let n = 200_000;
            let tend = rise + decay;
            let mut acc = 0.0;
            for i in 0..n {
                let t = (i as f64 + 0.5) / n as f64 * tend;
                acc += 1.0 - gust_change(t, amplitude, rise, decay).cos();
            }
            P0 * acc / n as f64 * tend
        };
        let (mut lo, mut hi) = (0.0, 3000.0);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if loss(mid) < 2.5e6 {
                lo = mid
            } else {
                hi = mid
            }
        }
        Gust { amplitude, rise, decay: 0.5 * (lo + hi), uncorrected_loss: 2.5e6 }
    }

    /// (fan energy, pointing loss) correcting the gust over 3600 s.
    pub fn correction_energy(&self, law: &AzimuthLaw) -> (f64, f64, SimResult) {
        let r = simulate(
            law,
            &Reference::Gust { amplitude: self.amplitude, rise: self.rise, decay: self.decay },
            0.0,
            0.0,
            3600.0,
            0.05,
            10,
        );
        (r.fan_energy, r.energy_lost, r)
    }
}

/// Constraints of the second pattern search (4.8.1).
#[derive(Clone, Copy, Debug)]
pub struct Constraints {
    pub torque_limit: f64,
    pub max_overshoot: f64,
    pub gust_budget: f64,
}

impl Constraints {
    pub fn thesis() -> Self {
        Constraints { torque_limit: TORQUE_LIMIT, max_overshoot: 0.05, gust_budget: 2.5e6 }
    }
}

/// Cost of a gain: energy lost to the azimuth tracking error over the day, or infinity when a
/// constraint fails.
pub fn cost(k: [f64; 2], day: &SunDay, constraints: Option<(&Constraints, &Gust)>) -> f64 {
    let law = AzimuthLaw { k0: k[0], k1: k[1], torque_limit: constraints.map(|c| c.0.torque_limit) };
    if let Some((c, g)) = constraints {
        let (m, _) = step_response(&law, -PI, TRACKING_TOLERANCE, 600.0);
        if m.overshoot > c.max_overshoot {
            return f64::INFINITY;
        }
        let (fan, loss, _) = g.correction_energy(&law);
        if fan + loss > c.gust_budget {
            return f64::INFINITY;
        }
    }
    let r = simulate(&law, &Reference::Day(&day.azimuth, day.dt), day.azimuth[0], 0.0, day.duration(), 0.1, usize::MAX);
    r.energy_lost
}

#[derive(Clone, Debug)]
pub struct SearchResult {
    pub q: [f64; 3],
    pub k: [f64; 2],
    pub cost: f64,
    pub iterations: usize,
    pub evaluations: usize,
    pub converged: bool,
}

/// Pattern search of 4.8.1 over (Q0, Q1, R) (the shared complete-poll search of crate
/// `study-search`): six candidates ±Δ per parameter; move to the best if it beats the current
/// point, else halve the deltas; converged after five consecutive halvings (or stopped at
/// `max_iterations`). Invalid LQR inputs cost infinity and are not counted as evaluations.
pub fn pattern_search(
    start: [f64; 3],
    deltas: [f64; 3],
    mut eval: impl FnMut([f64; 2]) -> f64,
    max_iterations: usize,
) -> SearchResult {
    let gain = |q: &[f64]| lqr_double_integrator(AEROSTAT_INERTIA, q[0], q[1], q[2]);
    let mut evaluations = 0;
    let mut batch = |points: &[Vec<f64>]| -> anyhow::Result<Vec<f64>> {
        Ok(points
            .iter()
            .map(|q| match gain(q) {
                Some(k) => {
                    evaluations += 1;
                    eval(k)
                }
                None => f64::INFINITY,
            })
            .collect())
    };
    let stop = PollStop { tol: 0.0, halvings: Some(5), max_iterations, max_eval: usize::MAX };
    let r = poll_search(&mut batch, &start, &deltas, &Box_::unbounded(3), stop, Poll::Complete)
        .expect("the cost function does not fail");
    let q = [r.x[0], r.x[1], r.x[2]];
    SearchResult {
        q,
        k: gain(&q).unwrap_or([f64::NAN; 2]),
        cost: r.f,
        iterations: r.iterations,
        evaluations,
        converged: r.converged,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use control::azimuth::{K_CONSTRAINED, K_UNCONSTRAINED};

    #[test]
    fn closed_form_and_kleinman_lqr_agree() {
        for &(q0, q1, r) in &[(1e5, 1e7, 1e-9), (1.0, 1.0, 1.0), (3e3, 1e10, 1e-7), (1e5, 0.0, 1e-9)] {
            let a = lqr_double_integrator(AEROSTAT_INERTIA, q0, q1, r).unwrap();
            let b = lqr_numeric(AEROSTAT_INERTIA, q0, q1, r).unwrap();
            println!("Q0 {q0:e} Q1 {q1:e} R {r:e}: closed form {a:?}, Kleinman {b:?}");
            assert!(((a[0] - b[0]) / a[0]).abs() < 1e-9 && ((a[1] - b[1]) / a[1]).abs() < 1e-9);
        }
    }

    #[test]
    fn fan_power_eq_4_46_matches_thesis_points() {
        // 2200 N ≈ 50 kW; 1.33 MN ≈ 234 MW (4.8.1).
        assert!((fan_power(2200.0) / 50e3 - 1.0).abs() < 0.05, "{}", fan_power(2200.0));
        assert!((fan_power(1.33e6) / 234e6 - 1.0).abs() < 0.03, "{}", fan_power(1.33e6));
    }

    #[test]
    fn step_responses_of_the_thesis_gains() {
        let free = AzimuthLaw { k0: K_UNCONSTRAINED[0], k1: K_UNCONSTRAINED[1], torque_limit: None };
        let (m, _) = step_response(&free, -PI, TRACKING_TOLERANCE, 300.0);
        println!("K = [13.75e6, 75.5e6], no saturation: {m:?}");
        assert!((m.settling_time - 24.0).abs() <= 2.0);
        assert!(m.overshoot == 0.0);
        assert!((m.peak_torque / 43.2e6 - 1.0).abs() < 0.01);
        let sat = AzimuthLaw { k0: K_CONSTRAINED[0], k1: K_CONSTRAINED[1], torque_limit: Some(TORQUE_LIMIT) };
        let (m, _) = step_response(&sat, -PI, TRACKING_TOLERANCE, 600.0);
        println!("K = [13e6, 306e6], 71.5 kN m: {m:?}");
        assert!((m.settling_time - 128.0).abs() <= 10.0, "{}", m.settling_time);
    }
}
