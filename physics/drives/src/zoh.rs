//! Exact discretisation of a linear time-invariant system with inputs held over a step
//! (zero-order hold): for `dx/dt = A x + B u`, `x(t+h) = Φ x(t) + Γ u` with
//! `exp([[A, B], [0, 0]] h) = [[Φ, Γ], [0, I]]` (Van Loan 1978).

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// Φ and Γ for one step size, cached so that a fixed communication step costs one
/// matrix–vector product per step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Zoh<const N: usize, const M: usize> {
    pub step: f64,
    pub phi: SMatrix<f64, N, N>,
    pub gamma: SMatrix<f64, N, M>,
}

impl<const N: usize, const M: usize> Zoh<N, M> {
    /// Discretises (A, B) for step `h` (s).
    pub fn new(a: &SMatrix<f64, N, N>, b: &SMatrix<f64, N, M>, h: f64) -> Self {
        // Build the augmented matrix dynamically (N + M is not a const expression here).
        let n = N + M;
        let mut aug = nalgebra::DMatrix::<f64>::zeros(n, n);
        for i in 0..N {
            for j in 0..N {
                aug[(i, j)] = a[(i, j)] * h;
            }
            for j in 0..M {
                aug[(i, N + j)] = b[(i, j)] * h;
            }
        }
        let e = aug.exp();
        let mut phi = SMatrix::<f64, N, N>::zeros();
        let mut gamma = SMatrix::<f64, N, M>::zeros();
        for i in 0..N {
            for j in 0..N {
                phi[(i, j)] = e[(i, j)];
            }
            for j in 0..M {
                gamma[(i, j)] = e[(i, N + j)];
            }
        }
        Zoh { step: h, phi, gamma }
    }

    /// One step: `Φ x + Γ u`.
    pub fn apply(&self, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N> {
        self.phi * x + self.gamma * u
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
}
