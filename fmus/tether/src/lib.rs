//! `Tether` FMU: the 6 km tether of the solar aerostat of Greenhalgh (2017) — static shape
//! (thesis 2.2.6.1, eqs 2.12–2.18) or 3-D lumped-mass dynamics (2.3, 4.5.2, after Redi et al.
//! 2011) — as an FMI 2.0 co-simulation FMU. A thin wrapper of the `tether` library
//! (`physics/tether`) with the air and mean wind of the shared `atmosphere` library
//! ([`air::SharedAtmosphereAir`]).
//!
//! * `mode = 0` (static): outputs are the converged static solution for the current inputs; the
//!   solve (~0.1 ms) is repeated only when an input (or the built-in gust) changes.
//! * `mode = 1` (dynamic): at initialisation the static solution for the start inputs is taken
//!   as the state at rest; `do_step` integrates the lumped-mass model with internal sub-steps
//!   below the explicit stability limit (symplectic Euler, 6.7 ms for the baseline), the inputs
//!   held over chunks of at most 0.1 s (the built-in gust is sampled at each chunk midpoint).
//!
//! FMU state: every field is serialised except the dynamic model object, which is rebuilt from
//! the parameters and `dynamic_state` (= `DynamicTether::to_vec`, kept after every step).
#![allow(non_snake_case)]

pub mod air;
pub mod sizing;

use fmi_export::{FmuModel, FmuVariables, Log, ModelError};
use serde::{Deserialize, Serialize};
use tether::{
    solve_static, DiscreteGust, DynamicOptions, DynamicTether, StaticOptions, StaticSolution, TetherError,
    TetherInputs, TetherOutputs, TetherParams,
};

pub use air::{Air, SharedAtmosphereAir};

/// Longest interval over which `do_step` holds the inputs (and the built-in gust) constant (s).
pub const INPUT_HOLD_S: f64 = 0.1;

/// Work bound of one dynamic-mode `fmi2DoStep`: node updates (sub-steps × nodes). 1e6 is
/// ≈ 0.1-0.3 s of computing (≈ 1.5 s if the fuzzer's subnormal parameters slow the arithmetic)
/// and, for the baseline (51 nodes, 6.7 ms sub-steps), communication steps up to ≈ 130 s;
/// longer steps are discarded with the largest step that fits.
pub const STEP_WORK: fmi_export::WorkBound = fmi_export::WorkBound::new(1.0e6, "node sub-steps");

/// The FMU's variables (fields) and state.
#[derive(Clone, Debug, Serialize, Deserialize, FmuVariables)]
#[fmu(
    identifier = "Tether",
    description = "Tether of the solar aerostat (Greenhalgh 2017 2.2.6, 2.3, 4.5): static shape (eqs 2.12-2.18) or 3-D lumped-mass dynamics, ISA air and shared mean-wind profile",
    default_experiment(start = 0.0, stop = 600.0, step = 0.1),
    params = TetherParams,
    start_bindings(i = TetherInputs::baseline()),
    dependency_set(INPUTS = [net_lift, wind_speed, wind_direction, gust_speed]),
)]
pub struct Tether {
    // ---- parameters
    /// 0 static (eqs 2.12-2.18 re-solved when inputs change), 1 dynamic lumped-mass model started at the static solution
    #[var(parameter, enumeration = TetherMode, start = TetherMode::Dynamic)]
    pub mode: i32,
    /// Number of tether elements N (N+1 nodes; 50 as Redi)
    #[var(parameter, range = 2..=1000, start = 50)]
    pub element_count: i32,
    /// Unstretched tether length (Table 2.1: 6000 m)
    #[var(parameter, unit = "m", range = 1.0..=1e5, maps_to = length_m)]
    pub length: f64,
    /// Tether diameter, aerodynamic and equivalent solid (baseline 21.0 mm: Kevlar by eq 2.33 f_s=3 + 2 Al conductors by eq 2.25 at 10 kV)
    #[var(parameter, unit = "m", range = 1e-4..=1.0, maps_to = diameter_m)]
    pub diameter: f64,
    /// Young's modulus on the solid area pi d^2/4 (eq 2.14; baseline 104 GPa = Kevlar 112 GPa + Al 69 GPa, assumed)
    #[var(parameter, unit = "Pa", range = 1e6..=1e13, maps_to = youngs_modulus_pa)]
    pub youngs_modulus: f64,
    /// Mass per unit unstretched length (Table 2.1: 34.2 kN / (g 6000 m) = 0.581 kg/m)
    #[var(parameter, unit = "kg/m", range = 1e-4..=100.0, maps_to = linear_density_kg_m)]
    pub linear_density: f64,
    /// Kelvin-Voigt retardation time eta of the axial force T = YA (eps + eta deps/dt), dynamic mode (assumed 2 ms)
    #[var(parameter, unit = "s", range = 0.0..=10.0, maps_to = axial_damping_s)]
    pub axial_damping: f64,
    /// Tether cross-flow coefficient, 1.1 in C_L = 1.1 cos sin, C_D = 0.02 + 1.1 sin^3 (eq 2.17)
    #[var(parameter, unit = "1", range = 0.0..=10.0, maps_to = normal_drag_coeff)]
    pub normal_drag_coefficient: f64,
    /// Tether skin-friction drag coefficient, 0.02 in C_D (eq 2.17)
    #[var(parameter, unit = "1", range = 0.0..=1.0, maps_to = friction_drag_coeff)]
    pub friction_drag_coefficient: f64,
    /// Aerostat (sphere) radius; drag area pi r^2 (Table 2.1: 32.5 m, 3318 m2)
    #[var(parameter, unit = "m", range = 0.1..=1000.0, maps_to = aerostat_radius_m)]
    pub aerostat_radius: f64,
    /// Aerostat drag coefficient C_DB on pi r^2 (eq 2.12: 0.2)
    #[var(parameter, unit = "1", range = 0.0..=10.0, maps_to = aerostat_drag_coeff)]
    pub aerostat_drag_coefficient: f64,
    /// Aerostat mass without tether, dynamic mode ((950 - 319.2) kN / g = 64.3 t)
    #[var(parameter, unit = "kg", range = 1.0..=1e8, maps_to = aerostat_mass_kg)]
    pub aerostat_mass: f64,
    /// Aerostat added mass = C_a rho (4/3) pi r^3, dynamic mode (0.5, sphere)
    #[var(parameter, unit = "1", range = 0.0..=10.0, maps_to = aerostat_added_mass_coeff)]
    pub added_mass_coefficient: f64,
    /// Altitude at which the wind_speed input is given (6000 m); the profile gives the shape
    #[var(parameter, unit = "m", range = 1.0..=20000.0, maps_to = wind_ref_altitude_m)]
    pub wind_reference_altitude: f64,
    /// Mean-wind shape: 0 shared atmosphere library (power law 0.3, as the Atmosphere FMU), 1 tether crate (power law 1/7), 2 uniform
    #[var(parameter, enumeration = air::WindProfileChoice, start = air::WindProfileChoice::SharedAtmosphere)]
    pub wind_profile: i32,
    /// Static mode: include the tether lift and drag of eq 2.17 (off + stretching off = catenary eq 2.11)
    #[var(parameter, start = true)]
    pub tether_aerodynamics: bool,
    /// Static mode: include the Hooke stretching of eq 2.14
    #[var(parameter, start = true)]
    pub stretching: bool,
    /// Shooting tolerance: distance of the ground node from the anchor (eq 2.18)
    #[var(parameter, unit = "m", range = 1e-12..=100.0, start = 1e-6)]
    pub static_tolerance: f64,
    /// Dynamic mode: upper bound of the internal step (0 = automatic, half the explicit stability limit: 6.7 ms for the baseline)
    #[var(parameter, unit = "s", range = 0.0..=10.0)]
    pub max_substep: f64,
    /// Peak of the built-in along-track gust added to gust_speed (0 = none; 10.5 m/s in 4.5.2)
    #[var(parameter, unit = "m/s", range = -100.0..=100.0)]
    pub gust_amplitude: f64,
    /// FMU time at which the built-in gust starts
    #[var(parameter, unit = "s", range = -1e9..=1e9, start = 60.0)]
    pub gust_onset: f64,
    /// Rise time of the built-in gust, 1 - cos shape (300 s: calibrated to Fig 4.8's peak, the thesis gives no history)
    #[var(parameter, unit = "s", range = 1e-3..=1e6, start = 300.0)]
    pub gust_rise: f64,
    /// Time the built-in gust is held at its peak
    #[var(parameter, unit = "s", range = 0.0..=1e6)]
    pub gust_hold: f64,
    /// Fall time of the built-in gust, 1 - cos shape
    #[var(parameter, unit = "s", range = 1e-3..=1e6, start = 300.0)]
    pub gust_fall: f64,
    /// Subtracted from the net_lift input: net lift used = net_lift - lift_offset (0 = net_lift is L of eq 2.12; default the fixed weight without tether, as net_lift carries Thermal.net_buoyancy in the coupled aerostat: physics_core::operating_point)
    #[serde(default)]
    #[var(parameter, unit = "N", range = -1e8..=1e8, vr = 43, start = physics_core::operating_point::LIFT_OFFSET)]
    pub lift_offset: f64,
    // ---- inputs
    /// Net lift of the aerostat L = B - w (with lift_offset = 0; eq 2.12; Table 2.1: free lift 285 kN + tether 34.2 kN), or its buoyancy B with lift_offset = w, weight w WITHOUT the tether (start: Thermal.net_buoyancy at the operating point)
    #[var(input, unit = "N", range = -1e8..=1e8, start = physics_core::operating_point::NET_BUOYANCY)]
    pub net_lift: f64,
    /// Mean wind speed AT wind_reference_altitude (not at the aerostat); 20.1 m/s at 6 km (4.8.2)
    #[var(input, unit = "m/s", range = 0.0..=200.0, start = physics_core::operating_point::WIND_SPEED)]
    pub wind_speed: f64,
    /// Direction the wind comes FROM, clockwise from North (pi = from the South: aerostat blown North, +x; start 0, the midsummer day's northerly)
    #[var(input, ty = Angle, range = -100.0..=100.0, start = physics_core::operating_point::WIND_FROM_AZIMUTH)]
    pub wind_direction: f64,
    /// Along-track gust velocity added to the mean wind at all altitudes (plus the built-in gust)
    #[var(input, unit = "m/s", range = -200.0..=200.0)]
    pub gust_speed: f64,
    // ---- outputs
    /// Unit vector a of the uppermost tether element, North component (global axes x North, y West, z up; points up to the aerostat)
    #[var(output, unit = "1", depends_on = [INPUTS])]
    pub top_vector_x: f64,
    /// Unit vector a, West component
    #[var(output, unit = "1", depends_on = [INPUTS])]
    pub top_vector_y: f64,
    /// Unit vector a, up component
    #[var(output, unit = "1", depends_on = [INPUTS], start = 1.0)]
    pub top_vector_z: f64,
    /// Inclination of a to the vertical, acos(a_z) (4.5.1: 15.25 deg in the mean wind)
    #[var(output, ty = Angle, depends_on = [INPUTS])]
    pub inclination: f64,
    /// The same inclination in degrees (for plots)
    #[var(output, unit = "deg", depends_on = [INPUTS])]
    pub inclination_deg: f64,
    /// Tether tension at the aerostat (2.2.6.2.2: 336 kN)
    #[var(output, unit = "N", depends_on = [INPUTS])]
    pub tension_top: f64,
    /// Tether tension at the anchor
    #[var(output, unit = "N", depends_on = [INPUTS])]
    pub tension_ground: f64,
    /// Aerostat offset downwind of the anchor (horizontal, along the wind direction)
    #[var(output, unit = "m", depends_on = [INPUTS])]
    pub along_track: f64,
    /// Aerostat lateral offset, + to the left looking downwind
    #[var(output, unit = "m", depends_on = [INPUTS])]
    pub lateral: f64,
    /// Aerostat altitude above the anchor
    #[var(output, unit = "m", depends_on = [INPUTS])]
    pub altitude: f64,
    /// Aerostat position, North (global axes, origin at the anchor)
    #[var(output, unit = "m", depends_on = [INPUTS])]
    pub position_x: f64,
    /// Aerostat position, West
    #[var(output, unit = "m", depends_on = [INPUTS])]
    pub position_y: f64,
    /// Aerostat position, up (= altitude)
    #[var(output, unit = "m", depends_on = [INPUTS])]
    pub position_z: f64,
    /// Along-track gust applied: gust_speed + built-in gust (dynamic mode: at the middle of the last 0.1 s input chunk)
    #[var(output, unit = "m/s", depends_on = [gust_speed])]
    pub gust_total: f64,
    /// Dynamic mode: internal integration step of the last do_step (0 in static mode)
    #[var(output, unit = "s", depends_on = [])]
    pub internal_step: f64,
    // ---- fault inputs (scenario events)
    /// Winch: change of the unstretched length from `length` (m; a reel-in is negative). Static mode: the shape is re-solved for length + length_change; dynamic mode: fixed at its initialisation value
    #[var(input, discrete, unit = "m", range = -1e5..=1e5)]
    pub length_change: f64,
    // ---- state
    /// Dynamic mode: `DynamicTether::to_vec()` after the last step (empty in static mode).
    dynamic_state: Vec<f64>,
    /// Static mode: bit patterns of the inputs of the cached solution.
    static_key: Option<[u64; 4]>,
    /// Inputs at initialisation (to rebuild the dynamic model object after deserialisation).
    init_inputs: [f64; 4],
    /// Dynamic mode: a step has been taken since initialisation.
    #[serde(default)]
    stepped: bool,
    /// The outputs are those of the start values' equilibrium (the inputs at initialisation
    /// admitted none); a step needs usable inputs.
    #[serde(default)]
    provisional: bool,
    #[serde(skip)]
    dynamic: Option<DynamicTether<Air>>,
    /// Static mode: the `length_change` of the cached solution.
    #[serde(default)]
    static_length_change: f64,
}

/// `mode`: the tether model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, fmi_export::FmuEnum)]
pub enum TetherMode {
    /// Static shape (eqs 2.12–2.18), re-solved when the inputs change.
    Static = 0,
    /// Dynamic lumped-mass model started at the static solution.
    Dynamic = 1,
}

impl Tether {
    /// Library parameters from the FMU parameters (the `maps_to` fields; gravity stays g0), the
    /// unstretched length changed by the `length_change` input.
    pub fn params(&self) -> TetherParams {
        let mut p = self.mapped_params();
        p.length_m += self.length_change;
        p
    }

    /// The unstretched length must stay positive whatever the winch input asks.
    fn check_length(&self) -> Result<(), String> {
        let l = self.length + self.length_change;
        if !(l.is_finite() && l > 0.0) {
            return Err(format!(
                "length_change = {} m: the unstretched length {} + {} m must stay positive",
                self.length_change, self.length, self.length_change
            ));
        }
        Ok(())
    }

    pub fn air(&self) -> Result<Air, String> {
        Air::from_choice(self.wind_profile)
    }

    pub fn static_options(&self) -> StaticOptions {
        StaticOptions {
            n_elements: self.element_count.max(1) as usize,
            tether_aero: self.tether_aerodynamics,
            stretching: self.stretching,
            tolerance_m: self.static_tolerance,
            ..StaticOptions::default()
        }
    }

    fn dynamic_options(&self) -> DynamicOptions {
        DynamicOptions {
            n_elements: self.element_count.max(1) as usize,
            max_substep_s: (self.max_substep > 0.0).then_some(self.max_substep),
            ..DynamicOptions::default()
        }
    }

    /// The built-in discrete gust ("1 − cos" rise, hold, "1 − cos" fall), if its amplitude ≠ 0.
    pub fn builtin_gust(&self) -> Option<DiscreteGust> {
        (self.gust_amplitude != 0.0).then_some(DiscreteGust {
            peak_m_s: self.gust_amplitude,
            start_s: self.gust_onset,
            rise_s: self.gust_rise,
            hold_s: self.gust_hold,
            fall_s: self.gust_fall,
        })
    }

    /// Along-track gust at time t: the `gust_speed` input plus the built-in gust.
    pub fn gust_at(&self, t: f64) -> f64 {
        self.gust_speed + self.builtin_gust().map_or(0.0, |g| g.velocity(t))
    }

    /// Library inputs at time t.
    pub fn inputs_at(&self, t: f64) -> TetherInputs {
        TetherInputs {
            net_lift_n: self.net_lift - self.lift_offset,
            wind_speed_ref_m_s: self.wind_speed,
            wind_from_azimuth_rad: self.wind_direction,
            gust_along_m_s: self.gust_at(t),
        }
    }

    fn validate(&self) -> Result<(), String> {
        fmi_export::mode::<TetherMode>("mode", self.mode)?;
        self.check_length()?;
        if self.element_count < 2 {
            return Err(format!("element_count = {}: must be >= 2", self.element_count));
        }
        let pos = [
            ("length", self.length),
            ("diameter", self.diameter),
            ("youngs_modulus", self.youngs_modulus),
            ("linear_density", self.linear_density),
            ("aerostat_radius", self.aerostat_radius),
            ("aerostat_mass", self.aerostat_mass),
            ("wind_reference_altitude", self.wind_reference_altitude),
            ("static_tolerance", self.static_tolerance),
        ];
        for (n, v) in pos {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{n} = {v}: must be positive and finite"));
            }
        }
        if self.builtin_gust().is_some() && !(self.gust_rise > 0.0 && self.gust_fall > 0.0 && self.gust_hold >= 0.0) {
            return Err("gust_rise and gust_fall must be > 0 and gust_hold >= 0".into());
        }
        self.air()?;
        Ok(())
    }

    /// Static solution for the given inputs (same parameters, air and element count as the FMU).
    pub fn solve_static(&self, inputs: &TetherInputs) -> Result<StaticSolution, String> {
        let air = self.air()?;
        solve_static(&self.params(), &air, inputs, &self.static_options()).map_err(|e| e.to_string())
    }

    fn publish(&mut self, o: &TetherOutputs, gust: f64) {
        [self.top_vector_x, self.top_vector_y, self.top_vector_z] = o.top_unit;
        self.inclination = o.inclination_rad;
        self.inclination_deg = o.inclination_rad.to_degrees();
        self.tension_top = o.tension_top_n;
        self.tension_ground = o.tension_ground_n;
        self.along_track = o.along_track_m;
        self.lateral = o.lateral_m;
        self.altitude = o.altitude_m;
        [self.position_x, self.position_y, self.position_z] = o.aerostat_position_m;
        self.gust_total = gust;
    }

    fn key(inp: &TetherInputs) -> [u64; 4] {
        [
            inp.net_lift_n.to_bits(),
            inp.wind_speed_ref_m_s.to_bits(),
            inp.wind_from_azimuth_rad.to_bits(),
            inp.gust_along_m_s.to_bits(),
        ]
    }

    /// Static mode: re-solve if the inputs at time t differ from the cached ones.
    ///
    /// Inputs that admit no equilibrium (slack tether: the net lift cannot hold the tether up)
    /// once an equilibrium has been found keep that last equilibrium, with a warning naming the
    /// net lift: an importer may step with inputs it has not yet propagated (fmpy's SSP loop sets
    /// every connected input to 0 for its first step). At initialisation it stays an error.
    fn evaluate_static(&mut self, t: f64, log: &mut dyn Log) -> Result<(), String> {
        let inp = self.inputs_at(t);
        self.evaluate_static_for(&inp, t, log)
    }

    fn evaluate_static_for(&mut self, inp: &TetherInputs, t: f64, log: &mut dyn Log) -> Result<(), String> {
        let inp = *inp;
        let key = Self::key(&inp);
        if self.static_key == Some(key) && self.static_length_change.to_bits() == self.length_change.to_bits() {
            return Ok(());
        }
        self.check_length()?;
        let air = self.air()?;
        match solve_static(&self.params(), &air, &inp, &self.static_options()) {
            Ok(s) => {
                self.publish(&s.outputs(), inp.gust_along_m_s);
                self.static_key = Some(key);
                self.static_length_change = self.length_change;
                self.provisional = false;
                Ok(())
            }
            Err(TetherError::Slack) if self.static_key.is_some() && !self.provisional => {
                log.warning(&format!(
                    "net_lift = {} N (net lift used {} N) at t = {t}: no static equilibrium (slack tether); \
                     the outputs keep the last equilibrium",
                    self.net_lift, inp.net_lift_n
                ));
                Ok(())
            }
            Err(e) => Err(e.to_string()),
        }
    }

    /// Builds the dynamic model at rest on the static solution for `inputs`.
    fn build_dynamic(&self, inputs: &TetherInputs) -> Result<DynamicTether<Air>, String> {
        let air = self.air()?;
        let stat = self.solve_static(inputs)?;
        DynamicTether::from_static(self.params(), air, self.dynamic_options(), &stat, inputs).map_err(|e| e.to_string())
    }

    /// The dynamic model object, rebuilt from `dynamic_state` if missing (after deserialisation).
    fn dynamic_model(&mut self) -> Result<&mut DynamicTether<Air>, String> {
        if self.dynamic.is_none() {
            let [l, u, d, g] = self.init_inputs;
            let inp =
                TetherInputs { net_lift_n: l, wind_speed_ref_m_s: u, wind_from_azimuth_rad: d, gust_along_m_s: g };
            let mut m = self.build_dynamic(&inp)?;
            m.from_slice(&self.dynamic_state).map_err(|e| e.to_string())?;
            self.dynamic = Some(m);
        }
        Ok(self.dynamic.as_mut().expect("just built"))
    }

    /// Dynamic mode: the state at rest on the static solution for `inp` (the initial state).
    fn rest_on_static(&mut self, inp: &TetherInputs) -> Result<(), String> {
        let m = self.build_dynamic(inp)?;
        self.init_inputs = [inp.net_lift_n, inp.wind_speed_ref_m_s, inp.wind_from_azimuth_rad, inp.gust_along_m_s];
        self.dynamic_state = m.to_vec();
        self.stepped = false;
        self.provisional = false;
        let o = m.outputs();
        self.dynamic = Some(m);
        self.publish(&o, inp.gust_along_m_s);
        Ok(())
    }

    /// Node positions (m, global axes), node 0 = aerostat … last = anchor, of the current state
    /// (dynamic mode) or of the static solution for the current inputs at time t (static mode).
    pub fn node_positions(&mut self, t: f64) -> Result<Vec<[f64; 3]>, String> {
        if self.mode == 1 {
            Ok(self.dynamic_model()?.node_positions())
        } else {
            Ok(self.solve_static(&self.inputs_at(t))?.nodes)
        }
    }
}

impl FmuModel for Tether {
    fn initialize(&mut self, t0: f64, log: &mut dyn Log) -> Result<(), ModelError> {
        self.validate().map_err(ModelError::Error)?;
        self.static_key = None;
        self.dynamic = None;
        self.dynamic_state.clear();
        self.internal_step = 0.0;
        let inp = self.inputs_at(t0);
        let initial = |m: &mut Self, inp: &TetherInputs, log: &mut dyn Log| {
            if m.mode == 0 {
                m.evaluate_static_for(inp, t0, log)
            } else {
                m.rest_on_static(inp)
            }
        };
        match initial(self, &inp, log) {
            Ok(()) => Ok(()),
            Err(why) => {
                // A master may initialise before it propagates its connections (FMI 2.0 leaves
                // the sequence to it): the inputs at hand are then no state the tether can be in.
                let d = Tether::default();
                let fallback = TetherInputs {
                    net_lift_n: d.net_lift - self.lift_offset,
                    wind_speed_ref_m_s: d.wind_speed,
                    wind_from_azimuth_rad: d.wind_direction,
                    ..inp
                };
                log.warning(&format!(
                    "initialisation: {why} at net_lift = {} N, wind_speed = {} m/s; the initial state uses the declared start \
                     values (net_lift = {} N, wind_speed = {} m/s) until the first step, which needs usable inputs",
                    self.net_lift, self.wind_speed, d.net_lift, d.wind_speed
                ));
                initial(self, &fallback, log)
                    .map_err(|e| ModelError::Error(format!("initialisation: {why}; with the start values: {e}")))?;
                self.provisional = true;
                Ok(())
            }
        }
    }

    fn update_outputs(&mut self, t: f64, log: &mut dyn Log) -> Result<(), ModelError> {
        if self.mode == 0 {
            match self.evaluate_static(t, log) {
                // initialised on the start values: the outputs stay theirs until a step
                Err(_) if self.provisional => Ok(()),
                r => r.map_err(ModelError::Discard),
            }
        } else {
            // the state does not depend on the inputs; only the along-track/lateral split follows
            // the direction of the last step
            let o = self.dynamic_model().map_err(ModelError::Error)?.outputs();
            let g = self.gust_total;
            self.publish(&o, g);
            Ok(())
        }
    }

    /// The internal state: inputs at initialisation finite, the dynamic state empty or of the
    /// length and element count of the parameters, and finite.
    fn validate_state(&self) -> Result<(), ModelError> {
        if let Some(x) = self.init_inputs.iter().find(|x| !x.is_finite()) {
            return Err(ModelError::Error(format!("internal init_inputs holds {x}")));
        }
        let s = &self.dynamic_state;
        if !s.is_empty() {
            let n = self.element_count.max(0) as usize;
            let expected = 3 + 6 * (n + 1);
            if s.len() != expected || s[0] != n as f64 {
                return Err(ModelError::Error(format!(
                    "internal dynamic_state has {} values for {} elements, expected {expected} for element_count = {n}",
                    s.len(),
                    s[0]
                )));
            }
            if let Some((i, x)) = s.iter().enumerate().find(|(_, x)| !x.is_finite()) {
                return Err(ModelError::Error(format!("internal dynamic_state[{i}] = {x}")));
            }
        }
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn Log) -> Result<(), ModelError> {
        if self.mode == 0 {
            return self.evaluate_static(t + h, log).map_err(ModelError::Discard);
        }
        let now = self.inputs_at(t);
        let now_bits = [now.net_lift_n, now.wind_speed_ref_m_s, now.wind_from_azimuth_rad, now.gust_along_m_s];
        if !self.stepped && now_bits != self.init_inputs {
            // The master set other inputs at the start time than it initialised with (it did not
            // propagate its connections during initialisation, or did so in another order): the
            // run starts at rest on the static solution for these, whatever the sequence was.
            log.event(&format!(
                "first step: the inputs {now_bits:?} differ from those at initialisation {:?}; the tether starts at rest on their static solution",
                self.init_inputs
            ));
            match self.rest_on_static(&now) {
                Ok(()) => {}
                Err(why) if self.provisional => return Err(ModelError::Error(format!("first step: {why}"))),
                // fmpy's SSP loop steps once with every connected input at 0 before it
                // propagates: the run starts from the initialisation's state
                Err(why) => log.warning(&format!(
                    "first step: {why} at net_lift = {} N; the tether starts from its state at initialisation",
                    self.net_lift
                )),
            }
        }
        let (length, change) = (self.params().length_m, self.length_change);
        let m = self.dynamic_model().map_err(ModelError::Error)?;
        if m.params().length_m != length {
            return Err(ModelError::Error(format!(
                "length_change = {change} m: the dynamic tether (mode 1) keeps the length it was initialised with ({} m); use mode 0",
                m.params().length_m
            )));
        }
        let chunks = (h / INPUT_HOLD_S - 1e-9).ceil().max(1.0);
        let dt = h / chunks;
        let m = self.dynamic_model().map_err(ModelError::Error)?;
        // Bounded work: checked before anything is allocated or integrated.
        let work = chunks * m.substeps_for(dt) * (m.n_elements() + 1) as f64;
        STEP_WORK.check_step(h, work / h)?;
        let chunks = chunks as usize;
        let inputs: Vec<TetherInputs> = (0..chunks).map(|k| self.inputs_at(t + (k as f64 + 0.5) * dt)).collect();
        let m = self.dynamic_model().map_err(ModelError::Error)?;
        let mut o = m.outputs();
        for inp in &inputs {
            o = m.step(dt, inp);
        }
        let nsub = (dt / m.max_substep_s()).ceil().max(1.0);
        let state = m.to_vec();
        if state.iter().any(|x| !x.is_finite()) {
            return Err(ModelError::Error(format!("tether state became non-finite at t = {}", t + h)));
        }
        self.dynamic_state = state;
        self.stepped = true;
        self.internal_step = dt / nsub;
        let g = inputs.last().map_or(0.0, |i| i.gust_along_m_s);
        self.publish(&o, g);
        Ok(())
    }
}

fmi_export::export_fmu!(Tether);

#[cfg(test)]
mod tests;
