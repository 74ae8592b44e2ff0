//! The scenario file: its TOML tables (units in the key names, unknown keys rejected) and the
//! location of a key in the text, so that every value error names the file, line and key. The
//! format is documented in docs/simulate.md.

use anyhow::anyhow;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The scenario file (units in the key names).
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct Scenario {
    pub(super) seed: Option<u64>,
    pub(super) trajectory: Option<TrajectoryToml>,
    pub(super) limits: Option<LimitsToml>,
    pub(super) segment: Option<Vec<SegmentToml>>,
    pub(super) imu: Option<ImuToml>,
    pub(super) gnss: Option<GnssToml>,
    pub(super) magnetometer: Option<MagToml>,
    pub(super) dual_antenna: Option<DualToml>,
    pub(super) aiding: Option<AidingToml>,
    pub(super) gnss_raw: Option<GnssRawToml>,
}

/// `[gnss_raw]`: raw measurements from a broadcast ephemeris (docs/simulate.md).
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct GnssRawToml {
    pub(super) enabled: Option<bool>,
    pub(super) nav: Option<PathBuf>,
    pub(super) rate_hz: Option<f64>,
    pub(super) constellations: Option<Vec<String>>,
    pub(super) bands: Option<Vec<u8>>,
    pub(super) start_gps_week: Option<i32>,
    pub(super) start_gps_sow: Option<f64>,
    pub(super) elevation_mask_deg: Option<f64>,
    pub(super) clock_bias_s: Option<f64>,
    pub(super) clock_drift_s_s: Option<f64>,
    pub(super) clock_h0_s: Option<f64>,
    pub(super) clock_h_minus2_per_s: Option<f64>,
    pub(super) ionosphere: Option<bool>,
    pub(super) troposphere: Option<bool>,
    pub(super) code_sigma_m: Option<f64>,
    pub(super) phase_sigma_m: Option<f64>,
    pub(super) doppler_sigma_hz: Option<f64>,
    pub(super) multipath_sigma_m: Option<f64>,
    pub(super) multipath_tau_s: Option<f64>,
    pub(super) phase_multipath_ratio: Option<f64>,
    pub(super) cn0_zenith_dbhz: Option<f64>,
    pub(super) cn0_horizon_dbhz: Option<f64>,
    pub(super) jamming_s: Option<Vec<[f64; 2]>>,
    pub(super) jamming_cn0_drop_db: Option<f64>,
    pub(super) cycle_slips_per_hour: Option<f64>,
    pub(super) cycle_slip_lli: Option<bool>,
    pub(super) half_cycle_s: Option<f64>,
    pub(super) iono_gradient_ppm: Option<f64>,
    pub(super) base: Option<RawBaseToml>,
    pub(super) second_antenna: Option<RawSecondAntennaToml>,
    pub(super) spoofing: Option<Vec<RawSpoofToml>>,
}

/// `[[gnss_raw.spoofing]]`: a spoofer that takes over some constellations' signals
/// (docs/simulate.md).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSpoofToml {
    pub(super) constellations: Vec<String>,
    pub(super) start_s: f64,
    pub(super) end_s: f64,
    pub(super) drift_m_s: f64,
    pub(super) azimuth_deg: f64,
}

/// `[gnss_raw.base]`: a base station receiver (docs/simulate.md).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawBaseToml {
    pub(super) offset_ned_m: [f64; 3],
}

/// `[gnss_raw.second_antenna]`: a second antenna on the vehicle (docs/simulate.md).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSecondAntennaToml {
    pub(super) lever_arm_b_m: [f64; 3],
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct MagToml {
    pub(super) model: Option<String>,
    pub(super) decimal_year: Option<f64>,
    pub(super) rate_hz: Option<f64>,
    pub(super) hard_iron_ut: Option<[f64; 3]>,
    pub(super) soft_iron: Option<[[f64; 3]; 3]>,
    pub(super) noise_ut: Option<f64>,
    pub(super) passing: Option<Vec<PassingToml>>,
    pub(super) motor: Option<Vec<MotorToml>>,
    pub(super) attached: Option<Vec<AttachedToml>>,
    pub(super) dipole: Option<Vec<DipoleToml>>,
}

/// `[[magnetometer.attached]]`: a magnet carried with the sensor from `start_s` on.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct AttachedToml {
    pub(super) start_s: f64,
    pub(super) end_s: Option<f64>,
    pub(super) hard_iron_ut: [f64; 3],
    pub(super) soft_iron: Option<[[f64; 3]; 3]>,
}

/// `[[magnetometer.dipole]]`: a magnet fixed at a point (NED dipole moment).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct DipoleToml {
    pub(super) lat_deg: f64,
    pub(super) lon_deg: f64,
    pub(super) alt_m: Option<f64>,
    pub(super) moment_ned_a_m2: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PassingToml {
    pub(super) t_peak_s: f64,
    pub(super) width_s: f64,
    pub(super) peak_ned_ut: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MotorToml {
    pub(super) start_s: f64,
    pub(super) end_s: f64,
    pub(super) field_b_ut: [f64; 3],
    #[serde(default)]
    pub(super) period_s: f64,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct DualToml {
    pub(super) baseline_m: Option<[f64; 3]>,
    pub(super) relative_position_error_m: Option<f64>,
    pub(super) rate_hz: Option<f64>,
    pub(super) min_common_satellites: Option<usize>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct AidingToml {
    pub(super) rate_hz: Option<f64>,
    pub(super) odometer_scale_factor_ppm: Option<f64>,
    pub(super) odometer_noise_m_s: Option<f64>,
    pub(super) odometer_slip: Option<Vec<[f64; 3]>>,
    pub(super) airspeed_wind_ned_m_s: Option<[f64; 3]>,
    pub(super) airspeed_gust_sigma_m_s: Option<f64>,
    pub(super) airspeed_gust_tau_s: Option<f64>,
    pub(super) airspeed_noise_m_s: Option<f64>,
    pub(super) dvl_scale_factor_ppm: Option<f64>,
    pub(super) dvl_noise_m_s: Option<f64>,
    pub(super) baro_bias_sigma_m: Option<f64>,
    pub(super) baro_bias_tau_s: Option<f64>,
    pub(super) baro_noise_m: Option<f64>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct TrajectoryToml {
    pub(super) start_lat_deg: Option<f64>,
    pub(super) start_lon_deg: Option<f64>,
    pub(super) start_alt_m: Option<f64>,
    pub(super) start_heading_deg: Option<f64>,
    pub(super) start_speed_m_s: Option<f64>,
    pub(super) motion_def: Option<PathBuf>,
    pub(super) recorded: Option<PathBuf>,
    pub(super) step_rate_hz: Option<f64>,
    pub(super) max_accel_m_s2: Option<f64>,
    pub(super) max_angular_accel_deg_s2: Option<f64>,
    pub(super) max_angular_rate_deg_s: Option<f64>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct LimitsToml {
    pub(super) max_accel_m_s2: Option<f64>,
    pub(super) max_jerk_m_s3: Option<f64>,
    pub(super) max_yaw_rate_deg_s: Option<f64>,
    pub(super) max_yaw_accel_deg_s2: Option<f64>,
    pub(super) max_pitch_rate_deg_s: Option<f64>,
    pub(super) max_pitch_accel_deg_s2: Option<f64>,
    pub(super) max_roll_rate_deg_s: Option<f64>,
    pub(super) max_roll_accel_deg_s2: Option<f64>,
    pub(super) max_lateral_accel_m_s2: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub(super) enum SegmentToml {
    Hold {
        duration_s: f64,
    },
    Accelerate {
        speed_m_s: f64,
        accel_m_s2: Option<f64>,
    },
    Turn {
        by_deg: Option<f64>,
        heading_deg: Option<f64>,
        rate_deg_s: Option<f64>,
        radius_m: Option<f64>,
        #[serde(default)]
        coordinated: bool,
    },
    Climb {
        altitude_change_m: f64,
        vertical_speed_m_s: f64,
    },
    Pitch {
        pitch_deg: f64,
    },
    Bank {
        roll_deg: f64,
    },
    FigureEight {
        radius_m: f64,
        #[serde(default)]
        coordinated: bool,
    },
    Waypoints {
        points_deg: Vec<[f64; 2]>,
        radius_m: f64,
    },
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct ImuToml {
    pub(super) grade: Option<String>,
    pub(super) rate_hz: Option<f64>,
    pub(super) output: Option<String>,
    pub(super) lever_arm_m: Option<[f64; 3]>,
    pub(super) mounting_rpy_deg: Option<[f64; 3]>,
    pub(super) arw_deg_per_sqrt_hr: Option<f64>,
    pub(super) vrw_m_s_per_sqrt_hr: Option<f64>,
    pub(super) gyro_bias_deg_hr: Option<[f64; 3]>,
    pub(super) accel_bias_mg: Option<[f64; 3]>,
    pub(super) gyro_turn_on_bias_deg_hr: Option<f64>,
    pub(super) accel_turn_on_bias_mg: Option<f64>,
    pub(super) gyro_bias_instability_deg_hr: Option<f64>,
    pub(super) accel_bias_instability_mg: Option<f64>,
    pub(super) bias_correlation_time_s: Option<f64>,
    pub(super) gyro_flicker_bias_deg_hr: Option<f64>,
    pub(super) accel_flicker_bias_mg: Option<f64>,
    pub(super) flicker_tau_min_s: Option<f64>,
    pub(super) flicker_tau_max_s: Option<f64>,
    pub(super) gyro_scale_nonlinearity_ppm_per_deg_s: Option<f64>,
    pub(super) accel_scale_nonlinearity_ppm_per_g: Option<f64>,
    pub(super) gyro_temp_scale_ppm_per_k: Option<f64>,
    pub(super) accel_temp_scale_ppm_per_k: Option<f64>,
    pub(super) temp_amplitude_k: Option<f64>,
    pub(super) temp_period_s: Option<f64>,
    pub(super) gyro_rate_random_walk_deg_hr_per_sqrt_hr: Option<f64>,
    pub(super) gyro_scale_factor_ppm: Option<[f64; 3]>,
    pub(super) accel_scale_factor_ppm: Option<[f64; 3]>,
    pub(super) gyro_misalignment_mrad: Option<f64>,
    pub(super) accel_misalignment_mrad: Option<f64>,
    pub(super) gyro_g_sensitivity_deg_hr_per_g: Option<f64>,
    pub(super) gyro_range_deg_s: Option<f64>,
    pub(super) accel_range_g: Option<f64>,
    pub(super) gyro_quantization_deg_s: Option<f64>,
    pub(super) accel_quantization_mg: Option<f64>,
    pub(super) bandwidth_hz: Option<f64>,
    pub(super) gyro_temp_bias_deg_hr_per_k: Option<f64>,
    pub(super) accel_temp_bias_mg_per_k: Option<f64>,
    pub(super) temp_start_c: Option<f64>,
    pub(super) temp_end_c: Option<f64>,
    pub(super) temp_tau_s: Option<f64>,
    /// `[imu.noise]`: datasheet noise strings (docs/calibration.md).
    pub(super) noise: Option<crate::allan::NoiseTableToml>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct GnssToml {
    pub(super) enabled: Option<bool>,
    pub(super) rate_hz: Option<f64>,
    pub(super) latency_s: Option<f64>,
    pub(super) satellites: Option<usize>,
    pub(super) elevation_mask_deg: Option<f64>,
    pub(super) velocity_sigma_m_s: Option<f64>,
    pub(super) error_scale: Option<f64>,
    pub(super) outages_s: Option<Vec<[f64; 2]>>,
    pub(super) jamming_s: Option<Vec<[f64; 2]>>,
    pub(super) multipath_bursts_per_s: Option<f64>,
    pub(super) multipath_burst_duration_s: Option<f64>,
    pub(super) multipath_burst_scale_m: Option<f64>,
    pub(super) zone: Option<Vec<ZoneToml>>,
    pub(super) spoofing: Option<Vec<SpoofToml>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ZoneToml {
    pub(super) lat_deg: f64,
    pub(super) lon_deg: f64,
    pub(super) radius_m: f64,
    pub(super) mask_deg: f64,
    pub(super) street_azimuth_deg: Option<f64>,
    pub(super) street_half_width_deg: Option<f64>,
    pub(super) street_mask_deg: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SpoofToml {
    pub(super) start_s: f64,
    pub(super) end_s: f64,
    pub(super) drift_m_s: f64,
    pub(super) azimuth_deg: f64,
}

/// The 1-based line of `key = …` in the scenario text (first match), for error messages.
pub(super) fn line_of(text: &str, key: &str) -> Option<usize> {
    text.lines()
        .position(|l| {
            let l = l.trim_start();
            l.strip_prefix(key)
                .is_some_and(|rest| rest.trim_start().starts_with('='))
        })
        .map(|i| i + 1)
}

/// The line of `field` inside the `index`-th (0-based) `[[segment]]` table, else the table's
/// header line.
pub(super) fn segment_line(text: &str, index: usize, field: &str) -> Option<usize> {
    table_line(text, "[[segment]]", index, field)
}

/// The line of `field` (or `field_deg`) inside the `index`-th (0-based) table of array
/// `header` (`[[name]]`), else the table's header line.
pub(super) fn table_line(text: &str, header: &str, index: usize, field: &str) -> Option<usize> {
    let lines: Vec<&str> = text.lines().collect();
    let header = lines
        .iter()
        .enumerate()
        .filter(|(_, l)| l.trim() == header)
        .nth(index)?
        .0;
    let body_end = lines[header + 1..]
        .iter()
        .position(|l| l.trim_start().starts_with('['))
        .map_or(lines.len(), |p| header + 1 + p);
    let body = lines[header + 1..body_end].join("\n");
    Some(
        line_of(&body, field)
            .or_else(|| line_of(&body, &format!("{field}_deg")))
            .map_or(header + 1, |l| header + 1 + l),
    )
}

/// The line of `key` within the table `[section]` (before the next table header).
fn line_in_section(text: &str, section: &str, key: &str) -> Option<usize> {
    let lines: Vec<&str> = text.lines().collect();
    let header = format!("[{section}]");
    let start = lines.iter().position(|l| l.trim() == header)?;
    let end = lines[start + 1..]
        .iter()
        .position(|l| l.trim_start().starts_with('['))
        .map_or(lines.len(), |p| start + 1 + p);
    line_of(&lines[start + 1..end].join("\n"), key).map(|l| start + 1 + l)
}

/// A scenario file's path and text, and the table a key is looked up in, for located errors.
#[derive(Clone, Copy)]
pub(super) struct Located<'a> {
    pub(super) path: &'a Path,
    pub(super) text: &'a str,
    pub(super) section: Option<&'static str>,
}

impl<'a> Located<'a> {
    pub(super) fn in_section(&self, section: &'static str) -> Located<'a> {
        Located {
            section: Some(section),
            ..*self
        }
    }

    pub(super) fn bad(&self, key: &str, problem: impl std::fmt::Display) -> anyhow::Error {
        let line = match self.section {
            Some(sec) => line_in_section(self.text, sec, key),
            None => line_of(self.text, key),
        };
        let key = match self.section {
            Some(sec) => format!("{sec}.{key}"),
            None => key.to_string(),
        };
        match line {
            Some(line) => anyhow!("{}:{line}: `{key}`: {problem}", self.path.display()),
            None => anyhow!("{}: `{key}`: {problem}", self.path.display()),
        }
    }

    /// `v` checked against its physical range ([`crate::validate`]).
    pub(super) fn in_range(
        &self,
        key: &str,
        v: f64,
        range: crate::validate::Range,
    ) -> anyhow::Result<f64> {
        match range.violation(v) {
            None => Ok(v),
            Some(problem) => Err(self.bad(key, problem)),
        }
    }

    pub(super) fn positive(&self, key: &str, v: Option<f64>, default: f64) -> anyhow::Result<f64> {
        let v = v.unwrap_or(default);
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.bad(key, format!("{v} is invalid: expected a finite value > 0")))
        }
    }

    pub(super) fn non_negative(&self, key: &str, v: Option<f64>) -> anyhow::Result<f64> {
        let v = v.unwrap_or(0.0);
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.bad(key, format!("{v} is invalid: expected a finite value ≥ 0")))
        }
    }
}
