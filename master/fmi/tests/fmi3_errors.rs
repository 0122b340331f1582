//! The FMI 3.0 importer on the packaged twins (`target/fmu3`, after `cargo xtask package`) and on
//! broken archives: errors name the file, the instance, the call, the status and the time, and
//! the model kind follows the description's `fmiVersion`.

use cosim_core::component::{Model, ModelKind, StepResult};
use std::io::Write;
use std::path::{Path, PathBuf};

fn target() -> PathBuf {
    std::env::var("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|_| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target"))
}

fn packaged(dir: &str, file: &str) -> PathBuf {
    let p = target().join(dir).join(file);
    assert!(p.exists(), "{}: run `cargo xtask package` first", p.display());
    p
}

fn scratch(name: &str) -> PathBuf {
    let dir = target().join("fmi3-errors-test");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn write_fmu(path: &Path, description: &str) {
    let mut z = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    z.start_file("modelDescription.xml", zip::write::SimpleFileOptions::default()).unwrap();
    z.write_all(description.as_bytes()).unwrap();
    z.finish().unwrap();
}

fn description_of(fmu: &Path) -> String {
    let mut z = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    std::io::read_to_string(z.by_name("modelDescription.xml").unwrap()).unwrap()
}

#[test]
fn the_kind_follows_the_fmi_version_and_the_interfaces_agree() {
    let m3 = fmi_import::load_model(&packaged("fmu3", "ElevationDrive-fmi3.fmu")).unwrap();
    let m2 = fmi_import::load_model(&packaged("fmu", "ElevationDrive.fmu")).unwrap();
    assert_eq!((m2.kind(), m3.kind()), (ModelKind::Fmi2, ModelKind::Fmi3));
    // the FMI 3.0 twin adds the independent variable `time`, else the same variables
    let strip =
        |m: &dyn Model| m.interface().variables.iter().filter(|v| v.name != "time").cloned().collect::<Vec<_>>();
    assert_eq!(strip(&*m2), strip(&*m3));
    assert_eq!(m3.interface().can_save_state, m2.interface().can_save_state);
    assert_eq!(m3.unit("voltage"), m2.unit("voltage"));
    assert_eq!(m3.unit("gear_ratio").as_deref(), Some("1"));
}

#[test]
fn a_step_error_names_the_file_the_instance_the_call_the_status_and_the_time() {
    let model = fmi_import::load_model(&packaged("fmu3", "ElevationDrive-fmi3.fmu")).unwrap();
    let mut c = model.instantiate("drive", false).unwrap();
    c.setup_experiment(5.0, Some(10.0)).unwrap();
    c.enter_initialization_mode().unwrap();
    c.exit_initialization_mode().unwrap();
    assert_eq!(c.do_step(5.0, 0.5, false).unwrap(), StepResult::Complete);
    let e = c.do_step(5.5, -1.0, false).unwrap_err().to_string();
    for part in ["drive", "ElevationDrive-fmi3.fmu", "fmi3DoStep", "fmi3Error", "t = 5.5 s", "FMU log"] {
        assert!(e.contains(part), "{part:?} missing from: {e}");
    }
    // an unknown value reference is refused by the FMU, named by the call
    let e = c.get_real(&[999_999], &mut [0.0]).unwrap_err().to_string();
    assert!(e.contains("fmi3GetFloat64") && e.contains("drive"), "{e}");
    let e = c.get_real(&[0, 1], &mut [0.0]).unwrap_err().to_string();
    assert!(e.contains("2 references, 1 values"), "{e}");
}

#[test]
fn fmu_state_saved_and_restored_reproduces_the_steps() {
    let model = fmi_import::load_model(&packaged("fmu3", "ElevationDrive-fmi3.fmu")).unwrap();
    let vr = |n: &str| model.interface().variable(n).unwrap().value_reference;
    let (voltage, rate) = (vr("voltage"), vr("rate"));
    let mut c = model.instantiate("drive", false).unwrap();
    c.setup_experiment(0.0, None).unwrap();
    c.enter_initialization_mode().unwrap();
    c.exit_initialization_mode().unwrap();
    c.set_real(&[voltage], &[24.0]).unwrap();
    c.do_step(0.0, 0.1, false).unwrap();
    let saved = c.save_state().unwrap();
    let mut first = [0.0; 3];
    for (k, v) in first.iter_mut().enumerate() {
        c.do_step(0.1 + 0.1 * k as f64, 0.1, false).unwrap();
        c.get_real(&[rate], std::slice::from_mut(v)).unwrap();
    }
    c.restore_state(saved, 0.1).unwrap();
    for (k, v) in first.iter().enumerate() {
        c.do_step(0.1 + 0.1 * k as f64, 0.1, false).unwrap();
        let mut again = [0.0];
        c.get_real(&[rate], &mut again).unwrap();
        assert_eq!(again[0].to_bits(), v.to_bits(), "step {k}");
    }
    assert!(first[0] != first[2] && first[2] != 0.0, "the drive moves: {first:?}");
    assert!(c.restore_state(7, 0.0).unwrap_err().to_string().contains("no saved state 7"));
}

#[test]
fn booleans_and_integers_cross_as_fmi3_types() {
    let model = fmi_import::load_model(&packaged("fmu3", "Controller-fmi3.fmu")).unwrap();
    let i = model.interface();
    let b = i.variables.iter().find(|v| v.var_type == model_description::VarType::Boolean).unwrap();
    let n = i.variables.iter().find(|v| v.var_type == model_description::VarType::Integer).unwrap();
    let m2 = fmi_import::load_model(&packaged("fmu", "Controller.fmu")).unwrap();
    let mut c3 = model.instantiate("c3", false).unwrap();
    let mut c2 = m2.instantiate("c2", false).unwrap();
    for c in [&mut c3, &mut c2] {
        c.setup_experiment(0.0, None).unwrap();
        c.enter_initialization_mode().unwrap();
    }
    let (mut b3, mut b2, mut n3, mut n2) = ([false], [true], [0], [1]);
    c3.get_boolean(&[b.value_reference], &mut b3).unwrap();
    c2.get_boolean(&[b.value_reference], &mut b2).unwrap();
    c3.get_integer(&[n.value_reference], &mut n3).unwrap();
    c2.get_integer(&[n.value_reference], &mut n2).unwrap();
    assert_eq!((b3, n3), (b2, n2), "{} and {} read alike in both standards", b.name, n.name);
}

#[test]
fn broken_archives_are_refused_naming_the_file_and_the_reason() {
    let bad = scratch("bad-version.fmu");
    write_fmu(&bad, r#"<fmiModelDescription fmiVersion="4.0" modelName="x"/>"#);
    let e = fmi_import::load_model(&bad).err().unwrap().to_string();
    assert!(e.contains("bad-version.fmu") && e.contains("fmiVersion=\"4.0\""), "{e}");

    let no_binary = scratch("no-binary.fmu");
    write_fmu(&no_binary, &description_of(&packaged("fmu3", "Controller-fmi3.fmu")));
    let e = fmi_import::load_model(&no_binary).err().unwrap().to_string();
    assert!(
        e.contains("no-binary.fmu") && e.contains(&format!("binaries/{}/Controller", fmi_import::PLATFORM3.0)),
        "{e}"
    );
    assert!(e.contains("binaries for: none"), "{e}");

    let token = scratch("no-token.fmu");
    let xml = description_of(&packaged("fmu3", "Controller-fmi3.fmu"));
    let start = xml.find(" instantiationToken=\"").unwrap();
    let end = start + 1 + xml[start + 1..].find("\" ").unwrap() + 1;
    write_fmu(&token, &format!("{}{}", &xml[..start], &xml[end..]));
    let e = fmi_import::load_model(&token).err().unwrap().to_string();
    assert!(e.contains("no-token.fmu") && e.contains("instantiationToken"), "{e}");

    let e = fmi_import::load_model(&scratch("absent.fmu")).err().unwrap().to_string();
    assert!(e.contains("absent.fmu"), "{e}");
}
