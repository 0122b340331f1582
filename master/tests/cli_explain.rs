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
    let head =
        format!("[system]\npath = {:?}\nstart = 39600.0\nstop = 46800.0\nstep = 60.0\n\n", system.to_str().unwrap());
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
keys = { expr = "integral(SolarArray.total_power)", from = 40000.0, to = 44000, unit = "J" }
inside = "integral(SolarArray.total_power, from = 40000, to = 44000)"
whole = "integral(SolarArray.total_power)"
mean = { expr = "mean(SolarArray.total_power)", from = 40000.0, to = 44000, unit = "W" }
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
    for ((k, w), m) in keys.iter().zip(&whole).zip(column(&h, &rows, "mean")) {
        // 4000 s of the 7200 s around noon, where the power is nearly flat: about 4000/7200 of it.
        let ratio = k / w;
        assert!((ratio - 4000.0 / 7200.0).abs() < 0.05, "the window was ignored: {k} vs whole-run {w}");
        // The windowed mean is the windowed integral over the window's length.
        assert!((m - k / 4000.0).abs() <= 1e-12 * m.abs(), "mean {m} vs integral / 4000 s {}", k / 4000.0);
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
        ("top level", format!("{FACTOR}{METRIC}"), &["`seeds`", "top level"]),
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
        ("system", format!("{FACTOR}{METRIC}"), &["`steps`", "[system]"]),
    ];
    for (what, body, needles) in bad {
        let (code, out) = if what == "system" || what == "top level" {
            // The [system] table is written by study_file(): add the key to it, or before it.
            let dir = tempfile::tempdir().unwrap();
            let p = study_file(dir.path(), &body);
            let t = std::fs::read_to_string(&p).unwrap();
            let t = if what == "system" {
                t.replace("step = 60.0", "step = 60.0\nsteps = 10")
            } else {
                format!("seeds = 3\n{t}")
            };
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
    let (code, out) =
        cases(&format!("{FACTOR}[metrics]\nx = {{ expr = \"mean(SolarArray.total_power)\", from = 60.0 }}\n"));
    assert_eq!(code, Some(0), "{out}");
    assert_eq!(out.lines().count(), 3, "{out}");
}

#[test]
fn an_empty_metric_window_is_refused() {
    let (code, out) =
        cases(&format!("{FACTOR}[metrics]\nx = {{ expr = \"mean(SolarArray.total_power)\", from = 150, to = 60 }}\n"));
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains("metric `x`") && out.contains("from = 150 to = 60"), "{out}");
    // Inside the expression: found when the metrics are compiled (validate, or each case of a run).
    let dir = tempfile::tempdir().unwrap();
    let p = study_file(
        dir.path(),
        &format!("{FACTOR}[metrics]\nx = \"mean(SolarArray.total_power, from = 150, to = 60)\"\n"),
    );
    let o = aerostat(&["validate", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("mean(): the window from = 150 to = 60 s is empty"), "{}", text(&o));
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

/// The platform folders under `binaries/` of an FMU archive, sorted (read here from the zip's
/// entry names, not by the master).
fn platforms_in(fmu: &std::path::Path) -> Vec<String> {
    let z = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let mut p: Vec<String> = z
        .file_names()
        .filter_map(|n| n.strip_prefix("binaries/")?.split('/').next().map(str::to_string))
        .filter(|p| !p.is_empty())
        .collect();
    p.sort();
    p.dedup();
    p
}

/// The attribute `name="..."` of the XML element that starts at `elem` (up to its `>`).
fn xml_attr(elem: &str, name: &str) -> Option<String> {
    let e = &elem[..elem.find('>')?];
    let k = format!(" {name}=\"");
    let i = e.find(&k)? + k.len();
    Some(e[i..i + e[i..].find('"')?].to_string())
}

#[test]
fn info_of_an_fmu_shows_the_variable_rows_of_its_model_description() {
    let fmu = fmu_dir().join("Thermal.fmu");
    let o = aerostat(&["info", fmu.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let out = String::from_utf8(o.stdout).unwrap();
    // The XML read here by plain text search, not by the master's parser.
    let mut xml = String::new();
    let f = std::fs::File::open(&fmu).unwrap();
    std::io::Read::read_to_string(
        &mut zip::ZipArchive::new(f).unwrap().by_name("modelDescription.xml").unwrap(),
        &mut xml,
    )
    .unwrap();
    let at = xml.find("name=\"n_elements\"").expect("n_elements in the XML");
    let sv = &xml[xml[..at].rfind("<ScalarVariable").unwrap()..];
    let typed = &sv[sv.find("<Integer").expect("n_elements is an Integer")..];
    let (start, min, max) =
        (xml_attr(typed, "start").unwrap(), xml_attr(typed, "min").unwrap(), xml_attr(typed, "max").unwrap());
    let row: Vec<&str> = out
        .lines()
        .map(str::split_whitespace)
        .map(|w| w.collect::<Vec<_>>())
        .find(|w| w.first() == Some(&"n_elements"))
        .expect("an n_elements row")
        .into_iter()
        .take(8)
        .collect();
    assert_eq!(row, ["n_elements", "parameter", "fixed", "Integer", "-", &start, &min, &max], "{out}");
    assert_eq!((start.as_str(), min.as_str(), max.as_str()), ("1000", "20", "19200"));
    let count = xml.matches("<ScalarVariable").count();
    assert!(out.contains(&format!("Variables ({count}):")), "{out}");
    let platforms = platforms_in(&fmu);
    assert!(platforms.contains(&"linux64".to_string()), "{platforms:?}");
    let platforms_line = format!("Platforms:        {}", platforms.join(", "));
    for needle in
        ["Model name:       Thermal", "FMI version:      2.0", platforms_line.as_str(), "Default experiment: start 0 s"]
    {
        assert!(out.contains(needle), "`{needle}` missing from:\n{out}");
    }
}

#[test]
fn info_of_a_system_counts_what_the_ssd_parser_reads() {
    let ssp = target().join("ssp/aerostat-midsummer.ssp");
    assert!(ssp.exists(), "run `cargo xtask package`");
    let (_, d) = aerostat_master::ssp::SystemSource::open(&ssp, &fmu_dir()).unwrap();
    assert_eq!(d.components.len(), 7);
    let o = aerostat(&["info", ssp.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let out = String::from_utf8(o.stdout).unwrap();
    assert!(out.contains(&format!("Components ({}):", d.components.len())), "{out}");
    assert!(out.contains(&format!("Connections ({}):", d.connections.len())), "{out}");
    assert!(out.contains(&format!("Parameter bindings ({}):", d.parameters.len())), "{out}");
    assert_eq!(out.lines().filter(|l| l.contains(" -> ")).count(), d.connections.len());
    for c in &d.connections {
        let line = format!("{}.{} -> {}.{}", c.start_element, c.start_connector, c.end_element, c.end_connector);
        assert!(out.contains(&line), "`{line}` missing");
    }
    let platforms = platforms_in(&fmu_dir().join("Thermal.fmu")).join(", ");
    assert!(out.contains(&format!("Thermal (FMI 2.0; {platforms})")), "{out}");
}

#[test]
fn info_of_a_study_gives_as_many_cases_as_study_cases_lists() {
    for name in ["table-3.1.toml", "valve-sizing.toml", "gust-monte-carlo.toml"] {
        let study = root().join("examples/studies").join(name);
        let listed = aerostat(&["study", "cases", study.to_str().unwrap()]);
        assert_eq!(listed.status.code(), Some(0), "{}", text(&listed));
        let n = String::from_utf8(listed.stdout).unwrap().lines().count() - 1;
        let o = aerostat(&["info", study.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o));
        let out = String::from_utf8(o.stdout).unwrap();
        assert!(out.contains(&format!("Cases:            {n}\n")), "{name}: {n} cases listed, info says:\n{out}");
        let spec = aerostat_master::study::StudySpec::from_file(&study).unwrap();
        assert!(out.contains(&format!("Factors ({}):", spec.factors.len())), "{out}");
        assert!(out.contains(&format!("Metrics ({}):", spec.metrics.len())), "{out}");
        for (m, s) in &spec.metrics.0 {
            assert!(out.lines().any(|l| l.trim_start().starts_with(m.as_str()) && l.contains(&s.expr)), "{m}: {out}");
        }
    }
}

#[test]
fn validate_lists_every_fault_of_a_system_and_passes_a_good_one() {
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read_to_string(root().join("examples/elevation-step.ssd")).unwrap();
    let bad = good
        .replace("name=\"initial_angle\"", "name=\"initial_anglex\"")
        .replace("endConnector=\"voltage\"", "endConnector=\"volts\"")
        .replace("name=\"current\" kind=\"output\"", "name=\"current\" kind=\"input\"");
    assert_ne!(bad, good);
    let (gp, bp) = (dir.path().join("good.ssd"), dir.path().join("bad.ssd"));
    std::fs::write(&gp, good).unwrap();
    std::fs::write(&bp, bad).unwrap();
    let fd = fmu_dir();
    let o = aerostat(&["validate", gp.to_str().unwrap(), "--fmu-dir", fd.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let o = aerostat(&["validate", bp.to_str().unwrap(), "--fmu-dir", fd.to_str().unwrap()]);
    let out = text(&o);
    assert_eq!(o.status.code(), Some(2), "{out}");
    for needle in
        ["3 problem(s)", "initial_anglex", "no variable `volts`", "ElevationDrive.current is declared kind=\"input\""]
    {
        assert!(out.contains(needle), "`{needle}` missing from:\n{out}");
    }
    // A run refuses the same file, and names every fault too.
    let csv = dir.path().join("out.csv");
    let o = aerostat(&[
        "run",
        bp.to_str().unwrap(),
        "--fmu-dir",
        fd.to_str().unwrap(),
        "--stop",
        "1",
        "--output",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("initial_anglex") && text(&o).contains("volts"), "{}", text(&o));
}

#[test]
fn validate_lists_every_fault_of_a_study_and_passes_a_good_one() {
    let dir = tempfile::tempdir().unwrap();
    let good = study_file(dir.path(), &format!("{FACTOR}{METRIC}"));
    let o = aerostat(&["validate", good.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let bad_dir = tempfile::tempdir().unwrap();
    let bad = study_file(
        bad_dir.path(),
        "[parameters]\n\"SolarArray.no_such_parameter\" = 1.0\n\
         [[factor]]\nname = \"SolarArray.configuratio\"\nvalues = [0, 1]\n\
         [metrics]\np = \"max(SolarArray.total_powr)\"\nq = \"final(SolarArray.energy)\"\n\
         [timeseries]\nvariables = [\"Atmosphere.no_output\"]\n",
    );
    let o = aerostat(&["validate", bad.to_str().unwrap()]);
    let out = text(&o);
    assert_eq!(o.status.code(), Some(2), "{out}");
    for needle in [
        "4 problem(s)",
        "SolarArray has no variable `no_such_parameter`",
        "SolarArray has no variable `configuratio`",
        "`SolarArray.total_powr`, which is not an output",
        "`Atmosphere.no_output` is not an output",
    ] {
        assert!(out.contains(needle), "`{needle}` missing from:\n{out}");
    }
}

#[test]
fn validate_checks_an_fmu_archive_for_this_platform() {
    let o = aerostat(&["validate", fmu_dir().join("Thermal.fmu").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    // The same modelDescription without binaries/linux64.
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("NoBinary.fmu");
    let mut src = zip::ZipArchive::new(std::fs::File::open(fmu_dir().join("Thermal.fmu")).unwrap()).unwrap();
    let mut w = zip::ZipWriter::new(std::fs::File::create(&p).unwrap());
    for i in 0..src.len() {
        let f = src.by_index(i).unwrap();
        if !f.name().starts_with("binaries/") {
            w.raw_copy_file(f).unwrap();
        }
    }
    w.finish().unwrap();
    let o = aerostat(&["validate", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("no binaries/linux64/Thermal.so for this platform (binaries for: none)"), "{}", text(&o));
    // Not an archive at all.
    std::fs::write(&p, "not a zip").unwrap();
    let o = aerostat(&["validate", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("not a zip archive"), "{}", text(&o));
}

#[test]
fn completions_for_every_shell_name_the_subcommands() {
    for (shell, marker) in [
        ("bash", "complete -F _aerostat"),
        ("zsh", "#compdef aerostat"),
        ("fish", "complete -c aerostat"),
        ("powershell", "Register-ArgumentCompleter"),
    ] {
        let o = aerostat(&["completions", shell]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o));
        let s = String::from_utf8(o.stdout).unwrap();
        assert!(s.contains(marker), "{shell}: no `{marker}`");
        for sub in ["run", "info", "validate", "study", "--fmu-dir"] {
            assert!(s.contains(sub), "{shell}: `{sub}` missing");
        }
    }
    // The bash script is valid bash.
    let o = aerostat(&["completions", "bash"]);
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("aerostat.bash");
    std::fs::write(&p, &o.stdout).unwrap();
    if let Ok(b) = Command::new("bash").arg("-n").arg(&p).output() {
        assert!(b.status.success(), "{}", String::from_utf8_lossy(&b.stderr));
    }
    let o = aerostat(&["completions", "tcsh"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("tcsh"), "{}", text(&o));
}

#[test]
fn version_names_the_commit_it_was_built_from() {
    let o = aerostat(&["--version"]);
    let v = String::from_utf8(o.stdout).unwrap();
    assert!(v.starts_with(&format!("aerostat {} (commit ", env!("CARGO_PKG_VERSION"))), "{v}");
    let head = Command::new("git").args(["rev-parse", "--short", "HEAD"]).current_dir(root()).output();
    match head {
        Ok(h) if h.status.success() => {
            let h = String::from_utf8(h.stdout).unwrap();
            assert!(v.contains(&format!("(commit {})", h.trim())), "{v} vs HEAD {h}");
        }
        // No git or no repository (a source tarball): the build stamps "unknown".
        _ => assert!(v.contains("(commit unknown)"), "{v}"),
    }
}

/// The issue's own example: the elevation step's mean pointing error from 60 s to 150 s, against
/// the whole run's (the window used to be ignored, giving the second for the first).
#[test]
fn the_issue_window_example_gives_the_windowed_mean() {
    let dir = tempfile::tempdir().unwrap();
    let system = root().join("examples/elevation-step.ssd");
    let study = dir.path().join("study.toml");
    std::fs::write(
        &study,
        format!(
            "[system]\npath = {:?}\nstart = 0.0\nstop = 150.0\nstep = 0.01\n[metrics]\n\
             windowed = {{ expr = \"mean(abs(Controller.elevation_error_deg))\", from = 60.0, to = 150.0 }}\n\
             inside = \"mean(abs(Controller.elevation_error_deg), from = 60, to = 150)\"\n\
             whole = \"mean(abs(Controller.elevation_error_deg))\"\n",
            system.to_str().unwrap()
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = aerostat(&["study", "run", study.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let (h, rows) = results(&out);
    let (w, i, whole) =
        (column(&h, &rows, "windowed")[0], column(&h, &rows, "inside")[0], column(&h, &rows, "whole")[0]);
    assert_eq!(w, i);
    // The 90° step has settled by 60 s: under a degree after it, tens of degrees over the run.
    assert!(w > 0.0 && w < 1.0, "windowed {w}");
    assert!(whole > 20.0 * w, "whole {whole} vs windowed {w}");
}
