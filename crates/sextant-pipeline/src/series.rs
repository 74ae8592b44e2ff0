//! Whole named columns of a sensor CSV file in memory, for the batch analyses (Allan variance,
//! calibration) that need complete records. Reading goes through the shared streaming reader,
//! so the schema rules, unit conversion and located errors are the same as everywhere else:
//! values come back in library units (s, rad/s, m/s², µT; extras as written).

use std::fs::File;
use std::io::{BufRead, BufReader, Read, Seek, SeekFrom};
use std::path::Path;

use anyhow::{bail, Context, Result};
use sextant_io::sensor_csv::{BadRowPolicy, SensorCsvReader, SensorSample, SensorUnit, Triad};

use crate::progress::Progress;

pub use sextant_io::sensor_csv::SensorSchema;

/// What a column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnKind {
    /// Time, s.
    Time,
    /// Angular rate, rad/s.
    Gyro,
    /// Specific force, m/s².
    Accel,
    /// Magnetic flux density, µT.
    Mag,
    /// Any other numeric column, in its own unit.
    Extra,
}

/// One column of a file, in library units.
#[derive(Debug, Clone)]
pub struct Column {
    /// What it measures.
    pub kind: ColumnKind,
    /// One value per data line.
    pub values: Vec<f64>,
}

/// Where a requested column's value sits in a [`SensorSample`].
#[derive(Debug, Clone, Copy)]
enum Source {
    Time,
    Gyro(usize),
    Accel(usize),
    Mag(usize),
    Extra(usize),
}

impl Source {
    fn kind(self) -> ColumnKind {
        match self {
            Source::Time => ColumnKind::Time,
            Source::Gyro(_) => ColumnKind::Gyro,
            Source::Accel(_) => ColumnKind::Accel,
            Source::Mag(_) => ColumnKind::Mag,
            Source::Extra(_) => ColumnKind::Extra,
        }
    }

    fn value(self, sample: &SensorSample) -> f64 {
        let axis = |v: &Option<nalgebra::Vector3<f64>>, k: usize| v.map_or(f64::NAN, |v| v[k]);
        match self {
            Source::Time => sample.t_s,
            Source::Gyro(k) => axis(&sample.gyr_rad_s, k),
            Source::Accel(k) => axis(&sample.acc_m_s2, k),
            Source::Mag(k) => axis(&sample.mag_ut, k),
            Source::Extra(i) => sample.extras[i],
        }
    }
}

/// The axis of `triad` stored in header column `column`, if any.
fn axis_of<U: SensorUnit>(triad: &Option<Triad<U>>, column: usize) -> Option<usize> {
    triad
        .as_ref()
        .and_then(|t| t.columns.iter().position(|&c| c == column))
}

fn source_of(schema: &SensorSchema, name: &str, path: &Path) -> Result<Source> {
    let Some(column) = schema.columns.iter().position(|c| c == name) else {
        bail!(
            "{}: no column `{name}` in the header ({})",
            path.display(),
            schema.columns.join(", ")
        );
    };
    if schema.time.0 == column {
        return Ok(Source::Time);
    }
    if let Some(k) = axis_of(&schema.gyr, column) {
        return Ok(Source::Gyro(k));
    }
    if let Some(k) = axis_of(&schema.acc, column) {
        return Ok(Source::Accel(k));
    }
    if let Some(k) = axis_of(&schema.mag, column) {
        return Ok(Source::Mag(k));
    }
    match schema.extra_index(name) {
        Some(i) => Ok(Source::Extra(i)),
        None => bail!("{}: column `{name}` cannot be read", path.display()),
    }
}

/// The header names of a sensor's three axes, if the file has that sensor.
pub fn triad_column_names<U: SensorUnit>(
    schema: &SensorSchema,
    triad: &Option<Triad<U>>,
) -> Option<[String; 3]> {
    triad
        .as_ref()
        .map(|t| t.columns.map(|c| schema.columns[c].clone()))
}

/// Opens `path` and returns its schema (header only).
pub fn read_schema(path: &Path) -> Result<SensorSchema> {
    Ok(SensorCsvReader::open(path)?.schema().clone())
}

/// Files smaller than this are read by one thread.
const PARALLEL_MIN_BYTES: u64 = 16 << 20;

/// Reads the named columns of `path` in one pass over the file, reporting the bytes read to
/// `progress` (started as `reading <file name>` over the file's length). Large files are cut at line boundaries into one byte range per core,
/// each parsed by its own [`SensorCsvReader`] behind a copy of the header; any error, or time
/// going backwards across a cut, makes it re-read the file sequentially, so errors carry the
/// true file line. Each column's vector has room for one more value, so
/// `PhaseRecord::from_rate_vec` integrates it without reallocating. Bad rows are handled by
/// `bad_rows`; the parallel read always stops at one, so skipped rows are counted (and their
/// lines named) by the sequential read.
pub fn read_columns(
    path: &Path,
    names: &[&str],
    bad_rows: BadRowPolicy,
    progress: &dyn Progress,
) -> Result<Vec<Column>> {
    let len = std::fs::metadata(path)
        .with_context(|| format!("opening {}", path.display()))?
        .len();
    let file_name = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let what = format!("reading {file_name}");
    progress.start(&what, len);
    let workers = std::thread::available_parallelism().map_or(1, |p| p.get());
    let parallel = if workers > 1 && len >= PARALLEL_MIN_BYTES {
        read_parallel(path, names, len, workers, progress)
            .ok()
            .flatten()
    } else {
        None
    };
    let columns = match parallel {
        Some(columns) => columns,
        None => {
            // Start the count again for the sequential pass.
            progress.start(&what, len);
            let file = File::open(path).with_context(|| format!("opening {}", path.display()))?;
            let input = Box::new(Counted(file, progress));
            read_range(path, names, input, Some(bad_rows))?.0
        }
    };
    progress.finish();
    Ok(columns)
}

/// The parallel read, or `Ok(None)` when a chunk failed or time went backwards at a cut (the
/// caller then reads sequentially to report the located error).
fn read_parallel(
    path: &Path,
    names: &[&str],
    len: u64,
    workers: usize,
    progress: &dyn Progress,
) -> Result<Option<Vec<Column>>> {
    let mut file = BufReader::new(File::open(path)?);
    // A cut last line (no line end): the sequential read drops it and warns with its line.
    let mut last = [0u8];
    file.seek(SeekFrom::End(-1))?;
    file.read_exact(&mut last)?;
    if last != *b"\n" {
        return Ok(None);
    }
    file.seek(SeekFrom::Start(0))?;
    // The header is the first non-blank line.
    // Reads bounded by the line limit: a longer line makes the sequential read report it.
    let limit = sextant_io::line::MAX_LINE_BYTES as u64;
    let mut header = Vec::new();
    while header.iter().all(|b| b"\r\n".contains(b)) {
        header.clear();
        if (&mut file).take(limit).read_until(b'\n', &mut header)? == 0 {
            return Ok(None);
        }
    }
    if !header.ends_with(b"\n") {
        return Ok(None);
    }
    let body_start = file.stream_position()?;
    let mut cuts = vec![body_start];
    for k in 1..workers as u64 {
        let target = body_start + k * (len - body_start) / workers as u64;
        if target <= *cuts.last().unwrap_or(&0) {
            continue;
        }
        file.seek(SeekFrom::Start(target))?;
        let mut skip = Vec::new();
        (&mut file).take(limit).read_until(b'\n', &mut skip)?;
        if !skip.ends_with(b"\n") {
            return Ok(None);
        }
        let cut = file.stream_position()?;
        if cut < len && cut > *cuts.last().unwrap_or(&0) {
            cuts.push(cut);
        }
    }
    cuts.push(len);
    let chunks: Vec<Result<Chunk>> = std::thread::scope(|scope| {
        let handles: Vec<_> = cuts
            .windows(2)
            .map(|w| {
                let (start, end, header) = (w[0], w[1], &header);
                scope.spawn(move || {
                    let mut f = File::open(path)?;
                    f.seek(SeekFrom::Start(start))?;
                    let range = Counted(f.take(end - start), progress);
                    let body = std::io::Cursor::new(header.clone()).chain(range);
                    read_range(path, names, Box::new(body), None)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|_| bail!("a reader thread failed")))
            .collect()
    });
    let mut parts = Vec::with_capacity(chunks.len());
    for chunk in chunks {
        match chunk {
            Ok(part) => parts.push(part),
            Err(_) => return Ok(None),
        }
    }
    // Time must not go backwards across a cut.
    let spans: Vec<(f64, f64)> = parts.iter().filter_map(|p| p.1).collect();
    if spans.windows(2).any(|w| w[1].0 < w[0].1) {
        return Ok(None);
    }
    let total: usize = parts
        .iter()
        .map(|p| p.0.first().map_or(0, |c| c.values.len()))
        .sum();
    // Grow the first chunk's vectors (a large realloc remaps pages rather than copying) and
    // append the others, freeing each as it goes: the peak stays near one copy of the data.
    let mut parts = parts.into_iter();
    let Some((mut columns, _)) = parts.next() else {
        return Ok(None);
    };
    for column in &mut columns {
        column.values.reserve_exact(total + 1 - column.values.len());
    }
    for (part, _) in parts {
        for (column, chunk) in columns.iter_mut().zip(part) {
            column.values.extend_from_slice(&chunk.values);
        }
    }
    Ok(Some(columns))
}

/// The columns of one input and its first and last time (`None` when it has no sample).
type Chunk = (Vec<Column>, Option<(f64, f64)>);

/// Reads through `R` and reports every byte read to the progress.
struct Counted<'a, R>(R, &'a dyn Progress);

impl<R: Read> Read for Counted<'_, R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.0.read(buf)?;
        self.1.advance(n as u64);
        Ok(n)
    }
}

/// Parses one input (a whole file, or a copy of the header followed by a byte range) into the
/// named columns. `whole` is the bad-row policy of a whole file, which also leaves room for
/// the integral's extra value; a byte range (`None`) stops at a bad row. Returns the columns
/// and the first and last time read.
fn read_range(
    path: &Path,
    names: &[&str],
    input: Box<dyn Read + Send + '_>,
    whole: Option<BadRowPolicy>,
) -> Result<Chunk> {
    let mut reader = SensorCsvReader::new(
        BufReader::with_capacity(1 << 16, input),
        path.display().to_string(),
    )?;
    reader.set_bad_row_policy(whole.unwrap_or_default());
    let schema = reader.schema().clone();
    let sources: Vec<Source> = names
        .iter()
        .map(|name| source_of(&schema, name, path))
        .collect::<Result<_>>()?;
    let mut columns: Vec<Column> = sources
        .iter()
        .map(|source| Column {
            kind: source.kind(),
            values: Vec::new(),
        })
        .collect();
    let mut sample = SensorSample::default();
    let mut span: Option<(f64, f64)> = None;
    while reader.read_sample(&mut sample)? {
        span = Some((span.map_or(sample.t_s, |s| s.0), sample.t_s));
        for (column, source) in columns.iter_mut().zip(&sources) {
            column.values.push(source.value(&sample));
        }
    }
    if whole.is_some() {
        // Room for the integral's extra value (see `read_columns`).
        columns.iter_mut().for_each(|c| c.values.reserve_exact(1));
    }
    Ok((columns, span))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::progress::Silent;

    fn write(name: &str, text: &str) -> std::path::PathBuf {
        let path = std::env::temp_dir().join(format!("sextant-columns-{name}.csv"));
        std::fs::write(&path, text).unwrap();
        path
    }

    fn rows(n: usize, t: impl Fn(usize) -> f64) -> String {
        let mut text = String::from("\nt_s,gyr_x_deg_s,gyr_y_deg_s,gyr_z_deg_s,temp_c\n");
        for k in 0..n {
            text.push_str(&format!(
                "{},{},{},{},{}\n",
                t(k),
                k,
                2 * k,
                3 * k,
                0.5 * k as f64
            ));
            if k % 97 == 0 {
                text.push('\n');
            }
        }
        text
    }

    #[test]
    fn parallel_read_equals_the_sequential_one() {
        let text = rows(5000, |k| k as f64 * 0.01);
        let path = write("parallel", &text);
        let names = ["t_s", "gyr_y_deg_s", "temp_c"];
        let len = text.len() as u64;
        for workers in [2, 3, 7] {
            let par = read_parallel(&path, &names, len, workers, &Silent)
                .unwrap()
                .unwrap();
            let file = File::open(&path).unwrap();
            let (seq, _) =
                read_range(&path, &names, Box::new(file), Some(BadRowPolicy::Stop)).unwrap();
            for (p, s) in par.iter().zip(&seq) {
                assert_eq!(p.kind, s.kind);
                assert_eq!(p.values, s.values, "{workers} workers");
                assert!(p.values.capacity() > p.values.len());
            }
            assert_eq!(par[0].values.len(), 5000);
            assert!((par[1].values[10] - 20f64.to_radians()).abs() < 1e-15);
        }
    }

    #[test]
    fn parallel_read_defers_errors_to_the_sequential_one() {
        // Time going backwards exactly at a cut, and a bad value in the middle of a chunk.
        let back = rows(4000, |k| {
            if k < 2000 {
                k as f64
            } else {
                k as f64 - 3000.0
            }
        });
        let path = write("backwards", &back);
        for workers in [2, 5] {
            let r = read_parallel(&path, &["t_s"], back.len() as u64, workers, &Silent).unwrap();
            assert!(r.is_none());
        }
        let err = read_columns(&path, &["t_s"], BadRowPolicy::Stop, &Silent)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("backwards") || err.contains("previous"),
            "{err}"
        );
        let bad = rows(4000, |k| k as f64).replacen("3000,6000", "3000,x", 1);
        let path = write("bad", &bad);
        assert!(read_parallel(&path, &["t_s"], bad.len() as u64, 3, &Silent)
            .unwrap()
            .is_none());
        let err = format!(
            "{:#}",
            read_columns(&path, &["t_s"], BadRowPolicy::Stop, &Silent).unwrap_err()
        );
        // Sample k is on line 3 + k (blank line 1, header line 2) plus the blank lines after
        // samples 0, 97, …, 2910 (31 of them) for k = 3000.
        assert!(err.contains(":3034:"), "{err}");
    }

    #[test]
    fn skipped_rows_are_left_out_of_the_columns() {
        // The bad row of the test above, skipped: every other sample, in order.
        let bad = rows(4000, |k| k as f64).replacen("3000,6000", "3000,x", 1);
        let path = write("skipped", &bad);
        let t = read_columns(&path, &["t_s"], BadRowPolicy::Skip, &Silent).unwrap();
        let expected: Vec<f64> = (0..4000).filter(|&k| k != 3000).map(f64::from).collect();
        assert_eq!(t[0].values, expected);
        // The parallel read of a file over its threshold stops at the row and leaves the
        // count to the sequential one.
        assert!(read_parallel(&path, &["t_s"], bad.len() as u64, 2, &Silent)
            .unwrap()
            .is_none());
        let warnings = sextant_io::warnings::take_matching("sextant-columns-skipped");
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        assert!(
            warnings[0].contains("1 bad row skipped, at line 3034;"),
            "{warnings:?}"
        );
    }
}
