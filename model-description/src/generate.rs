//! `modelDescription.xml` writer (FMI 2.0 XSD element order).

use crate::xmlw::{self, bool_str, fmt_f64, Xml};
use crate::{check_declarations, units, Causality, DeclarationError, ModelInfo, Start, Variable};
use quick_xml::events::{BytesDecl, Event};

/// The GUID of a description: a UUID-formatted SHA-256 digest of the description written with an
/// empty GUID, so that any change of interface (variables, units, capabilities) changes it.
pub fn guid_of(info: &ModelInfo, vars: &[Variable]) -> Result<String, DeclarationError> {
    Ok(xmlw::digest_uuid(&write(info, vars, "")?))
}

/// Generates the complete `modelDescription.xml` for a model, with its derived GUID.
pub fn generate(info: &ModelInfo, vars: &[Variable]) -> Result<String, DeclarationError> {
    let guid = guid_of(info, vars)?;
    write(info, vars, &guid)
}

fn write(info: &ModelInfo, vars: &[Variable], guid: &str) -> Result<String, DeclarationError> {
    check_declarations(vars)?;
    let mut x = Xml::new();
    x.w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None))).expect("writing to a Vec cannot fail");
    x.open(
        "fmiModelDescription",
        &[
            ("fmiVersion", "2.0".into()),
            ("modelName", info.model_identifier.clone()),
            ("guid", guid.to_string()),
            ("description", info.description.clone()),
            ("author", info.author.clone()),
            ("version", info.version.clone()),
            ("generationTool", info.generation_tool.clone()),
            ("variableNamingConvention", "flat".into()),
            ("numberOfEventIndicators", "0".into()),
        ],
    );

    let c = &info.capabilities;
    x.open(
        "CoSimulation",
        &[
            ("modelIdentifier", info.model_identifier.clone()),
            ("needsExecutionTool", "false".into()),
            ("canHandleVariableCommunicationStepSize", bool_str(c.can_handle_variable_communication_step_size).into()),
            ("canInterpolateInputs", bool_str(c.can_interpolate_inputs).into()),
            ("maxOutputDerivativeOrder", c.max_output_derivative_order.to_string()),
            ("canRunAsynchronuously", bool_str(c.can_run_asynchronuously).into()),
            ("canBeInstantiatedOnlyOncePerProcess", bool_str(c.can_be_instantiated_only_once_per_process).into()),
            ("canNotUseMemoryManagementFunctions", bool_str(c.can_not_use_memory_management_functions).into()),
            ("canGetAndSetFMUstate", bool_str(c.can_get_and_set_fmu_state).into()),
            ("canSerializeFMUstate", bool_str(c.can_serialize_fmu_state).into()),
            ("providesDirectionalDerivative", bool_str(c.provides_directional_derivative).into()),
        ],
    );
    x.close("CoSimulation");

    let used_types = xmlw::unit_definitions(&mut x, vars, &[]);
    if !used_types.is_empty() {
        x.open("TypeDefinitions", &[]);
        for t in units::SIMPLE_TYPES.iter().filter(|t| used_types.contains(t.name)) {
            x.open("SimpleType", &[("name", t.name.into())]);
            let mut a = vec![("quantity", t.quantity.to_string()), ("unit", t.unit.to_string())];
            if let Some(d) = t.display_unit {
                a.push(("displayUnit", d.to_string()));
            }
            x.empty("Real", &a);
            x.close("SimpleType");
        }
        x.close("TypeDefinitions");
    }

    if !info.log_categories.is_empty() {
        x.open("LogCategories", &[]);
        for cat in &info.log_categories {
            x.empty("Category", &[("name", cat.name.clone()), ("description", cat.description.clone())]);
        }
        x.close("LogCategories");
    }

    let de = &info.default_experiment;
    let mut de_attrs = vec![("startTime", fmt_f64(de.start_time)), ("stopTime", fmt_f64(de.stop_time))];
    if let Some(tol) = de.tolerance {
        de_attrs.push(("tolerance", fmt_f64(tol)));
    }
    de_attrs.push(("stepSize", fmt_f64(de.step_size)));
    x.empty("DefaultExperiment", &de_attrs);

    x.open("ModelVariables", &[]);
    for v in vars {
        let mut a = vec![
            ("name", v.name.clone()),
            ("valueReference", v.value_reference.to_string()),
            ("description", v.description.clone()),
            ("causality", v.causality.as_str().to_string()),
            ("variability", v.variability.as_str().to_string()),
        ];
        if let Some(i) = v.initial {
            a.push(("initial", i.as_str().to_string()));
        }
        x.open("ScalarVariable", &a);
        let mut ta: Vec<(&str, String)> = Vec::new();
        if let Some(t) = &v.declared_type {
            ta.push(("declaredType", t.clone()));
        }
        if let Some(u) = &v.unit {
            ta.push(("unit", u.clone()));
        }
        if let Some(m) = v.min {
            ta.push(("min", fmt_f64(m)));
        }
        if let Some(m) = v.max {
            ta.push(("max", fmt_f64(m)));
        }
        match &v.start {
            Some(Start::Real(s)) => ta.push(("start", fmt_f64(*s))),
            Some(Start::Integer(s)) => ta.push(("start", s.to_string())),
            Some(Start::Boolean(s)) => ta.push(("start", bool_str(*s).to_string())),
            Some(Start::String(s)) => ta.push(("start", s.clone())),
            None => {}
        }
        if v.var_type == crate::VarType::Integer {
            // Integer min/max are written as integers.
            for item in ta.iter_mut() {
                if item.0 == "min" || item.0 == "max" {
                    let val: f64 = item.1.parse().unwrap_or(0.0);
                    item.1 = format!("{}", val as i64);
                }
            }
        }
        x.empty(v.var_type.as_str(), &ta);
        x.close("ScalarVariable");
    }
    x.close("ModelVariables");

    // ModelStructure: indices are 1-based positions in ModelVariables.
    let index_of = |name: &str| vars.iter().position(|v| v.name == name).map(|i| i + 1);
    let deps_attr = |v: &Variable, inputs_only: bool| -> Option<String> {
        v.dependencies.as_ref().map(|ds| {
            let mut idx: Vec<usize> = ds
                .iter()
                .filter(|d| {
                    let dv = &vars[index_of(d).expect("checked") - 1];
                    !inputs_only || dv.causality == Causality::Input
                })
                .map(|d| index_of(d).expect("checked"))
                .collect();
            idx.sort_unstable();
            idx.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" ")
        })
    };
    x.open("ModelStructure", &[]);
    let outputs: Vec<(usize, &Variable)> =
        vars.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output).collect();
    if !outputs.is_empty() {
        x.open("Outputs", &[]);
        for (i, v) in &outputs {
            let mut a = vec![("index", (i + 1).to_string())];
            if let Some(d) = deps_attr(v, true) {
                a.push(("dependencies", d));
            }
            x.empty("Unknown", &a);
        }
        x.close("Outputs");
    }
    let initial: Vec<(usize, &Variable)> = vars.iter().enumerate().filter(|(_, v)| v.is_initial_unknown()).collect();
    if !initial.is_empty() {
        x.open("InitialUnknowns", &[]);
        for (i, v) in &initial {
            let mut a = vec![("index", (i + 1).to_string())];
            if let Some(d) = deps_attr(v, false) {
                a.push(("dependencies", d));
            }
            x.empty("Unknown", &a);
        }
        x.close("InitialUnknowns");
    }
    x.close("ModelStructure");
    x.close("fmiModelDescription");
    let mut s = String::from_utf8(x.w.into_inner()).expect("quick-xml writes UTF-8");
    s.push('\n');
    Ok(s)
}
