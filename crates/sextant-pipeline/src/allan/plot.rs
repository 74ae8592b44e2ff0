//! What an Allan plot shows, as data: per column the deviation line, its confidence band as a
//! closed polygon, the fitted noise slopes and the bias-instability minimum, on log-log axes
//! that hold every point.

use anyhow::{bail, Result};

use super::AllanResult;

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
    /// Each fitted line as a segment over its fitted range extended by half a decade each side
    /// (clipped to the plot's τ range).
    pub fitted_lines: Vec<[(f64, f64); 2]>,
    /// (τ s, deviation) of the bias-instability minimum, when identified.
    pub bias_instability: Option<(f64, f64)>,
}

/// The data of an Allan plot.
#[derive(Debug, Clone, PartialEq)]
pub struct AllanPlot {
    /// τ axis range, s.
    pub tau_range_s: (f64, f64),
    /// Deviation axis range, with a margin of a factor 1.5 each side.
    pub deviation_range: (f64, f64),
    /// The columns, in the run's order.
    pub series: Vec<AllanPlotSeries>,
}

impl AllanResult {
    /// The plot of every column; an error when no point has a positive finite deviation.
    pub fn plot_data(&self) -> Result<AllanPlot> {
        let pts = self.columns.iter().flat_map(|c| c.curve.points.iter());
        let (mut t0, mut t1, mut y0, mut y1) = (f64::INFINITY, 0.0f64, f64::INFINITY, 0.0f64);
        for p in pts {
            t0 = t0.min(p.tau_s);
            t1 = t1.max(p.tau_s);
            for y in [p.deviation_lo, p.deviation_hi, p.deviation] {
                if y.is_finite() && y > 0.0 {
                    y0 = y0.min(y);
                    y1 = y1.max(y);
                }
            }
        }
        if !(t1 > t0 && y1 > y0) {
            bail!("nothing to plot");
        }
        let series = self
            .columns
            .iter()
            .map(|c| {
                let points = &c.curve.points;
                let band = points
                    .iter()
                    .filter(|p| p.deviation_hi.is_finite())
                    .map(|p| (p.tau_s, p.deviation_hi))
                    .chain(
                        points
                            .iter()
                            .rev()
                            .filter(|p| p.deviation_lo.is_finite())
                            .map(|p| (p.tau_s, p.deviation_lo)),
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
                        [(a, line.at(a)), (b, line.at(b))]
                    })
                    .collect();
                AllanPlotSeries {
                    name: c.name.clone(),
                    curve: points.iter().map(|p| (p.tau_s, p.deviation)).collect(),
                    band,
                    fitted_lines,
                    bias_instability: c
                        .terms
                        .and_then(|t| t.bias_instability)
                        .map(|b| (b.tau_s, b.deviation_min)),
                }
            })
            .collect();
        Ok(AllanPlot {
            tau_range_s: (t0, t1),
            deviation_range: (y0 / 1.5, y1 * 1.5),
            series,
        })
    }
}
