//! The scenario at run time: the events of [`crate::scenario`] resolved against an instantiated
//! system (variables to value references and input ports, times to macro steps, conditions
//! compiled), fired at step boundaries by the execution.

use crate::coupled::CoupledSystem;
use crate::expr::{apply_function, parse, Ast, Op};
use crate::scenario::{Action, Event, FiredEvent, Trigger};
use crate::system::{set_value, LoadedSystem, Value};
use crate::time::to_ticks;
use anyhow::{anyhow, Result};
use model_description::{Causality, VarType, Variability};

/// A variable the scenario reads or writes.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Target {
    component: usize,
    vr: u32,
    ty: VarType,
}

/// A condition compiled against the system: names are indices into the probes.
#[derive(Clone, Debug)]
enum Cond {
    Num(f64),
    Time,
    Probe(usize),
    Neg(Box<Cond>),
    Bin(Op, Box<Cond>, Box<Cond>),
    Call(String, Vec<Cond>),
}

impl Cond {
    fn eval(&self, time: f64, probes: &[f64]) -> f64 {
        match self {
            Cond::Num(x) => *x,
            Cond::Time => time,
            Cond::Probe(i) => probes[*i],
            Cond::Neg(a) => -a.eval(time, probes),
            Cond::Bin(op, a, b) => op.apply(a.eval(time, probes), b.eval(time, probes)),
            Cond::Call(name, args) => {
                let v: Vec<f64> = args.iter().map(|a| a.eval(time, probes)).collect();
                // Names and arities were checked when compiling.
                apply_function(name, &v).and_then(|r| r.ok()).unwrap_or(f64::NAN)
            }
        }
    }
}

#[derive(Clone, Debug)]
enum Armed {
    AtStep(u64),
    When(Cond),
}

/// An event resolved against the instantiated system.
#[derive(Clone, Debug)]
struct Resolved {
    trigger: Armed,
    action: Action,
    target: Target,
    /// Position of the target in its component's input ports (override and clear).
    input_pos: usize,
    value: Option<Value>,
}

/// The events of one execution, resolved, with what has fired.
#[derive(Clone, Debug, Default)]
pub(crate) struct Scenario {
    specs: Vec<Event>,
    events: Vec<Resolved>,
    /// Step each event fired at.
    fired: Vec<Option<u64>>,
    log: Vec<FiredEvent>,
    probes: Vec<Target>,
    probe_values: Vec<f64>,
}

/// The error of event `e`: where it was written, the key and its value, and why.
fn refuse(e: &Event, key: &str, value: &str, why: impl std::fmt::Display) -> anyhow::Error {
    anyhow!("{}: {key} = {value:?}: {why}", e.origin)
}

fn resolve_name(sys: &LoadedSystem, name: &str) -> Result<(Target, Causality, Option<Variability>), String> {
    let (comp, var) = name.split_once('.').ok_or_else(|| format!("`{name}`: expected Component.variable"))?;
    let ci = sys.component_index(comp).ok_or_else(|| format!("no component `{comp}`"))?;
    let v = sys.interface(ci).variable(var).ok_or_else(|| format!("{comp} has no variable `{var}`"))?;
    let model = &sys.models[sys.structure.components[ci].model];
    Ok((Target { component: ci, vr: v.value_reference, ty: v.var_type }, v.causality, model.variability(var)))
}

impl Scenario {
    /// Resolves `events` against the loaded system and its instantiated ports; every problem is
    /// refused here, before the run, naming the event, the key and the value.
    pub(crate) fn resolve(events: &[Event], sys: &LoadedSystem, coupled: &mut CoupledSystem) -> Result<Scenario> {
        let mut sc = Scenario::default();
        let step_ticks = to_ticks(coupled.h);
        let start_ticks = to_ticks(coupled.start);
        for e in events {
            let (target, causality, variability) =
                resolve_name(sys, &e.variable).map_err(|why| refuse(e, "variable", &e.variable, why))?;
            if target.ty == VarType::String {
                return Err(refuse(e, "variable", &e.variable, "String variables cannot be changed by events"));
            }
            let connected = sys.structure.connections.iter().any(|c| c.to == target.component && c.to_vr == target.vr);
            match (causality, e.action) {
                (Causality::Input, Action::Set) if connected => {
                    return Err(refuse(
                        e,
                        "variable",
                        &e.variable,
                        "a connected input: a set would be overwritten at the next exchange; use action = \"override\"",
                    ));
                }
                (Causality::Input, Action::Override | Action::Clear) if !connected => {
                    return Err(refuse(
                        e,
                        "variable",
                        &e.variable,
                        format!("not a connected input: nothing to {}; use action = \"set\"", e.action.as_str()),
                    ));
                }
                (Causality::Input, _) => {}
                (Causality::Parameter, Action::Set) if variability == Some(Variability::Tunable) => {}
                (Causality::Parameter, Action::Set) => {
                    return Err(refuse(
                        e,
                        "variable",
                        &e.variable,
                        format!(
                            "a parameter of variability {}: only tunable parameters change during a run",
                            variability.map_or("unknown", |v| v.as_str())
                        ),
                    ));
                }
                (c, a) => {
                    return Err(refuse(
                        e,
                        "variable",
                        &e.variable,
                        format!("has causality {}: {} needs an input or a tunable parameter", c.as_str(), a.as_str()),
                    ))
                }
            }
            let value = match (e.action, &e.value) {
                (Action::Clear, None) => None,
                (Action::Clear, Some(v)) => return Err(refuse(e, "value", v, "a clear event takes no value")),
                (_, None) => return Err(refuse(e, "value", "", format!("{} needs a value", e.action.as_str()))),
                (_, Some(v)) => Some(Value::parse(target.ty, v).ok_or_else(|| {
                    refuse(e, "value", v, format!("not a valid {} value for {}", target.ty.as_str(), e.variable))
                })?),
            };
            let trigger = match &e.trigger {
                Trigger::At(t) => {
                    let k = match (to_ticks(*t), start_ticks, step_ticks) {
                        (Some(at), Some(s), Some(h)) if at >= s && h > 0 => ((at - s) + h - 1) / h,
                        _ => {
                            return Err(refuse(
                                e,
                                "at",
                                &t.to_string(),
                                format!("not a time within the run (from {} s)", coupled.start),
                            ))
                        }
                    };
                    if k as u64 >= coupled.total {
                        return Err(refuse(
                            e,
                            "at",
                            &t.to_string(),
                            format!("at or after the last step boundary before the stop time {} s", coupled.stop),
                        ));
                    }
                    Armed::AtStep(k as u64)
                }
                Trigger::When(text) => {
                    let ast = parse(text).map_err(|why| refuse(e, "when", text, why))?;
                    Armed::When(sc.compile(&ast, sys).map_err(|why| refuse(e, "when", text, why))?)
                }
            };
            let input_pos =
                if connected { coupled.slots[target.component].inputs.slot(target.ty, target.vr) } else { 0 };
            sc.events.push(Resolved { trigger, action: e.action, target, input_pos, value });
        }
        // A clear must follow an override of the same variable, or it clears nothing.
        for (i, e) in events.iter().enumerate() {
            if e.action == Action::Clear
                && !events[..i].iter().any(|o| o.action == Action::Override && o.variable == e.variable)
            {
                return Err(refuse(e, "variable", &e.variable, "no override event before this clear"));
            }
        }
        sc.specs = events.to_vec();
        sc.fired = vec![None; events.len()];
        sc.probe_values = vec![f64::NAN; sc.probes.len()];
        Ok(sc)
    }

    fn compile(&mut self, a: &Ast, sys: &LoadedSystem) -> Result<Cond, String> {
        Ok(match a {
            Ast::Num(x) => Cond::Num(*x),
            Ast::Name(n) if n == "time" => Cond::Time,
            Ast::Name(n) => {
                let (t, _, _) = resolve_name(sys, n)?;
                if t.ty == VarType::String {
                    return Err(format!("`{n}` is a String variable"));
                }
                let i = self.probes.iter().position(|p| *p == t).unwrap_or_else(|| {
                    self.probes.push(t);
                    self.probes.len() - 1
                });
                Cond::Probe(i)
            }
            Ast::Neg(x) => Cond::Neg(Box::new(self.compile(x, sys)?)),
            Ast::Bin(op, l, r) => Cond::Bin(*op, Box::new(self.compile(l, sys)?), Box::new(self.compile(r, sys)?)),
            Ast::Call { name, args, kwargs } => {
                if !kwargs.is_empty() {
                    return Err(format!("{name}(): a condition takes no keyword arguments"));
                }
                match apply_function(name, &vec![1.0; args.len()]) {
                    None => {
                        return Err(format!("unknown function `{name}` (a condition is point-wise: no aggregations)"))
                    }
                    Some(Err(why)) => return Err(why.to_string()),
                    Some(Ok(_)) => {}
                }
                let args = args.iter().map(|x| self.compile(x, sys)).collect::<Result<_, _>>()?;
                Cond::Call(name.clone(), args)
            }
        })
    }

    /// The events fired so far, in firing order.
    pub(crate) fn log(&self) -> &[FiredEvent] {
        &self.log
    }

    /// Fires the events due at the boundary before macro step `k`.
    pub(crate) fn fire(&mut self, sys: &mut CoupledSystem, k: u64) -> Result<()> {
        let time = sys.time_at(k);
        let mut probes_read = false;
        for i in 0..self.events.len() {
            if self.fired[i].is_some() {
                continue;
            }
            let due = match &self.events[i].trigger {
                Armed::AtStep(s) => *s == k,
                Armed::When(c) => {
                    if !probes_read {
                        read_probes(&self.probes, &mut self.probe_values, sys)?;
                        probes_read = true;
                    }
                    let v = c.eval(time, &self.probe_values);
                    v != 0.0 && !v.is_nan()
                }
            };
            if !due {
                continue;
            }
            let e = &self.events[i];
            let slot = &mut sys.slots[e.target.component];
            match (e.action, &e.value) {
                (Action::Set, Some(v)) => {
                    set_value(slot.component.as_mut(), e.target.vr, v)
                        .map_err(|err| anyhow!("event `{}` at t = {time} s: {err}", self.specs[i].name))?;
                }
                (Action::Override, Some(v)) => slot.set_override(e.target.ty, e.input_pos, Some(v)),
                _ => slot.set_override(e.target.ty, e.input_pos, None),
            }
            self.fired[i] = Some(k);
            let s = &self.specs[i];
            self.log.push(FiredEvent {
                index: i,
                name: s.name.clone(),
                action: s.action,
                variable: s.variable.clone(),
                value: s.value.clone(),
                step: k,
                time,
            });
        }
        Ok(())
    }
}

/// Reads the variables the conditions name, as f64.
fn read_probes(probes: &[Target], values: &mut [f64], sys: &mut CoupledSystem) -> Result<()> {
    for (p, out) in probes.iter().zip(values.iter_mut()) {
        let c = sys.slots[p.component].component.as_mut();
        *out = match p.ty {
            VarType::Real => {
                let mut v = [0.0];
                c.get_real(&[p.vr], &mut v)?;
                v[0]
            }
            VarType::Integer => {
                let mut v = [0];
                c.get_integer(&[p.vr], &mut v)?;
                v[0] as f64
            }
            _ => {
                let mut v = [false];
                c.get_boolean(&[p.vr], &mut v)?;
                v[0] as i32 as f64
            }
        };
    }
    Ok(())
}

impl Scenario {
    /// Back to the boundary before macro step `steps` (a restored state): the events fired there
    /// or later are armed again, and the overrides are those of the earlier events.
    pub(crate) fn rewind(&mut self, sys: &mut CoupledSystem, steps: u64) {
        for f in self.fired.iter_mut() {
            if f.is_some_and(|k| k >= steps) {
                *f = None;
            }
        }
        self.log.retain(|f| f.step < steps);
        for s in sys.slots.iter_mut() {
            s.overrides.clear();
        }
        for f in &self.log {
            let e = &self.events[f.index];
            let slot = &mut sys.slots[e.target.component];
            match e.action {
                Action::Override => slot.set_override(e.target.ty, e.input_pos, e.value.as_ref()),
                Action::Clear => slot.set_override(e.target.ty, e.input_pos, None),
                Action::Set => {}
            }
        }
    }
}
