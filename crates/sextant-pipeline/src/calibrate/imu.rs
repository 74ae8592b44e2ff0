//! IMU tumble calibration of a sensor CSV (primer eq. 3.1): static intervals found by a
//! rolling-variance detector, accelerometer scale/misalignment/bias fitted to the local
//! gravity magnitude, gyro bias, and optionally the gyro g-sensitivity and the bias
//! temperature polynomials from a `temp_c` column.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use sextant::sensors::gyro_static::{fit_gyro_static, GyroStaticOptions};
use sextant::sensors::imu_calibration::{
    calibrate_accel_temperature, calibrate_tumble, AccelModel, StaticDetector, StaticInterval,
};

use super::vectors;
use crate::progress::Progress;
use sextant_io::sensor_csv::BadRowPolicy;

use crate::series::{read_columns, read_schema, triad_column_names};

pub use sextant::sensors::imu_calibration::ImuCalibration;

/// Default local gravity magnitude: standard gravity g₀, m/s².
pub const DEFAULT_GRAVITY_M_S2: f64 = 9.806_65;
/// Default static detector window, s.
pub const DEFAULT_WINDOW_S: f64 = 1.0;
/// Default static threshold: factor on the median rolling variance.
pub const DEFAULT_THRESHOLD_FACTOR: f64 = 4.0;
/// Default shortest static interval, s.
pub const DEFAULT_MIN_DURATION_S: f64 = 2.0;

/// A tumble calibration run.
#[derive(Debug, Clone, PartialEq)]
pub struct ImuCalConfig {
    /// Sensor CSV with time, gyroscope and accelerometer columns of a multi-position tumble.
    pub input: PathBuf,
    /// Local gravity magnitude, m/s².
    pub gravity_m_s2: f64,
    /// Fit the lower-triangular scale + misalignment model (9 unknowns, ≥ 9 orientations)
    /// rather than scale factors and biases only (6 unknowns, ≥ 6 orientations).
    pub misalignment: bool,
    /// Static detector window, s.
    pub window_s: f64,
    /// Static threshold: factor on the median rolling variance.
    pub threshold_factor: f64,
    /// Shortest static interval, s.
    pub min_duration_s: f64,
    /// Also fit the gyro g-sensitivity (3×3, rad/s per m/s²).
    pub g_sensitivity: bool,
    /// Order of the bias temperature polynomials (`None`: 1 when the file has a `temp_c` or
    /// `temperature_c` column, else 0; 0 turns them off).
    pub temp_order: Option<usize>,
    /// What to do with a bad row of the input: stop (the default) or skip and count it.
    pub bad_rows: BadRowPolicy,
}

impl ImuCalConfig {
    /// The defaults: standard gravity, misalignment model, the default detector, no
    /// g-sensitivity, temperature order from the file.
    pub fn new(input: impl Into<PathBuf>) -> Self {
        Self {
            input: input.into(),
            gravity_m_s2: DEFAULT_GRAVITY_M_S2,
            misalignment: true,
            window_s: DEFAULT_WINDOW_S,
            threshold_factor: DEFAULT_THRESHOLD_FACTOR,
            min_duration_s: DEFAULT_MIN_DURATION_S,
            g_sensitivity: false,
            temp_order: None,
            bad_rows: BadRowPolicy::Stop,
        }
    }
}

/// A tumble calibration with the record it came from.
#[derive(Debug, Clone)]
pub struct ImuRun {
    /// The calibration (its `to_toml` is the output file).
    pub calibration: ImuCalibration,
    /// Sample times, s.
    pub t_s: Vec<f64>,
    /// Temperatures, °C, when the file has a temperature column.
    pub temps_c: Option<Vec<f64>>,
    /// The local gravity magnitude used, m/s².
    pub gravity_m_s2: f64,
}

/// Per static interval, the residuals of the calibration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntervalResidual {
    /// Time of the interval's middle sample, s.
    pub t_mid_s: f64,
    /// Accelerometer norm residual |T (ā − b)| − g, mm/s².
    pub accel_norm_mm_s2: f64,
    /// Gyro mean minus the modelled bias per axis, °/h.
    pub gyro_deg_h: [f64; 3],
}

/// Runs the tumble calibration of `config.input` (bytes read reported to `progress`); `note`
/// receives remarks on the run (a fit skipped for lack of static intervals).
pub fn calibrate_imu(
    config: &ImuCalConfig,
    progress: &dyn Progress,
    note: &mut dyn FnMut(String),
) -> Result<ImuRun> {
    let input = &config.input;
    use crate::validate::{Range, ACCEL_M_S2, DURATION_S};
    DURATION_S.check("window_s", config.window_s)?;
    DURATION_S.check("min_duration_s", config.min_duration_s)?;
    ACCEL_M_S2.check("gravity_m_s2", config.gravity_m_s2)?;
    Range::positive_factor().check("threshold_factor", config.threshold_factor)?;
    let schema = read_schema(input)?;
    let (Some(gyr), Some(acc)) = (
        triad_column_names(&schema, &schema.gyr),
        triad_column_names(&schema, &schema.acc),
    ) else {
        bail!(
            "{}: needs gyroscope and accelerometer columns (gyr_x_rad_s, …, acc_x_m_s2, …); \
             the header has {}",
            input.display(),
            schema.columns.join(", ")
        );
    };
    let temp_name = ["temp_c", "temperature_c"]
        .into_iter()
        .find(|n| schema.extra_index(n).is_some());
    let temp_order = match (config.temp_order, temp_name) {
        (Some(order), Some(_)) => order,
        (Some(order), None) if order > 0 => bail!(
            "--temp-order {order}: {} has no temp_c or temperature_c column",
            input.display()
        ),
        (Some(_), None) | (None, None) => 0,
        (None, Some(_)) => 1,
    };
    let mut names: Vec<&str> = vec![schema.columns[schema.time.0].as_str()];
    names.extend(gyr.iter().chain(&acc).map(String::as_str));
    names.extend(temp_name);
    let mut cols = read_columns(input, &names, config.bad_rows, progress)?;
    if cols[0].values.len() < 2 {
        bail!("{}: fewer than two samples", input.display());
    }
    let temps_c = temp_name.map(|_| std::mem::take(&mut cols[7].values));
    let t = std::mem::take(&mut cols[0].values);
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    let gyro = vectors(&cols[1..4]);
    let accel = vectors(&cols[4..7]);
    drop(cols);
    let detector = StaticDetector {
        window_s: config.window_s,
        threshold_factor: config.threshold_factor,
        min_duration_s: config.min_duration_s,
        ..StaticDetector::default()
    };
    let model = if config.misalignment {
        AccelModel::ScaleMisalignmentBias
    } else {
        AccelModel::ScaleBias
    };
    let gravity = config.gravity_m_s2;
    let mut cal = calibrate_tumble(&gyro, &accel, dt, &detector, gravity, model)
        .with_context(|| format!("calibrating {}", input.display()))?;
    let temps = temps_c.as_deref();
    if let (Some(temps), true) = (temps, temp_order > 0) {
        // The accelerometer polynomial only with a few intervals to spare over its unknowns.
        let needed = if config.misalignment { 9 } else { 6 } + 3 * temp_order + 3;
        if cal.intervals.len() >= needed {
            cal.accel =
                calibrate_accel_temperature(&cal.intervals, temps, gravity, model, temp_order)
                    .with_context(|| {
                        format!("accelerometer temperature fit of {}", input.display())
                    })?;
        } else {
            note(format!(
                "accelerometer bias temperature polynomial of order {temp_order} skipped: \
                 {} static intervals, {needed} needed",
                cal.intervals.len()
            ));
        }
    }
    if config.g_sensitivity || temp_order > 0 {
        let options = GyroStaticOptions {
            g_sensitivity: config.g_sensitivity,
            temperature_order: temp_order,
        };
        let model = fit_gyro_static(&cal.intervals, &cal.accel, temps, options)
            .with_context(|| format!("gyro static model of {}", input.display()))?;
        cal.gyro.bias_rad_s = model.bias_rad_s;
        cal.gyro_static = Some(model);
    }
    Ok(ImuRun {
        calibration: cal,
        t_s: t,
        temps_c,
        gravity_m_s2: gravity,
    })
}

impl ImuRun {
    /// The residuals of every static interval: accelerometer norm against gravity (with the
    /// temperature model at the interval's mean temperature when there is one) and the gyro
    /// mean against the modelled bias.
    pub fn interval_residuals(&self) -> Vec<IntervalResidual> {
        let cal = &self.calibration;
        let deg_h = 180.0 / std::f64::consts::PI * 3600.0;
        // Mean temperature of an interval (NaN without a temperature column).
        let temps_at = |iv: &StaticInterval| {
            self.temps_c.as_deref().map_or(f64::NAN, |tc| {
                let w: Vec<f64> = tc[iv.start..iv.end]
                    .iter()
                    .copied()
                    .filter(|x| x.is_finite())
                    .collect();
                w.iter().sum::<f64>() / w.len().max(1) as f64
            })
        };
        cal.intervals
            .iter()
            .map(|iv| {
                let temp = temps_at(iv);
                let f = if temp.is_finite() {
                    cal.accel.apply_at(&iv.mean_accel, temp)
                } else {
                    cal.accel.apply(&iv.mean_accel)
                };
                let model = match &cal.gyro_static {
                    Some(st) => st.bias_at(&cal.accel.apply(&iv.mean_accel), temp),
                    None => cal.gyro.bias_rad_s,
                };
                let gyr = (iv.mean_gyro - model) * deg_h;
                IntervalResidual {
                    t_mid_s: self.t_s[(iv.start + iv.end) / 2],
                    accel_norm_mm_s2: (f.norm() - self.gravity_m_s2) * 1e3,
                    gyro_deg_h: [gyr[0], gyr[1], gyr[2]],
                }
            })
            .collect()
    }
}
