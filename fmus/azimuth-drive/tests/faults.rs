//! The fault inputs through the FMI entry points: a failed fan gives no thrust and draws no
//! power while the other fan follows the same law as in the fault-free run.

use fmi_export::ffi::fmi2Status::*;
use fmi_export::testing::Harness;
use AzimuthDrive::AzimuthDrive as Model;

fn started() -> Harness<Model> {
    let mut f = Harness::new(AzimuthDrive::__fmi2_export::table());
    f.init(0.0);
    f
}

#[test]
fn a_failed_fan_stops_while_the_other_follows_the_fault_free_law() {
    let (mut ok, mut faulty) = (started(), started());
    // 120 N m: both fans run, fan 1 pushing, fan 2 opposing at 120 rpm (Fig 4.36, 4.8.2.2)
    for f in [&mut ok, &mut faulty] {
        assert_eq!(f.set_real("torque_demand", 120.0), fmi2OK);
    }
    let mut t = 0.0;
    for _ in 0..200 {
        assert_eq!(ok.do_step(t, 0.01), fmi2OK);
        assert_eq!(faulty.do_step(t, 0.01), fmi2OK);
        t += 0.01;
    }
    assert!(faulty.real("fan2_power") > 0.0 && faulty.real("fan2_thrust") > 0.0);
    assert_eq!(faulty.set_debug_logging(true), fmi2OK);
    assert_eq!(faulty.set_boolean("fan2_failed", true), fmi2OK);
    for _ in 0..100 {
        assert_eq!(ok.do_step(t, 0.01), fmi2OK);
        assert_eq!(faulty.do_step(t, 0.01), fmi2OK, "{}", faulty.log_text());
        t += 0.01;
        assert_eq!((faulty.real("fan2_thrust"), faulty.real("fan2_power"), faulty.real("fan2_speed")), (0.0, 0.0, 0.0));
        for v in ["fan1_speed", "fan1_thrust", "fan1_power", "fan1_current"] {
            assert_eq!(faulty.real(v), ok.real(v), "{v}");
        }
    }
    assert!(ok.real("fan2_power") > 0.0);
    // the fans' power is fan 1's alone
    let fans = faulty.real("total_power") - faulty.real("wheel_power");
    assert_eq!(fans, ok.real("fan1_power"));
    assert!(faulty.log_text().contains("fan 2 failed: true"), "{}", faulty.log_text());
}
