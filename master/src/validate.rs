//! `aerostat validate FILE`: the checks the master applies before a run, every finding collected
//! (not only the first) so that one call lists everything to fix.

use crate::info::{fmu_dir, kind, read_fmu, Kind};
use aerostat_master::study::cases::case_sets;
use aerostat_master::study::metrics::MetricSet;
use aerostat_master::study::StudySpec;
use aerostat_master::{Algorithm, LoadSystem, LoadedSystem, RunOptions};
use std::path::Path;

use aerostat_master::fmu::PLATFORM;

/// Every problem found in `file`; empty when it passes.
pub fn check(file: &Path, fmu_dir_arg: Option<&Path>) -> Vec<String> {
    match kind(file) {
        Err(e) => vec![format!("{e:#}")],
        Ok(Kind::Fmu) => check_fmu(file),
        Ok(Kind::System) => check_system(file, &fmu_dir(fmu_dir_arg)).1,
        Ok(Kind::Study) => check_study(file),
    }
}

fn check_fmu(file: &Path) -> Vec<String> {
    let (md, platforms, entries) = match read_fmu(file) {
        Ok(x) => x,
        Err(e) => return vec![format!("{e:#}")],
    };
    let mut findings = Vec::new();
    if md.fmi_version != "2.0" {
        findings.push(format!("{}: fmiVersion is {}, the master runs FMI 2.0", file.display(), md.fmi_version));
    }
    match &md.cs_model_identifier {
        None => {
            findings.push(format!("{}: no <CoSimulation>: the master runs co-simulation FMUs only", file.display()))
        }
        Some(id) => {
            let (platform, suffix) = PLATFORM;
            let so = format!("binaries/{platform}/{id}.{suffix}");
            if !entries.contains(&so) {
                findings.push(format!(
                    "{}: no {so} for this platform (binaries for: {})",
                    file.display(),
                    if platforms.is_empty() { "none".to_string() } else { platforms.join(", ") }
                ));
            }
        }
    }
    if findings.is_empty() {
        // What a run does next: unpack, load the library, bind the FMI functions.
        if let Err(e) = aerostat_master::fmu::Fmu::load(file) {
            findings.push(e.to_string());
        }
    }
    findings
}

/// Loads the system as a run does and checks its structure; the loaded system when it loads.
fn check_system(file: &Path, fmu_dir: &Path) -> (Option<LoadedSystem>, Vec<String>) {
    let opts = RunOptions { fmu_dir: fmu_dir.to_path_buf(), ..Default::default() };
    match LoadedSystem::load_unresolved(file, &opts) {
        Err(findings) => (None, findings),
        Ok(loaded) => {
            let (_, _, findings) = loaded.check_structure();
            (Some(loaded), findings)
        }
    }
}

fn check_study(file: &Path) -> Vec<String> {
    let spec = match StudySpec::from_file(file) {
        Ok(s) => s,
        Err(e) => return vec![format!("{e:#}")],
    };
    let mut findings = Vec::new();
    if let Err(e) = spec.system.algorithm.parse::<Algorithm>() {
        findings.push(format!("system.algorithm: {e}"));
    }
    // A case to check the settings and metrics with: the first enumerated one, else (a search)
    // every factor at its initial value or the middle of its bounds.
    let values: Vec<f64> = if spec.search.is_some() {
        spec.factors.iter().map(|f| f.initial.or(f.bounds.map(|[lo, hi]| 0.5 * (lo + hi))).unwrap_or(0.0)).collect()
    } else {
        match aerostat_master::study::generate(&spec) {
            Ok(c) if !c.is_empty() => c[0].values.clone(),
            Ok(_) => {
                findings.push("the study has no cases".into());
                vec![0.0; spec.factors.len()]
            }
            Err(e) => {
                findings.push(format!("cases: {e:#}"));
                vec![0.0; spec.factors.len()]
            }
        }
    };
    let metrics = match MetricSet::for_study(&spec, &values) {
        Ok(m) => Some(m),
        Err(e) => {
            findings.push(format!("{e:#}"));
            None
        }
    };
    let (loaded, system_findings) = check_system(&spec.system_path(), &spec.fmu_dir());
    findings.extend(system_findings);
    let Some(loaded) = loaded else { return findings };
    // Settings: the parameters table, the factors' targets and the seed parameter.
    match case_sets(&spec, &values, 0) {
        Ok(sets) => {
            for s in sets {
                let (k, v) = s.split_once('=').unwrap_or((&s, ""));
                if let Err(e) = loaded.parameter(k, v) {
                    findings.push(format!("setting {e:#}"));
                }
            }
        }
        Err(e) => findings.push(format!("{e:#}")),
    }
    let components: Vec<&str> = loaded.structure.components.iter().map(|c| c.name.as_str()).collect();
    for c in spec.system.component_steps.keys() {
        if !components.contains(&c.as_str()) {
            findings
                .push(format!("system.component_steps: no component `{c}` (components: {})", components.join(", ")));
        }
    }
    // Outputs the metrics and time series read.
    let outputs: Vec<String> = loaded
        .structure
        .components
        .iter()
        .enumerate()
        .flat_map(|(i, c)| {
            // The recorded columns: Real, Integer and Boolean outputs.
            loaded
                .interface(i)
                .outputs()
                .filter(|v| v.var_type != model_description::VarType::String)
                .map(move |v| format!("{}.{}", c.name, v.name))
        })
        .collect();
    if let Some(m) = &metrics {
        for n in &m.needed {
            if !outputs.contains(n) {
                findings.push(format!("metrics read `{n}`, which is not an output of the system"));
            }
        }
    }
    if let Some(t) = &spec.timeseries {
        for n in &t.variables {
            if !outputs.contains(n) {
                findings.push(format!("timeseries: `{n}` is not an output of the system"));
            }
        }
    }
    findings
}
