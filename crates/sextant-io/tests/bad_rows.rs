//! Bad rows of a sensor CSV under both policies (`sextant_io::sensor_csv::BadRowPolicy`): the
//! default stops at the first with its file, line and column; `Skip` skips every kind of bad
//! row, counts it, keeps the first line numbers and warns once at the end; problems of the
//! file rather than of a row still stop the read. The expected line numbers are those of the
//! rows written below.

use std::io::BufReader;

use sextant_io::nav_input::{ImuCsvReader, RecordSource};
use sextant_io::sensor_csv::{BadRowPolicy, CsvErrorKind, SensorCsvReader, SensorSample};

/// Header (line 1), good rows at t = 0, 1, 2, 3, and a bad row of each kind between them.
const TEXT: &str = "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,temp_c\n\
    0,1,2,3,20\n\
    0.5,NaN,2,3,20\n\
    0.6,x,2,3,20\n\
    1,1,2,3,nan\n\
    0.9,1,2,3,20\n\
    1.5,1,2\n\
    1.6,,2,3,20\n\
    1.7,1,2,inf,20\n\
    2,1,2,3,20\n\
    \u{fffd}\u{fffd}\n\
    3,1,2,3,20\n";

fn times(reader: &mut SensorCsvReader<&[u8]>) -> Vec<f64> {
    let mut sample = SensorSample::default();
    let mut t = Vec::new();
    while reader.read_sample(&mut sample).unwrap() {
        t.push(sample.t_s);
    }
    t
}

#[test]
fn every_kind_of_bad_row_is_skipped_and_counted_or_stops_the_read() {
    let mut strict = SensorCsvReader::new(TEXT.as_bytes(), "rows.csv").unwrap();
    let mut sample = SensorSample::default();
    assert!(strict.read_sample(&mut sample).unwrap());
    let err = strict.read_sample(&mut sample).unwrap_err();
    assert_eq!(err.line, 3);
    assert!(matches!(err.kind, CsvErrorKind::NotFinite { .. }), "{err}");
    assert!(
        err.to_string()
            .starts_with("rows.csv:3: column 'gyr_x_rad_s'"),
        "{err}"
    );

    let mut reader = SensorCsvReader::new(TEXT.as_bytes(), "rows.csv").unwrap();
    reader.set_bad_row_policy(BadRowPolicy::Skip);
    // The NaN extra column of t = 1 is allowed, as without skipping.
    assert_eq!(times(&mut reader), [0.0, 1.0, 2.0, 3.0]);
    let skipped = reader.skipped_rows().unwrap();
    assert_eq!(skipped.count, 7);
    assert_eq!(skipped.first_lines, [3, 4, 6, 7, 8]);
    assert!(skipped
        .first_problem
        .starts_with("rows.csv:3: column 'gyr_x_rad_s'"));
    let warnings = sextant_io::warnings::take_matching("rows.csv");
    assert_eq!(
        warnings,
        [format!(
            "rows.csv: 7 bad rows skipped, at lines 3, 4, 6, 7, 8, …; the first: {}",
            skipped.first_problem
        )]
    );
    // Reading on at the end warns no more.
    assert!(!reader.read_sample(&mut sample).unwrap());
    assert!(sextant_io::warnings::take_matching("rows.csv").is_empty());
}

#[test]
fn a_line_over_the_limit_stops_the_read_even_when_skipping() {
    let mut text = b"t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s\n0,1,2,3\n".to_vec();
    text.extend(std::iter::repeat_n(
        b'1',
        sextant_io::line::MAX_LINE_BYTES + 10,
    ));
    text.extend(b"\n1,1,2,3\n");
    let mut reader = SensorCsvReader::new(BufReader::new(&text[..]), "long.csv").unwrap();
    reader.set_bad_row_policy(BadRowPolicy::Skip);
    let mut sample = SensorSample::default();
    assert!(reader.read_sample(&mut sample).unwrap());
    let err = reader.read_sample(&mut sample).unwrap_err();
    assert!(matches!(err.kind, CsvErrorKind::LineTooLong(_)), "{err}");
}

#[test]
fn the_imu_reader_skips_its_own_bad_rows_into_the_same_count() {
    // Increments: a NaN increment (an extra column to the sensor reader) and a repeated time
    // (allowed by the sensor reader, not by an IMU) are the IMU reader's own checks.
    let dir = std::env::temp_dir().join(format!("sextant-bad-rows-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("imu_bad.csv");
    std::fs::write(
        &path,
        "t_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_m_s,dv_y_m_s,dv_z_m_s\n\
         0.01,0,0,0,0,0,0.1\n\
         0.02,0,NaN,0,0,0,0.1\n\
         0.02,0,0,0,0,0,0.1\n\
         0.01,0,0,0,0,0,0.1\n\
         0.03,0,0,0,0,0,0.1\n\
         oops\n\
         0.04,0,0,0,0,0,0.1\n",
    )
    .unwrap();
    let mut strict = ImuCsvReader::open(&path).unwrap();
    strict.next_record().unwrap();
    let err = strict.next_record().unwrap_err().to_string();
    assert!(err.contains("imu_bad.csv:3: field 'dtheta_y_rad'"), "{err}");
    let mut imu = ImuCsvReader::open_with(&path, BadRowPolicy::Skip).unwrap();
    let mut t = Vec::new();
    while let Some(r) = imu.next_record().unwrap() {
        t.push((r.t_s, r.line));
    }
    // The row at 0.02 after the skipped one with a NaN increment is the first at 0.02: kept.
    assert_eq!(t, [(0.01, 2), (0.02, 4), (0.03, 6), (0.04, 8)]);
    let warnings = sextant_io::warnings::take_matching("imu_bad.csv");
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0].contains("imu_bad.csv: 3 bad rows skipped, at lines 3, 5, 7;"),
        "{warnings:?}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
