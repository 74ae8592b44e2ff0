//! `sextant live`: reads device streams in real time (serial ports, TCP, UDP, files, stdin;
//! opened in [`io`]) and runs them through [`sextant_pipeline::live`]: split and decoded
//! (VectorNav, NMEA, UBX, mixed), samples and fixes passed through a navigation
//! [`Filter`](sextant_pipeline::live::Filter) (the AHRS with `--ahrs`, the GNSS/INS with `--ins`, else a
//! pass-through), its solutions written (NMEA, VectorNav ASCII, CSV) to files, stdout, serial
//! ports, TCP clients or UDP. The raw input is recorded (`--record LOG`) and `--replay LOG`
//! feeds the recording through the same pipeline with the same chunking and host times, so
//! the output is the same bit for bit.
//!
//! Measured and reported on stderr at the end (one `key=value` line per input, then one for
//! the run): IMU sample and fix counts and rates (host clock: samples over the span of their
//! chunk stamps; sensor clock: over the span of their sensor times), frames and rejects, clock
//! drift, the mean arrival delay of samples above the time-mapping envelope, and the
//! chunk-to-output latency (receipt of a chunk to its solutions written, mean and max).

mod io;
mod output;
mod summary;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::bail;
use sextant_pipeline::live::{
    make_filter, queue, spawn_replay, FilterKind, Limits, Live, Observer, Solution, TcpInput,
    INPUT_QUEUE_CHUNKS,
};
use sextant_web::{Dashboard, WebOptions, DEFAULT_MAX_VIEWERS};

use self::io::spawn_input;

/// Arguments of `sextant live`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Input: `serial:PATH[:BAUD[:8N1]]`, `tcp:HOST:PORT`, `udp:[HOST:]PORT` (bind),
    /// `file:PATH` (a `--record` log plays at recorded speed; a plain NMEA, UBX or VectorNav
    /// file as fast as read, each epoch stamped by its own time tags, if it has any) or `-`
    /// (stdin). Repeat for an IMU and a GNSS source.
    #[arg(long = "input", short = 'i', visible_aliases = ["imu", "gnss"])]
    pub inputs: Vec<String>,
    /// Replay files as fast as possible instead of live inputs, merged by time: `--record`
    /// logs by their host stamps, plain NMEA / UBX / VectorNav files by their own time tags
    /// (GPS time), e.g. a receiver log and an IMU log converted from a sensor CSV.
    #[arg(long, num_args = 1.., conflicts_with = "inputs")]
    pub replay: Vec<PathBuf>,
    /// With --replay: play at this many times the recorded pace (1 = real time) instead of
    /// as fast as possible, e.g. to watch the run on --web.
    #[arg(long, requires = "replay")]
    pub replay_speed: Option<f64>,
    /// Serve a live dashboard on `[HOST:]PORT` (a bare port: loopback; port 0 picks one,
    /// printed on stderr): attitude, track, speed, σ, satellites and fix quality, status and
    /// events, pushed at up to 20 Hz. Open http://HOST:PORT/ in a browser.
    #[arg(long, value_name = "[HOST:]PORT")]
    pub web: Option<String>,
    /// Allow --web on an address other than loopback (anyone who reaches it sees the track).
    #[arg(long, requires = "web")]
    pub web_any_address: bool,
    /// Most dashboard viewers served at once (one more is refused).
    #[arg(long, requires = "web", default_value_t = DEFAULT_MAX_VIEWERS)]
    pub web_max_viewers: usize,
    /// Start the run only once this many dashboard viewers are connected (at most 60 s; for
    /// tests and benchmarks: the run itself never waits for a viewer).
    #[arg(long, requires = "web")]
    pub web_wait_viewers: Option<usize>,
    /// Keep the dashboard up this many seconds after the run ends.
    #[arg(long, requires = "web", default_value_t = 0.0)]
    pub web_hold_s: f64,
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
    #[arg(long, default_value = sextant_pipeline::convert::DEFAULT_TALKER)]
    pub talker: String,
    /// Rate of untimed VectorNav ASCII IMU messages, Hz.
    #[arg(long)]
    pub rate_hz: Option<f64>,
    /// A TCP input silent for this many seconds is an error: it is reconnected (with backoff).
    #[arg(long, default_value_t = TcpInput::default().read_timeout_s)]
    pub input_timeout_s: f64,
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
    /// Also print the end-of-run summary as JSON (pretty-printed) on stdout.
    #[arg(long)]
    pub json: bool,
}

fn filter_kind(args: &Args) -> anyhow::Result<FilterKind> {
    if args.config.is_some() && !(args.ahrs || args.ins) {
        bail!("--config needs --ahrs or --ins");
    }
    Ok(if args.ins {
        FilterKind::Ins(Box::new(sextant_pipeline::ins::config::load(
            args.config.as_deref(),
        )?))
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
    if args.json && args.outputs.iter().any(|o| o.ends_with("=-")) {
        bail!("--json prints on stdout: send the --out stream to a file or socket, not `-`");
    }
    let filter = make_filter(filter_kind(args)?)?;
    // An output file or recording that is an input file is refused before anything is opened.
    let files = args.inputs.iter().filter_map(|i| i.strip_prefix("file:"));
    let replays = args.replay.iter().map(PathBuf::as_path);
    let inputs: Vec<&Path> = replays.chain(files.map(Path::new)).collect();
    let outputs = args.outputs.iter().filter_map(|o| output::file_target(o));
    let outputs: Vec<&Path> = outputs.chain(args.record.as_deref()).collect();
    sextant_pipeline::atomic::refuse_overwriting(&inputs, &outputs)?;
    let outputs = args
        .outputs
        .iter()
        .map(|s| output::parse(s))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let web = match &args.web {
        Some(spec) => {
            let options = WebOptions {
                max_viewers: args.web_max_viewers,
                any_address: args.web_any_address,
            };
            let log = Arc::new(|line: &str| eprintln!("sextant live: {line}"));
            let d = Dashboard::start(spec, options, log)?;
            eprintln!("sextant live: dashboard on http://{}/", d.local_addr());
            if let Some(n) = args.web_wait_viewers {
                if !d.wait_for_viewers(n, Duration::from_secs(60)) {
                    bail!(
                        "--web-wait-viewers {n}: only {} connected within 60 s",
                        d.viewers()
                    );
                }
            }
            Some(d)
        }
        None => None,
    };
    let (feed, inbox) = queue(INPUT_QUEUE_CHUNKS);
    if !(args.input_timeout_s.is_finite() && args.input_timeout_s > 0.0) {
        bail!(
            "--input-timeout-s {}: expected a positive number of seconds",
            args.input_timeout_s
        );
    }
    let tcp = TcpInput {
        read_timeout_s: args.input_timeout_s,
        ..TcpInput::default()
    };
    if args.replay.is_empty() {
        for (k, spec) in args.inputs.iter().enumerate() {
            spawn_input(k, spec.clone(), tcp, feed.clone())?;
        }
    } else {
        spawn_replay(&args.replay, feed.clone(), args.replay_speed)?;
    }
    drop(feed);
    let mut live = Live::new(
        n_sources,
        args.rate_hz,
        filter,
        outputs,
        args.record.as_deref(),
        &args.talker,
    )?;
    let limits = Limits {
        duration_s: args.duration_s,
        idle_timeout_s: args.idle_timeout_s,
    };
    let mut status = Status {
        enabled: args.status,
        last: Instant::now(),
        web,
    };
    live.run(&inbox, limits, &mut status)?;
    if let Some(d) = &status.web {
        d.publish(live.view());
        eprintln!(
            "sextant live: web: viewers_dropped={} views_skipped={}",
            d.viewers_dropped(),
            d.views_skipped()
        );
    }
    summary::print(&live);
    let warning = live.filter().final_warning();
    if let Some(w) = &warning {
        eprintln!("sextant live: warning: {w}");
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&summary::to_json(&live, warning.as_deref()))?
        );
    }
    if let Some(d) = status.web.take() {
        std::thread::sleep(Duration::from_secs_f64(args.web_hold_s.max(0.0)));
        let s = d.finish();
        let cpu = s
            .cpu_s
            .map_or(String::new(), |c| format!(" server_cpu_s={c:.4}"));
        eprintln!("sextant live: web: views_sent={}{cpu}", s.views_sent);
    }
    Ok(())
}

/// The status line: printed (with `--status`) every second, rates since the last one; and
/// the dashboard's views, when it is served.
struct Status {
    enabled: bool,
    last: Instant,
    web: Option<Dashboard>,
}

impl Observer for Status {
    fn note(&mut self, text: &str) {
        eprintln!("sextant live: {text}");
    }

    fn tick(&mut self, live: &mut Live) {
        if let Some(d) = self.web.as_ref().filter(|d| d.due()) {
            d.publish(live.view());
        }
        if self.last.elapsed() < Duration::from_secs(1) {
            return;
        }
        let dt = self.last.elapsed().as_secs_f64().max(1e-3);
        self.last = Instant::now();
        let mut line = String::new();
        for (k, s) in live.take_status(dt).iter().enumerate() {
            line.push_str(&format!(
                "in{k} {:.0} B/s imu {:.1} Hz fix {:.1} Hz frames {} rej {} | ",
                s.bytes_per_s, s.imu_hz, s.fix_hz, s.frames, s.rejected
            ));
        }
        if !self.enabled {
            return;
        }
        match live.last_solution() {
            Some(Solution::Nav(f)) => line.push_str(&format!(
                "fix {:.7} {:.7} {:.1} m | ",
                f.point.lat_deg, f.point.lon_deg, f.point.alt_m
            )),
            Some(Solution::Attitude(_)) => {}
            None => line.push_str("no solution | "),
        }
        line.push_str(&live.filter().state());
        eprintln!("{line}");
    }
}
