//! The observer seam: what sees a run (CSV writer, summary, progress bar, in-memory recorder).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// A recorded value, typed as its variable (String outputs are not recorded).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// One recorded row: the time, the column names, and each column's value typed
/// ([`Self::value`]) or as f64 ([`Self::values`], Integer and Boolean converted exactly).
#[derive(Clone, Copy, Debug)]
pub struct Row<'a> {
    pub time: f64,
    pub columns: &'a [String],
    /// Every column as f64, in column order.
    pub values: &'a [f64],
    pub(crate) typed: &'a TypedValues,
}

impl Row<'_> {
    /// Column `i` as its variable's type.
    pub fn value(&self, i: usize) -> Option<Value> {
        let (kind, at) = *self.typed.columns.get(i)?;
        Some(match kind {
            model_description::VarType::Real => Value::Real(self.typed.reals[at]),
            model_description::VarType::Integer => Value::Integer(self.typed.integers[at]),
            _ => Value::Boolean(self.typed.booleans[at]),
        })
    }
}

/// The recorded values by type, as the components returned them, and where each column is.
#[derive(Clone, Debug, Default)]
pub(crate) struct TypedValues {
    pub(crate) reals: Vec<f64>,
    pub(crate) integers: Vec<i32>,
    pub(crate) booleans: Vec<bool>,
    /// Per column: its type and its position among the values of that type.
    pub(crate) columns: Vec<(model_description::VarType, usize)>,
}

/// Sees a run: the recorded columns once, then the values after initialization and after each
/// completed macro step. The execution calls [`Self::initialized_row`] and [`Self::step_row`],
/// which hand the typed [`Row`]; by default they pass its f64 values on to [`Self::initialized`]
/// and [`Self::step_complete`] (one value per column, in column order; `time` is the simulated
/// time of the values). Implement either pair.
pub trait Observer: Send {
    /// Called once, after initialization, before the first step.
    fn initialized(&mut self, _columns: &[String], _time: f64, _values: &[f64]) -> anyhow::Result<()> {
        Ok(())
    }
    /// Called after every completed macro step `step` (1-based count of macro steps done).
    fn step_complete(&mut self, _step: u64, _time: f64, _values: &[f64]) -> anyhow::Result<()> {
        Ok(())
    }
    /// [`Self::initialized`] with the typed row.
    fn initialized_row(&mut self, row: &Row<'_>) -> anyhow::Result<()> {
        self.initialized(row.columns, row.time, row.values)
    }
    /// [`Self::step_complete`] with the typed row.
    fn step_row(&mut self, step: u64, row: &Row<'_>) -> anyhow::Result<()> {
        self.step_complete(step, row.time, row.values)
    }
    /// Called after the system was restored to an earlier saved state at `time`.
    fn state_restored(&mut self, _time: f64) -> anyhow::Result<()> {
        Ok(())
    }
    /// Called once at the end of the run (stop time reached, early end, or error); `time` is the last time reached.
    fn finished(&mut self, _time: f64) -> anyhow::Result<()> {
        Ok(())
    }
    /// Every how many macro steps this observer needs values (1 = every step). The execution gathers
    /// output values only on steps some observer needs, so a CSV every 60 s costs nothing in between.
    ///
    /// The execution also calls [`Self::step_complete`] after the last step of a run (the stop
    /// time or an early end), whatever the interval.
    fn interval(&self) -> u64 {
        1
    }
}

/// Writes `time` and every column to a CSV file, buffered, with shortest round-trip float text
/// (`ryu`): parsing a written value gives back the same f64.
pub struct CsvWriter {
    path: PathBuf,
    out: std::io::BufWriter<std::fs::File>,
    every: u64,
    line: Vec<u8>,
    floats: ryu::Buffer,
}

impl CsvWriter {
    /// Creates `path` (its folder must exist); rows every `every` macro steps.
    pub fn create(path: &Path, every: u64) -> anyhow::Result<CsvWriter> {
        let file = std::fs::File::create(path)
            .map_err(|e| anyhow::anyhow!("cannot create the output file {}: {e}", path.display()))?;
        Ok(CsvWriter {
            path: path.to_path_buf(),
            out: std::io::BufWriter::with_capacity(1 << 16, file),
            every: every.max(1),
            line: Vec::with_capacity(4096),
            floats: ryu::Buffer::new(),
        })
    }

    fn write_row(&mut self, time: f64, values: &[f64]) -> anyhow::Result<()> {
        self.line.clear();
        push_float(&mut self.line, &mut self.floats, time);
        for &v in values {
            self.line.push(b',');
            push_float(&mut self.line, &mut self.floats, v);
        }
        self.line.push(b'\n');
        let path = &self.path;
        self.out.write_all(&self.line).map_err(|e| anyhow::anyhow!("writing {}: {e}", path.display()))
    }
}

/// Appends `x` as the shortest text that parses back to the same f64 (`NaN`, `inf`, `-inf` for
/// non-finite values).
pub fn push_float(line: &mut Vec<u8>, buf: &mut ryu::Buffer, x: f64) {
    line.extend_from_slice(buf.format(x).as_bytes());
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

impl Observer for CsvWriter {
    fn initialized(&mut self, columns: &[String], time: f64, values: &[f64]) -> anyhow::Result<()> {
        let mut header = String::from("time");
        for c in columns {
            header.push(',');
            header.push_str(&csv_field(c));
        }
        header.push('\n');
        self.out.write_all(header.as_bytes()).map_err(|e| anyhow::anyhow!("writing {}: {e}", self.path.display()))?;
        self.write_row(time, values)
    }
    fn step_complete(&mut self, _step: u64, time: f64, values: &[f64]) -> anyhow::Result<()> {
        self.write_row(time, values)
    }
    fn finished(&mut self, _time: f64) -> anyhow::Result<()> {
        self.out.flush().map_err(|e| anyhow::anyhow!("writing {}: {e}", self.path.display()))
    }
    fn interval(&self) -> u64 {
        self.every
    }
}

impl Drop for CsvWriter {
    fn drop(&mut self) {
        let _ = self.out.flush();
    }
}

/// Minimum, maximum (with their times) and final value of each recorded column.
#[derive(Clone, Debug, Default)]
pub struct ColumnStats {
    pub min: f64,
    pub min_time: f64,
    pub max: f64,
    pub max_time: f64,
    pub last: f64,
}

/// Summary of a run: the statistics of every recorded output.
#[derive(Clone, Debug, Default)]
pub struct Summary {
    pub columns: Vec<String>,
    pub stats: Vec<ColumnStats>,
    pub rows: u64,
}

impl Summary {
    /// Adds one row of values at time `t`.
    pub fn add(&mut self, t: f64, values: &[f64]) {
        if self.stats.is_empty() {
            self.stats =
                values.iter().map(|&v| ColumnStats { min: v, min_time: t, max: v, max_time: t, last: v }).collect();
        }
        for (s, &v) in self.stats.iter_mut().zip(values) {
            if v < s.min {
                s.min = v;
                s.min_time = t;
            }
            if v > s.max {
                s.max = v;
                s.max_time = t;
            }
            s.last = v;
        }
        self.rows += 1;
    }

    /// The summary as a markdown table.
    pub fn markdown(&self, title: &str) -> String {
        let mut out = format!(
            "# {title}\n\n{} rows recorded.\n\n| output | min | at t (s) | max | at t (s) | final |\n|---|---|---|---|---|---|\n",
            self.rows
        );
        for (c, s) in self.columns.iter().zip(&self.stats) {
            out.push_str(&format!(
                "| {c} | {:.6e} | {} | {:.6e} | {} | {:.6e} |\n",
                s.min, s.min_time, s.max, s.max_time, s.last
            ));
        }
        out
    }
}

/// Keeps a [`Summary`] of the rows it sees, shared through [`Self::summary`].
pub struct SummaryObserver {
    summary: Arc<Mutex<Summary>>,
    every: u64,
}

impl SummaryObserver {
    /// Statistics over the rows every `every` macro steps (plus the first and last).
    pub fn new(every: u64) -> SummaryObserver {
        SummaryObserver { summary: Arc::default(), every: every.max(1) }
    }
    /// The summary, filled in as the run goes.
    pub fn summary(&self) -> Arc<Mutex<Summary>> {
        self.summary.clone()
    }
}

impl Observer for SummaryObserver {
    fn initialized(&mut self, columns: &[String], time: f64, values: &[f64]) -> anyhow::Result<()> {
        let mut s = self.summary.lock().map_err(|_| anyhow::anyhow!("summary poisoned"))?;
        *s = Summary { columns: columns.to_vec(), ..Default::default() };
        s.add(time, values);
        Ok(())
    }
    fn step_complete(&mut self, _step: u64, time: f64, values: &[f64]) -> anyhow::Result<()> {
        self.summary.lock().map_err(|_| anyhow::anyhow!("summary poisoned"))?.add(time, values);
        Ok(())
    }
    fn interval(&self) -> u64 {
        self.every
    }
}

/// A progress bar on the terminal (for runs of more than 1000 steps), updated 200 times a run.
pub struct ProgressBar {
    bar: Option<indicatif::ProgressBar>,
    every: u64,
}

impl ProgressBar {
    /// For a run of `total_steps` macro steps.
    pub fn new(total_steps: u64) -> ProgressBar {
        let bar = (total_steps > 1000).then(|| {
            let b = indicatif::ProgressBar::new(total_steps);
            b.set_style(
                indicatif::ProgressStyle::with_template("{bar:40} {percent:>3}% t = {msg} s, eta {eta}")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            b
        });
        ProgressBar { bar, every: (total_steps / 200).max(1) }
    }
}

impl Observer for ProgressBar {
    fn initialized(&mut self, _columns: &[String], _time: f64, _values: &[f64]) -> anyhow::Result<()> {
        Ok(())
    }
    fn step_complete(&mut self, step: u64, time: f64, _values: &[f64]) -> anyhow::Result<()> {
        if let Some(b) = &self.bar {
            b.set_position(step);
            b.set_message(format!("{time:.1}"));
        }
        Ok(())
    }
    fn finished(&mut self, _time: f64) -> anyhow::Result<()> {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
        }
        Ok(())
    }
    fn interval(&self) -> u64 {
        self.every
    }
}

/// Recorded time series: `times[i]` and `values[c][i]` for column `columns[c]`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TimeSeries {
    pub columns: Vec<String>,
    pub times: Vec<f64>,
    pub values: Vec<Vec<f64>>,
}

impl TimeSeries {
    /// The samples of column `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns.iter().position(|c| c == name).map(|i| self.values[i].as_slice())
    }
}

/// Records chosen columns (or all) in memory every `every` macro steps; the series is shared
/// through [`Self::series`]. A restore drops the samples after the restored time.
pub struct TimeSeriesRecorder {
    wanted: Option<Vec<String>>,
    picked: Vec<usize>,
    every: u64,
    series: Arc<Mutex<TimeSeries>>,
}

impl TimeSeriesRecorder {
    /// All columns, every `every` macro steps.
    pub fn all(every: u64) -> TimeSeriesRecorder {
        TimeSeriesRecorder { wanted: None, picked: Vec::new(), every: every.max(1), series: Arc::default() }
    }
    /// The named columns (the run fails at initialization if one is missing).
    pub fn columns(names: &[&str], every: u64) -> TimeSeriesRecorder {
        TimeSeriesRecorder {
            wanted: Some(names.iter().map(|s| s.to_string()).collect()),
            picked: Vec::new(),
            every: every.max(1),
            series: Arc::default(),
        }
    }
    pub fn series(&self) -> Arc<Mutex<TimeSeries>> {
        self.series.clone()
    }
    fn push(&mut self, time: f64, values: &[f64]) -> anyhow::Result<()> {
        let mut s = self.series.lock().map_err(|_| anyhow::anyhow!("time series poisoned"))?;
        if s.times.last() == Some(&time) {
            return Ok(());
        }
        s.times.push(time);
        for (col, &i) in s.values.iter_mut().zip(&self.picked) {
            col.push(values[i]);
        }
        Ok(())
    }
}

impl Observer for TimeSeriesRecorder {
    fn initialized(&mut self, columns: &[String], time: f64, values: &[f64]) -> anyhow::Result<()> {
        self.picked = match &self.wanted {
            None => (0..columns.len()).collect(),
            Some(names) => names
                .iter()
                .map(|n| {
                    columns
                        .iter()
                        .position(|c| c == n)
                        .ok_or_else(|| anyhow::anyhow!("time series: no output column {n}"))
                })
                .collect::<anyhow::Result<_>>()?,
        };
        {
            let mut s = self.series.lock().map_err(|_| anyhow::anyhow!("time series poisoned"))?;
            *s = TimeSeries {
                columns: self.picked.iter().map(|&i| columns[i].clone()).collect(),
                times: Vec::new(),
                values: vec![Vec::new(); self.picked.len()],
            };
        }
        self.push(time, values)
    }
    fn step_complete(&mut self, _step: u64, time: f64, values: &[f64]) -> anyhow::Result<()> {
        self.push(time, values)
    }
    fn state_restored(&mut self, time: f64) -> anyhow::Result<()> {
        let mut s = self.series.lock().map_err(|_| anyhow::anyhow!("time series poisoned"))?;
        let keep = s.times.iter().position(|&t| t > time).unwrap_or(s.times.len());
        s.times.truncate(keep);
        for c in s.values.iter_mut() {
            c.truncate(keep);
        }
        Ok(())
    }
    fn interval(&self) -> u64 {
        self.every
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn written_floats_parse_back_to_the_same_bits() {
        let mut buf = ryu::Buffer::new();
        for x in [0.0, -0.0, 1.0, 90.0, 0.1, 1.0 / 3.0, 6.02214076e23, 5e-324, f64::MAX, -1.2345678901234567e-300] {
            let mut line = Vec::new();
            push_float(&mut line, &mut buf, x);
            let back: f64 = std::str::from_utf8(&line).unwrap().parse().unwrap();
            assert_eq!(back.to_bits(), x.to_bits(), "{x:e}");
        }
        let mut line = Vec::new();
        push_float(&mut line, &mut buf, f64::NAN);
        assert!(std::str::from_utf8(&line).unwrap().parse::<f64>().unwrap().is_nan());
    }

    #[test]
    fn recorder_drops_samples_after_a_restore() {
        let mut r = TimeSeriesRecorder::columns(&["b"], 1);
        let s = r.series();
        let cols = ["a".to_string(), "b".to_string()];
        r.initialized(&cols, 0.0, &[1.0, 2.0]).unwrap();
        for k in 1..=4 {
            r.step_complete(k, k as f64, &[0.0, 10.0 * k as f64]).unwrap();
        }
        r.state_restored(2.0).unwrap();
        r.step_complete(3, 3.0, &[0.0, 33.0]).unwrap();
        let s = s.lock().unwrap();
        assert_eq!(s.times, [0.0, 1.0, 2.0, 3.0]);
        assert_eq!(s.column("b").unwrap(), [2.0, 10.0, 20.0, 33.0]);
    }
}
