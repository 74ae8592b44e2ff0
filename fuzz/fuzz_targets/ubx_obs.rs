//! A UBX log read as observations (RXM-RAWX epochs, RXM-SFRBX navigation data): the reader
//! never panics, and every epoch's satellites carry one value and one loss-of-lock flag per
//! code of their constellation in the header.
#![no_main]
use libfuzzer_sys::fuzz_target;
use sextant_io::ubx::UbxObsReader;

fuzz_target!(|data: &[u8]| {
    let Ok(mut reader) = UbxObsReader::from_bytes(data.to_vec(), "fuzz.ubx") else {
        return;
    };
    let header = reader.header().clone();
    while let Ok(Some(epoch)) = reader.next_epoch() {
        for s in &epoch.sats {
            let n = header.codes_for(s.sat.system).len();
            assert_eq!((s.values.len(), s.lli.len()), (n, n));
        }
    }
});
