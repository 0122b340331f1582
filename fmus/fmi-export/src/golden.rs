//! The check behind the test that [`export_fmu!`](crate::export_fmu) adds to every FMU crate:
//! the generated `modelDescription.xml` must equal, byte for byte, the golden file
//! `tests/golden/modelDescription/<ModelIdentifier>.xml` of the workspace, so that a change of
//! declaration that alters the interface (a value reference, a unit, a start value, the GUID)
//! cannot go unnoticed. After an intended interface change, rerun the test with
//! `AEROSTAT_BLESS_GOLDEN=1` to rewrite the golden file, and commit it.

use std::path::{Path, PathBuf};

/// Path of the golden description of `identifier`, from the manifest directory of an FMU crate
/// (`fmus/<crate>`).
pub fn golden_path(manifest_dir: &str, identifier: &str) -> PathBuf {
    Path::new(manifest_dir).join("../../tests/golden/modelDescription").join(format!("{identifier}.xml"))
}

/// Panics with the first differing line unless `xml` equals the golden file.
pub fn assert_model_description(xml: &str, identifier: &str, manifest_dir: &str) {
    let path = golden_path(manifest_dir, identifier);
    if std::env::var_os("AEROSTAT_BLESS_GOLDEN").is_some() {
        std::fs::write(&path, xml).unwrap_or_else(|e| panic!("writing {}: {e}", path.display()));
        return;
    }
    let golden = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{identifier}: no golden description at {} ({e})", path.display()));
    if golden == xml {
        return;
    }
    // the GUID hashes the whole description, so report the first difference besides it
    let strip = |l: &str| match (l.find(" guid=\"{"), l.find("}\"")) {
        (Some(a), Some(b)) if b > a => format!("{}{}", &l[..a], &l[b + 2..]),
        _ => l.to_string(),
    };
    let (mut g, mut x) = (golden.lines(), xml.lines());
    for line in 1.. {
        match (g.next(), x.next()) {
            (Some(a), Some(b)) if strip(a) == strip(b) => continue,
            (a, b) => panic!(
                "{identifier}: modelDescription.xml differs from {} at line {line}:\n golden:    {}\n generated: {}",
                path.display(),
                a.unwrap_or("<end>"),
                b.unwrap_or("<end>")
            ),
        }
    }
}
