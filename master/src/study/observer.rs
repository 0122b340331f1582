//! The observer interface the study's metrics and time series are written against: the
//! master's [`crate::observer::Observer`].

pub use crate::observer::Observer;
