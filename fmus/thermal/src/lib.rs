//! `Thermal` FMU: the chapter-5 thermal model of the ballonet solar aerostat (Greenhalgh 2017),
//! a wrapper of `physics/thermal`. At initialisation it builds the mesh, view factors and
//! radiosity operators (held in an `Arc`, rebuilt lazily after deserialisation from the
//! serialised membrane volume) and finds the equilibrium state for the inputs (§5.2.6.3); each
//! `fmi2DoStep` integrates the implicit-Euler model in internal steps ≤ `max_substep`.
#![allow(non_snake_case)]

mod inputs;
mod outputs;

use std::sync::{Arc, Mutex};

use fmi_export::{FmuModel, FmuVariables, Log, ModelError};
use serde::{Deserialize, Serialize};
use thermal_physics::props::allowable_super_pressure;
use thermal_physics::{Config, Inputs, Model, SolverOptions, State, Workspace};

/// Largest `n_elements`: the initialisation (two mesh builds and equilibrium searches) of the
/// default parameters at 19 200 target elements fits the initialisation's work bound with the
/// structured solver (BENCHMARKS.md, "Thermal at any resolution").
const MAX_ELEMENTS: i32 = 19_200;
/// Work bounds (estimated CPU seconds, `thermal_physics::work`) of one initialisation and one
/// `fmi2DoStep` (BENCHMARKS.md, "Thermal: work per call"). The initialisation's bound leaves room
/// for two mesh builds and a slow equilibrium search at 1200 elements (an importer that
/// initialises at the FMU's start values rather than propagated ones, as fmpy, needs ≈ 2 estimated
/// CPU-s there); it stays well inside the 10 s of CPU the fuzzer calls a hang.
const INITIALISATION_WORK: f64 = 5.0;
const STEP_WORK: f64 = 1.8;

#[derive(Clone, Serialize, Deserialize, FmuVariables)]
#[fmu(
    identifier = "Thermal",
    description = "Thermal model of the ballonet solar aerostat (Greenhalgh 2017 ch 5): meshed envelope, three-layer array, ballonet membrane, helium and ballonet air, valve",
    default_experiment(start = 0.0, stop = 3600.0, step = 60.0),
    params = Config,
    start_bindings(i = Inputs::default()),
    dependency_set(ENV = [direct_normal_irradiance, diffuse_irradiance, reflected_irradiance, sun_body_x, sun_body_y, sun_body_z, ground_body_x, ground_body_y, ground_body_z, sun_elevation, air_temperature, air_pressure, relative_humidity, wind_speed, ground_temperature]),
)]
pub struct Thermal {
    // ---- parameters
    /// Helium mass m_He (5.4: 13 368 kg initial estimate; default 11 386.5 kg, the operating point's trim, physics_core::operating_point)
    #[var(parameter, unit = "kg", range = 1.0..=1e6, start = physics_core::operating_point::HELIUM_MASS)]
    pub helium_mass: f64,
    /// Required super-pressure: the valve regulates the ballonet against p_air + this (5.2.5.3)
    #[var(parameter, ty = Pressure, range = 0.0..=1e5, maps_to = required_superpressure)]
    pub required_superpressure: f64,
    /// Ballonet valve area A_v (0.032 m2, 5.6)
    #[var(parameter, unit = "m2", range = 0.0..=10.0, maps_to = valve_area)]
    pub valve_area: f64,
    /// Valve discharge coefficient C_v (eq 5.45; not given in the thesis)
    #[var(parameter, unit = "1", range = 0.0..=2.0, maps_to = valve_cd)]
    pub valve_discharge_coefficient: f64,
    /// Target number of envelope triangles (latitude-longitude mesh; the actual count is envelope_elements). At most 19200: the initialisation must fit its work bound of 5 s of CPU
    #[var(parameter, range = 20..=19200, start = 1000)]
    pub n_elements: i32,
    /// Largest internal implicit-Euler step
    #[var(parameter, unit = "s", range = 0.01..=3600.0, maps_to = max_substep)]
    pub max_substep: f64,
    /// Ballonet volume used to place the flat membrane; 0 = the initial equilibrium volume
    #[var(parameter, unit = "m3", range = 0.0..=2e5, maps_to = membrane_volume)]
    pub membrane_volume: f64,
    /// Envelope radius
    #[var(parameter, unit = "m", range = 1.0..=100.0, maps_to = radius)]
    pub radius: f64,
    /// Half-angle a of the solar-array cap about +z_body (60 deg)
    #[var(parameter, ty = Angle, range = 0.0..=3.1416, maps_to = cap_half_angle)]
    pub cap_half_angle: f64,
    /// Perfect Sun tracking: Sun along +z_body, ground direction from the sun_elevation input (vector inputs ignored)
    #[var(parameter)]
    pub perfect_tracking: bool,
    /// With perfect_tracking: the array axis never points below this elevation (at night)
    #[var(parameter, ty = Angle, range = -1.6..=1.6)]
    pub min_tracking_elevation: f64,
    /// Clamp eq 5.21 to [0, 1] (as printed it exceeds 1 at 6 km)
    #[var(parameter, maps_to = clamp_ir_transmittance)]
    pub clamp_ir_transmittance: bool,
    /// Apply the 'cos(phi) = 0 outside +-90 deg' sentence of 5.2.4.6 to eqs 5.14-5.15
    #[var(parameter, maps_to = diffuse_clipping)]
    pub diffuse_clipping: bool,
    /// Envelope external solar absorptivity (Table 5.2: 0.39)
    #[var(parameter, unit = "1", range = 0.0..=1.0, maps_to = materials.alpha_env)]
    pub alpha_envelope: f64,
    /// Envelope external emissivity (0.87)
    #[var(parameter, unit = "1", range = 0.0..=1.0, maps_to = materials.eps_env_ext)]
    pub eps_envelope_external: f64,
    /// Envelope (and membrane) internal emissivity (0.90)
    #[var(parameter, unit = "1", range = 0.01..=0.999, maps_to = [materials.eps_env_int, materials.eps_membrane])]
    pub eps_envelope_internal: f64,
    /// Envelope thickness (0.406 mm)
    #[var(parameter, unit = "m", range = 1e-6..=0.01, maps_to = [materials.envelope.thickness, materials.membrane.thickness])]
    pub envelope_thickness: f64,
    /// Cover-glass absorptivity (Table 5.1: 0.24)
    #[var(parameter, unit = "1", range = 0.0..=1.0, maps_to = materials.alpha_glass)]
    pub alpha_glass: f64,
    /// Cover-glass emissivity (0.86)
    #[var(parameter, unit = "1", range = 0.0..=1.0, maps_to = materials.eps_glass)]
    pub eps_glass: f64,
    /// Solar-cell absorptivity (0.64)
    #[var(parameter, unit = "1", range = 0.0..=1.0, maps_to = materials.alpha_pv)]
    pub alpha_cells: f64,
    /// Cell efficiency eta_0 at 298.15 K (eq 5.42: 0.2)
    #[var(parameter, unit = "1", range = 0.0..=1.0, maps_to = materials.eta0)]
    pub cell_efficiency: f64,
    /// Efficiency-temperature coefficient C_t (1e-3 1/K)
    #[var(parameter, unit = "1/K", range = 0.0..=0.1, maps_to = materials.eta_ct)]
    pub cell_temperature_coefficient: f64,
    /// Envelope mechanical resistance s d (15.88 kN/50 mm = 317 600 N/m)
    #[var(parameter, unit = "N/m", range = 1.0..=1e7, start = 15.88e3 / 0.05)]
    pub material_strength: f64,
    /// Envelope factor of safety f_s (4)
    #[var(parameter, unit = "1", range = 1.0..=20.0, start = 4.0)]
    pub safety_factor: f64,
    /// No effect (kept so that the systems that set it still load): the Newton workspace is kept across steps, and a run restored from a saved FMU state reproduces the original bit for bit without it (the state records where the kept Jacobian was linearised)
    #[serde(default)]
    #[var(parameter, vr = 63)]
    pub reset_solver_each_step: bool,
    // ---- inputs
    /// Direct normal irradiance I_D
    #[var(input, ty = Irradiance, range = 0.0..=2000.0, start = physics_core::operating_point::DIRECT_NORMAL_IRRADIANCE)]
    pub direct_normal_irradiance: f64,
    /// Diffuse irradiance I_S
    #[var(input, ty = Irradiance, range = 0.0..=2000.0, start = physics_core::operating_point::DIFFUSE_IRRADIANCE)]
    pub diffuse_irradiance: f64,
    /// Ground-reflected irradiance I_R
    #[var(input, ty = Irradiance, range = 0.0..=2000.0, start = physics_core::operating_point::REFLECTED_IRRADIANCE)]
    pub reflected_irradiance: f64,
    /// Unit vector to the Sun, body frame x
    #[var(input, unit = "1")]
    pub sun_body_x: f64,
    /// Unit vector to the Sun, body frame y
    #[var(input, unit = "1")]
    pub sun_body_y: f64,
    /// Unit vector to the Sun, body frame z (array axis)
    #[var(input, unit = "1", start = 1.0)]
    pub sun_body_z: f64,
    /// Unit vector to the ground (nadir), body frame x
    #[var(input, unit = "1", start = physics_core::operating_point::GROUND_BODY[0])]
    pub ground_body_x: f64,
    /// Unit vector to the ground (nadir), body frame y
    #[var(input, unit = "1", start = physics_core::operating_point::GROUND_BODY[1])]
    pub ground_body_y: f64,
    /// Unit vector to the ground (nadir), body frame z
    #[var(input, unit = "1", start = physics_core::operating_point::GROUND_BODY[2])]
    pub ground_body_z: f64,
    /// Sun elevation (used with perfect_tracking)
    #[var(input, ty = Angle, start = physics_core::operating_point::SUN_ELEVATION)]
    pub sun_elevation: f64,
    /// Ambient air temperature
    #[var(input, ty = Temperature, range = 0.0..=400.0, start = physics_core::operating_point::AIR_TEMPERATURE)]
    pub air_temperature: f64,
    /// Ambient air pressure
    #[var(input, ty = Pressure, range = 0.0..=2e5, start = physics_core::operating_point::AIR_PRESSURE)]
    pub air_pressure: f64,
    /// Relative humidity (fraction) for the sky temperature, eqs 5.25-5.26
    #[var(input, unit = "1", range = 0.0..=1.0, start = physics_core::operating_point::RELATIVE_HUMIDITY)]
    pub relative_humidity: f64,
    /// Wind speed relative to the aerostat (external convection, eq 5.37)
    #[var(input, unit = "m/s", range = 0.0..=200.0, start = physics_core::operating_point::WIND_SPEED)]
    pub wind_speed: f64,
    /// Ground temperature (eq 5.20)
    #[var(input, ty = Temperature, range = 0.0..=400.0, start = physics_core::operating_point::GROUND_TEMPERATURE)]
    pub ground_temperature: f64,
    // ---- outputs
    /// Helium temperature
    #[var(output, ty = Temperature, depends_on = [])]
    pub gas_temperature: f64,
    /// Ballonet air temperature
    #[var(output, ty = Temperature, depends_on = [])]
    pub ballonet_temperature: f64,
    /// Gas pressure (helium and ballonet air)
    #[var(output, ty = Pressure, depends_on = [])]
    pub gas_pressure: f64,
    /// Gas pressure minus ambient pressure
    #[var(output, ty = Pressure, depends_on = [air_pressure])]
    pub superpressure: f64,
    /// Ballonet air volume
    #[var(output, unit = "m3", depends_on = [])]
    pub ballonet_volume: f64,
    /// Ballonet air mass
    #[var(output, unit = "kg", depends_on = [])]
    pub ballonet_air_mass: f64,
    /// Valve mass flow into the ballonet (eq 5.45)
    #[var(output, unit = "kg/s", depends_on = [air_pressure, air_temperature])]
    pub valve_mass_flow: f64,
    /// Net buoyancy, eq 5.69
    #[var(output, unit = "N", depends_on = [air_pressure, air_temperature])]
    pub net_buoyancy: f64,
    /// Lowest envelope element temperature
    #[var(output, ty = Temperature, depends_on = [])]
    pub envelope_temperature_min: f64,
    /// Area-weighted mean envelope temperature
    #[var(output, ty = Temperature, depends_on = [])]
    pub envelope_temperature_mean: f64,
    /// Highest envelope element temperature
    #[var(output, ty = Temperature, depends_on = [])]
    pub envelope_temperature_max: f64,
    /// Lowest solar-cell element temperature
    #[var(output, ty = Temperature, depends_on = [])]
    pub cell_temperature_min: f64,
    /// Area-weighted mean solar-cell temperature
    #[var(output, ty = Temperature, depends_on = [])]
    pub cell_temperature_mean: f64,
    /// Highest solar-cell element temperature
    #[var(output, ty = Temperature, depends_on = [])]
    pub cell_temperature_max: f64,
    /// Electrical power drawn from the cells, eq 5.42
    #[var(output, ty = Power, depends_on = [ENV])]
    pub electrical_power: f64,
    /// Envelope stress resultant s d = r dp / 2 (eq 2.8)
    #[var(output, unit = "N/m", depends_on = [air_pressure])]
    pub stress_resultant: f64,
    /// material_strength / safety_factor - stress_resultant (eq 2.9 satisfied when positive)
    #[var(output, unit = "N/m", depends_on = [air_pressure])]
    pub stress_margin: f64,
    /// Energy balance residual since initialisation: dU - (absorbed - emitted - convected - electrical + valve enthalpy)
    #[var(output, unit = "J", depends_on = [])]
    pub energy_residual: f64,
    /// energy_residual over the gross boundary energy
    #[var(output, unit = "1", depends_on = [])]
    pub energy_residual_relative: f64,
    /// Absorbed solar + IR energy since initialisation
    #[var(output, unit = "J", depends_on = [])]
    pub absorbed_energy: f64,
    // ---- calculated parameters
    /// Allowable super-pressure, eq 5.66 (4886 Pa)
    #[var(calculated_parameter, ty = Pressure)]
    pub allowable_superpressure: f64,
    /// Envelope elements in the mesh
    #[var(calculated_parameter)]
    pub envelope_elements: i32,
    /// Membrane elements in the mesh
    #[var(calculated_parameter)]
    pub membrane_elements: i32,
    /// Largest raw row-sum defect of the view factors before the diagonal correction
    #[var(calculated_parameter, unit = "1")]
    pub view_factor_defect: f64,
    // ---- fault inputs (scenario events)
    /// Ballonet valve: 0 regulating (eq 5.45 against p_air + required_superpressure), 1 stuck closed (no flow), 2 stuck open (eq 5.45 against p_air)
    #[var(input, discrete, enumeration = ValveFault, start = ValveFault::Regulating)]
    pub valve_fault: i32,
    // ---- internal
    state: Option<State>,
    /// The last environment inputs the model could use (initialisation or an accepted step): held
    /// for the first step after initialisation if an input is then unusable (see `do_step`).
    #[serde(default)]
    usable_inputs: Option<Inputs>,
    /// A step has been taken since initialisation.
    #[serde(default)]
    stepped: bool,
    /// The inputs the current state is the initial equilibrium of (`None` if it is that of the
    /// fallback values); the first step compares the inputs it gets with these (see `do_step`).
    #[serde(default)]
    equilibrium_inputs: Option<Inputs>,
    membrane_volume_used: f64,
    #[serde(skip)]
    model: Option<Arc<Model>>,
    #[serde(skip)]
    #[var(skip, default = Arc::new(Mutex::new(Workspace::default())))]
    ws: Arc<Mutex<Workspace>>,
    #[serde(skip)]
    init_key: Option<(Config, Inputs)>,
}

impl Thermal {
    /// The physics configuration: the `maps_to` parameters (generated), the helium mass (its
    /// default is the operating point's, not the physics default), the mesh size within its
    /// declared range and the work bounds.
    pub fn config(&self) -> Config {
        Config {
            helium_mass: self.helium_mass,
            n_elements: self.n_elements.clamp(20, MAX_ELEMENTS) as usize,
            solver: SolverOptions {
                equilibrium_work_limit: Some(INITIALISATION_WORK),
                advance_work_limit: Some(STEP_WORK),
                ..SolverOptions::default()
            },
            ..self.mapped_params()
        }
    }

    fn model(&mut self) -> Arc<Model> {
        self.model_and_build_cost().0
    }

    /// The model, rebuilt if needed (after deserialisation), with the estimated CPU seconds the
    /// rebuild took (0 if none).
    fn model_and_build_cost(&mut self) -> (Arc<Model>, f64) {
        let mut cost = 0.0;
        if self.model.is_none() {
            let m = Model::new(&self.config(), self.membrane_volume_used);
            cost = m.build_cost();
            self.model = Some(Arc::new(m));
        }
        (self.model.clone().unwrap(), cost)
    }

    /// Finds the initial equilibrium at `inp` on a mesh built for `inp` alone and makes it the
    /// state. The master's initialisation sweeps change the inputs between calls; a mesh kept
    /// from an earlier sweep would make the result depend on the sweeps' history (and so on the
    /// master's initialisation order), so each change builds anew (0.06 CPU-s at 1200 elements).
    fn solve_equilibrium(
        &mut self,
        cfg: Config,
        inp: Inputs,
        fallback: bool,
        log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        let (model, s, ws) = thermal_physics::build_at_equilibrium_reusing(&cfg, &inp, None)
            .map_err(|e| ModelError::Error(format!("initial equilibrium: {e}")))?;
        self.equilibrium_inputs = (!fallback).then_some(inp);
        self.membrane_volume_used = model.membrane_vb;
        self.envelope_elements = model.ne as i32;
        self.membrane_elements = model.nm as i32;
        self.view_factor_defect = model.encl[0].raw_defect_max.max(model.encl[1].raw_defect_max);
        log.event(&format!(
            "mesh {} envelope + {} membrane elements, membrane volume {:.0} m3, ballonet {}",
            model.ne,
            model.nm,
            model.geom.ballonet_volume(),
            if s.empty { "empty" } else { "holds air" }
        ));
        self.model = Some(model);
        self.ws = Arc::new(Mutex::new(ws));
        self.state = Some(s);
        self.usable_inputs = Some(inp);
        self.stepped = false;
        self.init_key = Some((cfg, inp));
        Ok(())
    }
}

impl FmuModel for Thermal {
    /// The initial equilibrium of the inputs at hand (§5.2.6.3). A master may initialise without
    /// having propagated its connections (FMI 2.0 leaves the sequence to it): an unusable input is
    /// then replaced by the declared start values of the environment inputs (the midsummer
    /// operating point) with a warning naming it, and the state is provisional: the first step
    /// re-solves the equilibrium at the inputs it gets.
    fn initialize(&mut self, _t0: f64, log: &mut dyn Log) -> Result<(), ModelError> {
        let cfg = self.config();
        let inp = match self.unusable_input() {
            None => self.inputs(),
            Some(why) => {
                log.warning(&format!(
                    "initialisation: {why}; the initial equilibrium uses the declared start values of the environment inputs until the first step"
                ));
                Thermal { perfect_tracking: self.perfect_tracking, ..Thermal::default() }.inputs()
            }
        };
        self.allowable_superpressure =
            allowable_super_pressure(self.material_strength, self.safety_factor, self.radius);
        if self.init_key.as_ref() == Some(&(cfg.clone(), inp)) && self.state.is_some() {
            return Ok(());
        }
        let fallback = self.unusable_input().is_some();
        self.solve_equilibrium(cfg, inp, fallback, log)?;
        self.publish();
        Ok(())
    }

    /// A restored state (possibly a corrupted blob) must fit the model its parameters build:
    /// the unknowns' count, finite values in range, a solver history of the same size, and the
    /// held inputs finite; otherwise it is refused naming the field.
    fn validate_state(&self) -> Result<(), ModelError> {
        if let Some(s) = &self.state {
            self.config()
                .check_state(self.membrane_volume_used, s)
                .map_err(|why| ModelError::Error(format!("restored state: {why}")))?;
        }
        if let Some(i) = &self.usable_inputs {
            let finite = [i.direct, i.diffuse, i.reflected, i.t_air, i.p_air, i.rh, i.wind, i.t_ground]
                .into_iter()
                .chain(i.sun)
                .chain(i.ground)
                .all(f64::is_finite);
            if !finite {
                return Err(ModelError::Error(format!("restored state: held inputs {i:?} are not finite")));
            }
        }
        Ok(())
    }

    fn update_outputs(&mut self, _t: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        if self.state.is_some() {
            self.publish();
        }
        Ok(())
    }

    /// One communication step. Unusable inputs (see `unusable_input`) are an error, except at
    /// the first step after initialisation, which then holds the initialisation's inputs with a
    /// warning: importers that propagate connections only after stepping (fmpy's
    /// `simulate_ssp`) present every connected input as 0 there. Bounded work: a step that
    /// needs more internal steps than the solver's bound (10 000), or whose internal steps would
    /// cost more than `STEP_WORK` (with a model rebuilt after deserialisation, less its cost), is
    /// refused with fmi2Discard, and so is a step whose Newton work reaches that bound.
    fn do_step(&mut self, _t: f64, h: f64, log: &mut dyn Log) -> Result<(), ModelError> {
        if !self.stepped && self.unusable_input().is_none() && self.equilibrium_inputs != Some(self.inputs()) {
            // The state is the equilibrium of other inputs than the ones the master now sets at
            // the start time (it initialised without propagating, or in a different order, or from
            // fallback values): re-solve it for these, on a mesh built for them, so that the run
            // starts from the same state whatever the initialisation sequence was.
            let inp = self.inputs();
            log.event("first step: the inputs differ from those of the initial equilibrium; it is re-solved for them");
            self.solve_equilibrium(self.config(), inp, false, log)?;
        }
        let (model, build_cost) = self.model_and_build_cost();
        let inp = match (self.unusable_input(), self.usable_inputs) {
            (None, _) => self.inputs(),
            (Some(why), Some(held)) if !self.stepped => {
                log.warning(&format!("{why}; the first step after initialisation holds the initialisation's inputs"));
                held
            }
            (Some(why), _) => return Err(ModelError::Error(why)),
        };
        let s = self.state.as_ref().ok_or_else(|| ModelError::Error("not initialised".into()))?;
        let ws = self.ws.clone();
        let mut ws = ws.lock().unwrap_or_else(|e| e.into_inner());
        let s1 = model
            .advance_within(&mut ws, &inp, s, h, STEP_WORK - build_cost)
            .map_err(|e| ModelError::Discard(e.to_string()))?;
        self.state = Some(s1);
        self.usable_inputs = Some(inp);
        self.stepped = true;
        self.publish();
        Ok(())
    }
}

/// `valve_fault`: how the ballonet valve acts (`thermal_physics::ValveState`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, fmi_export::FmuEnum)]
pub enum ValveFault {
    /// Regulating against p_air + required_superpressure (the thesis' model, eq 5.45).
    Regulating = 0,
    /// Stuck closed: no air in or out, the ballonet air mass is fixed.
    StuckClosed = 1,
    /// Stuck open: a plain opening, eq 5.45 against the ambient pressure.
    StuckOpen = 2,
}

fmi_export::export_fmu!(Thermal);

#[cfg(test)]
mod tests;
