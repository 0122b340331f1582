//! The range and finiteness checks of values set by the importer.

use super::Table;

/// Range and finiteness check applied to every Real that is set.
pub fn validate_real(v: &model_description::Variable, x: f64) -> Result<(), String> {
    if !x.is_finite() {
        return Err("value is not finite".into());
    }
    if let Some(lo) = v.min {
        if x < lo {
            return Err(format!("below min = {lo}"));
        }
    }
    if let Some(hi) = v.max {
        if x > hi {
            return Err(format!("above max = {hi}"));
        }
    }
    Ok(())
}

pub fn validate_integer(v: &model_description::Variable, x: i32) -> Result<(), String> {
    validate_real(v, x as f64)
}

/// The first Real variable of `m` that is NaN or infinite, as "`name` = value".
pub(crate) fn non_finite_real<M: crate::model::FmuVariables>(table: &Table<M>, m: &mut M) -> Option<String> {
    for v in table.vars.iter().filter(|v| v.meta.var_type == model_description::VarType::Real) {
        if let Some(&mut x) = v.field.real(m) {
            if !x.is_finite() {
                return Some(format!("`{}` = {x}", v.meta.name));
            }
        }
    }
    None
}
