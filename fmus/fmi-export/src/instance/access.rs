//! Value access: `fmi2Get*` / `fmi2Set*` on an instance (lookup, causality rules, validation)
//! and the typed accessors of a variable's field.

use super::*;
use crate::model::{Field, FmuVariables};
use model_description::{Causality, Initial, VarType, Variability};

impl<M: FmuModel> Instance<M> {
    pub(super) fn lookup(&mut self, vr: u32, ty: VarType, fname: &str) -> Result<usize, Status> {
        let table = self.table;
        match table.vars.get(vr as usize) {
            Some(v) if v.meta.var_type == ty => Ok(vr as usize),
            Some(v) => Err(self.error(&format!(
                "{fname}: value reference {vr} is `{}` of type {}, not {}",
                v.meta.name,
                v.meta.var_type.as_str(),
                ty.as_str()
            ))),
            None => Err(self.error(&format!(
                "{fname}: unknown value reference {vr} (this FMU has {} variables)",
                table.vars.len()
            ))),
        }
    }

    /// Reads values of type `ty` into `out` through `read`.
    pub fn get<T>(
        &mut self,
        vrs: &[u32],
        ty: VarType,
        fname: &str,
        mut read: impl FnMut(&Field<M>, &mut M) -> T,
        out: &mut [T],
    ) -> Status {
        if let Err(s) = self.check(Call::Get, fname) {
            return s;
        }
        if vrs.len() != out.len() {
            return self.error(&format!("{fname}: {} value references but {} values", vrs.len(), out.len()));
        }
        // parameters and inputs read back what was set: only computed values need the model
        // brought up to date (in initialization mode that is a whole initialisation)
        let computed = vrs.iter().any(|&vr| {
            self.table
                .vars
                .get(vr as usize)
                .is_some_and(|v| !matches!(v.meta.causality, Causality::Parameter | Causality::Input))
        });
        if computed {
            if let Err(s) = self.refresh() {
                return s;
            }
        }
        for (k, &vr) in vrs.iter().enumerate() {
            let i = match self.lookup(vr, ty, fname) {
                Ok(i) => i,
                Err(s) => return s,
            };
            out[k] = read(&self.table.vars[i].field, &mut self.snap.model);
        }
        fmi2OK
    }

    /// Why `var` cannot be set in the current state, if it cannot.
    pub(super) fn set_forbidden(&self, var: &model_description::Variable) -> Option<String> {
        let name = &var.name;
        match var.causality {
            Causality::Output | Causality::CalculatedParameter | Causality::Independent => {
                return Some(format!("`{name}` is {} and cannot be set", var.causality.as_str()))
            }
            _ => {}
        }
        if var.variability == Variability::Constant {
            return Some(format!("`{name}` is a constant and cannot be set"));
        }
        let initial = var.effective_initial();
        let ok = match self.snap.state {
            Instantiated => {
                var.causality == Causality::Input || matches!(initial, Some(Initial::Exact) | Some(Initial::Approx))
            }
            InitializationMode => var.causality == Causality::Input || initial == Some(Initial::Exact),
            StepComplete => {
                var.causality == Causality::Input
                    || (var.causality == Causality::Parameter && var.variability == Variability::Tunable)
            }
            _ => false,
        };
        if ok {
            None
        } else {
            Some(format!(
                "`{name}` ({} {}) cannot be set in state {:?}",
                var.variability.as_str(),
                var.causality.as_str(),
                self.snap.state
            ))
        }
    }

    /// Validates all values first, then writes them: a rejected call changes nothing.
    pub fn set<T: Copy + std::fmt::Debug>(
        &mut self,
        vrs: &[u32],
        values: &[T],
        ty: VarType,
        fname: &str,
        validate: impl Fn(&model_description::Variable, T) -> Result<(), String>,
        mut write: impl FnMut(&Field<M>, &mut M, T),
    ) -> Status {
        if let Err(s) = self.check(Call::Set, fname) {
            return s;
        }
        if vrs.len() != values.len() {
            return self.error(&format!("{fname}: {} value references but {} values", vrs.len(), values.len()));
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            let i = match self.lookup(vr, ty, fname) {
                Ok(i) => i,
                Err(s) => return s,
            };
            let meta = &self.table.vars[i].meta;
            if let Some(why) = self.set_forbidden(meta) {
                return self.error(&format!("{fname}: {why}"));
            }
            if let Err(why) = validate(meta, x) {
                let name = meta.name.clone();
                let allowed = self.table.vars[i]
                    .variants
                    .map(|v| format!(" (the variants: {})", crate::model::variants_text(v)))
                    .unwrap_or_default();
                return self.error(&format!("{fname}: rejected {name} = {x:?}: {why}{allowed}"));
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            write(&self.table.vars[vr as usize].field, &mut self.snap.model, x);
        }
        self.snap.outputs_stale = true;
        fmi2OK
    }
}

// Lookup checked the type: a field of another type cannot reach these.
pub fn read_real<M: FmuVariables>(f: &Field<M>, m: &mut M) -> f64 {
    f.real(m).map(|x| *x).unwrap_or(f64::NAN)
}
pub fn write_real<M: FmuVariables>(f: &Field<M>, m: &mut M, x: f64) {
    if let Some(v) = f.real(m) {
        *v = x;
    }
}
pub fn read_integer<M: FmuVariables>(f: &Field<M>, m: &mut M) -> i32 {
    f.integer(m).map(|x| *x).unwrap_or(0)
}
pub fn write_integer<M: FmuVariables>(f: &Field<M>, m: &mut M, x: i32) {
    if let Some(v) = f.integer(m) {
        *v = x;
    }
}
pub fn read_boolean<M: FmuVariables>(f: &Field<M>, m: &mut M) -> bool {
    f.boolean(m).map(|x| *x).unwrap_or(false)
}
pub fn write_boolean<M: FmuVariables>(f: &Field<M>, m: &mut M, x: bool) {
    if let Some(v) = f.boolean(m) {
        *v = x;
    }
}
