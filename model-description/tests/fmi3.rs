//! The FMI 3.0 writer, from the same declarations as the FMI 2.0 one. (fmi-schema 0.8's FMI 3.0
//! reader cannot check it: it spells `BaseUnit`'s ampere and kelvin exponents `a`/`k` where the
//! standard's fmi3Unit.xsd has `A`/`K`, and refuses `unit` on `Float64`; the standard's XSD checks
//! the FMUs' descriptions, see `tests/python`.)

use model_description::*;

fn var(name: &str, vr: u32, c: Causality, ty: VarType, start: Option<Start>) -> Variable {
    Variable {
        name: name.into(),
        value_reference: vr,
        causality: c,
        variability: match (c, ty) {
            (Causality::Parameter, _) => Variability::Fixed,
            (_, VarType::Real) => Variability::Continuous,
            _ => Variability::Discrete,
        },
        initial: None,
        var_type: ty,
        start,
        unit: (ty == VarType::Real).then(|| "m/s".into()),
        declared_type: None,
        min: (ty != VarType::Boolean && ty != VarType::String).then_some(-48.0),
        max: (ty != VarType::Boolean && ty != VarType::String).then_some(48.0),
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
    let mut y = var("y", 2, Causality::Output, VarType::Real, None);
    y.dependencies = Some(vec!["u".into(), "k".into()]);
    y.declared_type = Some("Pressure".into());
    y.unit = None;
    let mut n = var("n", 3, Causality::Output, VarType::Integer, None);
    n.dependencies = Some(vec![]);
    vec![
        var("k", 0, Causality::Parameter, VarType::Real, Some(Start::Real(0.1))),
        var("u", 1, Causality::Input, VarType::Real, Some(Start::Real(0.0))),
        y,
        n,
        var("on", 4, Causality::Input, VarType::Boolean, Some(Start::Boolean(true))),
        var("mode", 5, Causality::Parameter, VarType::Integer, Some(Start::Integer(2))),
    ]
}

/// Elements and attributes of the description, as (tag, attributes) in document order.
fn elements(xml: &str) -> Vec<(String, Vec<(String, String)>)> {
    use quick_xml::events::Event;
    let mut r = quick_xml::Reader::from_str(xml);
    let mut out = Vec::new();
    loop {
        match r.read_event().expect("well-formed XML") {
            Event::Start(e) | Event::Empty(e) => {
                let attrs = e
                    .attributes()
                    .map(|a| {
                        let a = a.expect("attribute");
                        (
                            String::from_utf8_lossy(a.key.as_ref()).into_owned(),
                            a.unescape_value().expect("value").into_owned(),
                        )
                    })
                    .collect();
                out.push((String::from_utf8_lossy(e.name().as_ref()).into_owned(), attrs));
            }
            Event::Eof => break,
            _ => {}
        }
    }
    out
}

fn attr<'a>(e: &'a (String, Vec<(String, String)>), k: &str) -> Option<&'a str> {
    e.1.iter().find(|(n, _)| n == k).map(|(_, v)| v.as_str())
}

#[test]
fn the_fmi3_description_carries_the_fmi2_declarations() {
    let xml = generate3(&info(), &vars()).unwrap();
    let el = elements(&xml);
    let root = &el[0];
    assert_eq!(root.0, "fmiModelDescription");
    assert_eq!(attr(root, "fmiVersion"), Some("3.0"));
    assert_eq!(attr(root, "instantiationToken"), Some(instantiation_token_of(&info(), &vars()).unwrap().as_str()));
    assert_eq!(attr(root, "guid"), None);
    let cs = el.iter().find(|e| e.0 == "CoSimulation").expect("CoSimulation");
    assert_eq!(attr(cs, "canGetAndSetFMUState"), Some("true"));
    assert_eq!(attr(cs, "canHandleVariableCommunicationStepSize"), Some("true"));
    // time + the six declared variables, in order, with their FMI 2.0 value references
    let kinds = ["Float64", "Int32", "Boolean", "String"];
    let v: Vec<_> = el.iter().filter(|e| kinds.contains(&e.0.as_str())).collect();
    let summary: Vec<_> =
        v.iter().map(|e| (e.0.as_str(), attr(e, "name").unwrap(), attr(e, "valueReference").unwrap())).collect();
    let t = TIME_VALUE_REFERENCE.to_string();
    assert_eq!(
        summary,
        vec![
            ("Float64", "time", t.as_str()),
            ("Float64", "k", "0"),
            ("Float64", "u", "1"),
            ("Float64", "y", "2"),
            ("Int32", "n", "3"),
            ("Boolean", "on", "4"),
            ("Int32", "mode", "5")
        ]
    );
    assert_eq!(attr(v[0], "causality"), Some("independent"));
    assert_eq!((attr(v[1], "min"), attr(v[1], "start")), (Some("-48.0"), Some("0.1")));
    assert_eq!((attr(v[6], "min"), attr(v[6], "start")), (Some("-48"), Some("2")));
    assert_eq!(attr(v[5], "start"), Some("true"));
    // the declared type as a Float64Type with quantity, unit and display unit
    let ty = el.iter().find(|e| e.0 == "Float64Type").expect("Float64Type");
    assert_eq!(
        (attr(ty, "name"), attr(ty, "unit"), attr(ty, "displayUnit")),
        (Some("Pressure"), Some("Pa"), Some("hPa"))
    );
    // outputs by value reference: y depends on the input u only (the parameter k is an initial
    // dependency), n on nothing
    let deps = |tag: &str| -> Vec<(String, Option<String>)> {
        el.iter()
            .filter(|e| e.0 == tag)
            .map(|e| (attr(e, "valueReference").unwrap().to_string(), attr(e, "dependencies").map(str::to_string)))
            .collect()
    };
    let s = |a: &str, b: Option<&str>| (a.to_string(), b.map(str::to_string));
    assert_eq!(deps("Output"), vec![s("2", Some("1")), s("3", Some(""))]);
    assert_eq!(deps("InitialUnknown"), vec![s("2", Some("0 1")), s("3", Some(""))]);
    assert_eq!(el.iter().filter(|e| e.0 == "Category").count(), 4);
}

/// The token follows the interface: any change of a declaration changes it; the FMI 2.0 GUID and
/// the FMI 3.0 token differ (two descriptions).
#[test]
fn the_instantiation_token_follows_the_interface() {
    let t0 = instantiation_token_of(&info(), &vars()).unwrap();
    let mut changed = vars();
    changed[1].max = Some(47.0);
    assert_ne!(t0, instantiation_token_of(&info(), &changed).unwrap());
    assert_ne!(t0, guid_of(&info(), &vars()).unwrap());
    assert_eq!(t0.len(), 38);
}

/// FMI 3.0 wants value references unique over every type (FMI 2.0 only per type) and reserves
/// the time variable's: both are refused naming the variables.
#[test]
fn value_references_shared_across_types_or_with_time_are_refused() {
    let mut v = vars();
    v[4].value_reference = 1; // a Boolean sharing the Real input's reference: fine for FMI 2.0
    assert!(generate(&info(), &v).is_ok());
    let e = generate3(&info(), &v).unwrap_err().to_string();
    assert!(e.contains("value reference 1") && e.contains("`u`") && e.contains("`on`"), "{e}");
    let mut v = vars();
    v[5].value_reference = TIME_VALUE_REFERENCE;
    let e = generate3(&info(), &v).unwrap_err().to_string();
    assert!(e.contains("mode") && e.contains("time"), "{e}");
}
