//! The inputs of `sextant ins` as time-ordered record streams, whatever their format.

use anyhow::bail;
use sextant_io::nav_input::{
    self as nav_input, open_gnss, open_imu, GnssInsSim, GnssRecord, HeadingCsvReader,
    HeadingRecord, ImuRecord, KfGinsConfig, NavInputError, RecordSource, TruthRecord,
};

use super::Args;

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
const IMU_BATCH: usize = 4096;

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
        let (tx, rx) = std::sync::mpsc::sync_channel(16);
        let (give_back, recycled) = std::sync::mpsc::channel::<Vec<ImuRecord>>();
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
                let mut batch = recycled
                    .try_recv()
                    .unwrap_or_else(|_| Vec::with_capacity(IMU_BATCH));
                batch.clear();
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

/// Opens the `--truth` reference (again for each pass that needs it): a truth CSV, or the
/// gnss-ins-sim folder's own reference files with `--truth gnss-ins-sim`.
pub fn open_truth(args: &Args) -> anyhow::Result<Option<Stream<TruthRecord>>> {
    match (args.truth.as_deref(), &args.gnss_ins_sim) {
        (None, _) => Ok(None),
        (Some("gnss-ins-sim"), Some(dir)) => Ok(Some(boxed(GnssInsSim::new(dir).truth()?))),
        (Some("gnss-ins-sim"), None) => bail!("--truth gnss-ins-sim needs --gnss-ins-sim DIR"),
        (Some(t), _) => Ok(Some(nav_input::open_truth(t)?)),
    }
}

/// Opens the inputs `args` names.
pub fn open(args: &Args) -> anyhow::Result<Inputs> {
    let heading = match &args.heading {
        Some(p) => Some(boxed(HeadingCsvReader::open(p)?)),
        None => None,
    };
    if let Some(dir) = &args.gnss_ins_sim {
        let sim = GnssInsSim::new(dir);
        let reader = sim.clone();
        return Ok(Inputs {
            imu: boxed(ThreadedImu::spawn(move || Ok(boxed(reader.imu()?)))),
            gnss: Some(boxed(sim.gnss()?)),
            heading,
            implied_sigmas: GNSS_INS_SIM_SIGMAS,
            kf_gins: None,
            name: dir.display().to_string(),
            gnss_name: dir.join("gps-0.csv").display().to_string(),
        });
    }
    if let Some(yaml) = &args.kf_gins {
        let cfg = KfGinsConfig::from_file(yaml)?;
        let reader = cfg.clone();
        return Ok(Inputs {
            imu: boxed(ThreadedImu::spawn(move || Ok(boxed(reader.imu_reader()?)))),
            gnss: Some(boxed(cfg.gnss_reader()?)),
            heading,
            implied_sigmas: GENERIC_SIGMAS,
            name: yaml.display().to_string(),
            gnss_name: cfg.gnss_path.display().to_string(),
            kf_gins: Some(cfg),
        });
    }
    let Some(imu) = &args.imu else {
        bail!("no IMU input: give --imu FILE.csv, --gnss-ins-sim DIR or --kf-gins CONFIG.yaml");
    };
    Ok(Inputs {
        imu: {
            let path = imu.clone();
            boxed(ThreadedImu::spawn(move || open_imu(path)))
        },
        gnss: args.gnss.as_deref().map(open_gnss).transpose()?,
        heading,
        implied_sigmas: GENERIC_SIGMAS,
        kf_gins: None,
        name: imu.display().to_string(),
        gnss_name: args
            .gnss
            .as_ref()
            .map_or_else(String::new, |p| p.display().to_string()),
    })
}
