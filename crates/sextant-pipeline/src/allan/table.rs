//! An Allan run's results as tables: the curves on a common τ axis, each column's noise terms
//! in datasheet units (IEEE 952 names; primer section 3.1), its fitted slopes, and the
//! `[imu.noise]` configuration of the filters.

use std::collections::BTreeMap;

use super::{column_suffix, AllanColumn, AllanResult, FittedLine, ImuNoiseConfig, Quantity};
use sextant::sensors::allan::NoiseTerms;

/// (deviation, lower, upper) at one τ.
pub type Band = (f64, f64, f64);

/// One τ of the curve table.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveRow {
    /// Averaging time, s.
    pub tau_s: f64,
    /// One cell per column: `None` where that column's curve has no point at this τ.
    pub cells: Vec<Option<Band>>,
}

/// Every curve of a run on the union of their τ points (by averaging factor), each column's
/// deviations in that column's own unit ([`super::ColumnUnit`]).
#[derive(Debug, Clone, PartialEq)]
pub struct CurveTable {
    /// `tau_s`, then `<column>_<kind>`, `<column>_<kind>_lo`, `<column>_<kind>_hi` per column.
    pub header: Vec<String>,
    /// The rows, by increasing τ.
    pub rows: Vec<CurveRow>,
}

impl AllanResult {
    /// The curves as one table (see [`CurveTable`]).
    pub fn curve_table(&self) -> CurveTable {
        let n = self.columns.len();
        let mut rows: BTreeMap<usize, Vec<Option<Band>>> = BTreeMap::new();
        let mut taus: BTreeMap<usize, f64> = BTreeMap::new();
        for (i, column) in self.columns.iter().enumerate() {
            let k = column.unit.per_library;
            for p in &column.curve.points {
                taus.insert(p.m, p.tau_s);
                rows.entry(p.m).or_insert_with(|| vec![None; n])[i] =
                    Some((k * p.deviation, k * p.deviation_lo, k * p.deviation_hi));
            }
        }
        let k = column_suffix(self.kind);
        let mut header = vec!["tau_s".to_string()];
        for c in &self.columns {
            let name = &c.name;
            header.extend([
                format!("{name}_{k}"),
                format!("{name}_{k}_lo"),
                format!("{name}_{k}_hi"),
            ]);
        }
        let rows = rows
            .into_iter()
            .map(|(m, cells)| CurveRow {
                tau_s: taus[&m],
                cells,
            })
            .collect();
        CurveTable { header, rows }
    }

    /// The `[imu.noise]` configuration from the identified gyroscope and accelerometer terms.
    pub fn noise_config(&self) -> ImuNoiseConfig {
        let terms = |q: Quantity| -> Vec<NoiseTerms> {
            self.columns
                .iter()
                .filter(|c| c.quantity == q)
                .filter_map(|c| c.terms)
                .collect()
        };
        ImuNoiseConfig::from_axes(&terms(Quantity::Gyro), &terms(Quantity::Accel))
    }
}

impl AllanColumn {
    /// (key, value in datasheet units) of each term, `None` where it was not identified
    /// (empty without identified terms).
    pub fn datasheet(&self) -> Vec<(&'static str, Option<f64>)> {
        let Some(terms) = &self.terms else {
            return Vec::new();
        };
        match self.quantity {
            Quantity::Gyro => {
                let g = terms.gyro_datasheet();
                vec![
                    ("quantization_urad", g.quantization_urad),
                    ("arw_deg_per_sqrt_hr", g.arw_deg_per_sqrt_hr),
                    ("bias_instability_deg_per_hr", g.bias_instability_deg_per_hr),
                    ("bias_corr_time_s", g.bias_corr_time_s),
                    ("rrw_deg_per_hr_per_sqrt_hr", g.rrw_deg_per_hr_per_sqrt_hr),
                    ("rate_ramp_deg_per_hr2", g.rate_ramp_deg_per_hr2),
                ]
            }
            Quantity::Accel => {
                let a = terms.accel_datasheet();
                vec![
                    ("quantization_m_s", a.quantization_m_s),
                    ("vrw_m_s_per_sqrt_hr", a.vrw_m_s_per_sqrt_hr),
                    ("bias_instability_mg", a.bias_instability_mg),
                    ("bias_corr_time_s", a.bias_corr_time_s),
                    ("rrw_m_s2_per_sqrt_hr", a.rrw_m_s2_per_sqrt_hr),
                    ("rate_ramp_m_s3", a.rate_ramp_m_s3),
                ]
            }
            Quantity::Other => vec![
                ("quantization", terms.quantization.map(|l| l.value)),
                ("white_per_sqrt_s", terms.white.map(|l| l.value)),
                ("bias_instability", terms.bias_instability.map(|b| b.value)),
                ("bias_corr_time_s", terms.bias_instability.map(|b| b.tau_s)),
                ("rate_random_walk", terms.rate_random_walk.map(|l| l.value)),
                ("rate_ramp", terms.rate_ramp.map(|l| l.value)),
            ],
        }
    }

    /// The fitted lines of the identified slopes (quantization −1, white −½, rate random walk
    /// +½, rate ramp +1), by name (empty without identified terms).
    pub fn fitted_lines(&self) -> Vec<(&'static str, FittedLine)> {
        self.terms.as_ref().map_or_else(Vec::new, lines_of)
    }
}

/// The fitted lines of `terms`, by name.
pub(super) fn lines_of(terms: &NoiseTerms) -> Vec<(&'static str, FittedLine)> {
    [
        ("quantization", terms.quantization),
        ("white", terms.white),
        ("rate_random_walk", terms.rate_random_walk),
        ("rate_ramp", terms.rate_ramp),
    ]
    .into_iter()
    .filter_map(|(k, l)| l.map(|l| (k, l)))
    .collect()
}
