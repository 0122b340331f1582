//! The FMI 2.0 importer: unpack an `.fmu` under a size bound ([`archive`], into folders removed
//! at exit or on a signal, [`cleanup`]), parse its `modelDescription.xml` (crate
//! `model-description`), bind its C API once and call it ([`fmu`]). The typed layer
//! ([`fmu::Fmu`], [`fmu::Instance`], [`fmu::Fmi2Model`]) implements the co-simulation core's
//! component traits; [`raw`] is the unchecked layer under it (the library, every FMI 2.0
//! function bound by name), for tools that pass arbitrary arguments: the fuzzer, the packager.

pub mod archive;
pub mod cleanup;
pub mod fmu;
pub mod raw;

pub use fmu::{Fmi2Model, Fmu, FmuError, Instance, StepResult, PLATFORM};
