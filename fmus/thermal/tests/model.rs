//! Tests of the Thermal FMU's model through the `FmuModel` trait and its public fields.

/// The model through its `FmuModel` trait: equilibrium, state save/restore.
mod model {
    use fmi_export::testing::with;
    use fmi_export::{FmuModel, NoLog};
    use Thermal::Thermal;

    fn small() -> Thermal {
        with(Thermal::default(), |it| {
            it.n_elements = 150;
            it.max_substep = 60.0;
            it.helium_mass = 12_000.0;
        })
    }

    #[test]
    fn initialises_at_equilibrium_and_holds_it() {
        let mut m = small();
        m.initialize(0.0, &mut NoLog).unwrap();
        let t0 = m.gas_temperature;
        assert!((m.allowable_superpressure - 4886.15).abs() < 0.1);
        assert!(m.envelope_elements > 100);
        m.do_step(0.0, 600.0, &mut NoLog).unwrap();
        assert!((m.gas_temperature - t0).abs() < 1e-3, "{t0} {}", m.gas_temperature);
        // dark ISA: ballonet holds air at p_air + required super-pressure
        assert!(m.ballonet_air_mass > 0.0);
        assert!((m.superpressure - m.required_superpressure).abs() < 1.0, "{}", m.superpressure);
    }

    #[test]
    fn restored_state_continues_bit_for_bit() {
        // the shared workspace holds a later Jacobian when the saved state is restored: the
        // solver rebuilds the one recorded in the state, so the continuation is identical
        let mut m = with(small(), |it| {
            it.direct_normal_irradiance = 800.0;
        });
        m.initialize(0.0, &mut NoLog).unwrap();
        m.do_step(0.0, 120.0, &mut NoLog).unwrap();
        m.direct_normal_irradiance = 300.0;
        let saved = m.clone();
        let bytes = bincode::serialize(&m).unwrap();
        let run = |m: &mut Thermal| -> Vec<u64> {
            let mut out = vec![];
            for k in 0..4 {
                m.air_temperature = 249.15 + k as f64;
                m.do_step(120.0 + 60.0 * k as f64, 60.0, &mut NoLog).unwrap();
                out.extend(
                    [m.gas_temperature, m.superpressure, m.cell_temperature_max, m.ballonet_air_mass].map(f64::to_bits),
                );
            }
            out
        };
        let a = run(&mut m);
        let mut again = saved.clone();
        let b = run(&mut again);
        let mut fresh: Thermal = bincode::deserialize(&bytes).unwrap();
        let c = run(&mut fresh);
        assert_eq!(a, b);
        assert_eq!(a, c);
    }

    #[test]
    fn state_round_trip_reproduces_the_step() {
        let mut m = small();
        m.direct_normal_irradiance = 1000.0;
        m.initialize(0.0, &mut NoLog).unwrap();
        m.direct_normal_irradiance = 0.0;
        let bytes = bincode::serialize(&m).unwrap();
        let mut r: Thermal = bincode::deserialize(&bytes).unwrap();
        m.do_step(0.0, 300.0, &mut NoLog).unwrap();
        r.do_step(0.0, 300.0, &mut NoLog).unwrap();
        assert!((m.gas_temperature - r.gas_temperature).abs() < 1e-6);
        assert!(m.energy_residual_relative < 1e-6);
    }
}

/// Bounded work, unpropagated inputs, refused states, any initialisation sequence.
mod robustness {
    use fmi_export::testing::with;
    use fmi_export::{FmuModel, Log, ModelError, NoLog};
    use Thermal::Thermal;

    /// Records warnings.
    #[derive(Default)]
    struct Warnings(Vec<String>);
    impl Log for Warnings {
        fn event(&mut self, _msg: &str) {}
        fn warning(&mut self, msg: &str) {
            self.0.push(msg.to_string());
        }
    }

    fn small() -> Thermal {
        with(Thermal::default(), |it| {
            it.n_elements = 60;
        })
    }

    /// fmi2DoStep(1e10) and (1e300) never returned: now refused at once with fmi2Discard, the
    /// state untouched (the next ordinary step gives the bits of an instance that never saw it).
    #[test]
    fn huge_communication_steps_are_discarded_with_bounded_work() {
        let mut m = small();
        m.initialize(0.0, &mut NoLog).unwrap();
        let mut twin = m.clone();
        for h in [1e10, 1e300, f64::MAX] {
            match m.do_step(0.0, h, &mut NoLog) {
                Err(ModelError::Discard(msg)) => {
                    assert!(msg.contains("internal steps") && msg.contains("10000"), "{msg}")
                }
                Err(e) => panic!("h = {h}: {e:?}, not a discard"),
                Ok(()) => panic!("h = {h} accepted"),
            }
        }
        m.do_step(0.0, 60.0, &mut NoLog).unwrap();
        twin.do_step(0.0, 60.0, &mut NoLog).unwrap();
        assert_eq!(m.gas_temperature.to_bits(), twin.gas_temperature.to_bits());
        assert!(m.gas_temperature.is_finite() && m.superpressure.is_finite() && m.net_buoyancy.is_finite());
    }

    /// fmpy's simulate_ssp sets every connected input to 0 before the first propagation: the
    /// first step holds the initialisation's inputs with a warning naming the variable (and
    /// gives the bits of a step with those inputs); an input still unusable at the next step is
    /// an error naming variable and value; outputs stay finite throughout.
    #[test]
    fn unpropagated_zero_inputs_are_held_for_the_first_step_only() {
        let mut m = with(small(), |it| {
            it.direct_normal_irradiance = 500.0;
        });
        m.initialize(0.0, &mut NoLog).unwrap();
        let mut reference = m.clone();
        reference.do_step(0.0, 60.0, &mut NoLog).unwrap();
        for f in [
            &mut m.air_pressure,
            &mut m.air_temperature,
            &mut m.ground_temperature,
            &mut m.sun_body_z,
            &mut m.direct_normal_irradiance,
        ] {
            *f = 0.0;
        }
        m.update_outputs(0.0, &mut NoLog).unwrap();
        assert!(m.net_buoyancy.is_finite() && m.superpressure.is_finite(), "{} {}", m.net_buoyancy, m.superpressure);
        let mut log = Warnings::default();
        m.do_step(0.0, 60.0, &mut log).unwrap();
        assert_eq!(log.0.len(), 1, "{:?}", log.0);
        assert!(log.0[0].contains("air_pressure = 0"), "{:?}", log.0);
        assert_eq!(m.gas_temperature.to_bits(), reference.gas_temperature.to_bits());
        assert_eq!(m.cell_temperature_max.to_bits(), reference.cell_temperature_max.to_bits());
        match m.do_step(60.0, 60.0, &mut NoLog) {
            Err(ModelError::Error(msg)) => assert!(msg.contains("air_pressure = 0") && msg.contains("100 Pa"), "{msg}"),
            other => panic!("{:?}", other.map(|_| ())),
        }
        // propagated: usable again
        m.air_pressure = 47_181.0;
        m.air_temperature = 249.15;
        m.ground_temperature = 288.15;
        m.sun_body_z = 1.0;
        m.do_step(60.0, 60.0, &mut NoLog).unwrap();
        assert!(m.gas_temperature.is_finite());
    }

    /// A master may initialise before propagating its connections: an unusable input at
    /// initialisation is a warning naming it, the provisional equilibrium uses the declared start
    /// values, and the first step with usable inputs starts from the equilibrium a fresh
    /// initialisation at those inputs gives, bit for bit.
    #[test]
    fn unusable_inputs_at_initialisation_fall_back_and_the_first_step_re_solves() {
        let coupled = with(small(), |it| {
            it.direct_normal_irradiance = 500.0;
            it.air_temperature = 252.0;
        });
        let mut reference = coupled.clone();
        reference.initialize(0.0, &mut NoLog).unwrap();
        reference.do_step(0.0, 60.0, &mut NoLog).unwrap();
        for unusable in [
            with(small(), |it| {
                it.air_pressure = 0.0;
            }),
            with(small(), |it| {
                it.ground_body_x = 0.0;
                it.ground_body_y = 0.0;
                it.ground_body_z = 0.0;
            }),
        ] {
            let mut m = unusable;
            let mut log = Warnings::default();
            m.initialize(0.0, &mut log).unwrap();
            assert_eq!(log.0.len(), 1, "{:?}", log.0);
            assert!(log.0[0].contains("air_pressure = 0") || log.0[0].contains("ground_body"), "{:?}", log.0);
            assert!(m.gas_temperature.is_finite() && m.superpressure.is_finite());
            // the master now propagates: the environment of `coupled`
            m.air_pressure = coupled.air_pressure;
            m.air_temperature = coupled.air_temperature;
            m.direct_normal_irradiance = coupled.direct_normal_irradiance;
            (m.ground_body_x, m.ground_body_y, m.ground_body_z) =
                (coupled.ground_body_x, coupled.ground_body_y, coupled.ground_body_z);
            m.do_step(0.0, 60.0, &mut NoLog).unwrap();
            assert_eq!(m.gas_temperature.to_bits(), reference.gas_temperature.to_bits());
            assert_eq!(m.superpressure.to_bits(), reference.superpressure.to_bits());
            assert_eq!(m.cell_temperature_max.to_bits(), reference.cell_temperature_max.to_bits());
        }
    }

    /// Initialisation sweeps that reuse the mesh of an earlier sweep depend on the sweeps'
    /// history; the first step re-solves on a mesh built for its inputs, so two histories that
    /// end at the same inputs give the same step, equal to a single initialisation at them.
    #[test]
    fn the_first_step_does_not_depend_on_the_initialisation_sweeps() {
        let target = with(small(), |it| {
            it.direct_normal_irradiance = 700.0;
            it.air_temperature = 250.0;
        });
        let mut single = target.clone();
        single.initialize(0.0, &mut NoLog).unwrap();
        single.do_step(0.0, 60.0, &mut NoLog).unwrap();
        for history in [[0.0, 300.0], [900.0, 680.0]] {
            let mut m = small();
            for dni in history {
                m.direct_normal_irradiance = dni;
                m.initialize(0.0, &mut NoLog).unwrap();
            }
            m.direct_normal_irradiance = target.direct_normal_irradiance;
            m.air_temperature = target.air_temperature;
            m.initialize(0.0, &mut NoLog).unwrap();
            m.do_step(0.0, 60.0, &mut NoLog).unwrap();
            assert_eq!(m.gas_temperature.to_bits(), single.gas_temperature.to_bits(), "{history:?}");
            assert_eq!(m.envelope_temperature_max.to_bits(), single.envelope_temperature_max.to_bits());
        }
    }
}
