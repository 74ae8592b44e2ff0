//! RTKLIB `.pos` (every output variant), the project GNSS, IMU and truth CSV schemas: values,
//! agreement of the walk's `.pos` with its `gnss.csv` conversion row by row, and error
//! messages. Fixtures: tools/gen_nav_input_fixtures.py (the ECEF variant converted with
//! pymap3d).

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use sextant_io::nav_input::{
    GeoidSeparation, GnssCsvReader, GnssQuality, GnssRecord, ImuCsvReader, ImuData, PosFormat,
    PosHeight, PosTimeScale, RecordSource, RtklibPosReader, TruthCsvReader,
};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/nav_input")
        .join(name)
}

fn drain<R: RecordSource>(mut r: R) -> Vec<R::Item> {
    let mut out = Vec::new();
    while let Some(x) = r.next_record().unwrap() {
        out.push(x);
    }
    out
}

fn temp(name: &str, content: &str) -> PathBuf {
    let p = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::write(&p, content).unwrap();
    p
}

/// The message of the first error, from opening or from reading.
fn error_of<R: RecordSource>(opened: Result<R, sextant_io::nav_input::NavInputError>) -> String {
    let mut r = match opened {
        Err(e) => return e.to_string(),
        Ok(r) => r,
    };
    loop {
        match r.next_record() {
            Ok(Some(_)) => {}
            Ok(None) => panic!("expected an error"),
            Err(e) => return e.to_string(),
        }
    }
}

fn close(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64) -> bool {
    (a - b).amax() <= tol
}

/// The walk's geoid separation N: its `.pos` heights are the receiver's sea-level heights
/// (NAV-PVT hMSL), its `gnss.csv` heights ellipsoidal, h = H + N with N from the data README.
const WALK_GEOID_SEPARATION_M: f64 = -21.387;

/// The walk's `.pos`, read with its heights above sea level.
fn open_walk_pos(path: impl AsRef<Path>) -> RtklibPosReader {
    RtklibPosReader::open(path)
        .unwrap()
        .heights(PosHeight::AboveSeaLevel(GeoidSeparation::ConstantM(
            WALK_GEOID_SEPARATION_M,
        )))
}

/// `.pos` and its CSV conversion agree: time bit for bit (both are the correctly rounded
/// decimal), position to the .pos's 7 decimals, height to 1 µm once the geoid separation is
/// added, velocity (ENU → NED) to 1e-4 m/s (the CSV's
/// 4 decimals), σ to 1e-4, quality and satellites exactly.
fn assert_agree(pos: &[GnssRecord], csv: &[GnssRecord]) {
    assert_eq!(pos.len(), csv.len());
    for (p, c) in pos.iter().zip(csv) {
        assert_eq!(p.t_s.to_bits(), c.t_s.to_bits(), "line {}", p.line);
        assert!((p.lat_deg - c.lat_deg).abs() < 1e-9 && (p.lon_deg - c.lon_deg).abs() < 1e-9);
        assert!((p.alt_m - c.alt_m).abs() < 1e-6);
        assert!(
            close(&p.v_ned_m_s.unwrap(), &c.v_ned_m_s.unwrap(), 0.6e-4),
            "line {}",
            p.line
        );
        assert!(close(
            &p.sigma_ned_m.unwrap(),
            &c.sigma_ned_m.unwrap(),
            0.6e-4
        ));
        assert!(close(
            &p.sigma_v_ned_m_s.unwrap(),
            &c.sigma_v_ned_m_s.unwrap(),
            0.6e-4
        ));
        assert_eq!((p.quality, p.n_sat), (c.quality, c.n_sat));
    }
}

#[test]
fn rtklib_pos_agrees_with_the_walk_csv_row_by_row() {
    let reader = open_walk_pos(data("walk.pos"));
    assert_eq!(reader.time_scale(), PosTimeScale::Gpst);
    assert_eq!(reader.position_format(), PosFormat::LlhDegrees);
    assert!(reader.has_velocity());
    let pos = drain(reader);
    let csv = drain(GnssCsvReader::open(data("walk_gnss.csv")).unwrap());
    assert_eq!(pos.len(), 20);
    // 2025/08/28 17:30:39.749 GPST = 1756402239.749 s (GPST, calendar seconds since 1970).
    assert_eq!(pos[0].t_s, 1756402239.749);
    assert_eq!(pos[0].line, 2);
    assert_eq!(pos[0].quality, GnssQuality::Fixed);
    assert_eq!(pos[0].n_sat, Some(25));
    // vu = +0.027 m/s is vd = −0.027.
    assert_eq!(
        pos[0].v_ned_m_s.unwrap(),
        Vector3::new(0.001, -0.002, -0.027)
    );
    assert_eq!(
        pos[0].sigma_ned_m.unwrap(),
        Vector3::new(0.0098995, 0.0098995, 0.01)
    );
    assert_agree(&pos, &csv);

    let shared = &Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/real/rtklibexplorer-walk_0827");
    if shared.join("gnss_1730_sf.pos").is_file() {
        let pos = drain(open_walk_pos(shared.join("gnss_1730_sf.pos")));
        let csv = drain(GnssCsvReader::open(shared.join("sextant-csv/gnss.csv")).unwrap());
        assert_eq!(pos.len(), 536);
        assert_agree(&pos, &csv);
        assert_eq!(pos.last().unwrap().quality, GnssQuality::Float);
    } else {
        eprintln!(
            "note: {} not found; full-file comparison skipped",
            shared.display()
        );
    }
}

/// Sea-level heights with EGM96: each fix gets N at its own position (the library's NGA-spline
/// geoid, itself tested against NGA's INTPT values); about −16.19 m at the walk, 5.2 m from the
/// receiver's coarser model.
#[test]
fn rtklib_sea_level_heights_take_the_egm96_separation() {
    let msl = drain(RtklibPosReader::open(data("walk.pos")).unwrap());
    let h = drain(
        RtklibPosReader::open(data("walk.pos"))
            .unwrap()
            .heights(PosHeight::AboveSeaLevel(GeoidSeparation::Egm96)),
    );
    for (a, b) in msl.iter().zip(&h) {
        let n = sextant::earth::geoid::undulation(a.lat_deg.to_radians(), a.lon_deg.to_radians())
            .unwrap();
        assert_eq!(b.alt_m, a.alt_m + n);
        assert!((n + 16.19).abs() < 0.01, "{n}");
    }
    assert_eq!(
        RtklibPosReader::open(data("walk.pos"))
            .unwrap()
            .heights(PosHeight::Ellipsoidal)
            .next_record()
            .unwrap()
            .unwrap()
            .alt_m,
        msl[0].alt_m
    );
}

#[test]
fn rtklib_output_variants_read_the_same_fixes() {
    let base = drain(RtklibPosReader::open(data("walk.pos")).unwrap());
    for (file, scale, format) in [
        ("walk_utc.pos", PosTimeScale::Utc, PosFormat::LlhDegrees),
        ("walk_week.pos", PosTimeScale::Gpst, PosFormat::LlhDegrees),
        ("walk_dms.pos", PosTimeScale::Gpst, PosFormat::LlhDms),
        ("walk_ecef.pos", PosTimeScale::Gpst, PosFormat::Ecef),
    ] {
        let reader = RtklibPosReader::open(data(file)).unwrap();
        assert_eq!(
            (reader.time_scale(), reader.position_format()),
            (scale, format)
        );
        let v = drain(reader);
        assert_eq!(v.len(), base.len(), "{file}");
        for (a, b) in v.iter().zip(&base) {
            // UTC + 18 leap seconds and week/tow give the same GPST, bit for bit.
            assert_eq!(a.t_s.to_bits(), b.t_s.to_bits(), "{file} line {}", a.line);
            let (tol_deg, tol_m) = if format == PosFormat::Ecef {
                (1e-8, 1e-3)
            } else {
                (1e-9, 0.0)
            };
            assert!(
                (a.lat_deg - b.lat_deg).abs() <= tol_deg,
                "{file}: {} {}",
                a.lat_deg,
                b.lat_deg
            );
            assert!((a.lon_deg - b.lon_deg).abs() <= tol_deg, "{file}");
            assert!(
                (a.alt_m - b.alt_m).abs() <= tol_m,
                "{file}: {} {}",
                a.alt_m,
                b.alt_m
            );
            let tol = if format == PosFormat::Ecef { 2e-7 } else { 0.0 };
            assert!(
                close(&a.v_ned_m_s.unwrap(), &b.v_ned_m_s.unwrap(), tol),
                "{file}"
            );
            assert!(
                close(&a.sigma_ned_m.unwrap(), &b.sigma_ned_m.unwrap(), tol),
                "{file}"
            );
            assert!(close(
                &a.sigma_v_ned_m_s.unwrap(),
                &b.sigma_v_ned_m_s.unwrap(),
                tol
            ));
            assert_eq!((a.quality, a.n_sat), (b.quality, b.n_sat));
        }
    }
}

#[test]
fn rtklib_without_velocity_and_errors() {
    let text = "% program   : RTKPOST\n%  GPST          latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   sde(m)   sdu(m)  sdne(m)  sdeu(m)  sdun(m) age(s)  ratio\n2025/08/28 17:30:39.749   40.096691600 -105.147166500  1601.4350   5  25   1.5000   1.2000   3.0000   0.0000   0.0000   0.0000   0.00    0.0\n2025/08/28 17:30:40.749   40.096691600 -105.147166500  1601.4350   4  25   0.0000   0.0000   0.0000   0.0000   0.0000   0.0000   0.00    0.0\n";
    let v = drain(RtklibPosReader::open(temp("nav_input_novel.pos", text)).unwrap());
    assert_eq!(v.len(), 2);
    assert!(v[0].v_ned_m_s.is_none() && v[0].sigma_v_ned_m_s.is_none());
    assert_eq!(v[0].quality, GnssQuality::Single);
    assert_eq!(v[0].sigma_ned_m, Some(Vector3::new(1.5, 1.2, 3.0)));
    // All-zero σ means "not given".
    assert_eq!((v[1].quality, v[1].sigma_ned_m), (GnssQuality::Dgps, None));

    let lines: Vec<&str> = text.lines().collect();
    let cases = [
        (
            "nav_input_nohdr.pos",
            format!("{}\n", lines[2]),
            ":1: missing column; expected a '%' header line",
        ),
        (
            "nav_input_badnum.pos",
            text.replacen("1601.4350   4", "16o1.4350   4", 1),
            ":4: field 'height(m)': non-numeric value \"16o1.4350\"",
        ),
        (
            "nav_input_back.pos",
            text.replacen("17:30:40.749", "17:30:38.749", 1),
            ":4: field 'GPST': time goes backwards: 1756402238.749 s after 1756402239.749 s",
        ),
        (
            "nav_input_baseline.pos",
            text.replacen("latitude(deg) longitude(deg)  height(m)", "e-baseline(m) n-baseline(m) u-baseline(m)", 1),
            ":2: field 'e-baseline(m)': unknown unit \"e-baseline(m)\"",
        ),
        (
            "nav_input_short.pos",
            text.replacen("   0.00    0.0\n2025/08/28 17:30:40", "\n2025/08/28 17:30:40", 1),
            ":3: expected 15 fields, found 13",
        ),
        (
            "nav_input_baddate.pos",
            text.replacen("2025/08/28 17:30:40.749", "2025/13/28 17:30:40.749", 1),
            ":4: field 'GPST': invalid value \"2025/13/28 17:30:40.749\": a time yyyy/mm/dd hh:mm:ss.sss",
        ),
        (
            "nav_input_nan.pos",
            text.replacen("1.5000", "nan", 1),
            ":3: field 'sdn(m)': value \"nan\" is not finite",
        ),
    ];
    for (name, content, expected) in cases {
        let path = temp(name, &content);
        let message = error_of(RtklibPosReader::open(&path));
        assert!(
            message.starts_with(&path.display().to_string()),
            "{message}"
        );
        assert!(message.contains(expected), "{name}: {message}");
    }
}

#[test]
fn gnss_csv_optional_columns_and_errors() {
    let text = "t_s,lat_deg,lon_deg,alt_m,t_utc,sigma_n_m,sigma_e_m,sigma_d_m,n_sat\n10.0,47.1,8.2,400.5,2024-01-01T00:00:10Z,1,2,3,9\n10.5,47.1,8.2,400.5,x,,,,\n";
    let r = GnssCsvReader::open(temp("nav_input_gnss_ok.csv", text)).unwrap();
    assert!(!r.has_velocity());
    let v = drain(r);
    assert_eq!(v[0].sigma_ned_m, Some(Vector3::new(1.0, 2.0, 3.0)));
    assert_eq!(
        (v[0].n_sat, v[0].quality, v[0].line),
        (Some(9), GnssQuality::Unknown, 2)
    );
    assert_eq!((v[1].sigma_ned_m, v[1].n_sat), (None, None));

    let cases = [
        (
            "t_s,lon_deg,alt_m\n1,2,3\n",
            ":1: field 'lat_deg': missing column; expected lat_deg or lat_rad",
        ),
        (
            "t_s,lat_grad,lon_deg,alt_m\n1,2,3,4\n",
            ":1: field 'lat_grad': unknown unit \"grad\"; accepted: lat_deg, lat_rad",
        ),
        (
            "t_s,lat_deg,lon_deg,alt_m,vn_m_s,ve_m_s\n1,2,3,4,5,6\n",
            ":1: field 'vd_m_s': missing column; expected all of vn_m_s, ve_m_s, vd_m_s or none",
        ),
        (
            "t_s,lat_deg,lon_deg,alt_m\n1,2,3,4\n2,2,3,4x\n",
            ":3: field 'alt_m': non-numeric value \"4x\"",
        ),
        (
            "t_s,lat_deg,lon_deg,alt_m\n1,2,3,4\n0.5,2,3,4\n",
            ":3: field 't_s': time goes backwards: 0.5 s after 1 s on the previous record",
        ),
        (
            "t_s,lat_deg,lon_deg,alt_m\n1,NaN,3,4\n",
            ":2: field 'lat_deg': invalid value \"NaN or empty\": a finite value (rows without a fix need fix = 0)",
        ),
        (
            "t_s,lat_deg,lon_deg,alt_m,fix\n1,NaN,NaN,NaN,0\n2,1,3,4,2\n",
            ":3: field 'fix': invalid value \"2\": 0 (no fix) or 1",
        ),
        (
            "t_s,lat_deg,lon_deg,alt_m,sigma_n_m,sigma_e_m,sigma_d_m\n1,2,3,4,1,,1\n",
            ":2: field 'sigma_e_m': empty field",
        ),
        (
            "t_s,lat_deg,lon_deg,alt_m,fix_quality\n1,2,3,4,1.5\n",
            ":2: field 'fix_quality': invalid value \"1.5\": a non-negative integer",
        ),
        (
            "t_s,lat_deg,lon_deg,alt_m\n1,2,3\n",
            ":2: expected 4 fields, found 3",
        ),
    ];
    for (i, (content, expected)) in cases.iter().enumerate() {
        let path = temp(&format!("nav_input_gnss_err{i}.csv"), content);
        let message = error_of(GnssCsvReader::open(&path));
        assert!(message.contains(expected), "case {i}: {message}");
    }
}

#[test]
fn imu_csv_rates_increments_and_errors() {
    let imu = drain(ImuCsvReader::open(data("walk_imu.csv")).unwrap());
    assert_eq!(imu.len(), 20);
    let ImuData::Rates {
        gyr_rad_s,
        acc_m_s2,
    } = imu[0].data
    else {
        panic!("rates")
    };
    // 1.011 g and 0.16 deg/s (sensor CSV units converted by the sensor_csv reader).
    assert_eq!(acc_m_s2.z, 1.011 * 9.80665);
    assert_eq!(gyr_rad_s.z, 0.16 * (std::f64::consts::PI / 180.0));
    assert_eq!(
        (imu[0].t_s, imu[0].line, imu[0].mag_ut),
        (1756402240.961, 2, None)
    );

    let inc = "t_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_m_s,dv_y_m_s,dv_z_m_s,mag_x_uT,mag_y_uT,mag_z_uT\n0.01,1e-4,2e-4,3e-4,0.1,0.2,-0.098,20,0,44\n";
    let v = drain(ImuCsvReader::open(temp("nav_input_inc.csv", inc)).unwrap());
    assert_eq!(
        v[0].data,
        ImuData::Increments {
            dtheta_rad: Vector3::new(1e-4, 2e-4, 3e-4),
            dv_m_s: Vector3::new(0.1, 0.2, -0.098)
        }
    );
    assert_eq!(v[0].mag_ut, Some(Vector3::new(20.0, 0.0, 44.0)));

    let cases = [
        (
            "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s\n0,1,2,3\n",
            ":1: field 'acc_x_m_s2': missing column; expected rates",
        ),
        (
            "t_s,dtheta_x_deg,dtheta_y_rad,dtheta_z_rad,dv_x_m_s,dv_y_m_s,dv_z_m_s\n0,1,2,3,4,5,6\n",
            ":1: field 'dtheta_x_deg': unknown unit \"dtheta_x_deg\"",
        ),
        (
            "t_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_m_s,dv_y_m_s\n0,1,2,3,4,5\n",
            ":1: field 'dv_z_m_s': missing column; expected all six increment columns",
        ),
        (
            "t_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_m_s,dv_y_m_s,dv_z_m_s\n0,1,2,NaN,4,5,6\n",
            ":2: field 'dtheta_z_rad': value \"NaN (or empty)\" is not finite",
        ),
        (
            "t_s,gyr_x_deg_h,gyr_y_deg_h,gyr_z_deg_h,acc_x_g,acc_y_g,acc_z_g\n0,1,2,3,4,5,6\n",
            ":1: field 'gyr_x_deg_h': unknown unit 'deg_h' for the gyroscope column; accepted units: rad_s, deg_s",
        ),
        (
            "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_g,acc_y_g,acc_z_g\n0,1,2,3,4,5,6\n0,1,2,3,4,5,6\n",
            ":3: field 't_s': time goes backwards: 0 s after 0 s on the previous record; IMU sample times must increase",
        ),
        (
            "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_g,acc_y_g,acc_z_g\n0,1,2,3,4,5,six\n",
            ":2: field 'acc_z_g': non-numeric value \"six\"",
        ),
    ];
    for (i, (content, expected)) in cases.iter().enumerate() {
        let path = temp(&format!("nav_input_imu_err{i}.csv"), content);
        let message = error_of(ImuCsvReader::open(&path));
        assert!(message.contains(expected), "case {i}: {message}");
    }
}

#[test]
fn truth_csv_in_the_nav_output_schema() {
    let text = "t_s,lat_deg,lon_deg,alt_m,vn_m_s,ve_m_s,vd_m_s,roll_deg,pitch_deg,yaw_deg,sigma_n_m,gnss_used\n1.0,47.1,8.2,400.5,1,2,3,0.5,-1.5,270,0.3,1\n";
    let v = drain(TruthCsvReader::open(temp("nav_input_truth.csv", text)).unwrap());
    assert_eq!(v.len(), 1);
    assert_eq!(v[0].v_ned_m_s, Vector3::new(1.0, 2.0, 3.0));
    assert_eq!(
        (v[0].roll_deg, v[0].pitch_deg, v[0].yaw_deg),
        (0.5, -1.5, 270.0)
    );
    let path = temp(
        "nav_input_truth_err.csv",
        "t_s,lat_deg,lon_deg,alt_m,vn_m_s,ve_m_s,vd_m_s,roll_deg,pitch_deg\n",
    );
    let message = error_of(TruthCsvReader::open(&path));
    assert!(
        message.ends_with(":1: field 'yaw_deg': missing column; expected yaw_deg or yaw_rad"),
        "{message}"
    );
}

/// Random mutations of valid files (bytes replaced by digits, signs, separators, line ends,
/// letters) never panic: every reader ends with records, `None` or an error.
#[test]
fn mutated_inputs_never_panic() {
    let sources = [
        std::fs::read(data("walk.pos")).unwrap(),
        std::fs::read(data("walk_ecef.pos")).unwrap(),
        std::fs::read(data("walk_dms.pos")).unwrap(),
        std::fs::read(data("walk_gnss.csv")).unwrap(),
        std::fs::read(data("walk_imu.csv")).unwrap(),
        std::fs::read(data("kf_gins/imu.txt")).unwrap(),
    ];
    let alphabet = b"0123456789-+.,eE :/\n\r\t%naxQ\x00\xff";
    let mut x: u64 = 0x1234_5678_9ABC_DEF1;
    let mut next = |m: usize| {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x % m as u64) as usize
    };
    fn run<R: RecordSource>(r: Result<R, sextant_io::nav_input::NavInputError>) {
        if let Ok(mut r) = r {
            while let Ok(Some(_)) = r.next_record() {}
        }
    }
    for round in 0..300 {
        let src = &sources[round % sources.len()];
        let mut bytes = src.clone();
        for _ in 0..1 + next(8) {
            let at = next(bytes.len());
            bytes[at] = alphabet[next(alphabet.len())];
        }
        if next(4) == 0 {
            bytes.truncate(next(bytes.len()));
        }
        let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join("nav_input_mutated");
        std::fs::write(&path, &bytes).unwrap();
        run(RtklibPosReader::open(&path));
        run(GnssCsvReader::open(&path));
        run(ImuCsvReader::open(&path));
        run(TruthCsvReader::open(&path));
        run(sextant_io::nav_input::KfGinsImuReader::open(&path));
        run(sextant_io::nav_input::KfGinsGnssReader::open(&path));
        run(sextant_io::nav_input::KfGinsNavReader::open(&path));
    }
}

#[test]
fn open_by_path_picks_the_reader() {
    use sextant_io::nav_input::{open_gnss, open_imu, open_truth};
    let first_t = |mut s: sextant_io::nav_input::GnssSource| s.next_record().unwrap().unwrap().t_s;
    assert_eq!(
        first_t(open_gnss(data("walk.pos")).unwrap()),
        1756402239.749
    );
    assert_eq!(
        first_t(open_gnss(data("walk_gnss.csv")).unwrap()),
        1756402239.749
    );
    assert_eq!(
        first_t(open_gnss(data("kf_gins/gnss.txt")).unwrap()),
        100000.6
    );
    assert_eq!(first_t(open_gnss(data("gnss_ins_sim")).unwrap()), 288.5);
    let mut imu = open_imu(data("gnss_ins_sim")).unwrap();
    assert_eq!(imu.next_record().unwrap().unwrap().t_s, 0.0);
    let mut imu = open_imu(data("kf_gins/imu.txt")).unwrap();
    assert_eq!(imu.next_record().unwrap().unwrap().t_s, 100000.0);
    let mut imu = open_imu(data("walk_imu.csv")).unwrap();
    assert_eq!(imu.next_record().unwrap().unwrap().t_s, 1756402240.961);
    let mut truth = open_truth(data("kf_gins/KF_GINS_Navresult.nav")).unwrap();
    assert_eq!(truth.next_record().unwrap().unwrap().t_s, 100000.02);
    let mut truth = open_truth(data("gnss_ins_sim")).unwrap();
    assert_eq!(truth.next_record().unwrap().unwrap().yaw_deg, 30.0);
    let err = open_gnss(data("walk.ubx")).err().unwrap().to_string();
    assert!(err.ends_with("walk.ubx:0: cannot parse: cannot tell the input format from the path; expected a gnss-ins-sim folder, an RTKLIB .pos, a GNSS CSV (.csv), a KF-GINS GNSS file (.txt), an MCAP file (.mcap) or a ROS 2 bag directory"), "{err}");
}

#[test]
fn gnss_csv_skips_rows_without_a_fix_as_the_simulator_writes_them() {
    // `sextant simulate` writes every epoch with `fix` 0/1 and NaN fields when there is none.
    let path = temp(
        "nav_input_gnss_fix.csv",
        "t_s,t_report_s,fix,lat_deg,lon_deg,alt_m,num_sats\n0.0,0.05,1,47.1,8.5,400.0,9\n0.1,0.15,0,NaN,NaN,NaN,0\n0.2,0.25,1,47.2,8.6,401.0,8\n",
    );
    let fixes = drain(GnssCsvReader::open(&path).unwrap());
    assert_eq!(
        fixes.iter().map(|g| g.t_s).collect::<Vec<_>>(),
        vec![0.0, 0.2]
    );
    assert_eq!(fixes[1].n_sat, Some(8));
    assert_eq!(fixes[1].lat_deg, 47.2);
}
