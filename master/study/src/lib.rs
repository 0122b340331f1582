//! Studies: sweeps, Monte Carlo and searches over a system, described by a TOML study file
//! ([`spec`]), with one implementation of case generation ([`cases`]) and metrics
//! ([`metrics`], an observer of each run) shared by every executor ([`runner`]: threads on this
//! machine, or a Dask cluster through `aerostat study serve` workers); [`embed`] serves the
//! Python package. Plotting, the HTML report and the command line are the `aerostat` binary's.

pub mod case;
pub mod cases;
pub mod embed;
/// The expression language (in the core: scenario conditions use it too).
pub use cosim_core::expr;
pub mod metrics;
pub mod observer;
pub mod results;
pub mod runner;
pub mod scenario;
pub mod spec;

/// The searches (crate `study-search`, shared with the control-design tool).
pub use study_search as search;

pub use cases::{generate, Case};
pub use runner::{run_study, Dask, Embedded, Executor, RunStudy, StudyReport};
pub use spec::StudySpec;
