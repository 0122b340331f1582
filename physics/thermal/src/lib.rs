//! Thermal model of the tethered solar aerostat with a ballonet (Greenhalgh 2017, chapter 5).
//! See README.md for the equations as rebuilt here.
//!
//! * [`mesh`], [`viewfactor`]: geometry, view factors and radiosity operators (§5.2.1, 5.2.4.8);
//!   [`circulant`]: the radiosity operator in the mesh's rotation symmetry (the structured solver);
//! * [`props`]: materials and heat-transfer correlations (§5.2.4);
//! * [`network`]: the model, its loads, residual and outputs (§5.2.2–5.2.5), with the state
//!   vector laid out by [`layout`];
//! * [`jacobian`], [`newton`]: the modified-Newton solve of one implicit-Euler step (dense LU, or
//!   the structured solver's O(n) preconditioner and GMRES);
//! * [`stepping`]: sub-stepping with the ballonet regime changes (§5.2.6.2);
//! * [`equilibrium`]: the initial equilibrium (§5.2.6.3).
pub mod circulant;
pub mod config;
pub mod equilibrium;
pub mod error;
pub mod jacobian;
mod lanes;
pub mod layout;
pub mod mesh;
pub mod network;
pub mod newton;
pub mod props;
mod scratch;
pub mod state;
pub mod stepping;
pub mod viewfactor;
pub mod work;

#[cfg(test)]
mod model_tests;

pub use config::{Config, Inputs, SolverOptions, ValveState};
pub use equilibrium::{build_at_equilibrium, build_at_equilibrium_reusing};
pub use error::ThermalError;
pub use jacobian::Workspace;
pub use layout::{ArrayLayer, StateLayout};
pub use mesh::Geometry;
pub use network::Model;
pub use props::Materials;
pub use state::{JacKey, Ledger, Outputs, State};
pub use viewfactor::Radiosity;
