//! `sextant budget serial`: UART link utilization, time per message and what fits (primer
//! Table 4.1), with the latency estimate for a sensor bandwidth.

use std::fmt::Write as _;

use anyhow::{anyhow, Result};
use sextant_pipeline::budget::serial::{
    serial_budget, SerialConfig, DEFAULT_BAUD, DEFAULT_FRAMING, DEFAULT_MAX_UTIL_PCT,
};

use sextant_pipeline::budget::json::serial_json;

use super::print_json;

/// Arguments of `sextant budget serial`.
#[derive(clap::Args, Debug)]
pub struct SerialArgs {
    /// Baud rate, bit/s.
    #[arg(long, default_value_t = DEFAULT_BAUD)]
    pub baud: f64,
    /// UART framing, e.g. 8N1, 8-E-1, 7O2.
    #[arg(long, default_value = DEFAULT_FRAMING)]
    pub framing: String,
    /// Messages with rates: NAME@HZ, comma-separated (VNINS@50,VNIMU@200,GGA@5,
    /// BIN[1=11F9;3=0030]@100).
    #[arg(long, required = true)]
    pub messages: String,
    /// Utilization limit, percent of the link.
    #[arg(long, default_value_t = DEFAULT_MAX_UTIL_PCT)]
    pub max_util_pct: f64,
    /// Sensor bandwidth for the latency estimate, Hz.
    #[arg(long)]
    pub bandwidth_hz: Option<f64>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

impl SerialArgs {
    fn config(&self) -> SerialConfig {
        SerialConfig {
            baud: self.baud,
            framing: self.framing.clone(),
            messages: self.messages.clone(),
            max_util_pct: self.max_util_pct,
            bandwidth_hz: self.bandwidth_hz,
        }
    }
}

/// Runs `sextant budget serial`; a set that does not fit is an error after the table.
pub fn run_serial(args: &SerialArgs) -> Result<()> {
    let report = serial_budget(&args.config())?;
    let v = serial_json(&report);
    let r = &report.link;
    if args.json {
        print_json(&v)?;
    } else {
        println!(
            "serial link {} baud {} ({} bits per byte)",
            r.baud,
            r.framing.name(),
            r.framing.bits_per_byte()
        );
        println!(
            "  {:<22} {:>6} {:>9} {:>11} {:>8} {:>10} {:>12}",
            "message", "bytes", "rate Hz", "bit/s", "util %", "ms/msg", "max rate Hz"
        );
        for (s, j) in r
            .streams
            .iter()
            .zip(v["streams"].as_array().into_iter().flatten())
        {
            let mut line = format!(
                "  {:<22} {:>6} {:>9} {:>11.0} {:>8.1} {:>10.3} {:>12.1}",
                s.name,
                s.bytes,
                s.rate_hz,
                s.bits_per_s,
                100.0 * s.utilization,
                1e3 * s.time_per_message_s,
                s.max_rate_hz
            );
            if let Some(l) = j.get("latency_ms") {
                let _ = write!(
                    line,
                    "   latency {:.3} ms (rise {:.3} + tx {:.3})",
                    l["total"].as_f64().unwrap_or(f64::NAN),
                    l["rise_time"].as_f64().unwrap_or(f64::NAN),
                    l["transmission"].as_f64().unwrap_or(f64::NAN)
                );
            }
            println!("{line}");
        }
        println!("  total utilization {:.1} %", 100.0 * r.utilization);
        if r.fits() {
            println!("{}", r.advice());
        }
    }
    if r.fits() {
        Ok(())
    } else {
        Err(anyhow!("{}", r.advice()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn serial_json_latency() {
        let a = SerialArgs {
            baud: 115200.0,
            framing: "8N1".into(),
            messages: "BIN[1=11F9;3=0030]@50, GGA@5".into(),
            max_util_pct: 100.0,
            bandwidth_hz: Some(100.0),
            json: true,
        };
        let v = serial_json(&serial_budget(&a.config()).unwrap());
        assert!(v["streams"][0]["latency_ms"]["total"].as_f64().unwrap() > 3.4);
        assert_eq!(v["fits"], true);
    }
}
