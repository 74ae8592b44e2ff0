//! Big-endian bit fields of navigation messages (bit 0 = the MSB of byte 0, as the ICDs count)
//! and the CRC-24Q of Galileo I/NAV pages.

/// π as the GPS and Galileo ICDs define it for semicircle → radian conversions
/// (IS-GPS-200 §20.3.3.4.3; Galileo OS-SIS-ICD §5.1.1): the ICDs' 3.1415926535898, not
/// `f64::consts::PI`, so that decoded angles equal those other decoders write to RINEX.
#[allow(clippy::approx_constant)]
pub(crate) const SEMICIRCLE_RAD: f64 = 3.141_592_653_589_8;

/// The unsigned field of `len` ≤ 64 bits at bit `pos`; bits past the end of `buf` read as 0.
pub(crate) fn field(buf: &[u8], pos: usize, len: usize) -> u64 {
    (pos..pos + len).fold(0u64, |acc, i| (acc << 1) | u64::from(bit(buf, i)))
}

/// The two's-complement field of `len` (1–64) bits at bit `pos`, as `f64`.
pub(crate) fn signed(buf: &[u8], pos: usize, len: usize) -> f64 {
    let v = field(buf, pos, len);
    let shift = 64 - len as u32;
    ((v << shift) as i64 >> shift) as f64
}

/// Bit `i` of `buf` (0 past its end).
pub(crate) fn bit(buf: &[u8], i: usize) -> u8 {
    buf.get(i / 8).map_or(0, |b| (b >> (7 - i % 8)) & 1)
}

/// CRC-24Q (generator 0x1864CFB, initial value 0) of the `len` bits at `pos` of `buf`
/// (Galileo OS-SIS-ICD §4.3.2.2.2; the polynomial of RTCM 10403 §4.2).
pub(crate) fn crc24q_bits(buf: &[u8], pos: usize, len: usize) -> u32 {
    const POLY: u32 = 0x0186_4CFB;
    let mut crc = 0u32;
    for i in pos..pos + len {
        crc ^= u32::from(bit(buf, i)) << 23;
        crc <<= 1;
        if crc & (1 << 24) != 0 {
            crc ^= POLY;
        }
    }
    crc & 0x00FF_FFFF
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_read_big_endian_bits_and_sign_extend() {
        let buf = [0b1010_0000, 0xFF, 0x80];
        assert_eq!(field(&buf, 0, 3), 0b101);
        assert_eq!(field(&buf, 8, 8), 0xFF);
        assert_eq!(signed(&buf, 8, 8), -1.0);
        assert_eq!(signed(&buf, 16, 8), -128.0);
        assert_eq!(signed(&buf, 0, 2), -2.0);
        assert_eq!(field(&buf, 20, 12), 0, "past the end reads zeros");
    }

    #[test]
    fn crc24q_of_a_byte_string_matches_the_check_value() {
        // The same polynomial, initial value 0, unreflected, is catalogued as CRC-24/LTE-A
        // (Greg Cook's CRC catalogue), check value over "123456789": 0xCDE703.
        let msg = b"123456789";
        assert_eq!(crc24q_bits(msg, 0, 72), 0x00CD_E703);
    }
}
