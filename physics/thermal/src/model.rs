//! The thermal network, implicit-Euler solver with Newton (faer dense LU on the radiatively
//! coupled block, array layers condensed per element), ballonet boundary constraints and the
//! initial equilibrium (§5.2.2–5.2.6).

use crate::mesh::{dot, membrane_height, Geometry, V3};
use crate::props::*;
use crate::viewfactor::Enclosure;
use faer::linalg::solvers::{DenseSolveCore, PartialPivLu};
use faer::Mat;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Model configuration (parameters).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Config {
    pub radius: f64,
    pub n_elements: usize,
    pub cap_half_angle: f64,
    pub materials: Materials,
    pub helium_mass: f64,
    /// Required super-pressure Δp_req: the valve regulates against p_air + Δp_req.
    pub required_superpressure: f64,
    pub valve_area: f64,
    pub valve_cd: f64,
    /// Largest internal implicit-Euler step, s.
    pub max_substep: f64,
    /// Ballonet volume used to place the membrane; 0 = from the initial equilibrium.
    pub membrane_volume: f64,
    /// Smallest ballonet volume fraction for the membrane placement when the ballonet is empty.
    pub min_membrane_fraction: f64,
    pub clamp_ir_transmittance: bool,
    /// Apply the "cos φ = 0 outside ±90°" sentence of §5.2.4.6 to the diffuse/reflected factors.
    pub diffuse_clipping: bool,
    /// Ground emissivity ε_g (eq 5.20).
    pub ground_emissivity: f64,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            radius: 32.5,
            n_elements: 1000,
            cap_half_angle: PI / 3.0,
            materials: Materials::default(),
            helium_mass: 13_368.0,
            required_superpressure: 1430.0,
            valve_area: 0.032,
            valve_cd: 0.6,
            max_substep: 30.0,
            membrane_volume: 0.0,
            min_membrane_fraction: 0.01,
            clamp_ir_transmittance: false,
            diffuse_clipping: false,
            ground_emissivity: 0.95,
        }
    }
}

/// Environment inputs (held over a step).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    pub direct: f64,
    pub diffuse: f64,
    pub reflected: f64,
    /// Unit vectors in the body frame: towards the Sun, towards the ground (nadir).
    pub sun: V3,
    pub ground: V3,
    pub t_air: f64,
    pub p_air: f64,
    /// Relative humidity, fraction.
    pub rh: f64,
    pub wind: f64,
    pub t_ground: f64,
}

impl Default for Inputs {
    fn default() -> Self {
        Inputs {
            direct: 0.0,
            diffuse: 0.0,
            reflected: 0.0,
            sun: [0.0, 0.0, 1.0],
            ground: [0.0, 0.0, -1.0],
            t_air: 249.15,
            p_air: 47_181.0,
            rh: 0.4077,
            wind: 0.0,
            t_ground: 288.15,
        }
    }
}

/// Energy ledger (J), accumulated over steps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Ledger {
    pub absorbed: f64,
    pub emitted: f64,
    pub convected: f64,
    pub electrical: f64,
    pub flow_enthalpy: f64,
    pub internal_energy_change: f64,
}

impl Ledger {
    /// ΔU − (absorbed − emitted − convected − electrical + flow enthalpy), J.
    pub fn residual(&self) -> f64 {
        self.internal_energy_change - (self.absorbed - self.emitted - self.convected - self.electrical + self.flow_enthalpy)
    }
    /// Residual relative to the gross energy through the boundary.
    pub fn relative_residual(&self) -> f64 {
        let gross = self.absorbed.abs() + self.emitted.abs() + self.convected.abs() + self.electrical.abs() + self.flow_enthalpy.abs();
        self.residual().abs() / gross.max(1e-300)
    }
}

/// The dynamic state: all temperatures, the ballonet air mass and the regime.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// [envelope | membrane | T_gas, T_ballonet, m_ballonet | glass | pv | substrate]
    pub x: Vec<f64>,
    /// Ballonet empty (constant-volume regime, 5.2.6.2).
    pub empty: bool,
    pub ledger: Ledger,
    /// Where the solver's (modified-Newton) Jacobian was evaluated when this state was produced.
    /// Kept in the state so that a restored state continues bit for bit: the solver rebuilds
    /// exactly that Jacobian if its workspace holds another one.
    #[serde(default)]
    pub jac: Option<JacKey>,
    /// The state one internal step earlier and that step's length (predictor of the next step).
    #[serde(default)]
    pub prev: Vec<f64>,
    #[serde(default)]
    pub prev_dt: f64,
}

/// Linearisation point of a Jacobian: it is a function of these alone.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JacKey {
    pub x: Vec<f64>,
    pub inputs: Inputs,
    pub dt: f64,
    pub empty: bool,
    pub steady: bool,
}

/// Per-step constant loads derived from the inputs.
#[derive(Clone, Debug, Default)]
struct Loads {
    q_env: Vec<f64>,
    q_glass: Vec<f64>,
    q_pv: Vec<f64>,
    /// Solar flux transmitted by the cover glass to the cells, W: what the cell efficiency of
    /// eq 5.42 converts (the project's single definition, shared with the SolarArray FMU: module
    /// efficiency = cell efficiency x cover transmittance 1 - alpha_glass, eq 3.1).
    q_tr: Vec<f64>,
    h_ext: f64,
    t_air: f64,
    p_crit: f64,
    rho_air: f64,
    /// Equilibrium mode: the mass row is the no-flow condition p = p_crit.
    steady: bool,
    inp: Inputs,
}

/// Stale Jacobian (modified Newton).
struct Jac {
    /// Inverse of the condensed Jacobian (ny × ny, row-major), stored in f32: the Newton update
    /// is one dense matrix-vector product (the modified-Newton iteration converges to the f64
    /// residual; the f32 inverse only sets the contraction rate, ~1e-7).
    inv: Vec<f32>,
    ny: usize,
    zinv: Vec<[[f64; 3]; 3]>,
    /// Row weights of the merit function, 1/|J_ii|.
    w: Vec<f64>,
    key: JacKey,
}

/// Solver workspace (not part of the state).
#[derive(Default)]
pub struct Workspace {
    jac: Option<Jac>,
    pub factorizations: usize,
    pub newton_iterations: usize,
    pub steps: usize,
    pub residuals: usize,
    /// The last equilibrium lies on the regime boundary: empty with p < p_crit, while holding
    /// air would need a negative air mass.
    pub equilibrium_on_boundary: bool,
    /// Wall time in the residual, the Newton solves and the Jacobian assembly + LU, s.
    pub t_residual: f64,
    pub t_update: f64,
    pub t_jacobian: f64,
}

/// The built model: geometry, enclosures, capacities.
#[derive(Clone, Debug)]
pub struct Model {
    pub cfg: Config,
    pub geom: Geometry,
    pub encl: [Enclosure; 2],
    /// Envelope index of each array element.
    pub array: Vec<usize>,
    pub ne: usize,
    pub nm: usize,
    pub na: usize,
    cap: Vec<f64>,
    area: Vec<f64>,
    g_gp: Vec<f64>,
    g_ps: Vec<f64>,
    g_se: Vec<f64>,
    /// array index of each envelope element (usize::MAX if none)
    arr_of_env: Vec<usize>,
    pub volume: f64,
    /// The ballonet volume this model was built with (`Model::new(cfg, membrane_vb)` rebuilds it
    /// bit for bit).
    pub membrane_vb: f64,
}

/// Derived quantities of a state.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    pub t_gas: f64,
    pub t_ballonet: f64,
    pub pressure: f64,
    pub superpressure: f64,
    pub ballonet_volume: f64,
    pub ballonet_mass: f64,
    pub net_buoyancy: f64,
    pub env_min: f64,
    pub env_mean: f64,
    pub env_max: f64,
    pub cell_min: f64,
    pub cell_mean: f64,
    pub cell_max: f64,
    pub power: f64,
    pub stress: f64,
    pub valve_flow: f64,
}

impl Model {
    /// Builds mesh, view factors and radiosity operators for a membrane ballonet volume `vb`.
    pub fn new(cfg: &Config, vb: f64) -> Model {
        let r = cfg.radius;
        let va = 4.0 / 3.0 * PI * r.powi(3);
        let membrane_vb = vb;
        let vb = vb.max(cfg.min_membrane_fraction * va);
        let zm = membrane_height(r, vb);
        let geom = Geometry::new(r, cfg.n_elements, cfg.cap_half_angle, zm);
        let m = &cfg.materials;
        let encl = [
            Enclosure::build(&geom, true, m.eps_env_int, m.eps_membrane),
            Enclosure::build(&geom, false, m.eps_env_int, m.eps_membrane),
        ];
        let ne = geom.envelope.len();
        let nm = geom.membrane.len();
        let array: Vec<usize> = (0..ne).filter(|&i| geom.envelope[i].array).collect();
        let na = array.len();
        let mut arr_of_env = vec![usize::MAX; ne];
        for (a, &i) in array.iter().enumerate() {
            arr_of_env[i] = a;
        }
        let n = ne + nm + 3 + 3 * na;
        let mut cap = vec![0.0; n];
        let mut area = vec![0.0; n];
        for i in 0..ne {
            area[i] = geom.envelope[i].area;
            cap[i] = area[i] * m.envelope.areal_capacity();
        }
        for j in 0..nm {
            area[ne + j] = geom.membrane[j].area;
            cap[ne + j] = area[ne + j] * m.membrane.areal_capacity();
        }
        let z0 = ne + nm + 3;
        let mut g_gp = vec![0.0; na];
        let mut g_ps = vec![0.0; na];
        let mut g_se = vec![0.0; na];
        for (a, &i) in array.iter().enumerate() {
            let ar = geom.envelope[i].area;
            for (k, l) in [m.glass, m.pv, m.substrate].iter().enumerate() {
                area[z0 + k * na + a] = ar;
                cap[z0 + k * na + a] = ar * l.areal_capacity();
            }
            // eq 5.41
            g_gp[a] = ar / (m.glass.resistance() + m.pv.resistance());
            g_ps[a] = ar / (m.pv.resistance() + m.substrate.resistance());
            g_se[a] = ar / (m.substrate.resistance() + m.envelope.resistance());
        }
        Model { cfg: cfg.clone(), geom, encl, array, ne, nm, na, cap, area, g_gp, g_ps, g_se, arr_of_env, volume: va, membrane_vb }
    }

    pub fn n(&self) -> usize {
        self.ne + self.nm + 3 + 3 * self.na
    }
    fn ig(&self) -> usize {
        self.ne + self.nm
    }
    fn z0(&self) -> usize {
        self.ne + self.nm + 3
    }

    fn loads(&self, inp: &Inputs) -> Loads {
        let m = &self.cfg.materials;
        let tau = ir_transmittance(inp.p_air, self.cfg.clamp_ir_transmittance);
        let q_irg = self.cfg.ground_emissivity * SIGMA * inp.t_ground.powi(4) * tau; // eq 5.20
        let q_irs = SIGMA * sky_temperature(inp.t_air, inp.rh).powi(4); // eqs 5.24–5.26
        let s = crate::mesh::unit(inp.sun);
        let gdir = crate::mesh::unit(inp.ground);
        let incident = |n: V3, a: f64| -> (f64, f64) {
            let ct = dot(n, s).max(0.0); // eq 5.13
            let cphi_raw = dot(n, gdir);
            let cphi = if self.cfg.diffuse_clipping { cphi_raw.max(0.0) } else { cphi_raw };
            let p = a * (inp.direct * ct + inp.diffuse * 0.5 * (1.0 - cphi) + inp.reflected * 0.5 * (1.0 + cphi)); // 5.14–5.16
            let earth = 0.5 * (1.0 + cphi_raw); // eq 5.23 (see README)
            (p, earth)
        };
        let mut q_env = vec![0.0; self.ne];
        let (mut q_glass, mut q_pv, mut q_tr) = (vec![0.0; self.na], vec![0.0; self.na], vec![0.0; self.na]);
        for i in 0..self.ne {
            let e = &self.geom.envelope[i];
            let (p, earth) = incident(e.normal, e.area);
            let ir = e.area * (q_irg * earth + q_irs * (1.0 - earth)); // 5.22, 5.27 (×ε below)
            if e.array {
                let a = self.arr_of_env[i];
                q_glass[a] = m.alpha_glass * p + m.eps_glass * ir; // 5.18
                q_pv[a] = (1.0 - m.alpha_glass) * m.alpha_pv * p; // 5.19
                q_tr[a] = (1.0 - m.alpha_glass) * p;
            } else {
                q_env[i] = m.alpha_env * p + m.eps_env_ext * ir; // 5.17
            }
        }
        Loads {
            q_env,
            q_glass,
            q_pv,
            q_tr,
            h_ext: h_external(inp.t_air, inp.p_air, inp.wind, 2.0 * self.cfg.radius),
            t_air: inp.t_air,
            p_crit: inp.p_air + self.cfg.required_superpressure,
            rho_air: inp.p_air / (R_AIR * inp.t_air),
            steady: false,
            inp: *inp,
        }
    }

    /// Pressure and gas volume for gas variables (T_g, T_b, m_b).
    pub fn gas_pv(&self, tg: f64, tb: f64, mb: f64, empty: bool) -> (f64, f64) {
        let mg = self.cfg.helium_mass;
        if empty {
            (mg * R_HE * tg / self.volume, self.volume)
        } else {
            let p = (mg * R_HE * tg + mb * R_AIR * tb) / self.volume;
            (p, mg * R_HE * tg / p)
        }
    }

    fn valve(&self, ld: &Loads, p: f64, tb: f64) -> f64 {
        valve_flow(self.cfg.valve_cd, self.cfg.valve_area, ld.p_crit - p, ld.rho_air, p / (R_AIR * tb.max(1.0)))
    }

    /// Local (non-radiative) residual F (W; mass row kg/s). Also the ledger rates if asked.
    fn local_residual(&self, ld: &Loads, x: &[f64], s0: &State, dt: f64, empty: bool, f: &mut [f64], rates: Option<&mut [f64; 5]>) {
        let m = &self.cfg.materials;
        let (ne, nm, na, ig, z0) = (self.ne, self.nm, self.na, self.ig(), self.z0());
        let (tg, tb, mb) = (x[ig], x[ig + 1], x[ig + 2]);
        let (p, vg) = self.gas_pv(tg, tb, mb, empty);
        let kg = free_convection_k(k_helium(tg), p / (R_HE * tg), mu_helium(tg), tg);
        let kb = if empty { 0.0 } else { free_convection_k(k_air(tb), p / (R_AIR * tb), mu_air(tb), tb) };
        let (mut qgas, mut qb) = (0.0, 0.0);
        let (mut absorbed, mut emitted, mut convected, mut elec) = (0.0, 0.0, 0.0, 0.0);
        for i in 0..ne {
            let t = x[i];
            let a = self.area[i];
            let mut q = 0.0;
            let above = self.geom.envelope[i].above;
            let (k, ti) = if above { (kg, tg) } else { (kb, tb) };
            let c = a * k * conv_f(t - ti).0;
            if above {
                qgas += c
            } else {
                qb += c
            }
            q -= c;
            let ai = self.arr_of_env[i];
            if ai == usize::MAX {
                let em = m.eps_env_ext * SIGMA * a * t.powi(4);
                let cv = a * ld.h_ext * (t - ld.t_air);
                q += ld.q_env[i] - em - cv;
                absorbed += ld.q_env[i];
                emitted += em;
                convected += cv;
            } else {
                q += self.g_se[ai] * (x[z0 + 2 * na + ai] - t);
            }
            f[i] = self.cap[i] * (t - s0.x[i]) / dt - q;
        }
        for j in 0..nm {
            let i = ne + j;
            let t = x[i];
            let a = self.area[i];
            let c1 = a * kg * conv_f(t - tg).0;
            let c2 = a * kb * conv_f(t - tb).0;
            qgas += c1;
            qb += c2;
            f[i] = self.cap[i] * (t - s0.x[i]) / dt + c1 + c2;
        }
        for a in 0..na {
            let (gl, pv, su) = (z0 + a, z0 + na + a, z0 + 2 * na + a);
            let e = self.array[a];
            let ar = self.area[gl];
            let em = m.eps_glass * SIGMA * ar * x[gl].powi(4);
            let cv = ar * ld.h_ext * (x[gl] - ld.t_air);
            let qgp = self.g_gp[a] * (x[gl] - x[pv]);
            let qps = self.g_ps[a] * (x[pv] - x[su]);
            let qse = self.g_se[a] * (x[su] - x[e]);
            let ppv = ld.q_tr[a] * m.eta0 * (1.0 - m.eta_ct * (x[pv] - m.eta_t0)); // eq 5.42 on the transmitted flux
            f[gl] = self.cap[gl] * (x[gl] - s0.x[gl]) / dt - (ld.q_glass[a] - em - cv - qgp);
            f[pv] = self.cap[pv] * (x[pv] - s0.x[pv]) / dt - (ld.q_pv[a] - ppv + qgp - qps);
            f[su] = self.cap[su] * (x[su] - s0.x[su]) / dt - (qps - qse);
            absorbed += ld.q_glass[a] + ld.q_pv[a];
            emitted += em;
            convected += cv;
            elec += ppv;
        }
        // gases (eqs 5.43–5.47 with the ideal-gas volume split 5.48–5.52)
        let (tg0, tb0, mb0) = (s0.x[ig], s0.x[ig + 1], s0.x[ig + 2]);
        let (p0, vg0) = self.gas_pv(tg0, tb0, mb0, s0.empty);
        let _ = p0;
        let mg = self.cfg.helium_mass;
        f[ig] = (mg * CV_HE * (tg - tg0) + p * (vg - vg0)) / dt - qgas;
        let mut flow = 0.0;
        if empty {
            f[ig + 1] = tb - ld.t_air;
            f[ig + 2] = mb;
        } else {
            let vb0 = self.volume - vg0;
            let md = if ld.steady { 0.0 } else { self.valve(ld, p, tb) };
            let (min, mout) = (md.max(0.0), (-md).max(0.0));
            flow = CP_AIR * (min * ld.t_air - mout * tb);
            let vb = self.volume - vg;
            f[ig + 1] = (CV_AIR * (mb * tb - mb0 * tb0) + p * (vb - vb0)) / dt - qb - flow;
            f[ig + 2] = if ld.steady { (p - ld.p_crit) * 1e-3 } else { (mb - mb0) / dt - md };
        }
        if let Some(r) = rates {
            *r = [absorbed, emitted, convected, elec, flow];
        }
    }

    fn radiation(&self, x: &[f64], f: &mut [f64]) {
        for e in &self.encl {
            let n = e.n();
            let ev: Vec<f64> = e.nodes.iter().map(|&k| SIGMA * x[k].powi(4)).collect();
            for i in 0..n {
                let q = dot_f64(&e.r[i * n..(i + 1) * n], &ev);
                f[e.nodes[i]] -= q;
            }
        }
    }

    fn residual(&self, ld: &Loads, x: &[f64], s0: &State, dt: f64, empty: bool, f: &mut [f64]) {
        self.local_residual(ld, x, s0, dt, empty, f, None);
        self.radiation(x, f);
    }

    /// The Jacobian at `x` (the gas columns by finite differences of the local residual taken
    /// about the previous state x itself, so the Jacobian depends on its `JacKey` alone).
    fn jacobian(&self, ld: &Loads, x: &[f64], dt: f64, empty: bool) -> Jac {
        let s0 = &State { x: x.to_vec(), empty, ledger: Ledger::default(), jac: None, prev: vec![], prev_dt: 0.0 };
        let m = &self.cfg.materials;
        let (ne, nm, na, ig, z0) = (self.ne, self.nm, self.na, self.ig(), self.z0());
        let ny = ne + nm + 3;
        let mut j = Mat::<f64>::zeros(ny, ny);
        let (tg, tb, mb) = (x[ig], x[ig + 1], x[ig + 2]);
        let (p, _) = self.gas_pv(tg, tb, mb, empty);
        let kg = free_convection_k(k_helium(tg), p / (R_HE * tg), mu_helium(tg), tg);
        let kb = if empty { 0.0 } else { free_convection_k(k_air(tb), p / (R_AIR * tb), mu_air(tb), tb) };
        for i in 0..ne + nm {
            let t = x[i];
            let a = self.area[i];
            let mut d = self.cap[i] / dt;
            let sides: &[(f64, usize)] = if i >= ne {
                &[(kg, ig), (kb, ig + 1)]
            } else if self.geom.envelope[i].above {
                &[(kg, ig)]
            } else {
                &[(kb, ig + 1)]
            };
            for &(k, col) in sides {
                let dc = a * k * conv_f(t - x[col]).1;
                d += dc;
                j[(col, i)] -= dc; // gas row wrt element temperature
            }
            if i < ne {
                let ai = self.arr_of_env[i];
                if ai == usize::MAX {
                    d += 4.0 * m.eps_env_ext * SIGMA * a * t.powi(3) + a * ld.h_ext;
                } else {
                    d += self.g_se[ai];
                }
            }
            j[(i, i)] += d;
        }
        for e in &self.encl {
            let n = e.n();
            for k in 0..n {
                let c = 4.0 * SIGMA * x[e.nodes[k]].powi(3);
                let col = e.nodes[k];
                for i in 0..n {
                    j[(e.nodes[i], col)] -= e.r[i * n + k] * c;
                }
            }
        }
        // gas columns by finite differences of the local residual (all y rows)
        let n = self.n();
        let mut f0 = vec![0.0; n];
        let mut f1 = vec![0.0; n];
        self.local_residual(ld, x, s0, dt, empty, &mut f0, None);
        let mut xp = x.to_vec();
        for c in ig..ig + 3 {
            let h = 1e-6 * x[c].abs().max(1.0);
            xp[c] = x[c] + h;
            self.local_residual(ld, &xp, s0, dt, empty, &mut f1, None);
            xp[c] = x[c];
            for r in 0..ny {
                j[(r, c)] = (f1[r] - f0[r]) / h;
            }
        }
        let mut w = vec![0.0; n];
        for i in 0..ny {
            w[i] = 1.0 / j[(i, i)].abs().max(1e-300);
        }
        // array chains, condensed into the envelope diagonal
        let mut zinv = Vec::with_capacity(na);
        for a in 0..na {
            let (gl, pv, su) = (z0 + a, z0 + na + a, z0 + 2 * na + a);
            let ar = self.area[gl];
            let (g1, g2, g3) = (self.g_gp[a], self.g_ps[a], self.g_se[a]);
            let z = [
                [self.cap[gl] / dt + 4.0 * m.eps_glass * SIGMA * ar * x[gl].powi(3) + ar * ld.h_ext + g1, -g1, 0.0],
                [-g1, self.cap[pv] / dt + g1 + g2 - ld.q_tr[a] * m.eta0 * m.eta_ct, -g2],
                [0.0, -g2, self.cap[su] / dt + g2 + g3],
            ];
            for k in 0..3 {
                w[z0 + k * na + a] = 1.0 / z[k][k].abs().max(1e-300);
            }
            let inv = inv3(z);
            let e = self.array[a];
            j[(e, e)] -= g3 * g3 * inv[2][2];
            zinv.push(inv);
        }
        let lu: PartialPivLu<f64> = j.partial_piv_lu();
        let mi = lu.inverse();
        let mut inv = vec![0.0f32; ny * ny];
        for r in 0..ny {
            for c in 0..ny {
                inv[r * ny + c] = mi[(r, c)] as f32;
            }
        }
        Jac { inv, ny, zinv, w, key: JacKey { x: x.to_vec(), inputs: ld.inp, dt, empty, steady: ld.steady } }
    }

    fn newton_update(&self, jac: &Jac, f: &[f64], dx: &mut [f64]) {
        let (na, z0) = (self.na, self.z0());
        let ny = z0;
        let mut rhs = vec![0.0; ny];
        for i in 0..ny {
            rhs[i] = -f[i];
        }
        let mut w = vec![[0.0; 3]; na];
        for a in 0..na {
            let fz = [f[z0 + a], f[z0 + na + a], f[z0 + 2 * na + a]];
            let inv = &jac.zinv[a];
            for r in 0..3 {
                w[a][r] = inv[r][0] * fz[0] + inv[r][1] * fz[1] + inv[r][2] * fz[2];
            }
            rhs[self.array[a]] -= self.g_se[a] * w[a][2];
        }
        debug_assert_eq!(jac.ny, ny);
        for i in 0..ny {
            dx[i] = dot_f32(&jac.inv[i * ny..(i + 1) * ny], &rhs);
        }
        for a in 0..na {
            let de = dx[self.array[a]];
            let inv = &jac.zinv[a];
            for r in 0..3 {
                dx[z0 + r * na + a] = -w[a][r] + self.g_se[a] * de * inv[r][2];
            }
        }
    }

    /// Merit of a residual for the line search: ‖W f‖₂ with W = 1/|diag J| (a temperature- or
    /// mass-equivalent size of each row; the Newton direction −J⁻¹f descends ‖W f‖ for any W).
    fn merit(jac: &Jac, f: &[f64]) -> f64 {
        f.iter().zip(&jac.w).map(|(a, w)| (a * w) * (a * w)).sum::<f64>().sqrt()
    }

    /// One implicit-Euler step of length `dt` in a fixed regime. Globalised modified Newton:
    /// the Jacobian is kept (across iterations and steps) while it contracts the residual; each
    /// step is scaled so no temperature moves more than 40 K and (equilibrium mode) the
    /// ballonet mass stays positive (fraction to the boundary), then backtracked on ‖W f‖ when
    /// the Jacobian is fresh, or the Jacobian is refreshed when it is stale. Converged when the
    /// correction is below 1e-7 K and 1e-7 kg + 1e-10 m_b. In equilibrium mode a ballonet mass
    /// driven to zero is returned as −1 kg (the ballonet empties: the caller switches regime).
    fn solve(&self, ws: &mut Workspace, ld: &Loads, s0: &State, dt: f64, empty: bool, guess: Option<&[f64]>) -> Result<State, String> {
        let n = self.n();
        let ig = self.ig();
        let im = ig + 2;
        let mut x = guess.map(|g| g.to_vec()).unwrap_or_else(|| s0.x.clone());
        if empty {
            x[ig + 1] = ld.t_air;
            x[im] = 0.0;
        } else if s0.empty || x[im] <= 0.0 {
            x[ig + 1] = ld.t_air;
            x[im] = x[im].max(1e-3);
        }
        // mass scale: a ballonet filling the envelope
        let mscale = self.volume * ld.p_crit / (R_AIR * ld.t_air);
        let mut f = vec![0.0; n];
        let mut ft = vec![0.0; n];
        let mut dx = vec![0.0; n];
        let mut xt = vec![0.0; n];
        // the Jacobian that produced s0, if usable for this step; rebuilt exactly if the
        // workspace holds another (restored state, other instance sharing the workspace)
        let usable = |k: &JacKey| k.empty == empty && k.steady == ld.steady && (k.dt / dt - 1.0).abs() < 0.5;
        match s0.jac.as_ref().filter(|k| usable(k)) {
            Some(k) => {
                if ws.jac.as_ref().map(|j| &j.key != k).unwrap_or(true) {
                    let mut lk = self.loads(&k.inputs);
                    lk.steady = k.steady;
                    let c = std::time::Instant::now();
                    ws.jac = Some(self.jacobian(&lk, &k.x, k.dt, k.empty));
                    ws.t_jacobian += c.elapsed().as_secs_f64();
                    ws.factorizations += 1;
                }
            }
            None => ws.jac = None,
        }
        self.residual(ld, &x, s0, dt, empty, &mut f);
        if !f.iter().all(|v| v.is_finite()) {
            return Err("non-finite residual at the initial iterate".into());
        }
        // the Jacobian was evaluated at the current iterate
        let mut fresh = false;
        let mut last_corr = 0.0f64;
        let debug = std::env::var("THERMAL_DEBUG").is_ok();
        for it in 0..80 {
            if ws.jac.is_none() {
                let c = std::time::Instant::now();
                ws.jac = Some(self.jacobian(ld, &x, dt, empty));
                ws.t_jacobian += c.elapsed().as_secs_f64();
                ws.factorizations += 1;
                fresh = true;
            }
            let jac = ws.jac.as_ref().unwrap();
            let phi0 = Self::merit(jac, &f);
            let c = std::time::Instant::now();
            self.newton_update(jac, &f, &mut dx);
            ws.t_update += c.elapsed().as_secs_f64();
            ws.newton_iterations += 1;
            let mut dtmax = 0.0f64;
            for i in 0..n {
                if i != im {
                    dtmax = dtmax.max(dx[i].abs());
                }
            }
            let dm = if empty { 0.0 } else { dx[im] };
            if debug {
                eprintln!("dt {dt:e} it {it} fresh {fresh} merit {phi0:.3e} dTmax {dtmax:.3e} dm {dm:.3e} mb {:.3} tg {:.3}", x[im], x[ig]);
            }
            if !dtmax.is_finite() || !dm.is_finite() {
                if fresh {
                    return Err(format!("singular Newton system (dt = {dt} s)"));
                }
                ws.jac = None;
                last_corr = 0.0;
                continue;
            }
            // stop on the correction, or on the error estimate θ/(1−θ)|dx| of a contracting
            // iteration (θ the ratio of successive corrections)
            let theta = if last_corr > 0.0 { dtmax / last_corr } else { 1.0 };
            let est = if theta < 0.5 { theta / (1.0 - theta) } else { 1.0 };
            last_corr = dtmax;
            let mtol = 1e-7 + 1e-10 * x[im].abs();
            if (dtmax < 1e-7 && dm.abs() < mtol) || (est * dtmax < 1e-7 && est * dm.abs() < mtol) {
                for i in 0..n {
                    x[i] += dx[i];
                }
                if empty {
                    x[im] = 0.0;
                }
                let jac = ws.jac.as_ref().map(|j| j.key.clone());
                return Ok(State { x, empty, ledger: s0.ledger, jac, prev: vec![], prev_dt: 0.0 });
            }
            // step bounds
            let mut lam = (40.0 / dtmax).min(1.0);
            if ld.steady && !empty && dm < 0.0 && x[im] + lam * dm < 0.1 * x[im] {
                if x[im] < 1e-6 * mscale {
                    // the no-flow equilibrium has no air in the ballonet
                    x[im] = -1.0;
                    let jac = ws.jac.as_ref().map(|j| j.key.clone());
                    return Ok(State { x, empty, ledger: s0.ledger, jac, prev: vec![], prev_dt: 0.0 });
                }
                lam = 0.9 * x[im] / -dm;
            }
            let mut accepted = false;
            let mut phi1 = f64::INFINITY;
            for _ in 0..12 {
                for i in 0..n {
                    xt[i] = x[i] + lam * dx[i];
                    if i != im {
                        xt[i] = xt[i].clamp(20.0, 3000.0);
                    }
                }
                let c = std::time::Instant::now();
                self.residual(ld, &xt, s0, dt, empty, &mut ft);
                ws.t_residual += c.elapsed().as_secs_f64();
                ws.residuals += 1;
                phi1 = Self::merit(jac, &ft);
                if phi1.is_finite() && phi1 <= (1.0 - 1e-4 * lam) * phi0 {
                    accepted = true;
                    break;
                }
                if !fresh {
                    break; // stale Jacobian: refresh rather than backtrack
                }
                lam *= 0.5;
            }
            if !accepted {
                if fresh {
                    return Err(format!("Newton line search failed (dt = {dt} s, merit {phi0:.3e})"));
                }
                ws.jac = None;
                last_corr = 0.0;
                continue;
            }
            std::mem::swap(&mut x, &mut xt);
            std::mem::swap(&mut f, &mut ft);
            // slow contraction with an old Jacobian: refresh it
            let was_fresh = fresh;
            fresh = false;
            if !was_fresh && phi1 > 0.3 * phi0 {
                ws.jac = None;
                last_corr = 0.0;
            }
        }
        Err(format!("Newton did not converge (dt = {dt} s)"))
    }

    /// Books the energy of a converged step into the ledger.
    fn book(&self, ld: &Loads, s0: &State, s1: &mut State, dt: f64) {
        let n = self.n();
        let mut f = vec![0.0; n];
        let mut r = [0.0; 5];
        self.local_residual(ld, &s1.x, s0, dt, s1.empty, &mut f, Some(&mut r));
        let ig = self.ig();
        let mut du = 0.0;
        for i in 0..n {
            if i < ig || i >= ig + 3 {
                du += self.cap[i] * (s1.x[i] - s0.x[i]);
            }
        }
        du += self.cfg.helium_mass * CV_HE * (s1.x[ig] - s0.x[ig]);
        du += CV_AIR * (s1.x[ig + 2] * s1.x[ig + 1] - s0.x[ig + 2] * s0.x[ig + 1]);
        let l = &mut s1.ledger;
        l.absorbed += r[0] * dt;
        l.emitted += r[1] * dt;
        l.convected += r[2] * dt;
        l.electrical += r[3] * dt;
        l.flow_enthalpy += r[4] * dt;
        l.internal_energy_change += du;
    }

    /// Ends the ballonet: clears the (tiny) residual air mass, booking its energy as outflow.
    fn clear_ballonet(&self, s: &mut State, t_air: f64) {
        let ig = self.ig();
        let e = CV_AIR * s.x[ig + 2] * s.x[ig + 1];
        s.ledger.flow_enthalpy -= e;
        s.ledger.internal_energy_change -= e;
        s.x[ig + 2] = 0.0;
        s.x[ig + 1] = t_air;
        s.empty = true;
    }

    /// One internal step with the boundary constraints of §5.2.6.2 (emptying: eqs 5.53–5.56;
    /// constant volume; refill at the critical pressure located by bisection, eqs 5.57–5.62).
    /// `solve` from `base`, then `base` carries the Jacobian the solver now holds (so further
    /// solves from the same start reuse it).
    fn solve_track(&self, ws: &mut Workspace, ld: &Loads, base: &mut State, dt: f64, empty: bool, guess: Option<&[f64]>) -> Result<State, String> {
        let r = self.solve(ws, ld, base, dt, empty, guess)?;
        base.jac = r.jac.clone();
        Ok(r)
    }

    /// Linear extrapolation from the previous internal step (same regime) as the Newton start.
    fn predict(&self, s0: &State, dt: f64) -> Option<Vec<f64>> {
        if s0.prev.len() != s0.x.len() || s0.prev_dt <= 0.0 {
            return None;
        }
        let r = dt / s0.prev_dt;
        let im = self.ig() + 2;
        let mut g: Vec<f64> = s0.x.iter().zip(&s0.prev).map(|(a, b)| a + r * (a - b)).collect();
        g[im] = g[im].max(0.5 * s0.x[im]);
        Some(g)
    }

    fn substep(&self, ws: &mut Workspace, ld: &Loads, s0: &State, dt: f64, depth: usize) -> Result<State, String> {
        let ig = self.ig();
        ws.steps += 1;
        let mut base = s0.clone();
        let guess = self.predict(s0, dt);
        if !s0.empty {
            let mut s1 = self.solve_track(ws, ld, &mut base, dt, false, guess.as_deref())?;
            if s1.x[ig + 2] >= 0.0 {
                self.book(ld, s0, &mut s1, dt);
                s1.prev = s0.x.clone();
                s1.prev_dt = dt;
                return Ok(s1);
            }
            if s0.x[ig + 2] <= 1e-3 || depth > 3 {
                // (re)filling just began and air would leave again: stay empty this step
                let mut s0e = base.clone();
                self.clear_ballonet(&mut s0e, ld.t_air);
                let mut s1 = self.solve_track(ws, ld, &mut s0e, dt, true, None)?;
                self.book(ld, &s0e, &mut s1, dt);
                return Ok(s1);
            }
            // the ballonet empties within the step: locate Δt_m (eq 5.53 as first guess)
            let m0 = s0.x[ig + 2];
            let m1 = s1.x[ig + 2];
            let (mut lo, mut hi, mut glo, mut ghi) = (0.0, dt, m0, m1);
            let mut best = None;
            for _ in 0..40 {
                let tau = (lo * ghi - hi * glo) / (ghi - glo);
                let tau = tau.clamp(lo + 0.02 * (hi - lo), hi - 0.02 * (hi - lo));
                let s = self.solve_track(ws, ld, &mut base, tau, false, None)?;
                let g = s.x[ig + 2];
                if g >= 0.0 {
                    lo = tau;
                    glo = g;
                    best = Some((tau, s));
                    if g < 1e-4 || hi - lo < 1e-3 {
                        break;
                    }
                } else {
                    hi = tau;
                    ghi = g;
                }
            }
            let (tau, mut s) = match best {
                Some(b) => b,
                None => (lo, s0.clone()),
            };
            if tau > 0.0 {
                self.book(ld, s0, &mut s, tau);
            }
            self.clear_ballonet(&mut s, ld.t_air);
            return self.substep(ws, ld, &s, dt - tau, depth + 1);
        }
        let mut s1 = self.solve_track(ws, ld, &mut base, dt, true, guess.as_deref())?;
        let p1 = self.gas_pv(s1.x[ig], 0.0, 0.0, true).0;
        if p1 >= ld.p_crit || depth > 3 {
            self.book(ld, s0, &mut s1, dt);
            s1.prev = s0.x.clone();
            s1.prev_dt = dt;
            return Ok(s1);
        }
        // pressure falls below critical: bisection for the crossing time (within 0.01 Pa)
        let pc = |s: &State| self.gas_pv(s.x[ig], 0.0, 0.0, true).0 - ld.p_crit;
        let (mut lo, mut hi) = (0.0, dt);
        let (mut glo, mut ghi) = (pc(s0), p1 - ld.p_crit);
        let mut best: Option<(f64, State)> = None;
        if glo <= 0.01 {
            best = Some((0.0, s0.clone()));
        } else {
            for _ in 0..50 {
                let tau = ((lo * ghi - hi * glo) / (ghi - glo)).clamp(lo + 0.02 * (hi - lo), hi - 0.02 * (hi - lo));
                let s = self.solve_track(ws, ld, &mut base, tau, true, None)?;
                let g = pc(&s);
                if g >= 0.0 {
                    lo = tau;
                    glo = g;
                    best = Some((tau, s));
                } else {
                    hi = tau;
                    ghi = g;
                }
                if glo.abs() < 0.01 || hi - lo < 1e-4 {
                    break;
                }
            }
        }
        let (tau, mut s) = best.unwrap_or((0.0, s0.clone()));
        if tau > 0.0 {
            self.book(ld, s0, &mut s, tau);
        }
        s.empty = false;
        s.x[ig + 1] = ld.t_air;
        s.x[ig + 2] = 0.0;
        self.substep(ws, ld, &s, dt - tau, depth + 1)
    }

    /// Advances by `h` seconds with constant inputs, in equal internal steps ≤ max_substep.
    pub fn advance(&self, ws: &mut Workspace, inp: &Inputs, s: &State, h: f64) -> Result<State, String> {
        if h <= 0.0 {
            return Ok(s.clone());
        }
        let ld = self.loads(inp);
        let k = (h / self.cfg.max_substep).ceil().max(1.0) as usize;
        let dt = h / k as f64;
        let mut st = s.clone();
        for _ in 0..k {
            st = self.substep_split(ws, &ld, &st, dt, 0)?;
        }
        Ok(st)
    }

    /// A substep, split in halves (recursively, up to 1/64) if Newton fails.
    fn substep_split(&self, ws: &mut Workspace, ld: &Loads, s: &State, dt: f64, level: usize) -> Result<State, String> {
        match self.substep(ws, ld, s, dt, 0) {
            Ok(v) => Ok(v),
            Err(e) if level >= 6 => Err(e),
            Err(_) => {
                let h = self.substep_split(ws, ld, s, 0.5 * dt, level + 1)?;
                self.substep_split(ws, ld, &h, 0.5 * dt, level + 1)
            }
        }
    }

    /// A uniform state at temperature t with the ballonet holding the air implied by p_crit.
    pub fn uniform_state(&self, inp: &Inputs, t: f64) -> State {
        let n = self.n();
        let ig = self.ig();
        let mut x = vec![t; n];
        let pc = inp.p_air + self.cfg.required_superpressure;
        let vg = self.cfg.helium_mass * R_HE * t / pc;
        let mb = ((self.volume - vg) * pc / (R_AIR * t)).max(0.0);
        x[ig + 1] = t;
        x[ig + 2] = mb;
        State { x, empty: mb <= 0.0, ledger: Ledger::default(), jac: None, prev: vec![], prev_dt: 0.0 }
    }

    /// Equilibrium (§5.2.6.3): Q(T) = 0 with no valve flow (p = p_crit while the ballonet holds
    /// air), by pseudo-transient continuation of the implicit-Euler step: Δt starts at 100 s and
    /// grows ×10 after each converged step up to 10¹² s (a steady solve), is cut ×¼ when Newton
    /// fails, and the ballonet regime is switched until consistent (air mass ≥ 0 when holding
    /// air, p ≥ p_crit when empty).
    pub fn equilibrium(&self, ws: &mut Workspace, inp: &Inputs, start: Option<&State>) -> Result<State, String> {
        let mut ld = self.loads(inp);
        ld.steady = true;
        let ig = self.ig();
        let mut s = start.cloned().unwrap_or_else(|| self.uniform_state(inp, inp.t_air));
        s.ledger = Ledger::default();
        let mut switches = 0;
        let (mut refilled, mut boundary) = (false, false);
        let mut dt = 1e2;
        let mut last_err = String::new();
        for _ in 0..400 {
            let mut s1 = match self.solve(ws, &ld, &s, dt, s.empty, None) {
                Ok(v) => v,
                Err(e) => {
                    last_err = e;
                    dt *= 0.25;
                    if dt < 1e-3 {
                        break;
                    }
                    continue;
                }
            };
            if !s1.empty && s1.x[ig + 2] < 0.0 && switches < 8 {
                // holding air needs a negative mass: the ballonet is empty. If it was just
                // refilled from an empty state whose pressure was below p_crit, the equilibrium is
                // on the regime boundary (the transient stays empty there too): stay empty.
                self.clear_ballonet(&mut s1, ld.t_air);
                boundary |= refilled;
                switches += 1;
                s = s1;
                continue;
            }
            if s1.empty && !boundary && self.gas_pv(s1.x[ig], 0.0, 0.0, true).0 < ld.p_crit && switches < 8 {
                refilled = true;
                s1.empty = false;
                s1.x[ig + 2] = 1.0;
                s1.x[ig + 1] = ld.t_air;
                switches += 1;
                s = s1;
                continue;
            }
            let change = s1.x.iter().zip(&s.x).enumerate().filter(|(i, _)| *i != ig + 2).map(|(_, (a, b))| (a - b).abs()).fold(0.0, f64::max);
            s = s1;
            if dt >= 1e12 && change < 1e-6 {
                if !s.empty && s.x[ig + 2] < 0.0 {
                    s.x[ig + 2] = 0.0;
                }
                s.ledger = Ledger::default();
                ws.equilibrium_on_boundary = boundary;
                return Ok(s);
            }
            dt = (dt * 10.0).min(1e12);
        }
        Err(format!("equilibrium not found: {last_err}"))
    }

    /// Maps a state of another model (other mesh) onto this one: nearest element by centroid
    /// direction for the envelope and array layers, nearest by radius for the membrane.
    pub fn map_state(&self, other: &Model, s: &State) -> State {
        let n = self.n();
        let mut x = vec![0.0; n];
        let nearest_env = |nrm: V3, only_array: bool| -> usize {
            let mut best = (f64::MIN, 0usize);
            for (k, e) in other.geom.envelope.iter().enumerate() {
                if only_array && !e.array {
                    continue;
                }
                let d = dot(nrm, e.normal);
                if d > best.0 {
                    best = (d, k);
                }
            }
            best.1
        };
        for i in 0..self.ne {
            let e = &self.geom.envelope[i];
            let k = nearest_env(e.normal, false);
            x[i] = s.x[k];
            if e.array {
                let a = self.arr_of_env[i];
                let k = nearest_env(e.normal, true);
                let b = other.arr_of_env[k];
                for l in 0..3 {
                    x[self.z0() + l * self.na + a] = s.x[other.z0() + l * other.na + b];
                }
            }
        }
        let tm = if other.nm > 0 { (0..other.nm).map(|j| s.x[other.ne + j]).sum::<f64>() / other.nm as f64 } else { s.x[other.ig()] };
        for j in 0..self.nm {
            x[self.ne + j] = tm;
        }
        for k in 0..3 {
            x[self.ig() + k] = s.x[other.ig() + k];
        }
        State { x, empty: s.empty, ledger: Ledger::default(), jac: None, prev: vec![], prev_dt: 0.0 }
    }

    /// Outputs of a state for the inputs.
    pub fn outputs(&self, inp: &Inputs, s: &State) -> Outputs {
        let ig = self.ig();
        let (tg, tb, mb) = (s.x[ig], s.x[ig + 1], s.x[ig + 2]);
        let (p, vg) = self.gas_pv(tg, tb, mb, s.empty);
        let mut o = Outputs { t_gas: tg, t_ballonet: tb, pressure: p, superpressure: p - inp.p_air, ..Default::default() };
        o.ballonet_volume = if s.empty { 0.0 } else { self.volume - vg };
        o.ballonet_mass = if s.empty { 0.0 } else { mb };
        // eq 5.69: the ballonet air weight p_b V_b/(R T_b) g = m_b g
        o.net_buoyancy = (inp.p_air / (R_AIR * inp.t_air) * self.volume - self.cfg.helium_mass - o.ballonet_mass) * G0;
        let (mut lo, mut hi, mut sum, mut at) = (f64::MAX, f64::MIN, 0.0, 0.0);
        for i in 0..self.ne {
            lo = lo.min(s.x[i]);
            hi = hi.max(s.x[i]);
            sum += s.x[i] * self.area[i];
            at += self.area[i];
        }
        (o.env_min, o.env_mean, o.env_max) = (lo, sum / at, hi);
        let z0 = self.z0();
        let (mut lo, mut hi, mut sum, mut at) = (f64::MAX, f64::MIN, 0.0, 0.0);
        let ld = self.loads(inp);
        let m = &self.cfg.materials;
        for a in 0..self.na {
            let t = s.x[z0 + self.na + a];
            lo = lo.min(t);
            hi = hi.max(t);
            sum += t * self.area[z0 + a];
            at += self.area[z0 + a];
            o.power += ld.q_tr[a] * m.eta0 * (1.0 - m.eta_ct * (t - m.eta_t0));
        }
        if self.na > 0 {
            (o.cell_min, o.cell_mean, o.cell_max) = (lo, sum / at, hi);
        }
        o.stress = stress_resultant(self.cfg.radius, o.superpressure);
        o.valve_flow = if s.empty { 0.0 } else { self.valve(&ld, p, tb) };
        o
    }
}

/// Σ a_k b_k with f32 coefficients, f64 accumulation (4 independent sums).
fn dot_f32(a: &[f32], b: &[f64]) -> f64 {
    let mut s = [0.0f64; 4];
    let (ac, bc) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ar, br) = (ac.remainder(), bc.remainder());
    for (x, y) in ac.zip(bc) {
        for l in 0..4 {
            s[l] += x[l] as f64 * y[l];
        }
    }
    let mut t = (s[0] + s[1]) + (s[2] + s[3]);
    for (x, y) in ar.iter().zip(br) {
        t += *x as f64 * y;
    }
    t
}

/// Σ a_k b_k (4 independent sums).
fn dot_f64(a: &[f64], b: &[f64]) -> f64 {
    let mut s = [0.0f64; 4];
    let (ac, bc) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ar, br) = (ac.remainder(), bc.remainder());
    for (x, y) in ac.zip(bc) {
        for l in 0..4 {
            s[l] += x[l] * y[l];
        }
    }
    let mut t = (s[0] + s[1]) + (s[2] + s[3]);
    for (x, y) in ar.iter().zip(br) {
        t += x * y;
    }
    t
}

fn inv3(m: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    let c = |a: usize, b: usize, c: usize, d: usize| m[a][b] * m[c][d] - m[a][d] * m[c][b];
    [
        [c(1, 1, 2, 2) / det, -c(0, 1, 2, 2) / det, c(0, 1, 1, 2) / det],
        [-c(1, 0, 2, 2) / det, c(0, 0, 2, 2) / det, -c(0, 0, 1, 2) / det],
        [c(1, 0, 2, 1) / det, -c(0, 0, 2, 1) / det, c(0, 0, 1, 1) / det],
    ]
}

/// A model with the membrane placed at the initial equilibrium ballonet volume (5.2.4.3), and that
/// equilibrium: builds with an ideal-gas estimate, solves, rebuilds once with the equilibrium
/// ballonet volume (unless `membrane_volume` fixes it) and solves again.
pub fn build_at_equilibrium(cfg: &Config, inp: &Inputs) -> Result<(Model, State, Workspace), String> {
    let va = 4.0 / 3.0 * PI * cfg.radius.powi(3);
    let fixed = cfg.membrane_volume > 0.0;
    let vb0 = if fixed {
        cfg.membrane_volume
    } else {
        va - cfg.helium_mass * R_HE * inp.t_air / (inp.p_air + cfg.required_superpressure)
    };
    let mut model = Model::new(cfg, vb0);
    let mut ws = Workspace::default();
    let mut s = model.equilibrium(&mut ws, inp, None)?;
    if !fixed {
        let vb = model.outputs(inp, &s).ballonet_volume;
        let used = model.geom.ballonet_volume();
        if (vb.max(cfg.min_membrane_fraction * va) - used).abs() > 0.005 * va {
            let m2 = Model::new(cfg, vb);
            let guess = m2.map_state(&model, &s);
            ws = Workspace::default();
            s = match m2.equilibrium(&mut ws, inp, Some(&guess)) {
                Ok(v) => v,
                Err(_) => {
                    ws = Workspace::default();
                    m2.equilibrium(&mut ws, inp, None)?
                }
            };
            model = m2;
        }
    }
    Ok((model, s, ws))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small() -> Config {
        Config { n_elements: 200, ..Config::default() }
    }
    fn hot() -> Inputs {
        Inputs {
            direct: 1163.25,
            diffuse: 26.34,
            reflected: 17.42,
            t_air: 267.5,
            p_air: 46776.0,
            rh: 1.0,
            wind: 0.0,
            t_ground: 309.82,
            ..Inputs::default()
        }
    }

    #[test]
    fn isothermal_dark_body_in_equilibrium_with_itself_has_no_net_flux() {
        let m = Model::new(&small(), 20_000.0);
        let inp = Inputs::default();
        let s = m.uniform_state(&inp, 250.0);
        let ld = m.loads(&inp);
        let mut f = vec![0.0; m.n()];
        m.radiation(&s.x, &mut f);
        let tot: f64 = f.iter().sum();
        assert!(tot.abs() < 1e-6 * 13000.0 * SIGMA * 250f64.powi(4), "{tot}");
        let _ = ld;
    }

    #[test]
    fn equilibrium_and_transient_conserve_energy() {
        let cfg = Config { max_substep: 60.0, ..small() };
        let inp = hot();
        let (m, s, mut ws) = build_at_equilibrium(&cfg, &inp).unwrap();
        let o = m.outputs(&inp, &s);
        assert!(o.t_gas > inp.t_air, "{o:?}");
        // constant inputs: the equilibrium is a fixed point of the step
        let s2 = m.advance(&mut ws, &inp, &s, 600.0).unwrap();
        let o2 = m.outputs(&inp, &s2);
        assert!((o2.t_gas - o.t_gas).abs() < 1e-3, "{} {}", o.t_gas, o2.t_gas);
        // sunset: switch the Sun off and cool for an hour — energy conserved
        let night = Inputs { direct: 0.0, diffuse: 0.0, reflected: 0.0, t_ground: 280.0, ..inp };
        let s3 = m.advance(&mut ws, &night, &s2, 3600.0).unwrap();
        let rel = s3.ledger.relative_residual();
        assert!(rel < 1e-6, "energy residual {rel}: {:?}", s3.ledger);
        assert!(m.outputs(&night, &s3).t_gas < o.t_gas - 1.0);
    }

    /// Equilibrium robustness: converges from the uniform start (air temperature) for a grid of
    /// physical inputs, for a membrane placed near the bottom (1 %, the empty-ballonet geometry
    /// of the initialisation that used to fail) and at 15 % of the volume, with a consistent
    /// regime: holding air ⇒ m_b > 0 and p = p_crit; empty ⇒ p ≥ p_crit.
    #[test]
    fn equilibrium_converges_over_a_grid_of_inputs() {
        let va = 4.0 / 3.0 * PI * 32.5f64.powi(3);
        let full = !cfg!(debug_assertions);
        for (mhe, vbf) in [(12_000.0, 0.01), (13_368.0, 0.15)] {
            let cfg = Config { n_elements: if full { 150 } else { 80 }, helium_mass: mhe, ..Config::default() };
            let m = Model::new(&cfg, vbf * va);
            let e = 45f64.to_radians();
            let (mut n_empty, mut n_full, mut n_boundary) = (0, 0, 0);
            // debug builds: the grid corners and a middle point; release (the heavy check,
            // `cargo test --release -p thermal equilibrium_converges`): 5 × 5 × 4 points
            let irr: &[f64] = if full { &[0.0, 350.0, 700.0, 1050.0, 1400.0] } else { &[0.0, 1400.0] };
            let tair: &[f64] = if full { &[220.0, 240.0, 260.0, 280.0, 300.0] } else { &[220.0, 300.0] };
            let winds: &[f64] = if full { &[0.0, 20.0, 40.0, 60.0] } else if vbf < 0.1 { &[0.0, 60.0] } else { &[30.0] };
            let mut cases = 0;
            for &direct in irr {
                for &t_air in tair {
                    for &wind in winds {
                        cases += 1;
                        let inp = Inputs {
                            direct,
                            diffuse: direct * 0.03,
                            reflected: direct * 0.02,
                            ground: [-e.cos(), 0.0, -e.sin()],
                            t_air,
                            wind,
                            ..Inputs::default()
                        };
                        let mut ws = Workspace::default();
                        let s = m.equilibrium(&mut ws, &inp, None).unwrap_or_else(|err| panic!("{direct} W/m2, {t_air} K, {wind} m/s: {err}"));
                        let o = m.outputs(&inp, &s);
                        let pc = inp.p_air + cfg.required_superpressure;
                        if s.empty {
                            n_empty += 1;
                            n_boundary += ws.equilibrium_on_boundary as usize;
                            assert!(o.pressure >= pc - 1e-3 || ws.equilibrium_on_boundary, "{o:?}");
                        } else {
                            n_full += 1;
                            assert!(o.ballonet_mass >= 0.0 && (o.pressure - pc).abs() < 1e-3, "{o:?}");
                        }
                        assert!(s.x.iter().all(|t| t.is_finite()));
                        if direct > 0.0 {
                            assert!(o.cell_max > t_air, "{o:?}");
                        }
                    }
                }
            }
            assert_eq!(n_empty + n_full, cases);
            println!("m_He {mhe} kg, membrane {vbf}: {cases} equilibria, {n_full} holding air, {n_empty} empty ({n_boundary} on the regime boundary)");
        }
    }

    /// Valve behaviour (5.2.6.2, 5.6): from a night equilibrium with a small ballonet the Sun
    /// comes out for 1.5 h (the gas expands, air leaves, the ballonet empties), then sets (the gas
    /// cools, the pressure falls to p_crit, the ballonet refills). The ballonet mass must be
    /// monotone through both transitions (one sign change of dm/dt in all: no chattering), the
    /// regime must switch exactly twice, and the pressure must stay in the constraint band.
    #[test]
    fn ballonet_empties_and_refills_without_chattering() {
        let va = 4.0 / 3.0 * PI * 32.5f64.powi(3);
        let night = Inputs { t_air: 255.0, ..Inputs::default() };
        let pc = night.p_air + 1430.0;
        // helium for a ballonet of ~4 % of the volume at the night equilibrium
        let probe = Config { n_elements: 80, ..Config::default() };
        let (m0, s0, _) = build_at_equilibrium(&probe, &night).unwrap();
        let vg0 = va - m0.outputs(&night, &s0).ballonet_volume;
        let cfg = Config { n_elements: 80, helium_mass: probe.helium_mass * 0.96 * va / vg0, max_substep: 30.0, ..Config::default() };
        let (m, mut s, mut ws) = build_at_equilibrium(&cfg, &night).unwrap();
        assert!(!s.empty);
        let sun = Inputs { direct: 400.0, diffuse: 30.0, reflected: 20.0, ground: [-0.5, 0.0, -0.866], ..night };
        let allow = allowable_super_pressure(317_600.0, 4.0, 32.5);
        let (mut masses, mut toggles, mut prev_empty) = (vec![m.outputs(&night, &s).ballonet_mass], 0, s.empty);
        for k in 0..300 {
            let inp = if k < 90 { sun } else { night };
            s = m.advance(&mut ws, &inp, &s, 60.0).unwrap();
            let o = m.outputs(&inp, &s);
            masses.push(o.ballonet_mass);
            toggles += (s.empty != prev_empty) as usize;
            prev_empty = s.empty;
            if s.empty {
                assert!(o.pressure >= pc - 0.01, "empty below p_crit: {o:?}");
            } else {
                assert!(o.superpressure > 1430.0 - 300.0, "{k}: {o:?}");
            }
            assert!(o.superpressure < allow, "{o:?}");
        }
        let signs: Vec<f64> = masses.windows(2).map(|w| w[1] - w[0]).filter(|d| d.abs() > 1e-6).map(f64::signum).collect();
        let changes = signs.windows(2).filter(|w| w[0] != w[1]).count();
        assert_eq!(toggles, 2, "regime switches");
        assert_eq!(changes, 1, "sign changes of dm/dt: {signs:?}");
        assert!(signs[0] < 0.0 && *signs.last().unwrap() > 0.0);
        assert!(s.ledger.relative_residual() < 1e-6);
    }
}
