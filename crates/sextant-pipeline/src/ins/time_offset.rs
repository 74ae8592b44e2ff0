//! The IMU–GNSS time offset of a run's inputs (`estimate_time_offset`): a pass over the IMU and
//! GNSS records before the filter runs, matching the GNSS course with the gyro's turn rate
//! ([`sextant::fusion::ins::TimeOffsetEstimator`]). The forward pass then adds the offset to
//! every GNSS time tag. Memory: two values per IMU sample for the length of the pass.

use nalgebra::Vector3;
use sextant::earth::{Lla, Radii};
use sextant::fusion::ins::{TimeOffset, TimeOffsetEstimator};
use sextant_io::nav_input::{GnssRecord, ImuData};

use super::sources::{self, Source};

/// Largest offset searched, s.
pub const MAX_OFFSET_S: f64 = 0.5;
/// GNSS speed below which a fix's course is not used, m/s.
pub const MIN_SPEED_M_S: f64 = 1.0;

/// The NED velocity between two fixes, m/s (`None` for a zero or negative interval).
fn velocity_between(a: &GnssRecord, b: &GnssRecord) -> Option<Vector3<f64>> {
    let dt = b.t_s - a.t_s;
    if dt.is_nan() || dt <= 0.0 {
        return None;
    }
    let lla = Lla::from_degrees(a.lat_deg, a.lon_deg, a.alt_m).ok()?;
    let r = Radii::at(&lla);
    let h = a.alt_m;
    Some(Vector3::new(
        (b.lat_deg - a.lat_deg).to_radians() * (r.meridian_m + h) / dt,
        (b.lon_deg - a.lon_deg).to_radians() * (r.transverse_m + h) * lla.lat_rad().cos() / dt,
        -(b.alt_m - a.alt_m) / dt,
    ))
}

/// Half the span of the fixes whose position difference gives the velocity of a receiver
/// without one, s (a central difference: no lag; its noise falls with the span).
pub const POSITION_VELOCITY_HALF_SPAN_S: f64 = 1.0;

/// The offset of `source`'s records (`None` when the record has too few turns at speed).
/// GNSS velocity comes from the receiver, or, when it has none, from the positions
/// [`POSITION_VELOCITY_HALF_SPAN_S`] before and after each fix. Bad IMU rows are handled by
/// `bad_rows`, as in the run.
pub fn estimate(
    source: &Source,
    bad_rows: sextant_io::sensor_csv::BadRowPolicy,
) -> anyhow::Result<Option<TimeOffset>> {
    let mut inputs = sources::open(source, None, None, bad_rows)?;
    let mut est = TimeOffsetEstimator::new();
    let mut prev_t: Option<f64> = None;
    while let Some(rec) = inputs.imu.next_record()? {
        let dt = prev_t.map_or(0.0, |t0| rec.t_s - t0);
        prev_t = Some(rec.t_s);
        match rec.data {
            ImuData::Rates {
                gyr_rad_s,
                acc_m_s2,
            } => est.push_imu(rec.t_s, &gyr_rad_s, &acc_m_s2),
            ImuData::Increments { dtheta_rad, dv_m_s } if dt > 0.0 => {
                est.push_imu(rec.t_s, &(dtheta_rad / dt), &(dv_m_s / dt))
            }
            ImuData::Increments { .. } => {}
        }
    }
    if let Some(gnss) = inputs.gnss.as_mut() {
        // Fixes of the last 2 × half span, for receivers without velocity.
        let mut recent: std::collections::VecDeque<GnssRecord> = Default::default();
        let mut last_pushed_s = f64::NEG_INFINITY;
        while let Some(g) = gnss.next_record()? {
            if let Some(v) = g.v_ned_m_s {
                est.push_gnss(g.t_s, &v);
                continue;
            }
            while recent
                .front()
                .is_some_and(|a| g.t_s - a.t_s > 2.0 * POSITION_VELOCITY_HALF_SPAN_S)
            {
                recent.pop_front();
            }
            // The fix nearest the middle of the span gets the velocity from its ends.
            if let Some(a) = recent.front() {
                let mid = 0.5 * (a.t_s + g.t_s);
                let centre = recent
                    .iter()
                    .min_by(|x, y| (x.t_s - mid).abs().total_cmp(&(y.t_s - mid).abs()));
                if let (Some(c), Some(v)) = (centre, velocity_between(a, &g)) {
                    if g.t_s - a.t_s >= POSITION_VELOCITY_HALF_SPAN_S && c.t_s > last_pushed_s {
                        est.push_gnss(c.t_s, &v);
                        last_pushed_s = c.t_s;
                    }
                }
            }
            recent.push_back(g);
        }
    }
    Ok(est.estimate(MAX_OFFSET_S, MIN_SPEED_M_S))
}
