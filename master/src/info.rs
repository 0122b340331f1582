//! `aerostat info FILE`: what an FMU, a system (.ssp/.ssd) or a study file holds, read with the
//! same parsers the master runs them with (fmpy's `info` is the model for the FMU part).

use aerostat_master::ssp::SystemSource;
use aerostat_master::study::spec::{Distribution, FactorSpec, StudySpec, Target};
use anyhow::{anyhow, bail, Context, Result};
use model_description::ParsedDescription;
use std::fmt::Write;
use std::io::Read;
use std::path::{Path, PathBuf};

/// The kind of file, by extension.
pub enum Kind {
    Fmu,
    System,
    Study,
}

pub fn kind(file: &Path) -> Result<Kind> {
    let ext = file.extension().map(|e| e.to_string_lossy().to_ascii_lowercase()).unwrap_or_default();
    Ok(match ext.as_str() {
        "fmu" => Kind::Fmu,
        "ssp" | "ssd" => Kind::System,
        "toml" => Kind::Study,
        _ => bail!("{}: not an .fmu, .ssp, .ssd or study file (.toml)", file.display()),
    })
}

/// The FMU folder for an .ssd: the argument, else `$AEROSTAT_FMU_DIR`, else `target/fmu`.
pub fn fmu_dir(arg: Option<&Path>) -> PathBuf {
    arg.map(Path::to_path_buf)
        .or_else(|| std::env::var_os("AEROSTAT_FMU_DIR").map(PathBuf::from))
        .unwrap_or_else(|| PathBuf::from("target/fmu"))
}

pub fn describe(file: &Path, fmu_dir_arg: Option<&Path>) -> Result<String> {
    match kind(file)? {
        Kind::Fmu => describe_fmu(file),
        Kind::System => describe_system(file, &fmu_dir(fmu_dir_arg)),
        Kind::Study => describe_study(file),
    }
}

/// The archive's `modelDescription.xml`, parsed, and the platforms under `binaries/`.
pub fn read_fmu(file: &Path) -> Result<(ParsedDescription, Vec<String>, Vec<String>)> {
    let f = std::fs::File::open(file).with_context(|| format!("{}: cannot open", file.display()))?;
    let mut zip = zip::ZipArchive::new(f).with_context(|| format!("{}: not a zip archive", file.display()))?;
    let entries: Vec<String> = zip.file_names().map(String::from).collect();
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .with_context(|| format!("{}: no modelDescription.xml", file.display()))?
        .read_to_string(&mut xml)
        .with_context(|| format!("{}: reading modelDescription.xml", file.display()))?;
    let md = model_description::parse(&xml).map_err(|e| anyhow!("{}: modelDescription.xml: {e}", file.display()))?;
    let mut platforms: Vec<String> = entries
        .iter()
        .filter_map(|e| e.strip_prefix("binaries/"))
        .filter_map(|e| e.split_once('/'))
        .filter(|(_, rest)| !rest.is_empty())
        .map(|(p, _)| p.to_string())
        .collect();
    platforms.sort();
    platforms.dedup();
    Ok((md, platforms, entries))
}

fn opt<T: std::fmt::Display>(x: Option<T>) -> String {
    x.map(|x| x.to_string()).unwrap_or_else(|| "-".into())
}

fn yes(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

/// Rows as columns padded to their widest cell.
fn table(header: &[&str], rows: &[Vec<String>]) -> String {
    let mut w: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for r in rows {
        for (i, c) in r.iter().enumerate() {
            w[i] = w[i].max(c.chars().count());
        }
    }
    let line = |cells: Vec<String>| {
        let n = cells.len();
        let mut s = String::from("  ");
        for (i, c) in cells.into_iter().enumerate() {
            if i + 1 == n {
                s.push_str(&c);
            } else {
                s.push_str(&format!("{c:<width$}  ", width = w[i]));
            }
        }
        s.trim_end().to_string() + "\n"
    };
    let mut out = line(header.iter().map(|h| h.to_string()).collect());
    for r in rows {
        out.push_str(&line(r.clone()));
    }
    out
}

fn describe_fmu(file: &Path) -> Result<String> {
    let (md, platforms, _) = read_fmu(file)?;
    let mut s = String::new();
    writeln!(s, "FMU:              {}", file.display())?;
    writeln!(s, "Model name:       {}", md.model_name)?;
    writeln!(s, "FMI version:      {}", md.fmi_version)?;
    writeln!(s, "GUID:             {}", md.guid)?;
    writeln!(s, "Description:      {}", opt(md.description.as_deref()))?;
    writeln!(s, "Generation tool:  {}", opt(md.generation_tool.as_deref()))?;
    match &md.cs_model_identifier {
        Some(id) => writeln!(
            s,
            "Co-simulation:    modelIdentifier {id}; canGetAndSetFMUstate {}, canSerializeFMUstate {}, \
             canHandleVariableCommunicationStepSize {}",
            yes(md.can_get_and_set_fmu_state),
            yes(md.can_serialize_fmu_state),
            yes(md.can_handle_variable_communication_step_size)
        )?,
        None => writeln!(s, "Co-simulation:    no (model exchange only: the master cannot run it)")?,
    }
    writeln!(s, "Platforms:        {}", if platforms.is_empty() { "none".into() } else { platforms.join(", ") })?;
    writeln!(
        s,
        "Default experiment: start {} s, stop {} s, step {} s, tolerance {}",
        opt(md.default_start_time),
        opt(md.default_stop_time),
        opt(md.default_step_size),
        opt(md.default_tolerance)
    )?;
    if !md.log_categories.is_empty() {
        writeln!(s, "Log categories:   {}", md.log_categories.join(", "))?;
    }
    writeln!(s, "\nVariables ({}):", md.variables.len())?;
    let rows: Vec<Vec<String>> = md
        .variables
        .iter()
        .map(|v| {
            vec![
                v.name.clone(),
                v.causality.as_str().to_string(),
                v.variability.as_str().to_string(),
                v.var_type.as_str().to_string(),
                opt(v.unit.as_deref()),
                opt(v.start.as_deref()),
                opt(v.min),
                opt(v.max),
                opt(v.description.as_deref()),
            ]
        })
        .collect();
    s.push_str(&table(
        &["name", "causality", "variability", "type", "unit", "start", "min", "max", "description"],
        &rows,
    ));
    Ok(s)
}

fn describe_system(file: &Path, fmu_dir: &Path) -> Result<String> {
    let (source, d) = SystemSource::open(file, fmu_dir)?;
    let mut s = String::new();
    writeln!(s, "System:           {} ({})", d.name, file.display())?;
    writeln!(s, "Default experiment: start {} s, stop {} s", opt(d.start_time), opt(d.stop_time))?;
    writeln!(s, "\nComponents ({}):", d.components.len())?;
    let rows: Vec<Vec<String>> = d
        .components
        .iter()
        .map(|c| {
            let path = source.resolve(&c.source);
            let model = match read_fmu(&path) {
                Ok((md, platforms, _)) => {
                    format!("{} (FMI {}; {})", md.model_name, md.fmi_version, platforms.join(", "))
                }
                Err(_) => format!("not found ({})", path.display()),
            };
            vec![c.name.clone(), c.source.clone(), c.connectors.len().to_string(), model]
        })
        .collect();
    s.push_str(&table(&["name", "source", "connectors", "model"], &rows));
    writeln!(s, "\nConnections ({}):", d.connections.len())?;
    for c in &d.connections {
        writeln!(s, "  {}.{} -> {}.{}", c.start_element, c.start_connector, c.end_element, c.end_connector)?;
    }
    writeln!(s, "\nParameter bindings ({}):", d.parameters.len())?;
    for p in &d.parameters {
        writeln!(s, "  {} = {}", p.name, p.value)?;
    }
    Ok(s)
}

fn factor_source(f: &FactorSpec) -> String {
    let list = |v: &[f64]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(", ");
    if let Some(v) = &f.values {
        format!("values [{}]", list(v))
    } else if let Some([a, b, h]) = f.range {
        format!("range {a} to {b} step {h}")
    } else if let Some([a, b, n]) = f.linspace {
        format!("linspace {a} to {b}, {n} values")
    } else if let Some(d) = &f.distribution {
        match d {
            Distribution::Uniform { low, high } => format!("uniform low {low} high {high}"),
            Distribution::Normal { mean, std } => format!("normal mean {mean} std {std}"),
            Distribution::Lognormal { mu, sigma } => format!("lognormal mu {mu} sigma {sigma}"),
            Distribution::Weibull { shape, scale } => format!("weibull shape {shape} scale {scale}"),
        }
    } else if let Some(d) = &f.day_of_year {
        match (&d.days, d.range) {
            (Some(days), _) => format!("days {:?} of {} ({})", days, d.year, d.component),
            (None, Some([a, b])) => format!("days {a} to {b} of {} ({})", d.year, d.component),
            (None, None) => format!("every day of {} ({})", d.year, d.component),
        }
    } else if let Some([lo, hi]) = f.bounds {
        format!("search in [{lo}, {hi}]")
    } else {
        "-".into()
    }
}

fn describe_study(file: &Path) -> Result<String> {
    let spec = StudySpec::from_file(file)?;
    let mut s = String::new();
    writeln!(s, "Study:            {} ({})", spec.name, file.display())?;
    if !spec.description.is_empty() {
        writeln!(s, "Description:      {}", spec.description)?;
    }
    let sys = &spec.system;
    writeln!(s, "System:           {}", spec.system_path().display())?;
    writeln!(
        s,
        "Run:              start {} s, stop {} s, step {} s, {}, outputs seen every {}",
        opt(sys.start),
        opt(sys.stop),
        sys.step,
        sys.algorithm,
        sys.output_interval.map(|x| format!("{x} s")).unwrap_or_else(|| "step".into())
    )?;
    for (c, h) in &sys.component_steps {
        writeln!(s, "Component step:   {c} every {h} s")?;
    }
    if let Some(t) = spec.timeout {
        writeln!(s, "Timeout:          {t} s per case")?;
    }
    if !spec.parameters.is_empty() {
        writeln!(s, "\nParameters ({}):", spec.parameters.len())?;
        for (k, v) in &spec.parameters {
            writeln!(s, "  {k} = {v}")?;
        }
    }
    writeln!(s, "\nFactors ({}):", spec.factors.len())?;
    let rows: Vec<Vec<String>> = spec
        .factors
        .iter()
        .map(|f| {
            let sets = match &f.set {
                Some(x) => x.to_vec().join(", "),
                None if f.day_of_year.is_some() => "start date".into(),
                None => f.name.clone(),
            };
            let map = if f.scale != 1.0 || f.offset != 0.0 {
                format!("value * {} + {}", f.scale, f.offset)
            } else {
                "value".into()
            };
            vec![f.name.clone(), opt((!f.unit.is_empty()).then_some(&f.unit)), sets, map, factor_source(f)]
        })
        .collect();
    s.push_str(&table(&["name", "unit", "sets", "set to", "values"], &rows));
    let d = &spec.design;
    if !d.zip.is_empty() {
        writeln!(s, "Zipped:           {:?}", d.zip)?;
    }
    if let Some(n) = d.samples {
        writeln!(s, "Random draws:     {n} ({}, seed {})", d.sampling.as_deref().unwrap_or("random"), d.seed)?;
    }
    match &spec.search {
        Some(x) => {
            let target = match &x.target {
                Target::Number(v) => v.to_string(),
                Target::Expr(e) => e.clone(),
            };
            writeln!(
                s,
                "Search:           {} on metric `{}` (target {target}), tolerance {}, at most {} evaluations",
                x.method, x.metric, x.tolerance, x.max_evaluations
            )?;
            writeln!(s, "Cases:            decided by the search")?;
        }
        None => {
            let n = aerostat_master::study::generate(&spec)?.len();
            writeln!(s, "Cases:            {n}")?;
        }
    }
    writeln!(s, "\nMetrics ({}):", spec.metrics.len())?;
    let rows: Vec<Vec<String>> = spec
        .metrics
        .0
        .iter()
        .map(|(n, m)| {
            let w = m.window();
            let window = match (m.from, m.to) {
                (None, None) => "-".to_string(),
                _ => format!("[{}, {}] s", w.from, w.to),
            };
            vec![n.clone(), opt((!m.unit.is_empty()).then_some(&m.unit)), window, m.expr.clone()]
        })
        .collect();
    s.push_str(&table(&["name", "unit", "window", "expression"], &rows));
    if let Some(t) = &spec.timeseries {
        writeln!(
            s,
            "\nTime series:      {} every {}",
            t.variables.join(", "),
            t.interval.map(|x| format!("{x} s")).unwrap_or_else(|| "metric sample".into())
        )?;
    }
    Ok(s)
}
