//! The master's FMI 3.0 importer against its FMI 2.0 one: every shipped system run with its FMUs
//! swapped to their FMI 3.0 twins (`target/fmu3/<Id>-fmi3.fmu`, the same shared library behind
//! the other standard's API) gives the all-FMI 2.0 run bit for bit — all swapped, each swapped
//! alone, Jacobi and multirate, a state saved and restored; the mixed example
//! `examples/fmi3/tracking-mixed-fmi3.ssd` agrees with itself made all-FMI 2.0. Windows are short (CI).

use aerostat_master::component::ModelKind;
use aerostat_master::{Algorithm, RunOptions, Simulation};
use integration_tests::{example, fmu_dir, root};
use std::path::{Path, PathBuf};

/// Macro steps run per system.
const STEPS: u64 = 40;
const STEP: f64 = 0.05;

fn fmu3_dir() -> PathBuf {
    let dir = fmu_dir().parent().unwrap().join("fmu3");
    assert!(dir.join("Controller-fmi3.fmu").exists(), "{}: run `cargo xtask package` first", dir.display());
    dir
}

/// A folder holding the FMI 2.0 and the FMI 3.0 archives side by side (links), for SSDs that
/// name both.
fn both_dir() -> &'static Path {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let dir = fmu_dir().parent().unwrap().join("fmu-both");
        std::fs::create_dir_all(&dir).unwrap();
        for src in [fmu_dir(), fmu3_dir()] {
            for e in std::fs::read_dir(&src).unwrap() {
                let p = e.unwrap().path();
                let link = dir.join(p.file_name().unwrap());
                let _ = std::fs::remove_file(&link);
                std::fs::hard_link(&p, &link).or_else(|_| std::fs::copy(&p, &link).map(|_| ())).unwrap();
            }
        }
        dir
    })
}

const IDS: [&str; 7] =
    ["Atmosphere", "AzimuthDrive", "Controller", "ElevationDrive", "SolarArray", "Tether", "Thermal"];

/// The SSD text with the FMUs named in `swap` sourced from their FMI 3.0 twins.
fn swapped(ssd: &str, swap: &[&str]) -> String {
    let mut text = ssd.to_string();
    for id in swap {
        text = text.replace(&format!("resources/{id}.fmu\""), &format!("resources/{id}-fmi3.fmu\""));
    }
    text
}

/// `startTime` of the SSD's DefaultExperiment (0 when it has none).
fn start_time(ssd: &str) -> f64 {
    ssd.split("<ssd:DefaultExperiment")
        .nth(1)
        .and_then(|rest| rest.split("startTime=\"").nth(1))
        .and_then(|s| s.split('"').next())
        .map(|s| s.parse().unwrap())
        .unwrap_or(0.0)
}

fn opts(ssd: &str, algorithm: Algorithm, component_steps: &[(&str, f64)]) -> RunOptions {
    let start = start_time(ssd);
    RunOptions {
        start: Some(start),
        stop: Some(start + STEPS as f64 * STEP),
        step: STEP,
        algorithm,
        // a coarse Thermal mesh keeps its instantiation short; both runs use it
        sets: if ssd.contains("resources/Thermal") { vec!["Thermal.n_elements=300".into()] } else { vec![] },
        component_steps: component_steps.iter().map(|(c, h)| (c.to_string(), *h)).collect(),
        fmu_dir: both_dir().to_path_buf(),
        ..Default::default()
    }
}

/// Runs the SSD text (written beside the example, so relative sources resolve the same) and
/// returns the columns and every row, each value as its bits.
fn run(name: &str, text: &str, o: &RunOptions) -> (Vec<String>, Vec<Vec<u64>>, Vec<ModelKind>) {
    let dir = fmu_dir().parent().unwrap().join("fmi3-import-test");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}-{:016x}.ssd", fnv(text)));
    std::fs::write(&path, text).unwrap();
    let mut sim = Simulation::load(&path, o).unwrap_or_else(|e| panic!("{name}: {e:#}"));
    let kinds = sim.loaded.structure.components.iter().map(|c| sim.loaded.models[c.model].kind()).collect();
    sim.initialize().unwrap_or_else(|e| panic!("{name}: {e:#}"));
    let mut rows = Vec::new();
    let mut row = Vec::new();
    loop {
        sim.record(&mut row).unwrap();
        rows.push(row.iter().map(|v| v.to_bits()).collect());
        if !sim.step().unwrap_or_else(|e| panic!("{name}: {e:#}")) {
            break;
        }
    }
    sim.record(&mut row).unwrap();
    rows.push(row.iter().map(|v| v.to_bits()).collect());
    sim.terminate().unwrap();
    (sim.columns.clone(), rows, kinds)
}

fn fnv(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ b as u64).wrapping_mul(0x100_0000_01b3))
}

fn examples() -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = std::fs::read_dir(root().join("examples"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ssd"))
        .map(|p| (p.file_stem().unwrap().to_string_lossy().into_owned(), std::fs::read_to_string(&p).unwrap()))
        .collect();
    out.sort();
    out
}

fn assert_same(
    what: &str,
    a: &(Vec<String>, Vec<Vec<u64>>, Vec<ModelKind>),
    b: &(Vec<String>, Vec<Vec<u64>>, Vec<ModelKind>),
) {
    assert_eq!(a.0, b.0, "{what}: columns");
    assert_eq!(a.1.len(), b.1.len(), "{what}: rows");
    assert!(a.1.len() as u64 > STEPS, "{what}: {} rows", a.1.len());
    for (k, (ra, rb)) in a.1.iter().zip(&b.1).enumerate() {
        for (j, (x, y)) in ra.iter().zip(rb).enumerate() {
            assert_eq!(
                x,
                y,
                "{what}: row {k}, column {}: {} (FMI 2.0) vs {} (FMI 3.0)",
                a.0.get(j.wrapping_sub(1)).map(String::as_str).unwrap_or("time"),
                f64::from_bits(*x),
                f64::from_bits(*y)
            );
        }
    }
}

/// Some column moves over the window (so the comparison compares a trajectory, not constants).
fn moves(r: &(Vec<String>, Vec<Vec<u64>>, Vec<ModelKind>)) -> bool {
    (1..r.0.len() + 1).any(|j| r.1.iter().any(|row| row[j] != r.1[0][j]))
}

#[test]
fn every_shipped_system_all_fmi3_runs_the_all_fmi2_run_bit_for_bit() {
    let mut compared = 0;
    for (name, text) in examples() {
        let o = opts(&text, Algorithm::GaussSeidel, &[]);
        let fmi2 = run(&name, &text, &o);
        let fmi3 = run(&name, &swapped(&text, &IDS), &o);
        assert!(fmi2.2.iter().all(|k| *k == ModelKind::Fmi2), "{name}: {:?}", fmi2.2);
        assert!(fmi3.2.iter().all(|k| *k == ModelKind::Fmi3), "{name}: {:?}", fmi3.2);
        assert!(moves(&fmi2), "{name}: nothing moves in the window");
        assert_same(&name, &fmi2, &fmi3);
        compared += 1;
    }
    assert!(compared >= 14, "{compared} systems compared");
}

#[test]
fn each_fmu_of_the_aerostat_swapped_alone_to_fmi3_changes_nothing() {
    let text = std::fs::read_to_string(example("aerostat-midsummer.ssd")).unwrap();
    let o = opts(&text, Algorithm::GaussSeidel, &[]);
    let fmi2 = run("aerostat-midsummer", &text, &o);
    for id in IDS {
        let mixed = run("aerostat-midsummer", &swapped(&text, &[id]), &o);
        assert_eq!(mixed.2.iter().filter(|k| **k == ModelKind::Fmi3).count(), 1, "{id}");
        assert_same(&format!("aerostat-midsummer with {id} in FMI 3.0"), &fmi2, &mixed);
    }
}

#[test]
fn jacobi_multirate_on_threads_all_fmi3_runs_the_fmi2_run_bit_for_bit() {
    let text = std::fs::read_to_string(example("aerostat-midsummer.ssd")).unwrap();
    let mut o = opts(&text, Algorithm::Jacobi, &[("SolarArray", 0.5), ("Tether", 0.25), ("Thermal", 1.0)]);
    o.threads = 2;
    o.parallel_threshold_ns = 0.0;
    let fmi2 = run("aerostat-midsummer", &text, &o);
    let fmi3 = run("aerostat-midsummer", &swapped(&text, &IDS), &o);
    assert_same("aerostat-midsummer, Jacobi, multirate, 2 threads", &fmi2, &fmi3);
}

#[test]
fn the_mixed_example_agrees_with_itself_all_fmi2() {
    let text = std::fs::read_to_string(example("fmi3/tracking-mixed-fmi3.ssd")).unwrap();
    let fmi3_sources = text.matches("-fmi3.fmu\"").count();
    assert!(fmi3_sources >= 2, "the mixed example names {fmi3_sources} FMI 3.0 components");
    let all_fmi2 = text.replace("-fmi3.fmu\"", ".fmu\"");
    let o = opts(&text, Algorithm::GaussSeidel, &[]);
    let mixed = run("tracking-mixed-fmi3", &text, &o);
    let fmi2 = run("tracking-mixed-fmi3", &all_fmi2, &o);
    assert_eq!(mixed.2.iter().filter(|k| **k == ModelKind::Fmi3).count(), fmi3_sources);
    assert_eq!(mixed.2.iter().filter(|k| **k == ModelKind::Fmi2).count(), mixed.2.len() - fmi3_sources);
    assert!(moves(&fmi2));
    assert_same("tracking-mixed-fmi3", &fmi2, &mixed);
}

#[test]
fn an_fmi3_system_state_restored_reproduces_the_run_bit_for_bit() {
    let text = swapped(&std::fs::read_to_string(example("aerostat-midsummer.ssd")).unwrap(), &IDS);
    let dir = fmu_dir().parent().unwrap().join("fmi3-import-test");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("aerostat-midsummer-all-fmi3.ssd");
    std::fs::write(&path, &text).unwrap();
    let mut sim = Simulation::load(&path, &opts(&text, Algorithm::GaussSeidel, &[])).unwrap();
    sim.initialize().unwrap();
    for _ in 0..10 {
        sim.step().unwrap();
    }
    let token = sim.save_state().unwrap();
    let mut row = Vec::new();
    let mut first = Vec::new();
    for _ in 0..10 {
        sim.step().unwrap();
        sim.record(&mut row).unwrap();
        first.push(row.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
    }
    sim.restore_state(token).unwrap();
    for (k, expected) in first.iter().enumerate() {
        sim.step().unwrap();
        sim.record(&mut row).unwrap();
        assert_eq!(&row.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), expected, "step {k} after the restore");
    }
    assert_ne!(first[0], first[9], "the state moves over the window");
}
