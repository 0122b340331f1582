//! Metrics of a case, computed from its outputs as they are produced (nothing is stored but the
//! running state of each aggregation): `min`, `max`, `mean`, `initial`, `final`, `integral`,
//! `argmin`, `argmax`, `time_above`, `time_below`, `time_where`, `first_time`, `last_time`, each
//! optionally over a window (`from = t0`, `to = t1`, seconds: keywords of the call, or keys of the
//! metric's table in the study file for all its aggregations), combined with arithmetic.
//!
//! Between two samples a signal is taken as linear (the trapezium rule for `integral` and
//! `mean`; exact crossing times for `time_above`/`time_below` and for `first_time`/`last_time`
//! of a single comparison). A window cuts segments at its ends by the same linear
//! interpolation; point statistics (`min`, `max`, `arg*`, `initial`, `final`) use the samples
//! inside the window.

use super::observer::Observer;
use anyhow::{anyhow, bail, Result};
use cosim_core::expr::{apply_function, parse, Ast, Op};
use std::collections::HashMap;

/// A signal: a point-wise function of the outputs at one sample.
#[derive(Clone, Debug)]
enum Signal {
    Const(f64),
    Col(usize),
    Time,
    Neg(Box<Signal>),
    Bin(Op, Box<Signal>, Box<Signal>),
    Func(String, Vec<Signal>),
}

impl Signal {
    fn eval(&self, t: f64, v: &[f64]) -> f64 {
        match self {
            Signal::Const(x) => *x,
            Signal::Col(i) => v[*i],
            Signal::Time => t,
            Signal::Neg(a) => -a.eval(t, v),
            Signal::Bin(op, a, b) => op.apply(a.eval(t, v), b.eval(t, v)),
            Signal::Func(n, a) => {
                let x: Vec<f64> = a.iter().map(|s| s.eval(t, v)).collect();
                apply_function(n, &x).and_then(|r| r.ok()).unwrap_or(f64::NAN)
            }
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum AggKind {
    Min,
    Max,
    ArgMin,
    ArgMax,
    Mean,
    Initial,
    Final,
    Integral,
    /// Time where the signal (already `sig - thr` or `thr - sig`) is positive.
    TimePositive,
    /// Time where the condition holds (trapezium of the 0/1 indicator).
    TimeWhere,
    FirstTime,
    LastTime,
}

/// One aggregation's running state.
#[derive(Clone, Debug)]
struct Agg {
    kind: AggKind,
    signal: Signal,
    from: f64,
    to: f64,
    prev: Option<(f64, f64)>,
    acc: f64,
    acc_t: f64,
    span: f64,
    started: bool,
    /// `first_time`/`last_time` of a comparison: the signal is `lhs - rhs` signed so that the
    /// condition is `g > 0` (or `g >= 0`), and crossings are interpolated.
    crossing: Option<bool>,
}

impl Agg {
    fn reset(&mut self) {
        self.prev = None;
        self.started = false;
        self.span = 0.0;
        (self.acc, self.acc_t) = match self.kind {
            AggKind::Min | AggKind::ArgMin => (f64::INFINITY, f64::NAN),
            AggKind::Max | AggKind::ArgMax => (f64::NEG_INFINITY, f64::NAN),
            AggKind::Initial | AggKind::Final | AggKind::FirstTime | AggKind::LastTime => (f64::NAN, f64::NAN),
            _ => (0.0, f64::NAN),
        };
    }

    fn holds(&self, g: f64) -> bool {
        match self.crossing {
            Some(true) => g >= 0.0,
            Some(false) => g > 0.0,
            None => g != 0.0 && !g.is_nan(),
        }
    }

    fn sample(&mut self, t: f64, x: f64) {
        let prev = self.prev.replace((t, x));
        let inside = t >= self.from && t <= self.to;
        match self.kind {
            AggKind::Min | AggKind::ArgMin
                if inside && (x < self.acc || (self.acc_t.is_nan() && !x.is_nan() && x <= self.acc)) =>
            {
                self.acc = x;
                self.acc_t = t;
            }
            AggKind::Max | AggKind::ArgMax
                if inside && (x > self.acc || (self.acc_t.is_nan() && !x.is_nan() && x >= self.acc)) =>
            {
                self.acc = x;
                self.acc_t = t;
            }
            AggKind::Initial if inside && !self.started => {
                self.acc = x;
                self.started = true;
            }
            AggKind::Final if inside => self.acc = x,
            AggKind::FirstTime | AggKind::LastTime => {
                if !inside || !self.holds(x) {
                    return;
                }
                // Interpolated crossing inside the window when the previous sample did not hold.
                let mut tc = t;
                if let (Some(true) | Some(false), Some((t0, g0))) = (self.crossing, prev) {
                    if !self.holds(g0) && x != g0 {
                        tc = (t0 + (t - t0) * (0.0 - g0) / (x - g0)).max(self.from);
                    }
                }
                if self.kind == AggKind::LastTime || self.acc.is_nan() {
                    if self.kind == AggKind::FirstTime {
                        self.acc = tc;
                    } else {
                        // The condition held at t: the last time it is seen to hold.
                        self.acc = t;
                    }
                }
            }
            AggKind::Mean | AggKind::Integral | AggKind::TimePositive | AggKind::TimeWhere => {
                let Some((t0, x0)) = prev else {
                    if inside && self.kind == AggKind::Mean {
                        self.acc_t = x; // a single sample's mean is its value
                    }
                    return;
                };
                let (a, b) = (t0.max(self.from), t.min(self.to));
                if b <= a {
                    return;
                }
                let lerp = |s: f64| if t == t0 { x } else { x0 + (x - x0) * (s - t0) / (t - t0) };
                let (xa, xb, dt) = (lerp(a), lerp(b), b - a);
                self.span += dt;
                self.acc += match self.kind {
                    AggKind::Mean | AggKind::Integral => 0.5 * (xa + xb) * dt,
                    AggKind::TimePositive => {
                        if xa > 0.0 && xb > 0.0 {
                            dt
                        } else if xa <= 0.0 && xb <= 0.0 {
                            0.0
                        } else if xa > 0.0 {
                            dt * xa / (xa - xb)
                        } else {
                            dt * xb / (xb - xa)
                        }
                    }
                    _ => 0.5 * ((self.holds(xa) as i32 + self.holds(xb) as i32) as f64) * dt,
                };
            }
            _ => {}
        }
    }

    fn value(&self) -> f64 {
        match self.kind {
            AggKind::Min | AggKind::Max => {
                if self.acc_t.is_nan() {
                    f64::NAN
                } else {
                    self.acc
                }
            }
            AggKind::ArgMin | AggKind::ArgMax => self.acc_t,
            AggKind::Mean => {
                if self.span > 0.0 {
                    self.acc / self.span
                } else {
                    self.acc_t
                }
            }
            _ => self.acc,
        }
    }
}

/// A metric expression over aggregations, factors and other metrics.
#[derive(Clone, Debug)]
enum MExpr {
    Const(f64),
    Agg(usize),
    Metric(usize),
    Neg(Box<MExpr>),
    Bin(Op, Box<MExpr>, Box<MExpr>),
    Func(String, Vec<MExpr>),
}

/// A time window `[from, to]` in seconds; infinite ends are unbounded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Window {
    pub from: f64,
    pub to: f64,
}

impl Default for Window {
    fn default() -> Self {
        Window { from: f64::NEG_INFINITY, to: f64::INFINITY }
    }
}

/// The compiled metrics of a study: which columns they read and how to combine them.
#[derive(Clone, Debug)]
pub struct MetricSet {
    pub names: Vec<String>,
    pub units: Vec<String>,
    exprs: Vec<MExpr>,
    aggs: Vec<Agg>,
    /// Evaluation order (dependencies first).
    order: Vec<usize>,
    /// Column names the metrics read, and their index in the run's columns once known.
    pub needed: Vec<String>,
    col_map: Vec<usize>,
    columns_bound: bool,
    row: Vec<f64>,
}

struct Compiler<'a> {
    metric_index: &'a HashMap<String, usize>,
    factors: &'a HashMap<String, f64>,
    needed: Vec<String>,
    aggs: Vec<Agg>,
    /// Window of the metric being compiled: the default of its aggregations.
    window: Window,
}

impl Compiler<'_> {
    fn col(&mut self, name: &str) -> usize {
        match self.needed.iter().position(|n| n == name) {
            Some(i) => i,
            None => {
                self.needed.push(name.to_string());
                self.needed.len() - 1
            }
        }
    }

    fn constant(&self, a: &Ast) -> Result<f64> {
        Ok(match a {
            Ast::Num(x) => *x,
            Ast::Neg(e) => -self.constant(e)?,
            Ast::Bin(op, l, r) => op.apply(self.constant(l)?, self.constant(r)?),
            Ast::Name(n) => *self.factors.get(n).ok_or_else(|| anyhow!("`{n}` is not a number or factor"))?,
            Ast::Call { name, args, .. } => {
                let v = args.iter().map(|a| self.constant(a)).collect::<Result<Vec<_>>>()?;
                apply_function(name, &v).ok_or_else(|| anyhow!("unknown function {name}()"))??
            }
        })
    }

    fn signal(&mut self, a: &Ast) -> Result<Signal> {
        Ok(match a {
            Ast::Num(x) => Signal::Const(*x),
            Ast::Name(n) if n == "time" => Signal::Time,
            Ast::Name(n) if n.contains('.') => Signal::Col(self.col(n)),
            Ast::Name(n) => Signal::Const(
                *self
                    .factors
                    .get(n)
                    .ok_or_else(|| anyhow!("`{n}`: not an output (Component.variable), `time` or a factor"))?,
            ),
            Ast::Neg(e) => Signal::Neg(Box::new(self.signal(e)?)),
            Ast::Bin(op, l, r) => Signal::Bin(*op, Box::new(self.signal(l)?), Box::new(self.signal(r)?)),
            Ast::Call { name, args, kwargs } => {
                if apply_function(name, &vec![0.0; args.len()]).is_none() {
                    bail!("{name}(): not a point-wise function (aggregations cannot be nested)");
                }
                if !kwargs.is_empty() {
                    bail!("{name}() takes no keyword arguments");
                }
                Signal::Func(name.clone(), args.iter().map(|a| self.signal(a)).collect::<Result<_>>()?)
            }
        })
    }

    fn metric(&mut self, a: &Ast, deps: &mut Vec<usize>) -> Result<MExpr> {
        Ok(match a {
            Ast::Num(x) => MExpr::Const(*x),
            Ast::Name(n) => {
                if let Some(&i) = self.metric_index.get(n) {
                    deps.push(i);
                    MExpr::Metric(i)
                } else if let Some(&x) = self.factors.get(n) {
                    MExpr::Const(x)
                } else {
                    bail!("`{n}`: not a metric or factor (outputs are read through an aggregation such as max({n}))")
                }
            }
            Ast::Neg(e) => MExpr::Neg(Box::new(self.metric(e, deps)?)),
            Ast::Bin(op, l, r) => MExpr::Bin(*op, Box::new(self.metric(l, deps)?), Box::new(self.metric(r, deps)?)),
            Ast::Call { name, args, kwargs } => {
                let kind = match name.as_str() {
                    "min" => Some(AggKind::Min),
                    "max" => Some(AggKind::Max),
                    "argmin" => Some(AggKind::ArgMin),
                    "argmax" => Some(AggKind::ArgMax),
                    "mean" => Some(AggKind::Mean),
                    "initial" => Some(AggKind::Initial),
                    "final" => Some(AggKind::Final),
                    "integral" => Some(AggKind::Integral),
                    "time_above" | "time_below" => Some(AggKind::TimePositive),
                    "time_where" => Some(AggKind::TimeWhere),
                    "first_time" => Some(AggKind::FirstTime),
                    "last_time" => Some(AggKind::LastTime),
                    _ => None,
                };
                let Some(kind) = kind else {
                    if apply_function(name, &vec![0.0; args.len()]).is_none() {
                        bail!("unknown function {name}()");
                    }
                    let a = args.iter().map(|x| self.metric(x, deps)).collect::<Result<_>>()?;
                    return Ok(MExpr::Func(name.clone(), a));
                };
                let want = if kind == AggKind::TimePositive { 2 } else { 1 };
                if args.len() != want {
                    bail!("{name}() takes {want} positional argument(s)");
                }
                let (mut from, mut to) = (self.window.from, self.window.to);
                for (k, v) in kwargs {
                    match k.as_str() {
                        "from" => from = self.constant(v)?,
                        "to" => to = self.constant(v)?,
                        _ => bail!("{name}(): unknown keyword `{k}` (from, to)"),
                    }
                }
                if from.is_nan() || to.is_nan() || from >= to {
                    bail!("{name}(): the window from = {from} to = {to} s is empty (from must be before to)");
                }
                let mut crossing = None;
                let signal = match (kind, name.as_str()) {
                    (AggKind::TimePositive, n) => {
                        let s = self.signal(&args[0])?;
                        let thr = self.signal(&args[1])?;
                        if n == "time_above" {
                            Signal::Bin(Op::Sub, Box::new(s), Box::new(thr))
                        } else {
                            Signal::Bin(Op::Sub, Box::new(thr), Box::new(s))
                        }
                    }
                    (AggKind::FirstTime | AggKind::LastTime, _) => match &args[0] {
                        Ast::Bin(op, l, r) if op.is_comparison() => {
                            let (l, r) = (self.signal(l)?, self.signal(r)?);
                            crossing = Some(matches!(op, Op::Ge | Op::Le));
                            match op {
                                Op::Gt | Op::Ge => Signal::Bin(Op::Sub, Box::new(l), Box::new(r)),
                                _ => Signal::Bin(Op::Sub, Box::new(r), Box::new(l)),
                            }
                        }
                        other => self.signal(other)?,
                    },
                    _ => self.signal(&args[0])?,
                };
                let mut agg = Agg {
                    kind,
                    signal,
                    from,
                    to,
                    prev: None,
                    acc: 0.0,
                    acc_t: 0.0,
                    span: 0.0,
                    started: false,
                    crossing,
                };
                agg.reset();
                self.aggs.push(agg);
                MExpr::Agg(self.aggs.len() - 1)
            }
        })
    }
}

fn eval_m(e: &MExpr, aggs: &[f64], metrics: &[f64]) -> f64 {
    match e {
        MExpr::Const(x) => *x,
        MExpr::Agg(i) => aggs[*i],
        MExpr::Metric(i) => metrics[*i],
        MExpr::Neg(a) => -eval_m(a, aggs, metrics),
        MExpr::Bin(op, a, b) => op.apply(eval_m(a, aggs, metrics), eval_m(b, aggs, metrics)),
        MExpr::Func(n, a) => {
            let x: Vec<f64> = a.iter().map(|s| eval_m(s, aggs, metrics)).collect();
            apply_function(n, &x).and_then(|r| r.ok()).unwrap_or(f64::NAN)
        }
    }
}

impl MetricSet {
    /// Compiles `(name, expression, unit)` metrics; `factors` are the case's factor values
    /// (usable as constants in expressions).
    pub fn compile(metrics: &[(String, String, String)], factors: &HashMap<String, f64>) -> Result<MetricSet> {
        Self::compile_windowed(metrics, &vec![Window::default(); metrics.len()], factors)
    }

    /// As [`Self::compile`], each metric's aggregations over `windows[i]` unless they give
    /// their own `from`/`to`.
    pub fn compile_windowed(
        metrics: &[(String, String, String)],
        windows: &[Window],
        factors: &HashMap<String, f64>,
    ) -> Result<MetricSet> {
        let metric_index: HashMap<String, usize> = metrics.iter().enumerate().map(|(i, m)| (m.0.clone(), i)).collect();
        let mut c = Compiler {
            metric_index: &metric_index,
            factors,
            needed: Vec::new(),
            aggs: Vec::new(),
            window: Window::default(),
        };
        let mut exprs = Vec::new();
        let mut deps = Vec::new();
        for ((name, text, _), window) in metrics.iter().zip(windows) {
            c.window = *window;
            let ast = parse(text).map_err(|e| anyhow!("metric `{name}`: {e}"))?;
            let mut d = Vec::new();
            exprs.push(c.metric(&ast, &mut d).map_err(|e| anyhow!("metric `{name}` = `{text}`: {e}"))?);
            deps.push(d);
        }
        // Dependencies first (depth-first), cycles rejected.
        let n = metrics.len();
        let mut state = vec![0u8; n];
        let mut order = Vec::with_capacity(n);
        fn visit(
            i: usize,
            deps: &[Vec<usize>],
            state: &mut [u8],
            order: &mut Vec<usize>,
            names: &[(String, String, String)],
        ) -> Result<()> {
            match state[i] {
                2 => return Ok(()),
                1 => bail!("metric `{}` depends on itself", names[i].0),
                _ => {}
            }
            state[i] = 1;
            for &d in &deps[i] {
                visit(d, deps, state, order, names)?;
            }
            state[i] = 2;
            order.push(i);
            Ok(())
        }
        for i in 0..n {
            visit(i, &deps, &mut state, &mut order, metrics)?;
        }
        Ok(MetricSet {
            names: metrics.iter().map(|m| m.0.clone()).collect(),
            units: metrics.iter().map(|m| m.2.clone()).collect(),
            exprs,
            aggs: c.aggs,
            order,
            needed: c.needed,
            col_map: Vec::new(),
            columns_bound: false,
            row: Vec::new(),
        })
    }

    /// Binds the metrics to a run's columns (names without `time`).
    pub fn bind(&mut self, columns: &[String]) -> Result<()> {
        self.col_map = self
            .needed
            .iter()
            .map(|n| {
                columns
                    .iter()
                    .position(|c| c == n)
                    .ok_or_else(|| anyhow!("metrics read `{n}`, which is not an output of the system"))
            })
            .collect::<Result<_>>()?;
        self.columns_bound = true;
        for a in &mut self.aggs {
            a.reset();
        }
        Ok(())
    }

    /// Feeds one sample (values in the run's column order).
    pub fn sample(&mut self, t: f64, values: &[f64]) {
        self.row.clear();
        self.row.extend(self.col_map.iter().map(|&i| values[i]));
        for a in &mut self.aggs {
            let x = a.signal.eval(t, &self.row);
            a.sample(t, x);
        }
    }

    /// The metric values, in metric order.
    pub fn values(&self) -> Vec<f64> {
        let aggs: Vec<f64> = self.aggs.iter().map(Agg::value).collect();
        let mut m = vec![f64::NAN; self.exprs.len()];
        for &i in &self.order {
            m[i] = eval_m(&self.exprs[i], &aggs, &m);
        }
        m
    }
}

/// The metrics as an [`Observer`], with an optional wall-clock deadline (a case running past it
/// fails with a timeout message). The values are left in [`Self::result`] when the run finishes.
pub struct MetricObserver {
    metrics: MetricSet,
    every: u64,
    deadline: Option<(std::time::Instant, f64)>,
    last_step: u64,
    pub result: std::sync::Arc<std::sync::Mutex<Option<Vec<f64>>>>,
}

impl MetricObserver {
    pub fn new(metrics: MetricSet, every: u64, timeout_s: Option<f64>) -> Self {
        let deadline = timeout_s.map(|s| (std::time::Instant::now() + std::time::Duration::from_secs_f64(s), s));
        MetricObserver { metrics, every: every.max(1), deadline, last_step: 0, result: Default::default() }
    }
}

impl Observer for MetricObserver {
    fn initialized(&mut self, columns: &[String], time: f64, values: &[f64]) -> Result<()> {
        self.metrics.bind(columns)?;
        self.metrics.sample(time, values);
        Ok(())
    }
    fn step_complete(&mut self, step: u64, time: f64, values: &[f64]) -> Result<()> {
        if step <= self.last_step {
            return Ok(()); // the same step seen twice
        }
        self.last_step = step;
        self.metrics.sample(time, values);
        if let Some((d, s)) = self.deadline {
            if std::time::Instant::now() > d {
                bail!("timeout: the case ran longer than {s} s (wall clock) and was stopped at t = {time} s");
            }
        }
        Ok(())
    }
    fn finished(&mut self, _time: f64) -> Result<()> {
        *self.result.lock().map_err(|_| anyhow!("metrics lock poisoned"))? = Some(self.metrics.values());
        Ok(())
    }
    fn interval(&self) -> u64 {
        self.every
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(exprs: &[(&str, &str)], f: impl Fn(f64) -> Vec<f64>, cols: &[&str], t_end: f64, n: usize) -> Vec<f64> {
        let list: Vec<(String, String, String)> =
            exprs.iter().map(|(a, b)| (a.to_string(), b.to_string(), String::new())).collect();
        let mut m = MetricSet::compile(&list, &HashMap::from([("k".to_string(), 2.0)])).unwrap();
        let cols: Vec<String> = cols.iter().map(|s| s.to_string()).collect();
        m.bind(&cols).unwrap();
        for i in 0..=n {
            let t = t_end * i as f64 / n as f64;
            m.sample(t, &f(t));
        }
        m.values()
    }

    #[test]
    fn integral_mean_min_max_of_known_signals() {
        // x = t on [0, 10]: integral 50 exactly (linear: the trapezium rule is exact).
        let v = run(
            &[
                ("i", "integral(A.x)"),
                ("m", "mean(A.x)"),
                ("lo", "min(A.x)"),
                ("hi", "max(A.x)"),
                ("f", "final(A.x)"),
                ("w", "integral(A.x, from = 2, to = 4.5)"),
            ],
            |t| vec![t],
            &["A.x"],
            10.0,
            7,
        );
        assert!((v[0] - 50.0).abs() < 1e-12, "{v:?}");
        assert!((v[1] - 5.0).abs() < 1e-12);
        assert_eq!(v[2], 0.0);
        assert_eq!(v[3], 10.0);
        assert_eq!(v[4], 10.0);
        // ∫_2^4.5 t dt = (4.5² - 2²)/2 = 8.125, window edges between samples.
        assert!((v[5] - 8.125).abs() < 1e-12, "{}", v[5]);
        // sin over a period: ∫_0^π sin = 2, trapezium error ~ π³/(12 n²).
        let n = 2000;
        let v =
            run(&[("i", "integral(A.y)"), ("t", "argmax(A.y)")], |t| vec![t.sin()], &["A.y"], std::f64::consts::PI, n);
        // Trapezium error (h²/12)(f'(π) - f'(0)) = -h²/6 to leading order.
        let h = std::f64::consts::PI / n as f64;
        let err = v[0] - 2.0;
        assert!((err / (-h * h / 6.0) - 1.0).abs() < 1e-3, "{} vs 2 (expected error {})", v[0], -h * h / 6.0);
        assert!((v[1] - std::f64::consts::FRAC_PI_2).abs() < std::f64::consts::PI / n as f64);
    }

    #[test]
    fn a_metric_window_applies_to_every_aggregation_without_its_own() {
        // x = t on [0, 10], 7 samples: windows cut between samples.
        let list: Vec<(String, String, String)> = [
            ("w", "integral(A.x)"),
            ("m", "mean(A.x) * 2"),
            ("own", "integral(A.x, from = 0) + max(A.x)"),
            ("none", "integral(A.x)"),
        ]
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string(), String::new()))
        .collect();
        let w = Window { from: 2.0, to: 4.5 };
        let windows = [w, w, w, Window::default()];
        let mut m = MetricSet::compile_windowed(&list, &windows, &HashMap::new()).unwrap();
        m.bind(&["A.x".to_string()]).unwrap();
        for i in 0..=7 {
            let t = 10.0 * i as f64 / 7.0;
            m.sample(t, &[t]);
        }
        let v = m.values();
        // ∫_2^4.5 t dt = 8.125; the mean over the window is (2 + 4.5) / 2.
        assert!((v[0] - 8.125).abs() < 1e-12, "{v:?}");
        assert!((v[1] - 6.5).abs() < 1e-12, "{v:?}");
        // from = 0 in the call wins over the window's 2 (∫_0^4.5 t dt = 10.125); max keeps the
        // window: the largest sample inside [2, 4.5] is 30/7.
        assert!((v[2] - (10.125 + 30.0 / 7.0)).abs() < 1e-12, "{v:?}");
        assert!((v[3] - 50.0).abs() < 1e-12, "{v:?}");
        let empty = MetricSet::compile_windowed(&list[..1], &[Window { from: 5.0, to: 5.0 }], &HashMap::new());
        assert!(empty.unwrap_err().to_string().contains("is empty"));
    }

    #[test]
    fn time_above_below_and_first_time_interpolate_crossings() {
        // x = sin t on [0, 2π]: above 0.5 for t in (π/6, 5π/6): 2π/3; linear pieces make the
        // error O(h²).
        let n = 4000;
        let two_pi = 2.0 * std::f64::consts::PI;
        let v = run(
            &[
                ("above", "time_above(A.x, 0.5)"),
                ("below", "time_below(A.x, 0.5)"),
                ("first", "first_time(A.x > 0.5)"),
                ("last", "last_time(A.x > 0.5)"),
                ("never", "first_time(A.x > 2)"),
                ("where", "time_where(A.x > 0.5 && time > 1)"),
            ],
            |t| vec![t.sin()],
            &["A.x"],
            two_pi,
            n,
        );
        let h = two_pi / n as f64;
        assert!((v[0] - two_pi / 3.0).abs() < h * h, "{}", v[0]);
        assert!((v[0] + v[1] - two_pi).abs() < 1e-12);
        assert!((v[2] - std::f64::consts::PI / 6.0).abs() < h * h, "{}", v[2]);
        assert!((v[3] - 5.0 * std::f64::consts::PI / 6.0).abs() < h, "{}", v[3]);
        assert!(v[4].is_nan());
        assert!((v[5] - (5.0 * std::f64::consts::PI / 6.0 - 1.0)).abs() < 2.0 * h, "{}", v[5]);
    }

    #[test]
    fn arithmetic_on_metrics_factors_and_dependencies() {
        let v = run(
            &[
                ("kwh", "joules / 3.6e6"),
                ("joules", "integral(A.p)"),
                ("scaled", "k * max(abs(A.p - 5))"),
                ("ratio", "kwh / kwh"),
            ],
            |_| vec![1000.0],
            &["A.p"],
            3600.0,
            3,
        );
        assert!((v[1] - 3.6e6).abs() < 1e-6);
        assert!((v[0] - 1.0).abs() < 1e-15);
        assert_eq!(v[2], 2.0 * 995.0);
        assert_eq!(v[3], 1.0);
        let bad = |e: &str| {
            MetricSet::compile(
                &[("a".into(), e.into(), String::new()), ("b".into(), "a".into(), String::new())],
                &HashMap::new(),
            )
            .is_err()
        };
        assert!(bad("b + 1"), "cycle");
        assert!(bad("A.x"), "output outside an aggregation");
        assert!(bad("max(max(A.x))"), "nested aggregation");
        assert!(bad("foo(A.x)"));
        assert!(bad("max(A.x, at = 3)"));
    }

    #[test]
    fn unknown_column_is_reported_at_bind() {
        let mut m = MetricSet::compile(&[("a".into(), "max(B.y)".into(), String::new())], &HashMap::new()).unwrap();
        let e = m.bind(&["A.x".to_string()]).unwrap_err().to_string();
        assert!(e.contains("B.y"), "{e}");
    }
}
