//! The dynamic state, its energy ledger and the outputs derived from it.

use crate::config::Inputs;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Energy ledger (J), accumulated over steps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Ledger {
    pub absorbed: f64,
    pub emitted: f64,
    pub convected: f64,
    pub electrical: f64,
    pub flow_enthalpy: f64,
    pub internal_energy_change: f64,
}

impl Ledger {
    /// ΔU − (absorbed − emitted − convected − electrical + flow enthalpy), J.
    pub fn residual(&self) -> f64 {
        self.internal_energy_change
            - (self.absorbed - self.emitted - self.convected - self.electrical + self.flow_enthalpy)
    }
    /// Residual relative to the gross energy through the boundary.
    pub fn relative_residual(&self) -> f64 {
        let gross = self.absorbed.abs()
            + self.emitted.abs()
            + self.convected.abs()
            + self.electrical.abs()
            + self.flow_enthalpy.abs();
        self.residual().abs() / gross.max(1e-300)
    }
}

/// The dynamic state: all temperatures, the ballonet air mass and the regime.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// The unknowns, laid out as [`crate::StateLayout`] says.
    pub x: Vec<f64>,
    /// Ballonet empty (constant-volume regime, 5.2.6.2).
    pub empty: bool,
    pub ledger: Ledger,
    /// Where the solver's (modified-Newton) Jacobian was evaluated when this state was produced.
    /// Kept in the state so that a restored state continues bit for bit: the solver rebuilds
    /// exactly that Jacobian if its workspace holds another one.
    /// (Shared: a state, its successors and the solver's workspace name the same point without
    /// copying its n values.)
    #[serde(default)]
    pub jac: Option<Arc<JacKey>>,
    /// The state one internal step earlier and that step's length (predictor of the next step).
    /// The history vectors are shared, not copied, from one state to the next.
    #[serde(default)]
    pub prev: Arc<[f64]>,
    #[serde(default)]
    pub prev_dt: f64,
    /// The state two internal steps earlier, when both steps had the length `prev_dt` in one
    /// regime (else empty): with two internal steps per communication step the predictor
    /// repeats the increment of the step at the same place in the previous communication step.
    #[serde(default)]
    pub prev2: Arc<[f64]>,
    /// The states three and four internal steps earlier, under the same condition as `prev2`
    /// (else empty): the predictor extrapolates the trend of the same-place increments.
    #[serde(default)]
    pub prev3: Arc<[f64]>,
    #[serde(default)]
    pub prev4: Arc<[f64]>,
}

impl State {
    /// A state without solver history.
    pub fn new(x: Vec<f64>, empty: bool) -> State {
        State {
            x,
            empty,
            ledger: Ledger::default(),
            jac: None,
            prev: Arc::default(),
            prev_dt: 0.0,
            prev2: Arc::default(),
            prev3: Arc::default(),
            prev4: Arc::default(),
        }
    }
}

/// Linearisation point of a Jacobian: it is a function of these alone.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JacKey {
    pub x: Vec<f64>,
    pub inputs: Inputs,
    pub dt: f64,
    pub empty: bool,
    pub steady: bool,
}

/// Derived quantities of a state.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    pub t_gas: f64,
    pub t_ballonet: f64,
    pub pressure: f64,
    pub superpressure: f64,
    pub ballonet_volume: f64,
    pub ballonet_mass: f64,
    pub net_buoyancy: f64,
    pub env_min: f64,
    pub env_mean: f64,
    pub env_max: f64,
    pub cell_min: f64,
    pub cell_mean: f64,
    pub cell_max: f64,
    pub power: f64,
    pub stress: f64,
    pub valve_flow: f64,
}
