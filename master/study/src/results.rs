//! The results table: one row per case (case id, status, error, wall time, seed, factor
//! values, metrics), appended to `cases.csv` and flushed as each case finishes, so a crash or
//! Ctrl-C loses no finished case; `results.csv` (one row per case, in case order, the last
//! attempt of each) and the same table as `results.parquet` are written from it at the end, with
//! the study file and a manifest.

use super::case::CaseOutcome;
use super::cases::Case;
use super::spec::StudySpec;
use anyhow::{bail, Context, Result};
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
    let mut rows = Vec::new();
    for rec in r.records() {
        // A row cut short by a crash is ignored (its case runs again).
        let Ok(rec) = rec else { continue };
        if let Some(row) = parse_row(&rec, spec.factors.len(), want.len()) {
            rows.push(row);
        }
    }
    Ok(rows)
}

/// A journal record as a row, or `None` for a row cut short by a crash.
fn parse_row(rec: &csv::StringRecord, nf: usize, width: usize) -> Option<Row> {
    if rec.len() != width {
        return None;
    }
    let case = rec[0].parse().ok()?;
    Some(Row {
        case,
        ok: &rec[1] == "ok",
        error: rec[2].to_string(),
        wall_s: parse_num(&rec[3]),
        seed: rec[4].parse().unwrap_or(0),
        values: (0..nf).map(|i| parse_num(&rec[5 + i])).collect(),
        metrics: (5 + nf..rec.len()).map(|i| parse_num(&rec[i])).collect(),
    })
}

/// Count, min, max and sum of a metric's finite values over the table.
#[derive(Clone, Copy, Debug)]
pub struct MetricStats {
    pub count: usize,
    pub min: f64,
    pub max: f64,
    pub sum: f64,
}

impl Default for MetricStats {
    fn default() -> Self {
        MetricStats { count: 0, min: f64::INFINITY, max: f64::NEG_INFINITY, sum: 0.0 }
    }
}

/// What the final table holds, gathered while it is written (the rows are not kept).
#[derive(Clone, Debug, Default)]
pub struct TableSummary {
    pub cases: usize,
    pub failed: usize,
    /// Per metric, over the cases that succeeded.
    pub metrics: Vec<MetricStats>,
    /// The first few failed cases: (case, error).
    pub first_failures: Vec<(usize, String)>,
}

impl TableSummary {
    fn add(&mut self, r: &Row) {
        self.cases += 1;
        if self.metrics.len() < r.metrics.len() {
            self.metrics.resize(r.metrics.len(), MetricStats::default());
        }
        if !r.ok {
            self.failed += 1;
            if self.first_failures.len() < 5 {
                self.first_failures.push((r.case, r.error.clone()));
            }
            return;
        }
        for (s, &v) in self.metrics.iter_mut().zip(&r.metrics) {
            if v.is_nan() {
                continue;
            }
            s.count += 1;
            s.min = s.min.min(v);
            s.max = s.max.max(v);
            s.sum += v;
        }
    }
}

/// Rows per Parquet row group: the final table is written group by group.
const ROW_GROUP: usize = 4096;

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
            use std::io::{Read, Seek, SeekFrom, Write};
            let mut f = std::fs::OpenOptions::new().read(true).append(true).open(&jpath)?;
            let mut last = [0u8; 1];
            f.seek(SeekFrom::End(-1))?;
            f.read_exact(&mut last)?;
            if last[0] != b'\n' {
                f.write_all(b"\n")?;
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

    /// Writes `results.csv` and `results.parquet` (the last row of each case, in case order) and
    /// `manifest.json`, streaming: one pass over the journal notes where each case's last row
    /// is (8 bytes per case id), a second reads the rows back in case order and writes them out,
    /// so no row is held. Returns what the table holds, and its rows if `keep_rows`.
    pub fn finish(
        &mut self,
        spec: &StudySpec,
        executor: &str,
        extra: serde_json::Value,
        keep_rows: bool,
    ) -> Result<(TableSummary, Vec<Row>)> {
        self.journal.flush()?;
        let jpath = self.dir.join(JOURNAL);
        let (nf, width) = (spec.factors.len(), header(spec).len());
        let mut reader = csv::ReaderBuilder::new()
            .flexible(true)
            .from_path(&jpath)
            .with_context(|| format!("reading {}", jpath.display()))?;
        // Byte offset of the last row of each case id (u64::MAX: none).
        let mut last: Vec<u64> = Vec::new();
        let mut rec = csv::StringRecord::new();
        loop {
            match reader.read_record(&mut rec) {
                Ok(false) => break,
                Ok(true) => {}
                Err(_) => continue,
            }
            if rec.len() != width {
                continue;
            }
            let (Ok(case), Some(pos)) = (rec[0].parse::<usize>(), rec.position()) else { continue };
            if last.len() <= case {
                last.resize(case + 1, u64::MAX);
            }
            last[case] = pos.byte();
        }
        let tmp = self.dir.join(format!("{TABLE}.tmp"));
        let ptmp = self.dir.join(format!("{PARQUET}.tmp"));
        let mut summary = TableSummary::default();
        let mut kept = Vec::new();
        {
            let mut w = csv::Writer::from_path(&tmp)?;
            w.write_record(header(spec))?;
            let mut parquet = ParquetTable::create(&ptmp, spec)?;
            let mut group = Vec::with_capacity(ROW_GROUP.min(last.len()));
            for &at in last.iter().filter(|&&at| at != u64::MAX) {
                let mut p = csv::Position::new();
                p.set_byte(at);
                reader.seek(p)?;
                if !reader.read_record(&mut rec)? {
                    bail!("{}: a row vanished while the table was written", jpath.display());
                }
                let row = parse_row(&rec, nf, width).ok_or_else(|| anyhow::anyhow!("{}: bad row", jpath.display()))?;
                w.write_record(row.record())?;
                summary.add(&row);
                group.push(row);
                if group.len() == ROW_GROUP {
                    parquet.write_group(&group)?;
                    if keep_rows {
                        kept.append(&mut group);
                    }
                    group.clear();
                }
            }
            if !group.is_empty() || summary.cases == 0 {
                parquet.write_group(&group)?;
            }
            if keep_rows {
                kept.append(&mut group);
            }
            parquet.close()?;
            w.flush()?;
        }
        std::fs::rename(&tmp, self.dir.join(TABLE))?;
        std::fs::rename(&ptmp, self.dir.join(PARQUET))?;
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
            "cases": summary.cases,
            "failed": summary.failed,
            "factors": spec.factors.iter().map(|f| f.name.clone()).collect::<Vec<_>>(),
            "metrics": spec.metric_names(),
            "units": units,
            "run": extra,
        });
        std::fs::write(self.dir.join("manifest.json"), serde_json::to_string_pretty(&manifest)?)?;
        Ok((summary, kept))
    }
}

/// The table as a Parquet file with the same columns as the CSV table (`case` and `seed` as
/// 64-bit integers, `status` and `error` as strings, factors, metrics and `wall_s` as
/// doubles), written one row group at a time.
pub struct ParquetTable {
    writer: parquet::file::writer::SerializedFileWriter<std::fs::File>,
    nf: usize,
}

impl ParquetTable {
    pub fn create(path: &Path, spec: &StudySpec) -> Result<ParquetTable> {
        use parquet::basic::{LogicalType, Repetition, Type as Physical};
        use parquet::file::properties::WriterProperties;
        use parquet::file::writer::SerializedFileWriter;
        use parquet::schema::types::Type;
        use std::sync::Arc;
        let names = header(spec);
        let mut fields = Vec::new();
        for (i, n) in names.iter().enumerate() {
            let b = match i {
                0 => Type::primitive_type_builder(n, Physical::INT64),
                1 | 2 => {
                    Type::primitive_type_builder(n, Physical::BYTE_ARRAY).with_logical_type(Some(LogicalType::String))
                }
                4 => Type::primitive_type_builder(n, Physical::INT64)
                    .with_logical_type(Some(LogicalType::Integer { bit_width: 64, is_signed: false })),
                _ => Type::primitive_type_builder(n, Physical::DOUBLE),
            };
            fields.push(Arc::new(b.with_repetition(Repetition::REQUIRED).build()?));
        }
        let schema = Arc::new(Type::group_type_builder("study").with_fields(fields).build()?);
        let file = std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))?;
        let writer = SerializedFileWriter::new(file, schema, Arc::new(WriterProperties::builder().build()))?;
        Ok(ParquetTable { writer, nf: spec.factors.len() })
    }

    pub fn write_group(&mut self, rows: &[Row]) -> Result<()> {
        use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
        let nf = self.nf;
        let mut rg = self.writer.next_row_group()?;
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
                    let v: Vec<f64> =
                        rows.iter().map(|r| if j < nf { r.values[j] } else { r.metrics[j - nf] }).collect();
                    col.typed::<DoubleType>().write_batch(&v, None, None)?;
                }
            }
            col.close()?;
            i += 1;
        }
        rg.close()?;
        Ok(())
    }

    pub fn close(self) -> Result<()> {
        self.writer.close()?;
        Ok(())
    }
}
