//! Spherical-cap array: direct beam (thesis §3.2.1, eqs 3.1–3.9, Appendix A
//! eqs A.1–A.9) and the clipped-cosine integral reused for diffuse light
//! (eqs 3.13–3.16, A.10–A.17).
//!
//! All functions here work on the *unit sphere*: multiply areas by `r²`.
//!
//! The central quantity is
//!
//! ```text
//! F(a, β) = ∫_{-π}^{π} ∫_0^a max(0, sinβ cosφ sin²θ + cosβ sinθ cosθ) dθ dφ     (A.1)/(Iηr²)
//! ```
//!
//! i.e. the area of the cap's lit part projected onto the plane normal to the
//! light direction, so that the direct power is `P = I η r² F(a, β_s)`.

use crate::quadrature::{integrate, integrate_partitioned};
use std::f64::consts::{FRAC_PI_2, PI};

/// The four lighting cases of Appendix A.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LightingCase {
    /// Case 1, `β ≤ π/2 − a`: the whole cap is lit (eq A.2).
    FullyLit,
    /// Case 2, `π/2 − a < β ≤ π/2`: a segment on the far side is dark (eqs A.3–A.7).
    FarSideDark,
    /// Case 3, `π/2 < β < π/2 + a`: only a segment on the Sun side is lit (eqs A.8–A.9).
    NearSideLit,
    /// Case 4, `β ≥ π/2 + a`: nothing is lit.
    Dark,
}

/// Classify `(a, β)` into the Appendix A cases. The case-4 boundary
/// `β = π/2 + a` (where `F = 0` in both neighbouring formulas) is put in case 4.
pub fn lighting_case(a: f64, beta: f64) -> LightingCase {
    if beta <= FRAC_PI_2 - a {
        LightingCase::FullyLit
    } else if beta <= FRAC_PI_2 {
        LightingCase::FarSideDark
    } else if beta < FRAC_PI_2 + a {
        LightingCase::NearSideLit
    } else {
        LightingCase::Dark
    }
}

/// `cos φa = cot a cot β` (eq A.3), clamped to `[-1, 1]`.
#[inline]
fn cos_phi_a(sa: f64, ca: f64, sb: f64, cb: f64) -> f64 {
    ((ca * cb) / (sa * sb)).clamp(-1.0, 1.0)
}

/// `(cos φa, sin φa, π − φa)` computed without cancellation:
/// `1 ± cos φa = ∓cos(β ± a)/(sin a sin β)`, so
/// `sin²φa = −cos(β + a) cos(β − a)/(sin a sin β)²`, and `π − φa = atan2(sin φa, −cos φa)`.
/// (`acos` near ±1 would lose half the digits close to the case boundaries.)
#[inline]
fn phi_a_parts(a: f64, beta: f64, sa: f64, ca: f64, sb: f64, cb: f64) -> (f64, f64, f64) {
    let c = cos_phi_a(sa, ca, sb, cb);
    let s2 = -(beta + a).cos() * (beta - a).cos();
    let s = if s2 > 0.0 { (s2.sqrt() / (sa * sb)).min(1.0) } else { 0.0 };
    (c, s, s.atan2(-c))
}

/// `φa = arccos(cot a cot β)` (eq A.3). The rim point at azimuth `π − φa`
/// is where the terminator crosses the cap edge.
pub fn phi_a(a: f64, beta: f64) -> f64 {
    let (sa, ca) = a.sin_cos();
    let (sb, cb) = beta.sin_cos();
    PI - phi_a_parts(a, beta, sa, ca, sb, cb).2
}

/// Closed form of `F(a, β)` (derived in README §2; it equals eqs A.2, A.7 and
/// A.9 after integrating their 1-D remainder by parts):
///
/// ```text
/// case 1:      F = π sin²a cosβ                                         (A.2)
/// cases 2, 3:  F = (π − φa) sin²a cosβ − sinβ sinφa sin a cos a
///                  + atan2(sinβ sinφa sin a, cos a)
/// case 4:      F = 0
/// ```
///
/// `a ∈ (0, π/2]`, `β ∈ [0, π]`.
#[inline]
pub fn projected_lit_area(a: f64, beta: f64) -> f64 {
    let (sa, ca) = a.sin_cos();
    let (sb, cb) = beta.sin_cos();
    match lighting_case(a, beta) {
        LightingCase::FullyLit => PI * sa * sa * cb,
        LightingCase::Dark => 0.0,
        _ => {
            let (_, spa, u) = phi_a_parts(a, beta, sa, ca, sb, cb);
            let x = sb * spa;
            (u * sa * sa * cb - x * sa * ca + (x * sa).atan2(ca)).max(0.0)
        }
    }
}

/// The 1-D remainder integral of eqs A.7 and A.9,
/// `∫ cosφ · arctan(cotβ · secφ) dφ` over `[lo, hi]`, by adaptive Gauss–Kronrod.
pub fn remainder_integral(beta: f64, lo: f64, hi: f64, rel_tol: f64) -> f64 {
    let cotb = beta.cos() / beta.sin();
    let r = integrate(
        |phi: f64| {
            let c = phi.cos();
            // cosφ·arctan(k/cosφ) → 0 as cosφ → 0; avoid 0·inf.
            if c == 0.0 {
                0.0
            } else {
                c * (cotb / c).atan()
            }
        },
        lo,
        hi,
        rel_tol,
        1e-15,
        200,
    );
    r.value
}

/// `F(a, β)` evaluated as printed in Appendix A, with the remaining 1-D
/// integral done by adaptive quadrature. The printed eqs A.7 and A.9 contain
/// a typo (`φ3 = π + φa` where `π − φa` is needed, see README §5); this is the
/// corrected form:
///
/// ```text
/// case 2 (A.7): F = ½[ 2 sinβ sinφa (a − ½ sin2a) + 2 cosβ ((π − φa) sin²a + φa)
///                      − sinβ ∫_{π−φa}^{π+φa} cosφ arctan(cotβ secφ) dφ ]
/// case 3 (A.9): F = ½[ 2 sinβ sinφa (a − ½ sin2a) − 2 (π − φa) cosβ cos²a
///                      + sinβ ∫_{−π+φa}^{π−φa} cosφ arctan(cotβ secφ) dφ ]
/// ```
pub fn projected_lit_area_appendix(a: f64, beta: f64, rel_tol: f64) -> f64 {
    let (sa, ca) = a.sin_cos();
    let (sb, cb) = beta.sin_cos();
    match lighting_case(a, beta) {
        LightingCase::FullyLit => PI * sa * sa * cb,
        LightingCase::Dark => 0.0,
        LightingCase::FarSideDark => {
            let (_, spa, u) = phi_a_parts(a, beta, sa, ca, sb, cb);
            let phia = PI - u;
            let j = remainder_integral(beta, PI - phia, PI + phia, rel_tol);
            0.5 * (2.0 * sb * spa * (a - 0.5 * (2.0 * a).sin()) + 2.0 * cb * ((PI - phia) * sa * sa + phia) - sb * j)
        }
        LightingCase::NearSideLit => {
            let (_, spa, u) = phi_a_parts(a, beta, sa, ca, sb, cb);
            let phia = PI - u;
            let j = remainder_integral(beta, -PI + phia, PI - phia, rel_tol);
            0.5 * (2.0 * sb * spa * (a - 0.5 * (2.0 * a).sin()) - 2.0 * (PI - phia) * cb * ca * ca + sb * j)
        }
    }
}

/// Area of the lit part of the cap surface, unit sphere (not projected).
///
/// ```text
/// case 1: 2π(1 − cos a)
/// case 2: 2π − 2(π − φa) cos a − 2 asin(sinβ sinφa)
/// case 3: 2 asin(sinβ sinφa) − 2(π − φa) cos a
/// case 4: 0
/// ```
/// (derived in README §2; evaluated in the equivalent form
/// `2 atan2(sin a sinβ sinφa, −cosβ) − 2(π − φa) cos a` for cases 2–3)
/// ```text
/// ```
pub fn lit_surface_area(a: f64, beta: f64) -> f64 {
    let (sa, ca) = a.sin_cos();
    let (sb, cb) = beta.sin_cos();
    match lighting_case(a, beta) {
        LightingCase::FullyLit => 2.0 * PI * (1.0 - ca),
        LightingCase::Dark => 0.0,
        _ => {
            // case 2: 2π − 2(π − φa) cos a − 2 asin(sinβ sinφa)
            // case 3: 2 asin(sinβ sinφa) − 2(π − φa) cos a
            // Both equal 2 atan2(sin a sinβ sinφa, −cosβ) − 2(π − φa) cos a, using
            // cos(asin(sinβ sinφa)) = |cosβ|/sin a (avoids asin near 1 at β = π/2).
            let (_, spa, u) = phi_a_parts(a, beta, sa, ca, sb, cb);
            let v = 2.0 * (sa * sb * spa).atan2(-cb) - 2.0 * u * ca;
            v.clamp(0.0, 2.0 * PI * (1.0 - ca))
        }
    }
}

/// Cap surface area on the unit sphere, `2π(1 − cos a)` (eq 3.3).
pub fn surface_area(a: f64) -> f64 {
    // 1 − cos a = 2 sin²(a/2), accurate for small a.
    4.0 * PI * (0.5 * a).sin().powi(2)
}

/// Brute-force reference: 2-D adaptive Gauss–Kronrod quadrature of
/// `∫_{-π}^{π}∫_0^a max(0, n·s) sinθ dθ dφ` in spherical coordinates
/// (eqs 3.2, 3.6; `n·s` from eqs 3.4–3.5). No analytic lit boundary is used:
///
/// * inner (θ): `n·s` is sampled at `n_init + 1` equally spaced points on
///   `[0, a]`; every sampled sign change is located by bisection and the
///   interval is split there, so each piece is integrated smoothly;
/// * outer (φ, using evenness `2∫_0^π`): the inner result is sampled at
///   `n_init + 1` points and the end of its support is located by bisection;
///   the rest is adaptive.
///
/// Slow; for validation only.
pub fn projected_lit_area_bruteforce(a: f64, beta: f64, rel_tol: f64, n_init: usize) -> f64 {
    bruteforce_2d(a, beta, rel_tol, n_init, |dot, st| dot.max(0.0) * st)
}

/// Brute-force reference for [`lit_surface_area`] (indicator of `n·s > 0`
/// times `sinθ`), same scheme as [`projected_lit_area_bruteforce`].
pub fn lit_surface_area_bruteforce(a: f64, beta: f64, rel_tol: f64, n_init: usize) -> f64 {
    bruteforce_2d(a, beta, rel_tol, n_init, |dot, st| if dot > 0.0 { st } else { 0.0 })
}

/// Bisect a sign change of `f` on `[lo, hi]` (`pred(lo) != pred(hi)`).
fn bisect<P: Fn(f64) -> bool>(mut lo: f64, mut hi: f64, iters: usize, pred: P) -> f64 {
    let plo = pred(lo);
    for _ in 0..iters {
        let m = 0.5 * (lo + hi);
        if !(m > lo && m < hi) {
            break;
        }
        if pred(m) == plo {
            lo = m;
        } else {
            hi = m;
        }
    }
    0.5 * (lo + hi)
}

/// Whether `t` is one of the uniform sample points `a k / n` (0 < k < n).
fn cuts_is_sample(t: f64, a: f64, n: usize) -> bool {
    (1..n).any(|k| a * k as f64 / n as f64 == t)
}

fn bruteforce_2d<W: Fn(f64, f64) -> f64 + Copy>(a: f64, beta: f64, rel_tol: f64, n_init: usize, w: W) -> f64 {
    let (sb, cb) = beta.sin_cos();
    let n = n_init.max(2);
    let inner = |phi: f64, abs_tol: f64| -> f64 {
        let cp = phi.cos();
        let dot = |th: f64| {
            let (st, ct) = th.sin_cos();
            sb * cp * st + cb * ct
        };
        // Breakpoints at the sampled sign changes of n·s.
        let mut cuts = vec![0.0];
        let mut prev = 0.0;
        for k in 1..=n {
            let th = a * k as f64 / n as f64;
            if (dot(prev) > 0.0) != (dot(th) > 0.0) {
                cuts.push(bisect(prev, th, 80, |t| dot(t) > 0.0));
            }
            cuts.push(th);
            prev = th;
        }
        // n·s = R sin(θ + δ) has at most one zero on [0, a ≤ π/2]; integrate
        // each sign-constant piece adaptively from a single panel.
        cuts.retain(|&t| t == 0.0 || t == a || !cuts_is_sample(t, a, n));
        cuts.windows(2)
            .map(|p| {
                integrate(
                    |th: f64| {
                        let (st, ct) = th.sin_cos();
                        w(sb * cp * st + cb * ct, st)
                    },
                    p[0],
                    p[1],
                    0.0,
                    abs_tol,
                    2000,
                )
                .value
            })
            .sum()
    };
    let outer = |abs_inner: f64, rel: f64| -> f64 {
        // End of the support of the inner integral in φ ∈ [0, π].
        let positive = |p: f64| inner(p, abs_inner) > 0.0;
        let samples: Vec<bool> = (0..=n).map(|k| positive(PI * k as f64 / n as f64)).collect();
        if !samples.iter().any(|&s| s) {
            return 0.0;
        }
        let mut end = PI;
        for k in 0..n {
            if samples[k] && !samples[k + 1] {
                end = bisect(PI * k as f64 / n as f64, PI * (k + 1) as f64 / n as f64, 55, positive);
                break;
            }
        }
        2.0 * integrate_partitioned(|p| inner(p, abs_inner), 0.0, end, n, rel, 1e-300, 20_000).value
    };
    let rough = outer(1e-10, 1e-4);
    if rough == 0.0 {
        return 0.0;
    }
    outer(1e-2 * rel_tol * rough / PI, rel_tol)
}
