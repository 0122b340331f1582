//! Logging: categories, loggingOn, fmi2SetDebugLogging, and what reaches the callback.

mod model;

use model::*;

#[test]
fn logging_off_suppresses_log_calls_but_not_errors() {
    let mut f = Fmu::with_logging("quiet", false);
    f.init(0.0, None);
    assert_eq!(f.set_real(vr::U, 1.0), fmi2OK);
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
    assert_eq!(f.log.count_category("logCalls"), 0, "{}", f.log.dump());
    assert_eq!(f.log.count_category("logEvents"), 0, "{}", f.log.dump());
    // Errors are still reported.
    assert_eq!(f.set_real(vr::U, 9.0), fmi2Error);
    let e = f.log.expect(fmi2Error, &["fmi2SetReal", "u = 9.0"]);
    assert_eq!(e.category, "logStatusError");
    assert_eq!(e.instance, "quiet");
    // Discard is reported too (logStatusWarning is on from instantiation).
    assert_eq!(f.set_integer(vr::MODE, MODE_DISCARD), fmi2OK);
    assert_eq!(f.do_step(0.1, 0.1), fmi2Discard);
    let e = f.log.expect(fmi2Discard, &["magic mode 13"]);
    assert_eq!(e.category, "logStatusWarning");
}

#[test]
fn logging_on_at_instantiation_emits_log_calls_and_log_events() {
    let mut f = Fmu::with_logging("loud", true);
    f.init(0.0, None);
    assert_eq!(f.set_real(vr::U, 1.0), fmi2OK);
    let e = f.log.expect(fmi2OK, &["fmi2SetReal", "values = [1.0]"]);
    assert_eq!(e.category, "logCalls");
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
    let e = f.log.expect(fmi2OK, &["fmi2DoStep(t = 0, h = 0.1)"]);
    assert_eq!(e.category, "logCalls");
    let e = f.log.expect(fmi2OK, &["stepped to t = 0.1"]);
    assert_eq!(e.category, "logEvents");
    assert!(f.log.all().iter().all(|e| e.instance == "loud"));
}

#[test]
fn set_debug_logging_true_with_zero_categories_enables_all() {
    let mut f = Fmu::with_logging("a", false);
    f.init(0.0, None);
    assert_eq!(f.set_debug_logging(true, &[]), fmi2OK);
    assert_eq!(f.set_real(vr::U, 1.0), fmi2OK);
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
    assert!(f.log.count_category("logCalls") >= 2, "{}", f.log.dump());
    assert_eq!(f.log.count_category("logEvents"), 1, "{}", f.log.dump());
}

#[test]
fn set_debug_logging_false_with_zero_categories_disables_debug_categories_only() {
    let mut f = Fmu::with_logging("a", true);
    f.init(0.0, None);
    assert_eq!(f.set_debug_logging(false, &[]), fmi2OK);
    f.log.clear();
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
    assert_eq!(f.log.count_category("logCalls"), 0, "{}", f.log.dump());
    assert_eq!(f.log.count_category("logEvents"), 0, "{}", f.log.dump());
    // errors still reach the logger
    assert_eq!(f.set_real(vr::U, 99.0), fmi2Error);
    assert_eq!(f.log.all().len(), 1, "{}", f.log.dump());
    assert_eq!(f.log.expect(fmi2Error, &["u = 99.0"]).category, "logStatusError");
}

#[test]
fn enabling_only_log_calls_emits_calls_but_not_events() {
    let mut f = Fmu::with_logging("a", false);
    f.init(0.0, None);
    assert_eq!(f.set_debug_logging(true, &["logCalls"]), fmi2OK);
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
    f.log.expect(fmi2OK, &["fmi2DoStep"]);
    assert_eq!(f.log.count_category("logEvents"), 0, "{}", f.log.dump());
    // And switching it off again.
    assert_eq!(f.set_debug_logging(false, &["logCalls"]), fmi2OK);
    f.log.clear();
    assert_eq!(f.do_step(0.1, 0.1), fmi2OK);
    assert_eq!(f.log.count_category("logCalls"), 0, "{}", f.log.dump());
}

#[test]
fn enabling_only_log_events_emits_model_events() {
    let mut f = Fmu::with_logging("a", false);
    f.init(0.0, None);
    assert_eq!(f.set_debug_logging(true, &["logEvents"]), fmi2OK);
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
    let e = f.log.expect(fmi2OK, &["stepped to t = 0.1"]);
    assert_eq!(e.category, "logEvents");
    assert_eq!(f.log.count_category("logCalls"), 0, "{}", f.log.dump());
}

#[test]
fn unknown_log_category_is_error_naming_it_and_changes_nothing() {
    let mut f = Fmu::with_logging("a", false);
    f.init(0.0, None);
    assert_eq!(f.set_debug_logging(true, &["logCalls", "logBogus"]), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetDebugLogging", "unknown log category", "\"logBogus\"", "logCalls"]);
    // logCalls was not switched on by the rejected call.
    f.log.clear();
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
    assert_eq!(f.log.count_category("logCalls"), 0, "{}", f.log.dump());
}

#[test]
fn set_debug_logging_with_null_categories_and_n_greater_than_zero_is_error() {
    let f = Fmu::new("a");
    let s = unsafe { api::fmi2SetDebugLogging(f.c, 1, 2, std::ptr::null()) };
    assert_eq!(s, fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetDebugLogging", "NULL"]);
}

#[test]
fn set_debug_logging_is_allowed_in_every_state_but_fatal() {
    let mut f = Fmu::new("a");
    assert_eq!(f.set_debug_logging(true, &[]), fmi2OK);
    assert_eq!(f.enter_init(), fmi2OK);
    assert_eq!(f.set_debug_logging(true, &["logCalls"]), fmi2OK);
    assert_eq!(f.exit_init(), fmi2OK);
    assert_eq!(f.set_debug_logging(false, &["logEvents"]), fmi2OK);
    assert_eq!(f.terminate(), fmi2OK);
    assert_eq!(f.set_debug_logging(true, &[]), fmi2OK);
}

#[test]
fn percent_sign_in_logged_message_is_spelled_out_for_printf_style_loggers() {
    // The message is passed as the printf format string of the variadic logger: a literal '%'
    // would be read as a conversion. The model's event message includes the label.
    let mut f = Fmu::new("a");
    assert_eq!(f.set_strings(&[vr::LABEL], &["100% done %s%n"]), fmi2OK);
    f.init(0.0, None);
    assert_eq!(f.set_debug_logging(true, &["logEvents"]), fmi2OK);
    assert_eq!(f.do_step(0.0, 0.1), fmi2OK);
    let e = f.log.expect(fmi2OK, &["stepped to t = 0.1", "100 percent done"]);
    assert!(!e.message.contains('%'), "{e:?}");
    // The value itself is unchanged.
    assert_eq!(f.get_strings(&[vr::LABEL]).1[0].as_deref(), Some("100% done %s%n"));
}
