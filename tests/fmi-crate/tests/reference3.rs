//! The seven FMI 3.0 twins through the `fmi` crate's `fmi3` importer: each default experiment
//! against its FMI 2.0 twin's `fmus/*/<Id>_ref.csv`, bit for bit. The figures go to
//! `<target>/interop/fmi-crate-fmi3.json`, which the pytest interop matrix reads.

use fmi_crate_interop::fmi3::run_against_reference3;
use fmi_crate_interop::{fmu3_dir, read_csv, root};

#[test]
fn every_fmi3_twin_runs_its_default_experiment_as_the_reference_csv_bit_for_bit() {
    let root = root();
    let mut refs: Vec<_> = std::fs::read_dir(root.join("fmus"))
        .unwrap()
        .flatten()
        .flat_map(|d| std::fs::read_dir(d.path()).into_iter().flatten().flatten())
        .map(|e| e.path())
        .filter(|p| p.to_string_lossy().ends_with("_ref.csv"))
        .collect();
    refs.sort();
    assert_eq!(refs.len(), 7, "{refs:?}");
    let mut json = Vec::new();
    let mut failures = Vec::new();
    for r in &refs {
        let id = r.file_name().unwrap().to_string_lossy().trim_end_matches("_ref.csv").to_string();
        let fmu = fmu3_dir().join(format!("{id}-fmi3.fmu"));
        let table = read_csv(r).unwrap();
        let (ok, cell) = match run_against_reference3(&fmu, &table) {
            Ok(a) if a.differing == 0 => (
                true,
                format!(
                    "bit for bit, {} cols x {} rows (description adapted to fmi-schema 0.8, see src/fmi3.rs)",
                    a.columns, a.rows
                ),
            ),
            Ok(a) => (
                false,
                format!(
                    "FAILS: {} of {} values differ, first {}",
                    a.differing,
                    a.columns * a.rows,
                    a.first_difference.unwrap_or_default()
                ),
            ),
            Err(e) => (false, format!("FAILS: {e}")),
        };
        println!("{id}-fmi3: fmi crate (fmi3) vs {id}_ref.csv {cell}");
        if !ok {
            failures.push(format!("{id}: {cell}"));
        }
        let cell = cell.replace('\\', "/").replace('"', "'");
        json.push(format!("\"{id}\": {{\"ok\": {ok}, \"cell\": \"{cell}\"}}"));
    }
    let target =
        std::env::var("AEROSTAT_TARGET_DIR").map(std::path::PathBuf::from).unwrap_or_else(|_| root.join("target"));
    let out = target.join("interop");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("fmi-crate-fmi3.json"), format!("{{\n  {}\n}}\n", json.join(",\n  "))).unwrap();
    assert!(failures.is_empty(), "{failures:#?}");
}
