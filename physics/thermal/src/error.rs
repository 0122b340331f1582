//! Errors of the thermal solver.

/// Why a step or the equilibrium could not be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ThermalError {
    #[error("non-finite residual at the initial iterate")]
    NonFiniteResidual,
    #[error("singular Newton system (dt = {dt} s)")]
    Singular { dt: f64 },
    #[error("Newton line search failed (dt = {dt} s, merit {merit:.3e})")]
    LineSearch { dt: f64, merit: f64 },
    #[error("Newton did not converge (dt = {dt} s)")]
    NotConverged { dt: f64 },
    #[error("communication step h = {h} s is not a finite non-negative duration")]
    InvalidStep { h: f64 },
    #[error("a step of {h:e} s needs {substeps:e} internal steps of at most {max_substep} s, more than the bound of {bound} per call")]
    WorkBound { h: f64, substeps: f64, max_substep: f64, bound: usize },
    #[error("the solver's work reached its bound of {limit:.3} estimated CPU seconds")]
    WorkExhausted { limit: f64 },
    #[error("a step of {h:e} s needs {substeps:e} internal steps, about {cost:.3e} CPU seconds of work, more than the bound of {limit} s per call: use communication steps of at most {max_step:.6e} s")]
    StepWorkBound { h: f64, substeps: f64, cost: f64, limit: f64, max_step: f64 },
    #[error("the internal steps of a {h:e} s step reached the work bound of {limit} estimated CPU seconds after {done} of {substeps} internal steps (Newton failing to converge): use shorter communication steps")]
    AdvanceWorkBound { h: f64, limit: f64, done: usize, substeps: usize },
    #[error("the equilibrium search did not converge within the work bound of {limit} estimated CPU seconds ({elements} envelope + membrane elements; pseudo-time step reached {dt:e} s, largest temperature change of the last converged step {change:e} K, helium temperature {t_gas} K, ballonet air mass {m_ballonet} kg)")]
    EquilibriumWorkBound { limit: f64, elements: usize, dt: f64, change: f64, t_gas: f64, m_ballonet: f64 },
    #[error("equilibrium not found: {}", .last.as_ref().map(|e| e.to_string()).unwrap_or_default())]
    EquilibriumNotFound { last: Option<Box<ThermalError>> },
}
