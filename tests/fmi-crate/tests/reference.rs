//! The seven FMUs through the `fmi` crate: each default experiment against `fmus/*/<Id>_ref.csv`.
//! The figures go to `<target>/interop/fmi-crate.json`, which the pytest interop matrix reads.

use fmi_crate_interop::{fmu_dir, read_csv, root, run_against_reference};

/// Same binary, same calls as the master's run that wrote the CSV: only the CSV text's rounding.
const TOLERANCE: f64 = 1e-9;
/// Smallest column magnitude a difference is measured against (as tests/python/interop.py).
const SCALE_FLOOR: f64 = 1e-6;

#[test]
fn every_fmu_runs_its_default_experiment_as_its_reference_csv() {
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
        let fmu = fmu_dir().join(format!("{id}.fmu"));
        let table = read_csv(r).unwrap();
        match run_against_reference(&fmu, &table, SCALE_FLOOR) {
            Ok(a) => {
                let cell = format!(
                    "ok, {} cols x {} rows, max rel {:.1e} ({})",
                    a.columns, a.rows, a.worst_rel, a.worst_column
                );
                println!("{id}: fmi crate vs {id}_ref.csv {cell}");
                if a.worst_rel > TOLERANCE {
                    failures.push(format!("{id}: {cell}"));
                }
                json.push(format!(
                    "\"{id}\": {{\"ok\": true, \"worst_rel\": {:e}, \"cell\": \"{cell}\"}}",
                    a.worst_rel
                ));
            }
            Err(e) => {
                println!("{id}: FAILS {e}");
                failures.push(format!("{id}: {e}"));
                let e = e.replace('\\', "/").replace('"', "'");
                json.push(format!("\"{id}\": {{\"ok\": false, \"worst_rel\": 1e300, \"cell\": \"FAILS: {e}\"}}"));
            }
        }
    }
    let target =
        std::env::var("AEROSTAT_TARGET_DIR").map(std::path::PathBuf::from).unwrap_or_else(|_| root.join("target"));
    let out = target.join("interop");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("fmi-crate.json"), format!("{{\n  {}\n}}\n", json.join(",\n  "))).unwrap();
    assert!(failures.is_empty(), "{failures:#?}");
}
