//! Plot-file helpers shared by the subcommands that draw (`allan`, `calibrate`, `budget`,
//! `ins`, `ahrs`, `spp`): format from the file name, plotters errors as anyhow errors, the
//! embedded font, and the drawing of the pipeline's time-series figures.

use std::io::Write as _;
use std::path::Path;

use anyhow::{bail, Context, Result};
use image::ImageEncoder as _;
use plotters::chart::SeriesAnno;
use plotters::coord::Shift;
use plotters::prelude::{
    BitMapBackend, Cartesian2d, ChartBuilder, ChartContext, Circle, Color, DrawingArea,
    DrawingAreaErrorKind, DrawingBackend, FontStyle, IntoDrawingArea, IntoLogRange, LineSeries,
    LogCoord, Palette, Palette99, PathElement, Rectangle, SVGBackend, SeriesLabelPosition, Text,
    BLACK, WHITE,
};
use sextant_pipeline::atomic;
use sextant_pipeline::plot::{Figure, Panel, Style};

/// Converts a plotters error into anyhow.
pub fn plot_err<E: std::error::Error + Send + Sync + 'static>(
    e: DrawingAreaErrorKind<E>,
) -> anyhow::Error {
    anyhow::anyhow!("plot: {e}")
}

/// Plot file formats.
pub enum PlotKind {
    /// PNG through the bitmap backend.
    Png,
    /// SVG.
    Svg,
}

/// The plot format from the file extension.
pub fn plot_kind(path: &Path) -> Result<PlotKind> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("png") => Ok(PlotKind::Png),
        Some("svg") => Ok(PlotKind::Svg),
        Some(ext) => bail!(
            "--plot {}: unsupported extension .{ext}: use .png or .svg",
            path.display()
        ),
        None => bail!("--plot {}: give a .png or .svg file name", path.display()),
    }
}

/// The plot font: Roboto Regular (Apache-2.0, `fonts/LICENSE-Apache-2.0`), compiled into the
/// binary so that every plot carries its text whatever fonts the machine has.
const FONT_TTF: &[u8] = include_bytes!("../../fonts/Roboto-Regular.ttf");

/// The family name plot text is drawn in (registered by [`register_font`]).
pub const FONT: &str = "sans-serif";

/// Registers the embedded font as [`FONT`] for plotters' ab_glyph text, once per process.
pub fn register_font() -> Result<()> {
    static REGISTERED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    if *REGISTERED
        .get_or_init(|| plotters::style::register_font(FONT, FontStyle::Normal, FONT_TTF).is_ok())
    {
        Ok(())
    } else {
        bail!("plot: the embedded font (Roboto Regular) could not be loaded")
    }
}

/// A log-log chart on `root`, cleared to white, with a caption and axis descriptions.
pub fn log_log_chart<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    caption: &str,
    (x_desc, y_desc): (&str, &str),
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Result<LogLogChart<'a, DB>>
where
    DB::ErrorType: 'static,
{
    register_font()?;
    root.fill(&WHITE).map_err(plot_err)?;
    let mut chart = ChartBuilder::on(root)
        .margin(20)
        .caption(caption, (FONT, 24))
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .y_label_formatter(&|y| format!("{y:.0e}"))
        .draw()
        .map_err(plot_err)?;
    Ok(chart)
}

/// The chart type [`log_log_chart`] returns.
pub type LogLogChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<LogCoord<f64>, LogCoord<f64>>>;

/// Height of one panel of a [`Figure`], px (panels are stacked, 1100 px wide).
const PANEL_HEIGHT_PX: u32 = 420;

/// Writes a plot of `(width, height)` px to `path`, PNG or SVG by its extension: `png` or
/// `svg` (the same drawing on the two backends) draws it in memory, and the encoded file is
/// then written atomically like every other output (`sextant_pipeline::atomic`): a failed or
/// killed run leaves an existing plot as it was and no partial one.
pub fn save_plot(
    path: &Path,
    (width, height): (u32, u32),
    png: impl FnOnce(DrawingArea<BitMapBackend<'_>, Shift>) -> Result<()>,
    svg: impl FnOnce(DrawingArea<SVGBackend<'_>, Shift>) -> Result<()>,
) -> Result<()> {
    let bytes = match plot_kind(path)? {
        PlotKind::Png => {
            let mut rgb = vec![0u8; width as usize * height as usize * 3];
            png(BitMapBackend::with_buffer(&mut rgb, (width, height)).into_drawing_area())
                .with_context(|| format!("--plot {}", path.display()))?;
            // The encoder and settings plotters' own PNG file output uses (`image::save_buffer`).
            let mut encoded = Vec::new();
            image::codecs::png::PngEncoder::new(&mut encoded)
                .write_image(&rgb, width, height, image::ColorType::Rgb8)
                .with_context(|| format!("--plot {}: encoding the PNG", path.display()))?;
            encoded
        }
        PlotKind::Svg => {
            let mut text = String::new();
            svg(SVGBackend::with_string(&mut text, (width, height)).into_drawing_area())
                .with_context(|| format!("--plot {}", path.display()))?;
            text.into_bytes()
        }
    };
    atomic::write_file(path, |mut w| {
        w.write_all(&bytes)
            .and_then(|()| w.flush())
            .with_context(|| format!("writing {}", path.display()))
    })
}

/// Draws `figure` (the pipeline's plot data of `ins`, `ahrs` or `spp`) to `path`, PNG or SVG
/// by its extension.
pub fn draw_figure(path: &Path, figure: &Figure) -> Result<()> {
    let size = (1100, PANEL_HEIGHT_PX * figure.panels.len().max(1) as u32);
    save_plot(
        path,
        size,
        |root| draw_panels(root, figure),
        |root| draw_panels(root, figure),
    )
}

fn draw_panels<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, figure: &Figure) -> Result<()>
where
    DB::ErrorType: 'static,
{
    register_font()?;
    root.fill(&WHITE).map_err(plot_err)?;
    for (area, panel) in root
        .split_evenly((figure.panels.len().max(1), 1))
        .iter()
        .zip(&figure.panels)
    {
        draw_panel(area, panel)?;
    }
    root.present().map_err(plot_err)?;
    Ok(())
}

/// The runs of consecutive finite points of `points` (NaN points are gaps in a line).
fn finite_runs(points: &[(f64, f64)]) -> impl Iterator<Item = &[(f64, f64)]> {
    points
        .split(|(x, y)| !(x.is_finite() && y.is_finite()))
        .filter(|run| !run.is_empty())
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let ((x0, x1), (y0, y1)) = panel.ranges();
    let mut chart = ChartBuilder::on(area)
        .margin(15)
        .caption(&panel.title, (FONT, 20))
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .draw()
        .map_err(plot_err)?;
    let shade = BLACK.mix(0.12);
    for (k, span) in panel.spans.iter().enumerate() {
        let drawn = chart
            .draw_series(std::iter::once(Rectangle::new(
                [(span.from, y0), (span.to, y1)],
                shade.filled(),
            )))
            .map_err(plot_err)?;
        if k == 0 {
            drawn
                .label(panel.span_label.as_str())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 20, y + 5)], shade.filled())
                });
        }
    }
    for (i, series) in panel.series.iter().enumerate() {
        let color = Palette99::pick(i).to_rgba();
        let legend = |anno: &mut SeriesAnno<DB>| {
            anno.label(series.name.as_str()).legend(move |(x, y)| {
                PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2))
            });
        };
        match panel.style {
            Style::Lines => {
                for (k, run) in finite_runs(&series.points).enumerate() {
                    let drawn = chart
                        .draw_series(LineSeries::new(run.iter().copied(), color.stroke_width(2)))
                        .map_err(plot_err)?;
                    if k == 0 {
                        legend(drawn);
                    }
                }
            }
            Style::Points => legend(
                chart
                    .draw_series(
                        finite_runs(&series.points)
                            .flatten()
                            .map(|&p| Circle::new(p, 2, color.filled())),
                    )
                    .map_err(plot_err)?,
            ),
        }
    }
    for marker in &panel.markers {
        chart
            .draw_series(std::iter::once(PathElement::new(
                [(marker.x, y0), (marker.x, y1)],
                BLACK.stroke_width(1),
            )))
            .map_err(plot_err)?;
        chart
            .draw_series(std::iter::once(Text::new(
                marker.label.clone(),
                (marker.x, y1),
                (FONT, 14),
            )))
            .map_err(plot_err)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font((FONT, 14))
        .draw()
        .map_err(plot_err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::prelude::IntoFont;
    use sextant_pipeline::plot::{Marker, Series, Span};

    /// Pixels that differ from white in an RGB buffer.
    fn inked(buffer: &[u8]) -> usize {
        buffer
            .chunks(3)
            .filter(|p| p.iter().any(|&c| c < 200))
            .count()
    }

    #[test]
    fn the_embedded_font_draws_text() {
        register_font().unwrap();
        let (w, h) = (200u32, 60u32);
        let mut buffer = vec![255u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
            root.draw(&Text::new(
                "Sextant 12.5 °",
                (5, 15),
                (FONT, 24).into_font(),
            ))
            .unwrap();
            root.present().unwrap();
        }
        // A 24 px line of 14 glyphs inks a few hundred pixels; no font would ink none.
        let n = inked(&buffer);
        assert!(n > 300, "{n} text pixels");
    }

    #[test]
    fn figure_captions_are_drawn() {
        let panel = |title: &str| Panel {
            markers: vec![Marker {
                x: 5.0,
                label: "aligned".into(),
            }],
            spans: vec![Span { from: 2.0, to: 3.0 }],
            span_label: "outage".into(),
            ..Panel::lines(
                title,
                "t [s]",
                "m",
                vec![Series {
                    name: "a".into(),
                    points: vec![(0.0, 1.0), (f64::NAN, 0.0), (10.0, 2.0), (11.0, 3.0)],
                }],
            )
        };
        let figure = Figure {
            panels: vec![panel("first panel caption"), panel("second")],
        };
        let (w, h) = (1100u32, 2 * PANEL_HEIGHT_PX);
        let mut buffer = vec![255u8; (w * h * 3) as usize];
        draw_panels(
            BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area(),
            &figure,
        )
        .unwrap();
        // The caption band of the first panel (above the plotting area, 15 px margin) holds
        // the caption's glyphs: text, not only lines.
        let row = (w * 3) as usize;
        let band = &buffer[15 * row..38 * row];
        let n = inked(band);
        assert!(n > 200, "{n} caption pixels");
        let dir = tempfile::tempdir().unwrap();
        let svg = dir.path().join("f.svg");
        draw_figure(&svg, &figure).unwrap();
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.contains("first panel caption") && text.contains("aligned"));
        assert!(draw_figure(&dir.path().join("f.pdf"), &figure).is_err());
    }

    /// A plot that fails while drawing leaves the existing file as it was and no temporary;
    /// one that succeeds holds the same bytes plotters' own file backend writes.
    #[test]
    fn plots_are_written_atomically_and_as_plotters_writes_them() {
        let dir = tempfile::tempdir().unwrap();
        let png = dir.path().join("p.png");
        std::fs::write(&png, "old").unwrap();
        let e = save_plot(&png, (40, 30), |_| bail!("drawing failed"), |_| Ok(())).unwrap_err();
        assert!(format!("{e:#}").contains("drawing failed"), "{e:#}");
        assert_eq!(std::fs::read(&png).unwrap(), b"old");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        let figure = Figure {
            panels: vec![Panel::lines(
                "p",
                "t [s]",
                "m",
                vec![Series {
                    name: "a".into(),
                    points: vec![(0.0, 1.0), (1.0, 2.0)],
                }],
            )],
        };
        // plotters writing the files itself, as before.
        let size = (1100, PANEL_HEIGHT_PX);
        let direct = |ext: &str| dir.path().join(format!("direct.{ext}"));
        let (png_direct, svg_direct) = (direct("png"), direct("svg"));
        draw_panels(
            BitMapBackend::new(&png_direct, size).into_drawing_area(),
            &figure,
        )
        .unwrap();
        draw_panels(
            SVGBackend::new(&svg_direct, size).into_drawing_area(),
            &figure,
        )
        .unwrap();
        for ext in ["png", "svg"] {
            let atomic = dir.path().join(format!("p.{ext}"));
            draw_figure(&atomic, &figure).unwrap();
            let read = |p: &Path| std::fs::read(p).unwrap();
            assert!(read(&atomic) == read(&direct(ext)), "{ext} differs");
        }
    }
}
