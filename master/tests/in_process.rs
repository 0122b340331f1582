//! In-process Rust models plugged into the master through the component seam: the coupling,
//! the schedule (nominal steps, `k·h` times), the `noSetFMUStatePriorToCurrentPoint` flag and
//! the early end of a run, checked against exact discrete solutions.

use aerostat_master::component::{Component, FmuError, Model, ModelInterface, StepResult, VariableInfo};
use aerostat_master::observer::TimeSeriesRecorder;
use aerostat_master::scenario::{Action, Event, Trigger};
use aerostat_master::ssp::{self, SystemDescription};
use aerostat_master::{Algorithm, LoadedSystem, RunOptions};
use model_description::{Causality, VarType, Variability};
use std::sync::{Arc, Mutex};

/// What every `do_step` was called with: (t, h, noSetFMUStatePriorToCurrentPoint).
type Calls = Arc<Mutex<Vec<(f64, f64, bool)>>>;

fn var(name: &str, vr: u32, causality: Causality, feedthrough: bool) -> VariableInfo {
    VariableInfo { name: name.into(), value_reference: vr, causality, var_type: VarType::Real, feedthrough }
}

/// x' = u by forward Euler: x(t+h) = x(t) + h u(t). `x` has no direct feedthrough.
/// Parameters `terminate_at` / `discard_at` (s, ≤ 0 = never) make a step ending past them end
/// the run (FMI 2 fmi2Terminated) or be discarded.
struct Integrator {
    calls: Calls,
    interface: ModelInterface,
}

struct IntegratorInstance {
    name: String,
    x: f64,
    u: f64,
    terminate_at: f64,
    discard_at: f64,
    end_before: f64,
    saved: Vec<f64>,
    calls: Calls,
}

impl Model for Integrator {
    fn interface(&self) -> &ModelInterface {
        &self.interface
    }
    fn instantiate(&self, name: &str, _echo: bool) -> Result<Box<dyn Component>, FmuError> {
        Ok(Box::new(IntegratorInstance {
            name: name.into(),
            x: 1.0,
            u: 0.0,
            terminate_at: 0.0,
            discard_at: 0.0,
            end_before: 0.0,
            saved: vec![],
            calls: self.calls.clone(),
        }))
    }
    fn variability(&self, name: &str) -> Option<Variability> {
        Some(if name == "u" || name == "x" { Variability::Continuous } else { Variability::Fixed })
    }
}

fn integrator(calls: &Calls) -> Arc<dyn Model> {
    Arc::new(Integrator {
        calls: calls.clone(),
        interface: ModelInterface {
            identifier: "Integrator".into(),
            source: "in-process".into(),
            variables: vec![
                var("u", 0, Causality::Input, false),
                var("x", 1, Causality::Output, false),
                var("terminate_at", 2, Causality::Parameter, false),
                var("discard_at", 3, Causality::Parameter, false),
                var("end_before", 4, Causality::Parameter, false),
            ],
            can_save_state: true,
        },
    })
}

/// u = k x, direct feedthrough.
struct Gain {
    interface: ModelInterface,
}
struct GainInstance {
    name: String,
    k: f64,
    x: f64,
    /// Saved values of `k` (a tunable parameter is part of the state, as in an FMU's).
    saved: Vec<f64>,
}

impl Model for Gain {
    fn interface(&self) -> &ModelInterface {
        &self.interface
    }
    fn instantiate(&self, name: &str, _echo: bool) -> Result<Box<dyn Component>, FmuError> {
        Ok(Box::new(GainInstance { name: name.into(), k: 1.0, x: 0.0, saved: vec![] }))
    }
    fn variability(&self, name: &str) -> Option<Variability> {
        Some(if name == "k" { Variability::Tunable } else { Variability::Continuous })
    }
}

fn gain() -> Arc<dyn Model> {
    Arc::new(Gain {
        interface: ModelInterface {
            identifier: "Gain".into(),
            source: "in-process".into(),
            variables: vec![
                var("x", 0, Causality::Input, false),
                var("u", 1, Causality::Output, true),
                var("k", 2, Causality::Parameter, false),
            ],
            can_save_state: true,
        },
    })
}

fn unsupported(name: &str, call: &str) -> Result<(), FmuError> {
    Err(FmuError::Load(format!("{name}: {call} not supported")))
}

impl Component for IntegratorInstance {
    fn name(&self) -> &str {
        &self.name
    }
    fn setup_experiment(&mut self, _start: f64, _stop: Option<f64>) -> Result<(), FmuError> {
        Ok(())
    }
    fn enter_initialization_mode(&mut self) -> Result<(), FmuError> {
        Ok(())
    }
    fn exit_initialization_mode(&mut self) -> Result<(), FmuError> {
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64, no_prior: bool) -> Result<StepResult, FmuError> {
        self.calls.lock().unwrap().push((t, h, no_prior));
        if self.discard_at > 0.0 && t + h > self.discard_at {
            return Ok(StepResult::Discarded { last_successful_time: Some(t), messages: vec!["too far".into()] });
        }
        self.x += h * self.u;
        if self.end_before > 0.0 && t >= self.end_before {
            // asks to end without doing this step (as pythonfmu's FMUs do when a step fails)
            return Ok(StepResult::Terminated { time: t, messages: vec!["no more data".into()] });
        }
        if self.terminate_at > 0.0 && t + h >= self.terminate_at {
            return Ok(StepResult::Terminated { time: t + h, messages: vec!["reached the end of the data".into()] });
        }
        Ok(StepResult::Complete)
    }
    fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<(), FmuError> {
        for (o, v) in out.iter_mut().zip(vr) {
            *o = match v {
                0 => self.u,
                1 => self.x,
                2 => self.terminate_at,
                3 => self.discard_at,
                _ => self.end_before,
            };
        }
        Ok(())
    }
    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), FmuError> {
        for (&v, &x) in vr.iter().zip(values) {
            match v {
                0 => self.u = x,
                2 => self.terminate_at = x,
                3 => self.discard_at = x,
                4 => self.end_before = x,
                _ => return unsupported(&self.name, "fmi2SetReal of an output"),
            }
        }
        Ok(())
    }
    fn save_state(&mut self) -> Result<usize, FmuError> {
        self.saved.push(self.x);
        Ok(self.saved.len() - 1)
    }
    fn restore_state(&mut self, index: usize, _time: f64) -> Result<(), FmuError> {
        self.x = self.saved[index];
        Ok(())
    }
    fn terminate(&mut self) -> Result<(), FmuError> {
        Ok(())
    }
}

impl Component for GainInstance {
    fn name(&self) -> &str {
        &self.name
    }
    fn setup_experiment(&mut self, _start: f64, _stop: Option<f64>) -> Result<(), FmuError> {
        Ok(())
    }
    fn enter_initialization_mode(&mut self) -> Result<(), FmuError> {
        Ok(())
    }
    fn exit_initialization_mode(&mut self) -> Result<(), FmuError> {
        Ok(())
    }
    fn do_step(&mut self, _t: f64, _h: f64, _no_prior: bool) -> Result<StepResult, FmuError> {
        Ok(StepResult::Complete)
    }
    fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<(), FmuError> {
        for (o, v) in out.iter_mut().zip(vr) {
            *o = match v {
                0 => self.x,
                1 => self.k * self.x,
                _ => self.k,
            };
        }
        Ok(())
    }
    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), FmuError> {
        for (&v, &x) in vr.iter().zip(values) {
            match v {
                0 => self.x = x,
                2 => self.k = x,
                _ => return unsupported(&self.name, "fmi2SetReal of an output"),
            }
        }
        Ok(())
    }
    fn save_state(&mut self) -> Result<usize, FmuError> {
        self.saved.push(self.k);
        Ok(self.saved.len() - 1)
    }
    fn restore_state(&mut self, index: usize, _time: f64) -> Result<(), FmuError> {
        self.k = self.saved[index];
        Ok(())
    }
    fn terminate(&mut self) -> Result<(), FmuError> {
        Ok(())
    }
}

/// Integrator `I` fed back through gain `G` (k = -1): x' = -x.
fn feedback(calls: &Calls, k: &str) -> LoadedSystem {
    let comp = |name: &str| ssp::Component { name: name.into(), source: "in-process".into(), connectors: vec![] };
    let conn = |a: &str, b: &str, c: &str, d: &str| ssp::Connection {
        start_element: a.into(),
        start_connector: b.into(),
        end_element: c.into(),
        end_connector: d.into(),
    };
    let d = SystemDescription {
        name: "feedback".into(),
        components: vec![comp("I"), comp("G")],
        connections: vec![conn("I", "x", "G", "x"), conn("G", "u", "I", "u")],
        parameters: vec![ssp::Parameter { name: "G.k".into(), value: k.into() }],
        start_time: None,
        stop_time: None,
    };
    LoadedSystem::from_models("feedback", d, vec![integrator(calls), gain()]).unwrap()
}

fn opts(start: f64, stop: f64, step: f64) -> RunOptions {
    RunOptions { start: Some(start), stop: Some(stop), step, ..Default::default() }
}

#[test]
fn feedback_loop_follows_the_exact_discrete_solution_with_both_algorithms() {
    let calls = Calls::default();
    let sys = feedback(&calls, "-1");
    for (alg, lag) in [(Algorithm::GaussSeidel, 0), (Algorithm::Jacobi, 1)] {
        let mut e = sys.instantiate(&RunOptions { algorithm: alg, ..opts(0.0, 10.0, 0.1) }).unwrap();
        let rec = TimeSeriesRecorder::columns(&["I.x", "G.u"], 1);
        let s = rec.series();
        e.add_observer(Box::new(rec));
        e.run().unwrap();
        let s = s.lock().unwrap();
        let x = s.column("I.x").unwrap();
        assert_eq!(x.len(), 101);
        // Gauss-Seidel: the gain sees x_k (x has no feedthrough, so G steps first):
        // x_{k+1} = (1 - h) x_k. Jacobi: u lags one step: x_{k+1} = x_k - h x_{k-1}.
        // Both algorithms' first step sees u = -x_0 (set during initialization).
        let mut exact = vec![1.0f64, 0.9];
        for k in 2..=100 {
            let prev = if lag == 0 { exact[k - 1] } else { exact[k - 2] };
            exact.push(exact[k - 1] - 0.1 * prev);
        }
        if lag == 1 {
            // Jacobi's first step uses u from initialization, -x_0, like Gauss-Seidel's.
            assert!((x[1] - 0.9).abs() < 1e-15);
        }
        for k in 0..=100 {
            assert!(
                (x[k] - exact[k]).abs() <= 1e-12 * exact[k].abs().max(1e-3),
                "{alg:?} k = {k}: {} vs {}",
                x[k],
                exact[k]
            );
        }
        if lag == 0 {
            assert!((x[100] - 0.9f64.powi(100)).abs() < 1e-15);
        }
    }
}

#[test]
fn every_step_is_given_the_nominal_step_at_start_plus_k_h() {
    // 300 s from 1600 s at 0.05 s: start + k h takes many distinct differences t_{k+1} - t_k.
    let calls = Calls::default();
    let sys = feedback(&calls, "-1e-3");
    let mut e = sys.instantiate(&opts(1600.0, 1900.0, 0.05)).unwrap();
    e.run().unwrap();
    let c = calls.lock().unwrap();
    assert_eq!(c.len(), 6000);
    for (k, &(t, h, _)) in c.iter().enumerate() {
        assert_eq!(h.to_bits(), 0.05f64.to_bits(), "step {k}");
        assert_eq!(t.to_bits(), (1600.0 + k as f64 * 0.05).to_bits(), "step {k}");
    }
    drop(c);
    // Multirate: the integrator every 20 base steps is given exactly 20 h.
    calls.lock().unwrap().clear();
    let o = RunOptions { component_steps: vec![("I".into(), 1.0)], ..opts(1600.0, 1900.0, 0.05) };
    sys.instantiate(&o).unwrap().run().unwrap();
    let c = calls.lock().unwrap();
    assert_eq!(c.len(), 300);
    assert!(c.iter().all(|&(_, h, _)| h == 20.0 * 0.05), "{:?}", &c[..3]);
    // A run that is not a whole number of steps ends with one shorter step at the stop time.
    drop(c);
    calls.lock().unwrap().clear();
    let mut e = sys.instantiate(&opts(0.0, 1.03, 0.1)).unwrap();
    e.run().unwrap();
    let c = calls.lock().unwrap();
    assert_eq!(c.len(), 11);
    assert!(c[..10].iter().all(|&(_, h, _)| h == 0.1));
    assert!((c[10].0 + c[10].1 - 1.03).abs() < 1e-15);
    assert_eq!(e.time(), 1.03);
}

#[test]
fn no_set_state_prior_is_true_until_a_state_that_may_be_restored_is_saved() {
    let calls = Calls::default();
    let sys = feedback(&calls, "-1");
    let mut e = sys.instantiate(&opts(0.0, 2.0, 0.1)).unwrap();
    e.initialize().unwrap();
    for _ in 0..5 {
        assert!(e.step().unwrap());
    }
    let token = e.save_state().unwrap();
    let mut row = Vec::new();
    for _ in 0..5 {
        e.step().unwrap();
    }
    e.record(&mut row).unwrap();
    let after = row.clone();
    e.restore_state(token).unwrap();
    for _ in 0..5 {
        e.step().unwrap();
    }
    e.record(&mut row).unwrap();
    assert_eq!(row, after);
    let c = calls.lock().unwrap();
    assert!(c[..5].iter().all(|&(_, _, no_prior)| no_prior), "before any save: fmi2True");
    assert!(c[5..].iter().all(|&(_, _, no_prior)| !no_prior), "after a save: fmi2False");
}

#[test]
fn a_component_asking_to_terminate_ends_the_run_cleanly_at_its_time() {
    let calls = Calls::default();
    let mut d = feedback(&calls, "-1").description.clone();
    d.parameters.push(ssp::Parameter { name: "I.terminate_at".into(), value: "0.5".into() });
    let sys = LoadedSystem::from_models("feedback", d, vec![integrator(&calls), gain()]).unwrap();
    let mut e = sys.instantiate(&opts(0.0, 2.0, 0.1)).unwrap();
    let rec = TimeSeriesRecorder::columns(&["I.x"], 1);
    let s = rec.series();
    e.add_observer(Box::new(rec));
    let end = e.run().unwrap();
    assert!((end.time - 0.5).abs() < 1e-15, "{end:?}");
    assert!(
        matches!(&end.early_end, Some(aerostat_master::execution::Interruption::Terminated { component, .. }) if component == "I")
    );
    let s = s.lock().unwrap();
    // rows at 0, 0.1, ..., 0.5 are kept, the last one at the end time, x = 0.9^5
    assert_eq!(s.times.len(), 6);
    assert_eq!(*s.times.last().unwrap(), end.time);
    assert!((s.column("I.x").unwrap()[5] - 0.9f64.powi(5)).abs() < 1e-15);
}

#[test]
fn ending_at_the_start_of_a_step_keeps_every_row_once() {
    let calls = Calls::default();
    let sys = feedback(&calls, "-1");
    let mut e = sys.instantiate(&RunOptions { sets: vec!["I.end_before=0.5".into()], ..opts(0.0, 2.0, 0.1) }).unwrap();
    let every = TimeSeriesRecorder::columns(&["I.x"], 1);
    let coarse = TimeSeriesRecorder::columns(&["I.x"], 4);
    let (s1, s4) = (every.series(), coarse.series());
    e.add_observer(Box::new(every));
    e.add_observer(Box::new(coarse));
    let csv = std::env::temp_dir().join(format!("aerostat-in-process-{}.csv", std::process::id()));
    e.add_observer(Box::new(aerostat_master::observer::CsvWriter::create(&csv, 1).unwrap()));
    let end = e.run().unwrap();
    assert!((end.time - 0.5).abs() < 1e-15 && end.steps == 5, "{end:?}");
    // the CSV (which does not drop repeated times) has header + 6 rows, the last at 0.5 s
    let text = std::fs::read_to_string(&csv).unwrap();
    let _ = std::fs::remove_file(&csv);
    let times: Vec<&str> = text.lines().skip(1).map(|l| l.split(',').next().unwrap()).collect();
    assert_eq!(times, ["0.0", "0.1", "0.2", "0.30000000000000004", "0.4", "0.5"]);
    let t1 = s1.lock().unwrap().times.clone();
    assert_eq!(t1.len(), 6, "{t1:?}");
    // every 4 steps: 0, 0.4, and the last row at the end time
    let t4 = s4.lock().unwrap().times.clone();
    assert_eq!(t4.len(), 3, "{t4:?}");
    assert_eq!(t4[2], end.time);
}

#[test]
fn a_discarded_step_fails_naming_component_call_and_time() {
    let calls = Calls::default();
    let sys = feedback(&calls, "-1");
    let mut e = sys.instantiate(&RunOptions { sets: vec!["I.discard_at=0.35".into()], ..opts(0.0, 2.0, 0.1) }).unwrap();
    let rec = TimeSeriesRecorder::all(1);
    let s = rec.series();
    e.add_observer(Box::new(rec));
    let err = format!("{:#}", e.run().unwrap_err());
    for needle in ["I", "fmi2DoStep", "fmi2Discard", "t = 0.30000000000000004 s", "too far"] {
        assert!(err.contains(needle), "`{needle}` missing from {err}");
    }
    // the rows before the failing step were delivered
    assert_eq!(s.lock().unwrap().times.len(), 4);
}

fn event(trigger: Trigger, action: Action, variable: &str, value: Option<&str>) -> Event {
    Event {
        name: format!("{} {variable}", action.as_str()),
        origin: "test".into(),
        trigger,
        action,
        variable: variable.into(),
        value: value.map(str::to_string),
    }
}

/// x of the feedback loop (Gauss-Seidel: G, then I) with `u_at(k)` replacing u = -x_k when
/// given, with the integrator's own operations (x += h u), so that equality is exact.
fn feedback_exact(steps: usize, u_at: impl Fn(usize, f64) -> f64) -> Vec<f64> {
    let mut x = vec![1.0f64];
    for k in 0..steps {
        let u = u_at(k, -x[k]);
        x.push(x[k] + 0.1 * u);
    }
    x
}

/// The feedback loop from 0 to 2 s at 0.1 s with `events`.
fn feedback_with(events: Vec<Event>) -> aerostat_master::Execution {
    let calls = Calls::default();
    feedback(&calls, "-1").instantiate(&RunOptions { events, ..opts(0.0, 2.0, 0.1) }).unwrap()
}

/// Every row from the next step to the end.
fn rows_to_end(e: &mut aerostat_master::Execution) -> Vec<Vec<f64>> {
    let (mut rows, mut row) = (Vec::new(), Vec::new());
    while e.step().unwrap() {
        e.record(&mut row).unwrap();
        rows.push(row.clone());
    }
    rows
}

#[test]
fn an_override_event_replaces_a_connected_input_from_its_tick_until_cleared() {
    let mut e = feedback_with(vec![
        event(Trigger::At(0.5), Action::Override, "I.u", Some("2.0")),
        event(Trigger::At(1.0), Action::Clear, "I.u", None),
    ]);
    let rec = TimeSeriesRecorder::columns(&["I.x", "G.u"], 1);
    let s = rec.series();
    e.add_observer(Box::new(rec));
    e.run().unwrap();
    let s = s.lock().unwrap();
    let x = s.column("I.x").unwrap();
    // u = 2 over the steps starting at 0.5 s (k = 5) up to the one starting at 1.0 s (k = 10)
    let exact = feedback_exact(20, |k, u| if (5..10).contains(&k) { 2.0 } else { u });
    assert_eq!(x, &exact[..], "x follows -x, then +2 from the event's tick, then -x again");
    // before/after the tick: the step from 0.4 s decays, the step from 0.5 s rises by h·2
    assert!(x[5] < x[4] && x[6] == x[5] + 0.1 * 2.0);
    assert!(x[11] < x[10]);
    // the gain still sees x through its connection (only I's input is overridden); its output
    // recorded at 0.7 s is from the step starting at 0.6 s
    assert_eq!(s.column("G.u").unwrap()[7], -x[6]);
    let fired: Vec<(u64, f64)> = e.fired_events().iter().map(|f| (f.step, f.time)).collect();
    assert_eq!(fired, [(5, 0.5), (10, 1.0)]);
}

#[test]
fn a_condition_event_fires_once_at_the_first_step_where_it_holds() {
    // x_k = 0.9^k: 0.531 at k = 6, 0.478 at k = 7; the condition holds from k = 7 on
    let mut e =
        feedback_with(vec![event(Trigger::When("I.x < 0.5 && time > 0.1".into()), Action::Set, "G.k", Some("0"))]);
    let rec = TimeSeriesRecorder::columns(&["I.x"], 1);
    let s = rec.series();
    e.add_observer(Box::new(rec));
    e.run().unwrap();
    let fired = e.fired_events();
    assert_eq!(fired.len(), 1, "{fired:?}");
    assert_eq!((fired[0].step, fired[0].time), (7, 7.0 * 0.1));
    let x = s.lock().unwrap().column("I.x").unwrap().to_vec();
    // from the step starting at k = 7 the gain is 0: x stays at x_7
    let exact = feedback_exact(20, |k, u| if k >= 7 { 0.0 } else { u });
    assert_eq!(x, exact);
    assert!(x[6] >= 0.5 && x[7] < 0.5 && x[20] == x[7]);
}

#[test]
fn bad_events_are_refused_before_the_run_naming_key_and_value() {
    let calls = Calls::default();
    let sys = feedback(&calls, "-1");
    let cases = [
        (event(Trigger::At(0.5), Action::Set, "Nope.k", Some("1")), "variable = \"Nope.k\": no component `Nope`"),
        (event(Trigger::At(0.5), Action::Set, "G.kk", Some("1")), "variable = \"G.kk\": G has no variable `kk`"),
        (
            event(Trigger::At(0.5), Action::Set, "I.terminate_at", Some("1")),
            "variable = \"I.terminate_at\": a parameter of variability fixed",
        ),
        (event(Trigger::At(0.5), Action::Set, "I.u", Some("1")), "variable = \"I.u\": a connected input"),
        (event(Trigger::At(0.5), Action::Set, "G.k", Some("fast")), "value = \"fast\": not a valid Real value"),
        (event(Trigger::At(0.5), Action::Set, "G.u", Some("1")), "variable = \"G.u\": has causality output"),
        (event(Trigger::At(2.0), Action::Set, "G.k", Some("1")), "at = \"2\""),
        (event(Trigger::At(-1.0), Action::Set, "G.k", Some("1")), "at = \"-1\""),
        (event(Trigger::When("I.x <".into()), Action::Set, "G.k", Some("1")), "when = \"I.x <\""),
        (event(Trigger::When("I.y > 1".into()), Action::Set, "G.k", Some("1")), "I has no variable `y`"),
        (event(Trigger::When("mean(I.x) > 1".into()), Action::Set, "G.k", Some("1")), "unknown function `mean`"),
        (event(Trigger::At(0.5), Action::Clear, "I.u", None), "no override event before this clear"),
    ];
    for (ev, needle) in cases {
        let r = sys.instantiate(&RunOptions { events: vec![ev.clone()], ..opts(0.0, 2.0, 0.1) });
        let err = format!("{:#}", r.err().unwrap_or_else(|| panic!("{ev:?} was accepted")));
        assert!(err.contains("test: ") && err.contains(needle), "`{needle}` missing from {err}");
    }
    assert!(calls.lock().unwrap().is_empty(), "nothing was stepped");
}

#[test]
fn a_run_restored_across_an_event_time_repeats_bit_for_bit() {
    let mut e = feedback_with(vec![
        event(Trigger::At(0.5), Action::Override, "I.u", Some("0.25")),
        event(Trigger::When("I.x > 0.6 && time > 0.5".into()), Action::Clear, "I.u", None),
        event(Trigger::At(0.8), Action::Set, "G.k", Some("-2")),
    ]);
    e.initialize().unwrap();
    for _ in 0..3 {
        e.step().unwrap();
    }
    let token = e.save_state().unwrap();
    let rows = rows_to_end(&mut e);
    let first_log = e.fired_events().to_vec();
    assert_eq!(first_log.len(), 3, "{first_log:?}");
    e.restore_state(token).unwrap();
    assert!(e.fired_events().is_empty(), "the events after the saved step are armed again");
    let again = rows_to_end(&mut e);
    let bits = |r: &Vec<Vec<f64>>| r.iter().flatten().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&rows), bits(&again));
    assert_eq!(e.fired_events(), &first_log[..]);
}
