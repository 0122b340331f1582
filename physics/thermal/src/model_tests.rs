//! Tests of the whole model: equilibrium, transients, energy conservation, the valve regimes.

use crate::props::*;
use crate::*;
use std::f64::consts::PI;

fn small() -> Config {
    Config { n_elements: 200, ..Config::default() }
}
fn hot() -> Inputs {
    Inputs {
        direct: 1163.25,
        diffuse: 26.34,
        reflected: 17.42,
        t_air: 267.5,
        p_air: 46776.0,
        rh: 1.0,
        wind: 0.0,
        t_ground: 309.82,
        ..Inputs::default()
    }
}

#[test]
fn equilibrium_and_transient_conserve_energy() {
    let cfg = Config { max_substep: 60.0, ..small() };
    let inp = hot();
    let (m, s, mut ws) = build_at_equilibrium(&cfg, &inp).unwrap();
    let o = m.outputs(&inp, &s);
    assert!(o.t_gas > inp.t_air, "{o:?}");
    // constant inputs: the equilibrium is a fixed point of the step
    let s2 = m.advance(&mut ws, &inp, &s, 600.0).unwrap();
    let o2 = m.outputs(&inp, &s2);
    assert!((o2.t_gas - o.t_gas).abs() < 1e-3, "{} {}", o.t_gas, o2.t_gas);
    // sunset: switch the Sun off and cool for an hour — energy conserved
    let night = Inputs { direct: 0.0, diffuse: 0.0, reflected: 0.0, t_ground: 280.0, ..inp };
    let s3 = m.advance(&mut ws, &night, &s2, 3600.0).unwrap();
    let rel = s3.ledger.relative_residual();
    assert!(rel < 1e-6, "energy residual {rel}: {:?}", s3.ledger);
    assert!(m.outputs(&night, &s3).t_gas < o.t_gas - 1.0);
}

/// Equilibrium robustness: converges from the uniform start (air temperature) for a grid of
/// physical inputs, for a membrane placed near the bottom (1 %, the empty-ballonet geometry
/// of the initialisation that used to fail) and at 15 % of the volume, with a consistent
/// regime: holding air ⇒ m_b > 0 and p = p_crit; empty ⇒ p ≥ p_crit.
#[test]
fn equilibrium_converges_over_a_grid_of_inputs() {
    let va = 4.0 / 3.0 * PI * 32.5f64.powi(3);
    let full = !cfg!(debug_assertions);
    for (mhe, vbf) in [(12_000.0, 0.01), (13_368.0, 0.15)] {
        let cfg = Config { n_elements: if full { 150 } else { 80 }, helium_mass: mhe, ..Config::default() };
        let m = Model::new(&cfg, vbf * va);
        let e = 45f64.to_radians();
        let (mut n_empty, mut n_full, mut n_boundary) = (0, 0, 0);
        // debug builds: the grid corners and a middle point; release (the heavy check,
        // `cargo test --release -p thermal-physics equilibrium_converges`): 5 × 5 × 4 points
        let irr: &[f64] = if full { &[0.0, 350.0, 700.0, 1050.0, 1400.0] } else { &[0.0, 1400.0] };
        let tair: &[f64] = if full { &[220.0, 240.0, 260.0, 280.0, 300.0] } else { &[220.0, 300.0] };
        let winds: &[f64] = if full {
            &[0.0, 20.0, 40.0, 60.0]
        } else if vbf < 0.1 {
            &[0.0, 60.0]
        } else {
            &[30.0]
        };
        let mut cases = 0;
        for &direct in irr {
            for &t_air in tair {
                for &wind in winds {
                    cases += 1;
                    let inp = Inputs {
                        direct,
                        diffuse: direct * 0.03,
                        reflected: direct * 0.02,
                        ground: [-e.cos(), 0.0, -e.sin()],
                        t_air,
                        wind,
                        ..Inputs::default()
                    };
                    let mut ws = Workspace::default();
                    let s = m
                        .equilibrium(&mut ws, &inp, None)
                        .unwrap_or_else(|err| panic!("{direct} W/m2, {t_air} K, {wind} m/s: {err}"));
                    let o = m.outputs(&inp, &s);
                    let pc = inp.p_air + cfg.required_superpressure;
                    if s.empty {
                        n_empty += 1;
                        n_boundary += ws.equilibrium_on_boundary as usize;
                        assert!(o.pressure >= pc - 1e-3 || ws.equilibrium_on_boundary, "{o:?}");
                    } else {
                        n_full += 1;
                        assert!(o.ballonet_mass >= 0.0 && (o.pressure - pc).abs() < 1e-3, "{o:?}");
                    }
                    assert!(s.x.iter().all(|t| t.is_finite()));
                    if direct > 0.0 {
                        assert!(o.cell_max > t_air, "{o:?}");
                    }
                }
            }
        }
        assert_eq!(n_empty + n_full, cases);
        println!("m_He {mhe} kg, membrane {vbf}: {cases} equilibria, {n_full} holding air, {n_empty} empty ({n_boundary} on the regime boundary)");
    }
}

/// Valve behaviour (5.2.6.2, 5.6): from a night equilibrium with a small ballonet the Sun
/// comes out for 1.5 h (the gas expands, air leaves, the ballonet empties), then sets (the gas
/// cools, the pressure falls to p_crit, the ballonet refills). The ballonet mass must be
/// monotone through both transitions (one sign change of dm/dt in all: no chattering), the
/// regime must switch exactly twice, and the pressure must stay in the constraint band.
#[test]
fn ballonet_empties_and_refills_without_chattering() {
    let va = 4.0 / 3.0 * PI * 32.5f64.powi(3);
    let night = Inputs { t_air: 255.0, ..Inputs::default() };
    let pc = night.p_air + 1430.0;
    // helium for a ballonet of ~4 % of the volume at the night equilibrium
    let probe = Config { n_elements: 80, ..Config::default() };
    let (m0, s0, _) = build_at_equilibrium(&probe, &night).unwrap();
    let vg0 = va - m0.outputs(&night, &s0).ballonet_volume;
    let cfg = Config {
        n_elements: 80,
        helium_mass: probe.helium_mass * 0.96 * va / vg0,
        max_substep: 30.0,
        ..Config::default()
    };
    let (m, mut s, mut ws) = build_at_equilibrium(&cfg, &night).unwrap();
    assert!(!s.empty);
    let sun = Inputs { direct: 400.0, diffuse: 30.0, reflected: 20.0, ground: [-0.5, 0.0, -0.866], ..night };
    let allow = allowable_super_pressure(317_600.0, 4.0, 32.5);
    let (mut masses, mut toggles, mut prev_empty) = (vec![m.outputs(&night, &s).ballonet_mass], 0, s.empty);
    for k in 0..300 {
        let inp = if k < 90 { sun } else { night };
        s = m.advance(&mut ws, &inp, &s, 60.0).unwrap();
        let o = m.outputs(&inp, &s);
        masses.push(o.ballonet_mass);
        toggles += (s.empty != prev_empty) as usize;
        prev_empty = s.empty;
        if s.empty {
            assert!(o.pressure >= pc - 0.01, "empty below p_crit: {o:?}");
        } else {
            assert!(o.superpressure > 1430.0 - 300.0, "{k}: {o:?}");
        }
        assert!(o.superpressure < allow, "{o:?}");
    }
    let signs: Vec<f64> = masses.windows(2).map(|w| w[1] - w[0]).filter(|d| d.abs() > 1e-6).map(f64::signum).collect();
    let changes = signs.windows(2).filter(|w| w[0] != w[1]).count();
    assert_eq!(toggles, 2, "regime switches");
    assert_eq!(changes, 1, "sign changes of dm/dt: {signs:?}");
    assert!(signs[0] < 0.0 && *signs.last().unwrap() > 0.0);
    assert!(s.ledger.relative_residual() < 1e-6);
}

/// The solver workspace is a cache: a step from a state gives the same bits whether the workspace
/// holds the factorisation the state records (kept across steps, as the FMU does), holds another
/// one, or is empty (both rebuilt from the state's `JacKey`), with inputs that change every step
/// as at sunrise.
#[test]
fn kept_and_fresh_workspaces_give_the_same_bits() {
    let cfg = Config { n_elements: 80, ..Config::default() };
    let night = Inputs { t_air: 255.0, ..Inputs::default() };
    let (m, s0, ws0) = build_at_equilibrium(&cfg, &night).unwrap();
    let inputs =
        |k: usize| Inputs { direct: 3.0 * k as f64, diffuse: 0.2 * k as f64, t_air: 255.0 + 0.01 * k as f64, ..night };
    let (mut kept, mut s_kept) = (ws0, s0.clone());
    let mut s_fresh = s0.clone();
    let mut other = Workspace::default();
    let (mut fresh_factorizations, kept0) = (0, kept.factorizations);
    for k in 0..12 {
        s_kept = m.advance(&mut kept, &inputs(k), &s_kept, 60.0).unwrap();
        // a fresh workspace every step, and one that holds a stale factorisation from elsewhere
        let mut fresh = Workspace::default();
        let a = m.advance(&mut fresh, &inputs(k), &s_fresh, 60.0).unwrap();
        fresh_factorizations += fresh.factorizations;
        let b = m.advance(&mut other, &inputs(k), &s_fresh, 60.0).unwrap();
        let _ = m.advance(&mut other, &inputs(k + 5), &a, 30.0).unwrap();
        assert_eq!(a, b);
        s_fresh = a;
        let bits = |s: &State| s.x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&s_kept), bits(&s_fresh), "step {k}");
    }
    // what keeping it saves: the fresh workspaces refactorise at every step
    let kept_factorizations = kept.factorizations - kept0;
    assert!(
        kept_factorizations * 4 < fresh_factorizations,
        "kept {kept_factorizations} vs fresh {fresh_factorizations}"
    );
}

/// Bounded work: a communication step needing more internal steps than the bound (1e10 s and
/// 1e300 s at 30 s) is refused at once, as are non-finite and negative steps; the state is
/// untouched and the next ordinary step works.
#[test]
fn huge_steps_are_refused_without_work() {
    let cfg = Config { n_elements: 60, ..Config::default() };
    let inp = Inputs::default();
    let (m, s, mut ws) = build_at_equilibrium(&cfg, &inp).unwrap();
    for h in [1e10, 1e300, f64::MAX, 30.0 * 10_001.0] {
        match m.advance(&mut ws, &inp, &s, h) {
            Err(ThermalError::WorkBound { bound, .. }) => assert_eq!(bound, 10_000),
            other => panic!("h = {h}: {other:?}"),
        }
        // refused before any internal step
        assert_eq!(ws.steps, 0, "h = {h}");
    }
    for h in [f64::NAN, f64::INFINITY, -1.0] {
        assert!(matches!(m.advance(&mut ws, &inp, &s, h), Err(ThermalError::InvalidStep { .. })), "h = {h}");
    }
    let s1 = m.advance(&mut ws, &inp, &s, 60.0).unwrap();
    assert!(s1.x.iter().all(|v| v.is_finite()));
    assert_eq!(ws.steps, 2);
}

/// The valve faults: from the night equilibrium, half an hour of morning Sun heats the gas. Regulating, the valve lets ballonet air out to hold p_air + Δp_req; stuck closed, the
/// ballonet air mass is fixed and the super-pressure rises above the regulated one; stuck open,
/// the air leaves towards p = p_air, the super-pressure falls below the regulated one and the
/// ballonet empties.
#[test]
fn a_stuck_valve_holds_the_air_mass_or_lets_the_super_pressure_go() {
    let cfg = small();
    // below the design altitude (52 kPa), so that the ballonet holds air
    let weak = Inputs { t_air: 255.0, p_air: 52_000.0, ..Inputs::default() };
    let sun = Inputs { direct: 400.0, diffuse: 30.0, reflected: 20.0, ground: [-0.5, 0.0, -0.866], ..weak };
    let (m, s0, _) = build_at_equilibrium(&cfg, &weak).unwrap();
    let o0 = m.outputs(&weak, &s0);
    assert!(o0.ballonet_mass > 0.0, "{o0:?}");
    assert!((o0.superpressure - cfg.required_superpressure).abs() < 1.0, "{o0:?}");
    let run = |valve: ValveState, h: f64| {
        let inp = Inputs { valve, ..sun };
        let mut ws = Workspace::default();
        let s = m.advance(&mut ws, &inp, &s0, h).unwrap();
        (m.outputs(&inp, &s), s.ledger.relative_residual())
    };
    let (reg, _) = run(ValveState::Regulating, 1800.0);
    let (closed, closed_residual) = run(ValveState::StuckClosed, 1800.0);
    let (open, open_residual) = run(ValveState::StuckOpen, 1800.0);
    // stuck open for 4 h: the ballonet vents completely; helium alone then sets the pressure
    let (open_long, _) = run(ValveState::StuckOpen, 4.0 * 3600.0);
    assert!(reg.ballonet_mass < o0.ballonet_mass, "regulating lets air out: {reg:?}");
    assert_eq!(closed.ballonet_mass, o0.ballonet_mass);
    assert_eq!(closed.valve_flow, 0.0);
    assert!(closed.superpressure > reg.superpressure + 10.0, "closed {closed:?} vs {reg:?}");
    assert!(open.ballonet_mass < reg.ballonet_mass, "open {open:?} vs {reg:?}");
    // the valve is undersized (thesis 5.6): 2300 Pa regulating, 3470 closed, 1520 open after 30 min
    assert!(open.superpressure < reg.superpressure - 500.0, "open {open:?} vs {reg:?}");
    assert_eq!(open_long.ballonet_mass, 0.0, "{open_long:?}");
    // the energy balance holds whatever the valve does
    assert!(closed_residual < 1e-6 && open_residual < 1e-6, "{closed_residual} {open_residual}");
}
