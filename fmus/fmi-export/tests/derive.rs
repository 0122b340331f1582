//! `#[derive(FmuVariables)]` on a model that uses every option: the generated `Var` table, value
//! references (declaration order, pinned `vr`), `[f64; 3]` flattening, dependency sets, start
//! values through `Default`, internal state and the `vr` module.

use fmi_export::model_description::{Causality, Initial, VarType, Variability};
use fmi_export::{FmuEnum, FmuVariables, Var};

/// A mode selector.
#[derive(Clone, Copy, Debug, PartialEq, FmuEnum)]
#[repr(i32)]
pub enum Gear {
    Reverse = -1,
    Neutral = 0,
    Drive = 1,
}

struct Params {
    mass: f64,
}

#[derive(FmuVariables)]
#[fmu(
    identifier = "DeriveProbe",
    description = "Every option of the derive",
    default_experiment(start = 1.0, stop = 2.5, step = 0.5, tolerance = 1e-6),
    start_bindings(p = Params { mass: 7.5 }),
    dependency_set(FORCES = [force, wind]),
)]
pub struct Probe {
    /// Mass of the body
    /// (continued on a second line)
    #[var(parameter, unit = "kg", range = 0.0..=1e3, start = p.mass)]
    pub mass: f64,
    /// Applied force
    #[var(input, ty = Torque, min = -5.0)]
    pub force: f64,
    /// Wind vector
    #[var(input, unit = "m/s", start = [1.0, 2.0, 3.0])]
    pub wind: [f64; 3],
    /// Appended later but kept at the end of the interface
    #[var(tunable, vr = 9, start = 4)]
    pub mode: i32,
    /// Position
    #[var(output, unit = "m", depends_on = [FORCES], components = ["North", "West", "Up"])]
    pub position: [f64; 3],
    /// Flag
    #[var(output, discrete, initial = exact, start = true, depends_on = [])]
    pub flag: bool,
    /// Calculated
    #[var(calculated_parameter, name = "derived_mass", depends_on = [mass])]
    pub derived: f64,
    /// Name
    #[var(local)]
    pub label: String,
    /// Gear in use
    #[var(parameter, enumeration = Gear, start = Gear::Drive)]
    pub gear: i32,
    // internal state
    cache: Vec<f64>,
    #[var(skip, default = 42)]
    counter: u64,
}

fn find<'a>(vars: &'a [Var<Probe>], name: &str) -> &'a Var<Probe> {
    vars.iter().find(|v| v.meta.name == name).unwrap_or_else(|| panic!("{name} not declared"))
}

#[test]
fn value_references_follow_declaration_order_and_pins() {
    let vars = Probe::variables();
    let names: Vec<_> = vars.iter().map(|v| v.meta.name.as_str()).collect();
    // mode is pinned to 9; the others take 0, 1, 2, ... in declaration order
    assert_eq!(
        names,
        [
            "mass",
            "force",
            "wind_x",
            "wind_y",
            "wind_z",
            "position_x",
            "position_y",
            "position_z",
            "flag",
            "mode",
            "derived_mass",
            "label",
            "gear"
        ]
    );
    assert_eq!(
        (vr::MASS, vr::WIND_Z, vr::POSITION_X, vr::FLAG, vr::MODE, vr::DERIVED_MASS, vr::LABEL),
        (0, 4, 5, 8, 9, 10, 11)
    );
}

#[test]
fn metadata_comes_from_the_attributes() {
    let vars = Probe::variables();
    let m = &find(&vars, "mass").meta;
    assert_eq!((m.causality, m.variability, m.var_type), (Causality::Parameter, Variability::Fixed, VarType::Real));
    assert_eq!((m.unit.as_deref(), m.min, m.max), (Some("kg"), Some(0.0), Some(1e3)));
    assert_eq!(m.description, "Mass of the body (continued on a second line)");
    let f = &find(&vars, "force").meta;
    assert_eq!(
        (f.declared_type.as_deref(), f.unit.as_deref(), f.min, f.max),
        (Some("Torque"), Some("N.m"), Some(-5.0), None)
    );
    let w = &find(&vars, "wind_y").meta;
    assert_eq!((w.causality, w.description.as_str()), (Causality::Input, "Wind vector, y"));
    let p = &find(&vars, "position_z").meta;
    assert_eq!(p.description, "Up");
    assert_eq!(
        p.dependencies.as_deref(),
        Some(&["force".to_string(), "wind_x".into(), "wind_y".into(), "wind_z".into()][..])
    );
    let b = &find(&vars, "flag").meta;
    assert_eq!((b.variability, b.initial, b.var_type), (Variability::Discrete, Some(Initial::Exact), VarType::Boolean));
    let t = &find(&vars, "mode").meta;
    assert_eq!(
        (t.causality, t.variability, t.var_type),
        (Causality::Parameter, Variability::Tunable, VarType::Integer)
    );
    let c = &find(&vars, "derived_mass").meta;
    assert_eq!(
        (c.causality, c.dependencies.as_deref()),
        (Causality::CalculatedParameter, Some(&["mass".to_string()][..]))
    );
    assert_eq!(find(&vars, "label").meta.var_type, VarType::String);
}

#[test]
fn default_is_built_from_the_start_values() {
    let d = Probe::default();
    assert_eq!((d.mass, d.force, d.wind, d.mode, d.flag), (7.5, 0.0, [1.0, 2.0, 3.0], 4, true));
    assert_eq!((d.position, d.derived, d.label.as_str()), ([0.0; 3], 0.0, ""));
    assert_eq!((d.cache.len(), d.counter), (0, 42));
    // each flattened component reaches its own array element
    let vars = Probe::variables();
    let mut m = Probe::default();
    match &find(&vars, "wind_z").field {
        fmi_export::model::Field::Real(f) => *f(&mut m) = -3.0,
        _ => panic!("wind_z is Real"),
    }
    assert_eq!(m.wind, [1.0, 2.0, -3.0]);
}

#[test]
fn an_enumeration_is_an_integer_with_the_range_of_its_variants() {
    let vars = Probe::variables();
    let g = &find(&vars, "gear").meta;
    assert_eq!((g.var_type, g.min, g.max), (VarType::Integer, Some(-1.0), Some(1.0)));
    assert_eq!(Probe::default().gear, 1);
    assert_eq!(Gear::try_from(-1), Ok(Gear::Reverse));
    assert_eq!(Gear::try_from(2), Err("2 is not one of -1 (Reverse), 0 (Neutral), 1 (Drive)".to_string()));
    assert_eq!(i32::from(Gear::Neutral), 0);
    assert_eq!(Gear::ITEMS, &[("Reverse", -1), ("Neutral", 0), ("Drive", 1)]);
}

#[test]
fn identifier_description_and_experiment() {
    assert_eq!(Probe::MODEL_IDENTIFIER, "DeriveProbe");
    assert_eq!(Probe::DESCRIPTION, "Every option of the derive");
    let e = Probe::default_experiment();
    assert_eq!((e.start_time, e.stop_time, e.step_size, e.tolerance), (1.0, 2.5, 0.5, Some(1e-6)));
}
