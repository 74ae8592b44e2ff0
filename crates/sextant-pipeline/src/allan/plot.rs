//! What an Allan plot shows, as data: one panel per quantity and unit (angular rate in deg/s,
//! specific force in g, …), and in each panel per column the deviation line, its confidence
//! band as a closed polygon, the fitted noise slopes and the bias-instability minimum, in the
//! column's own unit, on log-log axes that hold every point of the panel.

use anyhow::{bail, Result};

use super::{AllanColumn, AllanResult, Quantity};

/// One column on the plot.
#[derive(Debug, Clone, PartialEq)]
pub struct AllanPlotSeries {
    /// The column name (the legend).
    pub name: String,
    /// (τ s, deviation) of each point.
    pub curve: Vec<(f64, f64)>,
    /// The confidence band as a polygon: the upper ends by increasing τ, then the lower ends
    /// by decreasing τ (non-finite ends left out).
    pub band: Vec<(f64, f64)>,
    /// Each fitted line as a segment over its fitted range extended by a factor 3 each side
    /// (clipped to the panel's τ range).
    pub fitted_lines: Vec<[(f64, f64); 2]>,
    /// (τ s, deviation) of the bias-instability minimum, when identified.
    pub bias_instability: Option<(f64, f64)>,
}

/// The columns of one quantity written in one unit, on one pair of axes.
#[derive(Debug, Clone, PartialEq)]
pub struct AllanPanel {
    /// What the columns measure: `angular rate`, `specific force` or `other`.
    pub quantity: &'static str,
    /// Their unit (`deg/s`, `g`, …; empty for extra columns).
    pub unit: &'static str,
    /// τ axis range, s.
    pub tau_range_s: (f64, f64),
    /// Deviation axis range, with a margin of a factor 1.5 each side.
    pub deviation_range: (f64, f64),
    /// The columns, in the run's order.
    pub series: Vec<AllanPlotSeries>,
}

/// The data of an Allan plot.
#[derive(Debug, Clone, PartialEq)]
pub struct AllanPlot {
    /// The panels, in the order their first column appears in the run.
    pub panels: Vec<AllanPanel>,
}

fn quantity_name(q: Quantity) -> &'static str {
    match q {
        Quantity::Gyro => "angular rate",
        Quantity::Accel => "specific force",
        Quantity::Other => "other",
    }
}

impl AllanResult {
    /// The plot of every column; an error when a panel has no point with a positive finite
    /// deviation.
    pub fn plot_data(&self) -> Result<AllanPlot> {
        let mut groups: Vec<(Quantity, &'static str, Vec<&AllanColumn>)> = Vec::new();
        for c in &self.columns {
            match groups
                .iter_mut()
                .find(|(q, u, _)| *q == c.quantity && *u == c.unit.label)
            {
                Some(g) => g.2.push(c),
                None => groups.push((c.quantity, c.unit.label, vec![c])),
            }
        }
        let panels = groups
            .into_iter()
            .map(|(q, unit, columns)| panel(quantity_name(q), unit, &columns))
            .collect::<Result<_>>()?;
        Ok(AllanPlot { panels })
    }
}

fn panel(
    quantity: &'static str,
    unit: &'static str,
    columns: &[&AllanColumn],
) -> Result<AllanPanel> {
    let (mut t0, mut t1, mut y0, mut y1) = (f64::INFINITY, 0.0f64, f64::INFINITY, 0.0f64);
    for c in columns {
        let k = c.unit.per_library;
        for p in &c.curve.points {
            t0 = t0.min(p.tau_s);
            t1 = t1.max(p.tau_s);
            for y in [p.deviation_lo, p.deviation_hi, p.deviation] {
                let y = k * y;
                if y.is_finite() && y > 0.0 {
                    y0 = y0.min(y);
                    y1 = y1.max(y);
                }
            }
        }
    }
    if !(t1 > t0 && y1 > y0) {
        bail!("nothing to plot for the {quantity} columns");
    }
    let series = columns
        .iter()
        .map(|c| {
            let k = c.unit.per_library;
            let points = &c.curve.points;
            let band = points
                .iter()
                .filter(|p| p.deviation_hi.is_finite())
                .map(|p| (p.tau_s, k * p.deviation_hi))
                .chain(
                    points
                        .iter()
                        .rev()
                        .filter(|p| p.deviation_lo.is_finite())
                        .map(|p| (p.tau_s, k * p.deviation_lo)),
                )
                .collect();
            let fitted_lines = c
                .fitted_lines()
                .into_iter()
                .map(|(_, line)| {
                    let (a, b) = (
                        (line.tau_min_s / 3.0).max(t0),
                        (line.tau_max_s * 3.0).min(t1),
                    );
                    [(a, k * line.at(a)), (b, k * line.at(b))]
                })
                .collect();
            AllanPlotSeries {
                name: c.name.clone(),
                curve: points.iter().map(|p| (p.tau_s, k * p.deviation)).collect(),
                band,
                fitted_lines,
                bias_instability: c
                    .terms
                    .and_then(|t| t.bias_instability)
                    .map(|b| (b.tau_s, k * b.deviation_min)),
            }
        })
        .collect();
    Ok(AllanPanel {
        quantity,
        unit,
        tau_range_s: (t0, t1),
        deviation_range: (y0 / 1.5, y1 * 1.5),
        series,
    })
}
