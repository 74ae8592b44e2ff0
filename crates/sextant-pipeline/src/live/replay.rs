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
use std::sync::mpsc;

use anyhow::Context;
use sextant_io::export::time::GPS_EPOCH_UNIX_S;
use sextant_io::nmea::{Date, Sentence};
use sextant_io::serial::{RawReplay, RAW_MAGIC};
use sextant_io::stream::{decode, Message, Splitter};
use sextant_io::ubx::UbxMessage;

use super::fix::{nav_pvt_fix, nmea_time_s};
use super::{Chunk, Event};

/// A chunk of a replay: its host stamp (s) and bytes.
pub type Stamped = (f64, Vec<u8>);

/// A chunk source of a replay, in stamp order.
type Chunks = Box<dyn Iterator<Item = Stamped> + Send>;

/// Whether `path` is a `RawRecorder` log.
pub fn is_recording(path: &Path) -> anyhow::Result<bool> {
    let mut f = File::open(path).with_context(|| format!("opening {}", path.display()))?;
    let mut magic = [0u8; 8];
    Ok(f.read_exact(&mut magic).is_ok() && &magic == RAW_MAGIC)
}

fn chunks_of(path: &Path) -> anyhow::Result<Chunks> {
    if is_recording(path)? {
        let mut log = RawReplay::new(
            File::open(path).with_context(|| format!("opening {}", path.display()))?,
        )?;
        Ok(Box::new(std::iter::from_fn(move || {
            let mut b = vec![];
            log.next_chunk(&mut b).ok().flatten().map(|t| (t, b))
        })))
    } else {
        let Some(chunks) = timed_chunks(path)? else {
            anyhow::bail!(
                "{}: no time tag to replay it by (NMEA GGA/RMC/ZDA time, UBX NAV-PVT with valid UTC, VectorNav binary time); play it with -i file: (as fast as read)",
                path.display()
            );
        };
        Ok(Box::new(chunks.into_iter()))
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

/// A plain device file as chunks stamped by its time tags (see the module documentation), or
/// `None` when it has no time tag at all. The file is read into memory.
pub fn timed_chunks(path: &Path) -> anyhow::Result<Option<Vec<Stamped>>> {
    let mut data = vec![];
    File::open(path)
        .and_then(|mut f| f.read_to_end(&mut data))
        .with_context(|| format!("reading {}", path.display()))?;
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

/// Starts the thread replaying `paths` as fast as possible, merged by their stamps (the
/// recorded host stamps of `--record` logs, the time tags of plain files), each chunk carrying
/// its stamp.
pub fn spawn_replay(paths: &[PathBuf], tx: mpsc::Sender<Event>) -> anyhow::Result<()> {
    let mut logs = paths
        .iter()
        .map(|p| chunks_of(p))
        .collect::<anyhow::Result<Vec<_>>>()?;
    std::thread::spawn(move || {
        let mut heads: Vec<Option<Stamped>> = logs.iter_mut().map(|l| l.next()).collect();
        loop {
            let next = heads
                .iter()
                .enumerate()
                .filter_map(|(i, h)| h.as_ref().map(|(t, _)| (i, *t)))
                .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
            let Some((i, _)) = next else { break };
            let Some((t, bytes)) = heads[i].take() else {
                break;
            };
            if tx
                .send(Event::Data(Chunk {
                    source: i,
                    bytes,
                    host_s: Some(t),
                }))
                .is_err()
            {
                return;
            }
            heads[i] = logs[i].next();
        }
        for _ in 0..heads.len() {
            let _ = tx.send(Event::Done);
        }
    });
    Ok(())
}
