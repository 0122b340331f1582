//! The observer interface the study's metrics and time series are written against: the
//! master's [`cosim_core::observer::Observer`].

pub use cosim_core::observer::Observer;
