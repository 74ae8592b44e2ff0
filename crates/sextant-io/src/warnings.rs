//! Warnings of the readers: problems that do not stop a read but must not pass silently (a
//! cut last line that was dropped). A program installs a handler once with [`set_handler`]
//! (the command-line tool prints them); without one they are kept until [`take`] (or
//! [`take_matching`]) collects them. A handler gets each distinct message once: a file that a
//! run reads twice (a pre-pass such as the IMU–GNSS time-offset estimate, then the run) warns
//! about it once.

use std::collections::BTreeSet;
use std::hash::{DefaultHasher, Hash, Hasher};
use std::sync::{Mutex, OnceLock};

static HANDLER: OnceLock<fn(&str)> = OnceLock::new();
static KEPT: Mutex<Vec<String>> = Mutex::new(Vec::new());
/// Hashes of the messages sent to the handler, up to [`MAX_REMEMBERED`].
static SENT: Mutex<BTreeSet<u64>> = Mutex::new(BTreeSet::new());
/// Past this many distinct messages, repeats are sent again rather than remembered (a bound
/// on the memory of a long `live` run).
const MAX_REMEMBERED: usize = 4096;

/// Sends every later warning to `handler`. Only the first call has an effect (a program has
/// one place where warnings go); returns whether this call installed it.
pub fn set_handler(handler: fn(&str)) -> bool {
    HANDLER.set(handler).is_ok()
}

/// Reports `message`: to the handler, or kept for [`take`].
pub(crate) fn warn(message: String) {
    match HANDLER.get() {
        Some(handler) => {
            if first_time(&message) {
                handler(&message)
            }
        }
        None => KEPT.lock().unwrap_or_else(|e| e.into_inner()).push(message),
    }
}

/// Whether `message` has not been sent to the handler before (always, once
/// [`MAX_REMEMBERED`] messages are remembered).
fn first_time(message: &str) -> bool {
    let mut hasher = DefaultHasher::new();
    message.hash(&mut hasher);
    let mut sent = SENT.lock().unwrap_or_else(|e| e.into_inner());
    sent.len() >= MAX_REMEMBERED || sent.insert(hasher.finish())
}

/// The warnings kept so far (none when a handler is installed), oldest first; they are removed.
pub fn take() -> Vec<String> {
    std::mem::take(&mut *KEPT.lock().unwrap_or_else(|e| e.into_inner()))
}

/// Like [`take`], for the warnings that contain `text` only (e.g. one file's name); the others
/// stay kept.
pub fn take_matching(text: &str) -> Vec<String> {
    let mut kept = KEPT.lock().unwrap_or_else(|e| e.into_inner());
    let (matching, rest) = kept.drain(..).partition(|w: &String| w.contains(text));
    *kept = rest;
    matching
}

#[cfg(test)]
mod tests {
    use super::first_time;

    #[test]
    fn a_repeated_message_is_sent_once_and_a_new_one_is_sent() {
        assert!(first_time("warnings test: a.csv: 1 bad row skipped"));
        assert!(!first_time("warnings test: a.csv: 1 bad row skipped"));
        assert!(first_time("warnings test: b.csv: 1 bad row skipped"));
    }
}
