//! `SolarArray` FMU: electrical power of the solar array on the 32.5 m spherical aerostat of
//! Greenhalgh (2017) — a spherical cap (§3.2, Appendix A) or a stepped array (§3.3) — for any
//! pointing error, with diffuse-sky and ground-reflected light (eqs 3.10–3.16, A.10–A.17,
//! §3.3.2) and the cell-temperature law of eq 5.42.
//!
//! A thin wrapper of the `solar` library (`physics/solar`): the parameters build a
//! [`solar::ArrayConfig`]; the [`ArrayGeometry`] is built once at initialisation, held in an
//! `Arc` (cheap clone for the copy the export layer makes before every step and for FMU states),
//! not serialised, and rebuilt lazily from the parameters when missing (after
//! `fmi2DeSerializeFMUstate`).
//!
//! The powers are a pure function of the inputs (direct feedthrough, no time dependence). The
//! only state is `energy`, the integral of `total_power`: each step adds the trapezium
//! `h/2 (P_start + P_end)`, where `P_start` is the power published at the end of the previous
//! step (or at initialisation) and `P_end` the power at the end of this step with the inputs held.
#![allow(non_snake_case)]

use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::sync::Arc;

use fmi_export::{FmuEnum, FmuModel, FmuVariables, Log, ModelError};
use serde::{Deserialize, Serialize};
use solar::{ArrayConfig, ArrayGeometry, ArrayKind, CapMethod, DiffuseModel, StepLayout};

/// Array configurations, the values of the `configuration` parameter (an FMI Integer).
#[derive(Clone, Copy, Debug, PartialEq, Eq, FmuEnum)]
#[repr(i32)]
pub enum Configuration {
    /// Spherical cap (thesis 3.3.1)
    Cap = 0,
    /// Stepped array of Aglietti (3.3.2)
    Aglietti = 1,
    /// Stepped array of Redi (3.3.2)
    Redi = 2,
    /// Stepped array from the step parameters
    CustomStepped = 3,
}

/// `step_layout`: which edges of the stepped array's treads lie on the sphere.
#[derive(Clone, Copy, Debug, PartialEq, Eq, FmuEnum)]
pub enum StepLayoutChoice {
    /// Tread outer edges on the sphere (riser depth r(cos θ_i − cos θ_i+1)).
    OuterEdgeOnSphere = 0,
    /// Tread inner edges on the sphere.
    InnerEdgeOnSphere = 1,
}

/// `diffuse_model`: diffuse and reflected light on curved surfaces.
#[derive(Clone, Copy, Debug, PartialEq, Eq, FmuEnum)]
pub enum DiffuseModelChoice {
    /// Eq A.17 as printed (the thesis reproduction: eq 3.16 clipped).
    Thesis = 0,
    /// The exact isotropic view factors of eq 3.12 on every element.
    ViewFactor = 1,
}

/// `cap_method`: how the cap integral of eq A.1 is evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, FmuEnum)]
pub enum CapMethodChoice {
    /// The exact closed form.
    ClosedForm = 0,
    /// Appendix A eqs A.2/A.7/A.9 (typo-corrected) with adaptive Gauss–Kronrod quadrature.
    AppendixQuadrature = 1,
}

/// Configuration codes of the `configuration` parameter.
pub const CONFIG_CAP: i32 = Configuration::Cap as i32;
pub const CONFIG_AGLIETTI: i32 = Configuration::Aglietti as i32;
pub const CONFIG_REDI: i32 = Configuration::Redi as i32;
pub const CONFIG_CUSTOM_STEPPED: i32 = Configuration::CustomStepped as i32;

/// How the array axis, hence β_s and β_g, is set: the values of the `axis_mode` parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, FmuEnum)]
#[repr(i32)]
pub enum AxisMode {
    /// Inputs `pointing_error`/`ground_angle` (or perfect tracking if `perfect_tracking`).
    Inputs = 0,
    /// Perfect tracking (the same as `perfect_tracking = true`), offset by `pointing_error_offset`.
    Tracking = 1,
    /// A fixed axis at `axis_azimuth`/`axis_elevation`; β_s from the `sun_azimuth` and
    /// `sun_elevation` inputs, β_g = π/2 + `axis_elevation`.
    Fixed = 2,
}

/// Codes of the `axis_mode` parameter ([`AxisMode`] as integers).
pub const AXIS_INPUTS: i32 = AxisMode::Inputs as i32;
pub const AXIS_TRACKING: i32 = AxisMode::Tracking as i32;
pub const AXIS_FIXED: i32 = AxisMode::Fixed as i32;

/// Relative tolerance of the Gauss–Kronrod quadrature when `cap_method = 1`.
pub const QUADRATURE_REL_TOL: f64 = 1e-10;

/// The FMU's variables (fields). Start values in `Default`.
#[derive(Clone, Debug, Serialize, Deserialize, FmuVariables)]
#[fmu(
    identifier = "SolarArray",
    description = "Solar array on the 32.5 m aerostat (Greenhalgh 2017 ch. 3, App. A, eq 5.42): spherical cap or stepped array, pointing error, direct, diffuse and ground-reflected power, cell temperature",
    default_experiment(start = 0.0, stop = 86400.0, step = 60.0),
    params = ArrayConfig,
    dependency_set(DIRECT = [direct_irradiance, pointing_error, sun_elevation, cell_temperature, sun_azimuth]),
    dependency_set(DIFFUSE = [diffuse_irradiance, reflected_irradiance, ground_angle, sun_elevation, cell_temperature]),
    dependency_set(TOTAL = [direct_irradiance, diffuse_irradiance, reflected_irradiance, pointing_error, ground_angle, sun_elevation, cell_temperature, sun_azimuth]),
)]
pub struct SolarArray {
    // ---- parameters: geometry
    /// 0 spherical cap (a = cap_half_angle, 3.2); 1 stepped, Aglietti et al. 2008b (a_c = 30 deg, N = 4); 2 stepped, Redi 2011 (a_c = 15 deg, N = 10); 3 stepped with central_cap_angle and step_count (3.3)
    #[var(parameter, enumeration = Configuration, start = Configuration::Cap)]
    pub configuration: i32,
    /// Aerostat (sphere) radius r (thesis 32.5 m)
    #[var(parameter, unit = "m", range = 0.1..=1000.0, maps_to = sphere_radius_m)]
    pub sphere_radius: f64,
    /// Array half-angle a at the sphere centre, all configurations (thesis 60 deg)
    #[var(parameter, ty = Angle, range = 1e-6..=FRAC_PI_2, maps_to = cap_half_angle)]
    pub cap_half_angle: f64,
    /// Central cap half-angle a_c of the stepped array, used only with configuration = 3 (must be < cap_half_angle)
    #[var(parameter, ty = Angle, range = 1e-6..=FRAC_PI_2, start = 15f64.to_radians())]
    pub central_cap_angle: f64,
    /// Number N of flat annular steps, used only with configuration = 3
    #[var(parameter, range = 1..=1000, start = 10)]
    pub step_count: i32,
    /// Stepped arrays: 0 tread outer edges on the sphere (riser depth r(cos th_i - cos th_i+1)), 1 inner edges on the sphere
    #[var(parameter, enumeration = StepLayoutChoice, start = StepLayoutChoice::OuterEdgeOnSphere)]
    pub step_layout: i32,
    // ---- parameters: cells
    /// Bare solar-cell efficiency at reference_temperature (thesis 0.20)
    #[var(parameter, unit = "1", range = 0.0..=1.0, maps_to = cell_efficiency)]
    pub cell_efficiency: f64,
    /// Cover-glass transmittance (thesis 0.76; module efficiency eta0 = 0.152)
    #[var(parameter, unit = "1", range = 0.0..=1.0, maps_to = cover_transmittance)]
    pub cover_transmittance: f64,
    /// C_t of eq 5.42: eta = eta0 (1 - C_t (T - T0)) (thesis 1e-3 /K)
    #[var(parameter, unit = "1/K", range = 0.0..=0.1, maps_to = temperature_coefficient_per_k)]
    pub temperature_coefficient: f64,
    /// T0 of eq 5.42 (thesis 298.15 K)
    #[var(parameter, ty = Temperature, range = 1.0..=1000.0, maps_to = reference_temperature_k)]
    pub reference_temperature: f64,
    // ---- parameters: models
    /// Diffuse/reflected light on curved surfaces: 0 eq A.17 as printed (thesis reproduction: cosine term only where elements face the ground), 1 exact isotropic view factors of eq 3.12 on every element (default)
    #[var(parameter, enumeration = DiffuseModelChoice, start = DiffuseModelChoice::ViewFactor)]
    pub diffuse_model: i32,
    /// Cap integral of eq A.1: 0 exact closed form, 1 Appendix A eqs A.2/A.7/A.9 (typo-corrected) with adaptive Gauss-Kronrod, rel. tol. 1e-10
    #[var(parameter, enumeration = CapMethodChoice, start = CapMethodChoice::ClosedForm)]
    pub cap_method: i32,
    /// true: ignore pointing_error/ground_angle; the array axis points at the Sun, offset in elevation by pointing_error_offset: beta_s = |offset|, beta_g = pi/2 + sun_elevation + offset
    #[var(parameter)]
    pub perfect_tracking: bool,
    /// Constant pointing error in elevation used with perfect_tracking (positive: axis above the Sun)
    #[var(parameter, ty = Angle, range = -PI..=PI)]
    pub pointing_error_offset: f64,
    // ---- inputs
    /// Direct-beam irradiance I_D, normal to the beam
    #[var(input, ty = Irradiance, range = 0.0..=2000.0, start = physics_core::operating_point::DIRECT_NORMAL_IRRADIANCE)]
    pub direct_irradiance: f64,
    /// Diffuse sky irradiance I_S (on an upward horizontal surface)
    #[var(input, ty = Irradiance, range = 0.0..=2000.0, start = physics_core::operating_point::DIFFUSE_IRRADIANCE)]
    pub diffuse_irradiance: f64,
    /// Ground-reflected irradiance I_R (on a downward horizontal surface)
    #[var(input, ty = Irradiance, range = 0.0..=2000.0, start = physics_core::operating_point::REFLECTED_IRRADIANCE)]
    pub reflected_irradiance: f64,
    /// beta_s: angle between the array axis and the Sun direction (|beta_s| used, clamped at pi); ignored with perfect_tracking
    #[var(input, ty = Angle, range = -TAU..=TAU)]
    pub pointing_error: f64,
    /// beta_g: angle between the array axis and the downward vertical (pi/2 + axis elevation); ignored with perfect_tracking
    #[var(input, ty = Angle, range = -TAU..=TAU, start = physics_core::operating_point::GROUND_ANGLE)]
    pub ground_angle: f64,
    /// Solar elevation; used only with perfect_tracking
    #[var(input, ty = Angle, range = -FRAC_PI_2..=FRAC_PI_2, start = physics_core::operating_point::SUN_ELEVATION)]
    pub sun_elevation: f64,
    /// Solar-cell temperature T of eq 5.42
    #[var(input, ty = Temperature, range = 0.0..=1000.0, start = physics_core::operating_point::CELL_TEMPERATURE)]
    pub cell_temperature: f64,
    // ---- calculated parameters
    /// Solar-cell area: 2 pi r^2 (1 - cos a) for the cap (eq 3.28), 2 pi r^2 (1 - cos a_c) + pi r^2 (sin^2 a - sin^2 a_c) stepped (eq 3.29)
    #[var(calculated_parameter, unit = "m2", depends_on = [configuration, sphere_radius, cap_half_angle, central_cap_angle, step_count, step_layout])]
    pub array_area: f64,
    // ---- outputs
    /// Electrical power from the direct beam (A.1-A.9 cap; eq 3.27 stepped)
    #[var(output, ty = Power, depends_on = [DIRECT])]
    pub direct_power: f64,
    /// Electrical power from diffuse sky and ground-reflected light (eqs 3.12-3.16, A.10-A.17, 3.3.2)
    #[var(output, ty = Power, depends_on = [DIFFUSE])]
    pub diffuse_reflected_power: f64,
    /// direct_power + diffuse_reflected_power
    #[var(output, ty = Power, depends_on = [TOTAL])]
    pub total_power: f64,
    /// Cell area lit by the direct beam and not shadowed by a step
    #[var(output, unit = "m2", depends_on = [pointing_error, sun_elevation, sun_azimuth])]
    pub lit_area: f64,
    /// Module efficiency eta0 (1 - C_t (T - T0)) of eq 5.42 (floored at 0)
    #[var(output, unit = "1", depends_on = [cell_temperature])]
    pub efficiency: f64,
    /// Electrical energy since the start: trapezium of total_power over each communication step (0 at initialisation)
    #[var(output, unit = "J", depends_on = [])]
    pub energy: f64,
    /// beta_s used (input; |pointing_error_offset| with perfect tracking; axis-Sun angle with a fixed axis)
    #[var(output, ty = Angle, depends_on = [pointing_error, sun_elevation, sun_azimuth])]
    pub applied_pointing_error: f64,
    /// beta_g used (input, or pi/2 + sun_elevation + pointing_error_offset reflected into [0, pi] with perfect tracking, or pi/2 + axis_elevation with a fixed axis)
    #[var(output, ty = Angle, depends_on = [ground_angle, sun_elevation])]
    pub applied_ground_angle: f64,
    // ---- appended after the original interface (value references of the above unchanged)
    /// Array axis: 0 from the pointing_error/ground_angle inputs (perfect tracking if perfect_tracking = true); 1 perfect tracking (as perfect_tracking = true); 2 fixed axis at axis_azimuth/axis_elevation, beta_s from sun_azimuth/sun_elevation, beta_g = pi/2 + axis_elevation
    #[var(parameter, enumeration = AxisMode, start = AxisMode::Inputs)]
    pub axis_mode: i32,
    /// Azimuth of the fixed array axis, clockwise from North (axis_mode = 2; irrelevant for a vertical axis)
    #[var(parameter, ty = Angle, range = -TAU..=TAU)]
    pub axis_azimuth: f64,
    /// Elevation of the fixed array axis above the horizontal (axis_mode = 2; pi/2: facing the zenith, the vertical array of thesis 4.2)
    #[var(parameter, ty = Angle, range = -FRAC_PI_2..=FRAC_PI_2, start = FRAC_PI_2)]
    pub axis_elevation: f64,
    /// Solar azimuth, clockwise from North (Atmosphere sun_azimuth); used only with axis_mode = 2
    #[var(input, ty = Angle, range = -TAU..=TAU, start = physics_core::operating_point::SUN_AZIMUTH)]
    pub sun_azimuth: f64,
    // ---- state: total power at the last communication point (start of the next trapezium)
    pub power_at_last_point: f64,
    /// Whether a step has been made since initialisation: the first trapezium starts from the power
    /// of the inputs the first step receives, as a master may initialise with inputs it has not
    /// propagated (left at their start values).
    #[serde(default)]
    pub stepped: bool,
    // ---- internal (not serialised: a pure function of the parameters)
    #[serde(skip)]
    geometry: Option<Arc<ArrayGeometry>>,
    /// Inputs (bit patterns) of the last evaluation: `do_step` skips re-evaluating the pure
    /// function of the inputs when `fmi2DoStep` has just brought the outputs up to date.
    #[serde(skip)]
    evaluated_inputs: Option<[u64; 8]>,
}

/// Angle (rad, in `[0, π]`) between the directions of azimuths `az1`, `az2` (clockwise from
/// North) and elevations `el1`, `el2`: `atan2(|u × v|, u · v)` of the unit vectors (East, North,
/// Up), accurate near 0 and π where `acos` is not.
pub fn angle_between(az1: f64, el1: f64, az2: f64, el2: f64) -> f64 {
    let u = [el1.cos() * az1.sin(), el1.cos() * az1.cos(), el1.sin()];
    let v = [el2.cos() * az2.sin(), el2.cos() * az2.cos(), el2.sin()];
    let c = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
    let cross = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
    let dot = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    cross.atan2(dot)
}

/// Reflects any angle into `[0, π]` as the angle between two unit vectors would be
/// (`x ↦ acos(cos x)`, computed without the precision loss of `acos` near 0 and π).
pub fn reflect_angle(x: f64) -> f64 {
    let y = x.rem_euclid(TAU);
    if y > PI {
        TAU - y
    } else {
        y
    }
}

impl SolarArray {
    /// The library configuration described by the parameters.
    pub fn config(&self) -> Result<ArrayConfig, String> {
        let a = self.cap_half_angle;
        if !(a > 0.0 && a <= FRAC_PI_2) {
            return Err(format!("cap_half_angle = {a} rad: must be in (0, pi/2]"));
        }
        let kind = match self.configuration {
            CONFIG_CAP => ArrayKind::Cap,
            CONFIG_AGLIETTI => ArrayKind::Stepped { a_c: 30f64.to_radians(), n: 4 },
            CONFIG_REDI => ArrayKind::Stepped { a_c: 15f64.to_radians(), n: 10 },
            CONFIG_CUSTOM_STEPPED => {
                if self.step_count < 1 {
                    return Err(format!("step_count = {}: a stepped array needs at least one step", self.step_count));
                }
                ArrayKind::Stepped { a_c: self.central_cap_angle, n: self.step_count as usize }
            }
            k => {
                return Err(format!(
                    "configuration = {k}: must be 0 cap, 1 Aglietti (a_c 30 deg, N 4), 2 Redi (a_c 15 deg, N 10), 3 custom stepped"
                ))
            }
        };
        if let ArrayKind::Stepped { a_c, .. } = kind {
            if !(a_c > 0.0 && a_c < a) {
                return Err(format!(
                    "central cap angle {a_c} rad must be in (0, cap_half_angle = {a} rad) for a stepped array"
                ));
            }
        }
        let step_layout = match fmi_export::mode("step_layout", self.step_layout)? {
            StepLayoutChoice::OuterEdgeOnSphere => StepLayout::OuterEdgeOnSphere,
            StepLayoutChoice::InnerEdgeOnSphere => StepLayout::InnerEdgeOnSphere,
        };
        let diffuse_model = match fmi_export::mode("diffuse_model", self.diffuse_model)? {
            DiffuseModelChoice::Thesis => DiffuseModel::Thesis,
            DiffuseModelChoice::ViewFactor => DiffuseModel::ViewFactor,
        };
        let cap_method = match fmi_export::mode("cap_method", self.cap_method)? {
            CapMethodChoice::ClosedForm => CapMethod::ClosedForm,
            CapMethodChoice::AppendixQuadrature => CapMethod::AppendixQuadrature { rel_tol: QUADRATURE_REL_TOL },
        };
        Ok(ArrayConfig { kind, step_layout, diffuse_model, cap_method, ..self.mapped_params() })
    }

    /// Builds the geometry unless the one held was built from the same parameters.
    fn ensure_geometry(&mut self) -> Result<Arc<ArrayGeometry>, ModelError> {
        let config = self.config().map_err(ModelError::Error)?;
        if let Some(g) = &self.geometry {
            if *g.config() == config {
                return Ok(g.clone());
            }
        }
        let g = Arc::new(ArrayGeometry::new(&config).map_err(|e| ModelError::Error(e.to_string()))?);
        self.geometry = Some(g.clone());
        Ok(g)
    }

    /// The axis mode in effect: `axis_mode`, or [`AXIS_TRACKING`] when `axis_mode = 0` and the
    /// (older) Boolean `perfect_tracking` is true.
    pub fn effective_axis_mode(&self) -> i32 {
        if self.axis_mode == AXIS_INPUTS && self.perfect_tracking {
            AXIS_TRACKING
        } else {
            self.axis_mode
        }
    }

    /// Checks the axis parameters.
    pub fn check_axis(&self) -> Result<(), String> {
        match self.axis_mode {
            AXIS_INPUTS | AXIS_TRACKING => Ok(()),
            AXIS_FIXED if self.perfect_tracking => {
                Err("axis_mode = 2 (fixed axis) contradicts perfect_tracking = true: set one of them".into())
            }
            AXIS_FIXED => {
                if !(self.axis_elevation.abs() <= FRAC_PI_2 && self.axis_azimuth.is_finite()) {
                    return Err(format!("axis_elevation = {} rad: must be in [-pi/2, pi/2]", self.axis_elevation));
                }
                Ok(())
            }
            k => Err(format!("axis_mode = {k}: must be 0 inputs, 1 perfect tracking, 2 fixed axis")),
        }
    }

    /// The angles used: `(β_s, β_g)`.
    ///
    /// * perfect tracking (`axis_mode = 1` or `perfect_tracking`): the array axis points at the
    ///   Sun displaced by `pointing_error_offset` in elevation: `β_s = |offset|`,
    ///   `β_g = π/2 + sun_elevation + offset` (reflected into `[0, π]`);
    /// * fixed axis (`axis_mode = 2`): `β_s` is the angle between the axis (`axis_azimuth`,
    ///   `axis_elevation`) and the Sun (`sun_azimuth`, `sun_elevation`), azimuths clockwise from
    ///   North, `β_g = π/2 + axis_elevation`;
    /// * otherwise the inputs.
    pub fn angles(&self) -> (f64, f64) {
        match self.effective_axis_mode() {
            AXIS_TRACKING => {
                let e = self.pointing_error_offset;
                (reflect_angle(e), reflect_angle(FRAC_PI_2 + self.sun_elevation + e))
            }
            AXIS_FIXED => (
                angle_between(self.axis_azimuth, self.axis_elevation, self.sun_azimuth, self.sun_elevation),
                FRAC_PI_2 + self.axis_elevation,
            ),
            _ => (self.pointing_error, self.ground_angle),
        }
    }

    fn input_bits(&self) -> [u64; 8] {
        [
            self.direct_irradiance,
            self.diffuse_irradiance,
            self.reflected_irradiance,
            self.pointing_error,
            self.ground_angle,
            self.sun_elevation,
            self.cell_temperature,
            self.sun_azimuth,
        ]
        .map(f64::to_bits)
    }

    /// Evaluates the powers from the current inputs and publishes them.
    fn evaluate(&mut self) -> Result<(), ModelError> {
        let g = match &self.geometry {
            Some(g) => g.clone(),
            None => self.ensure_geometry()?,
        };
        let (beta_s, beta_g) = self.angles();
        let p = g.power(
            self.direct_irradiance,
            self.diffuse_irradiance,
            self.reflected_irradiance,
            beta_s,
            beta_g,
            self.cell_temperature,
        );
        self.applied_pointing_error = beta_s;
        self.applied_ground_angle = beta_g;
        self.direct_power = p.direct_w;
        self.diffuse_reflected_power = p.diffuse_reflected_w;
        self.total_power = p.total_w;
        self.lit_area = p.lit_area_m2;
        self.efficiency = g.efficiency(self.cell_temperature);
        self.evaluated_inputs = Some(self.input_bits());
        Ok(())
    }
}

// Dependencies cover every axis mode: with a fixed axis (axis_mode = 2) β_s depends on
// sun_azimuth and sun_elevation.

impl FmuModel for SolarArray {
    fn initialize(&mut self, _t0: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        self.check_axis().map_err(ModelError::Error)?;
        let g = self.ensure_geometry()?;
        self.evaluated_inputs = None;
        self.array_area = g.area_m2();
        self.evaluate()?;
        self.energy = 0.0;
        self.power_at_last_point = self.total_power;
        self.stepped = false;
        Ok(())
    }

    fn update_outputs(&mut self, _t: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        self.evaluate()
    }

    fn do_step(&mut self, _t: f64, h: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        // Inputs are held over the step and the powers do not depend on time: the outputs at
        // t + h are those of the current inputs (already evaluated unless they changed).
        if self.evaluated_inputs != Some(self.input_bits()) || self.geometry.is_none() {
            self.evaluate()?;
        }
        if !self.stepped {
            self.power_at_last_point = self.total_power;
            self.stepped = true;
        }
        self.energy += 0.5 * h * (self.power_at_last_point + self.total_power);
        self.power_at_last_point = self.total_power;
        Ok(())
    }
}

fmi_export::export_fmu!(SolarArray);

#[cfg(test)]
mod tests;
