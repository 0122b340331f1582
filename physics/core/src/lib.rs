//! The physics core shared by every physics crate of the aerostat suite: one 3-vector
//! ([`vec3`]), one angle-wrapping convention ([`angle`]), the physical constants with their
//! sources ([`constants`]), the infrared closed forms of thesis eqs 5.21/5.25/5.26 that the
//! atmosphere and thermal crates share ([`infrared`]), interpolation helpers ([`interp`]) and
//! the operating point every FMU's start values describe ([`operating_point`]).
//! No dependencies, so every physics crate can use it without weight.

pub mod angle;
pub mod constants;
pub mod infrared;
pub mod interp;
pub mod operating_point;
pub mod vec3;

pub use angle::{unwrap_near, wrap_pi, wrap_two_pi};
pub use vec3::Vec3;
