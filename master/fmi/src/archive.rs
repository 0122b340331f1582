//! Unpacking `.fmu` and `.ssp` archives without trusting them: every entry must stay inside the
//! target folder (no absolute path, no `..`, no symbolic link), the sizes the archive declares
//! must fit a bound before anything is written, and no entry may write more than it declared.
//! A 3 GiB run of zeros compresses to 3 MB, so the compressed size says nothing about the disk an
//! archive can fill.

use std::io::{Read, Write};
use std::path::Path;

/// Default bound on the bytes an archive may unpack to: 1 GiB (the project's largest FMU unpacks
/// to a few MB, an `.ssp` of all seven to under 50 MB).
pub const DEFAULT_MAX_UNPACKED_BYTES: u64 = 1 << 30;
/// Environment variable overriding [`DEFAULT_MAX_UNPACKED_BYTES`], in bytes.
pub const MAX_UNPACKED_ENV: &str = "AEROSTAT_MAX_UNPACKED_BYTES";
/// At most this many entries (a million empty files fill no disk but exhaust inodes).
pub const MAX_ENTRIES: usize = 100_000;

/// The bound in force: `$AEROSTAT_MAX_UNPACKED_BYTES` if set (a positive integer), else the default.
pub fn max_unpacked_bytes() -> Result<u64, String> {
    parse_max(std::env::var(MAX_UNPACKED_ENV).ok().as_deref())
}

fn parse_max(value: Option<&str>) -> Result<u64, String> {
    match value {
        None => Ok(DEFAULT_MAX_UNPACKED_BYTES),
        Some(v) => match v.trim().parse::<u64>() {
            Ok(n) if n > 0 => Ok(n),
            _ => Err(format!("{MAX_UNPACKED_ENV}={v}: expected a positive number of bytes")),
        },
    }
}

/// Unpacks the zip archive `archive` into `dir` (which exists) under the bound `max_bytes`.
/// Errors name the entry and the sizes; `dir` may hold part of the archive after an error.
pub fn unpack(archive: &Path, dir: &Path, max_bytes: u64) -> Result<(), String> {
    let file = std::fs::File::open(archive).map_err(|e| format!("cannot open: {e}"))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("not a zip archive: {e}"))?;
    if zip.len() > MAX_ENTRIES {
        return Err(format!("{} entries, more than the {MAX_ENTRIES} an archive may hold", zip.len()));
    }
    // Check every entry's name and the declared total before writing a byte.
    let mut total: u64 = 0;
    for i in 0..zip.len() {
        let entry = zip.by_index_raw(i).map_err(|e| format!("entry {i}: {e}"))?;
        let name = entry.name().to_string();
        if entry.enclosed_name().is_none() {
            return Err(format!("entry `{name}` would be written outside the folder (absolute path or `..`)"));
        }
        if entry.is_symlink() {
            return Err(format!("entry `{name}` is a symbolic link (not allowed in an archive)"));
        }
        total = total.saturating_add(entry.size());
        if total > max_bytes {
            return Err(format!(
                "unpacks to more than {max_bytes} bytes (declared {} bytes up to entry `{name}`); \
                 the bound is set by {MAX_UNPACKED_ENV}",
                total
            ));
        }
    }
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).map_err(|e| format!("entry {i}: {e}"))?;
        let name = entry.name().to_string();
        let Some(rel) = entry.enclosed_name() else {
            return Err(format!("entry `{name}` would be written outside the folder"));
        };
        let out = dir.join(rel);
        if entry.is_dir() {
            std::fs::create_dir_all(&out).map_err(|e| format!("creating {}: {e}", out.display()))?;
            continue;
        }
        if let Some(parent) = out.parent() {
            std::fs::create_dir_all(parent).map_err(|e| format!("creating {}: {e}", parent.display()))?;
        }
        let declared = entry.size();
        let mut f = std::fs::File::create(&out).map_err(|e| format!("creating {}: {e}", out.display()))?;
        // One byte more than declared is read to detect an entry that lies about its size.
        let mut limited = (&mut entry).take(declared.saturating_add(1));
        let mut buf = vec![0u8; 64 * 1024];
        let mut written: u64 = 0;
        loop {
            let n = match limited.read(&mut buf) {
                Ok(0) => break,
                Ok(n) => n,
                // The zip crate checks the CRC at the end; a failed check is an error here.
                Err(e) => return Err(format!("entry `{name}`: {e}")),
            };
            written += n as u64;
            if written > declared {
                return Err(format!("entry `{name}` holds more than the {declared} bytes it declares"));
            }
            f.write_all(&buf[..n]).map_err(|e| format!("writing {}: {e}", out.display()))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use zip::write::SimpleFileOptions;

    fn archive(entries: &[(&str, &[u8])]) -> tempfile::NamedTempFile {
        let f = tempfile::NamedTempFile::new().unwrap();
        let mut w = zip::ZipWriter::new(f.reopen().unwrap());
        for (name, data) in entries {
            w.start_file(*name, SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated))
                .unwrap();
            w.write_all(data).unwrap();
        }
        w.finish().unwrap();
        f
    }

    #[test]
    fn a_good_archive_unpacks_to_its_files() {
        let a = archive(&[("modelDescription.xml", b"<x/>"), ("binaries/linux64/M.so", b"\x7fELF")]);
        let d = tempfile::tempdir().unwrap();
        unpack(a.path(), d.path(), 1000).unwrap();
        assert_eq!(std::fs::read(d.path().join("binaries/linux64/M.so")).unwrap(), b"\x7fELF");
        assert_eq!(std::fs::read(d.path().join("modelDescription.xml")).unwrap(), b"<x/>");
    }

    #[test]
    fn an_archive_declaring_more_than_the_bound_is_refused_before_anything_is_written() {
        let zeros = vec![0u8; 3 << 20];
        let a = archive(&[("first.bin", b"abc"), ("zeros.bin", &zeros)]);
        // 3 MiB of zeros compress to a few kB.
        assert!(std::fs::metadata(a.path()).unwrap().len() < 64 << 10);
        let d = tempfile::tempdir().unwrap();
        let e = unpack(a.path(), d.path(), 1 << 20).unwrap_err();
        assert!(e.contains("more than 1048576 bytes") && e.contains("zeros.bin"), "{e}");
        assert!(e.contains(MAX_UNPACKED_ENV), "{e}");
        assert_eq!(std::fs::read_dir(d.path()).unwrap().count(), 0, "something was written");
        // The same archive under a bound it fits.
        unpack(a.path(), d.path(), 4 << 20).unwrap();
        assert_eq!(std::fs::metadata(d.path().join("zeros.bin")).unwrap().len(), 3 << 20);
    }

    #[test]
    fn an_entry_larger_than_it_declares_is_stopped_at_its_declared_size() {
        let a = archive(&[("big.bin", &[7u8; 10_000])]);
        // Rewrite the declared uncompressed size (local header offset 22, central directory +24)
        // from 10 000 to 100, as a crafted archive would.
        let mut bytes = std::fs::read(a.path()).unwrap();
        let put = |b: &mut Vec<u8>, at: usize| b[at..at + 4].copy_from_slice(&100u32.to_le_bytes());
        put(&mut bytes, 22);
        let cd = bytes.windows(4).position(|w| w == [0x50, 0x4b, 0x01, 0x02]).unwrap();
        put(&mut bytes, cd + 24);
        std::fs::write(a.path(), &bytes).unwrap();
        let d = tempfile::tempdir().unwrap();
        let e = unpack(a.path(), d.path(), 1 << 20).unwrap_err();
        assert!(e.contains("big.bin"), "{e}");
        let written = std::fs::metadata(d.path().join("big.bin")).map(|m| m.len()).unwrap_or(0);
        assert!(written <= 100, "{written} bytes written past the declared 100");
    }

    #[test]
    fn paths_escaping_the_folder_and_absolute_paths_are_refused() {
        for name in ["../evil.txt", "/tmp/evil.txt", "a/../../evil.txt"] {
            let a = archive(&[(name, b"x")]);
            let d = tempfile::tempdir().unwrap();
            let e = unpack(a.path(), d.path(), 1000).unwrap_err();
            assert!(e.contains(name) && e.contains("outside the folder"), "{name}: {e}");
        }
    }

    #[test]
    fn symbolic_links_are_refused() {
        let f = tempfile::NamedTempFile::new().unwrap();
        let mut w = zip::ZipWriter::new(f.reopen().unwrap());
        w.add_symlink("link", "/etc/passwd", SimpleFileOptions::default()).unwrap();
        w.finish().unwrap();
        let d = tempfile::tempdir().unwrap();
        let e = unpack(f.path(), d.path(), 1000).unwrap_err();
        assert!(e.contains("`link`") && e.contains("symbolic link"), "{e}");
        assert!(!d.path().join("link").exists());
    }

    #[test]
    fn the_bound_is_read_from_the_environment_value() {
        assert_eq!(parse_max(Some("12345")), Ok(12345));
        assert!(parse_max(Some("lots")).unwrap_err().contains("lots"));
        assert!(parse_max(Some("0")).is_err());
        assert_eq!(parse_max(None), Ok(DEFAULT_MAX_UNPACKED_BYTES));
    }
}
