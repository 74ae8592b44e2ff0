//! Writers: [`NumericCsvWriter`] for any named f64 columns, and [`SensorCsvWriter`], a sensor
//! sample convenience on top of it.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use nalgebra::Vector3;

use super::error::{CsvError, CsvErrorKind};
use super::number_text::{ColumnText, FlagText, LineBuffer, MAX_FLAGS};
use super::schema::{
    triad_names, AccelUnit, GyroUnit, MagUnit, SensorSchema, SensorUnit, TimeUnit,
};
use super::SensorSample;

/// Writes a header of named columns, then rows of f64 values in shortest round-trip form
/// (`ryu`): reading a written value back gives the same bits. NaN is written `NaN`, infinities
/// `inf` / `-inf`. [`NumericCsvWriter::with_decimals`] switches columns to a fixed number of
/// decimals (faster, and shorter for measured quantities).
#[derive(Debug)]
pub struct NumericCsvWriter<W: Write> {
    out: W,
    file: String,
    columns: Vec<String>,
    line_no: u64,
    buf: LineBuffer,
    /// Per column, its format, the last value written and its text.
    memos: Vec<ColumnText>,
    /// The trailing flag columns of [`NumericCsvWriter::write_row_with_flags`] (boxed, so
    /// that the enums holding a writer stay small).
    flags: Box<FlagText>,
}

/// How a [`NumericCsvWriter`] column writes its values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ColumnFormat {
    /// The shortest text that reads back to the same f64 (`ryu`), e.g. `0.1`, `1e-7`.
    #[default]
    Shortest,
    /// A fixed number of decimals (at most [`MAX_DECIMALS`]), correctly rounded from the
    /// exact binary value with ties to even: the same text as Rust's `format!("{:.N}", v)`
    /// (including a `-` for negative values that round to zero).
    Fixed(u8),
}

/// The largest number of decimals of [`ColumnFormat::Fixed`].
pub const MAX_DECIMALS: u8 = 19;

impl NumericCsvWriter<BufWriter<File>> {
    /// Creates (truncates) the file at `path` and writes the header.
    pub fn create<S: AsRef<str>>(path: impl AsRef<Path>, columns: &[S]) -> Result<Self, CsvError> {
        let path = path.as_ref();
        let name = path.display().to_string();
        // `on_file` truncates.
        let file = std::fs::OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .map_err(|e| io_error(&name, 0, e))?;
        Self::on_file(file, name, columns)
    }

    /// Truncates the open `file` (named `name` in errors) and writes the header. Opening a
    /// file without truncating it and handing it here on another thread keeps the
    /// truncation of a large old output (milliseconds of kernel work) off the caller's path.
    pub fn on_file<S: AsRef<str>>(
        file: File,
        name: impl Into<String>,
        columns: &[S],
    ) -> Result<Self, CsvError> {
        let name = name.into();
        file.set_len(0).map_err(|e| io_error(&name, 0, e))?;
        Self::new(
            BufWriter::with_capacity(WRITE_BUFFER_BYTES, file),
            name,
            columns,
        )
    }
}

/// Buffer of the file writers: large writes keep the system-call count of a long log low.
const WRITE_BUFFER_BYTES: usize = 256 * 1024;

#[cfg(test)]
mod tests {
    use super::{ColumnFormat, NumericCsvWriter};

    #[test]
    fn slowly_changing_values_write_what_the_standard_formatter_writes() {
        // A random walk across sign changes, integer-part carries (9.9995 → 10.000) and
        // repeats, in the decimals the navigation CSV uses: each line must be Rust's own
        // `{:.N}` text of the values, whatever the previous row was.
        let decimals = [0usize, 3, 4, 8];
        let names = ["d0", "d3", "d4", "d8"];
        let mut w = NumericCsvWriter::new(Vec::new(), "walk", &names)
            .unwrap()
            .with_decimals(&decimals)
            .unwrap();
        let mut x: u64 = 0x2545_F491_4F6C_DD1D;
        let mut v = [-3.0, 9.99, -0.002, 47.123_456_7];
        let mut expected = String::from("d0,d3,d4,d8\n");
        for _ in 0..20_000 {
            for (k, value) in v.iter_mut().enumerate() {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                let step = (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                // Mostly tiny steps (same integer part), now and then a jump.
                let scale = if x % 97 == 0 { 10.0 } else { 1e-3 };
                if x % 5 != 0 {
                    *value += step * scale * [1.0, 1.0, 0.01, 1e-4][k];
                }
            }
            w.write_row(&v).unwrap();
            let line: Vec<String> = v
                .iter()
                .zip(decimals)
                .map(|(value, d)| format!("{value:.d$}"))
                .collect();
            expected.push_str(&line.join(","));
            expected.push('\n');
        }
        assert_eq!(
            String::from_utf8(w.into_inner().unwrap()).unwrap(),
            expected
        );
    }

    #[test]
    fn flag_columns_write_what_fixed_zero_writes_for_zero_and_one() {
        // Random flag words (mostly repeats) after two numeric columns: each line must equal
        // the line `write_row` gives for the same values and the flags as 0.0 / 1.0 in
        // `Fixed(0)`.
        let names: Vec<String> = (0..40).map(|i| format!("c{i}")).collect();
        let decimals: Vec<usize> = [3, 4].into_iter().chain([0; 38]).collect();
        let open = || {
            NumericCsvWriter::new(Vec::new(), "flags", &names)
                .unwrap()
                .with_decimals(&decimals)
                .unwrap()
        };
        let (mut fast, mut plain) = (open(), open());
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut word = 0u64;
        for k in 0..5_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            if x % 7 == 0 {
                word = x & ((1 << 38) - 1);
            }
            let values = [k as f64 * 0.01, -(k as f64) * 1e-3];
            fast.write_row_with_flags(&values, word).unwrap();
            let row: Vec<f64> = values
                .into_iter()
                .chain((0..38).map(|i| ((word >> i) & 1) as f64))
                .collect();
            plain.write_row(&row).unwrap();
        }
        assert_eq!(fast.into_inner().unwrap(), plain.into_inner().unwrap());
    }

    #[test]
    fn flag_rows_refuse_stray_bits_and_too_many_flags() {
        let mut w = NumericCsvWriter::new(Vec::new(), "flags", &["a", "f0", "f1"]).unwrap();
        let e = w.write_row_with_flags(&[1.0], 0b100).unwrap_err();
        assert!(e.to_string().contains("beyond its 2 flag columns"), "{e}");
        w.write_row_with_flags(&[1.0], 0b10).unwrap();
        let e = w.write_row_with_flags(&[1.0; 4], 0).unwrap_err();
        assert!(
            e.to_string().contains("row has 4 values for 3 columns"),
            "{e}"
        );
        let names: Vec<String> = (0..66).map(|i| format!("c{i}")).collect();
        let mut wide = NumericCsvWriter::new(Vec::new(), "wide", &names).unwrap();
        let e = wide.write_row_with_flags(&[1.0], 0).unwrap_err();
        assert!(e.to_string().contains("at most 64"), "{e}");
        assert_eq!(
            String::from_utf8(w.into_inner().unwrap()).unwrap(),
            "a,f0,f1\n1.0,0,1\n"
        );
    }

    #[test]
    fn repeated_values_write_the_same_text_as_fresh_ones() {
        let mut w = NumericCsvWriter::new(Vec::new(), "memo", &["a", "b", "c"])
            .unwrap()
            .with_formats(&[
                ColumnFormat::Fixed(3),
                ColumnFormat::Shortest,
                ColumnFormat::Fixed(0),
            ])
            .unwrap();
        let rows = [
            [1.5, 0.1, f64::NAN],
            [1.5, 0.1, f64::NAN],
            [0.0, 0.1, 1.0],
            [-0.0, f64::INFINITY, 1.0],
            [-0.0, f64::INFINITY, 1.0],
            [1.5, 1e-7, 0.0],
            // Same printed value from other bits, then a changed one, then the sign alone.
            [1.0001, 1e-7, 0.4],
            [1.0002, 1e-7, 0.2],
            [1.0006, 1e-7, 0.6],
            [-0.0001, 1e-7, -0.4],
            [0.0001, 1e-7, 0.4],
        ];
        for r in &rows {
            w.write_row(r).unwrap();
        }
        let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
        assert_eq!(
            text,
            "a,b,c\n1.500,0.1,NaN\n1.500,0.1,NaN\n0.000,0.1,1\n-0.000,inf,1\n\
             -0.000,inf,1\n1.500,1e-7,0\n1.000,1e-7,0\n1.000,1e-7,0\n1.001,1e-7,1\n\
             -0.000,1e-7,-0\n0.000,1e-7,0\n"
        );
    }
}

/// Appends `v` in `format` by the standard formatter (the same text as the fast path; used for
/// fixed-decimal values too large for it), then `separator`.
fn push_formatted_then(buf: &mut LineBuffer, format: ColumnFormat, v: f64, separator: u8) {
    let d = if let ColumnFormat::Fixed(d) = format {
        d
    } else {
        0
    };
    buf.push_bytes(format!("{v:.*}", usize::from(d)).as_bytes());
    buf.push_byte(separator);
}

fn io_error(file: &str, line: u64, e: std::io::Error) -> CsvError {
    CsvError {
        file: file.to_string(),
        line,
        column: None,
        kind: CsvErrorKind::Io(e),
    }
}

impl<W: Write> NumericCsvWriter<W> {
    /// Writes the header to `out`; `dest_name` names the output in errors. Column names must be
    /// non-empty, unique and free of `,`, `"`, CR and LF.
    pub fn new<S: AsRef<str>>(
        out: W,
        dest_name: impl Into<String>,
        columns: &[S],
    ) -> Result<Self, CsvError> {
        let file = dest_name.into();
        let columns: Vec<String> = columns.iter().map(|c| c.as_ref().to_string()).collect();
        for (i, name) in columns.iter().enumerate() {
            let kind = if name.trim().is_empty() {
                Some(CsvErrorKind::EmptyColumnName)
            } else if name.contains([',', '"', '\r', '\n']) {
                Some(CsvErrorKind::BadColumnName)
            } else {
                columns[..i].iter().position(|n| n == name).map(|first| {
                    CsvErrorKind::DuplicateColumn {
                        first_index: first + 1,
                    }
                })
            };
            if let Some(kind) = kind {
                return Err(CsvError {
                    file,
                    line: 1,
                    column: Some(name.clone()),
                    kind,
                });
            }
        }
        let mut writer = Self {
            out,
            file,
            columns,
            line_no: 0,
            buf: LineBuffer::new(),
            memos: Vec::new(),
            flags: Box::new(FlagText::new(0)),
        };
        writer.memos = vec![ColumnText::new(ColumnFormat::Shortest); writer.columns.len()];
        let header = writer.columns.join(",");
        writer.buf.push_bytes(header.as_bytes());
        writer.buf.push_byte(b'\n');
        writer.finish_line()?;
        Ok(writer)
    }

    /// The column names.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Writes every column with a fixed number of decimals, `decimals[i]` for column `i`
    /// (see [`ColumnFormat::Fixed`]); e.g. `&[3, 9, 9, 3]` for `t_s, lat_deg, lon_deg, alt_m`.
    pub fn with_decimals(self, decimals: &[usize]) -> Result<Self, CsvError> {
        let formats: Vec<ColumnFormat> = decimals
            .iter()
            .map(|&d| ColumnFormat::Fixed(u8::try_from(d).unwrap_or(u8::MAX)))
            .collect();
        self.with_formats(&formats)
    }

    /// Sets the format of each column (one per column).
    pub fn with_formats(mut self, formats: &[ColumnFormat]) -> Result<Self, CsvError> {
        if formats.len() != self.columns.len() {
            let problem = format!(
                "{} column formats given for {} columns",
                formats.len(),
                self.columns.len()
            );
            return Err(self.error(None, problem));
        }
        for (i, f) in formats.iter().enumerate() {
            if let ColumnFormat::Fixed(d) = f {
                if *d > MAX_DECIMALS {
                    let problem =
                        format!("{d} decimals requested; at most {MAX_DECIMALS} are supported");
                    let column = self.columns[i].clone();
                    return Err(self.error(Some(&column), problem));
                }
            }
        }
        self.memos = formats.iter().map(|&f| ColumnText::new(f)).collect();
        Ok(self)
    }

    /// Writes one row; `values` must have one value per column.
    pub fn write_row(&mut self, values: &[f64]) -> Result<(), CsvError> {
        if values.len() != self.columns.len() {
            return self.write_row_with_text(values, &[]);
        }
        self.push_values(values);
        self.buf.end_fields();
        self.finish_line()
    }

    /// Writes one row whose first columns hold `values` and whose remaining columns (at most
    /// 64) are flags: column `values.len() + i` is `1` when bit `i` of `flags` is set, else
    /// `0`, whatever its format (the text [`ColumnFormat::Fixed`]`(0)` gives 1.0 and 0.0).
    /// The flags' text is kept from row to row and rebuilt only when they change.
    pub fn write_row_with_flags(&mut self, values: &[f64], flags: u64) -> Result<(), CsvError> {
        let count = self.columns.len().saturating_sub(values.len());
        if values.len() > self.columns.len() || count > MAX_FLAGS {
            return Err(self.error(
                None,
                format!(
                    "row has {} values for {} columns; the rest, at most {MAX_FLAGS}, are flags",
                    values.len(),
                    self.columns.len()
                ),
            ));
        }
        if count < MAX_FLAGS && flags >> count != 0 {
            return Err(self.error(
                None,
                format!("flag word {flags:#x} has bits beyond its {count} flag columns"),
            ));
        }
        if self.flags.count() != count {
            *self.flags = FlagText::new(count);
        }
        self.flags.update(flags);
        self.push_values(values);
        self.buf.push_flags(&self.flags);
        self.buf.end_fields();
        self.finish_line()
    }

    /// Appends `values` to the line, column by column from the first, each followed by a
    /// comma.
    #[inline(always)]
    fn push_values(&mut self, values: &[f64]) {
        let mut ryu = ryu::Buffer::new();
        self.buf.reserve_fields(values.len());
        for (k, (column, &v)) in self.memos.iter_mut().zip(values).enumerate() {
            if column.update(v, &mut ryu) {
                self.buf.push_reserved_text_then(column.text(), b',');
            } else {
                push_formatted_then(&mut self.buf, column.format(), v, b',');
                self.buf.reserve_fields(values.len() - k);
            }
        }
    }

    /// Writes one row in which the columns listed in `text` (column index, text) hold text
    /// (e.g. an ISO time stamp) and every other column the next value of `values`. Text must
    /// not contain `,`, `"`, CR or LF.
    pub fn write_row_with_text(
        &mut self,
        values: &[f64],
        text: &[(usize, &str)],
    ) -> Result<(), CsvError> {
        if values.len() + text.len() != self.columns.len() {
            return Err(self.error(
                None,
                format!(
                    "row has {} values but the header has {} columns",
                    values.len() + text.len(),
                    self.columns.len()
                ),
            ));
        }
        let n = self.columns.len();
        let bad_index = text
            .iter()
            .enumerate()
            .any(|(k, (c, _))| *c >= n || text[..k].iter().any(|(d, _)| d == c));
        if bad_index {
            return Err(self.error(
                None,
                format!("text column indices must be distinct and below {n}"),
            ));
        }
        if let Some((i, _)) = text
            .iter()
            .find(|(_, t)| t.contains([',', '"', '\r', '\n']))
        {
            let column = self.columns.get(*i).cloned();
            return Err(self.error(
                column.as_deref(),
                "text fields must not contain ',', '\"', CR or LF".to_string(),
            ));
        }
        let mut ryu = ryu::Buffer::new();
        let mut numbers = values.iter();
        for i in 0..self.columns.len() {
            if let Some((_, t)) = text.iter().find(|(c, _)| *c == i) {
                self.buf.push_bytes(t.as_bytes());
                self.buf.push_byte(b',');
                continue;
            }
            let Some(&v) = numbers.next() else { break };
            self.push_value_then(i, v, &mut ryu, b',');
        }
        self.buf.end_fields();
        self.finish_line()
    }

    /// Appends value `v` of column `i`, then `separator`.
    #[inline(always)]
    fn push_value_then(&mut self, i: usize, v: f64, ryu: &mut ryu::Buffer, separator: u8) {
        let column = &mut self.memos[i];
        if column.update(v, ryu) {
            self.buf.reserve_fields(1);
            self.buf.push_reserved_text_then(column.text(), separator);
        } else {
            push_formatted_then(&mut self.buf, column.format(), v, separator);
        }
    }

    /// Writes the finished line (ending in LF) and starts the next.
    fn finish_line(&mut self) -> Result<(), CsvError> {
        self.line_no += 1;
        let result = self.out.write_all(self.buf.as_bytes());
        self.buf.clear();
        result.map_err(|e| io_error(&self.file, self.line_no, e))
    }

    fn error(&self, column: Option<&str>, problem: String) -> CsvError {
        CsvError {
            file: self.file.clone(),
            line: self.line_no + 1,
            column: column.map(str::to_string),
            kind: CsvErrorKind::RowMismatch { problem },
        }
    }

    /// Flushes the underlying writer.
    pub fn flush(&mut self) -> Result<(), CsvError> {
        self.out
            .flush()
            .map_err(|e| io_error(&self.file, self.line_no, e))
    }

    /// Flushes and returns the underlying writer.
    pub fn into_inner(mut self) -> Result<W, CsvError> {
        self.flush()?;
        Ok(self.out)
    }
}

/// Which sensors (in which units) and which extra columns a [`SensorCsvWriter`] writes. Time is
/// always written as `t_s`. The default units are the library's (rad/s, m/s², µT), which
/// round-trip bit-exactly; other units are converted and round-trip to within rounding.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SensorLayout {
    /// Gyroscope unit, or `None` for no gyroscope columns.
    pub gyr: Option<GyroUnit>,
    /// Accelerometer unit, or `None`.
    pub acc: Option<AccelUnit>,
    /// Magnetometer unit, or `None`.
    pub mag: Option<MagUnit>,
    /// Extra column names, in the order of [`SensorSample::extras`].
    pub extras: Vec<String>,
}

impl SensorLayout {
    /// The sensors and extras of `schema`, in the library's units (rad/s, m/s², µT).
    pub fn like(schema: &SensorSchema) -> Self {
        Self {
            gyr: schema.gyr.map(|_| GyroUnit::default()),
            acc: schema.acc.map(|_| AccelUnit::default()),
            mag: schema.mag.map(|_| MagUnit::default()),
            extras: schema.extra_names().map(str::to_string).collect(),
        }
    }

    /// The header names: `t_s`, then gyroscope, accelerometer, magnetometer axes, then extras.
    pub fn column_names(&self) -> Vec<String> {
        let mut names = vec![TimeUnit::Seconds.column_name().to_string()];
        names.extend(self.gyr.into_iter().flat_map(triad_names));
        names.extend(self.acc.into_iter().flat_map(triad_names));
        names.extend(self.mag.into_iter().flat_map(triad_names));
        names.extend(self.extras.iter().cloned());
        names
    }
}

/// Writes [`SensorSample`]s in the sensor CSV schema (see [`super`](crate::sensor_csv)).
#[derive(Debug)]
pub struct SensorCsvWriter<W: Write> {
    inner: NumericCsvWriter<W>,
    layout: SensorLayout,
    row: Vec<f64>,
}

impl SensorCsvWriter<BufWriter<File>> {
    /// Creates (truncates) the file at `path` and writes the header.
    pub fn create(path: impl AsRef<Path>, layout: SensorLayout) -> Result<Self, CsvError> {
        let inner = NumericCsvWriter::create(path, &layout.column_names())?;
        Ok(Self::with_inner(inner, layout))
    }
}

impl<W: Write> SensorCsvWriter<W> {
    /// Writes the header for `layout` to `out`; `dest_name` names the output in errors.
    pub fn new(
        out: W,
        dest_name: impl Into<String>,
        layout: SensorLayout,
    ) -> Result<Self, CsvError> {
        let inner = NumericCsvWriter::new(out, dest_name, &layout.column_names())?;
        Ok(Self::with_inner(inner, layout))
    }

    fn with_inner(inner: NumericCsvWriter<W>, layout: SensorLayout) -> Self {
        let row = Vec::with_capacity(inner.columns().len());
        Self { inner, layout, row }
    }

    /// The layout being written.
    pub fn layout(&self) -> &SensorLayout {
        &self.layout
    }

    /// Writes one sample. Its sensors must match the layout, its extras must have one value per
    /// extra column, and time and sensor values must be finite (as the reader requires).
    pub fn write_sample(&mut self, sample: &SensorSample) -> Result<(), CsvError> {
        self.row.clear();
        if !sample.t_s.is_finite() {
            let problem = format!("time {} s is not finite", sample.t_s);
            return Err(self.inner.error(Some("t_s"), problem));
        }
        self.row.push(sample.t_s);
        push_triad(
            &mut self.row,
            &self.inner,
            self.layout.gyr,
            sample.gyr_rad_s,
        )?;
        push_triad(&mut self.row, &self.inner, self.layout.acc, sample.acc_m_s2)?;
        push_triad(&mut self.row, &self.inner, self.layout.mag, sample.mag_ut)?;
        if sample.extras.len() != self.layout.extras.len() {
            let problem = format!(
                "sample has {} extra values but the layout has {} extra columns",
                sample.extras.len(),
                self.layout.extras.len()
            );
            return Err(self.inner.error(None, problem));
        }
        self.row.extend_from_slice(&sample.extras);
        self.inner.write_row(&self.row)
    }

    /// Flushes the underlying writer.
    pub fn flush(&mut self) -> Result<(), CsvError> {
        self.inner.flush()
    }

    /// Flushes and returns the underlying writer.
    pub fn into_inner(self) -> Result<W, CsvError> {
        self.inner.into_inner()
    }
}

fn push_triad<U: SensorUnit, W: Write>(
    row: &mut Vec<f64>,
    writer: &NumericCsvWriter<W>,
    unit: Option<U>,
    value: Option<Vector3<f64>>,
) -> Result<(), CsvError> {
    match (unit, value) {
        (None, None) => Ok(()),
        (Some(unit), Some(v)) => {
            for (axis, name) in v.iter().zip(triad_names(unit)) {
                if !axis.is_finite() {
                    let problem = format!("{} value {axis} is not finite", U::SENSOR);
                    return Err(writer.error(Some(&name), problem));
                }
                // Library units pass through unchanged, so they round-trip bit-exactly.
                row.push(unit.to_file(*axis));
            }
            Ok(())
        }
        (Some(_), None) => Err(writer.error(
            None,
            format!(
                "the layout has {} columns but the sample has none",
                U::SENSOR
            ),
        )),
        (None, Some(_)) => Err(writer.error(
            None,
            format!(
                "the sample has {} values but the layout has no {} columns",
                U::SENSOR,
                U::SENSOR
            ),
        )),
    }
}
