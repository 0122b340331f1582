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
