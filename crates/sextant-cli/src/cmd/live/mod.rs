//! `sextant live`: reads device streams in real time (serial ports, TCP, UDP, files, stdin),
//! splits and decodes them (VectorNav, NMEA, UBX, mixed), passes samples and fixes through a
//! navigation [`Filter`](filter::Filter) (the AHRS with `--ahrs`, else a pass-through) and
//! writes its solutions (NMEA, VectorNav ASCII, CSV; see [`output`]) to files, stdout, serial
//! ports, TCP clients or UDP. The raw input is recorded (`--record LOG`) and `--replay LOG`
//! feeds the recording through the same pipeline with the same chunking and host times, so
//! the output is the same bit for bit.
//!
//! Time: each source's sample and fix times (sensor/GPS time) are mapped to host time by a
//! [`TimeMapper`] (drift + lower-envelope offset, primer 2.10.2); the position CSV carries the
//! arrival stamp `host_s`, the sensor time `t_s` and the mapped time of validity
//! `t_valid_host_s`.
//!
//! Determinism: every chunk is stamped by the main thread on receipt (strictly increasing
//! host time), recorded with that stamp, and only that stamp reaches the pipeline; the wall
//! clock is used only for the status line and latency statistics (stderr).
//!
//! Measured and reported on stderr at the end (one `key=value` line per input, then one for
//! the run): IMU sample and fix counts and rates (host clock: samples over the span of their
//! chunk stamps; sensor clock: over the span of their sensor times), frames and rejects, clock
//! drift, the mean arrival delay of samples above the time-mapping envelope, and the
//! chunk-to-output latency (receipt of a chunk to its solutions written, mean and max).

mod filter;
mod ins;
mod io;
mod output;

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use anyhow::{bail, Context};
use sextant_io::serial::{host_time_s, ns_to_s, s_to_ns, RawRecorder};
use sextant_io::stream::{decode, Splitter};
use sextant_io::timing::TimeMapper;

use self::filter::{make_filter, Filter, FilterKind, Solution};
use self::io::{spawn_input, spawn_replay, Event};
use self::output::{Output, Stamp};
use super::convert::{Extractor, RawContent};

/// Arguments of `sextant live`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Input: `serial:PATH[:BAUD[:8N1]]`, `tcp:HOST:PORT`, `udp:[HOST:]PORT` (bind),
    /// `file:PATH` (a `--record` log plays at recorded speed, other files as fast as read) or
    /// `-` (stdin). Repeat for an IMU and a GNSS source.
    #[arg(long = "input", short = 'i', visible_aliases = ["imu", "gnss"])]
    pub inputs: Vec<String>,
    /// Replay recorded logs (`--record` output) as fast as possible instead of live inputs.
    #[arg(long, num_args = 1.., conflicts_with = "inputs")]
    pub replay: Vec<PathBuf>,
    /// Record the raw input: input 0 to LOG, input k to LOG.k.
    #[arg(long)]
    pub record: Option<PathBuf>,
    /// Output `FORMAT=TARGET`: FORMAT nmea | vn-ascii (= vn-ypr) | vn-qtn | vn-binary | csv;
    /// TARGET a
    /// file path, `-` (stdout), `serial:PATH[:BAUD]`, `tcp-listen:[HOST:]PORT` (port 0 picks
    /// one, printed on stderr) or `udp:HOST:PORT`.
    #[arg(long = "out", short = 'o')]
    pub outputs: Vec<String>,
    /// Run the AHRS (`sextant::fusion::ahrs`, as `sextant ahrs`) on the IMU samples.
    #[arg(long, conflicts_with = "ins")]
    pub ahrs: bool,
    /// Run the GNSS/INS (`sextant::fusion::ins`, as `sextant ins`) on the IMU samples and
    /// GNSS fixes.
    #[arg(long)]
    pub ins: bool,
    /// Filter configuration (TOML): the keys of `sextant ahrs --config` with `--ahrs`, of
    /// `sextant ins --config` with `--ins`.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// AHRS: ignore the magnetometer (6-axis, heading relative to the start).
    #[arg(long, requires = "ahrs")]
    pub no_mag: bool,
    /// AHRS: magnetic declination, degrees east.
    #[arg(long, requires = "ahrs", allow_hyphen_values = true)]
    pub declination_deg: Option<f64>,
    /// NMEA talker.
    #[arg(long, default_value = "GN")]
    pub talker: String,
    /// Rate of untimed VectorNav ASCII IMU messages, Hz.
    #[arg(long)]
    pub rate_hz: Option<f64>,
    /// Stop after this many seconds (wall clock).
    #[arg(long)]
    pub duration_s: Option<f64>,
    /// Stop when no input arrived for this many seconds after the first (for UDP inputs,
    /// which have no end).
    #[arg(long)]
    pub idle_timeout_s: Option<f64>,
    /// Print a status line every second on stderr.
    #[arg(long)]
    pub status: bool,
}

/// Count and span of a stream of timed events (samples or fixes).
#[derive(Debug, Default, Clone, Copy)]
struct Rate {
    n: u64,
    first_host: f64,
    last_host: f64,
    first_t: f64,
    last_t: f64,
    /// Count at the last status line.
    n_status: u64,
}

impl Rate {
    fn add(&mut self, host_s: f64, t_s: f64) {
        if self.n == 0 {
            self.first_host = host_s;
            self.first_t = t_s;
        }
        self.last_host = host_s;
        self.last_t = t_s;
        self.n += 1;
    }
    fn per_s(n: u64, span: f64) -> f64 {
        if n > 1 && span > 0.0 {
            (n - 1) as f64 / span
        } else {
            0.0
        }
    }
    /// Rate over the host stamps, Hz.
    fn host_hz(&self) -> f64 {
        Self::per_s(self.n, self.last_host - self.first_host)
    }
    /// Rate over the sensor times, Hz.
    fn sensor_hz(&self) -> f64 {
        Self::per_s(self.n, self.last_t - self.first_t)
    }
}

/// Per-source decoding state.
struct SourceState {
    splitter: Splitter,
    extractor: Extractor,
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
}

/// Wall-clock latency from the receipt of a chunk to its solutions written.
#[derive(Debug, Default)]
struct Latency {
    sum: f64,
    max: f64,
    n: u64,
}

fn record_path(base: &Path, k: usize) -> PathBuf {
    if k == 0 {
        base.to_path_buf()
    } else {
        PathBuf::from(format!("{}.{k}", base.display()))
    }
}

fn filter_kind(args: &Args) -> anyhow::Result<FilterKind> {
    if args.config.is_some() && !(args.ahrs || args.ins) {
        bail!("--config needs --ahrs or --ins");
    }
    Ok(if args.ins {
        FilterKind::Ins(Box::new(super::ins::config::load(args.config.as_deref())?))
    } else if args.ahrs {
        FilterKind::Ahrs {
            params: Box::new(super::ahrs::load_params(
                args.config.as_deref(),
                args.declination_deg,
                None,
            )?),
            use_mag: !args.no_mag,
        }
    } else {
        FilterKind::PassThrough
    })
}

/// Runs `sextant live`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let n_sources = if args.replay.is_empty() {
        args.inputs.len()
    } else {
        args.replay.len()
    };
    if n_sources == 0 {
        bail!("no input: pass --input SOURCE (or --replay LOG)");
    }
    let mut filter = make_filter(filter_kind(args)?)?;
    let mut outputs = args
        .outputs
        .iter()
        .map(|s| Output::parse(s))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let (tx, rx) = mpsc::channel();
    if args.replay.is_empty() {
        for (k, spec) in args.inputs.iter().enumerate() {
            spawn_input(k, spec.clone(), tx.clone())?;
        }
    } else {
        spawn_replay(&args.replay, tx.clone())?;
    }
    drop(tx);
    let mut recorders = match &args.record {
        Some(base) => (0..n_sources)
            .map(|k| {
                let p = record_path(base, k);
                let f = File::create(&p).with_context(|| format!("creating {}", p.display()))?;
                Ok(RawRecorder::new(BufWriter::new(f))?)
            })
            .collect::<anyhow::Result<Vec<_>>>()?,
        None => vec![],
    };
    let mut sources: Vec<SourceState> = (0..n_sources)
        .map(|_| SourceState {
            splitter: Splitter::new(),
            extractor: Extractor::new(args.rate_hz),
            fix_clock: TimeMapper::new(200),
            imu_clock: TimeMapper::new(400),
            delay_sum: 0.0,
            delay_n: 0,
            samples: Rate::default(),
            fixes: Rate::default(),
            bytes_since: 0,
        })
        .collect();
    let start = Instant::now();
    let mut last_status = Instant::now();
    let mut last_data: Option<Instant> = None;
    let mut last_stamp_ns = 0u64;
    let mut done = 0;
    let mut latency = Latency::default();
    let mut last_solution: Option<Solution> = None;
    let mut solutions = vec![];
    while done < n_sources {
        if args
            .duration_s
            .is_some_and(|d| start.elapsed().as_secs_f64() >= d)
            || args
                .idle_timeout_s
                .is_some_and(|idle| last_data.is_some_and(|t| t.elapsed().as_secs_f64() >= idle))
        {
            break;
        }
        let ev = match rx.recv_timeout(Duration::from_millis(100)) {
            Ok(ev) => ev,
            Err(mpsc::RecvTimeoutError::Timeout) => {
                status_if_due(
                    args,
                    &mut last_status,
                    &mut sources,
                    filter.as_ref(),
                    &last_solution,
                );
                continue;
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => break,
        };
        let chunk = match ev {
            Event::Data(c) => c,
            Event::Note(n) => {
                eprintln!("sextant live: {n}");
                continue;
            }
            Event::Done => {
                done += 1;
                continue;
            }
        };
        let received = Instant::now();
        last_data = Some(received);
        // Strictly increasing stamps shared by all sources (1 ns apart at least).
        let stamp_ns = match chunk.host_s {
            Some(t) => s_to_ns(t),
            None => s_to_ns(host_time_s()).max(last_stamp_ns + 1),
        };
        last_stamp_ns = stamp_ns;
        // The pipeline sees exactly what a replay of the recorded nanoseconds gives.
        let stamp = match chunk.host_s {
            Some(t) => t,
            None => ns_to_s(stamp_ns),
        };
        if let Some(r) = recorders.get_mut(chunk.source) {
            r.record_ns(stamp_ns, &chunk.bytes)?;
        }
        let st = &mut sources[chunk.source];
        st.bytes_since += chunk.bytes.len() as u64;
        st.splitter.push(&chunk.bytes);
        let mut content = RawContent::default();
        while let Some(frame) = st.splitter.next_frame() {
            if let Ok(msg) = decode(&frame) {
                filter.on_message(&msg, chunk.source);
                st.extractor.add(&msg, &mut content)?;
            }
        }
        st.extractor.drain_live(&mut content);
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
        for p in &content.points {
            st.fixes.add(stamp, p.t_s);
            st.fix_clock.observe(p.t_s, stamp);
            if let Some(sol) = filter.on_fix(p, chunk.source, stamp) {
                solutions.push((sol, st.fix_clock.to_host(p.t_s)));
            }
        }
        for (sol, tov) in &solutions {
            let stamp = Stamp {
                host_s: stamp,
                t_valid_host_s: tov.unwrap_or(f64::NAN),
            };
            for out in &mut outputs {
                out.write(sol, stamp, &args.talker)?;
            }
            last_solution = Some(*sol);
        }
        if !solutions.is_empty() {
            let l = received.elapsed().as_secs_f64();
            latency.sum += l;
            latency.max = latency.max.max(l);
            latency.n += 1;
        }
        status_if_due(
            args,
            &mut last_status,
            &mut sources,
            filter.as_ref(),
            &last_solution,
        );
    }
    for out in &mut outputs {
        out.flush()?;
    }
    for r in &mut recorders {
        r.flush()?;
    }
    summary(&sources, &outputs, &latency, filter.as_ref());
    if let Some(w) = filter.final_warning() {
        eprintln!("sextant live: warning: {w}");
    }
    Ok(())
}

fn summary(sources: &[SourceState], outputs: &[Output], latency: &Latency, filter: &dyn Filter) {
    for (k, s) in sources.iter().enumerate() {
        let c = s.splitter.counters();
        eprintln!(
            "sextant live: input {k}: bytes={} frames_vn_ascii={} frames_vn_binary={} frames_nmea={} frames_ubx={} \
             rejected={} imu_samples={} imu_rate_hz={:.3} imu_rate_sensor_hz={:.3} fixes={} fix_rate_hz={:.3} \
             imu_clock_drift_ppm={:.1} imu_arrival_delay_ms={:.3}",
            c.bytes_in, c.accepted[0], c.accepted[1], c.accepted[2], c.accepted[3], c.rejected(),
            s.samples.n, s.samples.host_hz(), s.samples.sensor_hz(),
            s.fixes.n, s.fixes.host_hz(),
            s.imu_clock.drift() * 1e6,
            if s.delay_n > 0 { s.delay_sum / s.delay_n as f64 * 1e3 } else { 0.0 }
        );
    }
    let written: u64 = outputs.iter().map(|o| o.written).max().unwrap_or(0);
    eprintln!(
        "sextant live: solutions_written={written} latency_mean_ms={:.3} latency_max_ms={:.3} filter: {}",
        if latency.n > 0 { latency.sum / latency.n as f64 * 1e3 } else { 0.0 },
        latency.max * 1e3,
        filter.state()
    );
}

/// Prints the status line (rates since the last one) when a second has passed since it.
fn status_if_due(
    args: &Args,
    last: &mut Instant,
    sources: &mut [SourceState],
    filter: &dyn Filter,
    sol: &Option<Solution>,
) {
    if last.elapsed() < Duration::from_secs(1) {
        return;
    }
    let dt = last.elapsed().as_secs_f64().max(1e-3);
    *last = Instant::now();
    let mut line = String::new();
    for (k, s) in sources.iter_mut().enumerate() {
        let c = s.splitter.counters();
        line.push_str(&format!(
            "in{k} {:.0} B/s imu {:.1} Hz fix {:.1} Hz frames {} rej {} | ",
            s.bytes_since as f64 / dt,
            (s.samples.n - s.samples.n_status) as f64 / dt,
            (s.fixes.n - s.fixes.n_status) as f64 / dt,
            c.accepted.iter().sum::<u64>(),
            c.rejected()
        ));
        s.bytes_since = 0;
        s.samples.n_status = s.samples.n;
        s.fixes.n_status = s.fixes.n;
    }
    if !args.status {
        return;
    }
    match sol {
        Some(Solution::Nav(p)) => line.push_str(&format!(
            "fix {:.7} {:.7} {:.1} m | ",
            p.lat_deg, p.lon_deg, p.alt_m
        )),
        Some(Solution::Attitude(_)) => {}
        None => line.push_str("no solution | "),
    }
    line.push_str(&filter.state());
    eprintln!("{line}");
}
