//! A reference trajectory read alongside a solution, and the solution's poses compared with it.

use sextant::attitude::Euler321;
use sextant::fusion::ins::NominalState;
use sextant_io::nav_input::TruthRecord;

use super::config::OutputPoint;
use super::errors::Pose;
use super::output::output_position;
use super::sources::Stream;

/// A reference trajectory read as needed, interpolated to the solution's epochs.
pub struct TruthCursor {
    stream: Stream<TruthRecord>,
    before: Option<Pose>,
    after: Option<Pose>,
    done: bool,
}

fn pose_of(r: &TruthRecord) -> Pose {
    Pose {
        t_s: r.t_s,
        lat_rad: r.lat_deg.to_radians(),
        lon_rad: r.lon_deg.to_radians(),
        alt_m: r.alt_m,
        rpy_rad: [
            r.roll_deg.to_radians(),
            r.pitch_deg.to_radians(),
            r.yaw_deg.to_radians(),
        ],
        v_ned_m_s: r.v_ned_m_s.into(),
    }
}

impl TruthCursor {
    /// Reads `stream` as needed.
    pub fn new(stream: Stream<TruthRecord>) -> Self {
        Self {
            stream,
            before: None,
            after: None,
            done: false,
        }
    }

    /// The reference at `t_s` (non-decreasing from call to call), or `None` outside its span.
    pub fn at(&mut self, t_s: f64) -> anyhow::Result<Option<Pose>> {
        while !self.done && self.after.is_none_or(|a| a.t_s < t_s) {
            match self.stream.next_record()? {
                Some(r) => {
                    self.before = self.after.take();
                    self.after = Some(pose_of(&r));
                }
                None => self.done = true,
            }
        }
        Ok(match (self.before, self.after) {
            (_, Some(a)) if a.t_s == t_s => Some(a),
            (Some(b), Some(a)) if b.t_s <= t_s && t_s <= a.t_s => Some(Pose::lerp(&b, &a, t_s)),
            _ => None,
        })
    }
}

/// The pose of `state` at `t_s` (attitude `e`), its position at the output point.
pub(super) fn pose_from(state: &NominalState, e: &Euler321, point: OutputPoint, t_s: f64) -> Pose {
    let (lat_rad, lon_rad, alt_m) = output_position(state, point);
    Pose {
        t_s,
        lat_rad,
        lon_rad,
        alt_m,
        rpy_rad: [e.roll_rad(), e.pitch_rad(), e.yaw_rad()],
        v_ned_m_s: state.v_ned_m_s.into(),
    }
}
