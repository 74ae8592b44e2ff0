//! The receiver's jamming and RF monitors (u-blox interface description, UBX-MON-HW and
//! UBX-MON-RF): the AGC count, the noise level, the continuous-wave jamming indicator and the
//! receiver's own jamming state.
//!
//! Under broadband jamming the noise power in the band rises: the automatic gain control turns
//! its gain down (`agcCnt` falls), the noise level `noisePerMS` rises and the receiver flags
//! `jammingState` warning (2) or critical (3); `jamInd` (0 … 255) measures narrow-band
//! (continuous-wave) interference. MON-HW reports one RF path (older receivers), MON-RF one
//! block per RF path (F9 generation). Every field is kept as on the wire, so decoding and
//! re-encoding is bit-exact.

use sextant::fusion::ins::RfIndicators;

use super::messages::{size_err, Rd};
use super::UbxError;

/// The receiver's jamming state (2 bits of MON-HW `flags` and of each MON-RF block's `flags`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JammingState {
    /// 0: unknown, or the monitor is disabled.
    Unknown,
    /// 1: no significant jamming.
    Ok,
    /// 2: interference visible, fix still OK.
    Warning,
    /// 3: interference visible, no fix.
    Critical,
}

impl JammingState {
    /// The state of the two-bit field `bits` (only its low two bits count).
    pub fn from_bits(bits: u8) -> Self {
        match bits & 0b11 {
            0 => Self::Unknown,
            1 => Self::Ok,
            2 => Self::Warning,
            _ => Self::Critical,
        }
    }

    /// Whether the receiver reports interference (warning or critical).
    pub fn jammed(self) -> bool {
        matches!(self, Self::Warning | Self::Critical)
    }
}

/// MON-HW (0x0A 0x09, 60 bytes): hardware status of the RF path.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct MonHw {
    /// Mask of the pins set as peripheral / PIO.
    pub pin_sel: u32,
    /// Mask of the pins set as bank A / B.
    pub pin_bank: u32,
    /// Mask of the pins set as input / output.
    pub pin_dir: u32,
    /// Mask of the pins' values.
    pub pin_val: u32,
    /// Noise level as measured by the GPS core.
    pub noise_per_ms: u16,
    /// AGC monitor count (0 … 8191: the gain of the RF front end).
    pub agc_cnt: u16,
    /// Antenna supervisor state (0 init, 1 don't know, 2 OK, 3 short, 4 open).
    pub a_status: u8,
    /// Antenna power (0 off, 1 on, 2 don't know).
    pub a_power: u8,
    /// Flags: bit 0 rtcCalib, bit 1 safeBoot, bits 2–3 jammingState, bit 4 xtalAbsent.
    pub flags: u8,
    /// Reserved.
    pub reserved0: u8,
    /// Mask of the pins used by the virtual pin manager.
    pub used_mask: u32,
    /// Virtual pin mapping.
    pub vp: [u8; 17],
    /// CW jamming indicator (0 none … 255 strong).
    pub jam_ind: u8,
    /// Reserved.
    pub reserved1: [u8; 2],
    /// Mask of the pins' interrupt status.
    pub pin_irq: u32,
    /// Mask of the pins' pull-high resistors.
    pub pull_h: u32,
    /// Mask of the pins' pull-low resistors.
    pub pull_l: u32,
}

/// MON-HW payload size, bytes.
const MON_HW_LEN: usize = 60;

impl MonHw {
    /// The receiver's jamming state (`flags` bits 2–3).
    pub fn jamming_state(&self) -> JammingState {
        JammingState::from_bits(self.flags >> 2)
    }

    /// The indicators as the jamming monitor takes them (a jamming state `Unknown`, the
    /// receiver's monitor disabled, counts as not jammed).
    pub fn rf_indicators(&self) -> RfIndicators {
        RfIndicators {
            noise_per_ms: Some(f64::from(self.noise_per_ms)),
            agc_cnt: Some(f64::from(self.agc_cnt)),
            jam_ind: Some(f64::from(self.jam_ind)),
            receiver_jammed: self.jamming_state().jammed(),
        }
    }

    pub(super) fn parse(p: &[u8]) -> Result<Self, UbxError> {
        if p.len() != MON_HW_LEN {
            return Err(size_err("MON-HW", p.len(), "60"));
        }
        let mut r = Rd::new(p);
        Ok(MonHw {
            pin_sel: r.u32(),
            pin_bank: r.u32(),
            pin_dir: r.u32(),
            pin_val: r.u32(),
            noise_per_ms: r.u16(),
            agc_cnt: r.u16(),
            a_status: r.u8(),
            a_power: r.u8(),
            flags: r.u8(),
            reserved0: r.u8(),
            used_mask: r.u32(),
            vp: r.take(),
            jam_ind: r.u8(),
            reserved1: r.take(),
            pin_irq: r.u32(),
            pull_h: r.u32(),
            pull_l: r.u32(),
        })
    }

    pub(super) fn encode(&self, o: &mut Vec<u8>) {
        for m in [self.pin_sel, self.pin_bank, self.pin_dir, self.pin_val] {
            o.extend_from_slice(&m.to_le_bytes());
        }
        o.extend_from_slice(&self.noise_per_ms.to_le_bytes());
        o.extend_from_slice(&self.agc_cnt.to_le_bytes());
        o.extend_from_slice(&[self.a_status, self.a_power, self.flags, self.reserved0]);
        o.extend_from_slice(&self.used_mask.to_le_bytes());
        o.extend_from_slice(&self.vp);
        o.push(self.jam_ind);
        o.extend_from_slice(&self.reserved1);
        for m in [self.pin_irq, self.pull_h, self.pull_l] {
            o.extend_from_slice(&m.to_le_bytes());
        }
    }
}

/// One RF block of MON-RF (24 bytes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct MonRfBlock {
    /// RF block id (0 L1, 1 L2/L5).
    pub block_id: u8,
    /// Flags: bits 0–1 jammingState.
    pub flags: u8,
    /// Antenna supervisor state (0 init, 1 don't know, 2 OK, 3 short, 4 open).
    pub ant_status: u8,
    /// Antenna power (0 off, 1 on, 2 don't know).
    pub ant_power: u8,
    /// POST status word.
    pub post_status: u32,
    /// Reserved.
    pub reserved1: [u8; 4],
    /// Noise level as measured by the GPS core.
    pub noise_per_ms: u16,
    /// AGC monitor count (0 … 8191).
    pub agc_cnt: u16,
    /// CW jamming indicator (0 none … 255 strong).
    pub jam_ind: u8,
    /// Imbalance of the I part of the complex signal (−128 … 127).
    pub ofs_i: i8,
    /// Magnitude of the I part (0 … 255).
    pub mag_i: u8,
    /// Imbalance of the Q part (−128 … 127).
    pub ofs_q: i8,
    /// Magnitude of the Q part (0 … 255).
    pub mag_q: u8,
    /// Reserved.
    pub reserved2: [u8; 3],
}

impl MonRfBlock {
    /// The receiver's jamming state of this block (`flags` bits 0–1).
    pub fn jamming_state(&self) -> JammingState {
        JammingState::from_bits(self.flags)
    }
}

/// MON-RF (0x0A 0x38, 4 + 24 × nBlocks bytes): RF information per RF block.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct MonRf {
    /// Message version (0).
    pub version: u8,
    /// Byte 2 (reserved in version 0; newer firmware puts the message source there) and the
    /// reserved byte 3.
    pub reserved0: [u8; 2],
    /// The RF blocks.
    pub blocks: Vec<MonRfBlock>,
}

impl MonRf {
    /// The indicators as the jamming monitor takes them: jammed when any RF block's state says
    /// so; the noise level, AGC count and CW indicator of the first block (L1, the path MON-HW
    /// describes), so that the running levels follow one path. `None` without blocks.
    pub fn rf_indicators(&self) -> Option<RfIndicators> {
        let first = self.blocks.first()?;
        Some(RfIndicators {
            noise_per_ms: Some(f64::from(first.noise_per_ms)),
            agc_cnt: Some(f64::from(first.agc_cnt)),
            jam_ind: Some(f64::from(first.jam_ind)),
            receiver_jammed: self.blocks.iter().any(|b| b.jamming_state().jammed()),
        })
    }

    pub(super) fn parse(p: &[u8]) -> Result<Self, UbxError> {
        let n = usize::from(*p.get(1).unwrap_or(&0));
        if p.len() < 4 || p.len() != 4 + 24 * n {
            return Err(size_err("MON-RF", p.len(), "4 + 24 × nBlocks"));
        }
        let mut r = Rd::new(p);
        let version = r.u8();
        let _ = r.u8();
        let reserved0 = r.take();
        let blocks = (0..n)
            .map(|_| MonRfBlock {
                block_id: r.u8(),
                flags: r.u8(),
                ant_status: r.u8(),
                ant_power: r.u8(),
                post_status: r.u32(),
                reserved1: r.take(),
                noise_per_ms: r.u16(),
                agc_cnt: r.u16(),
                jam_ind: r.u8(),
                ofs_i: r.i8(),
                mag_i: r.u8(),
                ofs_q: r.i8(),
                mag_q: r.u8(),
                reserved2: r.take(),
            })
            .collect();
        Ok(MonRf {
            version,
            reserved0,
            blocks,
        })
    }

    pub(super) fn encode(&self, o: &mut Vec<u8>) -> Result<(), UbxError> {
        let n = u8::try_from(self.blocks.len())
            .map_err(|_| size_err("MON-RF", self.blocks.len(), "at most 255 blocks"))?;
        o.extend_from_slice(&[self.version, n]);
        o.extend_from_slice(&self.reserved0);
        for b in &self.blocks {
            o.extend_from_slice(&[b.block_id, b.flags, b.ant_status, b.ant_power]);
            o.extend_from_slice(&b.post_status.to_le_bytes());
            o.extend_from_slice(&b.reserved1);
            o.extend_from_slice(&b.noise_per_ms.to_le_bytes());
            o.extend_from_slice(&b.agc_cnt.to_le_bytes());
            o.extend_from_slice(&[b.jam_ind, b.ofs_i as u8, b.mag_i, b.ofs_q as u8, b.mag_q]);
            o.extend_from_slice(&b.reserved2);
        }
        Ok(())
    }
}
