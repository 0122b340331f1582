//! Line charts as PNG: drawn with `plotters` into SVG, rendered with `resvg` (pure Rust; text
//! uses the system's fonts through `fontdb`, DejaVu Sans where available).

use anyhow::{anyhow, bail, Context, Result};
use plotters::prelude::*;
use std::path::Path;

/// One line of a chart.
#[derive(Clone, Debug)]
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
}

/// A line chart.
#[derive(Clone, Debug)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub width: u32,
    pub height: u32,
}

impl Chart {
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Chart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            width: 1000,
            height: 600,
        }
    }

    pub fn line(mut self, name: &str, points: Vec<(f64, f64)>) -> Self {
        self.series.push(Series { name: name.into(), points });
        self
    }
}

fn bounds(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return None;
    }
    if hi - lo <= 1e-12 * hi.abs().max(1.0) {
        let pad = 0.5 * hi.abs().max(1.0);
        return Some((lo - pad, hi + pad));
    }
    Some((lo, hi))
}

const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// The chart as SVG text.
pub fn to_svg(chart: &Chart) -> Result<String> {
    let all = || chart.series.iter().flat_map(|s| s.points.iter());
    let (x0, x1) = bounds(all().map(|p| p.0)).ok_or_else(|| anyhow!("{}: no finite data", chart.title))?;
    let (y0, y1) = bounds(all().map(|p| p.1)).ok_or_else(|| anyhow!("{}: no finite data", chart.title))?;
    let pad = 0.04 * (y1 - y0);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (chart.width, chart.height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
        let mut c = ChartBuilder::on(&root)
            .caption(&chart.title, ("sans-serif", 22))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
            .map_err(|e| anyhow!("{e}"))?;
        c.configure_mesh()
            .x_desc(&chart.x_label)
            .y_desc(&chart.y_label)
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 17))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
        for (i, s) in chart.series.iter().enumerate() {
            let color = COLORS[i % COLORS.len()];
            let pts: Vec<(f64, f64)> =
                s.points.iter().cloned().filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
            c.draw_series(LineSeries::new(pts, color.stroke_width(2)))
                .map_err(|e| anyhow!("{e}"))?
                .label(&s.name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        }
        if chart.series.len() > 1 || !chart.series.first().is_some_and(|s| s.name.is_empty()) {
            c.configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 15))
                .draw()
                .map_err(|e| anyhow!("{e}"))?;
        }
        root.present().map_err(|e| anyhow!("{e}"))?;
    }
    Ok(svg)
}

/// Renders SVG text to a PNG file.
pub fn svg_to_png(svg: &str, path: &Path) -> Result<()> {
    use resvg::{tiny_skia, usvg};
    let mut opt = usvg::Options::default();
    {
        let db = std::sync::Arc::make_mut(&mut opt.fontdb);
        db.load_system_fonts();
        let family = ["DejaVu Sans", "Liberation Sans", "Noto Sans", "FreeSans"]
            .into_iter()
            .find(|f| db.faces().any(|face| face.families.iter().any(|(n, _)| n == f)))
            .map(str::to_string)
            .or_else(|| db.faces().next().and_then(|f| f.families.first().map(|(n, _)| n.clone())));
        if let Some(f) = family {
            db.set_sans_serif_family(f);
        }
    }
    let tree = usvg::Tree::from_str(svg, &opt).context("parsing the chart SVG")?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).ok_or_else(|| anyhow!("empty chart"))?;
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    if let Some(dir) = path.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir)?;
        }
    }
    pixmap.save_png(path).with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}

/// Draws `chart` to `path` (`.png`, or `.svg` to keep the vector form).
pub fn save(chart: &Chart, path: &Path) -> Result<()> {
    let svg = to_svg(chart)?;
    match path.extension().and_then(|e| e.to_str()) {
        Some("svg") => std::fs::write(path, svg).with_context(|| format!("writing {}", path.display())),
        Some("png") => svg_to_png(&svg, path),
        _ => bail!("{}: chart files end in .png or .svg", path.display()),
    }
}

/// Reads columns `x` and `ys` of a CSV with a header row.
pub fn read_columns(csv_path: &Path, x: &str, ys: &[String]) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
    let mut r = csv::Reader::from_path(csv_path).with_context(|| format!("reading {}", csv_path.display()))?;
    let header = r.headers()?.clone();
    let col = |name: &str| -> Result<usize> {
        header.iter().position(|h| h == name).ok_or_else(|| {
            anyhow!(
                "{}: no column `{name}` (columns: {})",
                csv_path.display(),
                header.iter().collect::<Vec<_>>().join(", ")
            )
        })
    };
    let xi = col(x)?;
    let yi: Vec<usize> = ys.iter().map(|y| col(y)).collect::<Result<_>>()?;
    let (mut xs, mut yv) = (Vec::new(), vec![Vec::new(); ys.len()]);
    for rec in r.records() {
        let rec = rec?;
        let num = |i: usize| rec.get(i).and_then(|s| s.trim().parse::<f64>().ok()).unwrap_or(f64::NAN);
        xs.push(num(xi));
        for (k, &i) in yi.iter().enumerate() {
            yv[k].push(num(i));
        }
    }
    Ok((xs, yv))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_a_png_with_the_requested_size() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("c.png");
        let pts: Vec<_> = (0..100).map(|i| (i as f64, (i as f64 * 0.1).sin())).collect();
        let chart = Chart::new("sine", "x", "y")
            .line("sin", pts.clone())
            .line("half", pts.iter().map(|p| (p.0, 0.5 * p.1)).collect());
        save(&chart, &path).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        // IHDR width and height (big-endian at bytes 16..24)
        let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
        let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
        assert_eq!((w, h), (1000, 600));
        let svg = to_svg(&chart).unwrap();
        assert!(svg.contains("sine") && svg.contains("<polyline"), "{}", &svg[..200]);
    }

    #[test]
    fn constant_and_empty_data() {
        let c = Chart::new("flat", "x", "y").line("c", vec![(0.0, 2.0), (1.0, 2.0)]);
        assert!(to_svg(&c).is_ok());
        let e = Chart::new("empty", "x", "y").line("nan", vec![(f64::NAN, 1.0)]);
        assert!(to_svg(&e).is_err());
    }
}
