//! VectorNav ASCII messages: `$VN<XXX>,field,...*CK\r\n` where `CK` is the 8-bit XOR of the
//! bytes between `$` and `*` (two uppercase hex digits), or their CRC-16/XMODEM (four hex
//! digits), or `XX` (not checked).
//!
//! Asynchronous outputs ([`AsyncMessage`]) are decoded into typed fields in the device's units
//! (degrees, Gauss, m/s², rad/s, °C, kPa; named in every field) and written back with the
//! number formats real sensors print (sign, zero padding, decimals: e.g. yaw `%+08.3f`,
//! latitude `%+012.8f`, gyro `%+010.6f`), so a parsed device line writes back byte for byte.
//! Register replies (`$VNRRG`, `$VNWRG`), `$VNASY` and `$VNERR` are [`AsciiMessage`] variants.

use core::fmt::Write as _;

use super::checksum::{crc16_xmodem, xor8};
use super::VnError;

/// The checksum an ASCII message carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Checksum {
    /// 8-bit XOR, two hex digits.
    Xor8,
    /// CRC-16/XMODEM, four hex digits.
    Crc16,
    /// `XX`: not checked (accepted by the device for commands).
    Unchecked,
}

/// Number format of one field, as the device prints it.
#[derive(Debug, Clone, Copy)]
enum Fmt {
    /// Fixed point: explicit sign?, total width (zero padded), decimals.
    F(bool, usize, usize),
    /// Scientific with this many decimals and a two-digit exponent (`%.2E`: `2.10E-08`).
    E(usize),
    /// Four uppercase hex digits.
    Hex4,
    /// Decimal integer zero padded to a width.
    D(usize),
}

// Number formats as devices print them. Sources (see docs/devices.md, "ASCII number
// formats"): device captures first (device_lines.txt; published VN-200 $VNGPS, $VNGPE,
// $VNIMU and VN-300 $VNISE lines), else the checksum-valid register read responses of
// VectorNav's register reference (reproduced in the VersaSync User Manual, appendix 5.3.4),
// whose fields an async message repeats. The IMU-family register examples (MAG, MAR, GYR,
// YMR, QMR) print narrower fields (`+1.0640`, `-0.001222`) than every device capture
// (`-00.8012`, `-00.002081`): the captures win.
const YPR: Fmt = Fmt::F(true, 8, 3);
const QUAT: Fmt = Fmt::F(true, 9, 6);
const MAG: Fmt = Fmt::F(true, 8, 4);
const ACC: Fmt = Fmt::F(true, 7, 3);
const GYR: Fmt = Fmt::F(true, 10, 6);
const TOW: Fmt = Fmt::F(false, 13, 6);
const WEEK: Fmt = Fmt::D(4);
const LAT: Fmt = Fmt::F(true, 12, 8);
const LON: Fmt = Fmt::F(true, 13, 8);
const ALT: Fmt = Fmt::F(true, 10, 3);
const VEL: Fmt = Fmt::F(true, 8, 3);
/// ECEF position of GPE (VN-200 capture), INE (register 64 example) and ISE (same).
const ECEF: Fmt = Fmt::F(true, 12, 3);
/// GPS/GPE time accuracy (VN-200 captures `2.10E-08`, `6.00E-09`).
const TIME_ACC: Fmt = Fmt::E(2);
const ATT_U: Fmt = Fmt::F(false, 4, 1);
const POS_U: Fmt = Fmt::F(false, 4, 1);
const VEL_U: Fmt = Fmt::F(false, 4, 2);
/// IMU temperature (VN-200 capture `+20.7`).
const TEMP: Fmt = Fmt::F(true, 5, 1);
const PRES: Fmt = Fmt::F(true, 8, 3);
/// Not checked against any device output (no capture or example found).
const DCM: Fmt = Fmt::F(true, 9, 6);
/// DTV (register 80 example `+0.665016,-000.119,…,-000.025,…`).
const DT: Fmt = Fmt::F(true, 9, 6);
const DTHETA: Fmt = Fmt::F(true, 8, 3);
const DVEL: Fmt = Fmt::F(true, 8, 3);

/// Comma-separated fields of a message body.
struct Fields<'a> {
    it: core::str::Split<'a, char>,
    index: usize,
}

impl<'a> Fields<'a> {
    fn next(&mut self) -> Result<&'a str, VnError> {
        self.index += 1;
        self.it
            .next()
            .ok_or(VnError::MissingField { index: self.index })
    }
}

trait AsciiField: Sized {
    fn parse(f: &mut Fields<'_>, fmt: Fmt) -> Result<Self, VnError>;
    fn write(&self, out: &mut String, fmt: Fmt);
}

fn bad(f: &Fields<'_>, text: &str, expected: &'static str) -> VnError {
    VnError::BadField {
        index: f.index,
        text: text.to_string(),
        expected,
    }
}

impl AsciiField for f64 {
    fn parse(f: &mut Fields<'_>, _fmt: Fmt) -> Result<Self, VnError> {
        let s = f.next()?;
        match s.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(bad(f, s, "a finite decimal number")),
        }
    }
    fn write(&self, out: &mut String, fmt: Fmt) {
        // Writing into a String cannot fail.
        let _ = match fmt {
            Fmt::F(true, w, p) => write!(out, "{:+0w$.p$}", self),
            Fmt::F(false, w, p) => write!(out, "{:0w$.p$}", self),
            Fmt::E(p) => {
                let s = format!("{:.p$E}", self);
                match s.split_once('E') {
                    Some((mant, exp)) => {
                        let e: i32 = exp.parse().unwrap_or(0);
                        let sign = if e < 0 { '-' } else { '+' };
                        write!(out, "{mant}E{sign}{:02}", e.abs())
                    }
                    None => write!(out, "{s}"),
                }
            }
            Fmt::Hex4 | Fmt::D(_) => write!(out, "{}", self),
        };
    }
}

impl<const N: usize> AsciiField for [f64; N] {
    fn parse(f: &mut Fields<'_>, fmt: Fmt) -> Result<Self, VnError> {
        let mut a = [0.0; N];
        for v in &mut a {
            *v = f64::parse(f, fmt)?;
        }
        Ok(a)
    }
    fn write(&self, out: &mut String, fmt: Fmt) {
        for (i, v) in self.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            v.write(out, fmt);
        }
    }
}

impl AsciiField for u16 {
    fn parse(f: &mut Fields<'_>, fmt: Fmt) -> Result<Self, VnError> {
        let s = f.next()?;
        let r = match fmt {
            Fmt::Hex4 => u16::from_str_radix(s.trim(), 16),
            _ => s.trim().parse::<u16>(),
        };
        r.map_err(|_| {
            bad(
                f,
                s,
                if matches!(fmt, Fmt::Hex4) {
                    "four hex digits"
                } else {
                    "an unsigned 16-bit integer"
                },
            )
        })
    }
    fn write(&self, out: &mut String, fmt: Fmt) {
        let _ = match fmt {
            Fmt::Hex4 => write!(out, "{:04X}", self),
            Fmt::D(w) => write!(out, "{:0w$}", self),
            _ => write!(out, "{}", self),
        };
    }
}

impl AsciiField for u8 {
    fn parse(f: &mut Fields<'_>, _fmt: Fmt) -> Result<Self, VnError> {
        let s = f.next()?;
        s.trim()
            .parse::<u8>()
            .map_err(|_| bad(f, s, "an unsigned 8-bit integer"))
    }
    fn write(&self, out: &mut String, fmt: Fmt) {
        let _ = match fmt {
            Fmt::D(w) => write!(out, "{:0w$}", self),
            _ => write!(out, "{}", self),
        };
    }
}

macro_rules! ascii_messages {
    ($( $(#[$vm:meta])* $variant:ident = $hdr:literal, $asy:literal {
        $( $(#[$fm:meta])* $field:ident : $ty:ty = $fmt:expr ),* $(,)?
    } )*) => {
        $(
            $(#[$vm])*
            #[derive(Debug, Clone, Copy, PartialEq, Default)]
            pub struct $variant { $( $(#[$fm])* pub $field: $ty, )* }
        )*

        /// An asynchronous output message (the `Async Data Output Type` register's choices).
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub enum AsyncMessage { $( $(#[$vm])* $variant($variant), )* }

        impl AsyncMessage {
            /// The three-letter message name after `VN` (`"YMR"`).
            pub fn name(&self) -> &'static str {
                match self { $( Self::$variant(_) => $hdr, )* }
            }

            /// The `Async Data Output Type` register value selecting this message.
            pub fn async_type(&self) -> u8 {
                match self { $( Self::$variant(_) => $asy, )* }
            }

            fn parse_fields(name: &str, f: &mut Fields<'_>) -> Option<Result<Self, VnError>> {
                match name {
                    $( $hdr => Some((|| -> Result<Self, VnError> {
                        Ok(Self::$variant($variant { $( $field: <$ty as AsciiField>::parse(f, $fmt)?, )* }))
                    })()), )*
                    _ => None,
                }
            }

            fn write_fields(&self, out: &mut String) {
                match self {
                    $( Self::$variant(_m) => { $( out.push(','); _m.$field.write(out, $fmt); )* } )*
                }
            }
        }
    };
}

ascii_messages! {
    /// `$VNYPR`: yaw, pitch, roll.
    Ypr = "YPR", 1 { /** Yaw, pitch, roll, degrees. */ ypr_deg: [f64; 3] = YPR }
    /// `$VNQTN`: attitude quaternion.
    Qtn = "QTN", 2 { /** Quaternion, scalar last. */ quat_xyzw: [f64; 4] = QUAT }
    /// `$VNQMR`: quaternion, magnetic, acceleration, angular rate.
    Qmr = "QMR", 8 {
        /** Quaternion, scalar last. */ quat_xyzw: [f64; 4] = QUAT,
        /** Magnetic field, Gauss. */ mag_gauss: [f64; 3] = MAG,
        /** Acceleration (specific force), m/s². */ accel_m_s2: [f64; 3] = ACC,
        /** Angular rate, rad/s. */ gyro_rad_s: [f64; 3] = GYR,
    }
    /// `$VNDCM`: direction cosine matrix.
    Dcm = "DCM", 9 { /** Row-major DCM. */ dcm: [f64; 9] = DCM }
    /// `$VNMAG`: magnetic field.
    Mag = "MAG", 10 { /** Magnetic field, Gauss. */ mag_gauss: [f64; 3] = MAG }
    /// `$VNACC`: acceleration.
    Acc = "ACC", 11 { /** Acceleration, m/s². */ accel_m_s2: [f64; 3] = ACC }
    /// `$VNGYR`: angular rate.
    Gyr = "GYR", 12 { /** Angular rate, rad/s. */ gyro_rad_s: [f64; 3] = GYR }
    /// `$VNMAR`: magnetic, acceleration, angular rate.
    Mar = "MAR", 13 {
        /** Magnetic field, Gauss. */ mag_gauss: [f64; 3] = MAG,
        /** Acceleration, m/s². */ accel_m_s2: [f64; 3] = ACC,
        /** Angular rate, rad/s. */ gyro_rad_s: [f64; 3] = GYR,
    }
    /// `$VNYMR`: yaw/pitch/roll, magnetic, acceleration, angular rate.
    Ymr = "YMR", 14 {
        /** Yaw, pitch, roll, degrees. */ ypr_deg: [f64; 3] = YPR,
        /** Magnetic field, Gauss. */ mag_gauss: [f64; 3] = MAG,
        /** Acceleration, m/s². */ accel_m_s2: [f64; 3] = ACC,
        /** Angular rate, rad/s. */ gyro_rad_s: [f64; 3] = GYR,
    }
    /// `$VNIMU`: uncompensated IMU measurements, temperature, pressure.
    Imu = "IMU", 19 {
        /** Uncompensated magnetic field, Gauss. */ mag_uncomp_gauss: [f64; 3] = MAG,
        /** Uncompensated acceleration, m/s². */ accel_uncomp_m_s2: [f64; 3] = ACC,
        /** Uncompensated angular rate, rad/s. */ gyro_uncomp_rad_s: [f64; 3] = GYR,
        /** Temperature, °C. */ temp_c: f64 = TEMP,
        /** Pressure, kPa. */ pressure_kpa: f64 = PRES,
    }
    /// `$VNGPS`: GNSS solution, LLA.
    Gps = "GPS", 20 {
        /** GPS time of week, s. */ tow_s: f64 = TOW,
        /** GPS week. */ week: u16 = WEEK,
        /** Fix type (0 none, 1 time, 2 2-D, 3 3-D). */ fix: u8 = Fmt::D(0),
        /** Satellites used. */ num_sats: u8 = Fmt::D(2),
        /** Latitude, degrees. */ lat_deg: f64 = LAT,
        /** Longitude, degrees. */ lon_deg: f64 = LON,
        /** Altitude, m. */ alt_m: f64 = ALT,
        /** Velocity NED, m/s. */ vel_ned_m_s: [f64; 3] = VEL,
        /** Position accuracy N, E, D, m. */ pos_acc_ned_m: [f64; 3] = VEL,
        /** Speed accuracy, m/s. */ speed_acc_m_s: f64 = VEL,
        /** Time accuracy, s. */ time_acc_s: f64 = TIME_ACC,
    }
    /// `$VNGPE`: GNSS solution, ECEF.
    Gpe = "GPE", 21 {
        /** GPS time of week, s. */ tow_s: f64 = TOW,
        /** GPS week. */ week: u16 = WEEK,
        /** Fix type. */ fix: u8 = Fmt::D(0),
        /** Satellites used. */ num_sats: u8 = Fmt::D(2),
        /** ECEF position, m. */ pos_ecef_m: [f64; 3] = ECEF,
        /** ECEF velocity, m/s. */ vel_ecef_m_s: [f64; 3] = VEL,
        /** Position accuracy X, Y, Z, m. */ pos_acc_m: [f64; 3] = VEL,
        /** Speed accuracy, m/s. */ speed_acc_m_s: f64 = VEL,
        /** Time accuracy, s. */ time_acc_s: f64 = TIME_ACC,
    }
    /// `$VNINS`: INS solution, LLA.
    Ins = "INS", 22 {
        /** GPS time of week, s. */ tow_s: f64 = TOW,
        /** GPS week. */ week: u16 = WEEK,
        /** INS status word (printed as four hex digits). */ status: u16 = Fmt::Hex4,
        /** Yaw, pitch, roll, degrees. */ ypr_deg: [f64; 3] = YPR,
        /** Latitude, degrees. */ lat_deg: f64 = LAT,
        /** Longitude, degrees. */ lon_deg: f64 = LON,
        /** Altitude, m. */ alt_m: f64 = ALT,
        /** Velocity NED, m/s. */ vel_ned_m_s: [f64; 3] = VEL,
        /** Attitude uncertainty, degrees. */ att_u_deg: f64 = ATT_U,
        /** Position uncertainty, m. */ pos_u_m: f64 = POS_U,
        /** Velocity uncertainty, m/s. */ vel_u_m_s: f64 = VEL_U,
    }
    /// `$VNINE`: INS solution, ECEF.
    Ine = "INE", 23 {
        /** GPS time of week, s. */ tow_s: f64 = TOW,
        /** GPS week. */ week: u16 = WEEK,
        /** INS status word. */ status: u16 = Fmt::Hex4,
        /** Yaw, pitch, roll, degrees. */ ypr_deg: [f64; 3] = YPR,
        /** ECEF position, m. */ pos_ecef_m: [f64; 3] = ECEF,
        /** ECEF velocity, m/s. */ vel_ecef_m_s: [f64; 3] = VEL,
        /** Attitude uncertainty, degrees. */ att_u_deg: f64 = ATT_U,
        /** Position uncertainty, m. */ pos_u_m: f64 = POS_U,
        /** Velocity uncertainty, m/s. */ vel_u_m_s: f64 = VEL_U,
    }
    /// `$VNISL`: INS state, LLA.
    Isl = "ISL", 28 {
        /** Yaw, pitch, roll, degrees. */ ypr_deg: [f64; 3] = YPR,
        /** Latitude, degrees. */ lat_deg: f64 = LAT,
        /** Longitude, degrees. */ lon_deg: f64 = LON,
        /** Altitude, m. */ alt_m: f64 = ALT,
        /** Velocity NED, m/s. */ vel_ned_m_s: [f64; 3] = VEL,
        /** Acceleration, body, m/s². */ accel_m_s2: [f64; 3] = ACC,
        /** Angular rate, body, rad/s. */ gyro_rad_s: [f64; 3] = GYR,
    }
    /// `$VNISE`: INS state, ECEF.
    Ise = "ISE", 29 {
        /** Yaw, pitch, roll, degrees. */ ypr_deg: [f64; 3] = YPR,
        /** ECEF position, m. */ pos_ecef_m: [f64; 3] = ECEF,
        /** ECEF velocity, m/s. */ vel_ecef_m_s: [f64; 3] = VEL,
        /** Acceleration, body, m/s². */ accel_m_s2: [f64; 3] = ACC,
        /** Angular rate, body, rad/s. */ gyro_rad_s: [f64; 3] = GYR,
    }
    /// `$VNDTV`: delta theta and delta velocity.
    Dtv = "DTV", 30 {
        /** Integration interval, s. */ dt_s: f64 = DT,
        /** Delta theta, degrees. */ dtheta_deg: [f64; 3] = DTHETA,
        /** Delta velocity, m/s. */ dvel_m_s: [f64; 3] = DVEL,
    }
}

/// Any VectorNav ASCII message.
#[derive(Debug, Clone, PartialEq)]
pub enum AsciiMessage {
    /// An asynchronous output.
    Async(AsyncMessage),
    /// `$VNRRG,<reg>,<values…>`: a read-register reply (or command, without values).
    ReadRegister {
        /// Register number.
        reg: u8,
        /// The register's fields, as text.
        values: Vec<String>,
    },
    /// `$VNWRG,<reg>,<values…>`: a write-register command or its reply.
    WriteRegister {
        /// Register number.
        reg: u8,
        /// The register's fields, as text.
        values: Vec<String>,
    },
    /// `$VNASY,<0|1>`: pause (0) or resume (1) asynchronous output.
    AsyncControl {
        /// Whether asynchronous output is on.
        enabled: bool,
    },
    /// `$VNERR,<code>`: the device's error reply (code in hex, e.g. `03` invalid checksum).
    Error {
        /// Error code.
        code: u8,
    },
}

/// Splits `line` (`$…*CK`, optional CR LF) into its body (between `$` and `*`) after checking
/// the checksum, and returns the checksum kind found.
pub fn checked_body(line: &[u8]) -> Result<(&[u8], Checksum), VnError> {
    let line = trim_eol(line);
    let rest = line.strip_prefix(b"$").ok_or(VnError::NotAscii)?;
    let star = rest
        .iter()
        .rposition(|&b| b == b'*')
        .ok_or(VnError::NoChecksum)?;
    let (body, ck) = (&rest[..star], &rest[star + 1..]);
    let kind = match ck {
        b"XX" => Checksum::Unchecked,
        [_, _] => {
            let sent = parse_hex(ck).ok_or_else(|| bad_ck(ck))?;
            let computed = u16::from(xor8(body));
            if sent != computed {
                return Err(VnError::BadChecksum { sent, computed });
            }
            Checksum::Xor8
        }
        [_, _, _, _] => {
            let sent = parse_hex(ck).ok_or_else(|| bad_ck(ck))?;
            let computed = crc16_xmodem(body);
            if sent != computed {
                return Err(VnError::BadChecksum { sent, computed });
            }
            Checksum::Crc16
        }
        _ => return Err(bad_ck(ck)),
    };
    Ok((body, kind))
}

fn bad_ck(ck: &[u8]) -> VnError {
    VnError::MalformedChecksum(String::from_utf8_lossy(ck).into_owned())
}

fn trim_eol(mut line: &[u8]) -> &[u8] {
    while let [rest @ .., b'\r' | b'\n'] = line {
        line = rest;
    }
    line
}

fn parse_hex(s: &[u8]) -> Option<u16> {
    s.iter().try_fold(0u16, |acc, &c| {
        let d = (c as char).to_digit(16)?;
        if c.is_ascii_lowercase() {
            return None;
        }
        Some(acc << 4 | d as u16)
    })
}

impl AsciiMessage {
    /// Parses one message line (`$VN…*CK`, with or without the trailing CR LF).
    pub fn parse(line: &[u8]) -> Result<Self, VnError> {
        let (body, _) = checked_body(line)?;
        let body = core::str::from_utf8(body).map_err(|_| VnError::NotAscii)?;
        let (head, rest) = body.split_once(',').unwrap_or((body, ""));
        let name = head.strip_prefix("VN").ok_or(VnError::NotAscii)?;
        let mut f = Fields {
            it: rest.split(','),
            index: 0,
        };
        let msg = match name {
            "RRG" | "WRG" => {
                let reg = u8::parse(&mut f, Fmt::D(0))?;
                let values: Vec<String> = f.it.map(str::to_string).collect();
                return Ok(if name == "RRG" {
                    AsciiMessage::ReadRegister { reg, values }
                } else {
                    AsciiMessage::WriteRegister { reg, values }
                });
            }
            "ASY" => match f.next()? {
                "0" => AsciiMessage::AsyncControl { enabled: false },
                "1" => AsciiMessage::AsyncControl { enabled: true },
                s => return Err(bad(&f, s, "0 or 1")),
            },
            "ERR" => {
                let s = f.next()?;
                let code = u8::from_str_radix(s, 16).map_err(|_| bad(&f, s, "a hex error code"))?;
                AsciiMessage::Error { code }
            }
            _ => match AsyncMessage::parse_fields(name, &mut f) {
                Some(m) => AsciiMessage::Async(m?),
                None => return Err(VnError::UnknownMessage(head.to_string())),
            },
        };
        if f.it.next().is_some() {
            return Err(VnError::TooManyFields { expected: f.index });
        }
        Ok(msg)
    }

    /// Appends the message with its checksum and CR LF to `out`.
    pub fn write(&self, out: &mut String, checksum: Checksum) {
        let start = out.len();
        out.push_str("$VN");
        match self {
            AsciiMessage::Async(m) => {
                out.push_str(m.name());
                m.write_fields(out);
            }
            AsciiMessage::ReadRegister { reg, values }
            | AsciiMessage::WriteRegister { reg, values } => {
                out.push_str(if matches!(self, AsciiMessage::ReadRegister { .. }) {
                    "RRG"
                } else {
                    "WRG"
                });
                // Devices print the register id without padding (`$VNRRG,5,9600*65`).
                let _ = write!(out, ",{reg}");
                for v in values {
                    out.push(',');
                    out.push_str(v);
                }
            }
            AsciiMessage::AsyncControl { enabled } => {
                out.push_str(if *enabled { "ASY,1" } else { "ASY,0" });
            }
            AsciiMessage::Error { code } => {
                let _ = write!(out, "ERR,{code:02X}");
            }
        }
        let body = &out.as_bytes()[start + 1..];
        let _ = match checksum {
            Checksum::Xor8 => {
                let c = xor8(body);
                write!(out, "*{c:02X}\r\n")
            }
            Checksum::Crc16 => {
                let c = crc16_xmodem(body);
                write!(out, "*{c:04X}\r\n")
            }
            Checksum::Unchecked => write!(out, "*XX\r\n"),
        };
    }

    /// The message as a `String` with its checksum and CR LF.
    pub fn to_line(&self, checksum: Checksum) -> String {
        let mut s = String::new();
        self.write(&mut s, checksum);
        s
    }
}
