//! The winch input through the FMI entry points: in static mode a length change gives the
//! shape of a tether built with that length; a change that leaves no tether is refused by name.

use fmi_export::ffi::fmi2Status::*;
use fmi_export::testing::Harness;
use Tether::Tether as Model;

fn started(length: f64) -> Harness<Model> {
    let mut f = Harness::new(Tether::__fmi2_export::table());
    assert_eq!(f.setup(0.0, None), fmi2OK);
    assert_eq!(f.set_integer("mode", 0), fmi2OK);
    assert_eq!(f.set_real("length", length), fmi2OK);
    assert_eq!(f.enter_init(), fmi2OK);
    assert_eq!(f.exit_init(), fmi2OK, "{}", f.log_text());
    f
}

#[test]
fn a_length_change_gives_the_shape_of_the_changed_tether() {
    let mut winch = started(6000.0);
    let z6000 = winch.real("altitude");
    assert_eq!(winch.set_real("length_change", -1000.0), fmi2OK);
    assert_eq!(winch.do_step(0.0, 1.0), fmi2OK, "{}", winch.log_text());
    let mut short = started(5000.0);
    for v in ["altitude", "tension_top", "inclination", "along_track"] {
        assert_eq!(winch.real(v), short.real(v), "{v}");
    }
    assert!(winch.real("altitude") < z6000 - 800.0, "{} vs {z6000}", winch.real("altitude"));
    // back to the full length: the first shape again
    assert_eq!(winch.set_real("length_change", 0.0), fmi2OK);
    assert_eq!(winch.do_step(1.0, 1.0), fmi2OK);
    assert_eq!(winch.real("altitude"), z6000);
    // no tether left: refused naming the input
    assert_eq!(winch.set_real("length_change", -6000.0), fmi2OK);
    assert_eq!(winch.do_step(2.0, 1.0), fmi2Discard);
    assert!(winch.log_text().contains("length_change = -6000 m"), "{}", winch.log_text());
}
