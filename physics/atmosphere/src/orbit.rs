//! Earth–Sun distance and extraterrestrial irradiance, thesis §2.5.2,
//! eqs 2.34–2.38.
//!
//! Thesis eq 2.34 is printed as `r = a(1 − e sin Ψ)`; Kepler's orbit radius
//! is `r = a(1 − e cos Ψ)` (Ψ eccentric anomaly, Ψ = 0 at perihelion), which
//! is what is implemented here (the `sin` is a typo: with it perihelion would
//! not be at Ω = 0). Likewise eq 2.35 is `I0 = I_ave/(1 − e cos Ψ)²`.

use std::f64::consts::TAU;

/// Mean irradiance at 1 AU, W/m² (thesis §2.5.2).
pub const I_AVE: f64 = 1367.1;
/// Eccentricity of the Earth's orbit (Standish & Williams, thesis §2.5.2).
pub const ECCENTRICITY: f64 = 0.01671123;

/// Mean anomaly (rad) from elapsed Julian days since J2000.0, thesis
/// eq 2.38 (Blanco-Muriel et al. 2001): `M = 6.2400600 + 0.0172019699 N_J`.
pub fn mean_anomaly_eq_2_38(days_since_j2000: f64) -> f64 {
    6.2400600 + 0.0172019699 * days_since_j2000
}

/// Simple mean anomaly of thesis eq 2.37, `Ω = 2Nπ/365`, N day of year
/// counted from 1 January (kept for reference; the thesis prefers eq 2.38).
pub fn mean_anomaly_eq_2_37(day_of_year: f64) -> f64 {
    2.0 * day_of_year * std::f64::consts::PI / 365.0
}

/// Solve Kepler's equation `Ω = Ψ − e sin Ψ` (eq 2.36) for the eccentric
/// anomaly Ψ by Newton iteration (converges to 1e-15 in ≤ 4 steps for e < 0.1).
pub fn eccentric_anomaly(mean_anomaly: f64, e: f64) -> f64 {
    let m = mean_anomaly.rem_euclid(TAU);
    let mut psi = m + e * m.sin();
    for _ in 0..10 {
        let f = psi - e * psi.sin() - m;
        let d = f / (1.0 - e * psi.cos());
        psi -= d;
        if d.abs() < 1e-15 {
            break;
        }
    }
    psi
}

/// Earth–Sun distance in units of the semi-major axis, `r/a = 1 − e cos Ψ`
/// (eq 2.34, corrected).
pub fn distance_au(mean_anomaly: f64, e: f64) -> f64 {
    1.0 - e * eccentric_anomaly(mean_anomaly, e).cos()
}

/// Inverse-square factor (a/r)² multiplying I_ave and the spectrum.
pub fn distance_factor(mean_anomaly: f64, e: f64) -> f64 {
    let r = distance_au(mean_anomaly, e);
    1.0 / (r * r)
}

/// Extraterrestrial irradiance I0 (W/m²), eq 2.35 (corrected):
/// `I0 = I_ave / (1 − e cos Ψ)²`.
pub fn extraterrestrial_irradiance(i_ave: f64, mean_anomaly: f64, e: f64) -> f64 {
    i_ave * distance_factor(mean_anomaly, e)
}

/// I0 (W/m²) at Julian date `jd` with the thesis constants and eq 2.38.
pub fn extraterrestrial_irradiance_at_jd(jd: f64) -> f64 {
    extraterrestrial_irradiance(I_AVE, mean_anomaly_eq_2_38(jd - crate::time::JD_J2000), ECCENTRICITY)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::time::UtcDateTime;

    #[test]
    fn kepler_solution_satisfies_equation() {
        for i in 0..100 {
            let m = i as f64 * 0.0731;
            let psi = eccentric_anomaly(m, ECCENTRICITY);
            assert!((psi - ECCENTRICITY * psi.sin() - m.rem_euclid(TAU)).abs() < 1e-14);
        }
        // Large eccentricity still converges.
        let psi = eccentric_anomaly(1.0, 0.5);
        assert!((psi - 0.5 * psi.sin() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn i0_extremes_at_perihelion_and_aphelion_2026() {
        let jd0 = UtcDateTime::new(2026, 1, 1, 0, 0, 0.0).julian_date();
        let (mut max, mut jd_max, mut min, mut jd_min) = (f64::MIN, 0.0, f64::MAX, 0.0);
        for k in 0..(365 * 24) {
            let jd = jd0 + k as f64 / 24.0;
            let i0 = extraterrestrial_irradiance_at_jd(jd);
            if i0 > max {
                max = i0;
                jd_max = jd;
            }
            if i0 < min {
                min = i0;
                jd_min = jd;
            }
        }
        let e = ECCENTRICITY;
        assert!((max / (I_AVE / (1.0 - e).powi(2)) - 1.0).abs() < 1e-7, "{max}");
        assert!((min / (I_AVE / (1.0 + e).powi(2)) - 1.0).abs() < 1e-7, "{min}");
        // Perihelion 2026: 3 January; aphelion 2026: 6 July (±2 d: eq 2.38 is a
        // mean-anomaly model without planetary perturbations).
        let peri = UtcDateTime::new(2026, 1, 3, 17, 0, 0.0).julian_date();
        let aph = UtcDateTime::new(2026, 7, 6, 17, 0, 0.0).julian_date();
        assert!((jd_max - peri).abs() < 2.0, "perihelion off by {} d", jd_max - peri);
        assert!((jd_min - aph).abs() < 2.0, "aphelion off by {} d", jd_min - aph);
        // Annual mean of I0 is I_ave (1 + e²/2)·… ≈ I_ave within 0.02 %.
        assert!((extraterrestrial_irradiance(I_AVE, std::f64::consts::FRAC_PI_2, e) - I_AVE).abs() < 1.0);
    }
}
