//! Build tasks: `cargo xtask package` builds every FMU in release mode for linux64 and for each
//! other platform whose toolchain is present (win64: the mingw-w64 cross compiler; darwin64: a
//! universal x86_64 + arm64 library through cargo-zigbuild), saying which it skipped, writes
//! `target/fmu/<ModelIdentifier>.fmu` and its FMI 3.0 twin `target/fmu3/<ModelIdentifier>-fmi3.fmu`
//! (also for aarch64-linux when the Rust target and Debian's cross linker are present), and assembles every `examples/<name>.ssd` into
//! `target/ssp/<name>.ssp` with the FMUs it names. `cargo xtask reference` also runs each FMU's
//! default experiment alone in the master, at its start values, and writes the reference output
//! `fmus/<dir>/<ModelIdentifier>_ref.csv` (as the Modelica Reference-FMUs ship theirs).

use anyhow::{bail, Context, Result};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use zip::write::SimpleFileOptions;
use AerostatSystem as system_fmu;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask lives in the workspace").to_path_buf()
}

/// An FMU crate: a workspace package with a `cdylib` target (unless its manifest has
/// `[package.metadata.aerostat] fmu = false`). Its model identifier is read from
/// the built binary (the `modelIdentifier` of the description it declares), not assumed from the
/// library name.
struct FmuCrate {
    dir: PathBuf,
    package: String,
    /// Name of the cdylib target: the binary is `lib<lib_name>.so`.
    lib_name: String,
}

/// The workspace packages that build a `cdylib`, from `cargo metadata`, sorted by directory.
fn fmu_crates(root: &Path) -> Result<Vec<FmuCrate>> {
    let out = Command::new(cargo())
        .current_dir(root)
        .args(["metadata", "--format-version", "1", "--no-deps"])
        .output()
        .context("running cargo metadata")?;
    if !out.status.success() {
        bail!("cargo metadata failed: {}", String::from_utf8_lossy(&out.stderr));
    }
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).context("parsing cargo metadata")?;
    let mut crates = Vec::new();
    for pkg in meta["packages"].as_array().context("cargo metadata: no packages")? {
        let cdylib = pkg["targets"]
            .as_array()
            .into_iter()
            .flatten()
            .find(|t| t["crate_types"].as_array().is_some_and(|k| k.iter().any(|k| k == "cdylib")));
        let Some(target) = cdylib else { continue };
        // A cdylib that is no FMU (the Python extension module) says so in its manifest.
        if pkg["metadata"]["aerostat"]["fmu"] == serde_json::Value::Bool(false) {
            continue;
        }
        let manifest = pkg["manifest_path"].as_str().context("cargo metadata: package without manifest_path")?;
        crates.push(FmuCrate {
            dir: Path::new(manifest).parent().context("manifest path has a parent")?.to_path_buf(),
            package: pkg["name"].as_str().context("cargo metadata: package without name")?.to_string(),
            lib_name: target["name"].as_str().context("cargo metadata: target without name")?.replace('-', "_"),
        });
    }
    crates.sort_by(|a, b| a.dir.cmp(&b.dir));
    Ok(crates)
}

/// The `modelIdentifier` of the `<CoSimulation>` element of a description.
fn model_identifier(xml: &str) -> Result<String> {
    let mut reader = quick_xml::Reader::from_str(xml);
    loop {
        match reader.read_event() {
            Ok(quick_xml::events::Event::Start(e)) | Ok(quick_xml::events::Event::Empty(e))
                if e.name().as_ref() == b"CoSimulation" =>
            {
                for a in e.attributes().flatten() {
                    if a.key.as_ref() == b"modelIdentifier" {
                        return Ok(a.unescape_value()?.into_owned());
                    }
                }
                bail!("<CoSimulation> has no modelIdentifier");
            }
            Ok(quick_xml::events::Event::Eof) => bail!("no <CoSimulation> element"),
            Err(e) => bail!("reading the description: {e}"),
            _ => {}
        }
    }
}

fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".into())
}

/// Reads the description the binary itself declares (symbol `aerostat_model_description`,
/// through the FMI importer's unchecked layer).
fn description_from_binary(so: &Path) -> Result<String> {
    // SAFETY: loading our own freshly built FMU library runs only its initialisers.
    let lib = unsafe { fmi_import::raw::Library::open(so) }.map_err(anyhow::Error::msg)?;
    lib.embedded_model_description()
        .map_err(anyhow::Error::msg)?
        .with_context(|| format!("{}: no symbol aerostat_model_description", so.display()))
}

fn documentation_html(identifier: &str, readme: &str) -> String {
    let escaped = readme.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{identifier}</title></head>\n<body><pre>\n{escaped}\n</pre></body></html>\n"
    )
}

/// A platform the FMUs are built for besides this machine's linux64: its FMI 2.0 folder under
/// `binaries/`, how cargo builds for it, and where the library lands.
struct CrossPlatform {
    /// FMI 2.0 platform folder (`win64`, `darwin64`).
    fmi_dir: &'static str,
    /// Cargo target triple; for darwin64 (`universal2-apple-darwin`, as cargo-zigbuild names its
    /// x86_64 + arm64 build) the folder the universal library is written to.
    triple: &'static str,
    /// The rustup targets it needs.
    rust_targets: &'static [&'static str],
    /// cargo-zigbuild (zig as the cross linker; one `rustc` per crate and architecture, see
    /// [`build_darwin`]) instead of `cargo build`.
    zig: bool,
    /// The library's file name for a cdylib named `lib`.
    file: fn(&str) -> String,
}

const CROSS: [CrossPlatform; 2] = [
    CrossPlatform {
        fmi_dir: "win64",
        triple: "x86_64-pc-windows-gnu",
        rust_targets: &["x86_64-pc-windows-gnu"],
        zig: false,
        file: |lib| format!("{lib}.dll"),
    },
    CrossPlatform {
        fmi_dir: "darwin64",
        triple: "universal2-apple-darwin",
        rust_targets: &["x86_64-apple-darwin", "aarch64-apple-darwin"],
        zig: true,
        file: |lib| format!("lib{lib}.dylib"),
    },
];

fn on_path(program: &str) -> bool {
    Command::new(program).arg("--version").output().is_ok_and(|o| o.status.success())
}

/// Why a cross platform cannot be built here, or `None` when its toolchain is present.
fn missing_toolchain(p: &CrossPlatform) -> Option<String> {
    let installed = Command::new("rustup").args(["target", "list", "--installed"]).output();
    let installed = installed.map(|o| String::from_utf8_lossy(&o.stdout).into_owned()).unwrap_or_default();
    let absent: Vec<&str> =
        p.rust_targets.iter().copied().filter(|t| !installed.lines().any(|l| l.trim() == *t)).collect();
    if !absent.is_empty() {
        return Some(format!(
            "rust target(s) {} not installed (rustup target add {})",
            absent.join(", "),
            absent.join(" ")
        ));
    }
    if p.zig {
        if !on_path("cargo-zigbuild") {
            return Some(
                "cargo-zigbuild not found (pip install ziglang cargo-zigbuild, and put its bin folder on PATH)".into(),
            );
        }
    } else if !on_path("x86_64-w64-mingw32-gcc") {
        return Some("x86_64-w64-mingw32-gcc not found (Debian: apt-get install gcc-mingw-w64-x86-64)".into());
    }
    None
}

/// The cross platforms to build: `$AEROSTAT_PLATFORMS` (comma-separated FMI folders, e.g.
/// `linux64,win64`) restricts them; by default every one whose toolchain is present.
fn cross_platforms() -> Vec<&'static CrossPlatform> {
    let wanted = std::env::var("AEROSTAT_PLATFORMS").ok();
    let mut out = Vec::new();
    for p in &CROSS {
        if let Some(w) = &wanted {
            if !w.split(',').any(|x| x.trim() == p.fmi_dir) {
                println!("platform {}: skipped (not in AEROSTAT_PLATFORMS={w})", p.fmi_dir);
                continue;
            }
        }
        match missing_toolchain(p) {
            Some(why) => println!("platform {}: SKIPPED, {why}", p.fmi_dir),
            None => out.push(p),
        }
    }
    out
}

fn build_cross(root: &Path, crates: &[FmuCrate], p: &CrossPlatform) -> Result<()> {
    if p.zig {
        return build_darwin(root, crates, p);
    }
    let mut cmd = Command::new(cargo());
    cmd.current_dir(root).args(["build", "--release", "--quiet", "--target", p.triple]);
    for c in crates {
        cmd.args(["-p", &c.package]);
    }
    let status = cmd.status().with_context(|| format!("running cargo for {}", p.triple))?;
    if !status.success() {
        bail!("cargo build --release --target {} of the FMU crates failed", p.triple);
    }
    Ok(())
}

/// `AEROSTAT_DARWIN_UNOPTIMISED=1` (the test command's CI variant): the darwin64 slices are built at
/// opt-level 0. Nothing runs them here — the test command checks their structure (architectures,
/// exported `fmi2*`/`fmi3*` functions, linked libraries), which the optimisation level does not
/// change — and the two unoptimised builds of the dependencies take a fraction of the time.
fn unoptimised_darwin() -> bool {
    std::env::var("AEROSTAT_DARWIN_UNOPTIMISED").is_ok_and(|v| v == "1")
}

/// darwin64: each FMU's cdylib linked for each architecture by `cargo-zigbuild rustc`, with its
/// own install name `@rpath/<Id>.dylib` (the linker would record the build path; a Mach-O library
/// cannot be renamed after linking without breaking the arm64 code signature), then joined into
/// one universal Mach-O at `target/<p.triple>/release/lib<Id>.dylib`.
fn build_darwin(root: &Path, crates: &[FmuCrate], p: &CrossPlatform) -> Result<()> {
    let target = std::env::var("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root.join("target"));
    let out_dir = target.join(p.triple).join("release");
    fs::create_dir_all(&out_dir)?;
    if unoptimised_darwin() {
        println!(
            "platform {}: built at opt-level 0 (AEROSTAT_DARWIN_UNOPTIMISED=1: for the structure check)",
            p.fmi_dir
        );
    }
    for c in crates {
        let mut slices = Vec::new();
        for arch in p.rust_targets {
            let install_name = format!("-Wl,-install_name,@rpath/{}.dylib", c.lib_name);
            let mut cmd = Command::new("cargo-zigbuild");
            if unoptimised_darwin() {
                cmd.env("CARGO_PROFILE_RELEASE_OPT_LEVEL", "0");
            }
            let status = cmd
                .current_dir(root)
                .args(["rustc", "--release", "--quiet", "--target", arch, "-p", &c.package, "--lib"])
                .args(["--crate-type", "cdylib", "--", "-C", &format!("link-arg={install_name}")])
                .status()
                .with_context(|| format!("running cargo-zigbuild rustc for {arch}"))?;
            if !status.success() {
                bail!("cargo-zigbuild rustc --release --target {arch} -p {} failed", c.package);
            }
            let lib = target.join(arch).join("release").join((p.file)(&c.lib_name));
            slices.push(fs::read(&lib).with_context(|| format!("{}: not built", lib.display()))?);
        }
        let fat = universal_macho(&slices).with_context(|| format!("{}: joining the darwin slices", c.package))?;
        fs::write(out_dir.join((p.file)(&c.lib_name)), fat)?;
    }
    Ok(())
}

/// A universal ("fat") Mach-O holding the thin 64-bit Mach-O files `slices`, each at a 16 KiB
/// aligned offset (the arm64 page size), as `lipo -create` writes it (mach-o/fat.h, big-endian).
fn universal_macho(slices: &[Vec<u8>]) -> Result<Vec<u8>> {
    const ALIGN_LOG2: u32 = 14;
    let align = 1usize << ALIGN_LOG2;
    let header_len = 8 + 20 * slices.len();
    let mut offsets = Vec::with_capacity(slices.len());
    let mut end = header_len;
    for s in slices {
        if s.len() < 12 || s[..4] != 0xfeed_facf_u32.to_le_bytes() {
            bail!("a slice is not a little-endian 64-bit Mach-O file");
        }
        let offset = end.div_ceil(align) * align;
        offsets.push(offset);
        end = offset + s.len();
    }
    let mut out = vec![0u8; end];
    out[..4].copy_from_slice(&0xcafe_babe_u32.to_be_bytes());
    out[4..8].copy_from_slice(&(slices.len() as u32).to_be_bytes());
    for (i, (s, &offset)) in slices.iter().zip(&offsets).enumerate() {
        let cputype = u32::from_le_bytes(s[4..8].try_into()?);
        let cpusubtype = u32::from_le_bytes(s[8..12].try_into()?);
        let at = 8 + 20 * i;
        for (k, v) in
            [cputype, cpusubtype, u32::try_from(offset)?, u32::try_from(s.len())?, ALIGN_LOG2].iter().enumerate()
        {
            out[at + 4 * k..at + 4 * k + 4].copy_from_slice(&v.to_be_bytes());
        }
        out[offset..offset + s.len()].copy_from_slice(s);
    }
    Ok(out)
}

/// A built FMU crate with the identifier its binary declares.
struct FmuCrateBuilt<'a> {
    dir: &'a Path,
    identifier: String,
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
    let mut platforms = vec!["linux64"];
    let mut cross = Vec::new();
    for p in cross_platforms() {
        build_cross(root, crates, p)?;
        platforms.push(p.fmi_dir);
        cross.push(p);
    }
    println!("platforms packaged: {}", platforms.join(", "));
    let out_dir = target.join("fmu");
    fs::create_dir_all(&out_dir)?;
    let mut written = Vec::new();
    for c in crates {
        let so = target.join("release").join(format!("lib{}.so", c.lib_name));
        let xml = description_from_binary(&so)?;
        let identifier = model_identifier(&xml).with_context(|| format!("{}", so.display()))?;
        if identifier != c.lib_name {
            // importers load binaries/<platform>/<modelIdentifier>.so
            bail!("{}: modelIdentifier {identifier} differs from the library name {}", c.package, c.lib_name);
        }
        let c = FmuCrateBuilt { dir: &c.dir, identifier };
        let readme = fs::read_to_string(c.dir.join("README.md")).unwrap_or_else(|_| format!("{}\n", c.identifier));
        let fmu_path = out_dir.join(format!("{}.fmu", c.identifier));
        let file = fs::File::create(&fmu_path)?;
        let mut zip = zip::ZipWriter::new(file);
        let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
        zip.start_file("modelDescription.xml", opts)?;
        zip.write_all(xml.as_bytes())?;
        zip.start_file(format!("binaries/linux64/{}.so", c.identifier), opts)?;
        zip.write_all(&fs::read(&so)?)?;
        for p in &cross {
            let lib = target.join(p.triple).join("release").join((p.file)(&c.identifier));
            let ext = lib.extension().and_then(|e| e.to_str()).unwrap_or_default().to_string();
            zip.start_file(format!("binaries/{}/{}.{ext}", p.fmi_dir, c.identifier), opts)?;
            zip.write_all(&fs::read(&lib).with_context(|| format!("{}: not built", lib.display()))?)?;
        }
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
    package_fmus3(root, &target, crates, &cross)?;
    Ok(written)
}

/// aarch64-linux, an FMI 3.0 platform only (FMI 2.0 names no folder for it): the Rust target
/// and Debian's cross linker.
const AARCH64_LINUX_TRIPLE: &str = "aarch64-unknown-linux-gnu";
const AARCH64_LINUX_LINKER: &str = "aarch64-linux-gnu-gcc";

/// Why aarch64-linux cannot be built here (or is not wanted), `None` when it can.
fn aarch64_linux_skipped() -> Option<String> {
    if let Ok(w) = std::env::var("AEROSTAT_PLATFORMS") {
        if !w.split(',').any(|x| x.trim() == "aarch64-linux") {
            return Some(format!("not in AEROSTAT_PLATFORMS={w}"));
        }
    }
    let installed = Command::new("rustup").args(["target", "list", "--installed"]).output();
    let installed = installed.map(|o| String::from_utf8_lossy(&o.stdout).into_owned()).unwrap_or_default();
    if !installed.lines().any(|l| l.trim() == AARCH64_LINUX_TRIPLE) {
        return Some(format!(
            "rust target {AARCH64_LINUX_TRIPLE} not installed (rustup target add {AARCH64_LINUX_TRIPLE})"
        ));
    }
    if !on_path(AARCH64_LINUX_LINKER) {
        return Some(format!("{AARCH64_LINUX_LINKER} not found (Debian: apt-get install gcc-aarch64-linux-gnu)"));
    }
    None
}

/// Builds the FMU crates for aarch64-linux with Debian's cross linker; `false` (and the reason
/// printed) when skipped.
fn build_aarch64_linux(root: &Path, crates: &[FmuCrate]) -> Result<bool> {
    if let Some(why) = aarch64_linux_skipped() {
        println!("platform aarch64-linux (FMI 3.0): SKIPPED, {why}");
        return Ok(false);
    }
    let mut cmd = Command::new(cargo());
    cmd.current_dir(root).args(["build", "--release", "--quiet", "--target", AARCH64_LINUX_TRIPLE]);
    cmd.env("CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER", AARCH64_LINUX_LINKER);
    for c in crates {
        cmd.args(["-p", &c.package]);
    }
    let status = cmd.status().context("running cargo for aarch64-linux")?;
    if !status.success() {
        bail!("cargo build --release --target {AARCH64_LINUX_TRIPLE} of the FMU crates failed");
    }
    Ok(true)
}

/// The FMI 3.0 twin of every FMU: the same shared library (it exports the `fmi3…` functions beside
/// the `fmi2…` ones) with the FMI 3.0 description the library declares, in `target/fmu3/<Id>-fmi3.fmu`
/// (folder and name say which standard). FMI 3.0 platform folders: `x86_64-linux`,
/// `x86_64-windows`, and the darwin architectures as separate thin libraries (`x86_64-darwin`,
/// `aarch64-darwin`: FMI 3.0 names a folder per architecture, where FMI 2.0's `darwin64` holds the
/// universal file), and `aarch64-linux` (FMI 3.0 only) when its toolchain is present.
fn package_fmus3(root: &Path, target: &Path, crates: &[FmuCrate], cross: &[&CrossPlatform]) -> Result<()> {
    let aarch64_linux = build_aarch64_linux(root, crates)?;
    let mut platforms = vec!["x86_64-linux"];
    for p in cross {
        platforms.extend(if p.zig { &["x86_64-darwin", "aarch64-darwin"][..] } else { &["x86_64-windows"][..] });
    }
    if aarch64_linux {
        platforms.push("aarch64-linux");
    }
    println!("FMI 3.0 platforms packaged: {}", platforms.join(", "));
    let out_dir = target.join("fmu3");
    fs::create_dir_all(&out_dir)?;
    for c in crates {
        let so = target.join("release").join(format!("lib{}.so", c.lib_name));
        let xml = description3_from_binary(&so)?;
        let id = &c.lib_name;
        let mut binaries = vec![(format!("binaries/x86_64-linux/{id}.so"), so.clone())];
        if aarch64_linux {
            binaries.push((
                format!("binaries/aarch64-linux/{id}.so"),
                target.join(AARCH64_LINUX_TRIPLE).join("release").join(format!("lib{id}.so")),
            ));
        }
        for p in cross {
            if p.zig {
                for (arch, dir) in
                    [("x86_64-apple-darwin", "x86_64-darwin"), ("aarch64-apple-darwin", "aarch64-darwin")]
                {
                    binaries.push((
                        format!("binaries/{dir}/{id}.dylib"),
                        target.join(arch).join("release").join((p.file)(id)),
                    ));
                }
            } else {
                binaries.push((
                    format!("binaries/x86_64-windows/{id}.dll"),
                    target.join(p.triple).join("release").join((p.file)(id)),
                ));
            }
        }
        let fmu_path = out_dir.join(format!("{id}-fmi3.fmu"));
        let mut zip = zip::ZipWriter::new(fs::File::create(&fmu_path)?);
        let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
        zip.start_file("modelDescription.xml", opts)?;
        zip.write_all(xml.as_bytes())?;
        for (name, lib) in binaries {
            zip.start_file(name, opts)?;
            zip.write_all(&fs::read(&lib).with_context(|| format!("{}: not built", lib.display()))?)?;
        }
        let readme = fs::read_to_string(c.dir.join("README.md")).unwrap_or_else(|_| format!("{id}\n"));
        zip.start_file("documentation/index.html", opts)?;
        zip.write_all(documentation_html(id, &readme).as_bytes())?;
        zip.finish()?;
        println!("wrote {}", fmu_path.display());
    }
    Ok(())
}

/// The FMI 3.0 description the binary declares (symbol `aerostat_model_description_fmi3`).
fn description3_from_binary(so: &Path) -> Result<String> {
    // SAFETY: loading our own freshly built FMU library runs only its initialisers.
    let lib = unsafe { fmi_import::raw::Library::open(so) }.map_err(anyhow::Error::msg)?;
    lib.embedded_model_description_fmi3()
        .map_err(anyhow::Error::msg)?
        .with_context(|| format!("{}: no symbol aerostat_model_description_fmi3", so.display()))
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

/// Every `examples/<name>.ssd` as `target/ssp/<name>.ssp`, and the systems with FMI 3.0
/// components, `examples/fmi3/<name>.ssd`, as `target/ssp/fmi3/<name>.ssp` (a folder of their
/// own: the tools that run every packaged system, fmpy's SSP loop among them, are FMI 2.0 only).
fn package_ssps(root: &Path) -> Result<()> {
    package_ssps_in(root, "examples", "ssp")?;
    package_ssps_in(root, "examples/fmi3", "ssp/fmi3")
}

fn package_ssps_in(root: &Path, examples: &str, out: &str) -> Result<()> {
    let target = std::env::var("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root.join("target"));
    let fmu_dir = target.join("fmu");
    let fmu3_dir = target.join("fmu3");
    let out_dir = target.join(out);
    fs::create_dir_all(&out_dir)?;
    let examples = root.join(examples);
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
                // FMI 3.0 twins (`<Id>-fmi3.fmu`) live in target/fmu3
                let dir = if file_name.ends_with("-fmi3.fmu") { &fmu3_dir } else { &fmu_dir };
                fs::read(dir.join(&file_name)).with_context(|| format!("{}: FMU {src} not built", ssd.display()))?
            } else {
                fs::read(examples.join(&file_name))
                    .with_context(|| format!("{}: {src} not found beside it", ssd.display()))?
            };
            zip.start_file(src.as_str(), opts)?;
            zip.write_all(&bytes)?;
        }
        zip.finish()?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// Rows kept in a reference CSV, about: the default experiment is recorded every
/// `REFERENCE_ROWS`-th of its length (a multiple of its step).
const REFERENCE_ROWS: f64 = 120.0;

/// `startTime`, `stopTime`, `stepSize` of a model description's DefaultExperiment.
fn default_experiment(xml: &str) -> Result<(f64, f64, f64)> {
    let mut reader = quick_xml::Reader::from_str(xml);
    loop {
        match reader.read_event() {
            Ok(quick_xml::events::Event::Start(e)) | Ok(quick_xml::events::Event::Empty(e))
                if e.name().as_ref() == b"DefaultExperiment" =>
            {
                let get = |k: &[u8]| -> Option<f64> {
                    e.attributes()
                        .flatten()
                        .find(|a| a.key.as_ref() == k)
                        .and_then(|a| a.unescape_value().ok()?.parse().ok())
                };
                let (Some(start), Some(stop), Some(step)) = (get(b"startTime"), get(b"stopTime"), get(b"stepSize"))
                else {
                    bail!("DefaultExperiment needs startTime, stopTime and stepSize");
                };
                return Ok((start, stop, step));
            }
            Ok(quick_xml::events::Event::Eof) => bail!("no DefaultExperiment"),
            Err(e) => bail!("model description: {e}"),
            _ => {}
        }
    }
}

/// Runs every FMU's default experiment alone in the master (inputs and parameters at their start
/// values) and writes `fmus/<dir>/<Id>_ref.csv`: `time` and every output, full precision.
fn write_references(root: &Path, crates: &[FmuCrate]) -> Result<()> {
    let status = Command::new(cargo())
        .current_dir(root)
        .args(["build", "--release", "--quiet", "-p", "aerostat-master"])
        .status()
        .context("running cargo build")?;
    if !status.success() {
        bail!("cargo build --release -p aerostat-master failed");
    }
    let target = std::env::var("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root.join("target"));
    let work = target.join("reference");
    fs::create_dir_all(&work)?;
    for c in crates {
        let xml = description_from_binary(&target.join("release").join(format!("lib{}.so", c.lib_name)))?;
        let id = &model_identifier(&xml)?;
        let (start, stop, step) = default_experiment(&xml).with_context(|| id.to_string())?;
        let interval = step * ((stop - start) / step / REFERENCE_ROWS).round().max(1.0);
        let ssd = work.join(format!("{id}.ssd"));
        fs::write(
            &ssd,
            format!(
                "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssd:SystemStructureDescription \
                 xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" version=\"1.0\" name=\"{id}-reference\">\n  \
                 <ssd:System name=\"{id}Reference\">\n    <ssd:Elements>\n      \
                 <ssd:Component name=\"{id}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{id}.fmu\"/>\n    \
                 </ssd:Elements>\n  </ssd:System>\n</ssd:SystemStructureDescription>\n"
            ),
        )?;
        let csv = work.join(format!("{id}.csv"));
        let status = Command::new(target.join("release").join("aerostat"))
            .current_dir(root)
            .arg("run")
            .arg(&ssd)
            .arg("--fmu-dir")
            .arg(target.join("fmu"))
            .args(["--start", &start.to_string(), "--stop", &stop.to_string(), "--step", &step.to_string()])
            .args(["--output-interval", &interval.to_string()])
            .arg("--output")
            .arg(&csv)
            .status()
            .context("running aerostat")?;
        if !status.success() {
            bail!("{id}: aerostat run of the default experiment failed");
        }
        // columns `Id.variable` -> `variable`
        let text = fs::read_to_string(&csv)?;
        let (header, rows) = text.split_once('\n').context("empty CSV")?;
        let prefix = format!("{id}.");
        let header: Vec<&str> = header.split(',').map(|h| h.strip_prefix(prefix.as_str()).unwrap_or(h)).collect();
        let out = c.dir.join(format!("{id}_ref.csv"));
        fs::write(&out, format!("{}\n{rows}", header.join(",")))?;
        println!("wrote {} ({start}-{stop} s, step {step} s, every {interval} s)", out.display());
    }
    Ok(())
}

/// The run of the SSDs whose scripts fix it (`scripts/aerostat-*.sh`): base step, per-component
/// steps. Other SSDs need `--step`.
fn known_rates(stem: &str) -> Option<(f64, Vec<(String, f64)>)> {
    let c = |v: &[(&str, f64)]| v.iter().map(|(n, h)| (n.to_string(), *h)).collect();
    match stem {
        "aerostat-midsummer" | "aerostat-limit" => {
            Some((0.05, c(&[("SolarArray", 1.0), ("Tether", 1.0), ("Thermal", 20.0)])))
        }
        "aerostat-gust" => Some((0.05, c(&[("Tether", 0.1), ("SolarArray", 1.0), ("Thermal", 20.0)]))),
        _ => None,
    }
}

/// `cargo xtask package-system <ssd> [--step S] [--component-step C=S]... [--algorithm A]
/// [--fmu-dir DIR]`: the whole system as one FMI 2.0 FMU, `target/fmu-system/<ssd stem>.fmu`
/// (master/system-fmu/README.md). The system's FMUs come from `--fmu-dir` (default
/// `target/fmu`, written by `cargo xtask package`).
fn package_system(root: &Path, args: &[String]) -> Result<PathBuf> {
    let usage = "usage: cargo xtask package-system <file.ssd> [--step S] [--component-step Component=S]... [--algorithm gauss-seidel|jacobi] [--fmu-dir DIR]";
    let target = std::env::var("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root.join("target"));
    let mut ssd: Option<PathBuf> = None;
    let mut step = None;
    let mut component_steps = Vec::new();
    let mut algorithm = cosim_core::system::Algorithm::GaussSeidel;
    let mut fmu_dir = target.join("fmu");
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = |flag: &str| it.next().cloned().with_context(|| format!("{flag} needs a value\n{usage}"));
        match a.as_str() {
            "--step" => step = Some(value("--step")?.parse::<f64>().context("--step: not a number")?),
            "--component-step" => {
                let v = value("--component-step")?;
                let (c, h) =
                    v.split_once('=').with_context(|| format!("--component-step {v}: expected Component=S"))?;
                component_steps
                    .push((c.to_string(), h.parse::<f64>().with_context(|| format!("--component-step {v}"))?));
            }
            "--algorithm" => algorithm = value("--algorithm")?.parse().map_err(|e: String| anyhow::anyhow!(e))?,
            "--fmu-dir" => fmu_dir = PathBuf::from(value("--fmu-dir")?),
            f if f.starts_with("--") => bail!("unknown option {f}\n{usage}"),
            f => ssd = Some(PathBuf::from(f)),
        }
    }
    let ssd = ssd.context(usage)?;
    let stem = ssd.file_stem().and_then(|s| s.to_str()).context("the SSD has no file name")?.to_string();
    let (step, component_steps) = match (step, known_rates(&stem)) {
        (Some(h), _) => (h, component_steps),
        (None, Some((h, known))) if component_steps.is_empty() => (h, known),
        (None, _) => bail!("{}: give the base step (--step S)\n{usage}", ssd.display()),
    };
    let run = system_fmu::RunConfig { step, component_steps, algorithm };
    // the library of the system FMU
    let status = Command::new(cargo())
        .current_dir(root)
        .args(["build", "--release", "--quiet", "-p", "system-fmu"])
        .status()
        .context("running cargo build")?;
    if !status.success() {
        bail!("cargo build --release -p system-fmu failed");
    }
    let so = target.join("release").join(format!("lib{}.so", system_fmu::MODEL_IDENTIFIER));
    // resources/: the SSD, its parameter files, its FMUs, the run
    let stage = target.join("fmu-system").join(format!("{stem}.staging"));
    if stage.exists() {
        fs::remove_dir_all(&stage)?;
    }
    let resources = stage.join("resources");
    fs::create_dir_all(resources.join(system_fmu::FMU_DIR))?;
    let xml = fs::read_to_string(&ssd).with_context(|| ssd.display().to_string())?;
    fs::write(resources.join(system_fmu::SSD_FILE), &xml)?;
    fs::write(resources.join(system_fmu::RUN_FILE), run.to_text())?;
    let (source, description) =
        cosim_ssp::ssd::SystemSource::open(&ssd, &fmu_dir).map_err(|e| anyhow::anyhow!("{e}"))?;
    for c in &description.components {
        let file = source.resolve(&c.source);
        let name = file.file_name().context("an FMU source without file name")?;
        fs::copy(&file, resources.join(system_fmu::FMU_DIR).join(name)).with_context(|| {
            format!("component {} ({}): {} (run `cargo xtask package` first)", c.name, c.source, file.display())
        })?;
    }
    let base = ssd.parent().unwrap_or(Path::new("."));
    for src in xml.split("source=\"").skip(1).filter_map(|s| s.split('"').next()).filter(|s| s.ends_with(".ssv")) {
        let to = resources.join(src);
        fs::create_dir_all(to.parent().unwrap_or(&resources))?;
        fs::copy(base.join(src), &to).with_context(|| format!("parameter file {src}"))?;
    }
    let (xml2, xml3) = system_fmu::model_descriptions(&resources)?;
    let readme_path = root.join("master/system-fmu/README.md");
    let readme = fs::read_to_string(&readme_path).unwrap_or_else(|_| format!("{stem}\n"));
    let library = fs::read(&so).with_context(|| so.display().to_string())?;
    let mut files = Vec::new();
    let mut stack = vec![resources.clone()];
    while let Some(d) = stack.pop() {
        for e in fs::read_dir(&d)? {
            let p = e?.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                files.push(p);
            }
        }
    }
    files.sort();
    // the FMI 2.0 FMU and its FMI 3.0 twin: the same library and resources, each standard's
    // description and platform folder
    let out = target.join("fmu-system").join(format!("{stem}.fmu"));
    let out3 = target.join("fmu-system").join(format!("{stem}-fmi3.fmu"));
    for (path, xml, platform) in [(&out, &xml2, "linux64"), (&out3, &xml3, "x86_64-linux")] {
        let mut zip = zip::ZipWriter::new(fs::File::create(path)?);
        let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
        zip.start_file("modelDescription.xml", opts)?;
        zip.write_all(xml.as_bytes())?;
        zip.start_file(format!("binaries/{platform}/{}.so", system_fmu::MODEL_IDENTIFIER), opts)?;
        zip.write_all(&library)?;
        for p in &files {
            let rel = p.strip_prefix(&stage).expect("under the stage").to_string_lossy().replace('\\', "/");
            zip.start_file(rel, opts)?;
            zip.write_all(&fs::read(p)?)?;
        }
        zip.start_file("documentation/index.html", opts)?;
        zip.write_all(documentation_html(system_fmu::MODEL_IDENTIFIER, &readme).as_bytes())?;
        zip.start_file("documentation/README.md", opts)?;
        zip.write_all(readme.as_bytes())?;
        zip.finish()?;
        println!("wrote {}", path.display());
    }
    fs::remove_dir_all(&stage)?;
    Ok(out)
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
        Some("reference") => {
            let crates = fmu_crates(&root)?;
            package_fmus(&root, &crates)?;
            write_references(&root, &crates)
        }
        Some("package-system") => package_system(&root, &args[1..]).map(|_| ()),
        Some("list") => {
            // the identifier is known once the release binary exists
            let target = std::env::var("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root.join("target"));
            for c in fmu_crates(&root)? {
                let so = target.join("release").join(format!("lib{}.so", c.lib_name));
                let identifier = description_from_binary(&so)
                    .and_then(|xml| model_identifier(&xml))
                    .unwrap_or_else(|_| "(not built)".into());
                println!("{identifier}\t{}\t{}", c.package, c.dir.display());
            }
            Ok(())
        }
        _ => {
            eprintln!("usage: cargo xtask package   build all FMUs (target/fmu) and SSPs (target/ssp)\n       cargo xtask reference write fmus/*/<Id>_ref.csv from each FMU's default experiment run alone in the master\n       cargo xtask list      list the FMU crates\n       cargo xtask package-system <file.ssd> [--step S] [--component-step C=S]... [--algorithm A] [--fmu-dir DIR]\n                             the whole system as one FMI 2.0 FMU (target/fmu-system/<name>.fmu)");
            std::process::exit(2)
        }
    }
}
