//! FMI 3.0 `modelDescription.xml` writer, from the same declarations as the FMI 2.0 one
//! ([`crate::generate`]): one declaration of every variable, two standards.
//!
//! Choices (FMI 3.0 §2.4): Real → `Float64`, Integer → `Int32`, Boolean → `Boolean`, String →
//! `String` (start as a `<Start>` child); the value references are those of FMI 2.0 (they are
//! unique across types already, as FMI 3.0 requires), plus the independent variable `time` that
//! FMI 3.0 requires, at [`TIME_VALUE_REFERENCE`]; `ModelStructure` lists outputs and initial
//! unknowns by value reference. The `_x/_y/_z` triples stay scalars: the FMI 2.0 twin, the SSD
//! connections and importers without array support (Simulink's FMU block, fmpy's SSP reader)
//! keep one name per value. Declared types become `Float64Type` with quantity, unit and display
//! unit. `instantiationToken` is derived from the description as the FMI 2.0 GUID is.

use crate::xmlw::{self, bool_str, fmt_f64, Xml};
use crate::{check_declarations, units, Causality, DeclarationError, ModelInfo, Start, VarType, Variable};
use quick_xml::events::{BytesDecl, Event};

/// Value reference of the independent variable `time` (above every declared one; the FMI 2.0
/// interface has no such variable).
pub const TIME_VALUE_REFERENCE: u32 = 1_000_000;

/// The FMI 3.0 element name of a variable type.
pub fn element_name(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

/// The instantiation token: a UUID-formatted SHA-256 digest of the description written with an
/// empty token.
pub fn instantiation_token_of(info: &ModelInfo, vars: &[Variable]) -> Result<String, DeclarationError> {
    Ok(xmlw::digest_uuid(&write(info, vars, "")?))
}

/// Generates the FMI 3.0 `modelDescription.xml` with its derived instantiation token.
pub fn generate3(info: &ModelInfo, vars: &[Variable]) -> Result<String, DeclarationError> {
    let token = instantiation_token_of(info, vars)?;
    write(info, vars, &token)
}

fn write(info: &ModelInfo, vars: &[Variable], token: &str) -> Result<String, DeclarationError> {
    check_declarations(vars)?;
    if let Some(v) = vars.iter().find(|v| v.value_reference == TIME_VALUE_REFERENCE) {
        return Err(DeclarationError::Invalid {
            name: v.name.clone(),
            why: format!("value reference {TIME_VALUE_REFERENCE} is the FMI 3.0 time variable's"),
        });
    }
    let mut seen = std::collections::HashMap::new();
    for v in vars {
        if let Some(other) = seen.insert(v.value_reference, &v.name) {
            return Err(DeclarationError::DuplicateValueReference {
                vr: v.value_reference,
                a: other.clone(),
                b: v.name.clone(),
            });
        }
    }
    let mut x = Xml::new();
    x.w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None))).expect("writing to a Vec cannot fail");
    x.open(
        "fmiModelDescription",
        &[
            ("fmiVersion", "3.0".into()),
            ("modelName", info.model_identifier.clone()),
            ("instantiationToken", token.to_string()),
            ("description", info.description.clone()),
            ("author", info.author.clone()),
            ("version", info.version.clone()),
            ("generationTool", info.generation_tool.clone()),
            ("variableNamingConvention", "flat".into()),
        ],
    );
    let c = &info.capabilities;
    x.empty(
        "CoSimulation",
        &[
            ("modelIdentifier", info.model_identifier.clone()),
            ("needsExecutionTool", "false".into()),
            ("canBeInstantiatedOnlyOncePerProcess", bool_str(c.can_be_instantiated_only_once_per_process).into()),
            ("canGetAndSetFMUState", bool_str(c.can_get_and_set_fmu_state).into()),
            ("canSerializeFMUState", bool_str(c.can_serialize_fmu_state).into()),
            ("providesDirectionalDerivatives", bool_str(c.provides_directional_derivative).into()),
            ("providesAdjointDerivatives", "false".into()),
            ("providesPerElementDependencies", "false".into()),
            ("maxOutputDerivativeOrder", c.max_output_derivative_order.to_string()),
            ("providesIntermediateUpdate", "false".into()),
            ("mightReturnEarlyFromDoStep", "false".into()),
            ("canReturnEarlyAfterIntermediateUpdate", "false".into()),
            ("canHandleVariableCommunicationStepSize", bool_str(c.can_handle_variable_communication_step_size).into()),
            ("hasEventMode", "false".into()),
            ("providesEvaluateDiscreteStates", "false".into()),
        ],
    );

    let used_types = xmlw::unit_definitions(&mut x, vars, &["s"]);
    if !used_types.is_empty() {
        x.open("TypeDefinitions", &[]);
        for t in units::SIMPLE_TYPES.iter().filter(|t| used_types.contains(t.name)) {
            let mut a =
                vec![("name", t.name.to_string()), ("quantity", t.quantity.to_string()), ("unit", t.unit.to_string())];
            if let Some(d) = t.display_unit {
                a.push(("displayUnit", d.to_string()));
            }
            x.empty("Float64Type", &a);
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
    x.empty(
        "Float64",
        &[
            ("name", "time".into()),
            ("valueReference", TIME_VALUE_REFERENCE.to_string()),
            ("description", "Simulation time".into()),
            ("causality", "independent".into()),
            ("variability", "continuous".into()),
            ("unit", "s".into()),
        ],
    );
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
        if let Some(t) = &v.declared_type {
            a.push(("declaredType", t.clone()));
        }
        if let Some(u) = &v.unit {
            a.push(("unit", u.clone()));
        }
        let int = v.var_type == VarType::Integer;
        let bound = |b: f64| if int { format!("{}", b as i64) } else { fmt_f64(b) };
        if let Some(m) = v.min {
            a.push(("min", bound(m)));
        }
        if let Some(m) = v.max {
            a.push(("max", bound(m)));
        }
        let tag = element_name(v.var_type);
        match &v.start {
            Some(Start::Real(s)) => a.push(("start", fmt_f64(*s))),
            Some(Start::Integer(s)) => a.push(("start", s.to_string())),
            Some(Start::Boolean(s)) => a.push(("start", bool_str(*s).into())),
            Some(Start::String(_)) | None => {}
        }
        if let Some(Start::String(s)) = &v.start {
            x.open(tag, &a);
            x.empty("Start", &[("value", s.clone())]);
            x.close(tag);
        } else {
            x.empty(tag, &a);
        }
    }
    x.close("ModelVariables");

    let vr_of = |name: &str| vars.iter().find(|v| v.name == name).map(|v| v.value_reference).expect("checked");
    let deps_attr = |v: &Variable, inputs_only: bool| -> Option<String> {
        v.dependencies.as_ref().map(|ds| {
            let mut vrs: Vec<u32> = ds
                .iter()
                .filter(|d| !inputs_only || vars.iter().any(|x| &x.name == *d && x.causality == Causality::Input))
                .map(|d| vr_of(d))
                .collect();
            vrs.sort_unstable();
            vrs.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" ")
        })
    };
    x.open("ModelStructure", &[]);
    for v in vars.iter().filter(|v| v.causality == Causality::Output) {
        let mut a = vec![("valueReference", v.value_reference.to_string())];
        if let Some(d) = deps_attr(v, true) {
            a.push(("dependencies", d));
        }
        x.empty("Output", &a);
    }
    for v in vars.iter().filter(|v| v.is_initial_unknown()) {
        let mut a = vec![("valueReference", v.value_reference.to_string())];
        if let Some(d) = deps_attr(v, false) {
            a.push(("dependencies", d));
        }
        x.empty("InitialUnknown", &a);
    }
    x.close("ModelStructure");
    x.close("fmiModelDescription");
    let mut s = String::from_utf8(x.w.into_inner()).expect("quick-xml writes UTF-8");
    s.push('\n');
    Ok(s)
}
