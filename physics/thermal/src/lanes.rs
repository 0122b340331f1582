//! The lane count of the fixed-order partial sums (dot products of the Jacobian, the view-factor
//! sums), in one place that both use: the summation order, and so the bits, are the same on
//! every instruction set.

/// Independent partial sums of the dot products: enough for the adds of four 4-wide vectors
/// to overlap (a single chain of dependent adds ran at one element per cycle).
pub(crate) const LANES: usize = 16;

/// The partial sums added pairwise in a fixed order.
#[inline(always)]
pub(crate) fn lane_sum(mut s: [f64; LANES]) -> f64 {
    let mut w = LANES;
    while w > 1 {
        w /= 2;
        for l in 0..w {
            s[l] += s[l + w];
        }
    }
    s[0]
}

/// Σ v in LANES partial sums (value i in lane i mod LANES), added as [`lane_sum`] does.
pub(crate) fn lane_total(v: &[f64]) -> f64 {
    let mut lanes = [0.0f64; LANES];
    let chunks = v.chunks_exact(LANES);
    let rest = chunks.remainder();
    for ch in chunks {
        for (l, x) in lanes.iter_mut().zip(ch) {
            *l += x;
        }
    }
    for (l, x) in lanes.iter_mut().zip(rest) {
        *l += x;
    }
    lane_sum(lanes)
}
