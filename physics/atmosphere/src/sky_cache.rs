//! A process-wide cache of clear-sky irradiance tables ([`CachedClearSky`]): building one
//! evaluates the spectral model ([`ClearSkyModel`]) at every zenith node, which dominates the
//! setup of an [`Environment`](crate::Environment). The table is a pure function of the
//! clear-sky parameters, the observer altitude and the zenith step, so every environment with
//! the same three shares one table and gets bit-identical irradiances (studies that initialise
//! the same site once per simulated day build it once).

use std::sync::{Arc, Mutex, OnceLock};

use crate::spectrum::{CachedClearSky, ClearSkyModel, ClearSkyParams};

/// Tables kept (sites × parameter sets in use at once); the oldest is dropped beyond this.
const CAPACITY: usize = 4;

struct Entry {
    params: ClearSkyParams,
    altitude_bits: u64,
    step_bits: u64,
    table: Arc<CachedClearSky>,
}

fn cache() -> &'static Mutex<Vec<Entry>> {
    static CACHE: OnceLock<Mutex<Vec<Entry>>> = OnceLock::new();
    CACHE.get_or_init(|| Mutex::new(Vec::new()))
}

/// The table of `params` at `altitude_m` with zenith step `step_deg`, built on first use.
pub fn shared_clear_sky(params: ClearSkyParams, altitude_m: f64, step_deg: f64) -> Arc<CachedClearSky> {
    let key =
        |e: &Entry| e.params == params && e.altitude_bits == altitude_m.to_bits() && e.step_bits == step_deg.to_bits();
    // a panic elsewhere while holding the lock leaves the list intact: keep using it
    let lock = || cache().lock().unwrap_or_else(|p| p.into_inner());
    if let Some(e) = lock().iter().find(|e| key(e)) {
        return e.table.clone();
    }
    // built outside the lock (two threads may both build the first one; both results are equal)
    let table = Arc::new(CachedClearSky::new(&ClearSkyModel::new(params, altitude_m), step_deg));
    let mut c = lock();
    if !c.iter().any(key) {
        if c.len() >= CAPACITY {
            c.remove(0);
        }
        c.push(Entry {
            params,
            altitude_bits: altitude_m.to_bits(),
            step_bits: step_deg.to_bits(),
            table: table.clone(),
        });
    }
    table
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_site_shares_one_table_and_equals_a_fresh_build() {
        let p = ClearSkyParams::default();
        let a = shared_clear_sky(p, 6000.0, 0.5);
        let b = shared_clear_sky(p, 6000.0, 0.5);
        assert!(Arc::ptr_eq(&a, &b));
        let fresh = CachedClearSky::new(&ClearSkyModel::new(p, 6000.0), 0.5);
        for k in 0..=180 {
            let z = (k as f64 * 0.5).to_radians();
            let (x, y) = (a.evaluate(z, 1.0), fresh.evaluate(z, 1.0));
            assert_eq!(x.direct_normal.to_bits(), y.direct_normal.to_bits());
            assert_eq!(x.diffuse.to_bits(), y.diffuse.to_bits());
            assert_eq!(x.reflected.to_bits(), y.reflected.to_bits());
        }
        // another altitude or albedo is another table
        let c = shared_clear_sky(p, 5000.0, 0.5);
        assert!(!Arc::ptr_eq(&a, &c));
        let d = shared_clear_sky(ClearSkyParams { ground_albedo: 0.3, ..p }, 6000.0, 0.5);
        assert!(!Arc::ptr_eq(&a, &d));
        assert!(c.evaluate(0.3, 1.0).direct_normal < a.evaluate(0.3, 1.0).direct_normal);
    }
}
