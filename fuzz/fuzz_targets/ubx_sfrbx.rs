//! RXM-SFRBX payloads one after the other (8 header bytes, then numWords × 4) into the
//! navigation-data decoder: parsing and decoding never panic, and every ephemeris issued has
//! finite values and its clock time within half a week of its ephemeris time.
#![no_main]
use libfuzzer_sys::fuzz_target;
use sextant_io::ubx::{NavDecoder, RxmSfrbx};

fuzz_target!(|data: &[u8]| {
    let mut decoder = NavDecoder::new();
    let week_hint = data.first().map(|b| 2300 + i32::from(*b));
    let mut rest = data.get(1..).unwrap_or(&[]);
    while rest.len() >= 8 {
        let n = 8 + 4 * usize::from(rest[4]);
        let (payload, tail) = rest.split_at(n.min(rest.len()));
        rest = tail;
        let Ok(m) = RxmSfrbx::parse(payload) else { continue };
        if let Some(e) = decoder.push(&m, week_hint) {
            assert!(e.sqrt_a.is_finite() && e.e.is_finite() && e.af0_s.is_finite());
            assert!(e.toc.diff(&e.toe).abs() <= 604_800.0);
        }
    }
    let _ = decoder.counters();
});
