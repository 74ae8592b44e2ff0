//! ROS 2 bag directories: the file layout of `ros2 bag record -s mcap -o DIR` and the counts
//! and times in `metadata.yaml`. (Reading them back with the outside reader, PyPI `rosbags`,
//! is done by `.ci/export_test.sh`.)

use sextant_io::export::mcap::{ImuMsg, McapCompression, OdometryMsg};
use sextant_io::export::ros2bag::Ros2BagWriter;

#[test]
fn bag_directory_has_metadata_and_one_mcap() {
    let dir = std::env::temp_dir().join(format!("sextant_bag_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let bag = dir.join("run_7");
    let mut w = Ros2BagWriter::create(&bag, McapCompression::default()).unwrap();
    for k in 0..5 {
        w.mcap()
            .write_imu(&ImuMsg {
                t_s: 1.7e9 + 0.01 * f64::from(k),
                ..Default::default()
            })
            .unwrap();
    }
    w.mcap()
        .write_odometry(&OdometryMsg {
            t_s: 1.7e9 + 1.0,
            position_enu_m: [0.0; 3],
            orientation_xyzw: [0.0, 0.0, 0.0, 1.0],
            linear_flu_m_s: [0.0; 3],
            angular_flu_rad_s: [0.0; 3],
            pose_covariance: [0.0; 36],
            twist_covariance: [0.0; 36],
        })
        .unwrap();
    let stats = w.finish().unwrap();
    assert_eq!((stats.imu.count, stats.odom.count), (5, 1));
    let mcap = std::fs::read(bag.join("run_7_0.mcap")).unwrap();
    assert_eq!(&mcap[..8], b"\x89MCAP0\r\n");
    let y = std::fs::read_to_string(bag.join("metadata.yaml")).unwrap();
    let start = 1_700_000_000_000_000_000u64;
    for want in [
        "rosbag2_bagfile_information:\n  version: 9\n  storage_identifier: mcap\n".to_string(),
        format!("  duration:\n    nanoseconds: 1000000000\n  starting_time:\n    nanoseconds_since_epoch: {start}\n  message_count: 6\n"),
        "        name: /imu\n        type: sensor_msgs/msg/Imu\n        serialization_format: cdr\n".to_string(),
        "      message_count: 5\n".to_string(),
        "        name: /odom\n        type: nav_msgs/msg/Odometry\n".to_string(),
        "      message_count: 1\n".to_string(),
        "        name: /fix\n        type: sensor_msgs/msg/NavSatFix\n".to_string(),
        "      message_count: 0\n".to_string(),
        "  relative_file_paths:\n    - run_7_0.mcap\n  files:\n    - path: run_7_0.mcap\n".to_string(),
        "          - history: keep_last\n            depth: 10\n".to_string(),
    ] {
        assert!(y.contains(&want), "metadata.yaml lacks {want:?}:\n{y}");
    }
    // /imu is listed before /odom (MCAP channel ids 1 and 2).
    assert!(y.find("name: /imu").unwrap() < y.find("name: /odom").unwrap());
    let _ = std::fs::remove_dir_all(&dir);
}
