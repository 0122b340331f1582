//! Model configuration (parameters), solver options and the environment inputs.

use crate::mesh::V3;
use crate::props::Materials;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Model configuration (parameters).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Config {
    pub radius: f64,
    pub n_elements: usize,
    pub cap_half_angle: f64,
    pub materials: Materials,
    pub helium_mass: f64,
    /// Required super-pressure Δp_req: the valve regulates against p_air + Δp_req.
    pub required_superpressure: f64,
    /// Ballonet valve area A_v, m² (5.6: 0.032, the medium size of Dai et al. 2011).
    pub valve_area: f64,
    /// Discharge coefficient C_v of eq 5.45 (not given in the thesis): 1.0, the ideal-nozzle bound,
    /// the largest flow capacity a 0.032 m² valve can have; the thesis' "undersized" valve and
    /// Fig 5.11's narrower super-pressure band than C_v = 0.6 gives (fmus/thermal/README.md).
    pub valve_cd: f64,
    /// Largest internal implicit-Euler step, s.
    pub max_substep: f64,
    /// Ballonet volume used to place the membrane; 0 = from the initial equilibrium.
    pub membrane_volume: f64,
    /// Smallest ballonet volume fraction for the membrane placement when the ballonet is empty.
    pub min_membrane_fraction: f64,
    pub clamp_ir_transmittance: bool,
    /// Apply the "cos φ = 0 outside ±90°" sentence of §5.2.4.6 to the diffuse/reflected factors.
    pub diffuse_clipping: bool,
    /// Ground emissivity ε_g (eq 5.20).
    pub ground_emissivity: f64,
    /// Newton, sub-stepping and equilibrium settings.
    #[serde(default)]
    pub solver: SolverOptions,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            radius: 32.5,
            n_elements: 1000,
            cap_half_angle: PI / 3.0,
            materials: Materials::default(),
            helium_mass: 13_368.0,
            required_superpressure: 1430.0,
            valve_area: 0.032,
            valve_cd: 1.0,
            max_substep: 30.0,
            membrane_volume: 0.0,
            min_membrane_fraction: 0.01,
            clamp_ir_transmittance: false,
            diffuse_clipping: false,
            ground_emissivity: 0.95,
            solver: SolverOptions::default(),
        }
    }
}

/// Settings of the globalised modified-Newton solve of one implicit-Euler step, of the step
/// splitting and of the pseudo-transient equilibrium search. The defaults are the validated
/// ones (every test and study uses them).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SolverOptions {
    /// Newton iterations per implicit-Euler solve.
    pub max_iterations: usize,
    /// Converged when every temperature correction is below this, K.
    pub temperature_tolerance: f64,
    /// … and the ballonet-mass correction below `mass_tolerance + mass_tolerance_relative · m_b`, kg.
    pub mass_tolerance: f64,
    pub mass_tolerance_relative: f64,
    /// A contraction ratio θ of successive corrections below this enables the θ/(1−θ)|Δx| stop.
    pub contraction_for_estimate: f64,
    /// Largest temperature change per Newton step (the step is scaled down to it), K.
    pub max_temperature_change: f64,
    /// Backtracking halvings of the line search (fresh Jacobian).
    pub line_search_halvings: usize,
    /// Sufficient-decrease constant of the line search on ‖W f‖₂.
    pub armijo: f64,
    /// A stale Jacobian is refreshed when an accepted step reduces the merit by less than this ratio.
    pub refresh_contraction: f64,
    /// Temperatures of a trial iterate are clamped to this band, K.
    pub temperature_min: f64,
    pub temperature_max: f64,
    /// The Jacobian of the previous step is reused while |Δt_old/Δt − 1| is below this.
    pub jacobian_step_ratio: f64,
    /// Relative finite-difference step of the gas columns of the Jacobian.
    pub fd_relative_step: f64,
    /// How the radiosity operators are held and the Newton system solved: `Structured` (the
    /// rotation-symmetric operator and GMRES preconditioned by the bordered diagonal of the
    /// Jacobian, O(n^1.5)) or `Dense` (the n×n operator and the dense LU: the reference).
    pub radiosity: crate::viewfactor::Radiosity,
    /// GMRES (structured solver): stop when the preconditioned residual has fallen by this factor.
    pub krylov_tolerance: f64,
    /// GMRES: most iterations per Newton correction (0: the preconditioner alone), and the restart length.
    pub krylov_max_iterations: usize,
    pub krylov_restart: usize,
    /// GMRES in the time steps too. Off: a time step's Newton correction is P⁻¹ f alone (the
    /// preconditioner as the modified-Newton Jacobian: the implicit-Euler capacities dominate its
    /// diagonal, and a GMRES-accurate solve of a Jacobian kept from earlier steps bought no
    /// fewer iterations at two to three times the cost); the equilibrium search (no capacities)
    /// always uses GMRES.
    pub krylov_transient: bool,
    /// A failing internal step is halved up to this many times.
    pub max_split_levels: usize,
    /// Most internal steps one `Model::advance` may take (the work bound of one communication
    /// step; a longer step is refused with `ThermalError::WorkBound`).
    pub max_substeps_per_advance: usize,
    /// Work bound of one `Model::advance`, estimated CPU seconds (`crate::work`; None: no bound):
    /// a step whose internal steps would cost more is refused before any work
    /// (`ThermalError::StepWorkBound`), and the Newton work of the step stops there
    /// (`ThermalError::AdvanceWorkBound`).
    pub advance_work_limit: Option<f64>,
    /// Work bound of `build_at_equilibrium` (the model builds and equilibrium searches),
    /// estimated CPU seconds (None: no bound; `ThermalError::EquilibriumWorkBound`).
    pub equilibrium_work_limit: Option<f64>,
    /// Equilibrium: first pseudo-time step, growth per converged step, largest step, cut per
    /// failure, smallest step, attempts, regime switches, and the steady criterion (largest
    /// temperature change of a step at the largest step, K).
    pub equilibrium_first_step: f64,
    pub equilibrium_growth: f64,
    pub equilibrium_max_step: f64,
    pub equilibrium_cut: f64,
    pub equilibrium_min_step: f64,
    pub equilibrium_attempts: usize,
    pub equilibrium_max_switches: usize,
    pub equilibrium_steady_change: f64,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            max_iterations: 80,
            temperature_tolerance: 1e-7,
            mass_tolerance: 1e-7,
            mass_tolerance_relative: 1e-10,
            contraction_for_estimate: 0.5,
            max_temperature_change: 40.0,
            line_search_halvings: 12,
            armijo: 1e-4,
            refresh_contraction: 0.3,
            temperature_min: 20.0,
            temperature_max: 3000.0,
            jacobian_step_ratio: 0.5,
            fd_relative_step: 1e-6,
            radiosity: crate::viewfactor::Radiosity::Structured,
            krylov_tolerance: 1e-3,
            krylov_max_iterations: 200,
            krylov_restart: 40,
            krylov_transient: false,
            max_split_levels: 6,
            max_substeps_per_advance: 10_000,
            advance_work_limit: None,
            equilibrium_work_limit: None,
            equilibrium_first_step: 1e2,
            equilibrium_growth: 10.0,
            equilibrium_max_step: 1e12,
            equilibrium_cut: 0.25,
            equilibrium_min_step: 1e-3,
            equilibrium_attempts: 400,
            equilibrium_max_switches: 8,
            equilibrium_steady_change: 1e-6,
        }
    }
}

/// How the ballonet valve acts (a fault input). Eq 5.45 stands for a control system with a fan
/// that brings air in and expels it to hold p = p_air + Δp_req (§5.2.5.3); the faults are the
/// two ways that system can fail.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum ValveState {
    /// Regulating against p_air + Δp_req (the thesis' model).
    #[default]
    Regulating,
    /// No flow either way: the ballonet air mass is fixed (an empty ballonet stays empty).
    StuckClosed,
    /// A plain opening to the ambient air: eq 5.45 with Δp = p_air − p, no super-pressure held.
    StuckOpen,
}

/// Environment inputs (held over a step).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    pub direct: f64,
    pub diffuse: f64,
    pub reflected: f64,
    /// Unit vectors in the body frame: towards the Sun, towards the ground (nadir).
    pub sun: V3,
    pub ground: V3,
    pub t_air: f64,
    pub p_air: f64,
    /// Relative humidity, fraction.
    pub rh: f64,
    pub wind: f64,
    pub t_ground: f64,
    /// The ballonet valve (fault input).
    #[serde(default)]
    pub valve: ValveState,
}

impl Default for Inputs {
    fn default() -> Self {
        Inputs {
            direct: 0.0,
            diffuse: 0.0,
            reflected: 0.0,
            sun: [0.0, 0.0, 1.0],
            ground: [0.0, 0.0, -1.0],
            t_air: 249.15,
            p_air: 47_181.0,
            rh: 0.4077,
            wind: 0.0,
            t_ground: 288.15,
            valve: ValveState::Regulating,
        }
    }
}

impl Config {
    /// The state layout of the model `Model::new(self, membrane_vb)` would build, from the mesh
    /// alone (no view factors: cheap), to check a restored state before anything uses it.
    pub fn state_layout(&self, membrane_vb: f64) -> crate::StateLayout {
        let va = 4.0 / 3.0 * PI * self.radius.powi(3);
        let zm = crate::mesh::membrane_height(self.radius, membrane_vb.max(self.min_membrane_fraction * va));
        let geom = crate::Geometry::new(self.radius, self.n_elements, self.cap_half_angle, zm);
        let na = geom.envelope.iter().filter(|e| e.array).count();
        crate::StateLayout { ne: geom.envelope.len(), nm: geom.membrane.len(), na }
    }

    /// Why `s` cannot be a state of the model built with this configuration and `membrane_vb`
    /// (a restored, possibly corrupted FMU state), if it cannot: the unknowns' count, finite
    /// temperatures within the solver's band, a non-negative ballonet mass, and a solver history
    /// (previous step, Jacobian linearisation point) of the same size with finite values.
    pub fn check_state(&self, membrane_vb: f64, s: &crate::State) -> Result<(), String> {
        let va = 4.0 / 3.0 * PI * self.radius.powi(3);
        // (a volume below the ballonet's minimum is legitimate: the ideal-gas estimate of a
        // full envelope can be negative, and `Model::new` places the membrane at the minimum)
        if !(membrane_vb.is_finite() && membrane_vb <= va) {
            return Err(format!(
                "membrane volume {membrane_vb} m3 is not a finite volume up to the envelope's {va} m3"
            ));
        }
        let l = self.state_layout(membrane_vb);
        let n = l.len();
        if s.x.len() != n {
            return Err(format!("{} unknowns, the model has {n}", s.x.len()));
        }
        // (the solver clamps its trial iterates to this band; its last correction is < 1 K)
        let (lo, hi) = (self.solver.temperature_min - 1.0, self.solver.temperature_max + 1.0);
        let im = l.m_ballonet();
        for (i, &v) in s.x.iter().enumerate() {
            let ok = if i == im { v.is_finite() && v >= 0.0 } else { v.is_finite() && (lo..=hi).contains(&v) };
            if !ok {
                return Err(format!("unknown {i} = {v} is out of range"));
            }
        }
        if !(s.prev.is_empty() || s.prev.len() == n) || !s.prev.iter().all(|v| v.is_finite()) {
            return Err(format!("previous internal step has {} unknowns or non-finite values", s.prev.len()));
        }
        for (k, h) in [(2, &s.prev2), (3, &s.prev3), (4, &s.prev4)] {
            if !(h.is_empty() || h.len() == n) || !h.iter().all(|v| v.is_finite()) {
                return Err(format!(
                    "the state {k} internal steps earlier has {} unknowns or non-finite values",
                    h.len()
                ));
            }
        }
        if !(s.prev_dt.is_finite() && s.prev_dt >= 0.0) {
            return Err(format!("previous internal step length {} s", s.prev_dt));
        }
        if let Some(k) = &s.jac {
            let i = &k.inputs;
            let finite = [i.direct, i.diffuse, i.reflected, i.t_air, i.p_air, i.rh, i.wind, i.t_ground]
                .into_iter()
                .chain(i.sun)
                .chain(i.ground)
                .all(f64::is_finite);
            if !(k.x.len() == n && k.x.iter().all(|v| v.is_finite()) && k.dt.is_finite() && k.dt > 0.0 && finite) {
                return Err(format!(
                    "Jacobian linearisation point with {} unknowns, dt = {} s or non-finite values",
                    k.x.len(),
                    k.dt
                ));
            }
        }
        let g = &s.ledger;
        if ![g.absorbed, g.emitted, g.convected, g.electrical, g.flow_enthalpy, g.internal_energy_change]
            .iter()
            .all(|v| v.is_finite())
        {
            return Err("non-finite energy ledger".into());
        }
        Ok(())
    }
}
