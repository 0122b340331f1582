//! The co-simulation core, after libcosim's split; it knows the component traits, not FMI:
//! * [`component`]: a [`component::Model`] (loaded once) and its instances,
//!   [`component::Component`]; the FMI 2.0 importer (crate `fmi-import`) implements them;
//! * [`description`] and [`system`]: the system as written and as resolved against its models, a
//!   [`LoadedSystem`] that can be instantiated many times;
//! * [`algorithm`]: the coupling algorithms (Gauss-Seidel, Jacobi, both multirate) over the
//!   [`algorithm::CoupledComponents`] seam that [`coupled::CoupledSystem`] implements;
//! * [`observer`]: what sees a run (CSV, summary, progress bar, in-memory time series);
//! * [`scenario`] and [`manipulator`]: scenario events (libcosim's manipulators) that set or
//!   override inputs and tunable parameters at a time or when a condition holds, as written and
//!   as resolved and fired at step boundaries; [`expr`] is the expression language of their
//!   conditions (and of the study metrics);
//! * [`execution`]: one instantiated system, one algorithm and a list of observers, its
//!   schedule in integer ticks ([`time`]).
//!
//! Modules depend one way: component ← description ← system ← algorithm ← coupled ←
//! manipulator ← execution, scenario ← system, expr ← manipulator, and observer ← execution.

pub mod algorithm;
pub mod component;
pub mod coupled;
pub mod description;
pub mod execution;
pub mod expr;
pub mod manipulator;
pub mod observer;
pub mod scenario;
pub mod system;
pub mod time;

pub use execution::{Execution, RunEnd};
pub use observer::{ColumnStats, Observer, Summary};
pub use system::{Algorithm, InitOrder, InitPattern, LoadedSystem, RunOptions};
