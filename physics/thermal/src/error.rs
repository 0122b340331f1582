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
    #[error("equilibrium not found: {}", .last.as_ref().map(|e| e.to_string()).unwrap_or_default())]
    EquilibriumNotFound { last: Option<Box<ThermalError>> },
}
