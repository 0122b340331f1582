//! `aerostat` co-simulation master: loads FMI 2.0 co-simulation FMUs (this project's or any
//! other tool's), reads SSP 1.0 systems and runs them with fixed-step Gauss-Seidel or Jacobi
//! coupling.

pub mod fmu;
pub mod plot;
pub mod ssp;
pub mod study;
pub mod system;

pub use system::{run, run_with_summary, Algorithm, RunOptions, Simulation, Summary};
