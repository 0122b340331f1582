//! Absurd but finite input through the FMI entry points: huge communication steps and corrupted
//! serialized states must give fmi2Discard / fmi2Error quickly, never abort, hang or fmi2Fatal.

use fmi_export::ffi::fmi2Status::*;
use fmi_export::testing::Harness;
use Tether::Tether as Model;

fn started() -> Harness<Model> {
    let mut f = Harness::new(Tether::__fmi2_export::table());
    f.init(0.0);
    f
}

#[test]
fn huge_steps_are_discarded_without_work_and_report_the_last_successful_time() {
    // 1e10 aborted the process (32 GB allocation), 1e6 ran for minutes, 1e300 panicked
    for h in [1e6, 1e10, 1e300, f64::MAX] {
        let mut f = started();
        assert_eq!(f.do_step(0.0, 0.1), fmi2OK, "{}", f.log_text());
        let z = f.real("altitude");
        assert_eq!(f.do_step(0.1, h), fmi2Discard, "h = {h}: {}", f.log_text());
        let log = f.log_text();
        assert!(log.contains("node sub-steps") && log.contains("at most"), "{log}");
        assert_eq!(f.last_successful_time(), (fmi2OK, 0.1));
        assert_eq!(f.terminated(), (fmi2OK, false));
        // outputs of the last good state stay readable
        assert_eq!(f.real("altitude"), z);
    }
}

#[test]
fn the_largest_step_named_in_the_discard_message_is_accepted() {
    let mut f = started();
    let st = f.get_state();
    assert_eq!(f.do_step(0.0, 1e3), fmi2Discard);
    let log = f.log_text();
    let at = log.find("at most ").expect(&log) + "at most ".len();
    let max: f64 = log[at..].split(' ').next().unwrap().parse().unwrap();
    assert!(max > 100.0 && max < 1e3, "{max}");
    assert_eq!(f.set_state(st), fmi2OK);
    assert_eq!(f.do_step(0.0, 0.5 * max), fmi2OK, "{}", f.log_text());
    f.free_state(st);
}

#[test]
fn corrupted_serialized_states_are_refused_naming_the_variable() {
    let mut f = Harness::new(Tether::__fmi2_export::table());
    assert_eq!(f.set_real("max_substep", 0.0061234), fmi2OK);
    f.init(0.0);
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
    let st = f.get_state();
    let blob = f.serialize(st);
    f.free_state(st);
    let find = |pat: &[u8]| (8..blob.len() - pat.len()).find(|&i| &blob[i..i + pat.len()] == pat).unwrap();
    // element_count follows the 4-byte mode right after the 8-byte tag
    assert_eq!(i32::from_le_bytes(blob[12..16].try_into().unwrap()), 50);
    let sub = find(&0.0061234f64.to_le_bytes());
    let cases: Vec<(usize, Vec<u8>, &str)> = vec![
        (sub, f64::NAN.to_le_bytes().to_vec(), "`max_substep` = NaN"),
        (sub, 5e-324f64.to_le_bytes().to_vec(), "fmi2DoStep"), // in range: accepted, then the step is bounded
        (sub, 1e9f64.to_le_bytes().to_vec(), "`max_substep` = 1000000000"),
        (12, 1_000_000i32.to_le_bytes().to_vec(), "`element_count` = 1000000"),
        (12, 40i32.to_le_bytes().to_vec(), "dynamic_state has 309 values"),
    ];
    for (at, bytes, needle) in cases {
        let mut b = blob.clone();
        b[at..at + bytes.len()].copy_from_slice(&bytes);
        f.clear_log();
        let (s, st) = f.deserialize(&b);
        if needle == "fmi2DoStep" {
            assert_eq!(s, fmi2OK, "{}", f.log_text());
            assert_eq!(f.set_state(st), fmi2OK);
            assert_eq!(f.do_step(0.1, 0.1), fmi2Discard, "{}", f.log_text());
            assert!(f.log_text().contains("node sub-steps"), "{}", f.log_text());
            f.free_state(st);
        } else {
            assert_eq!(s, fmi2Error, "{needle}: {}", f.log_text());
            assert!(f.log_text().contains(needle), "{needle}: {}", f.log_text());
        }
    }
}
