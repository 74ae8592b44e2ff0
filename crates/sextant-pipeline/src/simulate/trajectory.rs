//! Motion profiles from the scenario: `[[segment]]` tables, a gnss-ins-sim motion definition,
//! or a recorded truth trajectory.

use super::scenario::{line_of, segment_line, LimitsToml, Located, SegmentToml, TrajectoryToml};
use anyhow::{anyhow, Context};
use sextant::attitude::Euler321;
use sextant::earth::Lla;
use sextant::sim::trajectory::motion_def::{parse_motion_def, Mobility, MotionDefProfile};
use sextant::sim::trajectory::recorded::{RecordedProfile, RecordedSample};
use sextant::sim::trajectory::segments::{Limits, Segment, SegmentProfile, SegmentStart, TurnRate};
use sextant::sim::SimError;
use sextant_io::sensor_csv::{SensorCsvReader, SensorSample};
use std::path::Path;

/// The `i`-th (0-based) `[[segment]]` table in SI units.
fn segment(i: usize, t: &SegmentToml, at: &Located) -> anyhow::Result<Segment> {
    let d = std::f64::consts::PI / 180.0;
    let bad = |field: &str, problem: &str| {
        let line = segment_line(at.text, i, field).map_or(String::new(), |l| format!("{l}:"));
        anyhow!(
            "{}:{line} segment {}, `{field}`: {problem}",
            at.path.display(),
            i + 1
        )
    };
    let rate = |rate_deg_s: Option<f64>, radius_m: Option<f64>| match (rate_deg_s, radius_m) {
        (Some(r), None) => Ok(TurnRate::Rate(r * d)),
        (None, Some(r)) => Ok(TurnRate::Radius(r)),
        _ => Err(bad(
            "rate_deg_s",
            "give exactly one of rate_deg_s and radius_m",
        )),
    };
    Ok(match t {
        SegmentToml::Hold { duration_s } => Segment::Hold {
            duration_s: *duration_s,
        },
        SegmentToml::Accelerate {
            speed_m_s,
            accel_m_s2,
        } => Segment::Accelerate {
            speed_m_s: *speed_m_s,
            accel_m_s2: *accel_m_s2,
        },
        SegmentToml::Turn {
            by_deg,
            heading_deg,
            rate_deg_s,
            radius_m,
            coordinated,
        } => {
            let rate = rate(*rate_deg_s, *radius_m)?;
            match (by_deg, heading_deg) {
                (Some(by), None) => Segment::Turn {
                    by_rad: by * d,
                    rate,
                    coordinated: *coordinated,
                },
                (None, Some(h)) => Segment::TurnTo {
                    heading_rad: h * d,
                    rate,
                    coordinated: *coordinated,
                },
                _ => return Err(bad("by_deg", "give exactly one of by_deg and heading_deg")),
            }
        }
        SegmentToml::Climb {
            altitude_change_m,
            vertical_speed_m_s,
        } => Segment::Climb {
            altitude_change_m: *altitude_change_m,
            vertical_speed_m_s: *vertical_speed_m_s,
        },
        SegmentToml::Pitch { pitch_deg } => Segment::Pitch {
            pitch_rad: pitch_deg * d,
        },
        SegmentToml::Bank { roll_deg } => Segment::Bank {
            roll_rad: roll_deg * d,
        },
        SegmentToml::FigureEight {
            radius_m,
            coordinated,
        } => Segment::FigureEight {
            radius_m: *radius_m,
            coordinated: *coordinated,
        },
        SegmentToml::Waypoints {
            points_deg,
            radius_m,
        } => Segment::Waypoints {
            points: points_deg.iter().map(|[a, b]| (a * d, b * d)).collect(),
            turn_radius_m: *radius_m,
        },
    })
}

/// The segment profile of `[trajectory]` (start), `[limits]` and the `[[segment]]` tables.
pub(super) fn segment_profile(
    traj: &TrajectoryToml,
    limits: &LimitsToml,
    segs: &[SegmentToml],
    at: &Located,
) -> anyhow::Result<SegmentProfile> {
    let d = std::f64::consts::PI / 180.0;
    let at_t = at.in_section("trajectory");
    let at_l = at.in_section("limits");
    let need = |key: &str, v: Option<f64>| {
        v.ok_or_else(|| at_t.bad(key, "missing: segment scenarios need the start position"))
    };
    let position = Lla::from_degrees(
        need("start_lat_deg", traj.start_lat_deg)?,
        need("start_lon_deg", traj.start_lon_deg)?,
        traj.start_alt_m.unwrap_or(0.0),
    )
    .map_err(|e| at_t.bad("start_lat_deg", e))?;
    let start = SegmentStart {
        position,
        heading_rad: traj.start_heading_deg.unwrap_or(0.0) * d,
        speed_m_s: traj.start_speed_m_s.unwrap_or(0.0),
    };
    let dl = Limits::default();
    let pick = |key: &str, v: Option<f64>, default: f64, scale: f64| -> anyhow::Result<f64> {
        Ok(match v {
            Some(v) => at_l.positive(key, Some(v), 0.0)? * scale,
            None => default,
        })
    };
    let l = limits;
    let limits = Limits {
        max_accel_m_s2: pick("max_accel_m_s2", l.max_accel_m_s2, dl.max_accel_m_s2, 1.0)?,
        max_jerk_m_s3: pick("max_jerk_m_s3", l.max_jerk_m_s3, dl.max_jerk_m_s3, 1.0)?,
        max_yaw_rate_rad_s: pick(
            "max_yaw_rate_deg_s",
            l.max_yaw_rate_deg_s,
            dl.max_yaw_rate_rad_s,
            d,
        )?,
        max_yaw_accel_rad_s2: pick(
            "max_yaw_accel_deg_s2",
            l.max_yaw_accel_deg_s2,
            dl.max_yaw_accel_rad_s2,
            d,
        )?,
        max_pitch_rate_rad_s: pick(
            "max_pitch_rate_deg_s",
            l.max_pitch_rate_deg_s,
            dl.max_pitch_rate_rad_s,
            d,
        )?,
        max_pitch_accel_rad_s2: pick(
            "max_pitch_accel_deg_s2",
            l.max_pitch_accel_deg_s2,
            dl.max_pitch_accel_rad_s2,
            d,
        )?,
        max_roll_rate_rad_s: pick(
            "max_roll_rate_deg_s",
            l.max_roll_rate_deg_s,
            dl.max_roll_rate_rad_s,
            d,
        )?,
        max_roll_accel_rad_s2: pick(
            "max_roll_accel_deg_s2",
            l.max_roll_accel_deg_s2,
            dl.max_roll_accel_rad_s2,
            d,
        )?,
        max_lateral_accel_m_s2: pick(
            "max_lateral_accel_m_s2",
            l.max_lateral_accel_m_s2,
            dl.max_lateral_accel_m_s2,
            1.0,
        )?,
    };
    let segments = segs
        .iter()
        .enumerate()
        .map(|(i, s)| segment(i, s, at))
        .collect::<anyhow::Result<Vec<_>>>()?;
    SegmentProfile::new(start, &segments, limits).map_err(|e| match &e {
        SimError::InvalidField {
            item,
            field,
            problem,
        } => {
            let index = item
                .strip_prefix("segment ")
                .and_then(|n| n.parse::<usize>().ok());
            let line = index
                .and_then(|n| segment_line(at.text, n - 1, field))
                .or_else(|| line_of(at.text, field))
                .map_or(String::new(), |l| format!("{l}:"));
            anyhow!("{}:{line} {item}, `{field}`: {problem}", at.path.display())
        }
        _ => anyhow!("{}: {e}", at.path.display()),
    })
}

/// Reads a recorded truth CSV (`t_s, lat_deg, lon_deg, alt_m, roll_deg, pitch_deg, yaw_deg`,
/// e.g. a `truth.csv` written by a simulation run; other columns are ignored).
pub(super) fn recorded_profile(path: &Path) -> anyhow::Result<RecordedProfile> {
    let mut reader = SensorCsvReader::open(path)?;
    let names = [
        "lat_deg",
        "lon_deg",
        "alt_m",
        "roll_deg",
        "pitch_deg",
        "yaw_deg",
    ];
    let idx: Vec<usize> = names
        .iter()
        .map(|n| {
            reader.schema().extra_index(n).ok_or_else(|| {
                anyhow!(
                    "{}: missing column `{n}` (expected t_s, {})",
                    path.display(),
                    names.join(", ")
                )
            })
        })
        .collect::<anyhow::Result<_>>()?;
    let mut sample = SensorSample::default();
    let mut samples = Vec::new();
    while reader.read_sample(&mut sample)? {
        let x: Vec<f64> = idx.iter().map(|&i| sample.extras[i]).collect();
        let line = reader.line_number();
        let lla = Lla::from_degrees(x[0], x[1], x[2])
            .map_err(|e| anyhow!("{}:{line}: {e}", path.display()))?;
        let att = Euler321::from_deg(x[5], x[4], x[3])
            .map_err(|e| anyhow!("{}:{line}: {e}", path.display()))?;
        samples.push(RecordedSample {
            t_s: sample.t_s,
            lla,
            q_nb: att.to_quat(),
        });
    }
    RecordedProfile::new(&samples).map_err(|e| anyhow!("{}: {e}", path.display()))
}

/// The motion definition at `md_path`, stepped with `[trajectory]`'s mobility limits.
pub(super) fn motion_def_profile(
    md_path: &Path,
    traj: &TrajectoryToml,
    imu_rate_hz: f64,
    at: &Located,
) -> anyhow::Result<MotionDefProfile> {
    let md_text = sextant_io::whole_file::read_text(
        md_path,
        sextant_io::whole_file::MAX_CONFIG_BYTES,
        "motion definition",
    )
    .with_context(|| format!("reading {}", md_path.display()))?;
    let def = parse_motion_def(&md_text).map_err(|e| anyhow!("{}: {e}", md_path.display()))?;
    let deg = |key: &str, v: Option<f64>, default_rad: f64| -> anyhow::Result<f64> {
        Ok(at.positive(key, v, default_rad.to_degrees())?.to_radians())
    };
    let mobility = Mobility {
        max_accel_m_s2: at.positive("max_accel_m_s2", traj.max_accel_m_s2, 1.0)?,
        max_angular_accel_rad_s2: deg(
            "max_angular_accel_deg_s2",
            traj.max_angular_accel_deg_s2,
            0.5,
        )?,
        max_angular_rate_rad_s: deg("max_angular_rate_deg_s", traj.max_angular_rate_deg_s, 2.0)?,
    };
    let step_rate = at.positive("step_rate_hz", traj.step_rate_hz, imu_rate_hz)?;
    MotionDefProfile::new(&def, step_rate, mobility)
        .map_err(|e| anyhow!("{}: {e}", md_path.display()))
}
