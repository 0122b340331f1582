//! `Thermal` FMU: the chapter-5 thermal model of the ballonet solar aerostat (Greenhalgh 2017),
//! a wrapper of `physics/thermal`. At initialisation it builds the mesh, view factors and
//! radiosity operators (held in an `Arc`, rebuilt lazily after deserialisation from the
//! serialised membrane volume) and finds the equilibrium state for the inputs (§5.2.6.3); each
//! `fmi2DoStep` integrates the implicit-Euler model in internal steps ≤ `max_substep`.
#![allow(non_snake_case)]

use std::sync::{Arc, Mutex};

use fmi_export::model_description::DefaultExperiment;
use fmi_export::{FmuModel, Log, ModelError, Var};
use serde::{Deserialize, Serialize};
use thermal_physics::props::{allowable_super_pressure, Layer, Materials};
use thermal_physics::{Config, Inputs, Model, State, Workspace};

#[derive(Clone, Serialize, Deserialize)]
pub struct Thermal {
    // ---- parameters
    pub helium_mass: f64,
    pub required_superpressure: f64,
    pub valve_area: f64,
    pub valve_discharge_coefficient: f64,
    pub n_elements: i32,
    pub max_substep: f64,
    pub membrane_volume: f64,
    pub radius: f64,
    pub cap_half_angle: f64,
    pub perfect_tracking: bool,
    pub min_tracking_elevation: f64,
    pub clamp_ir_transmittance: bool,
    pub diffuse_clipping: bool,
    pub alpha_envelope: f64,
    pub eps_envelope_external: f64,
    pub eps_envelope_internal: f64,
    pub envelope_thickness: f64,
    pub alpha_glass: f64,
    pub eps_glass: f64,
    pub alpha_cells: f64,
    pub cell_efficiency: f64,
    pub cell_temperature_coefficient: f64,
    pub material_strength: f64,
    pub safety_factor: f64,
    /// No effect (kept so that the systems that set it still load). It used to drop the cached
    /// Newton factorisation at every fmi2DoStep for bit-for-bit reruns from a restored FMU
    /// state; that holds without it: the state records the Jacobian's linearisation point and a
    /// restored state whose factorisation the workspace does not hold gets exactly that one
    /// rebuilt, so keeping the workspace across steps changes no bit of the results (test
    /// `kept_and_fresh_workspaces_give_the_same_bits` of thermal-physics).
    #[serde(default)]
    pub reset_solver_each_step: bool,
    // ---- inputs
    pub direct_normal_irradiance: f64,
    pub diffuse_irradiance: f64,
    pub reflected_irradiance: f64,
    pub sun_body_x: f64,
    pub sun_body_y: f64,
    pub sun_body_z: f64,
    pub ground_body_x: f64,
    pub ground_body_y: f64,
    pub ground_body_z: f64,
    pub sun_elevation: f64,
    pub air_temperature: f64,
    pub air_pressure: f64,
    pub relative_humidity: f64,
    pub wind_speed: f64,
    pub ground_temperature: f64,
    // ---- outputs
    pub gas_temperature: f64,
    pub ballonet_temperature: f64,
    pub gas_pressure: f64,
    pub superpressure: f64,
    pub ballonet_volume: f64,
    pub ballonet_air_mass: f64,
    pub valve_mass_flow: f64,
    pub net_buoyancy: f64,
    pub envelope_temperature_min: f64,
    pub envelope_temperature_mean: f64,
    pub envelope_temperature_max: f64,
    pub cell_temperature_min: f64,
    pub cell_temperature_mean: f64,
    pub cell_temperature_max: f64,
    pub electrical_power: f64,
    pub stress_resultant: f64,
    pub stress_margin: f64,
    pub energy_residual: f64,
    pub energy_residual_relative: f64,
    pub absorbed_energy: f64,
    // ---- calculated parameters
    pub allowable_superpressure: f64,
    pub envelope_elements: i32,
    pub membrane_elements: i32,
    pub view_factor_defect: f64,
    // ---- internal
    state: Option<State>,
    /// The last environment inputs the model could use (initialisation or an accepted step): held
    /// for the first step after initialisation if an input is then unusable (see `do_step`).
    #[serde(default)]
    usable_inputs: Option<Inputs>,
    /// A step has been taken since initialisation.
    #[serde(default)]
    stepped: bool,
    membrane_volume_used: f64,
    #[serde(skip)]
    model: Option<Arc<Model>>,
    #[serde(skip)]
    ws: Arc<Mutex<Workspace>>,
    #[serde(skip)]
    init_key: Option<(Config, Inputs)>,
}

impl Default for Thermal {
    fn default() -> Self {
        let c = Config::default();
        let m = Materials::default();
        let i = Inputs::default();
        Thermal {
            helium_mass: c.helium_mass,
            required_superpressure: c.required_superpressure,
            valve_area: c.valve_area,
            valve_discharge_coefficient: c.valve_cd,
            n_elements: 1000,
            max_substep: c.max_substep,
            membrane_volume: 0.0,
            radius: c.radius,
            cap_half_angle: c.cap_half_angle,
            perfect_tracking: false,
            min_tracking_elevation: 0.0,
            clamp_ir_transmittance: false,
            diffuse_clipping: false,
            alpha_envelope: m.alpha_env,
            eps_envelope_external: m.eps_env_ext,
            eps_envelope_internal: m.eps_env_int,
            envelope_thickness: m.envelope.thickness,
            alpha_glass: m.alpha_glass,
            eps_glass: m.eps_glass,
            alpha_cells: m.alpha_pv,
            cell_efficiency: m.eta0,
            cell_temperature_coefficient: m.eta_ct,
            material_strength: 15.88e3 / 0.05,
            safety_factor: 4.0,
            reset_solver_each_step: false,
            direct_normal_irradiance: 0.0,
            diffuse_irradiance: 0.0,
            reflected_irradiance: 0.0,
            sun_body_x: 0.0,
            sun_body_y: 0.0,
            sun_body_z: 1.0,
            ground_body_x: 0.0,
            ground_body_y: 0.0,
            ground_body_z: -1.0,
            sun_elevation: std::f64::consts::FRAC_PI_2,
            air_temperature: i.t_air,
            air_pressure: i.p_air,
            relative_humidity: i.rh,
            wind_speed: i.wind,
            ground_temperature: i.t_ground,
            gas_temperature: 0.0,
            ballonet_temperature: 0.0,
            gas_pressure: 0.0,
            superpressure: 0.0,
            ballonet_volume: 0.0,
            ballonet_air_mass: 0.0,
            valve_mass_flow: 0.0,
            net_buoyancy: 0.0,
            envelope_temperature_min: 0.0,
            envelope_temperature_mean: 0.0,
            envelope_temperature_max: 0.0,
            cell_temperature_min: 0.0,
            cell_temperature_mean: 0.0,
            cell_temperature_max: 0.0,
            electrical_power: 0.0,
            stress_resultant: 0.0,
            stress_margin: 0.0,
            energy_residual: 0.0,
            energy_residual_relative: 0.0,
            absorbed_energy: 0.0,
            allowable_superpressure: 0.0,
            envelope_elements: 0,
            membrane_elements: 0,
            view_factor_defect: 0.0,
            state: None,
            usable_inputs: None,
            stepped: false,
            membrane_volume_used: 0.0,
            model: None,
            ws: Arc::new(Mutex::new(Workspace::default())),
            init_key: None,
        }
    }
}

impl Thermal {
    pub fn config(&self) -> Config {
        let mut m = Materials::default();
        m.alpha_env = self.alpha_envelope;
        m.eps_env_ext = self.eps_envelope_external;
        m.eps_env_int = self.eps_envelope_internal;
        m.eps_membrane = self.eps_envelope_internal;
        m.envelope = Layer { thickness: self.envelope_thickness, ..m.envelope };
        m.membrane = m.envelope;
        m.alpha_glass = self.alpha_glass;
        m.eps_glass = self.eps_glass;
        m.alpha_pv = self.alpha_cells;
        m.eta0 = self.cell_efficiency;
        m.eta_ct = self.cell_temperature_coefficient;
        Config {
            radius: self.radius,
            n_elements: self.n_elements.clamp(20, 2000) as usize,
            cap_half_angle: self.cap_half_angle,
            materials: m,
            helium_mass: self.helium_mass,
            required_superpressure: self.required_superpressure,
            valve_area: self.valve_area,
            valve_cd: self.valve_discharge_coefficient,
            max_substep: self.max_substep,
            membrane_volume: self.membrane_volume,
            ..Config::default()
        }
    }

    pub fn inputs(&self) -> Inputs {
        let (sun, ground) = if self.perfect_tracking {
            let e = self.sun_elevation.max(self.min_tracking_elevation);
            ([0.0, 0.0, 1.0], [-e.cos(), 0.0, -e.sin()])
        } else {
            ([self.sun_body_x, self.sun_body_y, self.sun_body_z], [self.ground_body_x, self.ground_body_y, self.ground_body_z])
        };
        Inputs {
            direct: self.direct_normal_irradiance,
            diffuse: self.diffuse_irradiance,
            reflected: self.reflected_irradiance,
            sun,
            ground,
            t_air: self.air_temperature,
            p_air: self.air_pressure,
            rh: self.relative_humidity,
            wind: self.wind_speed,
            t_ground: self.ground_temperature,
        }
    }

    /// The first environment input the model cannot use, with why. The declared ranges of
    /// `air_pressure`, `air_temperature` and `ground_temperature` start at the physical bound 0
    /// (importers such as fmpy's `simulate_ssp` set unpropagated inputs to 0); the model needs
    /// p_air ≥ 100 Pa, T_air ≥ 100 K, T_ground ≥ 150 K, and unit Sun / ground vectors.
    pub fn unusable_input(&self) -> Option<String> {
        let checks = [
            ("air_pressure", self.air_pressure, self.air_pressure >= 100.0, "at least 100 Pa"),
            ("air_temperature", self.air_temperature, self.air_temperature >= 100.0, "at least 100 K"),
            ("ground_temperature", self.ground_temperature, self.ground_temperature >= 150.0, "at least 150 K"),
        ];
        for (name, v, ok, need) in checks {
            if !(ok && v.is_finite()) {
                return Some(format!("{name} = {v} is not usable (the model needs {need})"));
            }
        }
        if !self.perfect_tracking {
            let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            for (name, v) in [("sun_body", [self.sun_body_x, self.sun_body_y, self.sun_body_z]), ("ground_body", [self.ground_body_x, self.ground_body_y, self.ground_body_z])] {
                let n = norm(v);
                if !(n > 0.5 && n < 2.0) {
                    return Some(format!("{name}_x/y/z = {v:?} is not usable (the model needs a unit vector)"));
                }
            }
        }
        None
    }

    /// The inputs for the model: the current ones if usable, else the last usable ones (outputs
    /// stay finite while an importer has not yet propagated its connections).
    fn effective_inputs(&self) -> Inputs {
        match (self.unusable_input(), self.usable_inputs) {
            (Some(_), Some(held)) => held,
            _ => self.inputs(),
        }
    }

    fn model(&mut self) -> Arc<Model> {
        if self.model.is_none() {
            self.model = Some(Arc::new(Model::new(&self.config(), self.membrane_volume_used)));
        }
        self.model.clone().unwrap()
    }

    fn publish(&mut self) {
        let model = self.model();
        let inp = self.effective_inputs();
        let s = self.state.as_ref().expect("initialised");
        let o = model.outputs(&inp, s);
        self.gas_temperature = o.t_gas;
        self.ballonet_temperature = o.t_ballonet;
        self.gas_pressure = o.pressure;
        self.superpressure = o.superpressure;
        self.ballonet_volume = o.ballonet_volume;
        self.ballonet_air_mass = o.ballonet_mass;
        self.valve_mass_flow = o.valve_flow;
        self.net_buoyancy = o.net_buoyancy;
        self.envelope_temperature_min = o.env_min;
        self.envelope_temperature_mean = o.env_mean;
        self.envelope_temperature_max = o.env_max;
        self.cell_temperature_min = o.cell_min;
        self.cell_temperature_mean = o.cell_mean;
        self.cell_temperature_max = o.cell_max;
        self.electrical_power = o.power;
        self.stress_resultant = o.stress;
        self.stress_margin = self.material_strength / self.safety_factor - o.stress;
        self.energy_residual = s.ledger.residual();
        self.energy_residual_relative = s.ledger.relative_residual();
        self.absorbed_energy = s.ledger.absorbed;
    }
}

const ENV: &[&str] = &[
    "direct_normal_irradiance", "diffuse_irradiance", "reflected_irradiance", "sun_body_x", "sun_body_y", "sun_body_z",
    "ground_body_x", "ground_body_y", "ground_body_z", "sun_elevation", "air_temperature", "air_pressure",
    "relative_humidity", "wind_speed", "ground_temperature",
];

impl FmuModel for Thermal {
    const MODEL_IDENTIFIER: &'static str = "Thermal";
    const DESCRIPTION: &'static str = "Thermal model of the ballonet solar aerostat (Greenhalgh 2017 ch 5): meshed envelope, three-layer array, ballonet membrane, helium and ballonet air, valve";

    fn variables() -> Vec<Var<Self>> {
        type V = Var<Thermal>;
        vec![
            V::real("helium_mass", |m| &mut m.helium_mass).parameter().unit("kg").range(1.0, 1e6).describe("Helium mass m_He (5.4: 13 368 kg initial estimate)"),
            V::real("required_superpressure", |m| &mut m.required_superpressure).parameter().of_type("Pressure").range(0.0, 1e5).describe("Required super-pressure: the valve regulates the ballonet against p_air + this (5.2.5.3)"),
            V::real("valve_area", |m| &mut m.valve_area).parameter().unit("m2").range(0.0, 10.0).describe("Ballonet valve area A_v (0.032 m2, 5.6)"),
            V::real("valve_discharge_coefficient", |m| &mut m.valve_discharge_coefficient).parameter().unit("1").range(0.0, 2.0).describe("Valve discharge coefficient C_v (eq 5.45; not given in the thesis)"),
            V::integer("n_elements", |m| &mut m.n_elements).parameter().range(20.0, 2000.0).describe("Target number of envelope triangles (latitude-longitude mesh; the actual count is envelope_elements)"),
            V::real("max_substep", |m| &mut m.max_substep).parameter().unit("s").range(0.01, 3600.0).describe("Largest internal implicit-Euler step"),
            V::real("membrane_volume", |m| &mut m.membrane_volume).parameter().unit("m3").range(0.0, 2e5).describe("Ballonet volume used to place the flat membrane; 0 = the initial equilibrium volume"),
            V::real("radius", |m| &mut m.radius).parameter().unit("m").range(1.0, 100.0).describe("Envelope radius"),
            V::real("cap_half_angle", |m| &mut m.cap_half_angle).parameter().of_type("Angle").range(0.0, 3.1416).describe("Half-angle a of the solar-array cap about +z_body (60 deg)"),
            V::boolean("perfect_tracking", |m| &mut m.perfect_tracking).parameter().describe("Perfect Sun tracking: Sun along +z_body, ground direction from the sun_elevation input (vector inputs ignored)"),
            V::real("min_tracking_elevation", |m| &mut m.min_tracking_elevation).parameter().of_type("Angle").range(-1.6, 1.6).describe("With perfect_tracking: the array axis never points below this elevation (at night)"),
            V::boolean("clamp_ir_transmittance", |m| &mut m.clamp_ir_transmittance).parameter().describe("Clamp eq 5.21 to [0, 1] (as printed it exceeds 1 at 6 km)"),
            V::boolean("diffuse_clipping", |m| &mut m.diffuse_clipping).parameter().describe("Apply the 'cos(phi) = 0 outside +-90 deg' sentence of 5.2.4.6 to eqs 5.14-5.15"),
            V::real("alpha_envelope", |m| &mut m.alpha_envelope).parameter().unit("1").range(0.0, 1.0).describe("Envelope external solar absorptivity (Table 5.2: 0.39)"),
            V::real("eps_envelope_external", |m| &mut m.eps_envelope_external).parameter().unit("1").range(0.0, 1.0).describe("Envelope external emissivity (0.87)"),
            V::real("eps_envelope_internal", |m| &mut m.eps_envelope_internal).parameter().unit("1").range(0.01, 0.999).describe("Envelope (and membrane) internal emissivity (0.90)"),
            V::real("envelope_thickness", |m| &mut m.envelope_thickness).parameter().unit("m").range(1e-6, 0.01).describe("Envelope thickness (0.406 mm)"),
            V::real("alpha_glass", |m| &mut m.alpha_glass).parameter().unit("1").range(0.0, 1.0).describe("Cover-glass absorptivity (Table 5.1: 0.24)"),
            V::real("eps_glass", |m| &mut m.eps_glass).parameter().unit("1").range(0.0, 1.0).describe("Cover-glass emissivity (0.86)"),
            V::real("alpha_cells", |m| &mut m.alpha_cells).parameter().unit("1").range(0.0, 1.0).describe("Solar-cell absorptivity (0.64)"),
            V::real("cell_efficiency", |m| &mut m.cell_efficiency).parameter().unit("1").range(0.0, 1.0).describe("Cell efficiency eta_0 at 298.15 K (eq 5.42: 0.2)"),
            V::real("cell_temperature_coefficient", |m| &mut m.cell_temperature_coefficient).parameter().unit("1/K").range(0.0, 0.1).describe("Efficiency-temperature coefficient C_t (1e-3 1/K)"),
            V::real("material_strength", |m| &mut m.material_strength).parameter().unit("N/m").range(1.0, 1e7).describe("Envelope mechanical resistance s d (15.88 kN/50 mm = 317 600 N/m)"),
            V::real("safety_factor", |m| &mut m.safety_factor).parameter().unit("1").range(1.0, 20.0).describe("Envelope factor of safety f_s (4)"),
            V::real("direct_normal_irradiance", |m| &mut m.direct_normal_irradiance).input().of_type("Irradiance").range(0.0, 2000.0).describe("Direct normal irradiance I_D"),
            V::real("diffuse_irradiance", |m| &mut m.diffuse_irradiance).input().of_type("Irradiance").range(0.0, 2000.0).describe("Diffuse irradiance I_S"),
            V::real("reflected_irradiance", |m| &mut m.reflected_irradiance).input().of_type("Irradiance").range(0.0, 2000.0).describe("Ground-reflected irradiance I_R"),
            V::real("sun_body_x", |m| &mut m.sun_body_x).input().unit("1").describe("Unit vector to the Sun, body frame x"),
            V::real("sun_body_y", |m| &mut m.sun_body_y).input().unit("1").describe("Unit vector to the Sun, body frame y"),
            V::real("sun_body_z", |m| &mut m.sun_body_z).input().unit("1").describe("Unit vector to the Sun, body frame z (array axis)"),
            V::real("ground_body_x", |m| &mut m.ground_body_x).input().unit("1").describe("Unit vector to the ground (nadir), body frame x"),
            V::real("ground_body_y", |m| &mut m.ground_body_y).input().unit("1").describe("Unit vector to the ground (nadir), body frame y"),
            V::real("ground_body_z", |m| &mut m.ground_body_z).input().unit("1").describe("Unit vector to the ground (nadir), body frame z"),
            V::real("sun_elevation", |m| &mut m.sun_elevation).input().of_type("Angle").describe("Sun elevation (used with perfect_tracking)"),
            V::real("air_temperature", |m| &mut m.air_temperature).input().of_type("Temperature").range(0.0, 400.0).describe("Ambient air temperature"),
            V::real("air_pressure", |m| &mut m.air_pressure).input().of_type("Pressure").range(0.0, 2e5).describe("Ambient air pressure"),
            V::real("relative_humidity", |m| &mut m.relative_humidity).input().unit("1").range(0.0, 1.0).describe("Relative humidity (fraction) for the sky temperature, eqs 5.25-5.26"),
            V::real("wind_speed", |m| &mut m.wind_speed).input().unit("m/s").range(0.0, 200.0).describe("Wind speed relative to the aerostat (external convection, eq 5.37)"),
            V::real("ground_temperature", |m| &mut m.ground_temperature).input().of_type("Temperature").range(0.0, 400.0).describe("Ground temperature (eq 5.20)"),
            V::real("gas_temperature", |m| &mut m.gas_temperature).output().of_type("Temperature").depends_on(&[]).describe("Helium temperature"),
            V::real("ballonet_temperature", |m| &mut m.ballonet_temperature).output().of_type("Temperature").depends_on(&[]).describe("Ballonet air temperature"),
            V::real("gas_pressure", |m| &mut m.gas_pressure).output().of_type("Pressure").depends_on(&[]).describe("Gas pressure (helium and ballonet air)"),
            V::real("superpressure", |m| &mut m.superpressure).output().of_type("Pressure").depends_on(&["air_pressure"]).describe("Gas pressure minus ambient pressure"),
            V::real("ballonet_volume", |m| &mut m.ballonet_volume).output().unit("m3").depends_on(&[]).describe("Ballonet air volume"),
            V::real("ballonet_air_mass", |m| &mut m.ballonet_air_mass).output().unit("kg").depends_on(&[]).describe("Ballonet air mass"),
            V::real("valve_mass_flow", |m| &mut m.valve_mass_flow).output().unit("kg/s").depends_on(&["air_pressure", "air_temperature"]).describe("Valve mass flow into the ballonet (eq 5.45)"),
            V::real("net_buoyancy", |m| &mut m.net_buoyancy).output().unit("N").depends_on(&["air_pressure", "air_temperature"]).describe("Net buoyancy, eq 5.69"),
            V::real("envelope_temperature_min", |m| &mut m.envelope_temperature_min).output().of_type("Temperature").depends_on(&[]).describe("Lowest envelope element temperature"),
            V::real("envelope_temperature_mean", |m| &mut m.envelope_temperature_mean).output().of_type("Temperature").depends_on(&[]).describe("Area-weighted mean envelope temperature"),
            V::real("envelope_temperature_max", |m| &mut m.envelope_temperature_max).output().of_type("Temperature").depends_on(&[]).describe("Highest envelope element temperature"),
            V::real("cell_temperature_min", |m| &mut m.cell_temperature_min).output().of_type("Temperature").depends_on(&[]).describe("Lowest solar-cell element temperature"),
            V::real("cell_temperature_mean", |m| &mut m.cell_temperature_mean).output().of_type("Temperature").depends_on(&[]).describe("Area-weighted mean solar-cell temperature"),
            V::real("cell_temperature_max", |m| &mut m.cell_temperature_max).output().of_type("Temperature").depends_on(&[]).describe("Highest solar-cell element temperature"),
            V::real("electrical_power", |m| &mut m.electrical_power).output().of_type("Power").depends_on(ENV).describe("Electrical power drawn from the cells, eq 5.42"),
            V::real("stress_resultant", |m| &mut m.stress_resultant).output().unit("N/m").depends_on(&["air_pressure"]).describe("Envelope stress resultant s d = r dp / 2 (eq 2.8)"),
            V::real("stress_margin", |m| &mut m.stress_margin).output().unit("N/m").depends_on(&["air_pressure"]).describe("material_strength / safety_factor - stress_resultant (eq 2.9 satisfied when positive)"),
            V::real("energy_residual", |m| &mut m.energy_residual).output().unit("J").depends_on(&[]).describe("Energy balance residual since initialisation: dU - (absorbed - emitted - convected - electrical + valve enthalpy)"),
            V::real("energy_residual_relative", |m| &mut m.energy_residual_relative).output().unit("1").depends_on(&[]).describe("energy_residual over the gross boundary energy"),
            V::real("absorbed_energy", |m| &mut m.absorbed_energy).output().unit("J").depends_on(&[]).describe("Absorbed solar + IR energy since initialisation"),
            V::real("allowable_superpressure", |m| &mut m.allowable_superpressure).calculated_parameter().of_type("Pressure").describe("Allowable super-pressure, eq 5.66 (4886 Pa)"),
            V::integer("envelope_elements", |m| &mut m.envelope_elements).calculated_parameter().describe("Envelope elements in the mesh"),
            V::integer("membrane_elements", |m| &mut m.membrane_elements).calculated_parameter().describe("Membrane elements in the mesh"),
            V::real("view_factor_defect", |m| &mut m.view_factor_defect).calculated_parameter().unit("1").describe("Largest raw row-sum defect of the view factors before the diagonal correction"),
            V::boolean("reset_solver_each_step", |m| &mut m.reset_solver_each_step).parameter().describe("Drop the cached (stale) Newton Jacobian at the start of every step: each step then depends only on the FMU state and inputs, so a run restored from a saved FMU state reproduces the original bit for bit (the cache is solver workspace, not FMU state)"),
        ]
    }

    fn default_experiment() -> DefaultExperiment {
        DefaultExperiment { start_time: 0.0, stop_time: 3600.0, step_size: 60.0, tolerance: None }
    }

    fn initialize(&mut self, _t0: f64, log: &mut dyn Log) -> Result<(), ModelError> {
        if let Some(why) = self.unusable_input() {
            return Err(ModelError::Error(format!("initialisation: {why}")));
        }
        let cfg = self.config();
        let inp = self.inputs();
        self.allowable_superpressure = allowable_super_pressure(self.material_strength, self.safety_factor, self.radius);
        if self.init_key.as_ref() == Some(&(cfg.clone(), inp)) && self.state.is_some() {
            return Ok(());
        }
        let (model, s, ws) = thermal_physics::build_at_equilibrium(&cfg, &inp).map_err(|e| ModelError::Error(format!("initial equilibrium: {e}")))?;
        self.membrane_volume_used = model.membrane_vb;
        self.envelope_elements = model.ne as i32;
        self.membrane_elements = model.nm as i32;
        self.view_factor_defect = model.encl[0].raw_defect_max.max(model.encl[1].raw_defect_max);
        log.event(&format!(
            "mesh {} envelope + {} membrane elements, membrane volume {:.0} m3, ballonet {}",
            model.ne, model.nm, model.geom.ballonet_volume(), if s.empty { "empty" } else { "holds air" }
        ));
        self.model = Some(Arc::new(model));
        self.ws = Arc::new(Mutex::new(ws));
        self.state = Some(s);
        self.usable_inputs = Some(inp);
        self.stepped = false;
        self.init_key = Some((cfg, inp));
        self.publish();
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
    /// needs more internal steps than the solver's bound (10 000) is refused with fmi2Discard.
    fn do_step(&mut self, _t: f64, h: f64, log: &mut dyn Log) -> Result<(), ModelError> {
        let model = self.model();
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
        let s1 = model.advance(&mut ws, &inp, s, h).map_err(|e| ModelError::Discard(e.to_string()))?;
        self.state = Some(s1);
        self.usable_inputs = Some(inp);
        self.stepped = true;
        self.publish();
        Ok(())
    }
}

fmi_export::export_fmu!(Thermal);

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_export::NoLog;

    fn small() -> Thermal {
        Thermal { n_elements: 150, max_substep: 60.0, helium_mass: 12_000.0, ..Thermal::default() }
    }

    #[test]
    fn initialises_at_equilibrium_and_holds_it() {
        let mut m = small();
        m.initialize(0.0, &mut NoLog).unwrap();
        let t0 = m.gas_temperature;
        assert!((m.allowable_superpressure - 4886.15).abs() < 0.1);
        assert!(m.envelope_elements > 100);
        m.do_step(0.0, 600.0, &mut NoLog).unwrap();
        assert!((m.gas_temperature - t0).abs() < 1e-3, "{t0} {}", m.gas_temperature);
        // dark ISA: ballonet holds air at p_air + required super-pressure
        assert!(m.ballonet_air_mass > 0.0);
        assert!((m.superpressure - m.required_superpressure).abs() < 1.0, "{}", m.superpressure);
    }

    #[test]
    fn restored_state_continues_bit_for_bit() {
        // the shared workspace holds a later Jacobian when the saved state is restored: the
        // solver rebuilds the one recorded in the state, so the continuation is identical
        let mut m = Thermal { direct_normal_irradiance: 800.0, ..small() };
        m.initialize(0.0, &mut NoLog).unwrap();
        m.do_step(0.0, 120.0, &mut NoLog).unwrap();
        m.direct_normal_irradiance = 300.0;
        let saved = m.clone();
        let bytes = bincode::serialize(&m).unwrap();
        let run = |m: &mut Thermal| -> Vec<u64> {
            let mut out = vec![];
            for k in 0..4 {
                m.air_temperature = 249.15 + k as f64;
                m.do_step(120.0 + 60.0 * k as f64, 60.0, &mut NoLog).unwrap();
                out.extend([m.gas_temperature, m.superpressure, m.cell_temperature_max, m.ballonet_air_mass].map(f64::to_bits));
            }
            out
        };
        let a = run(&mut m);
        let mut again = saved.clone();
        let b = run(&mut again);
        let mut fresh: Thermal = bincode::deserialize(&bytes).unwrap();
        let c = run(&mut fresh);
        assert_eq!(a, b);
        assert_eq!(a, c);
    }

    #[test]
    fn state_round_trip_reproduces_the_step() {
        let mut m = small();
        m.direct_normal_irradiance = 1000.0;
        m.initialize(0.0, &mut NoLog).unwrap();
        m.direct_normal_irradiance = 0.0;
        let bytes = bincode::serialize(&m).unwrap();
        let mut r: Thermal = bincode::deserialize(&bytes).unwrap();
        m.do_step(0.0, 300.0, &mut NoLog).unwrap();
        r.do_step(0.0, 300.0, &mut NoLog).unwrap();
        assert!((m.gas_temperature - r.gas_temperature).abs() < 1e-6);
        assert!(m.energy_residual_relative < 1e-6);
    }
}

#[cfg(test)]
mod robustness_tests {
    use super::*;
    use fmi_export::NoLog;

    /// Records warnings.
    #[derive(Default)]
    struct Warnings(Vec<String>);
    impl Log for Warnings {
        fn event(&mut self, _msg: &str) {}
        fn warning(&mut self, msg: &str) {
            self.0.push(msg.to_string());
        }
    }

    fn small() -> Thermal {
        Thermal { n_elements: 60, ..Thermal::default() }
    }

    /// fmi2DoStep(1e10) and (1e300) never returned: now refused at once with fmi2Discard, the
    /// state untouched (the next ordinary step gives the bits of an instance that never saw it).
    #[test]
    fn huge_communication_steps_are_discarded_with_bounded_work() {
        let mut m = small();
        m.initialize(0.0, &mut NoLog).unwrap();
        let mut twin = m.clone();
        for h in [1e10, 1e300, f64::MAX] {
            match m.do_step(0.0, h, &mut NoLog) {
                Err(ModelError::Discard(msg)) => assert!(msg.contains("internal steps") && msg.contains("10000"), "{msg}"),
                Err(ModelError::Error(msg)) => panic!("h = {h}: error {msg}"),
                Ok(()) => panic!("h = {h} accepted"),
            }
        }
        m.do_step(0.0, 60.0, &mut NoLog).unwrap();
        twin.do_step(0.0, 60.0, &mut NoLog).unwrap();
        assert_eq!(m.gas_temperature.to_bits(), twin.gas_temperature.to_bits());
        assert!(m.gas_temperature.is_finite() && m.superpressure.is_finite() && m.net_buoyancy.is_finite());
    }

    /// fmpy's simulate_ssp sets every connected input to 0 before the first propagation: the
    /// first step holds the initialisation's inputs with a warning naming the variable (and
    /// gives the bits of a step with those inputs); an input still unusable at the next step is
    /// an error naming variable and value; outputs stay finite throughout.
    #[test]
    fn unpropagated_zero_inputs_are_held_for_the_first_step_only() {
        let mut m = Thermal { direct_normal_irradiance: 500.0, ..small() };
        m.initialize(0.0, &mut NoLog).unwrap();
        let mut reference = m.clone();
        reference.do_step(0.0, 60.0, &mut NoLog).unwrap();
        for f in [&mut m.air_pressure, &mut m.air_temperature, &mut m.ground_temperature, &mut m.sun_body_z, &mut m.direct_normal_irradiance] {
            *f = 0.0;
        }
        m.update_outputs(0.0, &mut NoLog).unwrap();
        assert!(m.net_buoyancy.is_finite() && m.superpressure.is_finite(), "{} {}", m.net_buoyancy, m.superpressure);
        let mut log = Warnings::default();
        m.do_step(0.0, 60.0, &mut log).unwrap();
        assert_eq!(log.0.len(), 1, "{:?}", log.0);
        assert!(log.0[0].contains("air_pressure = 0"), "{:?}", log.0);
        assert_eq!(m.gas_temperature.to_bits(), reference.gas_temperature.to_bits());
        assert_eq!(m.cell_temperature_max.to_bits(), reference.cell_temperature_max.to_bits());
        match m.do_step(60.0, 60.0, &mut NoLog) {
            Err(ModelError::Error(msg)) => assert!(msg.contains("air_pressure = 0") && msg.contains("100 Pa"), "{msg}"),
            other => panic!("{:?}", other.map(|_| ())),
        }
        // propagated: usable again
        m.air_pressure = 47_181.0;
        m.air_temperature = 249.15;
        m.ground_temperature = 288.15;
        m.sun_body_z = 1.0;
        m.do_step(60.0, 60.0, &mut NoLog).unwrap();
        assert!(m.gas_temperature.is_finite());
    }

    /// At initialisation the model must use its inputs: an unusable one is an error naming it.
    #[test]
    fn unusable_inputs_at_initialisation_are_an_error_naming_the_variable() {
        let mut m = Thermal { air_pressure: 0.0, ..small() };
        match m.initialize(0.0, &mut NoLog) {
            Err(ModelError::Error(msg)) => assert!(msg.contains("air_pressure = 0"), "{msg}"),
            other => panic!("{:?}", other.map(|_| ())),
        }
        let mut m = Thermal { ground_body_x: 0.0, ground_body_y: 0.0, ground_body_z: 0.0, ..small() };
        assert!(matches!(m.initialize(0.0, &mut NoLog), Err(ModelError::Error(msg)) if msg.contains("ground_body")));
    }
}
