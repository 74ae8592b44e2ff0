//! u-blox UBX protocol: frames `0xB5 0x62 class id len(u16 LE) payload ck_a ck_b` with the
//! 8-bit Fletcher checksum over class … payload (u-blox interface description, "UBX checksum").
//!
//! Decoded messages keep the wire's integers and scalings (named with their units, e.g.
//! `lat_1e7_deg`, `height_mm`) so decoding and re-encoding is bit-exact; accessor methods give
//! SI values. Decoded: NAV-PVT, NAV-ATT, NAV-SAT, RXM-RAWX, ESF-MEAS, and the jamming monitors
//! MON-HW and MON-RF ([`MonHw`], [`MonRf`]); anything else is
//! [`UbxMessage::Other`]. Splitting a stream into frames is [`crate::stream`]'s job.
//! RXM-SFRBX navigation data become ephemerides in [`NavDecoder`]; a whole log is read as
//! observation epochs by [`UbxObsReader`].

mod bits;
mod inav;
mod lnav;
mod messages;
mod mon;
mod obs;
mod sfrbx;

pub use messages::{
    EsfMeas, EsfMeasDatum, NavAtt, NavPvt, NavSat, NavSatSv, RawxMeas, RxmRawx, UbxMessage,
};
pub use mon::{JammingState, MonHw, MonRf, MonRfBlock};
pub use obs::{rinex_signal, satellite, UbxObsError, UbxObsReader};
pub use sfrbx::{NavCounters, NavDecoder, RxmSfrbx, SFRBX_CLASS_ID};

/// UBX sync bytes.
pub const SYNC: [u8; 2] = [0xB5, 0x62];

/// Errors decoding UBX frames.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum UbxError {
    /// The frame does not start with `0xB5 0x62` or is shorter than 8 bytes.
    #[error("not a UBX frame: expected 0xB5 0x62 and at least 8 bytes, got {len} bytes")]
    NotUbx {
        /// Bytes given.
        len: usize,
    },
    /// Frame length disagrees with the length field.
    #[error("UBX frame of {have} bytes, its length field needs {need}")]
    Length {
        /// Bytes given.
        have: usize,
        /// Bytes announced.
        need: usize,
    },
    /// Checksum mismatch.
    #[error("UBX checksum mismatch: frame says {sent:02X?}, bytes give {computed:02X?}")]
    Checksum {
        /// Checksum in the frame.
        sent: [u8; 2],
        /// Checksum of its bytes.
        computed: [u8; 2],
    },
    /// A known message with a payload of the wrong size.
    #[error("UBX {name} payload of {have} bytes, expected {expected}")]
    PayloadSize {
        /// Message name.
        name: &'static str,
        /// Bytes given.
        have: usize,
        /// What was expected.
        expected: String,
    },
}

/// The 8-bit Fletcher checksum (ck_a, ck_b) of `bytes` (class, id, length and payload).
pub fn fletcher8(bytes: &[u8]) -> (u8, u8) {
    let (mut a, mut b) = (0u8, 0u8);
    for &x in bytes {
        a = a.wrapping_add(x);
        b = b.wrapping_add(a);
    }
    (a, b)
}

/// Checks a complete frame and returns (class, id, payload).
pub fn split_frame(frame: &[u8]) -> Result<(u8, u8, &[u8]), UbxError> {
    if frame.len() < 8 || frame[..2] != SYNC {
        return Err(UbxError::NotUbx { len: frame.len() });
    }
    let len = usize::from(u16::from_le_bytes([frame[4], frame[5]]));
    if frame.len() != len + 8 {
        return Err(UbxError::Length {
            have: frame.len(),
            need: len + 8,
        });
    }
    let (a, b) = fletcher8(&frame[2..6 + len]);
    let sent = [frame[6 + len], frame[7 + len]];
    if sent != [a, b] {
        return Err(UbxError::Checksum {
            sent,
            computed: [a, b],
        });
    }
    Ok((frame[2], frame[3], &frame[6..6 + len]))
}

/// Appends a frame with `class`, `id` and `payload` (at most 65535 bytes) to `out`.
pub fn write_frame(class: u8, id: u8, payload: &[u8], out: &mut Vec<u8>) -> Result<(), UbxError> {
    let len = u16::try_from(payload.len()).map_err(|_| UbxError::PayloadSize {
        name: "frame",
        have: payload.len(),
        expected: "at most 65535".into(),
    })?;
    let start = out.len();
    out.extend_from_slice(&SYNC);
    out.extend_from_slice(&[class, id]);
    out.extend_from_slice(&len.to_le_bytes());
    out.extend_from_slice(payload);
    let (a, b) = fletcher8(&out[start + 2..]);
    out.extend_from_slice(&[a, b]);
    Ok(())
}
