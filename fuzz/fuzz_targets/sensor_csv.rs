//! Sensor CSV: the streaming reader never panics, and every sample it returns has a finite
//! time that does not go backwards; skipping bad rows, it reads every row the strict reader
//! reads before its first error, and counts every row it skips once.
#![no_main]
use libfuzzer_sys::fuzz_target;
use sextant_io::sensor_csv::{BadRowPolicy, SensorCsvReader, SensorSample, SKIPPED_LINES_KEPT};

/// The times read under `policy`, whether the read ended in an error, and the rows skipped.
fn read(data: &[u8], policy: BadRowPolicy) -> Option<(Vec<f64>, bool, u64)> {
    let mut reader = SensorCsvReader::new(data, "fuzz.csv").ok()?;
    reader.set_bad_row_policy(policy);
    let mut sample = SensorSample::default();
    let mut times = Vec::new();
    let failed = loop {
        match reader.read_sample(&mut sample) {
            Ok(true) => {
                let previous = times.last().copied().unwrap_or(f64::NEG_INFINITY);
                assert!(sample.t_s.is_finite() && sample.t_s >= previous);
                times.push(sample.t_s);
            }
            Ok(false) => break false,
            Err(_) => break true,
        }
    };
    let skipped = reader.skipped_rows().cloned().unwrap_or_default();
    assert!(skipped.first_lines.len() as u64 == skipped.count.min(SKIPPED_LINES_KEPT as u64));
    assert!(skipped.first_lines.windows(2).all(|w| w[0] < w[1]));
    Some((times, failed, skipped.count))
}

fuzz_target!(|data: &[u8]| {
    let Some((strict, strict_failed, _)) = read(data, BadRowPolicy::Stop) else {
        return;
    };
    let Some((skipping, _, skipped)) = read(data, BadRowPolicy::Skip) else {
        return;
    };
    assert!(skipping.starts_with(&strict));
    if !strict_failed {
        assert_eq!((skipping.len(), skipped), (strict.len(), 0));
    }
    let _ = sextant_io::warnings::take();
});
