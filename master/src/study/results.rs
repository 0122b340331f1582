//! The results table: one row per case (case id, status, error, wall time, seed, factor
//! values, metrics), appended to `cases.csv` and flushed as each case finishes, so a crash or
//! Ctrl-C loses no finished case; `results.csv` (one row per case, in case order, the last
//! attempt of each) and the same table as `results.parquet` are written from it at the end, with
//! the study file and a manifest.

use super::case::CaseOutcome;
use super::cases::Case;
use super::spec::StudySpec;
use anyhow::{bail, Context, Result};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

pub const JOURNAL: &str = "cases.csv";
pub const TABLE: &str = "results.csv";
pub const PARQUET: &str = "results.parquet";

/// Fixed columns before the factors.
pub const FIXED: [&str; 5] = ["case", "status", "error", "wall_s", "seed"];

/// A number as written in the table: shortest round-trip form, `NaN` for a missing value.
pub fn fmt(x: f64) -> String {
    format!("{x:?}")
}

pub fn parse_num(s: &str) -> f64 {
    s.parse().unwrap_or(f64::NAN)
}

/// One row of the table.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub case: usize,
    pub ok: bool,
    pub error: String,
    pub wall_s: f64,
    pub seed: u64,
    pub values: Vec<f64>,
    pub metrics: Vec<f64>,
}

impl Row {
    pub fn new(case: &Case, o: &CaseOutcome) -> Row {
        Row {
            case: case.id,
            ok: o.error.is_none(),
            error: o.error.clone().unwrap_or_default(),
            wall_s: o.wall_s,
            seed: case.seed,
            values: case.values.clone(),
            metrics: o.metrics.clone(),
        }
    }
    fn record(&self) -> Vec<String> {
        let mut r = vec![
            self.case.to_string(),
            if self.ok { "ok" } else { "failed" }.to_string(),
            self.error.replace(['\n', '\r'], " "),
            format!("{:.6}", self.wall_s),
            self.seed.to_string(),
        ];
        r.extend(self.values.iter().map(|&x| fmt(x)));
        r.extend(self.metrics.iter().map(|&x| fmt(x)));
        r
    }
}

pub fn header(spec: &StudySpec) -> Vec<String> {
    let mut h: Vec<String> = FIXED.iter().map(|s| s.to_string()).collect();
    h.extend(spec.factors.iter().map(|f| f.name.clone()));
    h.extend(spec.metric_names());
    h
}

/// Reads a table (journal or final) written for `spec`.
pub fn read_rows(path: &Path, spec: &StudySpec) -> Result<Vec<Row>> {
    let mut r = csv::ReaderBuilder::new()
        .flexible(true)
        .from_path(path)
        .with_context(|| format!("reading {}", path.display()))?;
    let want = header(spec);
    let got: Vec<String> = r.headers()?.iter().map(|s| s.to_string()).collect();
    if got != want {
        bail!(
            "{} was written for another study (columns {}; this study has {}): use another --out",
            path.display(),
            got.join(","),
            want.join(",")
        );
    }
    let nf = spec.factors.len();
    let mut rows = Vec::new();
    for rec in r.records() {
        // A row cut short by a crash is ignored (its case runs again).
        let Ok(rec) = rec else { continue };
        if rec.len() != want.len() {
            continue;
        }
        let Ok(case) = rec[0].parse() else { continue };
        rows.push(Row {
            case,
            ok: &rec[1] == "ok",
            error: rec[2].to_string(),
            wall_s: parse_num(&rec[3]),
            seed: rec[4].parse().unwrap_or(0),
            values: (0..nf).map(|i| parse_num(&rec[5 + i])).collect(),
            metrics: (5 + nf..rec.len()).map(|i| parse_num(&rec[i])).collect(),
        });
    }
    Ok(rows)
}

/// The results folder of a run.
pub struct ResultsDir {
    pub dir: PathBuf,
    journal: csv::Writer<std::fs::File>,
}

impl ResultsDir {
    /// Opens `dir` for a study: a fresh folder (or `force` to start over), or with `resume` the
    /// rows already there (returned).
    pub fn open(dir: &Path, spec: &StudySpec, resume: bool, force: bool) -> Result<(ResultsDir, Vec<Row>)> {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let jpath = dir.join(JOURNAL);
        let mut previous = Vec::new();
        let exists = jpath.exists() && std::fs::metadata(&jpath)?.len() > 0;
        if exists && !resume && !force {
            bail!("{} already holds results: pass --resume to complete them or --force to start over", dir.display());
        }
        if exists && resume {
            previous = read_rows(&jpath, spec)?;
        }
        let append = exists && resume;
        // A crash may leave a partial last line: end it so the next row starts clean.
        if append {
            let text = std::fs::read(&jpath)?;
            if text.last() != Some(&b'\n') {
                use std::io::Write;
                std::fs::OpenOptions::new().append(true).open(&jpath)?.write_all(b"\n")?;
            }
        }
        let file = std::fs::OpenOptions::new()
            .create(true)
            .write(true)
            .append(append)
            .truncate(!append)
            .open(&jpath)
            .with_context(|| format!("opening {}", jpath.display()))?;
        let mut journal = csv::WriterBuilder::new().from_writer(file);
        if !append {
            journal.write_record(header(spec))?;
            journal.flush()?;
        }
        std::fs::write(dir.join("study.toml"), &spec.source_text)?;
        Ok((ResultsDir { dir: dir.to_path_buf(), journal }, previous))
    }

    /// Appends a finished case and flushes it to the file.
    pub fn append(&mut self, row: &Row) -> Result<()> {
        self.journal.write_record(row.record())?;
        self.journal.flush()?;
        Ok(())
    }

    /// Writes `results.csv` (the last row of each case, in case order) and `manifest.json`.
    pub fn finish(&mut self, spec: &StudySpec, executor: &str, extra: serde_json::Value) -> Result<Vec<Row>> {
        self.journal.flush()?;
        let rows = read_rows(&self.dir.join(JOURNAL), spec)?;
        let mut last: HashMap<usize, Row> = HashMap::new();
        for r in rows {
            last.insert(r.case, r);
        }
        let mut rows: Vec<Row> = last.into_values().collect();
        rows.sort_by_key(|r| r.case);
        let tmp = self.dir.join(format!("{TABLE}.tmp"));
        {
            let mut w = csv::Writer::from_path(&tmp)?;
            w.write_record(header(spec))?;
            for r in &rows {
                w.write_record(r.record())?;
            }
            w.flush()?;
        }
        std::fs::rename(&tmp, self.dir.join(TABLE))?;
        write_parquet(&self.dir.join(PARQUET), spec, &rows)?;
        let units: serde_json::Map<String, serde_json::Value> = spec
            .factors
            .iter()
            .map(|f| (f.name.clone(), serde_json::Value::from(f.unit.clone())))
            .chain(spec.metric_names().into_iter().map(|m| {
                let u = spec.metrics[&m].unit().to_string();
                (m, serde_json::Value::from(u))
            }))
            .collect();
        let manifest = serde_json::json!({
            "study": spec.name,
            "study_file": spec.source_path.display().to_string(),
            "system": spec.system_path().display().to_string(),
            "aerostat_version": env!("CARGO_PKG_VERSION"),
            "git_commit": option_env!("AEROSTAT_GIT_COMMIT").unwrap_or("unknown"),
            "executor": executor,
            "cases": rows.len(),
            "failed": rows.iter().filter(|r| !r.ok).count(),
            "factors": spec.factors.iter().map(|f| f.name.clone()).collect::<Vec<_>>(),
            "metrics": spec.metric_names(),
            "units": units,
            "run": extra,
        });
        std::fs::write(self.dir.join("manifest.json"), serde_json::to_string_pretty(&manifest)?)?;
        Ok(rows)
    }
}

/// Writes `rows` as a Parquet file with the same columns as the CSV table (`case` and `seed`
/// as 64-bit integers, `status` and `error` as strings, factors, metrics and `wall_s` as doubles).
pub fn write_parquet(path: &Path, spec: &StudySpec, rows: &[Row]) -> Result<()> {
    use parquet::basic::{LogicalType, Repetition, Type as Physical};
    use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
    use parquet::file::properties::WriterProperties;
    use parquet::file::writer::SerializedFileWriter;
    use parquet::schema::types::Type;
    use std::sync::Arc;
    let names = header(spec);
    let mut fields = Vec::new();
    for (i, n) in names.iter().enumerate() {
        let b = match i {
            0 => Type::primitive_type_builder(n, Physical::INT64),
            1 | 2 => Type::primitive_type_builder(n, Physical::BYTE_ARRAY).with_logical_type(Some(LogicalType::String)),
            4 => Type::primitive_type_builder(n, Physical::INT64)
                .with_logical_type(Some(LogicalType::Integer { bit_width: 64, is_signed: false })),
            _ => Type::primitive_type_builder(n, Physical::DOUBLE),
        };
        fields.push(Arc::new(b.with_repetition(Repetition::REQUIRED).build()?));
    }
    let schema = Arc::new(Type::group_type_builder("study").with_fields(fields).build()?);
    let tmp = path.with_extension("parquet.tmp");
    let file = std::fs::File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
    let mut w = SerializedFileWriter::new(file, schema, Arc::new(WriterProperties::builder().build()))?;
    let mut rg = w.next_row_group()?;
    let nf = spec.factors.len();
    let mut i = 0;
    while let Some(mut col) = rg.next_column()? {
        match i {
            0 => {
                let v: Vec<i64> = rows.iter().map(|r| r.case as i64).collect();
                col.typed::<Int64Type>().write_batch(&v, None, None)?;
            }
            1 | 2 => {
                let v: Vec<ByteArray> = rows
                    .iter()
                    .map(|r| {
                        ByteArray::from(if i == 1 {
                            if r.ok {
                                "ok"
                            } else {
                                "failed"
                            }
                        } else {
                            r.error.as_str()
                        })
                    })
                    .collect();
                col.typed::<ByteArrayType>().write_batch(&v, None, None)?;
            }
            3 => {
                let v: Vec<f64> = rows.iter().map(|r| r.wall_s).collect();
                col.typed::<DoubleType>().write_batch(&v, None, None)?;
            }
            4 => {
                let v: Vec<i64> = rows.iter().map(|r| r.seed as i64).collect();
                col.typed::<Int64Type>().write_batch(&v, None, None)?;
            }
            k => {
                let j = k - FIXED.len();
                let v: Vec<f64> = rows.iter().map(|r| if j < nf { r.values[j] } else { r.metrics[j - nf] }).collect();
                col.typed::<DoubleType>().write_batch(&v, None, None)?;
            }
        }
        col.close()?;
        i += 1;
    }
    rg.close()?;
    w.close()?;
    std::fs::rename(&tmp, path)?;
    Ok(())
}
