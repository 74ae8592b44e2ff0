//! Validates a sensor CSV file in one streaming pass (O(1) memory) and summarizes it: row
//! count, time span, sample rate and time-step range, and per-axis mean and standard deviation
//! of each sensor in library units (rad/s, m/s², µT).

use std::path::Path;

use anyhow::{Context, Result};
use nalgebra::Vector3;
use sextant_io::sensor_csv::{SensorCsvReader, SensorSample, SensorUnit, Triad};

/// Running mean and variance of a 3-axis signal (Welford's algorithm, one pass, O(1) memory).
#[derive(Debug, Default, Clone, Copy)]
struct AxisStats {
    count: u64,
    mean: Vector3<f64>,
    sum_sq_dev: Vector3<f64>,
}

impl AxisStats {
    fn add(&mut self, value: &Vector3<f64>) {
        self.count += 1;
        let delta = value - self.mean;
        self.mean += delta / self.count as f64;
        self.sum_sq_dev += delta.component_mul(&(value - self.mean));
    }

    /// Sample standard deviation; NaN with fewer than two samples.
    fn std_dev(&self) -> Vector3<f64> {
        if self.count < 2 {
            return Vector3::repeat(f64::NAN);
        }
        (self.sum_sq_dev / (self.count - 1) as f64).map(f64::sqrt)
    }
}

/// The file's time base, gathered while streaming.
#[derive(Debug, Default, Clone, Copy, PartialEq)]
pub struct TimeSummary {
    /// Data rows.
    pub rows: u64,
    /// First time, s (meaningful with at least one row).
    pub first_s: f64,
    /// Last time, s (meaningful with at least one row).
    pub last_s: f64,
    /// Smallest step between consecutive rows, s (meaningful with at least two rows).
    pub min_step_s: f64,
    /// Largest step between consecutive rows, s (meaningful with at least two rows).
    pub max_step_s: f64,
}

impl TimeSummary {
    fn add(&mut self, t_s: f64) {
        if self.rows == 0 {
            self.first_s = t_s;
            self.min_step_s = f64::INFINITY;
            self.max_step_s = 0.0;
        } else {
            let step = t_s - self.last_s;
            self.min_step_s = self.min_step_s.min(step);
            self.max_step_s = self.max_step_s.max(step);
        }
        self.last_s = t_s;
        self.rows += 1;
    }

    /// Last minus first time, s.
    pub fn duration_s(&self) -> f64 {
        self.last_s - self.first_s
    }

    /// (rows − 1) / duration, Hz; NaN with fewer than two rows or no duration.
    pub fn mean_rate_hz(&self) -> f64 {
        if self.rows < 2 || self.duration_s() <= 0.0 {
            f64::NAN
        } else {
            (self.rows - 1) as f64 / self.duration_s()
        }
    }
}

/// One sensor's statistics.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorSummary {
    /// `gyroscope`, `accelerometer` or `magnetometer`.
    pub sensor: &'static str,
    /// The unit of the file's columns (its header suffix).
    pub file_unit: &'static str,
    /// The library unit of `mean` and `std_dev`.
    pub library_unit: &'static str,
    /// Per-axis mean, in `library_unit`.
    pub mean: [f64; 3],
    /// Per-axis sample standard deviation, in `library_unit` (NaN with fewer than two rows).
    pub std_dev: [f64; 3],
}

/// The summary of a sensor CSV file.
#[derive(Debug, Clone, PartialEq)]
pub struct InspectReport {
    /// The time base.
    pub time: TimeSummary,
    /// The sensors present, in the order gyroscope, accelerometer, magnetometer.
    pub sensors: Vec<SensorSummary>,
    /// Names of the columns that are not sensor axes or time.
    pub extras: Vec<String>,
}

/// Reads `path` once and summarizes it; a malformed row is an error naming the file and line.
pub fn inspect(path: &Path) -> Result<InspectReport> {
    let mut reader = SensorCsvReader::open(path)?;
    let schema = reader.schema().clone();
    let mut sample = SensorSample::default();
    let mut time = TimeSummary::default();
    let (mut gyr, mut acc, mut mag) = (
        AxisStats::default(),
        AxisStats::default(),
        AxisStats::default(),
    );
    while reader
        .read_sample(&mut sample)
        .with_context(|| format!("reading {}", path.display()))?
    {
        time.add(sample.t_s);
        for (stats, value) in [
            (&mut gyr, &sample.gyr_rad_s),
            (&mut acc, &sample.acc_m_s2),
            (&mut mag, &sample.mag_ut),
        ] {
            if let Some(v) = value {
                stats.add(v);
            }
        }
    }
    let mut sensors = Vec::new();
    push_summary(&mut sensors, &schema.gyr, "rad/s", gyr);
    push_summary(&mut sensors, &schema.acc, "m/s²", acc);
    push_summary(&mut sensors, &schema.mag, "µT", mag);
    Ok(InspectReport {
        time,
        sensors,
        extras: schema.extra_names().map(str::to_string).collect(),
    })
}

fn push_summary<U: SensorUnit>(
    out: &mut Vec<SensorSummary>,
    triad: &Option<Triad<U>>,
    library_unit: &'static str,
    stats: AxisStats,
) {
    if let Some(triad) = triad {
        let sd = stats.std_dev();
        out.push(SensorSummary {
            sensor: U::SENSOR,
            file_unit: triad.unit.suffix(),
            library_unit,
            mean: [stats.mean.x, stats.mean.y, stats.mean.z],
            std_dev: [sd.x, sd.y, sd.z],
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn welford_matches_two_pass() {
        let xs = [1.0, 2.0, 4.0, 7.0];
        let mut s = AxisStats::default();
        for x in xs {
            s.add(&Vector3::new(x, -x, 0.0));
        }
        let mean = xs.iter().sum::<f64>() / 4.0;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 3.0;
        assert!((s.mean.x - mean).abs() < 1e-12 && (s.mean.y + mean).abs() < 1e-12);
        assert!((s.std_dev().x - var.sqrt()).abs() < 1e-12);
        assert!(AxisStats::default().std_dev().x.is_nan());
    }

    #[test]
    fn time_summary() {
        let mut t = TimeSummary::default();
        for x in [0.0, 0.01, 0.03, 0.04] {
            t.add(x);
        }
        assert_eq!(t.rows, 4);
        assert!((t.mean_rate_hz() - 75.0).abs() < 1e-9);
        assert!((t.min_step_s - 0.01).abs() < 1e-12 && (t.max_step_s - 0.02).abs() < 1e-12);
    }
}
