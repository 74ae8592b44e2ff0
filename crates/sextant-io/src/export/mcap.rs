//! MCAP files (Foxglove's `mcap` crate, uncompressed chunks) with ROS 2 messages in CDR
//! encoding (`ros2msg` schemas, `cdr` message encoding), which Foxglove, PlotJuggler and
//! `ros2 bag` read: `sensor_msgs/msg/Imu` and `nav_msgs/msg/Odometry`.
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

/// A `nav_msgs/msg/Odometry` message (covariances zero: unknown).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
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
    c.f64s(&[0.0; 36]);
    c.f64s(&m.linear_flu_m_s);
    c.f64s(&m.angular_flu_rad_s);
    c.f64s(&[0.0; 36]);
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

/// Writes `/imu` (`sensor_msgs/msg/Imu`, frame `base_link`) and `/odom`
/// (`nav_msgs/msg/Odometry`, frame `odom`, child `base_link`) channels.
pub struct McapWriter<W: Write + Seek> {
    w: mcap::Writer<W>,
    imu: u16,
    odom: u16,
    seq: u32,
    stats: McapStats,
}

impl<W: Write + Seek> McapWriter<W> {
    /// Starts the file and registers the schemas and channels.
    pub fn new(out: W) -> Result<Self, McapError> {
        let mut w = mcap::WriteOptions::new()
            .compression(None)
            .profile("ros2")
            .create(out)?;
        let si = w.add_schema(IMU_TYPE, "ros2msg", imu_schema().as_bytes())?;
        let so = w.add_schema(ODOMETRY_TYPE, "ros2msg", odometry_schema().as_bytes())?;
        let meta = BTreeMap::from([(
            "offered_qos_profiles".to_string(),
            QOS_PROFILE_YAML.to_string(),
        )]);
        let imu = w.add_channel(si, "/imu", "cdr", &meta)?;
        let odom = w.add_channel(so, "/odom", "cdr", &meta)?;
        Ok(McapWriter {
            w,
            imu,
            odom,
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
        if channel_id == self.imu {
            self.stats.imu.add(ns);
        } else {
            self.stats.odom.add(ns);
        }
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

    /// Writes the summary and footer; returns what was written.
    pub fn finish(mut self) -> Result<McapStats, McapError> {
        self.w.finish()?;
        Ok(self.stats)
    }
}
