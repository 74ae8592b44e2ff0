//! Self-contained HTML reports of a run: the panels a navigation engineer looks at (track,
//! states with their ±3σ bands, errors against truth, innovations against their gate, biases,
//! Allan curves, calibration fits) as data, and the one HTML file that draws them.
//!
//! A report is a [`Document`]: a title and a list of [`Panel`]s, each a [`Chart`] or a
//! [`Table`]. [`Document::html`] serializes it as JSON into a page that also inlines the
//! charting library (uPlot, MIT, vendored under `assets/vendor/uplot/`) and the page's own
//! script and style, so the file opens with no network access. Long records are reduced by
//! [`downsample`] (minimum and maximum per bucket, so that peaks survive).
//!
//! One module per run kind builds its document: [`ins`] (from the navigation CSV and, when
//! the report is written by the run itself, the run's [`crate::ins::Report`], whose panels
//! are [`filter`]'s), [`ahrs`],
//! [`spp`], [`allan`] and [`calibrate`].

pub mod ahrs;
pub mod allan;
pub mod calibrate;
pub mod downsample;
pub mod filter;
pub mod innovations;
pub mod ins;
pub mod spp;

use std::path::Path;

use anyhow::Context;
use serde::Serialize;

/// The charting library's script (uPlot 1.6.32, `dist/uPlot.iife.min.js` of the npm package).
const UPLOT_JS: &str = include_str!("../../assets/vendor/uplot/uPlot.iife.min.js");
/// The charting library's style sheet (`dist/uPlot.min.css`).
const UPLOT_CSS: &str = include_str!("../../assets/vendor/uplot/uPlot.min.css");
/// The page's script: builds every panel from the embedded document.
const REPORT_JS: &str = include_str!("../../assets/report/report.js");
/// The page's style sheet.
const REPORT_CSS: &str = include_str!("../../assets/report/report.css");

/// Buckets of a time-series chart: each keeps its minimum and maximum, so a chart holds at
/// most twice this many points per series — one bucket per pixel of the widest chart the
/// page draws (1200 px).
pub const TIME_BUCKETS: usize = 1200;

/// Colours of the series, in order (one per axis: x red, y green, z blue, then others).
pub const PALETTE: [&str; 8] = [
    "#d62728", "#2ca02c", "#1f77b4", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
];

/// A whole report.
#[derive(Debug, Clone, Serialize)]
pub struct Document {
    /// Title of the page.
    pub title: String,
    /// One line under the title (input files, time origin).
    pub subtitle: String,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
}

/// One panel of a report.
#[derive(Debug, Clone, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Panel {
    /// An interactive chart.
    Chart(Chart),
    /// A table of text cells.
    Table(Table),
    /// One line of text: what a report leaves out and why (a quantity the run did not
    /// estimate), so that no panel is silently missing.
    Note(Note),
}

/// A one-line panel.
#[derive(Debug, Clone, Serialize)]
pub struct Note {
    /// Title of the panel.
    pub title: String,
    /// The line.
    pub text: String,
}

impl Note {
    /// The note `text` under `title`, as a panel.
    pub fn panel(title: &str, text: impl Into<String>) -> Panel {
        Panel::Note(Self {
            title: title.to_string(),
            text: text.into(),
        })
    }
}

/// A chart: either series over one shared, increasing x (`x` non-empty), or a scatter of
/// series that each carry their own x (`x` empty), drawn with equal-looking axes.
#[derive(Debug, Clone, Serialize)]
pub struct Chart {
    /// Title above the chart.
    pub title: String,
    /// x axis label, with its unit.
    pub x_label: String,
    /// y axis label, with its unit.
    pub y_label: String,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// The shared x of every series (empty for a scatter chart).
    pub x: Vec<f64>,
    /// The series.
    pub series: Vec<Series>,
    /// Filled bands between two series, as indices into `series` (upper, lower).
    pub bands: Vec<[usize; 2]>,
    /// A note under the chart (what is drawn, how it was reduced).
    pub note: String,
}

/// One series of a chart (NaN values are gaps).
#[derive(Debug, Clone, Serialize)]
pub struct Series {
    /// Legend label, with its unit.
    pub label: String,
    /// Stroke colour (CSS).
    pub color: String,
    /// Own x values (scatter charts only; empty otherwise).
    #[serde(serialize_with = "six_digits")]
    pub x: Vec<f32>,
    /// y values.
    #[serde(serialize_with = "six_digits")]
    pub y: Vec<f32>,
    /// Draw the values as dots, not as a line.
    pub points: bool,
    /// A thin line without legend value (the edge of a band, a threshold).
    pub thin: bool,
}

/// A table.
#[derive(Debug, Clone, Serialize)]
pub struct Table {
    /// Title above the table.
    pub title: String,
    /// Column headers.
    pub columns: Vec<String>,
    /// Rows of cells.
    pub rows: Vec<Vec<String>>,
}

impl Series {
    /// A line over the chart's shared x.
    pub fn line(label: impl Into<String>, color: &str, y: Vec<f32>) -> Self {
        Self {
            label: label.into(),
            color: color.to_string(),
            x: Vec::new(),
            y,
            points: false,
            thin: false,
        }
    }

    /// The same series drawn as dots.
    pub fn dots(mut self) -> Self {
        self.points = true;
        self
    }

    /// The same series drawn thin (a band edge or a threshold).
    pub fn thin(mut self) -> Self {
        self.thin = true;
        self
    }

    /// A series with its own x (scatter charts).
    pub fn xy(label: impl Into<String>, color: &str, x: Vec<f32>, y: Vec<f32>) -> Self {
        Self {
            x,
            ..Self::line(label, color, y)
        }
    }
}

impl Chart {
    /// An empty chart over the shared `x`.
    pub fn new(title: &str, x_label: &str, y_label: &str, x: Vec<f64>) -> Self {
        Self {
            title: title.to_string(),
            x_label: x_label.to_string(),
            y_label: y_label.to_string(),
            log_x: false,
            log_y: false,
            x,
            series: Vec::new(),
            bands: Vec::new(),
            note: String::new(),
        }
    }

    /// Adds a line and, when `sigma` is given, its ±3σ band (two thin edge series and a fill).
    pub fn with_band(&mut self, label: &str, color: &str, y: Vec<f32>, sigma: Option<Vec<f32>>) {
        match sigma {
            Some(s) => self.with_band_about(Series::line(label, color, y), None, &s, 3.0, "σ"),
            None => self.series.push(Series::line(label, color, y)),
        }
    }

    /// Adds `series` and the band `centre ± k·sigma` around the constant `centre` (zero for
    /// an innovation) or, without one, around the series itself; the band's edges are
    /// labelled `+{k}{what}` and `−{k}{what}`.
    pub fn with_band_about(
        &mut self,
        series: Series,
        centre: Option<f32>,
        sigma: &[f32],
        k: f32,
        what: &str,
    ) {
        let index = self.series.len();
        let edge = |sign: f32| -> Vec<f32> {
            series
                .y
                .iter()
                .zip(sigma)
                .map(|(v, s)| centre.unwrap_or(*v) + sign * k * s)
                .collect()
        };
        let (upper, lower) = (edge(1.0), edge(-1.0));
        let (label, color) = (series.label.clone(), series.color.clone());
        let k = if k == 1.0 {
            String::new()
        } else {
            k.to_string()
        };
        self.series.push(series);
        self.series
            .push(Series::line(format!("{label} +{k}{what}"), &color, upper).thin());
        self.series
            .push(Series::line(format!("{label} −{k}{what}"), &color, lower).thin());
        self.bands.push([index + 1, index + 2]);
    }

    /// The chart as a panel.
    pub fn panel(self) -> Panel {
        Panel::Chart(self)
    }
}

impl Table {
    /// A two-column table of names and values.
    pub fn key_values(title: &str, rows: Vec<(String, String)>) -> Self {
        Self {
            title: title.to_string(),
            columns: vec!["quantity".into(), "value".into()],
            rows: rows.into_iter().map(|(k, v)| vec![k, v]).collect(),
        }
    }

    /// The table as a panel.
    pub fn panel(self) -> Panel {
        Panel::Table(self)
    }
}

/// Serializes `values` rounded to six significant digits (NaN as `null`): what a chart can
/// show, in about half the characters of a full single-precision number.
fn six_digits<S: serde::Serializer>(values: &[f32], s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(values.len()))?;
    for &v in values {
        seq.serialize_element(&round_six(v))?;
    }
    seq.end()
}

/// `v` rounded to six significant digits; the shortest text of the result has at most six.
fn round_six(v: f32) -> f32 {
    if !v.is_finite() || v == 0.0 {
        return v;
    }
    let v = f64::from(v);
    let scale = 10f64.powi(5 - v.abs().log10().floor() as i32);
    ((v * scale).round() / scale) as f32
}

/// `</` inside the embedded JSON would end the script element: escape the slash.
fn script_safe(json: &str) -> String {
    json.replace("</", "<\\/")
}

impl Document {
    /// The report as one HTML page: the library, the page script and style, and the document
    /// as JSON, all inline.
    pub fn html(&self) -> anyhow::Result<String> {
        let data = script_safe(&serde_json::to_string(self).context("report data")?);
        let title = html_escape(&self.title);
        Ok(format!(
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
             <title>{title}</title>\n<style>\n{UPLOT_CSS}\n{REPORT_CSS}\n</style>\n</head>\n\
             <body>\n<header><h1>{title}</h1><p>{}</p></header>\n<main id=\"panels\"></main>\n\
             <footer>Written by Sextant {}. Charts: uPlot 1.6.32 (MIT licence, © Leon \
             Sorokin). Drag to zoom, double-click to reset.</footer>\n\
             <script id=\"report-data\" type=\"application/json\">{data}</script>\n\
             <script>\n{UPLOT_JS}\n</script>\n<script>\n{REPORT_JS}\n</script>\n\
             </body>\n</html>\n",
            html_escape(&self.subtitle),
            env!("CARGO_PKG_VERSION"),
        ))
    }

    /// Writes the report to `path`.
    pub fn write(&self, path: &Path) -> anyhow::Result<()> {
        crate::atomic::write_text(path, &self.html()?)
    }
}

/// `text` with the HTML special characters escaped.
fn html_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A value for a table cell: `digits` decimals, or `—` when not finite.
pub fn cell(value: f64, digits: usize) -> String {
    if value.is_finite() {
        format!("{value:.digits$}")
    } else {
        "—".to_string()
    }
}

/// Times relative to `t0_s`, rounded to 0.1 ms (short text, enough for any chart).
pub fn since(t0_s: f64, t_s: impl Iterator<Item = f64>) -> Vec<f64> {
    t_s.map(|t| ((t - t0_s) * 1e4).round() / 1e4).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn html_is_self_contained_and_escapes_the_data() {
        let mut chart = Chart::new("t", "t (s)", "v", vec![0.0, 1.0]);
        chart.with_band(
            "a</script>",
            PALETTE[0],
            vec![1.0, f32::NAN],
            Some(vec![0.5, 0.5]),
        );
        let doc = Document {
            title: "A & B".into(),
            subtitle: String::new(),
            panels: vec![chart.panel()],
        };
        let html = doc.html().unwrap();
        assert!(html.contains("<title>A &amp; B</title>"));
        assert!(
            !html.contains("a</script>"),
            "the data cannot close its script element"
        );
        assert!(!html.contains("<script src="), "no external script");
        // The band's edges are ±3σ and the NaN is a JSON null (a gap).
        assert!(html.contains("[2.5,null]") && html.contains("[-0.5,null]"));
    }

    #[test]
    fn values_are_written_with_six_significant_digits() {
        assert_eq!(round_six(-0.038_000_003).to_string(), "-0.038");
        assert_eq!(round_six(123_456.78).to_string(), "123457");
        assert_eq!(round_six(1.234_567_8e-7).to_string(), "0.000000123457");
        assert!(round_six(f32::NAN).is_nan());
    }
}
