//! The initial equilibrium (§5.2.6.3) and the model built at it (§5.2.4.3: the membrane placed
//! at the equilibrium ballonet volume).

use crate::config::{Config, Inputs};
use crate::error::ThermalError;
use crate::jacobian::Workspace;
use crate::mesh::{dot, V3};
use crate::network::Model;
use crate::props::*;
use crate::state::{Ledger, State};
use std::f64::consts::PI;
use std::sync::Arc;

impl Model {
    /// A uniform state at temperature t with the ballonet holding the air implied by p_crit.
    pub fn uniform_state(&self, inp: &Inputs, t: f64) -> State {
        let n = self.n();
        let l = self.layout;
        let mut x = vec![t; n];
        let pc = inp.p_air + self.cfg.required_superpressure;
        let vg = self.cfg.helium_mass * R_HE * t / pc;
        let mb = ((self.volume - vg) * pc / (R_AIR * t)).max(0.0);
        x[l.t_ballonet()] = t;
        x[l.m_ballonet()] = mb;
        State::new(x, mb <= 0.0)
    }

    /// Equilibrium (§5.2.6.3): Q(T) = 0 with no valve flow (p = p_crit while the ballonet holds
    /// air), by pseudo-transient continuation of the implicit-Euler step: Δt starts at 100 s and
    /// grows ×10 after each converged step up to 10¹² s (a steady solve), is cut ×¼ when Newton
    /// fails, and the ballonet regime is switched until consistent (air mass ≥ 0 when holding
    /// air, p ≥ p_crit when empty). (The numbers are the defaults of [`crate::SolverOptions`].)
    pub fn equilibrium(&self, ws: &mut Workspace, inp: &Inputs, start: Option<&State>) -> Result<State, ThermalError> {
        let o = &self.cfg.solver;
        let mut ld = self.loads(inp);
        ld.steady = true;
        let im = self.layout.m_ballonet();
        let mut s = start.cloned().unwrap_or_else(|| self.uniform_state(inp, inp.t_air));
        s.ledger = Ledger::default();
        let mut switches = 0;
        let (mut refilled, mut boundary) = (false, false);
        let mut dt = o.equilibrium_first_step;
        let mut last_err = None;
        let mut last_change = f64::NAN;
        for _ in 0..o.equilibrium_attempts {
            let mut s1 = match self.solve(ws, &ld, &s, dt, s.empty, None) {
                Ok(v) => v,
                Err(ThermalError::WorkExhausted { limit }) => {
                    let l = self.layout;
                    return Err(ThermalError::EquilibriumWorkBound {
                        limit,
                        elements: self.ne + self.nm,
                        dt,
                        change: last_change,
                        t_gas: s.x[l.t_gas()],
                        m_ballonet: s.x[im],
                    });
                }
                Err(e) => {
                    last_err = Some(Box::new(e));
                    dt *= o.equilibrium_cut;
                    if dt < o.equilibrium_min_step {
                        break;
                    }
                    continue;
                }
            };
            if !s1.empty && s1.x[im] < 0.0 && switches < o.equilibrium_max_switches {
                // holding air needs a negative mass: the ballonet is empty. If it was just
                // refilled from an empty state whose pressure was below p_crit, the equilibrium is
                // on the regime boundary (the transient stays empty there too): stay empty.
                self.clear_ballonet(&mut s1, ld.t_air);
                boundary |= refilled;
                switches += 1;
                s = s1;
                continue;
            }
            if s1.empty && !boundary && self.empty_pressure(&s1) < ld.p_crit && switches < o.equilibrium_max_switches {
                refilled = true;
                s1.empty = false;
                s1.x[im] = 1.0;
                s1.x[self.layout.t_ballonet()] = ld.t_air;
                switches += 1;
                s = s1;
                continue;
            }
            let change =
                s1.x.iter()
                    .zip(&s.x)
                    .enumerate()
                    .filter(|(i, _)| *i != im)
                    .map(|(_, (a, b))| (a - b).abs())
                    .fold(0.0, f64::max);
            s = s1;
            last_change = change;
            if dt >= o.equilibrium_max_step && change < o.equilibrium_steady_change {
                if !s.empty && s.x[im] < 0.0 {
                    s.x[im] = 0.0;
                }
                s.ledger = Ledger::default();
                ws.equilibrium_on_boundary = boundary;
                return Ok(s);
            }
            dt = (dt * o.equilibrium_growth).min(o.equilibrium_max_step);
        }
        Err(ThermalError::EquilibriumNotFound { last: last_err })
    }

    /// Maps a state of another model (other mesh) onto this one: nearest element by centroid
    /// direction for the envelope and array layers, nearest by radius for the membrane.
    pub fn map_state(&self, other: &Model, s: &State) -> State {
        let (l, lo) = (self.layout, other.layout);
        let mut x = vec![0.0; self.n()];
        let nearest_env = |nrm: V3, only_array: bool| -> usize {
            let mut best = (f64::MIN, 0usize);
            for (k, e) in other.geom.envelope.iter().enumerate() {
                if only_array && !e.array {
                    continue;
                }
                let d = dot(nrm, e.normal);
                if d > best.0 {
                    best = (d, k);
                }
            }
            best.1
        };
        for i in 0..self.ne {
            let e = &self.geom.envelope[i];
            let k = nearest_env(e.normal, false);
            x[l.envelope(i)] = s.x[lo.envelope(k)];
            if e.array {
                let a = self.arr_of_env[i];
                let k = nearest_env(e.normal, true);
                let b = other.arr_of_env[k];
                for (dst, src) in l.array_chain(a).into_iter().zip(lo.array_chain(b)) {
                    x[dst] = s.x[src];
                }
            }
        }
        let tm = if other.nm > 0 {
            (0..other.nm).map(|j| s.x[lo.membrane(j)]).sum::<f64>() / other.nm as f64
        } else {
            s.x[lo.t_gas()]
        };
        for j in 0..self.nm {
            x[l.membrane(j)] = tm;
        }
        for (dst, src) in
            [(l.t_gas(), lo.t_gas()), (l.t_ballonet(), lo.t_ballonet()), (l.m_ballonet(), lo.m_ballonet())]
        {
            x[dst] = s.x[src];
        }
        State::new(x, s.empty)
    }
}

/// A model with the membrane placed at the initial equilibrium ballonet volume (5.2.4.3), and that
/// equilibrium: builds with an ideal-gas estimate, solves, rebuilds once with the equilibrium
/// ballonet volume (unless `membrane_volume` fixes it) and solves again. The builds and searches
/// together stay within `cfg.solver.equilibrium_work_limit` (`ThermalError::EquilibriumWorkBound`).
pub fn build_at_equilibrium(cfg: &Config, inp: &Inputs) -> Result<(Model, State, Workspace), ThermalError> {
    let (model, s, ws) = build_at_equilibrium_reusing(cfg, inp, None)?;
    // No model was offered for reuse, so this one is not shared with anyone.
    let model = Arc::try_unwrap(model).unwrap_or_else(|shared| (*shared).clone());
    Ok((model, s, ws))
}

/// As [`build_at_equilibrium`], starting from `previous` (a model built earlier, e.g. for the
/// previous inputs of an importer's initialisation sweeps) instead of a new mesh when it was built
/// for the same configuration and the equilibrium it gives needs a ballonet volume within the
/// tolerance at which a mesh is rebuilt anyway (0.5 % of the envelope volume) — the acceptance
/// test `build_at_equilibrium` applies to its own first mesh. The mesh depends only on the
/// configuration and that volume, not on the Sun or the air, so a sweep that changes only the
/// radiation inputs (the usual case) costs one equilibrium instead of two view-factor builds.
/// Without `previous` (or when it does not qualify) the result is exactly `build_at_equilibrium`'s.
/// The work of the attempt with `previous`, the builds and the searches together stays within
/// `cfg.solver.equilibrium_work_limit`.
pub fn build_at_equilibrium_reusing(
    cfg: &Config,
    inp: &Inputs,
    previous: Option<&Arc<Model>>,
) -> Result<(Arc<Model>, State, Workspace), ThermalError> {
    let limit = cfg.solver.equilibrium_work_limit.unwrap_or(f64::INFINITY);
    let va = 4.0 / 3.0 * PI * cfg.radius.powi(3);
    let rebuild_tolerance = 0.005 * va;
    let fixed = cfg.membrane_volume > 0.0;
    let consistent = |m: &Model, s: &State| {
        fixed
            || (m.outputs(inp, s).ballonet_volume.max(cfg.min_membrane_fraction * va) - m.geom.ballonet_volume()).abs()
                <= rebuild_tolerance
    };
    let mut spent = 0.0;
    if let Some(m) = previous.filter(|m| m.cfg == *cfg && (!fixed || m.membrane_vb == cfg.membrane_volume)) {
        let mut ws = Workspace::default();
        match m.with_work_limit(&mut ws, limit, |ws| m.equilibrium(ws, inp, None)) {
            Ok(s) if consistent(m, &s) => return Ok((Arc::clone(m), s, ws)),
            Err(e @ ThermalError::EquilibriumWorkBound { .. }) => return Err(e),
            _ => {}
        }
        spent += m.work_done(&ws);
    }
    let vb0 = if fixed {
        cfg.membrane_volume
    } else {
        va - cfg.helium_mass * R_HE * inp.t_air / (inp.p_air + cfg.required_superpressure)
    };
    // out of work before a search: nothing converged yet (the uniform start at T_air)
    let out_of_work = |elements: usize| ThermalError::EquilibriumWorkBound {
        limit,
        elements,
        dt: 0.0,
        change: f64::NAN,
        t_gas: inp.t_air,
        m_ballonet: 0.0,
    };
    let mut model = Model::new(cfg, vb0);
    spent += model.build_cost();
    if spent >= limit {
        return Err(out_of_work(model.ne + model.nm));
    }
    let mut ws = Workspace::default();
    let mut s = model.with_work_limit(&mut ws, limit - spent, |ws| model.equilibrium(ws, inp, None))?;
    spent += model.work_done(&ws);
    if !consistent(&model, &s) {
        // the rebuilt mesh has the same element counts as this one
        if spent + model.build_cost() >= limit {
            return Err(out_of_work(model.ne + model.nm));
        }
        let vb = model.outputs(inp, &s).ballonet_volume;
        let m2 = Model::new(cfg, vb);
        spent += m2.build_cost();
        let guess = m2.map_state(&model, &s);
        ws = Workspace::default();
        s = match m2.with_work_limit(&mut ws, limit - spent, |ws| m2.equilibrium(ws, inp, Some(&guess))) {
            Ok(v) => v,
            Err(e @ ThermalError::EquilibriumWorkBound { .. }) => return Err(e),
            Err(_) => {
                spent += m2.work_done(&ws);
                ws = Workspace::default();
                m2.with_work_limit(&mut ws, limit - spent, |ws| m2.equilibrium(ws, inp, None))?
            }
        };
        model = m2;
    }
    Ok((Arc::new(model), s, ws))
}
