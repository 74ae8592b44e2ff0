//! Hatanaka-compressed RINEX observation files (Compact RINEX 1.0 for RINEX 2, 3.0 for
//! RINEX 3; Hatanaka 2008, "A compression format and tools for GNSS observation data",
//! Bull. GSI 55): decoded on the fly into RINEX text for the observation reader.
//!
//! Compact RINEX keeps the RINEX header verbatim, writes each epoch line as the characters that
//! changed from the previous one (space = unchanged, `&` = a space; a line starting with `&` in
//! 1.0 or `>` in 3.0 is given in full), the receiver clock offset and every observation as
//! integer differences of order up to `n`, started by an `n&value` field (values in units of
//! 0.001, clock in 1e-9 s for 1.0 and 1e-12 s for 3.0), and the LLI/SSI flags as changed
//! characters. Event records (flags 2–5) and their lines are written as they are.
//! Error line numbers given by the observation reader are those of the decoded RINEX text.

use std::collections::{BTreeMap, HashMap};
use std::io::{self, BufRead, Read};

use crate::line::read_line;

/// One differenced quantity: arc order and the last value and its differences.
#[derive(Debug, Clone, Default)]
struct Arc {
    arc_order: usize,
    order: usize,
    d: [i64; 10],
}

impl Arc {
    /// Applies one field (`n&value` restarts the arc); returns the value.
    fn apply(&mut self, field: &str) -> Result<i64, String> {
        if let Some((n, v)) = field.split_once('&') {
            let n: usize = n
                .parse()
                .map_err(|_| format!("bad arc order in '{field}'"))?;
            if n == 0 || n > 9 {
                return Err(format!("arc order {n} in '{field}' is outside 1–9"));
            }
            let v: i64 = v.parse().map_err(|_| format!("bad value in '{field}'"))?;
            *self = Arc {
                arc_order: n,
                order: 0,
                d: [0; 10],
            };
            self.d[0] = v;
            return Ok(v);
        }
        if self.arc_order == 0 {
            return Err(format!(
                "difference '{field}' without an arc start (n&value)"
            ));
        }
        let v: i64 = field
            .parse()
            .map_err(|_| format!("bad difference '{field}'"))?;
        if self.order < self.arc_order {
            self.order += 1;
        }
        self.d[self.order] = v;
        for j in (0..self.order).rev() {
            self.d[j] += self.d[j + 1];
        }
        Ok(self.d[0])
    }
}

/// Applies a changed-characters line to `prev` (space keeps, `&` blanks, others replace).
fn apply_text(prev: &mut Vec<u8>, diff: &str) {
    for (i, c) in diff.bytes().enumerate() {
        if i >= prev.len() {
            prev.push(b' ');
        }
        match c {
            b' ' => {}
            b'&' => prev[i] = b' ',
            other => prev[i] = other,
        }
    }
}

/// Appends thousandths `v` as F14.3 (right-aligned in 14 columns, as `{:>14.3}` would print
/// `v / 1000`), without going through `format!`: this runs once per observation.
fn push_f14_3(out: &mut Vec<u8>, v: i64) {
    let mut digits = [b' '; 24];
    let mut i = digits.len();
    let mut a = v.unsigned_abs();
    for _ in 0..3 {
        i -= 1;
        digits[i] = b'0' + (a % 10) as u8;
        a /= 10;
    }
    i -= 1;
    digits[i] = b'.';
    loop {
        i -= 1;
        digits[i] = b'0' + (a % 10) as u8;
        a /= 10;
        if a == 0 {
            break;
        }
    }
    if v < 0 {
        i -= 1;
        digits[i] = b'-';
    }
    let text = &digits[i..];
    out.extend(core::iter::repeat_n(
        b' ',
        14usize.saturating_sub(text.len()),
    ));
    out.extend_from_slice(text);
}

/// Ends the line that started at `start` in `out`: trailing blanks dropped, then `\n`.
fn end_line(out: &mut Vec<u8>, start: usize) {
    let keep = out[start..]
        .iter()
        .rposition(|&b| b != b' ')
        .map_or(start, |p| start + p + 1);
    out.truncate(keep);
    out.push(b'\n');
}

/// One satellite's decoding state.
#[derive(Debug, Clone, Default)]
struct SatState {
    /// One differenced arc per observation type.
    arcs: Vec<Arc>,
    /// The LLI and SSI characters of every observation type, as last changed.
    flags: Vec<u8>,
}

/// The decoder: a `Read` of RINEX text over a Compact RINEX source.
pub(crate) struct CrxDecoder<R: BufRead> {
    inner: R,
    crx3: bool,
    in_header: bool,
    /// Observation types per system letter (RINEX 2: one count for all, key ' ').
    ntypes: BTreeMap<char, usize>,
    epoch: Vec<u8>,
    clock: Arc,
    /// Per satellite (its three-character id): observation arcs and LLI/SSI flags.
    sats: HashMap<[u8; 3], SatState>,
    /// The current satellite's decoded values (kept to reuse its allocation).
    values: Vec<Option<i64>>,
    /// Decoded RINEX text not yet read, from `out_pos` on.
    out: Vec<u8>,
    out_pos: usize,
    /// The current compact line as read, then as text without its line end.
    raw: Vec<u8>,
    line: String,
    line_no: u64,
    /// The source name, for warnings.
    name: String,
    done: bool,
}

impl<R: BufRead> CrxDecoder<R> {
    /// Wraps a source positioned after the two CRINEX header lines; `crx3` for version 3.0;
    /// `name` names the source in warnings.
    pub(crate) fn new(inner: R, crx3: bool, name: &str) -> Self {
        Self {
            inner,
            crx3,
            in_header: true,
            ntypes: BTreeMap::new(),
            epoch: Vec::new(),
            clock: Arc::default(),
            sats: HashMap::new(),
            values: Vec::new(),
            out: Vec::new(),
            out_pos: 0,
            raw: Vec::new(),
            line: String::new(),
            line_no: 2,
            name: name.to_string(),
            done: false,
        }
    }

    /// The next compact line (bounded, a cut last line dropped: [`crate::line`]).
    fn next_line(&mut self) -> io::Result<bool> {
        self.line.clear();
        if !read_line(&mut self.inner, &mut self.raw, &self.name, self.line_no + 1)? {
            return Ok(false);
        }
        self.line_no += 1;
        let text = std::str::from_utf8(&self.raw)
            .map_err(|_| self.bad("the line is not valid ASCII/UTF-8 text".into()))?;
        self.line.push_str(text.trim_end_matches(['\n', '\r']));
        Ok(true)
    }

    fn bad(&self, msg: String) -> io::Error {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!("Compact RINEX line {}: {msg}", self.line_no),
        )
    }

    fn emit(&mut self, text: &str) {
        self.out.extend_from_slice(text.as_bytes());
        self.out.push(b'\n');
    }

    fn header_line(&mut self) -> io::Result<()> {
        let line = self.line.clone();
        let label = super::label(&line).to_string();
        match label.as_str() {
            "# / TYPES OF OBSERV" => {
                if let Ok(n) = super::col(&line, 0, 6).trim().parse::<usize>() {
                    self.ntypes.insert(' ', n);
                }
            }
            "SYS / # / OBS TYPES" => {
                let sys = line.chars().next().unwrap_or(' ');
                if sys != ' ' {
                    if let Ok(n) = super::col(&line, 3, 3).trim().parse::<usize>() {
                        self.ntypes.insert(sys, n);
                    }
                }
            }
            "END OF HEADER" => self.in_header = false,
            _ => {}
        }
        self.emit(&line);
        Ok(())
    }

    /// Decodes one epoch (or event) record into `out`.
    fn record(&mut self) -> io::Result<()> {
        let diff = self.line.clone();
        let init = if self.crx3 {
            diff.starts_with('>')
        } else {
            diff.starts_with('&')
        };
        if init {
            self.epoch.clear();
        }
        apply_text(&mut self.epoch, &diff);
        let epoch = String::from_utf8_lossy(&self.epoch).into_owned();
        let (flag_col, n_col, sat_col) = if self.crx3 {
            (31, 32, 41)
        } else {
            (28, 29, 32)
        };
        let flag = super::col(&epoch, flag_col, 1)
            .trim()
            .parse::<u8>()
            .unwrap_or(0);
        let nsat = super::col(&epoch, n_col, 3)
            .trim()
            .parse::<usize>()
            .map_err(|_| self.bad(format!("no satellite count in epoch line '{epoch}'")))?;
        if (2..=5).contains(&flag) {
            let head = if self.crx3 {
                super::col(&epoch, 0, 35)
            } else {
                super::col(&epoch, 0, 32)
            };
            let head = head.trim_end().to_string();
            self.emit(&head);
            for _ in 0..nsat {
                if !self.next_line()? {
                    return Err(self.bad("event record ends early".into()));
                }
                let l = self.line.clone();
                self.emit(&l);
            }
            self.epoch.clear();
            return Ok(());
        }
        let sats: Vec<String> = (0..nsat)
            .map(|k| super::col(&epoch, sat_col + 3 * k, 3).to_string())
            .collect();
        if sats.iter().any(|s| s.len() < 3) {
            return Err(self.bad(format!("epoch line lists fewer than {nsat} satellites")));
        }
        // Receiver clock offset line.
        if !self.next_line()? {
            return Err(self.bad("missing clock offset line".into()));
        }
        let clock_line = self.line.trim().to_string();
        let clock = if clock_line.is_empty() {
            None
        } else {
            Some(self.clock.apply(&clock_line).map_err(|e| self.bad(e))?)
        };
        // Epoch line(s) in RINEX form.
        if self.crx3 {
            let mut head = format!("{:<35}", super::col(&epoch, 0, 35));
            if let Some(c) = clock {
                head.push_str(&format!("      {:>15}", fixed(c, 12)));
            }
            self.emit(head.trim_end());
        } else {
            let mut first = format!("{:<32}", super::col(&epoch, 0, 32));
            for s in sats.iter().take(12) {
                first.push_str(s);
            }
            if let Some(c) = clock {
                first = format!("{first:<68}{:>12}", fixed(c, 9));
            }
            self.emit(&first);
            for chunk in sats[sats.len().min(12)..].chunks(12) {
                let mut l = " ".repeat(32);
                chunk.iter().for_each(|s| l.push_str(s));
                self.emit(&l);
            }
        }
        for sat in sats {
            if !self.next_line()? {
                return Err(self.bad(format!("data line of {sat} missing")));
            }
            self.data_line(&sat)?;
        }
        Ok(())
    }

    /// Decodes the data line of satellite `sat` (in `line`) into RINEX text, writing the
    /// F14.3 values and their flags straight into `out`.
    fn data_line(&mut self, sat: &str) -> io::Result<()> {
        let key = if self.crx3 {
            sat.chars().next().unwrap_or('G')
        } else {
            ' '
        };
        let n = *self
            .ntypes
            .get(&key)
            .ok_or_else(|| self.bad(format!("no observation types for {sat}")))?;
        let id: [u8; 3] = sat
            .as_bytes()
            .try_into()
            .map_err(|_| self.bad(format!("satellite '{sat}' is not three characters")))?;
        let line = std::mem::take(&mut self.line);
        let mut parts = line.splitn(n + 1, ' ');
        let state = self.sats.entry(id).or_insert_with(|| SatState {
            arcs: vec![Arc::default(); n],
            flags: Vec::new(),
        });
        if state.arcs.len() < n {
            state.arcs.resize(n, Arc::default());
        }
        self.values.clear();
        let mut error = None;
        for arc in state.arcs.iter_mut().take(n) {
            match parts.next() {
                Some(f) if !f.is_empty() => match arc.apply(f) {
                    Ok(v) => self.values.push(Some(v)),
                    Err(e) => {
                        error.get_or_insert(e);
                        self.values.push(None);
                    }
                },
                _ => self.values.push(None),
            }
        }
        apply_text(&mut state.flags, parts.next().unwrap_or(""));
        let len = state.flags.len().max(2 * n);
        state.flags.resize(len, b' ');
        self.line = line;
        if let Some(e) = error {
            return Err(self.bad(format!("{sat}: {e}")));
        }
        let out = &mut self.out;
        let mut start = out.len();
        if self.crx3 {
            out.extend_from_slice(&id);
        }
        for (k, value) in self.values.iter().enumerate() {
            if !self.crx3 && k > 0 && k % 5 == 0 {
                end_line(out, start);
                start = out.len();
            }
            match value {
                Some(v) => {
                    push_f14_3(out, *v);
                    out.extend_from_slice(&state.flags[2 * k..2 * k + 2]);
                }
                None => out.extend_from_slice(&[b' '; 16]),
            }
        }
        if self.crx3 || n > 0 {
            end_line(out, start);
        }
        Ok(())
    }

    fn fill(&mut self) -> io::Result<()> {
        if self.out_pos == self.out.len() {
            self.out.clear();
            self.out_pos = 0;
        }
        while self.out.is_empty() && !self.done {
            if !self.next_line()? {
                self.done = true;
                break;
            }
            if self.in_header {
                self.header_line()?;
            } else if self.line.trim().is_empty() {
                continue;
            } else {
                self.record()?;
            }
        }
        Ok(())
    }
}

/// Integer `v` in units of 10^-`decimals` as fixed-point text.
fn fixed(v: i64, decimals: u32) -> String {
    let scale = 10u64.pow(decimals);
    let sign = if v < 0 { "-" } else { "" };
    let a = v.unsigned_abs();
    format!(
        "{sign}{}.{:0width$}",
        a / scale,
        a % scale,
        width = decimals as usize
    )
}

impl<R: BufRead> Read for CrxDecoder<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        self.fill()?;
        let pending = &self.out[self.out_pos..];
        let n = buf.len().min(pending.len());
        buf[..n].copy_from_slice(&pending[..n]);
        self.out_pos += n;
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arcs_and_text_differences() {
        let mut a = Arc::default();
        // Values 100, 103, 109, 118 (second differences 3, 0): fields 3&100, 3, 3, 0.
        assert_eq!(a.apply("3&100").unwrap(), 100);
        assert_eq!(a.apply("3").unwrap(), 103);
        assert_eq!(a.apply("3").unwrap(), 109);
        assert_eq!(a.apply("0").unwrap(), 118);
        assert!(Arc::default().apply("5").is_err());
        let mut t = b"ABC D".to_vec();
        apply_text(&mut t, " x& ZZ");
        assert_eq!(t, b"Ax  ZZ");
        for (v, text) in [
            (-691177898, "   -691177.898"),
            (5, "         0.005"),
            (-5, "        -0.005"),
            (0, "         0.000"),
            (123456789012345, "123456789012.345"),
        ] {
            let mut out = Vec::new();
            push_f14_3(&mut out, v);
            assert_eq!(out, text.as_bytes(), "{v}");
            assert_eq!(text, format!("{:>14.3}", v as f64 / 1000.0));
        }
        assert_eq!(fixed(-12, 9), "-0.000000012");
    }
}
