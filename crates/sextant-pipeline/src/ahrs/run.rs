//! One AHRS run: the real-time filter streamed sample by sample (constant memory), or a sensor
//! CSV read into memory for the offline smoother (about 100 bytes per sample for the inputs
//! and 200 for the estimates) or for timing the filter; the estimate rows written as CSV.

use std::path::PathBuf;

use anyhow::bail;
use sextant::fusion::ahrs::{run_batch, smooth, Ahrs, AhrsEstimate, AhrsSample, Params};
use sextant_io::sensor_csv::{BadRowPolicy, SensorCsvReader, SensorSample};

use super::rows::{estimate_row, to_input, Frame, COLUMNS};

/// Real-time filtering or offline smoothing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Mode {
    /// The streaming filter: each estimate uses the samples up to its own.
    #[default]
    RealTime,
    /// Forward-backward smoothing over the whole record.
    Offline,
}

/// A sensor record in memory: sample times and the filter inputs built from them.
#[derive(Debug, Default, Clone)]
pub struct Record {
    /// Sensor time of each sample, s.
    pub times_s: Vec<f64>,
    /// Filter input of each sample (time step from the previous sample).
    pub inputs: Vec<AhrsSample>,
}

impl Record {
    /// Reads every remaining sample of `reader` (which must have gyroscope columns).
    pub fn read<R: std::io::BufRead>(reader: &mut SensorCsvReader<R>) -> anyhow::Result<Self> {
        let mut record = Record::default();
        let mut sample = SensorSample::default();
        let mut previous_t = None;
        while reader.read_sample(&mut sample)? {
            record.inputs.push(to_input(&sample, previous_t)?);
            record.times_s.push(sample.t_s);
            previous_t = Some(sample.t_s);
        }
        Ok(record)
    }
}

/// The estimates of the filter (`mode`) with `params` over `inputs`, one per input;
/// `use_mag` false gives the 6-axis filter.
pub fn estimate(
    params: Params,
    use_mag: bool,
    mode: Mode,
    inputs: &[AhrsSample],
) -> anyhow::Result<Vec<AhrsEstimate>> {
    Ok(match mode {
        Mode::Offline => smooth(params, use_mag, inputs)?,
        Mode::RealTime => run_batch(params, use_mag, inputs)?,
    })
}

/// An AHRS run from a sensor CSV to an estimate CSV.
#[derive(Debug, Clone)]
pub struct Run {
    /// Sensor CSV with gyroscope and accelerometer columns (magnetometer optional).
    pub input: PathBuf,
    /// Estimate CSV ([`COLUMNS`]).
    pub output: PathBuf,
    /// Filter parameters (see [`super::load_params`]).
    pub params: Params,
    /// Frame of the output quaternion.
    pub frame: Frame,
    /// Use the magnetometer when the input has one (false: 6-axis, heading relative).
    pub use_mag: bool,
    /// Real time or offline.
    pub mode: Mode,
    /// Measure the filter's compute time (the filter is run repeatedly for it).
    pub timing: bool,
    /// What to do with a bad row of the input: stop (the default) or skip and count it.
    pub bad_rows: BadRowPolicy,
}

impl Run {
    /// A real-time run with the magnetometer (when present), quaternion in NED, untimed.
    pub fn new(input: impl Into<PathBuf>, output: impl Into<PathBuf>, params: Params) -> Self {
        Run {
            input: input.into(),
            output: output.into(),
            params,
            frame: Frame::default(),
            use_mag: true,
            mode: Mode::default(),
            timing: false,
            bad_rows: BadRowPolicy::Stop,
        }
    }
}

/// The filter's compute time over the record, file I/O excluded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Thread CPU time of one run, s (the fastest wall time where no CPU clock exists).
    pub filter_time_s: f64,
    /// Fastest wall-clock time of one run, s.
    pub filter_wall_s: f64,
}

/// What a run did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunReport {
    /// Samples filtered (= rows written).
    pub samples: usize,
    /// Compute time, when asked for.
    pub timing: Option<Timing>,
    /// The magnetometer was used (asked for and the input has its columns).
    pub magnetometer: bool,
}

impl RunReport {
    /// Samples per second of compute time (0 without timing).
    pub fn samples_per_s(&self) -> f64 {
        self.timing
            .map_or(0.0, |t| self.samples as f64 / t.filter_time_s.max(1e-12))
    }
}

/// CPU time consumed by the calling thread, s (Linux `/proc/thread-self/schedstat`, whose
/// first field is the time on CPU in ns); `None` where unavailable.
pub fn thread_cpu_time_s() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// Runs the AHRS over `run.input` and writes one row per sample to `run.output`.
pub fn run(run: &Run) -> anyhow::Result<RunReport> {
    run_observed(run, |_, _| {})
}

/// [`run`], handing `observe` the time and estimate of every row written, in order (the
/// HTML report's [`crate::report::ahrs::AhrsCollector`]: the report reuses the run's
/// estimates instead of filtering again).
pub fn run_observed(
    run: &Run,
    mut observe: impl FnMut(f64, &AhrsEstimate),
) -> anyhow::Result<RunReport> {
    crate::atomic::refuse_overwriting(&[&run.input], &[&run.output])?;
    let mut reader = SensorCsvReader::open(&run.input)?;
    reader.set_bad_row_policy(run.bad_rows);
    if reader.schema().gyr.is_none() || reader.schema().acc.is_none() {
        bail!(
            "{}: an AHRS needs gyroscope and accelerometer columns (gyr_x_rad_s…, acc_x_m_s2…)",
            run.input.display()
        );
    }
    let use_mag = run.use_mag && reader.schema().mag.is_some();
    let mut outputs = crate::atomic::Outputs::new();
    let mut writer = outputs.csv(&run.output, &COLUMNS)?;
    if run.mode == Mode::RealTime && !run.timing {
        // Causal and untimed: sample in, row out, in constant memory.
        let mut ahrs = if use_mag {
            Ahrs::new(run.params)?
        } else {
            Ahrs::new_6axis(run.params)?
        };
        let mut sample = SensorSample::default();
        let (mut previous_t, mut samples) = (None, 0);
        while reader.read_sample(&mut sample)? {
            let s = to_input(&sample, previous_t)?;
            let status = ahrs.update(&s.gyr_rad_s, s.acc_m_s2.as_ref(), s.mag_ut.as_ref(), s.dt_s);
            let e = AhrsEstimate::of(&ahrs, status);
            writer.write_row(&estimate_row(sample.t_s, &e, run.frame))?;
            observe(sample.t_s, &e);
            previous_t = Some(sample.t_s);
            samples += 1;
        }
        writer.flush()?;
        outputs.commit()?;
        return Ok(RunReport {
            samples,
            timing: None,
            magnetometer: use_mag,
        });
    }
    let record = Record::read(&mut reader)?;
    let filter = || estimate(run.params, use_mag, run.mode, &record.inputs);
    let start = std::time::Instant::now();
    let cpu_start = thread_cpu_time_s();
    let estimates = filter()?;
    let mut wall = start.elapsed().as_secs_f64();
    let mut timing = None;
    if run.timing {
        // Thread CPU time (robust to a loaded machine) is only updated every scheduler tick,
        // so repeat the computation until 0.3 s of it have accumulated and report the mean
        // per run (wall time: the fastest run). Without a CPU clock, the fastest wall time.
        let mut runs = 1u32;
        let mut total_wall = wall;
        while total_wall < 0.3 && runs < 200 {
            let t = std::time::Instant::now();
            filter()?;
            let w = t.elapsed().as_secs_f64();
            wall = wall.min(w);
            total_wall += w;
            runs += 1;
        }
        let filter_time_s = match (cpu_start, thread_cpu_time_s()) {
            (Some(a), Some(b)) if b > a => (b - a) / f64::from(runs),
            _ => wall,
        };
        timing = Some(Timing {
            filter_time_s,
            filter_wall_s: wall,
        });
    }
    for (t, e) in record.times_s.iter().zip(&estimates) {
        writer.write_row(&estimate_row(*t, e, run.frame))?;
        observe(*t, e);
    }
    writer.flush()?;
    outputs.commit()?;
    Ok(RunReport {
        samples: record.inputs.len(),
        timing,
        magnetometer: use_mag,
    })
}
