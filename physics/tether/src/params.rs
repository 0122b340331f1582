//! Parameters, inputs and outputs shared by the static and dynamic models.
use crate::air::G0;
use crate::sizing;
use crate::vec3::V3;

/// Table 2.1 (Redi 2011 baseline) numbers that feed the default parameters and inputs.
pub mod table_2_1 {
    /// Aerostat radius (m). Table 2.1 "Aerostat Radius 32.5 m"; the projected area 3318 m² = π r²
    /// confirms it is the radius (diameter ≈ 65 m, cf. thesis 2.2.4 "large diameter (around 65 m)").
    pub const AEROSTAT_RADIUS_M: f64 = 32.5;
    /// Projected area (m²), for cross-checking only.
    pub const PROJECTED_AREA_M2: f64 = 3318.0;
    /// Tether length (m).
    pub const TETHER_LENGTH_M: f64 = 6000.0;
    /// Total buoyancy B (N).
    pub const TOTAL_BUOYANCY_N: f64 = 950e3;
    /// Free lift (N), 30 % of buoyancy.
    pub const FREE_LIFT_N: f64 = 285e3;
    /// Tether weight (N) in the weight budget.
    pub const TETHER_WEIGHT_N: f64 = 34.2e3;
    /// Aerostat drag coefficient C_DB (thesis 2.2.6.1, after Redi 2011).
    pub const AEROSTAT_DRAG_COEFF: f64 = 0.2;
    /// Peak power (W) for the conductor sizing (2.2.6.2.1).
    pub const PEAK_POWER_W: f64 = 500e3;

    /// Net lift at the aerostat, L = B − w with w *excluding* the tether (eq 2.12): the budget
    /// reserves the tether weight inside the "available weight", so L = free lift + tether weight.
    pub fn net_lift_n() -> f64 {
        FREE_LIFT_N + TETHER_WEIGHT_N
    }
}

/// Physical parameters of the tether and of the aerostat at its top (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TetherParams {
    /// Unstretched tether length l_teth (m).
    pub length_m: f64,
    /// Aerodynamic (and equivalent solid) tether diameter ∅_teth (m).
    pub diameter_m: f64,
    /// Young's modulus Y (Pa) applied to the solid area π∅²/4 (eq 2.14: ν_e = Y A / l_e).
    pub youngs_modulus_pa: f64,
    /// Mass per unit unstretched length (kg/m).
    pub linear_density_kg_m: f64,
    /// Kelvin–Voigt retardation time η (s) of the axial damping: T = Y A (ε + η dε/dt). Dynamic only.
    pub axial_damping_s: f64,
    /// Cross-flow (normal) drag coefficient of the tether, 1.1 in C_L = 1.1 cosθ sinθ and
    /// C_D = 0.02 + 1.1 sin³θ (eq 2.17).
    pub normal_drag_coeff: f64,
    /// Skin-friction drag coefficient of the tether, 0.02 in C_D (eq 2.17).
    pub friction_drag_coeff: f64,
    /// Aerostat (sphere) radius r (m), eq 2.12.
    pub aerostat_radius_m: f64,
    /// Aerostat drag coefficient C_DB on the area π r² (eq 2.12).
    pub aerostat_drag_coeff: f64,
    /// Aerostat mass (kg) excluding the tether (gas + envelope + payload). Dynamic only.
    pub aerostat_mass_kg: f64,
    /// Added-mass coefficient C_a of the aerostat: added mass = C_a ρ (4/3)π r³ (0.5 for a sphere in
    /// potential flow). Dynamic only.
    pub aerostat_added_mass_coeff: f64,
    /// Gravity (m/s²).
    pub gravity_m_s2: f64,
    /// Altitude (m) at which the input wind speed is specified (see [`TetherInputs`]).
    pub wind_ref_altitude_m: f64,
}

/// Assumptions behind [`TetherParams::baseline`]'s cross-section (documented in README).
pub mod baseline_sizing {
    /// Transmission voltage (V) — Redi's 10 kV option (2.2.6.2.1).
    pub const VOLTAGE_V: f64 = 10e3;
    /// Transmission efficiency.
    pub const EFFICIENCY: f64 = 0.95;
    /// Design tension for the composite (N): the thesis' 336 kN (2.2.6.2.2).
    pub const DESIGN_TENSION_N: f64 = 336e3;
    /// Composite safety factor. Not stated in 2.2.6.2.2; 3 makes Kevlar + conductors weigh
    /// ≈ 34.5 kN over 6 km, i.e. Table 2.1's 34.2 kN within 1 % (assumption).
    pub const SAFETY_FACTOR: f64 = 3.0;
}

impl TetherParams {
    /// Baseline of Table 2.1 / 2.2.6.2:
    /// * length 6000 m, aerostat radius 32.5 m, C_DB = 0.2;
    /// * linear density from Table 2.1's tether weight, 34.2 kN / (g · 6000 m) = 0.581 kg/m;
    /// * diameter and stiffness from [`sizing::size_cross_section`]: Kevlar sized by eq 2.33 for
    ///   336 kN with f_s = 3, plus two aluminium conductors by eq 2.25 at 10 kV, 95 % → ∅ ≈ 21.0 mm,
    ///   Y A ≈ 35.9 MN (Y_eff ≈ 104 GPa on the solid area);
    /// * aerostat mass (B − L)/g = (950 − 319.2) kN / g ≈ 64.3 t, added-mass coefficient 0.5;
    /// * axial damping η = 2 ms (assumption: ~6 % of critical on the element modes, negligible on
    ///   the global axial-spring mode).
    pub fn baseline() -> TetherParams {
        use baseline_sizing::*;
        let l = table_2_1::TETHER_LENGTH_M;
        let cs = sizing::size_cross_section(
            l,
            table_2_1::PEAK_POWER_W,
            EFFICIENCY,
            VOLTAGE_V,
            DESIGN_TENSION_N,
            SAFETY_FACTOR,
        );
        let solid_area = std::f64::consts::PI * cs.diameter_m * cs.diameter_m / 4.0;
        TetherParams {
            length_m: l,
            diameter_m: cs.diameter_m,
            youngs_modulus_pa: cs.axial_stiffness_n / solid_area,
            linear_density_kg_m: table_2_1::TETHER_WEIGHT_N / (G0 * l),
            axial_damping_s: 2e-3,
            normal_drag_coeff: 1.1,
            friction_drag_coeff: 0.02,
            aerostat_radius_m: table_2_1::AEROSTAT_RADIUS_M,
            aerostat_drag_coeff: table_2_1::AEROSTAT_DRAG_COEFF,
            aerostat_mass_kg: (table_2_1::TOTAL_BUOYANCY_N - table_2_1::net_lift_n()) / G0,
            aerostat_added_mass_coeff: 0.5,
            gravity_m_s2: G0,
            wind_ref_altitude_m: 6000.0,
        }
    }

    /// Axial stiffness Y A (N).
    pub fn axial_stiffness_n(&self) -> f64 {
        self.youngs_modulus_pa * std::f64::consts::PI * self.diameter_m * self.diameter_m / 4.0
    }
    /// Tether weight per unit unstretched length w (N/m).
    pub fn weight_per_length_n_m(&self) -> f64 {
        self.linear_density_kg_m * self.gravity_m_s2
    }
    /// Aerostat projected area π r² (m²).
    pub fn aerostat_area_m2(&self) -> f64 {
        std::f64::consts::PI * self.aerostat_radius_m * self.aerostat_radius_m
    }
    /// Aerostat volume (4/3) π r³ (m³).
    pub fn aerostat_volume_m3(&self) -> f64 {
        4.0 / 3.0 * std::f64::consts::PI * self.aerostat_radius_m.powi(3)
    }
}

impl Default for TetherParams {
    fn default() -> Self {
        TetherParams::baseline()
    }
}

/// Time-varying inputs (both models).
///
/// Wind field: u_w(h) = [ s · profile(h) + u_gust ] · x̂_at with s = `wind_speed_ref_m_s` /
/// profile(h_ref), i.e. the [`crate::AirProfile`] supplies the *shape* and the input supplies the
/// speed at the reference altitude `TetherParams::wind_ref_altitude_m` (6000 m by default).
/// x̂_at, the along-track unit vector, is the direction the wind blows *towards*; it is horizontal
/// and obtained from the meteorological direction `wind_from_azimuth_rad` (where the wind comes
/// *from*, clockwise from North): x̂_at = (−cos ψ, sin ψ, 0) in (x North, y West, z up).
/// The gust is along-track and is added uniformly at all altitudes (the thesis' 2-D gust case).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TetherInputs {
    /// Net lift of the aerostat L = B − w, weight excluding the tether (N), eq 2.12.
    pub net_lift_n: f64,
    /// Mean wind speed at the reference altitude (m/s).
    pub wind_speed_ref_m_s: f64,
    /// Meteorological wind direction ψ (rad): where the wind comes from, clockwise from North.
    pub wind_from_azimuth_rad: f64,
    /// Along-track gust velocity (m/s), added to the mean wind.
    pub gust_along_m_s: f64,
}

impl TetherInputs {
    /// Baseline mean-wind case: L = 319.2 kN (Table 2.1), 20.1 m/s at 6 km, wind from the South
    /// (aerostat blown northwards, +x), no gust.
    pub fn baseline() -> TetherInputs {
        TetherInputs {
            net_lift_n: table_2_1::net_lift_n(),
            wind_speed_ref_m_s: 20.1,
            wind_from_azimuth_rad: std::f64::consts::PI,
            gust_along_m_s: 0.0,
        }
    }
    pub(crate) fn along_hat(&self) -> V3 {
        along_hat(self.wind_from_azimuth_rad)
    }
}

impl Default for TetherInputs {
    fn default() -> Self {
        TetherInputs::baseline()
    }
}

pub(crate) fn along_hat(from_azimuth: f64) -> V3 {
    V3::new(-from_azimuth.cos(), from_azimuth.sin(), 0.0)
}

/// Outputs common to both models.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TetherOutputs {
    /// Unit vector a of the uppermost tether segment, global axes (x North, y West, z up),
    /// pointing up towards the aerostat.
    pub top_unit: [f64; 3],
    /// Inclination of `top_unit` to the vertical, acos(a_z) (rad).
    pub inclination_rad: f64,
    /// Tension at the aerostat end (N).
    pub tension_top_n: f64,
    /// Tension at the anchor (N).
    pub tension_ground_n: f64,
    /// Aerostat position in global axes (m), origin at the anchor.
    pub aerostat_position_m: [f64; 3],
    /// Aerostat offset along-track (downwind of the anchor) (m).
    pub along_track_m: f64,
    /// Aerostat lateral offset, + to the left looking downwind (ẑ × x̂_at) (m).
    pub lateral_m: f64,
    /// Aerostat altitude above the anchor (m).
    pub altitude_m: f64,
}

pub(crate) fn make_outputs(top: V3, second: V3, t_top: f64, t_ground: f64, along: V3) -> TetherOutputs {
    let a = (top - second).unit();
    let lat = V3::new(-along.y, along.x, 0.0);
    TetherOutputs {
        top_unit: a.arr(),
        inclination_rad: a.z.clamp(-1.0, 1.0).acos(),
        tension_top_n: t_top,
        tension_ground_n: t_ground,
        aerostat_position_m: top.arr(),
        along_track_m: top.dot(along),
        lateral_m: top.dot(lat),
        altitude_m: top.z,
    }
}
