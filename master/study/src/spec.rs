//! The study file: a TOML description of a system, its run options, fixed parameters, factors,
//! metrics, optional time series and an optional search.

use super::metrics::{MetricSet, Window};
use super::scenario::EventSpec;
use anyhow::{bail, Context, Result};
use serde::Deserialize;
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

/// A parsed study file, paths resolved against the file's folder.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySpec {
    /// Name of the study (default: the file stem).
    #[serde(default)]
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub system: SystemSpec,
    /// Fixed parameters `"Component.variable" = value` applied to every case (after the system's
    /// own parameter bindings, before the factors).
    #[serde(default)]
    pub parameters: BTreeMap<String, toml::Value>,
    /// Factors, in the order their columns appear in the results.
    #[serde(default, rename = "factor")]
    pub factors: Vec<FactorSpec>,
    /// How the factor values are combined into cases.
    #[serde(default)]
    pub design: DesignSpec,
    /// Metrics: `name = "expression"` or `name = { expr = "...", unit = "kWh", from = t0, to = t1 }`,
    /// in file order.
    #[serde(default, deserialize_with = "ordered_metrics")]
    pub metrics: Metrics,
    #[serde(default)]
    pub timeseries: Option<TimeseriesSpec>,
    #[serde(default)]
    pub search: Option<SearchSpec>,
    /// A scenario file (relative to the study file) whose events apply in every case, before
    /// the `[[event]]` tables of the study file itself.
    #[serde(default)]
    pub scenario: Option<PathBuf>,
    /// Scenario events applied in every case (`[[event]]` tables, as in a scenario file).
    #[serde(default, rename = "event")]
    pub events: Vec<EventSpec>,
    /// Per-case wall-clock limit (s); a case running longer is recorded as failed.
    #[serde(default)]
    pub timeout: Option<f64>,
    /// Folder of the study file (paths in it are relative to it).
    #[serde(skip)]
    pub base_dir: PathBuf,
    /// The study file's text, stored with the results.
    #[serde(skip)]
    pub source_text: String,
    #[serde(skip)]
    pub source_path: PathBuf,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemSpec {
    /// `.ssd` or `.ssp`, relative to the study file.
    pub path: PathBuf,
    /// Folder of the FMUs an `.ssd` names, relative to the study file (default:
    /// `$AEROSTAT_FMU_DIR`, else the `target/fmu` found by walking up from the study file).
    #[serde(default)]
    pub fmu_dir: Option<PathBuf>,
    pub start: Option<f64>,
    pub stop: Option<f64>,
    pub step: f64,
    #[serde(default = "default_algorithm")]
    pub algorithm: String,
    /// Communication step of single components (s), multiples of `step`.
    #[serde(default)]
    pub component_steps: BTreeMap<String, f64>,
    /// Metrics (and time series unless they give their own) see the outputs every this many
    /// seconds (default: every step). Integrals use the trapezium rule over these samples.
    #[serde(default)]
    pub output_interval: Option<f64>,
}

/// Metrics in the order of the study file.
#[derive(Clone, Debug, Default)]
pub struct Metrics(pub Vec<(String, MetricSpec)>);

impl Metrics {
    pub fn len(&self) -> usize {
        self.0.len()
    }
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
    pub fn contains_key(&self, k: &str) -> bool {
        self.0.iter().any(|(n, _)| n == k)
    }
    pub fn keys(&self) -> impl Iterator<Item = &String> {
        self.0.iter().map(|(n, _)| n)
    }
}

impl std::ops::Index<&String> for Metrics {
    type Output = MetricSpec;
    fn index(&self, k: &String) -> &MetricSpec {
        &self.0.iter().find(|(n, _)| n == k).expect("known metric").1
    }
}

fn ordered_metrics<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Metrics, D::Error> {
    // `toml::Table` keeps the file's order (the `preserve_order` feature).
    let t = toml::Table::deserialize(d)?;
    let mut out = Vec::new();
    for (k, v) in t {
        let m = MetricSpec::from_value(&k, v).map_err(serde::de::Error::custom)?;
        out.push((k, m));
    }
    Ok(Metrics(out))
}

fn default_algorithm() -> String {
    "gauss-seidel".into()
}

/// A metric: an expression, its unit for the table's documentation, and an optional time
/// window (s) applied to every aggregation of the expression that does not give its own.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MetricSpec {
    pub expr: String,
    pub unit: String,
    pub description: String,
    /// Window start (s): `from = t0` of the metric's table.
    pub from: Option<f64>,
    /// Window end (s): `to = t1` of the metric's table.
    pub to: Option<f64>,
}

/// The keys a metric's table may hold (`name = { expr = "...", ... }`).
pub const METRIC_KEYS: &str = "expr, unit, description, from, to";

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MetricTable {
    expr: String,
    #[serde(default)]
    unit: String,
    #[serde(default)]
    description: String,
    #[serde(default)]
    from: Option<f64>,
    #[serde(default)]
    to: Option<f64>,
}

impl MetricSpec {
    /// Reads `name = "expression"` or `name = { expr = "...", unit = "...", from = t0, to = t1 }`,
    /// refusing any other key with its name.
    fn from_value(name: &str, v: toml::Value) -> Result<MetricSpec, String> {
        match v {
            toml::Value::String(expr) => Ok(MetricSpec { expr, ..Default::default() }),
            toml::Value::Table(t) => {
                if let Some(k) = t.keys().find(|k| !METRIC_KEYS.split(", ").any(|a| a == k.as_str())) {
                    return Err(format!(
                        "unknown key `{k}` in metric `{name}` (a metric's table takes {METRIC_KEYS}; a \
                         window is `from = t0, to = t1` in seconds, or inside the expression, e.g. \
                         mean(x, from = t0, to = t1))"
                    ));
                }
                let m: MetricTable = toml::Value::Table(t).try_into().map_err(|e| format!("metric `{name}`: {e}"))?;
                Ok(MetricSpec { expr: m.expr, unit: m.unit, description: m.description, from: m.from, to: m.to })
            }
            other => Err(format!(
                "metric `{name}`: expected an expression (a string) or a table {{ expr = \"...\", unit = \"...\" }}, \
                 found a {}",
                other.type_str()
            )),
        }
    }
    pub fn expr(&self) -> &str {
        &self.expr
    }
    pub fn unit(&self) -> &str {
        &self.unit
    }
    /// The metric's window, `[from, to]` in seconds (unbounded ends where not given).
    pub fn window(&self) -> Window {
        Window { from: self.from.unwrap_or(f64::NEG_INFINITY), to: self.to.unwrap_or(f64::INFINITY) }
    }
}

/// One factor: its column name, what it sets, and where its values come from (exactly one of
/// `values`, `range`, `linspace`, `distribution`, `day_of_year`, `bounds` for a search).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FactorSpec {
    pub name: String,
    /// Variables set to the factor's value (default: `name`, if it is `Component.variable`).
    #[serde(default)]
    pub set: Option<OneOrMany>,
    /// The value set is `value * scale + offset` (e.g. degrees in the table, radians in the FMU).
    #[serde(default = "one")]
    pub scale: f64,
    #[serde(default)]
    pub offset: f64,
    #[serde(default)]
    pub values: Option<Vec<f64>>,
    /// `[start, stop, step]`, stop included when it falls on a step.
    #[serde(default)]
    pub range: Option<[f64; 3]>,
    /// `[start, stop, count]`.
    #[serde(default)]
    pub linspace: Option<[f64; 3]>,
    #[serde(default)]
    pub distribution: Option<Distribution>,
    /// Days of the year (1-based) of `year`; sets `<component>.start_year/month/day` (and
    /// `start_hour/minute/second` to 0) of the Atmosphere.
    #[serde(default)]
    pub day_of_year: Option<DaySpec>,
    /// Search factor: `[low, high]`.
    #[serde(default)]
    pub bounds: Option<[f64; 2]>,
    /// Search factor: first value (default: the middle of the bounds).
    #[serde(default)]
    pub initial: Option<f64>,
    /// Search factor: first step (default: a tenth of the bounds' width).
    #[serde(default)]
    pub initial_step: Option<f64>,
    #[serde(default)]
    pub unit: String,
}

fn one() -> f64 {
    1.0
}

#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum OneOrMany {
    One(String),
    Many(Vec<String>),
}

impl OneOrMany {
    pub fn to_vec(&self) -> Vec<String> {
        match self {
            OneOrMany::One(s) => vec![s.clone()],
            OneOrMany::Many(v) => v.clone(),
        }
    }
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DaySpec {
    pub year: i32,
    /// Explicit days (default: every day of the year).
    #[serde(default)]
    pub days: Option<Vec<u32>>,
    /// First and last day, inclusive.
    #[serde(default)]
    pub range: Option<[u32; 2]>,
    #[serde(default = "default_atmosphere")]
    pub component: String,
}

fn default_atmosphere() -> String {
    "Atmosphere".into()
}

/// A random draw.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Distribution {
    Uniform {
        low: f64,
        high: f64,
    },
    Normal {
        mean: f64,
        std: f64,
    },
    /// `ln X ~ N(mu, sigma)`.
    Lognormal {
        mu: f64,
        sigma: f64,
    },
    Weibull {
        shape: f64,
        scale: f64,
    },
}

/// How the cases are formed from the factors.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignSpec {
    /// Groups of listed factors that vary together (same number of values) instead of
    /// in the full-factorial product.
    #[serde(default)]
    pub zip: Vec<Vec<String>>,
    /// Number of random draws (required when a factor has a `distribution`).
    #[serde(default)]
    pub samples: Option<usize>,
    /// `"random"` (independent draws) or `"latin-hypercube"`.
    #[serde(default)]
    pub sampling: Option<String>,
    /// Seed of the random draws and of the per-case seeds.
    #[serde(default)]
    pub seed: u64,
    /// Set to each case's seed (e.g. a turbulence seed parameter), if given.
    #[serde(default)]
    pub seed_parameter: Option<String>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeseriesSpec {
    /// Columns to write (`Component.variable`).
    pub variables: Vec<String>,
    /// Seconds between rows (default: the metric sampling).
    #[serde(default)]
    pub interval: Option<f64>,
    /// `"csv"` (default).
    #[serde(default)]
    pub format: Option<String>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SearchSpec {
    /// `"nelder-mead"`, `"pattern"` (compass search) or `"bisection"` (root of `metric - target`
    /// in one factor's bounds).
    pub method: String,
    /// Metric minimised, or whose root is sought.
    pub metric: String,
    /// A number, or an expression of numbers (e.g. `"2 * 317600 / (4 * 32.5)"`).
    #[serde(default)]
    pub target: Target,
    /// Stop when the simplex / step / bracket is smaller than this (in factor units).
    #[serde(default = "default_tol")]
    pub tolerance: f64,
    #[serde(default = "default_max_eval")]
    pub max_evaluations: usize,
    /// Pattern search: `"first"` (default: move to the first point that improves) or
    /// `"complete"` (evaluate all 2n points of a poll together, move to the best; thesis 4.8.1).
    #[serde(default)]
    pub poll: Option<String>,
    /// Complete poll: converged after this many consecutive halvings of the steps (4.8.1: 5).
    #[serde(default)]
    pub halvings: Option<usize>,
    /// Complete poll: stop after this many polls.
    #[serde(default)]
    pub max_iterations: Option<usize>,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum Target {
    Number(f64),
    Expr(String),
}

impl Default for Target {
    fn default() -> Self {
        Target::Number(0.0)
    }
}

impl Target {
    pub fn value(&self) -> Result<f64> {
        match self {
            Target::Number(x) => Ok(*x),
            Target::Expr(e) => {
                let m = MetricSet::compile(&[("target".into(), e.clone(), String::new())], &Default::default())?;
                let v = m.values()[0];
                if !v.is_finite() {
                    bail!("search.target `{e}` is not a finite number");
                }
                Ok(v)
            }
        }
    }
}

fn default_tol() -> f64 {
    1e-6
}
fn default_max_eval() -> usize {
    200
}

/// Where a TOML error is, as `in [table]: ` (the table header above it, and the inline table it is
/// written in, if any), so that an unknown key's message says where it was found.
fn toml_error_place(text: &str, e: &toml::de::Error) -> String {
    let Some(span) = e.span() else { return String::new() };
    let at = span.start.min(text.len());
    if !text.is_char_boundary(at) {
        return String::new();
    }
    let line_start = text[..at].rfind('\n').map(|i| i + 1).unwrap_or(0);
    let line_end = text[at..].find('\n').map(|i| at + i).unwrap_or(text.len());
    // The header of the error's line (a table's own error) or the last one above it.
    let header = text[..line_end]
        .lines()
        .rev()
        .map(str::trim)
        .map(|l| l.split('#').next().unwrap_or(l).trim())
        // (not a line of a multi-line array such as `["a", "b"]`)
        .find(|l| l.starts_with('[') && l.ends_with(']') && !l.contains(',') && !l.contains('"'))
        .map(str::to_string);
    let table = match header {
        Some(h) => format!("table {h}"),
        None => "the top level".to_string(),
    };
    // An inline table on the same line: `key = { ... }` at or before the error.
    let next = at + text[at..].chars().next().map_or(0, char::len_utf8);
    let upto = &text[line_start..next.min(line_end).max(line_start)];
    let inline = upto.rfind('{').and_then(|b| upto[..b].trim_end().strip_suffix('=')).map(|k| k.trim());
    match inline {
        Some(k) if !k.is_empty() => format!("in `{k} = {{ ... }}` of {table}: "),
        _ => format!("in {table}: "),
    }
}

impl StudySpec {
    pub fn from_file(path: &Path) -> Result<StudySpec> {
        let text = std::fs::read_to_string(path).with_context(|| format!("reading study file {}", path.display()))?;
        let mut s = Self::from_str(&text, path.parent().unwrap_or(Path::new(".")))
            .with_context(|| format!("study file {}", path.display()))?;
        if s.name.is_empty() {
            s.name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        }
        s.source_path = path.to_path_buf();
        Ok(s)
    }

    pub fn from_str(text: &str, base_dir: &Path) -> Result<StudySpec> {
        let mut s: StudySpec =
            toml::from_str(text).map_err(|e| anyhow::anyhow!("{}{e}", toml_error_place(text, &e)))?;
        s.base_dir = base_dir.to_path_buf();
        s.source_text = text.to_string();
        s.check()?;
        Ok(s)
    }

    fn check(&self) -> Result<()> {
        let mut names = std::collections::HashSet::new();
        for f in &self.factors {
            if !names.insert(f.name.as_str()) {
                bail!("factor `{}` is declared twice", f.name);
            }
            let sources = [
                f.values.is_some(),
                f.range.is_some(),
                f.linspace.is_some(),
                f.distribution.is_some(),
                f.day_of_year.is_some(),
                f.bounds.is_some(),
            ]
            .iter()
            .filter(|&&b| b)
            .count();
            if sources != 1 {
                bail!(
                    "factor `{}`: give exactly one of values, range, linspace, distribution, day_of_year, bounds",
                    f.name
                );
            }
            if f.set.is_none() && f.day_of_year.is_none() && !f.name.contains('.') {
                bail!("factor `{}`: say which variable it sets (`set = \"Component.variable\"`)", f.name);
            }
        }
        for (m, spec) in &self.metrics.0 {
            if names.contains(m.as_str()) {
                bail!("`{m}` is both a factor and a metric");
            }
            let w = spec.window();
            if w.from.is_nan() || w.to.is_nan() || w.from >= w.to {
                bail!("metric `{m}`: the window from = {} to = {} s is empty (from must be before to)", w.from, w.to);
            }
        }
        for g in &self.design.zip {
            for n in g {
                if !names.contains(n.as_str()) {
                    bail!("design.zip names unknown factor `{n}`");
                }
            }
        }
        if self.search.is_some() != self.factors.iter().any(|f| f.bounds.is_some()) {
            bail!("a [search] needs factors with `bounds`, and factors with `bounds` need a [search]");
        }
        if let Some(s) = &self.search {
            if !self.metrics.contains_key(&s.metric) {
                bail!("search.metric `{}` is not a metric", s.metric);
            }
        }
        if self.system.step.is_nan() || self.system.step <= 0.0 {
            bail!("system.step must be positive");
        }
        Ok(())
    }

    /// The system file, resolved.
    pub fn system_path(&self) -> PathBuf {
        self.base_dir.join(&self.system.path)
    }

    /// The FMU folder, resolved: `system.fmu_dir`, else `target/fmu` of the first ancestor of
    /// the study file that has one, else `target/fmu` in the current directory.
    pub fn fmu_dir(&self) -> PathBuf {
        if let Some(d) = &self.system.fmu_dir {
            return self.base_dir.join(d);
        }
        if let Ok(d) = std::env::var("AEROSTAT_FMU_DIR") {
            return PathBuf::from(d);
        }
        let base = std::fs::canonicalize(&self.base_dir).unwrap_or_else(|_| self.base_dir.clone());
        for a in base.ancestors() {
            let d = a.join("target").join("fmu");
            if d.is_dir() {
                return d;
            }
        }
        PathBuf::from("target/fmu")
    }

    /// Metric names in column order (the file's).
    pub fn metric_names(&self) -> Vec<String> {
        self.metrics.keys().cloned().collect()
    }
}

// The study's side of the metrics (the metrics module knows no study files).
impl MetricSet {
    /// The metrics of a study for one case's factor values.
    pub fn for_study(spec: &StudySpec, factor_values: &[f64]) -> Result<MetricSet> {
        let list: Vec<(String, String, String)> = spec
            .metric_names()
            .into_iter()
            .map(|n| {
                let m = &spec.metrics[&n];
                (n, m.expr().to_string(), m.unit().to_string())
            })
            .collect();
        let windows: Vec<Window> = spec.metrics.0.iter().map(|(_, m)| m.window()).collect();
        let factors: HashMap<String, f64> =
            spec.factors.iter().map(|f| f.name.clone()).zip(factor_values.iter().copied()).collect();
        MetricSet::compile_windowed(&list, &windows, &factors)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        format!("{:#}", StudySpec::from_str(text, Path::new(".")).unwrap_err())
    }

    #[test]
    fn errors_name_the_table_they_are_in() {
        let sys = "[system]\npath = \"a.ssd\"\nstep = 1.0\n";
        let e = err(&format!("{sys}[design]\n\"°\" = 1\n"));
        assert!(e.contains("in table [design]") && e.contains("unknown field `°`"), "{e}");
        let e = err(&format!(
            "{sys}[[factor]]\nname = \"A.x\"\ndistribution = {{ kind = \"normal\", mean = 0, std = 1, sd = 2 }}\n"
        ));
        assert!(e.contains("in `distribution = { ... }` of table [[factor]]") && e.contains("`sd`"), "{e}");
        let e = err(&format!("x = 1\n{sys}"));
        assert!(e.contains("in the top level") && e.contains("`x`"), "{e}");
        // A multi-line array's lines are not table headers.
        let e = err(&format!("{sys}[design]\nzip = [\n  [\"a\"]\n]\nsamplez = 3\n"));
        assert!(e.contains("in table [design]") && e.contains("`samplez`"), "{e}");
        let e = err(&format!("{sys}[metrics]\nm = {{ expr = \"max(A.x)\", window = [0, 1] }}\n"));
        assert!(e.contains("in table [metrics]") && e.contains("unknown key `window` in metric `m`"), "{e}");
        let e = err(&format!("{sys}[metrics]\nm = 3\n"));
        assert!(e.contains("metric `m`: expected an expression (a string) or a table"), "{e}");
    }
}
