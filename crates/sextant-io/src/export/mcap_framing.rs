//! A check of an MCAP stream's record framing before the `mcap` crate reads it: every record's
//! length within [`MAX_RECORD_BYTES`], and inside each uncompressed chunk, every record within
//! the chunk. (`mcap` 0.26 subtracts an inner record's length from the chunk's remaining bytes
//! without a check: with overflow checks it panics, without them it reads past the chunk.)
//!
//! The MCAP format: an 8-byte magic, then records of an opcode byte, a little-endian `u64`
//! length and that many bytes, up to the footer record (opcode 0x02) and a closing magic. A
//! chunk record (0x06) holds its message start and end times (`u64` each), uncompressed size
//! (`u64`), uncompressed CRC (`u32`), compression name (`u32` length and bytes) and its
//! records (`u64` length and bytes). The adapter passes the bytes through unchanged, one record
//! at a time; memory holds one record.

use std::io::{self, Read};

use super::mcap_read::MAX_RECORD_BYTES;

/// Opcode of the footer record, after which only the closing magic follows.
const FOOTER: u8 = 0x02;
/// Opcode of a chunk record.
const CHUNK: u8 = 0x06;
/// Bytes of a record's opcode and length.
const RECORD_HEADER: usize = 9;
/// Bytes of the magic that opens (and closes) the file.
const MAGIC: usize = 8;

/// Where the adapter is in the stream.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Part {
    /// The opening magic, not read yet.
    Magic,
    /// Records.
    Records,
    /// After the footer or a cut record (which the crate reports itself): bytes pass through
    /// unchecked.
    Rest,
}

/// Reads `src` and passes its bytes on once each record's framing has been checked.
pub(crate) struct CheckedFraming<R: Read> {
    src: R,
    part: Part,
    /// The bytes checked and not handed out yet, from `next`.
    buf: Vec<u8>,
    next: usize,
    /// Offset of `buf`'s first byte in the file (for errors).
    offset: u64,
}

impl<R: Read> CheckedFraming<R> {
    pub(crate) fn new(src: R) -> Self {
        CheckedFraming {
            src,
            part: Part::Magic,
            buf: Vec::new(),
            next: 0,
            offset: 0,
        }
    }

    /// Reads up to `n` more bytes onto `buf`; returns how many came (fewer at the end).
    fn fill(&mut self, n: usize) -> io::Result<usize> {
        let start = self.buf.len();
        let got = (&mut self.src).take(n as u64).read_to_end(&mut self.buf)?;
        debug_assert_eq!(self.buf.len(), start + got);
        Ok(got)
    }

    /// Loads the next checked unit (the magic or one record) into `buf`.
    fn load(&mut self) -> io::Result<()> {
        self.offset += self.buf.len() as u64;
        self.buf.clear();
        self.next = 0;
        match self.part {
            Part::Magic => {
                self.fill(MAGIC)?;
                self.part = Part::Records;
            }
            Part::Records => {
                if self.fill(RECORD_HEADER)? < RECORD_HEADER {
                    self.part = Part::Rest;
                    return Ok(());
                }
                let opcode = self.buf[0];
                let len =
                    u64::from_le_bytes(self.buf[1..RECORD_HEADER].try_into().unwrap_or([0; 8]));
                if len > MAX_RECORD_BYTES as u64 {
                    return Err(self.invalid(format!(
                        "record 0x{opcode:02x} claims {len} bytes, more than the limit of {MAX_RECORD_BYTES}"
                    )));
                }
                let len = len as usize;
                let cut = self.fill(len)? < len;
                if opcode == CHUNK {
                    self.check_chunk(&self.buf[RECORD_HEADER..])?;
                }
                if cut || opcode == FOOTER {
                    // A cut record (the crate names the truncation) or the closing magic.
                    self.part = Part::Rest;
                }
            }
            Part::Rest => {
                self.fill(64 << 10)?;
            }
        }
        Ok(())
    }

    /// Checks that the records of an uncompressed chunk (its content `c`) lie within it.
    fn check_chunk(&self, c: &[u8]) -> io::Result<()> {
        let u32_at = |at: usize| {
            c.get(at..at + 4)
                .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        };
        let u64_at = |at: usize| {
            c.get(at..at + 8)
                .and_then(|b| b.try_into().ok())
                .map(u64::from_le_bytes)
        };
        // Start and end time, uncompressed size and CRC: 28 bytes, then the compression name.
        let Some(name_len) = u32_at(28) else {
            return Ok(()); // a short chunk header: the crate reports it
        };
        let records_at = 32 + name_len as usize;
        let Some(records_len) = u64_at(records_at) else {
            return Ok(());
        };
        if name_len != 0 {
            return Ok(()); // compressed: the decompressed size is the crate's to check
        }
        // Against the declared length: a cut file's last record may be missing, but no record
        // may reach past the chunk.
        let records = c.get(records_at + 8..).unwrap_or_default();
        let mut at = 0u64;
        while at < records_len {
            let past = || {
                self.invalid(format!(
                    "the chunk's record at byte {at} of its {records_len} runs past the chunk's end"
                ))
            };
            if records_len - at < RECORD_HEADER as u64 {
                return Err(past());
            }
            let Some(inner_len) = usize::try_from(at)
                .ok()
                .and_then(|a| records.get(a + 1..a + RECORD_HEADER))
                .and_then(|b| b.try_into().ok())
                .map(u64::from_le_bytes)
            else {
                break; // cut inside the chunk: the crate names the truncation
            };
            if inner_len > records_len - at - RECORD_HEADER as u64 {
                return Err(past());
            }
            at += RECORD_HEADER as u64 + inner_len;
        }
        Ok(())
    }

    fn invalid(&self, problem: String) -> io::Error {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!(
                "not a valid MCAP file: the record at byte {}: {problem}",
                self.offset
            ),
        )
    }
}

impl<R: Read> Read for CheckedFraming<R> {
    fn read(&mut self, out: &mut [u8]) -> io::Result<usize> {
        if self.next == self.buf.len() {
            self.load()?;
        }
        let n = out.len().min(self.buf.len() - self.next);
        out[..n].copy_from_slice(&self.buf[self.next..self.next + n]);
        self.next += n;
        Ok(n)
    }
}
