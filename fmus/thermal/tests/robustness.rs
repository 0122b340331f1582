//! Bounded work per FMI call through the FMI entry points: meshes beyond the largest one that
//! initialises within the bound are refused, and communication steps whose work would exceed the
//! bound are discarded at once with fmi2LastSuccessfulTime at the step's start.

use fmi_export::ffi::fmi2Status::*;
use fmi_export::testing::Harness;
use Thermal::Thermal as Model;

fn instance() -> Harness<Model> {
    Harness::new(Thermal::__fmi2_export::table())
}

/// The declared range ends at 19 200 elements (the largest mesh whose initialisation fits the
/// bound with the structured solver), and a larger value is refused by fmi2SetInteger naming the
/// variable, before any work.
#[test]
fn meshes_beyond_the_bounded_initialisation_are_refused() {
    let mut f = instance();
    assert_eq!(f.set_integer("n_elements", 20_000), fmi2Error);
    let log = f.log_text();
    assert!(log.contains("n_elements") && log.contains("20000") && log.contains("19200"), "{log}");
    f.clear_log();
    assert_eq!(f.set_integer("n_elements", 19_200), fmi2OK, "{}", f.log_text());
}

/// At 600 target elements with 0.01 s internal steps (≈ 0.4 estimated CPU-ms each with the
/// structured solver, `Model::substep_cost`), a 60 s step needs 6000 of them, ≈ 2.5 s of CPU, and
/// a step of 1e6 s more than the 10 000 allowed per call: discarded at once naming the bound and
/// the largest step that fits, fmi2LastSuccessfulTime at the step's start, the outputs those of
/// the last good state, and, with the state restored, a step that fits works.
#[test]
fn a_step_over_the_work_bound_is_discarded_with_the_last_successful_time() {
    let mut f = instance();
    assert_eq!(f.set_integer("n_elements", 600), fmi2OK);
    assert_eq!(f.set_real("max_substep", 0.01), fmi2OK);
    f.init(0.0);
    assert_eq!(f.do_step(0.0, 0.02), fmi2OK, "{}", f.log_text());
    let t_gas = f.real("gas_temperature");
    let good = f.get_state();
    f.clear_log();
    for (h, why) in [(60.0, "CPU seconds of work"), (1e6, "more than the bound of 10000 per call")] {
        assert_eq!(f.do_step(0.02, h), fmi2Discard, "h = {h}: {}", f.log_text());
        let log = f.log_text();
        assert!(log.contains("internal steps") && log.contains(why) && log.contains("at most"), "{log}");
        assert_eq!(f.last_successful_time(), (fmi2OK, 0.02));
        assert_eq!(f.terminated(), (fmi2OK, false));
        assert_eq!(f.real("gas_temperature"), t_gas);
        // after fmi2Discard the importer restores a state (or ends the run)
        assert_eq!(f.set_state(good), fmi2OK, "{}", f.log_text());
        f.clear_log();
    }
    assert_eq!(f.do_step(0.02, 0.05), fmi2OK, "{}", f.log_text());
    assert!(f.real("gas_temperature").is_finite());
}

/// In initialization mode an fmi2Get* of computed values runs the initialisation (mesh and
/// equilibrium); reading back parameters and inputs does not: with an input the model cannot
/// use, the parameter reads answer fmi2OK with the values set, the output read runs the
/// initialisation, which warns naming the input and falls back to the start values.
#[test]
fn reading_parameters_in_initialization_mode_does_not_initialise() {
    let mut f = instance();
    assert_eq!(f.set_integer("n_elements", 60), fmi2OK);
    assert_eq!(f.setup(0.0, None), fmi2OK);
    assert_eq!(f.enter_init(), fmi2OK);
    assert_eq!(f.set_real("helium_mass", 12_000.0), fmi2OK);
    assert_eq!(f.set_real("air_pressure", 0.0), fmi2OK);
    f.clear_log();
    assert_eq!(f.get_real("helium_mass"), (fmi2OK, 12_000.0));
    assert_eq!(f.get_real("air_pressure"), (fmi2OK, 0.0));
    assert_eq!(f.log_text(), "", "no initialisation ran");
    let (status, t_gas) = f.get_real("gas_temperature");
    assert_eq!(status, fmi2OK);
    assert!(t_gas > 200.0 && t_gas < 400.0, "{t_gas}");
    let log = f.log_text();
    assert!(log.contains("air_pressure = 0") && log.contains("start values"), "{log}");
}
