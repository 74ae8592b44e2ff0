//! GPS LNAV (L1 C/A) subframes as RXM-SFRBX carries them: ten 30-bit words, each with the
//! previous word's D29*/D30* in bits 31–30 (IS-GPS-200 §20.3.2, Figure 20-1). The parity of
//! every word is checked (IS-GPS-200 Table 20-XIV); subframes 1–3 give the ephemeris and clock
//! (Table 20-I, 20-III), subframe 4 page 18 the Klobuchar coefficients and leap seconds
//! (§20.3.3.5.1.6–7). An ephemeris is issued only when subframes 1, 2 and 3 agree on their
//! issue of data (IODC's 8 LSBs = IODE of subframe 2 = IODE of subframe 3).

use sextant::gnss::atmosphere::KlobucharParams;
use sextant::gnss::ephemeris::{KeplerEphemeris, URA_NOMINAL_M};
use sextant::gnss::time::SECONDS_PER_WEEK;
use sextant::gnss::{GpsTime, SatId};

use super::bits::{field, signed, SEMICIRCLE_RAD};

/// The LNAV telemetry-word preamble.
const PREAMBLE: u64 = 0x8B;

/// Why a subframe was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LnavReject {
    /// Fewer than ten words.
    Short,
    /// The telemetry word does not start with the preamble 0x8B (e.g. a CNAV message).
    Preamble,
    /// A word's parity does not check.
    Parity,
    /// The subframe ID is not 1–5.
    SubframeId,
}

/// The 24 data bits of the ten words (240 bits), the parity of each word checked.
pub(crate) fn subframe_bits(words: &[u32]) -> Result<[u8; 30], LnavReject> {
    if words.len() < 10 {
        return Err(LnavReject::Short);
    }
    let mut out = [0u8; 30];
    for (i, &w) in words[..10].iter().enumerate() {
        let d29 = (w >> 31) & 1;
        let d30 = (w >> 30) & 1;
        let data = (w >> 6) & 0x00FF_FFFF;
        if parity(data, d29, d30) != w & 0x3F {
            return Err(LnavReject::Parity);
        }
        out[3 * i..3 * i + 3].copy_from_slice(&data.to_be_bytes()[1..]);
    }
    if field(&out, 0, 8) != PREAMBLE {
        return Err(LnavReject::Preamble);
    }
    if !(1..=5).contains(&field(&out, 43, 3)) {
        return Err(LnavReject::SubframeId);
    }
    Ok(out)
}

/// Bit masks of d1…d24 (d1 = bit 23) in the parity equations of D25…D30 (IS-GPS-200
/// Table 20-XIV).
const PARITY_MASKS: [u32; 6] = [
    0x00EC_7CD2,
    0x0076_3E69,
    0x00BB_1F34,
    0x005D_8F9A,
    0x00AE_C7CD,
    0x002D_EA27,
];

/// The six parity bits D25–D30 of source data bits d1–d24 (`data`, d1 the MSB) given the
/// previous word's D29* and D30*: D25, D27 and D30 start from D29*, the others from D30*.
fn parity(data: u32, d29: u32, d30: u32) -> u32 {
    let previous = [d29, d30, d29, d30, d30, d29];
    PARITY_MASKS.iter().zip(previous).fold(0, |acc, (&m, p)| {
        (acc << 1) | (((data & m).count_ones() & 1) ^ p)
    })
}

/// One satellite's subframes 1–3 as last received.
#[derive(Debug, Clone, Default)]
pub(crate) struct LnavSat {
    frames: [Option<[u8; 30]>; 3],
    last: Option<(u32, f64)>,
}

/// What a subframe contributed.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum LnavOutput {
    /// Nothing complete yet.
    None,
    /// A new ephemeris (subframes 1–3 consistent).
    Ephemeris(Box<KeplerEphemeris>),
    /// Subframe 4 page 18: Klobuchar coefficients and GPS − UTC leap seconds.
    IonoUtc(KlobucharParams, i32),
}

impl LnavSat {
    /// Takes a parity-checked subframe of `sat`; `week_hint` is a full GPS week near the
    /// transmission (from RXM-RAWX) that resolves the 10-bit week number.
    pub(crate) fn push(&mut self, sat: SatId, sf: [u8; 30], week_hint: i32) -> LnavOutput {
        match field(&sf, 43, 3) {
            id @ 1..=3 => {
                self.frames[id as usize - 1] = Some(sf);
                self.ephemeris(sat, week_hint)
            }
            4 if field(&sf, 50, 6) == 56 => iono_utc(&sf),
            _ => LnavOutput::None,
        }
    }

    fn ephemeris(&mut self, sat: SatId, week_hint: i32) -> LnavOutput {
        let [Some(s1), Some(s2), Some(s3)] = &self.frames else {
            return LnavOutput::None;
        };
        let iodc = (field(s1, 70, 2) << 8) | field(s1, 168, 8);
        let (iode2, iode3) = (field(s2, 48, 8), field(s3, 216, 8));
        if iode2 != iode3 || iodc & 0xFF != iode2 {
            return LnavOutput::None;
        }
        // Transmission time: the HOW's TOW count (6 s units) of subframe 1.
        let week = resolve_week(field(s1, 48, 10) as i32, week_hint);
        let tow_s = field(s1, 24, 17) as f64 * 6.0 - 6.0;
        let (toe_s, toc_s) = (
            field(s2, 216, 16) as f64 * 16.0,
            field(s1, 176, 16) as f64 * 16.0,
        );
        let (Some(toe), Some(toc)) = (near(week, tow_s, toe_s), near(week, tow_s, toc_s)) else {
            return LnavOutput::None;
        };
        if self.last == Some((iode2 as u32, toe.sow())) {
            return LnavOutput::None;
        }
        self.last = Some((iode2 as u32, toe.sow()));
        let ura = field(s1, 60, 4) as usize;
        LnavOutput::Ephemeris(Box::new(KeplerEphemeris {
            sat,
            toc,
            toe,
            af0_s: signed(s1, 216, 22) * 2f64.powi(-31),
            af1_s_s: signed(s1, 200, 16) * 2f64.powi(-43),
            af2_s_s2: signed(s1, 192, 8) * 2f64.powi(-55),
            iode: iode2 as u32,
            crs_m: signed(s2, 56, 16) * 2f64.powi(-5),
            delta_n_rad_s: signed(s2, 72, 16) * 2f64.powi(-43) * SEMICIRCLE_RAD,
            m0_rad: signed(s2, 88, 32) * 2f64.powi(-31) * SEMICIRCLE_RAD,
            cuc_rad: signed(s2, 120, 16) * 2f64.powi(-29),
            e: field(s2, 136, 32) as f64 * 2f64.powi(-33),
            cus_rad: signed(s2, 168, 16) * 2f64.powi(-29),
            sqrt_a: field(s2, 184, 32) as f64 * 2f64.powi(-19),
            cic_rad: signed(s3, 48, 16) * 2f64.powi(-29),
            omega0_rad: signed(s3, 64, 32) * 2f64.powi(-31) * SEMICIRCLE_RAD,
            cis_rad: signed(s3, 96, 16) * 2f64.powi(-29),
            i0_rad: signed(s3, 112, 32) * 2f64.powi(-31) * SEMICIRCLE_RAD,
            crc_m: signed(s3, 144, 16) * 2f64.powi(-5),
            omega_rad: signed(s3, 160, 32) * 2f64.powi(-31) * SEMICIRCLE_RAD,
            omega_dot_rad_s: signed(s3, 192, 24) * 2f64.powi(-43) * SEMICIRCLE_RAD,
            idot_rad_s: signed(s3, 224, 14) * 2f64.powi(-43) * SEMICIRCLE_RAD,
            tgd_s: [signed(s1, 160, 8) * 2f64.powi(-31), 0.0],
            accuracy_m: URA_NOMINAL_M.get(ura).copied().unwrap_or(6144.0),
            health: field(s1, 64, 6) as u32,
            data_source: 0,
        }))
    }
}

/// Subframe 4 page 18: α₀…α₃, β₀…β₃ and ΔtLS (IS-GPS-200 Table 20-X).
fn iono_utc(sf: &[u8; 30]) -> LnavOutput {
    let alpha = [
        signed(sf, 56, 8) * 2f64.powi(-30),
        signed(sf, 64, 8) * 2f64.powi(-27),
        signed(sf, 72, 8) * 2f64.powi(-24),
        signed(sf, 80, 8) * 2f64.powi(-24),
    ];
    let beta = [
        signed(sf, 88, 8) * 2f64.powi(11),
        signed(sf, 96, 8) * 2f64.powi(14),
        signed(sf, 104, 8) * 2f64.powi(16),
        signed(sf, 112, 8) * 2f64.powi(16),
    ];
    LnavOutput::IonoUtc(KlobucharParams { alpha, beta }, signed(sf, 192, 8) as i32)
}

/// The full GPS week whose 10 LSBs are `wn10`, nearest `week_hint`.
fn resolve_week(wn10: i32, week_hint: i32) -> i32 {
    let base = week_hint - week_hint.rem_euclid(1024) + wn10;
    [base - 1024, base, base + 1024]
        .into_iter()
        .min_by_key(|w| (w - week_hint).abs())
        .unwrap_or(base)
}

/// The time `sow_s` of the week that puts it within half a week of (`week`, `tow_s`) (a
/// toe or toc may lie in the week before or after the transmission); `None` for an invalid
/// week.
pub(crate) fn near(week: i32, tow_s: f64, sow_s: f64) -> Option<GpsTime> {
    let half = SECONDS_PER_WEEK / 2.0;
    let w = match sow_s - tow_s {
        d if d > half => week - 1,
        d if d < -half => week + 1,
        _ => week,
    };
    GpsTime::new(w, sow_s).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sets the parity of ten words of 24 data bits (`data[i]`), with D29*/D30* carried in
    /// bits 31–30 as RXM-SFRBX does; the t bits of word 2 and 10 are not solved, so the
    /// words carry whatever D29/D30 the parity gives.
    fn words_from_data(data: &[u32; 10]) -> [u32; 10] {
        let mut out = [0u32; 10];
        let (mut d29, mut d30) = (0, 0);
        for (o, &d) in out.iter_mut().zip(data) {
            let p = parity(d, d29, d30);
            *o = (d29 << 31) | (d30 << 30) | (d << 6) | p;
            d29 = (p >> 1) & 1;
            d30 = p & 1;
        }
        out
    }

    #[test]
    fn parity_masks_match_the_bit_lists_of_the_icd() {
        let lists: [&[u32]; 6] = [
            &[1, 2, 3, 5, 6, 10, 11, 12, 13, 14, 17, 18, 20, 23],
            &[2, 3, 4, 6, 7, 11, 12, 13, 14, 15, 18, 19, 21, 24],
            &[1, 3, 4, 5, 7, 8, 12, 13, 14, 15, 16, 19, 20, 22],
            &[2, 4, 5, 6, 8, 9, 13, 14, 15, 16, 17, 20, 21, 23],
            &[1, 3, 5, 6, 7, 9, 10, 14, 15, 16, 17, 18, 21, 22, 24],
            &[3, 5, 6, 8, 9, 10, 11, 13, 15, 19, 22, 23, 24],
        ];
        for (mask, list) in PARITY_MASKS.iter().zip(lists) {
            assert_eq!(*mask, list.iter().map(|b| 1u32 << (24 - b)).sum::<u32>());
        }
    }

    #[test]
    fn a_flipped_bit_fails_parity_and_a_clean_subframe_passes() {
        let mut data = [0u32; 10];
        data[0] = 0x8B << 16;
        data[1] = 1 << 2; // HOW: subframe ID 1 (d20–d22 = 001)
        let words = words_from_data(&data);
        let bits = subframe_bits(&words).expect("clean subframe");
        assert_eq!(field(&bits, 43, 3), 1);
        let mut bad = words;
        bad[5] ^= 1 << 17;
        assert_eq!(subframe_bits(&bad), Err(LnavReject::Parity));
        assert_eq!(subframe_bits(&words[..9]), Err(LnavReject::Short));
    }

    #[test]
    fn week_numbers_are_resolved_near_the_hint() {
        assert_eq!(resolve_week(2381 % 1024, 2381), 2381);
        assert_eq!(resolve_week(1023, 2048), 2047);
        assert_eq!(resolve_week(0, 2047), 2048);
        let t = near(2381, 600_000.0, 0.0).unwrap();
        assert_eq!((t.week(), t.sow()), (2382, 0.0));
        let t = near(2381, 100.0, 604_000.0).unwrap();
        assert_eq!(t.week(), 2380);
    }
}
