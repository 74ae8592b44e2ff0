//! `sextant rtk --rover OBS --base OBS --base-pos X,Y,Z --nav NAV -o pos.csv`: carrier-phase
//! relative positioning of a rover against a base station (RTK over recorded files, PPK with
//! `--combined`), written as the `spp` CSV plus fix quality, ratio and baseline columns, and
//! optionally as RTKLIB `.pos`. The run is `sextant_pipeline::rtk`; this module turns the
//! arguments into its configuration, writes the rows and reports on standard error.

use std::io::Write as _;
use std::path::PathBuf;

use anyhow::bail;
use sextant_io::export::rtklib_pos::{write_header, write_record};
use sextant_pipeline::atomic::{self, Outputs};
use sextant_pipeline::rtk::{
    rtk_columns, Rtk, RtkConfig, RtkEpoch, RtkMode, RtkSummary, DEFAULT_CODE_CORRELATION_S,
    DEFAULT_CODE_PHASE_RATIO, DEFAULT_FIX_VALIDATION_PROBABILITY, DEFAULT_FREQUENCIES,
    DEFAULT_MIN_LOCK_EPOCHS, DEFAULT_RATIO_THRESHOLD, DEFAULT_RTK_CONSTELLATIONS, HEADING_COLUMNS,
};
use sextant_pipeline::spp::{self, DEFAULT_ELEVATION_MASK_DEG};

/// Rover and base dynamics.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Moving rover, fixed base of known position.
    Kinematic,
    /// Both antennas fixed: one rover position.
    Static,
    /// Both antennas moving: the base position is its own single-point fix at each epoch.
    MovingBase,
}

impl From<Mode> for RtkMode {
    fn from(m: Mode) -> Self {
        match m {
            Mode::Kinematic => RtkMode::Kinematic,
            Mode::Static => RtkMode::Static,
            Mode::MovingBase => RtkMode::MovingBase,
        }
    }
}

/// Arguments of `sextant rtk`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Rover RINEX observation file (2.10/2.11 or 3.0x; gzip and Hatanaka accepted).
    #[arg(long)]
    pub rover: PathBuf,
    /// Base RINEX observation file.
    #[arg(long)]
    pub base: PathBuf,
    /// Known base position, ECEF metres "X,Y,Z" (not used with --mode moving-base).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub base_pos: Option<Vec<f64>>,
    /// RINEX navigation file(s) (repeat the option or separate with commas).
    #[arg(long, required = true, value_delimiter = ',')]
    pub nav: Vec<PathBuf>,
    /// Rover (and base) dynamics.
    #[arg(long, value_enum, default_value_t = Mode::Kinematic)]
    pub mode: Mode,
    /// Constellations, as RINEX letters (G GPS, E Galileo, C BeiDou, J QZSS).
    #[arg(long, value_delimiter = ',', default_value = DEFAULT_RTK_CONSTELLATIONS)]
    pub constellations: Vec<char>,
    /// Carriers: 1 (primary band only) or 2 (primary and secondary, e.g. L1 + L2).
    #[arg(long, default_value_t = DEFAULT_FREQUENCIES)]
    pub frequencies: usize,
    /// Elevation mask, degrees.
    #[arg(long, default_value_t = DEFAULT_ELEVATION_MASK_DEG)]
    pub elevation_mask_deg: f64,
    /// C/N0 mask, dB-Hz (0: off).
    #[arg(long, default_value_t = 0.0)]
    pub snr_mask_dbhz: f64,
    /// Ratio-test threshold for accepting integer ambiguities.
    #[arg(long, default_value_t = DEFAULT_RATIO_THRESHOLD)]
    pub ratio: f64,
    /// Switch partial ambiguity resolution off.
    #[arg(long)]
    pub no_partial_ar: bool,
    /// Fix-and-hold: feed accepted fixes back into the float filter.
    #[arg(long)]
    pub fix_and_hold: bool,
    /// Epochs an ambiguity must be tracked without a break (slip, new satellite, missing
    /// phase) before it takes part in integer resolution.
    #[arg(long, default_value_t = DEFAULT_MIN_LOCK_EPOCHS)]
    pub min_lock: u32,
    /// Probability of the post-fix test of the fixed solution's phase residuals (0: off).
    #[arg(long, default_value_t = DEFAULT_FIX_VALIDATION_PROBABILITY)]
    pub fix_validation: f64,
    /// Correlation time of the code errors (multipath), s: the code variance is inflated so
    /// that correlated code errors are not averaged as if white (0: white).
    #[arg(long, default_value_t = DEFAULT_CODE_CORRELATION_S)]
    pub code_correlation_s: f64,
    /// Code noise over phase noise (the phase is 3 mm + 3 mm/sin(elevation)).
    #[arg(long, default_value_t = DEFAULT_CODE_PHASE_RATIO)]
    pub code_phase_ratio: f64,
    /// PPK: forward and backward passes combined, fixes validated across the directions.
    #[arg(long)]
    pub combined: bool,
    /// Output CSV file.
    #[arg(short = 'o', long)]
    pub output: PathBuf,
    /// Also write the solution as an RTKLIB `.pos` file (ECEF) here.
    #[arg(long, value_name = "FILE.pos")]
    pub pos_out: Option<PathBuf>,
    /// Also write the baseline's heading and pitch with their σ here (the heading CSV of
    /// `sextant ins --heading`; for two antennas on one vehicle, with --mode moving-base).
    #[arg(long, value_name = "FILE.csv")]
    pub heading_out: Option<PathBuf>,
    /// Print the run's summary as JSON on standard output instead of text on standard error.
    #[arg(long)]
    pub json: bool,
    /// Print no summary on standard error (errors and notes still are).
    #[arg(long)]
    pub quiet: bool,
}

/// Prints a note of the run on standard error.
fn note(text: String) {
    eprintln!("note: {text}");
}

/// The pipeline configuration of the arguments.
fn config(args: &Args) -> anyhow::Result<RtkConfig> {
    let base_pos = match args.base_pos.as_deref() {
        Some(&[x, y, z]) if x.is_finite() && y.is_finite() && z.is_finite() => Some([x, y, z]),
        Some(other) => {
            bail!("--base-pos needs three finite ECEF coordinates X,Y,Z in metres; got {other:?}")
        }
        None => None,
    };
    let mut c = RtkConfig::new(&args.rover, &args.base, base_pos, args.nav.clone());
    c.mode = args.mode.into();
    c.constellations = spp::constellations_from_letters(&args.constellations, &mut note)?;
    c.frequencies = args.frequencies;
    c.elevation_mask_deg = args.elevation_mask_deg;
    c.snr_mask_dbhz = args.snr_mask_dbhz;
    c.ratio_threshold = args.ratio;
    c.partial_ar = !args.no_partial_ar;
    c.fix_and_hold = args.fix_and_hold;
    c.min_lock_epochs = args.min_lock;
    c.fix_validation_probability = args.fix_validation;
    c.code_correlation_s = args.code_correlation_s;
    c.code_phase_ratio = args.code_phase_ratio;
    c.combined = args.combined;
    Ok(c)
}

/// Runs `sextant rtk`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let config = config(args)?;
    let mut outputs = vec![args.output.as_path()];
    outputs.extend(args.pos_out.as_deref());
    outputs.extend(args.heading_out.as_deref());
    atomic::refuse_overwriting(&config.inputs(), &outputs)?;
    let mut run = Rtk::open(&config, &mut note)?;
    let mut files = Outputs::new();
    let mut out = files.csv(&args.output, &rtk_columns())?;
    let mut pos = match &args.pos_out {
        Some(path) => {
            let mut w = std::io::BufWriter::new(files.file(path)?);
            let inputs: Vec<String> = config
                .inputs()
                .iter()
                .map(|p| p.display().to_string())
                .collect();
            let program = concat!("sextant rtk ", env!("CARGO_PKG_VERSION"));
            write_header(&mut w, program, &inputs, config.base_position_ecef_m)?;
            Some(w)
        }
        None => None,
    };
    let mut heading = match &args.heading_out {
        Some(path) => Some(files.csv(path, &HEADING_COLUMNS)?),
        None => None,
    };
    let mut write = |e: &RtkEpoch| -> anyhow::Result<()> {
        out.write_row(&e.row())?;
        if let Some(h) = heading.as_mut() {
            h.write_row(&e.heading_row())?;
        }
        if let (Some(w), Some(r)) = (pos.as_mut(), e.pos_record()) {
            write_record(w, &r)?;
        }
        Ok(())
    };
    if args.combined {
        for e in run.combined()? {
            write(&e)?;
        }
    } else {
        while let Some(e) = run.next_epoch()? {
            write(&e)?;
        }
    }
    out.flush()?;
    if let Some(h) = heading.as_mut() {
        h.flush()?;
    }
    if let Some(w) = pos.as_mut() {
        w.flush()?;
    }
    files.commit()?;
    let summary = run.summary();
    if args.json {
        let json = serde_json::to_string_pretty(&summary_json(&summary, args))?;
        println!("{json}");
        return Ok(());
    }
    if !args.quiet {
        for line in summary_lines(&summary, args) {
            eprintln!("{line}");
        }
    }
    Ok(())
}

/// The text summary: counts, epochs without a relative solution by reason, skipped records.
fn summary_lines(summary: &RtkSummary, args: &Args) -> Vec<String> {
    let mut lines = vec![format!(
        "{} epochs: {} fixed, {} float, {} single point; written to {}",
        summary.n_epochs,
        summary.n_fixed,
        summary.n_float,
        summary.n_single,
        args.output.display()
    )];
    lines.extend(summary.failures.iter().map(|(reason, count, first)| {
        format!("no relative solution at {count} epoch(s): {reason}; first: {first}")
    }));
    lines.extend(summary.skipped.iter().map(|m| format!("note: {m}")));
    lines
}

/// The summary of `--json`.
fn summary_json(summary: &RtkSummary, args: &Args) -> serde_json::Value {
    serde_json::json!({
        "output": args.output.display().to_string(),
        "epochs": summary.n_epochs,
        "fixed": summary.n_fixed,
        "float": summary.n_float,
        "single": summary.n_single,
        "no_solution": summary.failures.iter().map(|(reason, epochs, first)| serde_json::json!({
            "reason": reason,
            "epochs": epochs,
            "first": first,
        })).collect::<Vec<_>>(),
        "skipped": summary.skipped,
        "time_to_first_fix_s": summary.time_to_first_fix_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The GSI pair shipped with sextant-io's tests (the rover's navigation file).
    #[test]
    fn end_to_end_csv_and_pos() {
        let fixtures =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../sextant-io/tests/data");
        let data = |name: &str| fixtures.join(name);
        let dir = std::env::temp_dir().join(format!("sextant-rtk-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let argv = [
            "--rover",
            data("07590920.05o").to_str().unwrap(),
            "--base",
            data("30400920.05o").to_str().unwrap(),
            "--base-pos=-3978241.958,3382840.234,3649900.853",
            "--nav",
            data("07590920.05n").to_str().unwrap(),
            "-o",
            dir.join("out.csv").to_str().unwrap(),
            "--pos-out",
            dir.join("out.pos").to_str().unwrap(),
            "--quiet",
        ]
        .map(String::from);
        let argv: Vec<&str> = argv.iter().map(String::as_str).collect();
        let args: Args = super::super::try_parse_args("rtk", &argv).unwrap();
        run(&args).unwrap();
        let csv = std::fs::read_to_string(dir.join("out.csv")).unwrap();
        let mut lines = csv.lines();
        assert_eq!(lines.next().unwrap(), rtk_columns().join(","));
        let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
        assert_eq!(rows.len(), 120);
        let q = rtk_columns()
            .iter()
            .position(|c| *c == "fix_quality")
            .unwrap();
        let fixed = rows.iter().filter(|r| r[q] == "1.0").count();
        assert!(fixed >= 115, "{fixed}");
        let pos = std::fs::read_to_string(dir.join("out.pos")).unwrap();
        let records: Vec<&str> = pos.lines().filter(|l| !l.starts_with('%')).collect();
        assert_eq!(records.len(), 115);
        assert!(
            records[0].starts_with("2005/04/02 00:00:00.000  -3976219.18"),
            "{}",
            records[0]
        );
        // Moving base needs no --base-pos; static without one is refused.
        let mut a = args;
        a.base_pos = None;
        a.output = dir.join("bad.csv");
        a.pos_out = None;
        a.mode = Mode::Static;
        let err = run(&a).unwrap_err().to_string();
        assert!(err.contains("--base-pos"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
