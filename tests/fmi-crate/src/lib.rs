//! Runs an FMI 2.0 co-simulation FMU's default experiment through the `fmi` crate (no other
//! code of this project involved) and compares it with the FMU's reference CSV; [`fmi3`] does
//! the same for the FMI 3.0 twin through the crate's `fmi3` importer.

pub mod fmi3;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::fmi2::schema::{Causality, ScalarVariableElement};
use fmi::traits::FmiImport;
use std::path::{Path, PathBuf};

/// Repository root (two levels above this crate).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().expect("repository root")
}

/// Where `cargo xtask package` wrote the FMUs: `$FMU_DIR`, else `<target>/fmu` of the project.
pub fn fmu_dir() -> PathBuf {
    if let Ok(d) = std::env::var("FMU_DIR") {
        return PathBuf::from(d);
    }
    let target = std::env::var("AEROSTAT_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root().join("target"));
    target.join("fmu")
}

/// Where `cargo xtask package` wrote the FMI 3.0 twins: `$FMU3_DIR`, else `<target>/fmu3`.
pub fn fmu3_dir() -> PathBuf {
    if let Ok(d) = std::env::var("FMU3_DIR") {
        return PathBuf::from(d);
    }
    let target = std::env::var("AEROSTAT_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root().join("target"));
    target.join("fmu3")
}

/// A reference CSV: column names and rows.
pub struct Table {
    pub names: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

pub fn read_csv(path: &Path) -> Result<Table, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines();
    let names: Vec<String> = lines.next().ok_or("empty CSV")?.split(',').map(str::to_string).collect();
    let mut rows = Vec::new();
    for l in lines.filter(|l| !l.trim().is_empty()) {
        let r: Result<Vec<f64>, _> = l.split(',').map(str::parse::<f64>).collect();
        rows.push(r.map_err(|e| format!("{}: {e}", path.display()))?);
    }
    Ok(Table { names, rows })
}

/// Outcome of one FMU: the largest difference from its reference, relative to the column's
/// largest magnitude (at least `scale_floor`), and where.
pub struct Agreement {
    pub columns: usize,
    pub rows: usize,
    pub worst_rel: f64,
    pub worst_column: String,
}

/// Loads `fmu`, runs its default experiment with communication step = its step size, every input
/// and parameter at its start value, and compares the outputs at the reference CSV's times.
pub fn run_against_reference(fmu: &Path, reference: &Table, scale_floor: f64) -> Result<Agreement, String> {
    let import: Fmi2Import = fmi::import::from_path(fmu).map_err(|e| format!("import: {e}"))?;
    let md = import.model_description();
    let de = md.default_experiment.as_ref().ok_or("no DefaultExperiment")?;
    let (start, stop, step) =
        (de.start_time.unwrap_or(0.0), de.stop_time.ok_or("no stopTime")?, de.step_size.ok_or("no stepSize")?);
    // reference column -> (value reference, kind)
    let mut columns = Vec::new();
    for name in reference.names.iter().skip(1) {
        let v = md
            .model_variables
            .variables
            .iter()
            .find(|v| &v.name == name)
            .ok_or_else(|| format!("reference column {name} is not a variable"))?;
        if v.causality != Causality::Output {
            return Err(format!("{name} is not an output"));
        }
        let kind = match v.elem {
            ScalarVariableElement::Real(_) => 'r',
            ScalarVariableElement::Integer(_) => 'i',
            ScalarVariableElement::Boolean(_) => 'b',
            _ => return Err(format!("{name}: unsupported type")),
        };
        columns.push((v.value_reference, kind));
    }
    let mut inst = import.instantiate_cs("reference", false, false).map_err(|e| format!("instantiate: {e}"))?;
    inst.setup_experiment(None, start, Some(stop)).map_err(|e| format!("fmi2SetupExperiment: {e}"))?;
    inst.enter_initialization_mode().map_err(|e| format!("fmi2EnterInitializationMode: {e}"))?;
    inst.exit_initialization_mode().map_err(|e| format!("fmi2ExitInitializationMode: {e}"))?;

    let read = |inst: &mut fmi::fmi2::instance::InstanceCS| -> Result<Vec<f64>, String> {
        let mut out = Vec::with_capacity(columns.len());
        for &(vr, kind) in &columns {
            match kind {
                'r' => {
                    let mut x = [0.0];
                    inst.get_real(&[vr], &mut x).map_err(|e| format!("fmi2GetReal: {e}"))?;
                    out.push(x[0]);
                }
                'i' => {
                    let mut x = [0];
                    inst.get_integer(&[vr], &mut x).map_err(|e| format!("fmi2GetInteger: {e}"))?;
                    out.push(x[0] as f64);
                }
                _ => {
                    let mut x = [0];
                    inst.get_boolean(&[vr], &mut x).map_err(|e| format!("fmi2GetBoolean: {e}"))?;
                    out.push((x[0] != 0) as i32 as f64);
                }
            }
        }
        Ok(out)
    };

    let n = ((stop - start) / step).round() as usize;
    let mut got: Vec<(f64, Vec<f64>)> = vec![(start, read(&mut inst)?)];
    for k in 0..n {
        let t = start + k as f64 * step;
        inst.do_step(t, step, true).map_err(|e| format!("fmi2DoStep at t = {t}: {e}"))?;
        got.push((start + (k + 1) as f64 * step, read(&mut inst)?));
    }
    inst.terminate().map_err(|e| format!("fmi2Terminate: {e}"))?;

    let mut worst = (0.0f64, String::new());
    let mut max_abs = vec![scale_floor; columns.len()];
    for r in &reference.rows {
        for (j, m) in max_abs.iter_mut().enumerate() {
            *m = m.max(r[j + 1].abs());
        }
    }
    for r in &reference.rows {
        let (_, values) = got
            .iter()
            .find(|(t, _)| (t - r[0]).abs() <= 1e-6 * step.max(1.0))
            .ok_or_else(|| format!("reference time {} is not a communication point", r[0]))?;
        for (j, v) in values.iter().enumerate() {
            let rel = (v - r[j + 1]).abs() / max_abs[j];
            if rel > worst.0 || worst.1.is_empty() {
                worst = (rel, reference.names[j + 1].clone());
            }
        }
    }
    Ok(Agreement { columns: columns.len(), rows: reference.rows.len(), worst_rel: worst.0, worst_column: worst.1 })
}
