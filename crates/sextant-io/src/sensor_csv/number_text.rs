//! The text of one number for the CSV writers, built in a fixed-size stage so that every copy
//! into a row buffer has a constant length (inlined moves, no `memcpy` call per field).
//!
//! Fixed decimals are correctly rounded from the exact binary value (ties to even), the same
//! text as Rust's `format!("{:.N}", v)`; the digits are produced eight at a time with
//! SIMD-within-a-register arithmetic on one `u64` instead of a division per digit pair.

use super::ColumnFormat;

/// Bytes of a [`NumberText`] stage: the longest text kept (a sign, 20 integer digits, the
/// point and 19 decimals: 41 bytes) plus the slack of the fixed-size window copies.
const STAGE: usize = 64;

/// A number's text, `bytes[..len]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct NumberText {
    bytes: [u8; STAGE],
    len: u8,
}

impl NumberText {
    /// No text.
    pub(super) const EMPTY: Self = Self {
        bytes: [0; STAGE],
        len: 0,
    };

    /// Sets the text to `s` (at most 64 bytes: the non-finite names and `ryu`'s output, at
    /// most 24 bytes).
    pub(super) fn set_ascii(&mut self, s: &[u8]) {
        self.bytes[..s.len()].copy_from_slice(s);
        self.len = s.len() as u8;
    }

    /// Sets the text to a fixed-decimal value: integer part `int_part`, `d` decimals
    /// `frac_part` (< 10^d) and the sign ([`split_scaled`]).
    #[inline]
    fn set_fixed(&mut self, int_part: u64, frac_part: u64, d: usize, negative: bool) {
        // Stores only, left to right; each may spill zeros or digits past its end, which the
        // next store or the length cuts off.
        self.bytes[0] = b'-';
        let mut pos = self.put_digits(usize::from(negative), int_part);
        if d > 0 {
            self.bytes[pos] = b'.';
            pos = self.put_padded(pos + 1, frac_part, d);
        }
        self.len = pos as u8;
    }

    /// Replaces the last `d` (> 0) digits, the decimals of a fixed-decimal text, with
    /// `frac_part` (< 10^d): the same text as [`NumberText::set_fixed`] when the integer part
    /// and sign are unchanged.
    #[inline]
    fn set_decimals(&mut self, frac_part: u64, d: usize) {
        self.put_padded(usize::from(self.len) - d, frac_part, d);
    }

    /// Writes the digits of `n` (at least one) at `pos`; returns the end.
    #[inline(always)]
    fn put_digits(&mut self, pos: usize, n: u64) -> usize {
        let lead = |n: u64| {
            let k = digit_count(n).max(1);
            (eight_digits(n as u32) >> (8 * (8 - k)), k)
        };
        if n < 100_000_000 {
            let (w, k) = lead(n);
            self.put8(pos, w);
            pos + k
        } else if n < 10u64.pow(16) {
            let (w, k) = lead(n / 100_000_000);
            self.put8(pos, w);
            self.put8(pos + k, eight_digits((n % 100_000_000) as u32));
            pos + k + 8
        } else {
            let (w, k) = lead(n / 10u64.pow(16));
            let low = n % 10u64.pow(16);
            self.put8(pos, w);
            self.put8(pos + k, eight_digits((low / 100_000_000) as u32));
            self.put8(pos + k + 8, eight_digits((low % 100_000_000) as u32));
            pos + k + 16
        }
    }

    /// Writes exactly `d` (1..=19) digits of `n` < 10^d, zero-padded, at `pos`; returns the end.
    #[inline(always)]
    fn put_padded(&mut self, pos: usize, n: u64, d: usize) -> usize {
        if d <= 8 {
            self.put8(pos, eight_digits(n as u32) >> (8 * (8 - d)));
        } else if d <= 16 {
            self.put8(
                pos,
                eight_digits((n / 100_000_000) as u32) >> (8 * (16 - d)),
            );
            self.put8(pos + d - 8, eight_digits((n % 100_000_000) as u32));
        } else {
            let low = n % 10u64.pow(16);
            self.put8(
                pos,
                eight_digits((n / 10u64.pow(16)) as u32) >> (8 * (24 - d)),
            );
            self.put8(pos + d - 16, eight_digits((low / 100_000_000) as u32));
            self.put8(pos + d - 8, eight_digits((low % 100_000_000) as u32));
        }
        pos + d
    }

    /// Stores the eight bytes of `w` (little-endian: its low byte first) at `pos`.
    #[inline(always)]
    fn put8(&mut self, pos: usize, w: u64) {
        self.bytes[pos..pos + 8].copy_from_slice(&w.to_le_bytes());
    }

    /// The text.
    #[cfg(test)]
    fn as_bytes(&self) -> &[u8] {
        &self.bytes[..usize::from(self.len)]
    }
}

/// A column's last text and what it was made from: the value's bits and, for fixed
/// decimals, the rounded scaled value and sign. A navigation log repeats most fields from row
/// to row — bit for bit (biases, σ between filter updates, flags) or at the printed
/// resolution (height, velocity, σ rotated by the heading) — and such a field is copied, not
/// formatted again.
#[derive(Debug, Clone, Copy)]
pub(super) struct ColumnText {
    format: ColumnFormat,
    /// The bits of the value whose text is held (a column starts with the text of +0.0, so
    /// the check of a repeated value is one comparison).
    bits: u64,
    scaled: Option<(u64, bool)>,
    /// For a fixed-decimal text, its integer part and sign: a value that keeps them only
    /// rewrites the decimals.
    whole: Option<(u64, bool)>,
    text: NumberText,
}

impl ColumnText {
    /// A column written in `format`, holding the text of +0.0.
    pub(super) fn new(format: ColumnFormat) -> Self {
        let mut column = Self {
            format,
            bits: 0,
            scaled: None,
            whole: None,
            text: NumberText::EMPTY,
        };
        // +0.0 fits every format's fast path, so this cannot fail.
        column.update_changed(0.0, &mut ryu::Buffer::new());
        column
    }

    /// The column's format.
    pub(super) fn format(&self) -> ColumnFormat {
        self.format
    }

    /// Makes the text that of `v` in the column's format (`NaN`, `inf`, `-inf` for the
    /// non-finite values). False, with the column forgotten, for a fixed-decimal value too
    /// large for a `u64` scaling, which the caller formats with the standard formatter (same
    /// text).
    #[inline(always)]
    pub(super) fn update(&mut self, v: f64, ryu: &mut ryu::Buffer) -> bool {
        self.bits == v.to_bits() || self.update_changed(v, ryu)
    }

    /// [`ColumnText::update`] for a value whose bits differ from the last one.
    #[inline(never)]
    fn update_changed(&mut self, v: f64, ryu: &mut ryu::Buffer) -> bool {
        let bits = v.to_bits();
        match self.format {
            ColumnFormat::Fixed(d) if v.is_finite() => {
                let d = usize::from(d).min(19);
                let Some(q) = scaled(v, d) else {
                    *self = Self::new(self.format);
                    return false;
                };
                let negative = v.is_sign_negative();
                let key = (q, negative);
                if self.scaled != Some(key) {
                    let unit = POW10_U64[d];
                    match self.whole {
                        // The same integer part (q − w·10^d in [0, 10^d)) and sign: only the
                        // decimals change. w·10^d ≤ the previous q, so it does not overflow.
                        Some((w, n))
                            if d > 0 && n == negative && q.wrapping_sub(w * unit) < unit =>
                        {
                            self.text.set_decimals(q - w * unit, d);
                        }
                        _ => {
                            let (int_part, frac_part) = split_scaled(v.abs(), q, d);
                            self.text.set_fixed(int_part, frac_part, d, negative);
                            self.whole = Some((int_part, negative));
                        }
                    }
                    self.scaled = Some(key);
                }
            }
            _ => {
                if v.is_nan() {
                    self.text.set_ascii(b"NaN");
                } else if v.is_infinite() {
                    self.text.set_ascii(if v > 0.0 { b"inf" } else { b"-inf" });
                } else {
                    self.text.set_ascii(ryu.format_finite(v).as_bytes());
                }
                self.scaled = None;
                self.whole = None;
            }
        }
        self.bits = bits;
        true
    }

    /// The current text.
    pub(super) fn text(&self) -> &NumberText {
        &self.text
    }
}

/// The most flag columns of one [`FlagText`].
pub(super) const MAX_FLAGS: usize = 64;

/// The text of a row's trailing 0/1 columns (`0,1,0,…,`, each followed by a comma) for one
/// flag word, rebuilt only when the word changes: flags change a few times a second in a
/// navigation log, so a row copies them in one constant-size move instead of formatting each.
#[derive(Debug, Clone, Copy)]
pub(super) struct FlagText {
    count: usize,
    word: u64,
    bytes: [u8; 2 * MAX_FLAGS],
}

impl FlagText {
    /// The text of `count` (at most [`MAX_FLAGS`]) cleared flags.
    pub(super) fn new(count: usize) -> Self {
        let mut t = Self {
            count: count.min(MAX_FLAGS),
            word: 0,
            bytes: [b','; 2 * MAX_FLAGS],
        };
        t.rebuild();
        t
    }

    /// How many flag columns the text holds.
    pub(super) fn count(&self) -> usize {
        self.count
    }

    /// Makes the text that of `word` (bit `i`: column `i`, 1 when set).
    #[inline(always)]
    pub(super) fn update(&mut self, word: u64) {
        if word != self.word {
            self.word = word;
            self.rebuild();
        }
    }

    fn rebuild(&mut self) {
        for i in 0..self.count {
            self.bytes[2 * i] = b'0' + ((self.word >> i) & 1) as u8;
        }
    }
}

/// One CSV line being assembled. The zero-filled buffer is kept at least a stage longer than
/// the text, so that a [`NumberText`] goes in by one constant-size copy.
#[derive(Debug)]
pub(super) struct LineBuffer {
    bytes: Vec<u8>,
    len: usize,
}

impl LineBuffer {
    pub(super) fn new() -> Self {
        Self {
            bytes: vec![0; 1024],
            len: 0,
        }
    }

    /// Makes room for `n` more bytes.
    #[inline(always)]
    fn room(&mut self, n: usize) {
        if self.len + n > self.bytes.len() {
            let grown = (self.len + n).max(2 * self.bytes.len());
            self.bytes.resize(grown, 0);
        }
    }

    /// Makes room for `fields` more [`LineBuffer::push_reserved_text_then`] calls.
    #[inline(always)]
    pub(super) fn reserve_fields(&mut self, fields: usize) {
        self.room(fields * (STAGE + 1));
    }

    /// Appends `t` and then `separator` (within the same constant-size copy's room), into
    /// room made by [`LineBuffer::reserve_fields`]: no growth check per field.
    #[inline(always)]
    pub(super) fn push_reserved_text_then(&mut self, t: &NumberText, separator: u8) {
        let end = self.len + usize::from(t.len);
        self.bytes[self.len..self.len + STAGE].copy_from_slice(&t.bytes);
        self.bytes[end] = separator;
        self.len = end + 1;
    }

    /// Appends the flag columns of `f` (each followed by a comma).
    #[inline(always)]
    pub(super) fn push_flags(&mut self, f: &FlagText) {
        self.room(f.bytes.len());
        self.bytes[self.len..self.len + f.bytes.len()].copy_from_slice(&f.bytes);
        self.len += 2 * f.count;
    }

    /// Ends a line of fields each followed by a separator: the last separator becomes LF
    /// (a line without fields gets one).
    pub(super) fn end_fields(&mut self) {
        match self.len.checked_sub(1) {
            Some(last) => self.bytes[last] = b'\n',
            None => self.push_byte(b'\n'),
        }
    }

    /// Appends one byte.
    #[inline(always)]
    pub(super) fn push_byte(&mut self, b: u8) {
        self.room(1);
        self.bytes[self.len] = b;
        self.len += 1;
    }

    /// Appends `b` (any length).
    pub(super) fn push_bytes(&mut self, b: &[u8]) {
        self.room(b.len());
        self.bytes[self.len..self.len + b.len()].copy_from_slice(b);
        self.len += b.len();
    }

    /// The line so far.
    pub(super) fn as_bytes(&self) -> &[u8] {
        &self.bytes[..self.len]
    }

    /// Empties the line (the buffer is kept).
    pub(super) fn clear(&mut self) {
        self.len = 0;
    }
}

/// 10^k for k = 0..=19.
const POW10_U64: [u64; 20] = {
    let mut p = [1u64; 20];
    let mut k = 1;
    while k < 20 {
        p[k] = p[k - 1] * 10;
        k += 1;
    }
    p
};

/// `|v| · 10^d` rounded to the nearest integer (ties to even), for finite `v` and d ≤ 19;
/// `None` when it does not fit a `u64`.
#[inline]
fn scaled(v: f64, d: usize) -> Option<u64> {
    scaled_quick(v, d).or_else(|| scaled_exact(v, d))
}

/// `|v| · 10^d` rounded to the nearest integer (ties to even) from the exact binary value:
/// `v = m · 2^e`, so `|v| · 10^d = m · 10^d · 2^e`, one 128-bit product and a shift, the
/// remainder compared with one half. `None` when the result does not fit a `u64`.
#[inline]
fn scaled_exact(v: f64, d: usize) -> Option<u64> {
    let bits = v.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1 << 52) - 1);
    let (m, e) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1 << 52), biased - 1075)
    };
    let product = u128::from(m) * u128::from(POW10_U64[d]);
    let scaled = if e >= 0 {
        if e >= 64 || product.leading_zeros() as i32 <= e {
            return None;
        }
        product << e
    } else {
        let s = e.unsigned_abs();
        if s >= 128 {
            0
        } else {
            let q = product >> s;
            let r = product & ((1u128 << s) - 1);
            let half = 1u128 << (s - 1);
            q + u128::from(r > half || (r == half && q & 1 == 1))
        }
    };
    u64::try_from(scaled).ok()
}

/// [`scaled_exact`]'s result from the floating-point product `y = fl(|v| · 10^d)` when that
/// is certain: below 2^40 the product is within 2^-13 of the exact value, so a `y` farther
/// than 2^-12 from the nearest half-integer rounds like the exact value (the ties and
/// near-ties, and larger values, return `None` and take the exact path).
#[inline(always)]
fn scaled_quick(v: f64, d: usize) -> Option<u64> {
    let y = v.abs() * POW10_F64[d];
    if y.is_nan() || y >= 1_099_511_627_776.0 {
        return None;
    }
    // Both conversions through i64 (one instruction each on x86-64; y < 2^40).
    let whole = y as i64;
    let frac = y - whole as f64;
    let whole = whole as u64;
    let off_half = frac - 0.5;
    if off_half.abs() <= 1.0 / 4096.0 {
        return None;
    }
    Some(whole + u64::from(off_half > 0.0))
}

/// The integer part and the `d` decimals of `q = round(|v| · 10^d)` ([`scaled`]) for
/// `v_abs = |v|`: `q = ⌊|v|⌋·10^d + decimals`, where the decimals can reach 10^d when rounding
/// carries into the integer part (and ⌊|v|⌋ < 2^64 because q is): no division needed.
#[inline(always)]
fn split_scaled(v_abs: f64, q: u64, d: usize) -> (u64, u64) {
    let unit = POW10_U64[d];
    let mut int_part = whole_part(v_abs);
    let mut frac_part = q - int_part * unit;
    if frac_part >= unit {
        int_part += 1;
        frac_part -= unit;
    }
    (int_part, frac_part)
}

/// ⌊a⌋ for 0 ≤ a < 2^64, through the one-instruction i64 conversion when it fits.
#[inline(always)]
fn whole_part(a: f64) -> u64 {
    if a < 9.0e18 {
        a as i64 as u64
    } else {
        a as u64
    }
}

/// 10^k for k = 0..=19 as f64 (exact up to 10^22).
const POW10_F64: [f64; 20] = {
    let mut p = [1.0; 20];
    let mut k = 1;
    while k < 20 {
        p[k] = p[k - 1] * 10.0;
        k += 1;
    }
    p
};

/// Number of decimal digits of `q` (0 for 0): the estimate ⌊bits · log10 2⌋ from the bit
/// length (1233 / 4096 ≈ log10 2), corrected by one comparison.
#[inline(always)]
fn digit_count(q: u64) -> usize {
    let bits = 64 - q.leading_zeros();
    let t = ((bits * 1233) >> 12) as usize;
    t + usize::from(q >= POW10_U64[t])
}

/// The eight decimal digits of `v` < 10^8 as ASCII, zero-padded, most significant in the low
/// byte (first in memory when stored little-endian). Two 32-bit
/// lanes of one `u64` hold the two halves of four digits; each lane is split into pairs with
/// `x / 100 = (x · 10486) >> 20` (exact for x < 10^4), then each 16-bit pair lane into digits
/// with `x / 10 = (x · 103) >> 10` (exact for x < 100). No product crosses a lane.
#[inline(always)]
fn eight_digits(v: u32) -> u64 {
    let v = u64::from(v);
    // Little-endian: the low lane is written first, so it holds the leading four digits.
    let x = (v / 10_000) | ((v % 10_000) << 32);
    let hundreds = ((x * 10_486) >> 20) & 0x0000_007F_0000_007F;
    let x = ((x - hundreds * 100) << 16) | hundreds;
    let tens = ((x * 103) >> 10) & 0x000F_000F_000F_000F;
    let x = ((x - tens * 10) << 8) | tens;
    x | 0x3030_3030_3030_3030
}

#[cfg(test)]
mod tests {
    use super::{digit_count, eight_digits, ColumnFormat, ColumnText};

    fn text(v: f64, d: u8) -> String {
        let mut t = ColumnText::new(ColumnFormat::Fixed(d));
        if t.update(v, &mut ryu::Buffer::new()) {
            String::from_utf8(t.text().as_bytes().to_vec()).unwrap()
        } else {
            format!("{v:.*}", usize::from(d))
        }
    }

    #[test]
    fn eight_digits_match_std_formatting() {
        let mut x: u32 = 0x9E37_79B9;
        let values = (0..20_000)
            .chain((0..8).map(|k| 10u32.pow(k)))
            .chain((1..9).map(|k| 10u32.pow(k) - 1))
            .chain((0..200_000).map(|_| {
                x ^= x << 13;
                x ^= x >> 17;
                x ^= x << 5;
                x % 100_000_000
            }));
        for v in values {
            let got = eight_digits(v).to_le_bytes();
            assert_eq!(std::str::from_utf8(&got).unwrap(), format!("{v:08}"));
        }
    }

    #[test]
    fn digit_count_at_every_power_of_ten() {
        assert_eq!(digit_count(0), 0);
        for k in 0..20u32 {
            let p = 10u64.pow(k);
            assert_eq!(digit_count(p), k as usize + 1, "10^{k}");
            if p > 1 {
                assert_eq!(digit_count(p - 1), k as usize, "10^{k} − 1");
            }
        }
        assert_eq!(digit_count(u64::MAX), 20);
    }

    #[test]
    fn fixed_decimals_match_std_formatting() {
        let cases = [
            0.0,
            -0.0,
            0.5,
            1.5,
            2.5,
            0.125,
            0.375,
            -0.001,
            0.045,
            1e-300,
            5e-324,
            47.3769,
            -105.1471665,
            1756402239.749,
            9.80665,
            123456789.98765432,
            1e17,
            1.8e19,
            3e20,
            f64::MAX,
            -f64::MAX,
            0.1,
            0.7,
            99.995,
            -99.995,
            18446744073709551615.0,
            9999999999999999.5,
        ];
        for v in cases {
            for d in 0..=19u8 {
                assert_eq!(text(v, d), format!("{v:.*}", usize::from(d)), "{v} {d}");
            }
        }
        let mut x: u64 = 0x2545_F491_4F6C_DD1D;
        for _ in 0..50_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let v = f64::from_bits(x);
            if !v.is_finite() {
                continue;
            }
            let d = (x % 20) as u8;
            assert_eq!(text(v, d), format!("{v:.*}", usize::from(d)), "{v:e} {d}");
            let small = (x >> 11) as f64 / (1u64 << 53) as f64 * 2e4 - 1e4;
            assert_eq!(
                text(small, d),
                format!("{small:.*}", usize::from(d)),
                "{small} {d}"
            );
        }
    }
}
