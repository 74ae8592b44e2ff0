//! Scenario errors, seeds and Monte Carlo runs, and the raw GNSS output checked by SPP.

use super::gnss_raw::DEFAULT_NAV;
use super::{run, Config, Plan};
use crate::progress::Silent;
use sextant::earth::Lla;
use sextant::gnss::ephemeris::EphemerisStore;
use sextant::gnss::GpsTime;
use std::path::{Path, PathBuf};

/// Plans `config` and runs it `runs` times into `out`.
fn simulate(config: &Config, runs: usize, out: &Path) -> anyhow::Result<()> {
    run(&Plan::load(config)?, runs, out, &Silent).map(|_| ())
}

fn run_text(name: &str, toml_text: &str, out: &Path) -> anyhow::Result<()> {
    let dir = std::env::temp_dir().join(format!("sextant-sim-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let path = dir.join(name);
    std::fs::write(&path, toml_text)?;
    let config = Config {
        scenario: Some(path),
        imu_rate_hz: Some(50.0),
        ..Config::default()
    };
    simulate(&config, 1, out)
}

const HEAD: &str = "[trajectory]\nstart_lat_deg = 47.0\nstart_lon_deg = 8.0\n\n";

#[test]
fn bad_input_names_line_and_field() {
    let out = std::env::temp_dir().join("sextant-sim-bad");
    let turn = format!("{HEAD}[[segment]]\ntype = \"accelerate\"\nspeed_m_s = 30.0\n\n[[segment]]\ntype = \"turn\"\nby_deg = 90.0\nradius_m = 20.0\n");
    let e = run_text("turn.toml", &turn, &out).unwrap_err().to_string();
    assert!(
        e.contains("turn.toml:12:") && e.contains("segment 2") && e.contains("radius_m"),
        "{e}"
    );
    let neg = format!("{HEAD}[[segment]]\ntype = \"hold\"\nduration_s = -5\n");
    let e = run_text("neg.toml", &neg, &out).unwrap_err().to_string();
    assert!(
        e.contains("neg.toml:7:") && e.contains("duration_s") && e.contains("negative"),
        "{e}"
    );
    let unknown = format!("{HEAD}[[segment]]\ntype = \"hold\"\nduraton_s = 5\n");
    let e = run_text("unknown.toml", &unknown, &out)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("line 5") && e.contains("unknown field `duraton_s`"),
        "{e}"
    );
    let both = format!("{HEAD}[[segment]]\ntype = \"accelerate\"\nspeed_m_s = 5.0\n[[segment]]\ntype = \"turn\"\nby_deg = 9.0\n");
    let e = run_text("both.toml", &both, &out).unwrap_err().to_string();
    assert!(
        e.contains("both.toml:8:") && e.contains("rate_deg_s"),
        "{e}"
    );
}

#[test]
fn monte_carlo_run_k_uses_seed_plus_k() {
    let text = format!("seed = 10\n{HEAD}[gnss]\nrate_hz = 5.0\n\n[[segment]]\ntype = \"hold\"\nduration_s = 2.0\n");
    let dir = std::env::temp_dir().join(format!("sextant-sim-mc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("mc.toml");
    std::fs::write(&path, text).unwrap();
    let config = |seed| Config {
        scenario: Some(path.clone()),
        imu_rate_hz: Some(50.0),
        seed,
        ..Config::default()
    };
    simulate(&config(None), 3, &dir.join("mc")).unwrap();
    simulate(&config(Some(11)), 1, &dir.join("single")).unwrap();
    let read = |p: PathBuf| std::fs::read(p).unwrap();
    assert_eq!(
        read(dir.join("mc/run_001/imu.csv")),
        read(dir.join("single/imu.csv"))
    );
    assert_ne!(
        read(dir.join("mc/run_000/imu.csv")),
        read(dir.join("mc/run_001/imu.csv"))
    );
    assert_eq!(
        read(dir.join("mc/run_002/truth.csv")),
        read(dir.join("single/truth.csv"))
    );
}

#[test]
fn output_is_deterministic_from_the_seed() {
    let text = format!("seed = 5\n{HEAD}[gnss]\nrate_hz = 5.0\n\n[[segment]]\ntype = \"accelerate\"\nspeed_m_s = 5.0\n\n[[segment]]\ntype = \"turn\"\nby_deg = 45.0\nrate_deg_s = 10.0\n");
    let base = std::env::temp_dir().join(format!("sextant-sim-det-{}", std::process::id()));
    let (a, b) = (base.join("a"), base.join("b"));
    run_text("det.toml", &text, &a).unwrap();
    run_text("det.toml", &text, &b).unwrap();
    for f in ["imu.csv", "gnss.csv", "truth.csv"] {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(!x.is_empty());
        assert_eq!(x, y, "{f} differs between identical runs");
    }
    let header = std::fs::read_to_string(a.join("truth.csv")).unwrap();
    assert!(header.starts_with(
        "t_s,lat_deg,lon_deg,alt_m,vn_m_s,ve_m_s,vd_m_s,roll_deg,pitch_deg,yaw_deg\n"
    ));
}

/// Raw measurements from the built-in (real, 2005) GPS ephemeris with every error off but
/// the receiver clock, the atmosphere on: SPP with the same models on the rows of
/// `gnss_raw.csv` gives back the truth position of `truth.csv`.
#[test]
fn gnss_raw_csv_round_trips_through_spp() {
    use sextant::gnss::spp::{solve, IonoModel, Measurement, SignalKind, SppOptions};
    use sextant::gnss::SatId;
    let head = "[trajectory]\nstart_lat_deg = 35.1656\nstart_lon_deg = 139.6134\nstart_alt_m = 70.0\n\n[gnss]\nenabled = false\n\n";
    let raw = "[gnss_raw]\nstart_gps_week = 1316\nstart_gps_sow = 519000.0\nelevation_mask_deg = 5.0\nclock_h0_s = 0.0\nclock_h_minus2_per_s = 0.0\ncode_sigma_m = 0.0\nphase_sigma_m = 0.0\ndoppler_sigma_hz = 0.0\nmultipath_sigma_m = 0.0\n";
    let text = format!("{head}{raw}\n[[segment]]\ntype = \"hold\"\nduration_s = 1.0\n");
    let out = std::env::temp_dir().join(format!("sextant-sim-raw-{}", std::process::id()));
    run_text("raw.toml", &text, &out).unwrap();
    let csv = std::fs::read_to_string(out.join("gnss_raw.csv")).unwrap();
    let mut lines = csv.lines();
    let cols: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| cols.iter().position(|c| *c == name).unwrap();
    let rows: Vec<Vec<&str>> = lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|r| r[col("t_s")] == "0.0")
        .collect();
    assert!(rows.len() >= 6, "{} satellites", rows.len());
    let num = |r: &Vec<&str>, name: &str| r[col(name)].parse::<f64>().unwrap();
    let meas: Vec<Measurement> = rows
        .iter()
        .map(|r| Measurement {
            sat: r[col("sat")].parse::<SatId>().unwrap(),
            pseudorange_m: num(r, "pseudorange_m"),
            signal: SignalKind::Single { band: 1 },
            frequency_hz: num(r, "frequency_hz"),
            doppler_hz: Some(num(r, "doppler_hz")),
            phase_cycles: None,
            loss_of_lock: false,
        })
        .collect();
    let t_rx = GpsTime::new(1316, num(&rows[0], "t_gps_s")).unwrap();
    let nav =
        sextant_io::rinex::read_nav_from(std::io::Cursor::new(DEFAULT_NAV.as_bytes()), "built-in")
            .unwrap();
    let mut eph = EphemerisStore::new();
    nav.ephemerides.iter().for_each(|e| eph.insert(*e));
    let options = SppOptions {
        elevation_mask_rad: 0.0,
        iono: IonoModel::Klobuchar(nav.klobuchar.unwrap()),
        troposphere: true,
        raim: None,
        ..SppOptions::default()
    };
    let sol = solve(&t_rx, &meas, &eph, &options, None).unwrap();
    let truth = Lla::from_degrees(35.1656, 139.6134, 70.0)
        .unwrap()
        .to_ecef();
    let err = (sol.position.vector() - truth.vector()).norm();
    assert!(err < 1e-3, "position error {err} m");
    let clock = num(&rows[0], "truth_clock_bias_s") * sextant::gnss::SPEED_OF_LIGHT_M_S;
    assert!((sol.clock_bias_m - clock).abs() < 1e-3);

    // Outside the ephemeris validity: a clear error.
    let late = raw.replace("1316", "1317").replace("519000.0", "100000.0");
    let text = format!("{head}{late}\n[[segment]]\ntype = \"hold\"\nduration_s = 1.0\n");
    let e = format!("{:#}", run_text("late.toml", &text, &out).unwrap_err());
    assert!(e.contains("outside the validity"), "{e}");
}

/// A run whose output folder would replace one of its inputs (here a recorded trajectory
/// read from a previous run's `truth.csv`, in the same folder and in a Monte Carlo run
/// folder) is refused before anything is written; the input stays byte for byte.
#[test]
fn outputs_never_replace_an_input() {
    let dir = std::env::temp_dir().join(format!("sextant-sim-inputs-{}", std::process::id()));
    let text =
        format!("{HEAD}[gnss]\nrate_hz = 5.0\n\n[[segment]]\ntype = \"hold\"\nduration_s = 2.0\n");
    run_text("first.toml", &text, &dir).unwrap();
    let truth = std::fs::read(dir.join("truth.csv")).unwrap();
    let scenario = dir.join("again.toml");
    std::fs::write(&scenario, "[trajectory]\nrecorded = \"truth.csv\"\n").unwrap();
    let config = Config {
        scenario: Some(scenario.clone()),
        imu_rate_hz: Some(50.0),
        ..Config::default()
    };
    let e = simulate(&config, 1, &dir).unwrap_err().to_string();
    assert!(e.contains("refusing to overwrite an input"), "{e}");
    std::fs::create_dir_all(dir.join("run_001")).unwrap();
    std::fs::copy(dir.join("truth.csv"), dir.join("run_001/gnss.csv")).unwrap();
    std::fs::write(&scenario, "[trajectory]\nrecorded = \"run_001/gnss.csv\"\n").unwrap();
    let e = simulate(&config, 2, &dir).unwrap_err().to_string();
    assert!(e.contains("refusing to overwrite an input"), "{e}");
    assert_eq!(std::fs::read(dir.join("truth.csv")).unwrap(), truth);
    // Every file a run writes is one the check knows.
    for e in std::fs::read_dir(&dir).unwrap().flatten() {
        let name = e.file_name().into_string().unwrap();
        if name.ends_with(".csv") || name.ends_with(".obs") || name.ends_with(".rnx") {
            assert!(
                super::output::OUTPUT_FILES.contains(&name.as_str()),
                "{name}"
            );
        }
    }
}
