//! The FMI importers: unpack an `.fmu` under a size bound ([`archive`], into folders removed
//! at exit or on a signal, [`cleanup`]), parse its `modelDescription.xml`, bind its C API once
//! and call it. FMI 2.0: [`fmu`] (typed: [`fmu::Fmu`], [`fmu::Instance`], [`fmu::Fmi2Model`],
//! descriptions read by crate `model-description`); FMI 3.0: [`fmi3`] ([`fmi3::Fmu3`],
//! [`fmi3::Instance3`], [`fmi3::Fmi3Model`], descriptions read by [`description3`]). Both
//! implement the co-simulation core's component traits, and [`load_model`] picks one by the
//! description's `fmiVersion`. [`raw`] is the unchecked FMI 2.0 layer (the library, every
//! function bound by name), for tools that pass arbitrary arguments: the fuzzer, the packager.

pub mod archive;
pub mod cleanup;
pub mod description3;
pub mod fmi3;
pub mod fmu;
pub mod raw;

pub use fmi3::{Fmi3Model, Fmu3, Instance3, PLATFORM3};
pub use fmu::{Fmi2Model, Fmu, FmuError, Instance, StepResult, PLATFORM};

use cosim_core::component::Model;
use std::path::Path;
use std::sync::Arc;

/// Loads the FMU at `path` as the model kind its `modelDescription.xml` declares: `fmiVersion`
/// `2.x` through [`Fmi2Model`], `3.x` through [`Fmi3Model`]; any other version is an error
/// naming it and the file. The archive is unpacked once.
pub fn load_model(path: &Path) -> Result<Arc<dyn Model>, FmuError> {
    let (unpacked, xml) = fmu::unpack(path)?;
    let version = description3::fmi_version(&xml)
        .map_err(|e| FmuError::Load(format!("{}: modelDescription.xml: {e}", path.display())))?;
    if version.starts_with("2.") {
        Ok(Arc::new(Fmi2Model::new(Fmu::from_unpacked(path, unpacked, &xml)?)))
    } else if version.starts_with("3.") {
        Ok(Arc::new(Fmi3Model::new(Fmu3::from_unpacked(path, unpacked, &xml)?)))
    } else {
        Err(FmuError::Load(format!("{}: fmiVersion=\"{version}\" is neither FMI 2.0 nor FMI 3.0", path.display())))
    }
}
