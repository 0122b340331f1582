//! The thermal network of §5.2.2–5.2.5: geometry and capacities, the per-step loads, the
//! residual of the implicit-Euler step (local terms and internal radiation) and the outputs.

use crate::config::{Config, Inputs, ValveState};
use crate::lanes::LANES;
use crate::layout::StateLayout;
use crate::mesh::{dot, membrane_height, Geometry, V3};
use crate::props::*;
use crate::state::{Outputs, State};
use crate::viewfactor::Enclosure;
use std::f64::consts::PI;

/// f(x) = x (x² + δ²)^{1/6} of [`conv_f`] (the free-convection law of eq 5.40), its value only,
/// without `powf` (26 ns a call on the reference machine, a quarter of the day's residual work):
/// within 2 ulp of `conv_f(x).0`.
#[inline(always)]
pub(crate) fn conv_value(x: f64) -> f64 {
    x * sixth_root(x * x + DT_REG * DT_REG)
}

/// `conv_value` of every entry, in place, compiled for the widest instruction set the CPU has
/// (`pulp`: the same operations, no fused multiply-adds, hence the same bits on every one).
pub(crate) fn conv_values(v: &mut [f64]) {
    struct Pass<'a>(&'a mut [f64]);
    impl pulp::WithSimd for Pass<'_> {
        type Output = ();
        #[inline(always)]
        fn with_simd<S: pulp::Simd>(self, _: S) {
            for x in self.0.iter_mut() {
                *x = conv_value(*x);
            }
        }
    }
    pulp::Arch::new().dispatch(Pass(v));
}

/// s^{1/6} for a positive normal s, within 2 ulp of `s.powf(1.0 / 6.0)` (NaN for NaN): z ≈ s^{−1/6}
/// from the exponent bits (bits(z) ≈ 7/6 · bits(1) − bits(s)/6, within 3.2 %), three
/// division-free Newton steps on z⁻⁶ = s (relative error 3e-2 → 3.5e-3 → 4e-5 → 6e-9), then one
/// Newton step on y⁶ = s for y = 1/z (error squared again, to rounding).
#[inline(always)]
pub(crate) fn sixth_root(s: f64) -> f64 {
    // 7/6 of the bits of 1.0, less the offset that minimises the guess's largest error
    const GUESS: u64 = (1023u64 << 52) / 6 * 7 - 0xe000_0000_0000;
    let mut z = f64::from_bits(GUESS.wrapping_sub(s.to_bits() / 6));
    for _ in 0..3 {
        let z2 = z * z;
        z += z * (1.0 - s * (z2 * z2 * z2)) * (1.0 / 6.0);
    }
    let y = 1.0 / z;
    let y2 = y * y;
    y - (y - s / (y2 * y2 * y)) * (1.0 / 6.0)
}

/// Per-step constant loads derived from the inputs.
#[derive(Clone, Debug, Default)]
pub(crate) struct Loads {
    pub q_env: Vec<f64>,
    pub q_glass: Vec<f64>,
    pub q_pv: Vec<f64>,
    /// Solar flux transmitted by the cover glass to the cells, W: what the cell efficiency of
    /// eq 5.42 converts (the project's single definition, shared with the SolarArray FMU: module
    /// efficiency = cell efficiency x cover transmittance 1 - alpha_glass, eq 3.1).
    pub q_tr: Vec<f64>,
    pub h_ext: f64,
    pub t_air: f64,
    pub p_crit: f64,
    pub rho_air: f64,
    /// Equilibrium mode: the mass row is the no-flow condition p = p_crit.
    pub steady: bool,
    /// Internal steps per communication step (`Model::advance`; 0 elsewhere): chooses the predictor.
    pub substeps: usize,
    pub inp: Inputs,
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
    /// Where each unknown lives in the state vector.
    pub layout: StateLayout,
    pub(crate) cap: Vec<f64>,
    pub(crate) area: Vec<f64>,
    pub(crate) g_gp: Vec<f64>,
    pub(crate) g_ps: Vec<f64>,
    pub(crate) g_se: Vec<f64>,
    /// array index of each envelope element (usize::MAX if none)
    pub(crate) arr_of_env: Vec<usize>,
    /// Envelope element above the membrane (in the helium), per element (the residual's loop
    /// reads these instead of the mesh's elements).
    pub(crate) env_above: Vec<bool>,
    pub volume: f64,
    /// The ballonet volume this model was built with (`Model::new(cfg, membrane_vb)` rebuilds it
    /// bit for bit).
    pub membrane_vb: f64,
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
        let how = cfg.solver.radiosity;
        let encl = [
            Enclosure::build_as(&geom, true, m.eps_env_int, m.eps_membrane, how),
            Enclosure::build_as(&geom, false, m.eps_env_int, m.eps_membrane, how),
        ];
        let ne = geom.envelope.len();
        let nm = geom.membrane.len();
        let array: Vec<usize> = (0..ne).filter(|&i| geom.envelope[i].array).collect();
        let na = array.len();
        let layout = StateLayout { ne, nm, na };
        let mut arr_of_env = vec![usize::MAX; ne];
        for (a, &i) in array.iter().enumerate() {
            arr_of_env[i] = a;
        }
        let n = layout.len();
        let mut cap = vec![0.0; n];
        let mut area = vec![0.0; n];
        for i in 0..ne {
            let k = layout.envelope(i);
            area[k] = geom.envelope[i].area;
            cap[k] = area[k] * m.envelope.areal_capacity();
        }
        for j in 0..nm {
            let k = layout.membrane(j);
            area[k] = geom.membrane[j].area;
            cap[k] = area[k] * m.membrane.areal_capacity();
        }
        let mut g_gp = vec![0.0; na];
        let mut g_ps = vec![0.0; na];
        let mut g_se = vec![0.0; na];
        for (a, &i) in array.iter().enumerate() {
            let ar = geom.envelope[i].area;
            for (k, l) in layout.array_chain(a).into_iter().zip([m.glass, m.pv, m.substrate]) {
                area[k] = ar;
                cap[k] = ar * l.areal_capacity();
            }
            // eq 5.41
            g_gp[a] = ar / (m.glass.resistance() + m.pv.resistance());
            g_ps[a] = ar / (m.pv.resistance() + m.substrate.resistance());
            g_se[a] = ar / (m.substrate.resistance() + m.envelope.resistance());
        }
        let env_above = geom.envelope.iter().map(|e| e.above).collect();
        Model {
            cfg: cfg.clone(),
            geom,
            encl,
            array,
            ne,
            nm,
            na,
            layout,
            cap,
            area,
            g_gp,
            g_ps,
            g_se,
            env_above,
            arr_of_env,
            volume: va,
            membrane_vb,
        }
    }

    /// Length of the state vector.
    pub fn n(&self) -> usize {
        self.layout.len()
    }

    pub(crate) fn loads(&self, inp: &Inputs) -> Loads {
        let m = &self.cfg.materials;
        let tau = ir_transmittance(inp.p_air, self.cfg.clamp_ir_transmittance);
        let q_irg = self.cfg.ground_emissivity * SIGMA * inp.t_ground.powi(4) * tau; // eq 5.20
        let q_irs = SIGMA * sky_temperature(inp.t_air, inp.rh).powi(4); // eqs 5.24–5.26
        let s = crate::mesh::unit_or_zero(inp.sun);
        let gdir = crate::mesh::unit_or_zero(inp.ground);
        let diffuse_model = if self.cfg.diffuse_clipping {
            solar::diffuse::DiffuseModel::Thesis
        } else {
            solar::diffuse::DiffuseModel::ViewFactor
        };
        let incident = |n: V3, a: f64| -> (f64, f64) {
            let ct = dot(n, s).max(0.0); // eq 5.13
            let cphi_raw = dot(n, gdir);
            // eqs 5.14–5.16: the suite's one diffuse / ground-reflected law (eq 3.12 per element),
            // clipped as the thesis' A.17 when `diffuse_clipping` is set.
            let sky_ground = solar::diffuse::element_irradiance(diffuse_model, inp.diffuse, inp.reflected, cphi_raw);
            let p = a * (inp.direct * ct + sky_ground);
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
            // the pressure the valve lets air in below and out above
            p_crit: match inp.valve {
                ValveState::StuckOpen => inp.p_air,
                ValveState::Regulating | ValveState::StuckClosed => inp.p_air + self.cfg.required_superpressure,
            },
            rho_air: inp.p_air / (R_AIR * inp.t_air),
            steady: false,
            substeps: 0,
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

    /// Pressure of an empty-ballonet state (helium alone fills the envelope).
    pub(crate) fn empty_pressure(&self, s: &State) -> f64 {
        self.gas_pv(s.x[self.layout.t_gas()], 0.0, 0.0, true).0
    }

    pub(crate) fn valve(&self, ld: &Loads, p: f64, tb: f64) -> f64 {
        if ld.inp.valve == ValveState::StuckClosed {
            return 0.0;
        }
        valve_flow(self.cfg.valve_cd, self.cfg.valve_area, ld.p_crit - p, ld.rho_air, p / (R_AIR * tb.max(1.0)))
    }

    /// Electrical power of array element `a` with its cells at `t_cells`, W: eq 5.42 on the
    /// flux the cover glass transmits.
    fn cell_power(&self, ld: &Loads, a: usize, t_cells: f64) -> f64 {
        let m = &self.cfg.materials;
        ld.q_tr[a] * m.eta0 * (1.0 - m.eta_ct * (t_cells - m.eta_t0))
    }

    /// Enthalpy the valve flow `md` (kg/s, > 0 into the ballonet) brings into the ballonet air,
    /// W: inflow at the outside air's temperature, outflow at the ballonet's `tb`.
    fn flow_enthalpy(ld: &Loads, md: f64, tb: f64) -> f64 {
        CP_AIR * (md.max(0.0) * ld.t_air - (-md).max(0.0) * tb)
    }

    /// Local (non-radiative) residual F (W; mass row kg/s).
    pub(crate) fn local_residual(&self, ld: &Loads, x: &[f64], s0: &State, dt: f64, empty: bool, f: &mut [f64]) {
        crate::scratch::with_buffer(self.ne + 2 * self.nm, |conv| self.local_residual_in(conv, ld, x, s0, dt, empty, f))
    }

    /// The ledger rates of a state, W: [absorbed, emitted, convected, electrical, flow enthalpy]
    /// (the boundary terms of [`Model::local_residual`], summed in its order: the same bits).
    pub(crate) fn boundary_rates(&self, ld: &Loads, x: &[f64], empty: bool) -> [f64; 5] {
        let m = &self.cfg.materials;
        let l = self.layout;
        let (mut absorbed, mut emitted, mut convected, mut elec) = (0.0, 0.0, 0.0, 0.0);
        for e in 0..self.ne {
            if self.arr_of_env[e] == usize::MAX {
                let i = l.envelope(e);
                let (t, a) = (x[i], self.area[i]);
                absorbed += ld.q_env[e];
                emitted += m.eps_env_ext * SIGMA * a * t.powi(4);
                convected += a * ld.h_ext * (t - ld.t_air);
            }
        }
        for a in 0..self.na {
            let [gl, pv, _] = l.array_chain(a);
            let ar = self.area[gl];
            emitted += m.eps_glass * SIGMA * ar * x[gl].powi(4);
            convected += ar * ld.h_ext * (x[gl] - ld.t_air);
            absorbed += ld.q_glass[a] + ld.q_pv[a];
            elec += self.cell_power(ld, a, x[pv]);
        }
        let mut flow = 0.0;
        if !empty {
            let (tg, tb, mb) = (x[l.t_gas()], x[l.t_ballonet()], x[l.m_ballonet()]);
            let (p, _) = self.gas_pv(tg, tb, mb, empty);
            let md = if ld.steady { 0.0 } else { self.valve(ld, p, tb) };
            flow = Self::flow_enthalpy(ld, md, tb);
        }
        [absorbed, emitted, convected, elec, flow]
    }

    /// [`Model::local_residual`] with `conv` (ne + 2 nm values) as the free-convection scratch.
    #[allow(clippy::too_many_arguments)]
    fn local_residual_in(
        &self,
        conv: &mut [f64],
        ld: &Loads,
        x: &[f64],
        s0: &State,
        dt: f64,
        empty: bool,
        f: &mut [f64],
    ) {
        let m = &self.cfg.materials;
        let (ne, nm, na, l) = (self.ne, self.nm, self.na, self.layout);
        let (ig, ib, im) = (l.t_gas(), l.t_ballonet(), l.m_ballonet());
        let (tg, tb, mb) = (x[ig], x[ib], x[im]);
        let (p, vg) = self.gas_pv(tg, tb, mb, empty);
        let kg = free_convection_k(k_helium(tg), p / (R_HE * tg), mu_helium(tg), tg);
        let kb = if empty { 0.0 } else { free_convection_k(k_air(tb), p / (R_AIR * tb), mu_air(tb), tb) };
        // (a product per row: a division per element was a tenth of this function's time)
        let inv_dt = 1.0 / dt;
        // the free-convection laws first, in one vectorised pass: conv[e] = f(T_e − T_gas on its side)
        for e in 0..ne {
            let ti = if self.env_above[e] { tg } else { tb };
            conv[e] = x[l.envelope(e)] - ti;
        }
        for j in 0..nm {
            let t = x[l.membrane(j)];
            conv[ne + j] = t - tg;
            conv[ne + nm + j] = t - tb;
        }
        // an empty ballonet has no air film (kb = 0): its membrane terms are zero
        let used = if kb == 0.0 { ne + nm } else { ne + 2 * nm };
        conv_values(&mut conv[..used]);
        // the element rows, in passes the compiler vectorises (for the widest instruction set the
        // CPU has: no fused multiply-adds, so the same bits on every one); the heat to each gas
        // summed in LANES partial sums (element e in lane e mod LANES, added pairwise in a fixed
        // order) instead of one chain of dependent adds
        let (qgas, qb) = pulp::Arch::new().dispatch(|| {
            let (mut sg, mut sb) = ([0.0f64; LANES], [0.0f64; LANES]);
            // envelope rows as if none carried the array (those are redone below): conv[e] becomes
            // the convected heat A k f(ΔT) that the array rows read
            let (xe, x0e, ae, ce) = (&x[..ne], &s0.x[..ne], &self.area[..ne], &self.cap[..ne]);
            let (qe, above, fe, cve) = (&ld.q_env[..ne], &self.env_above[..ne], &mut f[..ne], &mut conv[..ne]);
            let (eps_sigma, h, tair) = (m.eps_env_ext * SIGMA, ld.h_ext, ld.t_air);
            macro_rules! row {
                ($e:expr, $l:expr) => {{
                    let (e, l) = ($e, $l);
                    let (t, a) = (xe[e], ae[e]);
                    let up = above[e];
                    let c = a * if up { kg } else { kb } * cve[e];
                    sg[l] += if up { c } else { 0.0 };
                    sb[l] += if up { 0.0 } else { c };
                    cve[e] = c;
                    let em = eps_sigma * a * (t * t) * (t * t);
                    let cv = a * h * (t - tair);
                    fe[e] = ce[e] * (t - x0e[e]) * inv_dt - ((qe[e] - em - cv) - c);
                }};
            }
            for k in 0..ne / LANES {
                for l in 0..LANES {
                    row!(k * LANES + l, l);
                }
            }
            for e in ne / LANES * LANES..ne {
                row!(e, e % LANES);
            }
            let (a0, c0, x0) = (&self.area[ne..ne + nm], &self.cap[ne..ne + nm], &s0.x[ne..ne + nm]);
            let (xm, fm) = (&x[ne..ne + nm], &mut f[ne..ne + nm]);
            let (cg, cb) = conv[ne..ne + 2 * nm].split_at(nm);
            macro_rules! row {
                ($j:expr, $l:expr) => {{
                    let (j, l) = ($j, $l);
                    let a = a0[j];
                    let c1 = a * kg * cg[j];
                    let c2 = if kb == 0.0 { 0.0 } else { a * kb * cb[j] };
                    sg[l] += c1;
                    sb[l] += c2;
                    fm[j] = c0[j] * (xm[j] - x0[j]) * inv_dt + c1 + c2;
                }};
            }
            for k in 0..nm / LANES {
                for l in 0..LANES {
                    row!(k * LANES + l, l);
                }
            }
            for j in nm / LANES * LANES..nm {
                row!(j, j % LANES);
            }
            (crate::lanes::lane_sum(sg), crate::lanes::lane_sum(sb))
        });
        for a in 0..na {
            let [gl, pv, su] = l.array_chain(a);
            let e = l.envelope(self.array[a]);
            let ar = self.area[gl];
            let em = m.eps_glass * SIGMA * ar * x[gl].powi(4);
            let cv = ar * ld.h_ext * (x[gl] - ld.t_air);
            let qgp = self.g_gp[a] * (x[gl] - x[pv]);
            let qps = self.g_ps[a] * (x[pv] - x[su]);
            let qse = self.g_se[a] * (x[su] - x[e]);
            let ppv = self.cell_power(ld, a, x[pv]);
            f[gl] = self.cap[gl] * (x[gl] - s0.x[gl]) * inv_dt - (ld.q_glass[a] - em - cv - qgp);
            f[pv] = self.cap[pv] * (x[pv] - s0.x[pv]) * inv_dt - (ld.q_pv[a] - ppv + qgp - qps);
            f[su] = self.cap[su] * (x[su] - s0.x[su]) * inv_dt - (qps - qse);
            // the envelope row under the array: conduction from the substrate, no exterior terms
            f[e] = self.cap[e] * (x[e] - s0.x[e]) * inv_dt - (qse - conv[e]);
        }
        // gases (eqs 5.43–5.47 with the ideal-gas volume split 5.48–5.52)
        let (tg0, tb0, mb0) = (s0.x[ig], s0.x[ib], s0.x[im]);
        let (_, vg0) = self.gas_pv(tg0, tb0, mb0, s0.empty);
        let mg = self.cfg.helium_mass;
        f[ig] = (mg * CV_HE * (tg - tg0) + p * (vg - vg0)) / dt - qgas;
        if empty {
            f[ib] = tb - ld.t_air;
            f[im] = mb;
        } else {
            let vb0 = self.volume - vg0;
            let md = if ld.steady { 0.0 } else { self.valve(ld, p, tb) };
            let flow = Self::flow_enthalpy(ld, md, tb);
            let vb = self.volume - vg;
            f[ib] = (CV_AIR * (mb * tb - mb0 * tb0) + p * (vb - vb0)) / dt - qb - flow;
            f[im] = if ld.steady { (p - ld.p_crit) * 1e-3 } else { (mb - mb0) / dt - md };
        }
    }

    /// Subtracts the net absorbed internal radiation Q_INT = R σT⁴ of both enclosures (eq 5.35).
    pub(crate) fn radiation(&self, x: &[f64], f: &mut [f64]) {
        for e in &self.encl {
            if let Some(c) = &e.circ {
                c.subtract_absorbed(x, f);
                continue;
            }
            crate::scratch::with_zeroed(e.n(), |ev| {
                for (v, &k) in ev.iter_mut().zip(&e.nodes) {
                    *v = SIGMA * x[k].powi(4);
                }
                crate::scratch::with_zeroed(e.n(), |q| {
                    e.absorbed(ev, q);
                    for (&k, q) in e.nodes.iter().zip(q.iter()) {
                        f[k] -= q;
                    }
                })
            })
        }
    }

    pub(crate) fn residual(&self, ld: &Loads, x: &[f64], s0: &State, dt: f64, empty: bool, f: &mut [f64]) {
        self.local_residual(ld, x, s0, dt, empty, f);
        self.radiation(x, f);
    }

    /// Outputs of a state for the inputs.
    pub fn outputs(&self, inp: &Inputs, s: &State) -> Outputs {
        let l = self.layout;
        let (tg, tb, mb) = (s.x[l.t_gas()], s.x[l.t_ballonet()], s.x[l.m_ballonet()]);
        let (p, vg) = self.gas_pv(tg, tb, mb, s.empty);
        let mut o =
            Outputs { t_gas: tg, t_ballonet: tb, pressure: p, superpressure: p - inp.p_air, ..Default::default() };
        o.ballonet_volume = if s.empty { 0.0 } else { self.volume - vg };
        o.ballonet_mass = if s.empty { 0.0 } else { mb };
        // eq 5.69: the ballonet air weight p_b V_b/(R T_b) g = m_b g
        o.net_buoyancy = (inp.p_air / (R_AIR * inp.t_air) * self.volume - self.cfg.helium_mass - o.ballonet_mass) * G0;
        let (mut lo, mut hi, mut sum, mut at) = (f64::MAX, f64::MIN, 0.0, 0.0);
        for e in 0..self.ne {
            let i = l.envelope(e);
            lo = lo.min(s.x[i]);
            hi = hi.max(s.x[i]);
            sum += s.x[i] * self.area[i];
            at += self.area[i];
        }
        (o.env_min, o.env_mean, o.env_max) = (lo, sum / at, hi);
        let (mut lo, mut hi, mut sum, mut at) = (f64::MAX, f64::MIN, 0.0, 0.0);
        let ld = self.loads(inp);
        for a in 0..self.na {
            let t = s.x[l.cells(a)];
            lo = lo.min(t);
            hi = hi.max(t);
            sum += t * self.area[l.glass(a)];
            at += self.area[l.glass(a)];
            o.power += self.cell_power(&ld, a, t);
        }
        if self.na > 0 {
            (o.cell_min, o.cell_mean, o.cell_max) = (lo, sum / at, hi);
        }
        o.stress = stress_resultant(self.cfg.radius, o.superpressure);
        o.valve_flow = if s.empty { 0.0 } else { self.valve(&ld, p, tb) };
        o
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sixth_root_is_powf_to_two_ulp() {
        // the residual's range (s = ΔT² + δ², |ΔT| ≤ 3000 K) and well beyond, log-spaced
        let mut worst = 0.0f64;
        for k in 0..200_001 {
            let s = 10f64.powf(-6.0 + 14.0 * k as f64 / 200_000.0);
            let p = s.powf(1.0 / 6.0);
            worst = worst.max(((sixth_root(s) - p) / p).abs() / f64::EPSILON);
        }
        for x in [0.0, 1e-3, -0.5, 2.0, -40.0, 300.0, 2980.0] {
            let p = conv_f(x).0;
            assert!((conv_value(x) - p).abs() <= 2.0 * f64::EPSILON * p.abs(), "{x}: {} vs {p}", conv_value(x));
        }
        assert!(worst <= 2.0, "largest difference {worst} ulp");
        assert!(sixth_root(f64::NAN).is_nan());
    }

    #[test]
    fn isothermal_dark_body_in_equilibrium_with_itself_has_no_net_flux() {
        let m = Model::new(&Config { n_elements: 200, ..Config::default() }, 20_000.0);
        let inp = Inputs::default();
        let s = m.uniform_state(&inp, 250.0);
        let mut f = vec![0.0; m.n()];
        m.radiation(&s.x, &mut f);
        let tot: f64 = f.iter().sum();
        assert!(tot.abs() < 1e-6 * 13000.0 * SIGMA * 250f64.powi(4), "{tot}");
    }
}
