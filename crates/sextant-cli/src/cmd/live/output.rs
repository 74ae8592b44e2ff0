//! `--out FORMAT=TARGET` of `sextant live`: the format is one of the pipeline's
//! [`Format`]s (the table in [`sextant_pipeline::live`]'s output module), the target a sink of
//! [`super::io`].

use anyhow::{bail, Context};
use sextant_pipeline::live::{Format, Output};

use super::io::Sink;

/// Parses `FORMAT=TARGET` and opens the target.
pub fn parse(spec: &str) -> anyhow::Result<Output> {
    let (fmt, target) = spec
        .split_once('=')
        .with_context(|| format!("--out `{spec}`: expected FORMAT=TARGET, e.g. nmea=out.nmea"))?;
    let Some(format) = Format::from_name(fmt) else {
        bail!("--out format `{fmt}`: expected nmea, vn-ascii (vn-ypr), vn-qtn, vn-binary or csv");
    };
    Ok(Output::new(format, Box::new(Sink::parse(target)?)))
}

/// The file `FORMAT=TARGET` writes, if its target is a file (not `-`, a serial port or a
/// socket; see [`Sink::parse`]).
pub fn file_target(spec: &str) -> Option<&std::path::Path> {
    let (_, target) = spec.split_once('=')?;
    let device = ["serial:", "tcp-listen:", "udp:"]
        .iter()
        .any(|p| target.starts_with(p));
    (target != "-" && !device).then(|| std::path::Path::new(target))
}
