//! `aerostat` co-simulation master: loads FMI 2.0 co-simulation FMUs (this project's or any
//! other tool's), reads SSP 1.0 systems and runs them with fixed-step Gauss-Seidel or Jacobi
//! coupling.
//!
//! The seams, after libcosim's split:
//! * [`component`]: a [`component::Model`] (loaded once) and its instances, [`component::Component`];
//!   the FMI 2.0 importer [`fmu`] implements them;
//! * [`system`]: the system as a plain structure, built by the SSP loader ([`ssp`]) into a
//!   [`LoadedSystem`] that can be instantiated many times;
//! * [`algorithm`]: the coupling algorithms (Gauss-Seidel, Jacobi, both multirate);
//! * [`observer`]: what sees a run (CSV, summary, progress bar, in-memory time series);
//! * [`execution`]: one instantiated system, one algorithm and a list of observers.

pub mod algorithm;
pub mod archive;
pub mod bench;
pub mod cleanup;
pub mod component;
pub mod embed;
pub mod execution;
pub mod fmu;
pub mod observer;
pub mod plot;
pub mod simulation;
pub mod ssp;
pub mod study;
pub mod system;

pub use execution::{Execution, RunEnd};
pub use observer::{ColumnStats, Observer, Summary};
pub use simulation::{run, run_with_summary, Simulation};
pub use system::{Algorithm, InitOrder, InitPattern, LoadedSystem, RunOptions};
