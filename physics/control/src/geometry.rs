//! Pointing geometry of the aerostat (thesis 4.4): Sun vector, aerostat local axes (ALA) from the
//! tether vector, pointing vector from the actuation angles, exact inverse (actuation angles that
//! point the array at the Sun), the small-angle forms of eqs 4.22–4.28, and the body frame used by
//! the SolarArray and Thermal FMUs.
//!
//! # Frames and sign conventions
//! * Global axes (4.4.1): x North, y West, z up.
//! * Sun: eqs 4.1–4.2, `s = [cos α cos ε, sin α cos ε, sin ε]` with `α = 2π − α_s` (α_s clockwise
//!   from North).
//! * ALA (4.4.2): `R = R_y(θy) R_x(θx)` takes the global axes onto the ALA; its columns are
//!   `p0, e0, a` (eqs 4.4–4.9). θx, θy from eqs 4.6–4.7; θy is evaluated as `atan2(a_x, a_z)`,
//!   which equals eq 4.7 wherever eq 4.7 is defined and stays defined for any a.
//! * Azimuth actuation θa: right-handed rotation of e0 about a (eq 4.10). With a vertical tether
//!   θa is the global α of p, i.e. `θa = 2π − (compass azimuth)`.
//! * Elevation actuation θe: the elevation of p above the plane normal to a, **positive towards a**
//!   (like ε_p in eq 4.12): `p = (e × a) cos θe + a sin θe`. Eq 4.11 as printed rotates `e × a`
//!   about `+e`, and `e × (e × a) = −a`, so the printed form gives `p = (e × a) cos θe − a sin θe`
//!   (positive θe would point the array away from the top of the tether). Our θe is the printed
//!   one with its sign changed; the small-angle eqs 4.20–4.24 (written for the printed sign) hold
//!   with `Δθe(4.20) = −Δθe`. [`pointing_vector_eq_4_11_printed`] keeps the printed form.
//! * Body frame (coupling.md): `z_b = p` (array axis), `y_b = e` (elevation axis), `x_b = e × p`
//!   (the direction p moves when θe decreases).
//!
//! # Thesis garbles found (PDF extraction or typos)
//! * Eq 4.8: the third component of e0 is `sin θx cos θy` (printed `cos θx sin θy`, which is not
//!   orthogonal to a).
//! * Eq 4.23: the last component of C2 is `a_x(e_z p_x − e_x p_z) − a_y(e_y p_z − e_z p_y)`
//!   (printed `+ e_z p_y`); C2 = a × (e × p).
//! * Eq 4.25: the third component is `Δθx p_y − Δθy p_x` (printed `p_z`); with `p_x` it yields
//!   eq 4.27 as printed.
//! * Eq 4.28 lost its fraction bar: `Δα = (sin αp Δε − Δθx) / (cos αp (cot εp − Δε))`.
//!
//! # Gimbal lock and wrap-around
//! At θe = ±90° the array axis is along ±a and θa is undetermined. [`exact_actuation_near`] then
//! keeps the reference (previous or measured) azimuth. Everywhere it returns, of the two exact
//! solutions `(θa, θe)` and `(θa + π, π − θe)` (the elevation axis turns through 360°, 2.3), the one
//! whose azimuth is nearer the reference when `allow_over_top` is set, and the azimuth unwrapped to
//! lie within π of the reference (no 360° jump when α_s wraps through North).

use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// A 3-vector in the global axes unless stated otherwise; the vector arithmetic, the angle
/// wrapping (to (−π, π]) and Rodrigues' rotation (eq 4.3) are the physics core's.
pub use physics_core::vec3::{add, angle_between, cross, dot, norm, normalize, rodrigues, scale, sub, V3};
pub use physics_core::{unwrap_near, wrap_pi};

/// Sun unit vector in the global axes from the solar azimuth α_s (clockwise from North) and
/// elevation ε_s (eqs 4.1–4.2).
pub fn sun_vector(azimuth_s: f64, elevation_s: f64) -> V3 {
    let alpha = TAU - azimuth_s;
    let (sa, ca) = alpha.sin_cos();
    let (se, ce) = elevation_s.sin_cos();
    [ca * ce, sa * ce, se]
}

/// Inverse of [`sun_vector`]: (compass azimuth in [0, 2π), elevation).
pub fn compass_angles(v: V3) -> (f64, f64) {
    let v = normalize(v);
    let az = (-v[1]).atan2(v[0]).rem_euclid(TAU);
    (az, v[2].clamp(-1.0, 1.0).asin())
}

/// Global azimuth α_p (anticlockwise from North about z) and elevation ε_p of a direction (eq 4.12).
pub fn direction_angles(p: V3) -> (f64, f64) {
    let p = normalize(p);
    (p[1].atan2(p[0]), p[2].clamp(-1.0, 1.0).asin())
}

/// Tether vector (unit, pointing up the uppermost segment) inclined by `inclination` from the
/// vertical towards the compass azimuth `lean_azimuth` (clockwise from North; π = leaning South,
/// i.e. the aerostat is South of the anchor).
pub fn tether_vector(inclination: f64, lean_azimuth: f64) -> V3 {
    let (si, ci) = inclination.sin_cos();
    let (sa, ca) = lean_azimuth.sin_cos();
    [si * ca, -si * sa, ci]
}

/// The aerostat local axes (4.4.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalAxes {
    /// Rotation about global x (eq 4.6).
    pub theta_x: f64,
    /// Rotation about global y (eq 4.7).
    pub theta_y: f64,
    /// Tether (azimuth) axis a, unit (eq 4.5).
    pub a: V3,
    /// Elevation axis at θa = 0 (eq 4.8, corrected).
    pub e0: V3,
    /// Pointing vector at θa = θe = 0 (eq 4.9).
    pub p0: V3,
}

impl LocalAxes {
    /// ALA from a tether vector (any length > 0).
    pub fn from_tether(a: V3) -> Self {
        let a = normalize(a);
        let theta_x = -a[1].clamp(-1.0, 1.0).asin(); // eq 4.6
                                                     // eq 4.7: arcsin(a_x/√(1−a_y²)) = arccos(a_z/√(1−a_y²)); atan2 covers every quadrant.
        let theta_y = a[0].atan2(a[2]);
        Self::from_angles(theta_x, theta_y)
    }

    /// ALA from the two rotations (eqs 4.5, 4.8, 4.9).
    pub fn from_angles(theta_x: f64, theta_y: f64) -> Self {
        let (sx, cx) = theta_x.sin_cos();
        let (sy, cy) = theta_y.sin_cos();
        let a = [cx * sy, -sx, cx * cy]; // eq 4.5
        let e0 = [sx * sy, cx, sx * cy]; // eq 4.8 (third component corrected)
        let p0 = cross(e0, a); // eq 4.9
        LocalAxes { theta_x, theta_y, a, e0, p0 }
    }

    /// Components of a global vector in the ALA (p0, e0, a).
    pub fn to_local(&self, v: V3) -> V3 {
        [dot(v, self.p0), dot(v, self.e0), dot(v, self.a)]
    }

    /// Global vector from ALA components.
    pub fn to_global(&self, l: V3) -> V3 {
        add(add(scale(self.p0, l[0]), scale(self.e0, l[1])), scale(self.a, l[2]))
    }

    /// Elevation axis e after the azimuth rotation θa (eq 4.10).
    pub fn elevation_axis(&self, theta_a: f64) -> V3 {
        rodrigues(self.e0, self.a, theta_a)
    }

    /// Pointing vector p for the actuation angles (eq 4.11 with θe positive towards a; see the
    /// module notes).
    pub fn pointing_vector(&self, theta_a: f64, theta_e: f64) -> V3 {
        let e = self.elevation_axis(theta_a);
        let h = cross(e, self.a);
        let (s, c) = theta_e.sin_cos();
        add(scale(h, c), scale(self.a, s))
    }

    /// The body frame for the actuation angles: `[x_b, y_b, z_b]` = `[e × p, e, p]`.
    pub fn body_frame(&self, theta_a: f64, theta_e: f64) -> [V3; 3] {
        let e = self.elevation_axis(theta_a);
        let p = self.pointing_vector(theta_a, theta_e);
        [cross(e, p), e, p]
    }
}

/// Eq 4.11 exactly as printed: `p = (e×a) cos θe + (e×(e×a)) sin θe + (1 − cos θe)(e·(e×a)) e`,
/// i.e. the right-handed rotation of `e × a` about e (`= pointing_vector(θa, −θe)`).
pub fn pointing_vector_eq_4_11_printed(axes: &LocalAxes, theta_a: f64, theta_e: f64) -> V3 {
    let e = axes.elevation_axis(theta_a);
    let ea = cross(e, axes.a);
    let (s, c) = theta_e.sin_cos();
    add(add(scale(ea, c), scale(cross(e, ea), s)), scale(e, (1.0 - c) * dot(e, ea)))
}

/// A pair of actuation angles (rad).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Actuation {
    pub azimuth: f64,
    pub elevation: f64,
}

/// Cosine of the elevation below which the azimuth counts as undetermined (gimbal lock).
pub const GIMBAL_LOCK_EPS: f64 = 1e-12;

/// Principal exact solution of `p(θa, θe) = s`: θe ∈ [−π/2, π/2], θa ∈ (−π, π]
/// (θa = 0 at gimbal lock).
pub fn exact_actuation(axes: &LocalAxes, s: V3) -> Actuation {
    let l = axes.to_local(normalize(s));
    let h = (l[0] * l[0] + l[1] * l[1]).sqrt();
    let elevation = l[2].atan2(h);
    let azimuth = if h < GIMBAL_LOCK_EPS { 0.0 } else { l[1].atan2(l[0]) };
    Actuation { azimuth, elevation }
}

/// Exact solution of `p(θa, θe) = s` near a reference orientation (the previous demand or the
/// measured angles): at gimbal lock the reference azimuth is kept; with `allow_over_top` the
/// branch `(θa + π, π − θe)` is taken when its azimuth is nearer the reference; the azimuth is
/// unwrapped to within π of the reference and the elevation to within π of the reference elevation.
pub fn exact_actuation_near(axes: &LocalAxes, s: V3, reference: Actuation, allow_over_top: bool) -> Actuation {
    let l = axes.to_local(normalize(s));
    let h = (l[0] * l[0] + l[1] * l[1]).sqrt();
    if h < GIMBAL_LOCK_EPS {
        // p = ±a whatever θa: hold the reference azimuth.
        let el = if l[2] >= 0.0 { FRAC_PI_2 } else { -FRAC_PI_2 };
        return Actuation { azimuth: reference.azimuth, elevation: unwrap_near(el, reference.elevation) };
    }
    let az = unwrap_near(l[1].atan2(l[0]), reference.azimuth);
    let el = l[2].atan2(h);
    let mut best = Actuation { azimuth: az, elevation: unwrap_near(el, reference.elevation) };
    if allow_over_top {
        let az2 = unwrap_near(az + PI, reference.azimuth);
        if (az2 - reference.azimuth).abs() < (az - reference.azimuth).abs() {
            best = Actuation { azimuth: az2, elevation: unwrap_near(PI - el, reference.elevation) };
        }
    }
    best
}

/// The vectors C1, C2, C3 of eqs 4.22–4.23: `C1 = e × p`, `C2 = a × (e × p)`, `C3 = a × p`.
pub fn c_vectors(a: V3, e: V3, p: V3) -> (V3, V3, V3) {
    let c1 = cross(e, p);
    (c1, cross(a, c1), cross(a, p))
}

/// Eq 4.24: first-order change of p for actuation increments, with Δθe in the printed sign
/// convention of eq 4.20 (right-handed about e).
pub fn delta_p_eq_4_24(a: V3, e: V3, p: V3, d_theta_a: f64, d_theta_e_printed: f64) -> V3 {
    let (c1, c2, c3) = c_vectors(a, e, p);
    add(scale(c1, d_theta_e_printed), scale(add(scale(c2, d_theta_e_printed), c3), d_theta_a))
}

/// Eq 4.17: change of a direction with global angles (αp, εp) for increments (Δα, Δε), to second
/// order as printed.
pub fn delta_p_eq_4_17(alpha_p: f64, eps_p: f64, d_alpha: f64, d_eps: f64) -> V3 {
    let (sa, ca) = alpha_p.sin_cos();
    let (se, ce) = eps_p.sin_cos();
    [
        sa * se * d_alpha * d_eps - ca * se * d_eps - ce * sa * d_alpha,
        ca * ce * d_alpha - sa * se * d_eps - ca * se * d_alpha * d_eps,
        ce * d_eps,
    ]
}

/// First-order actuation increments (Δθa, Δθe, our sign) that move p by the global-angle
/// increments (Δα, Δε): eqs 4.17 and 4.24 equated, linear terms, solved by least squares
/// (the 3×2 system is consistent to first order).
pub fn small_angle_actuation_increment(axes: &LocalAxes, at: Actuation, d_alpha: f64, d_eps: f64) -> Actuation {
    let e = axes.elevation_axis(at.azimuth);
    let p = axes.pointing_vector(at.azimuth, at.elevation);
    let (ap, ep) = direction_angles(p);
    let dp = delta_p_eq_4_17(ap, ep, d_alpha, d_eps);
    let (c1, _, c3) = c_vectors(axes.a, e, p);
    // dp ≈ c1 Δθe' + c3 Δθa with Δθe' = −Δθe.
    let (m11, m12, m22) = (dot(c3, c3), dot(c3, c1), dot(c1, c1));
    let (r1, r2) = (dot(c3, dp), dot(c1, dp));
    let det = m11 * m22 - m12 * m12;
    let da = (r1 * m22 - r2 * m12) / det;
    let de_printed = (m11 * r2 - m12 * r1) / det;
    Actuation { azimuth: da, elevation: -de_printed }
}

/// Eq 4.25 (third component corrected): p after the small tether rotations Δθx (about global x)
/// then Δθy (about global y), to the order printed.
pub fn tether_disturbed_p_eq_4_25(p: V3, d_theta_x: f64, d_theta_y: f64) -> V3 {
    add(p, [d_theta_y * (d_theta_x * p[1] + p[2]), -d_theta_x * p[2], d_theta_x * p[1] - d_theta_y * p[0]])
}

/// Eqs 4.27–4.28: the changes (Δα, Δε) of the pointing direction (αp, εp) caused by the tether
/// rotations (Δθx, Δθy). For `sin εp = 0` eq 4.28's second case (−Δθx Δθy) is returned.
pub fn tether_disturbance_eq_4_27_4_28(alpha_p: f64, eps_p: f64, d_theta_x: f64, d_theta_y: f64) -> (f64, f64) {
    let (sa, ca) = alpha_p.sin_cos();
    let d_eps = d_theta_x * sa - d_theta_y * ca; // eq 4.27
    let d_alpha = if eps_p.sin().abs() < 1e-12 {
        -d_theta_x * d_theta_y
    } else {
        (sa * d_eps - d_theta_x) / (ca * (1.0 / eps_p.tan() - d_eps)) // eq 4.28
    };
    (d_alpha, d_eps)
}

/// Downward vertical in the global axes.
pub const DOWN: V3 = [0.0, 0.0, -1.0];

/// Body-frame quantities for the SolarArray and Thermal FMUs.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct BodyView {
    /// Array axis p in the global axes.
    pub pointing: V3,
    /// Sun unit vector in the body frame.
    pub sun_body: V3,
    /// Downward vertical in the body frame.
    pub ground_body: V3,
    /// Pointing error β_s: angle between p and s.
    pub beta_s: f64,
    /// Ground angle β_g: angle between p and the downward vertical.
    pub beta_g: f64,
}

/// Body-frame Sun and ground directions and the angles β_s, β_g for the measured actuation angles.
pub fn body_view(axes: &LocalAxes, at: Actuation, s: V3) -> BodyView {
    let s = normalize(s);
    let [xb, yb, zb] = axes.body_frame(at.azimuth, at.elevation);
    let to_body = |v: V3| [dot(v, xb), dot(v, yb), dot(v, zb)];
    BodyView {
        pointing: zb,
        sun_body: to_body(s),
        ground_body: to_body(DOWN),
        beta_s: angle_between(zb, s),
        beta_g: angle_between(zb, DOWN),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic uniform generator (SplitMix64).
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.next()
        }
        fn unit(&mut self) -> V3 {
            loop {
                let v = [self.range(-1.0, 1.0), self.range(-1.0, 1.0), self.range(-1.0, 1.0)];
                let n = norm(v);
                if n > 0.1 && n <= 1.0 {
                    return scale(v, 1.0 / n);
                }
            }
        }
        /// Tether vector in the upper hemisphere, inclination up to 80°.
        fn tether(&mut self) -> V3 {
            tether_vector(self.range(0.0, 80f64.to_radians()), self.range(0.0, TAU))
        }
    }

    fn close(a: V3, b: V3, tol: f64) -> bool {
        norm(sub(a, b)) <= tol
    }

    #[test]
    fn sun_vector_eqs_4_1_4_2() {
        // South at 60°: x = −cos 60, y = 0, z = sin 60; West at 0°: +y.
        assert!(close(sun_vector(PI, 60f64.to_radians()), [-0.5, 0.0, 3f64.sqrt() / 2.0], 1e-15));
        assert!(close(sun_vector(1.5 * PI, 0.0), [0.0, 1.0, 0.0], 1e-15));
        assert!(close(sun_vector(0.5 * PI, 0.0), [0.0, -1.0, 0.0], 1e-15));
        let (az, el) = compass_angles(sun_vector(2.0, 0.3));
        assert!((az - 2.0).abs() < 1e-14 && (el - 0.3).abs() < 1e-14);
    }

    #[test]
    fn local_axes_are_orthonormal_and_reproduce_a() {
        let mut rng = Rng(1);
        for _ in 0..1000 {
            let a = rng.unit();
            let ax = LocalAxes::from_tether(a);
            assert!(close(ax.a, a, 1e-14), "{a:?} {:?}", ax.a);
            assert!(
                dot(ax.a, ax.e0).abs() < 1e-15 && dot(ax.a, ax.p0).abs() < 1e-15 && dot(ax.e0, ax.p0).abs() < 1e-15
            );
            assert!((norm(ax.e0) - 1.0).abs() < 1e-15 && (norm(ax.p0) - 1.0).abs() < 1e-15);
            // right-handed (p0, e0, a)
            assert!(close(cross(ax.p0, ax.e0), ax.a, 1e-14));
            // eq 4.7 both forms agree with the atan2 form for a_z > 0
            if a[2] > 0.0 {
                let c = (1.0 - a[1] * a[1]).sqrt();
                assert!(((a[0] / c).asin() - ax.theta_y).abs() < 1e-9);
                assert!(((a[2] / c).clamp(-1.0, 1.0).acos() - ax.theta_y.abs()).abs() < 1e-7);
            }
        }
        // Vertical tether: ALA = global axes.
        let v = LocalAxes::from_tether([0.0, 0.0, 1.0]);
        assert!(close(v.p0, [1.0, 0.0, 0.0], 1e-15) && close(v.e0, [0.0, 1.0, 0.0], 1e-15));
    }

    #[test]
    fn pointing_vector_conventions() {
        let v = LocalAxes::from_tether([0.0, 0.0, 1.0]);
        // θa = α (anticlockwise from North), θe = ε (towards a).
        let p = v.pointing_vector(0.7, 0.4);
        let (ap, ep) = direction_angles(p);
        assert!((ap - 0.7).abs() < 1e-14 && (ep - 0.4).abs() < 1e-14);
        // Printed eq 4.11 is the same with θe negated, for any tether.
        let mut rng = Rng(2);
        for _ in 0..200 {
            let ax = LocalAxes::from_tether(rng.tether());
            let (ta, te) = (rng.range(-PI, PI), rng.range(-PI, PI));
            assert!(close(pointing_vector_eq_4_11_printed(&ax, ta, te), ax.pointing_vector(ta, -te), 1e-14));
            // p ⊥ e, unit
            let e = ax.elevation_axis(ta);
            let p = ax.pointing_vector(ta, te);
            assert!(dot(p, e).abs() < 1e-15 && (norm(p) - 1.0).abs() < 1e-15);
            // body frame right-handed, orthonormal
            let [x, y, z] = ax.body_frame(ta, te);
            assert!(close(cross(x, y), z, 1e-14));
        }
    }

    /// Must-show: for random tether vectors and Sun directions the exact actuation angles give
    /// p = s to 1e-12 (both branches, with and without a reference).
    #[test]
    fn exact_actuation_points_at_the_sun_to_1e_12() {
        let mut rng = Rng(3);
        let mut worst: f64 = 0.0;
        for _ in 0..100_000 {
            let ax = LocalAxes::from_tether(rng.tether());
            let s = rng.unit();
            let r = Actuation { azimuth: rng.range(-20.0, 20.0), elevation: rng.range(-7.0, 7.0) };
            for sol in
                [exact_actuation(&ax, s), exact_actuation_near(&ax, s, r, false), exact_actuation_near(&ax, s, r, true)]
            {
                let p = ax.pointing_vector(sol.azimuth, sol.elevation);
                worst = worst.max(norm(sub(p, s)));
            }
            let n = exact_actuation_near(&ax, s, r, true);
            assert!((n.azimuth - r.azimuth).abs() <= PI + 1e-12);
            assert!((n.elevation - r.elevation).abs() <= PI + 1e-12);
        }
        println!("max |p - s| over 100000 random cases x 3 solutions: {worst:.3e}");
        assert!(worst < 1e-12, "{worst}");
    }

    #[test]
    fn gimbal_lock_keeps_reference_azimuth_and_over_top_branch_minimises_azimuth_move() {
        let ax = LocalAxes::from_tether(tether_vector(0.3, 1.0));
        let r = Actuation { azimuth: 12.0, elevation: 0.5 };
        let sol = exact_actuation_near(&ax, ax.a, r, true);
        assert_eq!(sol.azimuth, 12.0);
        assert!((sol.elevation - FRAC_PI_2).abs() < 1e-15);
        assert!(close(ax.pointing_vector(sol.azimuth, sol.elevation), ax.a, 1e-15));
        // Sun just past the axis on the far side: over the top needs almost no azimuth move.
        let s = ax.pointing_vector(r.azimuth + PI, 1.5);
        let over = exact_actuation_near(&ax, s, r, true);
        let under = exact_actuation_near(&ax, s, r, false);
        assert!((over.azimuth - r.azimuth).abs() < 1e-12, "{over:?}");
        assert!((over.elevation - (PI - 1.5)).abs() < 1e-12);
        assert!(((under.azimuth - r.azimuth).abs() - PI).abs() < 1e-9);
        // Wrap-around: a reference at 3 turns gives a demand within π of it.
        let s2 = ax.pointing_vector(0.1, 0.2);
        let w = exact_actuation_near(&ax, s2, Actuation { azimuth: 6.0 * PI, elevation: 0.0 }, false);
        assert!((w.azimuth - (6.0 * PI + 0.1)).abs() < 1e-12);
    }

    /// Must-show: eq 4.24 agrees with the exact rotations to first order — the residual shrinks
    /// as δ² (×~100 for δ/10).
    #[test]
    fn eq_4_24_agrees_to_first_order() {
        let mut rng = Rng(4);
        let mut worst_ratio: f64 = 0.0;
        for _ in 0..2000 {
            let ax = LocalAxes::from_tether(rng.tether());
            let (ta, te) = (rng.range(-PI, PI), rng.range(-1.4, 1.4));
            let (ua, ue) = (rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
            let e = ax.elevation_axis(ta);
            let p = ax.pointing_vector(ta, te);
            let resid = |d: f64| {
                let exact = sub(ax.pointing_vector(ta + ua * d, te + ue * d), p);
                let lin = delta_p_eq_4_24(ax.a, e, p, ua * d, -ue * d);
                norm(sub(exact, lin))
            };
            let (r1, r2) = (resid(1e-3), resid(1e-4));
            assert!(r1 < 2e-6, "{r1}");
            worst_ratio = worst_ratio.max(r2 / r1);
            // and the residual is small relative to the step itself
            let step = norm(sub(ax.pointing_vector(ta + ua * 1e-3, te + ue * 1e-3), p));
            if step > 1e-5 {
                assert!(r1 / step < 2e-3, "{r1} vs {step}");
            }
        }
        println!("eq 4.24: residual(δ/10)/residual(δ) worst {worst_ratio:.4} (second order: 0.01)");
        assert!(worst_ratio < 0.0105, "{worst_ratio}");
    }

    /// The first-order inverse of eqs 4.17/4.24 agrees with the exact inverse to first order.
    #[test]
    fn small_angle_inverse_agrees_with_exact_inverse_to_first_order() {
        let mut rng = Rng(5);
        let mut worst: f64 = 0.0;
        for _ in 0..2000 {
            let ax = LocalAxes::from_tether(rng.tether());
            let at = Actuation { azimuth: rng.range(-PI, PI), elevation: rng.range(-1.2, 1.2) };
            let p = ax.pointing_vector(at.azimuth, at.elevation);
            let (ap, ep) = direction_angles(p);
            if ep.abs() > 1.3 {
                continue;
            }
            let (ua, ue) = (rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
            let f = |d: f64| {
                let s = [
                    (ap + ua * d).cos() * (ep + ue * d).cos(),
                    (ap + ua * d).sin() * (ep + ue * d).cos(),
                    (ep + ue * d).sin(),
                ];
                let ex = exact_actuation_near(&ax, s, at, false);
                let sm = small_angle_actuation_increment(&ax, at, ua * d, ue * d);
                ((ex.azimuth - at.azimuth) - sm.azimuth).abs() + ((ex.elevation - at.elevation) - sm.elevation).abs()
            };
            let (r1, r2) = (f(1e-3), f(1e-4));
            if r1 > 1e-13 {
                worst = worst.max(r2 / r1);
            }
        }
        println!("small-angle inverse: residual ratio worst {worst:.4}");
        assert!(worst < 0.0105, "{worst}");
    }

    /// Must-show: eqs 4.27–4.28 agree to first order with the exact rotations they linearise
    /// (p rotated by Δθx about global x, then Δθy about global y), and eq 4.25 with them.
    #[test]
    fn eqs_4_25_4_27_4_28_agree_to_first_order() {
        let mut rng = Rng(6);
        let mut worst: f64 = 0.0;
        let mut n = 0;
        while n < 2000 {
            let (ap, ep) = (rng.range(-PI, PI), rng.range(-1.3, 1.3));
            if ap.cos().abs() < 0.2 || ep.sin().abs() < 0.2 {
                continue;
            }
            n += 1;
            let p = [ap.cos() * ep.cos(), ap.sin() * ep.cos(), ep.sin()];
            let (ux, uy) = (rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
            let f = |d: f64| {
                let (dx, dy) = (ux * d, uy * d);
                let pd = rodrigues(rodrigues(p, [1.0, 0.0, 0.0], dx), [0.0, 1.0, 0.0], dy);
                let (a2, e2) = direction_angles(pd);
                let (da, de) = tether_disturbance_eq_4_27_4_28(ap, ep, dx, dy);
                let lin = tether_disturbed_p_eq_4_25(p, dx, dy);
                (wrap_pi(a2 - ap) - da).abs() + ((e2 - ep) - de).abs() + norm(sub(pd, lin)) * 1e-3
            };
            let (r1, r2) = (f(1e-3), f(1e-4));
            worst = worst.max(r2 / r1);
        }
        println!("eqs 4.27-4.28: residual ratio worst {worst:.4}");
        assert!(worst < 0.0105, "{worst}");
    }

    #[test]
    fn body_view_angles() {
        let mut rng = Rng(7);
        for _ in 0..500 {
            let ax = LocalAxes::from_tether(rng.tether());
            let at = Actuation { azimuth: rng.range(-PI, PI), elevation: rng.range(-PI, PI) };
            let s = rng.unit();
            let bv = body_view(&ax, at, s);
            assert!((bv.sun_body[2].clamp(-1.0, 1.0).acos() - bv.beta_s).abs() < 1e-7);
            assert!((bv.ground_body[2].clamp(-1.0, 1.0).acos() - bv.beta_g).abs() < 1e-7);
            assert!((norm(bv.sun_body) - 1.0).abs() < 1e-14 && (norm(bv.ground_body) - 1.0).abs() < 1e-14);
        }
        // Exact pointing: β_s = 0, Sun on +z_body; horizontal array: β_g = 90°.
        let ax = LocalAxes::from_tether([0.0, 0.0, 1.0]);
        let s = sun_vector(PI, 0.0);
        let bv = body_view(&ax, exact_actuation(&ax, s), s);
        assert!(bv.beta_s < 1e-15 && (bv.beta_g - FRAC_PI_2).abs() < 1e-15);
        assert!(close(bv.sun_body, [0.0, 0.0, 1.0], 1e-15));
    }
}
