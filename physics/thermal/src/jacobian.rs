//! The Newton Jacobian of the implicit-Euler step and the solver workspace that caches it
//! (modified Newton: one Jacobian serves many iterations and steps).

use crate::network::{Loads, Model};
use crate::props::*;
use crate::state::{JacKey, State};
use faer::linalg::solvers::PartialPivLu;
use faer::Mat;

/// Stale Jacobian (modified Newton).
pub(crate) struct Jac {
    /// LU factors of the condensed Jacobian with partial pivoting, P J = L U (faer, f64, single
    /// thread), stored packed row-major in f32: row i holds L_i0 … L_i,i−1 (unit diagonal implied)
    /// then U_ii … U_i,ny−1. The Newton update is one forward and one back substitution, ny²
    /// f32 reads like a matrix–vector product (f64 accumulation; the modified-Newton iteration
    /// converges to the f64 residual, the f32 factors only set its contraction rate, ~1e-7).
    lu: Vec<f32>,
    /// 1/U_ii in f64.
    u_diag_inv: Vec<f64>,
    /// Row i of P b is b[perm[i]].
    perm: Vec<usize>,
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
    /// The Newton loop stops with `ThermalError::WorkExhausted` once `Model::work_done` reaches
    /// this (estimated CPU seconds; set by the equilibrium search and `advance`, see `work.rs`).
    pub work_limit: Option<f64>,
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
        let (lu, u_diag_inv, perm) = packed_lu(&j);
        Jac {
            lu,
            u_diag_inv,
            perm,
            ny,
            zinv,
            w,
            key: JacKey { x: x.to_vec(), inputs: ld.inp, dt, empty, steady: ld.steady },
        }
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
        lu_solve(jac, &rhs, &mut dx[..ny]);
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

/// Factors `j` (P j = L U, partial pivoting) and packs the factors as [`Jac`] keeps them.
fn packed_lu(j: &Mat<f64>) -> (Vec<f32>, Vec<f64>, Vec<usize>) {
    let ny = j.nrows();
    let lu: PartialPivLu<f64> = j.partial_piv_lu();
    let (l, u) = (lu.L(), lu.U());
    let mut packed = vec![0.0f32; ny * ny];
    let mut u_diag_inv = vec![0.0; ny];
    for r in 0..ny {
        for c in 0..r {
            packed[r * ny + c] = l[(r, c)] as f32;
        }
        for c in r..ny {
            packed[r * ny + c] = u[(r, c)] as f32;
        }
        u_diag_inv[r] = 1.0 / u[(r, r)];
    }
    let perm = lu.P().arrays().0.to_vec();
    (packed, u_diag_inv, perm)
}

/// x = J⁻¹ b from the packed factors: y = L⁻¹ P b, x = U⁻¹ y.
fn lu_solve(jac: &Jac, b: &[f64], x: &mut [f64]) {
    let ny = jac.ny;
    for i in 0..ny {
        let row = &jac.lu[i * ny..i * ny + i];
        x[i] = b[jac.perm[i]] - dot_f32(row, &x[..i]);
    }
    for i in (0..ny).rev() {
        let row = &jac.lu[i * ny + i + 1..(i + 1) * ny];
        x[i] = (x[i] - dot_f32(row, &x[i + 1..])) * jac.u_diag_inv[i];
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

#[cfg(test)]
mod tests {
    use super::*;
    use faer::linalg::solvers::Solve;

    /// The packed f32 factors solve like faer's f64 LU to f32 accuracy, pivoting included.
    #[test]
    fn packed_lu_solves_like_the_f64_factorisation() {
        let n = 37;
        // diagonally weak, non-symmetric: pivoting is needed
        let a = Mat::<f64>::from_fn(n, n, |i, k| ((i * 7 + k * 13) % 17) as f64 - 8.0 + if i == k { 0.5 } else { 0.0 });
        let b: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let (lu, u_diag_inv, perm) = packed_lu(&a);
        let key = JacKey { x: vec![], inputs: Default::default(), dt: 0.0, empty: false, steady: false };
        let jac = Jac { lu, u_diag_inv, perm, ny: n, zinv: vec![], w: vec![], key };
        let mut x = vec![0.0; n];
        lu_solve(&jac, &b, &mut x);
        let exact = a.partial_piv_lu().solve(Mat::<f64>::from_fn(n, 1, |i, _| b[i]));
        let scale = (0..n).map(|i| exact[(i, 0)].abs()).fold(0.0, f64::max);
        for i in 0..n {
            assert!((x[i] - exact[(i, 0)]).abs() < 1e-4 * scale, "{i}: {} vs {}", x[i], exact[(i, 0)]);
        }
        // residual of the f64 system
        let r = (0..n).map(|i| ((0..n).map(|k| a[(i, k)] * x[k]).sum::<f64>() - b[i]).abs()).fold(0.0, f64::max);
        assert!(r < 1e-4 * scale, "{r}");
    }
}
