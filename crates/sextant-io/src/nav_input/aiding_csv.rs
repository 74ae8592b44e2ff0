//! Aiding-sensor CSV → [`AidingRecord`] (`sextant simulate`'s aiding.csv, or a file a user
//! writes in the same schema).
//!
//! | column | unit | |
//! |---|---|---|
//! | `t_s` | s | required; time of validity, same time scale as the IMU file |
//! | `odometer_m_s` | m/s | wheel odometer forward speed (signed) |
//! | `airspeed_m_s` | m/s | true airspeed |
//! | `dvl_x_m_s`, `dvl_y_m_s`, `dvl_z_m_s` | m/s | DVL bottom-track velocity in the DVL axes (all three or none) |
//! | `baro_alt_m` | m | barometric height (ellipsoidal) |
//!
//! Every sensor column is optional, but at least one must be present; an empty or `NaN`
//! field means no measurement of that sensor in that row. Times must not go backwards.

use std::path::Path;

use nalgebra::Vector3;

use super::error::{NavInputError, NavInputErrorKind};
use super::gnss_csv::{want, T_S};
use super::named_csv::{NamedCsv, Want};
use super::records::RecordSource;
use super::text::check_time;

/// One row of aiding measurements; `None` where the row has none for a sensor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AidingRecord {
    /// Time of validity, s.
    pub t_s: f64,
    /// Odometer forward speed, m/s.
    pub odometer_m_s: Option<f64>,
    /// True airspeed, m/s.
    pub airspeed_m_s: Option<f64>,
    /// DVL velocity in the DVL axes, m/s.
    pub dvl_m_s: Option<Vector3<f64>>,
    /// Barometric height, m.
    pub baro_alt_m: Option<f64>,
    /// 1-based source line.
    pub line: u64,
}

const SLOTS: usize = 7;

static WANTS: [Want; SLOTS] = [
    T_S,
    want(&[("odometer_m_s", 1.0)], false, "odometer_", "m_s"),
    want(&[("airspeed_m_s", 1.0)], false, "airspeed_", "m_s"),
    want(&[("dvl_x_m_s", 1.0)], false, "dvl_x_", "m_s"),
    want(&[("dvl_y_m_s", 1.0)], false, "dvl_y_", "m_s"),
    want(&[("dvl_z_m_s", 1.0)], false, "dvl_z_", "m_s"),
    want(&[("baro_alt_m", 1.0)], false, "baro_alt_", "m"),
];

/// Streams an aiding CSV file; see the module documentation.
pub struct AidingCsvReader {
    csv: NamedCsv<SLOTS>,
    previous_t: Option<f64>,
}

impl AidingCsvReader {
    /// Opens `path` and checks its header.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, NavInputError> {
        let csv = NamedCsv::open(
            path.as_ref(),
            &WANTS,
            "a header row: t_s, odometer_m_s, airspeed_m_s, dvl_x_m_s, …",
        )?;
        csv.all_or_none(&[3, 4, 5])?;
        if !(1..SLOTS).any(|s| csv.has(s)) {
            return Err(NavInputError::new(
                csv.lines.file(),
                1,
                None,
                NavInputErrorKind::MissingColumn {
                    expected: "at least one of odometer_m_s, airspeed_m_s, dvl_x_m_s, \
                               dvl_y_m_s, dvl_z_m_s, baro_alt_m"
                        .to_string(),
                },
            ));
        }
        Ok(Self {
            csv,
            previous_t: None,
        })
    }

    /// Which sensors the file has columns for: odometer, airspeed, DVL, barometer.
    pub fn columns(&self) -> [bool; 4] {
        [
            self.csv.has(1),
            self.csv.has(2),
            self.csv.has(3),
            self.csv.has(6),
        ]
    }
}

impl RecordSource for AidingCsvReader {
    type Item = AidingRecord;

    fn next_record(&mut self) -> Result<Option<AidingRecord>, NavInputError> {
        let Some(v) = self.csv.next_row()? else {
            return Ok(None);
        };
        check_time(&mut self.previous_t, v[0], false)
            .map_err(|k| self.csv.lines.error(Some(self.csv.name(0)), k))?;
        let some = |x: f64| (!x.is_nan()).then_some(x);
        let dvl = Vector3::new(v[3], v[4], v[5]);
        let dvl_m_s = match dvl.iter().filter(|c| c.is_nan()).count() {
            0 => Some(dvl),
            3 => None,
            _ => {
                let slot = (3..6).find(|&s| v[s].is_nan()).unwrap_or(3);
                return Err(self
                    .csv
                    .lines
                    .error(Some(self.csv.name(slot)), NavInputErrorKind::EmptyField));
            }
        };
        Ok(Some(AidingRecord {
            t_s: v[0],
            odometer_m_s: some(v[1]),
            airspeed_m_s: some(v[2]),
            dvl_m_s,
            baro_alt_m: some(v[6]),
            line: self.csv.lines.line_no(),
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(name: &str, text: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("sextant-aiding-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn reads_the_simulator_schema_with_nan_for_absent_sensors() {
        let p = write(
            "ok.csv",
            "t_s,odometer_m_s,airspeed_m_s,dvl_x_m_s,dvl_y_m_s,dvl_z_m_s,baro_alt_m\n\
             0.1,12.5,NaN,NaN,NaN,NaN,410.2\n0.2,,NaN,1,2,3,\n",
        );
        let mut r = AidingCsvReader::open(&p).unwrap();
        assert_eq!(r.columns(), [true, true, true, true]);
        let a = r.next_record().unwrap().unwrap();
        assert_eq!(
            (a.odometer_m_s, a.airspeed_m_s, a.dvl_m_s, a.baro_alt_m),
            (Some(12.5), None, None, Some(410.2))
        );
        let b = r.next_record().unwrap().unwrap();
        assert_eq!(b.dvl_m_s, Some(Vector3::new(1.0, 2.0, 3.0)));
        assert_eq!((b.odometer_m_s, b.baro_alt_m, b.line), (None, None, 3));
        assert!(r.next_record().unwrap().is_none());
    }

    #[test]
    fn errors_name_file_line_and_column() {
        let p = write(
            "bad.csv",
            "t_s,dvl_x_m_s,dvl_y_m_s,dvl_z_m_s\n1,0,0,0\n2,0,NaN,0\n",
        );
        let mut r = AidingCsvReader::open(&p).unwrap();
        r.next_record().unwrap();
        let e = r.next_record().unwrap_err().to_string();
        assert!(e.contains("bad.csv:3") && e.contains("dvl_y_m_s"), "{e}");
        let p = write("back.csv", "t_s,odometer_m_s\n2,1\n1,1\n");
        let mut r = AidingCsvReader::open(&p).unwrap();
        r.next_record().unwrap();
        let e = r.next_record().unwrap_err().to_string();
        assert!(e.contains("back.csv") && e.contains("t_s"), "{e}");
        let p = write("unit.csv", "t_s,odometer_km_h\n1,1\n");
        let e = AidingCsvReader::open(&p).err().unwrap().to_string();
        assert!(e.contains("odometer_km_h"), "{e}");
        let p = write("none.csv", "t_s,other\n1,1\n");
        let e = AidingCsvReader::open(&p).err().unwrap().to_string();
        assert!(e.contains("odometer_m_s"), "{e}");
        let p = write("text.csv", "t_s,baro_alt_m\n1,high\n");
        let e = AidingCsvReader::open(&p)
            .unwrap()
            .next_record()
            .unwrap_err()
            .to_string();
        assert!(e.contains("text.csv:2") && e.contains("baro_alt_m"), "{e}");
    }
}
