//! The sizing command's arithmetic (thesis 2.2.6.2): conductor area (eq 2.25) and weight
//! (eq 2.31), composite area (eq 2.33), from the `tether::sizing` library functions.

use tether::sizing::{
    composite_area, conductor_area, conductor_weight, ALUMINIUM_DENSITY, ALUMINIUM_RESISTIVITY, KEVLAR_DENSITY,
    KEVLAR_STRENGTH,
};

/// Inputs of the sizing command (SI). `length_m` is the conductor **circuit** length l of
/// eqs 2.25/2.31 (out and back: 12 000 m for the 6 km tether in the thesis example).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SizingInputs {
    pub power_w: f64,
    pub length_m: f64,
    pub voltage_v: f64,
    pub efficiency: f64,
    pub resistivity_ohm_m: f64,
    pub conductor_density_kg_m3: f64,
    pub gravity_m_s2: f64,
    pub max_tension_n: f64,
    pub safety_factor: f64,
    pub composite_strength_pa: f64,
    pub composite_density_kg_m3: f64,
}

impl Default for SizingInputs {
    /// The thesis example: 500 kW, 12 000 m of aluminium, 95 %, 1 kV; Kevlar for 336 kN.
    /// The thesis states no composite safety factor; 3 is this project's baseline assumption.
    fn default() -> Self {
        SizingInputs {
            power_w: 500e3,
            length_m: 12_000.0,
            voltage_v: 1e3,
            efficiency: 0.95,
            resistivity_ohm_m: ALUMINIUM_RESISTIVITY,
            conductor_density_kg_m3: ALUMINIUM_DENSITY,
            gravity_m_s2: 9.81,
            max_tension_n: 336e3,
            safety_factor: 3.0,
            composite_strength_pa: KEVLAR_STRENGTH,
            composite_density_kg_m3: KEVLAR_DENSITY,
        }
    }
}

/// Results of the sizing command.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SizingReport {
    /// Conductor cross-section, eq 2.25 (m²).
    pub conductor_area_m2: f64,
    /// Weight of the conductor over the circuit length, eq 2.31 (N).
    pub conductor_weight_n: f64,
    /// Composite (strength member) area, eq 2.33 (m²).
    pub composite_area_m2: f64,
    /// Weight of the composite over half the circuit length (one tether) (N).
    pub composite_weight_n: f64,
}

pub fn size(i: &SizingInputs) -> SizingReport {
    let a_c = conductor_area(i.resistivity_ohm_m, i.length_m, i.power_w, i.efficiency, i.voltage_v);
    let a_k = composite_area(i.safety_factor, i.max_tension_n, i.composite_strength_pa);
    SizingReport {
        conductor_area_m2: a_c,
        conductor_weight_n: conductor_weight(a_c, i.length_m, i.conductor_density_kg_m3, i.gravity_m_s2),
        composite_area_m2: a_k,
        composite_weight_n: a_k * 0.5 * i.length_m * i.composite_density_kg_m3 * i.gravity_m_s2,
    }
}

/// Parses `--name value` pairs (values may use exponents: `500e3`). Unknown flags are errors.
pub fn parse_args(args: &[String]) -> Result<SizingInputs, String> {
    let mut s = SizingInputs::default();
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        if flag == "-h" || flag == "--help" {
            return Err(USAGE.to_string());
        }
        let v = it.next().ok_or_else(|| format!("{flag} needs a value"))?;
        let x: f64 = v.parse().map_err(|_| format!("{flag}: `{v}` is not a number"))?;
        let slot = match flag.as_str() {
            "--power" => &mut s.power_w,
            "--length" => &mut s.length_m,
            "--voltage" => &mut s.voltage_v,
            "--efficiency" => &mut s.efficiency,
            "--resistivity" => &mut s.resistivity_ohm_m,
            "--conductor-density" => &mut s.conductor_density_kg_m3,
            "--gravity" => &mut s.gravity_m_s2,
            "--tension" => &mut s.max_tension_n,
            "--safety-factor" => &mut s.safety_factor,
            "--strength" => &mut s.composite_strength_pa,
            "--composite-density" => &mut s.composite_density_kg_m3,
            _ => return Err(format!("unknown option {flag}\n{USAGE}")),
        };
        *slot = x;
    }
    if !(s.efficiency > 0.0 && s.efficiency < 1.0) {
        return Err("--efficiency must be between 0 and 1".into());
    }
    Ok(s)
}

pub const USAGE: &str = "usage: sizing [--power W] [--length CIRCUIT_M] [--voltage V] [--efficiency 0..1] \
[--resistivity OHM_M] [--conductor-density KG_M3] [--gravity M_S2] [--tension N] [--safety-factor F] \
[--strength PA] [--composite-density KG_M3]   (defaults: thesis 2.2.6.2 example, 500e3 W, 12000 m, 1000 V, 0.95, Al, Kevlar 336e3 N, f_s 3)";

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn thesis_figures_2_2_6_2() {
        let r1 = size(&parse_args(&args("--power 500e3 --length 12000 --voltage 1000")).unwrap());
        assert!((r1.conductor_area_m2 - 3.4e-3).abs() < 0.02e-3, "{}", r1.conductor_area_m2);
        assert!((r1.conductor_weight_n - 1075e3).abs() < 1e3, "{}", r1.conductor_weight_n);
        let r10 = size(&parse_args(&args("--power 500e3 --length 12000 --voltage 10e3")).unwrap());
        assert!((r10.conductor_weight_n - 10.75e3).abs() < 10.0, "{}", r10.conductor_weight_n);
        assert!((r10.conductor_area_m2 - 3.384e-5).abs() < 0.01e-5);
        // eq 2.33: f_s S_max / s_U = 3 * 336 kN / 3620 MPa
        assert!((r1.composite_area_m2 - 3.0 * 336e3 / 3620e6).abs() < 1e-12);
        let r = size(&parse_args(&args("--safety-factor 1")).unwrap());
        assert!((r.composite_area_m2 * 3620e6 - 336e3).abs() < 1e-6);
    }

    #[test]
    fn bad_arguments() {
        assert!(parse_args(&args("--power")).is_err());
        assert!(parse_args(&args("--power abc")).is_err());
        assert!(parse_args(&args("--nope 1")).is_err());
        assert!(parse_args(&args("--efficiency 1")).is_err());
    }
}
