//! A raw GNSS log (u-blox UBX with RXM-RAWX and RXM-SFRBX, or any observation input of
//! [`crate::gnss_input::ObsSource`]) to RINEX 3.04 observation and navigation files, with
//! `sextant_io::rinex`'s writers; both files are replaced only when both are complete.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::{bail, Result};

use crate::atomic::Outputs;
use crate::gnss_input::ObsSource;

/// The program name written into the RINEX headers.
const PROGRAM: &str = "sextant";

/// What a RINEX conversion wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RinexReport {
    /// The observation file.
    pub obs_path: PathBuf,
    /// Epochs written.
    pub epochs: usize,
    /// The navigation file, when the input carried navigation data.
    pub nav_path: Option<PathBuf>,
    /// Ephemerides written.
    pub ephemerides: usize,
}

/// Whether `path` names a RINEX observation output: `.rnx`, `.obs` or a RINEX 2 style
/// `.YYo` extension.
pub fn is_rinex_output(path: &Path) -> bool {
    let ext = super::ext(path);
    ext == "rnx"
        || ext == "obs"
        || (ext.len() == 3 && ext.ends_with('o') && ext[..2].bytes().all(|b| b.is_ascii_digit()))
}

/// The navigation file beside observation output `obs`: its name with the extension `nav`.
pub fn nav_path_for(obs: &Path) -> PathBuf {
    obs.with_extension("nav")
}

/// Converts the observations of `input` to RINEX 3.04 at `obs_path`, and its embedded
/// navigation data (a UBX log's RXM-SFRBX) to [`nav_path_for`] `obs_path`.
pub fn to_rinex(input: &Path, obs_path: &Path) -> Result<RinexReport> {
    let mut source = ObsSource::open(input)?;
    let Some(first) = source.next_epoch()? else {
        bail!("{}: no observation epoch to write", source.file());
    };
    let mut outputs = Outputs::new();
    let mut obs = BufWriter::new(outputs.file(obs_path)?);
    sextant_io::rinex::write_obs_header(&mut obs, source.header(), &first.time, PROGRAM)?;
    sextant_io::rinex::write_obs_epoch(&mut obs, &first)?;
    let mut epochs = 1;
    while let Some(e) = source.next_epoch()? {
        sextant_io::rinex::write_obs_epoch(&mut obs, &e)?;
        epochs += 1;
    }
    obs.flush()?;
    drop(obs);
    let (nav_path, ephemerides) = match source.embedded_nav() {
        Some(nav) => {
            let path = nav_path_for(obs_path);
            let mut out = BufWriter::new(outputs.file(&path)?);
            let (written, _) = sextant_io::rinex::write_nav(
                &mut out,
                &nav.ephemerides,
                nav.klobuchar.as_ref(),
                nav.leap_seconds,
                PROGRAM,
            )?;
            out.flush()?;
            (Some(path), written)
        }
        None => (None, 0),
    };
    outputs.commit()?;
    Ok(RinexReport {
        obs_path: obs_path.to_path_buf(),
        epochs,
        nav_path,
        ephemerides,
    })
}
