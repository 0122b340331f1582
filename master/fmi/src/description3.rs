//! Reader for an FMI 3.0 `modelDescription.xml`: what the master needs to drive a co-simulation
//! FMU, in the shape of the FMI 2.0 reader's [`ParsedDescription`] (so the rest of the master
//! sees one kind of description) plus the FMI 3 type of every variable (which `fmi3Get…`
//! function reads it).
//!
//! Mapping onto the master's four types: `Float64`/`Float32` are Real; the integer types and
//! `Enumeration` are Integer (read through their own function and converted, out-of-range
//! values an error naming the variable); `Boolean`, `String` as such. Variables the master
//! cannot exchange are left out of its interface and listed in [`Description3::not_exchanged`]:
//! arrays (a `<Dimension>` child), `Binary` and `Clock`. An `<Alias>` is one more variable with the
//! same value reference (as FMI 2.0 writes aliases).

use model_description::{Causality, Initial, ParsedDescription, ParsedVariable, VarType, Variability};
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use std::collections::HashMap;

/// The FMI 3.0 type of a variable: which `fmi3Get…`/`fmi3Set…` function it goes through.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fmi3Type {
    Float64,
    Float32,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    /// Read and written as `Int64` (FMI 3.0 §2.4.7.6).
    Enumeration,
    Boolean,
    String,
}

impl Fmi3Type {
    fn from_element(name: &str) -> Option<Fmi3Type> {
        use Fmi3Type::*;
        Some(match name {
            "Float64" => Float64,
            "Float32" => Float32,
            "Int8" => Int8,
            "UInt8" => UInt8,
            "Int16" => Int16,
            "UInt16" => UInt16,
            "Int32" => Int32,
            "UInt32" => UInt32,
            "Int64" => Int64,
            "UInt64" => UInt64,
            "Enumeration" => Enumeration,
            "Boolean" => Boolean,
            "String" => String,
            _ => return None,
        })
    }

    /// The master's type for it.
    pub fn var_type(self) -> VarType {
        use Fmi3Type::*;
        match self {
            Float64 | Float32 => VarType::Real,
            Boolean => VarType::Boolean,
            String => VarType::String,
            _ => VarType::Integer,
        }
    }
}

/// An FMI 3.0 description as the master uses it.
#[derive(Clone, Debug)]
pub struct Description3 {
    /// `fmi_version` is the file's (`3.0`), `guid` its `instantiationToken`; `outputs` and
    /// `initial_unknowns` hold 1-based indices into `variables`, as the FMI 2.0 reader's do.
    pub parsed: ParsedDescription,
    /// The FMI 3 type of each of `parsed.variables`, in the same order.
    pub types: Vec<Fmi3Type>,
    /// Variables left out of the interface, with why (e.g. `"pos: array"`).
    pub not_exchanged: Vec<String>,
    pub can_serialize_fmu_state: bool,
}

impl Description3 {
    /// The FMI 3 type of the variable with value reference `vr`.
    pub fn type_of(&self, vr: u32) -> Option<Fmi3Type> {
        self.parsed.variables.iter().position(|v| v.value_reference == vr).map(|i| self.types[i])
    }
}

/// The `fmiVersion` attribute of a description's root element, without reading the rest.
pub fn fmi_version(xml: &str) -> Result<String, String> {
    let mut reader = Reader::from_str(xml);
    loop {
        match reader.read_event() {
            Ok(Event::Start(e)) | Ok(Event::Empty(e)) => {
                if e.name().as_ref() != b"fmiModelDescription" {
                    return Err(format!(
                        "the root element is <{}>, not <fmiModelDescription>",
                        String::from_utf8_lossy(e.name().as_ref())
                    ));
                }
                let a = attrs(&e)?;
                return get(&a, "fmiVersion")
                    .map(str::to_string)
                    .ok_or_else(|| "<fmiModelDescription> has no fmiVersion attribute".to_string());
            }
            Ok(Event::Eof) => return Err("no <fmiModelDescription> element".into()),
            Err(e) => return Err(format!("XML error at byte {}: {e}", reader.buffer_position())),
            _ => {}
        }
    }
}

fn attrs(e: &BytesStart) -> Result<Vec<(String, String)>, String> {
    let mut out = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|err| err.to_string())?;
        let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let val = a.unescape_value().map_err(|err| err.to_string())?.into_owned();
        out.push((key, val));
    }
    Ok(out)
}

fn get<'a>(a: &'a [(String, String)], k: &str) -> Option<&'a str> {
    a.iter().find(|(key, _)| key == k).map(|(_, v)| v.as_str())
}

fn req(a: &[(String, String)], elem: &str, k: &str) -> Result<String, String> {
    get(a, k).map(str::to_string).ok_or_else(|| format!("missing required attribute `{k}` on <{elem}>"))
}

fn num<T: std::str::FromStr>(a: &[(String, String)], elem: &str, k: &str) -> Result<Option<T>, String> {
    match get(a, k) {
        None => Ok(None),
        Some(s) => {
            s.trim().parse::<T>().map(Some).map_err(|_| format!("bad value `{s}` for attribute `{k}` on <{elem}>"))
        }
    }
}

fn flag(a: &[(String, String)], k: &str) -> bool {
    matches!(get(a, k), Some("true") | Some("1"))
}

fn causality(s: Option<&str>, var: &str) -> Result<Causality, String> {
    Ok(match s.unwrap_or("local") {
        // A structural parameter is set before initialization like any parameter.
        "parameter" | "structuralParameter" => Causality::Parameter,
        "calculatedParameter" => Causality::CalculatedParameter,
        "input" => Causality::Input,
        "output" => Causality::Output,
        "local" => Causality::Local,
        "independent" => Causality::Independent,
        other => return Err(format!("variable {var}: bad causality `{other}`")),
    })
}

fn variability(s: Option<&str>, var: &str) -> Result<Variability, String> {
    Ok(match s.unwrap_or("continuous") {
        "constant" => Variability::Constant,
        "fixed" => Variability::Fixed,
        "tunable" => Variability::Tunable,
        "discrete" => Variability::Discrete,
        "continuous" => Variability::Continuous,
        other => return Err(format!("variable {var}: bad variability `{other}`")),
    })
}

fn initial(s: Option<&str>, var: &str) -> Result<Option<Initial>, String> {
    Ok(match s {
        None => None,
        Some("exact") => Some(Initial::Exact),
        Some("approx") => Some(Initial::Approx),
        Some("calculated") => Some(Initial::Calculated),
        Some(other) => return Err(format!("variable {var}: bad initial `{other}`")),
    })
}

/// A variable while its element is open (its `<Dimension>`/`<Start>`/`<Alias>` children still
/// to come).
struct Open {
    var: ParsedVariable,
    ty: Option<Fmi3Type>,
    element: String,
    array: bool,
    /// `<Alias>` names and descriptions: the same value under another name.
    aliases: Vec<(String, Option<String>)>,
}

/// A `<ModelStructure>` entry: value reference and its dependencies' value references.
type Unknown = (u32, Option<Vec<u32>>);

fn unknown(a: &[(String, String)], elem: &str) -> Result<Unknown, String> {
    let vr = num::<u32>(a, elem, "valueReference")?.ok_or_else(|| format!("<{elem}> has no valueReference"))?;
    let deps = match get(a, "dependencies") {
        None => None,
        Some(s) => Some(
            s.split_whitespace()
                .map(|t| {
                    t.parse::<u32>().map_err(|_| format!("<{elem} valueReference=\"{vr}\">: bad dependencies `{s}`"))
                })
                .collect::<Result<Vec<_>, _>>()?,
        ),
    };
    Ok((vr, deps))
}

/// Parses an FMI 3.0 model description; errors name the element, attribute or variable.
pub fn parse3(xml: &str) -> Result<Description3, String> {
    let mut reader = Reader::from_str(xml);
    reader.config_mut().trim_text(true);
    let mut d = ParsedDescription {
        fmi_version: String::new(),
        model_name: String::new(),
        guid: String::new(),
        description: None,
        generation_tool: None,
        cs_model_identifier: None,
        can_get_and_set_fmu_state: false,
        can_serialize_fmu_state: false,
        can_handle_variable_communication_step_size: false,
        default_start_time: None,
        default_stop_time: None,
        default_step_size: None,
        default_tolerance: None,
        log_categories: Vec::new(),
        variables: Vec::new(),
        outputs: Vec::new(),
        initial_unknowns: Vec::new(),
    };
    let mut types = Vec::new();
    let mut not_exchanged = Vec::new();
    let mut type_units: HashMap<String, String> = HashMap::new();
    let mut outputs: Vec<Unknown> = Vec::new();
    let mut initial_unknowns: Vec<Unknown> = Vec::new();
    let mut stack: Vec<String> = Vec::new();
    let mut open: Option<Open> = None;
    let mut seen_root = false;
    let close = |open: Option<Open>,
                 d: &mut ParsedDescription,
                 types: &mut Vec<Fmi3Type>,
                 not_exchanged: &mut Vec<String>,
                 type_units: &HashMap<String, String>| {
        let Some(mut o) = open else { return };
        match o.ty {
            Some(_) if o.array => not_exchanged.push(format!("{}: array", o.var.name)),
            Some(t) => {
                if o.var.unit.is_none() {
                    o.var.unit = o.var.declared_type.as_ref().and_then(|n| type_units.get(n)).cloned();
                }
                // An alias is another name of the same value (as FMI 2.0's variables sharing a
                // value reference).
                let aliases: Vec<ParsedVariable> = o
                    .aliases
                    .iter()
                    .map(|(name, description)| ParsedVariable {
                        name: name.clone(),
                        description: description.clone(),
                        ..o.var.clone()
                    })
                    .collect();
                d.variables.push(o.var);
                types.push(t);
                for a in aliases {
                    d.variables.push(a);
                    types.push(t);
                }
            }
            None => not_exchanged.push(format!("{}: {}", o.var.name, o.element)),
        }
    };
    loop {
        let ev = reader.read_event().map_err(|e| format!("XML error at byte {}: {e}", reader.buffer_position()))?;
        let (e, is_empty) = match &ev {
            Event::Start(e) => (e.clone(), false),
            Event::Empty(e) => (e.clone(), true),
            Event::End(_) => {
                stack.pop();
                if stack.last().map(String::as_str) == Some("ModelVariables") {
                    close(open.take(), &mut d, &mut types, &mut not_exchanged, &type_units);
                }
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
        let a = attrs(&e)?;
        let parent = stack.last().map(String::as_str).unwrap_or("");
        match (parent, name.as_str()) {
            ("", "fmiModelDescription") => {
                seen_root = true;
                d.fmi_version = req(&a, &name, "fmiVersion")?;
                if !d.fmi_version.starts_with("3.") {
                    return Err(format!("not an FMI 3.0 description: fmiVersion=\"{}\"", d.fmi_version));
                }
                d.model_name = req(&a, &name, "modelName")?;
                d.guid = req(&a, &name, "instantiationToken")?;
                d.description = get(&a, "description").map(str::to_string);
                d.generation_tool = get(&a, "generationTool").map(str::to_string);
            }
            ("fmiModelDescription", "CoSimulation") => {
                d.cs_model_identifier = Some(req(&a, &name, "modelIdentifier")?);
                d.can_get_and_set_fmu_state = flag(&a, "canGetAndSetFMUState");
                d.can_serialize_fmu_state = flag(&a, "canSerializeFMUState");
                d.can_handle_variable_communication_step_size = flag(&a, "canHandleVariableCommunicationStepSize");
            }
            ("fmiModelDescription", "DefaultExperiment") => {
                d.default_start_time = num(&a, &name, "startTime")?;
                d.default_stop_time = num(&a, &name, "stopTime")?;
                d.default_step_size = num(&a, &name, "stepSize")?;
                d.default_tolerance = num(&a, &name, "tolerance")?;
            }
            ("TypeDefinitions", "Float64Type" | "Float32Type") => {
                if let (Some(n), Some(u)) = (get(&a, "name"), get(&a, "unit")) {
                    type_units.insert(n.to_string(), u.to_string());
                }
            }
            ("LogCategories", "Category") => d.log_categories.push(req(&a, &name, "name")?),
            ("ModelVariables", element) => {
                let var_name = req(&a, element, "name")?;
                let vr = num::<u32>(&a, element, "valueReference")?
                    .ok_or_else(|| format!("variable {var_name}: no valueReference"))?;
                let ty = Fmi3Type::from_element(element);
                let numeric = ty.is_some_and(|t| !matches!(t, Fmi3Type::Boolean | Fmi3Type::String));
                let var = ParsedVariable {
                    value_reference: vr,
                    description: get(&a, "description").map(str::to_string),
                    causality: causality(get(&a, "causality"), &var_name)?,
                    variability: variability(get(&a, "variability"), &var_name)?,
                    initial: initial(get(&a, "initial"), &var_name)?,
                    var_type: ty.map(Fmi3Type::var_type).unwrap_or(VarType::Real),
                    start: get(&a, "start").map(str::to_string),
                    unit: get(&a, "unit").map(str::to_string),
                    declared_type: get(&a, "declaredType").map(str::to_string),
                    min: if numeric { num(&a, element, "min")? } else { None },
                    max: if numeric { num(&a, element, "max")? } else { None },
                    name: var_name,
                };
                open = Some(Open { var, ty, element: element.to_string(), array: false, aliases: Vec::new() });
                if is_empty {
                    close(open.take(), &mut d, &mut types, &mut not_exchanged, &type_units);
                }
            }
            (_, "Dimension") if stack.len() >= 2 && stack[stack.len() - 2] == "ModelVariables" => {
                if let Some(o) = open.as_mut() {
                    o.array = true;
                }
            }
            (_, "Alias") if stack.len() >= 2 && stack[stack.len() - 2] == "ModelVariables" => {
                if let Some(o) = open.as_mut() {
                    o.aliases.push((req(&a, &name, "name")?, get(&a, "description").map(str::to_string)));
                }
            }
            (_, "Start") if stack.len() >= 2 && stack[stack.len() - 2] == "ModelVariables" => {
                // String start values are `<Start value="…"/>` children.
                if let Some(o) = open.as_mut() {
                    o.var.start = get(&a, "value").map(str::to_string);
                }
            }
            ("ModelStructure", "Output") => outputs.push(unknown(&a, &name)?),
            ("ModelStructure", "InitialUnknown") => initial_unknowns.push(unknown(&a, &name)?),
            _ => {}
        }
        if !is_empty {
            stack.push(name);
        }
    }
    if !seen_root {
        return Err("no <fmiModelDescription> element".into());
    }
    // Value references -> 1-based indices, as the FMI 2.0 reader gives them. A dependency on a
    // variable the master does not exchange still counts as a dependency (index 0).
    let mut index: HashMap<u32, usize> = HashMap::new();
    for (i, v) in d.variables.iter().enumerate() {
        index.entry(v.value_reference).or_insert(i + 1);
    }
    let to_indices = |list: Vec<Unknown>| -> Vec<(usize, Option<Vec<usize>>)> {
        list.into_iter()
            .filter_map(|(vr, deps)| {
                let i = *index.get(&vr)?;
                Some((i, deps.map(|ds| ds.iter().map(|v| index.get(v).copied().unwrap_or(0)).collect())))
            })
            .collect()
    };
    d.outputs = to_indices(outputs);
    d.initial_unknowns = to_indices(initial_unknowns);
    let can_serialize_fmu_state = d.can_serialize_fmu_state;
    Ok(Description3 { parsed: d, types, not_exchanged, can_serialize_fmu_state })
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{tok}">
  <CoSimulation modelIdentifier="M" canGetAndSetFMUState="true" canHandleVariableCommunicationStepSize="true"/>
  <TypeDefinitions><Float64Type name="Angle" unit="rad"/></TypeDefinitions>
  <LogCategories><Category name="logEvents"/></LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.5"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="angle" valueReference="1" causality="input" declaredType="Angle" start="0.5"/>
    <Float64 name="pos" valueReference="2" causality="output"><Dimension start="3"/></Float64>
    <Int8 name="mode" valueReference="3" causality="parameter" variability="fixed" start="2" min="0" max="4"/>
    <Enumeration name="kind" valueReference="4" causality="output" declaredType="K"/>
    <Boolean name="on" valueReference="5" causality="output"/>
    <String name="label" valueReference="6" causality="parameter" variability="fixed"><Start value="a b"/></String>
    <Binary name="blob" valueReference="7" causality="output"/>
    <Float32 name="y" valueReference="8" causality="output" unit="m"><Alias name="y_ft" displayUnit="ft"/></Float32>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies="1"/>
    <Output valueReference="4"/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="7"/>
    <Output valueReference="8" dependencies="1 2"/>
  </ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn reads_scalars_with_their_fmi3_types_and_leaves_out_arrays_binaries() {
        let d = parse3(XML).unwrap();
        let p = &d.parsed;
        assert_eq!(p.fmi_version, "3.0");
        assert_eq!(p.guid, "{tok}");
        assert_eq!(p.cs_model_identifier.as_deref(), Some("M"));
        assert!(p.can_get_and_set_fmu_state && p.can_handle_variable_communication_step_size);
        assert_eq!(p.default_step_size, Some(0.5));
        let names: Vec<&str> = p.variables.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names, ["time", "angle", "mode", "kind", "on", "label", "y", "y_ft"]);
        use Fmi3Type::*;
        assert_eq!(d.types, [Float64, Float64, Int8, Enumeration, Boolean, String, Float32, Float32]);
        let alias = p.variable("y_ft").unwrap();
        assert_eq!((alias.value_reference, alias.causality, alias.unit.as_deref()), (8, Causality::Output, Some("m")));
        assert_eq!(d.not_exchanged, ["pos: array", "blob: Binary"]);
        assert_eq!(p.variable("angle").unwrap().unit.as_deref(), Some("rad"), "unit from the declared type");
        assert_eq!(p.variable("label").unwrap().start.as_deref(), Some("a b"));
        assert_eq!(p.variable("mode").unwrap().max, Some(4.0));
        assert_eq!(p.variable("mode").unwrap().var_type, VarType::Integer);
        assert_eq!(d.type_of(8), Some(Float32));
        // kind (index 4): no dependencies attribute; on (5): none; y (7): angle and the array (0)
        assert_eq!(p.outputs, vec![(4, None), (5, Some(vec![])), (7, Some(vec![2, 0]))]);
    }

    #[test]
    fn errors_name_what_is_wrong() {
        assert!(parse3(&XML.replace("fmiVersion=\"3.0\"", "fmiVersion=\"2.0\""))
            .unwrap_err()
            .contains("fmiVersion=\"2.0\""));
        let e = parse3(&XML.replace("causality=\"input\"", "causality=\"sideways\"")).unwrap_err();
        assert!(e.contains("angle") && e.contains("sideways"), "{e}");
        let e = parse3(&XML.replace("max=\"4\"", "max=\"four\"")).unwrap_err();
        assert!(e.contains("four") && e.contains("Int8"), "{e}");
        assert!(parse3(&XML.replace(" instantiationToken=\"{tok}\"", "")).unwrap_err().contains("instantiationToken"));
        assert!(parse3("<a/>").is_err());
        assert!(parse3("not xml <<").is_err());
    }

    #[test]
    fn the_version_is_read_from_the_root_alone() {
        assert_eq!(fmi_version(XML).unwrap(), "3.0");
        assert_eq!(fmi_version(r#"<fmiModelDescription fmiVersion="2.0"><x"#).unwrap(), "2.0");
        assert!(fmi_version("<other/>").unwrap_err().contains("<other>"));
        assert!(fmi_version("<fmiModelDescription/>").unwrap_err().contains("fmiVersion"));
    }
}
