//! Shared text machinery of the readers: a line reader that reuses one buffer, field splitting
//! and a fast, correctly rounded decimal parser.

use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::Path;

use super::error::{quote, NavInputError, NavInputErrorKind};

/// Reads a text source line by line into one reused buffer, skipping blank lines and dropping
/// the line end (LF or CR LF) and a UTF-8 byte-order mark on the first line.
pub(crate) struct LineReader {
    reader: Box<dyn BufRead>,
    buf: Vec<u8>,
    len: usize,
    start: usize,
    line_no: u64,
    file: String,
}

impl LineReader {
    /// Opens `path` (named as given in errors).
    pub(crate) fn open(path: &Path) -> Result<Self, NavInputError> {
        let name = path.display().to_string();
        let file = File::open(path).map_err(|e| NavInputError::io(&name, 0, e))?;
        Ok(Self::new(
            Box::new(BufReader::with_capacity(1 << 16, file)),
            name,
        ))
    }

    /// Reads from `reader`; `name` names the source in errors.
    pub(crate) fn new(reader: Box<dyn BufRead>, name: String) -> Self {
        Self {
            reader,
            buf: Vec::with_capacity(256),
            len: 0,
            start: 0,
            line_no: 0,
            file: name,
        }
    }

    /// Reads the next non-blank line. Returns `Ok(false)` at the end of the input.
    pub(crate) fn next_line(&mut self) -> Result<bool, NavInputError> {
        loop {
            self.buf.clear();
            let n = self
                .reader
                .read_until(b'\n', &mut self.buf)
                .map_err(|e| NavInputError::io(&self.file, self.line_no + 1, e))?;
            if n == 0 {
                self.len = 0;
                self.start = 0;
                return Ok(false);
            }
            self.line_no += 1;
            let mut len = self.buf.len();
            while len > 0 && matches!(self.buf[len - 1], b'\n' | b'\r') {
                len -= 1;
            }
            self.start = if self.line_no == 1 && self.buf[..len].starts_with(b"\xEF\xBB\xBF") {
                3
            } else {
                0
            };
            self.len = len;
            if self.buf[self.start..len]
                .iter()
                .any(|b| !matches!(b, b' ' | b'\t'))
            {
                return Ok(true);
            }
        }
    }

    /// The current line without its line end.
    pub(crate) fn line(&self) -> &[u8] {
        &self.buf[self.start..self.len]
    }

    /// The current line as text.
    pub(crate) fn text(&self) -> Result<&str, NavInputError> {
        std::str::from_utf8(self.line())
            .map_err(|_| self.error(None, NavInputErrorKind::InvalidUtf8))
    }

    /// 1-based number of the current line.
    pub(crate) fn line_no(&self) -> u64 {
        self.line_no
    }

    /// The source name.
    pub(crate) fn file(&self) -> &str {
        &self.file
    }

    /// An error at the current line.
    pub(crate) fn error(&self, field: Option<&str>, kind: NavInputErrorKind) -> NavInputError {
        NavInputError::new(&self.file, self.line_no, field, kind)
    }
}

/// Splits a comma-separated line into fields with surrounding spaces and tabs removed.
pub(crate) fn comma_fields(line: &[u8]) -> impl Iterator<Item = &[u8]> {
    line.split(|&b| b == b',').map(trim_spaces)
}

/// Splits a line at runs of spaces, tabs or commas (KF-GINS and RTKLIB text files).
pub(crate) fn blank_fields(line: &[u8]) -> impl Iterator<Item = &[u8]> {
    line.split(|&b| matches!(b, b' ' | b'\t' | b','))
        .filter(|f| !f.is_empty())
}

/// `field` without leading and trailing spaces and tabs.
pub(crate) fn trim_spaces(mut field: &[u8]) -> &[u8] {
    while let [b' ' | b'\t', rest @ ..] = field {
        field = rest;
    }
    while let [rest @ .., b' ' | b'\t'] = field {
        field = rest;
    }
    field
}

/// Exact powers of ten representable in f64 (10²² is the largest).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// A decimal number as an integer mantissa and a power of ten: `±digits × 10^exp10`.
pub(crate) struct Decimal {
    pub(crate) negative: bool,
    pub(crate) digits: u64,
    pub(crate) exp10: i32,
}

/// Scans `[+-]digits[.digits][(e|E)[+-]digits]` with at most 19 digits in the mantissa.
/// `None` for anything else (more digits, NaN, infinity, hexadecimal, garbage).
pub(crate) fn scan_decimal(field: &[u8]) -> Option<Decimal> {
    if field.is_empty() {
        return None;
    }
    let (negative, mut rest) = match field {
        [b'-', rest @ ..] => (true, rest),
        [b'+', rest @ ..] => (false, rest),
        _ => (false, field),
    };
    let mut digits: u64 = 0;
    let mut n_digits = 0u32;
    let mut exp10: i32 = 0;
    let mut seen_dot = false;
    while let [c, tail @ ..] = rest {
        match c {
            b'0'..=b'9' => {
                if n_digits > 0 || *c != b'0' {
                    n_digits += 1;
                }
                digits = digits.wrapping_mul(10).wrapping_add(u64::from(c - b'0'));
                if seen_dot {
                    exp10 -= 1;
                }
            }
            b'.' if !seen_dot => seen_dot = true,
            _ => break,
        }
        rest = tail;
    }
    let mantissa_len = field.len() - rest.len() - usize::from(matches!(field[0], b'-' | b'+'));
    if n_digits > 19 || mantissa_len == usize::from(seen_dot) {
        return None;
    }
    if let [b'e' | b'E', tail @ ..] = rest {
        let (exp_negative, mut tail) = match tail {
            [b'-', t @ ..] => (true, t),
            [b'+', t @ ..] => (false, t),
            _ => (false, tail),
        };
        if tail.is_empty() {
            return None;
        }
        let mut e: i32 = 0;
        while let [c @ b'0'..=b'9', t @ ..] = tail {
            e = (e * 10 + i32::from(c - b'0')).min(100_000);
            tail = t;
        }
        rest = tail;
        exp10 += if exp_negative { -e } else { e };
    }
    rest.is_empty().then_some(Decimal {
        negative,
        digits,
        exp10,
    })
}

/// Parses a decimal number, correctly rounded: Clinger's exact fast path when the mantissa has
/// at most 15 significant digits (below 2⁵³) and the power of ten is exact (|e| ≤ 22),
/// otherwise the standard library's parser (which also reads `NaN` and `inf`).
pub(crate) fn parse_f64(field: &[u8]) -> Option<f64> {
    if let Some(d) = scan_decimal(field) {
        if d.digits <= 1 << 53 && d.exp10.unsigned_abs() <= 22 {
            let m = d.digits as f64;
            let v = if d.exp10 < 0 {
                m / POW10[d.exp10.unsigned_abs() as usize]
            } else {
                m * POW10[d.exp10 as usize]
            };
            return Some(if d.negative { -v } else { v });
        }
    }
    std::str::from_utf8(field).ok()?.parse().ok()
}

/// A required finite number: empty, non-numeric and non-finite fields are errors.
pub(crate) fn finite_f64(field: &[u8]) -> Result<f64, NavInputErrorKind> {
    if field.is_empty() {
        return Err(NavInputErrorKind::EmptyField);
    }
    let v = parse_f64(field).ok_or_else(|| NavInputErrorKind::NonNumeric { text: quote(field) })?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(NavInputErrorKind::NotFinite { text: quote(field) })
    }
}

/// A non-negative integer written as an integer or as an integral decimal (`25`, `25.000`).
pub(crate) fn count_u32(field: &[u8]) -> Result<u32, NavInputErrorKind> {
    let v = finite_f64(field)?;
    if v >= 0.0 && v.fract() == 0.0 && v <= f64::from(u32::MAX) {
        Ok(v as u32)
    } else {
        Err(NavInputErrorKind::BadValue {
            text: quote(field),
            expected: "a non-negative integer".to_string(),
        })
    }
}

/// Checks that `t_s` does not go back from `previous` (for IMU samples it must increase).
pub(crate) fn check_time(
    previous: &mut Option<f64>,
    t_s: f64,
    strictly_increasing: bool,
) -> Result<(), NavInputErrorKind> {
    if let Some(p) = *previous {
        if t_s < p || (strictly_increasing && t_s == p) {
            return Err(NavInputErrorKind::TimeBackwards {
                previous: p,
                current: t_s,
                hint: if strictly_increasing {
                    "; IMU sample times must increase"
                } else {
                    ""
                },
            });
        }
    }
    *previous = Some(t_s);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parser_agrees_with_std_bit_for_bit() {
        let cases = [
            "0",
            "-0",
            "1",
            "0.001926935672",
            "-9.809155844",
            "100000.000000000",
            "47.376937938",
            ".5",
            "5.",
            "1e-5",
            "-2.5E+3",
            "123456789012345678",
            "1234567890123456789012",
            "0.1",
            "0.3",
            "1.7976931348623157e308",
            "4.9e-324",
            "9007199254740993",
            "1756402239.749",
            "nan",
            "NaN",
            "inf",
            "-inf",
            "+7",
        ];
        for c in cases {
            let ours = parse_f64(c.as_bytes());
            let std: Option<f64> = c.parse().ok();
            match (ours, std) {
                (Some(a), Some(b)) if a.is_nan() => assert!(b.is_nan(), "{c}"),
                (a, b) => assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "{c}"),
            }
        }
        for bad in ["", "-", ".", "1e", "1.2.3", "abc", "1,5", "e5", "--1"] {
            assert_eq!(parse_f64(bad.as_bytes()), None, "{bad}");
        }
    }

    #[test]
    fn random_decimals_agree_with_std() {
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        for _ in 0..20_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let digits = x % 10_000_000_000_000;
            let decimals = (x >> 50) % 16;
            let s = format!(
                "{}{}e-{decimals}",
                if x & 1 == 0 { "-" } else { "" },
                digits
            );
            assert_eq!(
                parse_f64(s.as_bytes()).map(f64::to_bits),
                s.parse::<f64>().ok().map(f64::to_bits),
                "{s}"
            );
        }
    }
}
