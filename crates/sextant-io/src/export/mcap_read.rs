//! Reading MCAP files with ROS 2 messages (CDR, `ros2msg` schemas): the channels of
//! `sensor_msgs/msg/Imu` and `sensor_msgs/msg/NavSatFix`, whatever their topic names, as
//! Foxglove, `ros2 bag record -s mcap` and [`super::mcap::McapWriter`] write them.
//!
//! The file is streamed with the `mcap` crate's sans-I/O linear reader: memory holds one
//! (decompressed) chunk, not the file; zstd and lz4 chunks are decompressed; a record larger
//! than [`MAX_RECORD_BYTES`] is refused, and so is an uncompressed chunk whose records run past
//! its end (checked before the crate reads it). Messages come in file order (the order
//! `ros2 bag record` and our writer store them, which is time order per channel).
//!
//! Messages are returned in ROS conventions (REP 103): body vectors FLU, stamps in seconds
//! since 1970 as the header says, covariance in the message's own frame.

use std::collections::HashMap;
use std::io::Read;

use mcap::records::{op, Record};
use mcap::sans_io::linear_reader::{LinearReadEvent, LinearReader, LinearReaderOptions};

use super::mcap::{IMU_TYPE, NAV_SAT_FIX_TYPE};
use super::mcap_framing::CheckedFraming;

/// The largest record (a chunk, compressed or not) accepted, bytes.
pub const MAX_RECORD_BYTES: usize = 256 << 20;

/// A `sensor_msgs/msg/Imu` as read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuIn {
    /// Header stamp, s since 1970 (or simulation time).
    pub t_s: f64,
    /// Angular velocity, FLU, rad/s.
    pub angular_velocity_rad_s: [f64; 3],
    /// Linear acceleration (specific force), FLU, m/s².
    pub linear_acceleration_m_s2: [f64; 3],
}

/// A `sensor_msgs/msg/NavSatFix` as read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NavSatFixIn {
    /// Header stamp, s.
    pub t_s: f64,
    /// `status.status`: −1 no fix, 0 fix, 1 SBAS, 2 ground-based augmentation.
    pub status: i8,
    /// Latitude, deg.
    pub lat_deg: f64,
    /// Longitude, deg.
    pub lon_deg: f64,
    /// Height above the WGS84 ellipsoid, m.
    pub alt_m: f64,
    /// Position covariance, ENU, row-major, m².
    pub position_covariance_enu_m2: [f64; 9],
    /// `position_covariance_type` (0 unknown, 1 approximated, 2 diagonal known, 3 known).
    pub position_covariance_type: u8,
}

/// A decoded message.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RosMessage {
    /// From a `sensor_msgs/msg/Imu` channel.
    Imu(ImuIn),
    /// From a `sensor_msgs/msg/NavSatFix` channel.
    NavSatFix(NavSatFixIn),
}

/// Errors reading MCAP.
#[derive(Debug, thiserror::Error)]
pub enum McapReadError {
    /// Reading the file failed.
    #[error("I/O error: {0}")]
    Io(#[from] std::io::Error),
    /// The file is not valid MCAP (bad magic, truncated, CRC mismatch, unknown compression,
    /// oversized record).
    #[error("not a valid MCAP file: {0}")]
    Mcap(#[from] mcap::McapError),
    /// A message of a known type could not be decoded.
    #[error("message {index} on `{topic}` ({ty}): {problem}")]
    Message {
        /// 1-based index of the message in the file.
        index: u64,
        /// Its channel's topic.
        topic: String,
        /// Its ROS 2 type.
        ty: &'static str,
        /// What is wrong.
        problem: String,
    },
}

/// Which decoder a channel's messages need.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Imu,
    NavSatFix,
}

impl Kind {
    fn of_schema(name: &str, encoding: &str) -> Option<Kind> {
        if encoding != "ros2msg" {
            return None;
        }
        match name {
            IMU_TYPE | "sensor_msgs/Imu" => Some(Kind::Imu),
            NAV_SAT_FIX_TYPE | "sensor_msgs/NavSatFix" => Some(Kind::NavSatFix),
            _ => None,
        }
    }

    fn type_name(self) -> &'static str {
        match self {
            Kind::Imu => IMU_TYPE,
            Kind::NavSatFix => NAV_SAT_FIX_TYPE,
        }
    }
}

/// Streams the Imu and NavSatFix messages of an MCAP file.
pub struct McapRosReader<R: Read> {
    src: CheckedFraming<R>,
    reader: LinearReader,
    schemas: HashMap<u16, Kind>,
    channels: HashMap<u16, (Kind, String)>,
    messages: u64,
    skipped: u64,
}

impl<R: Read> McapRosReader<R> {
    /// A reader of `src` (the whole file, from its start).
    pub fn new(src: R) -> Self {
        let options = LinearReaderOptions::default().with_record_length_limit(MAX_RECORD_BYTES);
        McapRosReader {
            src: CheckedFraming::new(src),
            reader: LinearReader::new_with_options(options),
            schemas: HashMap::new(),
            channels: HashMap::new(),
            messages: 0,
            skipped: 0,
        }
    }

    /// Messages of other types (or other encodings) passed over so far.
    pub fn skipped(&self) -> u64 {
        self.skipped
    }

    /// The next Imu or NavSatFix message, or `None` at the end of the file.
    pub fn next_message(&mut self) -> Result<Option<RosMessage>, McapReadError> {
        while let Some(event) = self.reader.next_event() {
            let (opcode, data) = match event? {
                LinearReadEvent::ReadRequest(need) => {
                    let n = self.src.read(self.reader.insert(need))?;
                    self.reader.notify_read(n);
                    continue;
                }
                LinearReadEvent::Record { opcode, data } => (opcode, data),
            };
            // Only the records this reader uses are parsed: the crate's parsers of the others
            // are not needed, and its attachment parser panics on a short record (mcap 0.26).
            if !matches!(opcode, op::SCHEMA | op::CHANNEL | op::MESSAGE) {
                continue;
            }
            match mcap::parse_record(opcode, data)? {
                Record::Schema { header, .. } => {
                    if let Some(k) = Kind::of_schema(&header.name, &header.encoding) {
                        self.schemas.insert(header.id, k);
                    }
                }
                Record::Channel(c) => {
                    let kind = self.schemas.get(&c.schema_id).copied();
                    if let (Some(k), "cdr") = (kind, c.message_encoding.as_str()) {
                        self.channels.insert(c.id, (k, c.topic));
                    }
                }
                Record::Message { header, data } => {
                    self.messages += 1;
                    let Some((kind, topic)) = self.channels.get(&header.channel_id) else {
                        self.skipped += 1;
                        continue;
                    };
                    let decoded = match kind {
                        Kind::Imu => decode_imu(&data).map(RosMessage::Imu),
                        Kind::NavSatFix => decode_nav_sat_fix(&data).map(RosMessage::NavSatFix),
                    };
                    return decoded.map(Some).map_err(|problem| McapReadError::Message {
                        index: self.messages,
                        topic: topic.clone(),
                        ty: kind.type_name(),
                        problem,
                    });
                }
                _ => {}
            }
        }
        Ok(None)
    }

    /// 1-based index of the last message read (of any channel).
    pub fn message_index(&self) -> u64 {
        self.messages
    }
}

/// A CDR (XCDR1) reader: 4-byte encapsulation header (little- or big-endian plain CDR), then
/// fields aligned to their size relative to the end of the header.
struct CdrIn<'a> {
    buf: &'a [u8],
    pos: usize,
    little: bool,
}

impl<'a> CdrIn<'a> {
    fn new(buf: &'a [u8]) -> Result<Self, String> {
        let little = match buf.get(..2) {
            Some([0, 1]) => true,
            Some([0, 0]) => false,
            Some(h) => return Err(format!("unsupported CDR encapsulation {h:02x?}")),
            None => return Err("shorter than the CDR header".into()),
        };
        Ok(CdrIn {
            buf: buf.get(4..).ok_or("shorter than the CDR header")?,
            pos: 0,
            little,
        })
    }

    fn take<const N: usize>(&mut self) -> Result<[u8; N], String> {
        self.pos = self.pos.next_multiple_of(N);
        let end = self.pos + N;
        let b = self
            .buf
            .get(self.pos..end)
            .ok_or_else(|| format!("truncated at byte {}", self.pos + 4))?;
        self.pos = end;
        let mut a: [u8; N] = b.try_into().map_err(|_| "truncated".to_string())?;
        if !self.little {
            a.reverse();
        }
        Ok(a)
    }

    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take::<1>()?[0])
    }
    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.take()?))
    }
    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.take()?))
    }
    fn f64s<const N: usize>(&mut self) -> Result<[f64; N], String> {
        let mut a = [0.0; N];
        for x in &mut a {
            *x = self.f64()?;
        }
        Ok(a)
    }
    /// `std_msgs/Header`: the stamp in seconds (the frame id is skipped).
    fn header(&mut self) -> Result<f64, String> {
        let sec = self.u32()? as i32;
        let nsec = self.u32()?;
        let len = self.u32()? as usize;
        self.pos = self
            .pos
            .checked_add(len)
            .filter(|&p| p <= self.buf.len())
            .ok_or("frame_id runs past the message")?;
        Ok(f64::from(sec) + f64::from(nsec) * 1e-9)
    }
}

/// Decodes the CDR bytes of a `sensor_msgs/msg/Imu`.
pub fn decode_imu(data: &[u8]) -> Result<ImuIn, String> {
    let mut c = CdrIn::new(data)?;
    let t_s = c.header()?;
    let _orientation: [f64; 4] = c.f64s()?;
    let _orientation_cov: [f64; 9] = c.f64s()?;
    let angular_velocity_rad_s = c.f64s()?;
    let _angular_cov: [f64; 9] = c.f64s()?;
    let linear_acceleration_m_s2 = c.f64s()?;
    Ok(ImuIn {
        t_s,
        angular_velocity_rad_s,
        linear_acceleration_m_s2,
    })
}

/// Decodes the CDR bytes of a `sensor_msgs/msg/NavSatFix`.
pub fn decode_nav_sat_fix(data: &[u8]) -> Result<NavSatFixIn, String> {
    let mut c = CdrIn::new(data)?;
    let t_s = c.header()?;
    let status = c.u8()? as i8;
    let _service = c.take::<2>()?;
    let [lat_deg, lon_deg, alt_m] = c.f64s()?;
    let position_covariance_enu_m2 = c.f64s()?;
    let position_covariance_type = c.u8()?;
    Ok(NavSatFixIn {
        t_s,
        status,
        lat_deg,
        lon_deg,
        alt_m,
        position_covariance_enu_m2,
        position_covariance_type,
    })
}
