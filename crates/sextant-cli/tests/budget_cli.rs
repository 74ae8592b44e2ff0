//! End-to-end tests of `sextant budget`: the example command lines, their JSON keys,
//! and the messages and exit status on bad input.

mod common;

use common::{stderr_of_failure as fails, stdout_of as ok};

#[test]
fn ins_tables_and_json() {
    let text = ok(&[
        "budget",
        "ins",
        "--grade",
        "tactical",
        "--times",
        "1,10,60,600,3600",
    ]);
    assert!(
        text.contains("horizontal channel") && text.contains("vertical channel"),
        "{text}"
    );
    assert!(text.contains("gyro_bias"), "{text}");
    let v: serde_json::Value =
        serde_json::from_str(&ok(&["budget", "ins", "--grade", "tactical", "--json"])).unwrap();
    assert_eq!(v["times_s"].as_array().unwrap().len(), 5);
    for ch in ["horizontal", "vertical"] {
        for key in [
            "attitude_error_deg",
            "velocity_error_m_s",
            "position_error_m",
            "terms",
        ] {
            assert!(!v[ch][key].is_null(), "{ch}.{key}");
        }
    }
}

#[test]
fn other_calculators_run() {
    let g = ok(&["budget", "gnss", "--sbas", "--dop", "1.8"]);
    assert!(g.contains("UERE") && g.contains("3.64 m"), "{g}");
    let h = ok(&[
        "budget",
        "heading",
        "--baseline-m",
        "1.0",
        "--rel-pos-err-m",
        "0.005",
    ]);
    assert!(h.contains("0.2865°"), "{h}");
    let s = ok(&[
        "budget",
        "serial",
        "--baud",
        "460800",
        "--messages",
        "VNINS@50,VNIMU@200",
    ]);
    assert!(s.contains("fits: 63.2 %"), "{s}");
    let r = ok(&[
        "budget",
        "rf",
        "--lna-gain-db",
        "28",
        "--cable",
        "lmr240:10",
    ]);
    assert!(r.contains("margin"), "{r}");
    let n = ok(&["budget", "noise", "--arw", "0.03deg/rthr", "--time", "100"]);
    assert!(n.contains("0.005"), "{n}");
}

#[test]
fn bad_input_gets_a_clear_message() {
    let e = fails(&["budget", "ins", "--grade", "military"]);
    assert!(
        e.contains("unknown IMU grade; accepted: consumer, industrial"),
        "{e}"
    );
    let e = fails(&["budget", "ins", "--grade", "tactical", "--times", "-1"]);
    assert!(e.contains("must be ≥ 0 s, got -1"), "{e}");
    let e = fails(&[
        "budget",
        "serial",
        "--baud",
        "115200",
        "--framing",
        "8N1",
        "--messages",
        "VNINS@50,VNIMU@200",
    ]);
    assert!(
        e.contains("use at least 460800 baud, or drop VNIMU@200Hz"),
        "{e}"
    );
    let e = fails(&[
        "budget",
        "serial",
        "--framing",
        "8X1",
        "--messages",
        "GGA@1",
    ]);
    assert!(e.contains("--framing '8X1'"), "{e}");
}
