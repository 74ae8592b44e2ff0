//! `sextant inspect FILE.csv`: validates a sensor CSV file in one streaming pass and summarizes
//! it: columns and units, row count, duration, sample rate and time-step range, and per-axis
//! mean and standard deviation in library units (rad/s, m/s², µT).

use std::path::PathBuf;

use sextant_pipeline::calc::inspect::{inspect, InspectReport};

/// Arguments of `sextant inspect`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Sensor CSV file (header names each column with its unit; see the README).
    pub file: PathBuf,
    /// Print the summary as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Runs `sextant inspect`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let report = inspect(&args.file)?;
    if args.json {
        print_json(args, &report)
    } else {
        print_text(args, &report);
        Ok(())
    }
}

fn print_text(args: &Args, report: &InspectReport) {
    let time = &report.time;
    println!("{}", args.file.display());
    println!("  rows        {}", time.rows);
    if time.rows > 0 {
        println!(
            "  time        {:.6} s to {:.6} s ({:.3} s)",
            time.first_s,
            time.last_s,
            time.duration_s()
        );
        println!("  mean rate   {:.4} Hz", time.mean_rate_hz());
        if time.rows > 1 {
            println!(
                "  time step   min {:.6} s, max {:.6} s",
                time.min_step_s, time.max_step_s
            );
        }
    }
    for s in &report.sensors {
        let (m, sd) = (s.mean, s.std_dev);
        println!(
            "  {:<13} file unit {:<6} mean ({:.6}, {:.6}, {:.6}) σ ({:.6}, {:.6}, {:.6}) {}",
            s.sensor, s.file_unit, m[0], m[1], m[2], sd[0], sd[1], sd[2], s.library_unit
        );
    }
    if !report.extras.is_empty() {
        println!("  extra columns: {}", report.extras.join(", "));
    }
}

fn print_json(args: &Args, report: &InspectReport) -> anyhow::Result<()> {
    let time = &report.time;
    let finite_or_null = |x: f64| if x.is_finite() { Some(x) } else { None };
    let sensor_json: Vec<_> = report
        .sensors
        .iter()
        .map(|s| {
            let sd = s.std_dev;
            serde_json::json!({
                "sensor": s.sensor,
                "file_unit": s.file_unit,
                "library_unit": s.library_unit,
                "mean": s.mean,
                "std_dev": sd.map(finite_or_null),
            })
        })
        .collect();
    let has_steps = time.rows > 1;
    let value = serde_json::json!({
        "file": args.file.display().to_string(),
        "rows": time.rows,
        "first_t_s": (time.rows > 0).then_some(time.first_s),
        "last_t_s": (time.rows > 0).then_some(time.last_s),
        "duration_s": (time.rows > 0).then(|| time.duration_s()),
        "mean_rate_hz": finite_or_null(time.mean_rate_hz()),
        "min_step_s": has_steps.then_some(time.min_step_s),
        "max_step_s": has_steps.then_some(time.max_step_s),
        "sensors": sensor_json,
        "extras": report.extras,
    });
    println!("{}", serde_json::to_string_pretty(&value)?);
    Ok(())
}
