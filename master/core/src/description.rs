//! The system description as written (an SSP `.ssd` read into plain data): components by name
//! and source, their declared connectors, connections by names, parameter values as text. The
//! SSP reader (crate `cosim-ssp`) builds it; [`crate::system::LoadedSystem`] resolves it against
//! the models.

/// A component as declared: its name, the model file it instantiates, its connectors.
#[derive(Clone, Debug, PartialEq)]
pub struct Component {
    pub name: String,
    /// `source` as written, e.g. `resources/Controller.fmu`.
    pub source: String,
    pub connectors: Vec<Connector>,
}

/// A connector declared on a component.
#[derive(Clone, Debug, PartialEq)]
pub struct Connector {
    pub name: String,
    /// `input`, `output`, `parameter`, `calculatedParameter`, ...
    pub kind: String,
    /// `Real`, `Integer`, `Boolean`, `String` or `Enumeration`, if declared.
    pub type_name: Option<String>,
}

/// A connection by names: `start_element.start_connector -> end_element.end_connector`.
#[derive(Clone, Debug, PartialEq)]
pub struct Connection {
    pub start_element: String,
    pub start_connector: String,
    pub end_element: String,
    pub end_connector: String,
}

/// A parameter value as written (`Component.variable`, type, value).
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    pub name: String,
    pub value: String,
}

/// A whole system description.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SystemDescription {
    pub name: String,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    pub parameters: Vec<Parameter>,
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
}
