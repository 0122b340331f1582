//! Scenario events on the packaged FMUs: a time event changes a fault input exactly at its tick,
//! a run restored across the event repeats bit for bit, and each fault has its physical
//! consequence in a system (short windows; the full-day comparison is scripts/fault-studies.sh).

use aerostat_master::scenario::{Action, Event, Trigger};
use aerostat_master::{RunOptions, Simulation};
use integration_tests::{example, fmu_dir};

fn set_at(at: f64, variable: &str, value: &str) -> Event {
    Event {
        name: format!("{variable} = {value}"),
        origin: "faults.rs".into(),
        trigger: Trigger::At(at),
        action: Action::Set,
        variable: variable.into(),
        value: Some(value.into()),
    }
}

/// Rows (time first) of `ssd` from `start` to `stop` at `step` with `events` and `sets`.
fn rows(ssd: &str, start: f64, stop: f64, step: f64, sets: &[&str], events: Vec<Event>) -> (Simulation, Vec<Vec<f64>>) {
    let opts = RunOptions {
        start: Some(start),
        stop: Some(stop),
        step,
        sets: sets.iter().map(|s| s.to_string()).collect(),
        events,
        fmu_dir: fmu_dir(),
        ..Default::default()
    };
    let mut sim = Simulation::load(&example(ssd), &opts).unwrap();
    sim.initialize().unwrap();
    let (mut out, mut row) = (Vec::new(), Vec::new());
    sim.record(&mut row).unwrap();
    out.push(row.clone());
    while sim.step().unwrap() {
        sim.record(&mut row).unwrap();
        out.push(row.clone());
    }
    (sim, out)
}

fn col(sim: &Simulation, name: &str) -> usize {
    1 + sim.columns.iter().position(|c| c == name).unwrap_or_else(|| panic!("no column {name}"))
}

/// The sunrise slew of examples/azimuth-fans-wheel.ssd drives the fans from the start.
const FANS: &str = "azimuth-fans-wheel.ssd";

#[test]
fn a_fan_failing_at_its_tick_stops_and_the_run_restored_across_it_repeats_bit_for_bit() {
    let (base, ok) = rows(FANS, 0.0, 10.0, 0.05, &[], vec![]);
    // the fan that runs at 5 s fails then (boundary k = 100)
    let fan = if ok[100][col(&base, "AzimuthDrive.fan1_power")] > 0.0 { 1 } else { 2 };
    let (power, thrust) =
        (col(&base, &format!("AzimuthDrive.fan{fan}_power")), col(&base, &format!("AzimuthDrive.fan{fan}_thrust")));
    assert!(ok[100][power] > 0.0 && ok[100][thrust] > 0.0, "fan {fan} runs at 5 s: {} W", ok[100][power]);
    let event = || vec![set_at(5.0, &format!("AzimuthDrive.fan{fan}_failed"), "true")];
    let (sim, faulty) = rows(FANS, 0.0, 10.0, 0.05, &[], event());
    // up to the tick the runs are the same bit for bit; from the step starting at it the fan is stopped
    assert_eq!(faulty[..=100], ok[..=100]);
    for r in &faulty[101..] {
        assert_eq!((r[power], r[thrust]), (0.0, 0.0), "t = {}", r[0]);
    }
    assert!(ok[101][power] > 0.0);
    let fired: Vec<(u64, f64)> = sim.execution.fired_events().iter().map(|f| (f.step, f.time)).collect();
    assert_eq!(fired, [(100, 5.0)]);
    // saved at 4 s, run past the event, restored and run again: the same rows and firings
    let opts = RunOptions {
        start: Some(0.0),
        stop: Some(10.0),
        step: 0.05,
        events: event(),
        fmu_dir: fmu_dir(),
        ..Default::default()
    };
    let mut sim = Simulation::load(&example(FANS), &opts).unwrap();
    sim.initialize().unwrap();
    for _ in 0..80 {
        sim.step().unwrap();
    }
    let token = sim.save_state().unwrap();
    let run = |sim: &mut Simulation| {
        let (mut out, mut row) = (Vec::new(), Vec::new());
        while sim.step().unwrap() {
            sim.record(&mut row).unwrap();
            out.push(row.iter().map(|x| x.to_bits()).collect::<Vec<_>>());
        }
        out
    };
    let first = run(&mut sim);
    sim.restore_state(token).unwrap();
    assert!(sim.execution.fired_events().is_empty());
    assert_eq!(run(&mut sim), first);
    assert_eq!(sim.execution.fired_events().len(), 1);
    assert_eq!(
        first.iter().map(|r| r.iter().map(|&b| f64::from_bits(b)).collect::<Vec<_>>()).collect::<Vec<_>>(),
        faulty[81..]
    );
}

/// Thermal with Atmosphere and SolarArray (examples/thermal-midsummer.ssd, t = 0 at 00:00 UTC)
/// from 12:00 to 15:00 UTC at 60 s on a 300-element mesh.
fn afternoon(valve_fault: Option<&str>) -> Vec<(f64, f64, f64)> {
    let events = valve_fault.map(|v| vec![set_at(43_200.0, "Thermal.valve_fault", v)]).unwrap_or_default();
    let (sim, r) = rows("thermal-midsummer.ssd", 43_200.0, 54_000.0, 60.0, &["Thermal.n_elements=300"], events);
    let (p, m, f) = (
        col(&sim, "Thermal.superpressure"),
        col(&sim, "Thermal.ballonet_air_mass"),
        col(&sim, "Thermal.valve_mass_flow"),
    );
    r.iter().map(|r| (r[p], r[m], r[f])).collect()
}

#[test]
fn a_stuck_valve_holds_the_air_or_lets_the_super_pressure_go_in_the_afternoon() {
    let ok = afternoon(None);
    let closed = afternoon(Some("1"));
    let open = afternoon(Some("2"));
    let max = |v: &[(f64, f64, f64)]| v.iter().map(|x| x.0).fold(f64::MIN, f64::max);
    let min = |v: &[(f64, f64, f64)]| v.iter().map(|x| x.0).fold(f64::MAX, f64::min);
    eprintln!(
        "super-pressure (Pa) regulating {:.0}..{:.0}, closed {:.0}..{:.0}, open {:.0}..{:.0}",
        min(&ok),
        max(&ok),
        min(&closed),
        max(&closed),
        min(&open),
        max(&open)
    );
    // closed: no flow, the air mass of 12:00 kept
    assert!(closed[1..].iter().all(|x| x.2 == 0.0 && x.1 == closed[1].1), "{:?}", &closed[..3]);
    assert!(ok.iter().any(|x| x.2 != 0.0), "the regulating valve acts in the afternoon");
    // the super-pressure leaves the fault-free band: above it with the valve closed, below it open
    assert!(max(&closed) > max(&ok) + 10.0, "closed {} vs {}", max(&closed), max(&ok));
    assert!(min(&open) < min(&ok) - 10.0, "open {} vs {}", min(&open), min(&ok));
}
