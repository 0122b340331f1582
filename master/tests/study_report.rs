//! `aerostat study report`: the page of a real study's results folder (needs the packaged FMUs:
//! `cargo xtask package`). The browser side (no console error, sorting) is checked by
//! tests/python/test_report.py in headless Chromium.

use aerostat_master::study::report::write_report;
use aerostat_master::study::results::{fmt, read_rows, TABLE};
use aerostat_master::study::{run_study, Embedded, RunStudy, StudySpec};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

fn run(name: &str, out: &Path) -> StudySpec {
    let target = std::env::var("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root().join("target"));
    std::env::set_var("AEROSTAT_FMU_DIR", target.join("fmu"));
    let spec = StudySpec::from_file(&root().join("master/tests/study-files").join(name)).unwrap();
    let mut exec = Embedded::new(&spec, 1, None).unwrap();
    let how = RunStudy {
        out: out.to_path_buf(),
        resume: false,
        force: true,
        progress: false,
        max_cases: None,
        keep_rows: false,
    };
    run_study(&spec, &mut exec, &how).unwrap();
    spec
}

/// The text between `<tbody>` and `</tbody>` of the table with this id.
fn table_body<'a>(html: &'a str, id: &str) -> &'a str {
    let start = html.find(&format!("<table id=\"{id}\">")).unwrap_or_else(|| panic!("no table {id}"));
    let body = &html[start..];
    let b = body.find("<tbody>").unwrap() + "<tbody>".len();
    &body[b..body.find("</tbody>").unwrap()]
}

#[test]
fn the_report_holds_every_case_every_metric_value_and_one_figure_per_metric() {
    let out = tempfile::tempdir().unwrap();
    let spec = run("short-sweep.toml", out.path());
    let path = write_report(out.path(), None).unwrap();
    assert_eq!(path, out.path().join("report.html"));
    let html = std::fs::read_to_string(&path).unwrap();

    let rows = read_rows(&out.path().join(TABLE), &spec).unwrap();
    assert_eq!(rows.len(), 12);
    let body = table_body(&html, "cases");
    assert_eq!(body.matches("<tr").count(), rows.len());
    // Every metric value of every case is in the table exactly as the results table writes it.
    for r in &rows {
        for v in r.metrics.iter().chain(&r.values) {
            assert!(body.contains(&format!("data-v=\"{}\"", fmt(*v))), "value {v} of case {} missing", r.case);
        }
    }
    // Units from the manifest in the headers.
    assert!(html.contains("<th>energy_kwh (kWh)</th>"), "no unit in the header");
    assert!(html.contains("<th>pointing_error_deg (deg)</th>"));
    // A grid of 3 configurations x 4 pointing errors: each metric against the pointing error
    // (the factor with more values), one line per configuration.
    assert_eq!(html.matches("<figure>").count(), spec.metrics.len());
    assert!(html.contains("peak_power_w against pointing_error_deg"));
    assert_eq!(html.matches("configuration = ").count(), 3 * spec.metrics.len(), "one legend entry per configuration");
    // Self-contained: nothing is loaded from elsewhere (the SVG namespace is a name, not a load).
    assert!(!html.contains(" src="), "the page loads a resource");
    assert!(!html.contains(" href="), "the page links a resource");
    let urls = html.matches("http").count();
    assert_eq!(urls, html.matches("http://www.w3.org/2000/svg").count(), "a URL other than the SVG namespace");
    assert!(html.contains("<h2>Failed cases (0)</h2>"));
}

#[test]
fn the_report_lists_each_failed_case_with_its_error() {
    let out = tempfile::tempdir().unwrap();
    let spec = run("bad-month.toml", out.path());
    write_report(out.path(), None).unwrap();
    let html = std::fs::read_to_string(out.path().join("report.html")).unwrap();
    let rows = read_rows(&out.path().join(TABLE), &spec).unwrap();
    let failed: Vec<_> = rows.iter().filter(|r| !r.ok).collect();
    assert_eq!(failed.len(), 1);
    assert!(html.contains(&format!("<h2>Failed cases ({})</h2>", failed.len())));
    let body = table_body(&html, "failures");
    assert!(body.contains(&format!("<td>{}</td>", failed[0].case)));
    assert!(failed[0].error.contains("start_month"));
    // The message as written by the runner, HTML-escaped.
    let escaped = failed[0]
        .error
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&#39;");
    assert!(body.contains(&escaped), "error text missing: {}", failed[0].error);
    assert_eq!(table_body(&html, "cases").matches("<tr class=\"failed\">").count(), 1);
}

#[test]
fn a_folder_without_a_finished_table_is_refused_with_what_to_do() {
    let dir = tempfile::tempdir().unwrap();
    let e = write_report(dir.path(), None).unwrap_err().to_string();
    assert!(e.contains("no results.csv") && e.contains("--resume"), "{e}");
}
