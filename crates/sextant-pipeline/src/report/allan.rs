//! The report of an Allan run: per panel of [`crate::allan::AllanPlot`] (one quantity in one
//! unit) the deviations on log-log axes with their confidence bands and fitted noise slopes,
//! and the identified noise terms in datasheet units.

use anyhow::Result;

use super::{Chart, Document, Series, Table, PALETTE};
use crate::allan::AllanResult;

/// The report of `result`, computed from `input`.
pub fn document(result: &AllanResult, input: &str) -> Result<Document> {
    let plot = result.plot_data()?;
    let mut panels = Vec::new();
    for p in &plot.panels {
        let mut c = Chart::new(
            &format!("Allan deviation: {} ({})", p.quantity, p.unit),
            "τ (s)",
            &format!("deviation ({})", p.unit),
            Vec::new(),
        );
        c.log_x = true;
        c.log_y = true;
        for (k, s) in p.series.iter().enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            let (x, y): (Vec<f32>, Vec<f32>) =
                s.curve.iter().map(|&(t, d)| (t as f32, d as f32)).unzip();
            c.series.push(Series::xy(&s.name, color, x, y));
            // The band polygon: upper ends by increasing τ, lower ends by decreasing τ.
            let (bx, by): (Vec<f32>, Vec<f32>) =
                s.band.iter().map(|&(t, d)| (t as f32, d as f32)).unzip();
            if !bx.is_empty() {
                c.series
                    .push(Series::xy(format!("{} confidence", s.name), color, bx, by).thin());
            }
            for (j, line) in s.fitted_lines.iter().enumerate() {
                c.series.push(
                    Series::xy(
                        format!("{} fit {}", s.name, j + 1),
                        "#000000",
                        line.iter().map(|p| p.0 as f32).collect(),
                        line.iter().map(|p| p.1 as f32).collect(),
                    )
                    .thin(),
                );
            }
            if let Some((t, d)) = s.bias_instability {
                c.series.push(
                    Series::xy(
                        format!("{} bias instability", s.name),
                        color,
                        vec![t as f32],
                        vec![d as f32],
                    )
                    .dots(),
                );
            }
        }
        c.note = "thin coloured lines: the confidence band's outline; black: the fitted slopes; \
                  dot: the bias-instability minimum"
            .into();
        panels.push(c.panel());
    }
    let mut rows = Vec::new();
    for column in &result.columns {
        for (key, value) in column.datasheet() {
            rows.push(vec![
                column.name.clone(),
                key.to_string(),
                value.map_or("not identified".into(), |v| format!("{v:.6e}")),
            ]);
        }
    }
    if !rows.is_empty() {
        panels.push(
            Table {
                title: "Identified noise terms (datasheet units)".into(),
                columns: vec!["column".into(), "term".into(), "value".into()],
                rows,
            }
            .panel(),
        );
    }
    Ok(Document {
        title: format!("Sextant Allan report: {input}"),
        subtitle: format!("input {input}; {} columns", result.columns.len()),
        panels,
    }
    .with_skipped_rows([&result.skipped_rows]))
}
