//! `sextant live --ins`: the GNSS/INS filter ([`GnssIns`], the filter of `sextant ins`) in
//! real time.
//!
//! **Feeding.** IMU samples (gyroscope and accelerometer; magnetometer when present and the
//! configuration uses it) of one input propagate the filter, Δt from consecutive sensor times
//! exactly as `sextant ins` computes it from a sensor CSV. GNSS fixes of any input are queued in
//! the IMU's time base and handed to the filter once the IMU time has passed their arrival time
//! (time of validity + `gnss_latency_s`), in time order, as `sextant ins` does — so the same
//! samples and fixes at the same times give the same solution. A fix that arrives later than
//! that (a slow GNSS stream) is applied at once; the filter applies it at its time of validity
//! from its state history, or rejects it when it is older than that history.
//!
//! **Time bases** (primer 2.10.2). IMU samples carry their sensor clock (VectorNav
//! `TimeStartup`, UBX ESF-MEAS time tag, `--rate-hz` counts for untimed ASCII), fixes the GNSS
//! clock (NMEA UTC, UBX/VectorNav GPS time). Both are mapped to host time by [`TimeMapper`]s
//! (drift + lower-envelope offset; one per input for the fixes, with the configured receiver
//! latency `gnss_latency_s` subtracted, so it maps to the time of validity), and the fix's time
//! of validity is carried into the IMU clock through host time:
//! `t_imu = t_last + (host(t_fix) − host_imu(t_last)) / (1 + drift_imu)`. Output times
//! are GPS time (IMU time + the GPS − IMU offset measured at the last absolute fix) once a fix
//! with absolute time was seen, else IMU sensor time.
//!
//! **IMU clock restarts** (a backward step > 1 s: sensor reset) are bridged: the time continues
//! from the last sample with the last step, so the filter and the time mapping carry on.
//!
//! **Bad input** is counted and shown in the state line, never fatal: samples without gyro or
//! accelerometer, non-finite values or times, non-increasing times, fixes without a finite time
//! or before any IMU sample (no time base yet), invalid fixes (rejected by the filter).

use std::collections::VecDeque;

use nalgebra::Vector3;
use sextant::fusion::ins::{GnssIns, MagnetometerUse, StateLayout};
use sextant::ins::ImuIncrement;
use sextant_io::nav_input::{GnssQuality, GnssRecord};
use sextant_io::sensor_csv::SensorSample;
use sextant_io::timing::TimeMapper;

use super::filter::{Filter, Solution};
use super::fix::Fix;
use super::view::Sigma;
use crate::convert::{NavPoint, ABSOLUTE_T_S};
use crate::ins::config::{Config, Settings};
use crate::ins::output::output_position;
use crate::ins::sources::GENERIC_SIGMAS;
use crate::ins::{gnss_measurement, initial_state};

/// σ of the down velocity of an NMEA RMC fix (RMC has none: effectively unobserved), m/s.
const RMC_SIGMA_VD_M_S: f64 = 100.0;
/// A backward step of the IMU clock larger than this is a sensor clock restart (the time
/// continues from the last sample with the last step), s.
const IMU_RESTART_S: f64 = 1.0;

/// Queued fixes beyond this many (no IMU progress) drop the oldest.
const MAX_PENDING: usize = 10_000;

/// The GNSS/INS filter for `cfg` (`sextant ins --config` keys), dispatched on the state
/// dimension of its parameters (15/18/21/24/27, [`StateLayout::from_params`]).
pub fn make_ins(cfg: &Config) -> anyhow::Result<Box<dyn Filter>> {
    let mut params = cfg.params;
    params.smoothing = false;
    if let Some(init) = &cfg.initial_state {
        params.initial_state = Some(initial_state(init, &params)?);
    }
    Ok(
        crate::with_state_dimension!(StateLayout::from_params(&params).n, N => {
            Box::new(InsFilter::<N>::new(cfg, params)?)
        }),
    )
}

/// A fix waiting for the IMU time to reach its arrival.
#[derive(Debug, Clone, Copy)]
struct Pending {
    /// Time of validity in the IMU clock, s.
    t_valid_s: f64,
    rec: GnssRecord,
}

/// What happened to the input, for the state line.
#[derive(Debug, Default, Clone, Copy)]
struct Counts {
    samples: u64,
    incomplete: u64,
    bad: u64,
    other_source: u64,
    filter_errors: u64,
    fixes: u64,
    used: u64,
    rejected: u64,
    before_alignment: u64,
    untimed: u64,
    no_altitude: u64,
    restarts: u64,
    dropped: u64,
}

/// The real-time GNSS/INS; see the module documentation.
pub struct InsFilter<const N: usize> {
    ekf: GnssIns<N>,
    settings: Settings,
    latency_s: f64,
    mag_on: bool,
    imu_source: Option<usize>,
    prev_t: Option<f64>,
    /// Added to IMU sensor times (after clock restarts), s.
    imu_offset_s: f64,
    last_dt_s: f64,
    imu_clock: TimeMapper,
    fix_clocks: Vec<Option<TimeMapper>>,
    gpst_minus_imu_s: Option<f64>,
    pending: VecDeque<Pending>,
    aligned_at: Option<f64>,
    n: Counts,
    last_error: Option<String>,
}

impl<const N: usize> InsFilter<N> {
    fn new(cfg: &Config, params: sextant::fusion::ins::InsParams) -> anyhow::Result<Self> {
        let ekf = GnssIns::<N>::new(params).map_err(|e| anyhow::anyhow!("INS parameters: {e}"))?;
        Ok(Self {
            ekf,
            settings: cfg.settings.clone(),
            latency_s: params.gnss_latency_s,
            mag_on: params.magnetometer != MagnetometerUse::Off,
            imu_source: None,
            prev_t: None,
            imu_offset_s: 0.0,
            last_dt_s: 0.0,
            imu_clock: TimeMapper::new(400),
            fix_clocks: vec![],
            gpst_minus_imu_s: None,
            pending: VecDeque::new(),
            aligned_at: None,
            n: Counts::default(),
            last_error: None,
        })
    }

    /// The time of validity of fix time `t_fix_s` (from `source`, arrived at `host_s`) in the
    /// IMU clock, or `None` without an IMU time base yet.
    fn fix_time_in_imu_clock(&mut self, t_fix_s: f64, source: usize, host_s: f64) -> Option<f64> {
        if self.fix_clocks.len() <= source {
            self.fix_clocks.resize(source + 1, None);
        }
        let latency = self.latency_s;
        let clock = self.fix_clocks[source].get_or_insert_with(|| {
            let mut c = TimeMapper::new(200);
            c.set_fixed_latency_s(latency);
            c
        });
        clock.observe(t_fix_s, host_s);
        let valid_host = clock.to_host(t_fix_s)?;
        let t_ref = self.prev_t?;
        let h_ref = self.imu_clock.to_host(t_ref)?;
        Some(t_ref + (valid_host - h_ref) / (1.0 + self.imu_clock.drift()))
    }

    fn apply(&mut self, p: &Pending) {
        let o = self.ekf.gnss(&gnss_measurement(
            &p.rec,
            p.t_valid_s + self.latency_s,
            &GENERIC_SIGMAS,
            &self.settings,
        ));
        if o.used() {
            self.n.used += 1;
        } else if o.rejected() {
            self.n.rejected += 1;
        } else {
            self.n.before_alignment += 1;
        }
    }

    /// Applies the queued fixes whose arrival (validity + latency) is at or before `t_s`.
    fn apply_due(&mut self, t_s: f64) {
        while let Some(p) = self.pending.front().copied() {
            if p.t_valid_s + self.latency_s > t_s {
                break;
            }
            self.pending.pop_front();
            self.apply(&p);
        }
    }

    fn solution(&self, t_imu_s: f64) -> NavPoint {
        let sol = self.ekf.solution();
        let (lat, lon, alt) = output_position(&sol.state, self.settings.output_point);
        let e = sol.euler();
        let v = sol.state.v_ned_m_s;
        NavPoint {
            t_s: t_imu_s + self.gpst_minus_imu_s.unwrap_or(0.0),
            lat_deg: lat.to_degrees(),
            lon_deg: lon.to_degrees(),
            alt_m: alt,
            vel_ned_m_s: Some([v.x, v.y, v.z]),
            ypr_deg: Some([e.yaw_rad(), e.pitch_rad(), e.roll_rad()].map(f64::to_degrees)),
            ..Default::default()
        }
    }
}

/// The solution class of a GGA quality code (NMEA 0183: 1 GNSS, 2 differential, 4 RTK fixed,
/// 5 RTK float).
fn gga_quality(q: u8) -> GnssQuality {
    match q {
        1 => GnssQuality::Single,
        2 => GnssQuality::Dgps,
        4 => GnssQuality::Fixed,
        5 => GnssQuality::Float,
        _ => GnssQuality::Unknown,
    }
}

fn finite3(v: &Option<Vector3<f64>>) -> bool {
    v.is_none_or(|v| v.iter().all(|x| x.is_finite()))
}

impl<const N: usize> Filter for InsFilter<N> {
    fn on_sample(&mut self, s: &SensorSample, source: usize, host_s: f64) -> Option<Solution> {
        let (Some(gyr), Some(acc)) = (s.gyr_rad_s, s.acc_m_s2) else {
            self.n.incomplete += 1;
            return None;
        };
        if *self.imu_source.get_or_insert(source) != source {
            self.n.other_source += 1;
            return None;
        }
        let mut t = s.t_s + self.imu_offset_s;
        if let Some(t0) = self.prev_t.filter(|t0| t0 - t > IMU_RESTART_S) {
            self.imu_offset_s += t0 - t + self.last_dt_s;
            t = s.t_s + self.imu_offset_s;
            self.n.restarts += 1;
        }
        let increasing = self.prev_t.is_none_or(|t0| t > t0);
        if !(t.is_finite()
            && increasing
            && finite3(&s.gyr_rad_s)
            && finite3(&s.acc_m_s2)
            && finite3(&s.mag_ut))
        {
            self.n.bad += 1;
            return None;
        }
        self.n.samples += 1;
        self.imu_clock.observe(t, host_s);
        // The first sample only starts the clock (as in `sextant ins`).
        let t0 = self.prev_t.replace(t)?;
        self.last_dt_s = t - t0;
        let inc = ImuIncrement::from_rates(&gyr, &acc, t - t0);
        let status = match self.ekf.imu(t, &inc) {
            Ok(st) => st,
            Err(e) => {
                self.n.filter_errors += 1;
                self.last_error = Some(format!("IMU sample t = {} s: {e}", t));
                return None;
            }
        };
        if status.just_aligned {
            self.aligned_at = Some(t);
        }
        if self.mag_on {
            if let Some(m) = s.mag_ut {
                self.ekf.magnetometer(t, &m);
            }
        }
        self.apply_due(t);
        self.ekf
            .is_aligned()
            .then(|| Solution::Nav(Fix::computed(self.solution(t))))
    }

    fn on_fix(&mut self, f: &Fix, source: usize, host_s: f64) -> Option<Solution> {
        self.n.fixes += 1;
        let p = &f.point;
        if !p.t_s.is_finite() {
            self.n.untimed += 1;
            return None;
        }
        // An RMC-only epoch has no height: it would pull the height anywhere, so not used.
        if !p.alt_m.is_finite() {
            self.n.no_altitude += 1;
            return None;
        }
        let Some(t_valid_s) = self.fix_time_in_imu_clock(p.t_s, source, host_s) else {
            self.n.untimed += 1;
            return None;
        };
        if p.t_s >= ABSOLUTE_T_S {
            self.gpst_minus_imu_s = Some(p.t_s - t_valid_s);
        }
        let r = f.receiver.as_deref();
        let mut v_ned_m_s = p.vel_ned_m_s.map(|v| Vector3::new(v[0], v[1], v[2]));
        let mut sigma_ned_m = None;
        let mut sigma_v_ned_m_s = None;
        // The epoch's RMC (or VTG) speed and course: horizontal velocity, no down component.
        if let (None, Some(v), Some(c)) = (
            v_ned_m_s,
            r.and_then(|r| r.speed_m_s),
            r.and_then(|r| r.course_deg),
        ) {
            let (s, c) = c.to_radians().sin_cos();
            let sv = self
                .settings
                .gnss_sigma_v_m_s
                .unwrap_or(GENERIC_SIGMAS.v_m_s);
            v_ned_m_s = Some(Vector3::new(v * c, v * s, 0.0));
            sigma_v_ned_m_s = Some(Vector3::new(sv, sv, RMC_SIGMA_VD_M_S));
        }
        if let Some([h, v, s]) = r
            .and_then(|r| r.accuracy)
            .filter(|a| a.iter().all(|x| *x > 0.0))
        {
            // hAcc is a horizontal 1-σ radius: per axis h/√2.
            let ne = h / std::f64::consts::SQRT_2;
            sigma_ned_m = Some(Vector3::new(ne, ne, v));
            sigma_v_ned_m_s = Some(Vector3::repeat(s));
        }
        let rec = GnssRecord {
            t_s: t_valid_s,
            lat_deg: p.lat_deg,
            lon_deg: p.lon_deg,
            alt_m: p.alt_m,
            v_ned_m_s,
            sigma_ned_m,
            sigma_v_ned_m_s,
            quality: r
                .and_then(|r| r.quality)
                .map_or(GnssQuality::Unknown, gga_quality),
            n_sat: r.and_then(|r| r.num_sats).map(u32::from),
            line: self.n.fixes,
        };
        let pending = Pending { t_valid_s, rec };
        if self.prev_t.is_some_and(|t| t_valid_s + self.latency_s <= t) {
            // Late: the IMU is already past its arrival time.
            self.apply(&pending);
            return None;
        }
        let at = self.pending.partition_point(|q| q.t_valid_s <= t_valid_s);
        self.pending.insert(at, pending);
        if self.pending.len() > MAX_PENDING {
            self.pending.pop_front();
            self.n.dropped += 1;
        }
        None
    }

    fn final_warning(&self) -> Option<String> {
        (!self.ekf.is_aligned()).then(|| {
            format!(
                "the INS never aligned ({} IMU samples, {} GNSS fixes{}): {}",
                self.n.samples,
                self.n.fixes,
                if self.n.fixes > 0 && self.n.fixes == self.n.untimed { ", none with a time base" } else { "" },
                "it needs GNSS fixes with velocity (RMC speed/course, NAV-PVT) while moving, or a magnetometer, or [initial_state]"
            )
        })
    }

    fn sigma(&self) -> Option<Sigma> {
        self.ekf.is_aligned().then(|| {
            let sol = self.ekf.solution();
            let p = sol.sigma_pos_ned_m;
            let a = sol.sigma_att_ned_rad;
            Sigma {
                horizontal_m: Some(p.x.hypot(p.y)),
                vertical_m: Some(p.z),
                tilt_deg: Some(a.x.hypot(a.y).to_degrees()),
                heading_deg: Some(a.z.to_degrees()),
            }
        })
    }

    fn state(&self) -> String {
        let n = &self.n;
        let head = if self.ekf.is_aligned() {
            let sol = self.ekf.solution();
            let s = sol.sigma_pos_ned_m;
            format!(
                "INS aligned{} σ_h {:.2} m σ_v {:.2} m σ_yaw {:.2} deg{}",
                self.aligned_at
                    .map_or(String::new(), |t| format!(" at t = {t:.2} s")),
                s.x.hypot(s.y),
                s.z,
                sol.sigma_att_ned_rad.z.to_degrees(),
                if sol.flags.gnss_outage {
                    " (GNSS outage)"
                } else {
                    ""
                },
            )
        } else {
            "INS aligning".to_string()
        };
        let mut extra = String::new();
        for (k, label) in [
            (n.incomplete, "samples without gyro+accel"),
            (n.bad, "bad samples (non-finite or non-increasing)"),
            (n.other_source, "samples of other inputs"),
            (n.filter_errors, "samples refused by the filter"),
            (n.untimed, "fixes without time base"),
            (n.no_altitude, "fixes without height (RMC only)"),
            (n.dropped, "queued fixes dropped"),
        ] {
            if k > 0 {
                extra += &format!(", {k} {label} ignored");
            }
        }
        if n.restarts > 0 {
            extra += &format!(", {} IMU clock restarts bridged", n.restarts);
        }
        if let Some(e) = &self.last_error {
            extra += &format!(" (last: {e})");
        }
        format!(
            "{head} | GNSS {} fixes: {} used, {} rejected, {} before alignment, {} queued | {} IMU samples{extra}",
            n.fixes,
            n.used,
            n.rejected,
            n.before_alignment,
            self.pending.len(),
            n.samples,
        )
    }
}
