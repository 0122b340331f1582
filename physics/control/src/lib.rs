//! Control laws and pointing geometry of the aerostat (Greenhalgh 2017, chapter 4).
//!
//! * [`elevation`]: the proportional elevation law with voltage saturation of 4.7.3
//!   (Figs 4.15–4.17).
//! * [`geometry`]: Sun vector, aerostat local axes from the tether, pointing vector, exact and
//!   small-angle actuation angles, body frame (4.4, eqs 4.1–4.28).
//! * [`tracking`]: Sun-tracking demands on the 1.81° tolerance and Table 4.1 (4.5.1).
//! * [`azimuth`]: the full-state-feedback azimuth law and its closed-form LQR gain (4.8.1).

pub mod azimuth;
pub mod elevation;
pub mod geometry;
pub mod tracking;
