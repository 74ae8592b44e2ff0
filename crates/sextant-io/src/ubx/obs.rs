//! A UBX log as an observation file: every RXM-RAWX becomes the [`ObsEpoch`] a RINEX 3
//! reader gives, under an [`ObsHeader`] whose codes are the signals the log contains, and the
//! log's RXM-SFRBX become its navigation data ([`NavData`]).
//!
//! Opening reads the log once (constant memory) for the signals, the epoch interval, the
//! GLONASS channels and the navigation data; [`UbxObsReader::next_epoch`] then streams the
//! epochs. Per signal, the RINEX 3 code follows the u-blox signal identifier (GPS L1 C/A →
//! `1C`, L2 CL → `2L`, Galileo E1 C → `1C`, E5a Q → `5Q`, BeiDou B1I → `2I`, …); pseudorange
//! (when tracking status bit 0 says valid), carrier phase (bit 1), Doppler and C/N0 fill
//! `C`, `L`, `D` and `S`. The loss-of-lock indicator of a phase has bit 0 set when the carrier
//! lock time is shorter than the time since the signal's previous epoch allows (lock lost in
//! between), is 0, or the half-cycle-subtracted status changed, and bit 1 while the half-cycle
//! ambiguity is unresolved (RINEX 3.04 §5.7). [`ObsEpoch::line`] holds the byte offset of the
//! RXM-RAWX frame.
//!
//! The receiver's RF monitors (MON-HW, MON-RF) ride with the epochs: [`UbxObsReader::rf`] gives
//! the last report read before the epoch last returned ([`crate::ubx::MonHw::rf_indicators`],
//! [`crate::ubx::MonRf::rf_indicators`]; the later of the two when a log has both).

use std::collections::{BTreeMap, BTreeSet, HashMap, VecDeque};
use std::fs::File;
use std::io::{self, Read};
use std::path::Path;

use sextant::fusion::ins::RfIndicators;
use sextant::gnss::{Constellation, GpsTime, ObsCode, ObsKind, SatId, TimeSystem};

use super::messages::{RawxMeas, RxmRawx, UbxMessage};
use super::sfrbx::{NavCounters, NavDecoder, RxmSfrbx, SFRBX_CLASS_ID};
use super::split_frame;
use crate::rinex::{NavData, ObsEpoch, ObsHeader, SatObs};
use crate::stream::{FrameKind, Protocols, Splitter};

/// An I/O error reading a UBX log, or a log without observations.
#[derive(Debug, thiserror::Error)]
pub enum UbxObsError {
    /// Opening or reading failed.
    #[error("{file}: {source}")]
    Io {
        /// The log.
        file: String,
        /// What failed.
        source: io::Error,
    },
    /// No RXM-RAWX frame in the log.
    #[error(
        "{file}: no RXM-RAWX frame in {bytes} bytes ({frames} UBX frames): not a raw-measurement \
         log (enable UBX-RXM-RAWX on the receiver)"
    )]
    NoObservations {
        /// The log.
        file: String,
        /// Its size.
        bytes: u64,
        /// UBX frames with a valid checksum.
        frames: u64,
    },
}

/// Where the log's bytes come from (it is read twice).
enum Source {
    File(std::path::PathBuf),
    Bytes(std::sync::Arc<[u8]>),
}

impl Source {
    fn open(&self) -> io::Result<Box<dyn Read>> {
        Ok(match self {
            Source::File(p) => Box::new(File::open(p)?),
            Source::Bytes(b) => Box::new(io::Cursor::new(b.clone())),
        })
    }
}

/// The RINEX 3 (band, attribute) of a u-blox (gnssId, sigId).
pub fn rinex_signal(gnss_id: u8, sig_id: u8) -> Option<(u8, char)> {
    Some(match (gnss_id, sig_id) {
        (0, 0) | (1, 0) | (5, 0) | (6, 0) | (2, 0) => (1, 'C'),
        (0, 3) | (5, 5) => (2, 'L'),
        (0, 4) | (5, 4) => (2, 'S'),
        (0, 6) | (2, 3) | (5, 8) => (5, 'I'),
        (0, 7) | (2, 4) | (5, 9) => (5, 'Q'),
        (2, 1) => (1, 'B'),
        (2, 5) => (7, 'I'),
        (2, 6) => (7, 'Q'),
        (2, 8) => (6, 'B'),
        (2, 9) => (6, 'C'),
        (2, 10) => (6, 'A'),
        (3, 0 | 1) => (2, 'I'),
        (3, 2 | 3) => (7, 'I'),
        (3, 4 | 10) => (6, 'I'),
        (3, 5) => (1, 'P'),
        (3, 6) => (1, 'D'),
        (3, 7) => (5, 'P'),
        (3, 8) => (5, 'D'),
        (5, 1) => (1, 'Z'),
        (6, 2) => (2, 'C'),
        (7, 0) => (5, 'A'),
        _ => return None,
    })
}

/// The satellite of a u-blox (gnssId, svId): SBAS 120–158 → S20–S58, GLONASS 255 (unknown
/// slot) → none.
pub fn satellite(gnss_id: u8, sv_id: u8) -> Option<SatId> {
    let (system, prn) = match gnss_id {
        0 => (Constellation::Gps, sv_id),
        1 => (Constellation::Sbas, sv_id.checked_sub(100)?),
        2 => (Constellation::Galileo, sv_id),
        3 => (Constellation::Beidou, sv_id),
        5 => (Constellation::Qzss, sv_id),
        6 => (Constellation::Glonass, sv_id),
        7 => (Constellation::Irnss, sv_id),
        _ => return None,
    };
    SatId::new(system, prn).ok()
}

/// The four observation codes of a signal, in RINEX order.
fn codes_of(band: u8, attribute: char) -> [ObsCode; 4] {
    [
        ObsKind::Pseudorange,
        ObsKind::Phase,
        ObsKind::Doppler,
        ObsKind::Snr,
    ]
    .map(|kind| ObsCode {
        kind,
        band,
        attribute,
    })
}

/// Carrier tracking of one signal at its previous epoch.
#[derive(Debug, Clone, Copy)]
struct Lock {
    time: GpsTime,
    lock_ms: u16,
    half_subtracted: bool,
}

/// Streaming reader of the observation epochs of a UBX log.
pub struct UbxObsReader {
    file: String,
    header: ObsHeader,
    nav: NavData,
    nav_counters: NavCounters,
    input: Box<dyn Read>,
    splitter: Splitter,
    chunk: Vec<u8>,
    /// Epochs decoded and not yet returned, each with the RF monitors reported before it.
    queue: VecDeque<(ObsEpoch, Option<RfIndicators>)>,
    /// The last RF monitors read.
    rf_read: Option<RfIndicators>,
    /// The RF monitors of the epoch last returned.
    rf: Option<RfIndicators>,
    locks: HashMap<(SatId, ObsCode), Lock>,
    /// Column of each code per constellation.
    columns: BTreeMap<Constellation, HashMap<ObsCode, usize>>,
    eof: bool,
}

impl std::fmt::Debug for UbxObsReader {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("UbxObsReader")
            .field("file", &self.file)
            .finish()
    }
}

impl UbxObsReader {
    /// Opens a UBX log and reads its signals and navigation data.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, UbxObsError> {
        let path = path.as_ref();
        Self::from_source(Source::File(path.to_path_buf()), path.display().to_string())
    }

    /// Reads a log held in memory; `name` is used in errors.
    pub fn from_bytes(bytes: Vec<u8>, name: &str) -> Result<Self, UbxObsError> {
        Self::from_source(Source::Bytes(bytes.into()), name.to_string())
    }

    fn from_source(source: Source, file: String) -> Result<Self, UbxObsError> {
        let io_err = |source: io::Error| UbxObsError::Io {
            file: file.clone(),
            source,
        };
        let scan = scan(source.open().map_err(io_err)?).map_err(io_err)?;
        if scan.epochs == 0 {
            return Err(UbxObsError::NoObservations {
                file,
                bytes: scan.bytes,
                frames: scan.frames,
            });
        }
        let mut codes: BTreeMap<Constellation, Vec<ObsCode>> = BTreeMap::new();
        for (system, band, attribute) in &scan.signals {
            codes
                .entry(*system)
                .or_default()
                .extend(codes_of(*band, *attribute));
        }
        let columns = codes
            .iter()
            .map(|(s, c)| (*s, c.iter().enumerate().map(|(i, c)| (*c, i)).collect()))
            .collect();
        let header = ObsHeader {
            version: 3.04,
            marker_name: Path::new(&file)
                .file_stem()
                .map_or_else(|| "UBX".into(), |s| s.to_string_lossy().into_owned()),
            approx_position: None,
            antenna_delta_hen_m: [0.0; 3],
            interval_s: scan.interval_s(),
            time_system: TimeSystem::Gps,
            codes,
            glonass_channels: scan.glonass_channels,
        };
        let nav = NavData {
            ephemerides: scan.ephemerides,
            klobuchar: scan.decoder.klobuchar(),
            leap_seconds: scan.decoder.leap_seconds().or(scan.leap_seconds),
            ..NavData::default()
        };
        Ok(Self {
            input: source.open().map_err(io_err)?,
            file,
            header,
            nav,
            nav_counters: scan.decoder.counters(),
            splitter: ubx_splitter(),
            chunk: vec![0; 64 * 1024],
            queue: VecDeque::new(),
            rf_read: None,
            rf: None,
            locks: HashMap::new(),
            columns,
            eof: false,
        })
    }

    /// The header: the log's signals as RINEX 3 codes, its interval and GLONASS channels.
    pub fn header(&self) -> &ObsHeader {
        &self.header
    }

    /// The log's name.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The broadcast ephemerides, Klobuchar coefficients and leap seconds of its RXM-SFRBX.
    pub fn nav(&self) -> &NavData {
        &self.nav
    }

    /// What the navigation-data decoding saw (subframes, pages, refused ones).
    pub fn nav_counters(&self) -> NavCounters {
        self.nav_counters
    }

    /// Adds GLONASS frequency channels (from navigation data) not known from the log.
    pub fn add_glonass_channels(&mut self, channels: impl IntoIterator<Item = (u8, i8)>) {
        for (slot, ch) in channels {
            self.header.glonass_channels.entry(slot).or_insert(ch);
        }
    }

    /// The receiver's RF monitors as last reported before the epoch last returned by
    /// [`Self::next_epoch`] (`None` when the log has had no MON-HW or MON-RF by then).
    pub fn rf(&self) -> Option<RfIndicators> {
        self.rf
    }

    /// The next epoch, or `None` at the end of the log.
    pub fn next_epoch(&mut self) -> Result<Option<ObsEpoch>, UbxObsError> {
        loop {
            if let Some((e, rf)) = self.queue.pop_front() {
                self.rf = rf;
                return Ok(Some(e));
            }
            if self.eof {
                return Ok(None);
            }
            let n = self
                .input
                .read(&mut self.chunk)
                .map_err(|source| UbxObsError::Io {
                    file: self.file.clone(),
                    source,
                })?;
            if n == 0 {
                self.eof = true;
                self.splitter.finish();
            } else {
                self.splitter.push(&self.chunk[..n]);
            }
            while let Some(frame) = self.splitter.next_frame() {
                let rawx = match message_of(frame.kind, frame.bytes) {
                    Some(UbxMessage::RxmRawx(r)) => r,
                    Some(UbxMessage::MonHw(m)) => {
                        self.rf_read = Some(m.rf_indicators());
                        continue;
                    }
                    Some(UbxMessage::MonRf(m)) => {
                        self.rf_read = m.rf_indicators().or(self.rf_read);
                        continue;
                    }
                    _ => continue,
                };
                let Ok(time) = GpsTime::new(i32::from(rawx.week), rawx.rcv_tow_s) else {
                    continue;
                };
                let epoch = epoch_of(&rawx, time, frame.offset, &self.columns, &mut self.locks);
                self.queue.push_back((epoch, self.rf_read));
            }
        }
    }
}

/// A splitter for UBX frames only.
fn ubx_splitter() -> Splitter {
    Splitter::with_protocols(Protocols {
        ascii: false,
        vn_binary: false,
        ubx: true,
    })
}

/// The message of a UBX frame, if it decodes.
fn message_of(kind: FrameKind, bytes: &[u8]) -> Option<UbxMessage> {
    if kind != FrameKind::Ubx {
        return None;
    }
    let (class, id, payload) = split_frame(bytes).ok()?;
    UbxMessage::from_payload(class, id, payload).ok()
}

/// The RXM-RAWX of a frame, if it is one and decodes.
fn rawx_of(kind: FrameKind, bytes: &[u8]) -> Option<RxmRawx> {
    match message_of(kind, bytes)? {
        UbxMessage::RxmRawx(r) => Some(r),
        _ => None,
    }
}

/// What the first pass over a log finds.
#[derive(Default)]
struct Scan {
    bytes: u64,
    frames: u64,
    epochs: u64,
    signals: BTreeSet<(Constellation, u8, char)>,
    glonass_channels: BTreeMap<u8, i8>,
    /// Counts of epoch spacings in ms.
    spacings_ms: BTreeMap<i64, u64>,
    decoder: NavDecoder,
    ephemerides: Vec<sextant::gnss::ephemeris::KeplerEphemeris>,
    leap_seconds: Option<i32>,
}

impl Scan {
    /// The most frequent epoch spacing, s.
    fn interval_s(&self) -> Option<f64> {
        self.spacings_ms
            .iter()
            .max_by_key(|(_, n)| **n)
            .map(|(ms, _)| *ms as f64 / 1000.0)
    }
}

/// Reads a whole log for its signals, spacing, GLONASS channels and navigation data.
fn scan(mut input: Box<dyn Read>) -> io::Result<Scan> {
    let mut s = Scan::default();
    let mut splitter = ubx_splitter();
    let mut chunk = vec![0u8; 64 * 1024];
    let mut week_hint = None;
    let mut last_t: Option<GpsTime> = None;
    loop {
        let n = input.read(&mut chunk)?;
        if n == 0 {
            splitter.finish();
        } else {
            splitter.push(&chunk[..n]);
        }
        while let Some(frame) = splitter.next_frame() {
            let Ok((class, id, payload)) = split_frame(frame.bytes) else {
                continue;
            };
            s.frames += 1;
            if (class, id) == SFRBX_CLASS_ID {
                if let Ok(m) = RxmSfrbx::parse(payload) {
                    s.ephemerides.extend(s.decoder.push(&m, week_hint));
                }
                continue;
            }
            let Some(rawx) = rawx_of(frame.kind, frame.bytes) else {
                continue;
            };
            let Ok(t) = GpsTime::new(i32::from(rawx.week), rawx.rcv_tow_s) else {
                continue;
            };
            s.epochs += 1;
            week_hint = Some(i32::from(rawx.week));
            if rawx.rec_stat & 1 != 0 {
                s.leap_seconds = Some(i32::from(rawx.leap_s));
            }
            if let Some(prev) = last_t {
                let ms = (t.diff(&prev) * 1000.0).round();
                if ms > 0.0 && ms < 1e9 {
                    *s.spacings_ms.entry(ms as i64).or_default() += 1;
                }
            }
            last_t = Some(t);
            for m in &rawx.meas {
                let (Some(sat), Some((band, attr))) = (
                    satellite(m.gnss_id, m.sv_id),
                    rinex_signal(m.gnss_id, m.sig_id),
                ) else {
                    continue;
                };
                s.signals.insert((sat.system, band, attr));
                if sat.system == Constellation::Glonass {
                    s.glonass_channels
                        .insert(sat.prn, i8::try_from(i16::from(m.freq_id) - 7).unwrap_or(0));
                }
            }
        }
        if n == 0 {
            break;
        }
        s.bytes += n as u64;
    }
    Ok(s)
}

/// One RXM-RAWX as an epoch of the header's columns.
fn epoch_of(
    rawx: &RxmRawx,
    time: GpsTime,
    offset: u64,
    columns: &BTreeMap<Constellation, HashMap<ObsCode, usize>>,
    locks: &mut HashMap<(SatId, ObsCode), Lock>,
) -> ObsEpoch {
    let mut sats: Vec<SatObs> = Vec::new();
    for m in &rawx.meas {
        let (Some(sat), Some((band, attribute))) = (
            satellite(m.gnss_id, m.sv_id),
            rinex_signal(m.gnss_id, m.sig_id),
        ) else {
            continue;
        };
        let Some(cols) = columns.get(&sat.system) else {
            continue;
        };
        let n = cols.len();
        let entry = match sats.iter().position(|s| s.sat == sat) {
            Some(i) => &mut sats[i],
            None => {
                sats.push(SatObs {
                    sat,
                    values: vec![None; n],
                    lli: vec![0; n],
                });
                let last = sats.len() - 1;
                &mut sats[last]
            }
        };
        let codes = codes_of(band, attribute);
        let values = measurement_values(m);
        for (code, value) in codes.iter().zip(values) {
            if let Some(&i) = cols.get(code) {
                entry.values[i] = value;
            }
        }
        if let (Some(&i), Some(_)) = (cols.get(&codes[1]), values[1]) {
            entry.lli[i] = lli(m, time, locks.insert((sat, codes[1]), lock_of(m, time)));
        }
    }
    sats.sort_by_key(|s| s.sat);
    ObsEpoch {
        time,
        flag: 0,
        clock_offset_s: None,
        sats,
        line: offset,
    }
}

/// Pseudorange, carrier phase, Doppler and C/N0 of a measurement (`None` where invalid).
fn measurement_values(m: &RawxMeas) -> [Option<f64>; 4] {
    let finite = |v: f64| v.is_finite().then_some(v);
    let pr = if m.pr_valid() { finite(m.pr_m) } else { None };
    let cp = if m.cp_valid() {
        finite(m.cp_cycles)
    } else {
        None
    };
    let tracked = pr.is_some() || cp.is_some();
    let doppler = if tracked {
        finite(f64::from(m.do_hz))
    } else {
        None
    };
    let cno = (m.cno_dbhz > 0).then_some(f64::from(m.cno_dbhz));
    [pr, cp, doppler, cno]
}

fn lock_of(m: &RawxMeas, time: GpsTime) -> Lock {
    Lock {
        time,
        lock_ms: m.locktime_ms,
        half_subtracted: m.trk_stat & 8 != 0,
    }
}

/// The loss-of-lock indicator of a carrier phase (see the module documentation).
fn lli(m: &RawxMeas, time: GpsTime, previous: Option<Lock>) -> u8 {
    let half_unresolved = m.trk_stat & 4 == 0;
    let slip = m.locktime_ms == 0
        || previous.is_some_and(|p| {
            let dt_ms = time.diff(&p.time) * 1000.0;
            // u-blox caps the lock time at 64500 ms; allow half an epoch of rounding.
            let expected_ms = (f64::from(p.lock_ms) + dt_ms).min(64_500.0);
            f64::from(m.locktime_ms) + 0.5 * dt_ms < expected_ms
                || p.half_subtracted != (m.trk_stat & 8 != 0)
        });
    u8::from(slip) | u8::from(half_unresolved) << 1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn meas(lock_ms: u16, trk: u8) -> RawxMeas {
        RawxMeas {
            pr_m: 2.1e7,
            cp_cycles: 1.1e8,
            do_hz: -120.0,
            gnss_id: 0,
            sv_id: 5,
            locktime_ms: lock_ms,
            cno_dbhz: 40,
            trk_stat: trk,
            ..RawxMeas::default()
        }
    }

    #[test]
    fn lock_time_drops_and_half_cycle_state_set_the_lli() {
        let t0 = GpsTime::new(2381, 1000.0).unwrap();
        let t1 = t0.add_seconds(0.25);
        let prev = Some(lock_of(&meas(5000, 7), t0));
        assert_eq!(lli(&meas(5250, 7), t1, prev), 0, "lock continued");
        assert_eq!(lli(&meas(100, 7), t1, prev), 1, "lock restarted");
        assert_eq!(lli(&meas(0, 7), t1, None), 1, "no lock");
        assert_eq!(lli(&meas(5250, 3), t1, prev), 2, "half cycle unresolved");
        assert_eq!(
            lli(&meas(5250, 15), t1, prev),
            1,
            "half cycle subtracted changed"
        );
        let capped = Some(lock_of(&meas(64_500, 7), t0));
        assert_eq!(lli(&meas(64_500, 7), t1, capped), 0, "lock time at its cap");
    }

    #[test]
    fn invalid_measurements_are_missing_values() {
        let v = measurement_values(&meas(10, 1));
        assert!(v[0].is_some() && v[1].is_none() && v[2].is_some());
        let v = measurement_values(&meas(10, 0));
        assert!(v[0].is_none() && v[1].is_none() && v[2].is_none() && v[3].is_some());
    }

    #[test]
    fn signals_map_to_rinex_codes_and_satellites() {
        assert_eq!(rinex_signal(0, 0), Some((1, 'C')));
        assert_eq!(rinex_signal(2, 4), Some((5, 'Q')));
        assert_eq!(rinex_signal(3, 0), Some((2, 'I')));
        assert_eq!(rinex_signal(0, 2), None);
        assert_eq!(satellite(1, 123).map(|s| s.to_string()), Some("S23".into()));
        assert_eq!(satellite(6, 255), None);
    }

    #[test]
    fn a_log_without_rawx_is_an_error_naming_it() {
        let err = UbxObsReader::from_bytes(b"not ubx at all".to_vec(), "x.ubx").unwrap_err();
        assert!(err.to_string().starts_with("x.ubx: no RXM-RAWX"), "{err}");
    }

    /// RXM-RAWX epochs at 1 Hz (one GPS satellite) with a MON-HW before each of those in
    /// `hw` (jamming state `state`) and a MON-RF of two blocks before epoch 3.
    fn log(hw: &[(u32, u8)]) -> Vec<u8> {
        use crate::ubx::{MonHw, MonRf, MonRfBlock};
        let mut out = Vec::new();
        for k in 0..6u32 {
            if let Some((_, state)) = hw.iter().find(|(e, _)| *e == k) {
                let m = MonHw {
                    noise_per_ms: 90,
                    agc_cnt: 5000,
                    jam_ind: 7,
                    flags: state << 2,
                    ..MonHw::default()
                };
                UbxMessage::MonHw(m).write(&mut out).unwrap();
            }
            if k == 3 {
                let block = |id: u8, flags: u8| MonRfBlock {
                    block_id: id,
                    flags,
                    noise_per_ms: 70 + u16::from(id),
                    agc_cnt: 4000,
                    jam_ind: 9,
                    ..Default::default()
                };
                let rf = MonRf {
                    blocks: vec![block(0, 1), block(1, 2)],
                    ..Default::default()
                };
                UbxMessage::MonRf(rf).write(&mut out).unwrap();
            }
            let rawx = RxmRawx {
                rcv_tow_s: 1000.0 + f64::from(k),
                week: 2381,
                meas: vec![meas(5000, 7)],
                ..RxmRawx::default()
            };
            UbxMessage::RxmRawx(rawx).write(&mut out).unwrap();
        }
        out
    }

    #[test]
    fn each_epoch_carries_the_rf_monitors_reported_before_it() {
        let bytes = log(&[(1, 1), (2, 2)]);
        let mut r = UbxObsReader::from_bytes(bytes, "mon.ubx").unwrap();
        let mut seen = vec![];
        while r.next_epoch().unwrap().is_some() {
            seen.push(r.rf());
        }
        assert_eq!(seen.len(), 6);
        assert_eq!(seen[0], None, "no report yet");
        let hw = seen[1].expect("MON-HW");
        assert_eq!(
            (hw.noise_per_ms, hw.agc_cnt, hw.jam_ind, hw.receiver_jammed),
            (Some(90.0), Some(5000.0), Some(7.0), false)
        );
        assert!(seen[2].expect("MON-HW").receiver_jammed, "warning");
        // MON-RF: the first block's levels, jammed because the second block is.
        let rf = seen[3].expect("MON-RF");
        assert_eq!((rf.noise_per_ms, rf.jam_ind), (Some(70.0), Some(9.0)));
        assert!(rf.receiver_jammed);
        assert_eq!(seen[4], seen[3], "the last report holds");
    }
}
