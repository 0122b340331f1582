//! FMI 2.0 C types: the project's one declaration of the ABI lives in the `fmi2-abi` crate,
//! shared with the master (the importer).

pub use fmi2_abi::*;
