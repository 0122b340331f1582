//! The command line explains itself and never returns a quiet wrong answer: study files refuse
//! unknown keys (naming the key and its table), a metric's `from`/`to` window is applied, a study
//! with failed cases exits with status 3, `aerostat info` / `validate` describe and check FMUs,
//! systems and study files, `completions` and `--version`.
//! Needs the packaged FMUs and SSPs (`cargo xtask package`).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

fn target() -> PathBuf {
    std::env::var("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root().join("target"))
}

fn fmu_dir() -> PathBuf {
    let d = target().join("fmu");
    assert!(d.join("Thermal.fmu").exists(), "packaged FMUs not found in {}: run `cargo xtask package`", d.display());
    d
}

fn aerostat(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_aerostat")).args(args).env("AEROSTAT_FMU_DIR", fmu_dir()).output().unwrap()
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

/// A study file in a temporary folder whose system is examples/solar-midsummer.ssd.
fn study_file(dir: &Path, body: &str) -> PathBuf {
    let system = root().join("examples/solar-midsummer.ssd");
    let head = format!(
        "[system]\npath = {:?}\nstart = 39600.0\nstop = 46800.0\nstep = 60.0\n\n",
        system.to_str().unwrap()
    );
    let p = dir.join("study.toml");
    std::fs::write(&p, format!("{head}{body}")).unwrap();
    p
}

/// `results.csv` as (header, rows).
fn results(out: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(out.join("results.csv")).unwrap();
    let h = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r.records().map(|x| x.unwrap().iter().map(String::from).collect()).collect();
    (h, rows)
}

fn column(h: &[String], rows: &[Vec<String>], name: &str) -> Vec<f64> {
    let i = h.iter().position(|c| c == name).unwrap_or_else(|| panic!("no column {name} in {h:?}"));
    rows.iter().map(|r| r[i].parse().unwrap()).collect()
}

#[test]
fn a_metric_window_written_as_keys_equals_the_window_inside_the_expression() {
    let dir = tempfile::tempdir().unwrap();
    let study = study_file(
        dir.path(),
        r#"[[factor]]
name = "pointing_error_deg"
set = "SolarArray.pointing_error_offset"
values = [0, 10]
scale = 0.017453292519943295

[metrics]
keys = { expr = "mean(SolarArray.total_power)", from = 40000.0, to = 44000, unit = "W" }
inside = "mean(SolarArray.total_power, from = 40000, to = 44000)"
whole = "mean(SolarArray.total_power)"
# A window key is the default of every aggregation; one given in the call wins.
mixed = { expr = "max(SolarArray.total_power) - max(SolarArray.total_power, to = 46800)", to = 40000 }
"#,
    );
    let out = dir.path().join("out");
    let o = aerostat(&["study", "run", study.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let (h, rows) = results(&out);
    let (keys, inside, whole) = (column(&h, &rows, "keys"), column(&h, &rows, "inside"), column(&h, &rows, "whole"));
    assert_eq!(keys, inside, "the window keys must give what the window in the call gives");
    for (k, w) in keys.iter().zip(&whole) {
        // Around noon the power rises to a peak: a window that cuts the morning differs.
        assert!((k - w).abs() > 1e-3 * w.abs(), "the window was ignored: {k} vs whole-run {w}");
    }
    // The morning (to 40000 s) peaks below the whole window's peak.
    for m in column(&h, &rows, "mixed") {
        assert!(m < 0.0, "mixed = {m}");
    }
}

/// `study cases` on a study text (fast: no run), returning (exit code, output).
fn cases(body: &str) -> (Option<i32>, String) {
    let dir = tempfile::tempdir().unwrap();
    let study = study_file(dir.path(), body);
    let o = aerostat(&["study", "cases", study.to_str().unwrap()]);
    (o.status.code(), text(&o))
}

const FACTOR: &str = "[[factor]]\nname = \"SolarArray.configuration\"\nvalues = [0, 1]\n";
const METRIC: &str = "[metrics]\np = \"max(SolarArray.total_power)\"\n";

#[test]
fn unknown_keys_are_refused_in_every_table_with_the_key_and_the_table() {
    let bad: [(&str, String, &[&str]); 9] = [
        ("metric", format!("{FACTOR}[metrics]\nx = {{ expr = \"mean(SolarArray.total_power)\", window = 60.0 }}\n"), &[
            "`window`",
            "metric `x`",
            "from, to",
        ]),
        ("top level", format!("seeds = 3\n{FACTOR}{METRIC}"), &["`seeds`", "top level"]),
        ("factor", format!("[[factor]]\nname = \"SolarArray.configuration\"\nvalues = [0]\nstep = 1\n{METRIC}"), &[
            "`step`",
            "[[factor]]",
        ]),
        (
            "distribution",
            format!(
                "[[factor]]\nname = \"SolarArray.configuration\"\ndistribution = {{ kind = \"uniform\", low = 0, high = 1, seed = 2 }}\n[design]\nsamples = 2\n{METRIC}"
            ),
            &["`seed`", "distribution"],
        ),
        (
            "day_of_year",
            format!("[[factor]]\nname = \"day\"\nday_of_year = {{ year = 2026, first = 3 }}\n{METRIC}"),
            &["`first`", "day_of_year"],
        ),
        ("design", format!("{FACTOR}[design]\nsample = 3\n{METRIC}"), &["`sample`", "[design]"]),
        ("timeseries", format!("{FACTOR}{METRIC}[timeseries]\nvariables = []\nevery = 3\n"), &["`every`", "[timeseries]"]),
        (
            "search",
            format!(
                "[[factor]]\nname = \"SolarArray.pointing_error_offset\"\nbounds = [0, 1]\n{METRIC}[search]\nmethod = \"bisection\"\nmetric = \"p\"\ntol = 1\n"
            ),
            &["`tol`", "[search]"],
        ),
        ("system", "".to_string(), &["`steps`", "[system]"]),
    ];
    for (what, body, needles) in bad {
        let (code, out) = if what == "system" {
            // The [system] table is written by study_file(): add the key to it.
            let dir = tempfile::tempdir().unwrap();
            let p = study_file(dir.path(), &format!("{FACTOR}{METRIC}"));
            let t = std::fs::read_to_string(&p).unwrap().replace("step = 60.0", "step = 60.0\nsteps = 10");
            std::fs::write(&p, t).unwrap();
            let o = aerostat(&["study", "cases", p.to_str().unwrap()]);
            (o.status.code(), text(&o))
        } else {
            cases(&body)
        };
        assert_eq!(code, Some(1), "{what}: must be refused:\n{out}");
        for n in needles {
            assert!(out.contains(n), "{what}: `{n}` missing from:\n{out}");
        }
    }
    // The same files without the unknown key are accepted (the refusals above are about the key).
    let (code, out) = cases(&format!("{FACTOR}[metrics]\nx = {{ expr = \"mean(SolarArray.total_power)\", from = 60.0 }}\n"));
    assert_eq!(code, Some(0), "{out}");
    assert_eq!(out.lines().count(), 3, "{out}");
}

#[test]
fn an_empty_metric_window_is_refused() {
    let (code, out) = cases(&format!("{FACTOR}[metrics]\nx = {{ expr = \"mean(SolarArray.total_power)\", from = 150, to = 60 }}\n"));
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains("metric `x`") && out.contains("from = 150 to = 60"), "{out}");
    let (code, out) = cases(&format!("{FACTOR}[metrics]\nx = \"mean(SolarArray.total_power, from = 150, to = 60)\"\n"));
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains("from = 150 to = 60"), "{out}");
}

#[test]
fn a_study_with_failed_cases_exits_3_and_keeps_every_result() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let study = root().join("master/tests/study-files/bad-month.toml");
    let o = aerostat(&["study", "run", study.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(o.status.code(), Some(3), "{}", text(&o));
    assert!(text(&o).contains("1 of 3 cases failed"), "{}", text(&o));
    let (h, rows) = results(&out);
    let status = h.iter().position(|c| c == "status").unwrap();
    let st: Vec<&str> = rows.iter().map(|r| r[status].as_str()).collect();
    assert_eq!(st, ["ok", "failed", "ok"]);
    // and the exit status is documented where a user looks
    let help = text(&aerostat(&["study", "run", "--help"]));
    assert!(help.contains("status 3"), "{help}");
}
