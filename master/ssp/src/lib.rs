//! SSP 1.0 systems: the reader and validator of `.ssd` files and `.ssp` archives ([`ssd`]),
//! loading the FMUs a system names into the co-simulation core's [`cosim_core::LoadedSystem`]
//! ([`LoadSystem`]), and [`Simulation`], the step-by-step facade tests and tools drive.
//!
//! ```no_run
//! use cosim_core::observer::TimeSeriesRecorder;
//! use cosim_core::{LoadedSystem, RunOptions};
//! use cosim_ssp::LoadSystem;
//! # fn main() -> anyhow::Result<()> {
//! let base = RunOptions { stop: Some(60.0), step: 0.01, ..Default::default() };
//! // FMUs unpacked and their libraries bound once ...
//! let loaded = LoadedSystem::load("examples/elevation-step.ssd".as_ref(), &base)?;
//! for gain in ["100", "200"] {
//!     // ... then per case: fresh instances, parameters applied, initialized, run with observers.
//!     let case = RunOptions { sets: vec![format!("Controller.elevation_gain={gain}")], ..base.clone() };
//!     let mut execution = loaded.instantiate(&case)?;
//!     let recorder = TimeSeriesRecorder::columns(&["ElevationDrive.angle"], 100);
//!     let series = recorder.series();
//!     execution.add_observer(Box::new(recorder));
//!     let end = execution.run()?;
//!     println!("{gain}: ended at {} s, {} samples", end.time, series.lock().unwrap().times.len());
//! }
//! # Ok(()) }
//! ```

pub mod load;
pub mod simulation;
pub mod ssd;

pub use load::LoadSystem;
pub use simulation::{run, run_with_summary, Simulation};
