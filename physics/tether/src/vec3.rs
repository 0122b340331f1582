//! The tether's 3-vector is the physics core's [`physics_core::Vec3`].
pub(crate) use physics_core::Vec3 as V3;
