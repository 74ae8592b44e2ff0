//! Inputs and output targets of `sextant live`: serial ports, TCP (client input, listening
//! output), UDP (bound input, datagram output), files, stdin/stdout, and recorded logs.

use std::fs::File;
use std::io::{BufWriter, Read, Write};
use std::net::{TcpListener, TcpStream, UdpSocket};
use std::path::Path;
use std::sync::mpsc;
use std::time::{Duration, Instant};

use anyhow::{bail, Context};
use sextant_io::serial::{RawReplay, SerialConfig, SerialSource};
use sextant_pipeline::live::{is_recording, timed_chunks, Chunk, Event};

/// Parses `PATH[:BAUD[:8N1]]`.
pub fn serial_config(spec: &str) -> anyhow::Result<SerialConfig> {
    let mut parts = spec.split(':');
    let path = parts.next().unwrap_or("");
    let baud = match parts.next() {
        Some(b) => b.parse().with_context(|| format!("baud rate `{b}`"))?,
        None => 115_200,
    };
    let cfg = SerialConfig::new(path, baud);
    Ok(match parts.next() {
        Some(f) => cfg.with_framing(f)?,
        None => cfg,
    })
}

/// `[HOST:]PORT` → a bind address (HOST defaults to 0.0.0.0).
fn bind_addr(spec: &str) -> String {
    if spec.contains(':') {
        spec.to_string()
    } else {
        format!("0.0.0.0:{spec}")
    }
}

/// Where an output goes. Writing to a device never fails: a lost (or, for 1 s, stalled) TCP
/// client is dropped, a UDP send or a serial write that fails is skipped (the run goes on); a
/// file or stdout error is returned.
pub enum Sink {
    /// A file or stdout.
    Writer(Box<dyn Write + Send>),
    /// A serial port (reopened with backoff when it disappears).
    Serial(SerialSource),
    /// A listening TCP socket and its connected clients.
    Tcp {
        /// Accepts new clients (non-blocking) before each write.
        listener: TcpListener,
        /// Connected clients.
        clients: Vec<TcpStream>,
    },
    /// Datagrams to one address (one datagram per write: a line or a CSV row).
    Udp {
        /// The sending socket.
        socket: UdpSocket,
        /// Destination.
        addr: String,
    },
}

impl Sink {
    /// `-`, `serial:PATH[:BAUD[:8N1]]`, `tcp-listen:[HOST:]PORT`, `udp:HOST:PORT` or a file
    /// path. Listening sockets print their bound address on stderr (port 0 picks one).
    pub fn parse(target: &str) -> anyhow::Result<Self> {
        Ok(if target == "-" {
            Sink::Writer(Box::new(std::io::stdout()))
        } else if let Some(rest) = target.strip_prefix("serial:") {
            Sink::Serial(SerialSource::open(serial_config(rest)?)?)
        } else if let Some(spec) = target.strip_prefix("tcp-listen:") {
            let addr = bind_addr(spec);
            let listener =
                TcpListener::bind(&addr).with_context(|| format!("listening on TCP {addr}"))?;
            listener.set_nonblocking(true)?;
            eprintln!(
                "sextant live: output listening on tcp {}",
                listener.local_addr()?
            );
            Sink::Tcp {
                listener,
                clients: vec![],
            }
        } else if let Some(addr) = target.strip_prefix("udp:") {
            Sink::Udp {
                socket: UdpSocket::bind("0.0.0.0:0")?,
                addr: addr.to_string(),
            }
        } else {
            let f = File::create(target).with_context(|| format!("creating {target}"))?;
            Sink::Writer(Box::new(BufWriter::new(f)))
        })
    }
}

impl Write for Sink {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
        match self {
            Sink::Writer(w) => w.write_all(bytes)?,
            Sink::Serial(s) => {
                let _ = s.write_all(bytes);
            }
            Sink::Tcp { listener, clients } => {
                while let Ok((c, _)) = listener.accept() {
                    // Blocking writes (a slow client slows the pipeline rather than losing
                    // data), but a client that takes no data for 1 s is dropped.
                    let _ = c.set_nonblocking(false);
                    let _ = c.set_nodelay(true);
                    let _ = c.set_write_timeout(Some(Duration::from_secs(1)));
                    clients.push(c);
                }
                clients.retain_mut(|c| c.write_all(bytes).is_ok());
            }
            Sink::Udp { socket, addr } => {
                let _ = socket.send_to(bytes, addr.as_str());
            }
        }
        Ok(bytes.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match self {
            Sink::Writer(w) => w.flush(),
            _ => Ok(()),
        }
    }
}

fn sender(source: usize, tx: mpsc::Sender<Event>) -> impl Fn(&[u8]) -> bool {
    move |bytes: &[u8]| {
        tx.send(Event::Data(Chunk {
            source,
            bytes: bytes.to_vec(),
            host_s: None,
        }))
        .is_ok()
    }
}

/// Starts the reader thread of input `source`: `serial:PATH[:BAUD[:8N1]]`, `tcp:HOST:PORT`
/// (connect), `udp:[HOST:]PORT` (bind and receive datagrams), `file:PATH` (a recorded log
/// plays at its recorded speed, any other file as fast as it is read, stamped by its own time
/// tags) or `-` (stdin).
pub fn spawn_input(source: usize, spec: String, tx: mpsc::Sender<Event>) -> anyhow::Result<()> {
    let send = sender(source, tx.clone());
    if let Some(rest) = spec.strip_prefix("serial:") {
        let mut src = SerialSource::open(serial_config(rest)?)?;
        std::thread::spawn(move || {
            let mut buf = vec![0u8; 4096];
            let mut gaps = 0;
            let mut was = true;
            loop {
                let c = src.read_chunk(&mut buf);
                if c.len > 0 && !send(&buf[..c.len]) {
                    return;
                }
                if was && !src.is_connected() {
                    let _ = tx.send(Event::Note(format!(
                        "input {source}: lost ({}); reopening with backoff",
                        src.last_error().unwrap_or("?")
                    )));
                }
                was = src.is_connected();
                if src.gaps().len() > gaps {
                    gaps = src.gaps().len();
                    let g = src.gaps()[gaps - 1];
                    let _ = tx.send(Event::Note(format!(
                        "input {source}: back after a gap of {:.3} s",
                        g.back_s - g.lost_s
                    )));
                }
            }
        });
        return Ok(());
    }
    if let Some(spec) = spec.strip_prefix("udp:") {
        let addr = bind_addr(spec);
        let socket = UdpSocket::bind(&addr).with_context(|| format!("binding UDP {addr}"))?;
        eprintln!(
            "sextant live: input {source} listening on udp {}",
            socket.local_addr()?
        );
        std::thread::spawn(move || {
            let mut buf = vec![0u8; 65536];
            while let Ok(n) = socket.recv(&mut buf) {
                if n > 0 && !send(&buf[..n]) {
                    return;
                }
            }
            let _ = tx.send(Event::Done);
        });
        return Ok(());
    }
    let reader: Box<dyn Read + Send> = if spec == "-" {
        Box::new(std::io::stdin())
    } else if let Some(addr) = spec.strip_prefix("tcp:") {
        Box::new(TcpStream::connect(addr).with_context(|| format!("connecting to {addr}"))?)
    } else if let Some(path) = spec.strip_prefix("file:") {
        if is_recording(Path::new(path))? {
            let rp = RawReplay::new(File::open(path)?)?;
            std::thread::spawn(move || play_at_recorded_speed(rp, send, tx));
            return Ok(());
        }
        // A plain device file: as fast as read, each epoch stamped by its own time tags
        // (stamped on receipt when it has none, e.g. untimed VectorNav ASCII).
        match timed_chunks(Path::new(path))? {
            Some(chunks) => {
                std::thread::spawn(move || {
                    for (t, bytes) in chunks {
                        let chunk = Chunk {
                            source,
                            bytes,
                            host_s: Some(t),
                        };
                        if tx.send(Event::Data(chunk)).is_err() {
                            return;
                        }
                    }
                    let _ = tx.send(Event::Done);
                });
                return Ok(());
            }
            None => Box::new(File::open(path)?),
        }
    } else {
        bail!(
            "input `{spec}`: expected serial:PATH[:BAUD[:8N1]], tcp:HOST:PORT, udp:[HOST:]PORT, file:PATH or -"
        );
    };
    std::thread::spawn(move || {
        let mut reader = reader;
        let mut buf = vec![0u8; 4096];
        loop {
            match reader.read(&mut buf) {
                Ok(0) | Err(_) => break,
                Ok(n) => {
                    if !send(&buf[..n]) {
                        return;
                    }
                }
            }
        }
        let _ = tx.send(Event::Done);
    });
    Ok(())
}

/// Sends the chunks of a recorded log at the pace of their recorded host stamps (new stamps
/// are taken on receipt, like a live device).
fn play_at_recorded_speed(
    mut rp: RawReplay<File>,
    send: impl Fn(&[u8]) -> bool,
    tx: mpsc::Sender<Event>,
) {
    let mut buf = vec![];
    let start = Instant::now();
    let mut t0 = None;
    while let Ok(Some(t)) = rp.next_chunk(&mut buf) {
        let t0 = *t0.get_or_insert(t);
        let due = Duration::from_secs_f64((t - t0).max(0.0));
        if let Some(wait) = due.checked_sub(start.elapsed()) {
            std::thread::sleep(wait);
        }
        if !send(&buf) {
            return;
        }
    }
    let _ = tx.send(Event::Done);
}
