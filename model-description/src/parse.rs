//! Reader for any FMI 2.0 `modelDescription.xml` (what the master needs to drive an FMU).
//!
//! Implemented on `quick-xml` rather than `fmi-schema` 0.8: the latter drops `unit`, `min`,
//! `max` of `<Real>`/`<Integer>` and the start of `<String>`, and its strict mode rejects vendor
//! attributes that other exporters write. `fmi-schema` is still used in the tests as an
//! independent reader of what we generate.

use crate::{Causality, Initial, VarType, Variability};
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

#[derive(Debug, thiserror::Error)]
pub enum ParseError {
    #[error("XML error at byte {pos}: {msg}")]
    Xml { pos: u64, msg: String },
    #[error("not an FMI 2.0 description: {0}")]
    NotFmi2(String),
    #[error("missing required attribute `{attr}` on <{elem}>")]
    Missing { elem: String, attr: String },
    #[error("bad value `{value}` for attribute `{attr}` on <{elem}>")]
    BadValue { elem: String, attr: String, value: String },
}

/// A variable as read from a description.
#[derive(Clone, Debug, PartialEq)]
pub struct ParsedVariable {
    pub name: String,
    pub value_reference: u32,
    pub description: Option<String>,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub var_type: VarType,
    /// The start value as written (typed by `var_type`).
    pub start: Option<String>,
    pub unit: Option<String>,
    pub declared_type: Option<String>,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

/// The parts of a description a co-simulation master uses.
#[derive(Clone, Debug, PartialEq)]
pub struct ParsedDescription {
    pub fmi_version: String,
    pub model_name: String,
    pub guid: String,
    pub description: Option<String>,
    pub generation_tool: Option<String>,
    /// `modelIdentifier` of `<CoSimulation>`; `None` if the FMU is model-exchange only.
    pub cs_model_identifier: Option<String>,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub can_handle_variable_communication_step_size: bool,
    pub default_start_time: Option<f64>,
    pub default_stop_time: Option<f64>,
    pub default_step_size: Option<f64>,
    pub default_tolerance: Option<f64>,
    pub log_categories: Vec<String>,
    pub variables: Vec<ParsedVariable>,
    /// `(output index, dependencies)`: 1-based indices into `variables`.
    pub outputs: Vec<(usize, Option<Vec<usize>>)>,
    pub initial_unknowns: Vec<(usize, Option<Vec<usize>>)>,
}

impl ParsedDescription {
    pub fn variable(&self, name: &str) -> Option<&ParsedVariable> {
        self.variables.iter().find(|v| v.name == name)
    }
}

fn attrs(e: &BytesStart) -> Result<Vec<(String, String)>, ParseError> {
    let mut out = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|err| ParseError::Xml { pos: 0, msg: err.to_string() })?;
        let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let val = a.unescape_value().map_err(|err| ParseError::Xml { pos: 0, msg: err.to_string() })?.into_owned();
        out.push((key, val));
    }
    Ok(out)
}

fn get<'a>(a: &'a [(String, String)], k: &str) -> Option<&'a str> {
    a.iter().find(|(key, _)| key == k).map(|(_, v)| v.as_str())
}

fn req(a: &[(String, String)], elem: &str, k: &str) -> Result<String, ParseError> {
    get(a, k).map(str::to_string).ok_or_else(|| ParseError::Missing { elem: elem.into(), attr: k.into() })
}

fn num<T: std::str::FromStr>(a: &[(String, String)], elem: &str, k: &str) -> Result<Option<T>, ParseError> {
    match get(a, k) {
        None => Ok(None),
        Some(s) => s.trim().parse::<T>().map(Some).map_err(|_| ParseError::BadValue {
            elem: elem.into(),
            attr: k.into(),
            value: s.into(),
        }),
    }
}

fn flag(a: &[(String, String)], k: &str) -> bool {
    matches!(get(a, k), Some("true") | Some("1"))
}

fn parse_causality(s: Option<&str>) -> Result<Causality, ParseError> {
    Ok(match s.unwrap_or("local") {
        "parameter" => Causality::Parameter,
        "calculatedParameter" => Causality::CalculatedParameter,
        "input" => Causality::Input,
        "output" => Causality::Output,
        "local" => Causality::Local,
        "independent" => Causality::Independent,
        other => return Err(bad("ScalarVariable", "causality", other)),
    })
}

fn parse_variability(s: Option<&str>) -> Result<Variability, ParseError> {
    Ok(match s.unwrap_or("continuous") {
        "constant" => Variability::Constant,
        "fixed" => Variability::Fixed,
        "tunable" => Variability::Tunable,
        "discrete" => Variability::Discrete,
        "continuous" => Variability::Continuous,
        other => return Err(bad("ScalarVariable", "variability", other)),
    })
}

fn parse_initial(s: Option<&str>) -> Result<Option<Initial>, ParseError> {
    Ok(match s {
        None => None,
        Some("exact") => Some(Initial::Exact),
        Some("approx") => Some(Initial::Approx),
        Some("calculated") => Some(Initial::Calculated),
        Some(other) => return Err(bad("ScalarVariable", "initial", other)),
    })
}

fn bad(elem: &str, attr: &str, value: &str) -> ParseError {
    ParseError::BadValue { elem: elem.into(), attr: attr.into(), value: value.into() }
}

fn parse_deps(a: &[(String, String)]) -> Result<Option<Vec<usize>>, ParseError> {
    match get(a, "dependencies") {
        None => Ok(None),
        Some(s) => s
            .split_whitespace()
            .map(|t| t.parse::<usize>().map_err(|_| bad("Unknown", "dependencies", s)))
            .collect::<Result<Vec<_>, _>>()
            .map(Some),
    }
}

/// Parses an FMI 2.0 model description.
pub fn parse(xml: &str) -> Result<ParsedDescription, ParseError> {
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
    let mut stack: Vec<String> = Vec::new();
    let mut current: Option<ParsedVariable> = None;
    let mut seen_root = false;
    loop {
        let ev =
            reader.read_event().map_err(|e| ParseError::Xml { pos: reader.buffer_position(), msg: e.to_string() })?;
        let (e, is_empty) = match &ev {
            Event::Start(e) => (e.clone(), false),
            Event::Empty(e) => (e.clone(), true),
            Event::End(_) => {
                let tag = stack.pop().unwrap_or_default();
                if tag == "ScalarVariable" {
                    if let Some(v) = current.take() {
                        d.variables.push(v);
                    }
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
                if !d.fmi_version.starts_with("2.") {
                    return Err(ParseError::NotFmi2(format!("fmiVersion=\"{}\"", d.fmi_version)));
                }
                d.model_name = req(&a, &name, "modelName")?;
                d.guid = req(&a, &name, "guid")?;
                d.description = get(&a, "description").map(str::to_string);
                d.generation_tool = get(&a, "generationTool").map(str::to_string);
            }
            ("fmiModelDescription", "CoSimulation") => {
                d.cs_model_identifier = Some(req(&a, &name, "modelIdentifier")?);
                d.can_get_and_set_fmu_state = flag(&a, "canGetAndSetFMUstate");
                d.can_serialize_fmu_state = flag(&a, "canSerializeFMUstate");
                d.can_handle_variable_communication_step_size = flag(&a, "canHandleVariableCommunicationStepSize");
            }
            ("fmiModelDescription", "DefaultExperiment") => {
                d.default_start_time = num(&a, &name, "startTime")?;
                d.default_stop_time = num(&a, &name, "stopTime")?;
                d.default_step_size = num(&a, &name, "stepSize")?;
                d.default_tolerance = num(&a, &name, "tolerance")?;
            }
            ("LogCategories", "Category") => d.log_categories.push(req(&a, &name, "name")?),
            ("ModelVariables", "ScalarVariable") => {
                current = Some(ParsedVariable {
                    name: req(&a, &name, "name")?,
                    value_reference: num(&a, &name, "valueReference")?
                        .ok_or_else(|| ParseError::Missing { elem: name.clone(), attr: "valueReference".into() })?,
                    description: get(&a, "description").map(str::to_string),
                    causality: parse_causality(get(&a, "causality"))?,
                    variability: parse_variability(get(&a, "variability"))?,
                    initial: parse_initial(get(&a, "initial"))?,
                    var_type: VarType::Real,
                    start: None,
                    unit: None,
                    declared_type: None,
                    min: None,
                    max: None,
                });
            }
            ("ScalarVariable", t @ ("Real" | "Integer" | "Boolean" | "String" | "Enumeration")) => {
                if let Some(v) = current.as_mut() {
                    v.var_type = match t {
                        "Real" => VarType::Real,
                        "Integer" | "Enumeration" => VarType::Integer,
                        "Boolean" => VarType::Boolean,
                        _ => VarType::String,
                    };
                    v.start = get(&a, "start").map(str::to_string);
                    v.unit = get(&a, "unit").map(str::to_string);
                    v.declared_type = get(&a, "declaredType").map(str::to_string);
                    v.min = num(&a, t, "min")?;
                    v.max = num(&a, t, "max")?;
                }
            }
            ("Outputs", "Unknown") => d.outputs.push((num(&a, &name, "index")?.unwrap_or(0), parse_deps(&a)?)),
            ("InitialUnknowns", "Unknown") => {
                d.initial_unknowns.push((num(&a, &name, "index")?.unwrap_or(0), parse_deps(&a)?))
            }
            _ => {}
        }
        if !is_empty {
            stack.push(name);
        } else if name == "ScalarVariable" {
            if let Some(v) = current.take() {
                d.variables.push(v);
            }
        }
    }
    if !seen_root {
        return Err(ParseError::NotFmi2("no <fmiModelDescription> element".into()));
    }
    Ok(d)
}
