//! Sun-tracking demands on the 1.81° tolerance (thesis 4.5.1, Table 4.1).
//!
//! In the limit condition (midsummer, tether inclined 27.47° South) the Sun passes (almost) over
//! the tether axis a. Tracking the exact solution of `p = s` would then need an azimuth rate
//! `v / d` (v the Sun's angular speed, d its closest distance from a), unbounded as d → 0. The
//! thesis only needs the pointing error within 1.81° (99.95 % of the irradiance), which bounds
//! the azimuth rate near `v / 1.81° ≈ 0.12 °/s` (Table 4.1).
//!
//! # How the demand is built ("virtual Sun")
//! Over a day the Sun runs on a small circle about the celestial pole P (`[cos φ, 0, sin φ]` at
//! latitude φ) at angular radius ρ_s = 90° − δ. Its closest distance from the tether axis a is
//! `σ = ρ_a − ρ_s` (ρ_a the angle between P and a), constant for a fixed tether. When
//! `|σ| < tol`, the azimuth demand is that of a virtual Sun at the same hour angle on the circle
//! of radius `ρ_v = ρ_s + (ρ_a ∓ tol − ρ_s) · exp(−(ξ / (5 sin tol))⁴)` (ξ the arc along the path
//! from the closest approach; the sign keeps the virtual path on the Sun's side of a, the pole
//! side when |σ| ≤ 1e-9 rad):
//! * at the pass the virtual Sun misses a by exactly the tolerance, so the demanded azimuth rate
//!   peaks at `v / sin(tol)` (v = Ω_E sin ρ_v; plus `v tan δ` from the curvature of the small
//!   circle: 1.4 % at midsummer) and the acceleration at `(3√3/8)(v / sin tol)²` (Table 4.1);
//! * the elevation demand is the elevation that brings p nearest to the real Sun for that
//!   azimuth, so the pointing error is at most the Sun's distance from the demanded great circle
//!   through a, itself at most the distance between the real and the virtual Sun, `tol − |σ|`;
//! * far from the pass (|ξ| ≳ 10 sin tol) the offset has faded out and the demand is exact;
//! * the tether's own motion is ignored in the pass geometry (it is in the exact part).
//!
//! When `|σ| ≥ tol` or the Sun is more than 90° from a, the demand is the exact solution.
//! The azimuth is unwrapped to within π of the reference (the measured azimuth), see
//! [`crate::geometry::exact_actuation_near`].

use crate::geometry::{
    add, angle_between, cross, dot, norm, normalize, scale, sub, unwrap_near, wrap_pi, Actuation, LocalAxes, V3,
};
use std::f64::consts::PI;

/// Earth's sidereal rotation rate (rad/s).
pub const EARTH_ROTATION_RATE: f64 = 7.292_115_9e-5;

/// Tracking tolerance of 4.5.1: 1.81° (99.95 % of the available irradiance).
pub const TRACKING_TOLERANCE: f64 = 1.81 * PI / 180.0;

/// Aerostat inertia about the tether axis (4.5.1), kg m².
pub const AEROSTAT_INERTIA: f64 = 3.21e7;

/// Mean Earth radius (m) of the horizon geometry (as the atmosphere crate's `horizon` module).
pub const EARTH_RADIUS_M: f64 = 6_371_000.0;
/// Apparent angular radius of the Sun (rad), 959.63″ at 1 AU.
pub const SOLAR_ANGULAR_RADIUS: f64 = 959.63 / 3600.0 * PI / 180.0;

/// True solar elevation (rad) at which the Sun's upper limb meets the geometric horizon seen from
/// `altitude_m`: `−(arccos(R/(R + h)) + R_sun)` (−2.752° at 6 km). Below it no direct light reaches
/// the aerostat (the Atmosphere's `sun_visible_fraction` is 0), so tracking stops; the thesis
/// stops at true elevation 0.
pub fn sun_visibility_elevation(altitude_m: f64) -> f64 {
    let u = altitude_m.max(0.0) / EARTH_RADIUS_M;
    -((u * (2.0 + u)).sqrt().atan() + SOLAR_ANGULAR_RADIUS)
}

/// Width of the super-Gaussian fade of the virtual-Sun offset, in units of sin(tol).
pub const FADE_WIDTH: f64 = 5.0;

/// Apparent velocity of the Sun direction s (global axes) at geodetic latitude φ: rotation about
/// the celestial pole `P = [cos φ, 0, sin φ]` at −Ω_E (east to west).
pub fn sun_velocity(s: V3, latitude: f64) -> V3 {
    let pole = [latitude.cos(), 0.0, latitude.sin()];
    let c = cross(pole, s);
    [-EARTH_ROTATION_RATE * c[0], -EARTH_ROTATION_RATE * c[1], -EARTH_ROTATION_RATE * c[2]]
}

/// A tracking demand and its diagnostics.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct TrackingDemand {
    /// Demanded actuation angles (azimuth unwrapped near the reference).
    pub demand: Actuation,
    /// The exact solution of p = s (same branch and unwrapping).
    pub exact: Actuation,
    /// Miss distance of the pass, sin d (projected), and the virtual one m.
    pub miss: f64,
    pub virtual_miss: f64,
    /// True when the virtual Sun is in use.
    pub modified: bool,
}

/// Celestial pole in the global axes at geodetic latitude φ: `[cos φ, 0, sin φ]`.
pub fn celestial_pole(latitude: f64) -> V3 {
    [latitude.cos(), 0.0, latitude.sin()]
}

/// Polar coordinates of a unit vector about the pole: (angular distance ρ from P, angle around P).
fn about_pole(pole: V3, v: V3) -> (f64, f64) {
    let (e1, e2) = pole_basis(pole);
    let rho = angle_between(pole, v);
    (rho, dot(v, e2).atan2(dot(v, e1)))
}

fn pole_basis(pole: V3) -> (V3, V3) {
    // e1: the upward vertical made normal to P (or North if P is vertical); e2 = P × e1.
    let z = [0.0, 0.0, 1.0];
    let t = sub(z, scale(pole, dot(z, pole)));
    let e1 = if norm(t) > 1e-9 { normalize(t) } else { [1.0, 0.0, 0.0] };
    (e1, cross(pole, e1))
}

/// Azimuth and elevation demands for the Sun s at the site latitude, on the tolerance `tol` (rad;
/// `tol <= 0` gives the exact solution). `reference` is normally the measured actuation.
pub fn tracking_demand(axes: &LocalAxes, s: V3, latitude: f64, tol: f64, reference: Actuation) -> TrackingDemand {
    let s = normalize(s);
    let exact = crate::geometry::exact_actuation_near(axes, s, reference, false);
    let mut out = TrackingDemand { demand: exact, exact, miss: f64::NAN, virtual_miss: f64::NAN, modified: false };
    let l = axes.to_local(s);
    if tol <= 0.0 || l[2] <= 0.0 {
        return out;
    }
    let pole = celestial_pole(latitude);
    let (rho_s, h_s) = about_pole(pole, s);
    let (rho_a, h_a) = about_pole(pole, axes.a);
    // Signed miss distance of the Sun's small circle from a (> 0: a on the equator side).
    let sigma = rho_a - rho_s;
    out.miss = sigma.abs();
    out.virtual_miss = sigma.abs();
    if sigma.abs() >= tol {
        return out;
    }
    // Tie-break: within 1e-9 rad of an exact overhead pass the virtual path goes on the pole side
    // (so round-off cannot flip it). A moving tether that carries σ through zero flips the side
    // once, which needs up to a half turn of azimuth — the cost of passing over the axis.
    let side = if sigma >= -1e-9 { 1.0 } else { -1.0 };
    // Along-path arc from the closest approach, and the fade of the offset.
    let xi = rho_s.sin() * wrap_pi(h_s - h_a);
    let fade = (-(xi / (FADE_WIDTH * tol.sin())).powi(4)).exp();
    let rho_v = rho_s + (rho_a - side * tol - rho_s) * fade;
    let (e1, e2) = pole_basis(pole);
    let around = add(scale(e1, h_s.cos()), scale(e2, h_s.sin()));
    let sv = add(scale(pole, rho_v.cos()), scale(around, rho_v.sin()));
    let lv = axes.to_local(sv);
    let az = unwrap_near(lv[1].atan2(lv[0]), reference.azimuth);
    // Elevation nearest the real Sun on the great circle through a at that azimuth.
    let hv = (lv[0] * lv[0] + lv[1] * lv[1]).sqrt();
    let h = (l[0] * lv[0] + l[1] * lv[1]) / hv;
    let el = unwrap_near(l[2].atan2(h), reference.elevation);
    out.demand = Actuation { azimuth: az, elevation: el };
    out.virtual_miss = (rho_a - rho_v).abs();
    out.modified = true;
    out
}

/// Table 4.1 recomputed analytically for a pass over the tether axis on the tolerance: the Sun's
/// angular speed `v` (rad/s) and the tolerance give the peak azimuth rate `v / sin tol`, the peak
/// acceleration `(3√3/8)(v / sin tol)²`, torque `J ω̇` (eq 4.29) and power `τ ω` (eq 4.30).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingRequirement {
    pub rate: f64,
    pub acceleration: f64,
    pub torque: f64,
    pub power: f64,
}

pub fn azimuth_requirement_for_pass(sun_speed: f64, tol: f64, inertia: f64) -> TrackingRequirement {
    let rate = sun_speed / tol.sin();
    let acceleration = 3.0 * 3f64.sqrt() / 8.0 * rate * rate;
    let torque = inertia * acceleration;
    TrackingRequirement { rate, acceleration, torque, power: torque * rate }
}

/// Requirement from a sampled demand (peak |rate|, |acceleration|, then eqs 4.29–4.30; the power
/// is the peak of |τ ω| over the samples).
pub fn requirement_from_series(t: &[f64], angle: &[f64], inertia: f64) -> TrackingRequirement {
    let n = t.len();
    let mut r = TrackingRequirement { rate: 0.0, acceleration: 0.0, torque: 0.0, power: 0.0 };
    for k in 1..n.saturating_sub(1) {
        let (h0, h1) = (t[k] - t[k - 1], t[k + 1] - t[k]);
        let w = (angle[k + 1] - angle[k - 1]) / (h0 + h1);
        let acc = 2.0 * ((angle[k + 1] - angle[k]) / h1 - (angle[k] - angle[k - 1]) / h0) / (h0 + h1);
        r.rate = r.rate.max(w.abs());
        r.acceleration = r.acceleration.max(acc.abs());
        r.power = r.power.max((inertia * acc * w).abs());
    }
    r.torque = inertia * r.acceleration;
    r
}

/// Unit vector of s's velocity projected into the plane normal to a (diagnostic).
pub fn path_direction(axes: &LocalAxes, s_dot: V3) -> V3 {
    let w = axes.to_local(s_dot);
    normalize([w[0], w[1], 0.0])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{angle_between, sun_vector, tether_vector, LocalAxes};

    /// A synthetic pass: the Sun on a small circle around the pole at latitude 50.93°, declination
    /// δ, tether pointing at the culmination point minus `miss` (rad) in elevation.
    fn pass(miss: f64, tol: f64) -> (Vec<f64>, Vec<f64>, f64) {
        let lat = 50.93f64.to_radians();
        let dec = 23.44f64.to_radians();
        let culmination = PI / 2.0 - lat + dec; // solar elevation at noon
        let incl = PI / 2.0 - culmination + miss;
        let axes = LocalAxes::from_tether(tether_vector(incl, PI));
        let mut t = vec![];
        let mut az = vec![];
        let mut worst_err: f64 = 0.0;
        let mut reference = Actuation { azimuth: 0.0, elevation: 0.0 };
        let mut first = true;
        for k in -3600..=3600 {
            let tk = k as f64 * 0.5;
            let h = EARTH_ROTATION_RATE * tk; // hour angle
                                              // equatorial → horizontal
            let (sd, cd) = dec.sin_cos();
            let (sl, cl) = lat.sin_cos();
            let el = (sl * sd + cl * cd * h.cos()).asin();
            let azs = (h.sin()).atan2(h.cos() * sl - sd / cd * cl) + PI; // from North, clockwise
            let s = sun_vector(azs, el);
            if first {
                reference = crate::geometry::exact_actuation(&axes, s);
                first = false;
            }
            let d = tracking_demand(&axes, s, lat, tol, reference);
            reference = d.demand;
            let p = axes.pointing_vector(d.demand.azimuth, d.demand.elevation);
            worst_err = worst_err.max(angle_between(p, s));
            t.push(tk);
            az.push(d.demand.azimuth);
        }
        (t, az, worst_err)
    }

    #[test]
    fn visibility_elevation_is_dip_plus_solar_radius() {
        let e = sun_visibility_elevation(6000.0);
        let dip = (EARTH_RADIUS_M / (EARTH_RADIUS_M + 6000.0)).acos();
        assert!((e + dip + SOLAR_ANGULAR_RADIUS).abs() < 1e-12);
        assert!((e.to_degrees() + 2.752).abs() < 0.001, "{}", e.to_degrees());
        assert!((sun_visibility_elevation(0.0) + SOLAR_ANGULAR_RADIUS).abs() < 1e-15);
    }

    #[test]
    fn sun_velocity_moves_the_noon_sun_west_at_earth_rate_times_cos_declination() {
        let lat = 50.93f64.to_radians();
        let dec = 23.44f64.to_radians();
        let s = sun_vector(PI, PI / 2.0 - lat + dec);
        let v = sun_velocity(s, lat);
        assert!(v[1] > 0.0 && v[0].abs() < 1e-18 && v[2].abs() < 1e-18);
        assert!((v[1] - EARTH_ROTATION_RATE * dec.cos()).abs() < 1e-12, "{v:?}");
    }

    #[test]
    fn overhead_pass_rate_is_bounded_by_sun_speed_over_tolerance_and_error_stays_within_tolerance() {
        let v = EARTH_ROTATION_RATE * 23.44f64.to_radians().cos();
        let req = azimuth_requirement_for_pass(v, TRACKING_TOLERANCE, AEROSTAT_INERTIA);
        for miss in [0.0, 0.02f64.to_radians(), 0.5f64.to_radians(), 1.0f64.to_radians()] {
            let (t, az, err) = pass(miss, TRACKING_TOLERANCE);
            let r = requirement_from_series(&t, &az, AEROSTAT_INERTIA);
            println!(
                "miss {:.2} deg: peak rate {:.4} deg/s (bound {:.4}), accel {:.3e} deg/s^2 (analytic {:.3e}), max pointing error {:.3} deg",
                miss.to_degrees(), r.rate.to_degrees(), req.rate.to_degrees(), r.acceleration.to_degrees(),
                req.acceleration.to_degrees(), err.to_degrees()
            );
            // The path is a small circle (geodesic curvature tan δ), which turns the virtual Sun's
            // direction by a further v tan δ.
            let bound = req.rate + v * 23.44f64.to_radians().tan();
            assert!(r.rate <= bound * 1.001, "{} > {}", r.rate, bound);
            assert!(err <= TRACKING_TOLERANCE * 1.001, "error {}", err.to_degrees());
            if miss < 0.1f64.to_radians() {
                assert!(r.rate > 0.97 * req.rate);
                assert!(
                    (r.acceleration / req.acceleration - 1.0).abs() < 0.25,
                    "{}",
                    r.acceleration / req.acceleration
                );
            }
        }
        // exact tracking for the overhead pass is far faster
        let (t, az, err) = pass(0.02f64.to_radians(), 0.0);
        let r = requirement_from_series(&t, &az, AEROSTAT_INERTIA);
        assert!(r.rate > 5.0 * req.rate && err < 1e-9);
    }

    #[test]
    fn table_4_1_azimuth_row_analytic() {
        // Table 4.1: 1.22e-1 deg/s, 1.67e-4 deg/s^2, 93.6 N m, 200 mW.
        let v = EARTH_ROTATION_RATE * 23.44f64.to_radians().cos();
        let r = azimuth_requirement_for_pass(v, TRACKING_TOLERANCE, AEROSTAT_INERTIA);
        println!(
            "Table 4.1 azimuth (analytic): {:.4} deg/s, {:.4e} deg/s^2, {:.1} N m, {:.0} mW",
            r.rate.to_degrees(),
            r.acceleration.to_degrees(),
            r.torque,
            r.power * 1e3
        );
        assert!((r.rate.to_degrees() - 0.122).abs() < 0.003);
        assert!((r.acceleration.to_degrees() / 1.67e-4 - 1.0).abs() < 0.03);
        assert!((r.torque / 93.6 - 1.0).abs() < 0.03);
        assert!((r.power / 0.2 - 1.0).abs() < 0.06);
    }
}
