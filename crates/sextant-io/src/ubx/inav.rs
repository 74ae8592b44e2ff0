//! Galileo I/NAV nominal pages (E1-B or E5b-I) as RXM-SFRBX carries them: eight 32-bit words,
//! the even page part in bits 0–119 and the odd part in bits 128–247 (Galileo OS-SIS-ICD
//! §4.3.2). A page is used when its even/odd flags are 0/1, it is no alert page and its
//! CRC-24Q over the 114 + 82 bits before the CRC field checks (§4.3.2.2.2). The 128-bit word
//! (112 bits of the even part, 16 of the odd part) of word types 1–5 gives the ephemeris,
//! clock, SISA, BGDs, health and GST week (§5.1.1–5.1.9, Tables 60–63 and 70). An ephemeris
//! is issued only when word types 1–4 carry the same IODnav and a word type 5 was received.

use sextant::gnss::ephemeris::KeplerEphemeris;
use sextant::gnss::time::GST_WEEK_OFFSET;
use sextant::gnss::SatId;

use super::bits::{bit, crc24q_bits, field, signed, SEMICIRCLE_RAD};
use super::lnav::near;

/// Why a page was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InavReject {
    /// Fewer than eight words.
    Short,
    /// The even/odd flags are not 0 then 1.
    EvenOdd,
    /// The CRC does not check.
    Crc,
}

/// The 128-bit data word of a nominal page (`None` for an alert page), the CRC checked.
pub(crate) fn page_word(words: &[u32]) -> Result<Option<[u8; 16]>, InavReject> {
    if words.len() < 8 {
        return Err(InavReject::Short);
    }
    let mut page = [0u8; 32];
    for (i, w) in words[..8].iter().enumerate() {
        page[4 * i..4 * i + 4].copy_from_slice(&w.to_be_bytes());
    }
    if field(&page, 0, 1) != 0 || field(&page, 128, 1) != 1 {
        return Err(InavReject::EvenOdd);
    }
    if page_crc(&page) != field(&page, 128 + 82, 24) as u32 {
        return Err(InavReject::Crc);
    }
    if field(&page, 1, 1) == 1 || field(&page, 129, 1) == 1 {
        return Ok(None);
    }
    Ok(Some(gather(&page, 128, word_bit)))
}

/// Where bit `i` of the 128-bit data word sits in the page: 112 bits after the even part's
/// even/odd and page-type bits, then 16 bits after the odd part's.
fn word_bit(i: usize) -> usize {
    if i < 112 {
        2 + i
    } else {
        130 + i - 112
    }
}

/// The CRC-24Q of a page: over the even part's 114 bits then the odd part's 82, as one bit
/// string.
fn page_crc(page: &[u8; 32]) -> u32 {
    let crc_input: [u8; 25] = gather(page, 196, |i| if i < 114 { i } else { 128 + i - 114 });
    crc24q_bits(&crc_input, 0, 196)
}

/// `n_bits` bits of `src`, bit `i` taken from bit `at(i)`, packed from the MSB of byte 0.
fn gather<const N: usize>(src: &[u8], n_bits: usize, at: impl Fn(usize) -> usize) -> [u8; N] {
    let mut out = [0u8; N];
    for i in 0..n_bits.min(8 * N) {
        out[i / 8] |= bit(src, at(i)) << (7 - i % 8);
    }
    out
}

/// One satellite's word types 1–5 as last received.
#[derive(Debug, Clone, Default)]
pub(crate) struct InavSat {
    words: [Option<[u8; 16]>; 5],
    last: Option<(u32, f64)>,
}

impl InavSat {
    /// Takes a page's data word of `sat` received on signal `data_source` (RINEX data-source
    /// bits: 1 for E1-B, 4 for E5b); returns an ephemeris when a new consistent set is complete.
    pub(crate) fn push(
        &mut self,
        sat: SatId,
        word: [u8; 16],
        data_source: u32,
    ) -> Option<KeplerEphemeris> {
        match field(&word, 0, 6) {
            t @ 1..=5 => self.words[t as usize - 1] = Some(word),
            _ => return None,
        }
        let [Some(w1), Some(w2), Some(w3), Some(w4), Some(w5)] = &self.words else {
            return None;
        };
        let iod = field(w1, 6, 10);
        if [w2, w3, w4].iter().any(|w| field(*w, 6, 10) != iod) {
            return None;
        }
        if field(w4, 16, 6) != u64::from(sat.prn) {
            return None;
        }
        let week = field(w5, 73, 12) as i32 + GST_WEEK_OFFSET;
        let tow_s = field(w5, 85, 20) as f64;
        let toe = near(week, tow_s, field(w1, 16, 14) as f64 * 60.0)?;
        let toc = near(week, tow_s, field(w4, 54, 14) as f64 * 60.0)?;
        if self.last == Some((iod as u32, toe.sow())) {
            return None;
        }
        self.last = Some((iod as u32, toe.sow()));
        // RINEX health bits: E1-B DVS (0), E1-B HS (1–2), E5b DVS (6), E5b HS (7–8).
        let health = field(w5, 72, 1)
            | field(w5, 69, 2) << 1
            | field(w5, 71, 1) << 6
            | field(w5, 67, 2) << 7;
        Some(KeplerEphemeris {
            sat,
            toc,
            toe,
            af0_s: signed(w4, 68, 31) * 2f64.powi(-34),
            af1_s_s: signed(w4, 99, 21) * 2f64.powi(-46),
            af2_s_s2: signed(w4, 120, 6) * 2f64.powi(-59),
            iode: iod as u32,
            crs_m: signed(w3, 104, 16) * 2f64.powi(-5),
            delta_n_rad_s: signed(w3, 40, 16) * 2f64.powi(-43) * SEMICIRCLE_RAD,
            m0_rad: signed(w1, 30, 32) * 2f64.powi(-31) * SEMICIRCLE_RAD,
            cuc_rad: signed(w3, 56, 16) * 2f64.powi(-29),
            e: field(w1, 62, 32) as f64 * 2f64.powi(-33),
            cus_rad: signed(w3, 72, 16) * 2f64.powi(-29),
            sqrt_a: field(w1, 94, 32) as f64 * 2f64.powi(-19),
            cic_rad: signed(w4, 22, 16) * 2f64.powi(-29),
            omega0_rad: signed(w2, 16, 32) * 2f64.powi(-31) * SEMICIRCLE_RAD,
            cis_rad: signed(w4, 38, 16) * 2f64.powi(-29),
            i0_rad: signed(w2, 48, 32) * 2f64.powi(-31) * SEMICIRCLE_RAD,
            crc_m: signed(w3, 88, 16) * 2f64.powi(-5),
            omega_rad: signed(w2, 80, 32) * 2f64.powi(-31) * SEMICIRCLE_RAD,
            omega_dot_rad_s: signed(w3, 16, 24) * 2f64.powi(-43) * SEMICIRCLE_RAD,
            idot_rad_s: signed(w2, 112, 14) * 2f64.powi(-43) * SEMICIRCLE_RAD,
            tgd_s: [
                signed(w5, 47, 10) * 2f64.powi(-32),
                signed(w5, 57, 10) * 2f64.powi(-32),
            ],
            accuracy_m: sisa_m(field(w3, 120, 8) as u32),
            health: health as u32,
            // The clock of I/NAV is the E5b/E1 one (RINEX data-source bit 9).
            data_source: data_source | 1 << 9,
        })
    }
}

/// Signal-in-space accuracy (m) of a SISA index (Galileo OS-SIS-ICD §5.1.11, Table 89);
/// 255 (no accuracy prediction) and the spare indices count as 6144 m.
fn sisa_m(index: u32) -> f64 {
    let n = f64::from(index);
    match index {
        0..=49 => 0.01 * n,
        50..=74 => 0.5 + 0.02 * (n - 50.0),
        75..=99 => 1.0 + 0.04 * (n - 75.0),
        100..=125 => 2.0 + 0.16 * (n - 100.0),
        _ => 6144.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The eight SFRBX words of a nominal page carrying `word` (CRC set).
    fn page_words(word: &[u8; 16]) -> [u32; 8] {
        let mut page = [0u8; 32];
        let set = |page: &mut [u8; 32], i: usize, v: u8| page[i / 8] |= v << (7 - i % 8);
        set(&mut page, 128, 1); // odd part
        for i in 0..128 {
            set(&mut page, word_bit(i), bit(word, i));
        }
        let crc = page_crc(&page);
        for k in 0..24 {
            set(&mut page, 210 + k, ((crc >> (23 - k)) & 1) as u8);
        }
        let mut words = [0u32; 8];
        for (w, b) in words.iter_mut().zip(page.chunks_exact(4)) {
            *w = u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
        }
        words
    }

    #[test]
    fn a_page_round_trips_and_a_flipped_bit_fails_the_crc() {
        let mut word = [0u8; 16];
        word[0] = 4 << 2; // word type 4
        word[7] = 0x5A;
        let words = page_words(&word);
        assert_eq!(page_word(&words), Ok(Some(word)));
        let mut bad = words;
        bad[2] ^= 1 << 9;
        assert_eq!(page_word(&bad), Err(InavReject::Crc));
        let mut swapped = words;
        swapped[4] &= !(1 << 31);
        assert_eq!(page_word(&swapped), Err(InavReject::EvenOdd));
    }

    #[test]
    fn sisa_indices_follow_the_four_ranges_of_the_icd() {
        assert_eq!(sisa_m(0), 0.0);
        assert!((sisa_m(50) - 0.5).abs() < 1e-12);
        assert!((sisa_m(107) - 3.12).abs() < 1e-12);
        assert_eq!(sisa_m(255), 6144.0);
    }
}
