//! Temporary folders (unpacked FMUs and SSPs) removed also when the process is interrupted
//! (SIGINT, SIGTERM, SIGHUP) or aborts (SIGABRT), not only when their owners are dropped.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

static FOLDERS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// A temporary folder, removed when dropped and listed for [`remove_all`] meanwhile.
pub struct TempFolder(Option<tempfile::TempDir>);

impl TempFolder {
    /// A new empty folder in the system's temporary folder, named `prefix…`.
    pub fn new(prefix: &str) -> std::io::Result<TempFolder> {
        let dir = tempfile::Builder::new().prefix(prefix).tempdir()?;
        if let Ok(mut f) = FOLDERS.lock() {
            f.push(dir.path().to_path_buf());
        }
        Ok(TempFolder(Some(dir)))
    }
    pub fn path(&self) -> &Path {
        self.0.as_ref().expect("present until dropped").path()
    }
}

impl Drop for TempFolder {
    fn drop(&mut self) {
        if let Some(dir) = self.0.take() {
            if let Ok(mut f) = FOLDERS.lock() {
                f.retain(|p| p != dir.path());
            }
            let _ = dir.close();
        }
    }
}

/// Removes every temporary folder still alive; returns how many.
pub fn remove_all() -> usize {
    let list = match FOLDERS.try_lock() {
        Ok(mut f) => std::mem::take(&mut *f),
        Err(_) => return 0,
    };
    for p in &list {
        let _ = std::fs::remove_dir_all(p);
    }
    list.len()
}

/// Paths of the temporary folders alive now.
pub fn folders() -> Vec<PathBuf> {
    FOLDERS.lock().map(|f| f.clone()).unwrap_or_default()
}

extern "C" {
    fn signal(signum: std::ffi::c_int, handler: usize) -> usize;
    fn raise(signum: std::ffi::c_int) -> std::ffi::c_int;
}
const SIG_DFL: usize = 0;
/// SIGABRT's number in the C runtime: 6 in POSIX systems, 22 in Microsoft's.
const SIGABRT: std::ffi::c_int = if cfg!(windows) { 22 } else { 6 };

extern "C" fn on_abort(_sig: std::ffi::c_int) {
    // Best effort while the process dies (an FMU aborted it), then die of the signal.
    remove_all();
    // SAFETY: restoring the default action and re-raising are async-signal-safe.
    unsafe {
        signal(SIGABRT, SIG_DFL);
        raise(SIGABRT);
    }
}

/// Installs the handlers: SIGINT/SIGTERM/SIGHUP remove the folders and exit with 130 after a
/// message; SIGABRT removes them and the process dies of the signal. For the command line.
pub fn install_signal_handlers() {
    let _ = ctrlc::set_handler(|| {
        let n = remove_all();
        eprintln!("aerostat: interrupted; removed {n} temporary folder(s)");
        std::process::exit(130);
    });
    // SAFETY: installing a handler for SIGABRT; the handler only removes files.
    unsafe {
        signal(SIGABRT, on_abort as extern "C" fn(std::ffi::c_int) as usize);
    }
}
