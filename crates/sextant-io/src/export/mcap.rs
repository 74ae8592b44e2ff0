//! MCAP files (Foxglove's `mcap` crate; chunks compressed with zstd, lz4 or not at all) with
//! ROS 2 messages in CDR encoding (`ros2msg` schemas, `cdr` message encoding), which Foxglove,
//! PlotJuggler and `ros2 bag` read: `sensor_msgs/msg/Imu`, `nav_msgs/msg/Odometry` and
//! `sensor_msgs/msg/NavSatFix`.
//!
//! ROS conventions (REP 103) apply here, not Sextant's: the caller passes body vectors in
//! FLU (x forward, y left, z up), positions in a local ENU frame and orientations as the
//! rotation FLU → ENU. [`frd_to_flu`] and [`ned_to_enu`] convert Sextant's vectors.

use std::collections::BTreeMap;
use std::io::{Seek, Write};

/// ROS 2 `builtin_interfaces/Time` from seconds (floor; nanoseconds in [0, 1e9)).
fn ros_time(t_s: f64) -> (i32, u32) {
    let sec = t_s.floor();
    let nsec = ((t_s - sec) * 1e9).round().min(999_999_999.0);
    (
        sec.clamp(f64::from(i32::MIN), f64::from(i32::MAX)) as i32,
        nsec as u32,
    )
}

/// FRD body vector → FLU.
pub fn frd_to_flu(v: [f64; 3]) -> [f64; 3] {
    [v[0], -v[1], -v[2]]
}

/// NED vector → ENU.
pub fn ned_to_enu(v: [f64; 3]) -> [f64; 3] {
    [v[1], v[0], -v[2]]
}

/// A `sensor_msgs/msg/Imu` message.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ImuMsg {
    /// Stamp, s.
    pub t_s: f64,
    /// Orientation FLU → ENU, (x, y, z, w); `None` writes `orientation_covariance[0] = −1`
    /// ("no orientation", as the message definition says).
    pub orientation_xyzw: Option<[f64; 4]>,
    /// Angular velocity, FLU, rad/s.
    pub angular_velocity_rad_s: [f64; 3],
    /// Linear acceleration (specific force), FLU, m/s².
    pub linear_acceleration_m_s2: [f64; 3],
}

/// A `nav_msgs/msg/Odometry` message.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OdometryMsg {
    /// Stamp, s.
    pub t_s: f64,
    /// Position in the local ENU frame (`frame_id`), m.
    pub position_enu_m: [f64; 3],
    /// Orientation FLU → ENU, (x, y, z, w).
    pub orientation_xyzw: [f64; 4],
    /// Linear velocity in the child (body FLU) frame, m/s.
    pub linear_flu_m_s: [f64; 3],
    /// Angular velocity, body FLU, rad/s.
    pub angular_flu_rad_s: [f64; 3],
    /// Covariance of the pose, row-major 6×6 over (x, y, z, rotation about x, y, z) of the
    /// parent frame, m² and rad²; all zero when unknown (the message has no other way to say
    /// so).
    pub pose_covariance: [f64; 36],
    /// Covariance of the twist in the child frame, row-major 6×6 over (vx, vy, vz, ωx, ωy, ωz),
    /// (m/s)² and (rad/s)²; all zero when unknown.
    pub twist_covariance: [f64; 36],
}

/// `sensor_msgs/msg/NavSatStatus` `status`: no fix.
pub const NAV_SAT_STATUS_NO_FIX: i8 = -1;
/// `status`: an unaugmented fix.
pub const NAV_SAT_STATUS_FIX: i8 = 0;
/// `status`: a satellite-based augmentation (SBAS) fix.
pub const NAV_SAT_STATUS_SBAS_FIX: i8 = 1;
/// `status`: a ground-based augmentation fix (DGNSS, RTK).
pub const NAV_SAT_STATUS_GBAS_FIX: i8 = 2;
/// `position_covariance_type`: unknown (the covariance is all zero).
pub const COVARIANCE_TYPE_UNKNOWN: u8 = 0;
/// `position_covariance_type`: only the diagonal is known.
pub const COVARIANCE_TYPE_DIAGONAL_KNOWN: u8 = 2;
/// `position_covariance_type`: the full matrix is known.
pub const COVARIANCE_TYPE_KNOWN: u8 = 3;

/// A `sensor_msgs/msg/NavSatFix` message.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NavSatFixMsg {
    /// Stamp, s.
    pub t_s: f64,
    /// Fix status ([`NAV_SAT_STATUS_FIX`] …).
    pub status: i8,
    /// Constellations used, a bit set (1 GPS, 2 GLONASS, 4 BeiDou, 8 Galileo).
    pub service: u16,
    /// Latitude, deg.
    pub lat_deg: f64,
    /// Longitude, deg.
    pub lon_deg: f64,
    /// Height above the WGS84 ellipsoid, m (the message's definition of altitude).
    pub alt_m: f64,
    /// Position covariance in the local ENU frame, row-major 3×3, m².
    pub position_covariance_enu_m2: [f64; 9],
    /// What [`Self::position_covariance_enu_m2`] holds ([`COVARIANCE_TYPE_UNKNOWN`] …).
    pub position_covariance_type: u8,
}

/// Little-endian CDR (XCDR1) serializer: 4-byte encapsulation header, then fields aligned to
/// their size relative to the end of the header.
struct Cdr(Vec<u8>);

impl Cdr {
    fn new() -> Self {
        Cdr(vec![0x00, 0x01, 0x00, 0x00])
    }
    fn align(&mut self, n: usize) {
        while (self.0.len() - 4) % n != 0 {
            self.0.push(0);
        }
    }
    fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    fn u16(&mut self, v: u16) {
        self.align(2);
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn i32(&mut self, v: i32) {
        self.align(4);
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn u32(&mut self, v: u32) {
        self.align(4);
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.align(8);
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64s(&mut self, v: &[f64]) {
        for &x in v {
            self.f64(x);
        }
    }
    fn string(&mut self, s: &str) {
        self.u32(s.len() as u32 + 1);
        self.0.extend_from_slice(s.as_bytes());
        self.0.push(0);
    }
    fn header(&mut self, t_s: f64, frame_id: &str) {
        let (sec, nsec) = ros_time(t_s);
        self.i32(sec);
        self.u32(nsec);
        self.string(frame_id);
    }
}

const SEP: &str =
    "================================================================================\n";

fn imu_schema() -> String {
    format!(
        "std_msgs/Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\n\
geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n\
geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n\
{SEP}MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n\
{SEP}MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n\
{SEP}MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n\
{SEP}MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n"
    )
}

fn odometry_schema() -> String {
    format!(
        "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n\
geometry_msgs/TwistWithCovariance twist\n\
{SEP}MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n\
{SEP}MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n\
{SEP}MSG: geometry_msgs/PoseWithCovariance\ngeometry_msgs/Pose pose\nfloat64[36] covariance\n\
{SEP}MSG: geometry_msgs/Pose\ngeometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n\
{SEP}MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n\
{SEP}MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n\
{SEP}MSG: geometry_msgs/TwistWithCovariance\ngeometry_msgs/Twist twist\nfloat64[36] covariance\n\
{SEP}MSG: geometry_msgs/Twist\ngeometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n\
{SEP}MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n"
    )
}

fn nav_sat_fix_schema() -> String {
    format!(
        "uint8 COVARIANCE_TYPE_UNKNOWN=0\nuint8 COVARIANCE_TYPE_APPROXIMATED=1\n\
uint8 COVARIANCE_TYPE_DIAGONAL_KNOWN=2\nuint8 COVARIANCE_TYPE_KNOWN=3\n\
std_msgs/Header header\nsensor_msgs/NavSatStatus status\nfloat64 latitude\nfloat64 longitude\n\
float64 altitude\nfloat64[9] position_covariance\nuint8 position_covariance_type\n\
{SEP}MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n\
{SEP}MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n\
{SEP}MSG: sensor_msgs/NavSatStatus\nint8 STATUS_NO_FIX=-1\nint8 STATUS_FIX=0\n\
int8 STATUS_SBAS_FIX=1\nint8 STATUS_GBAS_FIX=2\nint8 status\nuint16 SERVICE_GPS=1\n\
uint16 SERVICE_GLONASS=2\nuint16 SERVICE_COMPASS=4\nuint16 SERVICE_GALILEO=8\nuint16 service\n"
    )
}

/// CDR bytes of an Imu message.
pub fn encode_imu(m: &ImuMsg, frame_id: &str) -> Vec<u8> {
    let mut c = Cdr::new();
    c.header(m.t_s, frame_id);
    let mut ocov = [0.0; 9];
    match m.orientation_xyzw {
        Some(q) => c.f64s(&q),
        None => {
            c.f64s(&[0.0, 0.0, 0.0, 1.0]);
            ocov[0] = -1.0;
        }
    }
    c.f64s(&ocov);
    c.f64s(&m.angular_velocity_rad_s);
    c.f64s(&[0.0; 9]);
    c.f64s(&m.linear_acceleration_m_s2);
    c.f64s(&[0.0; 9]);
    c.0
}

/// CDR bytes of an Odometry message.
pub fn encode_odometry(m: &OdometryMsg, frame_id: &str, child_frame_id: &str) -> Vec<u8> {
    let mut c = Cdr::new();
    c.header(m.t_s, frame_id);
    c.string(child_frame_id);
    c.f64s(&m.position_enu_m);
    c.f64s(&m.orientation_xyzw);
    c.f64s(&m.pose_covariance);
    c.f64s(&m.linear_flu_m_s);
    c.f64s(&m.angular_flu_rad_s);
    c.f64s(&m.twist_covariance);
    c.0
}

/// CDR bytes of a NavSatFix message.
pub fn encode_nav_sat_fix(m: &NavSatFixMsg, frame_id: &str) -> Vec<u8> {
    let mut c = Cdr::new();
    c.header(m.t_s, frame_id);
    c.u8(m.status as u8);
    c.u16(m.service);
    c.f64s(&[m.lat_deg, m.lon_deg, m.alt_m]);
    c.f64s(&m.position_covariance_enu_m2);
    c.u8(m.position_covariance_type);
    c.0
}

/// Errors writing MCAP.
#[derive(Debug, thiserror::Error)]
pub enum McapError {
    /// From the `mcap` crate.
    #[error("MCAP: {0}")]
    Mcap(#[from] mcap::McapError),
    /// A stamp before 1970 or not finite.
    #[error("MCAP stamp {0} s: expected a finite time ≥ 0")]
    BadTime(f64),
}

/// Message count and time span of one topic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TopicStats {
    /// Messages written.
    pub count: u64,
    /// Smallest log time, ns since 1970 (0 when `count` is 0).
    pub first_ns: u64,
    /// Largest log time, ns since 1970.
    pub last_ns: u64,
}

impl TopicStats {
    fn add(&mut self, ns: u64) {
        if self.count == 0 {
            self.first_ns = ns;
            self.last_ns = ns;
        }
        self.first_ns = self.first_ns.min(ns);
        self.last_ns = self.last_ns.max(ns);
        self.count += 1;
    }

    /// The combined statistics of `self` and `other`.
    pub fn merge(&self, other: &TopicStats) -> TopicStats {
        match (self.count, other.count) {
            (0, _) => *other,
            (_, 0) => *self,
            _ => TopicStats {
                count: self.count + other.count,
                first_ns: self.first_ns.min(other.first_ns),
                last_ns: self.last_ns.max(other.last_ns),
            },
        }
    }
}

/// What [`McapWriter::finish`] wrote.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct McapStats {
    /// The `/imu` topic.
    pub imu: TopicStats,
    /// The `/odom` topic.
    pub odom: TopicStats,
    /// The `/fix` topic.
    pub fix: TopicStats,
}

impl McapStats {
    /// The topics in channel-id order: name, ROS 2 type, statistics.
    pub fn topics(&self) -> [(&'static str, &'static str, &TopicStats); 3] {
        [
            ("/imu", IMU_TYPE, &self.imu),
            ("/odom", ODOMETRY_TYPE, &self.odom),
            ("/fix", NAV_SAT_FIX_TYPE, &self.fix),
        ]
    }
}

/// Chunk compression of an MCAP file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum McapCompression {
    /// Zstandard (level 3), what Foxglove and `ros2 bag` write by default.
    #[default]
    Zstd,
    /// LZ4 frames: faster to write and read, larger.
    Lz4,
    /// Uncompressed chunks.
    None,
}

impl McapCompression {
    /// The name used on the command line and in the file (`zstd`, `lz4`, `none`).
    pub fn name(self) -> &'static str {
        match self {
            McapCompression::Zstd => "zstd",
            McapCompression::Lz4 => "lz4",
            McapCompression::None => "none",
        }
    }
}

impl std::fmt::Display for McapCompression {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for McapCompression {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "zstd" => Ok(McapCompression::Zstd),
            "lz4" => Ok(McapCompression::Lz4),
            "none" => Ok(McapCompression::None),
            _ => Err(format!(
                "MCAP compression `{s}`: expected zstd, lz4 or none"
            )),
        }
    }
}

/// The QoS profile of both channels as rosbag2 (format 9) stores it, a YAML sequence: the
/// defaults of a ROS 2 publisher (keep last 10, reliable, volatile, automatic liveliness,
/// infinite deadline, lifespan and lease duration). Written as the channels'
/// `offered_qos_profiles` metadata (as the rosbag2 MCAP plugin does) and in a bag's
/// `metadata.yaml`; readers match the two.
pub const QOS_PROFILE_YAML: &str = "- history: keep_last
  depth: 10
  reliability: reliable
  durability: volatile
  deadline:
    sec: 9223372036
    nsec: 854775807
  lifespan:
    sec: 9223372036
    nsec: 854775807
  liveliness: automatic
  liveliness_lease_duration:
    sec: 9223372036
    nsec: 854775807
  avoid_ros_namespace_conventions: false
";

/// ROS 2 type name of the `/imu` topic.
pub const IMU_TYPE: &str = "sensor_msgs/msg/Imu";
/// ROS 2 type name of the `/odom` topic.
pub const ODOMETRY_TYPE: &str = "nav_msgs/msg/Odometry";
/// ROS 2 type name of the `/fix` topic.
pub const NAV_SAT_FIX_TYPE: &str = "sensor_msgs/msg/NavSatFix";

/// Writes `/imu` (`sensor_msgs/msg/Imu`, frame `base_link`), `/odom`
/// (`nav_msgs/msg/Odometry`, frame `odom`, child `base_link`) and `/fix`
/// (`sensor_msgs/msg/NavSatFix`, frame `gnss`) channels.
pub struct McapWriter<W: Write + Seek> {
    w: mcap::Writer<W>,
    imu: u16,
    odom: u16,
    fix: u16,
    seq: u32,
    stats: McapStats,
}

impl<W: Write + Seek> McapWriter<W> {
    /// Starts the file with chunks compressed as `compression` and registers the schemas and
    /// channels.
    pub fn new(out: W, compression: McapCompression) -> Result<Self, McapError> {
        let compression = match compression {
            McapCompression::Zstd => Some(mcap::Compression::Zstd),
            McapCompression::Lz4 => Some(mcap::Compression::Lz4),
            McapCompression::None => None,
        };
        let mut w = mcap::WriteOptions::new()
            .compression(compression)
            .profile("ros2")
            .create(out)?;
        let meta = BTreeMap::from([(
            "offered_qos_profiles".to_string(),
            QOS_PROFILE_YAML.to_string(),
        )]);
        let mut channel = |ty: &str, schema: String, topic: &str| -> Result<u16, McapError> {
            let id = w.add_schema(ty, "ros2msg", schema.as_bytes())?;
            Ok(w.add_channel(id, topic, "cdr", &meta)?)
        };
        let imu = channel(IMU_TYPE, imu_schema(), "/imu")?;
        let odom = channel(ODOMETRY_TYPE, odometry_schema(), "/odom")?;
        let fix = channel(NAV_SAT_FIX_TYPE, nav_sat_fix_schema(), "/fix")?;
        Ok(McapWriter {
            w,
            imu,
            odom,
            fix,
            seq: 0,
            stats: McapStats::default(),
        })
    }

    fn write(&mut self, channel_id: u16, t_s: f64, data: &[u8]) -> Result<(), McapError> {
        if !(t_s.is_finite() && t_s >= 0.0) {
            return Err(McapError::BadTime(t_s));
        }
        let ns = (t_s * 1e9).round() as u64;
        self.seq = self.seq.wrapping_add(1);
        self.w.write_to_known_channel(
            &mcap::records::MessageHeader {
                channel_id,
                sequence: self.seq,
                log_time: ns,
                publish_time: ns,
            },
            data,
        )?;
        let topic = if channel_id == self.imu {
            &mut self.stats.imu
        } else if channel_id == self.odom {
            &mut self.stats.odom
        } else {
            &mut self.stats.fix
        };
        topic.add(ns);
        Ok(())
    }

    /// Writes one Imu message on `/imu`.
    pub fn write_imu(&mut self, m: &ImuMsg) -> Result<(), McapError> {
        let d = encode_imu(m, "base_link");
        self.write(self.imu, m.t_s, &d)
    }

    /// Writes one Odometry message on `/odom`.
    pub fn write_odometry(&mut self, m: &OdometryMsg) -> Result<(), McapError> {
        let d = encode_odometry(m, "odom", "base_link");
        self.write(self.odom, m.t_s, &d)
    }

    /// Writes one NavSatFix message on `/fix`.
    pub fn write_nav_sat_fix(&mut self, m: &NavSatFixMsg) -> Result<(), McapError> {
        let d = encode_nav_sat_fix(m, "gnss");
        self.write(self.fix, m.t_s, &d)
    }

    /// Writes the summary and footer; returns what was written.
    pub fn finish(mut self) -> Result<McapStats, McapError> {
        self.w.finish()?;
        Ok(self.stats)
    }
}
