//! RXM-SFRBX (0x02 0x13): one broadcast navigation-data subframe or page as the receiver
//! demodulated it (u-blox F9/X20 interface descriptions, "UBX-RXM-SFRBX"), and
//! [`NavDecoder`], which gathers GPS LNAV subframes and Galileo I/NAV pages per satellite into
//! broadcast ephemerides (QZSS L1 C/A LNAV too), the Klobuchar coefficients and the leap seconds.
//!
//! Other signals' navigation data (GPS CNAV, Galileo F/NAV and E6, BeiDou, GLONASS, SBAS) are
//! counted and left alone.

use std::collections::BTreeMap;

use sextant::gnss::atmosphere::KlobucharParams;
use sextant::gnss::ephemeris::KeplerEphemeris;
use sextant::gnss::{Constellation, SatId};

use super::inav::{page_word, InavReject, InavSat};
use super::lnav::{subframe_bits, LnavOutput, LnavSat};
use super::UbxError;

/// RXM-SFRBX class and message identifiers.
pub const SFRBX_CLASS_ID: (u8, u8) = (0x02, 0x13);

/// RXM-SFRBX: the words of one subframe (GPS) or page (Galileo) of one signal.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct RxmSfrbx {
    /// GNSS identifier (0 GPS, 2 Galileo, 3 BeiDou, 5 QZSS, 6 GLONASS).
    pub gnss_id: u8,
    /// Satellite identifier.
    pub sv_id: u8,
    /// Signal identifier (as in RXM-RAWX; reserved in message version 1).
    pub sig_id: u8,
    /// GLONASS frequency slot + 7.
    pub freq_id: u8,
    /// Tracking channel.
    pub chn: u8,
    /// Message version.
    pub version: u8,
    /// The data words, as sent.
    pub words: Vec<u32>,
}

impl RxmSfrbx {
    /// Decodes a payload (8 bytes of header, then `numWords` little-endian 32-bit words).
    pub fn parse(p: &[u8]) -> Result<Self, UbxError> {
        let n = usize::from(*p.get(4).unwrap_or(&0));
        if p.len() < 8 || p.len() != 8 + 4 * n {
            return Err(UbxError::PayloadSize {
                name: "RXM-SFRBX",
                have: p.len(),
                expected: "8 + 4 × numWords".into(),
            });
        }
        Ok(Self {
            gnss_id: p[0],
            sv_id: p[1],
            sig_id: p[2],
            freq_id: p[3],
            chn: p[5],
            version: p[6],
            words: p[8..]
                .chunks_exact(4)
                .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                .collect(),
        })
    }
}

/// What [`NavDecoder`] has seen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct NavCounters {
    /// GPS and QZSS LNAV subframes whose parity checked.
    pub lnav_subframes: u64,
    /// GPS and QZSS L1 C/A subframes refused (parity, preamble, subframe ID, length).
    pub lnav_rejected: u64,
    /// Galileo I/NAV pages whose CRC checked.
    pub inav_pages: u64,
    /// Galileo I/NAV pages refused (CRC, even/odd order, length).
    pub inav_rejected: u64,
    /// Messages of other signals, not decoded.
    pub other: u64,
    /// Ephemerides issued.
    pub ephemerides: u64,
}

/// Collects subframes and pages per satellite and issues each new consistent ephemeris once.
#[derive(Debug, Clone, Default)]
pub struct NavDecoder {
    lnav: BTreeMap<SatId, LnavSat>,
    galileo: BTreeMap<u8, InavSat>,
    klobuchar: Option<KlobucharParams>,
    leap_seconds: Option<i32>,
    counters: NavCounters,
}

/// GPS week assumed before any RXM-RAWX gave one: the start of the third 1024-week era
/// (2019-04-07), which resolves LNAV week numbers until 2038.
const DEFAULT_WEEK_HINT: i32 = 2048;

impl NavDecoder {
    /// An empty decoder.
    pub fn new() -> Self {
        Self::default()
    }

    /// Takes one message; `week_hint` is the GPS week of the latest RXM-RAWX (resolves the
    /// 10-bit LNAV week). Returns the ephemeris it completed, if any.
    pub fn push(&mut self, m: &RxmSfrbx, week_hint: Option<i32>) -> Option<KeplerEphemeris> {
        let eph = match (m.gnss_id, m.sig_id) {
            (0, 0) => self.push_lnav(m, Constellation::Gps, week_hint),
            (5, 0) => self.push_lnav(m, Constellation::Qzss, week_hint),
            (2, 1 | 5) => self.push_inav(m),
            _ => {
                self.counters.other += 1;
                None
            }
        };
        self.counters.ephemerides += u64::from(eph.is_some());
        eph
    }

    fn push_lnav(
        &mut self,
        m: &RxmSfrbx,
        system: Constellation,
        week_hint: Option<i32>,
    ) -> Option<KeplerEphemeris> {
        let week_hint = week_hint.unwrap_or(DEFAULT_WEEK_HINT);
        let sat = SatId::new(system, m.sv_id).ok();
        let bits = subframe_bits(&m.words);
        let (Some(sat), Ok(bits)) = (sat, bits) else {
            self.counters.lnav_rejected += 1;
            return None;
        };
        self.counters.lnav_subframes += 1;
        match self.lnav.entry(sat).or_default().push(sat, bits, week_hint) {
            LnavOutput::Ephemeris(e) => Some(*e),
            LnavOutput::IonoUtc(k, leap) => {
                self.klobuchar = Some(k);
                self.leap_seconds = Some(leap);
                None
            }
            LnavOutput::None => None,
        }
    }

    fn push_inav(&mut self, m: &RxmSfrbx) -> Option<KeplerEphemeris> {
        let sat = SatId::new(Constellation::Galileo, m.sv_id).ok();
        let word = match page_word(&m.words) {
            Ok(w) => w,
            Err(InavReject::Short | InavReject::EvenOdd | InavReject::Crc) => {
                self.counters.inav_rejected += 1;
                return None;
            }
        };
        self.counters.inav_pages += 1;
        let (Some(sat), Some(word)) = (sat, word) else {
            return None;
        };
        let source = if m.sig_id == 1 { 1 } else { 4 };
        self.galileo
            .entry(m.sv_id)
            .or_default()
            .push(sat, word, source)
    }

    /// The latest GPS Klobuchar coefficients (subframe 4 page 18).
    pub fn klobuchar(&self) -> Option<KlobucharParams> {
        self.klobuchar
    }

    /// The latest GPS − UTC leap seconds (subframe 4 page 18).
    pub fn leap_seconds(&self) -> Option<i32> {
        self.leap_seconds
    }

    /// The counts so far.
    pub fn counters(&self) -> NavCounters {
        self.counters
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn payload_size_must_match_the_word_count() {
        let mut p = vec![0u8, 5, 0, 0, 2, 1, 2, 0];
        p.extend_from_slice(&7u32.to_le_bytes());
        p.extend_from_slice(&9u32.to_le_bytes());
        let m = RxmSfrbx::parse(&p).expect("two words");
        assert_eq!((m.sv_id, m.chn, m.version), (5, 1, 2));
        assert_eq!(m.words, [7, 9]);
        assert!(RxmSfrbx::parse(&p[..11]).is_err());
        assert!(RxmSfrbx::parse(&[]).is_err());
    }

    #[test]
    fn other_signals_are_counted_and_not_decoded() {
        let mut d = NavDecoder::new();
        let m = RxmSfrbx {
            gnss_id: 3,
            sv_id: 20,
            words: vec![0; 10],
            ..RxmSfrbx::default()
        };
        assert_eq!(d.push(&m, Some(2381)), None);
        assert_eq!(d.counters().other, 1);
    }
}
