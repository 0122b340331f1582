//! The operating point every FMU's start values describe: the coupled aerostat at midsummer noon
//! in the mean wind — 21 June 2026, 12:00 UTC, 6 km over Southampton (50.93 N, 1.4 W), seasonal
//! site air (§2.6.2), 20.1 m/s from the North (4.8.2), 11 386.5 kg of helium, the array on the
//! Sun (thesis 4.4, 5.6).
//!
//! An input's start value is what its producer outputs at this point, so one FMU run alone, or a
//! tool that leaves every input at its start value until the first step (fmpy's `simulate_ssp`,
//! FMI 2.0 masters that do not propagate during initialisation), starts from the coupled physics
//! rather than from zeros (no Sun, a slack tether, an empty ballonet).
//!
//! The values are those `aerostat run` computes when it initialises `examples/aerostat-midsummer.ssd`
//! with every parameter at its FMU default (iterated to a fixed point); rounded to 10 significant
//! digits. `tests/tests/operating_point.rs` recomputes them from the packaged FMUs and fails when an
//! FMU's model moves away from its own start values. Angles in radians.

/// UTC hour of FMU time 0 (Atmosphere `start_hour`): solar noon at 1.4 W is 12:06 UTC.
pub const START_HOUR_UTC: i32 = 12;
/// Direction the mean wind comes from, clockwise from North (rad): the midsummer day's northerly.
pub const WIND_FROM_AZIMUTH: f64 = 0.0;
/// Mean wind speed at 6 km (m/s), thesis 4.8.2.
pub const WIND_SPEED: f64 = 20.1;

/// Helium mass (kg) that, with [`LIFT_OFFSET`], gives Table 2.1's net lift of 319.2 kN at the
/// 03:30 UTC night equilibrium of the midsummer day (5.4's initial estimate is 13 368 kg).
pub const HELIUM_MASS: f64 = 11_386.5;
/// Fixed weight of the aerostat without the tether (N): Tether's net lift = Thermal's net
/// buoyancy (eq 5.69) minus this (the trim of examples/aerostat-midsummer.ssd).
pub const LIFT_OFFSET: f64 = 348_288.6;

/// Sun azimuth, clockwise from North.
pub const SUN_AZIMUTH: f64 = 3.077_315_463;
/// Sun elevation above the horizontal.
pub const SUN_ELEVATION: f64 = 1.090_293_468;
/// Direct normal irradiance at 6 km (W/m²).
pub const DIRECT_NORMAL_IRRADIANCE: f64 = 1_140.614_014;
/// Diffuse sky irradiance (W/m²).
pub const DIFFUSE_IRRADIANCE: f64 = 38.998_376_40;
/// Ground-reflected irradiance (W/m²).
pub const REFLECTED_IRRADIANCE: f64 = 163.929_035_0;
/// Air temperature (K), pressure (Pa) and relative humidity at 6 km.
pub const AIR_TEMPERATURE: f64 = 254.902_238_4;
pub const AIR_PRESSURE: f64 = 48_026.547_998;
pub const RELATIVE_HUMIDITY: f64 = 0.4077;
/// Ground temperature (K).
pub const GROUND_TEMPERATURE: f64 = 306.575_987_8;

/// Unit vector along the tether at the aerostat, world frame (x North, z up): 13.86° from the
/// vertical, leaning South under the northerly.
pub const TETHER_VECTOR: [f64; 3] = [-0.239_483_487_2, 0.0, 0.970_900_437_4];
/// Net buoyancy of the aerostat (N), eq 5.69: the Tether's `net_lift` input.
pub const NET_BUOYANCY: f64 = 708_506.502_7;

/// Azimuth of the aerostat and elevation of the array that point the array axis at the Sun.
pub const AZIMUTH: f64 = -3.016_172_736;
pub const ELEVATION: f64 = 1.331_162_267;
/// Unit vector to the ground in the body frame (the Sun is on the array axis, +z).
pub const GROUND_BODY: [f64; 3] = [0.461_253_345_4, -0.029_957_316_10, -0.886_762_601_0];
/// Angle between the array axis and the downward vertical, beta_g.
pub const GROUND_ANGLE: f64 = 2.661_089_795;
/// Mean solar-cell temperature (K).
pub const CELL_TEMPERATURE: f64 = 273.664_442_9;

#[cfg(test)]
mod tests {
    use super::*;

    fn norm(v: [f64; 3]) -> f64 {
        (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
    }

    #[test]
    fn the_vectors_are_unit_vectors() {
        assert!((norm(TETHER_VECTOR) - 1.0).abs() < 1e-9);
        assert!((norm(GROUND_BODY) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn the_ground_angle_is_the_angle_to_the_ground_vector() {
        // With the Sun on the array axis (+z), beta_g is the angle between +z and the ground vector.
        assert!((GROUND_BODY[2].acos() - GROUND_ANGLE).abs() < 1e-8);
    }

    #[test]
    fn the_array_axis_points_at_the_sun() {
        // The array axis is at beta_g from the downward vertical, so its elevation is
        // beta_g - pi/2; on the Sun it equals the Sun's elevation.
        assert!((GROUND_ANGLE - std::f64::consts::FRAC_PI_2 - SUN_ELEVATION).abs() < 1e-8);
    }
}
