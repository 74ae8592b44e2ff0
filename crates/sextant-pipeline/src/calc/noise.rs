//! Sensor noise unit conversions: noise density, random walk, PSD and σ at a sample rate, and
//! the random-walk drift after a time (primer section 3.1.2, Appendix A.2). Inputs are text
//! with units, parsed generously by the core (`rtHz`, `√Hz`, `sqrt(Hz)`; `h`, `hr`; `°`,
//! `deg`; `µg`, `ug`; `dps`).

use anyhow::{anyhow, Context};
use sextant::sensors::noise::{
    Accel, AccelNoiseDensity, AccelSigma, Gyro, GyroNoiseDensity, GyroSigma, NoiseDensity,
    RandomWalkDrift, Sensor, SigmaAtRate,
};
use sextant::sensors::quantity::{parse_quantity, Quantity, ACCEPTED_KINDS};

/// What to convert: exactly one of the five inputs (each text with its unit), and optionally
/// a sample rate and an integration time. The input's name (`density`, `arw`, ...) appears in
/// the report and in errors as `--density`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct NoiseQuery {
    /// Noise density, gyroscope or accelerometer by its unit (0.01deg/s/rtHz, 80ug/rtHz).
    pub density: Option<String>,
    /// Angle random walk (0.03deg/rthr).
    pub arw: Option<String>,
    /// Velocity random walk (0.05m/s/rthr).
    pub vrw: Option<String>,
    /// Noise σ at `rate`: an angular rate (0.1deg/s) or an acceleration (2mg).
    pub sigma: Option<String>,
    /// Power spectral density (1e-4(deg/s)^2/Hz, 6400ug^2/Hz).
    pub psd: Option<String>,
    /// Sample rate in Hz (100 or 100Hz).
    pub rate: Option<String>,
    /// Integration time in s (100, 100s, 1h).
    pub time: Option<String>,
}

/// One output value: JSON key (unit in the name), text label, value, display unit.
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseRow {
    /// Machine-readable key, the unit in its name (`arw_deg_per_sqrt_hr`).
    pub key: &'static str,
    /// Human label (`angle random walk`).
    pub label: &'static str,
    /// The value in `unit`.
    pub value: f64,
    /// Display unit (`°/√h`).
    pub unit: &'static str,
}

/// The computed conversions.
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseReport {
    /// `gyroscope` or `accelerometer`, from the input's unit.
    pub sensor: &'static str,
    /// The input as given, e.g. `--density 0.01deg/s/rtHz`.
    pub input: String,
    /// The sample rate, Hz, when given.
    pub rate_hz: Option<f64>,
    /// The integration time, s, when given.
    pub time_s: Option<f64>,
    /// Every equivalent value; σ rows with a rate, drift rows with a time.
    pub rows: Vec<NoiseRow>,
}

impl NoiseReport {
    /// The value of the row with `key`, if present.
    pub fn value(&self, key: &str) -> Option<f64> {
        self.rows.iter().find(|r| r.key == key).map(|r| r.value)
    }
}

/// σ at `--rate` and drift after `--time`, when given.
type SigmaAndDrift<S> = (Option<SigmaAtRate<S>>, Option<RandomWalkDrift<S>>);

/// The density the input reduces to.
enum Density {
    Gyro(GyroNoiseDensity),
    Accel(AccelNoiseDensity),
}

fn parse(flag: &str, text: &str) -> anyhow::Result<Quantity> {
    parse_quantity(text).with_context(|| format!("--{flag} '{text}'"))
}

fn wrong_kind(flag: &str, text: &str, q: &Quantity, expected: &str) -> anyhow::Error {
    anyhow!(
        "--{flag} '{text}' is {} {}, expected {expected}; accepted kinds: {ACCEPTED_KINDS}",
        article(q.kind_name()),
        q.kind_name()
    )
}

fn article(word: &str) -> &'static str {
    if word.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    }
}

/// A plain number in `unit_name`, or a quantity of the kind `pick` accepts.
fn parse_scalar(
    flag: &str,
    text: &str,
    pick: fn(&Quantity) -> Option<f64>,
    expected: &str,
) -> anyhow::Result<f64> {
    if let Ok(v) = text.trim().parse::<f64>() {
        return Ok(v);
    }
    let q = parse(flag, text)?;
    pick(&q).ok_or_else(|| wrong_kind(flag, text, &q, expected))
}

/// Converts a noise specification (primer section 3.1.2, Appendix A.2): the density it reduces
/// to (σ = ND·√rate, eq. A.5, inverted for a σ input), σ at the rate and the random-walk
/// drift after the time (σ = RW·√t, eq. A.7) when given.
pub fn compute(query: &NoiseQuery) -> anyhow::Result<NoiseReport> {
    let args = query;
    let rate_hz = args
        .rate
        .as_deref()
        .map(|t| {
            parse_scalar(
                "rate",
                t,
                |q| match q {
                    Quantity::Frequency { hz } => Some(*hz),
                    _ => None,
                },
                "a sample rate in Hz",
            )
        })
        .transpose()?;
    let time_s = args
        .time
        .as_deref()
        .map(|t| {
            parse_scalar(
                "time",
                t,
                |q| match q {
                    Quantity::Time { s } => Some(*s),
                    _ => None,
                },
                "a time (plain seconds, or with s, min, h)",
            )
        })
        .transpose()?;

    let (flag, text) = [
        ("density", &args.density),
        ("arw", &args.arw),
        ("vrw", &args.vrw),
        ("sigma", &args.sigma),
        ("psd", &args.psd),
    ]
    .into_iter()
    .find_map(|(flag, v)| v.as_deref().map(|t| (flag, t)))
    .ok_or_else(|| anyhow!("give one of --density, --arw, --vrw, --sigma or --psd"))?;

    let q = parse(flag, text)?;
    let density = match (flag, q) {
        ("density" | "arw", Quantity::GyroDensity(d)) => Density::Gyro(d),
        ("density" | "vrw", Quantity::AccelDensity(d)) => Density::Accel(d),
        ("psd", Quantity::GyroPsd(p)) => Density::Gyro(p.density()),
        ("psd", Quantity::AccelPsd(p)) => Density::Accel(p.density()),
        ("sigma", Quantity::AngularRate { rad_s }) => {
            let rate = rate_hz.ok_or_else(|| anyhow!("--sigma needs --rate"))?;
            let sigma =
                GyroSigma::from_rad_s(rad_s, rate).with_context(|| format!("--sigma '{text}'"))?;
            Density::Gyro(sigma.density())
        }
        ("sigma", Quantity::Acceleration { m_s2 }) => {
            let rate = rate_hz.ok_or_else(|| anyhow!("--sigma needs --rate"))?;
            let sigma =
                AccelSigma::from_m_s2(m_s2, rate).with_context(|| format!("--sigma '{text}'"))?;
            Density::Accel(sigma.density())
        }
        (_, q) => {
            let expected = match flag {
                "density" => "a noise density (e.g. 0.01deg/s/rtHz or 80ug/rtHz)",
                "arw" => "an angle random walk (e.g. 0.03deg/rthr)",
                "vrw" => "a velocity random walk (e.g. 0.05m/s/rthr)",
                "sigma" => "an angular rate or an acceleration (e.g. 0.1deg/s, 2mg)",
                _ => "a PSD (e.g. 1e-4(deg/s)^2/Hz)",
            };
            return Err(wrong_kind(flag, text, &q, expected));
        }
    };

    let rows = match density {
        Density::Gyro(d) => gyro_rows(d, rate_hz, time_s)?,
        Density::Accel(d) => accel_rows(d, rate_hz, time_s)?,
    };
    Ok(NoiseReport {
        sensor: match density {
            Density::Gyro(_) => Gyro::NAME,
            Density::Accel(_) => Accel::NAME,
        },
        input: format!("--{flag} {text}"),
        rate_hz,
        time_s,
        rows,
    })
}

fn row(key: &'static str, label: &'static str, value: f64, unit: &'static str) -> NoiseRow {
    NoiseRow {
        key,
        label,
        value,
        unit,
    }
}

fn sigma_and_drift<S: Sensor>(
    d: NoiseDensity<S>,
    rate_hz: Option<f64>,
    time_s: Option<f64>,
) -> anyhow::Result<SigmaAndDrift<S>> {
    let sigma = rate_hz
        .map(|r| d.sigma_at(r))
        .transpose()
        .context("--rate")?;
    let drift = time_s
        .map(|t| d.drift_after(t))
        .transpose()
        .context("--time")?;
    Ok((sigma, drift))
}

fn gyro_rows(
    d: GyroNoiseDensity,
    rate_hz: Option<f64>,
    time_s: Option<f64>,
) -> anyhow::Result<Vec<NoiseRow>> {
    let (sigma, drift) = sigma_and_drift(d, rate_hz, time_s)?;
    let psd = d.psd();
    let mut rows = vec![
        row(
            "arw_deg_per_sqrt_hr",
            "angle random walk",
            d.deg_per_sqrt_hr(),
            "°/√h",
        ),
        row(
            "arw_deg_per_sqrt_s",
            "angle random walk",
            d.deg_per_sqrt_s(),
            "°/√s",
        ),
        row(
            "arw_rad_per_sqrt_s",
            "angle random walk",
            d.rad_per_sqrt_s(),
            "rad/√s",
        ),
        row(
            "density_deg_per_s_per_sqrt_hz",
            "noise density",
            d.deg_per_s_per_sqrt_hz(),
            "°/s/√Hz",
        ),
        row(
            "density_deg_per_hr_per_sqrt_hz",
            "noise density",
            d.deg_per_hr_per_sqrt_hz(),
            "°/h/√Hz",
        ),
        row(
            "psd_deg2_s2_per_hz",
            "PSD",
            psd.deg2_s2_per_hz(),
            "(°/s)²/Hz",
        ),
        row(
            "psd_rad2_s2_per_hz",
            "PSD",
            psd.rad2_s2_per_hz(),
            "(rad/s)²/Hz",
        ),
    ];
    if let Some(s) = sigma {
        rows.push(row("sigma_deg_s", "σ at rate", s.deg_s(), "°/s"));
        rows.push(row("sigma_rad_s", "σ at rate", s.rad_s(), "rad/s"));
        rows.push(row("sigma_deg_hr", "σ at rate", s.deg_hr(), "°/h"));
    }
    if let Some(t) = drift {
        rows.push(row("drift_deg", "angle drift σ", t.deg(), "°"));
        rows.push(row("drift_rad", "angle drift σ", t.rad(), "rad"));
    }
    Ok(rows)
}

fn accel_rows(
    d: AccelNoiseDensity,
    rate_hz: Option<f64>,
    time_s: Option<f64>,
) -> anyhow::Result<Vec<NoiseRow>> {
    let (sigma, drift) = sigma_and_drift(d, rate_hz, time_s)?;
    let psd = d.psd();
    let mut rows = vec![
        row(
            "vrw_m_s_per_sqrt_hr",
            "velocity random walk",
            d.m_s_per_sqrt_hr(),
            "m/s/√h",
        ),
        row(
            "vrw_m_s_per_sqrt_s",
            "velocity random walk",
            d.m_s_per_sqrt_s(),
            "m/s/√s",
        ),
        row(
            "density_m_s2_per_sqrt_hz",
            "noise density",
            d.m_s2_per_sqrt_hz(),
            "m/s²/√Hz",
        ),
        row(
            "density_mg_per_sqrt_hz",
            "noise density",
            d.mg_per_sqrt_hz(),
            "mg/√Hz",
        ),
        row(
            "density_ug_per_sqrt_hz",
            "noise density",
            d.ug_per_sqrt_hz(),
            "µg/√Hz",
        ),
        row("psd_ug2_per_hz", "PSD", psd.ug2_per_hz(), "µg²/Hz"),
        row("psd_m2_s4_per_hz", "PSD", psd.m2_s4_per_hz(), "(m/s²)²/Hz"),
    ];
    if let Some(s) = sigma {
        rows.push(row("sigma_m_s2", "σ at rate", s.m_s2(), "m/s²"));
        rows.push(row("sigma_mg", "σ at rate", s.mg(), "mg"));
        rows.push(row("sigma_ug", "σ at rate", s.ug(), "µg"));
    }
    if let Some(t) = drift {
        rows.push(row("drift_m_s", "velocity drift σ", t.m_s(), "m/s"));
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(flag: &str, value: &str) -> NoiseQuery {
        let mut a = NoiseQuery::default();
        let v = Some(value.to_string());
        match flag {
            "density" => a.density = v,
            "arw" => a.arw = v,
            "vrw" => a.vrw = v,
            "sigma" => a.sigma = v,
            "psd" => a.psd = v,
            _ => unreachable!(),
        }
        a
    }

    fn value(report: &NoiseReport, key: &str) -> f64 {
        report.value(key).unwrap()
    }

    #[test]
    fn appendix_a2_density_example() {
        let mut a = args("density", "0.01deg/s/rtHz");
        a.rate = Some("100".into());
        let r = compute(&a).unwrap();
        assert!((value(&r, "sigma_deg_s") - 0.1).abs() < 1e-12);
        assert!((value(&r, "arw_deg_per_sqrt_s") - 0.01).abs() < 1e-12);
        assert!((value(&r, "arw_deg_per_sqrt_hr") - 0.6).abs() < 1e-12);
        assert_eq!(r.sensor, "gyroscope");
        assert_eq!(r.input, "--density 0.01deg/s/rtHz");
    }

    #[test]
    fn appendix_a2_random_walk_example() {
        let mut a = args("arw", "0.03deg/rthr");
        a.time = Some("100".into());
        let r = compute(&a).unwrap();
        assert!((value(&r, "drift_deg") - 0.005).abs() < 1e-12);
        a.time = Some("100s".into());
        assert_eq!(compute(&a).unwrap(), r);
    }

    #[test]
    fn sigma_to_density_and_accel_cases() {
        let mut a = args("sigma", "0.1deg/s");
        a.rate = Some("100Hz".into());
        let r = compute(&a).unwrap();
        assert!((value(&r, "density_deg_per_s_per_sqrt_hz") - 0.01).abs() < 1e-12);

        let mut a = args("density", "80ug/rtHz");
        a.rate = Some("200".into());
        let r = compute(&a).unwrap();
        assert_eq!(r.sensor, "accelerometer");
        assert!((value(&r, "sigma_ug") - 80.0 * 200f64.sqrt()).abs() < 1e-9);

        let mut a = args("vrw", "0.05m/s/rthr");
        a.time = Some("1min".into());
        let r = compute(&a).unwrap();
        assert!((value(&r, "drift_m_s") - 0.05 / 60.0 * 60f64.sqrt()).abs() < 1e-12);
        assert_eq!(r.time_s, Some(60.0));
    }

    #[test]
    fn bad_input_names_the_token() {
        let msg = format!(
            "{:#}",
            compute(&args("density", "0.01deg/s/rtHzz")).unwrap_err()
        );
        assert!(msg.contains("--density '0.01deg/s/rtHzz'"), "{msg}");
        assert!(msg.contains("unknown unit 'rthzz'"), "{msg}");
        let msg = format!("{:#}", compute(&args("arw", "80ug/rtHz")).unwrap_err());
        assert!(
            msg.contains("--arw '80ug/rtHz' is an accel noise density"),
            "{msg}"
        );
        let msg = format!("{:#}", compute(&args("sigma", "0.1deg/s")).unwrap_err());
        assert!(msg.contains("--rate"), "{msg}");
        let mut a = args("density", "0.01deg/s/rtHz");
        a.rate = Some("0".into());
        let msg = format!("{:#}", compute(&a).unwrap_err());
        assert!(msg.contains("sample rate must be"), "{msg}");
        a.rate = Some("fast".into());
        let msg = format!("{:#}", compute(&a).unwrap_err());
        assert!(msg.contains("--rate 'fast'"), "{msg}");
        a.rate = Some("3deg".into());
        let msg = format!("{:#}", compute(&a).unwrap_err());
        assert!(msg.contains("--rate '3deg' is an angle"), "{msg}");
    }
}
