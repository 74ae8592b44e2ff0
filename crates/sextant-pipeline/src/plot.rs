//! Plot data of the run commands (`ins`, `ahrs`, `spp`) as figures: stacked panels of named
//! series, with vertical event markers and shaded time windows. A front end draws a
//! [`Figure`] without knowing which run made it; the runs build theirs from their output files
//! (`ins::plot`, `ahrs::plot`, `spp::plot`), decimated to [`MAX_POINTS`] per series.

use std::path::Path;

use anyhow::{bail, Result};

use sextant_io::sensor_csv::BadRowPolicy;

use crate::progress::Silent;
use crate::series::{read_columns, Column};

/// The most points a series keeps (rows are decimated evenly beyond it).
pub const MAX_POINTS: usize = 4000;

/// How a panel's series are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Lines through the points in order.
    Lines,
    /// One dot per point.
    Points,
}

/// One named series of (x, y) points; NaN points are gaps.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// The points, in the panel's axis units.
    pub points: Vec<(f64, f64)>,
}

/// A vertical line at `x` with a label (an event: alignment).
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Position on the x axis.
    pub x: f64,
    /// Label drawn beside it.
    pub label: String,
}

/// A shaded window of the x axis (a GNSS outage).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span {
    /// Start on the x axis.
    pub from: f64,
    /// End on the x axis.
    pub to: f64,
}

/// One chart of a figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Caption.
    pub title: String,
    /// x-axis description with its unit.
    pub x_label: String,
    /// y-axis description with its unit.
    pub y_label: String,
    /// Lines or dots.
    pub style: Style,
    /// Same metres per pixel on both axes (maps).
    pub equal_axes: bool,
    /// The series.
    pub series: Vec<Series>,
    /// Event markers.
    pub markers: Vec<Marker>,
    /// Shaded windows, with the legend text of all of them.
    pub spans: Vec<Span>,
    /// Legend text of the shaded windows.
    pub span_label: String,
}

impl Panel {
    /// A line panel with no markers or windows.
    pub fn lines(title: &str, x_label: &str, y_label: &str, series: Vec<Series>) -> Self {
        Self {
            title: title.to_string(),
            x_label: x_label.to_string(),
            y_label: y_label.to_string(),
            style: Style::Lines,
            equal_axes: false,
            series,
            markers: Vec::new(),
            spans: Vec::new(),
            span_label: String::new(),
        }
    }

    /// The x and y ranges covering every finite point, markers and windows, padded by 3 %
    /// (a unit range around a single value); with `equal_axes` the shorter side is widened to
    /// the longer.
    pub fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let mut x = (f64::INFINITY, f64::NEG_INFINITY);
        let mut y = x;
        let grow = |r: &mut (f64, f64), v: f64| {
            if v.is_finite() {
                *r = (r.0.min(v), r.1.max(v));
            }
        };
        for (px, py) in self.series.iter().flat_map(|s| s.points.iter()) {
            if px.is_finite() && py.is_finite() {
                grow(&mut x, *px);
                grow(&mut y, *py);
            }
        }
        for m in &self.markers {
            grow(&mut x, m.x);
        }
        for s in &self.spans {
            grow(&mut x, s.from);
            grow(&mut x, s.to);
        }
        if self.equal_axes {
            let half = 0.5 * (x.1 - x.0).max(y.1 - y.0);
            let (cx, cy) = (0.5 * (x.0 + x.1), 0.5 * (y.0 + y.1));
            x = (cx - half, cx + half);
            y = (cy - half, cy + half);
        }
        (pad(x), pad(y))
    }
}

fn pad((lo, hi): (f64, f64)) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        (0.0, 1.0)
    } else if hi - lo <= 0.0 {
        (lo - 0.5, hi + 0.5)
    } else {
        let p = 0.03 * (hi - lo);
        (lo - p, hi + p)
    }
}

/// A figure: panels stacked top to bottom.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// The panels.
    pub panels: Vec<Panel>,
}

/// Columns of an output CSV read whole, by name, in the file's own units.
pub(crate) struct Table {
    names: Vec<String>,
    columns: Vec<Column>,
}

impl Table {
    /// Reads `names` from the CSV at `path` (the sensor CSV rules: header with units, `t_s`).
    pub(crate) fn read(path: &Path, names: &[&str]) -> Result<Self> {
        let columns = read_columns(path, names, BadRowPolicy::Stop, &Silent)?;
        if columns.first().is_none_or(|c| c.values.is_empty()) {
            bail!("{}: no rows to plot", path.display());
        }
        Ok(Self {
            names: names.iter().map(|s| s.to_string()).collect(),
            columns,
        })
    }

    /// All values of column `name` (one of those read).
    pub(crate) fn column(&self, name: &str) -> &[f64] {
        let i = self
            .names
            .iter()
            .position(|n| n == name)
            .unwrap_or_else(|| unreachable!("column {name} was not requested"));
        &self.columns[i].values
    }

    /// The row indices kept for plotting: every k-th so that at most [`MAX_POINTS`] remain.
    pub(crate) fn rows(&self) -> impl Iterator<Item = usize> + Clone {
        let n = self.columns[0].values.len();
        (0..n).step_by(n.div_ceil(MAX_POINTS).max(1))
    }

    /// Seconds since the first row of the `t_s` column (the time axis of every timed panel).
    pub(crate) fn time(&self, i: usize) -> f64 {
        let t = self.column("t_s");
        t[i] - t[0]
    }

    /// Column `y` against [`Table::time`] at the kept rows.
    pub(crate) fn time_series(&self, name: &str, y: &str) -> Series {
        let ys = self.column(y);
        Series {
            name: name.to_string(),
            points: self.rows().map(|i| (self.time(i), ys[i])).collect(),
        }
    }

    /// The windows where the 0/1 column `flag` is 1, over every row (not only the kept ones),
    /// in [`Table::time`].
    pub(crate) fn time_spans(&self, flag: &str) -> Vec<Span> {
        let flags = self.column(flag);
        let mut spans = Vec::new();
        let mut start = None;
        for (i, &f) in flags.iter().enumerate() {
            match (f == 1.0, start) {
                (true, None) => start = Some(self.time(i)),
                (false, Some(from)) => {
                    spans.push(Span {
                        from,
                        to: self.time(i - 1),
                    });
                    start = None;
                }
                _ => {}
            }
        }
        if let Some(from) = start {
            spans.push(Span {
                from,
                to: self.time(flags.len() - 1),
            });
        }
        spans
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_pad_and_equalize() {
        let mut p = Panel::lines(
            "t",
            "x",
            "y",
            vec![Series {
                name: "a".into(),
                points: vec![(0.0, 0.0), (10.0, 2.0), (f64::NAN, 100.0)],
            }],
        );
        let ((x0, x1), (y0, y1)) = p.ranges();
        assert_eq!((x0, x1), (-0.3, 10.3));
        assert!((y0 + 0.06).abs() < 1e-12 && (y1 - 2.06).abs() < 1e-12);
        p.equal_axes = true;
        let ((x0, x1), (y0, y1)) = p.ranges();
        assert!(((x1 - x0) - (y1 - y0)).abs() < 1e-12);
        assert!((y0 - (1.0 - 5.3)).abs() < 1e-12);
    }

    #[test]
    fn flag_windows_cover_every_row() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("f.csv");
        std::fs::write(&path, "t_s,flag\n10,0\n11,1\n12,1\n13,0\n14,1\n15,1\n").unwrap();
        let t = Table::read(&path, &["t_s", "flag"]).unwrap();
        assert_eq!(
            t.time_spans("flag"),
            vec![Span { from: 1.0, to: 2.0 }, Span { from: 4.0, to: 5.0 }]
        );
        assert_eq!(t.rows().count(), 6);
        let empty = dir.path().join("e.csv");
        std::fs::write(&empty, "t_s,flag\n").unwrap();
        let err = Table::read(&empty, &["t_s", "flag"]).err().unwrap();
        assert!(err.to_string().contains("no rows to plot"), "{err}");
    }
}
