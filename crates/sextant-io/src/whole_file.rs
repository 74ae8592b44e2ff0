//! The size policy of every reader that takes a whole file into memory (configurations,
//! GPX/KML/GeoJSON tracks, replayed device files): each kind of file has a cap, and a larger
//! file stops the read with an error naming the cap instead of exhausting memory. The cap is
//! checked on the file's size before anything is read and again while reading, so that a file
//! without a known size (a pipe, `/dev/zero`, a file still growing) costs at most the cap.

use std::fs::File;
use std::io::{self, Read};
use std::path::Path;

/// The largest configuration file (TOML, YAML, a JSON summary, a motion definition), bytes:
/// real ones are a few kilobytes.
pub const MAX_CONFIG_BYTES: u64 = 16 << 20;

/// The largest GPX, KML or GeoJSON track, bytes: some ten million points.
pub const MAX_TRACK_BYTES: u64 = 256 << 20;

/// The largest plain device file `live --replay` plays, bytes (hours of a serial device at
/// 921 600 baud; recordings in Sextant's own format are streamed and have no cap).
pub const MAX_REPLAY_BYTES: u64 = 512 << 20;

/// The whole content of `path`, or an error of kind [`io::ErrorKind::FileTooLarge`] when it
/// holds more than `cap_bytes`; `what` names the kind of file in that error ("configuration").
pub fn read(path: &Path, cap_bytes: u64, what: &str) -> io::Result<Vec<u8>> {
    let file = File::open(path)?;
    let size = file.metadata().map_or(0, |m| m.len());
    if size > cap_bytes {
        return Err(too_large(Some(size), cap_bytes, what));
    }
    let mut data = Vec::with_capacity(size as usize);
    file.take(cap_bytes.saturating_add(1))
        .read_to_end(&mut data)?;
    if data.len() as u64 > cap_bytes {
        return Err(too_large(None, cap_bytes, what));
    }
    Ok(data)
}

/// [`read`] for a text file: invalid UTF-8 is an [`io::ErrorKind::InvalidData`] error.
pub fn read_text(path: &Path, cap_bytes: u64, what: &str) -> io::Result<String> {
    String::from_utf8(read(path, cap_bytes, what)?).map_err(|e| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        )
    })
}

/// The error for a file of `size` bytes (`None`: not known, the read stopped at the cap).
fn too_large(size: Option<u64>, cap_bytes: u64, what: &str) -> io::Error {
    let holds = size.map_or(String::new(), |s| format!("{s} bytes, "));
    io::Error::new(
        io::ErrorKind::FileTooLarge,
        format!(
            "the file holds {holds}more than the {cap_bytes} bytes ({} MiB) a {what} may have \
             (it is read whole into memory); is this the right file?",
            cap_bytes >> 20
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_over_the_cap_is_an_error_naming_the_cap() {
        let dir = std::env::temp_dir().join(format!("sextant-whole-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let small = dir.join("small.toml");
        std::fs::write(&small, "a = 1\n").unwrap();
        assert_eq!(read_text(&small, 6, "configuration").unwrap(), "a = 1\n");
        let e = read_text(&small, 5, "configuration").unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::FileTooLarge);
        assert!(e.to_string().contains("more than the 5 bytes"), "{e}");
        // A sparse file of 2 GiB: refused from its size, nothing read.
        let big = dir.join("big.gpx");
        File::create(&big).unwrap().set_len(2 << 30).unwrap();
        let e = read(&big, MAX_TRACK_BYTES, "track").unwrap_err();
        assert!(
            e.to_string()
                .contains("2147483648 bytes, more than the 268435456 bytes (256 MiB) a track"),
            "{e}"
        );
        std::fs::write(&small, b"a = \xff\n").unwrap();
        assert_eq!(
            read_text(&small, 100, "configuration").unwrap_err().kind(),
            io::ErrorKind::InvalidData
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A file without a size (`/dev/zero` reports 0 bytes) is read up to the cap only.
    #[cfg(target_os = "linux")]
    #[test]
    fn an_endless_file_stops_at_the_cap() {
        let e = read(Path::new("/dev/zero"), 1 << 20, "configuration").unwrap_err();
        assert!(
            e.to_string()
                .contains("holds more than the 1048576 bytes (1 MiB)"),
            "{e}"
        );
    }
}
