//! One implicit-Euler step in a fixed ballonet regime: globalised modified Newton.

use crate::error::ThermalError;
use crate::jacobian::Workspace;
use crate::network::{Loads, Model};
use crate::props::R_AIR;
use crate::scratch::Pooled;
use crate::state::{JacKey, State};
use std::sync::Arc;

impl Model {
    /// One implicit-Euler step of length `dt` in a fixed regime. Globalised modified Newton:
    /// the Jacobian is kept (across iterations and steps) while it contracts the residual; each
    /// step is scaled so no temperature moves more than `max_temperature_change` and
    /// (equilibrium mode) the ballonet mass stays positive (fraction to the boundary), then
    /// backtracked on ‖W f‖ when the Jacobian is fresh, or the Jacobian is refreshed when it is
    /// stale. Converged when the correction is below the tolerances of [`crate::SolverOptions`].
    /// In equilibrium mode a ballonet mass driven to zero is returned as −1 kg (the ballonet
    /// empties: the caller switches regime).
    pub(crate) fn solve(
        &self,
        ws: &mut Workspace,
        ld: &Loads,
        s0: &State,
        dt: f64,
        empty: bool,
        guess: Option<Vec<f64>>,
    ) -> Result<State, ThermalError> {
        let o = &self.cfg.solver;
        let n = self.n();
        let (ib, im) = (self.layout.t_ballonet(), self.layout.m_ballonet());
        let mut x = guess.unwrap_or_else(|| s0.x.clone());
        if empty {
            x[ib] = ld.t_air;
            x[im] = 0.0;
        } else if s0.empty || x[im] <= 0.0 {
            x[ib] = ld.t_air;
            x[im] = x[im].max(1e-3);
        }
        // mass scale: a ballonet filling the envelope
        let mscale = self.volume * ld.p_crit / (R_AIR * ld.t_air);
        // (every value of these is written before it is read)
        let (mut f, mut ft) = (Pooled::take(n), Pooled::take(n));
        let (mut dx, mut xt) = (Pooled::take(n), Pooled::take(n));
        // the Jacobian that produced s0, if usable for this step; rebuilt exactly if the
        // workspace holds another (restored state, other instance sharing the workspace)
        let usable =
            |k: &JacKey| k.empty == empty && k.steady == ld.steady && (k.dt / dt - 1.0).abs() < o.jacobian_step_ratio;
        match s0.jac.as_ref().filter(|k| usable(k)) {
            Some(k) => {
                if ws.jac.as_ref().map(|j| !Arc::ptr_eq(&j.key, k) && j.key != *k).unwrap_or(true) {
                    let mut lk = self.loads(&k.inputs);
                    lk.steady = k.steady;
                    let c = std::time::Instant::now();
                    ws.jac = Some(self.jacobian(&lk, &k.x, k.dt, k.empty));
                    ws.t_jacobian += c.elapsed().as_secs_f64();
                    ws.factorizations += 1;
                }
            }
            None => ws.jac = None,
        }
        self.residual(ld, &x, s0, dt, empty, &mut f);
        if !f.iter().all(|v| v.is_finite()) {
            return Err(ThermalError::NonFiniteResidual);
        }
        // the Jacobian was evaluated at the current iterate
        let mut fresh = false;
        let mut last_corr = 0.0f64;
        for _ in 0..o.max_iterations {
            self.check_work(ws)?;
            if ws.jac.is_none() {
                let c = std::time::Instant::now();
                ws.jac = Some(self.jacobian(ld, &x, dt, empty));
                ws.t_jacobian += c.elapsed().as_secs_f64();
                ws.factorizations += 1;
                fresh = true;
            }
            let jac = ws.jac.as_ref().unwrap();
            let phi0 = Self::merit(jac, &f);
            let c = std::time::Instant::now();
            ws.krylov_iterations += self.newton_update(jac, &f, &mut dx);
            ws.t_update += c.elapsed().as_secs_f64();
            ws.newton_iterations += 1;
            let dtmax = abs_max(&dx[..im]).max(abs_max(&dx[im + 1..]));
            let dm = if empty { 0.0 } else { dx[im] };
            if !dtmax.is_finite() || !dm.is_finite() {
                if fresh {
                    return Err(ThermalError::Singular { dt });
                }
                ws.jac = None;
                last_corr = 0.0;
                continue;
            }
            // stop on the correction, or on the error estimate θ/(1−θ)|dx| of a contracting
            // iteration (θ the ratio of successive corrections)
            let theta = if last_corr > 0.0 { dtmax / last_corr } else { 1.0 };
            let est = if theta < o.contraction_for_estimate { theta / (1.0 - theta) } else { 1.0 };
            last_corr = dtmax;
            let mtol = o.mass_tolerance + o.mass_tolerance_relative * x[im].abs();
            let ttol = o.temperature_tolerance;
            if (dtmax < ttol && dm.abs() < mtol) || (est * dtmax < ttol && est * dm.abs() < mtol) {
                for i in 0..n {
                    x[i] += dx[i];
                }
                if empty {
                    x[im] = 0.0;
                }
                let jac = ws.jac.as_ref().map(|j| j.key.clone());
                return Ok(State { ledger: s0.ledger, jac, ..State::new(x, empty) });
            }
            // step bounds
            let mut lam = (o.max_temperature_change / dtmax).min(1.0);
            if ld.steady && !empty && dm < 0.0 && x[im] + lam * dm < 0.1 * x[im] {
                if x[im] < 1e-6 * mscale {
                    // the no-flow equilibrium has no air in the ballonet
                    x[im] = -1.0;
                    let jac = ws.jac.as_ref().map(|j| j.key.clone());
                    return Ok(State { ledger: s0.ledger, jac, ..State::new(x, empty) });
                }
                lam = 0.9 * x[im] / -dm;
            }
            let mut accepted = false;
            let mut phi1 = f64::INFINITY;
            for _ in 0..o.line_search_halvings {
                for ((t, a), d) in xt.iter_mut().zip(&x).zip(dx.iter()) {
                    *t = (a + lam * d).clamp(o.temperature_min, o.temperature_max);
                }
                xt[im] = x[im] + lam * dx[im];
                let c = std::time::Instant::now();
                self.residual(ld, &xt, s0, dt, empty, &mut ft);
                ws.t_residual += c.elapsed().as_secs_f64();
                ws.residuals += 1;
                phi1 = Self::merit(jac, &ft);
                if phi1.is_finite() && phi1 <= (1.0 - o.armijo * lam) * phi0 {
                    accepted = true;
                    break;
                }
                if !fresh {
                    break; // stale Jacobian: refresh rather than backtrack
                }
                lam *= 0.5;
            }
            if !accepted {
                if fresh {
                    return Err(ThermalError::LineSearch { dt, merit: phi0 });
                }
                ws.jac = None;
                last_corr = 0.0;
                continue;
            }
            std::mem::swap(&mut x, &mut *xt);
            std::mem::swap(&mut f, &mut ft);
            // slow contraction with an old Jacobian: refresh it
            let was_fresh = fresh;
            fresh = false;
            if !was_fresh && phi1 > o.refresh_contraction * phi0 {
                ws.jac = None;
                last_corr = 0.0;
            }
        }
        Err(ThermalError::NotConverged { dt })
    }
}

/// max |v_i| (0 for none), in four lanes (the maximum does not depend on the order).
fn abs_max(v: &[f64]) -> f64 {
    let mut m = [0.0f64; 4];
    let c = v.chunks_exact(4);
    let r = c.remainder();
    for x in c {
        for l in 0..4 {
            m[l] = m[l].max(x[l].abs());
        }
    }
    r.iter().fold(m[0].max(m[1]).max(m[2].max(m[3])), |a, x| a.max(x.abs()))
}
