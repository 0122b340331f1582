//! Time stepping with the ballonet boundary constraints of §5.2.6.2: equal internal steps per
//! communication step, regime changes located within a step, failing steps split in halves.

use crate::config::{Inputs, ValveState};
use crate::error::ThermalError;
use crate::jacobian::Workspace;
use crate::network::{Loads, Model};
use crate::props::*;
use crate::state::{JacKey, State};
use std::sync::Arc;

/// Regula-falsi iterations locating the emptying time, and when it stops: ballonet mass below
/// `EMPTYING_MASS_TOL` kg or bracket shorter than `EMPTYING_TIME_TOL` s.
const EMPTYING_ITERATIONS: usize = 40;
const EMPTYING_MASS_TOL: f64 = 1e-4;
const EMPTYING_TIME_TOL: f64 = 1e-3;
/// Bisection iterations locating the refill (p = p_crit) time, and when it stops.
const REFILL_ITERATIONS: usize = 50;
const REFILL_PRESSURE_TOL: f64 = 0.01;
const REFILL_TIME_TOL: f64 = 1e-4;
/// Safeguard of the regula falsi: the new point stays this fraction of the bracket inside it.
const BRACKET_GUARD: f64 = 0.02;
/// Regime changes handled within one internal step before the regime is held for its rest.
const MAX_REGIME_CHANGES: usize = 3;
/// A ballonet this light (kg) that would lose air again just began (re)filling: held empty.
const REFILL_JUST_BEGAN: f64 = 1e-3;

impl Model {
    /// Books the energy of a converged step into the ledger.
    fn book(&self, ld: &Loads, s0: &State, s1: &mut State, dt: f64) {
        let n = self.n();
        let l = self.layout;
        let (ig, ib, im) = (l.t_gas(), l.t_ballonet(), l.m_ballonet());
        let r = self.boundary_rates(ld, &s1.x, s1.empty);
        let mut du = 0.0;
        for i in 0..n {
            if i < ig || i > im {
                du += self.cap[i] * (s1.x[i] - s0.x[i]);
            }
        }
        du += self.cfg.helium_mass * CV_HE * (s1.x[ig] - s0.x[ig]);
        du += CV_AIR * (s1.x[im] * s1.x[ib] - s0.x[im] * s0.x[ib]);
        let l = &mut s1.ledger;
        l.absorbed += r[0] * dt;
        l.emitted += r[1] * dt;
        l.convected += r[2] * dt;
        l.electrical += r[3] * dt;
        l.flow_enthalpy += r[4] * dt;
        l.internal_energy_change += du;
    }

    /// Ends the ballonet: clears the (tiny) residual air mass, booking its energy as outflow.
    pub(crate) fn clear_ballonet(&self, s: &mut State, t_air: f64) {
        let (ib, im) = (self.layout.t_ballonet(), self.layout.m_ballonet());
        let e = CV_AIR * s.x[im] * s.x[ib];
        s.ledger.flow_enthalpy -= e;
        s.ledger.internal_energy_change -= e;
        s.x[im] = 0.0;
        s.x[ib] = t_air;
        s.empty = true;
    }

    /// `solve` from `base`, then `base` carries the Jacobian the solver now holds (so further
    /// solves from the same start reuse it).
    fn solve_track(
        &self,
        ws: &mut Workspace,
        ld: &Loads,
        base: &mut State,
        dt: f64,
        empty: bool,
        guess: Option<Vec<f64>>,
    ) -> Result<State, ThermalError> {
        let r = self.solve(ws, ld, base, dt, empty, guess)?;
        base.jac = r.jac.clone();
        Ok(r)
    }

    /// The start of an internal step from `s0` without its predictor history (the solves do not
    /// read it), carrying the Jacobian `jac` (a regime search's solves from the same start).
    fn search_base(s0: &State, jac: &Option<Arc<JacKey>>) -> State {
        State { ledger: s0.ledger, jac: jac.clone(), ..State::new(s0.x.clone(), s0.empty) }
    }

    /// The Newton start of an internal step from the previous ones (same regime): the linear
    /// extrapolation x₀ + (x₀ − x₋₁)·dt/dt₋₁. The inputs are held over each communication step
    /// and change at its start, so the element temperatures move in a sawtooth: with two equal
    /// internal steps per communication step, the increment at the same place one communication
    /// step earlier, d = x₋₁ − x₋₂, predicts them better, and its change since the communication
    /// step before, d − (x₋₃ − x₋₄), better still (the inputs and the Sun move smoothly):
    /// x₀ + 2d − (x₋₃ − x₋₄). The ballonet air mass follows the valve, which answers the same held
    /// inputs, and is extrapolated so too; the gas temperatures (slow, smooth: their extrapolation
    /// sets the step's energy residual, `fmus/thermal/tests/reference_day.rs`) stay linear.
    /// Newton iterations of the midsummer day at 4800 target elements: 11 471 with the
    /// same-place increment, 9 549 with its trend (`examples/bench.rs`).
    fn predict(&self, ld: &Loads, s0: &State, dt: f64) -> Option<Vec<f64>> {
        let n = s0.x.len();
        if s0.prev.len() != n || s0.prev_dt <= 0.0 {
            return None;
        }
        let (ig, ib, im) = (self.layout.t_gas(), self.layout.t_ballonet(), self.layout.m_ballonet());
        let r = dt / s0.prev_dt;
        let mut g: Vec<f64> = s0.x.iter().zip(s0.prev.iter()).map(|(a, b)| a + r * (a - b)).collect();
        if ld.substeps == 2 && s0.prev_dt == dt && s0.prev2.len() == n {
            let trend = s0.prev4.len() == n;
            for (i, g) in g.iter_mut().enumerate() {
                if i == ig || i == ib {
                    continue;
                }
                let d = s0.prev[i] - s0.prev2[i];
                *g = if trend { s0.x[i] + (d + (d - (s0.prev3[i] - s0.prev4[i]))) } else { s0.x[i] + d };
            }
        }
        g[im] = g[im].max(0.5 * s0.x[im]);
        Some(g)
    }

    /// The predictor history of a state that follows `s0` by a step of length `dt` in its regime.
    fn follow(s0: &State, s1: &mut State, dt: f64) {
        s1.prev = s0.x.as_slice().into();
        s1.prev_dt = dt;
        let same = s0.prev_dt == dt && s0.prev.len() == s0.x.len();
        let keep = |h: &Arc<[f64]>| if same { h.clone() } else { Arc::default() };
        s1.prev2 = keep(&s0.prev);
        s1.prev3 = keep(&s0.prev2);
        s1.prev4 = keep(&s0.prev3);
    }

    /// One internal step with the boundary constraints of §5.2.6.2 (emptying: eqs 5.53–5.56;
    /// constant volume; refill at the critical pressure located by bisection, eqs 5.57–5.62).
    fn substep(
        &self,
        ws: &mut Workspace,
        ld: &Loads,
        s0: &State,
        dt: f64,
        depth: usize,
    ) -> Result<State, ThermalError> {
        let (ib, im) = (self.layout.t_ballonet(), self.layout.m_ballonet());
        ws.steps += 1;
        let guess = self.predict(ld, s0, dt);
        if !s0.empty {
            let mut s1 = self.solve(ws, ld, s0, dt, false, guess)?;
            if s1.x[im] >= 0.0 {
                self.book(ld, s0, &mut s1, dt);
                Self::follow(s0, &mut s1, dt);
                return Ok(s1);
            }
            let mut base = Self::search_base(s0, &s1.jac);
            if s0.x[im] <= REFILL_JUST_BEGAN || depth > MAX_REGIME_CHANGES {
                // (re)filling just began and air would leave again: stay empty this step
                let mut s0e = base.clone();
                self.clear_ballonet(&mut s0e, ld.t_air);
                let mut s1 = self.solve_track(ws, ld, &mut s0e, dt, true, None)?;
                self.book(ld, &s0e, &mut s1, dt);
                return Ok(s1);
            }
            // the ballonet empties within the step: locate Δt_m (eq 5.53 as first guess)
            let m0 = s0.x[im];
            let m1 = s1.x[im];
            let (mut lo, mut hi, mut glo, mut ghi) = (0.0, dt, m0, m1);
            let mut best = None;
            for _ in 0..EMPTYING_ITERATIONS {
                let tau = (lo * ghi - hi * glo) / (ghi - glo);
                let tau = tau.clamp(lo + BRACKET_GUARD * (hi - lo), hi - BRACKET_GUARD * (hi - lo));
                let s = self.solve_track(ws, ld, &mut base, tau, false, None)?;
                let g = s.x[im];
                if g >= 0.0 {
                    lo = tau;
                    glo = g;
                    best = Some((tau, s));
                    if g < EMPTYING_MASS_TOL || hi - lo < EMPTYING_TIME_TOL {
                        break;
                    }
                } else {
                    hi = tau;
                    ghi = g;
                }
            }
            let (tau, mut s) = match best {
                Some(b) => b,
                None => (lo, s0.clone()),
            };
            if tau > 0.0 {
                self.book(ld, s0, &mut s, tau);
            }
            self.clear_ballonet(&mut s, ld.t_air);
            return self.substep(ws, ld, &s, dt - tau, depth + 1);
        }
        let mut s1 = self.solve(ws, ld, s0, dt, true, guess)?;
        let p1 = self.empty_pressure(&s1);
        // a valve stuck closed lets no air in: an empty ballonet stays empty
        if p1 >= ld.p_crit || depth > MAX_REGIME_CHANGES || ld.inp.valve == ValveState::StuckClosed {
            self.book(ld, s0, &mut s1, dt);
            Self::follow(s0, &mut s1, dt);
            return Ok(s1);
        }
        let mut base = Self::search_base(s0, &s1.jac);
        // pressure falls below critical: bisection for the crossing time (within 0.01 Pa)
        let pc = |s: &State| self.empty_pressure(s) - ld.p_crit;
        let (mut lo, mut hi) = (0.0, dt);
        let (mut glo, mut ghi) = (pc(s0), p1 - ld.p_crit);
        let mut best: Option<(f64, State)> = None;
        if glo <= REFILL_PRESSURE_TOL {
            best = Some((0.0, s0.clone()));
        } else {
            for _ in 0..REFILL_ITERATIONS {
                let tau = ((lo * ghi - hi * glo) / (ghi - glo))
                    .clamp(lo + BRACKET_GUARD * (hi - lo), hi - BRACKET_GUARD * (hi - lo));
                let s = self.solve_track(ws, ld, &mut base, tau, true, None)?;
                let g = pc(&s);
                if g >= 0.0 {
                    lo = tau;
                    glo = g;
                    best = Some((tau, s));
                } else {
                    hi = tau;
                    ghi = g;
                }
                if glo.abs() < REFILL_PRESSURE_TOL || hi - lo < REFILL_TIME_TOL {
                    break;
                }
            }
        }
        let (tau, mut s) = best.unwrap_or((0.0, s0.clone()));
        if tau > 0.0 {
            self.book(ld, s0, &mut s, tau);
        }
        s.empty = false;
        s.x[ib] = ld.t_air;
        s.x[im] = 0.0;
        self.substep(ws, ld, &s, dt - tau, depth + 1)
    }

    /// Advances by `h` seconds with constant inputs, in equal internal steps ≤ max_substep.
    /// Bounded work: more than `max_substeps_per_advance` internal steps are refused
    /// (`ThermalError::WorkBound`, nothing computed), and so are internal steps whose estimated
    /// cost exceeds `advance_work_limit` (`ThermalError::StepWorkBound`); the Newton work of the
    /// step as a whole (its failing solves, step splitting and regime searches included) stops at
    /// that limit (`ThermalError::AdvanceWorkBound`).
    pub fn advance(&self, ws: &mut Workspace, inp: &Inputs, s: &State, h: f64) -> Result<State, ThermalError> {
        self.advance_within(ws, inp, s, h, self.cfg.solver.advance_work_limit.unwrap_or(f64::INFINITY))
    }

    /// [`Model::advance`] with the work bound `limit` (estimated CPU seconds) instead of the
    /// configured one (a caller that has already spent part of its budget, e.g. on a rebuild).
    pub fn advance_within(
        &self,
        ws: &mut Workspace,
        inp: &Inputs,
        s: &State,
        h: f64,
        limit: f64,
    ) -> Result<State, ThermalError> {
        if !(h >= 0.0 && h.is_finite()) {
            return Err(ThermalError::InvalidStep { h });
        }
        if h == 0.0 {
            return Ok(s.clone());
        }
        let bound = self.cfg.solver.max_substeps_per_advance;
        let substeps = (h / self.cfg.max_substep).ceil().max(1.0);
        if substeps.is_nan() || substeps > bound as f64 {
            return Err(ThermalError::WorkBound { h, substeps, max_substep: self.cfg.max_substep, bound });
        }
        let cost = substeps * self.substep_cost();
        if !(cost <= limit) {
            let fit = (limit / self.substep_cost()).floor().max(0.0);
            return Err(ThermalError::StepWorkBound { h, substeps, cost, limit, max_step: fit * self.cfg.max_substep });
        }
        let mut ld = self.loads(inp);
        let k = substeps as usize;
        ld.substeps = k;
        let dt = h / k as f64;
        let mut done = 0;
        self.with_work_limit(ws, limit, |ws| {
            let mut st = s.clone();
            for _ in 0..k {
                st = self.substep_split(ws, &ld, &st, dt, 0)?;
                done += 1;
            }
            Ok(st)
        })
        .map_err(|e| match e {
            ThermalError::WorkExhausted { limit } => ThermalError::AdvanceWorkBound { h, limit, done, substeps: k },
            e => e,
        })
    }

    /// A substep, split in halves (recursively, up to 2^-max_split_levels) if Newton fails.
    fn substep_split(
        &self,
        ws: &mut Workspace,
        ld: &Loads,
        s: &State,
        dt: f64,
        level: usize,
    ) -> Result<State, ThermalError> {
        match self.substep(ws, ld, s, dt, 0) {
            Ok(v) => Ok(v),
            Err(e @ ThermalError::WorkExhausted { .. }) => Err(e),
            Err(e) if level >= self.cfg.solver.max_split_levels => Err(e),
            Err(_) => {
                let h = self.substep_split(ws, ld, s, 0.5 * dt, level + 1)?;
                self.substep_split(ws, ld, &h, 0.5 * dt, level + 1)
            }
        }
    }
}
