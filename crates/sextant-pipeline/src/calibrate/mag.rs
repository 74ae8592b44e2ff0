//! Magnetometer hard/soft-iron calibration of a sensor CSV: m_c = soft_iron · (m − hard_iron)
//! (primer eq. 3.24), fitted in 3D (ellipsoid) or 2D (rotations about gravity, z left as is),
//! reported in the file's own unit.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{bail, Result};
use nalgebra::{Matrix3, Vector3};
use sextant::sensors::mag_calibration::{calibrate_2d, calibrate_3d};
use sextant_io::sensor_csv::SensorUnit;

use super::vectors;
use crate::progress::Progress;
use sextant_io::sensor_csv::BadRowPolicy;

use crate::series::{read_columns, read_schema, triad_column_names, ColumnKind};

pub use sextant::sensors::mag_calibration::MagFit;

/// The magnetometer samples of a file, in the file's own unit (the hard iron is reported in it).
#[derive(Debug, Clone)]
pub struct MagRecord {
    /// Sample times, s.
    pub t_s: Vec<f64>,
    /// The three columns as vectors.
    pub samples: Vec<Vector3<f64>>,
    /// The unit's name (`uT`, `gauss`, or the given columns' last name part).
    pub unit: String,
}

/// Reads the time and the three magnetometer columns of `path` in one pass: `columns` (x, y,
/// z) when given, else the header's `mag_*` triad; bad rows are handled by `bad_rows`.
pub fn read_mag(
    path: &Path,
    columns: &[String],
    bad_rows: BadRowPolicy,
    progress: &dyn Progress,
) -> Result<MagRecord> {
    let schema = read_schema(path)?;
    let names: Vec<String> = if columns.is_empty() {
        match triad_column_names(&schema, &schema.mag) {
            Some(names) => names.to_vec(),
            None => bail!(
                "{}: no magnetometer columns (mag_x_uT, …) in the header ({}); name them with \
                 --columns",
                path.display(),
                schema.columns.join(", ")
            ),
        }
    } else if columns.len() == 3 {
        columns.to_vec()
    } else {
        bail!(
            "--columns needs three names (x, y, z), got {}",
            columns.len()
        );
    };
    let mut refs: Vec<&str> = vec![schema.columns[schema.time.0].as_str()];
    refs.extend(names.iter().map(String::as_str));
    let mut read = read_columns(path, &refs, bad_rows, progress)?;
    let t_s = read.remove(0).values;
    let mut samples = vectors(&read);
    let unit = match (&schema.mag, read[0].kind) {
        // Sensor columns arrive in µT: convert back to the file's unit.
        (Some(triad), ColumnKind::Mag) => {
            samples
                .iter_mut()
                .for_each(|m| *m = m.map(|c| triad.unit.to_file(c)));
            triad.unit.suffix().to_string()
        }
        _ => names[0].rsplit('_').next().unwrap_or("").to_string(),
    };
    Ok(MagRecord { t_s, samples, unit })
}

/// How to fit a magnetometer calibration.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MagConfig {
    /// 2D calibration (rotations about gravity with the sensor level).
    pub two_d: bool,
    /// Reference field norm in the input's unit (`None`: the fit's mean semi-axis).
    pub field_norm: Option<f64>,
    /// Use only the samples with start < t_s < end (`None`: all).
    pub t_range_s: Option<(f64, f64)>,
}

/// A fitted magnetometer calibration with the samples it used.
#[derive(Debug, Clone)]
pub struct MagRun {
    /// Times of the samples used, s.
    pub t_s: Vec<f64>,
    /// The samples used (finite, inside the time range), in the file's unit.
    pub samples: Vec<Vector3<f64>>,
    /// The fit and its quality metrics (coverage, norm spread, heading error).
    pub fit: MagFit,
    /// The unit of the samples and of the hard iron.
    pub unit: String,
    /// Whether the fit is the 2D one.
    pub two_d: bool,
}

/// Fits the calibration to the finite samples of `record` inside the configured time range.
pub fn calibrate_mag(record: MagRecord, config: &MagConfig) -> Result<MagRun> {
    let (start, end) = config
        .t_range_s
        .unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
    let (t_s, samples): (Vec<f64>, Vec<Vector3<f64>>) = record
        .t_s
        .into_iter()
        .zip(record.samples)
        .filter(|(t, m)| *t > start && *t < end && m.iter().all(|c| c.is_finite()))
        .unzip();
    let fit = if config.two_d {
        calibrate_2d(&samples, config.field_norm)?
    } else {
        calibrate_3d(&samples, config.field_norm)?
    };
    Ok(MagRun {
        t_s,
        samples,
        fit,
        unit: record.unit,
        two_d: config.two_d,
    })
}

fn vec_toml(v: &Vector3<f64>) -> String {
    format!("[{:?}, {:?}, {:?}]", v[0], v[1], v[2])
}

fn mat_toml(m: &Matrix3<f64>) -> String {
    let rows: Vec<String> = (0..3).map(|i| vec_toml(&m.row(i).transpose())).collect();
    format!("[{}]", rows.join(", "))
}

/// What a magnetometer calibration plot shows: the projections before and after with the
/// reference circle, and the field norm over time before and after.
#[derive(Debug, Clone, PartialEq)]
pub struct MagPlot {
    /// Half-width of the projection axes: the largest component, plus 5 %.
    pub limit: f64,
    /// Raw samples (thinned to about 4000), file unit.
    pub raw: Vec<[f64; 3]>,
    /// The same samples calibrated.
    pub calibrated: Vec<[f64; 3]>,
    /// The reference field norm (the circle's radius and the norm plot's reference line).
    pub reference: f64,
    /// (t s, |m|) of the raw samples (thinned to about 8000).
    pub norms_raw: Vec<(f64, f64)>,
    /// (t s, |m|) of the calibrated samples.
    pub norms_calibrated: Vec<(f64, f64)>,
    /// First and last sample time, s ((0, 1) without samples).
    pub t_range_s: (f64, f64),
    /// Norm axis range: every norm and the reference, padded by 5 %.
    pub norm_range: (f64, f64),
}

impl MagRun {
    /// The calibration as TOML: mode, unit, hard and soft iron, field norm and a `[quality]`
    /// table.
    pub fn toml(&self) -> String {
        let (fit, unit) = (&self.fit, self.unit.as_str());
        let c = &fit.calibration;
        let mut s = String::new();
        let _ = write!(
            s,
            "# Magnetometer hard/soft-iron calibration (primer eq. 3.24):\n\
             # m_c = soft_iron · (m − hard_iron), hard_iron in the input's unit ({unit})\n\
             mode = \"{}\"\n\
             unit = \"{unit}\"\n\
             hard_iron = {}\n\
             soft_iron = {}\n\
             field_norm = {:?}\n\
             \n\
             [quality]\n\
             norm_mean_before = {:?}\n\
             norm_std_before = {:?}\n\
             norm_std_after = {:?}\n\
             coverage = {:?}\n\
             low_coverage = {}\n\
             heading_error_deg = {:?}\n",
            if self.two_d { "2d" } else { "3d" },
            vec_toml(&c.hard_iron),
            mat_toml(&c.soft_iron),
            fit.field_norm,
            fit.norm_mean_before,
            fit.norm_std_before,
            fit.norm_std_after,
            fit.coverage,
            fit.low_coverage,
            fit.heading_error_deg,
        );
        s
    }

    /// The data of the calibration plot.
    pub fn plot_data(&self) -> MagPlot {
        let samples = &self.samples;
        let after: Vec<Vector3<f64>> = samples
            .iter()
            .map(|m| self.fit.calibration.apply(m))
            .collect();
        let limit = samples
            .iter()
            .chain(&after)
            .flat_map(|v| v.iter().map(|c| c.abs()))
            .fold(0.0f64, f64::max)
            * 1.05;
        let step = (samples.len() / 4000).max(1);
        let thin = |v: &[Vector3<f64>]| -> Vec<[f64; 3]> {
            v.iter().step_by(step).map(|m| [m[0], m[1], m[2]]).collect()
        };
        let norm_step = (samples.len() / 8000).max(1);
        let norms = |v: &[Vector3<f64>]| -> Vec<(f64, f64)> {
            self.t_s
                .iter()
                .zip(v)
                .step_by(norm_step)
                .map(|(&t, m)| (t, m.norm()))
                .collect()
        };
        let (norms_raw, norms_calibrated) = (norms(samples), norms(&after));
        let reference = self.fit.field_norm;
        let t_range_s = (
            self.t_s.first().copied().unwrap_or(0.0),
            self.t_s.last().copied().unwrap_or(1.0),
        );
        let (lo, hi) = norms_raw
            .iter()
            .chain(&norms_calibrated)
            .fold((reference, reference), |(lo, hi), p| {
                (lo.min(p.1), hi.max(p.1))
            });
        let pad = 0.05 * (hi - lo).max(1e-9);
        MagPlot {
            limit,
            raw: thin(samples),
            calibrated: thin(&after),
            reference,
            norms_raw,
            norms_calibrated,
            t_range_s,
            norm_range: (lo - pad, hi + pad),
        }
    }
}
