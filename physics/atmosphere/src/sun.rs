//! Sun position: the PSA algorithm of Blanco-Muriel et al. (2001) with the
//! updated coefficients of Blanco, Milidonis & Bonanos (2020), plus an
//! optional refraction correction and the Sun unit vector of thesis
//! eqs 4.1–4.2.
//!
//! References
//! * M. Blanco-Muriel, D.C. Alarcón-Padilla, T. López-Moratalla, M. Lara-Coira,
//!   "Computing the solar vector", Solar Energy 70(5), 431–441, 2001
//!   (coefficients fitted for 1999–2015; thesis eq 2.38 is its mean anomaly).
//! * M.J. Blanco, K. Milidonis, A. Bonanos, "Updating the PSA sun position
//!   algorithm", Solar Energy 212, 339–341, 2020 (coefficients fitted for
//!   2020–2050, "PSA+"). The coefficients used by the PSA options because the target year is
//!   2026. (The [`crate::Environment`]'s default *algorithm* is NREL SPA, [`crate::spa`]: PSA,
//!   even with the corrections of [`sun_position_psa_corrected`], does not stay within 0.01° of
//!   SPA in azimuth in every year; see the README.)
//! * Saemundsson, Sky & Telescope 72, 70 (1986) / Meeus (1998) eq 16.4 for
//!   refraction (the same formula NREL SPA uses, Reda & Andreas 2004 eq 42).
//!
//! The PSA output is the *topocentric true* (geometric, unrefracted) zenith:
//! the parallax correction of PSA (Earth mean radius 6371.01 km, 1 AU =
//! 149 597 890 km) is applied to the zenith only; azimuth is unaffected.

use crate::time::days_since_j2000;
use physics_core::wrap_pi;
use std::f64::consts::{PI, TAU};

/// The 15 PSA coefficients in the order
/// `[Ω0, Ω1, L0, L1, g0, g1, l_sin_g, l_sin_2g, l_const, l_sin_Ω, ε0, ε1, ε_cos_Ω, gmst0, gmst1]`:
///
/// ```text
/// Ω  = c0 + c1 n
/// L  = c2 + c3 n                      (mean longitude)
/// g  = c4 + c5 n                      (mean anomaly, thesis eq 2.38 for PSA 2001)
/// l  = L + c6 sin g + c7 sin 2g + c8 + c9 sin Ω
/// ε  = c10 + c11 n + c12 cos Ω
/// GMST[h] = c13 + c14 n + UT[h]
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PsaCoefficients(pub [f64; 15]);

/// Original PSA coefficients (Blanco-Muriel et al. 2001), fitted for 1999–2015.
pub const PSA_2001: PsaCoefficients = PsaCoefficients([
    2.1429,
    -0.0010394594,
    4.8950630,
    0.017202791698,
    6.2400600,
    0.0172019699,
    0.03341607,
    0.00034894,
    -0.0001134,
    -0.0000203,
    0.4090928,
    -6.2140e-9,
    0.0000396,
    6.6974243242,
    0.0657098283,
]);

/// Updated "PSA+" coefficients (Blanco, Milidonis & Bonanos 2020, Solar Energy
/// 212), fitted for 2020–2050. Default of this crate.
pub const PSA_2020: PsaCoefficients = PsaCoefficients([
    2.267127827,
    -9.300339267e-4,
    4.895036035,
    1.720279602e-2,
    6.239468336,
    1.720200135e-2,
    3.338320972e-2,
    3.497596876e-4,
    -1.544353226e-4,
    -8.689729360e-6,
    4.090904909e-1,
    -6.213605399e-9,
    4.418094944e-5,
    6.697096103,
    6.570984737e-2,
]);

/// Earth mean radius used by PSA's parallax correction, km.
pub const PSA_EARTH_MEAN_RADIUS_KM: f64 = 6371.01;
/// Astronomical unit used by PSA's parallax correction, km.
pub const PSA_ASTRONOMICAL_UNIT_KM: f64 = 149_597_890.0;

/// Result of the Sun position computation. All angles in radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SunPosition {
    /// Azimuth α_s, measured clockwise from North, in [0, 2π).
    pub azimuth: f64,
    /// Topocentric true zenith angle (parallax-corrected, no refraction).
    pub zenith: f64,
    /// Topocentric true elevation ε_s = π/2 − zenith.
    pub elevation: f64,
    /// Declination δ.
    pub declination: f64,
    /// Local hour angle, wrapped to (−π, π].
    pub hour_angle: f64,
    /// Ecliptic longitude.
    pub ecliptic_longitude: f64,
}

/// Which Sun-position algorithm the [`crate::Environment`] uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SunAlgorithm {
    /// PSA (Blanco-Muriel et al. 2001, the thesis' algorithm) with the given coefficients
    /// ([`PSA_2020`] for 2020–2050). ≈ 0.012° in azimuth from SPA at high Sun in 2026.
    Psa(PsaCoefficients),
    /// PSA + apparent sidereal time + Earth–Moon barycentre term
    /// ([`sun_position_psa_corrected`]).
    PsaCorrected(PsaCoefficients),
    /// NREL SPA (Reda & Andreas 2004, [`crate::spa`]) with ΔT = TT − UT in seconds;
    /// geocentric part interpolated from hourly nodes ([`crate::ephemeris`]). **Default.**
    Spa { delta_t_s: f64 },
}

impl Default for SunAlgorithm {
    fn default() -> Self {
        SunAlgorithm::Spa { delta_t_s: crate::spa::DEFAULT_DELTA_T_S }
    }
}

/// PSA Sun position for Julian date `jd` (UT) at geodetic `latitude` and
/// `longitude` (radians, East positive), with coefficients `c`
/// (use [`PSA_2020`] for 2020–2050).
pub fn sun_position_psa(jd: f64, latitude: f64, longitude: f64, c: &PsaCoefficients) -> SunPosition {
    psa_core(jd, latitude, longitude, c, false)
}

/// Amplitude of the Earth–Moon barycentre term in the Sun's geocentric longitude, rad:
/// the Earth is displaced from the barycentre (which the PSA fit, like any Keplerian
/// solar theory, follows) by `a_Moon · m_Moon/(m_Earth + m_Moon)` = 384 400 km / 82.30
/// = 4671 km, which seen from 1 AU (149 597 871 km) is 3.122e-5 rad = 6.44″. The
/// geocentric Sun longitude is then advanced by `6.44″ sin D` (D the Moon's mean elongation);
/// a least-squares fit of PSA 2020's residual against SPA over 2026 gives 6.457″ sin D.
pub const LUNAR_TERM_RAD: f64 = 384_400.0 / 82.30 / 149_597_871.0;

/// Low-precision nutation in longitude Δψ (rad) of Meeus (1998) ch. 22, accurate to 0.5″:
/// `Δψ = −17.20″ sin Ω − 1.32″ sin 2L − 0.23″ sin 2L′ + 0.21″ sin 2Ω`, with T Julian
/// centuries from J2000.0, Ω = 125.04452° − 1934.136261° T (Moon's node),
/// L = 280.4665° + 36000.7698° T (Sun), L′ = 218.3165° + 481267.8813° T (Moon).
pub fn nutation_longitude_low_precision(t_centuries: f64) -> f64 {
    let om = (125.04452 - 1934.136261 * t_centuries).to_radians();
    let l = (280.4665 + 36000.7698 * t_centuries).to_radians();
    let lp = (218.3165 + 481267.8813 * t_centuries).to_radians();
    let arcsec = -17.20 * om.sin() - 1.32 * (2.0 * l).sin() - 0.23 * (2.0 * lp).sin() + 0.21 * (2.0 * om).sin();
    (arcsec / 3600.0).to_radians()
}

/// PSA with two published corrections (this crate's "corrected PSA", `sun_algorithm = 2` in
/// the FMU), each of which was checked to reduce the error against NREL SPA:
/// 1. **apparent sidereal time**: GMST + the equation of the equinoxes Δψ cos ε (Meeus 1998
///    ch. 12 and 22, low-precision Δψ of [`nutation_longitude_low_precision`], PSA's ε) —
///    PSA's hour angle uses mean sidereal time (≈ 1 s of time missing);
/// 2. **Earth–Moon barycentre**: ecliptic longitude + [`LUNAR_TERM_RAD`] · sin D,
///    D = 297.8501921° + 445267.1114034° T (Meeus 1998 eq 47.2).
///
/// Not applied because they made the comparison *worse* (PSA's fitted constants already absorb
/// them): the nutation Δψ, Δε in the ecliptic longitude and obliquity; the 0.000289° sin 3g
/// term of the equation of centre; SPA's parallax in right ascension had no effect on the maxima.
/// Result (2026, default site, hourly): azimuth max 0.0066° (raw PSA 0.0116°), but 0.0107°
/// in 2032 and 0.0144° in 2040 — PSA's own fit residual (≈ 13″ in longitude) remains, which
/// is why NREL SPA is the library's default.
pub fn sun_position_psa_corrected(jd: f64, latitude: f64, longitude: f64, c: &PsaCoefficients) -> SunPosition {
    psa_core(jd, latitude, longitude, c, true)
}

fn psa_core(jd: f64, latitude: f64, longitude: f64, c: &PsaCoefficients, corrected: bool) -> SunPosition {
    let c = &c.0;
    let n = days_since_j2000(jd);
    // UT decimal hours of the day (Julian days start at noon).
    let hours = ((jd - 0.5).rem_euclid(1.0)) * 24.0;

    // Ecliptic coordinates
    let omega = c[0] + c[1] * n;
    let mean_longitude = c[2] + c[3] * n;
    let mean_anomaly = c[4] + c[5] * n;
    let ecl_long =
        mean_longitude + c[6] * mean_anomaly.sin() + c[7] * (2.0 * mean_anomaly).sin() + c[8] + c[9] * omega.sin();
    let obliquity = c[10] + c[11] * n + c[12] * omega.cos();
    let t_centuries = n / 36_525.0;
    let (ecl_long, equation_of_equinoxes) = if corrected {
        let d = (297.850_192_1 + 445_267.111_403_4 * t_centuries).to_radians();
        (ecl_long + LUNAR_TERM_RAD * d.sin(), nutation_longitude_low_precision(t_centuries) * obliquity.cos())
    } else {
        (ecl_long, 0.0)
    };

    // Celestial coordinates
    let (sin_l, cos_l) = ecl_long.sin_cos();
    let ra = (obliquity.cos() * sin_l).atan2(cos_l).rem_euclid(TAU);
    let declination = (obliquity.sin() * sin_l).asin();

    // Local coordinates
    let gmst = c[13] + c[14] * n + hours;
    let lmst = (gmst * 15.0).to_radians() + equation_of_equinoxes + longitude;
    let hour_angle = lmst - ra;
    let (sin_lat, cos_lat) = latitude.sin_cos();
    let (sin_h, cos_h) = hour_angle.sin_cos();
    let cos_zen = (cos_lat * cos_h * declination.cos() + declination.sin() * sin_lat).clamp(-1.0, 1.0);
    let mut zenith = cos_zen.acos();
    let azimuth = (-sin_h).atan2(declination.tan() * cos_lat - sin_lat * cos_h).rem_euclid(TAU);
    // Parallax correction (PSA)
    zenith += PSA_EARTH_MEAN_RADIUS_KM / PSA_ASTRONOMICAL_UNIT_KM * zenith.sin();

    SunPosition {
        azimuth,
        zenith,
        elevation: PI / 2.0 - zenith,
        declination,
        hour_angle: wrap_pi(hour_angle),
        ecliptic_longitude: ecl_long.rem_euclid(TAU),
    }
}

/// Atmospheric refraction Δε (radians) to add to a *true* elevation to get
/// the apparent elevation: Saemundsson (1986) as in Meeus (1998) eq 16.4 and
/// NREL SPA (Reda & Andreas 2004, eq 42):
/// `R[arcmin] = 1.02 / tan(h + 10.3/(h + 5.11))`, h in degrees, scaled by
/// `(P/1010 hPa)·(283 K/T)`. Returns 0 below `-(0.26667° + 0.5667°)` (Sun
/// fully set, SPA's convention). Not applied by default anywhere in this
/// crate: the thesis radiation model uses the geometric Sun position.
pub fn refraction_saemundsson(true_elevation: f64, pressure_pa: f64, temperature_k: f64) -> f64 {
    let h = true_elevation.to_degrees();
    if h < -(0.26667 + 0.5667) {
        return 0.0;
    }
    let r_arcmin = 1.02 / (h + 10.3 / (h + 5.11)).to_radians().tan();
    let scale = (pressure_pa / 101_000.0) * (283.0 / temperature_k);
    (r_arcmin * scale / 60.0).to_radians()
}

/// Bennett (1982) refraction (radians) from an *apparent* elevation:
/// `R[arcmin] = 1 / tan(h_a + 7.31/(h_a + 4.4))`, h_a in degrees
/// (Meeus 1998 eq 16.3), standard conditions (1010 hPa, 283 K) scaled as
/// [`refraction_saemundsson`]. Use to convert apparent → true.
pub fn refraction_bennett(apparent_elevation: f64, pressure_pa: f64, temperature_k: f64) -> f64 {
    let h = apparent_elevation.to_degrees();
    if h < -1.0 {
        return 0.0;
    }
    let r_arcmin = 1.0 / (h + 7.31 / (h + 4.4)).to_radians().tan();
    let scale = (pressure_pa / 101_000.0) * (283.0 / temperature_k);
    (r_arcmin * scale / 60.0).to_radians()
}

/// Sun unit vector in the global axes (x North, y West, z up), thesis
/// eqs 4.1–4.2: α = 2π − α_s, ε = ε_s,
/// `s = [cos α cos ε, sin α cos ε, sin ε]`.
pub fn sun_vector_global(azimuth: f64, elevation: f64) -> [f64; 3] {
    let alpha = TAU - azimuth;
    let (sa, ca) = alpha.sin_cos();
    let (se, ce) = elevation.sin_cos();
    [ca * ce, sa * ce, se]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::time::UtcDateTime;

    /// NREL SPA paper example (Reda & Andreas 2004, Table A5.1):
    /// 2003-10-17 12:30:30 local (UTC−7) at 39.742476 N, 105.1786 W,
    /// P = 820 mbar, T = 11 °C: topocentric zenith 50.11162° (refracted),
    /// azimuth 194.34024°. PSA 2001 is within its fit interval in 2003.
    #[test]
    fn psa_matches_spa_paper_example() {
        let t = UtcDateTime::new(2003, 10, 17, 19, 30, 30.0);
        let p = sun_position_psa(t.julian_date(), 39.742476f64.to_radians(), (-105.1786f64).to_radians(), &PSA_2001);
        let apparent_elev = p.elevation + refraction_saemundsson(p.elevation, 82_000.0, 284.15);
        let zen_deg = 90.0 - apparent_elev.to_degrees();
        assert!((zen_deg - 50.11162).abs() < 0.01, "zenith {zen_deg}");
        assert!((p.azimuth.to_degrees() - 194.34024).abs() < 0.01, "azimuth {}", p.azimuth.to_degrees());
        // The refraction itself: SPA gives 0.016° at this elevation and pressure.
        let r = refraction_saemundsson(p.elevation, 82_000.0, 284.15).to_degrees();
        assert!((r - 0.0162).abs() < 0.0005, "refraction {r}");
        // PSA+ (2020) extrapolated back to 2003 is still within 0.02°.
        let q = sun_position_psa(t.julian_date(), 39.742476f64.to_radians(), (-105.1786f64).to_radians(), &PSA_2020);
        let zen2 = 90.0 - (q.elevation + refraction_saemundsson(q.elevation, 82_000.0, 284.15)).to_degrees();
        assert!((zen2 - 50.11162).abs() < 0.02, "zenith PSA+ {zen2}");
    }

    #[test]
    fn solstice_noon_elevation_and_declination() {
        // June solstice 2026 is 21 June 08:24 UTC: declination = obliquity ≈ 23.436°.
        let t = UtcDateTime::new(2026, 6, 21, 8, 24, 0.0);
        let p = sun_position_psa(t.julian_date(), 0.0, 0.0, &PSA_2020);
        assert!((p.declination.to_degrees() - 23.436).abs() < 0.003, "{}", p.declination.to_degrees());
        // Noon elevation at 50.93 N ≈ 90 − 50.93 + 23.436 (minus parallax ≈ 0.002°).
        let lat = 50.93f64.to_radians();
        let lon = (-1.40f64).to_radians();
        let max_el = (0..24 * 60)
            .map(|m| {
                let jd = UtcDateTime::new(2026, 6, 21, 0, 0, 0.0).julian_date() + m as f64 / 1440.0;
                sun_position_psa(jd, lat, lon, &PSA_2020).elevation.to_degrees()
            })
            .fold(f64::MIN, f64::max);
        assert!((max_el - (90.0 - 50.93 + 23.436)).abs() < 0.01, "{max_el}");
    }

    #[test]
    fn sun_vector_axes() {
        // Sun due East on the horizon: global y is West, so s = [0, -1, 0].
        let s = sun_vector_global(PI / 2.0, 0.0);
        assert!(s[0].abs() < 1e-15 && (s[1] + 1.0).abs() < 1e-15 && s[2].abs() < 1e-15);
        // Due South at 30° elevation.
        let s = sun_vector_global(PI, 30f64.to_radians());
        assert!((s[0] + 30f64.to_radians().cos()).abs() < 1e-12 && s[1].abs() < 1e-12);
        assert!((s[2] - 0.5).abs() < 1e-12);
        let n: f64 = s.iter().map(|v| v * v).sum();
        assert!((n - 1.0).abs() < 1e-12);
    }

    #[test]
    fn bennett_inverts_saemundsson() {
        for el in [0.0f64, 2.0, 10.0, 45.0] {
            let t = el.to_radians();
            let a = t + refraction_saemundsson(t, 101_000.0, 283.0);
            let back = a - refraction_bennett(a, 101_000.0, 283.0);
            assert!((back - t).abs().to_degrees() < 0.002, "{el}");
        }
    }
}
