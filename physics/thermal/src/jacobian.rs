//! The Newton Jacobian of the implicit-Euler step and the solver workspace that caches it
//! (modified Newton: one Jacobian serves many iterations and steps).

use crate::lanes::LANES;
use crate::network::{Loads, Model};
use crate::props::*;
use crate::state::{JacKey, State};
use faer::Mat;
use std::sync::Arc;

/// Stale Jacobian (modified Newton).
pub(crate) struct Jac {
    /// LU factors of the condensed Jacobian with partial pivoting, P J = L U (faer, f64, single
    /// thread), packed row-major: row i holds L_i0 … L_i,i−1 (unit diagonal implied) then
    /// U_ii … U_i,ny−1. The Newton update is one forward and one back substitution, ny² reads
    /// like a matrix–vector product: bound by memory traffic, so the bulk (rows and columns
    /// before the last [`GAS_TAIL`], the element temperatures) is kept in bfloat16 (the upper
    /// half of an f32: 8 significant bits, the f32 exponent range) with f32 products; the last
    /// rows and columns (the gas temperatures and the ballonet mass: large finite-difference
    /// couplings) in f32 with f64 products, `tail_rows` and `tail_cols`. The modified-Newton
    /// iteration converges to the f64 residual; the rounded factors only set its contraction
    /// rate (`rounded_factors_refine_to_the_f64_solution`).
    lu: Vec<u16>,
    /// The last `GAS_TAIL` packed rows in full, f32, row-major.
    tail_rows: Vec<f32>,
    /// Columns ny − GAS_TAIL … ny − 1 of the other rows (U entries), f32, row-major.
    tail_cols: Vec<f32>,
    /// 1/U_ii in f64.
    u_diag_inv: Vec<f64>,
    /// Row i of P b is b[perm[i]].
    perm: Vec<usize>,
    ny: usize,
    zinv: Vec<[[f64; 3]; 3]>,
    /// Row weights of the merit function, 1/|J_ii|.
    w: Vec<f64>,
    /// The structured solver's Jacobian (the dense factors above are then empty).
    krylov: Option<Box<KrylovJac>>,
    pub key: Arc<JacKey>,
}

/// The condensed Jacobian of the structured solver, never formed:
/// J = [[diag(d) − R̄ diag(c), U], [V, G]] over (element temperatures | the three gas unknowns),
/// R̄ the radiosity operators of both enclosures (applied through their [`crate::Circulant`]),
/// c = 4σT³ at the linearisation point, U and G the finite-difference gas columns, V the
/// analytic gas rows. Solved by GMRES, preconditioned by the bordered diagonal
/// P = [[diag(d − diag(R̄) c), U], [V, G]] (exact by a 3×3 Schur complement).
pub(crate) struct KrylovJac {
    /// Local part of the element diagonal (capacity, convection, exterior losses, the condensed
    /// array chains).
    d: Vec<f64>,
    /// 4σT³ of every element.
    c: Vec<f64>,
    /// Gas columns of every row (ny × 3) and gas rows at the element columns (3 × nb).
    u: Vec<[f64; 3]>,
    v: [Vec<f64>; 3],
    /// P⁻¹'s pieces: P_EE⁻¹ U (nb × 3) and the inverse of the Schur complement.
    dinv_u: Vec<[f64; 3]>,
    /// The element block of P, P_EE = D − X M Xᵀ diag(c), D = diag(d_axi): the diagonal without
    /// the axisymmetric self terms, and the axisymmetric (mode-0) radiative coupling of both
    /// enclosures, M = blockdiag(R̃(0)/N), X the class indicator. Inverted by Woodbury:
    /// P_EE⁻¹ = D⁻¹ + D⁻¹ X M K⁻¹ Xᵀ diag(c) D⁻¹, K = I − Xᵀ diag(c) D⁻¹ X M (classes × classes).
    /// Kept: D⁻¹ (the preconditioner multiplies: it runs at every Newton iteration).
    d_axi_inv: Vec<f64>,
    /// X: the global class of every element row in the gas and the ballonet enclosure
    /// (the class count: not a member, a zero of the class-space vectors; membrane elements are
    /// members of both).
    class_of_row: Vec<[u32; 2]>,
    /// The rows of each class in row order, interleaved: entry `j · classes + p` is the j-th row
    /// of class p (`nb`, a zero, where a class has fewer rows). The class sums Xᵀ diag(c) z walk
    /// it so that consecutive adds go to different classes (one class's adds in row order, as a
    /// walk down the rows adds them: the same bits) instead of a chain through one sum.
    class_rows: Vec<u32>,
    /// M K⁻¹, row-major (classes × classes): the Woodbury correction's class-space operator in one
    /// matrix (one product per preconditioner application instead of two).
    mk: Vec<f64>,
    schur_inv: [[f64; 3]; 3],
    /// Weight of the ballonet mass in the GMRES norm (K per kg: temperature tolerance / mass tolerance).
    mass_weight: f64,
    /// Linearised for the equilibrium search (GMRES) rather than a time step (P alone, unless
    /// `krylov_transient`).
    steady: bool,
}

/// Solver workspace (not part of the state).
#[derive(Default)]
pub struct Workspace {
    pub(crate) jac: Option<Jac>,
    pub factorizations: usize,
    pub newton_iterations: usize,
    pub steps: usize,
    pub residuals: usize,
    /// GMRES iterations of the structured solver (each one product with the radiosity operators).
    pub krylov_iterations: usize,
    /// The last equilibrium lies on the regime boundary: empty with p < p_crit, while holding
    /// air would need a negative air mass.
    pub equilibrium_on_boundary: bool,
    /// Wall time in the residual, the Newton solves and the Jacobian assembly + LU, s.
    pub t_residual: f64,
    pub t_update: f64,
    pub t_jacobian: f64,
    /// The Newton loop stops with `ThermalError::WorkExhausted` once `Model::work_done` reaches
    /// this (estimated CPU seconds; set by the equilibrium search and `advance`, see `work.rs`).
    pub work_limit: Option<f64>,
}

impl Model {
    /// The Jacobian at `x` (the gas columns by finite differences of the local residual taken
    /// about the previous state x itself, so the Jacobian depends on its `JacKey` alone).
    pub(crate) fn jacobian(&self, ld: &Loads, x: &[f64], dt: f64, empty: bool) -> Jac {
        if self.encl.iter().any(|e| e.circ.is_some()) {
            return self.jacobian_structured(ld, x, dt, empty);
        }
        let s0 = &State::new(x.to_vec(), empty);
        let m = &self.cfg.materials;
        let (ne, nm, na, l) = (self.ne, self.nm, self.na, self.layout);
        let (ig, ib, im) = (l.t_gas(), l.t_ballonet(), l.m_ballonet());
        let ny = l.coupled();
        let mut j = Mat::<f64>::zeros(ny, ny);
        let (tg, tb, mb) = (x[ig], x[ib], x[im]);
        let (p, _) = self.gas_pv(tg, tb, mb, empty);
        let kg = free_convection_k(k_helium(tg), p / (R_HE * tg), mu_helium(tg), tg);
        let kb = if empty { 0.0 } else { free_convection_k(k_air(tb), p / (R_AIR * tb), mu_air(tb), tb) };
        // envelope (i < ne) and membrane rows: capacity, convection to the gases, exterior losses
        for i in 0..ne + nm {
            let t = x[i];
            let a = self.area[i];
            let mut d = self.cap[i] / dt;
            let sides: &[(f64, usize)] = if i >= ne {
                &[(kg, ig), (kb, ib)]
            } else if self.geom.envelope[i].above {
                &[(kg, ig)]
            } else {
                &[(kb, ib)]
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
        self.local_residual(ld, x, s0, dt, empty, &mut f0);
        let mut xp = x.to_vec();
        for c in [ig, ib, im] {
            let h = self.cfg.solver.fd_relative_step * x[c].abs().max(1.0);
            xp[c] = x[c] + h;
            self.local_residual(ld, &xp, s0, dt, empty, &mut f1);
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
            let [gl, pv, su] = l.array_chain(a);
            let ar = self.area[gl];
            let (g1, g2, g3) = (self.g_gp[a], self.g_ps[a], self.g_se[a]);
            let z = [
                [self.cap[gl] / dt + 4.0 * m.eps_glass * SIGMA * ar * x[gl].powi(3) + ar * ld.h_ext + g1, -g1, 0.0],
                [-g1, self.cap[pv] / dt + g1 + g2 - ld.q_tr[a] * m.eta0 * m.eta_ct, -g2],
                [0.0, -g2, self.cap[su] / dt + g2 + g3],
            ];
            for (k, &row) in l.array_chain(a).iter().enumerate() {
                w[row] = 1.0 / z[k][k].abs().max(1e-300);
            }
            let inv = inv3(z);
            let e = l.envelope(self.array[a]);
            j[(e, e)] -= g3 * g3 * inv[2][2];
            zinv.push(inv);
        }
        let PackedLu { lu, tail_rows, tail_cols, u_diag_inv, perm } = packed_lu(&j);
        Jac {
            lu,
            tail_rows,
            tail_cols,
            u_diag_inv,
            perm,
            ny,
            zinv,
            w,
            krylov: None,
            key: Arc::new(JacKey { x: x.to_vec(), inputs: ld.inp, dt, empty, steady: ld.steady }),
        }
    }

    /// The structured solver's Jacobian at `x`: the same terms as [`Model::jacobian`]'s dense
    /// one (the same analytic element rows, finite-difference gas columns and condensed array
    /// chains), with the radiosity part left as the operator.
    fn jacobian_structured(&self, ld: &Loads, x: &[f64], dt: f64, empty: bool) -> Jac {
        let s0 = &State::new(x.to_vec(), empty);
        let m = &self.cfg.materials;
        let (ne, nm, na, l) = (self.ne, self.nm, self.na, self.layout);
        let (ig, ib, im) = (l.t_gas(), l.t_ballonet(), l.m_ballonet());
        let ny = l.coupled();
        let nb = ne + nm;
        let (tg, tb, mb) = (x[ig], x[ib], x[im]);
        let (p, _) = self.gas_pv(tg, tb, mb, empty);
        let kg = free_convection_k(k_helium(tg), p / (R_HE * tg), mu_helium(tg), tg);
        let kb = if empty { 0.0 } else { free_convection_k(k_air(tb), p / (R_AIR * tb), mu_air(tb), tb) };
        let mut d = vec![0.0; nb];
        let mut v = [vec![0.0; nb], vec![0.0; nb], vec![0.0; nb]];
        for i in 0..nb {
            let t = x[i];
            let a = self.area[i];
            let mut di = self.cap[i] / dt;
            let sides: &[(f64, usize)] = if i >= ne {
                &[(kg, ig), (kb, ib)]
            } else if self.geom.envelope[i].above {
                &[(kg, ig)]
            } else {
                &[(kb, ib)]
            };
            for &(k, col) in sides {
                let dc = a * k * conv_f(t - x[col]).1;
                di += dc;
                v[col - nb][i] -= dc;
            }
            if i < ne {
                let ai = self.arr_of_env[i];
                if ai == usize::MAX {
                    di += 4.0 * m.eps_env_ext * SIGMA * a * t.powi(3) + a * ld.h_ext;
                } else {
                    di += self.g_se[ai];
                }
            }
            d[i] = di;
        }
        let c: Vec<f64> = (0..nb).map(|i| 4.0 * SIGMA * x[i].powi(3)).collect();
        let mut d_prec = d.clone();
        for e in &self.encl {
            for (a, &k) in e.nodes.iter().enumerate() {
                d_prec[k] -= e.self_term(a) * c[k];
            }
        }
        let n = self.n();
        let mut f0 = vec![0.0; n];
        let mut f1 = vec![0.0; n];
        self.local_residual(ld, x, s0, dt, empty, &mut f0);
        let mut xp = x.to_vec();
        let mut u = vec![[0.0; 3]; ny];
        for (g, col) in [ig, ib, im].into_iter().enumerate() {
            let h = self.cfg.solver.fd_relative_step * x[col].abs().max(1.0);
            xp[col] = x[col] + h;
            self.local_residual(ld, &xp, s0, dt, empty, &mut f1);
            xp[col] = x[col];
            for r in 0..ny {
                u[r][g] = (f1[r] - f0[r]) / h;
            }
        }
        let mut w = vec![0.0; n];
        for i in 0..nb {
            w[i] = 1.0 / d_prec[i].abs().max(1e-300);
        }
        for g in 0..3 {
            w[nb + g] = 1.0 / u[nb + g][g].abs().max(1e-300);
        }
        let mut zinv = Vec::with_capacity(na);
        for a in 0..na {
            let [gl, pv, su] = l.array_chain(a);
            let ar = self.area[gl];
            let (g1, g2, g3) = (self.g_gp[a], self.g_ps[a], self.g_se[a]);
            let z = [
                [self.cap[gl] / dt + 4.0 * m.eps_glass * SIGMA * ar * x[gl].powi(3) + ar * ld.h_ext + g1, -g1, 0.0],
                [-g1, self.cap[pv] / dt + g1 + g2 - ld.q_tr[a] * m.eta0 * m.eta_ct, -g2],
                [0.0, -g2, self.cap[su] / dt + g2 + g3],
            ];
            for (k, &row) in l.array_chain(a).iter().enumerate() {
                w[row] = 1.0 / z[k][k].abs().max(1e-300);
            }
            let inv = inv3(z);
            let e = l.envelope(self.array[a]);
            d[e] -= g3 * g3 * inv[2][2];
            d_prec[e] -= g3 * g3 * inv[2][2];
            zinv.push(inv);
        }
        // the axisymmetric coupling: d_axi, M, K
        let mut d_axi = d.clone();
        let mut class_of = [vec![], vec![]];
        let mut class_off = [0; 2];
        let mut nct = 0;
        for (q, e) in self.encl.iter().enumerate() {
            let circ = e.circ.as_ref();
            class_off[q] = nct;
            class_of[q] = circ.map_or_else(Vec::new, |c| c.class_of());
            if let Some(circ) = circ {
                let m0 = circ.mode0();
                let cc = circ.n_classes;
                for (a, &k) in e.nodes.iter().enumerate() {
                    let cl = class_of[q][a];
                    d_axi[k] -= (e.self_term(a) - m0[cl * cc + cl]) * c[k];
                }
                nct += cc;
            }
        }
        let mut m0 = vec![0.0; nct * nct];
        for (q, e) in self.encl.iter().enumerate() {
            if let Some(circ) = &e.circ {
                let (cc, off) = (circ.n_classes, class_off[q]);
                let b = circ.mode0();
                for i in 0..cc {
                    m0[(off + i) * nct + off..(off + i) * nct + off + cc].copy_from_slice(&b[i * cc..(i + 1) * cc]);
                }
            }
        }
        // W = Xᵀ diag(c) D⁻¹ X: W_pq = Σ c_i / d_i over the elements in class p and class q
        let mut gcls: Vec<[usize; 2]> = vec![[usize::MAX; 2]; nb];
        for (q, e) in self.encl.iter().enumerate() {
            for (a, &k) in e.nodes.iter().enumerate() {
                if !class_of[q].is_empty() {
                    gcls[k][q] = class_off[q] + class_of[q][a];
                }
            }
        }
        let mut wmat = vec![0.0; nct * nct];
        for i in 0..nb {
            let r = c[i] / d_axi[i];
            for p in gcls[i].iter().filter(|&&p| p != usize::MAX) {
                for q in gcls[i].iter().filter(|&&q| q != usize::MAX) {
                    wmat[p * nct + q] += r;
                }
            }
        }
        let kmat = faer::Mat::<f64>::from_fn(nct, nct, |p, q| {
            let wm: f64 = (0..nct).map(|r| wmat[p * nct + r] * m0[r * nct + q]).sum();
            (if p == q { 1.0 } else { 0.0 }) - wm
        });
        let kinv_m =
            if nct > 0 { faer::linalg::solvers::DenseSolveCore::inverse(&kmat.partial_piv_lu()) } else { kmat };
        let kinv: Vec<f64> = (0..nct * nct).map(|i| kinv_m[(i / nct, i % nct)]).collect();
        // M K⁻¹ row by row, each entry summed over r in order from −0.0 (as `Iterator::sum`), the
        // inner loop over a row of K⁻¹ (contiguous: it vectorises; a walk down K⁻¹'s columns cost
        // ~1.3 ms per Jacobian at 4800 elements, this walk a fraction of one)
        let mut mk = vec![-0.0f64; nct * nct];
        for p in 0..nct {
            let row = &mut mk[p * nct..(p + 1) * nct];
            for r in 0..nct {
                let a = m0[p * nct + r];
                for (o, k) in row.iter_mut().zip(&kinv[r * nct..(r + 1) * nct]) {
                    *o += a * k;
                }
            }
        }
        let mut krylov = KrylovJac {
            d,
            c,
            u: vec![],
            v: [vec![], vec![], vec![]],
            dinv_u: vec![],
            schur_inv: [[0.0; 3]; 3],
            mass_weight: 0.0,
            steady: ld.steady,
            d_axi_inv: d_axi.iter().map(|d| 1.0 / d).collect(),
            class_rows: interleaved_class_rows(&gcls, nct),
            class_of_row: gcls.iter().map(|r| r.map(|c| c.min(nct) as u32)).collect(),
            mk,
        };
        let mut dinv_u = vec![[0.0; 3]; nb];
        let mut col = vec![0.0; nb];
        let mut out = vec![0.0; nb];
        for g in 0..3 {
            for i in 0..nb {
                col[i] = u[i][g];
            }
            self.precondition_elements(&krylov, &col, &mut out);
            for i in 0..nb {
                dinv_u[i][g] = out[i];
            }
        }
        let mut s = [[0.0; 3]; 3];
        for (g, sg) in s.iter_mut().enumerate() {
            for (h, sgh) in sg.iter_mut().enumerate() {
                let vdu: f64 = (0..nb).map(|i| v[g][i] * dinv_u[i][h]).sum();
                *sgh = u[nb + g][h] - vdu;
            }
        }
        let o = &self.cfg.solver;
        let mtol = o.mass_tolerance + o.mass_tolerance_relative * x[im].abs();
        let mass_weight = o.temperature_tolerance / mtol;
        krylov.u = u;
        krylov.v = v;
        krylov.dinv_u = dinv_u;
        krylov.schur_inv = inv3(s);
        krylov.mass_weight = mass_weight;
        Jac {
            lu: vec![],
            tail_rows: vec![],
            tail_cols: vec![],
            u_diag_inv: vec![],
            perm: vec![],
            ny,
            zinv,
            w,
            krylov: Some(Box::new(krylov)),
            key: Arc::new(JacKey { x: x.to_vec(), inputs: ld.inp, dt, empty, steady: ld.steady }),
        }
    }

    /// y = J v for the structured Jacobian (condensed: element temperatures then the gas unknowns).
    fn krylov_apply(&self, k: &KrylovJac, v: &[f64], y: &mut [f64]) {
        let nb = k.d.len();
        let vg = [v[nb], v[nb + 1], v[nb + 2]];
        for i in 0..nb {
            y[i] = k.d[i] * v[i] + k.u[i][0] * vg[0] + k.u[i][1] * vg[1] + k.u[i][2] * vg[2];
        }
        for g in 0..3 {
            let s: f64 = k.v[g].iter().zip(&v[..nb]).map(|(a, b)| a * b).sum();
            y[nb + g] = s + k.u[nb + g][0] * vg[0] + k.u[nb + g][1] * vg[1] + k.u[nb + g][2] * vg[2];
        }
        for e in &self.encl {
            let cv: Vec<f64> = e.nodes.iter().map(|&i| k.c[i] * v[i]).collect();
            let mut q = vec![0.0; e.n()];
            e.apply_operator(&cv, &mut q);
            for (&i, q) in e.nodes.iter().zip(&q) {
                y[i] -= q;
            }
        }
    }

    /// z = P_EE⁻¹ r on the element temperatures (Woodbury, see [`KrylovJac::d_axi_inv`]).
    fn precondition_elements(&self, k: &KrylovJac, r: &[f64], z: &mut [f64]) {
        let nb = k.d.len();
        let nct = (k.mk.len() as f64).sqrt().round() as usize;
        for ((z, r), di) in z[..nb].iter_mut().zip(&r[..nb]).zip(&k.d_axi_inv) {
            *z = r * di;
        }
        if nct == 0 {
            return;
        }
        crate::scratch::with_buffer(nb + 2 + 2 * nct, |buf| {
            let (cz, buf) = buf.split_at_mut(nb + 1);
            let (s, w) = buf.split_at_mut(nct);
            // w[nct]: the zero that rows outside an enclosure read
            w[nct] = 0.0;
            for ((o, c), z) in cz.iter_mut().zip(&k.c).zip(&z[..nb]) {
                *o = c * z;
            }
            cz[nb] = 0.0;
            s.fill(0.0);
            for rows in k.class_rows.chunks_exact(nct) {
                for (s, &i) in s.iter_mut().zip(rows) {
                    *s += cz[i as usize];
                }
            }
            for (p, w) in w[..nct].iter_mut().enumerate() {
                *w = lane_dot(&k.mk[p * nct..(p + 1) * nct], s);
            }
            // (a row outside an enclosure adds w[nct] d = +0: unchanged)
            for ((z, &[c0, c1]), d) in z[..nb].iter_mut().zip(&k.class_of_row).zip(&k.d_axi_inv) {
                *z = (*z + w[c0 as usize] * d) + w[c1 as usize] * d;
            }
        })
    }

    /// z = P⁻¹ r, the bordered preconditioner (exact: P_EE⁻¹, then the 3×3 Schur complement).
    fn krylov_precondition(&self, k: &KrylovJac, r: &[f64], z: &mut [f64]) {
        let nb = k.d.len();
        let mut rg = [r[nb], r[nb + 1], r[nb + 2]];
        self.precondition_elements(k, &r[..nb], &mut z[..nb]);
        for i in 0..nb {
            let t = z[i];
            for (g, rgg) in rg.iter_mut().enumerate() {
                *rgg -= k.v[g][i] * t;
            }
        }
        let zg: [f64; 3] =
            std::array::from_fn(|g| k.schur_inv[g][0] * rg[0] + k.schur_inv[g][1] * rg[1] + k.schur_inv[g][2] * rg[2]);
        for i in 0..nb {
            z[i] -= k.dinv_u[i][0] * zg[0] + k.dinv_u[i][1] * zg[1] + k.dinv_u[i][2] * zg[2];
        }
        z[nb..nb + 3].copy_from_slice(&zg);
    }

    /// Solves J x = b (structured Jacobian) by restarted GMRES, left-preconditioned by P: minimises
    /// ‖S P⁻¹ (b − J x)‖₂ (S: 1 per temperature, the mass weight for the ballonet mass, so the
    /// norm is in kelvin) until it falls by `krylov_tolerance`. Deterministic: the same bits
    /// for the same Jacobian and right-hand side. Returns the iterations taken.
    fn krylov_solve(&self, k: &KrylovJac, b: &[f64], x: &mut [f64]) -> usize {
        let o = &self.cfg.solver;
        let ny = b.len();
        let nb = k.d.len();
        if o.krylov_max_iterations == 0 || !(k.steady || o.krylov_transient) {
            // the preconditioner alone (a modified Newton with the approximate Jacobian P)
            self.krylov_precondition(k, b, x);
            return 0;
        }
        let sw = |i: usize| if i == nb + 2 { k.mass_weight } else { 1.0 };
        let norm = |v: &[f64]| v.iter().map(|a| a * a).sum::<f64>().sqrt();
        let restart = o.krylov_restart.max(1);
        let mut tmp = vec![0.0; ny];
        let mut jv = vec![0.0; ny];
        // r = S P⁻¹ (b − J x), x = S⁻¹ u
        let mut u = vec![0.0; ny];
        let mut r = vec![0.0; ny];
        self.krylov_precondition(k, b, &mut r);
        for (i, ri) in r.iter_mut().enumerate() {
            *ri *= sw(i);
        }
        let beta0 = norm(&r);
        let target = o.krylov_tolerance * beta0;
        let mut its = 0;
        let mut beta = beta0;
        let mut basis: Vec<Vec<f64>> = Vec::with_capacity(restart + 1);
        while beta > target && beta.is_finite() && its < o.krylov_max_iterations {
            basis.clear();
            basis.push(r.iter().map(|a| a / beta).collect());
            let mut h = vec![vec![0.0; restart]; restart + 1];
            let (mut cs, mut sn) = (vec![0.0; restart], vec![0.0; restart]);
            let mut gv = vec![0.0; restart + 1];
            gv[0] = beta;
            let mut j = 0;
            while j < restart && its < o.krylov_max_iterations {
                // w = S P⁻¹ J S⁻¹ v_j
                for (i, t) in tmp.iter_mut().enumerate() {
                    *t = basis[j][i] / sw(i);
                }
                self.krylov_apply(k, &tmp, &mut jv);
                let mut w = vec![0.0; ny];
                self.krylov_precondition(k, &jv, &mut w);
                for (i, wi) in w.iter_mut().enumerate() {
                    *wi *= sw(i);
                }
                for (i, bi) in basis.iter().enumerate() {
                    let hij: f64 = w.iter().zip(bi).map(|(a, b)| a * b).sum();
                    h[i][j] = hij;
                    for (wk, bk) in w.iter_mut().zip(bi) {
                        *wk -= hij * bk;
                    }
                }
                let hn = norm(&w);
                h[j + 1][j] = hn;
                for i in 0..j {
                    let t = cs[i] * h[i][j] + sn[i] * h[i + 1][j];
                    h[i + 1][j] = -sn[i] * h[i][j] + cs[i] * h[i + 1][j];
                    h[i][j] = t;
                }
                let den = h[j][j].hypot(h[j + 1][j]);
                (cs[j], sn[j]) = if den > 0.0 { (h[j][j] / den, h[j + 1][j] / den) } else { (1.0, 0.0) };
                h[j][j] = den;
                h[j + 1][j] = 0.0;
                gv[j + 1] = -sn[j] * gv[j];
                gv[j] *= cs[j];
                its += 1;
                j += 1;
                if gv[j].abs() <= target || hn == 0.0 || !hn.is_finite() {
                    break;
                }
                basis.push(w.iter().map(|a| a / hn).collect());
            }
            // u += V y, H y = g (upper triangular j×j)
            let mut y = vec![0.0; j];
            for i in (0..j).rev() {
                let s: f64 = (i + 1..j).map(|l| h[i][l] * y[l]).sum();
                y[i] = (gv[i] - s) / h[i][i];
            }
            for (yi, bi) in y.iter().zip(&basis) {
                for (uk, bk) in u.iter_mut().zip(bi) {
                    *uk += yi * bk;
                }
            }
            if gv[j].abs() <= target || its >= o.krylov_max_iterations {
                break;
            }
            // true residual of the restart
            for (i, t) in tmp.iter_mut().enumerate() {
                *t = u[i] / sw(i);
            }
            self.krylov_apply(k, &tmp, &mut jv);
            for i in 0..ny {
                jv[i] = b[i] - jv[i];
            }
            self.krylov_precondition(k, &jv, &mut r);
            for (i, ri) in r.iter_mut().enumerate() {
                *ri *= sw(i);
            }
            beta = norm(&r);
        }
        for i in 0..ny {
            x[i] = u[i] / sw(i);
        }
        its
    }

    /// The Newton correction dx = −J⁻¹ f: the array chains eliminated per element (3×3), the
    /// coupled block by the stored inverse, then the chains back-substituted.
    /// Returns the GMRES iterations taken (0 with the dense factors).
    pub(crate) fn newton_update(&self, jac: &Jac, f: &[f64], dx: &mut [f64]) -> usize {
        let (na, l) = (self.na, self.layout);
        let ny = l.coupled();
        crate::scratch::with_buffer(ny + 3 * na, |buf| self.newton_update_in(jac, f, dx, buf))
    }

    /// [`Model::newton_update`] with `buf` (ny + 3 na values) as the right-hand side and the
    /// chains' local solutions.
    fn newton_update_in(&self, jac: &Jac, f: &[f64], dx: &mut [f64], buf: &mut [f64]) -> usize {
        let (na, l) = (self.na, self.layout);
        let ny = l.coupled();
        let (rhs, w) = buf.split_at_mut(ny);
        let (w, _) = pulp::as_arrays_mut::<3, f64>(w);
        for i in 0..ny {
            rhs[i] = -f[i];
        }
        for a in 0..na {
            let [gl, pv, su] = l.array_chain(a);
            let fz = [f[gl], f[pv], f[su]];
            let inv = &jac.zinv[a];
            for r in 0..3 {
                w[a][r] = inv[r][0] * fz[0] + inv[r][1] * fz[1] + inv[r][2] * fz[2];
            }
            rhs[l.envelope(self.array[a])] -= self.g_se[a] * w[a][2];
        }
        debug_assert_eq!(jac.ny, ny);
        let its = match &jac.krylov {
            Some(k) => self.krylov_solve(k, rhs, &mut dx[..ny]),
            None => {
                lu_solve(jac, rhs, &mut dx[..ny]);
                0
            }
        };
        for a in 0..na {
            let de = dx[l.envelope(self.array[a])];
            let inv = &jac.zinv[a];
            for (r, &row) in l.array_chain(a).iter().enumerate() {
                dx[row] = -w[a][r] + self.g_se[a] * de * inv[r][2];
            }
        }
        its
    }

    /// Merit of a residual for the line search: ‖W f‖₂ with W = 1/|diag J| (a temperature- or
    /// mass-equivalent size of each row; the Newton direction −J⁻¹f descends ‖W f‖ for any W).
    pub(crate) fn merit(jac: &Jac, f: &[f64]) -> f64 {
        // four partial sums: a dependent add chain would cost more than the products
        let mut s = [0.0f64; 4];
        let (fc, wc) = (f.chunks_exact(4), jac.w.chunks_exact(4));
        let (fr, wr) = (fc.remainder(), wc.remainder());
        for (a, w) in fc.zip(wc) {
            for l in 0..4 {
                s[l] += (a[l] * w[l]) * (a[l] * w[l]);
            }
        }
        let tail: f64 = fr.iter().zip(wr).map(|(a, w)| (a * w) * (a * w)).sum();
        ((s[0] + s[2]) + (s[1] + s[3]) + tail).sqrt()
    }
}

/// [`KrylovJac::class_rows`] of the rows' classes `of` (`usize::MAX`: none) over `nct` classes.
fn interleaved_class_rows(of: &[[usize; 2]], nct: usize) -> Vec<u32> {
    let mut rows: Vec<Vec<u32>> = vec![vec![]; nct];
    for (i, cls) in of.iter().enumerate() {
        for &cl in cls.iter().filter(|&&cl| cl != usize::MAX) {
            rows[cl].push(i as u32);
        }
    }
    let most = rows.iter().map(Vec::len).max().unwrap_or(0);
    let mut out = vec![of.len() as u32; most * nct];
    for (p, r) in rows.iter().enumerate() {
        for (j, &i) in r.iter().enumerate() {
            out[j * nct + p] = i;
        }
    }
    out
}

/// Rows and columns at the end of the coupled block (the gas temperatures and the ballonet
/// mass) whose factors are kept in f32 rather than bfloat16.
const GAS_TAIL: usize = 3;

/// The parts of [`Jac`] that hold the factors.
struct PackedLu {
    lu: Vec<u16>,
    tail_rows: Vec<f32>,
    tail_cols: Vec<f32>,
    u_diag_inv: Vec<f64>,
    perm: Vec<usize>,
}

/// Factors `j` (P j = L U, partial pivoting) and packs the factors as [`Jac`] keeps them. The
/// factorisation runs in f32 (faer, in place, single thread): its rounding (~1e-6 relative) is
/// far below the bfloat16 of the stored bulk, and it halves the factorisation time. The packing
/// reads the column-major factors in tiles so that both sides stay in cache.
fn packed_lu(j: &Mat<f64>) -> PackedLu {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::lu::partial_pivoting::factor::{lu_in_place, lu_in_place_scratch};
    let ny = j.nrows();
    let g = GAS_TAIL.min(ny);
    let nb = ny - g;
    let mut a = Mat::<f32>::from_fn(ny, ny, |r, c| j[(r, c)] as f32);
    let mut perm = vec![0usize; ny];
    let mut perm_inv = vec![0usize; ny];
    let par = faer::Par::Seq;
    let mut buf = MemBuffer::new(lu_in_place_scratch::<usize, f32>(ny, ny, par, Default::default()));
    lu_in_place(a.as_mut(), &mut perm, &mut perm_inv, par, MemStack::new(&mut buf), Default::default());
    // row r, column c of the factors: L below the diagonal (unit diagonal implied), U on and above
    let mut packed = vec![0u16; nb * ny];
    let mut tail_rows = vec![0.0f32; g * ny];
    let mut tail_cols = vec![0.0f32; nb * g];
    let mut u_diag_inv = vec![0.0; ny];
    const TILE: usize = 64;
    for r0 in (0..ny).step_by(TILE) {
        for c0 in (0..ny).step_by(TILE) {
            for c in c0..(c0 + TILE).min(ny) {
                let col = a.col(c);
                for r in r0..(r0 + TILE).min(ny) {
                    let v = col[r];
                    if r >= nb {
                        tail_rows[(r - nb) * ny + c] = v;
                    } else if c >= nb {
                        tail_cols[r * g + c - nb] = v;
                    } else {
                        packed[r * ny + c] = to_bf16(v);
                    }
                }
            }
        }
    }
    for r in 0..ny {
        u_diag_inv[r] = 1.0 / a[(r, r)] as f64;
    }
    PackedLu { lu: packed, tail_rows, tail_cols, u_diag_inv, perm }
}

/// x = J⁻¹ b from the packed factors: y = L⁻¹ P b, x = U⁻¹ y. Run with the widest SIMD
/// instruction set the CPU has (AVX2 where present); the arithmetic and its order are fixed by
/// [`dot_f32`], so every instruction set gives the same bits.
fn lu_solve(jac: &Jac, b: &[f64], x: &mut [f64]) {
    let mut xs = vec![0.0f32; jac.ny];
    #[cfg(target_arch = "x86_64")]
    if let Some(simd) = pulp::x86::V3::try_new() {
        return pulp::Simd::vectorize(simd, LuSolve { simd: Some(simd), jac, b, x, xs: &mut xs });
    }
    pulp::Arch::new().dispatch(LuSolve {
        #[cfg(target_arch = "x86_64")]
        simd: None,
        jac,
        b,
        x,
        xs: &mut xs,
    })
}

/// [`lu_solve`] as a `pulp` kernel: `with_simd` is inlined into a function compiled for the
/// instruction set chosen at run time (with AVX2: the explicit 8-wide kernel [`dot_f32_v3`]).
struct LuSolve<'a> {
    #[cfg(target_arch = "x86_64")]
    simd: Option<pulp::x86::V3>,
    jac: &'a Jac,
    b: &'a [f64],
    x: &'a mut [f64],
    /// The solution so far rounded to f32, the operand of the f32 dot products.
    xs: &'a mut [f32],
}

impl pulp::WithSimd for LuSolve<'_> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) {
        #[cfg(target_arch = "x86_64")]
        let LuSolve { simd, jac, b, x, xs } = self;
        #[cfg(not(target_arch = "x86_64"))]
        let LuSolve { jac, b, x, xs } = self;
        let dot = |a: &[u16], v: &[f32]| -> f64 {
            #[cfg(target_arch = "x86_64")]
            if let Some(simd) = simd {
                return dot_f32_v3(simd, a, v);
            }
            dot_f32(a, v)
        };
        let ny = jac.ny;
        let g = GAS_TAIL.min(ny);
        let nb = ny - g;
        let dot64 = |a: &[f32], v: &[f64]| a.iter().zip(v).fold(0.0, |s, (a, v)| s + *a as f64 * v);
        for i in 0..ny {
            x[i] = b[jac.perm[i]]
                - if i < nb {
                    dot(&jac.lu[i * ny..i * ny + i], &xs[..i])
                } else {
                    dot64(&jac.tail_rows[(i - nb) * ny..(i - nb) * ny + i], &x[..i])
                };
            xs[i] = x[i] as f32;
        }
        for i in (0..ny).rev() {
            let s = if i < nb {
                dot(&jac.lu[i * ny + i + 1..i * ny + nb], &xs[i + 1..nb])
                    + dot64(&jac.tail_cols[i * g..(i + 1) * g], &x[nb..])
            } else {
                dot64(&jac.tail_rows[(i - nb) * ny + i + 1..(i - nb + 1) * ny], &x[i + 1..])
            };
            x[i] = (x[i] - s) * jac.u_diag_inv[i];
            xs[i] = x[i] as f32;
        }
    }
}

/// [`dot_f32`] with AVX2: the 16 partial sums as two 8-wide vectors, added in the same tree
/// (the same bits as the scalar code).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn dot_f32_v3(simd: pulp::x86::V3, a: &[u16], b: &[f32]) -> f64 {
    use pulp::{cast, f32x8, u16x8};
    let (ac, ar) = pulp::as_arrays::<LANES, u16>(a);
    let (bc, br) = pulp::as_arrays::<LANES, f32>(&b[..a.len()]);
    let z = simd.splat_f32x8(0.0);
    let mut acc = [z; 2];
    for (x, y) in ac.iter().zip(bc) {
        for j in 0..2 {
            let xh: u16x8 = cast(<[u16; 8]>::try_from(&x[8 * j..8 * j + 8]).unwrap());
            let xv: f32x8 = cast(simd.shl_const_u32x8::<16>(simd.convert_u16x8_to_u32x8(xh)));
            let yv: f32x8 = cast(<[f32; 8]>::try_from(&y[8 * j..8 * j + 8]).unwrap());
            acc[j] = simd.add_f32x8(acc[j], simd.mul_f32x8(xv, yv));
        }
    }
    let s: [f32; 8] = cast(simd.add_f32x8(acc[0], acc[1]));
    let mut t = lane_sum_f32_8(s);
    for (x, y) in ar.iter().zip(br) {
        t += from_bf16(*x) * y;
    }
    t as f64
}

/// bfloat16 of a value: its f32 rounded to the upper 16 bits (nearest, ties to even; the
/// factors are finite).
fn to_bf16(v: f32) -> u16 {
    let b = v.to_bits();
    ((b + 0x7fff + ((b >> 16) & 1)) >> 16) as u16
}

#[inline(always)]
fn from_bf16(h: u16) -> f32 {
    f32::from_bits((h as u32) << 16)
}

/// The last three levels of the pairwise tree of 16 f32 partial sums.
#[inline(always)]
fn lane_sum_f32_8(mut s: [f32; 8]) -> f32 {
    let mut w = 8;
    while w > 1 {
        w /= 2;
        for l in 0..w {
            s[l] += s[l + w];
        }
    }
    s[0]
}

/// Σ a_k b_k in f32 (the modified-Newton iteration converges to the f64 residual: the f32
/// factors and products only set its contraction rate), in [`LANES`] partial sums added in a
/// fixed tree (no fused multiply-add: the same bits on every instruction set).
#[inline(always)]
fn dot_f32(a: &[u16], b: &[f32]) -> f64 {
    let mut s = [0.0f32; LANES];
    let (ac, bc) = (a.chunks_exact(LANES), b.chunks_exact(LANES));
    let (ar, br) = (ac.remainder(), bc.remainder());
    for (x, y) in ac.zip(bc) {
        for l in 0..LANES {
            s[l] += from_bf16(x[l]) * y[l];
        }
    }
    let mut h = [0.0f32; 8];
    for l in 0..8 {
        h[l] = s[l] + s[l + 8];
    }
    let mut t = lane_sum_f32_8(h);
    for (x, y) in ar.iter().zip(br) {
        t += from_bf16(*x) * y;
    }
    t as f64
}

/// Σ a_i b_i in [`LANES`] fixed-order partial sums (a single chain of dependent adds is bound by
/// the add latency; the order, and so the bits, do not depend on the instruction set).
fn lane_dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0f64; LANES];
    let (ca, cb) = (a.chunks_exact(LANES), b.chunks_exact(LANES));
    let tail: f64 = ca.remainder().iter().zip(cb.remainder()).map(|(x, y)| x * y).sum();
    for (x, y) in ca.zip(cb) {
        for l in 0..LANES {
            acc[l] += x[l] * y[l];
        }
    }
    crate::lanes::lane_sum(acc) + tail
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

#[cfg(test)]
mod tests {
    use super::*;
    use faer::linalg::solvers::Solve;

    /// The AVX2 dot product gives the bits of the portable one (lengths around the lane count).
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn simd_dot_product_gives_the_portable_bits() {
        let Some(simd) = pulp::x86::V3::try_new() else { return };
        for len in [0usize, 1, 15, 16, 17, 47, 1000] {
            let a: Vec<u16> = (0..len).map(|i| to_bf16(((i * 37 % 101) as f32 - 50.0) * 1.37e-3)).collect();
            let b: Vec<f32> = (0..len + 3).map(|i| (i as f32 * 0.71).sin() * 300.0).collect();
            let v = pulp::Simd::vectorize(simd, || dot_f32_v3(simd, &a, &b[..len]));
            assert_eq!(v.to_bits(), dot_f32(&a, &b[..len]).to_bits(), "len {len}");
        }
    }

    /// The packed bfloat16 factors solve like faer's f64 LU to their precision, pivoting
    /// included, and as the modified-Newton iteration uses them (the f64 residual, the rounded
    /// factors) they refine to the f64 solution: contraction ≤ 0.05 per iteration on this
    /// pivoting matrix, 1e-13 after 12 iterations.
    #[test]
    fn rounded_factors_refine_to_the_f64_solution() {
        let n = 37;
        // diagonally weak, non-symmetric: pivoting is needed
        let a = Mat::<f64>::from_fn(n, n, |i, k| ((i * 7 + k * 13) % 17) as f64 - 8.0 + if i == k { 0.5 } else { 0.0 });
        let b: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let PackedLu { lu, tail_rows, tail_cols, u_diag_inv, perm } = packed_lu(&a);
        let key = Arc::new(JacKey { x: vec![], inputs: Default::default(), dt: 0.0, empty: false, steady: false });
        let jac = Jac { lu, tail_rows, tail_cols, u_diag_inv, perm, ny: n, zinv: vec![], w: vec![], krylov: None, key };
        let exact = a.partial_piv_lu().solve(Mat::<f64>::from_fn(n, 1, |i, _| b[i]));
        let scale = (0..n).map(|i| exact[(i, 0)].abs()).fold(0.0, f64::max);
        let err = |x: &[f64]| (0..n).map(|i| (x[i] - exact[(i, 0)]).abs()).fold(0.0, f64::max) / scale;
        let mut x = vec![0.0; n];
        lu_solve(&jac, &b, &mut x);
        let mut e = err(&x);
        println!("one solve: relative error {e:.2e}");
        assert!(e < 2e-2, "{e}");
        let mut dx = vec![0.0; n];
        for it in 0..12 {
            let r: Vec<f64> = (0..n).map(|i| b[i] - (0..n).map(|k| a[(i, k)] * x[k]).sum::<f64>()).collect();
            lu_solve(&jac, &r, &mut dx);
            for i in 0..n {
                x[i] += dx[i];
            }
            let e1 = err(&x);
            println!("refinement {it}: relative error {e1:.2e}");
            assert!(e1 < 0.05 * e || e1 < 1e-13, "{it}: {e1} after {e}");
            e = e1;
        }
        assert!(e < 1e-13, "{e}");
    }
}
