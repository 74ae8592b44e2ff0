//! MCAP files and the Imu / NavSatFix CDR messages inside them (every chunk compression), as
//! `convert`, `ins --imu` and `ins --gnss` read them: never panic, never run away.
#![no_main]
use libfuzzer_sys::fuzz_target;
use sextant_io::export::mcap_read::{decode_imu, decode_nav_sat_fix, McapRosReader};

fuzz_target!(|data: &[u8]| {
    let _ = decode_imu(data);
    let _ = decode_nav_sat_fix(data);
    let mut r = McapRosReader::new(data);
    // Each call consumes at least one record or ends; a bounded loop guards against a reader
    // that would stop making progress.
    for _ in 0..100_000 {
        if !matches!(r.next_message(), Ok(Some(_))) {
            break;
        }
    }
});
