//! Build tasks: `cargo xtask package` builds every FMU in release mode, writes
//! `target/fmu/<ModelIdentifier>.fmu`, and assembles every `examples/<name>.ssd` into
//! `target/ssp/<name>.ssp` with the FMUs it names.

use anyhow::{bail, Context, Result};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use zip::write::SimpleFileOptions;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask lives in the workspace").to_path_buf()
}

/// An FMU crate: its package name and library (= model identifier).
struct FmuCrate {
    dir: PathBuf,
    package: String,
    identifier: String,
}

/// Finds `fmus/*/Cargo.toml` that build a `cdylib`, reading `name` of `[package]` and `[lib]`.
fn fmu_crates(root: &Path) -> Result<Vec<FmuCrate>> {
    let mut out = Vec::new();
    let mut dirs: Vec<_> = fs::read_dir(root.join("fmus"))?.filter_map(|e| e.ok()).map(|e| e.path()).collect();
    dirs.sort();
    for dir in dirs {
        let manifest = dir.join("Cargo.toml");
        let Ok(text) = fs::read_to_string(&manifest) else { continue };
        if !text.contains("cdylib") {
            continue;
        }
        let mut section = String::new();
        let (mut package, mut lib) = (None, None);
        for line in text.lines() {
            let l = line.trim();
            if l.starts_with('[') {
                section = l.to_string();
            } else if let Some(v) = l.strip_prefix("name") {
                let v = v.trim_start().trim_start_matches('=').trim().trim_matches('"').to_string();
                match section.as_str() {
                    "[package]" => package = Some(v),
                    "[lib]" => lib = Some(v),
                    _ => {}
                }
            }
        }
        match (package, lib) {
            (Some(package), Some(identifier)) => out.push(FmuCrate { dir, package, identifier }),
            _ => bail!("{}: an FMU crate needs [package] name and [lib] name", manifest.display()),
        }
    }
    Ok(out)
}

fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".into())
}

/// Reads the description the binary itself declares (symbol `aerostat_model_description`).
fn description_from_binary(so: &Path) -> Result<String> {
    // SAFETY: loading our own freshly built FMU library; the symbol returns a static C string.
    unsafe {
        let lib = libloading::Library::new(so).with_context(|| format!("loading {}", so.display()))?;
        let f: libloading::Symbol<unsafe extern "C" fn() -> *const std::os::raw::c_char> =
            lib.get(b"aerostat_model_description\0").context("symbol aerostat_model_description")?;
        let p = f();
        if p.is_null() {
            bail!("{}: model description is NULL (invalid declaration?)", so.display());
        }
        Ok(std::ffi::CStr::from_ptr(p).to_string_lossy().into_owned())
    }
}

fn documentation_html(identifier: &str, readme: &str) -> String {
    let escaped = readme.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{identifier}</title></head>\n<body><pre>\n{escaped}\n</pre></body></html>\n"
    )
}

fn package_fmus(root: &Path, crates: &[FmuCrate]) -> Result<Vec<PathBuf>> {
    let mut cmd = Command::new(cargo());
    cmd.current_dir(root).args(["build", "--release", "--quiet"]);
    for c in crates {
        cmd.args(["-p", &c.package]);
    }
    let status = cmd.status().context("running cargo build")?;
    if !status.success() {
        bail!("cargo build --release of the FMU crates failed");
    }
    let target = std::env::var("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root.join("target"));
    let out_dir = target.join("fmu");
    fs::create_dir_all(&out_dir)?;
    let mut written = Vec::new();
    for c in crates {
        let so = target.join("release").join(format!("lib{}.so", c.identifier));
        let xml = description_from_binary(&so)?;
        let readme = fs::read_to_string(c.dir.join("README.md")).unwrap_or_else(|_| format!("{}\n", c.identifier));
        let fmu_path = out_dir.join(format!("{}.fmu", c.identifier));
        let file = fs::File::create(&fmu_path)?;
        let mut zip = zip::ZipWriter::new(file);
        let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
        zip.start_file("modelDescription.xml", opts)?;
        zip.write_all(xml.as_bytes())?;
        zip.start_file(format!("binaries/linux64/{}.so", c.identifier), opts)?;
        zip.write_all(&fs::read(&so)?)?;
        zip.start_file("documentation/index.html", opts)?;
        zip.write_all(documentation_html(&c.identifier, &readme).as_bytes())?;
        zip.start_file("documentation/README.md", opts)?;
        zip.write_all(readme.as_bytes())?;
        let reference = c.dir.join("reference.csv");
        if reference.exists() {
            zip.start_file("documentation/reference.csv", opts)?;
            zip.write_all(&fs::read(&reference)?)?;
        }
        zip.finish()?;
        println!("wrote {}", fmu_path.display());
        written.push(fmu_path);
    }
    Ok(written)
}

/// `source="resources/X.fmu"` attributes and `.ssv` sources of an SSD.
fn ssd_sources(ssd: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut reader = quick_xml::Reader::from_str(ssd);
    loop {
        match reader.read_event() {
            Ok(quick_xml::events::Event::Start(e)) | Ok(quick_xml::events::Event::Empty(e)) => {
                for a in e.attributes().flatten() {
                    if a.key.as_ref() == b"source" {
                        if let Ok(v) = a.unescape_value() {
                            out.push(v.into_owned());
                        }
                    }
                }
            }
            Ok(quick_xml::events::Event::Eof) | Err(_) => break,
            _ => {}
        }
    }
    out
}

fn package_ssps(root: &Path) -> Result<()> {
    let target = std::env::var("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root.join("target"));
    let fmu_dir = target.join("fmu");
    let out_dir = target.join("ssp");
    fs::create_dir_all(&out_dir)?;
    let examples = root.join("examples");
    let mut ssds: Vec<_> = fs::read_dir(&examples)?
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "ssd"))
        .collect();
    ssds.sort();
    for ssd in ssds {
        let text = fs::read_to_string(&ssd)?;
        let name = ssd.file_stem().unwrap().to_string_lossy().into_owned();
        let path = out_dir.join(format!("{name}.ssp"));
        let mut zip = zip::ZipWriter::new(fs::File::create(&path)?);
        let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
        zip.start_file("SystemStructure.ssd", opts)?;
        zip.write_all(text.as_bytes())?;
        let mut added = std::collections::BTreeSet::new();
        for src in ssd_sources(&text) {
            if !added.insert(src.clone()) {
                continue;
            }
            let file_name = Path::new(&src).file_name().unwrap().to_string_lossy().into_owned();
            let bytes = if src.ends_with(".fmu") {
                fs::read(fmu_dir.join(&file_name)).with_context(|| format!("{}: FMU {src} not built", ssd.display()))?
            } else {
                fs::read(examples.join(&file_name)).with_context(|| format!("{}: {src} not found beside it", ssd.display()))?
            };
            zip.start_file(src.as_str(), opts)?;
            zip.write_all(&bytes)?;
        }
        zip.finish()?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let root = workspace_root();
    match args.first().map(String::as_str) {
        Some("package") => {
            let crates = fmu_crates(&root)?;
            if crates.is_empty() {
                bail!("no FMU crates under fmus/");
            }
            package_fmus(&root, &crates)?;
            package_ssps(&root)?;
            Ok(())
        }
        Some("list") => {
            for c in fmu_crates(&root)? {
                println!("{}\t{}\t{}", c.identifier, c.package, c.dir.display());
            }
            Ok(())
        }
        _ => {
            eprintln!("usage: cargo xtask package   build all FMUs (target/fmu) and SSPs (target/ssp)\n       cargo xtask list      list the FMU crates");
            std::process::exit(2)
        }
    }
}
