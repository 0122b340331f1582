//! Control laws of the aerostat's pointing system (Greenhalgh 2017, chapter 4).
//!
//! * [`elevation`]: the proportional elevation law with voltage saturation of 4.7.3
//!   (Figs 4.15–4.17).

pub mod elevation;
