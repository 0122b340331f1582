//! The `aerostat` command refusing what is wrong (system descriptions, arguments, output paths)
//! with a message naming the culprit, and cleaning up its temporary folders when interrupted.
//! Needs the packaged FMUs (`cargo xtask package`).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

fn fmu_dir() -> PathBuf {
    let target = std::env::var("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root().join("target"));
    let d = target.join("fmu");
    assert!(d.join("Controller.fmu").exists(), "packaged FMUs not found in {}: run `cargo xtask package`", d.display());
    d
}

/// A private folder (also used as TMPDIR of the runs, to see their temporary folders).
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("aerostat-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn aerostat(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_aerostat"))
        .args(args)
        .arg("--fmu-dir")
        .arg(fmu_dir())
        .env("TMPDIR", dir)
        .output()
        .unwrap()
}

fn elevation_ssd() -> String {
    std::fs::read_to_string(root().join("examples/elevation-step.ssd")).unwrap()
}

/// Runs `aerostat run` on `ssd` text; returns (exit code, stderr).
fn run_text(name: &str, ssd: &str, extra: &[&str]) -> (i32, String, PathBuf) {
    let dir = scratch(name);
    let path = dir.join("system.ssd");
    std::fs::write(&path, ssd).unwrap();
    let out = dir.join("out.csv");
    let mut args = vec!["run", path.to_str().unwrap(), "--stop", "1", "--output", out.to_str().unwrap()];
    if !extra.contains(&"--step") {
        args.extend(["--step", "0.1"]);
    }
    args.extend_from_slice(extra);
    let o = aerostat(&dir, &args);
    (o.status.code().unwrap_or(-1), String::from_utf8_lossy(&o.stderr).into_owned(), dir)
}

fn refused(name: &str, ssd: &str, extra: &[&str], needles: &[&str]) {
    let (code, err, dir) = run_text(name, ssd, extra);
    assert_eq!(code, 1, "{name}: must fail: {err}");
    for n in needles {
        assert!(err.contains(n), "{name}: `{n}` missing from: {err}");
    }
    // and no temporary folder is left behind
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with("aerostat-"))
        .collect();
    assert!(left.is_empty(), "{name}: left {left:?}");
}

#[test]
fn the_unmodified_system_runs() {
    let (code, err, dir) = run_text("ok", &elevation_ssd(), &[]);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(dir.join("out.csv")).unwrap();
    assert_eq!(csv.lines().count(), 12);
}

#[test]
fn a_boolean_output_into_a_real_input_is_refused() {
    let ssd = elevation_ssd().replace(
        r#"startElement="Controller" startConnector="elevation_voltage""#,
        r#"startElement="Controller" startConnector="elevation_saturated""#,
    );
    refused(
        "bool-real",
        &ssd,
        &[],
        &["Controller.elevation_saturated", "ElevationDrive.voltage", "Boolean output to a Real input"],
    );
}

#[test]
fn two_connections_into_one_input_are_refused() {
    let ssd = elevation_ssd().replace(
        "</ssd:Connections>",
        r#"<ssd:Connection startElement="ElevationDrive" startConnector="current" endElement="Controller" endConnector="elevation_measured"/></ssd:Connections>"#,
    );
    refused("two-in", &ssd, &[], &["Controller.elevation_measured", "more than one incoming connection"]);
}

#[test]
fn two_components_with_one_name_are_refused() {
    let ssd = elevation_ssd().replace(r#"<ssd:Component name="ElevationDrive""#, r#"<ssd:Component name="Controller""#);
    refused("dup", &ssd, &[], &["two components are named `Controller`"]);
}

#[test]
fn connector_declarations_that_do_not_match_the_fmu_are_refused() {
    let base = elevation_ssd();
    let name =
        base.replace(r#"<ssd:Connector name="rate" kind="output">"#, r#"<ssd:Connector name="rates" kind="output">"#);
    refused("conn-name", &name, &[], &["connector `rates`", "ElevationDrive"]);
    let kind =
        base.replace(r#"<ssd:Connector name="rate" kind="output">"#, r#"<ssd:Connector name="rate" kind="input">"#);
    refused("conn-kind", &kind, &[], &["ElevationDrive.rate", "kind=\"input\"", "causality output"]);
    let ty = base.replace(
        r#"<ssd:Connector name="rate" kind="output"><ssc:Real/>"#,
        r#"<ssd:Connector name="rate" kind="output"><ssc:Boolean/>"#,
    );
    refused("conn-type", &ty, &[], &["ElevationDrive.rate", "declared Boolean", "is Real"]);
}

#[test]
fn text_that_is_not_xml_is_named_as_such() {
    refused("text", "Controller -> ElevationDrive\n", &[], &["system.ssd", "not XML"]);
}

#[test]
fn bad_arguments_are_refused() {
    let ssd = elevation_ssd();
    refused("interval", &ssd, &["--output-interval", "0"], &["--output-interval 0 must be positive"]);
    refused("interval-neg", &ssd, &["--output-interval=-1"], &["--output-interval -1 must be positive"]);
    refused("threads", &ssd, &["--threads", "0", "--algorithm", "jacobi"], &["--threads 0"]);
    refused("comp-step", &ssd, &["--component-step", "Controller=2"], &["Controller=2", "longer than the run"]);
    refused("tiny-step", &ssd, &["--step", "1e-9"], &["1.000e9 macro steps", "--force"]);
}

#[test]
fn a_missing_output_folder_is_not_created_and_io_errors_name_the_file() {
    let dir = scratch("outdir");
    let ssd = root().join("examples/elevation-step.ssd");
    let missing = dir.join("no/such/folder/out.csv");
    let o = aerostat(&dir, &["run", ssd.to_str().unwrap(), "--stop", "1", "--output", missing.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("no/such/folder") && err.contains("does not exist"), "{err}");
    assert!(!dir.join("no").exists(), "the folder was created");
    // An output path that is a folder: the error names it.
    let o = aerostat(&dir, &["run", ssd.to_str().unwrap(), "--stop", "1", "--output", dir.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains(&format!("cannot create the output file {}", dir.display())), "{err}");
}

extern "C" {
    fn kill(pid: i32, sig: i32) -> i32;
}

#[test]
fn temporary_folders_are_removed_on_sigint_sigterm_and_sigabrt() {
    use std::os::unix::process::ExitStatusExt;
    for (sig, name) in [(15, "term"), (2, "int"), (6, "abrt")] {
        let dir = scratch(name);
        let ssd = root().join("examples/elevation-step.ssd");
        let out = dir.join("out.csv");
        // 1e7 steps: runs for many seconds.
        let mut child = Command::new(env!("CARGO_BIN_EXE_aerostat"))
            .args(["run", ssd.to_str().unwrap(), "--stop", "1e5", "--step", "0.01", "--output", out.to_str().unwrap()])
            .arg("--fmu-dir")
            .arg(fmu_dir())
            .env("TMPDIR", &dir)
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let temps = || -> Vec<String> {
            std::fs::read_dir(&dir)
                .unwrap()
                .flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.starts_with("aerostat-fmu-"))
                .collect()
        };
        // Wait (at most 60 s) until it is stepping: both FMUs unpacked and rows written.
        let t0 = std::time::Instant::now();
        while !(temps().len() == 2 && std::fs::metadata(&out).map(|m| m.len() > 100_000).unwrap_or(false)) {
            assert!(t0.elapsed().as_secs() < 60, "the run did not start");
            assert!(child.try_wait().unwrap().is_none(), "the run ended early");
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
        unsafe { kill(child.id() as i32, sig) };
        let status = child.wait().unwrap();
        if sig == 6 {
            // an abort stays an abort (for the caller), after the cleanup
            assert_eq!(status.signal(), Some(6), "{status:?}");
        } else {
            assert_eq!(status.code(), Some(130), "signal {sig}");
        }
        assert!(temps().is_empty(), "signal {sig}: left {:?}", temps());
    }
}
