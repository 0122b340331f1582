//! Studies (crate `cosim-study`, re-exported here), with what the `aerostat` binary adds: the
//! command line ([`cli`]), the study plots ([`plot`]) and the HTML report of a results folder
//! ([`report`]).

pub use cosim_study::*;

pub mod cli;
pub mod plot;
pub mod report;
