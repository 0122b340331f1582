//! # tether — static and dynamic tether model of a solar-power aerostat
//!
//! Pure-physics library after Greenhalgh (2017), sec. 2.2.6 (static shape, eqs 2.11–2.18, and
//! sizing, eqs 2.19–2.33) and sec. 2.3 / 4.5.2 (Redi et al. 2011's lumped-mass dynamic tether).
//!
//! * [`solve_static`] — discretised static tether (eqs 2.12–2.18), shooting on the aerostat
//!   position; [`Catenary`] — closed form eq 2.11 for checking.
//! * [`DynamicTether`] — 3-D lumped-mass tether with axial elasticity and damping, element
//!   aerodynamics on the relative wind, gravity, and the aerostat at the top node.
//! * [`sizing`] — conductor (eqs 2.25, 2.31) and composite (eq 2.33) sizing.
//! * [`AirProfile`] — density and wind speed vs altitude; [`IsaAir`] default (ISA eqs 2.65–2.67
//!   and a power-law mean wind of 20.1 m/s at 6 km).
//!
//! Units: SI throughout, angles in radians. Global axes: x North, y West, z up, origin at the
//! anchor.

mod aero;
pub mod air;
pub mod catenary;
pub mod dynamic;
pub mod gust;
pub mod params;
pub mod sizing;
pub mod static_model;
mod vec3;

pub use air::{AirProfile, IsaAir, WindProfile};
pub use catenary::Catenary;
pub use dynamic::{DynamicOptions, DynamicTether};
pub use gust::DiscreteGust;
pub use params::{table_2_1, TetherInputs, TetherOutputs, TetherParams};
pub use static_model::{solve_static, StaticOptions, StaticScheme, StaticSolution};

/// Errors of the tether models.
#[derive(Clone, Debug, PartialEq)]
pub enum TetherError {
    /// Tension vanished or lost its upward component in the static march (net lift cannot hold
    /// the whole tether up).
    Slack,
    /// Static shooting did not reach the anchor within the tolerance.
    NotConverged { residual_m: f64 },
    /// State vector of the wrong length / element count.
    StateLength { expected: usize, got: usize },
    /// Invalid parameter or state value.
    InvalidParameter(&'static str),
}

impl std::fmt::Display for TetherError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TetherError::Slack => write!(f, "tether tension vanished (slack tether)"),
            TetherError::NotConverged { residual_m } => {
                write!(f, "static shooting did not converge (ground residual {residual_m} m)")
            }
            TetherError::StateLength { expected, got } => {
                write!(f, "state vector has {got} values, expected {expected}")
            }
            TetherError::InvalidParameter(s) => write!(f, "invalid parameter: {s}"),
        }
    }
}

impl std::error::Error for TetherError {}
