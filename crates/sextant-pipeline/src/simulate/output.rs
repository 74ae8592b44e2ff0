//! The rows of a run's CSV files: truth in the navigation schema, GNSS fixes, IMU increments,
//! and the optional sensors (magnetometer, dual antenna, aiding) with their writers.

use super::gnss_rinex::RINEX_FILES;
use super::Plan;
use crate::atomic::Outputs;
use sextant::attitude::Euler321;
use sextant::sim::aiding::AidingSensors;
use sextant::sim::dual_antenna::DualAntenna;
use sextant::sim::gnss_pvt::{GnssFix, GnssReceiver};
use sextant::sim::magnetometer::Magnetometer;
use sextant::sim::truth::TruthState;
use sextant_io::nav_input::INCREMENTS;
use sextant_io::sensor_csv::{
    MagUnit, NumericCsvWriter, SensorCsvWriter, SensorLayout, SensorSample,
};
use std::path::Path;

/// A `truth.csv` row: `t_s, lat_deg, lon_deg, alt_m, vn/ve/vd_m_s, roll/pitch/yaw_deg`.
pub(super) fn truth_row(s: &TruthState) -> [f64; 10] {
    let e = Euler321::from_quat(&s.q_nb);
    [
        s.t_s,
        s.lla.lat_deg(),
        s.lla.lon_deg(),
        s.lla.alt_m(),
        s.v_ned.x,
        s.v_ned.y,
        s.v_ned.z,
        e.roll_rad().to_degrees(),
        e.pitch_rad().to_degrees(),
        e.yaw_rad().to_degrees(),
    ]
}

/// Every file a run may write into its folder (which of them depends on the plan's sensors).
pub(super) const OUTPUT_FILES: [&str; 11] = [
    "truth.csv",
    "imu.csv",
    "gnss.csv",
    "mag.csv",
    "dual_antenna.csv",
    "aiding.csv",
    "gnss_raw.csv",
    RINEX_FILES[0],
    RINEX_FILES[1],
    RINEX_FILES[2],
    RINEX_FILES[3],
];

/// `gnss.csv` columns (docs/simulate.md).
pub(super) const GNSS_COLUMNS: [&str; 19] = [
    "t_s",
    "t_report_s",
    "fix",
    "lat_deg",
    "lon_deg",
    "alt_m",
    "vn_m_s",
    "ve_m_s",
    "vd_m_s",
    "sigma_n_m",
    "sigma_e_m",
    "sigma_d_m",
    "sigma_vn_m_s",
    "sigma_ve_m_s",
    "sigma_vd_m_s",
    "num_sats",
    "hdop",
    "vdop",
    "truth_spoofed",
];

/// A `gnss.csv` row of fix `f`.
pub(super) fn gnss_row(f: &GnssFix) -> [f64; 19] {
    [
        f.t_s,
        f.t_report_s,
        f64::from(u8::from(f.valid)),
        f.lat_rad.to_degrees(),
        f.lon_rad.to_degrees(),
        f.alt_m,
        f.v_ned.x,
        f.v_ned.y,
        f.v_ned.z,
        f.sigma_ned_m.x,
        f.sigma_ned_m.y,
        f.sigma_ned_m.z,
        f.sigma_v_m_s.x,
        f.sigma_v_m_s.y,
        f.sigma_v_m_s.z,
        f.satellites as f64,
        f.hdop,
        f.vdop,
        f64::from(u8::from(f.spoofed)),
    ]
}

/// `imu.csv` columns when the IMU writes Δθ/Δv increments: `t_s`, then the increment columns
/// that `sextant ins` reads ([`INCREMENTS`]).
pub(super) const INCREMENT_COLUMNS: [&str; 7] = [
    "t_s",
    INCREMENTS[0],
    INCREMENTS[1],
    INCREMENTS[2],
    INCREMENTS[3],
    INCREMENTS[4],
    INCREMENTS[5],
];

/// Output intervals (IMU samples) between two outputs of a sensor at `rate_hz`.
pub(super) fn period(imu_rate_hz: f64, rate_hz: f64) -> u64 {
    (imu_rate_hz / rate_hz).round().max(1.0) as u64
}

/// The optional sensors of a run and their CSV writers.
pub(super) struct Extras {
    mag: Option<(
        Magnetometer,
        u64,
        SensorCsvWriter<std::io::BufWriter<std::fs::File>>,
        SensorSample,
    )>,
    dual: Option<(
        DualAntenna,
        u64,
        NumericCsvWriter<std::io::BufWriter<std::fs::File>>,
    )>,
    aiding: Option<(
        AidingSensors,
        u64,
        NumericCsvWriter<std::io::BufWriter<std::fs::File>>,
    )>,
}

impl Extras {
    pub(super) fn new(
        plan: &Plan,
        seed: u64,
        dir: &Path,
        outs: &mut Outputs,
    ) -> anyhow::Result<Self> {
        let mag = match &plan.mag {
            None => None,
            Some((c, rate)) => {
                let layout = SensorLayout {
                    mag: Some(MagUnit::MicroTesla),
                    extras: vec!["truth_disturbed".into()],
                    ..SensorLayout::default()
                };
                let sample = SensorSample {
                    extras: vec![0.0],
                    ..SensorSample::default()
                };
                Some((
                    Magnetometer::new(c.clone(), seed)?,
                    period(plan.imu_rate_hz, *rate),
                    outs.sensor_csv(dir.join("mag.csv"), layout)?,
                    sample,
                ))
            }
        };
        let dual = match &plan.dual {
            None => None,
            Some(c) => Some((
                DualAntenna::new(*c, seed)?,
                period(plan.imu_rate_hz, c.rate_hz),
                outs.csv(
                    dir.join("dual_antenna.csv"),
                    &[
                        "t_s",
                        "valid",
                        "heading_deg",
                        "pitch_deg",
                        "sigma_heading_deg",
                        "sigma_pitch_deg",
                    ],
                )?,
            )),
        };
        let aiding = match &plan.aiding {
            None => None,
            Some((c, rate)) => Some((
                AidingSensors::new(c.clone(), seed)?,
                period(plan.imu_rate_hz, *rate),
                outs.csv(
                    dir.join("aiding.csv"),
                    &[
                        "t_s",
                        "odometer_m_s",
                        "airspeed_m_s",
                        "dvl_x_m_s",
                        "dvl_y_m_s",
                        "dvl_z_m_s",
                        "baro_alt_m",
                    ],
                )?,
            )),
        };
        Ok(Self { mag, dual, aiding })
    }

    /// Writes what is due at output interval `k`, truth state `s`; the dual antenna sees as
    /// many common satellites as `gnss` has visible.
    pub(super) fn write(
        &mut self,
        k: u64,
        s: &TruthState,
        gnss: Option<&GnssReceiver>,
    ) -> anyhow::Result<()> {
        if let Some((m, p, w, sample)) = self.mag.as_mut() {
            if k % *p == 0 {
                let r = m.measure(s.t_s, &s.lla, &s.q_nb)?;
                sample.t_s = s.t_s;
                sample.mag_ut = Some(r.m_b_ut);
                sample.extras[0] = f64::from(u8::from(r.disturbed));
                w.write_sample(sample)?;
            }
        }
        if let Some((d, p, w)) = self.dual.as_mut() {
            if k % *p == 0 {
                let common = gnss.map_or(usize::MAX, |g| g.visible(&s.lla, s.t_s).len());
                let f = d.measure(&s.q_nb, common);
                w.write_row(&[
                    s.t_s,
                    f64::from(u8::from(f.valid)),
                    f.heading_rad.to_degrees(),
                    f.pitch_rad.to_degrees(),
                    f.sigma_heading_rad.to_degrees(),
                    f.sigma_pitch_rad.to_degrees(),
                ])?;
            }
        }
        if let Some((a, p, w)) = self.aiding.as_mut() {
            if k % *p == 0 {
                let m = a.measure(s.t_s, &s.v_ned, &s.q_nb, s.lla.alt_m());
                w.write_row(&[
                    s.t_s,
                    m.odometer_m_s,
                    m.airspeed_m_s,
                    m.dvl_b_m_s.x,
                    m.dvl_b_m_s.y,
                    m.dvl_b_m_s.z,
                    m.baro_alt_m,
                ])?;
            }
        }
        Ok(())
    }

    pub(super) fn flush(&mut self) -> anyhow::Result<()> {
        if let Some((_, _, w, _)) = self.mag.as_mut() {
            w.flush()?;
        }
        if let Some((_, _, w)) = self.dual.as_mut() {
            w.flush()?;
        }
        if let Some((_, _, w)) = self.aiding.as_mut() {
            w.flush()?;
        }
        Ok(())
    }
}
