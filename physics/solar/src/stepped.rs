//! Stepped array (thesis §3.3): a central spherical cap of half-angle `a_c`
//! plus `N` flat annular treads normal to the array axis, each shadowed by
//! the riser at its inner edge (eqs 3.17–3.27).
//!
//! # Step geometry (not given numerically in the thesis; derived here)
//!
//! The treads "step along the surface of the aerostat to approximate a
//! sphere". Nodes are placed on the sphere at equal arc length between the
//! cap rim and the array edge,
//!
//! ```text
//! θ_j = a_c + (j − 1)(a − a_c)/N,   j = 1 … N+1,
//! ρ_j = r sin θ_j  (radius from the axis),   z_j = r cos θ_j  (height),
//! ```
//!
//! and tread `i` (i = 1 … N) is the annulus `ρ_i ≤ ρ ≤ ρ_{i+1}`, so that
//! the projected areas telescope to eq 3.17 for any layout.
//!
//! * [`StepLayout::OuterEdgeOnSphere`] (default): the riser at `ρ_i` drops
//!   from node `j = i` (the cap rim for i = 1) to tread `i`, whose outer edge
//!   is node `i+1`. Depth `d_i = z_i − z_{i+1} = r (cos θ_i − cos θ_{i+1})`.
//!   Every tread has a riser, matching the `N` shadow terms of eq 3.27 and
//!   Fig 3.4, and the staircase lies inside the sphere, so no part of the
//!   structure can shade the central cap.
//! * [`StepLayout::InnerEdgeOnSphere`]: each tread's inner edge is the node,
//!   the staircase lies outside the sphere; `d_1 = 0` and
//!   `d_i = z_{i−1} − z_i` for i ≥ 2 (the shading of the cap by protruding
//!   treads when β_s > π/2 is ignored).

use std::f64::consts::{FRAC_PI_2, PI};

/// Where each flat tread touches the sphere (see module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StepLayout {
    /// Tread outer edges on the sphere; riser depth `r(cos θ_i − cos θ_{i+1})`.
    #[default]
    OuterEdgeOnSphere,
    /// Tread inner edges on the sphere; `d_1 = 0`, `d_i = r(cos θ_{i−1} − cos θ_i)`.
    InnerEdgeOnSphere,
}

/// One annular tread.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// Inner radius `r_i` (m).
    pub inner_radius_m: f64,
    /// Outer radius `r_{i+1}` (m).
    pub outer_radius_m: f64,
    /// Depth `d_i` of the riser at the inner edge (m).
    pub depth_m: f64,
    /// Tread area `A_r,i = π(r_{i+1}² − r_i²)` (m²).
    pub area_m2: f64,
}

/// Build the `n` treads between cap rim `a_c` and array edge `a` on a sphere of radius `r`.
pub fn build_steps(r: f64, a: f64, a_c: f64, n: usize, layout: StepLayout) -> Vec<Step> {
    let theta = |j: usize| a_c + (j as f64 - 1.0) * (a - a_c) / n as f64;
    (1..=n)
        .map(|i| {
            let (t_i, t_next) = (theta(i), theta(i + 1));
            let ri = r * t_i.sin();
            let ro = r * t_next.sin();
            let depth = match layout {
                StepLayout::OuterEdgeOnSphere => r * (t_i.cos() - t_next.cos()),
                StepLayout::InnerEdgeOnSphere => {
                    if i == 1 {
                        0.0
                    } else {
                        r * (theta(i - 1).cos() - t_i.cos())
                    }
                }
            };
            // ro² − ri² = r² (sin t_next − sin t_i)(sin t_next + sin t_i)
            let area = PI * (ro - ri) * (ro + ri);
            Step { inner_radius_m: ri, outer_radius_m: ro, depth_m: depth, area_m2: area }
        })
        .collect()
}

/// Polar sector area of the shadow half-ellipse (semi-axes `r_i + l_i` along
/// the Sun line and `r_i` across it) from azimuth 0 to `φ ∈ [0, π/2]`, eq 3.22:
///
/// ```text
/// A(φ) = r_i (r_i + l_i)/2 · [ φ + arctan( l_i sin2φ / (2 r_i + l_i (1 − cos2φ)) ) ]
/// ```
///
/// (the printed `φ − arctan(−…)` is the same thing; `arctan` is the ordinary
/// principal value, the denominator is always positive). Equivalent to
/// `(ab/2)·arctan((a/b) tanφ)`.
#[inline]
pub fn ellipse_sector_area(ri: f64, li: f64, phi: f64) -> f64 {
    let (s2, c2) = (2.0 * phi).sin_cos();
    0.5 * ri * (ri + li) * (phi + (li * s2 / (2.0 * ri + li * (1.0 - c2))).atan())
}

/// Solve eq 3.25, `r_i (r_i + l_i) / sqrt(((r_i + l_i) sinφ0)² + (r_i cosφ0)²) = r_{i+1}`,
/// for `φ0 ∈ (0, π/2)` by safeguarded Newton–Raphson on the multiplied-out form
/// `f(φ) = (A sinφ)² + (B cosφ)² − (AB/R)²` (`A = r_i + l_i`, `B = r_i`,
/// `R = r_{i+1}`), `f' = (A² − B²) sin2φ`. `f` is increasing on `[0, π/2]`, the
/// bracket is kept and a Newton step leaving it is replaced by bisection.
/// Requires `B < R < A`.
pub fn phi0_newton(ri: f64, li: f64, r_next: f64) -> f64 {
    let (a, b) = (ri + li, ri);
    let target = (a * b / r_next).powi(2);
    let d = a * a - b * b;
    let f = |p: f64| {
        let s = p.sin();
        b * b + d * s * s - target
    };
    let (mut lo, mut hi) = (0.0_f64, FRAC_PI_2);
    let mut p = std::f64::consts::FRAC_PI_4;
    for _ in 0..60 {
        let fp = f(p);
        if fp == 0.0 {
            return p;
        }
        if fp < 0.0 {
            lo = p;
        } else {
            hi = p;
        }
        let dfp = d * (2.0 * p).sin();
        let mut next = p - fp / dfp;
        if !(next > lo && next < hi && next.is_finite()) {
            next = 0.5 * (lo + hi);
        }
        if (next - p).abs() <= 1e-15 * (1.0 + p.abs()) {
            return next;
        }
        p = next;
    }
    p
}

/// Closed-form root of eq 3.25 (for testing [`phi0_newton`]):
/// `sin²φ0 = B²(A² − R²) / (R²(A² − B²))`.
pub fn phi0_closed(ri: f64, li: f64, r_next: f64) -> f64 {
    let (a, b, r) = (ri + li, ri, r_next);
    ((b * b * (a * a - r * r)) / (r * r * (a * a - b * b))).sqrt().clamp(0.0, 1.0).asin()
}

/// Area of tread `i` in the shadow of riser `i`, eq 3.26:
///
/// ```text
/// A_s,i = (π/2) r_i l_i                                         l_i ≤ r_{i+1} − r_i
///       = 2[A(π/2) − A(φ0)] + φ0 r_{i+1}² − π r_i²/2           otherwise
/// ```
/// with `l_i = d_i tan β_s` (eq 3.20), A from eq 3.22 and φ0 from eq 3.25.
#[inline]
pub fn shadow_area(ri: f64, r_next: f64, li: f64) -> f64 {
    if !(li > 0.0) {
        return 0.0;
    }
    if li <= r_next - ri {
        return 0.5 * PI * ri * li;
    }
    let phi0 = if li.is_finite() { phi0_newton(ri, li, r_next) } else { (ri / r_next).asin() };
    2.0 * ellipse_tail_area(ri, li, phi0) + phi0 * r_next * r_next - 0.5 * PI * ri * ri
}

/// `A(π/2) − A(φ0)` of eq 3.23 in the cancellation-free form
/// `(ab/2)·arctan((b/a)·cotφ0)` (`a = r_i + l_i`, `b = r_i`), equal to the
/// difference of eq 3.22 values (tested) but accurate as `l_i → ∞`
/// (`β_s → π/2`), where it tends to `r_i² cotφ0 / 2`.
#[inline]
pub fn ellipse_tail_area(ri: f64, li: f64, phi0: f64) -> f64 {
    let (s, c) = phi0.sin_cos();
    if li.is_finite() {
        let a = ri + li;
        0.5 * a * ri * (ri * c).atan2(a * s)
    } else {
        0.5 * ri * ri * c / s
    }
}

/// Sum over treads of the unshadowed area `Σ (A_r,i − A_s,i)` at pointing
/// error `β` (m²), the bracket of eq 3.27. Zero for `β ≥ π/2` (treads face away).
pub fn unshadowed_area(steps: &[Step], beta: f64) -> f64 {
    if beta >= FRAC_PI_2 {
        return 0.0;
    }
    let t = beta.tan();
    steps
        .iter()
        .map(|s| {
            let l = s.depth_m * t;
            (s.area_m2 - shadow_area(s.inner_radius_m, s.outer_radius_m, l)).max(0.0)
        })
        .sum()
}
