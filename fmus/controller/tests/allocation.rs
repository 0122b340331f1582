//! The Controller's actuator commands follow the Fig 4.36 allocation of its torque demand.

use fmi_export::{FmuModel, NoLog};
use Controller::Controller as Model;

/// Manual pointing, the Sun due South on the horizon, the tether vertical, every angle 0: the
/// setup of these tests (the start values are the midsummer-noon operating point instead).
fn manual_at_rest() -> Model {
    Model {
        pointing_mode: 0,
        elevation_demand: 0.0,
        elevation_measured: 0.0,
        sun_azimuth: std::f64::consts::PI,
        sun_elevation: 0.0,
        tether_vector_x: 0.0,
        tether_vector_z: 1.0,
        azimuth_measured: 0.0,
        azimuth_demand_input: 0.0,
        ..Default::default()
    }
}

fn controller_with_demand(torque: f64, unloading: bool) -> Model {
    let mut c = manual_at_rest();
    c.initialize(0.0, &mut NoLog).unwrap();
    // Pure rate feedback: τ = −K1 ω, so the rate sets the demand exactly.
    c.azimuth_rate_measured = -torque / c.azimuth_K1;
    c.wheel_unloading_measured = unloading;
    c.update_outputs(0.0, &mut NoLog).unwrap();
    c
}

#[test]
fn commands_split_the_demand_at_110_and_220_n_m() {
    for (tau, wheel) in [(50.0, 50.0), (165.0, 55.0), (-165.0, -55.0), (300.0, 0.0)] {
        let c = controller_with_demand(tau, false);
        assert!((c.azimuth_torque_demand - tau).abs() < 1e-6, "{} vs {tau}", c.azimuth_torque_demand);
        assert!((c.wheel_torque_command - wheel).abs() < 1e-6, "tau {tau}: wheel {}", c.wheel_torque_command);
        assert!((c.wheel_torque_command + c.fan_torque_command - c.azimuth_torque_demand).abs() < 1e-9);
    }
    // wheel-only demand: fans off, wheel voltage has the demand's sign
    let c = controller_with_demand(50.0, false);
    assert_eq!((c.fan1_speed_setpoint, c.fan2_speed_setpoint), (0.0, 0.0));
    assert!(c.wheel_voltage_command != 0.0);
    // fan-only demand: one fan pushes faster than the 120 rpm minimum
    let c = controller_with_demand(1000.0, false);
    assert!(c.fan1_speed_setpoint > 120.0 * std::f64::consts::PI / 30.0);
}

#[test]
fn while_the_wheel_unloads_the_fans_take_everything() {
    let c = controller_with_demand(50.0, true);
    assert_eq!(c.wheel_torque_command, 0.0);
    assert_eq!(c.wheel_voltage_command, 0.0);
    assert!((c.fan_torque_command - 50.0).abs() < 1e-6);
}
