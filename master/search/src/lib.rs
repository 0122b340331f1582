//! Searches over continuous variables (for a study, each evaluation one case): Nelder–Mead and
//! the pattern search ([`poll_search`]: compass or complete poll) minimise a function inside box
//! bounds; bisection finds a root of
//! `metric - target` in one factor's bounds. The searches only propose points and read back
//! values (`eval`), so every executor runs them and every evaluation is recorded.

use anyhow::{bail, Result};

/// Bounds of each search variable.
#[derive(Clone, Debug)]
pub struct Box_ {
    pub low: Vec<f64>,
    pub high: Vec<f64>,
}

impl Box_ {
    /// Unbounded in `n` variables.
    pub fn unbounded(n: usize) -> Box_ {
        Box_ { low: vec![f64::NEG_INFINITY; n], high: vec![f64::INFINITY; n] }
    }
    fn clamp(&self, x: &mut [f64]) {
        for ((v, lo), hi) in x.iter_mut().zip(&self.low).zip(&self.high) {
            *v = v.clamp(*lo, *hi);
        }
    }
}

/// Result of a search: the best point, its value, and the number of evaluations.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchResult {
    pub x: Vec<f64>,
    pub f: f64,
    pub evaluations: usize,
    /// Polls of a pattern search, iterations of Nelder–Mead or bisection.
    pub iterations: usize,
    pub converged: bool,
}

/// NaN (a failed case) compares as +∞ so the search moves away from it.
fn key(f: f64) -> f64 {
    if f.is_nan() {
        f64::INFINITY
    } else {
        f
    }
}

/// Nelder–Mead (reflection 1, expansion 2, contraction ½, shrink ½) with points clamped to the
/// bounds; stops when the simplex's extent in every variable is below `tol` or after `max_eval`.
pub fn nelder_mead(
    eval: &mut dyn FnMut(&[f64]) -> Result<f64>,
    x0: &[f64],
    step: &[f64],
    bounds: &Box_,
    tol: f64,
    max_eval: usize,
) -> Result<SearchResult> {
    let n = x0.len();
    let mut evals = 0usize;
    let mut f = |x: &[f64], evals: &mut usize| -> Result<f64> {
        *evals += 1;
        Ok(key(eval(x)?))
    };
    let mut simplex: Vec<(Vec<f64>, f64)> = Vec::with_capacity(n + 1);
    let mut p0 = x0.to_vec();
    bounds.clamp(&mut p0);
    let f0 = f(&p0, &mut evals)?;
    simplex.push((p0.clone(), f0));
    for i in 0..n {
        let mut p = p0.clone();
        p[i] += step[i];
        if p[i] > bounds.high[i] {
            p[i] = p0[i] - step[i];
        }
        bounds.clamp(&mut p);
        let fp = f(&p, &mut evals)?;
        simplex.push((p, fp));
    }
    let mut converged = false;
    let mut iterations = 0;
    while evals < max_eval {
        iterations += 1;
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let extent = (0..n).all(|j| {
            let (lo, hi) =
                simplex.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.0[j]), hi.max(p.0[j])));
            hi - lo <= tol
        });
        if extent {
            converged = true;
            break;
        }
        let centroid: Vec<f64> = (0..n).map(|j| simplex[..n].iter().map(|p| p.0[j]).sum::<f64>() / n as f64).collect();
        let worst = simplex[n].clone();
        let along = |c: f64| -> Vec<f64> {
            let mut p: Vec<f64> = (0..n).map(|j| centroid[j] + c * (worst.0[j] - centroid[j])).collect();
            bounds.clamp(&mut p);
            p
        };
        let xr = along(-1.0);
        let fr = f(&xr, &mut evals)?;
        if fr < simplex[0].1 {
            let xe = along(-2.0);
            let fe = f(&xe, &mut evals)?;
            simplex[n] = if fe < fr { (xe, fe) } else { (xr, fr) };
        } else if fr < simplex[n - 1].1 {
            simplex[n] = (xr, fr);
        } else {
            let (xc, fc) = if fr < worst.1 {
                let x = along(-0.5);
                let v = f(&x, &mut evals)?;
                (x, v)
            } else {
                let x = along(0.5);
                let v = f(&x, &mut evals)?;
                (x, v)
            };
            if fc < worst.1.min(fr) {
                simplex[n] = (xc, fc);
            } else {
                let best = simplex[0].0.clone();
                for p in simplex.iter_mut().skip(1) {
                    let mut x: Vec<f64> = (0..n).map(|j| best[j] + 0.5 * (p.0[j] - best[j])).collect();
                    bounds.clamp(&mut x);
                    let v = f(&x, &mut evals)?;
                    *p = (x, v);
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    Ok(SearchResult { x: simplex[0].0.clone(), f: simplex[0].1, evaluations: evals, iterations, converged })
}

/// How a pattern search polls the 2n points x ± Δ_j (in the order j = 0, 1, …, + before −).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Poll {
    /// One point after another; move to the first that improves on x (compass search).
    FirstImprovement,
    /// All points together (one batch, so an executor can run them in parallel); move to the
    /// best if it beats x (the first of equals).
    Complete,
}

/// Evaluates a batch of points (a failed point is NaN).
pub type BatchEval<'a> = dyn FnMut(&[Vec<f64>]) -> Result<Vec<f64>> + 'a;

/// When a pattern search stops.
#[derive(Clone, Copy, Debug)]
pub struct PollStop {
    /// Converged when every step is at most this.
    pub tol: f64,
    /// Converged after this many consecutive halvings (`None`: by `tol` only).
    pub halvings: Option<usize>,
    /// Stopped after this many polls.
    pub max_iterations: usize,
    /// Stopped once this many points have been evaluated.
    pub max_eval: usize,
}

/// The pattern search: poll x ± Δ_j as `poll` says, move when a point improves on x, else halve
/// every Δ; points are clamped to `bounds` and a point equal to x after clamping is skipped.
/// Converged when every Δ is at most `stop.tol` or after `stop.halvings` consecutive halvings.
pub fn poll_search(
    eval_batch: &mut BatchEval,
    x0: &[f64],
    step: &[f64],
    bounds: &Box_,
    stop: PollStop,
    poll: Poll,
) -> Result<SearchResult> {
    let n = x0.len();
    let mut x = x0.to_vec();
    bounds.clamp(&mut x);
    let mut fx = key(eval_batch(std::slice::from_ref(&x))?[0]);
    let mut evals = 1;
    let mut h = step.to_vec();
    let (mut halvings, mut iterations) = (0usize, 0usize);
    let done =
        |h: &[f64], halvings: usize| stop.halvings.is_some_and(|m| halvings >= m) || h.iter().all(|&s| s <= stop.tol);
    let mut converged = false;
    while iterations < stop.max_iterations && evals < stop.max_eval {
        if done(&h, halvings) {
            converged = true;
            break;
        }
        iterations += 1;
        let mut points = Vec::with_capacity(2 * n);
        for j in 0..n {
            for sign in [1.0, -1.0] {
                let mut y = x.clone();
                y[j] += sign * h[j];
                bounds.clamp(&mut y);
                if y != x {
                    points.push(y);
                }
            }
        }
        let mut moved = false;
        match poll {
            Poll::Complete => {
                let values = eval_batch(&points)?;
                evals += points.len();
                let mut best: Option<(f64, usize)> = None;
                for (i, &v) in values.iter().enumerate() {
                    let v = key(v);
                    if v < best.map_or(fx, |b| b.0) {
                        best = Some((v, i));
                    }
                }
                if let Some((v, i)) = best {
                    fx = v;
                    x = points.swap_remove(i);
                    moved = true;
                }
            }
            Poll::FirstImprovement => {
                for y in points {
                    let fy = key(eval_batch(std::slice::from_ref(&y))?[0]);
                    evals += 1;
                    if fy < fx {
                        x = y;
                        fx = fy;
                        moved = true;
                        break;
                    }
                    if evals >= stop.max_eval {
                        break;
                    }
                }
            }
        }
        if moved {
            halvings = 0;
        } else {
            for s in &mut h {
                *s *= 0.5;
            }
            halvings += 1;
        }
    }
    converged = converged || (poll == Poll::Complete && done(&h, halvings));
    Ok(SearchResult { x, f: fx, evaluations: evals, iterations, converged })
}

/// Compass search ([`poll_search`] with [`Poll::FirstImprovement`]): stops when every step is
/// below `tol` or after `max_eval` evaluations.
pub fn pattern_search(
    eval: &mut dyn FnMut(&[f64]) -> Result<f64>,
    x0: &[f64],
    step: &[f64],
    bounds: &Box_,
    tol: f64,
    max_eval: usize,
) -> Result<SearchResult> {
    let stop = PollStop { tol, halvings: None, max_iterations: usize::MAX, max_eval };
    let mut batch = |points: &[Vec<f64>]| points.iter().map(|p| eval(p)).collect::<Result<Vec<f64>>>();
    poll_search(&mut batch, x0, step, bounds, stop, Poll::FirstImprovement)
}

/// Pattern search with a complete poll (the search of thesis 4.8.1; [`poll_search`] with
/// [`Poll::Complete`]).
pub fn complete_pattern_search(
    eval_batch: &mut BatchEval,
    x0: &[f64],
    step: &[f64],
    bounds: &Box_,
    stop: PollStop,
) -> Result<SearchResult> {
    poll_search(eval_batch, x0, step, bounds, stop, Poll::Complete)
}

/// Bisection for `g(x) = 0` on `[a, b]` (g(a) and g(b) of opposite signs); stops when the
/// bracket is narrower than `tol`. Returns the end of the final bracket with the smaller |g|.
pub fn bisection(
    g: &mut dyn FnMut(f64) -> Result<f64>,
    a: f64,
    b: f64,
    tol: f64,
    max_eval: usize,
) -> Result<SearchResult> {
    let (mut a, mut b) = (a, b);
    let (mut ga, mut gb) = (g(a)?, g(b)?);
    let mut evals = 2;
    if ga.is_nan() || gb.is_nan() {
        bail!("bisection: the metric is undefined at a bound (a = {a}: {ga}, b = {b}: {gb})");
    }
    if ga.signum() == gb.signum() && ga != 0.0 && gb != 0.0 {
        bail!("bisection: metric - target has the same sign at both bounds ({a}: {ga}, {b}: {gb}); no bracketed root");
    }
    let mut converged = false;
    while evals < max_eval {
        if ga == 0.0 || gb == 0.0 || (b - a).abs() <= tol {
            converged = true;
            break;
        }
        let m = 0.5 * (a + b);
        let gm = g(m)?;
        evals += 1;
        if gm.is_nan() {
            bail!("bisection: the metric is undefined at {m}");
        }
        if gm.signum() == ga.signum() {
            a = m;
            ga = gm;
        } else {
            b = m;
            gb = gm;
        }
    }
    let (x, f) = if ga.abs() <= gb.abs() { (a, ga) } else { (b, gb) };
    Ok(SearchResult { x: vec![x], f, evaluations: evals, iterations: evals - 2, converged })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nelder_mead_finds_rosenbrock_minimum() {
        let mut f = |x: &[f64]| Ok((1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2));
        let b = Box_ { low: vec![-5.0, -5.0], high: vec![5.0, 5.0] };
        let r = nelder_mead(&mut f, &[-1.2, 1.0], &[0.5, 0.5], &b, 1e-8, 2000).unwrap();
        assert!(r.converged);
        assert!((r.x[0] - 1.0).abs() < 1e-4 && (r.x[1] - 1.0).abs() < 1e-4, "{r:?}");
    }

    #[test]
    fn pattern_search_respects_bounds() {
        // Unconstrained minimum at (3, -1); the box cuts x at 2.
        let mut f = |x: &[f64]| Ok((x[0] - 3.0).powi(2) + (x[1] + 1.0).powi(2));
        let b = Box_ { low: vec![0.0, -4.0], high: vec![2.0, 4.0] };
        let r = pattern_search(&mut f, &[1.0, 1.0], &[0.5, 0.5], &b, 1e-7, 1000).unwrap();
        assert!(r.converged);
        assert!((r.x[0] - 2.0).abs() < 1e-7 && (r.x[1] + 1.0).abs() < 1e-6, "{r:?}");
    }

    #[test]
    fn complete_poll_takes_the_best_of_all_directions() {
        // From (0, 0) with steps 1: f falls more along +y than +x, so the first poll moves to
        // (0, 1) (a first-improvement search would have moved to (1, 0)).
        let f = |x: &[f64]| (x[0] - 1.0).powi(2) + 4.0 * (x[1] - 1.0).powi(2);
        let mut batches = Vec::new();
        let mut eval = |pts: &[Vec<f64>]| {
            batches.push(pts.len());
            Ok(pts.iter().map(|p| f(p)).collect())
        };
        let b = Box_ { low: vec![-10.0, -10.0], high: vec![10.0, 10.0] };
        let stop = PollStop { tol: 0.0, halvings: Some(5), max_iterations: 1, max_eval: 100 };
        let r = complete_pattern_search(&mut eval, &[0.0, 0.0], &[1.0, 1.0], &b, stop).unwrap();
        assert_eq!(r.x, vec![0.0, 1.0]);
        assert_eq!(batches, vec![1, 4]);
        assert!(!r.converged);
        // Run on: the minimum (1, 1) is on the grid; five halvings without a move end it.
        let stop = PollStop { max_iterations: 100, ..stop };
        let r = complete_pattern_search(
            &mut |p: &[Vec<f64>]| Ok(p.iter().map(|p| f(p)).collect()),
            &[0.0, 0.0],
            &[1.0, 1.0],
            &b,
            stop,
        )
        .unwrap();
        assert!(r.converged);
        assert_eq!(r.x, vec![1.0, 1.0]);
        assert_eq!(r.f, 0.0);
        // 1 + 2 moves x 4 + 5 polls of 4 without a move.
        assert_eq!(r.evaluations, 1 + 2 * 4 + 5 * 4);
    }

    #[test]
    fn bisection_finds_sqrt2() {
        let mut g = |x: f64| Ok(x * x - 2.0);
        let r = bisection(&mut g, 0.0, 2.0, 1e-12, 200).unwrap();
        assert!((r.x[0] - std::f64::consts::SQRT_2).abs() < 1e-12, "{r:?}");
        // 2 end points + ceil(log2(2 / 1e-12)) = 41 midpoints.
        assert_eq!(r.evaluations, 2 + 41);
        assert!(bisection(&mut |x: f64| Ok(x * x + 1.0), -1.0, 1.0, 1e-6, 100).is_err());
    }
}
