#![allow(clippy::excessive_precision)]
//! Globally adaptive Gauss–Kronrod (G7/K15) quadrature, std only.
//!
//! The interval with the largest error estimate is bisected until the summed
//! estimate `Σ |K15 − G7|` is below `max(abs_tol, rel_tol · |I|)`. The raw
//! `|K15 − G7|` difference is used as the error estimate (no QUADPACK
//! rescaling), which is conservative: for smooth integrands the K15 result is
//! far more accurate than the estimate claims.

/// Kronrod abscissae (positive half, the last is the centre).
const XGK: [f64; 8] = [
    0.991_455_371_120_812_639_206_854_697_526_329,
    0.949_107_912_342_758_524_526_189_684_047_851,
    0.864_864_423_359_769_072_789_712_788_640_926,
    0.741_531_185_599_394_439_863_864_773_280_788,
    0.586_087_235_467_691_130_294_144_845_693_013,
    0.405_845_151_377_397_166_906_606_412_076_961,
    0.207_784_955_007_898_467_600_689_403_773_245,
    0.0,
];
/// Kronrod weights matching [`XGK`].
const WGK: [f64; 8] = [
    0.022_935_322_010_529_224_963_732_008_058_970,
    0.063_092_092_629_978_553_290_700_663_189_204,
    0.104_790_010_322_250_183_839_876_322_541_518,
    0.140_653_259_715_525_918_745_189_590_510_238,
    0.169_004_726_639_267_902_826_583_426_598_550,
    0.190_350_578_064_785_409_913_256_402_421_014,
    0.204_432_940_075_298_892_414_161_999_234_649,
    0.209_482_141_084_727_828_012_999_174_891_714,
];
/// Gauss weights for the abscissae XGK[1], XGK[3], XGK[5], XGK[7].
const WG: [f64; 4] = [
    0.129_484_966_168_869_693_270_611_432_679_082,
    0.279_705_391_489_276_667_901_467_771_423_780,
    0.381_830_050_505_118_944_950_369_775_488_975,
    0.417_959_183_673_469_387_755_102_040_816_327,
];

/// Result of an adaptive integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuadResult {
    /// Integral estimate (sum of the K15 results).
    pub value: f64,
    /// Summed `|K15 − G7|` error estimate.
    pub error: f64,
    /// Number of integrand evaluations.
    pub evaluations: usize,
    /// `true` if the tolerance was met before the interval limit.
    pub converged: bool,
}

/// One G7/K15 panel on `[a, b]`: returns (K15, |K15 − G7|).
#[inline]
pub fn gk15<F: FnMut(f64) -> f64>(f: &mut F, a: f64, b: f64) -> (f64, f64) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let fc = f(c);
    let mut k = WGK[7] * fc;
    let mut g = WG[3] * fc;
    for j in 0..7 {
        let dx = h * XGK[j];
        let s = f(c - dx) + f(c + dx);
        k += WGK[j] * s;
        if j % 2 == 1 {
            g += WG[j / 2] * s;
        }
    }
    (k * h, ((k - g) * h).abs())
}

/// Adaptive integration of `f` over `[a, b]`.
///
/// Stops when the summed error estimate is at most
/// `max(abs_tol, rel_tol·|I|)` or after `max_intervals` panels.
pub fn integrate<F: FnMut(f64) -> f64>(
    f: F,
    a: f64,
    b: f64,
    rel_tol: f64,
    abs_tol: f64,
    max_intervals: usize,
) -> QuadResult {
    integrate_partitioned(f, a, b, 1, rel_tol, abs_tol, max_intervals)
}

/// As [`integrate`] but starting from `n_init` equal panels. A finer start
/// guards against features narrower than the initial node spacing (e.g. the
/// thin lit sliver of a nearly dark cap) that no rule would otherwise sample.
pub fn integrate_partitioned<F: FnMut(f64) -> f64>(
    mut f: F,
    a: f64,
    b: f64,
    n_init: usize,
    rel_tol: f64,
    abs_tol: f64,
    max_intervals: usize,
) -> QuadResult {
    if a == b {
        return QuadResult { value: 0.0, error: 0.0, evaluations: 0, converged: true };
    }
    let n_init = n_init.max(1);
    let max_intervals = max_intervals.max(n_init);
    // (a, b, value, error)
    let mut panels: Vec<(f64, f64, f64, f64)> = Vec::with_capacity(n_init + 16);
    let mut total = 0.0;
    let mut err = 0.0;
    for k in 0..n_init {
        let pa = a + (b - a) * (k as f64) / (n_init as f64);
        let pb = if k + 1 == n_init { b } else { a + (b - a) * ((k + 1) as f64) / (n_init as f64) };
        let (v, e) = gk15(&mut f, pa, pb);
        panels.push((pa, pb, v, e));
        total += v;
        err += e;
    }
    let mut evals = 15 * n_init;
    loop {
        if err <= abs_tol.max(rel_tol * total.abs()) {
            return QuadResult { value: total, error: err, evaluations: evals, converged: true };
        }
        if panels.len() >= max_intervals {
            return QuadResult { value: total, error: err, evaluations: evals, converged: false };
        }
        // Bisect the panel with the largest error.
        let (imax, _) =
            panels
                .iter()
                .enumerate()
                .fold((0, f64::NEG_INFINITY), |acc, (i, p)| if p.3 > acc.1 { (i, p.3) } else { acc });
        let (pa, pb, pv, pe) = panels.swap_remove(imax);
        let m = 0.5 * (pa + pb);
        if !(m > pa && m < pb) {
            // Cannot subdivide further in floating point.
            panels.push((pa, pb, pv, pe));
            return QuadResult { value: total, error: err, evaluations: evals, converged: false };
        }
        let (v1, e1) = gk15(&mut f, pa, m);
        let (v2, e2) = gk15(&mut f, m, pb);
        evals += 30;
        total += v1 + v2 - pv;
        err += e1 + e2 - pe;
        panels.push((pa, m, v1, e1));
        panels.push((m, pb, v2, e2));
        // Re-sum periodically to limit drift from incremental updates.
        if panels.len().is_multiple_of(64) {
            total = panels.iter().map(|p| p.2).sum();
            err = panels.iter().map(|p| p.3).sum();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kronrod_weights_sum_to_two() {
        let k: f64 = 2.0 * WGK[..7].iter().sum::<f64>() + WGK[7];
        let g: f64 = 2.0 * WG[..3].iter().sum::<f64>() + WG[3];
        assert!((k - 2.0).abs() < 1e-15, "{k}");
        assert!((g - 2.0).abs() < 1e-15, "{g}");
    }

    #[test]
    fn k15_exact_for_degree_22_and_g7_for_degree_13() {
        // ∫_{-1}^{1} x^n dx = 2/(n+1) for even n.
        for n in (0..=22).step_by(2) {
            let (k, _) = gk15(&mut |x: f64| x.powi(n), -1.0, 1.0);
            assert!((k - 2.0 / (n as f64 + 1.0)).abs() < 1e-14, "K15 degree {n}: {k}");
        }
        // Error estimate |K-G| vanishes when both rules are exact (degree ≤ 13).
        let (_, e) = gk15(&mut |x: f64| x.powi(12) + x.powi(13), -1.0, 1.0);
        assert!(e < 1e-14, "G7 should be exact for degree 13, est {e}");
        let (_, e) = gk15(&mut |x: f64| x.powi(14), -1.0, 1.0);
        assert!(e > 1e-6, "G7 must not be exact for degree 14, est {e}");
    }

    #[test]
    fn adaptive_meets_tolerance_on_smooth_kinked_and_peaked_integrands() {
        let r = integrate(|x: f64| x.cos(), 0.0, 2.0, 1e-12, 0.0, 1000);
        assert!(r.converged && (r.value - 2f64.sin()).abs() < 1e-13);
        // Kink: ∫_{-1}^{2} |x - 0.3| dx = (1.3² + 1.7²)/2
        let r = integrate(|x: f64| (x - 0.3).abs(), -1.0, 2.0, 1e-12, 0.0, 2000);
        assert!(r.converged && (r.value - (1.69 + 2.89) / 2.0).abs() < 1e-11, "{r:?}");
        // Peak: ∫_0^1 1/(1e-4 + (x-0.5)²) dx = 2·100·atan(50)
        let r = integrate(|x: f64| 1.0 / (1e-4 + (x - 0.5).powi(2)), 0.0, 1.0, 1e-12, 0.0, 2000);
        let exact = 2.0 * 100.0 * 50f64.atan();
        assert!(r.converged && ((r.value - exact) / exact).abs() < 1e-12, "{r:?}");
    }
}
