//! The inputs of a GNSS/INS run as time-ordered record streams, whatever their format.

use std::path::{Path, PathBuf};

use super::batch_pool::BatchPool;
use sextant_io::nav_input::{
    self as nav_input, open_gnss, open_imu_with, AidingCsvReader, AidingRecord, GnssInsSim,
    GnssRecord, HeadingCsvReader, HeadingRecord, ImuRecord, KfGinsConfig, NavInputError,
    RecordSource, TruthRecord,
};
use sextant_io::sensor_csv::BadRowPolicy;

/// Where a run's IMU samples and GNSS fixes come from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Source {
    /// An IMU CSV in the sensor schema (gyroscope and accelerometer rates, or `dtheta_*_rad` /
    /// `dv_*_m_s` increments; magnetometer columns used when present) and, optionally, the
    /// project's GNSS CSV or an RTKLIB solution file (`.pos`).
    Files {
        /// The IMU CSV.
        imu: PathBuf,
        /// The GNSS CSV or `.pos` file.
        gnss: Option<PathBuf>,
    },
    /// A gnss-ins-sim output folder (time.csv, gyro-0.csv, accel-0.csv, mag-0.csv, gps-0.csv,
    /// gps_time.csv, gps_visibility.csv).
    GnssInsSim(PathBuf),
    /// A KF-GINS configuration (YAML) with its IMU and GNSS text files; its IMU noise and
    /// antenna lever arm are used, its initial state only with `use_initial_state`.
    KfGins {
        /// The YAML configuration.
        config: PathBuf,
        /// Start from the configuration's initial state instead of self-aligning.
        use_initial_state: bool,
    },
}

/// A reference trajectory to score a run against.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Truth {
    /// A truth CSV in the output schema (or a gnss-ins-sim folder).
    Csv(PathBuf),
    /// A gnss-ins-sim folder's own reference files (ref_*.csv).
    GnssInsSim(PathBuf),
}

/// A boxed stream of records of one kind.
pub type Stream<T> = Box<dyn RecordSource<Item = T>>;

/// GNSS uncertainties a source implies when its records carry none.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpliedSigmas {
    /// North/east position, m.
    pub ne_m: f64,
    /// Down position, m.
    pub d_m: f64,
    /// Velocity per axis, m/s.
    pub v_m_s: f64,
}

/// gnss-ins-sim's default GPS error model (its `gps_err`: σ 5 m N/E, 7 m D, 0.05 m/s), used
/// for its folders, which do not store the σ.
pub const GNSS_INS_SIM_SIGMAS: ImpliedSigmas = ImpliedSigmas {
    ne_m: 5.0,
    d_m: 7.0,
    v_m_s: 0.05,
};

/// A generic single-point receiver, for CSV input without σ columns.
pub const GENERIC_SIGMAS: ImpliedSigmas = ImpliedSigmas {
    ne_m: 3.0,
    d_m: 5.0,
    v_m_s: 0.1,
};

/// The opened inputs.
pub struct Inputs {
    /// IMU samples (with magnetometer when the source has one).
    pub imu: Stream<ImuRecord>,
    /// GNSS fixes.
    pub gnss: Option<Stream<GnssRecord>>,
    /// Dual-antenna headings.
    pub heading: Option<Stream<HeadingRecord>>,
    /// Odometer, airspeed, DVL and barometer records.
    pub aiding: Option<Stream<AidingRecord>>,
    /// σ used for GNSS records without their own.
    pub implied_sigmas: ImpliedSigmas,
    /// A KF-GINS configuration, when the input came from one.
    pub kf_gins: Option<KfGinsConfig>,
    /// Name of the data set for messages.
    pub name: String,
    /// Name of the GNSS input for messages.
    pub gnss_name: String,
}

fn boxed<T, R: RecordSource<Item = T> + 'static>(r: R) -> Stream<T> {
    Box::new(r)
}

/// Records per batch sent from the reading thread.
const IMU_BATCH: usize = 2048;

/// Batches in existence at most: the reader waits for one to come back rather than run ahead
/// of the filter. A few batches keep both threads busy; more only add fresh pages to fault in
/// and hand back to the system at the end (milliseconds of a run that takes tens).
const IMU_BATCHES: usize = 4;

/// Records in the first batch: small, so that the filter starts within a fraction of a
/// millisecond instead of waiting for a whole batch to be parsed.
const FIRST_IMU_BATCH: usize = 256;

/// The IMU stream read and parsed on its own thread (parsing costs about as much as the filter
/// step), handed over in batches; an error ends the stream after the records before it.
struct ThreadedImu {
    rx: std::sync::mpsc::Receiver<Result<Vec<ImuRecord>, NavInputError>>,
    give_back: std::sync::mpsc::Sender<Vec<ImuRecord>>,
    /// The batch being handed out, from `next` on.
    batch: Vec<ImuRecord>,
    next: usize,
    done: bool,
}

impl ThreadedImu {
    /// Spawns the reader; `open` runs on the new thread, so the reader need not be `Send`.
    fn spawn<F>(open: F) -> Self
    where
        F: FnOnce() -> Result<Stream<ImuRecord>, NavInputError> + Send + 'static,
    {
        let (tx, rx) = std::sync::mpsc::sync_channel(IMU_BATCHES);
        let (mut pool, give_back) = BatchPool::new(IMU_BATCHES, IMU_BATCH);
        std::thread::spawn(move || {
            let mut source = match open() {
                Ok(s) => s,
                Err(e) => {
                    let _ = tx.send(Err(e));
                    return;
                }
            };
            let mut size = FIRST_IMU_BATCH;
            loop {
                // No batch: the filter has stopped.
                let Some(mut batch) = pool.take() else {
                    return;
                };
                let mut failed = None;
                while batch.len() < size {
                    match source.next_record() {
                        Ok(Some(r)) => batch.push(r),
                        Ok(None) => break,
                        Err(e) => {
                            failed = Some(e);
                            break;
                        }
                    }
                }
                let last = batch.len() < size;
                size = IMU_BATCH;
                // A closed receiver means the run stopped: nothing left to do.
                if !batch.is_empty() && tx.send(Ok(batch)).is_err() {
                    return;
                }
                if let Some(e) = failed {
                    let _ = tx.send(Err(e));
                    return;
                }
                if last {
                    return;
                }
            }
        });
        Self {
            rx,
            give_back,
            batch: Vec::new(),
            next: 0,
            done: false,
        }
    }
}

impl RecordSource for ThreadedImu {
    type Item = ImuRecord;

    fn next_record(&mut self) -> Result<Option<ImuRecord>, NavInputError> {
        loop {
            if let Some(&r) = self.batch.get(self.next) {
                self.next += 1;
                return Ok(Some(r));
            }
            if self.done {
                return Ok(None);
            }
            match self.rx.recv() {
                Ok(Ok(b)) => {
                    let old = std::mem::replace(&mut self.batch, b);
                    self.next = 0;
                    // Hand the allocation back to the reader thread (which clears it), so
                    // that the run reuses a few batches instead of allocating one per batch.
                    let _ = self.give_back.send(old);
                }
                Ok(Err(e)) => {
                    self.done = true;
                    return Err(e);
                }
                Err(_) => self.done = true,
            }
        }
    }
}

/// Opens the reference trajectory (again for each pass that needs it).
pub fn open_truth(truth: Option<&Truth>) -> anyhow::Result<Option<Stream<TruthRecord>>> {
    Ok(match truth {
        None => None,
        Some(Truth::GnssInsSim(dir)) => Some(boxed(GnssInsSim::new(dir).truth()?)),
        Some(Truth::Csv(path)) => Some(nav_input::open_truth(path)?),
    })
}

/// Opens `source`, the dual-antenna `heading` CSV and the `aiding` CSV; the IMU is read on
/// its own thread, with `bad_rows` for the bad rows of an IMU CSV.
pub fn open(
    source: &Source,
    heading: Option<&Path>,
    aiding: Option<&Path>,
    bad_rows: BadRowPolicy,
) -> anyhow::Result<Inputs> {
    if bad_rows == BadRowPolicy::Skip && !matches!(source, Source::Files { .. }) {
        anyhow::bail!("skipping bad rows applies to an IMU CSV input only");
    }
    let heading = match heading {
        Some(p) => Some(boxed(HeadingCsvReader::open(p)?)),
        None => None,
    };
    let aiding = match aiding {
        Some(p) => Some(boxed(AidingCsvReader::open(p)?)),
        None => None,
    };
    Ok(match source {
        Source::GnssInsSim(dir) => {
            let sim = GnssInsSim::new(dir);
            let reader = sim.clone();
            Inputs {
                imu: boxed(ThreadedImu::spawn(move || Ok(boxed(reader.imu()?)))),
                gnss: Some(boxed(sim.gnss()?)),
                heading,
                aiding,
                implied_sigmas: GNSS_INS_SIM_SIGMAS,
                kf_gins: None,
                name: dir.display().to_string(),
                gnss_name: dir.join("gps-0.csv").display().to_string(),
            }
        }
        Source::KfGins { config, .. } => {
            let cfg = KfGinsConfig::from_file(config)?;
            let reader = cfg.clone();
            Inputs {
                imu: boxed(ThreadedImu::spawn(move || Ok(boxed(reader.imu_reader()?)))),
                gnss: Some(boxed(cfg.gnss_reader()?)),
                heading,
                aiding,
                implied_sigmas: GENERIC_SIGMAS,
                name: config.display().to_string(),
                gnss_name: cfg.gnss_path.display().to_string(),
                kf_gins: Some(cfg),
            }
        }
        Source::Files { imu, gnss } => Inputs {
            imu: {
                let path = imu.clone();
                boxed(ThreadedImu::spawn(move || open_imu_with(path, bad_rows)))
            },
            gnss: gnss.as_deref().map(open_gnss).transpose()?,
            heading,
            aiding,
            implied_sigmas: GENERIC_SIGMAS,
            kf_gins: None,
            name: imu.display().to_string(),
            gnss_name: gnss
                .as_ref()
                .map_or_else(String::new, |p| p.display().to_string()),
        },
    })
}
