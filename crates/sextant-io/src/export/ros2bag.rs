//! ROS 2 bag directories as `ros2 bag record -s mcap -o DIR` leaves them: `DIR/DIR_0.mcap`
//! (the [`McapWriter`] file: `/imu`, `/odom` and `/fix`, CDR) and `DIR/metadata.yaml`, the
//! `rosbag2_bagfile_information` of rosbag2 (format version 9: storage `mcap`, start time and
//! duration in ns, per-topic type, serialization format `cdr`, offered QoS profiles and message
//! count, the file list). `ros2 bag info/play` and the `rosbags` Python library open the
//! directory; tools that read MCAP open the `.mcap` inside.
//!
//! The QoS profile is [`QOS_PROFILE_YAML`] (also in the MCAP channel metadata);
//! `type_description_hash` is left empty (allowed: rosbag2 writes an empty hash for types it
//! has no description for).

use std::fmt::Write as _;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use super::mcap::{
    McapCompression, McapError, McapStats, McapWriter, TopicStats, QOS_PROFILE_YAML,
};

/// Errors writing a bag directory.
#[derive(Debug, thiserror::Error)]
pub enum Ros2BagError {
    /// Creating the directory or a file.
    #[error("{path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The directory has no usable name (`/`, `..`).
    #[error("bag directory `{0}`: expected a path ending in a directory name")]
    BadName(String),
    /// From the MCAP writer.
    #[error(transparent)]
    Mcap(#[from] McapError),
}

/// A bag directory being written.
pub struct Ros2BagWriter {
    dir: PathBuf,
    file_name: String,
    mcap: McapWriter<BufWriter<File>>,
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> Ros2BagError + '_ {
    move |source| Ros2BagError::Io {
        path: path.display().to_string(),
        source,
    }
}

impl Ros2BagWriter {
    /// Creates `dir` (and parents) and `dir/<name>_0.mcap` (chunks compressed as
    /// `compression`), `<name>` being the directory's last component.
    pub fn create(dir: &Path, compression: McapCompression) -> Result<Self, Ros2BagError> {
        let name = dir
            .file_name()
            .and_then(|n| n.to_str())
            .ok_or_else(|| Ros2BagError::BadName(dir.display().to_string()))?;
        std::fs::create_dir_all(dir).map_err(io_err(dir))?;
        let file_name = format!("{name}_0.mcap");
        let path = dir.join(&file_name);
        let f = File::create(&path).map_err(io_err(&path))?;
        Ok(Ros2BagWriter {
            dir: dir.to_path_buf(),
            file_name,
            mcap: McapWriter::new(BufWriter::new(f), compression)?,
        })
    }

    /// The MCAP writer of the bag's single file.
    pub fn mcap(&mut self) -> &mut McapWriter<BufWriter<File>> {
        &mut self.mcap
    }

    /// Finishes the MCAP file and writes `metadata.yaml`.
    pub fn finish(self) -> Result<McapStats, Ros2BagError> {
        let stats = self.mcap.finish()?;
        let path = self.dir.join("metadata.yaml");
        std::fs::write(&path, metadata_yaml(&self.file_name, &stats)).map_err(io_err(&path))?;
        Ok(stats)
    }
}

/// The `metadata.yaml` text for one MCAP file `file_name` holding `stats`. Every topic is
/// listed (as `ros2 bag record` lists every recorded topic, with 0 messages if none), in the
/// order of the MCAP channel ids, which readers such as `rosbags` match them by.
pub fn metadata_yaml(file_name: &str, stats: &McapStats) -> String {
    let all: TopicStats = stats.imu.merge(&stats.odom).merge(&stats.fix);
    let duration = all.last_ns - all.first_ns;
    let qos: String = QOS_PROFILE_YAML
        .lines()
        .map(|l| format!("          {l}\n"))
        .collect();
    let mut y = String::new();
    // Writing into a String cannot fail.
    let _ = write!(
        y,
        "rosbag2_bagfile_information:\n  version: 9\n  storage_identifier: mcap\n  \
         duration:\n    nanoseconds: {duration}\n  starting_time:\n    \
         nanoseconds_since_epoch: {}\n  message_count: {}\n  topics_with_message_count:\n",
        all.first_ns, all.count
    );
    for (name, ty, t) in stats.topics() {
        let _ = write!(
            y,
            "    - topic_metadata:\n        name: {name}\n        type: {ty}\n        \
             serialization_format: cdr\n        offered_qos_profiles:\n{qos}        \
             type_description_hash: \"\"\n      message_count: {}\n",
            t.count
        );
    }
    let _ = write!(
        y,
        "  compression_format: \"\"\n  compression_mode: \"\"\n  relative_file_paths:\n    \
         - {file_name}\n  files:\n    - path: {file_name}\n      starting_time:\n        \
         nanoseconds_since_epoch: {}\n      duration:\n        nanoseconds: {duration}\n      \
         message_count: {}\n  custom_data: ~\n  ros_distro: \"\"\n",
        all.first_ns, all.count
    );
    y
}
