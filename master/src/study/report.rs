//! `aerostat study report DIR`: one self-contained HTML page of a study's results — what was run,
//! the factors and metrics of every case in a sortable table, the study's figures as inline SVG
//! and the failed cases with their errors. The page loads nothing from anywhere (no scripts, fonts
//! or styles from a network), so it can be mailed or archived beside the results.
//!
//! It reads only the results folder: `results.csv` (every case, in case order), `manifest.json`
//! (study name, factors, metrics and their units) and `study.toml` (shown as run; a `[search]` in
//! it adds the search's convergence trace).

use super::plot::{ecdf, heatmap_svg, histogram};
use super::results::{parse_num, FIXED, TABLE};
use crate::plot::{to_svg, Chart};
use anyhow::{bail, Context, Result};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// File name of the report inside the results folder.
pub const REPORT: &str = "report.html";

/// Cases from which a factor with that many distinct values is drawn as a distribution
/// (histogram and CDF of each metric) rather than as a line against the factor: a Monte Carlo
/// sample, not a grid.
const DISTRIBUTION_MIN_CASES: usize = 20;
/// More distinct values than this in the second factor, and the metric is drawn as a heat map
/// over the two factors instead of one line per value.
const MAX_LINES: usize = 8;
/// At most this many figures: a study with many metrics keeps a page a browser opens at once.
const MAX_FIGURES: usize = 40;

/// One results table, as read back from `results.csv`.
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn read(path: &Path) -> Result<Table> {
        let mut r = csv::ReaderBuilder::new()
            .flexible(true)
            .from_path(path)
            .with_context(|| format!("reading {}", path.display()))?;
        let header: Vec<String> = r.headers()?.iter().map(str::to_string).collect();
        if header.len() < FIXED.len() || header[..FIXED.len()] != FIXED {
            bail!("{}: not a study results table (its first columns are not {})", path.display(), FIXED.join(","));
        }
        let mut rows = Vec::new();
        for rec in r.records() {
            let rec = rec.with_context(|| format!("reading {}", path.display()))?;
            if rec.len() == header.len() {
                rows.push(rec.iter().map(str::to_string).collect());
            }
        }
        Ok(Table { header, rows })
    }

    fn index(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    fn ok(&self, row: &[String]) -> bool {
        row[1] == "ok"
    }

    /// The column's values over the `ok` rows.
    fn ok_values(&self, col: usize) -> Vec<f64> {
        self.rows.iter().filter(|r| self.ok(r)).map(|r| parse_num(&r[col])).collect()
    }
}

/// What the manifest says about the study.
struct Manifest {
    name: String,
    factors: Vec<String>,
    metrics: Vec<String>,
    units: serde_json::Map<String, serde_json::Value>,
    json: serde_json::Value,
}

impl Manifest {
    fn read(path: &Path) -> Result<Manifest> {
        let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        let json: serde_json::Value =
            serde_json::from_str(&text).with_context(|| format!("{}: not JSON", path.display()))?;
        let names = |key: &str| -> Vec<String> {
            json[key]
                .as_array()
                .map(|a| a.iter().filter_map(|v| v.as_str().map(str::to_string)).collect())
                .unwrap_or_default()
        };
        Ok(Manifest {
            name: json["study"].as_str().unwrap_or("study").to_string(),
            factors: names("factors"),
            metrics: names("metrics"),
            units: json["units"].as_object().cloned().unwrap_or_default(),
            json,
        })
    }

    fn unit(&self, column: &str) -> &str {
        self.units.get(column).and_then(|u| u.as_str()).unwrap_or("")
    }

    fn label(&self, column: &str) -> String {
        match self.unit(column) {
            "" => column.to_string(),
            u => format!("{column} ({u})"),
        }
    }
}

/// Text made safe for HTML element content and attribute values.
fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            c => o.push(c),
        }
    }
    o
}

fn distinct(v: &[f64]) -> Vec<f64> {
    let mut d: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    d.sort_by(f64::total_cmp);
    d.dedup();
    d
}

/// A figure: its caption and its SVG text.
struct Figure {
    caption: String,
    svg: String,
}

/// The figures a study's table calls for: a search's trace; each metric against the factors
/// that vary (lines, one per value of a second factor, or a heat map), or, for a sample of many
/// distinct factor values, each metric's histogram and CDF.
fn figures(t: &Table, m: &Manifest, search_metric: Option<&str>) -> Result<Vec<Figure>> {
    let mut out = Vec::new();
    if let Some(metric) = search_metric {
        if let (Some(ci), Some(mi)) = (t.index("case"), t.index(metric)) {
            let mut best = f64::INFINITY;
            let (mut all, mut bests) = (Vec::new(), Vec::new());
            for r in t.rows.iter().filter(|r| t.ok(r)) {
                let (c, v) = (parse_num(&r[ci]), parse_num(&r[mi]));
                all.push((c, v));
                if v < best {
                    best = v;
                }
                bests.push((c, best));
            }
            if all.iter().any(|p| p.1.is_finite()) {
                let chart = Chart::new(&format!("search: {metric}"), "evaluation", &m.label(metric))
                    .line("evaluation", all)
                    .line("best so far", bests);
                out.push(Figure { caption: format!("Search trace of {metric}"), svg: to_svg(&chart)? });
            }
        }
    }
    // Factors that vary, the one with the most distinct values first: it is the x axis, the
    // next one the lines (or the heat map's y axis).
    let mut varied: Vec<(usize, Vec<f64>)> = m
        .factors
        .iter()
        .filter_map(|f| t.index(f))
        .map(|i| (i, t.ok_values(i)))
        .filter(|(_, v)| distinct(v).len() > 1)
        .collect();
    varied.sort_by_key(|(_, v)| std::cmp::Reverse(distinct(v).len()));
    let n_ok = t.rows.iter().filter(|r| t.ok(r)).count();
    let sample = varied.first().is_some_and(|(_, v)| n_ok >= DISTRIBUTION_MIN_CASES && distinct(v).len() * 2 > n_ok);
    for metric in &m.metrics {
        if out.len() >= MAX_FIGURES {
            break;
        }
        let Some(mi) = t.index(metric) else { continue };
        let y = t.ok_values(mi);
        if !y.iter().any(|v| v.is_finite()) {
            continue;
        }
        let ylabel = m.label(metric);
        if sample || varied.is_empty() {
            let (edges, w, counts) = histogram(&y, 30);
            let mut p = Vec::new();
            for (e, c) in edges.iter().zip(&counts) {
                p.extend([(*e, 0.0), (*e, *c as f64), (*e + w, *c as f64), (*e + w, 0.0)]);
            }
            let hist = Chart::new(&format!("{metric}: histogram"), &ylabel, "cases").line("", p);
            out.push(Figure { caption: format!("Histogram of {metric} over {n_ok} cases"), svg: to_svg(&hist)? });
            let mut p = Vec::new();
            let mut prev = 0.0;
            for (x, q) in ecdf(&y) {
                p.extend([(x, prev), (x, q)]);
                prev = q;
            }
            let cdf = Chart::new(&format!("{metric}: empirical CDF"), &ylabel, "P(metric ≤ x)").line("", p);
            out.push(Figure { caption: format!("Empirical CDF of {metric}"), svg: to_svg(&cdf)? });
            continue;
        }
        let (xi, x) = &varied[0];
        let xname = &t.header[*xi];
        match varied.get(1) {
            Some((gi, g)) if distinct(g).len() > MAX_LINES => {
                let gname = &t.header[*gi];
                let svg = heatmap_svg(&format!("{metric} over {xname} and {gname}"), xname, gname, x, g, &y)?;
                out.push(Figure { caption: format!("{ylabel} over {xname} and {gname}"), svg });
            }
            by => {
                let mut chart = Chart::new(&format!("{metric} against {xname}"), &m.label(xname), &ylabel);
                let groups: Vec<Option<f64>> = match by {
                    Some((_, g)) => distinct(g).into_iter().map(Some).collect(),
                    None => vec![None],
                };
                for gv in groups {
                    let mut p: Vec<(f64, f64)> = (0..x.len())
                        .filter(|&i| gv.is_none_or(|gv| by.is_some_and(|(_, g)| g[i] == gv)))
                        .map(|i| (x[i], y[i]))
                        .collect();
                    p.sort_by(|a, b| a.0.total_cmp(&b.0));
                    let name = match (gv, by) {
                        (Some(v), Some((gi, _))) => format!("{} = {v}", t.header[*gi]),
                        _ => String::new(),
                    };
                    chart = chart.line(&name, p);
                }
                out.push(Figure { caption: format!("{ylabel} against {}", m.label(xname)), svg: to_svg(&chart)? });
            }
        }
    }
    Ok(out)
}

/// The metric a `[search]` of the study file optimises or finds a root of.
fn search_metric(study_toml: &str) -> Option<String> {
    let v: toml::Value = toml::from_str(study_toml).ok()?;
    v.get("search")?.get("metric")?.as_str().map(str::to_string)
}

const STYLE: &str = "body{font-family:sans-serif;margin:1.5em;color:#222}\
table{border-collapse:collapse;font-size:13px}th,td{border:1px solid #ccc;padding:2px 6px;text-align:right}\
th{background:#eee;cursor:pointer;position:sticky;top:0}th.asc::after{content:' \\25B2'}th.desc::after{content:' \\25BC'}\
td.text{text-align:left}tr.failed td{background:#fde8e8}figure{display:inline-block;margin:0.5em;vertical-align:top}\
figure svg{max-width:640px;height:auto;border:1px solid #ddd}pre{background:#f6f6f6;padding:0.5em;overflow:auto}\
.scroll{max-height:70vh;overflow:auto;display:inline-block}";

/// Sorts the table when a header is clicked: numerically where both cells are numbers (NaN last),
/// else as text; a second click reverses.
const SCRIPT: &str = r#"(function () {
  var table = document.getElementById('cases');
  if (!table) { return; }
  var heads = table.tHead.rows[0].cells;
  function key(cell) {
    var n = parseFloat(cell.getAttribute('data-v'));
    return isNaN(n) ? null : n;
  }
  Array.prototype.forEach.call(heads, function (th, col) {
    th.addEventListener('click', function () {
      var asc = !th.classList.contains('asc');
      Array.prototype.forEach.call(heads, function (h) { h.classList.remove('asc', 'desc'); });
      th.classList.add(asc ? 'asc' : 'desc');
      var body = table.tBodies[0];
      var rows = Array.prototype.slice.call(body.rows);
      rows.sort(function (a, b) {
        var x = key(a.cells[col]), y = key(b.cells[col]);
        var c;
        if (x !== null && y !== null) { c = x - y; }
        else if (x === null && y === null) { c = a.cells[col].textContent.localeCompare(b.cells[col].textContent); }
        else { return x === null ? 1 : -1; }
        return asc ? c : -c;
      });
      rows.forEach(function (r) { body.appendChild(r); });
    });
  });
})();"#;

/// Writes the report of the results folder `dir` to `output` (default `DIR/report.html`) and
/// returns its path.
pub fn write_report(dir: &Path, output: Option<&Path>) -> Result<PathBuf> {
    let table_path = dir.join(TABLE);
    if !table_path.exists() {
        bail!(
            "{}: no {TABLE} (the study has not finished: `aerostat study run --resume` completes it and writes the table)",
            dir.display()
        );
    }
    let t = Table::read(&table_path)?;
    let m = Manifest::read(&dir.join("manifest.json"))?;
    let study_toml = std::fs::read_to_string(dir.join("study.toml")).unwrap_or_default();
    let search = search_metric(&study_toml);
    let figs = figures(&t, &m, search.as_deref())?;
    let failed: Vec<&Vec<String>> = t.rows.iter().filter(|r| !t.ok(r)).collect();

    let mut h = String::new();
    let title = format!("Study {}", m.name);
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title><style>{STYLE}</style></head><body>\n<h1>{}</h1>\n",
        escape(&title),
        escape(&title)
    );
    let field = |k: &str| m.json[k].as_str().map(str::to_string).unwrap_or_else(|| m.json[k].to_string());
    let _ = writeln!(
        h,
        "<p>{} cases, {} failed; system <code>{}</code>; executor {}; aerostat {} (commit {}).</p>",
        t.rows.len(),
        failed.len(),
        escape(&field("system")),
        escape(&field("executor")),
        escape(&field("aerostat_version")),
        escape(&field("git_commit"))
    );

    h.push_str("<h2>Figures</h2>\n");
    if figs.is_empty() {
        h.push_str("<p>No figure: no metric has a finite value in a case that finished.</p>\n");
    }
    for f in &figs {
        let _ = writeln!(h, "<figure>{}<figcaption>{}</figcaption></figure>", f.svg, escape(&f.caption));
    }

    h.push_str("<h2>Cases</h2>\n<p>Click a column's header to sort by it.</p>\n<div class=\"scroll\"><table id=\"cases\"><thead><tr>");
    let shown: Vec<usize> = (0..t.header.len()).filter(|&i| t.header[i] != "error").collect();
    for &i in &shown {
        let _ = write!(h, "<th>{}</th>", escape(&m.label(&t.header[i])));
    }
    h.push_str("</tr></thead><tbody>\n");
    for r in &t.rows {
        let _ = write!(h, "<tr{}>", if t.ok(r) { "" } else { " class=\"failed\"" });
        for &i in &shown {
            let v = &r[i];
            if v.parse::<f64>().is_ok() {
                let _ = write!(h, "<td data-v=\"{}\">{}</td>", escape(v), escape(v));
            } else {
                let _ = write!(h, "<td class=\"text\">{}</td>", escape(v));
            }
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</tbody></table></div>\n");

    let _ = writeln!(h, "<h2>Failed cases ({})</h2>", failed.len());
    if failed.is_empty() {
        h.push_str("<p>None.</p>\n");
    } else {
        h.push_str("<table id=\"failures\"><thead><tr><th>case</th><th>error</th></tr></thead><tbody>\n");
        for r in &failed {
            let _ = writeln!(h, "<tr><td>{}</td><td class=\"text\">{}</td></tr>", escape(&r[0]), escape(&r[2]));
        }
        h.push_str("</tbody></table>\n");
    }
    if !study_toml.is_empty() {
        let _ = writeln!(h, "<h2>Study file</h2>\n<pre>{}</pre>", escape(&study_toml));
    }
    let _ = write!(h, "<script>{SCRIPT}</script>\n</body></html>\n");

    let out = output.map(Path::to_path_buf).unwrap_or_else(|| dir.join(REPORT));
    std::fs::write(&out, h).with_context(|| format!("writing {}", out.display()))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escape_leaves_no_markup() {
        assert_eq!(escape("<a href=\"x\">&'</a>"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;");
    }

    #[test]
    fn search_metric_is_read_from_the_study_file() {
        assert_eq!(search_metric("[search]\nmethod = \"bisection\"\nmetric = \"e\"\n").as_deref(), Some("e"));
        assert_eq!(search_metric("name = \"x\"\n"), None);
    }
}
