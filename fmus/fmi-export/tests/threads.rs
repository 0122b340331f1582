//! Several instances in one process: parallel threads give the same results as sequential runs,
//! and instances do not interfere (parameters, logs, errors, FMU states).

mod model;

use fmi_export::ffi::*;
use model::*;
use std::sync::{Arc, Barrier};

const STEPS: usize = 400;
const H: f64 = 0.01;

#[derive(Clone, Copy, Debug)]
struct Params {
    k: f64,
    gain: f64,
    x0: f64,
}

const PARAMS: [Params; 4] = [
    Params { k: 0.5, gain: 1.0, x0: 1.0 },
    Params { k: 2.0, gain: -3.0, x0: -4.0 },
    Params { k: 10.0, gain: 0.25, x0: 0.0 },
    Params { k: 0.01, gain: 7.5, x0: 50.0 },
];

/// One full simulation; `barrier` (if any) is waited on between steps so that the threads really
/// interleave.
fn simulate(i: usize, p: Params, barrier: Option<&Barrier>) -> (Vec<(u64, u64)>, Vec<Entry>) {
    let mut f = Fmu::with_logging(&format!("inst{i}"), true);
    assert_eq!(f.set_reals(&[vr::K, vr::GAIN, vr::X0], &[p.k, p.gain, p.x0]), fmi2OK);
    assert_eq!(f.set_strings(&[vr::LABEL], &[&format!("label{i}")]), fmi2OK);
    f.init(0.0, Some(STEPS as f64 * H));
    let mut out = Vec::with_capacity(STEPS);
    let mut t = 0.0;
    for n in 0..STEPS {
        if let Some(b) = barrier {
            if n % 50 == 0 {
                b.wait();
            }
        }
        let u = ((n + i) as f64 * 0.05).sin() * 4.0;
        assert_eq!(f.set_real(vr::U, u), fmi2OK);
        // An error in this instance must not touch the others.
        if n == 100 + i {
            assert_eq!(f.set_real(vr::U, 100.0), fmi2Error);
        }
        out.extend(f.run(t, H, 1));
        t += H;
    }
    assert_eq!(f.get_strings(&[vr::LABEL]).1[0].as_deref(), Some(format!("label{i}").as_str()));
    assert_eq!(f.integer(vr::STEPS), STEPS as i32);
    assert_eq!(f.terminate(), fmi2OK);
    (out, f.log.all())
}

#[test]
fn four_instances_in_parallel_threads_match_sequential_runs_bit_for_bit() {
    let sequential: Vec<_> = PARAMS.iter().enumerate().map(|(i, &p)| simulate(i, p, None)).collect();

    let barrier = Arc::new(Barrier::new(PARAMS.len()));
    let handles: Vec<_> = PARAMS
        .iter()
        .enumerate()
        .map(|(i, &p)| {
            let b = barrier.clone();
            std::thread::spawn(move || simulate(i, p, Some(&b)))
        })
        .collect();
    let parallel: Vec<_> = handles.into_iter().map(|h| h.join().expect("thread panicked")).collect();

    for (i, (seq, par)) in sequential.iter().zip(&parallel).enumerate() {
        assert_eq!(seq.0, par.0, "instance {i} trajectory differs between sequential and parallel runs");
        // Each log holds only its own instance's messages, in the same order.
        let seq_msgs: Vec<_> = seq.1.iter().map(|e| (e.status, e.category.clone(), e.message.clone())).collect();
        let par_msgs: Vec<_> = par.1.iter().map(|e| (e.status, e.category.clone(), e.message.clone())).collect();
        assert_eq!(seq_msgs, par_msgs, "instance {i} log differs");
        assert!(par.1.iter().all(|e| e.instance == format!("inst{i}")));
        let errors: Vec<_> = par.1.iter().filter(|e| e.status == fmi2Error).collect();
        assert_eq!(errors.len(), 1, "instance {i}: {errors:?}");
        assert!(errors[0].message.contains("u = 100.0"));
    }
    // Different parameters really gave different trajectories.
    for i in 1..PARAMS.len() {
        assert_ne!(parallel[0].0, parallel[i].0);
    }
}

#[test]
fn instances_do_not_share_parameters_or_state() {
    let mut a = Fmu::new("a");
    let mut b = Fmu::new("b");
    assert_eq!(a.set_real(vr::K, 5.0), fmi2OK);
    assert_eq!(a.set_strings(&[vr::LABEL], &["only-a"]), fmi2OK);
    a.init(0.0, None);
    b.init(0.0, None);
    assert_eq!(b.real(vr::K), DEFAULT_K);
    assert_eq!(b.get_strings(&[vr::LABEL]).1[0].as_deref(), Some(DEFAULT_LABEL));
    assert_eq!(a.do_step(0.0, 0.1), fmi2OK);
    assert_eq!(b.integer(vr::STEPS), 0);
    // A failure in one leaves the other running.
    assert_eq!(a.set_integer(vr::MODE, MODE_ERROR), fmi2OK);
    assert_eq!(a.do_step(0.1, 0.1), fmi2Error);
    assert_eq!(b.do_step(0.0, 0.1), fmi2OK);
    assert!(b.log.all().is_empty(), "{}", b.log.dump());
    // An FMU state of one instance can be set into another (same model).
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(b.get_state(&mut st), fmi2OK);
    let mut c = Fmu::initialized("c");
    assert_eq!(c.set_state(st), fmi2OK);
    assert_eq!(c.integer(vr::STEPS), 1);
    assert_eq!(c.do_step(0.1, 0.1), fmi2OK);
    assert_eq!(b.free_state(&mut st), fmi2OK);
}

#[test]
fn an_instance_may_move_between_threads() {
    let mut f = Fmu::initialized("mover");
    assert_eq!(f.set_real(vr::U, 1.0), fmi2OK);
    let reference = {
        let mut g = Fmu::initialized("ref");
        assert_eq!(g.set_real(vr::U, 1.0), fmi2OK);
        g.run(0.0, 0.1, 30)
    };
    let mut got = Vec::new();
    for chunk in 0..3 {
        let (g, part) = std::thread::spawn(move || {
            let part = f.run(chunk as f64 * 1.0, 0.1, 10);
            (f, part)
        })
        .join()
        .unwrap();
        f = g;
        got.extend(part);
    }
    assert_eq!(got, reference);
}

#[test]
fn a_panicking_instance_does_not_disturb_instances_on_other_threads() {
    let handles: Vec<_> = (0..3)
        .map(|i| {
            std::thread::spawn(move || {
                let mut f = Fmu::initialized(&format!("t{i}"));
                if i == 1 {
                    assert_eq!(f.set_integer(vr::MODE, MODE_PANIC), fmi2OK);
                    assert_eq!(f.do_step(0.0, 0.1), fmi2Fatal);
                    f.log.expect(fmi2Fatal, &["panic"]);
                    None
                } else {
                    Some(f.run(0.0, 0.1, 50))
                }
            })
        })
        .collect();
    let results: Vec<_> = handles.into_iter().map(|h| h.join().expect("no panic escapes the FMU")).collect();
    assert!(results[1].is_none());
    assert_eq!(results[0], results[2]);
}
