//! Exact discretisation of a linear time-invariant system with inputs held over a step
//! (zero-order hold): for `dx/dt = A x + B u`, `x(t+h) = Φ x(t) + Γ u` with
//! `exp([[A, B], [0, 0]] h) = [[Φ, Γ], [0, I]]` (Van Loan 1978).

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// Φ and Γ for one step size, cached so that a fixed communication step costs one
/// matrix–vector product per step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Zoh<const N: usize, const M: usize> {
    pub step: f64,
    pub phi: SMatrix<f64, N, N>,
    pub gamma: SMatrix<f64, N, M>,
}

impl<const N: usize, const M: usize> Zoh<N, M> {
    /// Discretises (A, B) for step `h` (s). No heap allocation (the augmented matrix lives on the
    /// stack, N + M ≤ [`MAX_AUGMENTED`]); a step so long that the exponential overflows gives NaN.
    pub fn new(a: &SMatrix<f64, N, N>, b: &SMatrix<f64, N, M>, h: f64) -> Self {
        let n = N + M;
        assert!(n <= MAX_AUGMENTED, "Zoh: N + M = {n} > {MAX_AUGMENTED}");
        let mut aug = Square::zeros(n);
        for i in 0..N {
            for j in 0..N {
                aug.m[i][j] = a[(i, j)] * h;
            }
            for j in 0..M {
                aug.m[i][N + j] = b[(i, j)] * h;
            }
        }
        let e = aug.exp_balanced();
        let mut phi = SMatrix::<f64, N, N>::zeros();
        let mut gamma = SMatrix::<f64, N, M>::zeros();
        for i in 0..N {
            for j in 0..N {
                phi[(i, j)] = e.m[i][j];
            }
            for j in 0..M {
                gamma[(i, j)] = e.m[i][N + j];
            }
        }
        Zoh { step: h, phi, gamma }
    }

    /// One step: `Φ x + Γ u`.
    pub fn apply(&self, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N> {
        self.phi * x + self.gamma * u
    }
}

/// Step sizes a [`ZohCache`] holds.
pub const ZOH_CACHE_SIZE: usize = 8;

/// The discretisations of one system for the last few distinct step sizes (a master whose
/// communication step is computed as t(k+1) − t(k) hands over a few values one ulp apart in
/// turn). Reused only for an exactly equal step; derived data, so equal to any other cache and
/// not part of a serialised state.
#[derive(Clone, Copy, Debug)]
pub struct ZohCache<const N: usize, const M: usize> {
    entries: [Option<Zoh<N, M>>; ZOH_CACHE_SIZE],
    last: usize,
    next: usize,
}

impl<const N: usize, const M: usize> Default for ZohCache<N, M> {
    fn default() -> Self {
        ZohCache { entries: [None; ZOH_CACHE_SIZE], last: 0, next: 0 }
    }
}

impl<const N: usize, const M: usize> PartialEq for ZohCache<N, M> {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl<const N: usize, const M: usize> ZohCache<N, M> {
    /// The discretisation for step `h`, and whether it had to be computed (from `system()`).
    pub fn get(
        &mut self,
        h: f64,
        system: impl FnOnce() -> (SMatrix<f64, N, N>, SMatrix<f64, N, M>),
    ) -> (&Zoh<N, M>, bool) {
        let hit = |e: &Option<Zoh<N, M>>| matches!(e, Some(z) if z.step == h);
        if !hit(&self.entries[self.last]) {
            match self.entries.iter().position(hit) {
                Some(i) => self.last = i,
                None => {
                    let (a, b) = system();
                    let i = self.next;
                    self.entries[i] = Some(Zoh::new(&a, &b, h));
                    self.next = (i + 1) % ZOH_CACHE_SIZE;
                    self.last = i;
                    return (self.entries[i].as_ref().expect("just set"), true);
                }
            }
        }
        (self.entries[self.last].as_ref().expect("a hit"), false)
    }

    /// The cached discretisation for step `h`, if any.
    pub fn peek(&self, h: f64) -> Option<&Zoh<N, M>> {
        match &self.entries[self.last] {
            Some(z) if z.step == h => Some(z),
            _ => self.entries.iter().flatten().find(|z| z.step == h),
        }
    }
}

/// Largest augmented size N + M that [`Zoh::new`] handles.
pub const MAX_AUGMENTED: usize = 8;

/// A square matrix of size `n` ≤ [`MAX_AUGMENTED`] on the stack.
#[derive(Clone, Copy)]
struct Square {
    n: usize,
    m: [[f64; MAX_AUGMENTED]; MAX_AUGMENTED],
}

impl Square {
    fn zeros(n: usize) -> Self {
        Square { n, m: [[0.0; MAX_AUGMENTED]; MAX_AUGMENTED] }
    }

    fn identity(n: usize) -> Self {
        let mut r = Self::zeros(n);
        for i in 0..n {
            r.m[i][i] = 1.0;
        }
        r
    }

    fn mul(&self, o: &Self) -> Self {
        let mut r = Self::zeros(self.n);
        for i in 0..self.n {
            for k in 0..self.n {
                let a = self.m[i][k];
                for j in 0..self.n {
                    r.m[i][j] += a * o.m[k][j];
                }
            }
        }
        r
    }

    /// Σ c_k X_k.
    fn combine(terms: &[(f64, &Self)]) -> Self {
        let mut r = Self::zeros(terms[0].1.n);
        for (c, x) in terms {
            for i in 0..r.n {
                for j in 0..r.n {
                    r.m[i][j] += c * x.m[i][j];
                }
            }
        }
        r
    }

    fn norm1(&self) -> f64 {
        (0..self.n).map(|j| (0..self.n).map(|i| self.m[i][j].abs()).sum::<f64>()).fold(0.0, f64::max)
    }

    /// Solves `self X = rhs` by LU with partial pivoting (`self` non-singular: a Padé denominator).
    fn solve(mut self, mut rhs: Self) -> Self {
        let n = self.n;
        for c in 0..n {
            let p = (c..n).max_by(|&x, &y| self.m[x][c].abs().total_cmp(&self.m[y][c].abs())).unwrap_or(c);
            self.m.swap(c, p);
            rhs.m.swap(c, p);
            let d = self.m[c][c];
            for r in c + 1..n {
                let f = self.m[r][c] / d;
                if f != 0.0 {
                    for j in c..n {
                        self.m[r][j] -= f * self.m[c][j];
                    }
                    for j in 0..n {
                        rhs.m[r][j] -= f * rhs.m[c][j];
                    }
                }
            }
        }
        for c in (0..n).rev() {
            for j in 0..n {
                let mut v = rhs.m[c][j];
                for k in c + 1..n {
                    v -= self.m[c][k] * rhs.m[k][j];
                }
                rhs.m[c][j] = v / self.m[c][c];
            }
        }
        rhs
    }

    /// exp(self) as D exp(D⁻¹ self D) D⁻¹ with D a diagonal of powers of two that balances the
    /// row and column norms (Parlett & Reinsch 1969): the drive models mix volts, amperes and
    /// rad/s, and balancing shrinks the norm that sets the number of squarings (and their
    /// rounding) by orders of magnitude. Powers of two make the similarity itself exact.
    fn exp_balanced(&self) -> Self {
        let n = self.n;
        let mut b = *self;
        let mut d = [1.0f64; MAX_AUGMENTED];
        for _ in 0..64 {
            let mut changed = false;
            for i in 0..n {
                let c: f64 = (0..n).filter(|&j| j != i).map(|j| b.m[j][i].abs()).sum();
                let r: f64 = (0..n).filter(|&j| j != i).map(|j| b.m[i][j].abs()).sum();
                if c == 0.0 || r == 0.0 || !(c + r).is_finite() {
                    continue;
                }
                // the power of two nearest √(r/c) equalises the column and row norms
                let f = 2f64.powi((0.5 * (r / c).log2()).round().clamp(-400.0, 400.0) as i32);
                if f != 1.0 && c * f + r / f < 0.95 * (c + r) {
                    changed = true;
                    d[i] *= f;
                    for j in 0..n {
                        b.m[i][j] /= f;
                        b.m[j][i] *= f;
                    }
                }
            }
            if !changed {
                break;
            }
        }
        let mut e = b.exp();
        for i in 0..n {
            for j in 0..n {
                e.m[i][j] *= d[i] / d[j];
            }
        }
        e
    }

    /// exp(self) by scaling and squaring with the degree-13 Padé approximant (Higham 2005,
    /// "The scaling and squaring method for the matrix exponential revisited", θ₁₃ = 5.37).
    fn exp(&self) -> Self {
        const B: [f64; 14] = [
            64764752532480000.0,
            32382376266240000.0,
            7771770303897600.0,
            1187353796428800.0,
            129060195264000.0,
            10559470521600.0,
            670442572800.0,
            33522128640.0,
            1323241920.0,
            40840800.0,
            960960.0,
            16380.0,
            182.0,
            1.0,
        ];
        const THETA_13: f64 = 5.371920351148152;
        let n = self.n;
        let norm = self.norm1();
        if !norm.is_finite() {
            return Self::nan(n);
        }
        let s = if norm > THETA_13 { (norm / THETA_13).log2().ceil() as i32 } else { 0 };
        if s > 1000 {
            // e^{‖A‖} far beyond f64: no meaningful result
            return Self::nan(n);
        }
        let a = Self::combine(&[(0.5f64.powi(s), self)]);
        let i = Self::identity(n);
        let a2 = a.mul(&a);
        let a4 = a2.mul(&a2);
        let a6 = a4.mul(&a2);
        let u_inner = Self::combine(&[(B[13], &a6), (B[11], &a4), (B[9], &a2)]);
        let u_outer = a6.mul(&u_inner);
        let u = a.mul(&Self::combine(&[(1.0, &u_outer), (B[7], &a6), (B[5], &a4), (B[3], &a2), (B[1], &i)]));
        let v_inner = Self::combine(&[(B[12], &a6), (B[10], &a4), (B[8], &a2)]);
        let v = Self::combine(&[(1.0, &a6.mul(&v_inner)), (B[6], &a6), (B[4], &a4), (B[2], &a2), (B[0], &i)]);
        let p = Self::combine(&[(1.0, &v), (1.0, &u)]);
        let q = Self::combine(&[(1.0, &v), (-1.0, &u)]);
        let mut r = q.solve(p);
        for _ in 0..s {
            r = r.mul(&r);
        }
        r
    }

    fn nan(n: usize) -> Self {
        let mut r = Self::zeros(n);
        for row in r.m.iter_mut().take(n) {
            row[..n].fill(f64::NAN);
        }
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix1, Vector1};

    #[test]
    fn first_order_lag_matches_closed_form() {
        // dx/dt = -a x + a u: x(h) = e^{-ah} x0 + (1 - e^{-ah}) u
        let a = 3.0;
        let z = Zoh::<1, 1>::new(&Matrix1::new(-a), &Matrix1::new(a), 0.25);
        let x = z.apply(&Vector1::new(2.0), &Vector1::new(5.0));
        let e = (-a * 0.25f64).exp();
        let expect = e * 2.0 + (1.0 - e) * 5.0;
        assert!((x[0] - expect).abs() < 1e-14, "{} vs {expect}", x[0]);
    }

    #[test]
    fn double_integrator_is_exact() {
        // x'' = u: position gains u h²/2 in one step from rest.
        let a = nalgebra::Matrix2::new(0.0, 1.0, 0.0, 0.0);
        let b = nalgebra::Matrix2x1::new(0.0, 1.0);
        let z = Zoh::<2, 1>::new(&a, &b, 0.5);
        let x = z.apply(&nalgebra::Vector2::zeros(), &Vector1::new(4.0));
        assert!((x[0] - 0.5).abs() < 1e-14 && (x[1] - 2.0).abs() < 1e-14, "{x:?}");
    }
    #[test]
    fn exponential_matches_nalgebra_and_handles_long_steps() {
        // the azimuth wheel model and the elevation model over several step lengths
        let (a, b) = crate::AzimuthDriveParams::default().wheel_matrices();
        let e = crate::ElevationDriveParams::default();
        for h in [1e-4, 1e-3, 0.05, 1.0, 20.0] {
            let z = Zoh::<4, 2>::new(&a, &b, h);
            let mut aug = nalgebra::DMatrix::<f64>::zeros(6, 6);
            aug.view_mut((0, 0), (4, 4)).copy_from(&(a * h));
            aug.view_mut((0, 4), (4, 2)).copy_from(&(b * h));
            let r = aug.exp();
            for i in 0..4 {
                let row = (0..6).map(|j| r[(i, j)].abs()).fold(0.0, f64::max);
                for j in 0..6 {
                    let x = if j < 4 { z.phi[(i, j)] } else { z.gamma[(i, j - 4)] };
                    let tol = 1e-10 * r[(i, j)].abs() + 1e-14 * row;
                    assert!((x - r[(i, j)]).abs() <= tol, "h {h} ({i}, {j}): {x} vs {}", r[(i, j)]);
                }
            }
            let z = Zoh::<3, 2>::new(&e.a_matrix(), &e.b_matrix(), h);
            // the load angle integrates the rate: Φ[0][0] = 1, and the steady state of a stable
            // pair is reached for long steps
            assert_eq!(z.phi[(0, 0)], 1.0);
        }
        // absurd steps give NaN, not a panic or a hang
        let z = Zoh::<3, 2>::new(&e.a_matrix(), &e.b_matrix(), 1e300);
        assert!(z.phi[(1, 1)].is_nan());
    }
}
