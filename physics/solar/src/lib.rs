//! Solar-array physics for a tethered, Sun-tracking spherical aerostat
//! (Greenhalgh 2017, chapter 3 and Appendix A; cell temperature from eq 5.42).
//!
//! Pure library: SI units, angles in radians (`_deg` suffix where degrees).
//!
//! * [`cap`]: spherical-cap array, direct beam (eqs 3.1–3.9, A.1–A.9) and
//!   the clipped-cosine integral used for diffuse/reflected light (A.10–A.17).
//! * [`diffuse`]: isotropic sky / ground view factors of plane elements and caps (eqs 3.10–3.16),
//!   shared with the thermal model; exact view factors by default, eq A.17 as an option.
//! * [`stepped`]: central cap plus `N` flat annular treads with the riser
//!   shadow of eqs 3.20–3.27.
//! * [`ArrayGeometry`]: precomputed geometry; [`ArrayGeometry::power`] is the
//!   per-step entry point for the `SolarArray` FMU.
//!
//! ```
//! use solar::{ArrayConfig, ArrayGeometry};
//! let g = ArrayGeometry::new(&ArrayConfig::cap()).unwrap();
//! let p = g.power(1000.0, 50.0, 30.0, 0.0, std::f64::consts::PI, 298.15);
//! assert!(p.total_w > 0.0);
//! ```

pub mod cap;
pub mod diffuse;
pub mod quadrature;
pub mod stepped;

pub use diffuse::DiffuseModel;
pub use stepped::StepLayout;

use std::f64::consts::{FRAC_PI_2, PI};

/// Reference cell temperature `T0` of eq 5.42 (K).
pub const T0_K: f64 = 298.15;

/// Array shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ArrayKind {
    /// Spherical cap of half-angle `ArrayConfig::cap_half_angle` (§3.2).
    Cap,
    /// Central cap of half-angle `a_c` (rad) plus `n` flat annular steps out
    /// to `ArrayConfig::cap_half_angle` (§3.3).
    Stepped { a_c: f64, n: usize },
}

/// How the direct-beam cap integral (eq A.1) is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum CapMethod {
    /// Exact closed form (README §2). ~0.1 µs.
    #[default]
    ClosedForm,
    /// Appendix A eqs A.2/A.7/A.9 (typo-corrected) with the 1-D remainder
    /// integral by adaptive Gauss–Kronrod to the given relative tolerance.
    AppendixQuadrature { rel_tol: f64 },
}

/// Array configuration. Constructors give the three configurations of §3.4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArrayConfig {
    pub kind: ArrayKind,
    /// Aerostat (sphere) radius `r` (m). Thesis: 32.5 m.
    pub sphere_radius_m: f64,
    /// Array half-angle `a` (rad), `0 < a ≤ π/2`. Thesis: 60°.
    pub cap_half_angle: f64,
    /// Bare-cell efficiency at `T0`. Thesis: 0.20.
    pub cell_efficiency: f64,
    /// Cover-glass transmittance. Thesis: 0.76 (module 15.2 %).
    pub cover_transmittance: f64,
    /// Efficiency–temperature coefficient `C_t` (1/K) of eq 5.42. Thesis: 1e-3.
    pub temperature_coefficient_per_k: f64,
    /// Reference temperature `T0` (K) of eq 5.42. Thesis: 298.15.
    pub reference_temperature_k: f64,
    pub step_layout: StepLayout,
    pub diffuse_model: DiffuseModel,
    pub cap_method: CapMethod,
}

/// The default array: the spherical cap ([`ArrayConfig::cap`]).
impl Default for ArrayConfig {
    fn default() -> Self {
        Self::cap()
    }
}

impl ArrayConfig {
    fn base(kind: ArrayKind) -> Self {
        ArrayConfig {
            kind,
            sphere_radius_m: 32.5,
            cap_half_angle: 60f64.to_radians(),
            cell_efficiency: 0.20,
            cover_transmittance: 0.76,
            temperature_coefficient_per_k: 1e-3,
            reference_temperature_k: T0_K,
            step_layout: StepLayout::default(),
            diffuse_model: DiffuseModel::default(),
            cap_method: CapMethod::default(),
        }
    }
    /// Spherical cap, `a = 60°`, `r = 32.5 m`.
    pub fn cap() -> Self {
        Self::base(ArrayKind::Cap)
    }
    /// Aglietti et al. (2008b) stepped array: `a = 60°`, `a_c = 30°`, `N = 4`.
    pub fn aglietti() -> Self {
        Self::base(ArrayKind::Stepped { a_c: 30f64.to_radians(), n: 4 })
    }
    /// Redi (2011) stepped array: `a = 60°`, `a_c = 15°`, `N = 10`.
    pub fn redi() -> Self {
        Self::base(ArrayKind::Stepped { a_c: 15f64.to_radians(), n: 10 })
    }
    /// Module efficiency at `T0`: `η0 = η_cell · τ_cover` (0.152 by default).
    pub fn module_efficiency(&self) -> f64 {
        self.cell_efficiency * self.cover_transmittance
    }
    /// Eq 5.42: `η(T) = η0 (1 − C_t (T − T0))`, floored at 0.
    pub fn efficiency(&self, cell_temperature_k: f64) -> f64 {
        let f = 1.0 - self.temperature_coefficient_per_k * (cell_temperature_k - self.reference_temperature_k);
        (self.module_efficiency() * f).max(0.0)
    }
}

/// Invalid configuration.
#[derive(Debug, Clone, PartialEq)]
pub enum GeometryError {
    InvalidRadius(f64),
    /// `a` must be in `(0, π/2]`.
    InvalidHalfAngle(f64),
    /// `a_c` must be in `(0, a)`.
    InvalidCentralCap(f64),
    /// `n` must be ≥ 1.
    NoSteps,
    InvalidEfficiency,
    InvalidTolerance(f64),
}

impl std::fmt::Display for GeometryError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GeometryError::InvalidRadius(r) => write!(f, "sphere radius must be finite and > 0, got {r}"),
            GeometryError::InvalidHalfAngle(a) => write!(f, "array half-angle must be in (0, π/2], got {a} rad"),
            GeometryError::InvalidCentralCap(a) => write!(f, "central cap half-angle must be in (0, a), got {a} rad"),
            GeometryError::NoSteps => write!(f, "a stepped array needs at least one step"),
            GeometryError::InvalidEfficiency => write!(f, "efficiency, transmittance and C_t must be finite and ≥ 0"),
            GeometryError::InvalidTolerance(t) => write!(f, "quadrature tolerance must be in [1e-15, 1e-3], got {t}"),
        }
    }
}
impl std::error::Error for GeometryError {}

/// Power output of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ArrayPower {
    /// Electrical power from the direct beam (W).
    pub direct_w: f64,
    /// Electrical power from diffuse-sky plus ground-reflected light (W).
    pub diffuse_reflected_w: f64,
    /// `direct_w + diffuse_reflected_w` (W).
    pub total_w: f64,
    /// Array area lit by the direct beam, not shadowed (m²).
    pub lit_area_m2: f64,
}

/// Precomputed geometry; cheap to evaluate per time step.
#[derive(Debug, Clone, PartialEq)]
pub struct ArrayGeometry {
    config: ArrayConfig,
    r2: f64,
    /// Half-angle of the (central) spherical cap: `a` or `a_c`.
    cap_angle: f64,
    steps: Vec<stepped::Step>,
    steps_area_m2: f64,
    area_m2: f64,
}

impl ArrayGeometry {
    /// Validate `config` and precompute cap/step geometry.
    pub fn new(config: &ArrayConfig) -> Result<Self, GeometryError> {
        let r = config.sphere_radius_m;
        if !(r.is_finite() && r > 0.0) {
            return Err(GeometryError::InvalidRadius(r));
        }
        let a = config.cap_half_angle;
        if !(a > 0.0 && a <= FRAC_PI_2 + 1e-15) {
            return Err(GeometryError::InvalidHalfAngle(a));
        }
        let a = a.min(FRAC_PI_2);
        for v in [config.cell_efficiency, config.cover_transmittance, config.temperature_coefficient_per_k] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(GeometryError::InvalidEfficiency);
            }
        }
        if !config.reference_temperature_k.is_finite() {
            return Err(GeometryError::InvalidEfficiency);
        }
        if let CapMethod::AppendixQuadrature { rel_tol } = config.cap_method {
            if !(1e-15..=1e-3).contains(&rel_tol) {
                return Err(GeometryError::InvalidTolerance(rel_tol));
            }
        }
        let r2 = r * r;
        let (cap_angle, steps) = match config.kind {
            ArrayKind::Cap => (a, Vec::new()),
            ArrayKind::Stepped { a_c, n } => {
                if !(a_c > 0.0 && a_c < a) {
                    return Err(GeometryError::InvalidCentralCap(a_c));
                }
                if n == 0 {
                    return Err(GeometryError::NoSteps);
                }
                (a_c, stepped::build_steps(r, a, a_c, n, config.step_layout))
            }
        };
        let steps_area_m2: f64 = steps.iter().map(|s| s.area_m2).sum();
        let area_m2 = r2 * cap::surface_area(cap_angle) + steps_area_m2;
        Ok(ArrayGeometry { config: *config, r2, cap_angle, steps, steps_area_m2, area_m2 })
    }

    pub fn config(&self) -> &ArrayConfig {
        &self.config
    }

    /// Total solar-cell area (m²): eq 3.3 for the cap, eq 3.29 for stepped arrays.
    pub fn area_m2(&self) -> f64 {
        self.area_m2
    }

    /// Area of the flat steps (m²), eq 3.17.
    pub fn steps_area_m2(&self) -> f64 {
        self.steps_area_m2
    }

    /// Half-angle of the (central) spherical cap (rad).
    pub fn cap_angle(&self) -> f64 {
        self.cap_angle
    }

    /// The flat steps (empty for a cap).
    pub fn steps(&self) -> &[stepped::Step] {
        &self.steps
    }

    /// Effective direct-beam area (m²): `P_direct = I η · direct_effective_area_m2(β_s)`.
    /// Cap: `r² F(a, β_s)` (A.1–A.9). Stepped: eq 3.27,
    /// `r² F(a_c, β_s) + cosβ_s Σ (A_r,i − A_s,i)`.
    /// `β_s` is folded into `[0, π]` (`|β_s|`, clamped at π).
    pub fn direct_effective_area_m2(&self, beta_s: f64) -> f64 {
        let b = fold_angle(beta_s);
        let cap = self.cap_integral(b);
        let steps = if self.steps.is_empty() || b >= FRAC_PI_2 {
            0.0
        } else {
            b.cos() * stepped::unshadowed_area(&self.steps, b)
        };
        self.r2 * cap + steps
    }

    /// `F(a_cap, β)` (eq A.1 / A.10 integral over the lit part) per `cap_method`.
    fn cap_integral(&self, b: f64) -> f64 {
        match self.config.cap_method {
            CapMethod::ClosedForm => cap::projected_lit_area(self.cap_angle, b),
            CapMethod::AppendixQuadrature { rel_tol } => cap::projected_lit_area_appendix(self.cap_angle, b, rel_tol),
        }
    }

    /// Area directly lit and unshadowed (m²).
    pub fn lit_area_m2(&self, beta_s: f64) -> f64 {
        let b = fold_angle(beta_s);
        self.r2 * cap::lit_surface_area(self.cap_angle, b) + stepped::unshadowed_area(&self.steps, b)
    }

    /// Diffuse + reflected power per unit efficiency (W per unit η):
    /// cap part exact view factors or eq 3.16 / A.10–A.17 (per [`DiffuseModel`]), steps eq 3.12
    /// with `ψ_g = β_g` (§3.3.2, step shadowing ignored as in the thesis).
    /// `β_g`: angle between the array axis and the downward vertical.
    pub fn diffuse_effective_w(&self, i_diffuse: f64, i_reflected: f64, beta_g: f64) -> f64 {
        let b = fold_angle(beta_g);
        let a = self.cap_angle;
        // The clipped A.10 integral follows `cap_method` (Appendix A quadrature if selected).
        let cos_term = match self.config.diffuse_model {
            DiffuseModel::Thesis => self.cap_integral(b),
            DiffuseModel::ViewFactor => diffuse::cap_cosine_integral(DiffuseModel::ViewFactor, a, b),
        };
        let cap = self.r2 * diffuse::cap_irradiance_with(a, i_diffuse, i_reflected, cos_term);
        // Flat treads: one normal, ψ_g = β_g (cosψ_g = cosβ_g ≥ −1, the unclipped 3.12 in the thesis too).
        let steps =
            self.steps_area_m2 * diffuse::element_irradiance(DiffuseModel::ViewFactor, i_diffuse, i_reflected, b.cos());
        cap + steps
    }

    /// Module efficiency at `cell_temperature` (K), eq 5.42.
    pub fn efficiency(&self, cell_temperature: f64) -> f64 {
        self.config.efficiency(cell_temperature)
    }

    /// Electrical power.
    ///
    /// * `i_direct`: direct-beam irradiance normal to the beam (W/m²)
    /// * `i_diffuse`: diffuse-sky irradiance `I_S` (W/m²)
    /// * `i_reflected`: ground-reflected irradiance `I_R` (W/m²)
    /// * `beta_s`: angle between array axis and Sun direction (rad, `[0, π]`)
    /// * `beta_g`: angle between array axis and downward vertical (rad, `[0, π]`)
    /// * `cell_temperature`: cell temperature (K); `T0_K` gives η0
    pub fn power(
        &self,
        i_direct: f64,
        i_diffuse: f64,
        i_reflected: f64,
        beta_s: f64,
        beta_g: f64,
        cell_temperature: f64,
    ) -> ArrayPower {
        let eta = self.efficiency(cell_temperature);
        let direct_w = i_direct * eta * self.direct_effective_area_m2(beta_s);
        let diffuse_reflected_w = eta * self.diffuse_effective_w(i_diffuse, i_reflected, beta_g);
        ArrayPower {
            direct_w,
            diffuse_reflected_w,
            total_w: direct_w + diffuse_reflected_w,
            lit_area_m2: self.lit_area_m2(beta_s),
        }
    }
}

/// `|β|` clamped to `[0, π]` (NaN propagates).
#[inline]
fn fold_angle(b: f64) -> f64 {
    let b = b.abs();
    if b > PI {
        PI
    } else {
        b
    }
}
