//! The passes of `sextant ins`.
//!
//! **Forward.** One filter step per IMU sample, in time order. After each step, every GNSS
//! fix (and dual-antenna heading) whose arrival time — time of validity plus the configured
//! receiver latency — has passed is handed to the filter, which applies it at its time of
//! validity (primer section 2.10.2). Magnetometer samples ride with the IMU samples. One output
//! row per IMU sample (or at `--rate-hz`).
//!
//! **Smoothing** (`--smooth`). The forward pass also stores every sample's nominal state
//! (about 300 bytes per sample: 108 MB per hour at 100 Hz) and the filter's smoother nodes (in
//! memory or a temporary file, see docs/smoother.md for their size). The backward RTS pass turns
//! the nodes into smoothed corrections; a last pass applies them to the stored samples —
//! between two nodes the correction is blended linearly in time — and writes the output.

use std::time::Instant;

use anyhow::{bail, Context};
use nalgebra::{SVector, Vector3};
use sextant::attitude::Euler321;
use sextant::earth::Lla;
use sextant::estimate::rts::{smooth, MemoryStore, RtsStore, TempFileStore};
use sextant::fusion::ins::{
    GnssIns, GnssMeasurement, HeadingMeasurement, InsParams, MagnetometerUse, NominalState,
    Solution, StateLayout, ATT, BA, BG, POS, VEL,
};
use sextant::ins::ImuIncrement;
use sextant_io::nav_input::{
    GnssQuality, GnssRecord, HeadingRecord, ImuData, ImuRecord, KfGinsConfig, TruthRecord,
};

use super::config::{Config, InitialState, Settings, SmootherStore};
use super::errors::{markdown, ErrorTable, Pose, TrajectoryErrors};
use super::output::{output_position, NavWriter, RowFlags, RowSigmas, TrackCollector};
use super::sources::{self, ImpliedSigmas, Stream};
use super::{Args, Window};

/// What became of one kind of measurement.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct Counts {
    /// Read from the input.
    pub read: u64,
    /// Used by the filter (including down-weighted ones).
    pub used: u64,
    /// Used with an inflated noise (robust down-weighting).
    pub down_weighted: u64,
    /// Rejected by the filter's gate or checks.
    pub rejected: u64,
    /// Dropped by a `--drop-gnss` window.
    pub dropped: u64,
    /// Skipped for their quality (`use_float_fixes = false`).
    pub skipped: u64,
}

/// What a run did.
#[derive(Debug, Default)]
pub struct Report {
    /// Data set name.
    pub name: String,
    /// IMU samples read.
    pub imu_samples: u64,
    /// What became of the GNSS fixes.
    pub gnss: Counts,
    /// What became of the dual-antenna headings (`dropped`, `skipped` unused).
    pub heading: Counts,
    /// Time alignment completed, s, and how heading was found.
    pub aligned: Option<(f64, String)>,
    /// Wall-clock time of the whole run, s.
    pub run_time_s: f64,
    /// Error tables (forward, smoothed) against `--truth`.
    pub tables: Vec<(&'static str, ErrorTable)>,
    /// The tables formatted.
    pub truth_table: Option<String>,
}

impl Report {
    /// A few lines for the terminal.
    pub fn summary(&self) -> String {
        let g = &self.gnss;
        let mut s = format!(
            "{}: {} IMU samples in {:.3} s ({:.2} M samples/s)\nGNSS: {} fixes, {} used ({} down-weighted), {} rejected, {} dropped (--drop-gnss), {} skipped (quality)\n",
            self.name,
            self.imu_samples,
            self.run_time_s,
            self.imu_samples as f64 / self.run_time_s.max(1e-9) / 1e6,
            g.read,
            g.used,
            g.down_weighted,
            g.rejected,
            g.dropped,
            g.skipped,
        );
        let h = &self.heading;
        if h.read > 0 {
            s += &format!(
                "heading: {} read, {} used, {} rejected\n",
                h.read, h.used, h.rejected
            );
        }
        match &self.aligned {
            Some((t, how)) => s += &format!("aligned at t = {t:.3} s ({how})\n"),
            None => s += "never aligned (not enough static time, speed or heading information)\n",
        }
        s
    }
}

/// Runs `sextant ins` with `cfg`.
pub fn run(args: &Args, cfg: &Config) -> anyhow::Result<Report> {
    let start = Instant::now();
    let inputs = sources::open(args)?;
    let mut params = cfg.params;
    if let Some(k) = &inputs.kf_gins {
        apply_kf_gins(&mut params, k, args.kf_gins_initial_state);
    }
    if args.no_mag {
        params.magnetometer = MagnetometerUse::Off;
    }
    params.smoothing = args.smooth;
    if let Some(init) = &cfg.initial_state {
        params.initial_state = Some(initial_state(init, &params)?);
    }
    if let Some(r) = args.rate_hz {
        if !(r.is_finite() && r > 0.0) {
            bail!("--rate-hz {r}: expected a finite positive rate");
        }
    }
    let layout = StateLayout::from_params(&params);
    let mut report = super::with_state_dimension!(layout.n, N => {
        run_n::<N>(args, &cfg.settings, params, inputs)?
    });
    report.run_time_s = start.elapsed().as_secs_f64();
    if !report.tables.is_empty() {
        let rows: Vec<(&str, ErrorTable)> =
            report.tables.iter().map(|(n, t)| (*n, t.clone())).collect();
        report.truth_table = Some(markdown(&rows));
    }
    Ok(report)
}

/// KF-GINS's IMU noise and lever arm (and, if asked, its initial state) as filter parameters.
fn apply_kf_gins(p: &mut InsParams, k: &KfGinsConfig, use_initial_state: bool) {
    let n = &k.imu_noise;
    let mean = |v: &Vector3<f64>| (v.x + v.y + v.z) / 3.0;
    let rad_to_deg = 180.0 / std::f64::consts::PI;
    p.gyro_arw_deg_per_sqrt_hr = mean(&n.arw_rad_per_sqrt_s) * rad_to_deg * 60.0;
    p.accel_vrw_m_s_per_sqrt_hr = mean(&n.vrw_m_s_per_sqrt_s) * 60.0;
    p.gyro_bias_instability_deg_per_hr = mean(&n.gyr_bias_std_rad_s) * rad_to_deg * 3600.0;
    p.accel_bias_instability_mg =
        mean(&n.acc_bias_std_m_s2) / sextant::sensors::units::G0_M_S2 * 1000.0;
    p.gyro_bias_corr_time_s = n.corr_time_s;
    p.accel_bias_corr_time_s = n.corr_time_s;
    p.gnss_lever_arm_b_m = k.antenna_lever_arm_b_m;
    if use_initial_state {
        let layout = StateLayout::from_params(p);
        let rpy = k.init_rpy_rad;
        if let Ok(e) = Euler321::new(rpy.z, rpy.y, rpy.x) {
            let mut s = NominalState::new(
                k.start_time_s,
                k.init_position,
                k.init_v_ned_m_s,
                e.to_quat(),
                layout,
            );
            s.gyro_bias_rad_s = k.init_gyr_bias_rad_s;
            s.accel_bias_m_s2 = k.init_acc_bias_m_s2;
            p.initial_state = Some(s);
            p.initial_pos_sigma_m = k.init_pos_std_ned_m.amax();
            p.initial_vel_sigma_m_s = k.init_vel_std_ned_m_s.amax();
            p.initial_tilt_sigma_deg = k.init_att_std_rad.x.max(k.init_att_std_rad.y).to_degrees();
            p.initial_yaw_sigma_deg = k.init_att_std_rad.z.to_degrees();
        }
    }
}

pub(crate) fn initial_state(i: &InitialState, p: &InsParams) -> anyhow::Result<NominalState> {
    let lla = Lla::from_degrees(i.lat_deg, i.lon_deg, i.alt_m).context("[initial_state]")?;
    let e = Euler321::from_deg(i.rpy_deg[2], i.rpy_deg[1], i.rpy_deg[0])
        .context("[initial_state] rpy_deg")?;
    Ok(NominalState::new(
        f64::NAN,
        lla,
        Vector3::from(i.v_ned_m_s),
        e.to_quat(),
        StateLayout::from_params(p),
    ))
}

/// A reference trajectory read alongside the solution, interpolated to its epochs.
pub(crate) struct TruthCursor {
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
    pub(crate) fn new(stream: Stream<TruthRecord>) -> Self {
        Self {
            stream,
            before: None,
            after: None,
            done: false,
        }
    }

    /// The reference at `t_s` (non-decreasing from call to call), or `None` outside its span.
    pub(crate) fn at(&mut self, t_s: f64) -> anyhow::Result<Option<Pose>> {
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

/// One stored sample of the forward pass, for the smoother's output pass.
struct StoredSample {
    t_s: f64,
    state: NominalState,
    flags: RowFlags,
}

/// The smoothed correction between two nodes, compact.
struct SmoothedSpan<const N: usize> {
    t_s: f64,
    t_next_s: f64,
    dx: SVector<f64, N>,
    e_next: SVector<f64, N>,
    sigma: SVector<f64, N>,
}

enum NodeStore<const N: usize> {
    Memory(MemoryStore<N>),
    File(TempFileStore<N>),
}

impl<const N: usize> NodeStore<N> {
    fn push(&mut self, node: &sextant::estimate::RtsNode<N>) -> anyhow::Result<()> {
        match self {
            Self::Memory(s) => s.push(node)?,
            Self::File(s) => s.push(node)?,
        }
        Ok(())
    }
}

/// The next record of an optional input (`None` without one or at its end).
fn next_of<T>(stream: &mut Option<Stream<T>>) -> anyhow::Result<Option<T>> {
    Ok(match stream.as_mut() {
        Some(s) => s.next_record()?,
        None => None,
    })
}

fn in_windows(t: f64, windows: &[Window]) -> bool {
    windows.iter().any(|w| t >= w.start_s && t <= w.end_s)
}

/// The filter's GNSS measurement for record `g` (valid at `g.t_s`), delivered at
/// `arrival_s` = `g.t_s` + the configured latency: the filter takes `t_s` as the receiver's
/// time tag and applies the fix at `t_s − gnss_latency_s`, its time of validity.
pub(crate) fn gnss_measurement(
    g: &GnssRecord,
    arrival_s: f64,
    implied: &ImpliedSigmas,
    s: &Settings,
) -> GnssMeasurement {
    let ne = s.gnss_sigma_ne_m.unwrap_or(implied.ne_m);
    let d = s.gnss_sigma_d_m.unwrap_or(implied.d_m);
    let v = s.gnss_sigma_v_m_s.unwrap_or(implied.v_m_s);
    GnssMeasurement {
        t_s: arrival_s,
        lat_rad: g.lat_deg.to_radians(),
        lon_rad: g.lon_deg.to_radians(),
        alt_m: g.alt_m,
        sigma_ned_m: g.sigma_ned_m.unwrap_or(Vector3::new(ne, ne, d)),
        v_ned_m_s: if s.use_gnss_velocity {
            g.v_ned_m_s
        } else {
            None
        },
        sigma_v_ned_m_s: g.sigma_v_ned_m_s.unwrap_or(Vector3::repeat(v)),
    }
}

fn heading_measurement(h: &HeadingRecord, baseline_b_m: Vector3<f64>) -> HeadingMeasurement {
    HeadingMeasurement {
        t_s: h.t_s,
        heading_rad: h.heading_rad,
        sigma_heading_rad: h.sigma_heading_rad,
        pitch_rad: h.pitch_rad,
        sigma_pitch_rad: h.sigma_pitch_rad,
        baseline_b_m,
    }
}

fn sigmas_of(sol: &Solution) -> RowSigmas {
    RowSigmas {
        pos_ned_m: sol.sigma_pos_ned_m,
        vel_ned_m_s: sol.sigma_v_ned_m_s,
        att_ned_rad: sol.sigma_att_ned_rad,
        gyro_bias_rad_s: sol.sigma_gyro_bias_rad_s,
        accel_bias_m_s2: sol.sigma_accel_bias_m_s2,
    }
}

fn pose_from(
    state: &NominalState,
    e: &Euler321,
    point: super::config::OutputPoint,
    t_s: f64,
) -> Pose {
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

/// Output decimation: whether a row is due at `t_s`.
struct Decimator {
    period_s: Option<f64>,
    next_s: f64,
}

impl Decimator {
    fn new(rate_hz: Option<f64>) -> Self {
        Self {
            period_s: rate_hz.map(|r| 1.0 / r),
            next_s: f64::NEG_INFINITY,
        }
    }
    fn due(&mut self, t_s: f64) -> bool {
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

/// The forward pass and, with `--smooth`, the smoother's passes, for `N` error states.
fn run_n<const N: usize>(
    args: &Args,
    settings: &Settings,
    params: InsParams,
    inputs: sources::Inputs,
) -> anyhow::Result<Report> {
    let sources::Inputs {
        mut imu,
        mut gnss,
        mut heading,
        implied_sigmas,
        name,
        gnss_name,
        kf_gins: _,
    } = inputs;
    let mut report = Report {
        name,
        ..Report::default()
    };
    let point = settings.output_point;
    let mut ekf = GnssIns::<N>::new(params).context("filter parameters")?;
    let forward_path = if args.smooth {
        args.filter_output.as_deref()
    } else {
        Some(args.output.as_path())
    };
    let mut nav = forward_path
        .map(|p| NavWriter::create(p, point))
        .transpose()?;
    let mut truth = sources::open_truth(args)?.map(TruthCursor::new);
    let mut forward_errors = TrajectoryErrors::new();
    let mut track = args.kml.as_ref().map(|_| TrackCollector::default());
    let mut decimate = Decimator::new(args.rate_hz);
    let mut store = if args.smooth {
        Some(match settings.smoother_store {
            SmootherStore::Memory => NodeStore::Memory(MemoryStore::<N>::new()),
            SmootherStore::File => NodeStore::File(TempFileStore::<N>::new()?),
        })
    } else {
        None
    };
    let mut samples: Vec<StoredSample> = Vec::new();
    let latency = params.gnss_latency_s;
    let mut next_gnss: Option<GnssRecord> = None;
    let mut next_heading: Option<HeadingRecord> = None;
    let mut prev_t: Option<f64> = None;
    let mut pending = RowFlags::default();
    let mag_on = params.magnetometer != MagnetometerUse::Off;
    let baseline = settings.heading_baseline_b_m;

    while let Some(rec) = imu.next_record()? {
        report.imu_samples += 1;
        let Some(t0) = prev_t else {
            prev_t = Some(rec.t_s);
            next_gnss = next_of(&mut gnss)?;
            if let Some(first) = &next_gnss {
                check_same_epoch(first, &rec, &gnss_name, &report.name)?;
            }
            next_heading = next_of(&mut heading)?;
            // The first sample only starts the clock: its row is unaligned.
            if store.is_some() {
                samples.push(StoredSample {
                    t_s: rec.t_s,
                    state: ekf.solution().state,
                    flags: RowFlags::default(),
                });
            }
            if decimate.due(rec.t_s) {
                if let Some(w) = nav.as_mut() {
                    w.write(rec.t_s, None, &RowSigmas::unknown(), RowFlags::default())?;
                }
            }
            continue;
        };
        let dt = rec.t_s - t0;
        prev_t = Some(rec.t_s);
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
        let status = ekf.imu(rec.t_s, &inc).with_context(|| {
            format!(
                "{}: IMU sample at line {} (t = {} s)",
                report.name, rec.line, rec.t_s
            )
        })?;
        if status.zupt.is_some_and(|z| z.used()) {
            pending.zupt = true;
        }
        if mag_on {
            if let Some(m) = rec.mag_ut {
                ekf.magnetometer(rec.t_s, &m);
            }
        }
        while let Some(g) = next_gnss {
            if g.t_s + latency > rec.t_s {
                break;
            }
            report.gnss.read += 1;
            if in_windows(g.t_s, &args.drop_gnss) {
                report.gnss.dropped += 1;
            } else if !settings.use_float_fixes
                && !matches!(g.quality, GnssQuality::Fixed | GnssQuality::Unknown)
            {
                report.gnss.skipped += 1;
            } else {
                let o = ekf.gnss(&gnss_measurement(
                    &g,
                    g.t_s + latency,
                    &implied_sigmas,
                    settings,
                ));
                if o.used() {
                    report.gnss.used += 1;
                    pending.gnss_used = true;
                    if o.main.r_scale > 1.0 {
                        report.gnss.down_weighted += 1;
                    }
                } else if o.rejected() {
                    report.gnss.rejected += 1;
                    pending.gnss_rejected = true;
                }
            }
            next_gnss = next_of(&mut gnss)?;
        }
        while let Some(h) = next_heading {
            if h.t_s > rec.t_s {
                break;
            }
            report.heading.read += 1;
            let o = ekf.heading(&heading_measurement(&h, baseline));
            if o.used() {
                report.heading.used += 1;
            } else if o.rejected() {
                report.heading.rejected += 1;
            }
            next_heading = next_of(&mut heading)?;
        }
        let sol = ekf.solution();
        if sol.flags.aligned && report.aligned.is_none() {
            let how = sol
                .heading_source
                .map_or("unknown".to_string(), |h| format!("{h:?}"));
            report.aligned = Some((rec.t_s, how));
        }
        let mut flags = pending;
        flags.aligned = sol.flags.aligned;
        flags.gnss_outage = sol.flags.gnss_outage;
        flags.is_static = sol.flags.static_detected;
        flags.heading_observable = sol.flags.heading_observable;
        if let Some(st) = store.as_mut() {
            while let Some((node, _)) = ekf.take_node_with_state() {
                st.push(&node)?;
            }
            samples.push(StoredSample {
                t_s: rec.t_s,
                state: sol.state,
                flags,
            });
        }
        if sol.flags.aligned {
            if let Some(tc) = truth.as_mut() {
                if let Some(r) = tc.at(rec.t_s)? {
                    forward_errors.push(
                        &pose_from(&sol.state, &sol.euler(), point, rec.t_s),
                        &r,
                        sol.flags.gnss_outage,
                    );
                }
            }
            if !args.smooth {
                if let Some(tr) = track.as_mut() {
                    let (la, lo, al) = output_position(&sol.state, point);
                    tr.push(rec.t_s, la, lo, al, rec.t_s > 1e8);
                }
            }
        }
        if decimate.due(rec.t_s) {
            if let Some(w) = nav.as_mut() {
                let state = sol.flags.aligned.then_some(&sol.state);
                let sig = if sol.flags.aligned {
                    sigmas_of(&sol)
                } else {
                    RowSigmas::unknown()
                };
                w.write(rec.t_s, state, &sig, flags)?;
            }
            pending = RowFlags::default();
        }
    }
    if report.imu_samples == 0 {
        bail!("{}: no IMU samples", report.name);
    }
    if let Some(w) = nav {
        w.finish()?;
    }
    if truth.is_some() {
        report.tables.push(("filter", forward_errors.table()));
    }
    if let Some(mut st) = store {
        if let Some((node, _)) = ekf.finish_node() {
            st.push(&node)?;
        }
        let spans = backward(&mut st)?;
        let reopened = sources::open_truth(args)?.map(TruthCursor::new);
        let table = smoothed_output(args, settings, &samples, &spans, reopened, track.as_mut())?;
        if let Some(t) = table {
            report.tables.push(("smoother", t));
        }
    }
    if let (Some(tr), Some(path)) = (&track, &args.kml) {
        tr.write(path, &report.name)?;
    }
    Ok(report)
}

/// The last pass: smoothed corrections applied to the stored samples, written out.
fn smoothed_output<const N: usize>(
    args: &Args,
    settings: &Settings,
    samples: &[StoredSample],
    spans: &[SmoothedSpan<N>],
    mut truth: Option<TruthCursor>,
    mut track: Option<&mut TrackCollector>,
) -> anyhow::Result<Option<ErrorTable>> {
    let point = settings.output_point;
    let mut nav = NavWriter::create(&args.output, point)?;
    let mut errors = TrajectoryErrors::new();
    let mut decimate = Decimator::new(args.rate_hz);
    let mut k = 0usize;
    for s in samples {
        let t = s.t_s;
        let flags = s.flags;
        while k + 1 < spans.len() && spans[k + 1].t_s <= t {
            k += 1;
        }
        let smoothed = match spans.get(k) {
            Some(sp) if flags.aligned && t >= sp.t_s => {
                let w = if sp.t_next_s > sp.t_s {
                    ((t - sp.t_s) / (sp.t_next_s - sp.t_s)).min(1.0)
                } else {
                    0.0
                };
                let dx = sp.dx + (sp.e_next - sp.dx) * w;
                let next_sigma = spans.get(k + 1).map_or(sp.sigma, |n| n.sigma);
                let var = sp.sigma.component_mul(&sp.sigma) * (1.0 - w)
                    + next_sigma.component_mul(&next_sigma) * w;
                Some((GnssIns::<N>::inject(&s.state, &dx), var.map(f64::sqrt)))
            }
            _ => None,
        };
        if let Some((st, _)) = &smoothed {
            if let Some(tc) = truth.as_mut() {
                if let Some(r) = tc.at(t)? {
                    let e = Euler321::from_quat(&st.q_nb);
                    errors.push(&pose_from(st, &e, point, t), &r, flags.gnss_outage);
                }
            }
            if let Some(tr) = track.as_deref_mut() {
                let (la, lo, al) = output_position(st, point);
                tr.push(t, la, lo, al, t > 1e8);
            }
        }
        if decimate.due(t) {
            match &smoothed {
                Some((st, sig)) => {
                    let block = |i: usize| Vector3::new(sig[i], sig[i + 1], sig[i + 2]);
                    let sigmas = RowSigmas {
                        pos_ned_m: block(POS),
                        vel_ned_m_s: block(VEL),
                        att_ned_rad: block(ATT),
                        gyro_bias_rad_s: block(BG),
                        accel_bias_m_s2: block(BA),
                    };
                    nav.write(t, Some(st), &sigmas, flags)?
                }
                None => nav.write(t, None, &RowSigmas::unknown(), flags)?,
            }
        }
    }
    nav.finish()?;
    Ok(truth.map(|_| errors.table()))
}

/// The backward RTS pass over the stored nodes, as compact spans in forward order.
fn backward<const N: usize>(store: &mut NodeStore<N>) -> anyhow::Result<Vec<SmoothedSpan<N>>> {
    let mut spans = Vec::new();
    let mut collect = |_: usize, s: &sextant::estimate::rts::SmoothedNode<N>| {
        spans.push(SmoothedSpan {
            t_s: s.t_s,
            t_next_s: s.t_next_s,
            dx: s.dx_smoothed,
            e_next: s.e_next,
            sigma: s.p_smoothed.diagonal().map(|v| v.max(0.0).sqrt()),
        })
    };
    match store {
        NodeStore::Memory(s) => smooth(s, &mut collect)?,
        NodeStore::File(s) => smooth(s, &mut collect)?,
    }
    spans.reverse();
    Ok(spans)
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
