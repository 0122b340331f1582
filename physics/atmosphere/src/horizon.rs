//! The Sun seen from altitude: horizon dip, visible fraction of the solar disc, and the slant-path
//! airmass of a spherical atmosphere for an elevated observer.
//!
//! The thesis evaluates the clear-sky model with the sea-level airmass fits of eq 2.42 / Table 2.4
//! and sets the irradiance to zero at true elevation 0°. From `h` = 6 km the geometric horizon lies
//! `δ = arccos(R/(R + h))` ≈ 2.49° below the horizontal, and the beam near it crosses a long
//! path through the lower atmosphere. This module supplies (the thesis is silent on all of it):
//!
//! * [`horizon_dip`]: `δ = arccos(R_e/(R_e + h))` with the effective Earth radius
//!   `R_e = R/(1 − k)` (terrestrial refraction coefficient `k`, 0 for the geometric horizon; the
//!   standard-refraction value 0.13 gives the navigators' `1.76′ √h[m]` dip);
//! * [`disc_visible_fraction`]: area fraction of the solar disc (angular radius
//!   [`SOLAR_ANGULAR_RADIUS`]) above the horizon, so that the direct beam vanishes continuously
//!   as the disc sets;
//! * [`slant_column`] / [`relative_airmass`]: the column `∫ρ ds` along a straight ray from the
//!   observer at zenith angle `Z` (which may exceed 90°: the ray then descends to its tangent
//!   radius `r_t = (R_e + h) sin Z` and rises again), divided by the vertical column above `h`.
//!   With the parametrisation `r² = r_t² + x²`, `ds = dx` and the integrand is smooth (no
//!   `1/√` singularity at the tangent point); steps are sized so the altitude changes by at most
//!   a quarter of the profile's scale height.
//! * [`refraction_bending`] / [`apparent_zenith`] (option): first-order astronomical refraction
//!   along the straight reference ray through the ISA (Gladstone–Dale refractivity ∝ density),
//!   within 4 % of Bennett's formula above 2° at sea level and 11 % low at the horizon (real rays
//!   curve into the denser air); from 6 km the grazing ray is bent by 0.86°, so the refracted Sun
//!   stays visible to a true elevation of −3.35°.
//!
//! Profiles ([`Species`]): ISA density ([`crate::air::isa_density`], layers to 84.85 km) for
//! Rayleigh scattering and the mixed gases; exponential profiles for aerosol (the 6.63 km scale
//! height implied by eq 2.63) and water vapour (the clear-sky parameter, 2 km by default); ozone
//! as a thin shell at 22 km.

use crate::air::isa_density;

/// Mean Earth radius, m.
pub const EARTH_RADIUS_M: f64 = 6_371_000.0;
/// Apparent angular radius of the Sun at 1 AU, rad (959.63″).
pub const SOLAR_ANGULAR_RADIUS: f64 = 959.63 / 3600.0 * std::f64::consts::PI / 180.0;
/// Standard terrestrial refraction coefficient (ratio of the ray's curvature to the Earth's).
pub const STANDARD_REFRACTION_COEFFICIENT: f64 = 0.13;
/// Top of the integrated atmosphere, m (ISA tabulated to 84.85 km; above 80 km < 1e-5 of the column).
pub const ATMOSPHERE_TOP_M: f64 = 84_000.0;
/// Height of the thin ozone shell, m.
pub const OZONE_SHELL_HEIGHT_M: f64 = 22_000.0;
/// Aerosol extinction scale height implied by eq 2.63 (`ln γ550` falls 0.15078 per km), m.
pub const AEROSOL_SCALE_HEIGHT_M: f64 = 1000.0 / 0.15078;

/// Horizon dip below the horizontal (rad) for an observer at `altitude_m`, with terrestrial
/// refraction coefficient `k` (0: geometric): `arccos(R_e/(R_e + h))`, `R_e = R/(1 − k)`.
pub fn horizon_dip(altitude_m: f64, k: f64) -> f64 {
    let re = EARTH_RADIUS_M / (1.0 - k);
    let h = altitude_m.max(0.0);
    // acos(1/(1+u)) = atan(√(u(2+u))), u = h/R_e: accurate for small h.
    let u = h / re;
    (u * (2.0 + u)).sqrt().atan()
}

/// Fraction (0…1) of the solar disc of angular radius `radius` whose centre is `x` (rad) above
/// the horizon line: the circular-segment area, `1/2 + (θ + sinθ cosθ)/π` with `sinθ = x/radius`.
pub fn disc_visible_fraction(x: f64, radius: f64) -> f64 {
    if x >= radius {
        1.0
    } else if x <= -radius {
        0.0
    } else {
        let s = x / radius;
        let th = s.asin();
        0.5 + (th + s * (1.0 - s * s).sqrt()) / std::f64::consts::PI
    }
}

/// Extinction profiles along the slant path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Species {
    /// ISA density (Rayleigh scattering, uniformly mixed gases).
    Air,
    /// `exp(−z/H)` with scale height `H` (m): aerosol, water vapour.
    Exponential { scale_height_m: f64 },
    /// Thin shell at `OZONE_SHELL_HEIGHT_M`.
    OzoneShell,
}

/// Straight ray from radius `r0` at zenith angle `zenith` (rad): tangent radius and the start
/// coordinate `x0 = r0 cos Z` (distance along the ray is `x − x0`, `r² = r_t² + x²`).
fn ray(r0: f64, zenith: f64) -> (f64, f64) {
    let (s, c) = zenith.sin_cos();
    (r0 * s.abs(), r0 * c)
}

/// Column `∫ f(z) ds` (m × profile units) along the straight ray leaving altitude `altitude_m` at
/// zenith angle `zenith` (rad, may exceed π/2), in an atmosphere of effective Earth radius
/// `R/(1 − k)`; `None` if the ray meets the ground.
pub fn slant_column(species: Species, altitude_m: f64, zenith: f64, k: f64) -> Option<f64> {
    let re = EARTH_RADIUS_M / (1.0 - k);
    let r0 = re + altitude_m;
    let (rt, x0) = ray(r0, zenith);
    if x0 < 0.0 && rt <= re {
        return None;
    }
    match species {
        Species::OzoneShell => {
            let rs = re + OZONE_SHELL_HEIGHT_M;
            if altitude_m >= OZONE_SHELL_HEIGHT_M {
                return Some(0.0);
            }
            // One crossing (observer inside the shell); ds/dz at the shell = r / √(r² − r_t²).
            Some(rs / (rs * rs - rt * rt).sqrt())
        }
        Species::Air | Species::Exponential { .. } => {
            let (f, h_scale): (Box<dyn Fn(f64) -> f64>, f64) = match species {
                Species::Air => (Box::new(isa_density), 6000.0),
                Species::Exponential { scale_height_m } => {
                    (Box::new(move |z: f64| (-z / scale_height_m).exp()), scale_height_m)
                }
                Species::OzoneShell => unreachable!(),
            };
            let rtop = re + ATMOSPHERE_TOP_M;
            let x1 = (rtop * rtop - rt * rt).max(0.0).sqrt();
            let alt = |x: f64| (rt * rt + x * x).sqrt() - re;
            // Two-point Gauss–Legendre on steps with altitude change ≤ H/4 (dz/dx = |x|/r).
            let g = 0.5 / 3f64.sqrt();
            let mut sum = 0.0;
            let mut x = x0;
            let mut n = 0;
            while x < x1 && n < 200_000 {
                let r = (rt * rt + x * x).sqrt();
                let dx = (0.25 * h_scale * r / x.abs().max(1.0)).min(20_000.0).min(x1 - x).max(1e-3);
                let m = x + 0.5 * dx;
                sum += 0.5 * dx * (f(alt(m - g * dx)) + f(alt(m + g * dx)));
                x += dx;
                n += 1;
            }
            Some(sum)
        }
    }
}

/// Relative airmass: [`slant_column`] divided by the vertical column above the observer
/// (1 at the zenith); `None` if the ray meets the ground.
pub fn relative_airmass(species: Species, altitude_m: f64, zenith: f64, k: f64) -> Option<f64> {
    let v = slant_column(species, altitude_m, 0.0, k)?;
    slant_column(species, altitude_m, zenith, k).map(|s| if v > 0.0 { s / v } else { 1.0 })
}

/// Refractivity `n − 1` of air at ISA sea-level density (visible light, ~550 nm).
pub const SEA_LEVEL_REFRACTIVITY: f64 = 2.77e-4;

/// Astronomical refraction (rad) accumulated along the ray that leaves the observer at altitude
/// `altitude_m` at **apparent** zenith angle `apparent_zenith`, to first order in the refractivity:
/// the ray's curvature is `|dn/dz| sinθ / n` (θ the local zenith angle of the ray,
/// `sinθ = r_t/r` on the straight reference ray), `n − 1 = SEA_LEVEL_REFRACTIVITY · ρ/ρ_ISA(0)`
/// (Gladstone–Dale), so the bending is `∫ (n₀ − 1)/ρ₀ |dρ/dz| (r_t/r) ds` over the ISA profile.
/// `None` if the ray meets the ground. The true zenith of the source is `Z_a + bending`.
pub fn refraction_bending(altitude_m: f64, apparent_zenith: f64) -> Option<f64> {
    let r0 = EARTH_RADIUS_M + altitude_m;
    let (rt, x0) = ray(r0, apparent_zenith);
    if x0 < 0.0 && rt <= EARTH_RADIUS_M {
        return None;
    }
    let rho0 = isa_density(0.0);
    let rtop = EARTH_RADIUS_M + ATMOSPHERE_TOP_M;
    let x1 = (rtop * rtop - rt * rt).max(0.0).sqrt();
    let slope = |z: f64| {
        let d = 5.0;
        (isa_density((z - d).max(0.0)) - isa_density(z + d)) / (2.0 * d)
    };
    let g = 0.5 / 3f64.sqrt();
    let (mut x, mut sum, mut n) = (x0, 0.0, 0);
    let f = |x: f64| {
        let r = (rt * rt + x * x).sqrt();
        slope(r - EARTH_RADIUS_M) * rt / r
    };
    while x < x1 && n < 200_000 {
        let r = (rt * rt + x * x).sqrt();
        let dx = (0.25 * 6000.0 * r / x.abs().max(1.0)).min(20_000.0).min(x1 - x).max(1e-3);
        let m = x + 0.5 * dx;
        sum += 0.5 * dx * (f(m - g * dx) + f(m + g * dx));
        x += dx;
        n += 1;
    }
    Some(SEA_LEVEL_REFRACTIVITY / rho0 * sum)
}

/// Largest apparent zenith (rad) whose ray clears the ground from `altitude_m`: `π/2 + dip`.
pub fn grazing_apparent_zenith(altitude_m: f64) -> f64 {
    std::f64::consts::FRAC_PI_2 + horizon_dip(altitude_m, 0.0) - 1e-9
}

/// Apparent zenith (rad) of a source at true zenith `true_zenith` seen from `altitude_m` with the
/// refraction of [`refraction_bending`] (`Z_t = Z_a + bending(Z_a)`, solved by bisection), or
/// `None` if even the grazing ray's source lies above `true_zenith`… i.e. the source is below the
/// refracted horizon.
pub fn apparent_zenith(altitude_m: f64, true_zenith: f64) -> Option<f64> {
    let zg = grazing_apparent_zenith(altitude_m);
    let t = |za: f64| za + refraction_bending(altitude_m, za).unwrap_or(0.0);
    if true_zenith > t(zg) {
        return None;
    }
    let (mut lo, mut hi) = ((true_zenith - 0.05).max(0.0), true_zenith.min(zg));
    if t(lo) > true_zenith {
        lo = 0.0;
    }
    for _ in 0..40 {
        let m = 0.5 * (lo + hi);
        if t(m) < true_zenith {
            lo = m
        } else {
            hi = m
        }
    }
    Some(0.5 * (lo + hi))
}

/// Largest true zenith (rad) visible from `altitude_m`: `π/2 + dip`, plus the grazing ray's
/// bending if `refracted`.
pub fn true_zenith_limit(altitude_m: f64, refracted: bool) -> f64 {
    let zg = grazing_apparent_zenith(altitude_m);
    if refracted {
        zg + refraction_bending(altitude_m, zg).unwrap_or(0.0)
    } else {
        zg
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    /// Kasten & Young (1989) airmass, Z in degrees (ISO 1962 atmosphere, sea level).
    fn kasten_young(z_deg: f64) -> f64 {
        1.0 / (z_deg.to_radians().cos() + 0.50572 * (96.07995 - z_deg).powf(-1.6364))
    }

    #[test]
    fn dip_formula_and_navigators_rule() {
        // Geometric dip: 1.93′ √h (h in m) within 1 %; with k = 0.13 the geometric value times
        // √(1 − k), within 3 % of the navigators' 1.76′ √h (Bowditch, which implies k ≈ 0.17).
        for h in [10.0f64, 1000.0, 6000.0] {
            let g = horizon_dip(h, 0.0).to_degrees() * 60.0;
            let r = horizon_dip(h, STANDARD_REFRACTION_COEFFICIENT).to_degrees() * 60.0;
            assert!((g / (1.93 * h.sqrt()) - 1.0).abs() < 0.01, "{h}: {g}");
            assert!((r / (g * (1.0 - STANDARD_REFRACTION_COEFFICIENT).sqrt()) - 1.0).abs() < 1e-3, "{h}: {r}");
            assert!((r / (1.76 * h.sqrt()) - 1.0).abs() < 0.03, "{h}: {r}");
        }
        let d = horizon_dip(6000.0, 0.0);
        assert!((d - (EARTH_RADIUS_M / (EARTH_RADIUS_M + 6000.0)).acos()).abs() < 1e-12);
        assert!((d.to_degrees() - 2.487).abs() < 0.002, "{}", d.to_degrees());
    }

    #[test]
    fn disc_fraction_is_continuous_and_symmetric() {
        let r = SOLAR_ANGULAR_RADIUS;
        assert_eq!(disc_visible_fraction(-r, r), 0.0);
        assert_eq!(disc_visible_fraction(r, r), 1.0);
        assert!((disc_visible_fraction(0.0, r) - 0.5).abs() < 1e-15);
        for x in [0.1, 0.5, 0.9] {
            assert!((disc_visible_fraction(x * r, r) + disc_visible_fraction(-x * r, r) - 1.0).abs() < 1e-14);
        }
        // Near the limb the fraction grows as (4√2/3π) u^1.5, u = 1 + x/r.
        let u: f64 = 1e-4;
        let f = disc_visible_fraction((u - 1.0) * r, r);
        assert!((f / (4.0 * 2f64.sqrt() / (3.0 * std::f64::consts::PI) * u.powf(1.5)) - 1.0).abs() < 1e-3);
    }

    #[test]
    fn sea_level_airmass_against_kasten_young_1989() {
        // KY89 fits the refracted ISO atmosphere; the straight-ray integral agrees within 0.3 %
        // to Z = 75°, 0.5 % at 80°, 1.5 % at 85°; at the horizon the refraction coefficient 0.13 brings the
        // straight ray's 35.5 to within 5 % of KY's 38.09 (real rays bend more at the ground).
        for z in [0.0f64, 30.0, 60.0, 75.0, 80.0] {
            let m = relative_airmass(Species::Air, 0.0, z.to_radians(), 0.0).unwrap();
            let tol = if z < 80.0 { 3e-3 } else { 5e-3 };
            assert!((m / kasten_young(z) - 1.0).abs() < tol, "Z {z}: {m} vs {}", kasten_young(z));
        }
        let m85 = relative_airmass(Species::Air, 0.0, 85f64.to_radians(), 0.0).unwrap();
        assert!((m85 / kasten_young(85.0) - 1.0).abs() < 0.015, "{m85}");
        let m90 = relative_airmass(Species::Air, 0.0, FRAC_PI_2 - 1e-9, 0.0).unwrap();
        assert!((33.0..37.0).contains(&m90), "{m90}");
        let m90r = relative_airmass(Species::Air, 0.0, FRAC_PI_2 - 1e-9, STANDARD_REFRACTION_COEFFICIENT).unwrap();
        assert!((m90r / 38.09 - 1.0).abs() < 0.05, "{m90r}");
    }

    #[test]
    fn slant_integral_cross_checks() {
        // Exponential atmosphere, flat-Earth limit at moderate Z: sec Z.
        let sp = Species::Exponential { scale_height_m: 2000.0 };
        for z in [0.0f64, 40.0, 60.0] {
            let m = relative_airmass(sp, 6000.0, z.to_radians(), 0.0).unwrap();
            assert!((m * z.to_radians().cos() - 1.0).abs() < 2e-3, "{z}: {m}");
        }
        // Exponential atmosphere at the horizontal: Chapman asymptote √(π r/(2H)) (1 + H/(8r)…).
        let h = 8000.0;
        let m = relative_airmass(Species::Exponential { scale_height_m: h }, 0.0, FRAC_PI_2, 0.0).unwrap();
        let r = EARTH_RADIUS_M;
        let chapman = (std::f64::consts::PI * r / (2.0 * h)).sqrt() * (1.0 + h / (8.0 * r));
        assert!((m / chapman - 1.0).abs() < 2e-3, "{m} vs {chapman}");
        // Ozone shell: the airmass of a shell at 22 km is finite at the horizon.
        let mo = relative_airmass(Species::OzoneShell, 6000.0, FRAC_PI_2, 0.0).unwrap();
        assert!(
            (mo - 1.0 / (1.0 - ((EARTH_RADIUS_M + 6000.0) / (EARTH_RADIUS_M + 22_000.0)).powi(2)).sqrt()).abs() < 1e-9
        );
    }

    #[test]
    fn from_6km_the_beam_reaches_below_the_horizontal_until_the_dip() {
        let d = horizon_dip(6000.0, 0.0);
        let m0 = relative_airmass(Species::Air, 6000.0, FRAC_PI_2, 0.0).unwrap();
        let m1 = relative_airmass(Species::Air, 6000.0, FRAC_PI_2 + 0.5 * d, 0.0).unwrap();
        let m2 = relative_airmass(Species::Air, 6000.0, FRAC_PI_2 + d - 1e-6, 0.0).unwrap();
        assert!(m0 < m1 && m1 < m2, "{m0} {m1} {m2}");
        assert!(relative_airmass(Species::Air, 6000.0, FRAC_PI_2 + d + 1e-6, 0.0).is_none());
        // Grazing the ground: the far half equals the sea-level horizontal column and the
        // near half is almost as large, so M ≈ 2 × 35 × ρ-column(0)/ρ-column(6 km).
        let col = |h: f64| slant_column(Species::Air, h, 0.0, 0.0).unwrap();
        let ratio = col(0.0) / col(6000.0);
        assert!(m2 > 1.5 * 33.0 * ratio && m2 < 2.0 * 37.0 * ratio, "{m2} ratio {ratio}");
        // Straight-ray airmass from 6 km agrees with the 6 km → ∞ column of a sea-level ray at
        // Z = 90° via the tangent-point construction (same geometry, two routes).
        let far = slant_column(Species::Air, 0.0, FRAC_PI_2, 0.0).unwrap();
        let full = slant_column(Species::Air, 6000.0, FRAC_PI_2 + d - 1e-9, 0.0).unwrap();
        assert!(full > far && full < 2.0 * far);
    }

    #[test]
    fn refraction_at_sea_level_against_bennett_and_from_6km() {
        // Bennett (1982): R = 1/tan(h + 7.31/(h + 4.4)) arcmin at apparent elevation h (deg),
        // 1010 hPa / 10 °C; ISA sea level is 1013 hPa / 15 °C (factor 0.985).
        let bennett = |h: f64| 1.0 / (h + 7.31 / (h + 4.4)).to_radians().tan() * (1013.25 / 1010.0) * (283.0 / 288.15);
        for (h, tol) in [(45.0, 0.04), (10.0, 0.04), (2.0, 0.06), (0.0, 0.12)] {
            eprintln!(
                "h {h}: {:.3}′ (Bennett {:.3}′)",
                refraction_bending(0.0, (90.0f64 - h).to_radians()).unwrap().to_degrees() * 60.0,
                bennett(h)
            );
            let r = refraction_bending(0.0, (90.0f64 - h).to_radians()).unwrap().to_degrees() * 60.0;
            assert!((r / bennett(h) - 1.0).abs() < tol, "h {h}: {r}′ vs {}′", bennett(h));
        }
        // From 6 km: less at the horizontal (thinner air), most along the grazing ray (through
        // the dense lower air twice).
        let r90 = refraction_bending(6000.0, FRAC_PI_2).unwrap();
        let rg = refraction_bending(6000.0, grazing_apparent_zenith(6000.0)).unwrap();
        let r0 = refraction_bending(0.0, FRAC_PI_2).unwrap();
        assert!(r90 < r0 && rg > r0 && rg < 2.2 * r0, "{r90} {rg} {r0}");
        // Apparent zenith inverts the bending; the refracted horizon is lower than the geometric.
        let za = apparent_zenith(6000.0, FRAC_PI_2 + 0.03).unwrap();
        assert!((za + refraction_bending(6000.0, za).unwrap() - (FRAC_PI_2 + 0.03)).abs() < 1e-9);
        assert!(true_zenith_limit(6000.0, true) > true_zenith_limit(6000.0, false));
        assert!(apparent_zenith(6000.0, true_zenith_limit(6000.0, true) + 1e-6).is_none());
    }
}
