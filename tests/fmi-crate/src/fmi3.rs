//! Runs an FMI 3.0 co-simulation FMU's default experiment through the `fmi` crate's `fmi3`
//! importer (no other code of this project involved) and compares it with the reference CSV of
//! its FMI 2.0 twin, bit for bit.
//!
//! fmi-schema 0.8.0 (the crate's description reader) rejects two things valid FMI 3.0 allows
//! (fmi3Unit.xsd, fmi3Variable.xsd): it spells the `BaseUnit` attributes `A` and `K` as `a` and
//! `k`, and it has no `unit`/`displayUnit` attribute on `Float64` variables. The archive is
//! unpacked as the crate would, and the crate is handed the description with those spellings
//! adapted ([`adapt_for_fmi_schema_0_8`]); the binary and every call are the crate's own.

use crate::Table;
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::instance::InstanceCS;
use fmi::fmi3::schema::{AbstractVariableTrait, Causality, Variable};
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet};
use fmi::traits::FmiImport;
use std::path::Path;

/// The outcome of one FMU: values compared and those whose bits differ from the reference
/// (the first such named).
pub struct BitAgreement {
    pub columns: usize,
    pub rows: usize,
    pub differing: usize,
    pub first_difference: Option<String>,
}

#[derive(Clone, Copy)]
enum Kind {
    Float64,
    Int32,
    Boolean,
}

/// Loads `fmu` (FMI 3.0), runs its default experiment with communication step = its step size,
/// every input and parameter at its start value, and compares the outputs at the reference
/// CSV's times with the CSV's values (shortest round-trip text, so exact f64).
pub fn run_against_reference3(fmu: &Path, reference: &Table) -> Result<BitAgreement, String> {
    let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
    let file = std::fs::File::open(fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
    zip::ZipArchive::new(file)
        .and_then(|mut z| z.extract(dir.path()))
        .map_err(|e| format!("{}: {e}", fmu.display()))?;
    let xml = std::fs::read_to_string(dir.path().join("modelDescription.xml")).map_err(|e| e.to_string())?;
    let import = Fmi3Import::new(dir, &adapt_for_fmi_schema_0_8(&xml)).map_err(|e| format!("import: {e}"))?;
    let md = import.model_description();
    if md.fmi_version != "3.0" {
        return Err(format!("fmiVersion {} is not 3.0", md.fmi_version));
    }
    let de = md.default_experiment.as_ref().ok_or("no DefaultExperiment")?;
    let (start, stop, step) =
        (de.start_time.unwrap_or(0.0), de.stop_time.ok_or("no stopTime")?, de.step_size.ok_or("no stepSize")?);
    let mut columns = Vec::new();
    for name in reference.names.iter().skip(1) {
        let v = md
            .model_variables
            .variables
            .iter()
            .find(|v| var(v).name() == name)
            .ok_or_else(|| format!("reference column {name} is not a variable"))?;
        if var(v).causality() != Causality::Output {
            return Err(format!("{name} is not an output"));
        }
        let kind = match v {
            Variable::Float64(_) => Kind::Float64,
            Variable::Int32(_) => Kind::Int32,
            Variable::Boolean(_) => Kind::Boolean,
            _ => return Err(format!("{name}: a type this test does not read")),
        };
        columns.push((var(v).value_reference(), kind));
    }
    let mut inst = import
        .instantiate_cs("reference", false, false, false, false, &[])
        .map_err(|e| format!("fmi3InstantiateCoSimulation: {e}"))?;
    inst.enter_initialization_mode(None, start, Some(stop)).map_err(|e| format!("fmi3EnterInitializationMode: {e}"))?;
    inst.exit_initialization_mode().map_err(|e| format!("fmi3ExitInitializationMode: {e}"))?;

    let read = |inst: &mut InstanceCS| -> Result<Vec<f64>, String> {
        let mut out = Vec::with_capacity(columns.len());
        for &(vr, kind) in &columns {
            out.push(match kind {
                Kind::Float64 => {
                    let mut x = [0.0];
                    inst.get_float64(&[vr], &mut x).map_err(|e| format!("fmi3GetFloat64: {e}"))?;
                    x[0]
                }
                Kind::Int32 => {
                    let mut x = [0];
                    inst.get_int32(&[vr], &mut x).map_err(|e| format!("fmi3GetInt32: {e}"))?;
                    x[0] as f64
                }
                Kind::Boolean => {
                    let mut x = [false];
                    inst.get_boolean(&[vr], &mut x).map_err(|e| format!("fmi3GetBoolean: {e}"))?;
                    x[0] as i32 as f64
                }
            });
        }
        Ok(out)
    };

    let n = ((stop - start) / step).round() as usize;
    let mut got: Vec<(f64, Vec<f64>)> = vec![(start, read(&mut inst)?)];
    for k in 0..n {
        let t = start + k as f64 * step;
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        inst.do_step(t, step, true, &mut event, &mut terminate, &mut early, &mut last)
            .map_err(|e| format!("fmi3DoStep at t = {t}: {e}"))?;
        if terminate {
            return Err(format!("fmi3DoStep at t = {t}: the FMU asked to terminate"));
        }
        got.push((start + (k + 1) as f64 * step, read(&mut inst)?));
    }
    inst.terminate().map_err(|e| format!("fmi3Terminate: {e}"))?;

    let mut differing = 0;
    let mut first_difference = None;
    for r in &reference.rows {
        let (_, values) = got
            .iter()
            .find(|(t, _)| t.to_bits() == r[0].to_bits())
            .ok_or_else(|| format!("reference time {} is not a communication point", r[0]))?;
        for (j, v) in values.iter().enumerate() {
            if v.to_bits() != r[j + 1].to_bits() {
                differing += 1;
                first_difference.get_or_insert_with(|| {
                    format!("{} at t = {}: {v} vs {} in the CSV", reference.names[j + 1], r[0], r[j + 1])
                });
            }
        }
    }
    Ok(BitAgreement { columns: columns.len(), rows: reference.rows.len(), differing, first_difference })
}

fn var(v: &Variable) -> &dyn AbstractVariableTrait {
    match v {
        Variable::Int8(x) => x,
        Variable::UInt8(x) => x,
        Variable::Int16(x) => x,
        Variable::UInt16(x) => x,
        Variable::Int32(x) => x,
        Variable::UInt32(x) => x,
        Variable::Int64(x) => x,
        Variable::UInt64(x) => x,
        Variable::Float32(x) => x,
        Variable::Float64(x) => x,
        Variable::Boolean(x) => x,
        Variable::String(x) => x,
        Variable::Binary(x) => x,
        Variable::Clock(x) => x,
    }
}

/// The description with fmi-schema 0.8.0's two deviations from the FMI 3.0 schema worked around:
/// `<BaseUnit A= K=>` as `a=`/`k=`, and `unit`/`displayUnit` dropped from `<Float64>` variables
/// (they are documentation to a simulation; the values are unchanged).
pub fn adapt_for_fmi_schema_0_8(xml: &str) -> String {
    let mut out = String::with_capacity(xml.len());
    let mut rest = xml;
    while let Some(i) = rest.find('<') {
        out.push_str(&rest[..i]);
        let end = rest[i..].find('>').map(|e| i + e + 1).unwrap_or(rest.len());
        let tag = &rest[i..end];
        if tag.starts_with("<BaseUnit ") {
            out.push_str(&tag.replace(" A=\"", " a=\"").replace(" K=\"", " k=\""));
        } else if tag.starts_with("<Float64 ") {
            out.push_str(&drop_attributes(tag, &["unit", "displayUnit"]));
        } else {
            out.push_str(tag);
        }
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

fn drop_attributes(tag: &str, names: &[&str]) -> String {
    let mut t = tag.to_string();
    for n in names {
        let key = format!(" {n}=\"");
        if let Some(a) = t.find(&key) {
            if let Some(len) = t[a + key.len()..].find('"') {
                t.replace_range(a..a + key.len() + len + 1, "");
            }
        }
    }
    t
}

#[cfg(test)]
mod tests {
    #[test]
    fn only_the_two_spellings_change() {
        let xml = r#"<Unit name="V"><BaseUnit kg="1" A="-1" K="2"/></Unit><Float64 name="v" unit="V" displayUnit="kV" start="1"/><Float64Type name="T" unit="V"/>"#;
        assert_eq!(
            super::adapt_for_fmi_schema_0_8(xml),
            r#"<Unit name="V"><BaseUnit kg="1" a="-1" k="2"/></Unit><Float64 name="v" start="1"/><Float64Type name="T" unit="V"/>"#
        );
    }
}
