//! `sextant budget ins`: the free-inertial error budget (primer eq. 3.2–3.17) as tables, JSON
//! or a log-log plot of the horizontal position error growth.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use plotters::prelude::*;
use sextant_pipeline::budget::ins::{
    ins_budget, BiasKnowledge, Grade, ImuSource, InsBudgetConfig, InsBudgetReport, PositionGrowth,
    RandomWalkModel, DEFAULT_ACCEL_M_S2, DEFAULT_BIAS_KNOWLEDGE, DEFAULT_INIT_ATT_DEG,
    DEFAULT_INIT_POS_M, DEFAULT_INIT_VEL_M_S, DEFAULT_RANDOM_WALK_MODEL, DEFAULT_TURN_RATE_DEG_S,
};

use sextant_pipeline::budget::json::ins_json;

use super::print_json;
use crate::cmd::plot::{log_log_chart, plot_err, save_plot};

/// `--times` default as clap shows it: the pipeline's `DEFAULT_TIMES_S`.
const DEFAULT_TIMES_TEXT: &str = "1,10,60,600,3600";

/// Arguments of `sextant budget ins`.
#[derive(clap::Args, Debug)]
#[command(group(clap::ArgGroup::new("imu_source").required(true).multiple(false)))]
pub struct InsArgs {
    /// IMU grade of primer Table 3.2: consumer, industrial, tactical, navigation.
    #[arg(long, group = "imu_source")]
    pub grade: Option<String>,
    /// IMU datasheet as TOML (keys with units: accel_bias_mg, vrw_m_s_per_sqrt_hr,
    /// gyro_bias_deg_hr, arw_deg_per_sqrt_hr; optional accel_bias_repeatability_mg,
    /// gyro_bias_repeatability_deg_hr, accel_scale_factor_ppm, gyro_scale_factor_ppm), at the
    /// top level or in an [imu] table.
    #[arg(long, group = "imu_source")]
    pub imu: Option<PathBuf>,
    /// Times since the start of free-inertial navigation, s.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = DEFAULT_TIMES_TEXT,
        allow_hyphen_values = true
    )]
    pub times: Vec<f64>,
    /// Bias known to the in-run stability (Table 3.1) or to the turn-on repeatability.
    #[arg(long, value_enum, default_value_t = BiasArg::from(DEFAULT_BIAS_KNOWLEDGE))]
    pub bias: BiasArg,
    /// Random-walk coefficients: exact σ of integrated noise, or eq. 3.14/3.17 as printed.
    #[arg(long, value_enum, default_value_t = CoefficientArg::from(DEFAULT_RANDOM_WALK_MODEL))]
    pub coefficients: CoefficientArg,
    /// Constant turn rate for the gyro scale-factor term, °/s.
    #[arg(long, default_value_t = DEFAULT_TURN_RATE_DEG_S, allow_hyphen_values = true)]
    pub turn_rate_deg_s: f64,
    /// Constant acceleration for the accelerometer scale-factor term, m/s².
    #[arg(long, default_value_t = DEFAULT_ACCEL_M_S2, allow_hyphen_values = true)]
    pub accel_m_s2: f64,
    /// Initial attitude (tilt) error, 1-σ, degrees.
    #[arg(long, default_value_t = DEFAULT_INIT_ATT_DEG, allow_hyphen_values = true)]
    pub init_att_deg: f64,
    /// Initial velocity error, 1-σ, m/s.
    #[arg(long, default_value_t = DEFAULT_INIT_VEL_M_S, allow_hyphen_values = true)]
    pub init_vel_m_s: f64,
    /// Initial position error, 1-σ, m.
    #[arg(long, default_value_t = DEFAULT_INIT_POS_M, allow_hyphen_values = true)]
    pub init_pos_m: f64,
    /// Print JSON instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Write a log-log plot of horizontal position error growth, one line per term (.png/.svg).
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// `--bias` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum BiasArg {
    /// Known to the in-run bias stability.
    InRun,
    /// Known only to the turn-on repeatability.
    TurnOn,
}

/// `--coefficients` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum CoefficientArg {
    /// 1/√3 and 1/√20: the exact σ of integrated white noise.
    Stochastic,
    /// 2/3 and 4/15: eq. 3.14 and 3.17 as printed.
    Primer,
}

impl From<BiasKnowledge> for BiasArg {
    fn from(b: BiasKnowledge) -> Self {
        match b {
            BiasKnowledge::InRun => BiasArg::InRun,
            BiasKnowledge::TurnOn => BiasArg::TurnOn,
        }
    }
}

impl From<RandomWalkModel> for CoefficientArg {
    fn from(m: RandomWalkModel) -> Self {
        match m {
            RandomWalkModel::Stochastic => CoefficientArg::Stochastic,
            RandomWalkModel::Primer => CoefficientArg::Primer,
        }
    }
}

impl InsArgs {
    fn config(&self) -> Result<InsBudgetConfig> {
        let imu = match (&self.grade, &self.imu) {
            (Some(g), _) => {
                ImuSource::Grade(Grade::from_name(g).with_context(|| format!("--grade '{g}'"))?)
            }
            (None, Some(path)) => ImuSource::File(path.clone()),
            (None, None) => anyhow::bail!("give --grade or --imu"),
        };
        Ok(InsBudgetConfig {
            times_s: self.times.clone(),
            bias: match self.bias {
                BiasArg::InRun => BiasKnowledge::InRun,
                BiasArg::TurnOn => BiasKnowledge::TurnOn,
            },
            random_walk_model: match self.coefficients {
                CoefficientArg::Stochastic => RandomWalkModel::Stochastic,
                CoefficientArg::Primer => RandomWalkModel::Primer,
            },
            turn_rate_deg_s: self.turn_rate_deg_s,
            accel_m_s2: self.accel_m_s2,
            init_att_deg: self.init_att_deg,
            init_vel_m_s: self.init_vel_m_s,
            init_pos_m: self.init_pos_m,
            ..InsBudgetConfig::new(imu)
        })
    }
}

/// Runs `sextant budget ins`.
pub fn run(args: &InsArgs) -> Result<()> {
    let report = ins_budget(&args.config()?)?;
    if let Some(path) = &args.plot {
        plot_ins(path, &report.position_growth(report.plot_range_s()?)?)?;
    }
    if args.json {
        print_json(&ins_json(&report))
    } else {
        print!("{}", ins_text(&report));
        Ok(())
    }
}

/// A length with a readable unit.
fn fmt_len(m: f64) -> String {
    let a = m.abs();
    if a == 0.0 {
        "0".into()
    } else if a < 1e-3 {
        format!("{:.3} mm", m * 1e3)
    } else if a < 1.0 {
        format!("{:.1} mm", m * 1e3)
    } else if a < 1e4 {
        format!("{m:.2} m")
    } else {
        format!("{:.1} km", m / 1e3)
    }
}

/// A number to 4 significant digits.
fn sig(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.abs() >= 1e-3 && x.abs() < 1e6 {
        let digits = (3 - x.abs().log10().floor() as i32).max(0) as usize;
        format!("{x:.digits$}")
    } else {
        format!("{x:.3e}")
    }
}

fn bias_name(b: BiasKnowledge) -> &'static str {
    match b {
        BiasKnowledge::InRun => "in-run stability",
        BiasKnowledge::TurnOn => "turn-on repeatability",
    }
}

fn model_name(m: RandomWalkModel) -> &'static str {
    match m {
        RandomWalkModel::Stochastic => "stochastic (1/√3, 1/√20)",
        RandomWalkModel::Primer => "primer eq. 3.14/3.17 (2/3, 4/15)",
    }
}

fn ins_text(r: &InsBudgetReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "INS free-inertial error budget (primer eq. 3.2-3.17): {}",
        r.source
    );
    let _ = writeln!(
        out,
        "  accel bias {} mg, VRW {} m/s/√h, gyro bias {} °/h, ARW {} °/√h; bias known to the {}; \
         random walks: {}",
        sig(r.imu.accel_bias_mg),
        sig(r.imu.vrw_m_s_per_sqrt_hr),
        sig(r.imu.gyro_bias_deg_hr),
        sig(r.imu.arw_deg_per_sqrt_hr),
        bias_name(r.bias_knowledge),
        model_name(r.random_walk_model)
    );
    for channel in &r.channels {
        let _ = writeln!(out, "\n{} channel", channel.name);
        let _ = writeln!(
            out,
            "  {:>8}  {:>12}  {:>12}  {:>12}  {:>12}  {:>13}  dominant (position)",
            "time s", "attitude 1σ", "velocity 1σ", "position 1σ", "position 3σ", "linear sum"
        );
        for e in &channel.rows {
            let _ = writeln!(
                out,
                "  {:>8}  {:>10} °  {:>8} m/s  {:>12}  {:>12}  {:>13}  {}",
                sig(e.t_s),
                sig(e.rss.attitude_deg),
                sig(e.rss.velocity_m_s),
                fmt_len(e.rss.position_m),
                fmt_len(e.three_sigma.position_m),
                fmt_len(e.linear_sum.position_m),
                e.dominant_position_term.unwrap_or("-")
            );
        }
        if !channel.dominance.is_empty() {
            let steps: Vec<String> = channel
                .dominance
                .iter()
                .map(|d| format!("{} from {} s", d.term, sig(d.from_s)))
                .collect();
            let _ = writeln!(out, "  largest position term: {}", steps.join(", then "));
        }
    }
    let horizontal = &r.channels[0].rows;
    let _ = writeln!(out, "\nhorizontal position error by term (1-σ each)");
    let mut header = format!("  {:<22}", "term");
    for t in &r.times_s {
        let _ = write!(header, " {:>12}", format!("{} s", sig(*t)));
    }
    let _ = writeln!(out, "{header}");
    let term_count = horizontal.first().map_or(0, |e| e.terms.len());
    for k in 0..term_count {
        if horizontal
            .iter()
            .all(|e| e.terms[k].error.position_m == 0.0)
        {
            continue;
        }
        let mut line = format!("  {:<22}", horizontal[0].terms[k].term);
        for e in horizontal {
            let _ = write!(line, " {:>12}", fmt_len(e.terms[k].error.position_m));
        }
        let _ = writeln!(out, "{line}");
    }
    let _ = writeln!(
        out,
        "\n1-σ = root-sum-square of the independent terms; 3-σ = 3 × 1-σ; linear sum = the terms \
         added as primer Table 3.1 does (a conservative bound)."
    );
    out
}

/// Log-log plot of the horizontal position error per term and the 1-σ total.
fn plot_ins(path: &Path, growth: &PositionGrowth) -> Result<()> {
    save_plot(
        path,
        (1000, 700),
        |root| draw_ins(root, growth),
        |root| draw_ins(root, growth),
    )
}

fn draw_ins<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    growth: &PositionGrowth,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let (lines, (t0, t1), (y0, y1)) = (&growth.lines, growth.t_range_s, growth.y_range_m);
    let mut chart = log_log_chart(
        &root,
        "Free-inertial horizontal position error by term",
        ("time [s]", "position error 1-σ [m]"),
        (t0, t1),
        (y0, y1),
    )?;
    for (i, (name, pts)) in lines.iter().enumerate() {
        let total = i + 1 == lines.len();
        let color = if total {
            BLACK.to_rgba()
        } else {
            Palette99::pick(i).to_rgba()
        };
        let width = if total { 3 } else { 2 };
        let series = chart
            .draw_series(LineSeries::new(
                pts.iter().map(|(t, y)| (*t, y.max(y0))),
                color.stroke_width(width),
            ))
            .map_err(plot_err)?;
        series.label(name.as_str()).legend(move |(x, y)| {
            PathElement::new([(x, y), (x + 20, y)], color.stroke_width(width))
        });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(plot_err)?;
    root.present().map_err(plot_err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    fn args(argv: &[&str]) -> InsArgs {
        crate::cmd::try_parse_args("ins", argv).unwrap()
    }

    #[test]
    fn defaults_are_the_pipelines() {
        let a = args(&["--grade", "tactical"]);
        let c = a.config().unwrap();
        let d = InsBudgetConfig::new(ImuSource::Grade(Grade::Tactical));
        assert_eq!(c, d);
    }

    #[test]
    fn json_and_text() {
        let a = args(&["--grade", "consumer", "--coefficients", "primer"]);
        let r = ins_budget(&a.config().unwrap()).unwrap();
        let v = ins_json(&r);
        assert_eq!(v["times_s"].as_array().unwrap().len(), 5);
        for ch in ["horizontal", "vertical"] {
            for key in [
                "attitude_error_deg",
                "velocity_error_m_s",
                "position_error_m",
            ] {
                assert_eq!(v[ch][key].as_array().unwrap().len(), 5, "{ch} {key}");
            }
        }
        let gyro = v["horizontal"]["terms"]["gyro_bias"]["position_error_m"][4]
            .as_f64()
            .unwrap();
        assert!((gyro - 3.697e7).abs() < 1e4);
        assert_eq!(v["horizontal"]["dominant_position_term"][4], "gyro_bias");
        assert_eq!(v["horizontal"]["dominance"][1]["term"], "gyro_bias");
        assert!(ins_text(&r).contains("38791.1 km"));
        let msg = format!("{:#}", args(&["--grade", "military"]).config().unwrap_err());
        assert!(msg.contains("--grade 'military'"), "{msg}");
        assert!(
            msg.contains("consumer, industrial, tactical, navigation"),
            "{msg}"
        );
    }

    #[test]
    fn plot_writes_svg() {
        let dir = std::env::temp_dir().join(format!("sextant-budget-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("ins.svg");
        let r = ins_budget(&args(&["--grade", "tactical"]).config().unwrap()).unwrap();
        plot_ins(&path, &r.position_growth((0.1, 3600.0)).unwrap()).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        // One polyline per non-zero term (4) plus the total, and one per legend entry.
        assert!(svg.starts_with("<svg"));
        assert!(svg.matches("<polyline").count() >= 5);
        let pdf = dir.join("ins.pdf");
        assert!(plot_ins(&pdf, &r.position_growth((1.0, 10.0)).unwrap()).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
