//! Bounded work per `fmi2DoStep`.
//!
//! A model whose cost grows with the communication step (sub-stepped integration, sampled
//! inputs) checks the work a step would need before doing any of it. Over the bound, the step is
//! refused with [`ModelError::Discard`] (the state is left as it was, `fmi2LastSuccessfulTime`
//! stays at the step's start) and a message giving the largest step that fits, so that an
//! importer can retry with smaller steps. No step can then allocate or loop without limit,
//! whatever finite step size it is asked for.

use crate::model::ModelError;

/// The most internal work one `fmi2DoStep` may do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorkBound {
    /// Largest number of work units per step.
    pub limit: f64,
    /// What a unit is (for messages), e.g. "node sub-steps".
    pub unit: &'static str,
}

impl WorkBound {
    pub const fn new(limit: f64, unit: &'static str) -> Self {
        WorkBound { limit, unit }
    }

    /// `Ok` if a step of `h` seconds needing `units_per_second` units per simulated second fits
    /// the bound; otherwise a discard naming the work and the largest step that fits.
    pub fn check_step(&self, h: f64, units_per_second: f64) -> Result<(), ModelError> {
        let needed = h * units_per_second;
        if needed.is_finite() && needed <= self.limit {
            return Ok(());
        }
        let max_step = self.limit / units_per_second;
        Err(ModelError::Discard(format!(
            "a step of {h} s needs {needed:.3e} {unit}, more than the bound of {limit:.3e} {unit} per fmi2DoStep: use communication steps of at most {max_step:.6e} s",
            unit = self.unit,
            limit = self.limit,
        )))
    }

    /// `Ok` if `units` fit the bound; otherwise a discard naming `what`.
    pub fn check(&self, units: f64, what: &str) -> Result<(), ModelError> {
        if units.is_finite() && units <= self.limit {
            Ok(())
        } else {
            Err(ModelError::Discard(format!(
                "{what} needs {units:.3e} {unit}, more than the bound of {limit:.3e} {unit} per fmi2DoStep",
                unit = self.unit,
                limit = self.limit,
            )))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bound_accepts_up_to_the_limit_and_names_the_largest_step() {
        let b = WorkBound::new(1000.0, "sub-steps");
        assert_eq!(b.check_step(1.0, 1000.0), Ok(()));
        match b.check_step(2.0, 1000.0) {
            Err(ModelError::Discard(m)) => {
                assert!(m.contains("2.000e3 sub-steps") && m.contains("at most 1.000000e0 s"), "{m}")
            }
            other => panic!("{other:?}"),
        }
        // overflowing products are refused, not wrapped
        assert!(b.check_step(1e300, 1e300).is_err());
        assert!(b.check(f64::NAN, "x").is_err());
        assert_eq!(b.check(1000.0, "x"), Ok(()));
    }
}
