//! AHRS parameters of a run: the filter's defaults ([`Params::default`]), overridden by a TOML
//! file (keys carry their units; angles in degrees, converted to radians here), then by the
//! WMM2025 declination at a given place and date, then by an explicit declination. The
//! magnetometer calibration (hard iron in µT, soft-iron matrix) is part of the same file, and
//! so may be the `[imu.noise]` table of `sextant allan --noise-toml` (its gyro terms set the
//! gyro noise and bias random walk; the file's own keys override them).

use std::path::Path;

use anyhow::Context;
use nalgebra::Vector3;
use serde::Deserialize;
use sextant::earth::magnetic::MagneticModel;
use sextant::fusion::ahrs::Params;

use crate::allan::ImuNoiseSection;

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
    mag_bias_sigma_init_ut: Option<f64>,
    mag_bias_rw_ut_sqrt_s: Option<f64>,
    mag_bias_reset_time_s: Option<f64>,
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
    /// `[imu.noise]` as `sextant allan --noise-toml` writes it (docs/calibration.md).
    imu: Option<ImuNoiseSection>,
}

impl Config {
    /// The gyro terms of `[imu.noise]`: the white rate noise is the filter's gyro noise; the
    /// bias random walk is the rate random walk, or else the drive of a first-order
    /// Gauss–Markov bias of σ = bias instability and the given correlation time T,
    /// q = σ·√(2/T) (its stationary σ² = q²T/2).
    fn apply_noise_table(&self, p: &mut Params, path: &Path) -> anyhow::Result<()> {
        let Some(table) = self.imu.as_ref().and_then(|i| i.noise.as_ref()) else {
            return Ok(());
        };
        let t = table.to_si().map_err(|e| {
            anyhow::anyhow!("{}: `imu.noise.{}`: {}", path.display(), e.key, e.problem)
        })?;
        if let Some(n) = t.gyro_noise {
            p.gyr_noise_rad_s_sqrt_hz = n;
        }
        match (
            t.gyro_rate_random_walk,
            t.gyro_bias_instability,
            t.gyro_bias_corr_time,
        ) {
            (Some(k), _, _) => p.gyr_bias_rw_rad_s_sqrt_s = k,
            (None, Some(b), Some(tc)) if tc > 0.0 => {
                p.gyr_bias_rw_rad_s_sqrt_s = b * (2.0 / tc).sqrt()
            }
            _ => {}
        }
        Ok(())
    }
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
            &mut p.mag_bias_sigma_init_ut,
            self.mag_bias_sigma_init_ut,
            &same,
        );
        set(
            &mut p.mag_bias_rw_ut_sqrt_s,
            self.mag_bias_rw_ut_sqrt_s,
            &same,
        );
        set(
            &mut p.mag_bias_reset_time_s,
            self.mag_bias_reset_time_s,
            &same,
        );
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

/// Where and when to take the magnetic declination from WMM2025.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WmmSite {
    /// Latitude, deg.
    pub lat_deg: f64,
    /// Longitude, deg.
    pub lon_deg: f64,
    /// Height above the WGS84 ellipsoid, m.
    pub height_m: f64,
    /// Decimal year (e.g. 2026.5).
    pub year: f64,
}

impl WmmSite {
    /// Height when none is given: on the ellipsoid, m.
    pub const DEFAULT_HEIGHT_M: f64 = 0.0;
}

/// AHRS parameters: defaults, overridden by the TOML file `config`, then the declination from
/// WMM2025 at `wmm`, then `declination_deg` (east positive); validated.
pub fn load_params(
    config: Option<&Path>,
    declination_deg: Option<f64>,
    wmm: Option<WmmSite>,
) -> anyhow::Result<Params> {
    let mut p = Params::default();
    if let Some(path) = config {
        let text = sextant_io::whole_file::read_text(
            path,
            sextant_io::whole_file::MAX_CONFIG_BYTES,
            "configuration",
        )
        .with_context(|| format!("reading config {}", path.display()))?;
        let config: Config =
            toml::from_str(&text).with_context(|| format!("parsing config {}", path.display()))?;
        config.apply_noise_table(&mut p, path)?;
        config.apply(&mut p);
    }
    if let Some(site) = wmm {
        let field = MagneticModel::Wmm2025
            .field(
                site.lat_deg.to_radians(),
                site.lon_deg.to_radians(),
                site.height_m,
                site.year,
            )
            .context("computing the WMM2025 declination")?;
        p.declination_rad = field.declination_rad;
    }
    if let Some(d) = declination_deg {
        p.declination_rad = d.to_radians();
    }
    p.validate().context("AHRS parameters")?;
    Ok(p)
}
