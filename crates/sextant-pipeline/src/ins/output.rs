//! The navigation CSV of a GNSS/INS run (one row per output epoch), formatted and written on
//! its own thread.
//!
//! Columns: time; position (°, °, m), NED velocity (m/s), 3-2-1 attitude (°); the 1-σ of each;
//! the estimated gyroscope (°/h) and accelerometer (mg) biases with their 1-σ; flags (0/1):
//! `aligned`, `gnss_used` and `gnss_rejected` (a GNSS fix accepted / rejected since the
//! previous row), `gnss_outage`, `zupt` (a zero-velocity update since the previous row),
//! `static`, `heading_observable`, the GNSS position and velocity parts' `used`, `downweighted`,
//! `rejected`, then the same three for the aiding sensors (`odometer_`, `airspeed_`, `dvl_`,
//! `baro_`: a measurement of that sensor used / down-weighted / rejected since the previous
//! row), `gnss_spoofing_suspected` (the spoofing detector's CUSUM is above its threshold at the
//! row, [`sextant::fusion::ins::SpoofingMonitor`]) and last `gnss_jamming` (the jamming
//! monitor suspects jamming at the row, [`sextant::fusion::ins::JammingMonitor`]; always 0
//! without raw GNSS carrying C/N0). Rows before the alignment
//! completes carry NaN (empty)
//! navigation fields and `aligned` = 0, so that there is one row per output epoch.
//!
//! Position is that of `output_point` (the IMU, or the GNSS antenna); velocity is the IMU's
//! (the lever arm's rotation, C_nb (ω × l), adds centimetres per second at most in a car).
//!
//! Attitude σ: that of the vehicle attitude (the found or estimated mounting's uncertainty
//! included, [`sextant::fusion::ins::Solution::sigma_att_heading_rad`]); the attitude error, a
//! small rotation in NED, is resolved in the heading frame: yaw's σ is that of its down
//! component, roll's and pitch's those of its horizontal components along and across the
//! heading, their correlation included (the smoother's rows the same, from the smoothed
//! covariance, [`sextant::fusion::ins::AttitudeCovariance`]).

use std::path::Path;

use nalgebra::{UnitQuaternion, Vector3};
use sextant::attitude::Euler321;
use sextant::fusion::ins::NominalState;
use sextant_io::sensor_csv::NumericCsvWriter;

use crate::atomic::OutputFile;

use super::batch_pool::BatchPool;
use super::config::OutputPoint;

/// Output column names, in order.
pub const COLUMNS: [&str; 58] = [
    "t_s",
    "lat_deg",
    "lon_deg",
    "alt_m",
    "vn_m_s",
    "ve_m_s",
    "vd_m_s",
    "roll_deg",
    "pitch_deg",
    "yaw_deg",
    "sigma_n_m",
    "sigma_e_m",
    "sigma_d_m",
    "sigma_vn_m_s",
    "sigma_ve_m_s",
    "sigma_vd_m_s",
    "sigma_roll_deg",
    "sigma_pitch_deg",
    "sigma_yaw_deg",
    "gyr_bias_x_deg_h",
    "gyr_bias_y_deg_h",
    "gyr_bias_z_deg_h",
    "acc_bias_x_mg",
    "acc_bias_y_mg",
    "acc_bias_z_mg",
    "sigma_gyr_bias_x_deg_h",
    "sigma_gyr_bias_y_deg_h",
    "sigma_gyr_bias_z_deg_h",
    "sigma_acc_bias_x_mg",
    "sigma_acc_bias_y_mg",
    "sigma_acc_bias_z_mg",
    "aligned",
    "gnss_used",
    "gnss_rejected",
    "gnss_outage",
    "zupt",
    "static",
    "heading_observable",
    "gnss_pos_used",
    "gnss_pos_downweighted",
    "gnss_pos_rejected",
    "gnss_vel_used",
    "gnss_vel_downweighted",
    "gnss_vel_rejected",
    "odometer_used",
    "odometer_downweighted",
    "odometer_rejected",
    "airspeed_used",
    "airspeed_downweighted",
    "airspeed_rejected",
    "dvl_used",
    "dvl_downweighted",
    "dvl_rejected",
    "baro_used",
    "baro_downweighted",
    "baro_rejected",
    "gnss_spoofing_suspected",
    "gnss_jamming",
];

/// Decimals per column: time to 0.1 ms, latitude/longitude to 1e-8° (about 1 mm), height to
/// 1 mm, velocity to 1 mm/s, angles to 1e-4° (0.4″); σ to the same resolution, biases to
/// 0.001 °/h and 1 µg. Enough for any navigation-grade solution, and each digit fewer is
/// formatting time saved (the CSV is the largest cost of a run).
const DECIMALS: [usize; 58] = [
    4, 8, 8, 3, 3, 3, 3, 4, 4, 4, 3, 3, 3, 3, 3, 3, 4, 4, 4, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 0,
    0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
];

const RAD_S_TO_DEG_H: f64 = 180.0 / std::f64::consts::PI * 3600.0;
const M_S2_TO_MG: f64 = 1000.0 / sextant::sensors::units::G0_M_S2;

/// Flags of one output row.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RowFlags {
    /// The filter is aligned (navigation fields are valid).
    pub aligned: bool,
    /// A GNSS fix was accepted since the previous row.
    pub gnss_used: bool,
    /// A GNSS fix was rejected since the previous row.
    pub gnss_rejected: bool,
    /// No GNSS has been accepted for longer than the outage threshold.
    pub gnss_outage: bool,
    /// A zero-velocity update was applied since the previous row.
    pub zupt: bool,
    /// The static detector fires.
    pub is_static: bool,
    /// Heading is observable.
    pub heading_observable: bool,
    /// What became of the GNSS positions since the previous row.
    pub gnss_pos: PartFlags,
    /// What became of the GNSS velocities since the previous row.
    pub gnss_vel: PartFlags,
    /// What became of the aiding measurements since the previous row.
    pub aiding: AidingFlags,
    /// The spoofing detector suspects the GNSS at this row.
    pub gnss_spoofing_suspected: bool,
    /// The jamming monitor suspects jamming at this row.
    pub gnss_jamming: bool,
}

/// What became of each aiding sensor's measurements since the previous row.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct AidingFlags {
    /// Wheel odometer.
    pub odometer: PartFlags,
    /// Airspeed.
    pub airspeed: PartFlags,
    /// DVL.
    pub dvl: PartFlags,
    /// Barometer.
    pub baro: PartFlags,
}

/// What became of one part of the GNSS fixes (position or velocity) since the previous row;
/// a down-weighted part is also used.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PartFlags {
    /// Used by the filter (with its nominal or an inflated noise).
    pub used: bool,
    /// Used with an inflated noise (robust down-weighting, or forced after rejections).
    pub down_weighted: bool,
    /// Rejected (χ² gate, invalid values, too old).
    pub rejected: bool,
}

impl RowFlags {
    /// The flag columns as one word: bit `i` is flag column `i` in [`COLUMNS`] order
    /// (`aligned` … `gnss_jamming`). Built by shifts, without an intermediate array of
    /// flags: the writer calls it once per row.
    pub(super) fn bits(self) -> u32 {
        let bit = |b: bool, i: u32| u32::from(b) << i;
        // The used / down-weighted / rejected triple of one part, from bit `i` on.
        let part = |f: PartFlags, i: u32| {
            bit(f.used, i) | bit(f.down_weighted, i + 1) | bit(f.rejected, i + 2)
        };
        let a = self.aiding;
        bit(self.aligned, 0)
            | bit(self.gnss_used, 1)
            | bit(self.gnss_rejected, 2)
            | bit(self.gnss_outage, 3)
            | bit(self.zupt, 4)
            | bit(self.is_static, 5)
            | bit(self.heading_observable, 6)
            | part(self.gnss_pos, 7)
            | part(self.gnss_vel, 10)
            | part(a.odometer, 13)
            | part(a.airspeed, 16)
            | part(a.dvl, 19)
            | part(a.baro, 22)
            | bit(self.gnss_spoofing_suspected, 25)
            | bit(self.gnss_jamming, 26)
    }
}

/// One-σ values of a row, in SI units (m, m/s, rad, rad/s, m/s²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RowSigmas {
    /// Position N, E, D.
    pub pos_ned_m: Vector3<f64>,
    /// Velocity N, E, D.
    pub vel_ned_m_s: Vector3<f64>,
    /// Roll, pitch, yaw: the attitude error resolved in the heading frame
    /// ([`sextant::fusion::ins::heading_frame_sigma`]).
    pub att_rpy_rad: Vector3<f64>,
    /// Gyroscope bias.
    pub gyro_bias_rad_s: Vector3<f64>,
    /// Accelerometer bias.
    pub accel_bias_m_s2: Vector3<f64>,
}

impl RowSigmas {
    /// All NaN (before alignment).
    pub fn unknown() -> Self {
        let n = Vector3::repeat(f64::NAN);
        Self {
            pos_ned_m: n,
            vel_ned_m_s: n,
            att_rpy_rad: n,
            gyro_bias_rad_s: n,
            accel_bias_m_s2: n,
        }
    }
}

/// Position of the output reference point.
pub fn output_position(state: &NominalState, point: OutputPoint) -> (f64, f64, f64) {
    let lla = &state.lla;
    match point {
        OutputPoint::Imu => (lla.lat_rad(), lla.lon_rad(), lla.alt_m()),
        OutputPoint::Antenna => {
            let d_ned = state.q_nb * state.lever_arm_b_m;
            let r = sextant::earth::Radii::at(lla);
            let h = lla.alt_m();
            (
                lla.lat_rad() + d_ned.x / (r.meridian_m + h),
                lla.lon_rad() + d_ned.y / ((r.transverse_m + h) * lla.lat_rad().cos()),
                h - d_ned.z,
            )
        }
    }
}

/// Output decimation: whether a row is due at `t_s`.
pub(super) struct Decimator {
    period_s: Option<f64>,
    next_s: f64,
}

impl Decimator {
    /// Every sample with `None`, else rows `1 / rate_hz` apart.
    pub(super) fn new(rate_hz: Option<f64>) -> Self {
        Self {
            period_s: rate_hz.map(|r| 1.0 / r),
            next_s: f64::NEG_INFINITY,
        }
    }

    /// Whether a row is due at `t_s` (non-decreasing from call to call).
    pub(super) fn due(&mut self, t_s: f64) -> bool {
        match self.period_s {
            None => true,
            Some(p) if t_s + 1e-9 >= self.next_s => {
                self.next_s = if self.next_s.is_finite() {
                    self.next_s + p
                } else {
                    t_s + p
                };
                if self.next_s <= t_s {
                    self.next_s = t_s + p;
                }
                true
            }
            Some(_) => false,
        }
    }
}

/// Rows per batch handed to the formatting thread.
const BATCH_ROWS: usize = 1024;

/// Batches in existence at most: when all are queued or being written, the filter waits for
/// one to come back instead of allocating another (fresh pages cost page faults, and the
/// filter running far ahead of the writer gains nothing).
const BATCHES: usize = 4;

/// One output epoch as the filter hands it over. The writer thread turns it into the
/// columns, so the attitude's inverse trigonometry and the unit conversions run there, off
/// the filter's path.
#[derive(Debug, Clone, Copy)]
struct NavSample {
    t_s: f64,
    /// `None` before alignment.
    nav: Option<NavFields>,
    sigmas: RowSigmas,
    flags: RowFlags,
}

/// The navigation fields of a [`NavSample`].
#[derive(Debug, Clone, Copy)]
struct NavFields {
    /// Output position: latitude, longitude (rad), height (m).
    lla: (f64, f64, f64),
    v_ned_m_s: Vector3<f64>,
    q_nb: UnitQuaternion<f64>,
    gyro_bias_rad_s: Vector3<f64>,
    accel_bias_m_s2: Vector3<f64>,
}

/// The numeric columns of a row, before the flags ([`RowFlags::bits`]).
const VALUE_COLUMNS: usize = 31;
const _: () = assert!(VALUE_COLUMNS + 27 == COLUMNS.len());

impl NavSample {
    /// The row's numeric columns in [`COLUMNS`] order and units; the flags follow them
    /// ([`RowFlags::bits`]).
    fn values(&self) -> [f64; VALUE_COLUMNS] {
        let mut r = [f64::NAN; VALUE_COLUMNS];
        r[0] = self.t_s;
        if let Some(n) = &self.nav {
            let e = Euler321::from_quat(&n.q_nb);
            let sigmas = &self.sigmas;
            r[1] = n.lla.0.to_degrees();
            r[2] = n.lla.1.to_degrees();
            r[3] = n.lla.2;
            r[4..7].copy_from_slice(n.v_ned_m_s.as_slice());
            r[7] = e.roll_rad().to_degrees();
            r[8] = e.pitch_rad().to_degrees();
            r[9] = e.yaw_rad().to_degrees();
            r[10..13].copy_from_slice(sigmas.pos_ned_m.as_slice());
            r[13..16].copy_from_slice(sigmas.vel_ned_m_s.as_slice());
            for i in 0..3 {
                r[16 + i] = sigmas.att_rpy_rad[i].to_degrees();
                r[19 + i] = n.gyro_bias_rad_s[i] * RAD_S_TO_DEG_H;
                r[22 + i] = n.accel_bias_m_s2[i] * M_S2_TO_MG;
                r[25 + i] = sigmas.gyro_bias_rad_s[i] * RAD_S_TO_DEG_H;
                r[28 + i] = sigmas.accel_bias_m_s2[i] * M_S2_TO_MG;
            }
        }
        r
    }
}

/// Writes rows of the navigation CSV. Formatting the numbers costs about as much as the
/// filter, so a second thread formats and writes while the filter runs: samples go over in
/// batches of `BATCH_ROWS` rows, and the emptied batches come back for reuse (no
/// allocation per row). The 27 flag columns go as one word, whose text the CSV writer keeps
/// from row to row.
pub struct NavWriter {
    point: OutputPoint,
    batch: Vec<NavSample>,
    /// Where the next empty batch comes from (at most [`BATCHES`] exist).
    pool: BatchPool<NavSample>,
    to_writer: Option<std::sync::mpsc::SyncSender<Vec<NavSample>>>,
    thread: Option<std::thread::JoinHandle<anyhow::Result<()>>>,
    /// The output; `None` once [`NavWriter::finish`] has handed it on.
    out: Option<OutputFile>,
}

impl NavWriter {
    /// Starts the output `path` ([`crate::atomic::OutputFile`]: written to a temporary beside
    /// it, which [`NavWriter::finish`] hands back for the run to commit).
    pub fn create(path: &Path, point: OutputPoint) -> anyhow::Result<Self> {
        let out = OutputFile::create(path)?;
        let name = out.name();
        let file = out.file()?;
        let (to_writer, samples) = std::sync::mpsc::sync_channel::<Vec<NavSample>>(BATCHES);
        let (mut pool, give_back) = BatchPool::new(BATCHES, BATCH_ROWS);
        let thread = std::thread::spawn(move || -> anyhow::Result<()> {
            let mut csv =
                NumericCsvWriter::on_file(file, name, &COLUMNS)?.with_decimals(&DECIMALS)?;
            for mut batch in samples {
                for s in &batch {
                    csv.write_row_with_flags(&s.values(), u64::from(s.flags.bits()))?;
                }
                batch.clear();
                // The receiver is gone only when the writer is being dropped.
                let _ = give_back.send(batch);
            }
            csv.flush()?;
            Ok(())
        });
        Ok(Self {
            point,
            batch: pool.take().unwrap_or_default(),
            pool,
            to_writer: Some(to_writer),
            thread: Some(thread),
            out: Some(out),
        })
    }

    /// Writes one row; `state` is `None` before alignment.
    pub fn write(
        &mut self,
        t_s: f64,
        state: Option<&NominalState>,
        sigmas: &RowSigmas,
        flags: RowFlags,
    ) -> anyhow::Result<()> {
        let nav = state.map(|s| NavFields {
            lla: output_position(s, self.point),
            v_ned_m_s: s.v_ned_m_s,
            q_nb: s.q_nb,
            gyro_bias_rad_s: s.gyro_bias_rad_s,
            accel_bias_m_s2: s.accel_bias_m_s2,
        });
        self.batch.push(NavSample {
            t_s,
            nav,
            sigmas: *sigmas,
            flags,
        });
        if self.batch.len() == BATCH_ROWS {
            self.send()?;
        }
        Ok(())
    }

    /// Hands the current batch to the writer thread and takes an empty one back.
    fn send(&mut self) -> anyhow::Result<()> {
        let next = self.pool.try_take().unwrap_or_default();
        let full = std::mem::replace(&mut self.batch, next);
        let sent = self
            .to_writer
            .as_ref()
            .is_some_and(|tx| tx.send(full).is_ok());
        if !sent {
            return Err(self.stopped());
        }
        if self.batch.capacity() == 0 {
            // Every batch is out: wait for the writer to give one back (none: it stopped).
            match self.pool.take() {
                Some(b) => self.batch = b,
                None => return Err(self.stopped()),
            }
        }
        Ok(())
    }

    /// The error of a writer thread that stopped early (its own error says why).
    fn stopped(&mut self) -> anyhow::Error {
        self.join()
            .err()
            .unwrap_or_else(|| anyhow::anyhow!("the CSV writer thread stopped"))
    }

    fn join(&mut self) -> anyhow::Result<()> {
        self.to_writer = None;
        match self.thread.take() {
            Some(t) => t
                .join()
                .map_err(|_| anyhow::anyhow!("the CSV writer thread panicked"))?,
            None => Ok(()),
        }
    }

    /// Writes what is left and closes the file; the complete output, still to be committed.
    pub fn finish(mut self) -> anyhow::Result<OutputFile> {
        if !self.batch.is_empty() {
            self.send()?;
        }
        self.join()?;
        self.out
            .take()
            .ok_or_else(|| anyhow::anyhow!("the navigation output was already finished"))
    }
}

impl Drop for NavWriter {
    /// An unfinished writer (a failed run) lets its thread write what it has before the
    /// output is discarded or kept as a partial file.
    fn drop(&mut self) {
        // The run's own error is the one to report.
        let _ = self.join();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flag_bits_follow_the_column_order() {
        let bit_of = |name: &str| {
            let i = COLUMNS.iter().position(|c| *c == name).unwrap();
            1u32 << (i - VALUE_COLUMNS)
        };
        let on = PartFlags {
            used: true,
            down_weighted: true,
            rejected: true,
        };
        let all = RowFlags {
            aligned: true,
            gnss_used: true,
            gnss_rejected: true,
            gnss_outage: true,
            zupt: true,
            is_static: true,
            heading_observable: true,
            gnss_pos: on,
            gnss_vel: on,
            aiding: AidingFlags {
                odometer: on,
                airspeed: on,
                dvl: on,
                baro: on,
            },
            gnss_spoofing_suspected: true,
            gnss_jamming: true,
        };
        assert_eq!(all.bits(), (1 << 27) - 1);
        assert_eq!(RowFlags::default().bits(), 0);
        let one = |f: RowFlags| f.bits();
        let d = RowFlags::default();
        let down = PartFlags {
            down_weighted: true,
            ..PartFlags::default()
        };
        let cases = [
            (one(RowFlags { aligned: true, ..d }), "aligned"),
            (
                one(RowFlags {
                    is_static: true,
                    ..d
                }),
                "static",
            ),
            (
                one(RowFlags {
                    heading_observable: true,
                    ..d
                }),
                "heading_observable",
            ),
            (
                one(RowFlags {
                    gnss_pos: down,
                    ..d
                }),
                "gnss_pos_downweighted",
            ),
            (
                one(RowFlags {
                    gnss_vel: down,
                    ..d
                }),
                "gnss_vel_downweighted",
            ),
            (
                one(RowFlags {
                    aiding: AidingFlags {
                        dvl: down,
                        ..AidingFlags::default()
                    },
                    ..d
                }),
                "dvl_downweighted",
            ),
            (
                one(RowFlags {
                    aiding: AidingFlags {
                        baro: PartFlags {
                            rejected: true,
                            ..PartFlags::default()
                        },
                        ..AidingFlags::default()
                    },
                    ..d
                }),
                "baro_rejected",
            ),
            (
                one(RowFlags {
                    gnss_spoofing_suspected: true,
                    ..d
                }),
                "gnss_spoofing_suspected",
            ),
            (
                one(RowFlags {
                    gnss_jamming: true,
                    ..d
                }),
                "gnss_jamming",
            ),
        ];
        for (bits, name) in cases {
            assert_eq!(bits, bit_of(name), "{name}");
        }
    }

    #[test]
    fn decimation_keeps_the_rate_through_jitter_and_gaps() {
        let mut every = Decimator::new(None);
        assert!((0..5).all(|k| every.due(k as f64 * 0.01)));
        // 10 Hz from 100 Hz samples with a little jitter, then a 1 s gap.
        let mut d = Decimator::new(Some(10.0));
        let times: Vec<f64> = (0..40)
            .map(|k| k as f64 * 0.01 + if k % 2 == 0 { 1e-4 } else { -1e-4 })
            .chain([1.5, 1.51, 1.6])
            .collect();
        let due: Vec<f64> = times.iter().copied().filter(|&t| d.due(t)).collect();
        assert_eq!(due.len(), 4 + 2, "{due:?}");
        assert_eq!(due[4], 1.5);
        assert_eq!(due[5], 1.6);
    }
}
