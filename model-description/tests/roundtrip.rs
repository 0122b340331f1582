//! The generator's output read back by our parser and, independently, by `fmi-schema`.

use model_description::*;

fn real(name: &str, vr: u32, c: Causality, start: Option<f64>) -> Variable {
    Variable {
        name: name.into(),
        value_reference: vr,
        causality: c,
        variability: if c == Causality::Parameter { Variability::Fixed } else { Variability::Continuous },
        initial: None,
        var_type: VarType::Real,
        start: start.map(Start::Real),
        unit: Some("V".into()),
        declared_type: None,
        min: Some(-48.0),
        max: Some(48.0),
        description: format!("the {name}"),
        dependencies: None,
    }
}

fn info() -> ModelInfo {
    ModelInfo {
        model_identifier: "Demo".into(),
        description: "demo <&> model".into(),
        author: "a".into(),
        version: "1".into(),
        generation_tool: "t".into(),
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 2.5, step_size: 1e-3, tolerance: None },
        log_categories: standard_log_categories(),
        capabilities: Capabilities::default(),
    }
}

fn vars() -> Vec<Variable> {
    let mut y = real("y", 2, Causality::Output, None);
    y.dependencies = Some(vec!["u".into()]);
    y.declared_type = Some("Voltage".into());
    let mut z = real("z", 3, Causality::Output, None);
    z.dependencies = Some(vec![]);
    vec![real("k", 0, Causality::Parameter, Some(0.1)), real("u", 1, Causality::Input, Some(0.0)), y, z]
}

#[test]
fn parser_reads_back_what_the_generator_writes() {
    let xml = generate(&info(), &vars()).unwrap();
    let d = parse(&xml).unwrap();
    assert_eq!(d.model_name, "Demo");
    assert_eq!(d.description.as_deref(), Some("demo <&> model"));
    assert_eq!(d.guid, guid_of(&info(), &vars()).unwrap());
    assert_eq!(d.cs_model_identifier.as_deref(), Some("Demo"));
    assert!(d.can_get_and_set_fmu_state && d.can_serialize_fmu_state);
    assert_eq!(d.default_stop_time, Some(2.5));
    assert_eq!(d.default_step_size, Some(1e-3));
    assert_eq!(d.variables.len(), 4);
    let k = d.variable("k").unwrap();
    assert_eq!(
        (k.value_reference, k.causality, k.start.as_deref(), k.min, k.max),
        (0, Causality::Parameter, Some("0.1"), Some(-48.0), Some(48.0))
    );
    assert_eq!(d.variable("y").unwrap().declared_type.as_deref(), Some("Voltage"));
    // Outputs: y depends on u (index 2), z on nothing.
    assert_eq!(d.outputs, vec![(3, Some(vec![2])), (4, Some(vec![]))]);
    assert_eq!(d.initial_unknowns, vec![(3, Some(vec![2])), (4, Some(vec![]))]);
    assert_eq!(d.log_categories.len(), 4);
}

#[test]
fn fmi_schema_reads_the_generated_description() {
    use std::str::FromStr;
    let xml = generate(&info(), &vars()).unwrap();
    let md = fmi_schema::fmi2::Fmi2ModelDescription::from_str(&xml).expect("fmi-schema parses our XML");
    assert_eq!(md.model_name, "Demo");
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.model_variables.variables.len(), 4);
    assert_eq!(md.model_variables.variables[1].name, "u");
    assert_eq!(md.model_structure.outputs.unknowns.len(), 2);
    assert_eq!(md.model_structure.outputs.unknowns[0].dependencies, vec![2]);
    let units = md.unit_definitions.expect("unit definitions");
    assert_eq!(units.units[0].name, "V");
}

#[test]
fn guid_changes_with_the_interface() {
    let a = guid_of(&info(), &vars()).unwrap();
    let mut v = vars();
    v[0].max = Some(49.0);
    let b = guid_of(&info(), &v).unwrap();
    assert_ne!(a, b);
    assert_eq!(a, guid_of(&info(), &vars()).unwrap(), "deterministic");
    assert_eq!(a.len(), 38);
}

#[test]
fn declaration_errors_are_caught() {
    let mut v = vars();
    v[1].start = None; // input without start
    assert!(matches!(generate(&info(), &v), Err(DeclarationError::Invalid { .. })));
    let mut v = vars();
    v[0].unit = Some("furlong".into());
    assert!(matches!(generate(&info(), &v), Err(DeclarationError::UnknownUnit { .. })));
    let mut v = vars();
    v[3].name = "y".into();
    assert!(matches!(generate(&info(), &v), Err(DeclarationError::DuplicateName(_))));
    let mut v = vars();
    v[0].start = Some(Start::Real(100.0)); // outside [min, max]
    assert!(generate(&info(), &v).is_err());
}

#[test]
fn parser_accepts_foreign_descriptions_and_rejects_fmi1() {
    let foreign = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="X" guid="{1}" vendorAttr="yes">
  <CoSimulation modelIdentifier="X" canGetAndSetFMUstate="false"/>
  <ModelVariables>
    <ScalarVariable name="s" valueReference="7" causality="parameter" variability="fixed"><String start="hello"/></ScalarVariable>
    <ScalarVariable name="e" valueReference="8"><Enumeration declaredType="E" start="2"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>"#;
    let d = parse(foreign).unwrap();
    assert_eq!(d.variable("s").unwrap().start.as_deref(), Some("hello"));
    assert_eq!(d.variable("e").unwrap().var_type, VarType::Integer);
    assert!(!d.can_get_and_set_fmu_state);
    assert!(matches!(
        parse(r#"<fmiModelDescription fmiVersion="1.0" modelName="X" guid="g"/>"#),
        Err(ParseError::NotFmi2(_))
    ));
}
