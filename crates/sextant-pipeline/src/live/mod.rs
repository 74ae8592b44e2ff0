//! The live pipeline over abstract byte sources: chunks of bytes from any number of inputs
//! (serial ports, sockets, files: whatever a front end opens) arrive as [`Event`]s; each
//! input's stream is split and decoded (VectorNav, NMEA, UBX, mixed), samples and fixes pass
//! through a navigation [`Filter`] (the AHRS, a GNSS/INS, or a pass-through), and its
//! solutions are written to every [`Output`]. The raw input can be recorded, and a recording
//! replayed ([`spawn_replay`]) through the same pipeline with the same chunking and host
//! times, so the output is the same bit for bit; a plain device file replays stamped by its
//! own time tags ([`timed_chunks`]). Receiver fixes keep the receiver's fields ([`Fix`],
//! NMEA sentences grouped into epochs by their time, [`NmeaEpochs`]).
//!
//! Time: each source's sample and fix times (sensor/GPS time) are mapped to host time by a
//! [`TimeMapper`] (drift + lower-envelope offset, primer 2.10.2); the position CSV carries the
//! arrival stamp `host_s`, the sensor time `t_s` and the mapped time of validity
//! `t_valid_host_s`.
//!
//! Determinism: every chunk is stamped on receipt (strictly increasing host time), recorded
//! with that stamp, and only that stamp reaches the pipeline; the wall clock is used only for
//! the run limits, the status cadence and the latency statistics.

mod filter;
mod fix;
mod ins;
mod net;
mod nmea;
mod output;
mod queue;
mod replay;
mod stats;
mod view;

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::mpsc::RecvTimeoutError;
use std::sync::Arc;
use std::time::{Duration, Instant, SystemTime};

use anyhow::Context;
use sextant_io::serial::{host_time_s, ns_to_s, s_to_ns, RawRecorder};
use sextant_io::stream::{decode, FrameKind, Message, Splitter};
use sextant_io::timing::TimeMapper;
use sextant_io::ubx::UbxMessage;

pub use filter::{
    make_filter, AhrsFilter, AttitudeSolution, Filter, FilterKind, PassThrough, Solution,
};
pub use fix::{nav_pvt_fix, nav_pvt_quality, nmea_time_s, Fix, NmeaEpochs, Receiver};
pub use net::{bind_addr, spawn_tcp_input, TcpFanout, TcpInput};
pub use nmea::write_fix;
pub use output::{Format, Output, Sink, Stamp, NAV_COLUMNS};
pub use queue::{queue, Feed, Inbox, INPUT_QUEUE_CHUNKS};
pub use replay::{check_input_file, is_recording, spawn_file_input, spawn_replay, timed_chunks};
pub use stats::{thread_cpu_s, Latency, Rate, SourceStatus, SourceSummary};
use view::ViewState;
pub use view::{Sigma, View};

use crate::convert::{Extractor, RawContent};

/// A chunk from input `source`.
pub struct Chunk {
    /// Input index.
    pub source: usize,
    /// The bytes.
    pub bytes: Vec<u8>,
    /// Host time from a replayed log (None: stamp on receipt).
    pub host_s: Option<f64>,
    /// Wall clock when the input read the bytes (for the input-to-display latency only).
    pub arrived: SystemTime,
}

/// What input threads send to the pipeline.
pub enum Event {
    /// Bytes.
    Data(Chunk),
    /// A status message from an input thread (gaps, reconnections).
    Note(String),
    /// The input failed (e.g. a corrupt recording): the run stops with this error.
    Failed(String),
    /// The input ended.
    Done,
}

/// When a run stops besides the end of every input.
#[derive(Debug, Default, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Stop after this many seconds (wall clock).
    pub duration_s: Option<f64>,
    /// Stop when no input arrived for this many seconds after the first (measured at the
    /// inputs, and only while the queue is empty: a slow output is never taken for idle input).
    pub idle_timeout_s: Option<f64>,
}

/// What a front end sees of a running pipeline.
pub trait Observer {
    /// A message from an input thread.
    fn note(&mut self, text: &str);
    /// Called after each chunk and every 100 ms without one (for a status line).
    fn tick(&mut self, live: &mut Live);
}

/// Per-source decoding state.
struct SourceState {
    splitter: Splitter,
    extractor: Extractor,
    /// NMEA sentences grouped into epochs by their time.
    epochs: NmeaEpochs,
    /// The best kind of fix this source delivered so far ([`FixKind`]).
    best_fix: Option<FixKind>,
    /// Sensor time → host time of this source's fixes (section 2.10.2).
    fix_clock: TimeMapper,
    /// Sensor time → host time of this source's IMU samples.
    imu_clock: TimeMapper,
    /// Sum and count of (arrival − mapped time of validity) of IMU samples, s.
    delay_sum: f64,
    delay_n: u64,
    samples: Rate,
    fixes: Rate,
    bytes_since: u64,
    /// The receiver fields of this source's last fix fed to the filter.
    last_receiver: Option<Arc<Receiver>>,
}

/// The path of the recording of input `k`: `base` for input 0, `base.k` for the others.
pub fn record_path(base: &Path, k: usize) -> PathBuf {
    if k == 0 {
        base.to_path_buf()
    } else {
        PathBuf::from(format!("{}.{k}", base.display()))
    }
}

/// A live run: its inputs' decoding state, the filter, the outputs and the recorders.
pub struct Live {
    sources: Vec<SourceState>,
    filter: Box<dyn Filter>,
    outputs: Vec<Output>,
    recorders: Vec<RawRecorder<BufWriter<File>>>,
    talker: String,
    latency: Latency,
    last_stamp_ns: u64,
    last_solution: Option<Solution>,
    solutions: Vec<(Solution, Option<f64>)>,
    last_stamp_s: f64,
    /// Input chunks dropped on a full queue (known at the end of [`Live::run`]).
    input_dropped: u64,
    /// What [`Live::view`] reports.
    view: ViewState,
    /// Wall-clock seconds [`Live::run`] took.
    run_wall_s: f64,
    /// CPU seconds of the thread that ran [`Live::run`] during it (where known).
    run_cpu_s: Option<f64>,
}

/// Kinds of fixes of one source, best first: a stream that carries several (a u-blox receiver
/// printing NAV-PVT and NMEA) yields only the best one present, as `sextant convert` does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum FixKind {
    /// VectorNav INS or GNSS solutions (through the [`Extractor`]).
    VectorNav,
    /// UBX NAV-PVT.
    Ubx,
    /// NMEA epochs.
    Nmea,
}

impl Live {
    /// A pipeline for `n_sources` inputs (untimed VectorNav ASCII IMU messages timed at
    /// `rate_hz`), recording input k to [`record_path`]`(record, k)` when `record` is given,
    /// writing NMEA with `talker`.
    pub fn new(
        n_sources: usize,
        rate_hz: Option<f64>,
        filter: Box<dyn Filter>,
        outputs: Vec<Output>,
        record: Option<&Path>,
        talker: &str,
    ) -> anyhow::Result<Self> {
        let recorders = match record {
            Some(base) => (0..n_sources)
                .map(|k| {
                    let p = record_path(base, k);
                    let f =
                        File::create(&p).with_context(|| format!("creating {}", p.display()))?;
                    Ok(RawRecorder::new(BufWriter::new(f))?)
                })
                .collect::<anyhow::Result<Vec<_>>>()?,
            None => vec![],
        };
        let sources = (0..n_sources)
            .map(|_| SourceState {
                splitter: Splitter::new(),
                extractor: Extractor::new(rate_hz),
                epochs: NmeaEpochs::new(),
                best_fix: None,
                fix_clock: TimeMapper::new(200),
                imu_clock: TimeMapper::new(400),
                delay_sum: 0.0,
                delay_n: 0,
                samples: Rate::default(),
                fixes: Rate::default(),
                bytes_since: 0,
                last_receiver: None,
            })
            .collect();
        Ok(Live {
            sources,
            filter,
            outputs,
            recorders,
            talker: talker.to_string(),
            latency: Latency::default(),
            last_stamp_ns: 0,
            last_solution: None,
            solutions: vec![],
            last_stamp_s: 0.0,
            input_dropped: 0,
            view: ViewState::default(),
            run_wall_s: 0.0,
            run_cpu_s: None,
        })
    }

    /// Runs until every input is done (or every feed is gone, or a limit is reached), then
    /// flushes the outputs and the recordings. An input's [`Event::Failed`] ends the run with
    /// its error, and so does an input that delivered no byte at all.
    pub fn run(
        &mut self,
        inbox: &Inbox,
        limits: Limits,
        observer: &mut dyn Observer,
    ) -> anyhow::Result<()> {
        let start = Instant::now();
        let cpu_start = thread_cpu_s();
        let mut done = 0;
        while done < self.sources.len() {
            if limits
                .duration_s
                .is_some_and(|d| start.elapsed().as_secs_f64() >= d)
            {
                break;
            }
            let ev = match inbox.recv_timeout(Duration::from_millis(100)) {
                Ok(ev) => ev,
                Err(RecvTimeoutError::Timeout) => {
                    let idle = limits
                        .idle_timeout_s
                        .zip(inbox.input_idle_s())
                        .is_some_and(|(limit, idle)| idle >= limit);
                    if idle {
                        break;
                    }
                    observer.tick(self);
                    continue;
                }
                Err(RecvTimeoutError::Disconnected) => break,
            };
            match ev {
                Event::Data(chunk) => {
                    let received = Instant::now();
                    self.on_chunk(&chunk, received)?;
                    observer.tick(self);
                }
                Event::Note(n) => {
                    self.view.event(n.clone());
                    observer.note(&n);
                }
                Event::Failed(e) => anyhow::bail!(e),
                Event::Done => done += 1,
            }
        }
        self.input_dropped = inbox.dropped_chunks();
        self.close_epochs()?;
        self.run_wall_s = start.elapsed().as_secs_f64();
        self.run_cpu_s = cpu_start.zip(thread_cpu_s()).map(|(a, b)| b - a);
        for out in &mut self.outputs {
            out.flush()?;
        }
        for r in &mut self.recorders {
            r.flush()?;
        }
        if let Some(k) = self
            .sources
            .iter()
            .position(|s| s.splitter.counters().bytes_in == 0)
        {
            anyhow::bail!("input {k} delivered no data");
        }
        Ok(())
    }

    /// Processes one chunk received (wall clock) at `received`: stamps and records it, decodes
    /// its frames, feeds the filter and writes the solutions.
    pub fn on_chunk(&mut self, chunk: &Chunk, received: Instant) -> anyhow::Result<()> {
        // Strictly increasing stamps shared by all sources (1 ns apart at least).
        let stamp_ns = match chunk.host_s {
            Some(t) => s_to_ns(t),
            None => s_to_ns(host_time_s()).max(self.last_stamp_ns + 1),
        };
        self.last_stamp_ns = stamp_ns;
        // The pipeline sees exactly what a replay of the recorded nanoseconds gives.
        let stamp = match chunk.host_s {
            Some(t) => t,
            None => ns_to_s(stamp_ns),
        };
        if let Some(r) = self.recorders.get_mut(chunk.source) {
            r.record_ns(stamp_ns, &chunk.bytes)?;
        }
        let st = &mut self.sources[chunk.source];
        let filter = &mut self.filter;
        st.bytes_since += chunk.bytes.len() as u64;
        st.splitter.push(&chunk.bytes);
        let mut content = RawContent::default();
        let mut fixes: Vec<(FixKind, f64, Fix)> = vec![];
        let mut epoch_fixes = vec![];
        while let Some(frame) = st.splitter.next_frame() {
            let msg = match decode(&frame) {
                Ok(msg) => msg,
                Err(_) if frame.kind == FrameKind::Nmea => {
                    st.epochs
                        .push_undecoded(frame.bytes, stamp, &mut epoch_fixes);
                    continue;
                }
                Err(_) => continue,
            };
            filter.on_message(&msg, chunk.source);
            match &msg {
                Message::Nmea(n) => st.epochs.push(n, frame.bytes, stamp, &mut epoch_fixes),
                Message::Ubx(UbxMessage::NavPvt(p)) => {
                    fixes.extend(nav_pvt_fix(p).map(|f| (FixKind::Ubx, stamp, f)));
                }
                _ => st.extractor.add(&msg, &mut content)?,
            }
        }
        st.extractor.drain_live(&mut content);
        fixes.extend(
            content
                .points
                .drain(..)
                .map(|p| (FixKind::VectorNav, stamp, Fix::computed(p))),
        );
        fixes.extend(epoch_fixes.into_iter().map(|(h, f)| (FixKind::Nmea, h, f)));
        let solutions = &mut self.solutions;
        solutions.clear();
        for s in &content.samples {
            st.samples.add(stamp, s.t_s);
            st.imu_clock.observe(s.t_s, stamp);
            let tov = st.imu_clock.to_host(s.t_s);
            if let Some(h) = tov {
                st.delay_sum += stamp - h;
                st.delay_n += 1;
            }
            if let Some(sol) = filter.on_sample(s, chunk.source, stamp) {
                solutions.push((sol, tov));
            }
        }
        on_fixes(st, filter.as_mut(), fixes, chunk.source, solutions);
        self.last_stamp_s = stamp;
        self.view.chunks += 1;
        self.view.arrived = chunk.arrived;
        self.write_solutions(stamp)?;
        if !self.solutions.is_empty() {
            self.latency.add(received.elapsed().as_secs_f64());
        }
        Ok(())
    }

    /// Closes every source's open NMEA epoch (the end of the inputs) and writes its solutions.
    fn close_epochs(&mut self) -> anyhow::Result<()> {
        self.solutions.clear();
        for (k, st) in self.sources.iter_mut().enumerate() {
            let mut out = vec![];
            st.epochs.close(&mut out);
            let fixes = out
                .into_iter()
                .map(|(h, f)| (FixKind::Nmea, h, f))
                .collect();
            on_fixes(st, self.filter.as_mut(), fixes, k, &mut self.solutions);
        }
        self.write_solutions(self.last_stamp_s)
    }

    fn write_solutions(&mut self, host_s: f64) -> anyhow::Result<()> {
        for (sol, tov) in self.solutions.iter() {
            let stamp = Stamp {
                host_s,
                t_valid_host_s: tov.unwrap_or(f64::NAN),
            };
            for out in &mut self.outputs {
                out.write(sol, stamp, &self.talker)?;
            }
        }
        if let Some((sol, _)) = self.solutions.last() {
            self.last_solution = Some(sol.clone());
        }
        self.view
            .note_solutions(self.solutions.iter().map(|(s, _)| s));
        Ok(())
    }

    /// Each input's activity over the last `dt_s` seconds (since the previous call).
    pub fn take_status(&mut self, dt_s: f64) -> Vec<SourceStatus> {
        self.sources
            .iter_mut()
            .map(|s| {
                let c = s.splitter.counters();
                let status = SourceStatus {
                    bytes_per_s: s.bytes_since as f64 / dt_s,
                    imu_hz: s.samples.take_since_status() as f64 / dt_s,
                    fix_hz: s.fixes.take_since_status() as f64 / dt_s,
                    frames: c.accepted.iter().sum::<u64>(),
                    rejected: c.rejected(),
                };
                s.bytes_since = 0;
                status
            })
            .collect()
    }

    /// Each input's totals.
    pub fn source_summaries(&self) -> Vec<SourceSummary> {
        self.sources
            .iter()
            .map(|s| SourceSummary {
                counters: *s.splitter.counters(),
                imu: s.samples,
                fixes: s.fixes,
                imu_clock_drift_ppm: s.imu_clock.drift() * 1e6,
                imu_arrival_delay_ms: if s.delay_n > 0 {
                    s.delay_sum / s.delay_n as f64 * 1e3
                } else {
                    0.0
                },
            })
            .collect()
    }

    /// Solutions written (the most of any output).
    pub fn solutions_written(&self) -> u64 {
        self.outputs.iter().map(|o| o.written).max().unwrap_or(0)
    }

    /// Input chunks dropped because the input queue was full (at the end of [`Live::run`]).
    pub fn input_dropped_chunks(&self) -> u64 {
        self.input_dropped
    }

    /// Wall-clock seconds the run took (from its start to the end of its inputs), for
    /// throughput.
    pub fn run_wall_s(&self) -> f64 {
        self.run_wall_s
    }

    /// CPU seconds the run's thread (decoding, filter, outputs, dashboard views) used during
    /// the run, where the platform tells ([`thread_cpu_s`]): throughput on a loaded machine.
    pub fn run_cpu_s(&self) -> Option<f64> {
        self.run_cpu_s
    }

    /// Chunk-to-output latency.
    pub fn latency(&self) -> Latency {
        self.latency
    }

    /// The filter.
    pub fn filter(&self) -> &dyn Filter {
        self.filter.as_ref()
    }

    /// The last solution written.
    pub fn last_solution(&self) -> Option<&Solution> {
        self.last_solution.as_ref()
    }
}

/// Feeds the fixes of one chunk (of the best kind this source delivered so far), each with the
/// host time its last byte arrived, to the filter.
fn on_fixes(
    st: &mut SourceState,
    filter: &mut dyn Filter,
    fixes: Vec<(FixKind, f64, Fix)>,
    source: usize,
    solutions: &mut Vec<(Solution, Option<f64>)>,
) {
    if let Some(best) = fixes.iter().map(|(k, _, _)| *k).min() {
        st.best_fix = Some(st.best_fix.map_or(best, |b| b.min(best)));
    }
    for (kind, stamp, f) in fixes {
        if Some(kind) != st.best_fix {
            continue;
        }
        let t_s = f.point.t_s;
        st.fixes.add(stamp, t_s);
        if f.receiver.is_some() {
            st.last_receiver.clone_from(&f.receiver);
        }
        st.fix_clock.observe(t_s, stamp);
        if let Some(sol) = filter.on_fix(&f, source, stamp) {
            solutions.push((sol, st.fix_clock.to_host(t_s)));
        }
    }
}
