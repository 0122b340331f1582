//! Static tether shape, thesis 2.2.6.1 (eqs 2.12–2.18, after Redi 2011).
//!
//! Node 0 is the aerostat, node N the ground node. Starting from a guess of the aerostat position
//! r0, the tether is integrated *downwards* from the aerostat:
//!
//! * aerostat forces, eq 2.12: L0 = (B − w) ẑ, D0 = ½ρ C_DB π r² |u_w| u_w (ρ, u_w at r0);
//! * first element tension, eq 2.13: S1 = L0 + D0;
//! * Hooke, eq 2.14: l_i = |S_i|/ν_e + l_e, ν_e = Y A / l_e;
//! * next node, eq 2.15: r_i = r_{i−1} − l_i Ŝ_i;
//! * element lift/drag/weight, eq 2.17 (see the `aero` module), angle θ_i by eq 2.16;
//!   next tension S_{i+1} = S_i + L_i + D_i (force balance of element i);
//! * shooting, eq 2.18: r0 ← r0 − r_N until |r_N| < tolerance (anchor at the origin).
//!
//! Two integration schemes are offered for the march down the tether:
//! * [`StaticScheme::ThesisEuler`] — literally the recursion above (each element's own forces act
//!   below it, i.e. an explicit Euler march; first order in l_e);
//! * [`StaticScheme::Rk4`] (default) — the same physics written as the ODE in unstretched arc
//!   length s (dS/ds = (1+T/YA)·f_aero(per stretched length) − w ẑ, dr/ds = −(1+T/YA) Ŝ) and
//!   marched element by element with classical RK4; fourth order, so 50 elements reproduce the
//!   continuous catenary to ~1e-9.
//!
//! Air density and wind are evaluated at the local altitude (element midpoint / RK stage point).
use crate::aero::{aerostat_drag, element_aero, WindField};
use crate::air::AirProfile;
use crate::params::{make_outputs, TetherInputs, TetherOutputs, TetherParams};
use crate::vec3::V3;
use crate::TetherError;

/// March scheme of the static solver.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StaticScheme {
    /// Literal eqs 2.13–2.17 (explicit Euler in the element index).
    ThesisEuler,
    /// RK4 on the continuous equilibrium ODE, one step per element (default).
    Rk4,
}

/// Options of [`solve_static`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticOptions {
    /// Number of tether elements N (nodes N+1).
    pub n_elements: usize,
    /// Include tether lift and drag (eq 2.17). Off → the tether only carries its weight.
    pub tether_aero: bool,
    /// Include Hooke stretching (eq 2.14). Off → inextensible.
    pub stretching: bool,
    pub scheme: StaticScheme,
    /// Shooting tolerance: |r_N − anchor| (m).
    pub tolerance_m: f64,
    pub max_iterations: usize,
}

impl Default for StaticOptions {
    fn default() -> Self {
        StaticOptions {
            n_elements: 50,
            tether_aero: true,
            stretching: true,
            scheme: StaticScheme::Rk4,
            tolerance_m: 1e-6,
            max_iterations: 100,
        }
    }
}

/// Converged static solution.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticSolution {
    /// Node positions (m), node 0 = aerostat … node N = ground (≈ anchor, origin).
    pub nodes: Vec<[f64; 3]>,
    /// Tension vector S at each node (N): force with which the tether above a node pulls the tether
    /// below it (points up towards the aerostat). `tensions[0]` = S1 = L0 + D0 (eq 2.13),
    /// `tensions[N]` = the anchor load.
    pub tensions: Vec<[f64; 3]>,
    /// Aerostat lift L0 (N), eq 2.12.
    pub aerostat_lift: [f64; 3],
    /// Aerostat drag D0 (N), eq 2.12.
    pub aerostat_drag: [f64; 3],
    /// Along-track unit vector of the wind used.
    pub along_track: [f64; 3],
    /// Shooting iterations used (eq 2.18).
    pub iterations: usize,
    /// Final |r_N − anchor| (m).
    pub ground_residual_m: f64,
    /// Unstretched element length l_e (m).
    pub element_length_m: f64,
}

impl StaticSolution {
    /// Number of elements N.
    pub fn n_elements(&self) -> usize {
        self.nodes.len() - 1
    }
    /// Unit tension vector at the aerostat, Ŝ1 — the direction of L0 + D0 (eq 2.13), i.e. the tether
    /// tangent at the aerostat.
    pub fn top_tangent_unit(&self) -> [f64; 3] {
        V3::from_arr(self.tensions[0]).unit().arr()
    }
    /// Inclination of [`Self::top_tangent_unit`] to the vertical (rad).
    pub fn top_tangent_inclination_rad(&self) -> f64 {
        self.top_tangent_unit()[2].clamp(-1.0, 1.0).acos()
    }
    /// Outputs; `top_unit` is the chord of the uppermost element (r0 − r1)/|r0 − r1|, the same
    /// definition the dynamic model uses.
    pub fn outputs(&self) -> TetherOutputs {
        make_outputs(
            V3::from_arr(self.nodes[0]),
            V3::from_arr(self.nodes[1]),
            V3::from_arr(self.tensions[0]).norm(),
            V3::from_arr(*self.tensions.last().unwrap()).norm(),
            V3::from_arr(self.along_track),
        )
    }
    /// Position at unstretched arc length `s` from the aerostat, linear in between nodes.
    pub(crate) fn position_at(&self, s: f64) -> V3 {
        let f = (s / self.element_length_m).clamp(0.0, self.n_elements() as f64);
        let i = (f.floor() as usize).min(self.n_elements() - 1);
        let w = f - i as f64;
        V3::from_arr(self.nodes[i]) * (1.0 - w) + V3::from_arr(self.nodes[i + 1]) * w
    }
}

struct Ctx<'a, A: AirProfile + ?Sized> {
    p: &'a TetherParams,
    air: &'a A,
    wind: WindField,
    opts: &'a StaticOptions,
    ea: f64,
    w: f64,
}

impl<A: AirProfile + ?Sized> Ctx<'_, A> {
    #[inline]
    fn stretch(&self, t: f64) -> f64 {
        if self.opts.stretching {
            1.0 + t / self.ea
        } else {
            1.0
        }
    }
    /// Distributed load per unit *stretched* length from aerodynamics at position r with tangent ŝ.
    #[inline]
    fn aero_per_len(&self, r: V3, s_hat: V3) -> V3 {
        if !self.opts.tether_aero {
            return V3::ZERO;
        }
        let u = self.wind.at(self.air, r.z);
        element_aero(self.p, self.air.density(r.z), u, s_hat, 1.0)
    }
    /// ODE right-hand side in unstretched arc length s (downwards): (dr/ds, dS/ds).
    #[inline]
    fn rhs(&self, r: V3, s: V3) -> Result<(V3, V3), TetherError> {
        let t = s.norm();
        if t.is_nan() || t <= 0.0 || !t.is_finite() {
            return Err(TetherError::Slack);
        }
        let sh = s / t;
        let k = self.stretch(t);
        Ok((-sh * k, self.aero_per_len(r, sh) * k - V3::Z * self.w))
    }
}

/// Aerostat forces (eq 2.12) at position r0.
fn aerostat_forces<A: AirProfile + ?Sized>(
    p: &TetherParams,
    air: &A,
    wind: &WindField,
    inp: &TetherInputs,
    r0: V3,
) -> (V3, V3) {
    let l0 = V3::Z * inp.net_lift_n;
    let d0 = aerostat_drag(p, air.density(r0.z), wind.at(air, r0.z));
    (l0, d0)
}

/// Solve the static tether shape (eqs 2.12–2.18) by shooting on the aerostat position.
///
/// The anchor is at the origin; x̂_at (downwind) follows `inputs.wind_from_azimuth_rad`.
/// Errors: [`TetherError::Slack`] if the tension vanishes or stops pointing upwards anywhere (net
/// lift too small to lift the whole tether off the ground),
/// [`TetherError::NotConverged`] if the shooting does not converge.
pub fn solve_static<A: AirProfile + ?Sized>(
    params: &TetherParams,
    air: &A,
    inputs: &TetherInputs,
    opts: &StaticOptions,
) -> Result<StaticSolution, TetherError> {
    let n = opts.n_elements.max(1);
    let le = params.length_m / n as f64;
    let ctx = Ctx {
        p: params,
        air,
        wind: WindField::new(params, air, inputs),
        opts,
        ea: params.axial_stiffness_n(),
        w: params.weight_per_length_n_m(),
    };
    let mut r0 = V3::new(0.0, 0.0, params.length_m); // thesis: start at (0, l_teth)
    let mut nodes = vec![V3::ZERO; n + 1];
    let mut tens = vec![V3::ZERO; n + 1];
    for it in 1..=opts.max_iterations {
        let (l0, d0) = aerostat_forces(params, air, &ctx.wind, inputs, r0);
        nodes[0] = r0;
        tens[0] = l0 + d0; // eq 2.13
        match opts.scheme {
            StaticScheme::ThesisEuler => {
                for i in 1..=n {
                    let s = tens[i - 1]; // S_i, tension of element i
                    let t = s.norm();
                    if t.is_nan() || t <= 0.0 {
                        return Err(TetherError::Slack);
                    }
                    let sh = s / t;
                    let li = le * ctx.stretch(t); // eq 2.14
                    nodes[i] = nodes[i - 1] - sh * li; // eq 2.15
                    let mid = (nodes[i] + nodes[i - 1]) * 0.5;
                    // eq 2.17: L_i + D_i (aero on the stretched length, weight on the unstretched)
                    let f = ctx.aero_per_len(mid, sh) * li - V3::Z * (ctx.w * le);
                    tens[i] = s + f;
                }
            }
            StaticScheme::Rk4 => {
                let h = le;
                for i in 1..=n {
                    let (r, s) = (nodes[i - 1], tens[i - 1]);
                    let (k1r, k1s) = ctx.rhs(r, s)?;
                    let (k2r, k2s) = ctx.rhs(r + k1r * (0.5 * h), s + k1s * (0.5 * h))?;
                    let (k3r, k3s) = ctx.rhs(r + k2r * (0.5 * h), s + k2s * (0.5 * h))?;
                    let (k4r, k4s) = ctx.rhs(r + k3r * h, s + k3s * h)?;
                    nodes[i] = r + (k1r + k2r * 2.0 + k3r * 2.0 + k4r) * (h / 6.0);
                    tens[i] = s + (k1s + k2s * 2.0 + k3s * 2.0 + k4s) * (h / 6.0);
                }
            }
        }
        // a tension with no upward component means the tether below would lie on the ground
        if tens.iter().any(|t| t.z.is_nan() || t.z <= 0.0) {
            return Err(TetherError::Slack);
        }
        let resid = nodes[n].norm();
        if !resid.is_finite() {
            return Err(TetherError::NotConverged { residual_m: resid });
        }
        if resid <= opts.tolerance_m {
            return Ok(StaticSolution {
                nodes: nodes.iter().map(|v| v.arr()).collect(),
                tensions: tens.iter().map(|v| v.arr()).collect(),
                aerostat_lift: l0.arr(),
                aerostat_drag: d0.arr(),
                along_track: ctx.wind.along.arr(),
                iterations: it,
                ground_residual_m: resid,
                element_length_m: le,
            });
        }
        r0 -= nodes[n]; // eq 2.18
    }
    Err(TetherError::NotConverged { residual_m: nodes[n].norm() })
}
