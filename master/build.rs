//! Stamps the binary with the commit it was built from (`aerostat --version`): the short hash
//! from `git rev-parse --short HEAD`, or "unknown" where there is no git or no repository (a
//! source tarball) — never a build failure.

use std::path::Path;
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let dir = std::env::var("CARGO_MANIFEST_DIR").ok()?;
    let out = Command::new("git").args(args).current_dir(dir).output().ok()?;
    if !out.status.success() {
        return None;
    }
    let s = String::from_utf8(out.stdout).ok()?.trim().to_string();
    (!s.is_empty()).then_some(s)
}

/// Whether the repository git finds is this project's (a tarball unpacked inside some other
/// repository must not take that repository's commit).
fn in_own_repository() -> bool {
    let (Some(top), Ok(dir)) = (git(&["rev-parse", "--show-toplevel"]), std::env::var("CARGO_MANIFEST_DIR")) else {
        return false;
    };
    let workspace = Path::new(&dir).parent().map(Path::to_path_buf);
    match (std::fs::canonicalize(top), workspace.and_then(|w| std::fs::canonicalize(w).ok())) {
        (Ok(a), Some(b)) => a == b,
        _ => false,
    }
}

fn main() {
    let commit = if in_own_repository() { git(&["rev-parse", "--short", "HEAD"]) } else { None }
        .unwrap_or_else(|| "unknown".into());
    println!("cargo:rustc-env=AEROSTAT_COMMIT={commit}");
    println!("cargo:rerun-if-changed=build.rs");
    // Rebuild the stamp when HEAD moves: HEAD itself (a checkout), the branch it names (a
    // commit) and packed-refs. Only existing files: cargo reruns every build for a missing one.
    let mut watched = vec![git(&["rev-parse", "--git-path", "HEAD"]), git(&["rev-parse", "--git-path", "packed-refs"])];
    if let Some(branch) = git(&["symbolic-ref", "-q", "HEAD"]) {
        watched.push(git(&["rev-parse", "--git-path", &branch]));
    }
    let dir = std::env::var("CARGO_MANIFEST_DIR").unwrap_or_default();
    for p in watched.into_iter().flatten() {
        let p = Path::new(&dir).join(p);
        if p.exists() {
            println!("cargo:rerun-if-changed={}", p.display());
        }
    }
}
