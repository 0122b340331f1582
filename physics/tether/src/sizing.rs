//! Tether sizing, thesis 2.2.6.2 (after Redi 2011).
//!
//! * Conductor: eqs 2.19–2.25 (area from transmission efficiency), eq 2.31 (weight).
//! * Composite (strength member): eqs 2.32–2.33.
//!
//! Note on the thesis' worked example (2.2.6.2.1): with P = 500 kW, ξ = 2.82e-8 Ω·m (Al),
//! l = 12 000 m (the *circuit* length: out and back, twice the 6 km tether), η_TR = 0.95 the
//! area of eq 2.25 is the cross-section of the conductor path (3.38e-3 m² at 1 kV, i.e. each of the
//! two legs has this area), and the quoted "weight" (1075 kN at 1 kV, 10.75 kN at 10 kV) is eq 2.31
//! with the same l = 12 000 m, i.e. the **total conductor weight (both legs)** in newtons, with
//! ρ = 2700 kg/m³ and g = 9.81 m/s².

/// Resistivity of aluminium used in the thesis (Ω·m).
pub const ALUMINIUM_RESISTIVITY: f64 = 2.82e-8;
/// Density of aluminium used in the thesis (kg/m³).
pub const ALUMINIUM_DENSITY: f64 = 2700.0;
/// Kevlar tensile strength used in the thesis, 2.2.6.2.2 (Pa).
pub const KEVLAR_STRENGTH: f64 = 3620e6;
/// Kevlar density used in the thesis, 2.2.6.2.2 (kg/m³).
pub const KEVLAR_DENSITY: f64 = 1450.0;
/// Young's modulus of Kevlar 49 (Pa). Not given in the thesis; DuPont datasheet value (assumption).
pub const KEVLAR_MODULUS: f64 = 112e9;
/// Young's modulus of aluminium (Pa). Not given in the thesis; handbook value (assumption).
pub const ALUMINIUM_MODULUS: f64 = 69e9;

/// Conductor cross-section area (m²), eq 2.25 (≡ eq 2.30):
/// A = ξ l P / ((1 − η_TR) v²).
///
/// * `resistivity_ohm_m` ξ, `circuit_length_m` l (twice the tether length for a closed circuit),
///   `power_w` P, `efficiency` η_TR (0..1), `voltage_v` v.
///
/// Dimensions: Ω·m · m · W / V² = Ω·m²·(W/V²) = m² (since W/V² = 1/Ω).
pub fn conductor_area(
    resistivity_ohm_m: f64,
    circuit_length_m: f64,
    power_w: f64,
    efficiency: f64,
    voltage_v: f64,
) -> f64 {
    resistivity_ohm_m * circuit_length_m * power_w / ((1.0 - efficiency) * voltage_v * voltage_v)
}

/// Conductor weight (N), eq 2.31: w = A l ρ g.
pub fn conductor_weight(area_m2: f64, length_m: f64, density_kg_m3: f64, gravity_m_s2: f64) -> f64 {
    area_m2 * length_m * density_kg_m3 * gravity_m_s2
}

/// Composite (strength member) cross-section area (m²), eq 2.33: A = f_s S_max / s_U
/// (eq 2.32 S_max = A s_U with a safety factor f_s).
pub fn composite_area(safety_factor: f64, max_tension_n: f64, ultimate_strength_pa: f64) -> f64 {
    safety_factor * max_tension_n / ultimate_strength_pa
}

/// Outcome of the baseline cross-section sizing used by [`crate::TetherParams::baseline`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrossSection {
    /// Kevlar area (m²), eq 2.33.
    pub composite_area_m2: f64,
    /// Area of *one* aluminium conductor leg (m²), eq 2.25.
    pub conductor_area_m2: f64,
    /// Total solid area: composite + two conductor legs (m²).
    pub total_area_m2: f64,
    /// Equivalent solid diameter √(4A/π) (m).
    pub diameter_m: f64,
    /// Axial stiffness E_K A_K + E_Al A_Al (N).
    pub axial_stiffness_n: f64,
    /// Mass per unit length (kg/m).
    pub linear_density_kg_m: f64,
}

/// Size a two-conductor (out and return) aluminium + Kevlar tether.
///
/// `tether_length_m` is the tether length (the circuit is twice that).
#[allow(clippy::too_many_arguments)]
pub fn size_cross_section(
    tether_length_m: f64,
    power_w: f64,
    efficiency: f64,
    voltage_v: f64,
    design_tension_n: f64,
    safety_factor: f64,
) -> CrossSection {
    let a_c = conductor_area(ALUMINIUM_RESISTIVITY, 2.0 * tether_length_m, power_w, efficiency, voltage_v);
    let a_k = composite_area(safety_factor, design_tension_n, KEVLAR_STRENGTH);
    let a = a_k + 2.0 * a_c;
    CrossSection {
        composite_area_m2: a_k,
        conductor_area_m2: a_c,
        total_area_m2: a,
        diameter_m: (4.0 * a / std::f64::consts::PI).sqrt(),
        axial_stiffness_n: KEVLAR_MODULUS * a_k + ALUMINIUM_MODULUS * 2.0 * a_c,
        linear_density_kg_m: KEVLAR_DENSITY * a_k + ALUMINIUM_DENSITY * 2.0 * a_c,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Thesis 2.2.6.2.1 worked example: 500 kW, 12 000 m of Al circuit, 95 %.
    #[test]
    fn conductor_example_2_2_6_2_1() {
        let a1 = conductor_area(ALUMINIUM_RESISTIVITY, 12_000.0, 500e3, 0.95, 1e3);
        // "3.4e-3 m²" (2 significant figures)
        assert!((a1 - 3.4e-3).abs() / 3.4e-3 < 0.01, "A = {a1}");
        // weight of the 12 000 m of conductor at 1 kV: "1,075 kN"
        let w1 = conductor_weight(a1, 12_000.0, ALUMINIUM_DENSITY, 9.81);
        assert!((w1 - 1075e3).abs() / 1075e3 < 1e-3, "w = {w1}");
        // at 10 kV: "10.75 kN", a factor of 100 lower (w ∝ 1/v²)
        let a10 = conductor_area(ALUMINIUM_RESISTIVITY, 12_000.0, 500e3, 0.95, 10e3);
        let w10 = conductor_weight(a10, 12_000.0, ALUMINIUM_DENSITY, 9.81);
        assert!((w10 - 10.75e3).abs() / 10.75e3 < 1e-3, "w10 = {w10}");
        assert!((w1 / w10 - 100.0).abs() < 1e-9);
        // eq 2.26-2.29 cross-check: voltage drop i l ξ / A = (1-η) v = 50 V at 1 kV
        let i = 500e3 / 1e3;
        let vdrop = i * 12_000.0 * ALUMINIUM_RESISTIVITY / a1;
        assert!((vdrop - 50.0).abs() < 1e-9);
    }

    #[test]
    fn composite_area_eq_2_33() {
        // f_s = 1 gives eq 2.32 back
        let a = composite_area(1.0, 336e3, KEVLAR_STRENGTH);
        assert!((a * KEVLAR_STRENGTH - 336e3).abs() < 1e-6);
        assert!((composite_area(3.0, 336e3, KEVLAR_STRENGTH) - 3.0 * a).abs() < 1e-15);
    }
}
