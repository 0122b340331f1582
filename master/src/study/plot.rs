//! `aerostat study plot`: figures from a results table — a metric against one factor (lines,
//! one per value of an optional second factor), against two (heat map), its histogram and
//! empirical CDF, and a search's convergence trace. Line charts reuse [`crate::plot`].

use crate::plot::{save, svg_to_png, Chart};
use anyhow::{anyhow, bail, Context, Result};
use clap::Args;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct PlotArgs {
    /// A results table (results.csv) or the results folder holding it.
    pub results: PathBuf,
    /// Chart kind: line | heatmap | hist | cdf | trace.
    #[arg(long)]
    pub kind: String,
    /// Metric (or any numeric column) plotted.
    #[arg(long)]
    pub metric: String,
    /// Factor on the x axis (line, heatmap: required there; no default).
    #[arg(long)]
    pub x: Option<String>,
    /// Second factor: one line per value (line; default: a single line) or the y axis (heatmap,
    /// required there).
    #[arg(long)]
    pub by: Option<String>,
    /// Number of histogram bins (hist only).
    #[arg(long, default_value_t = 30)]
    pub bins: usize,
    /// Multiply the metric by this (e.g. to change units).
    #[arg(long, default_value_t = 1.0)]
    pub scale: f64,
    /// Chart title (default: none).
    #[arg(long, default_value = "")]
    pub title: String,
    /// Image written: .png or .svg, by its extension.
    #[arg(long, short)]
    pub output: PathBuf,
}

/// The `ok` rows of a results table as named numeric columns.
pub struct Table {
    pub names: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    pub fn read(path: &Path) -> Result<Table> {
        let path = if path.is_dir() { path.join(super::results::TABLE) } else { path.to_path_buf() };
        let mut r = csv::Reader::from_path(&path).with_context(|| format!("reading {}", path.display()))?;
        let names: Vec<String> = r.headers()?.iter().map(|s| s.to_string()).collect();
        let status = names.iter().position(|n| n == "status");
        let mut rows = Vec::new();
        for rec in r.records() {
            let rec = rec?;
            if status.is_some_and(|i| &rec[i] != "ok") {
                continue;
            }
            rows.push(rec.iter().map(super::results::parse_num).collect());
        }
        Ok(Table { names, rows })
    }
    pub fn col(&self, name: &str) -> Result<Vec<f64>> {
        let i = self
            .names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| anyhow!("no column `{name}` (columns: {})", self.names.join(", ")))?;
        Ok(self.rows.iter().map(|r| r[i]).collect())
    }
}

/// Histogram: `bins` equal bins over the finite values' range; returns (left edges, width, counts).
pub fn histogram(v: &[f64], bins: usize) -> (Vec<f64>, f64, Vec<usize>) {
    let f: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    let bins = bins.max(1);
    if f.is_empty() {
        return (vec![], 0.0, vec![]);
    }
    let lo = f.iter().cloned().fold(f64::INFINITY, f64::min);
    let mut hi = f.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    if hi <= lo {
        hi = lo + 1.0;
    }
    let w = (hi - lo) / bins as f64;
    let mut counts = vec![0usize; bins];
    for x in f {
        let k = (((x - lo) / w) as usize).min(bins - 1);
        counts[k] += 1;
    }
    ((0..bins).map(|k| lo + k as f64 * w).collect(), w, counts)
}

/// Empirical CDF: sorted values with probabilities i/n.
pub fn ecdf(v: &[f64]) -> Vec<(f64, f64)> {
    let mut f: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    f.sort_by(f64::total_cmp);
    let n = f.len() as f64;
    f.iter().enumerate().map(|(i, &x)| (x, (i + 1) as f64 / n)).collect()
}

fn distinct(v: &[f64]) -> Vec<f64> {
    let mut d: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    d.sort_by(f64::total_cmp);
    d.dedup();
    d
}

pub fn main(a: PlotArgs) -> Result<()> {
    let t = Table::read(&a.results)?;
    let m: Vec<f64> = t.col(&a.metric)?.into_iter().map(|x| x * a.scale).collect();
    let title = if a.title.is_empty() { a.metric.clone() } else { a.title.clone() };
    match a.kind.as_str() {
        "line" => {
            let xn = a.x.as_deref().ok_or_else(|| anyhow!("--kind line needs --x FACTOR"))?;
            let x = t.col(xn)?;
            let mut chart = Chart::new(&title, xn, &a.metric);
            match &a.by {
                None => {
                    let mut p: Vec<(f64, f64)> = x.iter().copied().zip(m.iter().copied()).collect();
                    p.sort_by(|a, b| a.0.total_cmp(&b.0));
                    chart = chart.line("", p);
                }
                Some(bn) => {
                    let b = t.col(bn)?;
                    for g in distinct(&b) {
                        let mut p: Vec<(f64, f64)> =
                            (0..x.len()).filter(|&i| b[i] == g).map(|i| (x[i], m[i])).collect();
                        p.sort_by(|a, b| a.0.total_cmp(&b.0));
                        chart = chart.line(&format!("{bn} = {g}"), p);
                    }
                }
            }
            save(&chart, &a.output)?;
        }
        "hist" => {
            let (edges, w, counts) = histogram(&m, a.bins);
            let mut p = Vec::new();
            for (e, c) in edges.iter().zip(&counts) {
                p.push((*e, 0.0));
                p.push((*e, *c as f64));
                p.push((*e + w, *c as f64));
                p.push((*e + w, 0.0));
            }
            save(&Chart::new(&title, &a.metric, "cases").line("", p), &a.output)?;
        }
        "cdf" => {
            let mut p = Vec::new();
            let mut prev = 0.0;
            for (x, q) in ecdf(&m) {
                p.push((x, prev));
                p.push((x, q));
                prev = q;
            }
            save(&Chart::new(&title, &a.metric, "P(metric ≤ x)").line("", p), &a.output)?;
        }
        "trace" => {
            let case = t.col("case")?;
            let mut best = f64::INFINITY;
            let mut all = Vec::new();
            let mut bests = Vec::new();
            for (c, v) in case.iter().zip(&m) {
                all.push((*c, *v));
                if v.is_finite() && *v < best {
                    best = *v;
                }
                bests.push((*c, best));
            }
            save(
                &Chart::new(&title, "evaluation", &a.metric).line("evaluation", all).line("best so far", bests),
                &a.output,
            )?;
        }
        "heatmap" => {
            let xn = a.x.as_deref().ok_or_else(|| anyhow!("--kind heatmap needs --x FACTOR"))?;
            let yn = a.by.as_deref().ok_or_else(|| anyhow!("--kind heatmap needs --by FACTOR (the y axis)"))?;
            heatmap(&title, xn, yn, &t.col(xn)?, &t.col(yn)?, &m, &a.output)?;
        }
        k => bail!("--kind {k}: line, heatmap, hist, cdf or trace"),
    }
    eprintln!("aerostat: wrote {}", a.output.display());
    Ok(())
}

/// A heat map of `z` over the grid of distinct `x` and `y` values (blue low, red high), to `out`
/// (`.png` or `.svg`).
pub fn heatmap(title: &str, xn: &str, yn: &str, x: &[f64], y: &[f64], z: &[f64], out: &Path) -> Result<()> {
    let svg = heatmap_svg(title, xn, yn, x, y, z)?;
    match out.extension().and_then(|e| e.to_str()) {
        Some("svg") => std::fs::write(out, svg)?,
        Some("png") => svg_to_png(&svg, out)?,
        _ => bail!("{}: chart files end in .png or .svg", out.display()),
    }
    Ok(())
}

/// The heat map of [`heatmap`] as SVG text.
pub fn heatmap_svg(title: &str, xn: &str, yn: &str, x: &[f64], y: &[f64], z: &[f64]) -> Result<String> {
    let xs = distinct(x);
    let ys = distinct(y);
    if xs.is_empty() || ys.is_empty() {
        bail!("heat map: no data");
    }
    let fz: Vec<f64> = z.iter().copied().filter(|v| v.is_finite()).collect();
    let zlo = fz.iter().cloned().fold(f64::INFINITY, f64::min);
    let zhi = fz.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let color = |v: f64| -> RGBColor {
        let s = if zhi > zlo { ((v - zlo) / (zhi - zlo)).clamp(0.0, 1.0) } else { 0.5 };
        RGBColor((255.0 * s) as u8, (80.0 * (1.0 - (2.0 * s - 1.0).abs())) as u8, (255.0 * (1.0 - s)) as u8)
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1000, 700)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
        let title = format!("{title} (blue {zlo:.4e} … red {zhi:.4e})");
        let nx = xs.len() as f64;
        let ny = ys.len() as f64;
        let mut c = ChartBuilder::on(&root)
            .caption(&title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(-0.5..nx - 0.5, -0.5..ny - 0.5)
            .map_err(|e| anyhow!("{e}"))?;
        let xf = |v: &f64| xs.get(v.round().max(0.0) as usize).map(|x| format!("{x}")).unwrap_or_default();
        let yf = |v: &f64| ys.get(v.round().max(0.0) as usize).map(|y| format!("{y}")).unwrap_or_default();
        c.configure_mesh()
            .disable_mesh()
            .x_desc(xn)
            .y_desc(yn)
            .x_labels(xs.len().min(12))
            .y_labels(ys.len().min(12))
            .x_label_formatter(&xf)
            .y_label_formatter(&yf)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
        let cells = (0..z.len()).filter(|&i| z[i].is_finite()).filter_map(|i| {
            let xi = xs.iter().position(|&v| v == x[i])? as f64;
            let yi = ys.iter().position(|&v| v == y[i])? as f64;
            Some(Rectangle::new([(xi - 0.5, yi - 0.5), (xi + 0.5, yi + 0.5)], color(z[i]).filled()))
        });
        c.draw_series(cells).map_err(|e| anyhow!("{e}"))?;
        root.present().map_err(|e| anyhow!("{e}"))?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn histogram_and_ecdf_count_every_value() {
        let v = [0.0, 0.1, 0.5, 0.9, 1.0, f64::NAN];
        let (edges, w, c) = histogram(&v, 2);
        assert_eq!(edges, vec![0.0, 0.5]);
        assert_eq!(w, 0.5);
        assert_eq!(c, vec![2, 3]);
        let e = ecdf(&v);
        assert_eq!(e.len(), 5);
        assert_eq!(e[0], (0.0, 0.2));
        assert_eq!(e[4], (1.0, 1.0));
    }
}
