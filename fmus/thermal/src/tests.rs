//! The test that reads the Thermal FMU's internal state (the restored solver state), which no
//! output shows; the rest are in tests/model.rs.

/// Refused states, built by corrupting the internal state.
mod robustness {
    use crate::*;
    use fmi_export::NoLog;

    fn small() -> Thermal {
        Thermal { n_elements: 60, ..Thermal::default() }
    }

    /// A restored state that does not fit the model its parameters build would make the next
    /// step or output read index out of bounds (a panic, fmi2Fatal): it is refused on restore,
    /// naming what does not fit.
    // In src/: corrupts the internal solver state, which the public fields cannot reach.
    #[test]
    fn restored_states_that_do_not_fit_the_model_are_refused() {
        let mut m = small();
        m.initialize(0.0, &mut NoLog).unwrap();
        m.do_step(0.0, 60.0, &mut NoLog).unwrap();
        assert_eq!(m.validate_state(), Ok(()));
        let refused = |f: &dyn Fn(&mut Thermal), what: &str| {
            let mut r = m.clone();
            f(&mut r);
            match r.validate_state() {
                Err(ModelError::Error(msg)) => assert!(msg.contains("restored state") && msg.contains(what), "{msg}"),
                other => panic!("{what}: {other:?}"),
            }
        };
        refused(&|r| r.state.as_mut().unwrap().x.truncate(10), "10 unknowns, the model has");
        refused(&|r| r.state.as_mut().unwrap().x[0] = f64::NAN, "unknown 0 = NaN");
        refused(&|r| r.state.as_mut().unwrap().x[1] = -5.0, "unknown 1 = -5");
        refused(
            &|r| {
                let s = r.state.as_mut().unwrap();
                s.prev = s.prev[..3].into()
            },
            "previous internal step has 3 unknowns",
        );
        refused(
            &|r| std::sync::Arc::make_mut(r.state.as_mut().unwrap().jac.as_mut().unwrap()).x.truncate(7),
            "Jacobian linearisation point with 7",
        );
        refused(&|r| r.membrane_volume_used = 1e300, "membrane volume 1000000");
        refused(&|r| r.usable_inputs.as_mut().unwrap().p_air = f64::INFINITY, "held inputs");
    }
}
