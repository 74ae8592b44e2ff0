//! Per-epoch raw GNSS observations (pseudorange, Doppler, carrier of each satellite, and the
//! C/N0 of each satellite's signals, [`SignalCn0`]) for tightly coupled runs: the one epoch type every raw source produces ([`ObservationEpoch`]),
//! and the reader of `sextant simulate`'s `gnss_raw.csv` ([`GnssRawCsvReader`], schema in
//! docs/simulate.md). RINEX observation files give the same epochs through
//! [`crate::rinex::measurements`].

use std::io::BufRead;
use std::path::Path;

use sextant::gnss::spp::{Measurement, SignalKind};
use sextant::gnss::{GpsTime, SatId};

use super::error::{quote, NavInputError, NavInputErrorKind};
use super::named_csv::{NamedCsv, Want};
use super::text::{check_time, comma_fields};

/// One epoch of raw observations.
#[derive(Debug, Clone, PartialEq)]
pub struct ObservationEpoch {
    /// Time of validity on the run's time base, s (for RINEX and receiver logs: GPST seconds
    /// since 1970-01-01 as calendar seconds, the convention of the project's CSVs).
    pub t_s: f64,
    /// Receiver time tag (GPS time).
    pub time: GpsTime,
    /// Line of the epoch's first record in its file.
    pub line: u64,
    /// One measurement per satellite (and signal).
    pub measurements: Vec<Measurement>,
    /// The carrier-to-noise density of each satellite's signals (RINEX `S` observations,
    /// RXM-RAWX `cno`, gnss_raw.csv `cn0_dbhz`); empty when the source has none.
    pub cn0: Vec<SignalCn0>,
}

/// The carrier-to-noise density of one satellite's signal at an epoch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignalCn0 {
    /// The satellite.
    pub sat: SatId,
    /// RINEX band digit.
    pub band: u8,
    /// RINEX tracking attribute (`C`, `W`, `Q`, …), `None` where the source gives only the
    /// band (gnss_raw.csv).
    pub attribute: Option<char>,
    /// C/N0, dB-Hz.
    pub cn0_dbhz: f64,
}

const fn want(names: &'static [(&'static str, f64)], required: bool) -> Want {
    Want {
        names,
        required,
        prefix: "",
        accepted: "",
    }
}

/// Columns: week, seconds of week, t_s, band, frequency, pseudorange, carrier, Doppler, LLI,
/// C/N0.
static WANTS: [Want; 10] = [
    want(&[("t_gps_week", 1.0)], true),
    want(&[("t_gps_s", 1.0)], true),
    want(&[("t_s", 1.0)], true),
    want(&[("band", 1.0)], true),
    want(&[("frequency_hz", 1.0)], true),
    want(&[("pseudorange_m", 1.0)], true),
    want(&[("carrier_cycles", 1.0)], false),
    want(&[("doppler_hz", 1.0)], false),
    want(&[("loss_of_lock", 1.0)], false),
    want(&[("cn0_dbhz", 1.0)], false),
];

/// Streams `gnss_raw.csv` epoch by epoch, keeping the rows of one band (the `truth_*`
/// columns are never read).
pub struct GnssRawCsvReader {
    csv: NamedCsv<10>,
    sat_column: usize,
    band: u8,
    /// The first row of the next epoch (values, satellite, line).
    pending: Option<([f64; 10], SatId, u64)>,
    previous_t: Option<f64>,
}

impl GnssRawCsvReader {
    /// Opens `path`, keeping the measurements on RINEX band `band` (1 = L1/E1).
    pub fn open(path: impl AsRef<Path>, band: u8) -> Result<Self, NavInputError> {
        let path = path.as_ref();
        let csv = NamedCsv::open(path, &WANTS, "a gnss_raw.csv header (docs/simulate.md)")?;
        let header = std::fs::File::open(path)
            .and_then(|f| {
                let mut first = String::new();
                std::io::BufReader::new(f).read_line(&mut first)?;
                Ok(first)
            })
            .map_err(|e| csv.lines.error(None, NavInputErrorKind::Io(e)))?;
        let sat_column = header
            .split(',')
            .position(|c| c.trim() == "sat")
            .ok_or_else(|| {
                NavInputError::new(
                    csv.lines.file(),
                    1,
                    Some("sat"),
                    NavInputErrorKind::MissingColumn {
                        expected: "sat (RINEX satellite name, e.g. G07)".to_string(),
                    },
                )
            })?;
        Ok(Self {
            csv,
            sat_column,
            band,
            pending: None,
            previous_t: None,
        })
    }

    /// The next row of the wanted band.
    fn next_row(&mut self) -> Result<Option<([f64; 10], SatId, u64)>, NavInputError> {
        loop {
            let Some(v) = self.csv.next_row()? else {
                return Ok(None);
            };
            check_time(&mut self.previous_t, v[2], false)
                .map_err(|k| self.csv.lines.error(Some("t_s"), k))?;
            if v[3] != f64::from(self.band) {
                continue;
            }
            let field = comma_fields(self.csv.lines.line())
                .nth(self.sat_column)
                .unwrap_or_default();
            let text = String::from_utf8_lossy(field);
            let sat: SatId = text.trim().parse().map_err(|_| {
                self.csv.lines.error(
                    Some("sat"),
                    NavInputErrorKind::BadValue {
                        text: quote(field),
                        expected: "a RINEX satellite name such as G07".to_string(),
                    },
                )
            })?;
            return Ok(Some((v, sat, self.csv.lines.line_no())));
        }
    }

    /// The next epoch (`None` at the end of the file).
    pub fn next_epoch(&mut self) -> Result<Option<ObservationEpoch>, NavInputError> {
        let Some((v, sat, line)) = self
            .pending
            .take()
            .map_or_else(|| self.next_row(), |p| Ok(Some(p)))?
        else {
            return Ok(None);
        };
        let time = GpsTime::new(v[0] as i32, v[1]).map_err(|e| {
            NavInputError::new(
                self.csv.lines.file(),
                line,
                Some("t_gps_s"),
                NavInputErrorKind::BadValue {
                    text: format!("{} {}", v[0], v[1]),
                    expected: format!("a GPS week and seconds of week ({e})"),
                },
            )
        })?;
        let mut epoch = ObservationEpoch {
            t_s: v[2],
            time,
            line,
            measurements: vec![self.measurement(&v, sat)],
            cn0: Vec::new(),
        };
        epoch.cn0.extend(self.cn0(&v, sat));
        while let Some((w, sat, line)) = self.next_row()? {
            if w[2] != epoch.t_s {
                self.pending = Some((w, sat, line));
                break;
            }
            epoch.measurements.push(self.measurement(&w, sat));
            epoch.cn0.extend(self.cn0(&w, sat));
        }
        Ok(Some(epoch))
    }

    /// The row's C/N0, when the file has the column and the row a value.
    fn cn0(&self, v: &[f64; 10], sat: SatId) -> Option<SignalCn0> {
        (!v[9].is_nan()).then_some(SignalCn0 {
            sat,
            band: self.band,
            attribute: None,
            cn0_dbhz: v[9],
        })
    }

    fn measurement(&self, v: &[f64; 10], sat: SatId) -> Measurement {
        let some = |x: f64| (!x.is_nan()).then_some(x);
        Measurement {
            sat,
            pseudorange_m: v[5],
            signal: SignalKind::Single { band: self.band },
            frequency_hz: v[4],
            doppler_hz: some(v[7]),
            phase_cycles: some(v[6]),
            loss_of_lock: v[8] == 1.0,
        }
    }

    /// The file's name, as errors give it.
    pub fn file(&self) -> &str {
        self.csv.lines.file()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A scratch file named for the test and process.
    fn scratch(name: &str, text: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("sextant-obs-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("gnss_raw.csv");
        std::fs::write(&path, text).unwrap();
        path
    }

    #[test]
    fn groups_rows_by_epoch_and_keeps_one_band() {
        let path = scratch(
            "groups",
            "t_gps_week,t_gps_s,t_s,sat,band,frequency_hz,pseudorange_m,carrier_cycles,doppler_hz,loss_of_lock,truth_range_m\n\
             1316,518400.0001,0,G05,1,1575420000,21000000.5,1,-100.5,1,9\n\
             1316,518400.0001,0,G05,2,1227600000,21000001.5,1,-80.5,1,9\n\
             1316,518400.0001,0,G07,1,1575420000,22000000.5,1,200.25,0,9\n\
             1316,518401.0001,1,G05,1,1575420000,21000010.5,,,0,9\n",
        );
        let mut r = GnssRawCsvReader::open(&path, 1).unwrap();
        let e = r.next_epoch().unwrap().unwrap();
        assert_eq!((e.t_s, e.line, e.measurements.len()), (0.0, 2, 2));
        assert_eq!(e.measurements[1].sat.prn, 7);
        assert_eq!(e.measurements[1].doppler_hz, Some(200.25));
        assert!(e.measurements[0].loss_of_lock);
        let e = r.next_epoch().unwrap().unwrap();
        assert_eq!((e.t_s, e.measurements.len()), (1.0, 1));
        assert_eq!(e.measurements[0].doppler_hz, None);
        assert!(r.next_epoch().unwrap().is_none());
    }

    #[test]
    fn carries_the_c_n0_of_each_row_of_the_band() {
        let path = scratch(
            "cn0",
            "t_gps_week,t_gps_s,t_s,sat,band,frequency_hz,pseudorange_m,cn0_dbhz\n\
             1316,518400,0,G05,1,1575420000,21000000.5,44.5\n\
             1316,518400,0,G05,2,1227600000,21000001.5,38.25\n\
             1316,518400,0,G07,1,1575420000,22000000.5,\n",
        );
        let e = GnssRawCsvReader::open(&path, 1)
            .unwrap()
            .next_epoch()
            .unwrap()
            .unwrap();
        assert_eq!(e.measurements.len(), 2);
        assert_eq!(
            e.cn0,
            [SignalCn0 {
                sat: e.measurements[0].sat,
                band: 1,
                attribute: None,
                cn0_dbhz: 44.5
            }]
        );
    }

    #[test]
    fn a_bad_satellite_name_names_file_line_and_field() {
        let path = scratch(
            "bad",
            "t_gps_week,t_gps_s,t_s,sat,band,frequency_hz,pseudorange_m\n1316,1,0,X99x,1,1575420000,2e7\n",
        );
        let err = GnssRawCsvReader::open(&path, 1)
            .unwrap()
            .next_epoch()
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("gnss_raw.csv") && err.contains('2') && err.contains("sat"),
            "{err}"
        );
    }
}
