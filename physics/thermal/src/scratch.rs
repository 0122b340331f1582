//! Reused per-thread buffers for the solver's per-iteration vectors (a residual, a Newton
//! correction and a radiosity product each needed several fresh allocations of n values).

use std::cell::RefCell;

thread_local! {
    static POOL: RefCell<Vec<Vec<f64>>> = const { RefCell::new(Vec::new()) };
}

/// Runs `f` on a zeroed buffer of `len` values taken from this thread's pool (nested calls take
/// other buffers), and returns the buffer to the pool.
pub(crate) fn with_zeroed<R>(len: usize, f: impl FnOnce(&mut [f64]) -> R) -> R {
    let mut buf = POOL.with_borrow_mut(|p| p.pop()).unwrap_or_default();
    buf.clear();
    buf.resize(len, 0.0);
    let out = f(&mut buf);
    POOL.with_borrow_mut(|p| p.push(buf));
    out
}

/// Runs `f` on a buffer of `len` values from this thread's pool whose contents are unspecified
/// (for callers that write every value before reading it).
pub(crate) fn with_buffer<R>(len: usize, f: impl FnOnce(&mut [f64]) -> R) -> R {
    let mut buf = POOL.with_borrow_mut(|p| p.pop()).unwrap_or_default();
    if buf.len() < len {
        buf.resize(len, 0.0);
    }
    let out = f(&mut buf[..len]);
    POOL.with_borrow_mut(|p| p.push(buf));
    out
}
