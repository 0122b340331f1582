//! Reused per-thread buffers for the solver's per-iteration vectors (a residual, a Newton
//! correction and a radiosity product each needed several fresh allocations of n values).

use std::cell::RefCell;

thread_local! {
    static POOL: RefCell<Vec<Vec<f64>>> = const { RefCell::new(Vec::new()) };
}

/// Runs `f` on a zeroed buffer of `len` values taken from this thread's pool (nested calls take
/// other buffers), and returns the buffer to the pool.
pub(crate) fn with_zeroed<R>(len: usize, f: impl FnOnce(&mut [f64]) -> R) -> R {
    with_buffer(len, |buf| {
        buf.fill(0.0);
        f(buf)
    })
}

/// Runs `f` on a buffer of `len` values from this thread's pool whose contents are unspecified
/// (for callers that write every value before reading it).
pub(crate) fn with_buffer<R>(len: usize, f: impl FnOnce(&mut [f64]) -> R) -> R {
    f(&mut Pooled::take(len))
}

/// A vector of this thread's pool, returned to the pool when dropped (its contents are
/// unspecified when taken: for vectors that are written before they are read).
pub(crate) struct Pooled(pub Vec<f64>);

impl Pooled {
    pub(crate) fn take(len: usize) -> Pooled {
        let mut v = POOL.with_borrow_mut(|p| p.pop()).unwrap_or_default();
        v.resize(len, 0.0);
        Pooled(v)
    }
}

impl Drop for Pooled {
    fn drop(&mut self) {
        let v = std::mem::take(&mut self.0);
        if v.capacity() > 0 {
            POOL.with_borrow_mut(|p| p.push(v));
        }
    }
}

impl std::ops::Deref for Pooled {
    type Target = Vec<f64>;
    fn deref(&self) -> &Vec<f64> {
        &self.0
    }
}

impl std::ops::DerefMut for Pooled {
    fn deref_mut(&mut self) -> &mut Vec<f64> {
        &mut self.0
    }
}
