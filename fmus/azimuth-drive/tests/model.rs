//! The AzimuthDrive model through its FmuModel trait (no FFI): interface, modes, state save/restore.

use fmi_export::{FmuModel, FmuVariables, NoLog};
use AzimuthDrive::AzimuthDrive as Model;

/// The drive at azimuth 0: where these tests start (the start values are the midsummer-noon
/// operating point instead).
fn at_zero_azimuth() -> Model {
    let mut m = Model::default();
    m.initial_azimuth = 0.0;
    m
}

fn init(mode: i32) -> Model {
    let mut m = at_zero_azimuth();
    m.mode = mode;
    m.initialize(0.0, &mut NoLog).unwrap();
    m
}

fn run(m: &mut Model, t0: f64, t: f64, h: f64) -> f64 {
    let n = (t / h).round() as usize;
    let mut time = t0;
    for _ in 0..n {
        m.do_step(time, h, &mut NoLog).unwrap();
        time += h;
    }
    time
}

#[test]
fn interface_of_issue_6() {
    let vars = Model::variables();
    let find = |n: &str| vars.iter().find(|v| v.meta.name == n).unwrap_or_else(|| panic!("{n} missing"));
    use fmi_export::model_description::Causality;
    for n in ["torque_demand", "disturbance_torque"] {
        assert_eq!(find(n).meta.causality, Causality::Input, "{n}");
    }
    for n in ["mode", "inertia", "initial_azimuth", "initial_rate"] {
        assert_eq!(find(n).meta.causality, Causality::Parameter, "{n}");
    }
    for n in [
        "azimuth",
        "azimuth_rate",
        "applied_torque",
        "wheel_speed",
        "wheel_momentum",
        "wheel_unloading",
        "fan1_speed",
        "fan2_speed",
        "fan1_thrust",
        "fan2_thrust",
        "wheel_power",
        "fan1_power",
        "fan2_power",
        "total_power",
        "energy",
    ] {
        assert_eq!(find(n).meta.causality, Causality::Output, "{n}");
    }
    // the states the controller reads have no direct feedthrough (no algebraic loop)
    for n in ["azimuth", "azimuth_rate", "wheel_speed"] {
        assert_eq!(find(n).meta.dependencies.as_deref(), Some(&[][..]), "{n}");
    }
    assert_eq!(at_zero_azimuth().inertia, 3.21e7);
}

#[test]
fn pure_torque_mode_applies_the_demand() {
    let mut m = init(0);
    m.torque_demand = 1.0e6;
    let t = run(&mut m, 0.0, 10.0, 0.1);
    m.update_outputs(t, &mut NoLog).unwrap();
    let expect = 1.0e6 / 3.21e7 * 100.0 / 2.0;
    assert!((m.azimuth - expect).abs() < 1e-12 * expect, "{} vs {expect}", m.azimuth);
    assert_eq!(m.applied_torque, 1.0e6);
    assert_eq!((m.wheel_speed, m.total_power, m.energy), (0.0, 0.0, 0.0));
}

#[test]
fn bad_mode_is_rejected() {
    let mut m = at_zero_azimuth();
    m.mode = 2;
    assert!(m.initialize(0.0, &mut NoLog).is_err());
}

#[test]
fn fans_and_wheel_outputs() {
    let mut m = init(1);
    m.torque_demand = 500.0;
    run(&mut m, 0.0, 3.0, 0.05);
    assert!((m.applied_torque - 500.0).abs() < 0.5, "{}", m.applied_torque);
    assert!((m.fan1_thrust * 32.5 - 500.0).abs() < 0.5 && m.fan2_thrust == 0.0);
    assert!(m.fan1_power > 0.0 && m.fan2_power == 0.0);
    assert!((m.total_power - (m.wheel_power + m.fan1_power + m.fan2_power)).abs() < 1e-9);
    assert!(m.energy > 0.0);
}

#[test]
fn save_restore_reproduces_bit_for_bit() {
    let mut a = init(1);
    a.torque_demand = 100.0;
    let t = run(&mut a, 0.0, 48.0, 0.1); // just before the wheel saturates
    let saved = bincode::serialize(&a).unwrap();
    let mut b: Model = bincode::deserialize(&saved).unwrap();
    for m in [&mut a, &mut b] {
        m.torque_demand = 150.0;
        run(m, t, 20.0, 0.1);
    }
    assert!(a.unload_count == 1, "the continuation crosses an unloading event");
    assert_eq!(bincode::serialize(&a).unwrap(), bincode::serialize(&b).unwrap());
    // and the restored copy did not share anything with the original
    let mut c: Model = bincode::deserialize(&saved).unwrap();
    c.torque_demand = 150.0;
    run(&mut c, t, 20.0, 0.1);
    assert_eq!(c.azimuth.to_bits(), a.azimuth.to_bits());
    assert_eq!(c.energy.to_bits(), a.energy.to_bits());
}

/// The generated adapter (`maps_to`): the default variables give the physics defaults, and every
/// Real parameter reaches its own place in `AzimuthDriveParams` (a perturbed parameter changes
/// the physics parameters, and no two parameters land in the same place).
#[test]
fn every_real_parameter_maps_to_its_own_physics_field() {
    use fmi_export::model::Field;
    use fmi_export::model_description::Causality;
    let defaults = drives::AzimuthDriveParams::default();
    assert_eq!(at_zero_azimuth().params().unwrap(), defaults);
    let mut seen: Vec<(String, drives::AzimuthDriveParams)> = Vec::new();
    for v in Model::variables() {
        let Field::Real(get) = v.field else { continue };
        // the initial state is no physics parameter
        if v.meta.causality != Causality::Parameter || v.meta.name.starts_with("initial_") {
            continue;
        }
        let mut m = at_zero_azimuth();
        let x = get(&mut m);
        *x = *x * 1.5 + 0.25;
        let p = m.mapped_params();
        assert_ne!(p, defaults, "{} reaches no physics field", v.meta.name);
        for (other, q) in &seen {
            assert_ne!(&p, q, "{} and {other} set the same physics field", v.meta.name);
        }
        seen.push((v.meta.name.clone(), p));
    }
    assert_eq!(seen.len(), 38, "the 38 mapped parameters");
}
