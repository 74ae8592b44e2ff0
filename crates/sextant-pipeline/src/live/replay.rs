//! Replay of recorded logs: the chunks of several `RawRecorder` logs merged by their shared
//! host stamps and sent, each with its recorded stamp, as fast as the pipeline takes them.

use std::fs::File;
use std::path::PathBuf;
use std::sync::mpsc;

use anyhow::Context;
use sextant_io::serial::RawReplay;

use super::{Chunk, Event};

/// Starts the thread replaying recorded logs as fast as possible, merged by their shared
/// host stamps, each chunk carrying its recorded stamp.
pub fn spawn_replay(paths: &[PathBuf], tx: mpsc::Sender<Event>) -> anyhow::Result<()> {
    let mut logs = vec![];
    for p in paths {
        logs.push(RawReplay::new(
            File::open(p).with_context(|| format!("opening {}", p.display()))?,
        )?);
    }
    std::thread::spawn(move || {
        let mut heads: Vec<Option<(f64, Vec<u8>)>> = logs
            .iter_mut()
            .map(|l| {
                let mut b = vec![];
                l.next_chunk(&mut b).ok().flatten().map(|t| (t, b))
            })
            .collect();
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
            let mut b = vec![];
            heads[i] = logs[i].next_chunk(&mut b).ok().flatten().map(|t| (t, b));
        }
        for _ in 0..heads.len() {
            let _ = tx.send(Event::Done);
        }
    });
    Ok(())
}
