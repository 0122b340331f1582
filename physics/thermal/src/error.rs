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
    #[error("equilibrium not found: {}", .last.as_ref().map(|e| e.to_string()).unwrap_or_default())]
    EquilibriumNotFound { last: Option<Box<ThermalError>> },
}
