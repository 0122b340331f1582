//! Interpolation on tabulated data.

/// Piecewise-linear interpolation of `(xs, ys)` at `x`, `xs` strictly increasing; constant
/// extrapolation outside `[xs[0], xs[n-1]]`. Panics if the slices differ in length or are empty.
pub fn linear(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    assert_eq!(xs.len(), ys.len(), "interp::linear: xs and ys differ in length");
    assert!(!xs.is_empty(), "interp::linear: empty table");
    let n = xs.len();
    if !(x > xs[0]) {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    // First index with xs[i] > x (1..n-1 here).
    let i = xs.partition_point(|&v| v <= x);
    let (x0, x1, y0, y1) = (xs[i - 1], xs[i], ys[i - 1], ys[i]);
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_reproduces_a_line_and_clamps() {
        let xs = [0.0, 1.0, 3.0, 7.0];
        let ys: Vec<f64> = xs.iter().map(|x| 2.0 * x - 1.0).collect();
        for &x in &[0.0, 0.5, 1.0, 2.2, 6.9, 7.0] {
            assert!((linear(&xs, &ys, x) - (2.0 * x - 1.0)).abs() < 1e-14, "{x}");
        }
        assert_eq!(linear(&xs, &ys, -5.0), -1.0);
        assert_eq!(linear(&xs, &ys, 50.0), 13.0);
    }
}
