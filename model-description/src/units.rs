//! The units and simple types the project's FMUs may use, with their SI base-unit exponents
//! (FMI 2.0 spec 2.2.2, `<BaseUnit kg m s A K mol cd rad factor offset>`).

/// A unit definition: name, exponents of (kg, m, s, A, K, mol, cd, rad), factor, offset,
/// and display units (name, factor, offset) with `display = factor * value + offset`.
pub struct UnitDef {
    pub name: &'static str,
    pub exponents: [i32; 8],
    pub factor: f64,
    pub offset: f64,
    pub display_units: &'static [(&'static str, f64, f64)],
}

const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;
const RPM_PER_RAD_S: f64 = 60.0 / (2.0 * std::f64::consts::PI);

macro_rules! unit {
    ($name:expr, [$kg:expr, $m:expr, $s:expr, $a:expr, $k:expr, $mol:expr, $cd:expr, $rad:expr]) => {
        unit!($name, [$kg, $m, $s, $a, $k, $mol, $cd, $rad], &[])
    };
    ($name:expr, [$kg:expr, $m:expr, $s:expr, $a:expr, $k:expr, $mol:expr, $cd:expr, $rad:expr], $du:expr) => {
        UnitDef {
            name: $name,
            exponents: [$kg, $m, $s, $a, $k, $mol, $cd, $rad],
            factor: 1.0,
            offset: 0.0,
            display_units: $du,
        }
    };
}

/// Units known to the generator. Order: kg, m, s, A, K, mol, cd, rad.
pub static UNITS: &[UnitDef] = &[
    unit!("1", [0, 0, 0, 0, 0, 0, 0, 0], &[("%", 100.0, 0.0)]),
    unit!("s", [0, 0, 1, 0, 0, 0, 0, 0], &[("h", 1.0 / 3600.0, 0.0)]),
    unit!("m", [0, 1, 0, 0, 0, 0, 0, 0], &[("km", 1e-3, 0.0)]),
    unit!("m2", [0, 2, 0, 0, 0, 0, 0, 0]),
    unit!("m3", [0, 3, 0, 0, 0, 0, 0, 0]),
    unit!("kg", [1, 0, 0, 0, 0, 0, 0, 0]),
    unit!("kg/m", [1, -1, 0, 0, 0, 0, 0, 0]),
    unit!("kg/m3", [1, -3, 0, 0, 0, 0, 0, 0]),
    unit!("kg/s", [1, 0, -1, 0, 0, 0, 0, 0]),
    unit!("kg.m2", [1, 2, 0, 0, 0, 0, 0, 0]),
    unit!("m/s", [0, 1, -1, 0, 0, 0, 0, 0]),
    unit!("m/s2", [0, 1, -2, 0, 0, 0, 0, 0]),
    unit!("K", [0, 0, 0, 0, 1, 0, 0, 0], &[("degC", 1.0, -273.15)]),
    unit!("1/K", [0, 0, 0, 0, -1, 0, 0, 0]),
    unit!("A", [0, 0, 0, 1, 0, 0, 0, 0]),
    unit!("V", [1, 2, -3, -1, 0, 0, 0, 0]),
    unit!("Ohm", [1, 2, -3, -2, 0, 0, 0, 0]),
    unit!("H", [1, 2, -2, -2, 0, 0, 0, 0]),
    unit!("W", [1, 2, -3, 0, 0, 0, 0, 0], &[("kW", 1e-3, 0.0)]),
    unit!("J", [1, 2, -2, 0, 0, 0, 0, 0], &[("kWh", 1.0 / 3.6e6, 0.0)]),
    unit!("W/m2", [1, 0, -3, 0, 0, 0, 0, 0]),
    unit!("N", [1, 1, -2, 0, 0, 0, 0, 0], &[("kN", 1e-3, 0.0)]),
    unit!("N/m", [1, 0, -2, 0, 0, 0, 0, 0], &[("kN/m", 1e-3, 0.0)]),
    unit!("Pa", [1, -1, -2, 0, 0, 0, 0, 0], &[("hPa", 1e-2, 0.0)]),
    unit!("N.m", [1, 2, -2, 0, 0, 0, 0, 0]),
    unit!("N.m.s", [1, 2, -1, 0, 0, 0, 0, 0]),
    unit!("N.m/A", [1, 2, -2, -1, 0, 0, 0, 0]),
    unit!("V.s/rad", [1, 2, -2, -1, 0, 0, 0, -1]),
    unit!("N.m.s/rad", [1, 2, -1, 0, 0, 0, 0, -1]),
    unit!("V/rad", [1, 2, -3, -1, 0, 0, 0, -1]),
    unit!("V.s2/rad", [1, 2, -1, -1, 0, 0, 0, -1]),
    unit!("rad", [0, 0, 0, 0, 0, 0, 0, 1], &[("deg", DEG_PER_RAD, 0.0)]),
    unit!("rad/s", [0, 0, -1, 0, 0, 0, 0, 1], &[("deg/s", DEG_PER_RAD, 0.0), ("rpm", RPM_PER_RAD_S, 0.0)]),
    unit!("rad/s2", [0, 0, -2, 0, 0, 0, 0, 1], &[("deg/s2", DEG_PER_RAD, 0.0)]),
    unit!("deg", [0, 0, 0, 0, 0, 0, 0, 1]),
];

/// The `deg` unit is the only unit with a non-unit factor: it is exposed for variables that the
/// thesis or a user gives in degrees (named `_deg`).
pub fn find_unit(name: &str) -> Option<&'static UnitDef> {
    UNITS.iter().find(|u| u.name == name)
}

/// Factor of a unit relative to its base-unit combination (`deg` = π/180 rad).
pub fn unit_factor(name: &str) -> f64 {
    if name == "deg" {
        1.0 / DEG_PER_RAD
    } else {
        1.0
    }
}

/// A `<SimpleType>` definition: name, quantity, unit, display unit.
pub struct SimpleTypeDef {
    pub name: &'static str,
    pub quantity: &'static str,
    pub unit: &'static str,
    pub display_unit: Option<&'static str>,
}

pub static SIMPLE_TYPES: &[SimpleTypeDef] = &[
    SimpleTypeDef { name: "Angle", quantity: "Angle", unit: "rad", display_unit: Some("deg") },
    SimpleTypeDef { name: "AngularVelocity", quantity: "AngularVelocity", unit: "rad/s", display_unit: Some("deg/s") },
    SimpleTypeDef { name: "Voltage", quantity: "ElectricPotential", unit: "V", display_unit: None },
    SimpleTypeDef { name: "Current", quantity: "ElectricCurrent", unit: "A", display_unit: None },
    SimpleTypeDef { name: "Power", quantity: "Power", unit: "W", display_unit: None },
    SimpleTypeDef { name: "Torque", quantity: "Torque", unit: "N.m", display_unit: None },
    SimpleTypeDef { name: "Temperature", quantity: "ThermodynamicTemperature", unit: "K", display_unit: Some("degC") },
    SimpleTypeDef { name: "Irradiance", quantity: "Irradiance", unit: "W/m2", display_unit: None },
    SimpleTypeDef { name: "Pressure", quantity: "Pressure", unit: "Pa", display_unit: Some("hPa") },
];

pub fn find_simple_type(name: &str) -> Option<&'static SimpleTypeDef> {
    SIMPLE_TYPES.iter().find(|t| t.name == name)
}
