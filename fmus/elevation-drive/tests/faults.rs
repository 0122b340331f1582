//! The fault input through the FMI entry points: a lost motor halves the torque and the power
//! the drive gives for the same current.

use fmi_export::ffi::fmi2Status::*;
use fmi_export::testing::Harness;
use ElevationDrive::ElevationDrive as Model;

fn started() -> Harness<Model> {
    let mut f = Harness::new(ElevationDrive::__fmi2_export::table());
    f.init(0.0);
    f
}

#[test]
fn a_lost_motor_leaves_half_the_torque_and_power() {
    let p = drives::ElevationDriveParams::default();
    let m = p.motor;
    let (mut two, mut one) = (started(), started());
    assert_eq!(one.set_debug_logging(true), fmi2OK);
    assert_eq!(one.set_integer("lost_motors", 1), fmi2OK);
    // a load of 3/4 of the two motors' stall torque n K_G K_m V/R, against the motors
    let stall_two = 2.0 * p.gear_ratio * m.torque_constant * 48.0 / m.resistance;
    for f in [&mut two, &mut one] {
        assert_eq!(f.set_real("voltage", 48.0), fmi2OK);
        assert_eq!(f.set_real("disturbance_torque", -0.75 * stall_two), fmi2OK);
    }
    let mut t = 0.0;
    for _ in 0..200 {
        assert_eq!(two.do_step(t, 0.5), fmi2OK);
        assert_eq!(one.do_step(t, 0.5), fmi2OK, "{}", one.log_text());
        t += 0.5;
    }
    // steady state: two motors lift the load, the one left is back-driven
    assert!(two.real("rate") > 0.0 && one.real("rate") < 0.0);
    for (f, n) in [(&mut two, 2.0), (&mut one, 1.0)] {
        let (v, i) = (f.real("applied_voltage"), f.real("current"));
        assert_eq!(f.real("electrical_power"), n * v * i);
    }
    assert!(one.log_text().contains("1 motor(s) lost"), "{}", one.log_text());
    // out of range: refused by name
    assert_eq!(one.set_integer("lost_motors", 9), fmi2Error);
    assert!(one.log_text().contains("lost_motors"), "{}", one.log_text());
}
