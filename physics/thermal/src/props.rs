//! Material data (Tables 5.1–5.2), gas properties and the heat-transfer correlations of §5.2.4.

use serde::{Deserialize, Serialize};

/// Stefan–Boltzmann constant, W/(m²·K⁴) (the physics core's, CODATA 2018).
pub const SIGMA: f64 = physics_core::constants::STEFAN_BOLTZMANN;
/// Standard gravity g₀ and the specific gas constant of dry air (the physics core's, thesis 2.6.1).
pub use physics_core::constants::{G0, R_AIR};
/// Specific heats of air, J/(kg·K).
pub const CP_AIR: f64 = 1004.5;
pub const CV_AIR: f64 = CP_AIR - R_AIR;
/// Helium (§5.2.7, Kreith 1975): c_p, c_v, and R = c_p − c_v.
pub const CP_HE: f64 = 5193.2;
pub const CV_HE: f64 = 3120.0;
pub const R_HE: f64 = CP_HE - CV_HE;
/// Sea-level standard pressure p0 of eq 5.21 (the ISA's), Pa.
pub use physics_core::constants::ISA_P0;
/// Eqs 5.25 and 5.26 (the physics core's, shared with the atmosphere crate).
pub use physics_core::infrared::{sky_temperature, vapour_pressure_kpa};

/// One solid layer: thickness, conductivity, heat capacity, density (Tables 5.1, 5.2).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Layer {
    pub thickness: f64,
    pub conductivity: f64,
    pub specific_heat: f64,
    pub density: f64,
}

impl Layer {
    /// Heat capacity per unit area, J/(m²·K).
    pub fn areal_capacity(&self) -> f64 {
        self.thickness * self.density * self.specific_heat
    }
    /// Conduction resistance d/k, m²·K/W (eq 5.41 uses the full layer thickness).
    pub fn resistance(&self) -> f64 {
        self.thickness / self.conductivity
    }
}

/// All optical and thermal material data of the model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Materials {
    pub glass: Layer,
    pub pv: Layer,
    pub substrate: Layer,
    pub envelope: Layer,
    /// Ballonet membrane (not given in the thesis: the envelope laminate by default).
    pub membrane: Layer,
    pub alpha_glass: f64,
    pub eps_glass: f64,
    pub alpha_pv: f64,
    pub alpha_env: f64,
    pub eps_env_ext: f64,
    pub eps_env_int: f64,
    /// Membrane emissivity, both faces (not given: the internal envelope value by default).
    pub eps_membrane: f64,
    /// Cell efficiency η0 at T0 and temperature coefficient C_t (eq 5.42).
    pub eta0: f64,
    pub eta_t0: f64,
    pub eta_ct: f64,
}

impl Default for Materials {
    fn default() -> Self {
        let envelope = Layer { thickness: 0.406e-3, conductivity: 0.50, specific_heat: 1900.0, density: 1085.0 };
        Materials {
            glass: Layer { thickness: 0.2e-3, conductivity: 0.66, specific_heat: 824.0, density: 2400.0 },
            pv: Layer { thickness: 0.33e-3, conductivity: 137.95, specific_heat: 476.0, density: 2850.0 },
            substrate: Layer { thickness: 0.089e-3, conductivity: 0.4, specific_heat: 1506.0, density: 1580.0 },
            envelope,
            membrane: envelope,
            alpha_glass: 0.24,
            eps_glass: 0.86,
            alpha_pv: 0.64,
            alpha_env: 0.39,
            eps_env_ext: 0.87,
            eps_env_int: 0.90,
            eps_membrane: 0.90,
            eta0: 0.2,
            eta_t0: 298.15,
            eta_ct: 1e-3,
        }
    }
}

/// Sutherland's law μ = μ0 (T/T0)^{3/2} (T0 + S)/(T + S).
pub fn sutherland(t: f64, mu0: f64, t0: f64, s: f64) -> f64 {
    mu0 * (t / t0).powf(1.5) * (t0 + s) / (t + s)
}
/// Dynamic viscosity of air, Pa·s (Sutherland: 1.716e-5 Pa·s at 273.15 K, S = 110.4 K).
pub fn mu_air(t: f64) -> f64 {
    sutherland(t, 1.716e-5, 273.15, 110.4)
}
/// Dynamic viscosity of helium, Pa·s (Sutherland: 1.90e-5 Pa·s at 273 K, S = 79.4 K).
pub fn mu_helium(t: f64) -> f64 {
    sutherland(t, 1.90e-5, 273.0, 79.4)
}
/// Thermal conductivity of air, W/(m·K) (Sutherland form: 0.02414 at 273.15 K, S = 194 K).
pub fn k_air(t: f64) -> f64 {
    sutherland(t, 0.02414, 273.15, 194.0)
}
/// Thermal conductivity of helium, W/(m·K) (power law through 0.1151 at 200 K and 0.1499 at 300 K).
pub fn k_helium(t: f64) -> f64 {
    0.1499 * (t / 300.0).powf(0.652)
}

/// Nusselt number of a large sphere in forced flow, eq 5.37 (Dai et al. 2013).
pub fn nusselt_forced(re: f64) -> f64 {
    let re = re.max(0.0);
    if re <= 1e4 {
        2.0 + 0.484 * re.sqrt() + 0.00106 * re
    } else if re <= 1e6 {
        (0.484 * re.sqrt() + 0.00106 * re) * (1.0 + re / 20340.0).powf(0.0593)
    } else {
        0.0161 * re.powf(0.847)
    }
}

/// External forced-convection coefficient h = k_air Nu / l_c (eq 5.36), l_c the diameter.
pub fn h_external(t_air: f64, p_air: f64, wind: f64, diameter: f64) -> f64 {
    let rho = p_air / (R_AIR * t_air);
    let re = rho * wind.abs() * diameter / mu_air(t_air);
    k_air(t_air) * nusselt_forced(re) / diameter
}

/// Free-convection prefactor K with h_CI = K |ΔT|^{1/3} (eqs 5.39–5.40):
/// h = 0.13 (k/L) Gr^{1/3}, Gr = ρ² g |ΔT| L³ / (T_gas μ²) ⇒ K = 0.13 k (ρ² g / (T μ²))^{1/3}
/// (independent of L).
pub fn free_convection_k(k: f64, rho: f64, mu: f64, t_gas: f64) -> f64 {
    0.13 * k * (rho * rho * G0 / (t_gas * mu * mu)).cbrt()
}

/// Regularisation of |ΔT| in the free-convection law, K.
pub const DT_REG: f64 = 1e-2;
/// f(x) = x (x² + δ²)^{1/6} ≈ x |x|^{1/3}, and f'(x).
pub fn conv_f(x: f64) -> (f64, f64) {
    let s = x * x + DT_REG * DT_REG;
    let a = s.powf(1.0 / 6.0);
    (x * a, a + x * x / (3.0 * s) * a)
}

/// IR transmittance of the atmosphere at air pressure `p` (Pa), eq 5.21 as printed (the physics
/// core's; exceeds 1 above p/p0 ≈ 0.4); `clamp` bounds it to [0, 1].
pub fn ir_transmittance(p: f64, clamp: bool) -> f64 {
    let t = physics_core::infrared::ir_transmittance_eq_5_21(p / ISA_P0);
    if clamp {
        t.clamp(0.0, 1.0)
    } else {
        t
    }
}

/// Valve mass flow, eq 5.45: ṁ = C_v A_v √(2ρ|Δp|) sign(Δp), Δp > 0 into the ballonet.
/// |Δp| is regularised below ~1 Pa (ṁ ∝ Δp/(Δp² + 1)^{1/4}) so the flow is differentiable at 0.
pub fn valve_flow(cv: f64, av: f64, dp: f64, rho_in: f64, rho_out: f64) -> f64 {
    let rho = if dp >= 0.0 { rho_in } else { rho_out };
    cv * av * (2.0 * rho).sqrt() * dp / (dp * dp + 1.0).powf(0.25)
}

/// Allowable super-pressure of a thin-walled sphere, eq 5.66: Δp = 2 s d / (f_s r).
/// `sd` in N/m (15.88 kN per 50 mm = 317 600 N/m).
pub fn allowable_super_pressure(sd: f64, fs: f64, r: f64) -> f64 {
    2.0 * sd / (fs * r)
}

/// Envelope stress resultant of eq 2.8: s d = r Δp / 2 (N/m).
pub fn stress_resultant(r: f64, dp: f64) -> f64 {
    r * dp / 2.0
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn nusselt_is_continuous_at_the_branch_points() {
        let a = nusselt_forced(1e4);
        let b = nusselt_forced(1e4 * (1.0 + 1e-12));
        assert!((a - b).abs() / a < 0.015, "{a} {b}");
        let c = nusselt_forced(1e6);
        let d = nusselt_forced(1e6 * (1.0 + 1e-12));
        assert!((c - d).abs() / c < 0.005, "{c} {d}");
    }
    #[test]
    fn eq_5_66_gives_4886_pa() {
        let dp = allowable_super_pressure(15.88e3 / 0.05, 4.0, 32.5);
        assert!((dp - 4886.15).abs() < 0.1, "{dp}");
    }
    #[test]
    fn gas_properties_are_sane() {
        assert!((mu_air(273.15) - 1.716e-5).abs() < 1e-10);
        assert!((k_helium(200.0) - 0.1151).abs() < 1e-3);
        assert!((R_HE - 2073.2).abs() < 1e-9);
        let ts = sky_temperature(267.5, 1.0);
        assert!(ts > 230.0 && ts < 250.0, "{ts}");
        let (f, df) = conv_f(10.0);
        assert!((f - 10.0 * 10f64.cbrt()).abs() < 1e-3 && (df - 4.0 / 3.0 * 10f64.cbrt()).abs() < 1e-3);
    }
}
