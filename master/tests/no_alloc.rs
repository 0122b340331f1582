//! The step loop allocates nothing: a counting global allocator sees no allocation by the
//! master while the elevation loop steps (Gauss-Seidel, Jacobi, multirate). The FMUs' own
//! allocations are not counted (each FMU library has its own allocator).
//! Needs the packaged FMUs (`cargo xtask package`).

use aerostat_master::{Algorithm, LoadSystem, LoadedSystem, RunOptions};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};

struct Counting;
static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        unsafe {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
            System.alloc(l)
        }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        unsafe {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
            System.realloc(p, l, n)
        }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn stepping_allocates_nothing() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf();
    let target =
        std::env::var("CARGO_TARGET_DIR").map(std::path::PathBuf::from).unwrap_or_else(|_| root.join("target"));
    let base = RunOptions { stop: Some(100.0), step: 0.01, fmu_dir: target.join("fmu"), ..Default::default() };
    let loaded = LoadedSystem::load(&root.join("examples/elevation-step.ssd"), &base).unwrap();
    let cases = [
        RunOptions { ..base.clone() },
        RunOptions { algorithm: Algorithm::Jacobi, ..base.clone() },
        RunOptions { component_steps: vec![("Controller".into(), 0.1)], ..base.clone() },
    ];
    for o in &cases {
        let mut e = loaded.instantiate(o).unwrap();
        e.initialize().unwrap();
        for _ in 0..10 {
            assert!(e.step().unwrap());
        }
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        for _ in 0..2000 {
            assert!(e.step().unwrap());
        }
        let n = ALLOCATIONS.load(Ordering::Relaxed) - before;
        assert_eq!(n, 0, "{:?}: {n} allocations in 2000 steps", o.algorithm);
        // and it did step: the elevation error has come down from 90°
        let mut row = Vec::new();
        e.record(&mut row).unwrap();
        let c = 1 + e.columns().iter().position(|c| c == "Controller.elevation_error_deg").unwrap();
        assert!(row[c] < 90.0 && row[c] > 0.0, "{}", row[c]);
    }
}
