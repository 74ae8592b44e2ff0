//! The Allan workflow chains: `simulate` writes a static log, `allan --noise-toml` writes the
//! `[imu.noise]` table, and that file is the input of `ahrs --config` and, inside `[imu]`, of
//! `simulate`, whose log gives the same noise back.

mod common;

use std::path::{Path, PathBuf};

use common::{sextant, stdout_of};
use sextant_pipeline::ahrs::load_params;

const ARW_DEG_PER_SQRT_HR: f64 = 0.3;
const VRW_M_S_PER_SQRT_HR: f64 = 0.06;

fn workdir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("sextant-allan-chain-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A 20-minute static scenario at 100 Hz with only white noise and a bias drift, plus `extra`
/// lines at the end of `[imu]`.
fn scenario(dir: &Path, name: &str, imu: &str, extra: &str) -> PathBuf {
    let text = format!(
        "seed = 7\n\n[trajectory]\nstart_lat_deg = 47.0\nstart_lon_deg = 8.0\nstart_alt_m = 400.0\n\
         start_heading_deg = 0.0\n\n[gnss]\nenabled = false\n\n[[segment]]\ntype = \"hold\"\n\
         duration_s = 1200.0\n\n[imu]\ngrade = \"ideal\"\nrate_hz = 100.0\n{imu}\n{extra}\n"
    );
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// The white-noise terms of `allan --json` on `csv`: (worst gyro ARW °/√h, worst VRW m/s/√h).
fn white_terms(csv: &Path) -> (f64, f64) {
    let json: serde_json::Value =
        serde_json::from_str(&stdout_of(&["allan", csv.to_str().unwrap(), "--json"])).unwrap();
    let worst = |prefix: &str, key: &str| {
        json.as_object()
            .unwrap()
            .iter()
            .filter(|(k, _)| k.starts_with(prefix))
            .map(|(_, v)| v[key].as_f64().unwrap())
            .fold(0.0, f64::max)
    };
    (
        worst("gyr_", "arw_deg_per_sqrt_hr"),
        worst("acc_", "vrw_m_s_per_sqrt_hr"),
    )
}

#[test]
fn simulate_allan_ahrs_and_simulate_chain() {
    let dir = workdir();
    let d = |p: &str| dir.join(p).to_str().unwrap().to_string();
    let first = scenario(
        &dir,
        "first.toml",
        &format!(
            "arw_deg_per_sqrt_hr = {ARW_DEG_PER_SQRT_HR}\nvrw_m_s_per_sqrt_hr = {VRW_M_S_PER_SQRT_HR}"
        ),
        "",
    );
    stdout_of(&["simulate", first.to_str().unwrap(), "-o", &d("a")]);
    let imu = dir.join("a/imu.csv");
    stdout_of(&[
        "allan",
        imu.to_str().unwrap(),
        "--noise-toml",
        &d("noise.toml"),
    ]);
    let table = std::fs::read_to_string(dir.join("noise.toml")).unwrap();
    assert!(table.starts_with("[imu.noise]"), "{table}");
    assert!(
        table.contains("gyro_noise = \"") && table.contains(" deg/s/rtHz\""),
        "{table}"
    );
    assert!(
        table.contains("accel_noise = \"") && table.contains(" ug/rtHz\""),
        "{table}"
    );

    // ahrs --config reads the table: the filter's gyro noise is the identified density.
    let params = load_params(Some(&dir.join("noise.toml")), None, None).unwrap();
    let want = ARW_DEG_PER_SQRT_HR.to_radians() / 60.0;
    assert!(
        (params.gyr_noise_rad_s_sqrt_hz / want - 1.0).abs() < 0.05,
        "{} vs {want}",
        params.gyr_noise_rad_s_sqrt_hz
    );
    stdout_of(&[
        "ahrs",
        imu.to_str().unwrap(),
        "--no-mag",
        "--config",
        &d("noise.toml"),
        "-o",
        &d("ahrs.csv"),
    ]);

    // ins --config reads it as it is: the filter's ARW and VRW are the identified terms.
    let ins = sextant_pipeline::ins::config::load(Some(&dir.join("noise.toml"))).unwrap();
    let (ins_arw, ins_vrw) = (
        ins.params.gyro_arw_deg_per_sqrt_hr,
        ins.params.accel_vrw_m_s_per_sqrt_hr,
    );
    assert!(
        (ins_arw / ARW_DEG_PER_SQRT_HR - 1.0).abs() < 0.05,
        "ins ARW {ins_arw}"
    );
    assert!(
        (ins_vrw / VRW_M_S_PER_SQRT_HR - 1.0).abs() < 0.05,
        "ins VRW {ins_vrw}"
    );

    // simulate reads it inside [imu]: the second log has the same white noise.
    let second = scenario(&dir, "second.toml", "", &table);
    stdout_of(&["simulate", second.to_str().unwrap(), "-o", &d("b")]);
    let (arw, vrw) = white_terms(&dir.join("b/imu.csv"));
    assert!((arw / ARW_DEG_PER_SQRT_HR - 1.0).abs() < 0.05, "ARW {arw}");
    assert!((vrw / VRW_M_S_PER_SQRT_HR - 1.0).abs() < 0.05, "VRW {vrw}");

    // A value of the wrong kind names the file, the line and the key.
    let bad = scenario(
        &dir,
        "bad.toml",
        "",
        "[imu.noise]\ngyro_noise = \"5 deg/h\"",
    );
    let out = sextant(&["simulate", bad.to_str().unwrap(), "-o", &d("c")]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.toml:")
            && err.contains("imu.noise.gyro_noise")
            && err.contains("angular rate"),
        "{err}"
    );
    std::fs::write(
        dir.join("bad_ahrs.toml"),
        "[imu.noise]\naccel_noise = \"3 s\"\n",
    )
    .unwrap();
    let err = load_params(Some(&dir.join("bad_ahrs.toml")), None, None)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("imu.noise.accel_noise") && err.contains("time"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
