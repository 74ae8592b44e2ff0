//! The live dashboard of `sextant live --web`: an HTTP server (axum on a current-thread tokio
//! runtime of its own: one thread, no worker pool) that serves one page, inlined in the
//! binary, and pushes the pipeline's [`View`]s to every open page over server-sent events.
//!
//! - `GET /` is the page (`dashboard.html`: canvas drawing, no outside resources).
//! - `GET /favicon.ico` is empty (204), so that a browser logs no error for it.
//! - `GET /events` is the event stream: first an `init` event (the track so far, the recent
//!   events, the latest view), then a `view` event per published view (at most
//!   [`MAX_RATE_HZ`]).
//!
//! The run never waits for a viewer, and its thread does no dashboard work beyond building
//! the view: [`Dashboard::publish`] hands the view to the fan-out task through a bounded queue
//! (a view that finds it full is skipped and counted) and returns; the task, on the server's
//! thread, adds it to the history new viewers get and encodes it once into the bytes of a
//! complete server-sent event. The views that are waiting when the task wakes are encoded into
//! one frame, and the frame's bytes (reference-counted, never copied per viewer) are offered to
//! each viewer's bounded queue ([`VIEWER_QUEUE`] frames) without waiting, so that a viewer
//! costs one queue push and one socket write per wake-up. A viewer whose queue is full is
//! dropped (and logged): its browser reconnects on its own once it can keep up. After
//! [`KEEP_ALIVE`] without a view, every viewer gets one shared comment frame. The number of viewers is
//! bounded ([`WebOptions::max_viewers`]); one more is answered 503.
//!
//! The server binds to loopback unless [`WebOptions::any_address`] is set: a dashboard shows
//! where a vehicle is, so exposing it to a network is the user's explicit choice.

use std::collections::VecDeque;
use std::convert::Infallible;
use std::net::{SocketAddr, TcpListener};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use anyhow::Context;
use axum::body::{Body, Bytes};
use axum::extract::State;
use axum::http::{header, StatusCode};
use axum::response::{Html, IntoResponse, Response};
use axum::routing::get;
use axum::Router;
use serde_json::json;
pub use sextant_pipeline::live::View as LiveView;
use sextant_pipeline::live::View;
use sextant_pipeline::live::{bind_addr, thread_cpu_s};
use tokio::sync::{mpsc, oneshot};

/// Highest rate at which views are pushed, Hz.
pub const MAX_RATE_HZ: f64 = 20.0;

/// Frames a viewer may have queued before it is dropped as too slow.
pub const VIEWER_QUEUE: usize = 32;

/// Time without a view after which every viewer gets a comment frame, so that an idle stream
/// is not taken for a dead one.
pub const KEEP_ALIVE: Duration = Duration::from_secs(5);

/// Views waiting for the fan-out task; past this a view is skipped (counted), never waited
/// for.
const PUBLISH_QUEUE: usize = 64;

/// Viewers served at once by default.
pub const DEFAULT_MAX_VIEWERS: usize = 64;

/// Track points kept for new viewers; past this the track is thinned to every other point.
const MAX_TRACK_POINTS: usize = 4000;

/// Recent events kept for new viewers.
const MAX_EVENTS: usize = 200;

/// The page, inlined.
const PAGE: &str = include_str!("dashboard.html");

/// How the server runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WebOptions {
    /// Viewers served at once.
    pub max_viewers: usize,
    /// Allow an address other than loopback.
    pub any_address: bool,
}

impl Default for WebOptions {
    fn default() -> Self {
        WebOptions {
            max_viewers: DEFAULT_MAX_VIEWERS,
            any_address: false,
        }
    }
}

/// What a viewer's stream gets: the bytes of one or more complete server-sent events, shared
/// by every viewer.
type Message = Bytes;

/// A log line sink (viewers refused or dropped, server errors).
pub type Log = Arc<dyn Fn(&str) + Send + Sync>;

#[derive(Default)]
struct History {
    /// (lat, lon) in degrees, thinned when full.
    track: Vec<[f64; 2]>,
    /// Keep one point in `stride` (doubles at each thinning).
    stride: u64,
    seen: u64,
    events: VecDeque<String>,
    latest: Option<View>,
}

struct Viewer {
    id: u64,
    tx: mpsc::Sender<Message>,
}

struct Shared {
    history: Mutex<History>,
    viewers: Mutex<Vec<Viewer>>,
    next_id: Mutex<u64>,
    options: WebOptions,
    dropped: std::sync::atomic::AtomicU64,
    /// Views fanned out so far.
    views_sent: std::sync::atomic::AtomicU64,
    /// CPU time of the server's thread, ns, stored as it stops.
    cpu_ns: std::sync::atomic::AtomicU64,
    log: Log,
}

impl Shared {
    /// Stores the calling thread's CPU time in [`Shared::cpu_ns`].
    fn store_thread_cpu(&self) {
        if let Some(s) = thread_cpu_s() {
            self.cpu_ns
                .store((s * 1e9) as u64, std::sync::atomic::Ordering::Relaxed);
        }
    }
}

/// What the server did, from [`Dashboard::finish`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServerStats {
    /// CPU time of the server's thread over its life, s (accepting viewers, their first
    /// events, encoding and writing every view); `None` where Linux's per-thread `schedstat`
    /// is missing.
    pub cpu_s: Option<f64>,
    /// Views fanned out to the viewers.
    pub views_sent: u64,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// A running dashboard server; stops when dropped.
pub struct Dashboard {
    shared: Arc<Shared>,
    views: mpsc::Sender<View>,
    skipped: std::sync::atomic::AtomicU64,
    addr: SocketAddr,
    last_publish: Mutex<Option<Instant>>,
    stop: Option<oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

/// Whether `addr` may be bound under `options`.
fn check_address(addr: &SocketAddr, options: &WebOptions) -> anyhow::Result<()> {
    anyhow::ensure!(
        addr.ip().is_loopback() || options.any_address,
        "--web {addr}: not a loopback address; the dashboard shows the vehicle's position to \
         anyone who can reach it, so binding {} needs --web-any-address",
        addr.ip()
    );
    Ok(())
}

impl Dashboard {
    /// Binds `spec` (`[HOST:]PORT`, a bare port on loopback; port 0 picks one) and starts
    /// serving. `log` receives one line per viewer refused or dropped.
    pub fn start(spec: &str, options: WebOptions, log: Log) -> anyhow::Result<Self> {
        let spec = bind_addr(spec);
        let addr: SocketAddr = spec.parse().with_context(|| {
            format!("--web `{spec}`: expected [HOST:]PORT, e.g. 127.0.0.1:8080")
        })?;
        check_address(&addr, &options)?;
        anyhow::ensure!(
            options.max_viewers > 0,
            "--web-max-viewers must be at least 1"
        );
        let listener = TcpListener::bind(addr).with_context(|| format!("listening on {addr}"))?;
        listener.set_nonblocking(true)?;
        let addr = listener.local_addr()?;
        let shared = Arc::new(Shared {
            history: Mutex::new(History {
                stride: 1,
                ..History::default()
            }),
            viewers: Mutex::new(vec![]),
            next_id: Mutex::new(0),
            options,
            dropped: Default::default(),
            views_sent: Default::default(),
            cpu_ns: Default::default(),
            log,
        });
        let (views, views_rx) = mpsc::channel(PUBLISH_QUEUE);
        let (stop, stop_rx) = oneshot::channel();
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()?;
        let served = shared.clone();
        let thread = std::thread::Builder::new()
            .name("sextant-web".into())
            .spawn(move || {
                runtime.block_on(serve(listener, served.clone(), views_rx, stop_rx));
                served.store_thread_cpu();
            })?;
        Ok(Dashboard {
            shared,
            views,
            skipped: Default::default(),
            addr,
            last_publish: Mutex::new(None),
            stop: Some(stop),
            thread: Some(thread),
        })
    }

    /// The bound address.
    pub fn local_addr(&self) -> SocketAddr {
        self.addr
    }

    /// Whether a view is due (the last one is at least 1/[`MAX_RATE_HZ`] old).
    pub fn due(&self) -> bool {
        lock(&self.last_publish).is_none_or(|t| t.elapsed().as_secs_f64() >= 1.0 / MAX_RATE_HZ)
    }

    /// Publishes a view to every viewer; never waits for one (the history update and the
    /// serialization happen on the server's thread).
    pub fn publish(&self, view: View) {
        *lock(&self.last_publish) = Some(Instant::now());
        if self.views.try_send(view).is_err() {
            self.skipped
                .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
    }

    /// Views skipped because the fan-out task was more than 64 views behind.
    pub fn views_skipped(&self) -> u64 {
        self.skipped.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// Viewers connected now.
    pub fn viewers(&self) -> usize {
        lock(&self.shared.viewers).len()
    }

    /// Viewers dropped as too slow so far.
    pub fn viewers_dropped(&self) -> u64 {
        self.shared
            .dropped
            .load(std::sync::atomic::Ordering::Relaxed)
    }

    /// Waits until `n` viewers are connected (a start gate for tests and benchmarks; the run
    /// itself never waits for a viewer). False after `timeout`.
    pub fn wait_for_viewers(&self, n: usize, timeout: Duration) -> bool {
        let until = Instant::now() + timeout;
        while self.viewers() < n {
            if Instant::now() >= until {
                return false;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        true
    }
}

impl Dashboard {
    /// Stops the server and says what it did.
    pub fn finish(mut self) -> ServerStats {
        self.stop_server();
        let cpu_ns = self
            .shared
            .cpu_ns
            .load(std::sync::atomic::Ordering::Relaxed);
        ServerStats {
            cpu_s: thread_cpu_s().map(|_| cpu_ns as f64 * 1e-9),
            views_sent: self
                .shared
                .views_sent
                .load(std::sync::atomic::Ordering::Relaxed),
        }
    }

    fn stop_server(&mut self) {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Drop for Dashboard {
    fn drop(&mut self) {
        self.stop_server();
    }
}

async fn serve(
    listener: TcpListener,
    shared: Arc<Shared>,
    views: mpsc::Receiver<View>,
    stop: oneshot::Receiver<()>,
) {
    let Ok(listener) = tokio::net::TcpListener::from_std(listener) else {
        (shared.log)("web: cannot serve the bound socket");
        return;
    };
    tokio::spawn(fan_out(shared.clone(), views));
    let app = Router::new()
        .route("/", get(page))
        .route("/events", get(events))
        .route("/favicon.ico", get(|| async { StatusCode::NO_CONTENT }))
        .with_state(shared.clone());
    let server = axum::serve(listener, app);
    tokio::select! {
        r = server => {
            if let Err(e) = r {
                (shared.log)(&format!("web: server stopped: {e}"));
            }
        }
        _ = stop => {}
    }
}

/// Adds `view` to the history new viewers get first (the track, thinned to every other point
/// when full; the recent events; the latest view).
fn remember(history: &mut History, view: View) {
    let h = history;
    if let (Some(lat), Some(lon)) = (view.lat_deg, view.lon_deg) {
        let moved = h.track.last() != Some(&[lat, lon]);
        if moved && lat.is_finite() && lon.is_finite() {
            if h.seen % h.stride == 0 {
                h.track.push([lat, lon]);
            }
            h.seen += 1;
            if h.track.len() >= MAX_TRACK_POINTS {
                let thinned = h.track.iter().step_by(2).copied().collect();
                h.track = thinned;
                h.stride *= 2;
            }
        }
    }
    for e in &view.events {
        if h.events.len() == MAX_EVENTS {
            h.events.pop_front();
        }
        h.events.push_back(e.clone());
    }
    h.latest = Some(view);
}

/// Appends the server-sent event `name` whose data is `value` as JSON (one line: JSON
/// without line breaks needs no `data:` continuation) to `frame`; leaves `frame` as it was if
/// `value` cannot be serialized.
fn encode_event(frame: &mut Vec<u8>, name: &str, value: &impl serde::Serialize) {
    let start = frame.len();
    frame.extend_from_slice(b"event: ");
    frame.extend_from_slice(name.as_bytes());
    frame.extend_from_slice(b"\ndata: ");
    if serde_json::to_writer(&mut *frame, value).is_ok() {
        frame.extend_from_slice(b"\n\n");
    } else {
        frame.truncate(start);
    }
}

/// For each wake-up: remembers the views waiting, encodes them once into one frame and offers
/// it to every viewer's queue; drops the viewers whose queue is full. After [`KEEP_ALIVE`]
/// without a view, the frame is a comment.
async fn fan_out(shared: Arc<Shared>, mut views: mpsc::Receiver<View>) {
    let mut frame = Vec::with_capacity(4096);
    loop {
        frame.clear();
        match tokio::time::timeout(KEEP_ALIVE, views.recv()).await {
            Ok(None) => return,
            Err(_) => frame.extend_from_slice(b":\n\n"),
            Ok(Some(view)) => {
                let mut next = Some(view);
                while let Some(view) = next {
                    encode_event(&mut frame, "view", &view);
                    remember(&mut lock(&shared.history), view);
                    shared
                        .views_sent
                        .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    next = views.try_recv().ok();
                }
            }
        }
        let message = Bytes::copy_from_slice(&frame);
        let mut viewers = lock(&shared.viewers);
        viewers.retain(|v| match v.tx.try_send(message.clone()) {
            Ok(()) => true,
            Err(mpsc::error::TrySendError::Full(_)) => {
                shared
                    .dropped
                    .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                (shared.log)(&format!(
                    "web: viewer {} dropped (too slow: {VIEWER_QUEUE} frames queued)",
                    v.id
                ));
                false
            }
            Err(mpsc::error::TrySendError::Closed(_)) => false,
        });
    }
}

async fn page() -> Response {
    ([(header::CACHE_CONTROL, "no-store")], Html(PAGE)).into_response()
}

async fn events(State(shared): State<Arc<Shared>>) -> Response {
    let (tx, rx) = mpsc::channel::<Message>(VIEWER_QUEUE);
    let init = {
        let mut viewers = lock(&shared.viewers);
        if viewers.len() >= shared.options.max_viewers {
            drop(viewers);
            (shared.log)(&format!(
                "web: viewer refused ({} connected, the most allowed)",
                shared.options.max_viewers
            ));
            return (StatusCode::SERVICE_UNAVAILABLE, "too many viewers").into_response();
        }
        let id = {
            let mut n = lock(&shared.next_id);
            *n += 1;
            *n
        };
        viewers.push(Viewer { id, tx });
        let h = lock(&shared.history);
        let mut frame = vec![];
        let init = json!({ "track": h.track, "events": h.events, "view": h.latest });
        encode_event(&mut frame, "init", &init);
        Bytes::from(frame)
    };
    let first = futures_util::stream::once(async move { Ok::<Bytes, Infallible>(init) });
    let rest = futures_util::stream::unfold(rx, |mut rx| async move {
        let m = rx.recv().await?;
        Some((Ok(m), rx))
    });
    let body = Body::from_stream(futures_util::StreamExt::chain(first, rest));
    (
        [
            (header::CONTENT_TYPE, "text/event-stream"),
            (header::CACHE_CONTROL, "no-cache"),
        ],
        body,
    )
        .into_response()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn views_encoded_into_one_frame_are_complete_events() {
        let mut frame = vec![];
        for chunks in [1, 2] {
            let view = View {
                chunks,
                status: "line one\nline two".into(),
                ..View::default()
            };
            encode_event(&mut frame, "view", &view);
        }
        let text = std::str::from_utf8(&frame).unwrap();
        let events: Vec<&str> = text.split_terminator("\n\n").collect();
        assert_eq!(events.len(), 2, "{text}");
        for (k, e) in events.iter().enumerate() {
            let data = e.strip_prefix("event: view\ndata: ").expect(e);
            assert!(!data.contains('\n'), "one data line: {e}");
            let v: serde_json::Value = serde_json::from_str(data).unwrap();
            assert_eq!(v["chunks"], k as u64 + 1);
            assert_eq!(v["status"], "line one\nline two");
        }
    }

    #[test]
    fn only_loopback_without_the_explicit_flag() {
        let lan: SocketAddr = "192.0.2.1:8080".parse().unwrap();
        let lo: SocketAddr = "127.0.0.1:8080".parse().unwrap();
        let o = WebOptions::default();
        assert!(check_address(&lo, &o).is_ok());
        let e = check_address(&lan, &o).unwrap_err().to_string();
        assert!(e.contains("--web-any-address"), "{e}");
        let any = WebOptions {
            any_address: true,
            ..o
        };
        assert!(check_address(&lan, &any).is_ok());
    }
}
