//! Helpers for the integration tests: paths of the packaged FMUs and example systems.

use std::path::PathBuf;

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

/// `target/fmu` (or `$CARGO_TARGET_DIR/fmu`), checked to hold the packaged FMUs.
pub fn fmu_dir() -> PathBuf {
    let target = std::env::var("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root().join("target"));
    let dir = target.join("fmu");
    assert!(
        dir.join("ElevationDrive.fmu").exists() && dir.join("Controller.fmu").exists(),
        "packaged FMUs not found in {}: run `cargo xtask package` first",
        dir.display()
    );
    dir
}

pub fn example(name: &str) -> PathBuf {
    root().join("examples").join(name)
}
