//! Reads the BROAD trials (shared data, not in the repository) as they are. Skipped with a note
//! when the data is absent: CI has `shared/` beside the repository clone.

use std::path::{Path, PathBuf};

use sextant_io::sensor_csv::{SensorCsvReader, SensorSample};

fn broad_dir() -> Option<PathBuf> {
    let beside_repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/broad");
    [beside_repo].into_iter().find(|p| p.is_dir())
}

#[test]
fn every_broad_file_parses_fully_and_matches_its_text() {
    let Some(dir) = broad_dir() else {
        eprintln!("note: BROAD data not found beside the repository; test skipped");
        return;
    };
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .collect();
    files.sort();
    assert_eq!(files.len(), 13, "{dir:?}");
    for path in &files {
        let bytes = std::fs::read(path).unwrap();
        let newlines = bytes.iter().filter(|&&b| b == b'\n').count();
        let text = std::str::from_utf8(&bytes).unwrap();
        let first_row: Vec<f64> = text
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .map(|f| f.parse().unwrap())
            .collect();

        let mut reader = SensorCsvReader::open(path).unwrap();
        let schema = reader.schema().clone();
        assert!(schema.gyr.is_some() && schema.acc.is_some() && schema.mag.is_some());
        assert_eq!(
            schema.extra_names().collect::<Vec<_>>(),
            ["ref_qw", "ref_qx", "ref_qy", "ref_qz", "movement"]
        );
        let mut s = SensorSample::default();
        let mut rows = 0;
        let mut nan_refs = 0;
        while reader.read_sample(&mut s).unwrap() {
            if rows == 0 {
                // BROAD is in SI units, so values equal the text's parse bit for bit.
                let mut got = vec![s.t_s];
                got.extend(s.gyr_rad_s.unwrap().iter());
                got.extend(s.acc_m_s2.unwrap().iter());
                got.extend(s.mag_ut.unwrap().iter());
                got.extend(&s.extras);
                let bits = |v: &[f64]| -> Vec<u64> {
                    v.iter()
                        .map(|x| if x.is_nan() { u64::MAX } else { x.to_bits() })
                        .collect()
                };
                assert_eq!(bits(&got), bits(&first_row), "{path:?}");
            }
            nan_refs += usize::from(s.extras[0].is_nan());
            rows += 1;
        }
        assert_eq!(rows, newlines - 1, "{path:?}: rows vs wc -l − 1");
        assert!(
            nan_refs > 0,
            "{path:?}: every trial has lost reference samples"
        );
    }
}
