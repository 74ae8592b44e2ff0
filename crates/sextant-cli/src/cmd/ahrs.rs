//! `sextant ahrs IN.csv -o OUT.csv`: attitude and heading from a sensor CSV file (gyroscope,
//! accelerometer, optional magnetometer) with `sextant::fusion::ahrs`, in real time (streaming)
//! or offline (forward-backward smoother). One output row per input row. The file is read
//! into memory first so that `--timing` measures the filter alone.

use std::path::PathBuf;

use anyhow::{bail, Context};
use nalgebra::{UnitQuaternion, Vector3};
use serde::Deserialize;
use sextant::earth::magnetic::MagneticModel;
use sextant::fusion::ahrs::{run_batch, smooth, AhrsEstimate, AhrsSample, Params, Status};
use sextant_io::sensor_csv::{NumericCsvWriter, SensorCsvReader, SensorSample};

/// Output navigation frame.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Frame {
    /// North-east-down (the library's frame).
    Ned,
    /// East-north-up (BROAD's reference frame): q_enu_s = q_enu_ned ⊗ q_ned_s.
    Enu,
}

/// Arguments of `sextant ahrs`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Sensor CSV file with gyroscope and accelerometer columns (magnetometer optional).
    pub input: PathBuf,
    /// Output CSV file.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Navigation frame of the output quaternion (Euler angles are always NED 3-2-1).
    #[arg(long, value_enum, default_value = "ned")]
    pub frame: Frame,
    /// Ignore the magnetometer (6-axis mode; heading relative to the start).
    #[arg(long)]
    pub no_mag: bool,
    /// Offline mode: forward-backward smoothing over the whole file.
    #[arg(long)]
    pub offline: bool,
    /// TOML file overriding parameters (keys listed in docs/ahrs.md; angles in degrees).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Magnetic declination, degrees east (overrides the WMM declination).
    #[arg(long, allow_hyphen_values = true)]
    pub declination_deg: Option<f64>,
    /// Latitude for the WMM2025 declination, degrees (with --lon-deg and --year).
    #[arg(long, allow_hyphen_values = true, requires_all = ["lon_deg", "year"])]
    pub lat_deg: Option<f64>,
    /// Longitude for the WMM2025 declination, degrees.
    #[arg(long, allow_hyphen_values = true)]
    pub lon_deg: Option<f64>,
    /// Height above the WGS84 ellipsoid for the declination, m.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub height_m: f64,
    /// Decimal year for the declination (e.g. 2026.5).
    #[arg(long)]
    pub year: Option<f64>,
    /// Print the filter's compute time (file I/O excluded; thread CPU time where the platform
    /// reports it, and wall-clock time) to stderr; the filter is run repeatedly for it.
    #[arg(long)]
    pub timing: bool,
}

/// Parameter overrides read from TOML; units in the key names, angles in degrees.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct Config {
    gyr_noise_deg_s_sqrt_hz: Option<f64>,
    gyr_bias_rw_deg_s_sqrt_s: Option<f64>,
    gyr_bias_sigma_init_deg_s: Option<f64>,
    acc_noise_deg_sqrt_s: Option<f64>,
    acc_lp_tau_s: Option<f64>,
    offline_acc_noise_deg_sqrt_s: Option<f64>,
    offline_mag_noise_deg_sqrt_s: Option<f64>,
    offline_mag_outlier_deg: Option<f64>,
    offline_mag_outlier_tau_s: Option<f64>,
    gravity_m_s2: Option<f64>,
    acc_dynamic_fraction: Option<f64>,
    acc_reject_fraction: Option<f64>,
    acc_reject_timeout_s: Option<f64>,
    mag_noise_deg_sqrt_s: Option<f64>,
    mag_norm_threshold: Option<f64>,
    mag_dip_threshold_deg: Option<f64>,
    mag_ref_tau_s: Option<f64>,
    mag_new_field_time_s: Option<f64>,
    mag_new_field_first_time_s: Option<f64>,
    mag_startup_time_s: Option<f64>,
    mag_new_field_min_rate_deg_s: Option<f64>,
    mag_reject_timeout_s: Option<f64>,
    declination_deg: Option<f64>,
    hard_iron_ut: Option<[f64; 3]>,
    soft_iron: Option<[[f64; 3]; 3]>,
    rest_gyr_threshold_deg_s: Option<f64>,
    rest_acc_threshold_m_s2: Option<f64>,
    rest_min_time_s: Option<f64>,
    rest_filter_tau_s: Option<f64>,
    rest_bias_noise_deg_s_sqrt_s: Option<f64>,
    max_dt_s: Option<f64>,
    update_period_s: Option<f64>,
    sensor_latency_s: Option<f64>,
    init_tilt_sigma_deg: Option<f64>,
    init_heading_sigma_deg: Option<f64>,
}

impl Config {
    fn apply(&self, p: &mut Params) {
        let rad = |v: f64| v.to_radians();
        let set = |dst: &mut f64, src: Option<f64>, scale: &dyn Fn(f64) -> f64| {
            if let Some(v) = src {
                *dst = scale(v);
            }
        };
        let same = |v: f64| v;
        set(
            &mut p.gyr_noise_rad_s_sqrt_hz,
            self.gyr_noise_deg_s_sqrt_hz,
            &rad,
        );
        set(
            &mut p.gyr_bias_rw_rad_s_sqrt_s,
            self.gyr_bias_rw_deg_s_sqrt_s,
            &rad,
        );
        set(
            &mut p.gyr_bias_sigma_init_rad_s,
            self.gyr_bias_sigma_init_deg_s,
            &rad,
        );
        set(&mut p.acc_noise_rad_sqrt_s, self.acc_noise_deg_sqrt_s, &rad);
        set(&mut p.acc_lp_tau_s, self.acc_lp_tau_s, &same);
        set(
            &mut p.offline_acc_noise_rad_sqrt_s,
            self.offline_acc_noise_deg_sqrt_s,
            &rad,
        );
        set(
            &mut p.offline_mag_noise_rad_sqrt_s,
            self.offline_mag_noise_deg_sqrt_s,
            &rad,
        );
        set(
            &mut p.offline_mag_outlier_rad,
            self.offline_mag_outlier_deg,
            &rad,
        );
        set(
            &mut p.offline_mag_outlier_tau_s,
            self.offline_mag_outlier_tau_s,
            &same,
        );
        set(&mut p.gravity_m_s2, self.gravity_m_s2, &same);
        set(
            &mut p.acc_dynamic_fraction,
            self.acc_dynamic_fraction,
            &same,
        );
        set(&mut p.acc_reject_fraction, self.acc_reject_fraction, &same);
        set(
            &mut p.acc_reject_timeout_s,
            self.acc_reject_timeout_s,
            &same,
        );
        set(&mut p.mag_noise_rad_sqrt_s, self.mag_noise_deg_sqrt_s, &rad);
        set(&mut p.mag_norm_threshold, self.mag_norm_threshold, &same);
        set(
            &mut p.mag_dip_threshold_rad,
            self.mag_dip_threshold_deg,
            &rad,
        );
        set(&mut p.mag_ref_tau_s, self.mag_ref_tau_s, &same);
        set(
            &mut p.mag_new_field_time_s,
            self.mag_new_field_time_s,
            &same,
        );
        set(
            &mut p.mag_new_field_first_time_s,
            self.mag_new_field_first_time_s,
            &same,
        );
        set(&mut p.mag_startup_time_s, self.mag_startup_time_s, &same);
        set(
            &mut p.mag_new_field_min_rate_rad_s,
            self.mag_new_field_min_rate_deg_s,
            &rad,
        );
        set(
            &mut p.mag_reject_timeout_s,
            self.mag_reject_timeout_s,
            &same,
        );
        set(&mut p.declination_rad, self.declination_deg, &rad);
        set(
            &mut p.rest_gyr_threshold_rad_s,
            self.rest_gyr_threshold_deg_s,
            &rad,
        );
        set(
            &mut p.rest_acc_threshold_m_s2,
            self.rest_acc_threshold_m_s2,
            &same,
        );
        set(&mut p.rest_min_time_s, self.rest_min_time_s, &same);
        set(&mut p.rest_filter_tau_s, self.rest_filter_tau_s, &same);
        set(
            &mut p.rest_bias_noise_rad_s_sqrt_s,
            self.rest_bias_noise_deg_s_sqrt_s,
            &rad,
        );
        set(&mut p.max_dt_s, self.max_dt_s, &same);
        set(&mut p.update_period_s, self.update_period_s, &same);
        set(&mut p.sensor_latency_s, self.sensor_latency_s, &same);
        set(&mut p.init_tilt_sigma_rad, self.init_tilt_sigma_deg, &rad);
        set(
            &mut p.init_heading_sigma_rad,
            self.init_heading_sigma_deg,
            &rad,
        );
        if let Some(h) = self.hard_iron_ut {
            p.hard_iron_ut = Vector3::from(h);
        }
        if let Some(s) = self.soft_iron {
            p.soft_iron = nalgebra::Matrix3::from_fn(|r, c| s[r][c]);
        }
    }
}

/// The output columns (also written by `sextant live --ahrs` to CSV).
pub(crate) const COLUMNS: [&str; 19] = [
    "t_s",
    "q_w",
    "q_x",
    "q_y",
    "q_z",
    "yaw_deg",
    "pitch_deg",
    "roll_deg",
    "gyr_bias_x_deg_s",
    "gyr_bias_y_deg_s",
    "gyr_bias_z_deg_s",
    "gyr_bias_sigma_x_deg_s",
    "gyr_bias_sigma_y_deg_s",
    "gyr_bias_sigma_z_deg_s",
    "rest",
    "acc_rejected",
    "mag_disturbed",
    "skipped",
    "time_jump",
];

fn params(args: &Args) -> anyhow::Result<Params> {
    let wmm = match (args.lat_deg, args.lon_deg, args.year) {
        (Some(lat), Some(lon), Some(year)) => Some((lat, lon, args.height_m, year)),
        _ => None,
    };
    load_params(args.config.as_deref(), args.declination_deg, wmm)
}

/// AHRS parameters: defaults, overridden by the TOML file `config`, then the declination from
/// WMM2025 at `wmm` = (lat °, lon °, height m, decimal year), then `declination_deg`
/// (shared with `sextant live --ahrs`).
pub(crate) fn load_params(
    config: Option<&std::path::Path>,
    declination_deg: Option<f64>,
    wmm: Option<(f64, f64, f64, f64)>,
) -> anyhow::Result<Params> {
    let mut p = Params::default();
    if let Some(path) = config {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("reading config {}", path.display()))?;
        let config: Config =
            toml::from_str(&text).with_context(|| format!("parsing config {}", path.display()))?;
        config.apply(&mut p);
    }
    if let Some((lat, lon, height_m, year)) = wmm {
        let field = MagneticModel::Wmm2025
            .field(lat.to_radians(), lon.to_radians(), height_m, year)
            .context("computing the WMM2025 declination")?;
        p.declination_rad = field.declination_rad;
    }
    if let Some(d) = declination_deg {
        p.declination_rad = d.to_radians();
    }
    p.validate().context("AHRS parameters")?;
    Ok(p)
}

fn q_enu_ned() -> UnitQuaternion<f64> {
    // 180° about (1, 1, 0)/√2: swaps north and east and flips down to up.
    let h = std::f64::consts::FRAC_1_SQRT_2;
    UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(0.0, h, h, 0.0))
}

struct Output {
    writer: NumericCsvWriter<std::io::BufWriter<std::fs::File>>,
    frame: Frame,
    row: [f64; 19],
}

impl Output {
    fn write(&mut self, t_s: f64, e: &AhrsEstimate) -> anyhow::Result<()> {
        self.row = estimate_row(t_s, e, self.frame);
        self.writer.write_row(&self.row)?;
        Ok(())
    }
}

/// One output row ([`COLUMNS`]) for the estimate `e` at time `t_s`, quaternion in `frame`.
pub(crate) fn estimate_row(t_s: f64, e: &AhrsEstimate, frame: Frame) -> [f64; 19] {
    let q_out = match frame {
        Frame::Ned => e.q_nb,
        Frame::Enu => q_enu_ned() * e.q_nb,
    };
    let (roll, pitch, yaw) = e.q_nb.euler_angles();
    let q = q_out.quaternion();
    let flag = |b: bool| if b { 1.0 } else { 0.0 };
    let b = e.gyr_bias_rad_s.map(f64::to_degrees);
    let s = e.gyr_bias_sigma_rad_s.map(f64::to_degrees);
    let st: Status = e.status;
    [
        t_s,
        q.w,
        q.i,
        q.j,
        q.k,
        yaw.to_degrees(),
        pitch.to_degrees(),
        roll.to_degrees(),
        b.x,
        b.y,
        b.z,
        s.x,
        s.y,
        s.z,
        flag(st.rest),
        flag(st.acc_rejected),
        flag(st.mag_disturbed),
        flag(st.skipped),
        flag(st.time_jump),
    ]
}

/// The filter input for sample `s`, `dt_s` from the previous sample time (0 for the first).
pub(crate) fn to_input(s: &SensorSample, previous_t: Option<f64>) -> anyhow::Result<AhrsSample> {
    let Some(gyr) = s.gyr_rad_s else {
        bail!("the input has no gyroscope columns (gyr_x_rad_s, …)");
    };
    Ok(AhrsSample {
        gyr_rad_s: gyr,
        acc_m_s2: s.acc_m_s2,
        mag_ut: s.mag_ut,
        dt_s: previous_t.map_or(0.0, |p| s.t_s - p),
    })
}

/// CPU time consumed by the calling thread, s (Linux `/proc/thread-self/schedstat`, whose
/// first field is the time on CPU in ns); `None` where unavailable.
fn thread_cpu_time_s() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// Runs `sextant ahrs`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let params = params(args)?;
    let mut reader = SensorCsvReader::open(&args.input)?;
    if reader.schema().gyr.is_none() || reader.schema().acc.is_none() {
        bail!(
            "{}: an AHRS needs gyroscope and accelerometer columns (gyr_x_rad_s…, acc_x_m_s2…)",
            args.input.display()
        );
    }
    let use_mag = !args.no_mag && reader.schema().mag.is_some();
    let mut out = Output {
        writer: NumericCsvWriter::create(&args.output, &COLUMNS)?,
        frame: args.frame,
        row: [0.0; 19],
    };
    let mut sample = SensorSample::default();
    let mut previous_t = None;
    let mut times = Vec::new();
    let mut inputs = Vec::new();
    while reader.read_sample(&mut sample)? {
        inputs.push(to_input(&sample, previous_t)?);
        times.push(sample.t_s);
        previous_t = Some(sample.t_s);
    }
    let filter = || {
        if args.offline {
            smooth(params, use_mag, &inputs)
        } else {
            run_batch(params, use_mag, &inputs)
        }
    };
    let start = std::time::Instant::now();
    let cpu_start = thread_cpu_time_s();
    let estimates = filter()?;
    let mut wall = start.elapsed().as_secs_f64();
    let mut elapsed = wall;
    if args.timing {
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
        elapsed = match (cpu_start, thread_cpu_time_s()) {
            (Some(a), Some(b)) if b > a => (b - a) / f64::from(runs),
            _ => wall,
        };
    }
    for (t, e) in times.iter().zip(&estimates) {
        out.write(*t, e)?;
    }
    out.writer.flush()?;
    if args.timing {
        eprintln!(
            "filter_time_s={elapsed:.6} filter_wall_s={wall:.6} samples={} samples_per_s={:.0}",
            inputs.len(),
            inputs.len() as f64 / elapsed.max(1e-12)
        );
    }
    Ok(())
}
