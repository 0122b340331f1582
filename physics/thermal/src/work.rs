//! Bounded work per solve: the solver's operation counters turned into an estimate of CPU time,
//! and the limit a caller puts on it.
//!
//! The costs are fitted to release builds on the project's 2-core reference machine (the dense LU
//! of the condensed Jacobian, ny = envelope + membrane elements + 3 unknowns, dominates; see
//! BENCHMARKS.md, "Thermal: work per call"). They are deterministic in the counts, so whether a
//! limit is reached does not depend on the machine's load, only on the work done.

use crate::error::ThermalError;
use crate::jacobian::Workspace;
use crate::network::Model;

/// Estimated CPU seconds of one Jacobian assembly and LU factorisation, per ny³.
const FACTORISATION_COST: f64 = 3e-11;
/// … of one Newton iteration (forward/back substitution and bookkeeping), per ny².
const ITERATION_COST: f64 = 1.5e-9;
/// … of one trial residual of the line search, per ny².
const RESIDUAL_COST: f64 = 7e-10;
/// … of one internal step of `advance` (its typical iterations), per ny².
const SUBSTEP_COST: f64 = 5.4e-9;
/// … of `Model::new` (mesh, view factors, radiosity operators), per (envelope + membrane elements)².
const BUILD_COST: f64 = 2.7e-7;

/// The structured solver (`Radiosity::Structured`): estimated CPU seconds per counted operation
/// of [`Model::operation_counts`] (the transforms and blocks of the radiosity products, the local
/// residual terms, the GMRES vector work, the build). Fitted to the midsummer day's internal steps
/// at 300 … 9600 elements (0.42e-9 s per operation measured at load average 4–6; 30 % to spare).
const STRUCTURED_OP_COST: f64 = 0.55e-9;
/// Operations of the local residual (properties, convection, exterior loads) per unknown.
const LOCAL_OPS_PER_UNKNOWN: f64 = 60.0;
/// GMRES vector operations per unknown and iteration (orthogonalisation against the ~10 basis
/// vectors of a typical solve, the preconditioner, the scalings).
const KRYLOV_OPS_PER_UNKNOWN: f64 = 40.0;

impl Model {
    /// Unknowns of the condensed Newton system.
    fn condensed(&self) -> f64 {
        self.layout.coupled() as f64
    }

    fn structured(&self) -> bool {
        self.encl.iter().any(|e| e.circ.is_some())
    }

    /// Counted operations (multiply–adds) of the structured solver's units of work:
    /// (one residual, one GMRES iteration, one Jacobian, `Model::new`).
    pub fn operation_counts(&self) -> [f64; 4] {
        let mut radiosity = 0.0;
        let mut build = 0.0;
        for e in &self.encl {
            if let Some(c) = &e.circ {
                let (nphi, cc) = (c.n_meridians as f64, c.n_classes as f64);
                let modes = (nphi / 2.0).floor() + 1.0;
                // two transforms of 2·N multiply–adds per class and mode, 4·C² per mode
                radiosity += 4.0 * cc * nphi * modes + 4.0 * modes * cc * cc;
            }
        }
        let n = self.n() as f64;
        let local = LOCAL_OPS_PER_UNKNOWN * n;
        // the build, fitted (with 30 % to spare) to 0.04 / 0.17 / 0.99 CPU-s at 1200 / 4800 /
        // 19 200 elements: per element (the mesh, the refined quadrature of the bands at the
        // membrane ring, the mode blocks) and per envelope class × membrane element (the
        // quadrature of the far bands; ≈ 2 √(n/4) classes)
        let classes = 2.0 * (self.ne as f64 / 4.0).sqrt();
        build += 37_000.0 * (self.ne + self.nm) as f64 + 2_000.0 * classes * self.nm as f64;
        [radiosity + local, radiosity + KRYLOV_OPS_PER_UNKNOWN * n, 6.0 * local, build]
    }

    /// Estimated CPU seconds of the solver work `ws` has counted so far.
    pub fn work_done(&self, ws: &Workspace) -> f64 {
        let ny = self.condensed();
        if self.structured() {
            let [res, kry, jac, _] = self.operation_counts();
            // a Newton iteration's own vector work is a fraction of a residual's local terms; each
            // solve starts with one residual (not counted in `residuals`)
            let it = 0.2 * LOCAL_OPS_PER_UNKNOWN * self.n() as f64;
            return STRUCTURED_OP_COST
                * ((ws.residuals + ws.steps) as f64 * res
                    + ws.krylov_iterations as f64 * kry
                    + ws.factorizations as f64 * jac
                    + ws.newton_iterations as f64 * it);
        }
        ws.factorizations as f64 * FACTORISATION_COST * ny.powi(3)
            + (ws.newton_iterations as f64 * ITERATION_COST + ws.residuals as f64 * RESIDUAL_COST) * ny * ny
    }

    /// Estimated CPU seconds of one internal step of `advance`.
    pub fn substep_cost(&self) -> f64 {
        if self.structured() {
            // typical (the midsummer day: 14 600 iterations, 11 500 trial residuals in 2880
            // steps): 5 Newton iterations of one residual each (and 3 GMRES iterations each
            // with `krylov_transient`)
            let [res, kry, _, _] = self.operation_counts();
            let it = 0.2 * LOCAL_OPS_PER_UNKNOWN * self.n() as f64;
            let gmres = if self.cfg.solver.krylov_transient { 3.0 * kry } else { 0.0 };
            return STRUCTURED_OP_COST * 5.0 * (res + it + gmres);
        }
        SUBSTEP_COST * self.condensed().powi(2)
    }

    /// Estimated CPU seconds of `Model::new` for this mesh.
    pub fn build_cost(&self) -> f64 {
        if self.structured() {
            return STRUCTURED_OP_COST * self.operation_counts()[3];
        }
        BUILD_COST * ((self.ne + self.nm) as f64).powi(2)
    }

    /// Called by the Newton loop before each iteration: an error once the work counted in `ws`
    /// reaches the limit set on it (none by default).
    pub(crate) fn check_work(&self, ws: &Workspace) -> Result<(), ThermalError> {
        match ws.work_limit {
            Some(limit) if self.work_done(ws) >= limit => Err(ThermalError::WorkExhausted { limit }),
            _ => Ok(()),
        }
    }

    /// Runs `f` with the work of `ws` limited to `budget` more estimated CPU seconds (infinite:
    /// no limit), restoring the previous limit afterwards.
    pub(crate) fn with_work_limit<T>(
        &self,
        ws: &mut Workspace,
        budget: f64,
        f: impl FnOnce(&mut Workspace) -> Result<T, ThermalError>,
    ) -> Result<T, ThermalError> {
        let saved = ws.work_limit;
        if budget.is_finite() {
            let limit = self.work_done(ws) + budget.max(0.0);
            ws.work_limit = Some(saved.map_or(limit, |s| s.min(limit)));
        }
        let r = f(ws);
        ws.work_limit = saved;
        r
    }
}

/// CPU time of the calling thread, s (Linux `/proc/thread-self/schedstat`; 0 elsewhere): what the
/// costs above are fitted to, since wall time on a shared machine measures its load.
pub fn thread_cpu_seconds() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|x| x.parse::<f64>().ok()))
        .map_or(0.0, |ns| ns * 1e-9)
}

#[cfg(test)]
mod tests {
    use crate::*;

    fn small(limit_eq: Option<f64>, limit_step: Option<f64>) -> Config {
        let mut c = Config { n_elements: 60, ..Config::default() };
        c.solver.equilibrium_work_limit = limit_eq;
        c.solver.advance_work_limit = limit_step;
        c
    }

    fn bits(s: &State) -> Vec<u64> {
        s.x.iter().map(|v| v.to_bits()).collect()
    }

    /// Out of work, the equilibrium search is an error naming the search, the bound, the mesh and
    /// where it stopped; a bound it fits changes nothing (same state, bit for bit).
    #[test]
    fn equilibrium_out_of_work_is_an_error_naming_the_search_and_its_values() {
        let inp = Inputs::default();
        let (m, s, _) = build_at_equilibrium(&small(None, None), &inp).unwrap();
        let (_, s_bounded, _) = build_at_equilibrium(&small(Some(10.0), None), &inp).unwrap();
        assert_eq!(bits(&s), bits(&s_bounded));
        // more than the model build, much less than the search
        let limit = 1.5 * m.build_cost();
        match build_at_equilibrium(&small(Some(limit), None), &inp) {
            Err(e @ ThermalError::EquilibriumWorkBound { .. }) => {
                let msg = e.to_string();
                assert!(msg.contains("equilibrium search did not converge within the work bound"), "{msg}");
                assert!(msg.contains(&format!("{} envelope + membrane elements", m.ne + m.nm)), "{msg}");
                assert!(msg.contains("helium temperature") && msg.contains("pseudo-time step"), "{msg}");
                let ThermalError::EquilibriumWorkBound { t_gas, dt, .. } = e else { unreachable!() };
                assert!(t_gas.is_finite() && dt > 0.0, "{t_gas} {dt}");
            }
            other => panic!("{:?}", other.map(|_| ())),
        }
    }

    /// A step whose internal steps would cost more than the bound is refused before any work,
    /// naming the largest step that fits; that step is accepted and equals the unbounded one.
    #[test]
    fn a_step_over_the_work_bound_is_refused_before_any_work() {
        let inp = Inputs::default();
        let cfg = small(None, None);
        let (m, s, mut ws) = build_at_equilibrium(&cfg, &inp).unwrap();
        let limit = 10.5 * m.substep_cost();
        let steps = ws.steps;
        let h = 11.0 * cfg.max_substep;
        match m.advance_within(&mut ws, &inp, &s, h, limit) {
            Err(e @ ThermalError::StepWorkBound { .. }) => {
                let msg = e.to_string();
                assert!(msg.contains("1.1e1 internal steps") && msg.contains("at most 3.000000e2 s"), "{msg}");
            }
            other => panic!("{:?}", other.map(|_| ())),
        }
        assert_eq!(ws.steps, steps, "refused before any internal step");
        let mut ws2 = Workspace::default();
        let a = m.advance_within(&mut ws, &inp, &s, 10.0 * cfg.max_substep, limit).unwrap();
        let b = m.advance(&mut ws2, &inp, &s, 10.0 * cfg.max_substep).unwrap();
        assert_eq!(bits(&a), bits(&b));
        assert_eq!(ws.work_limit, None, "the limit is lifted after the step");
    }

    /// Newton work that reaches the bound inside a step (here: a step from the dark equilibrium
    /// into full sunlight, allowed one internal step's typical work) ends it with an error naming
    /// the bound and how far it got; the next step with room for the work succeeds.
    #[test]
    fn newton_work_over_the_bound_ends_the_step() {
        let night = Inputs::default();
        let (m, s, mut ws) = build_at_equilibrium(&small(None, None), &night).unwrap();
        let noon = Inputs { direct: 1000.0, diffuse: 100.0, ..night };
        let limit = m.substep_cost();
        match m.advance_within(&mut ws, &noon, &s, 30.0, limit) {
            Err(e @ ThermalError::AdvanceWorkBound { .. }) => {
                let msg = e.to_string();
                assert!(msg.contains("after 0 of 1 internal steps") && msg.contains("work bound"), "{msg}");
            }
            other => panic!("{:?}", other.map(|_| ())),
        }
        assert_eq!(ws.work_limit, None);
        let s1 = m.advance_within(&mut ws, &noon, &s, 30.0, 1.0).unwrap();
        assert!(s1.x.iter().all(|v| v.is_finite()));
    }
}
