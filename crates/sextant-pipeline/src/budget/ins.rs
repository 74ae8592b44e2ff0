//! The free-inertial error budget (primer eq. 3.2–3.17, Tables 3.1–3.2): attitude, velocity
//! and position error after given times, term by term, for a Table 3.2 grade or an IMU
//! datasheet given as TOML, with the dominant position term over time and the curves of the
//! horizontal position error growth for a plot.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use sextant::budget::ins::{
    Channel, ErrorTriple, InitialErrors, InsBudget, InsErrors, Motion, Quantity, Term,
};
use sextant::sensors::units::{deg_to_rad, rad_to_deg, G0_M_S2};

pub use super::imu_toml::parse_imu_toml;

pub use sextant::budget::ins::{BiasKnowledge, Grade, RandomWalkModel};

/// Times since the start of free-inertial navigation evaluated unless others are given, s.
pub const DEFAULT_TIMES_S: [f64; 5] = [1.0, 10.0, 60.0, 600.0, 3600.0];

/// Constant turn rate unless another is given (static), °/s.
pub const DEFAULT_TURN_RATE_DEG_S: f64 = 0.0;
/// Constant acceleration unless another is given (static), m/s².
pub const DEFAULT_ACCEL_M_S2: f64 = 0.0;
/// Initial attitude error unless another is given, 1-σ, degrees.
pub const DEFAULT_INIT_ATT_DEG: f64 = 0.0;
/// Initial velocity error unless another is given, 1-σ, m/s.
pub const DEFAULT_INIT_VEL_M_S: f64 = 0.0;
/// Initial position error unless another is given, 1-σ, m.
pub const DEFAULT_INIT_POS_M: f64 = 0.0;

/// Bias knowledge assumed unless another is given: the in-run stability (Table 3.1).
pub const DEFAULT_BIAS_KNOWLEDGE: BiasKnowledge = BiasKnowledge::InRun;

/// Random-walk coefficients used unless others are given: the exact σ of integrated noise.
pub const DEFAULT_RANDOM_WALK_MODEL: RandomWalkModel = RandomWalkModel::Stochastic;

/// Where the IMU's error specification comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum ImuSource {
    /// A grade of primer Table 3.2.
    Grade(Grade),
    /// A datasheet TOML file (see [`parse_imu_toml`]).
    File(PathBuf),
}

/// An INS budget run: the IMU, the times and the assumptions.
#[derive(Debug, Clone, PartialEq)]
pub struct InsBudgetConfig {
    /// The IMU.
    pub imu: ImuSource,
    /// Times to evaluate, s (≥ 0, at least one).
    pub times_s: Vec<f64>,
    /// Bias known to the in-run stability (Table 3.1) or to the turn-on repeatability.
    pub bias: BiasKnowledge,
    /// Random-walk coefficients: exact σ of integrated noise, or eq. 3.14/3.17 as printed.
    pub random_walk_model: RandomWalkModel,
    /// Constant turn rate for the gyro scale-factor term, °/s.
    pub turn_rate_deg_s: f64,
    /// Constant acceleration for the accelerometer scale-factor term, m/s².
    pub accel_m_s2: f64,
    /// Initial attitude (tilt) error, 1-σ, degrees.
    pub init_att_deg: f64,
    /// Initial velocity error, 1-σ, m/s.
    pub init_vel_m_s: f64,
    /// Initial position error, 1-σ, m.
    pub init_pos_m: f64,
}

impl InsBudgetConfig {
    /// The defaults for `imu`: [`DEFAULT_TIMES_S`], [`DEFAULT_BIAS_KNOWLEDGE`],
    /// [`DEFAULT_RANDOM_WALK_MODEL`], static, no initial errors (the `DEFAULT_*` constants).
    pub fn new(imu: ImuSource) -> Self {
        Self {
            imu,
            times_s: DEFAULT_TIMES_S.to_vec(),
            bias: DEFAULT_BIAS_KNOWLEDGE,
            random_walk_model: DEFAULT_RANDOM_WALK_MODEL,
            turn_rate_deg_s: DEFAULT_TURN_RATE_DEG_S,
            accel_m_s2: DEFAULT_ACCEL_M_S2,
            init_att_deg: DEFAULT_INIT_ATT_DEG,
            init_vel_m_s: DEFAULT_INIT_VEL_M_S,
            init_pos_m: DEFAULT_INIT_POS_M,
        }
    }
}

/// The IMU values the budget uses, in datasheet units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuSummary {
    /// Accelerometer bias as used (in-run or turn-on), mg.
    pub accel_bias_mg: f64,
    /// Velocity random walk, m/s/√h.
    pub vrw_m_s_per_sqrt_hr: f64,
    /// Gyro bias as used (in-run or turn-on), °/h.
    pub gyro_bias_deg_hr: f64,
    /// Angle random walk, °/√h.
    pub arw_deg_per_sqrt_hr: f64,
}

/// Attitude, velocity and position error of one term or total.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorSigmas {
    /// Attitude error, degrees.
    pub attitude_deg: f64,
    /// Velocity error, m/s.
    pub velocity_m_s: f64,
    /// Position error, m.
    pub position_m: f64,
}

impl From<ErrorTriple> for ErrorSigmas {
    fn from(e: ErrorTriple) -> Self {
        Self {
            attitude_deg: rad_to_deg(e.attitude_rad),
            velocity_m_s: e.velocity_m_s,
            position_m: e.position_m,
        }
    }
}

/// One term's contribution at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TermError {
    /// The term's name (`gyro_bias`, `angle_random_walk`, ...).
    pub term: &'static str,
    /// Its 1-σ contribution.
    pub error: ErrorSigmas,
}

/// The budget of one channel at one time.
#[derive(Debug, Clone, PartialEq)]
pub struct InsBudgetRow {
    /// Time since the start of free-inertial navigation, s.
    pub t_s: f64,
    /// 1-σ: root-sum-square of the independent terms.
    pub rss: ErrorSigmas,
    /// 3-σ: three times the 1-σ.
    pub three_sigma: ErrorSigmas,
    /// The terms added as Table 3.1 does (a conservative bound).
    pub linear_sum: ErrorSigmas,
    /// The largest position term, if any is non-zero.
    pub dominant_position_term: Option<&'static str>,
    /// Every term, in the core's fixed order.
    pub terms: Vec<TermError>,
}

impl From<&InsErrors> for InsBudgetRow {
    fn from(e: &InsErrors) -> Self {
        Self {
            t_s: e.t_s,
            rss: e.rss().into(),
            three_sigma: e.three_sigma().into(),
            linear_sum: e.linear_sum().into(),
            dominant_position_term: e.dominant(Quantity::Position).map(|t| t.name()),
            terms: Term::ALL
                .iter()
                .map(|t| TermError {
                    term: t.name(),
                    error: e.term(*t).into(),
                })
                .collect(),
        }
    }
}

/// From `from_s` on, `term` is the largest position term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DominanceStep {
    /// Switch time, s.
    pub from_s: f64,
    /// The term's name.
    pub term: &'static str,
}

/// One channel (horizontal or vertical) over the times.
#[derive(Debug, Clone, PartialEq)]
pub struct InsChannelReport {
    /// `horizontal` or `vertical`.
    pub name: &'static str,
    /// One row per time.
    pub rows: Vec<InsBudgetRow>,
    /// The dominant position term over the positive times (empty with fewer than two).
    pub dominance: Vec<DominanceStep>,
}

/// The evaluated INS budget.
#[derive(Debug, Clone, PartialEq)]
pub struct InsBudgetReport {
    /// Where the IMU came from, e.g. `tactical grade (Table 3.2)`.
    pub source: String,
    /// The IMU values used.
    pub imu: ImuSummary,
    /// How well the bias is known.
    pub bias_knowledge: BiasKnowledge,
    /// The random-walk coefficients.
    pub random_walk_model: RandomWalkModel,
    /// The times, s, as given.
    pub times_s: Vec<f64>,
    /// Horizontal, then vertical.
    pub channels: Vec<InsChannelReport>,
    budget: InsBudget,
}

/// Evaluates the budget at every time in both channels.
pub fn ins_budget(config: &InsBudgetConfig) -> Result<InsBudgetReport> {
    let (source, spec) = match &config.imu {
        ImuSource::Grade(grade) => (format!("{} grade (Table 3.2)", grade.name()), grade.spec()),
        ImuSource::File(path) => {
            let text = sextant_io::whole_file::read_text(
                path,
                sextant_io::whole_file::MAX_CONFIG_BYTES,
                "configuration",
            )
            .with_context(|| format!("--imu {}: cannot read", path.display()))?;
            let spec =
                parse_imu_toml(&text).with_context(|| format!("--imu {}", path.display()))?;
            (format!("IMU from {}", path.display()), spec)
        }
    };
    if config.times_s.is_empty() {
        bail!("--times: give at least one time in seconds, e.g. 1,10,60");
    }
    let budget = InsBudget::new(spec)
        .with_bias_knowledge(config.bias)
        .context("--bias turn-on (give the repeatabilities in --imu)")?
        .with_random_walk_model(config.random_walk_model)
        .with_motion(Motion {
            turn_rate_rad_s: deg_to_rad(config.turn_rate_deg_s),
            accel_m_s2: config.accel_m_s2,
        })?
        .with_initial_errors(InitialErrors {
            attitude_rad: deg_to_rad(config.init_att_deg),
            velocity_m_s: config.init_vel_m_s,
            position_m: config.init_pos_m,
        })?;
    let mut rows = Vec::new();
    for channel in Channel::ALL {
        let per_t = config
            .times_s
            .iter()
            .map(|t| {
                budget
                    .errors_at(*t, channel)
                    .map(|e| InsBudgetRow::from(&e))
                    .with_context(|| format!("--times: {t}"))
            })
            .collect::<Result<Vec<_>>>()?;
        rows.push((channel, per_t));
    }
    let positive: Vec<f64> = config
        .times_s
        .iter()
        .copied()
        .filter(|t| *t > 0.0)
        .collect();
    let (t0, t1) = positive
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), t| (a.min(*t), b.max(*t)));
    let mut channels = Vec::new();
    for (channel, rows) in rows {
        let dominance = if t0 < t1 {
            budget
                .dominance(channel, t0, t1)?
                .into_iter()
                .map(|(from_s, term)| DominanceStep {
                    from_s,
                    term: term.name(),
                })
                .collect()
        } else {
            Vec::new()
        };
        channels.push(InsChannelReport {
            name: channel.name(),
            rows,
            dominance,
        });
    }
    let s = budget.spec();
    Ok(InsBudgetReport {
        source,
        imu: ImuSummary {
            accel_bias_mg: budget.accel_bias_m_s2() / G0_M_S2 * 1e3,
            vrw_m_s_per_sqrt_hr: s.vrw.m_s_per_sqrt_hr(),
            gyro_bias_deg_hr: rad_to_deg(budget.gyro_bias_rad_s()) * 3600.0,
            arw_deg_per_sqrt_hr: s.arw.deg_per_sqrt_hr(),
        },
        bias_knowledge: budget.bias_knowledge(),
        random_walk_model: budget.random_walk_model(),
        times_s: config.times_s.clone(),
        channels,
        budget,
    })
}

/// Log-log curves of the horizontal position error growth: one per non-zero term, then the
/// 1-σ total last.
#[derive(Debug, Clone, PartialEq)]
pub struct PositionGrowth {
    /// Time axis, s (both > 0).
    pub t_range_s: (f64, f64),
    /// Error axis, m: about ten decades below the largest value, with a factor 2 margin.
    pub y_range_m: (f64, f64),
    /// (name, points (t_s, position_m) with position > 0), the total `total 1-σ (RSS)` last.
    pub lines: Vec<(String, Vec<(f64, f64)>)>,
}

/// Number of log-spaced intervals of a growth curve.
const GROWTH_INTERVALS: usize = 120;

impl InsBudgetReport {
    /// The plot's time axis: the smallest positive to the largest of the times (two decades
    /// below a single time).
    pub fn plot_range_s(&self) -> Result<(f64, f64)> {
        plot_range(&self.times_s)
    }

    /// The growth curves over `(t0, t1)` (0 < t0 < t1), s.
    pub fn position_growth(&self, (t0, t1): (f64, f64)) -> Result<PositionGrowth> {
        let n = GROWTH_INTERVALS;
        let ts: Vec<f64> = (0..=n)
            .map(|i| t0 * (t1 / t0).powf(i as f64 / n as f64))
            .collect();
        let errs = ts
            .iter()
            .map(|t| self.budget.errors_at(*t, Channel::Horizontal))
            .collect::<Result<Vec<_>, _>>()?;
        let mut lines: Vec<(String, Vec<(f64, f64)>)> = Term::ALL
            .iter()
            .map(|term| {
                (
                    term.name().to_string(),
                    ts.iter()
                        .zip(&errs)
                        .map(|(t, e)| (*t, e.term(*term).position_m))
                        .filter(|(_, y)| *y > 0.0)
                        .collect::<Vec<_>>(),
                )
            })
            .filter(|(_, pts)| !pts.is_empty())
            .collect();
        lines.push((
            "total 1-σ (RSS)".into(),
            ts.iter()
                .zip(&errs)
                .map(|(t, e)| (*t, e.rss().position_m))
                .filter(|(_, y)| *y > 0.0)
                .collect(),
        ));
        let (y0, y1) = lines
            .iter()
            .flat_map(|(_, p)| p.iter().map(|(_, y)| *y))
            .fold((f64::INFINITY, 0.0f64), |(a, b), y| (a.min(y), b.max(y)));
        if !(y1 > 0.0 && y0 < y1) {
            bail!("--plot: every term is zero, nothing to plot");
        }
        // Keep about ten decades below the total so tiny terms do not flatten the plot.
        Ok(PositionGrowth {
            t_range_s: (t0, t1),
            y_range_m: (y0.max(y1 * 1e-10) / 2.0, y1 * 2.0),
            lines,
        })
    }
}

fn plot_range(times_s: &[f64]) -> Result<(f64, f64)> {
    let t1 = times_s.iter().copied().fold(0.0f64, f64::max);
    let t0 = times_s
        .iter()
        .copied()
        .filter(|t| *t > 0.0)
        .fold(f64::INFINITY, f64::min);
    if t1 <= 0.0 || t1.is_nan() {
        bail!("--plot: needs a time > 0 s on a log axis");
    }
    Ok(if t0 < t1 { (t0, t1) } else { (t1 / 100.0, t1) })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config(grade: Grade) -> InsBudgetConfig {
        InsBudgetConfig::new(ImuSource::Grade(grade))
    }

    #[test]
    fn consumer_grade_matches_table_3_1() {
        let mut c = config(Grade::Consumer);
        c.random_walk_model = RandomWalkModel::Primer;
        let r = ins_budget(&c).unwrap();
        assert_eq!(r.channels.len(), 2);
        let h = &r.channels[0];
        assert_eq!(h.name, "horizontal");
        assert_eq!(h.rows.len(), 5);
        // Table 3.1: 39,000 km at one hour as the linear sum.
        let sum = h.rows[4].linear_sum.position_m;
        assert!((sum / 39e6 - 1.0).abs() < 0.01, "{sum}");
        let gyro = h.rows[4]
            .terms
            .iter()
            .find(|t| t.term == "gyro_bias")
            .unwrap();
        assert!((gyro.error.position_m - 3.697e7).abs() < 1e4);
        assert_eq!(h.rows[4].dominant_position_term, Some("gyro_bias"));
        assert_eq!(h.dominance[1].term, "gyro_bias");
        assert!((h.dominance[1].from_s - 61.88).abs() < 0.01);
        let v = &r.channels[1];
        let gyro_v = v.rows[4]
            .terms
            .iter()
            .find(|t| t.term == "gyro_bias")
            .unwrap();
        assert_eq!(gyro_v.error.position_m, 0.0);
    }

    #[test]
    fn bad_input() {
        let mut c = config(Grade::Tactical);
        c.times_s = vec![10.0, -5.0];
        let msg = format!("{:#}", ins_budget(&c).unwrap_err());
        assert!(
            msg.contains("--times: -5") && msg.contains("≥ 0 s"),
            "{msg}"
        );
        let mut c = config(Grade::Tactical);
        c.bias = BiasKnowledge::TurnOn;
        let msg = format!("{:#}", ins_budget(&c).unwrap_err());
        assert!(msg.contains("repeatability"), "{msg}");
        c.times_s.clear();
        assert!(ins_budget(&c).is_err());
    }

    #[test]
    fn growth_curves() {
        let r = ins_budget(&config(Grade::Tactical)).unwrap();
        let g = r.position_growth((0.1, 3600.0)).unwrap();
        // Four non-zero terms and the total, last.
        assert_eq!(g.lines.len(), 5);
        assert_eq!(g.lines[4].0, "total 1-σ (RSS)");
        assert!(g.y_range_m.0 > 0.0 && g.y_range_m.0 < g.y_range_m.1);
        assert_eq!(plot_range(&[0.0, 60.0]).unwrap(), (0.6, 60.0));
        assert!(plot_range(&[0.0]).is_err());
        assert_eq!(r.plot_range_s().unwrap(), (1.0, 3600.0));
    }
}
