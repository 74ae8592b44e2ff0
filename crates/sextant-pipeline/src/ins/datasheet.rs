//! IMU noise from a datasheet: figures as unit strings (`0.0038deg/s/rtHz`, `0.23deg/rthr`,
//! `70ug/rtHz`, `10deg/h`, `2mg`), parsed by [`sextant::sensors::quantity::parse_quantity`] —
//! the parser of `sextant noise` — and the grades of primer Table 3.2.
//!
//! A noise density is the same quantity as a random walk (primer 3.1.2: 1 °/s/√Hz = 60 °/√h;
//! 1 g/√Hz = 9.80665·60 m/s/√h). Figures a datasheet does not give come from `imu_grade`
//! (consumer when only the noise is given: an unknown bias is taken as large, which keeps
//! the filter consistent, rather than small, which would make it over-confident).

use anyhow::{anyhow, bail, Context};
use sextant::fusion::ins::InsParams;
use sextant::sensors::quantity::{parse_quantity, Quantity};
use sextant::sensors::units::G0_M_S2;
use sextant::sim::imu_model::{ImuGrade, PRESET_BIAS_TAU_S};

const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

/// Datasheet figures, each a unit string (`None`: not given).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Datasheet {
    /// Gyro noise density or angle random walk.
    pub gyro_noise: Option<String>,
    /// Accelerometer noise density or velocity random walk.
    pub accel_noise: Option<String>,
    /// Gyro bias instability (an angular rate).
    pub gyro_bias_instability: Option<String>,
    /// Accelerometer bias instability (an acceleration).
    pub accel_bias_instability: Option<String>,
    /// Gyro turn-on bias, 1-σ (an angular rate).
    pub gyro_turn_on_bias: Option<String>,
    /// Accelerometer turn-on bias, 1-σ (an acceleration).
    pub accel_turn_on_bias: Option<String>,
}

impl Datasheet {
    /// Whether any figure is given.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }

    /// `other`'s figures where it has them, else these.
    pub fn overridden_by(&self, other: &Datasheet) -> Datasheet {
        let pick = |a: &Option<String>, b: &Option<String>| b.clone().or_else(|| a.clone());
        Datasheet {
            gyro_noise: pick(&self.gyro_noise, &other.gyro_noise),
            accel_noise: pick(&self.accel_noise, &other.accel_noise),
            gyro_bias_instability: pick(&self.gyro_bias_instability, &other.gyro_bias_instability),
            accel_bias_instability: pick(
                &self.accel_bias_instability,
                &other.accel_bias_instability,
            ),
            gyro_turn_on_bias: pick(&self.gyro_turn_on_bias, &other.gyro_turn_on_bias),
            accel_turn_on_bias: pick(&self.accel_turn_on_bias, &other.accel_turn_on_bias),
        }
    }

    /// Sets the filter's noise keys from the figures given.
    ///
    /// # Errors
    /// A figure that does not parse or is of the wrong kind, named with its key.
    pub fn apply(&self, p: &mut InsParams) -> anyhow::Result<()> {
        if let Some(t) = &self.gyro_noise {
            p.gyro_arw_deg_per_sqrt_hr = match parse("gyro_noise", t)? {
                Quantity::GyroDensity(d) => d.si() * DEG_PER_RAD * 60.0,
                q => bail!(wrong("gyro_noise", t, &q, "a gyro noise density or ARW")),
            };
        }
        if let Some(t) = &self.accel_noise {
            p.accel_vrw_m_s_per_sqrt_hr = match parse("accel_noise", t)? {
                Quantity::AccelDensity(d) => d.si() * 60.0,
                q => bail!(wrong("accel_noise", t, &q, "an accel noise density or VRW")),
            };
        }
        let rate = |key: &str, t: &Option<String>| -> anyhow::Result<Option<f64>> {
            t.as_deref()
                .map(|t| match parse(key, t)? {
                    Quantity::AngularRate { rad_s } => Ok(rad_s * DEG_PER_RAD * 3600.0),
                    q => Err(wrong(key, t, &q, "an angular rate (e.g. 10deg/h)")),
                })
                .transpose()
        };
        let accel = |key: &str, t: &Option<String>| -> anyhow::Result<Option<f64>> {
            t.as_deref()
                .map(|t| match parse(key, t)? {
                    Quantity::Acceleration { m_s2 } => Ok(m_s2 / G0_M_S2 * 1e3),
                    q => Err(wrong(key, t, &q, "an acceleration (e.g. 2mg)")),
                })
                .transpose()
        };
        if let Some(v) = rate("gyro_bias_instability", &self.gyro_bias_instability)? {
            p.gyro_bias_instability_deg_per_hr = v;
        }
        if let Some(v) = rate("gyro_turn_on_bias", &self.gyro_turn_on_bias)? {
            p.gyro_bias_init_deg_per_hr = v;
        }
        if let Some(v) = accel("accel_bias_instability", &self.accel_bias_instability)? {
            p.accel_bias_instability_mg = v;
        }
        if let Some(v) = accel("accel_turn_on_bias", &self.accel_turn_on_bias)? {
            p.accel_bias_init_mg = v;
        }
        Ok(())
    }
}

fn parse(key: &str, text: &str) -> anyhow::Result<Quantity> {
    parse_quantity(text).with_context(|| format!("`{key}` = \"{text}\""))
}

fn wrong(key: &str, text: &str, q: &Quantity, expected: &str) -> anyhow::Error {
    anyhow!(
        "`{key}` = \"{text}\" is a {}, expected {expected}",
        q.kind_name()
    )
}

/// The grade named `name` (`consumer`, `industrial`, `tactical`, `navigation`).
///
/// # Errors
/// An unknown name, with the accepted ones.
pub fn grade(name: &str) -> anyhow::Result<ImuGrade> {
    ImuGrade::from_name(name).ok_or_else(|| {
        anyhow!("IMU grade \"{name}\": expected consumer, industrial, tactical or navigation")
    })
}

/// Primer Table 3.2's figures for `g`: ARW, VRW, and its bias as both the turn-on bias and
/// the Gauss–Markov bias instability (τ = 100 s, as `sextant::sim`'s presets).
pub fn apply_grade(g: ImuGrade, p: &mut InsParams) {
    let (acc_bias_mg, vrw, gyro_bias_deg_h, arw) = g.table_3_2();
    p.gyro_arw_deg_per_sqrt_hr = arw;
    p.accel_vrw_m_s_per_sqrt_hr = vrw;
    p.gyro_bias_instability_deg_per_hr = gyro_bias_deg_h;
    p.gyro_bias_init_deg_per_hr = gyro_bias_deg_h;
    p.gyro_bias_corr_time_s = PRESET_BIAS_TAU_S;
    p.accel_bias_instability_mg = acc_bias_mg;
    p.accel_bias_init_mg = acc_bias_mg;
    p.accel_bias_corr_time_s = PRESET_BIAS_TAU_S;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn datasheet_strings_become_the_filter_units() {
        let d = Datasheet {
            gyro_noise: Some("0.0038deg/s/rtHz".into()),
            accel_noise: Some("70ug/rtHz".into()),
            gyro_turn_on_bias: Some("300deg/h".into()),
            accel_bias_instability: Some("0.1mg".into()),
            ..Datasheet::default()
        };
        let mut p = InsParams::default();
        d.apply(&mut p).unwrap();
        // 0.0038 °/s/√Hz · 60 = 0.228 °/√h; 70 µg/√Hz = 70e-6 · 9.80665 · 60 m/s/√h.
        assert!((p.gyro_arw_deg_per_sqrt_hr - 0.228).abs() < 1e-9);
        assert!((p.accel_vrw_m_s_per_sqrt_hr - 70e-6 * 9.80665 * 60.0).abs() < 1e-9);
        assert!((p.gyro_bias_init_deg_per_hr - 300.0).abs() < 1e-9);
        assert!((p.accel_bias_instability_mg - 0.1).abs() < 1e-9);
        // The ARW form gives the same.
        let mut q = InsParams::default();
        Datasheet {
            gyro_noise: Some("0.228deg/rthr".into()),
            ..Datasheet::default()
        }
        .apply(&mut q)
        .unwrap();
        assert!((q.gyro_arw_deg_per_sqrt_hr - 0.228).abs() < 1e-9);
        let e = Datasheet {
            gyro_noise: Some("70ug/rtHz".into()),
            ..Datasheet::default()
        }
        .apply(&mut q)
        .unwrap_err();
        assert!(format!("{e:#}").contains("gyro_noise"), "{e:#}");
    }

    #[test]
    fn grades_are_table_3_2() {
        let mut p = InsParams::default();
        apply_grade(grade("Consumer").unwrap(), &mut p);
        assert_eq!(p.gyro_arw_deg_per_sqrt_hr, 2.0);
        assert_eq!(p.gyro_bias_init_deg_per_hr, 100.0);
        assert_eq!(p.accel_bias_init_mg, 10.0);
        assert!(grade("hobby").is_err());
    }
}
