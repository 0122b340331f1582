//! Reader for SSP 1.0 system structure descriptions (`.ssd`, alone or inside an `.ssp`), with
//! inline parameter sets and referenced `.ssv` files.

use quick_xml::events::Event;
use quick_xml::Reader;
use std::path::{Path, PathBuf};

pub use cosim_core::description::{Component, Connection, Connector, Parameter, SystemDescription};

#[derive(Debug, thiserror::Error)]
#[error("{file}: {msg}")]
pub struct SspError {
    pub file: String,
    pub msg: String,
}

fn attr(e: &quick_xml::events::BytesStart, key: &str) -> Option<String> {
    e.attributes()
        .flatten()
        .find(|a| a.key.as_ref() == key.as_bytes())
        .and_then(|a| a.unescape_value().ok().map(|v| v.into_owned()))
}

fn local(name: &[u8]) -> String {
    let s = String::from_utf8_lossy(name);
    s.rsplit(':').next().unwrap_or("").to_string()
}

/// Parses the parameters of an `.ssv` (or of an inline `ssv:ParameterSet`), prefixing names.
fn parse_parameter_set(xml: &str, prefix: &str, file: &str) -> Result<Vec<Parameter>, SspError> {
    let mut r = Reader::from_str(xml);
    let mut out = Vec::new();
    let mut current: Option<String> = None;
    loop {
        match r.read_event() {
            Ok(Event::Start(e)) | Ok(Event::Empty(e)) => {
                let n = local(e.name().as_ref());
                if n == "Parameter" {
                    current = attr(&e, "name");
                } else if matches!(n.as_str(), "Real" | "Integer" | "Boolean" | "String" | "Enumeration") {
                    if let (Some(p), Some(v)) = (current.clone(), attr(&e, "value")) {
                        out.push(Parameter { name: format!("{prefix}{p}"), value: v });
                    }
                }
            }
            Ok(Event::Eof) => break,
            Err(e) => return Err(SspError { file: file.into(), msg: e.to_string() }),
            _ => {}
        }
    }
    Ok(out)
}

/// Parses an SSD. `read_resource` loads referenced `.ssv` files by their `source` path.
pub fn parse_ssd(
    xml: &str,
    file: &str,
    read_resource: &dyn Fn(&str) -> Result<String, String>,
) -> Result<SystemDescription, SspError> {
    let err = |m: String| SspError { file: file.into(), msg: m };
    let mut r = Reader::from_str(xml);
    r.config_mut().trim_text(true);
    let mut d = SystemDescription::default();
    let mut stack: Vec<String> = Vec::new();
    let mut component: Option<Component> = None;
    // (binding prefix, component the binding is on)
    let mut binding: Option<(String, Option<String>)> = None;
    let mut inline_start: Option<usize> = None;
    let mut seen_root = false;
    loop {
        let pos = r.buffer_position() as usize;
        let ev = r.read_event().map_err(|e| err(format!("XML error at byte {}: {e}", r.buffer_position())))?;
        match ev {
            Event::Start(ref e) | Event::Empty(ref e) => {
                let empty = matches!(ev, Event::Empty(_));
                let n = local(e.name().as_ref());
                let parent = stack.last().cloned().unwrap_or_default();
                if stack.is_empty() && n != "SystemStructureDescription" {
                    return Err(err(format!("not an SSP system structure description: the root element is <{n}>")));
                }
                seen_root = true;
                match n.as_str() {
                    "SystemStructureDescription" => {}
                    "System" if d.name.is_empty() => d.name = attr(e, "name").unwrap_or_default(),
                    "System" => return Err(err("nested systems are not supported".into())),
                    "Component" => {
                        component = Some(Component {
                            name: attr(e, "name").ok_or_else(|| err("Component without name".into()))?,
                            source: attr(e, "source").ok_or_else(|| err("Component without source".into()))?,
                            connectors: Vec::new(),
                        })
                    }
                    "Connector" if parent == "Connectors" => {
                        if let Some(c) = component.as_mut() {
                            c.connectors.push(Connector {
                                name: attr(e, "name").unwrap_or_default(),
                                kind: attr(e, "kind").unwrap_or_default(),
                                type_name: None,
                            });
                        }
                    }
                    "Real" | "Integer" | "Boolean" | "String" | "Enumeration" if parent == "Connector" => {
                        if let Some(k) = component.as_mut().and_then(|c| c.connectors.last_mut()) {
                            k.type_name = Some(n.clone());
                        }
                    }
                    // a connection to or from the system's own connectors (no element named):
                    // see [`system_interface`]; `aerostat run` leaves those inputs at their start
                    "Connection" if attr(e, "startElement").is_none() || attr(e, "endElement").is_none() => {}
                    "Connection" => {
                        let get = |k: &str| attr(e, k).unwrap_or_default();
                        d.connections.push(Connection {
                            start_element: get("startElement"),
                            start_connector: get("startConnector"),
                            end_element: get("endElement"),
                            end_connector: get("endConnector"),
                        });
                    }
                    "ParameterBinding" => {
                        let on = component.as_ref().map(|c| c.name.clone());
                        let mut prefix = attr(e, "prefix").unwrap_or_default();
                        if let Some(c) = &on {
                            prefix = format!("{c}.{prefix}");
                        }
                        if let Some(src) = attr(e, "source") {
                            let text = read_resource(&src).map_err(|m| err(format!("parameter source {src}: {m}")))?;
                            d.parameters.extend(parse_parameter_set(&text, &prefix, &src)?);
                        }
                        binding = Some((prefix, on));
                    }
                    "ParameterSet" if binding.is_some() && !empty => inline_start = Some(pos),
                    "DefaultExperiment" if parent == "SystemStructureDescription" => {
                        d.start_time = attr(e, "startTime").and_then(|s| s.parse().ok());
                        d.stop_time = attr(e, "stopTime").and_then(|s| s.parse().ok());
                    }
                    _ => {}
                }
                if !empty {
                    stack.push(n);
                } else if n == "Component" {
                    if let Some(c) = component.take() {
                        d.components.push(c);
                    }
                }
            }
            Event::End(ref e) => {
                let n = local(e.name().as_ref());
                stack.pop();
                match n.as_str() {
                    "Component" => {
                        if let Some(c) = component.take() {
                            d.components.push(c);
                        }
                    }
                    "ParameterSet" => {
                        if let (Some(start), Some((prefix, _))) = (inline_start.take(), binding.as_ref()) {
                            let end = r.buffer_position() as usize;
                            d.parameters.extend(parse_parameter_set(&xml[start..end], prefix, file)?);
                        }
                    }
                    "ParameterBinding" => binding = None,
                    _ => {}
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if !seen_root {
        return Err(err("not XML: no SystemStructureDescription element found".into()));
    }
    if d.components.is_empty() {
        return Err(err("the system has no components".into()));
    }
    Ok(d)
}

/// A connector of the system itself (`ssd:System/ssd:Connectors`): the system's interface when
/// it is packaged as one FMU.
#[derive(Clone, Debug, PartialEq)]
pub struct SystemConnector {
    pub name: String,
    /// `input` or `output`.
    pub kind: String,
    /// `Real`, `Integer` or `Boolean`, if declared.
    pub type_name: Option<String>,
    /// `ssc:Real unit="..."`, if given.
    pub unit: Option<String>,
    pub description: Option<String>,
}

/// The system's connectors and, for each, the component connectors it is connected to
/// (`(component, connector)`: the inputs a system input feeds, or the one output a system output
/// reads).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SystemInterface {
    pub connectors: Vec<(SystemConnector, Vec<(String, String)>)>,
}

/// Reads the system-level connectors of an SSD and the connections that end or start at them
/// (connections without `endElement` or `startElement`, SSP 1.0 5.3.4), from `ssd:System` or from
/// an `ssc:Annotation` of the system (this project's SSDs: `org.aerostat-fmi.system-interface`
/// holding a `sif:SystemInterface` with the same `Connectors` and `Connections`,
/// because ecos and fmpy fail on the standard form). Errors name the file and the connector.
pub fn system_interface(xml: &str, file: &str) -> Result<SystemInterface, SspError> {
    let err = |m: String| SspError { file: file.into(), msg: m };
    let mut r = Reader::from_str(xml);
    r.config_mut().trim_text(true);
    let mut stack: Vec<String> = Vec::new();
    let mut out = SystemInterface::default();
    let mut links: Vec<(String, String, String)> = Vec::new(); // (system connector, element, connector)
    loop {
        let ev = r.read_event().map_err(|e| err(format!("XML error at byte {}: {e}", r.buffer_position())))?;
        match ev {
            Event::Start(ref e) | Event::Empty(ref e) => {
                let empty = matches!(ev, Event::Empty(_));
                let n = local(e.name().as_ref());
                let parent = stack.last().cloned().unwrap_or_default();
                let grandparent = if stack.len() >= 2 { stack[stack.len() - 2].clone() } else { String::new() };
                // the interface's owner: ssd:System itself, or the annotation's sif:SystemInterface
                let owner = |g: &str| g == "System" || g == "SystemInterface";
                if n == "Connector" && parent == "Connectors" && owner(&grandparent) {
                    let name = attr(e, "name").ok_or_else(|| err("a system connector without name".into()))?;
                    let kind = attr(e, "kind").unwrap_or_default();
                    if kind != "input" && kind != "output" {
                        return Err(err(format!("system connector `{name}`: kind=\"{kind}\" (input or output)")));
                    }
                    let description = attr(e, "description");
                    out.connectors
                        .push((SystemConnector { name, kind, type_name: None, unit: None, description }, Vec::new()));
                } else if matches!(n.as_str(), "Real" | "Integer" | "Boolean" | "String" | "Enumeration")
                    && parent == "Connector"
                    && stack.len() >= 3
                    && owner(&stack[stack.len() - 3])
                {
                    if let Some((k, _)) = out.connectors.last_mut() {
                        k.type_name = Some(n.clone());
                        k.unit = attr(e, "unit");
                    }
                } else if n == "Connection" {
                    match (attr(e, "startElement"), attr(e, "endElement")) {
                        (None, Some(el)) => links.push((
                            attr(e, "startConnector").unwrap_or_default(),
                            el,
                            attr(e, "endConnector").unwrap_or_default(),
                        )),
                        (Some(el), None) => links.push((
                            attr(e, "endConnector").unwrap_or_default(),
                            el,
                            attr(e, "startConnector").unwrap_or_default(),
                        )),
                        (None, None) => {
                            return Err(err("a connection joins two system connectors (not supported)".into()))
                        }
                        (Some(_), Some(_)) => {}
                    }
                }
                if !empty {
                    stack.push(n);
                }
            }
            Event::End(_) => {
                stack.pop();
            }
            Event::Eof => break,
            _ => {}
        }
    }
    for (name, el, conn) in links {
        let Some((k, ends)) = out.connectors.iter_mut().find(|(k, _)| k.name == name) else {
            return Err(err(format!(
                "a connection names system connector `{name}`, which the system does not declare"
            )));
        };
        if k.kind == "output" && !ends.is_empty() {
            return Err(err(format!("system output `{name}` has more than one incoming connection")));
        }
        ends.push((el, conn));
    }
    for (k, ends) in &out.connectors {
        if ends.is_empty() {
            return Err(err(format!("system connector `{}` is connected to no component", k.name)));
        }
    }
    Ok(out)
}

/// Where a system comes from: an `.ssd` with FMUs in a folder, or an `.ssp` archive.
pub enum SystemSource {
    Ssd { path: PathBuf, fmu_dir: PathBuf },
    Ssp { path: PathBuf, unpacked: fmi_import::cleanup::TempFolder },
}

impl SystemSource {
    pub fn open(path: &Path, fmu_dir: &Path) -> Result<(SystemSource, SystemDescription), SspError> {
        let file = path.display().to_string();
        let err = |m: String| SspError { file: file.clone(), msg: m };
        if path.extension().is_some_and(|e| e == "ssp") {
            let dir = fmi_import::cleanup::TempFolder::new("aerostat-ssp-").map_err(|e| err(e.to_string()))?;
            let bound = fmi_import::archive::max_unpacked_bytes().map_err(err)?;
            fmi_import::archive::unpack(path, dir.path(), bound).map_err(|e| err(format!("cannot unpack: {e}")))?;
            let xml = std::fs::read_to_string(dir.path().join("SystemStructure.ssd"))
                .map_err(|e| err(format!("no SystemStructure.ssd: {e}")))?;
            let root = dir.path().to_path_buf();
            let d = parse_ssd(&xml, &file, &|src| std::fs::read_to_string(root.join(src)).map_err(|e| e.to_string()))?;
            Ok((SystemSource::Ssp { path: path.to_path_buf(), unpacked: dir }, d))
        } else {
            let xml = std::fs::read_to_string(path).map_err(|e| err(e.to_string()))?;
            let base = path.parent().unwrap_or(Path::new(".")).to_path_buf();
            let d = parse_ssd(&xml, &file, &|src| {
                let p = base.join(src);
                let alt = base.join(Path::new(src).file_name().unwrap_or_default());
                std::fs::read_to_string(&p).or_else(|_| std::fs::read_to_string(&alt)).map_err(|e| e.to_string())
            })?;
            Ok((SystemSource::Ssd { path: path.to_path_buf(), fmu_dir: fmu_dir.to_path_buf() }, d))
        }
    }

    /// The file an FMU `source` refers to.
    pub fn resolve(&self, source: &str) -> PathBuf {
        match self {
            SystemSource::Ssp { unpacked, .. } => unpacked.path().join(source),
            SystemSource::Ssd { path, fmu_dir } => {
                let name = Path::new(source).file_name().unwrap_or_default();
                let in_dir = fmu_dir.join(name);
                if in_dir.exists() {
                    in_dir
                } else {
                    path.parent().unwrap_or(Path::new(".")).join(source)
                }
            }
        }
    }

    pub fn path(&self) -> &Path {
        match self {
            SystemSource::Ssd { path, .. } | SystemSource::Ssp { path, .. } => path,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_components_connections_and_inline_parameters() {
        let xml = include_str!("../../../examples/elevation-step.ssd");
        let d = parse_ssd(xml, "elevation-step.ssd", &|_| Err("none".into())).unwrap();
        assert_eq!(d.components.len(), 2);
        assert_eq!(d.components[0].name, "Controller");
        assert_eq!(d.components[0].source, "resources/Controller.fmu");
        assert_eq!(d.connections.len(), 3);
        assert_eq!(d.connections[2].start_element, "Controller");
        assert!(d
            .parameters
            .iter()
            .any(|p| p.name == "Controller.elevation_demand" && p.value.starts_with("1.5707963")));
        assert_eq!(d.stop_time, Some(150.0));
    }

    #[test]
    fn text_that_is_not_xml_is_named_as_such() {
        let e = parse_ssd("this is not a system\n", "x.ssd", &|_| Err("none".into())).unwrap_err().to_string();
        assert!(e.contains("x.ssd") && e.contains("not XML"), "{e}");
        let e = parse_ssd("<html><body/></html>", "y.ssd", &|_| Err("none".into())).unwrap_err().to_string();
        assert!(e.contains("root element is <html>"), "{e}");
    }

    #[test]
    fn connector_types_are_read() {
        let xml = include_str!("../../../examples/elevation-step.ssd");
        let d = parse_ssd(xml, "elevation-step.ssd", &|_| Err("none".into())).unwrap();
        let k = &d.components[0].connectors[0];
        assert_eq!(
            (k.name.as_str(), k.kind.as_str(), k.type_name.as_deref()),
            ("elevation_measured", "input", Some("Real"))
        );
    }

    #[test]
    fn system_connectors_and_their_connections_are_read_apart_from_the_components() {
        let xml = include_str!("../../../examples/aerostat-midsummer.ssd");
        let d = parse_ssd(xml, "aerostat-midsummer.ssd", &|_| Err("none".into())).unwrap();
        // the run's connections are the components' own: none names the system
        assert!(d.connections.iter().all(|c| !c.start_element.is_empty() && !c.end_element.is_empty()));
        let i = system_interface(xml, "aerostat-midsummer.ssd").unwrap();
        let find = |n: &str| i.connectors.iter().find(|(k, _)| k.name == n).unwrap_or_else(|| panic!("{n}"));
        let (k, ends) = find("array_power");
        assert_eq!((k.kind.as_str(), k.unit.as_deref()), ("output", Some("W")));
        assert_eq!(ends, &vec![("SolarArray".to_string(), "total_power".to_string())]);
        let (k, ends) = find("gust_speed");
        assert_eq!(k.kind, "input");
        assert_eq!(ends, &vec![("Atmosphere".to_string(), "gust_speed".to_string())]);
    }

    #[test]
    fn a_system_connection_to_an_undeclared_connector_is_named() {
        let xml = r#"<ssd:SystemStructureDescription xmlns:ssd="x" version="1.0" name="s">
          <ssd:System name="S"><ssd:Connectors><ssd:Connector name="p" kind="output"/></ssd:Connectors>
          <ssd:Connections><ssd:Connection startElement="A" startConnector="y" endConnector="q"/></ssd:Connections>
          </ssd:System></ssd:SystemStructureDescription>"#;
        let e = system_interface(xml, "s.ssd").unwrap_err().to_string();
        assert!(e.contains("s.ssd") && e.contains("`q`"), "{e}");
    }

    #[test]
    fn component_bindings_are_prefixed_with_the_component() {
        let xml = r#"<ssd:SystemStructureDescription xmlns:ssd="x" xmlns:ssv="y" version="1.0" name="s">
          <ssd:System name="S"><ssd:Elements>
            <ssd:Component name="A" source="resources/A.fmu">
              <ssd:ParameterBindings><ssd:ParameterBinding source="a.ssv"/></ssd:ParameterBindings>
            </ssd:Component></ssd:Elements></ssd:System></ssd:SystemStructureDescription>"#;
        let ssv = r#"<ssv:ParameterSet xmlns:ssv="y" version="1.0" name="p"><ssv:Parameters>
            <ssv:Parameter name="k"><ssv:Real value="2.5"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet>"#;
        let d = parse_ssd(xml, "s.ssd", &|src| if src == "a.ssv" { Ok(ssv.into()) } else { Err("missing".into()) })
            .unwrap();
        assert_eq!(d.parameters, vec![Parameter { name: "A.k".into(), value: "2.5".into() }]);
    }
}
