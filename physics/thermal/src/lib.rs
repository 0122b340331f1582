//! Thermal model of the tethered solar aerostat with a ballonet (Greenhalgh 2017, chapter 5).
//! See README.md for the equations as rebuilt here.
pub mod mesh;
pub mod model;
pub mod props;
pub mod viewfactor;

pub use mesh::Geometry;
pub use model::*;
pub use props::Materials;
