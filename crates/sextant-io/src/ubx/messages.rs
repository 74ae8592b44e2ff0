//! Decoded UBX messages.

use super::mon::{MonHw, MonRf};
use super::{split_frame, write_frame, UbxError};
use crate::export::time::{unix_from_civil, utc_to_gpst, Civil};

/// Little-endian reader over a payload whose size was checked beforehand.
pub(super) struct Rd<'a> {
    b: &'a [u8],
    pos: usize,
}

impl<'a> Rd<'a> {
    pub(super) fn new(b: &'a [u8]) -> Self {
        Rd { b, pos: 0 }
    }
    pub(super) fn take<const N: usize>(&mut self) -> [u8; N] {
        let mut a = [0u8; N];
        if let Some(s) = self.b.get(self.pos..self.pos + N) {
            a.copy_from_slice(s);
        }
        self.pos += N;
        a
    }
    pub(super) fn u8(&mut self) -> u8 {
        self.take::<1>()[0]
    }
    pub(super) fn i8(&mut self) -> i8 {
        self.u8() as i8
    }
    pub(super) fn u16(&mut self) -> u16 {
        u16::from_le_bytes(self.take())
    }
    fn i16(&mut self) -> i16 {
        i16::from_le_bytes(self.take())
    }
    pub(super) fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.take())
    }
    fn i32(&mut self) -> i32 {
        i32::from_le_bytes(self.take())
    }
    fn f32(&mut self) -> f32 {
        f32::from_le_bytes(self.take())
    }
    fn f64(&mut self) -> f64 {
        f64::from_le_bytes(self.take())
    }
}

pub(super) fn size_err(name: &'static str, have: usize, expected: impl Into<String>) -> UbxError {
    UbxError::PayloadSize {
        name,
        have,
        expected: expected.into(),
    }
}

/// NAV-PVT (0x01 0x07, 92 bytes): navigation position, velocity, time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct NavPvt {
    /// GPS time of week of the navigation epoch, ms.
    pub i_tow_ms: u32,
    /// UTC year.
    pub year: u16,
    /// UTC month.
    pub month: u8,
    /// UTC day.
    pub day: u8,
    /// UTC hour.
    pub hour: u8,
    /// UTC minute.
    pub min: u8,
    /// UTC second.
    pub sec: u8,
    /// Validity flags (bit 0 date, 1 time, 2 fully resolved, 3 magnetic declination).
    pub valid: u8,
    /// Time accuracy, ns.
    pub t_acc_ns: u32,
    /// Fraction of second, ns (−1e9 … 1e9).
    pub nano_ns: i32,
    /// Fix type: 0 none, 1 dead reckoning, 2 2-D, 3 3-D, 4 GNSS + DR, 5 time only.
    pub fix_type: u8,
    /// Fix flags (bit 0 gnssFixOK, bit 1 diffSoln, bits 6–7 carrier solution).
    pub flags: u8,
    /// More flags.
    pub flags2: u8,
    /// Satellites used.
    pub num_sv: u8,
    /// Longitude, 1e-7 deg.
    pub lon_1e7_deg: i32,
    /// Latitude, 1e-7 deg.
    pub lat_1e7_deg: i32,
    /// Height above the ellipsoid, mm.
    pub height_mm: i32,
    /// Height above mean sea level, mm.
    pub h_msl_mm: i32,
    /// Horizontal accuracy, mm.
    pub h_acc_mm: u32,
    /// Vertical accuracy, mm.
    pub v_acc_mm: u32,
    /// Velocity north, mm/s.
    pub vel_n_mm_s: i32,
    /// Velocity east, mm/s.
    pub vel_e_mm_s: i32,
    /// Velocity down, mm/s.
    pub vel_d_mm_s: i32,
    /// Ground speed, mm/s.
    pub g_speed_mm_s: i32,
    /// Heading of motion, 1e-5 deg.
    pub head_mot_1e5_deg: i32,
    /// Speed accuracy, mm/s.
    pub s_acc_mm_s: u32,
    /// Heading accuracy, 1e-5 deg.
    pub head_acc_1e5_deg: u32,
    /// Position DOP × 100.
    pub p_dop_1e2: u16,
    /// Flags3 and the reserved bytes 78–83, as sent.
    pub flags3_reserved: [u8; 6],
    /// Heading of vehicle, 1e-5 deg.
    pub head_veh_1e5_deg: i32,
    /// Magnetic declination, 1e-2 deg.
    pub mag_dec_1e2_deg: i16,
    /// Magnetic declination accuracy, 1e-2 deg.
    pub mag_acc_1e2_deg: u16,
}

impl NavPvt {
    /// Payload size.
    pub const LEN: usize = 92;

    /// Latitude, degrees.
    pub fn lat_deg(&self) -> f64 {
        f64::from(self.lat_1e7_deg) * 1e-7
    }
    /// Longitude, degrees.
    pub fn lon_deg(&self) -> f64 {
        f64::from(self.lon_1e7_deg) * 1e-7
    }
    /// Ellipsoidal height, m.
    pub fn height_m(&self) -> f64 {
        f64::from(self.height_mm) * 1e-3
    }
    /// Velocity NED, m/s.
    pub fn vel_ned_m_s(&self) -> [f64; 3] {
        [
            f64::from(self.vel_n_mm_s) * 1e-3,
            f64::from(self.vel_e_mm_s) * 1e-3,
            f64::from(self.vel_d_mm_s) * 1e-3,
        ]
    }
    /// Whether the fix is valid (gnssFixOK).
    pub fn fix_ok(&self) -> bool {
        self.flags & 1 != 0
    }
    /// Whether the UTC date and time fields are valid (`valid` bits 0 and 1).
    pub fn utc_valid(&self) -> bool {
        self.valid & 3 == 3
    }
    /// The epoch's UTC from the date and time fields as calendar seconds since 1970 (`nano`
    /// is signed, −5e8..5e8 ns; the conversion normalises it). Meaningful when
    /// [`Self::utc_valid`].
    pub fn utc_unix_s(&self) -> f64 {
        unix_from_civil(&Civil {
            year: i64::from(self.year),
            month: u32::from(self.month),
            day: u32::from(self.day),
            hour: u32::from(self.hour),
            minute: u32::from(self.min),
            second: f64::from(self.sec) + f64::from(self.nano_ns) * 1e-9,
        })
    }
    /// The epoch's time: GPST seconds since 1970 when the UTC fields are valid, else the GPS
    /// time of week, s.
    pub fn time_s(&self) -> f64 {
        if self.utc_valid() {
            utc_to_gpst(self.utc_unix_s())
        } else {
            f64::from(self.i_tow_ms) * 1e-3
        }
    }

    fn parse(p: &[u8]) -> Result<Self, UbxError> {
        if p.len() != Self::LEN {
            return Err(size_err("NAV-PVT", p.len(), "92"));
        }
        let mut r = Rd::new(p);
        Ok(NavPvt {
            i_tow_ms: r.u32(),
            year: r.u16(),
            month: r.u8(),
            day: r.u8(),
            hour: r.u8(),
            min: r.u8(),
            sec: r.u8(),
            valid: r.u8(),
            t_acc_ns: r.u32(),
            nano_ns: r.i32(),
            fix_type: r.u8(),
            flags: r.u8(),
            flags2: r.u8(),
            num_sv: r.u8(),
            lon_1e7_deg: r.i32(),
            lat_1e7_deg: r.i32(),
            height_mm: r.i32(),
            h_msl_mm: r.i32(),
            h_acc_mm: r.u32(),
            v_acc_mm: r.u32(),
            vel_n_mm_s: r.i32(),
            vel_e_mm_s: r.i32(),
            vel_d_mm_s: r.i32(),
            g_speed_mm_s: r.i32(),
            head_mot_1e5_deg: r.i32(),
            s_acc_mm_s: r.u32(),
            head_acc_1e5_deg: r.u32(),
            p_dop_1e2: r.u16(),
            flags3_reserved: r.take(),
            head_veh_1e5_deg: r.i32(),
            mag_dec_1e2_deg: r.i16(),
            mag_acc_1e2_deg: r.u16(),
        })
    }

    fn encode(&self, o: &mut Vec<u8>) {
        o.extend_from_slice(&self.i_tow_ms.to_le_bytes());
        o.extend_from_slice(&self.year.to_le_bytes());
        o.extend_from_slice(&[
            self.month, self.day, self.hour, self.min, self.sec, self.valid,
        ]);
        o.extend_from_slice(&self.t_acc_ns.to_le_bytes());
        o.extend_from_slice(&self.nano_ns.to_le_bytes());
        o.extend_from_slice(&[self.fix_type, self.flags, self.flags2, self.num_sv]);
        for v in [
            self.lon_1e7_deg,
            self.lat_1e7_deg,
            self.height_mm,
            self.h_msl_mm,
        ] {
            o.extend_from_slice(&v.to_le_bytes());
        }
        o.extend_from_slice(&self.h_acc_mm.to_le_bytes());
        o.extend_from_slice(&self.v_acc_mm.to_le_bytes());
        for v in [
            self.vel_n_mm_s,
            self.vel_e_mm_s,
            self.vel_d_mm_s,
            self.g_speed_mm_s,
            self.head_mot_1e5_deg,
        ] {
            o.extend_from_slice(&v.to_le_bytes());
        }
        o.extend_from_slice(&self.s_acc_mm_s.to_le_bytes());
        o.extend_from_slice(&self.head_acc_1e5_deg.to_le_bytes());
        o.extend_from_slice(&self.p_dop_1e2.to_le_bytes());
        o.extend_from_slice(&self.flags3_reserved);
        o.extend_from_slice(&self.head_veh_1e5_deg.to_le_bytes());
        o.extend_from_slice(&self.mag_dec_1e2_deg.to_le_bytes());
        o.extend_from_slice(&self.mag_acc_1e2_deg.to_le_bytes());
    }
}

/// NAV-ATT (0x01 0x05, 32 bytes): vehicle attitude.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct NavAtt {
    /// GPS time of week, ms.
    pub i_tow_ms: u32,
    /// Message version.
    pub version: u8,
    /// Reserved bytes.
    pub reserved: [u8; 3],
    /// Roll, 1e-5 deg.
    pub roll_1e5_deg: i32,
    /// Pitch, 1e-5 deg.
    pub pitch_1e5_deg: i32,
    /// Heading, 1e-5 deg.
    pub heading_1e5_deg: i32,
    /// Roll accuracy, 1e-5 deg.
    pub acc_roll_1e5_deg: u32,
    /// Pitch accuracy, 1e-5 deg.
    pub acc_pitch_1e5_deg: u32,
    /// Heading accuracy, 1e-5 deg.
    pub acc_heading_1e5_deg: u32,
}

impl NavAtt {
    /// Payload size.
    pub const LEN: usize = 32;

    fn parse(p: &[u8]) -> Result<Self, UbxError> {
        if p.len() != Self::LEN {
            return Err(size_err("NAV-ATT", p.len(), "32"));
        }
        let mut r = Rd::new(p);
        Ok(NavAtt {
            i_tow_ms: r.u32(),
            version: r.u8(),
            reserved: r.take(),
            roll_1e5_deg: r.i32(),
            pitch_1e5_deg: r.i32(),
            heading_1e5_deg: r.i32(),
            acc_roll_1e5_deg: r.u32(),
            acc_pitch_1e5_deg: r.u32(),
            acc_heading_1e5_deg: r.u32(),
        })
    }

    fn encode(&self, o: &mut Vec<u8>) {
        o.extend_from_slice(&self.i_tow_ms.to_le_bytes());
        o.push(self.version);
        o.extend_from_slice(&self.reserved);
        for v in [self.roll_1e5_deg, self.pitch_1e5_deg, self.heading_1e5_deg] {
            o.extend_from_slice(&v.to_le_bytes());
        }
        for v in [
            self.acc_roll_1e5_deg,
            self.acc_pitch_1e5_deg,
            self.acc_heading_1e5_deg,
        ] {
            o.extend_from_slice(&v.to_le_bytes());
        }
    }
}

/// One satellite of NAV-SAT.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct NavSatSv {
    /// GNSS identifier (0 GPS, 1 SBAS, 2 Galileo, 3 BeiDou, 5 QZSS, 6 GLONASS).
    pub gnss_id: u8,
    /// Satellite identifier.
    pub sv_id: u8,
    /// Carrier-to-noise density, dBHz.
    pub cno_dbhz: u8,
    /// Elevation, deg (−90 … 90; unknown if |elev| > 90).
    pub elev_deg: i8,
    /// Azimuth, deg.
    pub azim_deg: i16,
    /// Pseudorange residual, 0.1 m.
    pub pr_res_1e1_m: i16,
    /// Flags (quality, used, health, …).
    pub flags: u32,
}

/// NAV-SAT (0x01 0x35): satellite information.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct NavSat {
    /// GPS time of week, ms.
    pub i_tow_ms: u32,
    /// Message version.
    pub version: u8,
    /// Reserved bytes.
    pub reserved: [u8; 2],
    /// Satellites.
    pub svs: Vec<NavSatSv>,
}

impl NavSat {
    fn parse(p: &[u8]) -> Result<Self, UbxError> {
        let n = usize::from(*p.get(5).unwrap_or(&0));
        if p.len() < 8 || p.len() != 8 + 12 * n {
            return Err(size_err("NAV-SAT", p.len(), "8 + 12 × numSvs"));
        }
        let mut r = Rd::new(p);
        let i_tow_ms = r.u32();
        let version = r.u8();
        let _ = r.u8();
        let reserved = r.take();
        let svs = (0..n)
            .map(|_| NavSatSv {
                gnss_id: r.u8(),
                sv_id: r.u8(),
                cno_dbhz: r.u8(),
                elev_deg: r.i8(),
                azim_deg: r.i16(),
                pr_res_1e1_m: r.i16(),
                flags: r.u32(),
            })
            .collect();
        Ok(NavSat {
            i_tow_ms,
            version,
            reserved,
            svs,
        })
    }

    fn encode(&self, o: &mut Vec<u8>) -> Result<(), UbxError> {
        let n = u8::try_from(self.svs.len())
            .map_err(|_| size_err("NAV-SAT", self.svs.len(), "at most 255 satellites"))?;
        o.extend_from_slice(&self.i_tow_ms.to_le_bytes());
        o.extend_from_slice(&[self.version, n]);
        o.extend_from_slice(&self.reserved);
        for s in &self.svs {
            o.extend_from_slice(&[s.gnss_id, s.sv_id, s.cno_dbhz, s.elev_deg as u8]);
            o.extend_from_slice(&s.azim_deg.to_le_bytes());
            o.extend_from_slice(&s.pr_res_1e1_m.to_le_bytes());
            o.extend_from_slice(&s.flags.to_le_bytes());
        }
        Ok(())
    }
}

/// One measurement of RXM-RAWX.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RawxMeas {
    /// Pseudorange, m.
    pub pr_m: f64,
    /// Carrier phase, cycles.
    pub cp_cycles: f64,
    /// Doppler, Hz (positive for approaching satellites).
    pub do_hz: f32,
    /// GNSS identifier.
    pub gnss_id: u8,
    /// Satellite identifier.
    pub sv_id: u8,
    /// Signal identifier.
    pub sig_id: u8,
    /// GLONASS frequency slot + 7.
    pub freq_id: u8,
    /// Carrier lock time, ms.
    pub locktime_ms: u16,
    /// Carrier-to-noise density, dBHz.
    pub cno_dbhz: u8,
    /// Pseudorange σ: 0.01 m × 2^n (low 4 bits).
    pub pr_stdev: u8,
    /// Carrier phase σ: 0.004 cycles × n (low 4 bits).
    pub cp_stdev: u8,
    /// Doppler σ: 0.002 Hz × 2^n (low 4 bits).
    pub do_stdev: u8,
    /// Tracking status (bit 0 pseudorange valid, bit 1 carrier valid, bit 2 half cycle
    /// resolved, bit 3 subtracted).
    pub trk_stat: u8,
    /// Reserved byte.
    pub reserved: u8,
}

impl RawxMeas {
    /// Pseudorange standard deviation, m.
    pub fn pr_sigma_m(&self) -> f64 {
        0.01 * f64::from(1u32 << (self.pr_stdev & 0x0F))
    }
    /// Whether the pseudorange is valid.
    pub fn pr_valid(&self) -> bool {
        self.trk_stat & 1 != 0
    }
    /// Whether the carrier phase is valid.
    pub fn cp_valid(&self) -> bool {
        self.trk_stat & 2 != 0
    }
}

/// RXM-RAWX (0x02 0x15): raw GNSS measurements.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RxmRawx {
    /// Receiver time of week, s.
    pub rcv_tow_s: f64,
    /// GPS week.
    pub week: u16,
    /// GPS − UTC leap seconds.
    pub leap_s: i8,
    /// Receiver status (bit 0 leap seconds known, bit 1 clock reset).
    pub rec_stat: u8,
    /// Message version.
    pub version: u8,
    /// Reserved bytes.
    pub reserved: [u8; 2],
    /// Measurements.
    pub meas: Vec<RawxMeas>,
}

impl RxmRawx {
    fn parse(p: &[u8]) -> Result<Self, UbxError> {
        let n = usize::from(*p.get(11).unwrap_or(&0));
        if p.len() < 16 || p.len() != 16 + 32 * n {
            return Err(size_err("RXM-RAWX", p.len(), "16 + 32 × numMeas"));
        }
        let mut r = Rd::new(p);
        let rcv_tow_s = r.f64();
        let week = r.u16();
        let leap_s = r.i8();
        let _ = r.u8();
        let rec_stat = r.u8();
        let version = r.u8();
        let reserved = r.take();
        let meas = (0..n)
            .map(|_| RawxMeas {
                pr_m: r.f64(),
                cp_cycles: r.f64(),
                do_hz: r.f32(),
                gnss_id: r.u8(),
                sv_id: r.u8(),
                sig_id: r.u8(),
                freq_id: r.u8(),
                locktime_ms: r.u16(),
                cno_dbhz: r.u8(),
                pr_stdev: r.u8(),
                cp_stdev: r.u8(),
                do_stdev: r.u8(),
                trk_stat: r.u8(),
                reserved: r.u8(),
            })
            .collect();
        Ok(RxmRawx {
            rcv_tow_s,
            week,
            leap_s,
            rec_stat,
            version,
            reserved,
            meas,
        })
    }

    fn encode(&self, o: &mut Vec<u8>) -> Result<(), UbxError> {
        let n = u8::try_from(self.meas.len())
            .map_err(|_| size_err("RXM-RAWX", self.meas.len(), "at most 255 measurements"))?;
        o.extend_from_slice(&self.rcv_tow_s.to_le_bytes());
        o.extend_from_slice(&self.week.to_le_bytes());
        o.extend_from_slice(&[self.leap_s as u8, n, self.rec_stat, self.version]);
        o.extend_from_slice(&self.reserved);
        for m in &self.meas {
            o.extend_from_slice(&m.pr_m.to_le_bytes());
            o.extend_from_slice(&m.cp_cycles.to_le_bytes());
            o.extend_from_slice(&m.do_hz.to_le_bytes());
            o.extend_from_slice(&[m.gnss_id, m.sv_id, m.sig_id, m.freq_id]);
            o.extend_from_slice(&m.locktime_ms.to_le_bytes());
            o.extend_from_slice(&[
                m.cno_dbhz, m.pr_stdev, m.cp_stdev, m.do_stdev, m.trk_stat, m.reserved,
            ]);
        }
        Ok(())
    }
}

/// One ESF-MEAS datum: a 6-bit data type and a signed 24-bit value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct EsfMeasDatum {
    /// Data type (5 gyro z, 12 gyro temperature, 13 gyro y, 14 gyro x, 16–18 accel x/y/z,
    /// 6–11 wheel ticks and speed).
    pub data_type: u8,
    /// Raw value, sign-extended from 24 bits.
    pub value: i32,
    /// The two reserved bits 30–31 of the data word, kept for bit-exact re-encoding.
    pub reserved_bits: u8,
}

impl EsfMeasDatum {
    /// The value in SI units for the IMU types: gyro rad/s (2⁻¹² deg/s per count), specific
    /// force m/s² (2⁻¹⁰ m/s² per count), temperature °C (0.01 per count); `None` otherwise.
    pub fn si_value(&self) -> Option<f64> {
        let v = f64::from(self.value);
        match self.data_type {
            5 | 13 | 14 => Some((v / 4096.0).to_radians()),
            16..=18 => Some(v / 1024.0),
            12 => Some(v * 0.01),
            _ => None,
        }
    }
}

/// ESF-MEAS (0x10 0x02): external sensor fusion measurements.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct EsfMeas {
    /// Sensor time tag, ms (receiver local time unless flags say otherwise).
    pub time_tag: u32,
    /// Flags (bits 0–1 time mark sent, bit 2 time mark edge, bit 3 calibTtag valid,
    /// bits 11–15 number of measurements).
    pub flags: u16,
    /// Identification of the data provider.
    pub id: u16,
    /// Measurements.
    pub data: Vec<EsfMeasDatum>,
    /// Receiver-local time of the measurements, ms (if flags bit 3).
    pub calib_ttag_ms: Option<u32>,
}

impl EsfMeas {
    fn parse(p: &[u8]) -> Result<Self, UbxError> {
        if p.len() < 8 {
            return Err(size_err("ESF-MEAS", p.len(), "at least 8"));
        }
        let mut r = Rd::new(p);
        let time_tag = r.u32();
        let flags = r.u16();
        let id = r.u16();
        let n = usize::from(flags >> 11);
        let calib = flags & 0x8 != 0;
        let expected = 8 + 4 * n + if calib { 4 } else { 0 };
        if p.len() != expected {
            return Err(size_err(
                "ESF-MEAS",
                p.len(),
                format!("{expected} (numMeas {n}, calibTtag {calib})"),
            ));
        }
        let data = (0..n)
            .map(|_| {
                let w = r.u32();
                EsfMeasDatum {
                    data_type: ((w >> 24) & 0x3F) as u8,
                    value: ((w << 8) as i32) >> 8,
                    reserved_bits: (w >> 30) as u8,
                }
            })
            .collect();
        let calib_ttag_ms = calib.then(|| r.u32());
        Ok(EsfMeas {
            time_tag,
            flags,
            id,
            data,
            calib_ttag_ms,
        })
    }

    fn encode(&self, o: &mut Vec<u8>) -> Result<(), UbxError> {
        let n = self.data.len();
        if n > 31
            || usize::from(self.flags >> 11) != n
            || (self.flags & 0x8 != 0) != self.calib_ttag_ms.is_some()
        {
            return Err(size_err(
                "ESF-MEAS",
                n,
                "flags bits 11–15 equal to the number of data (≤ 31) and bit 3 set iff calibTtag",
            ));
        }
        o.extend_from_slice(&self.time_tag.to_le_bytes());
        o.extend_from_slice(&self.flags.to_le_bytes());
        o.extend_from_slice(&self.id.to_le_bytes());
        for d in &self.data {
            let w = (u32::from(d.reserved_bits & 0x3) << 30)
                | (u32::from(d.data_type & 0x3F) << 24)
                | (d.value as u32 & 0x00FF_FFFF);
            o.extend_from_slice(&w.to_le_bytes());
        }
        if let Some(t) = self.calib_ttag_ms {
            o.extend_from_slice(&t.to_le_bytes());
        }
        Ok(())
    }
}

/// A decoded UBX message.
#[derive(Debug, Clone, PartialEq)]
pub enum UbxMessage {
    /// NAV-PVT.
    NavPvt(NavPvt),
    /// NAV-ATT.
    NavAtt(NavAtt),
    /// NAV-SAT.
    NavSat(NavSat),
    /// RXM-RAWX.
    RxmRawx(RxmRawx),
    /// ESF-MEAS.
    EsfMeas(EsfMeas),
    /// MON-HW.
    MonHw(MonHw),
    /// MON-RF.
    MonRf(MonRf),
    /// Any other message, undecoded.
    Other {
        /// Class.
        class: u8,
        /// Identifier.
        id: u8,
        /// Payload length, bytes.
        len: usize,
    },
}

impl UbxMessage {
    /// Decodes a complete frame (sync … checksum).
    pub fn parse(frame: &[u8]) -> Result<Self, UbxError> {
        let (class, id, p) = split_frame(frame)?;
        Self::from_payload(class, id, p)
    }

    /// Decodes a payload of the given class and id.
    pub fn from_payload(class: u8, id: u8, p: &[u8]) -> Result<Self, UbxError> {
        Ok(match (class, id) {
            (0x01, 0x07) => UbxMessage::NavPvt(NavPvt::parse(p)?),
            (0x01, 0x05) => UbxMessage::NavAtt(NavAtt::parse(p)?),
            (0x01, 0x35) => UbxMessage::NavSat(NavSat::parse(p)?),
            (0x02, 0x15) => UbxMessage::RxmRawx(RxmRawx::parse(p)?),
            (0x10, 0x02) => UbxMessage::EsfMeas(EsfMeas::parse(p)?),
            (0x0A, 0x09) => UbxMessage::MonHw(MonHw::parse(p)?),
            (0x0A, 0x38) => UbxMessage::MonRf(MonRf::parse(p)?),
            _ => UbxMessage::Other {
                class,
                id,
                len: p.len(),
            },
        })
    }

    /// (class, id) of the message.
    pub fn class_id(&self) -> (u8, u8) {
        match self {
            UbxMessage::NavPvt(_) => (0x01, 0x07),
            UbxMessage::NavAtt(_) => (0x01, 0x05),
            UbxMessage::NavSat(_) => (0x01, 0x35),
            UbxMessage::RxmRawx(_) => (0x02, 0x15),
            UbxMessage::EsfMeas(_) => (0x10, 0x02),
            UbxMessage::MonHw(_) => (0x0A, 0x09),
            UbxMessage::MonRf(_) => (0x0A, 0x38),
            UbxMessage::Other { class, id, .. } => (*class, *id),
        }
    }

    /// Appends the encoded frame to `out`. [`UbxMessage::Other`] has no payload to write and
    /// is an error.
    pub fn write(&self, out: &mut Vec<u8>) -> Result<(), UbxError> {
        let mut p = Vec::new();
        match self {
            UbxMessage::NavPvt(m) => m.encode(&mut p),
            UbxMessage::NavAtt(m) => m.encode(&mut p),
            UbxMessage::NavSat(m) => m.encode(&mut p)?,
            UbxMessage::RxmRawx(m) => m.encode(&mut p)?,
            UbxMessage::EsfMeas(m) => m.encode(&mut p)?,
            UbxMessage::MonHw(m) => m.encode(&mut p),
            UbxMessage::MonRf(m) => m.encode(&mut p)?,
            UbxMessage::Other { len, .. } => {
                return Err(size_err("undecoded message", *len, "a decoded message"))
            }
        }
        let (class, id) = self.class_id();
        write_frame(class, id, &p, out)
    }
}
