//! The forward pass of a GNSS/INS run.
//!
//! One filter step per IMU sample, in time order. After each step, every GNSS fix (and
//! dual-antenna heading) whose arrival time — time of validity plus the configured receiver
//! latency — has passed is handed to the filter, which applies it at its time of validity
//! (primer section 2.10.2), and so is every aiding record (odometer, airspeed, DVL,
//! barometer) valid by then. Magnetometer samples ride with the IMU samples. One output row per
//! IMU sample (or at the job's output rate).
//!
//! Every fix also goes to the spoofing detector (the CUSUM of its innovations against the INS
//! prediction, and position jumps); with [`IntegrityPolicy::Exclude`] a fix that arrives while
//! spoofing is suspected is tested on a copy of the filter and not applied.
//!
//! When smoothing, the pass also records every sample's nominal state and the filter's smoother
//! nodes for the `smoother` module's passes.

use anyhow::{bail, Context};
use nalgebra::Vector3;
use sextant::earth::{Lla, Radii};
use sextant::fusion::ins::{
    ConsistencyParams, ConstellationMonitor, GnssIns, GnssMeasurement, HeadingMeasurement,
    InsParams, IntegrityEvent, JammingMonitor, JammingParams, MagnetometerUse, MeasurementOutcome,
    Solution, SpoofingMonitor, SpoofingParams,
};
use sextant::ins::ImuIncrement;
use sextant_io::nav_input::{GnssQuality, GnssRecord, HeadingRecord, ImuData, ImuRecord};

use super::aiding::AidingFeed;
use super::config::{IntegrityPolicy, Settings};
use super::errors::TrajectoryErrors;
use super::estimates::CalibrationStates;
use super::output::{output_position, Decimator, NavWriter, RowFlags, RowSigmas};
use super::run::{gnss_measurement, ChiSquareGates, Event, EventKind, GnssUpdate, Job, Report};
use super::smoother::Recorder;
use super::sources::{self, ImpliedSigmas, Inputs, Stream};
use super::track::TrackCollector;
use super::truth::{pose_from, TruthCursor};
use crate::atomic::Outputs;

mod clock_time;
mod constellations;
mod jamming;
mod raw_delivery;

/// The next record of an optional input (`None` without one or at its end).
fn next_of<T>(stream: &mut Option<Stream<T>>) -> anyhow::Result<Option<T>> {
    Ok(match stream.as_mut() {
        Some(s) => s.next_record()?,
        None => None,
    })
}

/// The 1-σ of a filter solution as the output row carries them.
fn sigmas_of(sol: &Solution) -> RowSigmas {
    RowSigmas {
        pos_ned_m: sol.sigma_pos_ned_m,
        vel_ned_m_s: sol.sigma_v_ned_m_s,
        att_rpy_rad: sol.sigma_att_heading_rad,
        gyro_bias_rad_s: sol.sigma_gyro_bias_rad_s,
        accel_bias_m_s2: sol.sigma_accel_bias_m_s2,
    }
}

/// The state of the forward pass between two IMU samples.
struct Forward<'a, const N: usize> {
    job: &'a Job,
    settings: &'a Settings,
    ekf: GnssIns<N>,
    gnss: Option<Stream<GnssRecord>>,
    heading: Option<Stream<HeadingRecord>>,
    aiding: Option<AidingFeed>,
    implied_sigmas: ImpliedSigmas,
    gnss_name: String,
    report: Report,
    nav: Option<NavWriter>,
    truth: Option<TruthCursor>,
    errors: TrajectoryErrors,
    track: Option<TrackCollector>,
    decimate: Decimator,
    recorder: Option<Recorder<N>>,
    latency_s: f64,
    gates: ChiSquareGates,
    mag_on: bool,
    next_gnss: Option<GnssRecord>,
    next_heading: Option<HeadingRecord>,
    prev_t: Option<f64>,
    /// Flags raised since the last output row.
    pending: RowFlags,
    /// GNSS positions rejected in a row.
    pos_rejections: u32,
    /// The filter's `max_consecutive_rejections`.
    max_consecutive_rejections: u32,
    /// When the last GNSS position was used, s.
    last_pos_used_s: f64,
    /// Added to every GNSS time tag (the IMU–GNSS time offset), s.
    time_offset_s: f64,
    /// Raw GNSS observations and the next epoch.
    raw: Option<raw_delivery::RawFeed>,
    /// The spoofing detector.
    spoofing: SpoofingMonitor,
    /// The jamming detector (raw GNSS with C/N0 only).
    jamming: JammingMonitor,
    /// The constellation-consistency detector (tightly coupled epochs).
    constellations: ConstellationMonitor,
}

/// A GNSS correction this many σ (of the position before it) or more is an event.
const CORRECTION_EVENT_SIGMAS: f64 = 3.0;

/// The forward pass and, when smoothing, the smoother's passes, for `N` error states: the
/// report and the complete outputs, not yet committed.
pub(super) fn run<const N: usize>(
    job: &Job,
    settings: &Settings,
    params: InsParams,
    inputs: Inputs,
    time_offset_s: f64,
    raw: Option<super::raw::RawGnss>,
) -> anyhow::Result<(Report, Outputs)> {
    let Inputs {
        mut imu,
        gnss,
        heading,
        aiding,
        implied_sigmas,
        name,
        gnss_name,
        kf_gins: _,
    } = inputs;
    let report = Report {
        name,
        align_min_speed_m_s: params.align_min_speed_m_s,
        ..Report::default()
    };
    let point = settings.output_point;
    let ekf = GnssIns::<N>::new(params).context("filter parameters")?;
    let forward_path = if job.smooth {
        job.filter_output.as_deref()
    } else {
        Some(job.output.as_path())
    };
    let nav = forward_path
        .map(|p| NavWriter::create(p, point))
        .transpose()?;
    let truth = sources::open_truth(job.truth.as_ref())?.map(TruthCursor::new);
    let track = job.kml.as_ref().map(|_| TrackCollector::default());
    let recorder = if job.smooth {
        Some(Recorder::new(settings.smoother_store)?)
    } else {
        None
    };
    let mut pass = Forward {
        job,
        settings,
        ekf,
        gnss,
        heading,
        aiding: aiding
            .map(|s| AidingFeed::new(s, &params.aiding))
            .transpose()?,
        implied_sigmas,
        gnss_name,
        report,
        nav,
        truth,
        errors: TrajectoryErrors::new(),
        track,
        decimate: Decimator::new(job.rate_hz),
        recorder,
        latency_s: params.gnss_latency_s,
        gates: ChiSquareGates::new(params.gate_probability),
        mag_on: params.magnetometer != MagnetometerUse::Off,
        next_gnss: None,
        next_heading: None,
        prev_t: None,
        pending: RowFlags::default(),
        pos_rejections: 0,
        max_consecutive_rejections: params.max_consecutive_rejections,
        last_pos_used_s: f64::NAN,
        time_offset_s,
        raw: raw.map(raw_delivery::RawFeed::new),
        spoofing: SpoofingMonitor::new(SpoofingParams::default()),
        jamming: JammingMonitor::new(JammingParams::default()),
        constellations: ConstellationMonitor::new(ConsistencyParams::default()),
    };
    while let Some(rec) = imu.next_record()? {
        pass.report.imu_samples += 1;
        match pass.prev_t {
            Some(t0) => pass.step(&rec, t0)?,
            None => pass.first(&rec)?,
        }
    }
    pass.report.imu_skipped_rows = sources::skipped_rows(imu.as_ref(), &pass.report.name);
    pass.finish()
}

impl<const N: usize> Forward<'_, N> {
    /// The next GNSS record, checked against the physical ranges (`crate::validate`).
    fn next_gnss_record(&mut self) -> anyhow::Result<Option<GnssRecord>> {
        let g = next_of(&mut self.gnss)?;
        if let Some(g) = &g {
            crate::validate::gnss_record(g, &self.gnss_name)?;
        }
        Ok(g)
    }

    /// The first sample only starts the clock (and the measurement streams): its row is
    /// unaligned.
    fn first(&mut self, rec: &ImuRecord) -> anyhow::Result<()> {
        self.prev_t = Some(rec.t_s);
        self.next_gnss = self.next_gnss_record()?;
        if let Some(first) = &self.next_gnss {
            check_same_epoch(first, rec, &self.gnss_name, &self.report.name)?;
        }
        self.next_heading = next_of(&mut self.heading)?;
        if let Some(r) = self.recorder.as_mut() {
            r.push_sample(rec.t_s, *self.ekf.state(), RowFlags::default())?;
        }
        if self.decimate.due(rec.t_s) {
            if let Some(w) = self.nav.as_mut() {
                w.write(rec.t_s, None, &RowSigmas::unknown(), RowFlags::default())?;
            }
        }
        Ok(())
    }

    /// One filter step to `rec` (the previous sample at `t0`), the measurements that have
    /// arrived by then, and the sample's output.
    fn step(&mut self, rec: &ImuRecord, t0: f64) -> anyhow::Result<()> {
        let dt = rec.t_s - t0;
        self.prev_t = Some(rec.t_s);
        let inc = match rec.data {
            ImuData::Rates {
                gyr_rad_s,
                acc_m_s2,
            } => ImuIncrement::from_rates(&gyr_rad_s, &acc_m_s2, dt),
            ImuData::Increments { dtheta_rad, dv_m_s } => ImuIncrement {
                dt_s: dt,
                delta_theta_b_rad: dtheta_rad,
                delta_v_b_m_s: dv_m_s,
            },
        };
        let status = self.ekf.imu(rec.t_s, &inc).with_context(|| {
            format!(
                "{}: IMU sample at line {} (t = {} s)",
                self.report.name, rec.line, rec.t_s
            )
        })?;
        if status.zupt.is_some_and(|z| z.used()) {
            self.pending.zupt = true;
        }
        if self.mag_on {
            if let Some(m) = rec.mag_ut {
                self.ekf.magnetometer(rec.t_s, &m);
            }
        }
        self.deliver_gnss(rec.t_s)?;
        self.deliver_raw(rec.t_s)?;
        self.deliver_headings(rec.t_s)?;
        if let Some(a) = self.aiding.as_mut() {
            a.deliver(
                &mut self.ekf,
                rec.t_s,
                &mut self.report.aiding,
                &mut self.pending.aiding,
            )?;
        }
        self.output(rec.t_s)
    }

    /// Hands the filter every GNSS fix that has arrived by `t_s`.
    fn deliver_gnss(&mut self, t_s: f64) -> anyhow::Result<()> {
        let latency = self.latency_s;
        while let Some(mut g) = self.next_gnss {
            if g.t_s + self.time_offset_s + latency > t_s {
                break;
            }
            let dropped = self.job.drop_gnss.iter().any(|w| w.contains(g.t_s));
            g.t_s += self.time_offset_s;
            if let Some(v) = g.v_ned_m_s {
                let speed = v.x.hypot(v.y);
                let max = self.report.gnss_max_speed_m_s.get_or_insert(speed);
                *max = max.max(speed);
            }
            self.report.gnss.read += 1;
            let counts = &mut self.report.gnss;
            if dropped {
                counts.dropped += 1;
            } else if !self.settings.use_float_fixes
                && !matches!(g.quality, GnssQuality::Fixed | GnssQuality::Unknown)
            {
                counts.skipped += 1;
            } else {
                self.apply_fix(t_s, &g, latency);
            }
            self.next_gnss = self.next_gnss_record()?;
        }
        Ok(())
    }

    /// Applies the fix `g` at `t_s` (arrived `latency` s after its time of validity) through
    /// the spoofing detector and counts its outcome.
    fn apply_fix(&mut self, t_s: f64, g: &GnssRecord, latency: f64) {
        let m = gnss_measurement(g, g.t_s + latency, &self.implied_sigmas, self.settings);
        let Some((before, o)) = self.integrity_checked(t_s, &m) else {
            return;
        };
        self.report
            .gnss_position
            .count(o.main.verdict, &mut self.pending.gnss_pos);
        if let Some(v) = o.second {
            self.report
                .gnss_velocity
                .count(v.verdict, &mut self.pending.gnss_vel);
        }
        self.gnss_events(t_s, &before, &o);
        self.report
            .gnss_updates
            .push(GnssUpdate::new(&o, &self.gates));
        let states = CalibrationStates::of(&self.ekf);
        self.report.calibration_states.extend(states);
        let counts = &mut self.report.gnss;
        if o.used() {
            counts.used += 1;
            self.pending.gnss_used = true;
            if o.main.r_scale > 1.0 {
                counts.down_weighted += 1;
            }
        } else if o.rejected() {
            counts.rejected += 1;
            self.pending.gnss_rejected = true;
        }
    }

    /// Fix `m`, delivered at `t_s`, through the spoofing detector: handed to the filter (the
    /// solution before it and the outcome), or, excluded while spoofing is suspected, tested
    /// on a copy of the filter only (`None`).
    fn integrity_checked(
        &mut self,
        t_s: f64,
        m: &GnssMeasurement,
    ) -> Option<(Solution, MeasurementOutcome)> {
        let jump = Lla::new(m.lat_rad, m.lon_rad, m.alt_m)
            .ok()
            .and_then(|lla| {
                let sigma_h_m = m.sigma_ned_m.x.max(m.sigma_ned_m.y);
                self.spoofing.position(m.t_s, &lla, m.v_ned_m_s, sigma_h_m)
            });
        self.integrity_event(t_s, jump);
        let exclude =
            self.settings.spoofing_policy == IntegrityPolicy::Exclude && self.spoofing.suspected();
        let before = self.ekf.solution();
        let o = if exclude {
            self.ekf.clone().gnss(m)
        } else {
            self.ekf.gnss(m)
        };
        let change = self.spoofing.innovation(&o);
        self.report.spoofing_armed_fixes += u64::from(self.spoofing.armed());
        self.integrity_event(t_s, change);
        if exclude {
            self.report.spoofing_excluded += 1;
            return None;
        }
        Some((before, o))
    }

    /// Records an integrity event at `t_s`.
    fn integrity_event(&mut self, t_s: f64, e: Option<IntegrityEvent>) {
        let (kind, value) = match e {
            None => return,
            Some(IntegrityEvent::SpoofingSuspected { statistic }) => {
                (EventKind::SpoofingSuspected, statistic)
            }
            Some(IntegrityEvent::SpoofingCleared) => (EventKind::SpoofingCleared, f64::NAN),
            Some(IntegrityEvent::PositionJump { jump_m }) => (EventKind::GnssPositionJump, jump_m),
        };
        self.report.events.push(Event::at(t_s, kind, value));
    }

    /// The events of one GNSS fix applied at `t_s` (`before`: the solution before it): a
    /// position forced in after rejections, the end of an outage, a correction beyond 3 σ.
    fn gnss_events(&mut self, t_s: f64, before: &Solution, o: &MeasurementOutcome) {
        let events = &mut self.report.events;
        let mut push = |kind, value, sigmas| {
            events.push(Event {
                t_s,
                kind,
                value,
                sigmas,
            })
        };
        if o.main.verdict.rejected() {
            self.pos_rejections += 1;
            return;
        }
        if !(o.main.verdict.used() && before.flags.aligned) {
            return;
        }
        if self.pos_rejections >= self.max_consecutive_rejections {
            push(
                EventKind::ForcedUpdate,
                self.pos_rejections as f64,
                f64::NAN,
            );
        }
        self.pos_rejections = 0;
        // (The first fixes after alignment end no outage: none was used before them.)
        if before.flags.gnss_outage && self.last_pos_used_s.is_finite() {
            push(EventKind::OutageEnd, t_s - self.last_pos_used_s, f64::NAN);
        }
        self.last_pos_used_s = t_s;
        let after = self.ekf.solution();
        let (a, b) = (&before.state.lla, &after.state.lla);
        let r = Radii::at(a);
        let d_ned_m = Vector3::new(
            (b.lat_rad() - a.lat_rad()) * (r.meridian_m + a.alt_m()),
            (b.lon_rad() - a.lon_rad()) * (r.transverse_m + a.alt_m()) * a.lat_rad().cos(),
            a.alt_m() - b.alt_m(),
        );
        let sigmas = d_ned_m.abs().component_div(&before.sigma_pos_ned_m).max();
        if sigmas > CORRECTION_EVENT_SIGMAS {
            push(EventKind::Correction, d_ned_m.norm(), sigmas);
        }
    }

    /// Hands the filter every dual-antenna heading valid by `t_s`.
    fn deliver_headings(&mut self, t_s: f64) -> anyhow::Result<()> {
        while let Some(h) = self.next_heading {
            if h.t_s > t_s {
                break;
            }
            self.report.heading.read += 1;
            let o = self.ekf.heading(&HeadingMeasurement {
                t_s: h.t_s,
                heading_rad: h.heading_rad,
                sigma_heading_rad: h.sigma_heading_rad,
                pitch_rad: h.pitch_rad,
                sigma_pitch_rad: h.sigma_pitch_rad,
                baseline_b_m: self.settings.heading_baseline_b_m,
            });
            let update = super::innovations::heading_update(&o, &self.gates);
            self.report.heading_updates.extend(update);
            if o.used() {
                self.report.heading.used += 1;
            } else if o.rejected() {
                self.report.heading.rejected += 1;
            }
            self.next_heading = next_of(&mut self.heading)?;
        }
        Ok(())
    }

    /// The solution at `t_s`: recorded for the smoother, compared with the reference, added
    /// to the track, and written as a row when one is due.
    fn output(&mut self, t_s: f64) -> anyhow::Result<()> {
        let point = self.settings.output_point;
        let sol = self.ekf.solution();
        if sol.flags.aligned && self.report.aligned.is_none() {
            self.report
                .events
                .push(Event::at(t_s, EventKind::Aligned, f64::NAN));
            let how = sol
                .heading_source
                .map_or("unknown".to_string(), |h| format!("{h:?}"));
            self.report.aligned = Some((t_s, how));
        }
        let mut flags = self.pending;
        flags.aligned = sol.flags.aligned;
        flags.gnss_outage = sol.flags.gnss_outage;
        flags.is_static = sol.flags.static_detected;
        flags.heading_observable = sol.flags.heading_observable;
        flags.gnss_spoofing_suspected =
            self.spoofing.suspected() || self.constellations.suspected().is_some();
        flags.gnss_jamming = self.jamming.suspected();
        if let Some(r) = self.recorder.as_mut() {
            r.take_nodes(&mut self.ekf)?;
            r.push_sample(t_s, sol.state, flags)?;
        }
        if sol.flags.aligned {
            if let Some(tc) = self.truth.as_mut() {
                if let Some(r) = tc.at(t_s)? {
                    self.errors.push(
                        &pose_from(&sol.state, &sol.euler(), point, t_s),
                        &r,
                        sol.flags.gnss_outage,
                    );
                }
            }
            if !self.job.smooth {
                if let Some(tr) = self.track.as_mut() {
                    let (la, lo, al) = output_position(&sol.state, point);
                    tr.push(t_s, la, lo, al, t_s > 1e8);
                }
            }
        }
        if self.decimate.due(t_s) {
            self.report.rows.written += 1;
            self.report.rows.with_solution += u64::from(sol.flags.aligned);
            if let Some(w) = self.nav.as_mut() {
                let state = sol.flags.aligned.then_some(&sol.state);
                let sig = if sol.flags.aligned {
                    sigmas_of(&sol)
                } else {
                    RowSigmas::unknown()
                };
                w.write(t_s, state, &sig, flags)?;
            }
            self.pending = RowFlags::default();
        }
        Ok(())
    }

    /// Closes the output, runs the smoother's passes and writes the track.
    fn finish(mut self) -> anyhow::Result<(Report, Outputs)> {
        let mut outs = Outputs::new();
        let mut report = self.report;
        if self.ekf.is_aligned() {
            report.mounting = Some(self.ekf.mounting());
        }
        report.aiding.estimates = self.ekf.aiding_estimates();
        if report.imu_samples == 0 {
            bail!("{}: no IMU samples", report.name);
        }
        if let Some(w) = self.nav {
            outs.push(w.finish()?);
        }
        if self.truth.is_some() {
            report.tables.push(("filter", self.errors.table()));
        }
        if let Some(r) = self.recorder {
            let table = r.smooth(
                &mut self.ekf,
                self.job,
                self.settings,
                self.track.as_mut(),
                &mut outs,
            )?;
            if let Some(t) = table {
                report.tables.push(("smoother", t));
            }
        }
        if let (Some(tr), Some(path)) = (&self.track, &self.job.kml) {
            tr.write(&mut outs, path, &report.name)?;
        }
        Ok((report, outs))
    }
}

/// Refuses a GNSS file whose first epoch is far from the IMU's first sample (another day, or
/// another time scale).
fn check_same_epoch(
    first_gnss: &GnssRecord,
    first_imu: &ImuRecord,
    gnss_name: &str,
    imu_name: &str,
) -> anyhow::Result<()> {
    let gap = first_gnss.t_s - first_imu.t_s;
    if !(-3600.0..=86_400.0).contains(&gap) {
        bail!(
            "{gnss_name}: GNSS line {}: t_s = {} is {:.0} s from the first IMU sample ({imu_name} line {}, t_s = {}): the files do not cover the same time (another day, or another time scale?)",
            first_gnss.line,
            first_gnss.t_s,
            gap,
            first_imu.line,
            first_imu.t_s
        );
    }
    Ok(())
}
