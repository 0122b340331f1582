//! Loading the system an `.ssd` or `.ssp` describes: every FMU it names unpacked and bound once
//! (FMI 2.0 or FMI 3.0 by its description's `fmiVersion`, crate `fmi-import`), then its connections and parameters resolved.

use crate::ssd::SystemSource;
use anyhow::{anyhow, Result};
use cosim_core::component::Model;
use cosim_core::system::{ComponentDecl, LoadedSystem, RunOptions};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Loading a [`LoadedSystem`] from a system file (an extension of the core's type, which knows
/// no file formats).
pub trait LoadSystem: Sized {
    /// Reads the system at `path` (`.ssd` with FMUs in `opts.fmu_dir`, or `.ssp`), loads every
    /// FMU it names once and resolves its connections and parameters.
    fn load(path: &Path, opts: &RunOptions) -> Result<Self>;
    /// As [`Self::load`] without resolving connections and parameters (see
    /// [`LoadedSystem::check_structure`]); the error lists every FMU that could not be loaded.
    fn load_unresolved(path: &Path, opts: &RunOptions) -> std::result::Result<Self, Vec<String>>;
}

impl LoadSystem for LoadedSystem {
    fn load(path: &Path, opts: &RunOptions) -> Result<LoadedSystem> {
        let mut loaded = Self::load_unresolved(path, opts).map_err(|f| anyhow!("{}", f.join("\n")))?;
        loaded.resolve()?;
        Ok(loaded)
    }

    fn load_unresolved(path: &Path, opts: &RunOptions) -> std::result::Result<LoadedSystem, Vec<String>> {
        // An unpacked .ssp is needed only while its FMUs are loaded (each unpacks into its own folder).
        let (source, description) = SystemSource::open(path, &opts.fmu_dir).map_err(|e| vec![e.to_string()])?;
        let mut by_file: HashMap<PathBuf, usize> = HashMap::new();
        let mut models: Vec<Arc<dyn Model>> = Vec::new();
        let mut components = Vec::new();
        let mut failures = Vec::new();
        for c in &description.components {
            let file = source.resolve(&c.source);
            let model = match by_file.get(&file) {
                Some(&m) => m,
                None => match fmi_import::load_model(&file) {
                    Ok(model) => {
                        models.push(model);
                        by_file.insert(file.clone(), models.len() - 1);
                        models.len() - 1
                    }
                    Err(e) => {
                        failures.push(format!("{}: component {} (source {}): {e}", path.display(), c.name, c.source));
                        continue;
                    }
                },
            };
            components.push(ComponentDecl { name: c.name.clone(), model });
        }
        if !failures.is_empty() {
            return Err(failures);
        }
        Ok(LoadedSystem::unresolved(path.to_path_buf(), description, components, models))
    }
}
