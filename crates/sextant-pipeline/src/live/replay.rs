//! Replay of files: recorded logs (`RawRecorder`, host-stamped chunks) and plain device files
//! (NMEA, UBX, VectorNav, mixed) stamped by their own time tags, merged by those stamps and
//! sent as fast as the pipeline takes them.
//!
//! **Time tags of a plain file** ([`timed_chunks`]). Each chunk is the bytes of the frames
//! that share one time tag, stamped with it, so an epoch reaches the pipeline as one read
//! and the time mapping sees the receiver's own clock:
//! - NMEA GGA, RMC, GST, ZDA: their UTC time on the receiver's date (RMC/ZDA; a sentence
//!   before the first date gets the first date of the file), as GPS time since 1970;
//! - UBX NAV-PVT with a valid UTC date and time: the same GPS time;
//! - VectorNav binary: GPS time, else `TimeStartup`.
//!
//! Frames without a time tag (ESF-MEAS, VTG, GSA, VectorNav ASCII, …) go with the tag before
//! them (the first tag for those at the start); the bytes between frames stay with the frame
//! before them, so the chunks together are the file byte for byte. Files merged in one replay
//! must share the time scale (GPS time), e.g. a receiver's UBX or NMEA log and a VectorNav
//! log converted from a sensor CSV with GPS times.

use std::fs::File;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant, SystemTime};

use anyhow::Context;
use sextant_io::export::time::GPS_EPOCH_UNIX_S;
use sextant_io::nmea::{Date, Sentence};
use sextant_io::serial::{RawReplay, RAW_MAGIC};
use sextant_io::stream::{decode, Message, Splitter};
use sextant_io::ubx::UbxMessage;
use sextant_io::whole_file;

use super::fix::{nav_pvt_fix, nmea_time_s};
use super::queue::Feed;
use super::{Chunk, Event};

/// A chunk of a replay: its host stamp (s) and bytes.
pub type Stamped = (f64, Vec<u8>);

/// A chunk source of a replay, in stamp order; an item is an error when the file cannot be
/// read further (a corrupt or truncated recording).
type Chunks = Box<dyn Iterator<Item = anyhow::Result<Stamped>> + Send>;

/// Fails on a path that cannot be played: a directory, or an empty file.
pub fn check_input_file(path: &Path) -> anyhow::Result<()> {
    let meta = std::fs::metadata(path).with_context(|| format!("opening {}", path.display()))?;
    if meta.is_dir() {
        anyhow::bail!("{}: is a directory, not a device log", path.display());
    }
    if meta.len() == 0 {
        anyhow::bail!("{}: empty file, nothing to play", path.display());
    }
    Ok(())
}

/// The chunks of a `RawRecorder` log, each error naming the file.
fn recording_chunks(path: &Path) -> anyhow::Result<Chunks> {
    let mut log =
        RawReplay::new(File::open(path).with_context(|| format!("opening {}", path.display()))?)
            .with_context(|| format!("reading recording {}", path.display()))?;
    let name = path.display().to_string();
    let mut failed = false;
    Ok(Box::new(std::iter::from_fn(move || {
        if failed {
            return None;
        }
        let mut b = vec![];
        match log.next_chunk(&mut b) {
            Ok(Some(t)) => Some(Ok((t, b))),
            Ok(None) => None,
            Err(e) => {
                failed = true;
                Some(Err(
                    anyhow::Error::new(e).context(format!("reading recording {name}"))
                ))
            }
        }
    })))
}

/// Whether `path` is a `RawRecorder` log.
pub fn is_recording(path: &Path) -> anyhow::Result<bool> {
    let mut f = File::open(path).with_context(|| format!("opening {}", path.display()))?;
    let mut magic = [0u8; 8];
    Ok(f.read_exact(&mut magic).is_ok() && &magic == RAW_MAGIC)
}

fn chunks_of(path: &Path) -> anyhow::Result<Chunks> {
    check_input_file(path)?;
    if is_recording(path)? {
        recording_chunks(path)
    } else {
        let Some(chunks) = timed_chunks(path)? else {
            anyhow::bail!(
                "{}: no time tag to replay it by (NMEA GGA/RMC/ZDA time, UBX NAV-PVT with valid UTC, VectorNav binary time); play it with -i file: (as fast as read)",
                path.display()
            );
        };
        Ok(Box::new(chunks.into_iter().map(Ok)))
    }
}

/// The first NMEA date of a stream.
fn first_date(data: &[u8]) -> Option<Date> {
    let mut s = Splitter::new();
    s.push(data);
    s.finish();
    while let Some(f) = s.next_frame() {
        if let Ok(Message::Nmea(n)) = decode(&f) {
            match n.sentence {
                Sentence::Rmc(r) if r.date.is_some() => return r.date,
                Sentence::Zda(z) if z.date.is_some() => return z.date,
                _ => {}
            }
        }
    }
    None
}

/// The time tag of a decoded frame (see the module documentation); `date` is the current NMEA
/// date, updated by RMC and ZDA.
fn time_tag(msg: &Message, date: &mut Option<Date>) -> Option<f64> {
    match msg {
        Message::Nmea(n) => {
            let time = match &n.sentence {
                Sentence::Rmc(r) => {
                    *date = r.date.or(*date);
                    r.time
                }
                Sentence::Zda(z) => {
                    *date = z.date.or(*date);
                    z.time
                }
                Sentence::Gga(g) => g.time,
                Sentence::Gst(g) => g.time,
                _ => None,
            }?;
            Some(nmea_time_s(*date, time))
        }
        Message::Ubx(UbxMessage::NavPvt(p)) if p.utc_valid() => nav_pvt_fix(p).map(|f| f.point.t_s),
        Message::VnBinary(p) => {
            let gps = p.common.time_gps_ns.or(p.time.time_gps_ns);
            let startup = p.common.time_startup_ns.or(p.time.time_startup_ns);
            gps.map(|ns| GPS_EPOCH_UNIX_S + ns as f64 * 1e-9)
                .or(startup.map(|ns| ns as f64 * 1e-9))
        }
        _ => None,
    }
}

/// The whole plain device file `path`, at most [`whole_file::MAX_REPLAY_BYTES`].
fn read_device_file(path: &Path) -> anyhow::Result<Vec<u8>> {
    whole_file::read(path, whole_file::MAX_REPLAY_BYTES, "device file to replay")
        .with_context(|| format!("reading {}", path.display()))
}

/// A plain device file as chunks stamped by its time tags (see the module documentation), or
/// `None` when it has no time tag at all. The file is read into memory.
pub fn timed_chunks(path: &Path) -> anyhow::Result<Option<Vec<Stamped>>> {
    let data = read_device_file(path)?;
    let mut date = first_date(&data);
    let mut s = Splitter::new();
    s.push(&data);
    s.finish();
    // (start offset, tag) of each group of frames with one tag.
    let mut groups: Vec<(usize, Option<f64>)> = vec![(0, None)];
    while let Some(f) = s.next_frame() {
        let Some(tag) = decode(&f).ok().and_then(|m| time_tag(&m, &mut date)) else {
            continue;
        };
        let Some(last) = groups.last_mut() else {
            continue;
        };
        match last.1 {
            None => last.1 = Some(tag),
            Some(t) if t == tag => {}
            Some(_) => groups.push((f.offset as usize, Some(tag))),
        }
    }
    let Some(first_tag) = groups.iter().find_map(|g| g.1) else {
        return Ok(None);
    };
    let mut out = Vec::with_capacity(groups.len());
    for (k, (start, tag)) in groups.iter().enumerate() {
        let end = groups.get(k + 1).map_or(data.len(), |g| g.0);
        out.push((tag.unwrap_or(first_tag), data[*start..end].to_vec()));
    }
    Ok(Some(out))
}

/// Sleeps until `t_s` (a stamp of the file) is due at `speed` times its recorded pace
/// (`t0_s` the first stamp, played at `start`).
fn wait_due(start: Instant, t0_s: f64, t_s: f64, speed: f64) {
    let due = Duration::from_secs_f64(((t_s - t0_s) / speed).max(0.0));
    if let Some(wait) = due.checked_sub(start.elapsed()) {
        std::thread::sleep(wait);
    }
}

/// Starts the thread replaying `paths` merged by their stamps (the recorded host stamps of
/// `--record` logs, the time tags of plain files), each chunk carrying its stamp: as fast as
/// the pipeline takes them, or at `speed` times their recorded pace. A read error of a file
/// ends the run with that error ([`Event::Failed`]).
pub fn spawn_replay(paths: &[PathBuf], feed: Feed, speed: Option<f64>) -> anyhow::Result<()> {
    if let Some(x) = speed {
        anyhow::ensure!(
            x.is_finite() && x > 0.0,
            "replay speed {x}: expected a positive factor of the recorded pace"
        );
    }
    let mut logs = paths
        .iter()
        .map(|p| chunks_of(p))
        .collect::<anyhow::Result<Vec<_>>>()?;
    std::thread::spawn(move || {
        let start = Instant::now();
        let mut t0 = None;
        let mut heads: Vec<Option<anyhow::Result<Stamped>>> =
            logs.iter_mut().map(|l| l.next()).collect();
        loop {
            if let Some(e) = heads.iter_mut().find_map(|h| match h {
                Some(Err(_)) => h.take().and_then(Result::err),
                _ => None,
            }) {
                feed.send(Event::Failed(format!("{e:#}")));
                return;
            }
            let next = heads
                .iter()
                .enumerate()
                .filter_map(|(i, h)| match h {
                    Some(Ok((t, _))) => Some((i, *t)),
                    _ => None,
                })
                .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
            let Some((i, _)) = next else { break };
            let Some(Ok((t, bytes))) = heads[i].take() else {
                break;
            };
            if let Some(x) = speed {
                wait_due(start, *t0.get_or_insert(t), t, x);
            }
            let chunk = Chunk {
                source: i,
                bytes,
                host_s: Some(t),
                arrived: SystemTime::now(),
            };
            if !feed.send(Event::Data(chunk)) {
                return;
            }
            heads[i] = logs[i].next();
        }
        for _ in 0..heads.len() {
            feed.send(Event::Done);
        }
    });
    Ok(())
}

/// Starts input `source` playing file `path` (`-i file:`): a `--record` log at its recorded
/// pace, stamped on receipt like a live device; a plain device file as fast as the pipeline
/// takes it, each epoch stamped by its own time tags, or stamped on receipt when it has none
/// (untimed VectorNav ASCII). A directory, an empty file or a read error fails the run.
pub fn spawn_file_input(source: usize, path: &Path, feed: Feed) -> anyhow::Result<()> {
    check_input_file(path)?;
    if is_recording(path)? {
        let mut chunks = recording_chunks(path)?;
        std::thread::spawn(move || {
            let start = Instant::now();
            let mut t0 = None;
            for c in chunks.by_ref() {
                let (t, bytes) = match c {
                    Ok(c) => c,
                    Err(e) => {
                        feed.send(Event::Failed(format!("{e:#}")));
                        return;
                    }
                };
                wait_due(start, *t0.get_or_insert(t), t, 1.0);
                let chunk = Chunk {
                    source,
                    bytes,
                    host_s: None,
                    arrived: SystemTime::now(),
                };
                if !feed.send(Event::Data(chunk)) {
                    return;
                }
            }
            feed.send(Event::Done);
        });
        return Ok(());
    }
    let chunks = match timed_chunks(path)? {
        Some(chunks) => chunks.into_iter().map(|(t, b)| (Some(t), b)).collect(),
        None => {
            let data = read_device_file(path)?;
            data.chunks(4096)
                .map(|b| (None, b.to_vec()))
                .collect::<Vec<_>>()
        }
    };
    std::thread::spawn(move || {
        for (host_s, bytes) in chunks {
            let chunk = Chunk {
                source,
                bytes,
                host_s,
                arrived: SystemTime::now(),
            };
            if !feed.send(Event::Data(chunk)) {
                return;
            }
        }
        feed.send(Event::Done);
    });
    Ok(())
}
