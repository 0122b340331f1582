//! Wind, thesis §2.6.3 (Redi 2011 statistical model from the Aberystwyth MST
//! radar) and the along-track gust of §4.5.2.
//!
//! **Mean profile.** Only two numbers of Fig 2.23 are stated in the text:
//! mean 20.1 m/s and mean + 3σ = 57.0 m/s at 6 km (so σ = 12.3 m/s).
//! The profile form used here (Fig 2.23 is not digitised) is a power law
//! below a jet-stream level and a linear decay above it:
//! ```text
//! u(h) = u_ref (max(h, z0)/h_ref)^α            h ≤ h_jet
//! u(h) = u(h_jet) · max(1 − (h − h_jet)/L, f_min)   h > h_jet
//! ```
//! with defaults u_ref = 20.1 m/s at h_ref = 6000 m, α = 0.3 (h_jet = 11 km,
//! giving a 24.0 m/s jet maximum), L = 10 km, f_min = 0.3, z0 = 10 m.
//! σ(h) = (σ_ref/u_ref) u(h) (constant gust/turbulence intensity 0.612).
//!
//! **Random wind.** Weibull-distributed speed with the local mean and σ
//! (shape k from the coefficient of variation, scale c = ū/Γ(1 + 1/k)),
//! drawn every `interval_s` seconds from a counter-based SplitMix64 stream
//! (stateless random access, reproducible for a seed) and blended with a
//! raised-cosine between samples so the speed is continuous.
//!
//! **Gust.** The standard discrete "1 − cos" gust (e.g. CS-25.341, MIL-F-8785C
//! discrete gust), `u_g(t) = ½ U (1 − cos(2π (t − t0)/T))` for
//! t0 ≤ t ≤ t0 + T, with U = 10.5 m/s (§4.5.2). The thesis does not state
//! the gust duration; T is a parameter (default 120 s, this crate's choice).

use crate::rng::SplitMix64;
use std::f64::consts::TAU;

/// Mean wind speed at 6 km, m/s (§2.6.3).
pub const MEAN_WIND_6KM: f64 = 20.1;
/// Mean + 3σ wind speed at 6 km, m/s (§2.6.3, Table 5.5).
pub const MEAN_PLUS_3SIGMA_6KM: f64 = 57.0;
/// Along-track gust amplitude, m/s (§4.5.2).
pub const GUST_AMPLITUDE: f64 = 10.5;

/// Mean wind profile parameters: the one mean-wind profile of the suite (the Atmosphere FMU's,
/// and the tether's through `tether::IsaAir`, which only chooses another exponent).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindProfile {
    pub reference_speed: f64,
    pub reference_sigma: f64,
    pub reference_altitude_m: f64,
    pub exponent: f64,
    pub jet_altitude_m: f64,
    pub decay_length_m: f64,
    pub min_fraction: f64,
    pub surface_height_m: f64,
}

impl Default for WindProfile {
    fn default() -> Self {
        Self {
            reference_speed: MEAN_WIND_6KM,
            reference_sigma: (MEAN_PLUS_3SIGMA_6KM - MEAN_WIND_6KM) / 3.0,
            reference_altitude_m: 6000.0,
            exponent: 0.3,
            jet_altitude_m: 11_000.0,
            decay_length_m: 10_000.0,
            min_fraction: 0.3,
            surface_height_m: 10.0,
        }
    }
}

impl WindProfile {
    /// The default profile with power-law exponent `exponent` (20.1 m/s at 6 km, jet at 11 km).
    pub fn power_law(exponent: f64) -> Self {
        Self { exponent, ..Self::default() }
    }

    /// The same speed `speed` (m/s) at every altitude (exponent 0, no jet), with the default
    /// turbulence intensity σ/ū.
    pub fn uniform(speed: f64) -> Self {
        let d = Self::default();
        Self {
            reference_speed: speed,
            reference_sigma: d.reference_sigma / d.reference_speed * speed,
            exponent: 0.0,
            jet_altitude_m: f64::INFINITY,
            ..d
        }
    }

    /// Mean wind speed (m/s) at altitude (m).
    pub fn mean_speed(&self, altitude_m: f64) -> f64 {
        let pl = |h: f64| {
            self.reference_speed * (h.max(self.surface_height_m) / self.reference_altitude_m).powf(self.exponent)
        };
        if altitude_m <= self.jet_altitude_m {
            pl(altitude_m)
        } else {
            pl(self.jet_altitude_m)
                * (1.0 - (altitude_m - self.jet_altitude_m) / self.decay_length_m).max(self.min_fraction)
        }
    }

    /// Standard deviation of wind speed (m/s) at altitude.
    pub fn sigma(&self, altitude_m: f64) -> f64 {
        self.reference_sigma / self.reference_speed * self.mean_speed(altitude_m)
    }
}

/// Mean wind speed (m/s) at altitude with the default profile (for the tether model).
pub fn mean_wind_speed(altitude_m: f64) -> f64 {
    WindProfile::default().mean_speed(altitude_m)
}

/// Γ(x) for x > 0 (Lanczos approximation, g = 7, n = 9; ~1e-15 relative).
pub fn gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        std::f64::consts::PI / ((std::f64::consts::PI * x).sin() * gamma(1.0 - x))
    } else {
        let x = x - 1.0;
        let mut a = C[0];
        let t = x + G + 0.5;
        for (i, c) in C.iter().enumerate().skip(1) {
            a += c / (x + i as f64);
        }
        (TAU).sqrt() * t.powf(x + 0.5) * (-t).exp() * a
    }
}

/// Weibull (shape k, scale c) with the given mean and standard deviation.
/// k solves `Γ(1+2/k)/Γ(1+1/k)² − 1 = (σ/ū)²` by bisection on [0.2, 50].
pub fn weibull_from_mean_sigma(mean: f64, sigma: f64) -> (f64, f64) {
    let cv2 = (sigma / mean).powi(2);
    let f = |k: f64| gamma(1.0 + 2.0 / k) / gamma(1.0 + 1.0 / k).powi(2) - 1.0 - cv2;
    let (mut lo, mut hi) = (0.2, 50.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let k = 0.5 * (lo + hi);
    (k, mean / gamma(1.0 + 1.0 / k))
}

/// Reproducible Weibull-sampled wind speed time series.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeibullWind {
    pub seed: u64,
    pub shape: f64,
    pub scale: f64,
    pub interval_s: f64,
}

impl WeibullWind {
    pub fn new(seed: u64, mean: f64, sigma: f64, interval_s: f64) -> Self {
        let (shape, scale) = weibull_from_mean_sigma(mean, sigma);
        Self { seed, shape, scale, interval_s }
    }

    /// The `i`-th independent sample.
    pub fn sample(&self, i: i64) -> f64 {
        let u = SplitMix64::hash(self.seed, i as u64).to_unit_open();
        self.scale * (-u.ln()).powf(1.0 / self.shape)
    }

    /// Wind speed at time `t_s` (s): raised-cosine blend of consecutive samples.
    pub fn speed(&self, t_s: f64) -> f64 {
        let x = t_s / self.interval_s;
        let i = x.floor();
        let f = x - i;
        let w = 0.5 * (1.0 - (std::f64::consts::PI * f).cos());
        let i = i as i64;
        (1.0 - w) * self.sample(i) + w * self.sample(i + 1)
    }
}

/// Discrete 1 − cos gust speed increment (m/s) at time `t_s`.
pub fn one_minus_cos_gust(t_s: f64, onset_s: f64, duration_s: f64, amplitude: f64) -> f64 {
    let tau = t_s - onset_s;
    if (0.0..=duration_s).contains(&tau) {
        0.5 * amplitude * (1.0 - (TAU * tau / duration_s).cos())
    } else {
        0.0
    }
}

/// Gust definition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gust {
    pub onset_s: f64,
    pub duration_s: f64,
    pub amplitude: f64,
}

impl Default for Gust {
    fn default() -> Self {
        Self { onset_s: 0.0, duration_s: 120.0, amplitude: GUST_AMPLITUDE }
    }
}

impl Gust {
    pub fn speed(&self, t_s: f64) -> f64 {
        one_minus_cos_gust(t_s, self.onset_s, self.duration_s, self.amplitude)
    }
}

/// Horizontal wind velocity (m/s) in the global axes (x North, y West, z up)
/// for a speed and the meteorological direction the wind blows **from**
/// (radians clockwise from North).
pub fn wind_velocity_global(speed: f64, from_direction: f64) -> [f64; 3] {
    let (s, c) = from_direction.sin_cos();
    [-speed * c, speed * s, 0.0]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profile_anchors() {
        let uniform = WindProfile::uniform(7.0);
        assert_eq!(uniform.mean_speed(0.0), 7.0);
        assert_eq!(uniform.mean_speed(30_000.0), 7.0);
        let seventh = WindProfile::power_law(1.0 / 7.0);
        assert!((seventh.mean_speed(3000.0) - 20.1 * 0.5f64.powf(1.0 / 7.0)).abs() < 1e-12);
        let p = WindProfile::default();
        assert!((p.mean_speed(6000.0) - 20.1).abs() < 1e-12);
        assert!((p.mean_speed(6000.0) + 3.0 * p.sigma(6000.0) - 57.0).abs() < 1e-12);
        assert!((mean_wind_speed(6000.0) - 20.1).abs() < 1e-12);
        // Monotonic increase to the jet, decrease above.
        let mut prev = 0.0;
        for h in (0..=11_000).step_by(500) {
            let u = p.mean_speed(h as f64);
            assert!(u >= prev);
            prev = u;
        }
        assert!(p.mean_speed(15_000.0) < p.mean_speed(11_000.0));
        assert!(p.mean_speed(40_000.0) > 0.0);
    }

    #[test]
    fn gamma_and_weibull() {
        assert!((gamma(5.0) - 24.0).abs() < 1e-12);
        assert!((gamma(0.5) - std::f64::consts::PI.sqrt()).abs() < 1e-13);
        let (k, c) = weibull_from_mean_sigma(20.1, 12.3);
        let mean = c * gamma(1.0 + 1.0 / k);
        let var = c * c * (gamma(1.0 + 2.0 / k) - gamma(1.0 + 1.0 / k).powi(2));
        assert!((mean - 20.1).abs() < 1e-9 && (var.sqrt() - 12.3).abs() < 1e-9);
        // k = 1 ⇔ exponential (σ = mean).
        let (k1, _) = weibull_from_mean_sigma(10.0, 10.0);
        assert!((k1 - 1.0).abs() < 1e-9);
        // Sample statistics of 20 000 draws (standard errors ≈ 0.09 and 0.1 m/s).
        let w = WeibullWind::new(42, 20.1, 12.3, 60.0);
        let n = 20_000;
        let xs: Vec<f64> = (0..n).map(|i| w.sample(i)).collect();
        let m = xs.iter().sum::<f64>() / n as f64;
        let s = (xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n as f64).sqrt();
        assert!((m - 20.1).abs() < 0.5 && (s - 12.3).abs() < 0.5, "{m} {s}");
        // Reproducible and continuous.
        assert_eq!(w.speed(1234.5), WeibullWind::new(42, 20.1, 12.3, 60.0).speed(1234.5));
        assert_ne!(w.speed(1234.5), WeibullWind::new(43, 20.1, 12.3, 60.0).speed(1234.5));
        assert!((w.speed(120.0) - w.sample(2)).abs() < 1e-12);
        assert!((w.speed(119.999) - w.speed(120.0)).abs() < 1e-3);
    }

    #[test]
    fn gust_shape() {
        let g = Gust { onset_s: 100.0, duration_s: 120.0, amplitude: 10.5 };
        assert_eq!(g.speed(99.0), 0.0);
        assert!((g.speed(160.0) - 10.5).abs() < 1e-12);
        assert!(g.speed(100.0).abs() < 1e-12 && g.speed(220.0).abs() < 1e-12);
        assert!((g.speed(130.0) - 5.25).abs() < 1e-12);
        assert_eq!(g.speed(221.0), 0.0);
    }

    #[test]
    fn wind_vector_direction() {
        // A westerly (from 270°) blows towards the East = −y.
        let v = wind_velocity_global(10.0, 270f64.to_radians());
        assert!(v[0].abs() < 1e-12 && (v[1] + 10.0).abs() < 1e-12);
        // A northerly blows towards the South = −x.
        let v = wind_velocity_global(10.0, 0.0);
        assert!((v[0] + 10.0).abs() < 1e-12 && v[1].abs() < 1e-12);
    }
}
