//! Study runner on real systems (needs the packaged FMUs: `cargo xtask package`).

use aerostat_master::study::results::{read_rows, Row};
use aerostat_master::study::{run_study, Embedded, RunStudy, StudySpec};
use aerostat_master::{Algorithm, RunOptions, Simulation};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

fn fmu_dir() -> PathBuf {
    let target = std::env::var("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root().join("target"));
    let d = target.join("fmu");
    assert!(d.join("SolarArray.fmu").exists(), "{} has no packaged FMUs: run `cargo xtask package`", d.display());
    d
}

fn spec(name: &str) -> StudySpec {
    std::env::set_var("AEROSTAT_FMU_DIR", fmu_dir());
    StudySpec::from_file(&root().join("master/tests/study-files").join(name)).unwrap()
}

fn run(
    spec: &StudySpec,
    jobs: usize,
    out: &Path,
    resume: bool,
    max_cases: Option<usize>,
) -> aerostat_master::study::StudyReport {
    let mut exec = Embedded::new(spec, jobs, None).unwrap();
    run_study(
        spec,
        &mut exec,
        &RunStudy { out: out.to_path_buf(), resume, force: !resume, progress: false, max_cases, keep_rows: true },
    )
    .unwrap()
}

/// Rows without the wall time (the only column allowed to differ between runs).
fn strip(rows: &[Row]) -> Vec<Row> {
    rows.iter().map(|r| Row { wall_s: 0.0, ..r.clone() }).collect()
}

#[test]
fn sweep_metrics_equal_a_direct_simulation_bit_for_bit() {
    let s = spec("short-sweep.toml");
    let out = tempfile::tempdir().unwrap();
    let r = run(&s, 2, out.path(), false, None);
    assert_eq!(r.rows.len(), 12);
    // The summary gathered while the table is streamed out agrees with the rows, and the file
    // holds the same rows.
    assert_eq!((r.table.cases, r.table.failed), (12, 0));
    for (i, m) in r.table.metrics.iter().enumerate() {
        let v: Vec<f64> = r.rows.iter().map(|row| row.metrics[i]).collect();
        assert_eq!(m.count, 12);
        assert_eq!(m.min, v.iter().cloned().fold(f64::INFINITY, f64::min));
        assert_eq!(m.max, v.iter().cloned().fold(f64::NEG_INFINITY, f64::max));
        assert_eq!(m.sum, v.iter().sum::<f64>());
    }
    assert_eq!(read_rows(&out.path().join("results.csv"), &s).unwrap(), r.rows);
    assert!(r.rows.iter().all(|r| r.ok), "{:?}", r.rows.iter().find(|r| !r.ok));
    // Case 10 = configuration 2, 10°: run it by hand and reduce the recorded rows.
    let row = &r.rows[10];
    assert_eq!(row.values, vec![2.0, 10.0]);
    let opts = RunOptions {
        start: Some(39600.0),
        stop: Some(46800.0),
        step: 60.0,
        algorithm: Algorithm::GaussSeidel,
        sets: vec![
            "SolarArray.configuration=2".into(),
            format!("SolarArray.pointing_error_offset={:?}", 10f64.to_radians()),
        ],
        fmu_dir: fmu_dir(),
        ..Default::default()
    };
    let mut sim = Simulation::load(&root().join("examples/solar-midsummer.ssd"), &opts).unwrap();
    let p = sim.columns.iter().position(|c| c == "SolarArray.total_power").unwrap() + 1;
    let e = sim.columns.iter().position(|c| c == "SolarArray.energy").unwrap() + 1;
    sim.initialize().unwrap();
    let mut rec = Vec::new();
    let (mut peak, mut integral, mut e0) = (f64::NEG_INFINITY, 0.0, f64::NAN);
    let mut e1;
    let mut prev: Option<(f64, f64)> = None;
    let mut first_powers = Vec::new();
    loop {
        sim.record(&mut rec).unwrap();
        if first_powers.len() < 2 {
            first_powers.push(rec[p]);
        }
        peak = peak.max(rec[p]);
        if let Some((t0, p0)) = prev {
            integral += 0.5 * (p0 + rec[p]) * (rec[0] - t0);
        }
        prev = Some((rec[0], rec[p]));
        if e0.is_nan() {
            e0 = rec[e];
        }
        e1 = rec[e];
        if !sim.step().unwrap() {
            break;
        }
    }
    assert_eq!(row.metrics[0], peak);
    assert_eq!(row.metrics[1], integral / 3.6e6);
    assert_eq!(row.metrics[2], (e1 - e0) / 3.6e6);
    // The FMU's own energy is the trapezium rule over its steps, the first starting from the power
    // of the first step's inputs (Gauss-Seidel: the Atmosphere's at the step's end) instead of the
    // recorded power at initialisation: the two agree to rounding once that is accounted for.
    let first_step = 0.5 * 60.0 * (first_powers[1] - first_powers[0]) / 3.6e6;
    assert!(first_step != 0.0);
    assert!((row.metrics[1] + first_step - row.metrics[2]).abs() < 1e-9 * row.metrics[1]);
    // mean = integral / duration.
    assert!((row.metrics[3] - integral / 7200.0).abs() < 1e-9 * row.metrics[3]);
    // Physics sanity: at noon a larger pointing error gives less power for every configuration.
    for c in 0..3 {
        let peaks: Vec<f64> = (0..4).map(|k| r.rows[c * 4 + k].metrics[0]).collect();
        assert!(peaks.windows(2).all(|w| w[1] < w[0]), "configuration {c}: {peaks:?}");
    }
    // The table on disk is the one returned, and one and two threads give the same table.
    let disk = read_rows(&out.path().join("results.csv"), &s).unwrap();
    assert_eq!(strip(&disk), strip(&r.rows));
    let out1 = tempfile::tempdir().unwrap();
    let r1 = run(&s, 1, out1.path(), false, None);
    assert_eq!(strip(&r1.rows), strip(&r.rows));
    assert!(out.path().join("study.toml").exists());
    let manifest = std::fs::read_to_string(out.path().join("manifest.json")).unwrap();
    assert!(manifest.contains("\"aerostat_version\"") && manifest.contains("\"energy_kwh\": \"kWh\""), "{manifest}");
    // Every kind of figure is drawn from the table.
    for (kind, by) in [
        ("line", Some("configuration")),
        ("heatmap", Some("configuration")),
        ("hist", None),
        ("cdf", None),
        ("trace", None),
    ] {
        let png = out.path().join(format!("{kind}.png"));
        aerostat_master::study::plot::main(aerostat_master::study::plot::PlotArgs {
            results: out.path().to_path_buf(),
            kind: kind.into(),
            metric: "energy_kwh".into(),
            x: Some("pointing_error_deg".into()),
            by: by.map(String::from),
            bins: 10,
            scale: 1.0,
            title: String::new(),
            output: png.clone(),
        })
        .unwrap();
        let bytes = std::fs::read(&png).unwrap();
        assert!(bytes.starts_with(b"\x89PNG") && bytes.len() > 5000, "{kind}: {} bytes", bytes.len());
    }
}

#[test]
fn a_failing_case_is_recorded_with_the_fmu_message_and_the_rest_complete() {
    let s = spec("bad-month.toml");
    let out = tempfile::tempdir().unwrap();
    let r = run(&s, 2, out.path(), false, None);
    assert_eq!(r.rows.len(), 3);
    assert!(r.rows[0].ok && r.rows[2].ok);
    assert!(!r.rows[1].ok);
    assert!(r.rows[1].error.contains("start_month"), "{}", r.rows[1].error);
    assert!(r.rows[1].metrics[0].is_nan());
    assert!(r.rows[0].metrics[0] > 1e5, "{:?}", r.rows[0]);
    // Resume retries only the failed case (which fails again).
    let again = run(&s, 1, out.path(), true, None);
    assert_eq!(again.ran, 1);
    assert_eq!(again.failed, 1);
}

#[test]
fn an_interrupted_study_resumes_to_the_uninterrupted_table() {
    let s = spec("short-sweep.toml");
    let full = tempfile::tempdir().unwrap();
    let whole = run(&s, 2, full.path(), false, None);
    let part = tempfile::tempdir().unwrap();
    let first = run(&s, 2, part.path(), false, Some(5));
    assert_eq!(first.ran, 5);
    // A crash may cut the last line: simulate it.
    {
        use std::io::Write;
        let mut f = std::fs::OpenOptions::new().append(true).open(part.path().join("cases.csv")).unwrap();
        f.write_all(b"7,ok,,0.1,123,1.0").unwrap();
    }
    let rest = run(&s, 2, part.path(), true, None);
    assert_eq!(rest.ran, 7, "only the missing cases run");
    assert_eq!(rest.skipped, 5);
    assert_eq!(strip(&rest.rows), strip(&whole.rows));
    // Resuming a complete study runs nothing.
    let none = run(&s, 2, part.path(), true, None);
    assert_eq!(none.ran, 0);
    // Without --resume or --force an existing table is not overwritten.
    let mut exec = Embedded::new(&s, 1, None).unwrap();
    let e = run_study(
        &s,
        &mut exec,
        &RunStudy {
            out: part.path().to_path_buf(),
            resume: false,
            force: false,
            progress: false,
            max_cases: None,
            keep_rows: true,
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("--resume"), "{e}");
}

#[test]
fn bisection_recovers_the_pointing_error_of_a_known_energy() {
    // Target: the energy at 12°, from an enumerated case.
    let mut s = spec("root-find.toml");
    let probe_text = s.source_text.replace("bounds = [0.0, 40.0]", "values = [12.0]").replace("[search]", "[unused]");
    let probe_text = probe_text.split("[unused]").next().unwrap().to_string();
    let probe = StudySpec::from_str(&probe_text, &s.base_dir).unwrap();
    let pout = tempfile::tempdir().unwrap();
    let target = run(&probe, 1, pout.path(), false, None).rows[0].metrics[0];
    s.search.as_mut().unwrap().target = aerostat_master::study::spec::Target::Number(target);
    let out = tempfile::tempdir().unwrap();
    let r = run(&s, 1, out.path(), false, None);
    let msg = r.search.clone().unwrap();
    assert!(msg.contains("converged"), "{msg}");
    // Every evaluation is a row; the last bracket holds 12°.
    assert!(r.rows.len() >= 20 && r.rows.len() <= 80, "{}", r.rows.len());
    let best =
        r.rows.iter().min_by(|a, b| (a.metrics[0] - target).abs().total_cmp(&(b.metrics[0] - target).abs())).unwrap();
    assert!((best.values[0] - 12.0).abs() < 1e-5, "{msg}: best {:?}", best.values);
    // Resuming the finished search re-reads every evaluation and runs none.
    let again = run(&s, 1, out.path(), true, None);
    assert_eq!(again.ran, 0);
    assert_eq!(again.search, r.search);
}

#[test]
fn time_series_are_written_per_case_at_their_interval() {
    let base = spec("short-sweep.toml");
    let text = base
        .source_text
        .replace("values = [0, 1, 2]", "values = [1]")
        .replace("values = [0, 5, 10, 20]", "values = [5]")
        + "\n[timeseries]\nvariables = [\"SolarArray.energy\", \"SolarArray.total_power\"]\ninterval = 600.0\n";
    let mut s = StudySpec::from_str(&text, &base.base_dir).unwrap();
    s.source_path = base.source_path.clone();
    let out = tempfile::tempdir().unwrap();
    let mut exec = Embedded::new(&s, 1, Some(out.path().join("timeseries"))).unwrap();
    let r = run_study(
        &s,
        &mut exec,
        &RunStudy {
            out: out.path().to_path_buf(),
            resume: false,
            force: true,
            progress: false,
            max_cases: None,
            keep_rows: true,
        },
    )
    .unwrap();
    assert_eq!(r.rows.len(), 1);
    let text = std::fs::read_to_string(out.path().join("timeseries/case-000000.csv")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "time,SolarArray.energy,SolarArray.total_power");
    // 39600 … 46800 s every 600 s.
    assert_eq!(lines.len(), 1 + 13);
    let row = |i: usize| -> Vec<f64> { lines[i].split(',').map(|x| x.parse().unwrap()).collect() };
    assert_eq!(row(1)[0], 39600.0);
    assert_eq!(row(13)[0], 46800.0);
    // The metric from the energy output equals the series' last minus first value, bit for bit.
    assert_eq!(r.rows[0].metrics[2], (row(13)[1] - row(1)[1]) / 3.6e6);
}
