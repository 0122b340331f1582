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

fn main() {
    let commit = git(&["rev-parse", "--short", "HEAD"]).unwrap_or_else(|| "unknown".into());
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
