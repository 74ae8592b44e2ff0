//! `sextant spp --obs ROVER.obs --nav NAV [--base BASE.obs --base-pos X,Y,Z] -o pos.csv`
//! (`--obs log.ubx` without `--nav`: a u-blox log and its own ephemerides):
//! single-point positioning (or DGPS with a base station) of every epoch of a RINEX
//! observation file, written as CSV with DOP, 1-σ and RAIM columns. The run is
//! `sextant_pipeline::spp`; this module turns the arguments into its configuration, writes the
//! rows and NMEA sentences, and reports on standard error.
//!
//! Epochs without a fix are written with `fix` = 0 and NaN positions, and counted by reason on
//! standard error.

use std::io::Write as _;
use std::path::PathBuf;

use super::plot::draw_figure;
use anyhow::bail;
use sextant_pipeline::atomic::{self, Outputs};
use sextant_pipeline::report::spp::SppCollector;
use sextant_pipeline::spp::{
    self, BaseStation, GpsTime, Spp, SppConfig, SppSummary, DEFAULT_CONSTELLATIONS,
    DEFAULT_ELEVATION_MASK_DEG, DEFAULT_MAX_GDOP, DEFAULT_RAIM_PFA, SOLUTION_COLUMNS,
};

/// Ionosphere handling.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Iono {
    /// Broadcast Klobuchar model on single-frequency pseudoranges.
    Klobuchar,
    /// Dual-frequency ionosphere-free combination.
    Iflc,
    /// No ionosphere correction.
    Off,
}

impl From<spp::Iono> for Iono {
    fn from(iono: spp::Iono) -> Self {
        match iono {
            spp::Iono::Klobuchar => Iono::Klobuchar,
            spp::Iono::Iflc => Iono::Iflc,
            spp::Iono::Off => Iono::Off,
        }
    }
}

impl From<Iono> for spp::Iono {
    fn from(iono: Iono) -> Self {
        match iono {
            Iono::Klobuchar => spp::Iono::Klobuchar,
            Iono::Iflc => spp::Iono::Iflc,
            Iono::Off => spp::Iono::Off,
        }
    }
}

/// Arguments of `sextant spp`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Rover RINEX observation file (2.10/2.11 or 3.0x; gzip accepted) or u-blox UBX log
    /// (RXM-RAWX).
    #[arg(long)]
    pub obs: PathBuf,
    /// RINEX navigation file(s) (repeat the option or separate with commas); without one, the
    /// ephemerides of the UBX log's RXM-SFRBX.
    #[arg(long, value_delimiter = ',')]
    pub nav: Vec<PathBuf>,
    /// Constellations to use, as RINEX letters (G GPS, R GLONASS, E Galileo, C BeiDou, J QZSS,
    /// I IRNSS).
    #[arg(long, value_delimiter = ',', default_value = DEFAULT_CONSTELLATIONS)]
    pub constellations: Vec<char>,
    /// Base-station observation file for DGPS.
    #[arg(long, requires = "base_pos")]
    pub base: Option<PathBuf>,
    /// Known base position, ECEF metres "X,Y,Z".
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        requires = "base"
    )]
    pub base_pos: Option<Vec<f64>>,
    /// Elevation mask, degrees.
    #[arg(long, default_value_t = DEFAULT_ELEVATION_MASK_DEG)]
    pub elevation_mask_deg: f64,
    /// Ionosphere correction.
    #[arg(long, value_enum, default_value_t = Iono::from(spp::Iono::default()))]
    pub iono: Iono,
    /// Switch the Saastamoinen troposphere off.
    #[arg(long)]
    pub no_tropo: bool,
    /// Switch RAIM fault detection and exclusion off.
    #[arg(long)]
    pub no_raim: bool,
    /// RAIM false-alarm probability.
    #[arg(long, default_value_t = DEFAULT_RAIM_PFA)]
    pub raim_pfa: f64,
    /// Reject fixes with a larger GDOP.
    #[arg(long, default_value_t = DEFAULT_MAX_GDOP)]
    pub max_gdop: f64,
    /// Carrier-smooth the pseudoranges (Hatch filter) over this many epochs; 0 = off.
    /// Default: off for SPP (as RTKLIB); for DGPS (`--base`) 100 s worth of epochs (from the
    /// header INTERVAL, else 10 epochs), applied to base and rover alike.
    #[arg(long)]
    pub smooth_window: Option<usize>,
    /// Also write NMEA 0183 GGA, RMC, GSA and GSV sentences to this file.
    #[arg(long)]
    pub nmea: Option<PathBuf>,
    /// Output CSV file.
    #[arg(short = 'o', long)]
    pub output: PathBuf,
    /// Also write the run's self-contained HTML report (ENU scatter with 50/95 % circles,
    /// DOPs, satellites used, residuals per satellite) here.
    #[arg(long, value_name = "REPORT.html")]
    pub html: Option<PathBuf>,
    /// Print the run's summary (epochs, fixes, epochs without a fix by reason) as JSON on
    /// standard output instead of the text on standard error.
    #[arg(long)]
    pub json: bool,
    /// Print no summary on standard error (errors and notes still are).
    #[arg(long)]
    pub quiet: bool,
    /// Draw the fixes' east/north scatter, the DOPs and the satellite count to this .png or
    /// .svg file.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
}

/// Prints a note of the run on standard error.
fn note(text: String) {
    eprintln!("note: {text}");
}

/// Runs `sextant spp`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let constellations = spp::constellations_from_letters(&args.constellations, &mut note)?;
    let base = match (&args.base, args.base_pos.as_deref()) {
        (Some(obs), Some(&[x, y, z])) if x.is_finite() && y.is_finite() && z.is_finite() => {
            Some(BaseStation {
                obs: obs.clone(),
                position_ecef_m: [x, y, z],
            })
        }
        (_, Some(other)) => {
            bail!("--base-pos needs three finite ECEF coordinates X,Y,Z in metres; got {other:?}")
        }
        _ => None,
    };
    let config = SppConfig {
        obs: args.obs.clone(),
        nav: args.nav.clone(),
        constellations,
        base,
        elevation_mask_deg: args.elevation_mask_deg,
        iono: args.iono.into(),
        troposphere: !args.no_tropo,
        raim: !args.no_raim,
        raim_pfa: args.raim_pfa,
        max_gdop: args.max_gdop,
        smooth_window: args.smooth_window,
    };
    let mut outputs = vec![args.output.as_path()];
    outputs.extend(args.nmea.as_deref());
    atomic::refuse_overwriting(&config.inputs(), &outputs)?;
    let mut run = Spp::open(&config, &mut note)?;
    let mut files = Outputs::new();
    let mut out = files.csv(&args.output, &SOLUTION_COLUMNS)?;
    let mut nmea = match &args.nmea {
        Some(path) => Some(std::io::BufWriter::new(files.file(path)?)),
        None => None,
    };
    let mut progress = Progress::new(&args.obs);
    let mut n = 0;
    let mut html = args.html.as_ref().map(|_| SppCollector::default());
    while let Some(epoch) = run.next_epoch()? {
        n += 1;
        if let Some(h) = html.as_mut() {
            h.push(&epoch);
        }
        progress.tick(n, &epoch.time);
        let row = epoch.row();
        out.write_row(&row.values)?;
        if let Some(w) = nmea.as_mut() {
            w.write_all(epoch.nmea_sentences()?.as_bytes())?;
        }
    }
    progress.finish();
    out.flush()?;
    if let Some(w) = nmea.as_mut() {
        w.flush()?;
    }
    if let (Some(h), Some(path)) = (&html, &args.html) {
        h.document(&args.obs.display().to_string())?.write(path)?;
    }
    files.commit()?;
    let summary = run.summary();
    if let Some(path) = &args.plot {
        draw_figure(path, &spp::plot::figure(&args.output)?)?;
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&summary_json(&summary, args))?
        );
    } else if !args.quiet {
        eprintln!(
            "{} of {} epochs with a fix written to {}",
            summary.n_fix,
            summary.n_epochs,
            args.output.display()
        );
        for (reason, count, first) in &summary.failures {
            eprintln!("no fix at {count} epoch(s): {reason}; first: {first}");
        }
        for msg in &summary.skipped {
            eprintln!("note: {msg}");
        }
    }
    Ok(())
}

/// The summary of `--json`.
fn summary_json(summary: &SppSummary, args: &Args) -> serde_json::Value {
    serde_json::json!({
        "output": args.output.display().to_string(),
        "epochs": summary.n_epochs,
        "fixes": summary.n_fix,
        "no_fix": summary.failures.iter().map(|(reason, epochs, first)| serde_json::json!({
            "reason": reason,
            "epochs": epochs,
            "first": first,
        })).collect::<Vec<_>>(),
        "skipped": summary.skipped,
    })
}

/// A one-line progress display on standard error (only when it is a terminal): epochs done,
/// epoch time and processing rate, refreshed at most every 0.2 s.
struct Progress {
    enabled: bool,
    start: std::time::Instant,
    last: std::time::Instant,
    name: String,
}

impl Progress {
    fn new(path: &std::path::Path) -> Self {
        use std::io::IsTerminal;
        let now = std::time::Instant::now();
        Self {
            enabled: std::io::stderr().is_terminal(),
            start: now,
            last: now,
            name: path
                .file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
        }
    }

    fn tick(&mut self, n: usize, t: &GpsTime) {
        if !self.enabled || self.last.elapsed().as_secs_f64() < 0.2 {
            return;
        }
        self.last = std::time::Instant::now();
        let rate = n as f64 / self.start.elapsed().as_secs_f64().max(1e-9);
        eprint!(
            "\r{}: {n} epochs, at {} GPST ({rate:.0} epochs/s)   ",
            self.name,
            t.to_calendar()
        );
    }

    fn finish(&self) {
        if self.enabled && self.start.elapsed().as_secs_f64() >= 0.2 {
            eprintln!();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data(name: &str) -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../sextant-io/tests/data")
            .join(name)
    }

    #[test]
    fn end_to_end_csv_and_nmea() {
        let dir = std::env::temp_dir().join(format!("sextant-spp-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let args = Args {
            obs: data("07590920.05o"),
            nav: vec![data("07590920.05n")],
            constellations: vec!['G'],
            base: None,
            base_pos: None,
            elevation_mask_deg: 15.0,
            iono: Iono::Klobuchar,
            no_tropo: false,
            no_raim: false,
            raim_pfa: 1e-3,
            max_gdop: 30.0,
            smooth_window: None,
            nmea: Some(dir.join("out.nmea")),
            output: dir.join("out.csv"),
            html: None,
            json: false,
            quiet: false,
            plot: Some(dir.join("out.svg")),
        };
        run(&args).unwrap();
        let csv = std::fs::read_to_string(dir.join("out.csv")).unwrap();
        let mut lines = csv.lines();
        assert_eq!(lines.next().unwrap(), SOLUTION_COLUMNS.join(","));
        let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
        assert_eq!(rows.len(), 120);
        // 2005-04-02 00:00:00 GPST = 2005-04-01 23:59:47 UTC (13 leap seconds), since 1970.
        assert_eq!(rows[0][0].parse::<f64>().unwrap(), 1_112_400_000.0);
        assert_eq!(rows[0][3].parse::<f64>().unwrap(), 1_112_399_987.0);
        assert_eq!(rows[0][24], "1.0");
        // RTKLIB's first fix: -3976219.2244 3382373.3920 3652513.1662.
        let x: f64 = rows[0][4].parse().unwrap();
        assert!((x + 3976219.2244).abs() < 1e-3, "{x}");
        // The last five epochs have GDOP > 30: fix 0, NaN position.
        assert!(rows[115..].iter().all(|r| r[24] == "0.0" && r[4] == "NaN"));
        let nmea = std::fs::read_to_string(dir.join("out.nmea")).unwrap();
        assert!(nmea.starts_with("$GPGGA,235947.00,3509.65248"), "{nmea}");
        assert!(
            nmea.lines().next().unwrap().contains(",N,13936.8297"),
            "{nmea}"
        );
        assert!(nmea.lines().next().unwrap().contains(",E,1,07,"), "{nmea}");
        assert_eq!(nmea.matches("GGA").count(), 120);
        // The plot: the scatter of the 115 fixes, DOPs and satellites.
        let svg = std::fs::read_to_string(dir.join("out.svg")).unwrap();
        assert!(svg.contains("115 fixes") && svg.contains("HDOP"), "{svg}");
        let json = summary_json(
            &SppSummary {
                n_epochs: 120,
                n_fix: 115,
                failures: vec![("GDOP 31 > 30".into(), 5, "epoch 116".into())],
                skipped: vec![],
            },
            &args,
        );
        assert_eq!(json["fixes"], 115);
        assert_eq!(json["no_fix"][0]["epochs"], 5);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
