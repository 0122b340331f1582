//! The LQR search study (`examples/studies/lqr-search.toml`: the pattern search of 4.8.1 run by
//! the study runner, each evaluation a co-simulation of Atmosphere, Controller and AzimuthDrive
//! in pure-torque mode) against this crate's `pattern_search` (each evaluation a direct RK4
//! simulation of J θ̈ = −K x): same start, same steps, same polls, so both must end at the same
//! (Q0, Q1, R) and nearly the same energy lost. Needs the packaged FMUs (`cargo xtask package`).
//!
//! The short variant (first 30 min after sunrise, 3 polls) runs with `cargo test`; the full day
//! (10 polls) is `cargo test --release -p control-design --test study_search -- --ignored`.

use aerostat_master::study::results::Row;
use aerostat_master::study::{run_study, Embedded, RunStudy, StudySpec};
use control::azimuth::{lqr_double_integrator, AzimuthLaw};
use control::tracking::AEROSTAT_INERTIA;
use control_design::{pattern_search, simulate, Reference, SunDay};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn fmu_dir() -> PathBuf {
    let target = std::env::var("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root().join("target"));
    let d = target.join("fmu");
    assert!(d.join("Controller.fmu").exists(), "{} has no packaged FMUs: run `cargo xtask package`", d.display());
    d
}

struct Found {
    q: [f64; 3],
    cost_kj: f64,
    /// Valid points evaluated (the study runs a point once; control-design re-evaluates a
    /// point it comes back to).
    evaluations: usize,
}

/// The study's search with its stop time and number of polls replaced; returns the best point
/// (the complete poll only ever moves to the best point seen) and every row.
fn study_search(stop: Option<f64>, iterations: usize) -> (Found, Vec<Row>) {
    std::env::set_var("AEROSTAT_FMU_DIR", fmu_dir());
    let mut spec = StudySpec::from_file(&root().join("examples/studies/lqr-search.toml")).unwrap();
    if let Some(stop) = stop {
        spec.system.stop = Some(stop);
    }
    spec.search.as_mut().unwrap().max_iterations = Some(iterations);
    let out = tempfile::tempdir().unwrap();
    let mut exec = Embedded::new(&spec, 2, None).unwrap();
    let how = RunStudy {
        out: out.path().to_path_buf(),
        resume: false,
        force: true,
        progress: false,
        max_cases: None,
        keep_rows: true,
    };
    let report = run_study(&spec, &mut exec, &how).unwrap();
    println!("study: {}", report.search.as_deref().unwrap_or(""));
    let best = report
        .rows
        .iter()
        .filter(|r| r.ok)
        .min_by(|a, b| a.metrics[0].total_cmp(&b.metrics[0]).then(a.case.cmp(&b.case)))
        .expect("an evaluation succeeded");
    let found = Found {
        q: [best.values[0], best.values[1], best.values[2]],
        cost_kj: best.metrics[0],
        evaluations: report.rows.iter().filter(|r| r.ok).count(),
    };
    (found, report.rows)
}

/// control-design's search over the first `window` seconds after sunrise (the whole day: None).
fn direct_search(window: Option<f64>, iterations: usize) -> Found {
    let day = SunDay::limit_condition();
    let duration = window.unwrap_or_else(|| day.duration());
    let eval = |k: [f64; 2]| {
        let law = AzimuthLaw { k0: k[0], k1: k[1], torque_limit: None };
        simulate(&law, &Reference::Day(&day.azimuth, day.dt), day.azimuth[0], 0.0, duration, 0.1, usize::MAX)
            .energy_lost
    };
    let start = [1e5, 1e7, 1e-9];
    let r = pattern_search(start, [start[0] * 0.5, start[1] * 0.5, start[2] * 0.5], eval, iterations);
    Found { q: r.q, cost_kj: r.cost / 1e3, evaluations: r.evaluations }
}

fn compare(stop: Option<f64>, iterations: usize, cost_rtol: f64) {
    let (study, rows) = study_search(stop, iterations);
    let direct = direct_search(stop, iterations);
    let k = |q: [f64; 3]| lqr_double_integrator(AEROSTAT_INERTIA, q[0], q[1], q[2]).unwrap();
    println!(
        "study:  Q = {:?}, K = {:?}, {:.6e} kJ lost, {} evaluations ({} failed)",
        study.q,
        k(study.q),
        study.cost_kj,
        study.evaluations,
        rows.iter().filter(|r| !r.ok).count()
    );
    println!(
        "direct: Q = {:?}, K = {:?}, {:.6e} kJ lost, {} evaluations",
        direct.q,
        k(direct.q),
        direct.cost_kj,
        direct.evaluations
    );
    // Both walk the same grid start ± Δ/2^k, so the same path gives the same point to the bit.
    assert_eq!(study.q, direct.q, "the searches ended at different points");
    let rel = (study.cost_kj / direct.cost_kj - 1.0).abs();
    assert!(rel < cost_rtol, "energy lost: study {} kJ, direct {} kJ ({rel:.2e} apart)", study.cost_kj, direct.cost_kj);
    // Invalid weights were recorded as failed cases with the Controller's message.
    for r in rows.iter().filter(|r| !r.ok) {
        assert!(r.error.contains("azimuth_lqr") || r.error.contains("Controller"), "{}", r.error);
    }
}

// The loss differs by the co-simulation's sampling (state read every 0.1 s, torque held: exact
// ZOH step of the drive) against control-design's continuous RK4 loop, and by the demand computed
// at every step against one interpolated from a 1 s grid: 5.3e-4 on the half hour, within 6e-5 over
// the day (measured); 0.5 % leaves room for neither to matter to the search's path.
#[test]
fn lqr_search_study_agrees_with_control_design_on_half_an_hour() {
    compare(Some(1800.0), 3, 5e-3);
}

#[test]
#[ignore = "the full day: ~10 polls of 6 day-long co-simulations (minutes in release)"]
fn lqr_search_study_agrees_with_control_design_over_the_day() {
    compare(None, 10, 5e-3);
}
