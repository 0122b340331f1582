//! The Newton Jacobian of the implicit-Euler step and the solver workspace that caches it
//! (modified Newton: one Jacobian serves many iterations and steps).

use crate::network::{Loads, Model};
use crate::props::*;
use crate::state::{JacKey, State};
use faer::linalg::solvers::{DenseSolveCore, PartialPivLu};
use faer::Mat;

/// Stale Jacobian (modified Newton).
pub(crate) struct Jac {
    /// Inverse of the condensed Jacobian (ny × ny, row-major), stored in f32: the Newton update
    /// is one dense matrix-vector product (the modified-Newton iteration converges to the f64
    /// residual; the f32 inverse only sets the contraction rate, ~1e-7).
    inv: Vec<f32>,
    ny: usize,
    zinv: Vec<[[f64; 3]; 3]>,
    /// Row weights of the merit function, 1/|J_ii|.
    w: Vec<f64>,
    pub key: JacKey,
}

/// Solver workspace (not part of the state).
#[derive(Default)]
pub struct Workspace {
    pub(crate) jac: Option<Jac>,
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

impl Model {
    /// The Jacobian at `x` (the gas columns by finite differences of the local residual taken
    /// about the previous state x itself, so the Jacobian depends on its `JacKey` alone).
    pub(crate) fn jacobian(&self, ld: &Loads, x: &[f64], dt: f64, empty: bool) -> Jac {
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
        self.local_residual(ld, x, s0, dt, empty, &mut f0, None);
        let mut xp = x.to_vec();
        for c in [ig, ib, im] {
            let h = self.cfg.solver.fd_relative_step * x[c].abs().max(1.0);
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

    /// The Newton correction dx = −J⁻¹ f: the array chains eliminated per element (3×3), the
    /// coupled block by the stored inverse, then the chains back-substituted.
    pub(crate) fn newton_update(&self, jac: &Jac, f: &[f64], dx: &mut [f64]) {
        let (na, l) = (self.na, self.layout);
        let ny = l.coupled();
        let mut rhs = vec![0.0; ny];
        for i in 0..ny {
            rhs[i] = -f[i];
        }
        let mut w = vec![[0.0; 3]; na];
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
        for i in 0..ny {
            dx[i] = dot_f32(&jac.inv[i * ny..(i + 1) * ny], &rhs);
        }
        for a in 0..na {
            let de = dx[l.envelope(self.array[a])];
            let inv = &jac.zinv[a];
            for (r, &row) in l.array_chain(a).iter().enumerate() {
                dx[row] = -w[a][r] + self.g_se[a] * de * inv[r][2];
            }
        }
    }

    /// Merit of a residual for the line search: ‖W f‖₂ with W = 1/|diag J| (a temperature- or
    /// mass-equivalent size of each row; the Newton direction −J⁻¹f descends ‖W f‖ for any W).
    pub(crate) fn merit(jac: &Jac, f: &[f64]) -> f64 {
        f.iter().zip(&jac.w).map(|(a, w)| (a * w) * (a * w)).sum::<f64>().sqrt()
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
