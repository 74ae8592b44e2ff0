//! Allan-variance runs over sensor columns and noise identification: overlapping Allan (or
//! modified Allan, Hadamard) deviation of static records with confidence bands, the IEEE 952
//! noise terms identified from the Allan deviation, and the `[imu.noise]` filter configuration.
//!
//! The requested columns (and `t_s` when the rate is inferred) are read in one pass over the
//! CSV ([`crate::series::read_columns`]); each column's samples are then integrated in place
//! ([`PhaseRecord::from_rate_vec`]) and the columns are analysed in parallel on the available
//! cores.

mod noise_table;
mod parallel;
mod plot;
mod table;

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use sextant::sensors::allan::{identify_noise, PhaseRecord};

use crate::progress::Progress;
use sextant_io::sensor_csv::BadRowPolicy;

use crate::series::{read_columns, read_schema, triad_column_names, Column, ColumnKind};
use sextant_io::sensor_csv::{SensorSchema, SensorUnit, Triad};

pub use noise_table::{ImuNoiseSection, NoiseKeyError, NoiseTable, NoiseTableToml};
pub use parallel::{deviation_parallel, Sweep};
pub use plot::{AllanPanel, AllanPlot, AllanPlotSeries};
pub use sextant::sensors::allan::{
    AllanCurve, DeviationKind, FittedLine, ImuNoiseConfig, NoiseTerms, TauGrid,
};
pub use table::{Band, CurveRow, CurveTable};

/// The default deviation: overlapping Allan, the one noise terms are identified from.
pub const DEFAULT_KIND: DeviationKind = DeviationKind::Overlapping;
/// τ points per decade of the default grid.
pub const DEFAULT_PER_DECADE: u32 = 10;
/// Two-sided confidence level of the default band (1σ).
pub const DEFAULT_CONFIDENCE: f64 = 0.683;

/// An Allan run: which file, which columns, which deviation on which τ grid.
#[derive(Debug, Clone)]
pub struct AllanConfig {
    /// Sensor CSV; its header names the columns with units.
    pub input: PathBuf,
    /// Columns to analyse (empty: every gyroscope and accelerometer column).
    pub columns: Vec<String>,
    /// Which deviation; noise terms are identified for the overlapping Allan deviation only.
    pub kind: DeviationKind,
    /// τ points per decade (0: octave grid m = 1, 2, 4, …).
    pub per_decade: u32,
    /// Two-sided confidence level of the band.
    pub confidence: f64,
    /// Sample rate in Hz (`None`: from the median step of the time column).
    pub rate_hz: Option<f64>,
    /// What to do with a bad row of the input: stop (the default) or skip and count it.
    pub bad_rows: BadRowPolicy,
}

impl AllanConfig {
    /// The [`DEFAULT_KIND`] deviation of every gyroscope and accelerometer column of `input`,
    /// [`DEFAULT_PER_DECADE`] points per decade, [`DEFAULT_CONFIDENCE`] band, rate from `t_s`,
    /// stopping at a bad row.
    pub fn new(input: impl Into<PathBuf>) -> Self {
        Self {
            input: input.into(),
            columns: Vec::new(),
            kind: DEFAULT_KIND,
            per_decade: DEFAULT_PER_DECADE,
            confidence: DEFAULT_CONFIDENCE,
            rate_hz: None,
            bad_rows: BadRowPolicy::Stop,
        }
    }

    /// The τ grid of [`AllanConfig::per_decade`].
    pub fn grid(&self) -> TauGrid {
        if self.per_decade == 0 {
            TauGrid::Octave
        } else {
            TauGrid::PerDecade(self.per_decade)
        }
    }
}

/// What a column measures, for choosing datasheet units.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Angular rate, rad/s.
    Gyro,
    /// Specific force, m/s².
    Accel,
    /// Anything else (kept in its own unit).
    Other,
}

impl From<ColumnKind> for Quantity {
    fn from(kind: ColumnKind) -> Self {
        match kind {
            ColumnKind::Gyro => Quantity::Gyro,
            ColumnKind::Accel => Quantity::Accel,
            _ => Quantity::Other,
        }
    }
}

/// The suffix of a deviation's output columns: `adev`, `mdev` or `hdev`.
pub fn column_suffix(kind: DeviationKind) -> &'static str {
    match kind {
        DeviationKind::Overlapping => "adev",
        DeviationKind::Modified => "mdev",
        DeviationKind::Hadamard => "hdev",
    }
}

/// The unit a column is written in, and the factor from the library unit (rad/s, m/s², µT) to
/// it: a deviation in the library unit times `per_library` is the deviation in the column's
/// unit (the Allan family is linear in the data's scale, NIST SP 1065 eq. 11).
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnUnit {
    /// The unit as a person writes it: `rad/s`, `deg/s`, `m/s²`, `g`, `mg`, `µT`, …, or empty
    /// for an extra column (kept in its own unit).
    pub label: &'static str,
    /// Column-unit value of one library unit.
    pub per_library: f64,
}

impl ColumnUnit {
    /// The unit of header column `name` of `schema` (library unit for time and extras).
    fn of(schema: &SensorSchema, name: &str) -> Self {
        fn triad<U: SensorUnit>(
            schema: &SensorSchema,
            triad: &Option<Triad<U>>,
            name: &str,
        ) -> Option<U> {
            triad
                .as_ref()
                .filter(|t| t.columns.iter().any(|&c| schema.columns[c] == name))
                .map(|t| t.unit)
        }
        fn of_unit<U: SensorUnit>(unit: U) -> ColumnUnit {
            let label = match unit.suffix() {
                "rad_s" => "rad/s",
                "deg_s" => "deg/s",
                "m_s2" => "m/s²",
                "uT" => "µT",
                other => other,
            };
            ColumnUnit {
                label,
                per_library: unit.to_file(1.0),
            }
        }
        if let Some(u) = triad(schema, &schema.gyr, name) {
            return of_unit(u);
        }
        if let Some(u) = triad(schema, &schema.acc, name) {
            return of_unit(u);
        }
        if let Some(u) = triad(schema, &schema.mag, name) {
            return of_unit(u);
        }
        ColumnUnit {
            label: "",
            per_library: 1.0,
        }
    }
}

/// The columns a run will analyse, checked against the file's header.
#[derive(Debug, Clone)]
pub struct Selection {
    /// The column names, in output order.
    pub columns: Vec<String>,
    /// Each column's unit, in the same order.
    pub units: Vec<ColumnUnit>,
    /// The header's time column.
    time_column: String,
}

/// Reads the header of the configured file and picks the columns to analyse (the given ones,
/// else every `gyr_*` and `acc_*` column).
pub fn select(config: &AllanConfig) -> Result<Selection> {
    let schema = read_schema(&config.input)?;
    let columns: Vec<String> = if config.columns.is_empty() {
        [
            triad_column_names(&schema, &schema.gyr),
            triad_column_names(&schema, &schema.acc),
        ]
        .into_iter()
        .flatten()
        .flatten()
        .collect()
    } else {
        config.columns.clone()
    };
    if columns.is_empty() {
        bail!(
            "{}: no gyroscope or accelerometer columns in the header ({}); name columns with \
             --columns",
            config.input.display(),
            schema.columns.join(", ")
        );
    }
    let units = columns.iter().map(|c| ColumnUnit::of(&schema, c)).collect();
    Ok(Selection {
        columns,
        units,
        time_column: schema.columns[schema.time.0].clone(),
    })
}

/// One analysed column.
#[derive(Debug, Clone)]
pub struct AllanColumn {
    /// Its header name.
    pub name: String,
    /// What it measures.
    pub quantity: Quantity,
    /// The unit the column is written in (the curve table and plot are in it).
    pub unit: ColumnUnit,
    /// The deviation with its confidence band, in the library unit (rad/s, m/s², µT).
    pub curve: AllanCurve,
    /// The identified noise terms (overlapping Allan deviation only).
    pub terms: Option<NoiseTerms>,
}

/// The result of a run: every column in the selection's order.
#[derive(Debug, Clone)]
pub struct AllanResult {
    /// The deviation computed.
    pub kind: DeviationKind,
    /// The analysed columns.
    pub columns: Vec<AllanColumn>,
}

/// Reads the selected columns in one pass (bytes reported to `read`) and analyses them in
/// parallel (columns reported to `analyse`).
pub fn run(
    config: &AllanConfig,
    selection: Selection,
    read: &dyn Progress,
    analyse: &dyn Progress,
) -> Result<AllanResult> {
    let rate_given = match config.rate_hz {
        Some(hz) if hz.is_finite() && hz > 0.0 => Some(1.0 / hz),
        Some(hz) => bail!("--rate-hz {hz} is invalid: expected a positive number"),
        None => None,
    };
    // One pass over the file for every column needed (time first when the rate is inferred).
    let mut names: Vec<&str> = selection.columns.iter().map(String::as_str).collect();
    if rate_given.is_none() {
        names.insert(0, selection.time_column.as_str());
    }
    let mut data = read_columns(&config.input, &names, config.bad_rows, read)?;
    let tau0_s = match rate_given {
        Some(tau0_s) => tau0_s,
        None => median_step(&data.remove(0).values).with_context(|| {
            format!(
                "{}: cannot infer the sample period from t_s; give --rate-hz",
                config.input.display()
            )
        })?,
    };
    let columns = analyse_all(
        selection
            .columns
            .into_iter()
            .zip(selection.units)
            .zip(data)
            .map(|((name, unit), column)| (name, unit, column))
            .collect(),
        tau0_s,
        config,
        analyse,
    )?;
    Ok(AllanResult {
        kind: config.kind,
        columns,
    })
}

/// Analyses every column (integrated in place, no copy) on up to as many threads as there are
/// cores and columns, reporting each finished column; results in the input order.
fn analyse_all(
    columns: Vec<(String, ColumnUnit, Column)>,
    tau0_s: f64,
    config: &AllanConfig,
    progress: &dyn Progress,
) -> Result<Vec<AllanColumn>> {
    let n = columns.len();
    let workers = std::thread::available_parallelism()
        .map_or(1, |p| p.get())
        .min(n)
        .max(1);
    progress.start(
        &format!("{} of {n} column(s)", column_suffix(config.kind)),
        n as u64,
    );
    let grid = config.grid();
    let mut groups: Vec<Vec<(usize, String, ColumnUnit, Column)>> =
        (0..workers).map(|_| Vec::new()).collect();
    for (i, (name, unit, column)) in columns.into_iter().enumerate() {
        groups[i % workers].push((i, name, unit, column));
    }
    let mut done: Vec<(usize, Result<AllanColumn>)> = std::thread::scope(|scope| {
        let handles: Vec<_> = groups
            .into_iter()
            .map(|group| {
                let grid = &grid;
                scope.spawn(move || {
                    group
                        .into_iter()
                        .map(|(i, name, unit, column)| {
                            let r = analyse(name, unit, column, tau0_s, grid, config);
                            progress.advance(1);
                            (i, r)
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap_or_default())
            .collect()
    });
    progress.finish();
    if done.len() != n {
        bail!("an analysis thread failed");
    }
    done.sort_by_key(|(i, _)| *i);
    done.into_iter().map(|(_, r)| r).collect()
}

/// One column: integrate in place, the curve, and (Allan deviation) the noise terms.
fn analyse(
    name: String,
    unit: ColumnUnit,
    column: Column,
    tau0_s: f64,
    grid: &TauGrid,
    config: &AllanConfig,
) -> Result<AllanColumn> {
    let quantity = Quantity::from(column.kind);
    let record = PhaseRecord::from_rate_vec(column.values, tau0_s)
        .with_context(|| format!("column {name}"))?;
    let curve = record
        .deviation(config.kind, grid, config.confidence)
        .with_context(|| format!("column {name}"))?;
    drop(record);
    let terms = if config.kind == DeviationKind::Overlapping {
        Some(identify_noise(&curve).with_context(|| format!("column {name}"))?)
    } else {
        None
    };
    Ok(AllanColumn {
        name,
        quantity,
        unit,
        curve,
        terms,
    })
}

/// The median of the positive finite steps of `t`.
fn median_step(t: &[f64]) -> Option<f64> {
    let mut d: Vec<f64> = t
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| d.is_finite() && *d > 0.0)
        .collect();
    if d.is_empty() {
        return None;
    }
    d.sort_unstable_by(f64::total_cmp);
    Some(d[d.len() / 2])
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicU64, Ordering};

    /// Counts what a run reports.
    #[derive(Default)]
    struct Count {
        total: AtomicU64,
        done: AtomicU64,
    }

    impl Progress for Count {
        fn start(&self, _what: &str, total: u64) {
            self.total.store(total, Ordering::Relaxed);
            self.done.store(0, Ordering::Relaxed);
        }
        fn advance(&self, done: u64) {
            self.done.fetch_add(done, Ordering::Relaxed);
        }
        fn finish(&self) {}
    }

    #[test]
    fn white_noise_columns_give_slope_minus_half_and_a_gyro_noise_table() {
        // 20 000 samples at 100 Hz of uniform white noise (xorshift), σ = a/√3 with a = 0.01.
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        let mut uniform = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut text = String::from("t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,temp_c\n");
        for k in 0..20_000 {
            let (x, y, z) = (0.01 * uniform(), 0.01 * uniform(), 0.01 * uniform());
            text.push_str(&format!("{},{x},{y},{z},20\n", k as f64 / 100.0));
        }
        let path = std::env::temp_dir().join(format!("sextant-allan-{}.csv", std::process::id()));
        std::fs::write(&path, &text).unwrap();
        let config = AllanConfig::new(&path);
        let selection = select(&config).unwrap();
        assert_eq!(
            selection.columns,
            ["gyr_x_rad_s", "gyr_y_rad_s", "gyr_z_rad_s"]
        );
        let (read, analysed) = (Count::default(), Count::default());
        let result = run(&config, selection, &read, &analysed).unwrap();
        std::fs::remove_file(&path).unwrap();
        // Every byte of the file and every column are reported.
        assert_eq!(read.done.load(Ordering::Relaxed), text.len() as u64);
        assert_eq!(read.total.load(Ordering::Relaxed), text.len() as u64);
        assert_eq!(analysed.done.load(Ordering::Relaxed), 3);
        let table = result.curve_table();
        assert_eq!(
            table.header[..4],
            [
                "tau_s",
                "gyr_x_rad_s_adev",
                "gyr_x_rad_s_adev_lo",
                "gyr_x_rad_s_adev_hi"
            ]
        );
        assert!(table.rows.iter().all(|r| r.cells.len() == 3));
        for column in &result.columns {
            assert_eq!(column.quantity, Quantity::Gyro);
            let white = column.fitted_lines().into_iter().find(|l| l.0 == "white");
            let (_, line) = white.expect("white noise identified");
            assert!((line.slope + 0.5).abs() < 0.05, "{line:?}");
            // Noise density σ/√rate = (0.01/√3)/√100.
            let density = 0.01 / 3f64.sqrt() / 10.0;
            assert!((line.value / density - 1.0).abs() < 0.1, "{line:?}");
        }
        assert!(result.noise_config().to_toml().contains("gyro"));
        let plot = result.plot_data().unwrap();
        assert_eq!(plot.panels.len(), 1);
        assert_eq!(plot.panels[0].unit, "rad/s");
        let series = &plot.panels[0].series;
        assert_eq!(series.len(), 3);
        assert!(series[0].band.len() > series[0].curve.len());
    }
}
