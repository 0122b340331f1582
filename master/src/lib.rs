//! `aerostat` co-simulation master: loads FMI 2.0 co-simulation FMUs (this project's or any
//! other tool's), reads SSP 1.0 systems and runs them with fixed-step Gauss-Seidel or Jacobi
//! coupling.
//!
//! This crate is the `aerostat` binary's library (command line, plots, the study report, the
//! bench) over crates that depend one way (ARCHITECTURE.md draws the graph):
//! * `cosim-core`: [`component`], [`description`], [`system`], [`algorithm`], [`coupled`],
//!   [`observer`], [`execution`] — the co-simulation core, which knows no FMI;
//! * `fmi-import`: [`fmu`], [`archive`], [`cleanup`] — the FMI 2.0 importer;
//! * `cosim-ssp`: [`ssp`], [`simulation`] — SSP systems loaded and run;
//! * `cosim-study`: [`study`] (with this crate's `study::cli`, `study::plot`, `study::report`)
//!   and [`embed`].
//!
//! Their modules are re-exported here under the paths the workspace has always used.

pub use cosim_core::{algorithm, component, coupled, description, execution, observer, scenario, system};
pub use cosim_ssp::simulation;
pub use cosim_study::embed;
pub use fmi_import::{archive, cleanup, fmu};

pub mod bench;
pub mod plot;
pub mod study;

/// The SSP reader (`.ssd`, `.ssp`) and [`LoadSystem`], which loads a [`LoadedSystem`] from one.
pub mod ssp {
    pub use cosim_ssp::ssd::*;
    pub use cosim_ssp::LoadSystem;
}

pub use cosim_ssp::LoadSystem;
pub use execution::{Execution, RunEnd};
pub use observer::{ColumnStats, Observer, Summary};
pub use simulation::{run, run_with_summary, Simulation};
pub use system::{Algorithm, InitOrder, InitPattern, LoadedSystem, RunOptions};
