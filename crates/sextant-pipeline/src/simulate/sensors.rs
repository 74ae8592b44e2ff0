//! Sensor models from the scenario: the IMU error model (`[imu]`, primer Table 3.2 presets
//! with per-term overrides), the GNSS PVT receiver (`[gnss]`), the magnetometer
//! (`[magnetometer]`), the dual antenna (`[dual_antenna]`) and the aiding sensors (`[aiding]`).

use super::scenario::{AidingToml, DualToml, GnssToml, ImuToml, Located, MagToml};
use crate::validate::{LATENCY_S, RATE_HZ};
use sextant::attitude::Euler321;
use sextant::earth::magnetic::MagneticModel;
use sextant::earth::Lla;
use sextant::sim::aiding::AidingConfig;
use sextant::sim::dual_antenna::DualAntennaConfig;
use sextant::sim::gnss_pvt::{GnssConfig, MultipathBursts, SkyZone, Spoofing};
use sextant::sim::imu_model::{ImuErrorModel, ImuGrade};
use sextant::sim::magnetometer::{Disturbance, MagConfig};

/// The `[imu.noise]` table (docs/calibration.md; what `sextant allan --noise-toml` writes) on
/// top of the model, for every term whose `[imu]` key is not given (those keys win): noise
/// densities, Gauss–Markov bias drift of σ = bias instability with the table's correlation
/// time (else `bias_correlation_time_s`), and rate random walks.
fn apply_noise_table(
    m: &mut sextant::sim::imu_model::ImuErrorModel,
    t: &ImuToml,
    at: &Located,
) -> anyhow::Result<()> {
    use nalgebra::Vector3;
    use sextant::sim::imu_model::{BiasDrift, TriadErrors};
    let Some(table) = &t.noise else {
        return Ok(());
    };
    let n = table
        .to_si()
        .map_err(|e| at.in_section("imu.noise").bad(e.key, e.problem))?;
    let default_tau = at.positive("bias_correlation_time_s", t.bias_correlation_time_s, 100.0)?;
    let set = |triad: &mut TriadErrors,
               density: Option<f64>,
               has_density_key: bool,
               instability: Option<f64>,
               corr: Option<f64>,
               has_instability_key: bool,
               rrw: Option<f64>,
               has_rrw_key: bool| {
        if let (Some(d), false) = (density, has_density_key) {
            triad.noise_density = Vector3::repeat(d);
        }
        if let (Some(b), false) = (instability, has_instability_key) {
            triad.drift = BiasDrift::GaussMarkov {
                sigma: Vector3::repeat(b),
                tau_s: corr.filter(|c| *c > 0.0).unwrap_or(default_tau),
            };
        }
        if let (Some(k), false) = (rrw, has_rrw_key) {
            triad.rate_random_walk = Vector3::repeat(k);
        }
    };
    set(
        &mut m.gyro,
        n.gyro_noise,
        t.arw_deg_per_sqrt_hr.is_some(),
        n.gyro_bias_instability,
        n.gyro_bias_corr_time,
        t.gyro_bias_instability_deg_hr.is_some() || t.gyro_flicker_bias_deg_hr.is_some(),
        n.gyro_rate_random_walk,
        t.gyro_rate_random_walk_deg_hr_per_sqrt_hr.is_some(),
    );
    set(
        &mut m.accel,
        n.accel_noise,
        t.vrw_m_s_per_sqrt_hr.is_some(),
        n.accel_bias_instability,
        n.accel_bias_corr_time,
        t.accel_bias_instability_mg.is_some() || t.accel_flicker_bias_mg.is_some(),
        n.accel_rate_random_walk,
        false,
    );
    Ok(())
}

/// The IMU error model of `grade` (or `ideal`) with the `[imu]` overrides applied.
pub(super) fn imu_model(grade: &str, t: &ImuToml, at: &Located) -> anyhow::Result<ImuErrorModel> {
    use nalgebra::{Matrix3, Vector3};
    use sextant::sensors::units::{G0_M_S2, RAD_PER_DEG, SQRT_S_PER_SQRT_HOUR, S_PER_HOUR};
    use sextant::sim::imu_model::BiasDrift;
    let mut m = if grade.eq_ignore_ascii_case("ideal") {
        ImuErrorModel::ideal()
    } else {
        let g = ImuGrade::from_name(grade).ok_or_else(|| {
            at.bad("grade", format!("unknown grade `{grade}`: expected consumer, industrial, tactical, navigation or ideal"))
        })?;
        ImuErrorModel::preset(g)
    };
    let deg_h = RAD_PER_DEG / S_PER_HOUR;
    let mg = 1e-3 * G0_M_S2;
    if let Some(v) = t.arw_deg_per_sqrt_hr {
        m.gyro.noise_density = Vector3::repeat(
            at.non_negative("arw_deg_per_sqrt_hr", Some(v))? * RAD_PER_DEG / SQRT_S_PER_SQRT_HOUR,
        );
    }
    if let Some(v) = t.vrw_m_s_per_sqrt_hr {
        m.accel.noise_density = Vector3::repeat(
            at.non_negative("vrw_m_s_per_sqrt_hr", Some(v))? / SQRT_S_PER_SQRT_HOUR,
        );
    }
    if let Some(b) = t.gyro_bias_deg_hr {
        m.gyro.bias = Vector3::from(b) * deg_h;
    }
    if let Some(b) = t.accel_bias_mg {
        m.accel.bias = Vector3::from(b) * mg;
    }
    if let Some(v) = t.gyro_turn_on_bias_deg_hr {
        m.gyro.turn_on_bias_sigma =
            Vector3::repeat(at.non_negative("gyro_turn_on_bias_deg_hr", Some(v))? * deg_h);
    }
    if let Some(v) = t.accel_turn_on_bias_mg {
        m.accel.turn_on_bias_sigma =
            Vector3::repeat(at.non_negative("accel_turn_on_bias_mg", Some(v))? * mg);
    }
    let tau = at.positive("bias_correlation_time_s", t.bias_correlation_time_s, 100.0)?;
    if let Some(v) = t.gyro_bias_instability_deg_hr {
        let s = at.non_negative("gyro_bias_instability_deg_hr", Some(v))? * deg_h;
        m.gyro.drift = BiasDrift::GaussMarkov {
            sigma: Vector3::repeat(s),
            tau_s: tau,
        };
    } else if let BiasDrift::GaussMarkov { sigma, .. } = m.gyro.drift {
        m.gyro.drift = BiasDrift::GaussMarkov { sigma, tau_s: tau };
    }
    if let Some(v) = t.accel_bias_instability_mg {
        let s = at.non_negative("accel_bias_instability_mg", Some(v))? * mg;
        m.accel.drift = BiasDrift::GaussMarkov {
            sigma: Vector3::repeat(s),
            tau_s: tau,
        };
    } else if let BiasDrift::GaussMarkov { sigma, .. } = m.accel.drift {
        m.accel.drift = BiasDrift::GaussMarkov { sigma, tau_s: tau };
    }
    let tau_min = at.positive("flicker_tau_min_s", t.flicker_tau_min_s, 1.0)?;
    let tau_max = at.positive("flicker_tau_max_s", t.flicker_tau_max_s, 1000.0)?;
    if tau_max <= tau_min {
        return Err(at.bad(
            "flicker_tau_max_s",
            format!("{tau_max} s: expected > flicker_tau_min_s = {tau_min} s"),
        ));
    }
    if let Some(v) = t.gyro_flicker_bias_deg_hr {
        let s = at.non_negative("gyro_flicker_bias_deg_hr", Some(v))? * deg_h;
        m.gyro.drift = BiasDrift::Flicker {
            sigma: Vector3::repeat(s),
            tau_min_s: tau_min,
            tau_max_s: tau_max,
        };
    }
    if let Some(v) = t.accel_flicker_bias_mg {
        let s = at.non_negative("accel_flicker_bias_mg", Some(v))? * mg;
        m.accel.drift = BiasDrift::Flicker {
            sigma: Vector3::repeat(s),
            tau_min_s: tau_min,
            tau_max_s: tau_max,
        };
    }
    if let Some(v) = t.gyro_scale_nonlinearity_ppm_per_deg_s {
        m.gyro.scale_nonlinearity = Vector3::repeat(v * 1e-6 / RAD_PER_DEG);
    }
    if let Some(v) = t.accel_scale_nonlinearity_ppm_per_g {
        m.accel.scale_nonlinearity = Vector3::repeat(v * 1e-6 / G0_M_S2);
    }
    if let Some(v) = t.gyro_temp_scale_ppm_per_k {
        m.gyro.temp_scale_per_k = Vector3::repeat(v * 1e-6);
    }
    if let Some(v) = t.accel_temp_scale_ppm_per_k {
        m.accel.temp_scale_per_k = Vector3::repeat(v * 1e-6);
    }
    if let Some(v) = t.temp_amplitude_k {
        m.temperature.amplitude_k = v;
    }
    m.temperature.period_s =
        at.positive("temp_period_s", t.temp_period_s, m.temperature.period_s)?;
    if let Some(v) = t.gyro_rate_random_walk_deg_hr_per_sqrt_hr {
        m.gyro.rate_random_walk = Vector3::repeat(
            at.non_negative("gyro_rate_random_walk_deg_hr_per_sqrt_hr", Some(v))? * deg_h
                / SQRT_S_PER_SQRT_HOUR,
        );
    }
    if let Some(s) = t.gyro_scale_factor_ppm {
        m.gyro.scale_factor = Vector3::from(s) * 1e-6;
    }
    if let Some(s) = t.accel_scale_factor_ppm {
        m.accel.scale_factor = Vector3::from(s) * 1e-6;
    }
    // A fixed, asymmetric cross-coupling pattern of the given size (deterministic).
    let pattern = Matrix3::new(0.0, 1.0, -0.5, -0.7, 0.0, 0.9, 0.4, -1.0, 0.0);
    if let Some(v) = t.gyro_misalignment_mrad {
        m.gyro.misalignment = pattern * (v * 1e-3);
    }
    if let Some(v) = t.accel_misalignment_mrad {
        m.accel.misalignment = pattern * (v * 1e-3);
    }
    if let Some(v) = t.gyro_g_sensitivity_deg_hr_per_g {
        m.g_sensitivity = Matrix3::identity() * (v * deg_h / G0_M_S2);
    }
    if let Some(v) = t.gyro_range_deg_s {
        m.gyro.range = at.positive("gyro_range_deg_s", Some(v), 0.0)? * RAD_PER_DEG;
    }
    if let Some(v) = t.accel_range_g {
        m.accel.range = at.positive("accel_range_g", Some(v), 0.0)? * G0_M_S2;
    }
    if let Some(v) = t.gyro_quantization_deg_s {
        m.gyro.quantization = at.non_negative("gyro_quantization_deg_s", Some(v))? * RAD_PER_DEG;
    }
    if let Some(v) = t.accel_quantization_mg {
        m.accel.quantization = at.non_negative("accel_quantization_mg", Some(v))? * mg;
    }
    if let Some(v) = t.bandwidth_hz {
        m.bandwidth_hz = at.positive("bandwidth_hz", Some(v), 0.0)?;
    }
    if let Some(v) = t.gyro_temp_bias_deg_hr_per_k {
        m.gyro.temp_bias_per_k = Vector3::repeat(v * deg_h);
    }
    if let Some(v) = t.accel_temp_bias_mg_per_k {
        m.accel.temp_bias_per_k = Vector3::repeat(v * mg);
    }
    if let Some(v) = t.temp_start_c {
        m.temperature.start_c = v;
    }
    if let Some(v) = t.temp_end_c {
        m.temperature.end_c = v;
    }
    m.temperature.tau_s = at.positive("temp_tau_s", t.temp_tau_s, m.temperature.tau_s)?;
    if let Some([r, p, y]) = t.mounting_rpy_deg {
        let e = Euler321::from_deg(y, p, r).map_err(|e| at.bad("mounting_rpy_deg", e))?;
        // Sensor axes rotated by (r, p, y) from the body: v_s = C_sb v_b = q_bs⁻¹ v_b.
        m.q_sb = e.to_quat().inverse();
    }
    apply_noise_table(&mut m, t, at)?;
    m.validate().map_err(|e| at.bad("imu", e))?;
    Ok(m)
}

/// The GNSS PVT receiver of `[gnss]`; `rate_override` replaces its `rate_hz`.
pub(super) fn gnss_config(
    t: &GnssToml,
    at: &Located,
    rate_override: Option<f64>,
) -> anyhow::Result<GnssConfig> {
    let mut c = GnssConfig {
        rate_hz: at.in_range(
            "rate_hz",
            rate_override
                .or(t.rate_hz)
                .unwrap_or(super::DEFAULT_GNSS_RATE_HZ),
            RATE_HZ,
        )?,
        latency_s: at.in_range("latency_s", t.latency_s.unwrap_or(0.0), LATENCY_S)?,
        ..GnssConfig::default()
    };
    if let Some(n) = t.satellites {
        c.satellites = n;
    }
    if let Some(m) = t.elevation_mask_deg {
        c.elevation_mask_rad = m.to_radians();
    }
    if let Some(v) = t.velocity_sigma_m_s {
        c.velocity_sigma_m_s = at.non_negative("velocity_sigma_m_s", Some(v))?;
    }
    if let Some(s) = t.error_scale {
        let s = at.non_negative("error_scale", Some(s))?;
        for term in &mut c.terms {
            term.sigma_m *= s;
        }
    }
    let windows = |key: &str, w: &Option<Vec<[f64; 2]>>| -> anyhow::Result<Vec<(f64, f64)>> {
        w.iter()
            .flatten()
            .map(|&[a, b]| {
                if a.is_finite() && b.is_finite() && b >= a && a >= 0.0 {
                    Ok((a, b))
                } else {
                    Err(at.bad(
                        key,
                        format!("window [{a}, {b}] s is invalid: expected 0 ≤ start ≤ end"),
                    ))
                }
            })
            .collect()
    };
    c.outages = windows("outages_s", &t.outages_s)?;
    c.jamming = windows("jamming_s", &t.jamming_s)?;
    if let Some(rate) = t.multipath_bursts_per_s {
        c.bursts = Some(MultipathBursts {
            rate_per_s: at.non_negative("multipath_bursts_per_s", Some(rate))?,
            duration_s: at.positive(
                "multipath_burst_duration_s",
                t.multipath_burst_duration_s,
                5.0,
            )?,
            scale_m: at.positive("multipath_burst_scale_m", t.multipath_burst_scale_m, 5.0)?,
        });
    }
    for z in t.zone.iter().flatten() {
        let center =
            Lla::from_degrees(z.lat_deg, z.lon_deg, 0.0).map_err(|e| at.bad("lat_deg", e))?;
        let radius_m = at.positive("radius_m", Some(z.radius_m), 0.0)?;
        let street = z.street_azimuth_deg.map(|az| {
            (
                az.to_radians(),
                z.street_half_width_deg.unwrap_or(10.0).to_radians(),
                z.street_mask_deg.unwrap_or(15.0).to_radians(),
            )
        });
        c.zones.push(SkyZone {
            center,
            radius_m,
            mask_rad: z.mask_deg.to_radians(),
            street,
        });
    }
    for s in t.spoofing.iter().flatten() {
        if !s.start_s.is_finite() || !s.end_s.is_finite() || s.end_s < s.start_s {
            return Err(at.bad(
                "end_s",
                format!(
                    "spoofing ends at {} s before it starts at {} s",
                    s.end_s, s.start_s
                ),
            ));
        }
        c.spoofing.push(Spoofing {
            start_s: s.start_s,
            end_s: s.end_s,
            drift_m_s: s.drift_m_s,
            azimuth_rad: s.azimuth_deg.to_radians(),
        });
    }
    Ok(c)
}

/// The magnetometer of `[magnetometer]` and its output rate, Hz.
pub(super) fn mag_config(t: &MagToml, at: &Located) -> anyhow::Result<(MagConfig, f64)> {
    let model = match t.model.as_deref() {
        None => MagneticModel::Wmm2025,
        Some(name) => MagneticModel::ALL
            .into_iter()
            .find(|m| {
                m.name()
                    .replace('-', "")
                    .eq_ignore_ascii_case(&name.replace('-', ""))
            })
            .ok_or_else(|| {
                at.bad(
                    "model",
                    format!(
                        "unknown model `{name}`: expected WMM2025, WMM2020, WMMHR2025 or IGRF14"
                    ),
                )
            })?,
    };
    let mut c = MagConfig {
        model,
        decimal_year: t.decimal_year.unwrap_or(2026.0),
        noise_ut: at.non_negative("noise_ut", t.noise_ut)?,
        ..MagConfig::default()
    };
    if let Some(h) = t.hard_iron_ut {
        c.hard_iron_ut = nalgebra::Vector3::from(h);
    }
    if let Some(m) = t.soft_iron {
        c.soft_iron = nalgebra::Matrix3::from_fn(|i, j| m[i][j]);
    }
    for p in t.passing.iter().flatten() {
        c.disturbances.push(Disturbance::Passing {
            t_peak_s: p.t_peak_s,
            width_s: at.positive("width_s", Some(p.width_s), 0.0)?,
            peak_ned_ut: nalgebra::Vector3::from(p.peak_ned_ut),
        });
    }
    for m in t.motor.iter().flatten() {
        c.disturbances.push(Disturbance::Motor {
            start_s: m.start_s,
            end_s: m.end_s,
            field_b_ut: nalgebra::Vector3::from(m.field_b_ut),
            period_s: m.period_s,
        });
    }
    for a in t.attached.iter().flatten() {
        let end_s = a.end_s.unwrap_or(f64::INFINITY);
        if !a.start_s.is_finite() || end_s <= a.start_s {
            return Err(at.bad(
                "attached.end_s",
                format!(
                    "the magnet is removed at {end_s} s, not after it is attached at {} s",
                    a.start_s
                ),
            ));
        }
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !finite(&a.hard_iron_ut) || !a.soft_iron.iter().flatten().all(|r| finite(r)) {
            return Err(at.bad(
                "attached.hard_iron_ut",
                "hard_iron_ut and soft_iron must be finite",
            ));
        }
        c.disturbances.push(Disturbance::Attached {
            start_s: a.start_s,
            end_s,
            hard_iron_ut: nalgebra::Vector3::from(a.hard_iron_ut),
            soft_iron: a.soft_iron.map_or_else(nalgebra::Matrix3::identity, |m| {
                nalgebra::Matrix3::from_fn(|i, j| m[i][j])
            }),
        });
    }
    for d in t.dipole.iter().flatten() {
        let point = Lla::from_degrees(d.lat_deg, d.lon_deg, d.alt_m.unwrap_or(0.0))
            .map_err(|e| at.bad("dipole.lat_deg", e))?;
        if !d.moment_ned_a_m2.iter().all(|x| x.is_finite()) {
            return Err(at.bad("dipole.moment_ned_a_m2", "must be finite"));
        }
        c.disturbances.push(Disturbance::Dipole {
            at: point,
            moment_ned_a_m2: nalgebra::Vector3::from(d.moment_ned_a_m2),
        });
    }
    Ok((
        c,
        at.in_range("rate_hz", t.rate_hz.unwrap_or(50.0), RATE_HZ)?,
    ))
}

/// The aiding sensors of `[aiding]` and their output rate, Hz.
pub(super) fn aiding_config(t: &AidingToml, at: &Located) -> anyhow::Result<(AidingConfig, f64)> {
    use sextant::sim::aiding::{
        AirspeedConfig, BaroConfig, DvlConfig, GaussMarkov, OdometerConfig,
    };
    let mut c = AidingConfig::default();
    if t.odometer_noise_m_s.is_some()
        || t.odometer_scale_factor_ppm.is_some()
        || t.odometer_slip.is_some()
    {
        c.odometer = Some(OdometerConfig {
            scale_factor: t.odometer_scale_factor_ppm.unwrap_or(0.0) * 1e-6,
            noise_m_s: at.non_negative("odometer_noise_m_s", t.odometer_noise_m_s)?,
            slip: t
                .odometer_slip
                .iter()
                .flatten()
                .map(|&[a, b, s]| (a, b, s))
                .collect(),
        });
    }
    if t.airspeed_noise_m_s.is_some() || t.airspeed_wind_ned_m_s.is_some() {
        c.airspeed = Some(AirspeedConfig {
            wind_ned_m_s: nalgebra::Vector3::from(t.airspeed_wind_ned_m_s.unwrap_or_default()),
            gust: GaussMarkov {
                sigma: at.non_negative("airspeed_gust_sigma_m_s", t.airspeed_gust_sigma_m_s)?,
                tau_s: at.positive("airspeed_gust_tau_s", t.airspeed_gust_tau_s, 10.0)?,
            },
            scale_factor: 0.0,
            noise_m_s: at.non_negative("airspeed_noise_m_s", t.airspeed_noise_m_s)?,
        });
    }
    if t.dvl_noise_m_s.is_some() || t.dvl_scale_factor_ppm.is_some() {
        c.dvl = Some(DvlConfig {
            scale_factor: t.dvl_scale_factor_ppm.unwrap_or(0.0) * 1e-6,
            noise_m_s: at.non_negative("dvl_noise_m_s", t.dvl_noise_m_s)?,
        });
    }
    if t.baro_noise_m.is_some() || t.baro_bias_sigma_m.is_some() {
        c.baro = Some(BaroConfig {
            bias: GaussMarkov {
                sigma: at.non_negative("baro_bias_sigma_m", t.baro_bias_sigma_m)?,
                tau_s: at.positive("baro_bias_tau_s", t.baro_bias_tau_s, 600.0)?,
            },
            noise_m: at.non_negative("baro_noise_m", t.baro_noise_m)?,
        });
    }
    Ok((
        c,
        at.in_range("rate_hz", t.rate_hz.unwrap_or(10.0), RATE_HZ)?,
    ))
}

/// The dual-antenna heading receiver of `[dual_antenna]`.
pub(super) fn dual_config(d: &DualToml, at: &Located) -> anyhow::Result<DualAntennaConfig> {
    let dflt = DualAntennaConfig::default();
    Ok(DualAntennaConfig {
        baseline_b_m: d
            .baseline_m
            .map(nalgebra::Vector3::from)
            .unwrap_or(dflt.baseline_b_m),
        relative_position_error_m: d
            .relative_position_error_m
            .map_or(Ok(dflt.relative_position_error_m), |v| {
                at.non_negative("relative_position_error_m", Some(v))
            })?,
        rate_hz: at.in_range("rate_hz", d.rate_hz.unwrap_or(dflt.rate_hz), RATE_HZ)?,
        min_common_satellites: d
            .min_common_satellites
            .unwrap_or(dflt.min_common_satellites),
    })
}
