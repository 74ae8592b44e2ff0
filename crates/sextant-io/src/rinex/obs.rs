//! RINEX observation files, versions 2.10/2.11 and 3.00–3.05: header, then a stream of epochs.
//!
//! RINEX 2 observation codes are mapped to their RINEX 3 equivalents per constellation
//! ([`ObsCode::parse_v2`]); an unknown code in the header is an error naming the line. Epoch
//! times are converted from the file's time system (TIME OF FIRST OBS) into GPS time. A value
//! field cut inside its 14 numeric columns is reported as a truncated line; trailing blank
//! fields (which RINEX allows to be omitted) are missing observations.

use std::collections::BTreeMap;
use std::io::BufRead;
use std::path::Path;

use sextant::earth::Ecef;
use sextant::gnss::{CalendarTime, Constellation, GpsTime, ObsCode, SatId, TimeSystem};

use super::{col, count, integer, label, number, Lines, RinexError, RinexErrorKind};

/// What the observation header says.
#[derive(Debug, Clone)]
pub struct ObsHeader {
    /// Format version (2.10, 3.04, …).
    pub version: f64,
    /// Marker (station) name.
    pub marker_name: String,
    /// Approximate antenna position, if given.
    pub approx_position: Option<Ecef>,
    /// Antenna height, east and north eccentricities, m.
    pub antenna_delta_hen_m: [f64; 3],
    /// Observation interval, s, if given.
    pub interval_s: Option<f64>,
    /// Time system of the epochs.
    pub time_system: TimeSystem,
    /// Observation codes per constellation, in file order.
    pub codes: BTreeMap<Constellation, Vec<ObsCode>>,
    /// GLONASS frequency channel per slot (header GLONASS SLOT / FRQ #, completed from
    /// navigation data with [`ObsReader::add_glonass_channels`]).
    pub glonass_channels: BTreeMap<u8, i8>,
}

impl ObsHeader {
    /// The codes recorded for `system` (empty if none).
    pub fn codes_for(&self, system: Constellation) -> &[ObsCode] {
        self.codes.get(&system).map_or(&[], Vec::as_slice)
    }
}

/// One satellite's observations at an epoch, in the order of [`ObsHeader::codes_for`].
#[derive(Debug, Clone, PartialEq)]
pub struct SatObs {
    /// The satellite.
    pub sat: SatId,
    /// Values (m, cycles, Hz, dB-Hz), `None` where blank.
    pub values: Vec<Option<f64>>,
    /// Loss-of-lock indicators (0 when blank).
    pub lli: Vec<u8>,
}

/// One observation epoch.
#[derive(Debug, Clone, PartialEq)]
pub struct ObsEpoch {
    /// Receiver time of the epoch, converted to GPS time.
    pub time: GpsTime,
    /// Epoch flag: 0 OK, 1 power failure before this epoch, 6 cycle slips.
    pub flag: u8,
    /// Receiver clock offset, s, if written.
    pub clock_offset_s: Option<f64>,
    /// The satellites' observations.
    pub sats: Vec<SatObs>,
    /// 1-based line of the epoch record.
    pub line: u64,
}

impl ObsEpoch {
    /// The value of `code` for satellite entry `s`, looked up in `header`.
    pub fn value(&self, header: &ObsHeader, s: &SatObs, code: &ObsCode) -> Option<f64> {
        let i = header
            .codes_for(s.sat.system)
            .iter()
            .position(|c| c == code)?;
        s.values.get(i).copied().flatten()
    }
}

/// Streaming reader of a RINEX observation file.
pub struct ObsReader {
    lines: Lines,
    header: ObsHeader,
    /// RINEX 2 codes as written, mapped per constellation on first use.
    v2_codes: Vec<String>,
    /// Epoch records skipped (special events), with their lines.
    skipped: Vec<String>,
}

impl std::fmt::Debug for ObsReader {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ObsReader")
            .field("file", &self.lines.file)
            .field("line", &self.lines.line_no)
            .finish()
    }
}

impl ObsReader {
    /// Opens a (possibly gzipped) observation file and reads its header.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, RinexError> {
        Self::from_lines(Lines::open(path.as_ref())?)
    }

    /// Reads from any buffered reader; `name` is used in errors.
    pub fn from_reader<R: BufRead + 'static>(reader: R, name: &str) -> Result<Self, RinexError> {
        Self::from_lines(Lines::from_reader(reader, name.to_string())?)
    }

    fn from_lines(mut lines: Lines) -> Result<Self, RinexError> {
        let mut header = ObsHeader {
            version: 0.0,
            marker_name: String::new(),
            approx_position: None,
            antenna_delta_hen_m: [0.0; 3],
            interval_s: None,
            time_system: TimeSystem::Gps,
            codes: BTreeMap::new(),
            glonass_channels: BTreeMap::new(),
        };
        let mut file_system = Constellation::Gps;
        let mut mixed = false;
        let mut v2_codes: Vec<String> = Vec::new();
        let mut v2_count = 0usize;
        let mut v3_pending: Option<(Constellation, usize)> = None;
        let mut time_system_given = false;
        let mut first = true;
        loop {
            let Some(line) = lines.next_line()? else {
                return Err(lines.err(RinexErrorKind::Truncated(
                    "the file ends before END OF HEADER".into(),
                )));
            };
            let line = line.to_string();
            let lab = label(&line);
            let bad = |problem: String| RinexErrorKind::Header {
                label: lab.to_string(),
                problem,
            };
            if first {
                first = false;
                if lab != "RINEX VERSION / TYPE" {
                    return Err(lines.err(RinexErrorKind::Unsupported(format!(
                        "not a RINEX file: the first line's label is '{lab}', expected \
                         'RINEX VERSION / TYPE'"
                    ))));
                }
            }
            match lab {
                "RINEX VERSION / TYPE" => {
                    header.version = number(col(&line, 0, 9))
                        .map_err(|e| lines.err(bad(e)))?
                        .unwrap_or(0.0);
                    if !(2.0..4.0).contains(&header.version) {
                        return Err(lines.err(RinexErrorKind::Unsupported(format!(
                            "RINEX version {} is not supported; expected 2.xx or 3.xx",
                            header.version
                        ))));
                    }
                    if col(&line, 20, 1) != "O" {
                        return Err(lines.err(RinexErrorKind::Unsupported(format!(
                            "file type '{}' is not an observation file (expected 'O')",
                            col(&line, 20, 1)
                        ))));
                    }
                    let s = col(&line, 40, 1).chars().next().unwrap_or(' ');
                    match s {
                        ' ' | 'G' => file_system = Constellation::Gps,
                        'M' => mixed = true,
                        c => {
                            file_system = Constellation::from_letter(c).ok_or_else(|| {
                                lines.err(bad(format!("unknown satellite system '{c}'")))
                            })?
                        }
                    }
                }
                "MARKER NAME" => header.marker_name = col(&line, 0, 60).trim().to_string(),
                "APPROX POSITION XYZ" => {
                    let v = parse_floats(&line, 3).map_err(|e| lines.err(bad(e)))?;
                    header.approx_position = Some(Ecef::new(v[0], v[1], v[2]));
                }
                "ANTENNA: DELTA H/E/N" => {
                    let v = parse_floats(&line, 3).map_err(|e| lines.err(bad(e)))?;
                    header.antenna_delta_hen_m = [v[0], v[1], v[2]];
                }
                "INTERVAL" => {
                    header.interval_s = number(col(&line, 0, 10)).map_err(|e| lines.err(bad(e)))?
                }
                "TIME OF FIRST OBS" => {
                    let ts = col(&line, 48, 3).trim();
                    header.time_system = match ts {
                        "" | "GPS" | "QZS" | "IRN" => TimeSystem::Gps,
                        "GAL" => TimeSystem::Galileo,
                        "BDT" => TimeSystem::Beidou,
                        "GLO" => TimeSystem::Glonass,
                        "UTC" => TimeSystem::Utc,
                        other => {
                            return Err(lines.err(bad(format!("unknown time system '{other}'"))))
                        }
                    };
                    time_system_given = !ts.is_empty();
                }
                "# / TYPES OF OBSERV" => {
                    if v2_codes.is_empty() && v2_count == 0 {
                        v2_count = count(col(&line, 0, 6))
                            .map_err(|e| lines.err(bad(e)))?
                            .unwrap_or(0);
                    }
                    for k in 0..9 {
                        let c = col(&line, 10 + 6 * k, 2).trim();
                        if !c.is_empty() && v2_codes.len() < v2_count {
                            v2_codes.push(c.to_string());
                        }
                    }
                }
                "SYS / # / OBS TYPES" => {
                    let s = col(&line, 0, 1);
                    let (system, total) = if s.trim().is_empty() {
                        v3_pending.ok_or_else(|| {
                            lines.err(bad("continuation line without a system".into()))
                        })?
                    } else {
                        let c = s.chars().next().unwrap_or(' ');
                        let system = Constellation::from_letter(c).ok_or_else(|| {
                            lines.err(bad(format!("unknown satellite system '{c}'")))
                        })?;
                        let n = count(col(&line, 3, 3))
                            .map_err(|e| lines.err(bad(e)))?
                            .unwrap_or(0);
                        (system, n)
                    };
                    let list = header.codes.entry(system).or_default();
                    for k in 0..13 {
                        let c = col(&line, 7 + 4 * k, 3).trim();
                        if c.is_empty() || list.len() >= total {
                            continue;
                        }
                        let code = ObsCode::parse_v3(c).map_err(|e| {
                            lines.err(RinexErrorKind::UnknownObsCode {
                                code: c.to_string(),
                                system: system.name().to_string(),
                                problem: e.to_string(),
                            })
                        })?;
                        list.push(code);
                    }
                    v3_pending = (list.len() < total).then_some((system, total));
                }
                "GLONASS SLOT / FRQ #" => {
                    // Entries "Rnn k" (A3,1X,I2[,1X]); split at each 'R' so that writers
                    // that omit the trailing blank are read too.
                    for entry in col(&line, 3, 57).split('R').skip(1) {
                        let (slot, k_ch) = (col(entry, 0, 2), col(entry, 2, 4).trim());
                        let slot: u8 = slot.trim().parse().map_err(|_| {
                            lines.err(bad(format!("slot 'R{slot}' is not a number")))
                        })?;
                        let k_ch: i8 = k_ch.parse().map_err(|_| {
                            lines.err(bad(format!(
                                "channel '{k_ch}' of R{slot:02} is not an integer"
                            )))
                        })?;
                        header.glonass_channels.insert(slot, k_ch);
                    }
                }
                "END OF HEADER" => break,
                _ => {}
            }
        }
        if header.version < 3.0 {
            if v2_codes.len() != v2_count || v2_count == 0 {
                return Err(lines.err(RinexErrorKind::Header {
                    label: "# / TYPES OF OBSERV".into(),
                    problem: format!(
                        "{} observation types declared, {} listed",
                        v2_count,
                        v2_codes.len()
                    ),
                }));
            }
            // Validate the codes now, against every system the file may contain.
            let systems: Vec<Constellation> = if mixed {
                vec![
                    Constellation::Gps,
                    Constellation::Glonass,
                    Constellation::Galileo,
                    Constellation::Sbas,
                ]
            } else {
                vec![file_system]
            };
            for system in systems {
                let mut list = Vec::with_capacity(v2_codes.len());
                for c in &v2_codes {
                    list.push(ObsCode::parse_v2(c, system).map_err(|e| {
                        lines.err(RinexErrorKind::UnknownObsCode {
                            code: c.clone(),
                            system: system.name().to_string(),
                            problem: e.to_string(),
                        })
                    })?);
                }
                header.codes.insert(system, list);
            }
        } else if header.codes.is_empty() {
            return Err(lines.err(RinexErrorKind::Header {
                label: "SYS / # / OBS TYPES".into(),
                problem: "no observation types declared".into(),
            }));
        }
        if !time_system_given && !mixed {
            header.time_system = match file_system {
                Constellation::Galileo => TimeSystem::Galileo,
                Constellation::Beidou => TimeSystem::Beidou,
                Constellation::Glonass => TimeSystem::Glonass,
                _ => TimeSystem::Gps,
            };
        }
        Ok(Self {
            lines,
            header,
            v2_codes,
            skipped: Vec::new(),
        })
    }

    /// Adds GLONASS (slot, frequency channel) pairs, e.g. from navigation data, for slots the
    /// header does not list.
    pub fn add_glonass_channels(&mut self, channels: impl IntoIterator<Item = (u8, i8)>) {
        for (slot, k) in channels {
            self.header.glonass_channels.entry(slot).or_insert(k);
        }
    }

    /// The header.
    pub fn header(&self) -> &ObsHeader {
        &self.header
    }

    /// The source name.
    pub fn file(&self) -> &str {
        &self.lines.file
    }

    /// Messages about skipped special-event records (`file:line: …`).
    pub fn skipped(&self) -> &[String] {
        &self.skipped
    }

    /// The next epoch with observations (flags 0, 1; flag 6 cycle-slip records and flags 2–5
    /// event records are skipped and noted in [`Self::skipped`]), or `None` at the end.
    pub fn next_epoch(&mut self) -> Result<Option<ObsEpoch>, RinexError> {
        loop {
            let epoch = if self.header.version >= 3.0 {
                self.read_epoch_v3()?
            } else {
                self.read_epoch_v2()?
            };
            match epoch {
                None => return Ok(None),
                Some(e) if e.flag <= 1 => return Ok(Some(e)),
                Some(_) => continue,
            }
        }
    }

    fn trunc(&self, what: String) -> RinexError {
        self.lines.err(RinexErrorKind::Truncated(what))
    }

    fn record(&self, what: String) -> RinexError {
        self.lines.err(RinexErrorKind::Record(what))
    }

    /// Skips `n` event header lines after a special-event epoch.
    fn skip_event_lines(&mut self, n: usize, flag: u8) -> Result<(), RinexError> {
        let start = self.lines.line_no;
        for _ in 0..n {
            if self.lines.next_line()?.is_none() {
                return Err(self.trunc(format!(
                    "event record (flag {flag}) announces {n} lines but the file ends"
                )));
            }
        }
        self.skipped.push(format!(
            "{}:{}: skipped event record with flag {flag} ({n} lines)",
            self.lines.file, start
        ));
        Ok(())
    }

    fn read_epoch_v2(&mut self) -> Result<Option<ObsEpoch>, RinexError> {
        let line = loop {
            match self.lines.next_line()? {
                None => return Ok(None),
                Some(l) if l.trim().is_empty() => continue,
                Some(l) => break l.to_string(),
            }
        };
        let epoch_line = self.lines.line_no;
        let flag = integer(col(&line, 28, 1))
            .map_err(|e| self.record(format!("epoch flag: {e}")))?
            .unwrap_or(0) as u8;
        let nsat = count(col(&line, 29, 3))
            .map_err(|e| self.record(format!("satellite count: {e}")))?
            .unwrap_or(0);
        if (2..=5).contains(&flag) {
            self.skip_event_lines(nsat, flag)?;
            return Ok(Some(self.empty_epoch(flag, epoch_line)));
        }
        let time = self.parse_time_v2(&line)?;
        let clock_offset_s = number(col(&line, 68, 12))
            .map_err(|e| self.record(format!("receiver clock offset: {e}")))?;
        // Satellite list: 12 per line from column 33, continuation lines as needed.
        let mut sat_ids = Vec::with_capacity(nsat);
        let mut current = line;
        let mut k = 0;
        while sat_ids.len() < nsat {
            if k == 12 {
                current = match self.lines.next_line()? {
                    Some(l) => l.to_string(),
                    None => {
                        return Err(
                            self.trunc(format!("epoch lists {nsat} satellites but the file ends"))
                        )
                    }
                };
                k = 0;
            }
            let text = col(&current, 32 + 3 * k, 3);
            if text.len() < 3 {
                return Err(self.trunc(format!(
                    "epoch announces {nsat} satellites but lists {}",
                    sat_ids.len()
                )));
            }
            let sat: SatId = text
                .parse()
                .map_err(|e| self.record(format!("satellite '{text}': {e}")))?;
            sat_ids.push(sat);
            k += 1;
        }
        let nobs = self.v2_codes.len();
        let mut sats = Vec::with_capacity(nsat);
        for sat in sat_ids {
            let mut values = Vec::with_capacity(nobs);
            let mut lli = Vec::with_capacity(nobs);
            let lines_per_sat = nobs.div_ceil(5);
            for _ in 0..lines_per_sat {
                let l = match self.lines.next_line()? {
                    Some(l) => l.to_string(),
                    None => {
                        return Err(self.trunc(format!(
                            "observations of {sat} missing at the end of the file"
                        )))
                    }
                };
                for f in 0..5 {
                    if values.len() == nobs {
                        break;
                    }
                    let (v, i) = self.parse_value(&l, 16 * f, sat)?;
                    values.push(v);
                    lli.push(i);
                }
            }
            if self.header.codes.contains_key(&sat.system) {
                sats.push(SatObs { sat, values, lli });
            }
        }
        Ok(Some(ObsEpoch {
            time,
            flag,
            clock_offset_s,
            sats,
            line: epoch_line,
        }))
    }

    fn empty_epoch(&self, flag: u8, line: u64) -> ObsEpoch {
        ObsEpoch {
            time: GpsTime::EPOCH,
            flag,
            clock_offset_s: None,
            sats: Vec::new(),
            line,
        }
    }

    fn parse_time_v2(&self, line: &str) -> Result<GpsTime, RinexError> {
        let f = |start, len, what: &str| {
            integer(col(line, start, len))
                .map_err(|e| self.record(format!("epoch {what}: {e}")))?
                .ok_or_else(|| self.trunc(format!("epoch {what} missing")))
        };
        let yy = f(0, 3, "year")?;
        let year = if yy < 80 {
            2000 + yy
        } else if yy < 100 {
            1900 + yy
        } else {
            yy
        };
        let sec = number(col(line, 15, 11))
            .map_err(|e| self.record(format!("epoch seconds: {e}")))?
            .ok_or_else(|| self.trunc("epoch seconds missing".into()))?;
        self.make_time(
            year,
            f(3, 3, "month")?,
            f(6, 3, "day")?,
            f(9, 3, "hour")?,
            f(12, 3, "minute")?,
            sec,
        )
    }

    fn make_time(
        &self,
        year: i64,
        month: i64,
        day: i64,
        hour: i64,
        minute: i64,
        sec: f64,
    ) -> Result<GpsTime, RinexError> {
        let c = CalendarTime::new(
            year as i32,
            month as u32,
            day as u32,
            hour as u32,
            minute as u32,
            sec,
        )
        .map_err(|e| self.record(format!("epoch time: {e}")))?;
        GpsTime::from_system_calendar(self.header.time_system, &c)
            .map_err(|e| self.record(format!("epoch time: {e}")))
    }

    /// Parses one 16-column observation field (F14.3, LLI, SSI) at `start`.
    fn parse_value(
        &self,
        line: &str,
        start: usize,
        sat: SatId,
    ) -> Result<(Option<f64>, u8), RinexError> {
        let len = line.len();
        if len > start && len < start + 14 && !col(line, start, 14).trim().is_empty() {
            return Err(self.trunc(format!(
                "observation field of {sat} at column {} is cut after {} of 14 characters \
                 ('{}')",
                start + 1,
                len - start,
                col(line, start, 14)
            )));
        }
        let field = col(line, start, 14);
        let v = match fixed3(field) {
            Some(v) => Some(v),
            None => number(field).map_err(|e| {
                self.record(format!("observation of {sat} at column {}: {e}", start + 1))
            })?,
        };
        let lli = col(line, start + 14, 1).trim().parse::<u8>().unwrap_or(0);
        Ok((v, lli))
    }

    fn read_epoch_v3(&mut self) -> Result<Option<ObsEpoch>, RinexError> {
        let line = loop {
            match self.lines.next_line()? {
                None => return Ok(None),
                Some(l) if l.trim().is_empty() => continue,
                Some(l) if l.starts_with('>') => break l.to_string(),
                Some(l) => {
                    let l = l.chars().take(20).collect::<String>();
                    return Err(self.record(format!(
                        "expected an epoch record starting with '>', found '{l}'"
                    )));
                }
            }
        };
        let epoch_line = self.lines.line_no;
        let flag = integer(col(&line, 31, 1))
            .map_err(|e| self.record(format!("epoch flag: {e}")))?
            .unwrap_or(0) as u8;
        let nsat = count(col(&line, 32, 3))
            .map_err(|e| self.record(format!("satellite count: {e}")))?
            .ok_or_else(|| self.trunc("epoch record has no satellite count".into()))?;
        if (2..=5).contains(&flag) {
            self.skip_event_lines(nsat, flag)?;
            return Ok(Some(self.empty_epoch(flag, epoch_line)));
        }
        let f = |start, len, what: &str| {
            integer(col(&line, start, len))
                .map_err(|e| self.record(format!("epoch {what}: {e}")))?
                .ok_or_else(|| self.trunc(format!("epoch {what} missing")))
        };
        let sec = number(col(&line, 18, 11))
            .map_err(|e| self.record(format!("epoch seconds: {e}")))?
            .ok_or_else(|| self.trunc("epoch seconds missing".into()))?;
        let time = self.make_time(
            f(2, 4, "year")?,
            f(7, 2, "month")?,
            f(10, 2, "day")?,
            f(13, 2, "hour")?,
            f(16, 2, "minute")?,
            sec,
        )?;
        let clock_offset_s = number(col(&line, 41, 15))
            .map_err(|e| self.record(format!("receiver clock offset: {e}")))?;
        let mut sats = Vec::with_capacity(nsat);
        for _ in 0..nsat {
            let l = match self.lines.next_line()? {
                Some(l) => l.to_string(),
                None => {
                    return Err(self.trunc(format!(
                        "epoch announces {nsat} satellites but the file ends after {}",
                        sats.len()
                    )))
                }
            };
            let id = col(&l, 0, 3);
            let sat: SatId = id
                .parse()
                .map_err(|e| self.record(format!("satellite '{id}': {e}")))?;
            let Some(codes) = self.header.codes.get(&sat.system) else {
                return Err(self.record(format!(
                    "{sat} has observations but the header declares no types for {}",
                    sat.system.name()
                )));
            };
            let n = codes.len();
            let mut values = Vec::with_capacity(n);
            let mut lli = Vec::with_capacity(n);
            for k in 0..n {
                let (v, i) = self.parse_value(&l, 3 + 16 * k, sat)?;
                values.push(v);
                lli.push(i);
            }
            sats.push(SatObs { sat, values, lli });
        }
        Ok(Some(ObsEpoch {
            time,
            flag,
            clock_offset_s,
            sats,
            line: epoch_line,
        }))
    }
}

/// The value of an observation field written as RINEX's F14.3 (blanks, an optional `-`, at
/// least one digit, `.`, exactly three digits), or `None` for any other text (the general
/// parser then decides). Digits → integer thousandths → one division: both operands are exact
/// in `f64` and IEEE division rounds correctly, so this is the same `f64` as parsing the text.
fn fixed3(field: &str) -> Option<f64> {
    let t = field.trim_start_matches(' ').as_bytes();
    let (negative, t) = match t.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, t),
    };
    let n = t.len();
    if !(5..=16).contains(&n) || t[n - 4] != b'.' {
        return None;
    }
    let mut thousandths: i64 = 0;
    for &c in t[..n - 4].iter().chain(&t[n - 3..]) {
        if !c.is_ascii_digit() {
            return None;
        }
        thousandths = thousandths * 10 + i64::from(c - b'0');
    }
    let v = thousandths as f64 / 1000.0;
    Some(if negative { -v } else { v })
}

/// The first `n` numbers of a header record's data columns (1–60), split at blanks: the format
/// says 3F14.4, but some writers use wider fields.
fn parse_floats(line: &str, n: usize) -> Result<Vec<f64>, String> {
    let fields: Vec<&str> = col(line, 0, 60).split_whitespace().collect();
    if fields.len() < n {
        return Err(format!("expected {n} numbers, found {}", fields.len()));
    }
    fields[..n]
        .iter()
        .map(|f| Ok(number(f)?.unwrap_or(0.0)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed3_is_bit_identical_to_parsing_and_declines_other_text() {
        for text in [
            "  23619095.450",
            " -12345678.901",
            "         0.000",
            "        -0.000",
            "        -0.001",
            "     41500.250",
            "99999999999.999",
        ] {
            let fast = fixed3(text).expect(text);
            let slow: f64 = text.trim().parse().unwrap();
            assert_eq!(fast.to_bits(), slow.to_bits(), "{text}");
        }
        for text in [
            "", "   ", "  1.5", " 1.2345", " 1.2E+03", "  12.3 4", " --1.000", " .000",
        ] {
            assert_eq!(fixed3(text), None, "'{text}'");
        }
    }
}
