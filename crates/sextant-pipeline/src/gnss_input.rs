//! The GNSS inputs of a run, chosen in one place for every runner that reads observations
//! (`spp`, and any other that takes a rover or a base): [`ObsSource::open`] reads a RINEX
//! observation file (2.x/3.x, gzip, Hatanaka) or a u-blox UBX log (RXM-RAWX epochs, see
//! [`sextant_io::ubx::UbxObsReader`]) into the same epochs; [`navigation`] reads the RINEX
//! navigation files given, or without any, the broadcast ephemerides the UBX logs carry in
//! their RXM-SFRBX.

use std::io::Read;
use std::path::{Path, PathBuf};

use anyhow::{bail, Result};
use sextant::fusion::ins::RfIndicators;
use sextant_io::rinex::{read_nav, NavData, ObsEpoch, ObsHeader, ObsReader};
use sextant_io::ubx::{UbxObsReader, SYNC};

/// An observation input: a RINEX file or a UBX log.
#[derive(Debug)]
pub enum ObsSource {
    /// RINEX observation file.
    Rinex(Box<ObsReader>),
    /// u-blox UBX log.
    Ubx(Box<UbxObsReader>),
}

impl ObsSource {
    /// Opens `path` as a UBX log when it is named `.ubx` or starts with the UBX sync bytes,
    /// as RINEX otherwise.
    pub fn open(path: &Path) -> Result<Self> {
        if is_ubx(path) {
            Ok(Self::Ubx(Box::new(UbxObsReader::open(path)?)))
        } else {
            Ok(Self::Rinex(Box::new(ObsReader::open(path)?)))
        }
    }

    /// The header (for a UBX log: its signals as RINEX 3 codes).
    pub fn header(&self) -> &ObsHeader {
        match self {
            Self::Rinex(r) => r.header(),
            Self::Ubx(u) => u.header(),
        }
    }

    /// The input's name.
    pub fn file(&self) -> &str {
        match self {
            Self::Rinex(r) => r.file(),
            Self::Ubx(u) => u.file(),
        }
    }

    /// Records skipped so far (RINEX special events; none for UBX).
    pub fn skipped(&self) -> &[String] {
        match self {
            Self::Rinex(r) => r.skipped(),
            Self::Ubx(_) => &[],
        }
    }

    /// The next epoch, `None` at the end (`line` of a UBX epoch: its frame's byte offset).
    pub fn next_epoch(&mut self) -> Result<Option<ObsEpoch>> {
        Ok(match self {
            Self::Rinex(r) => r.next_epoch()?,
            Self::Ubx(u) => u.next_epoch()?,
        })
    }

    /// The receiver's RF monitors as last reported before the epoch last returned (a UBX
    /// log's MON-HW / MON-RF; `None` for RINEX).
    pub fn rf(&self) -> Option<RfIndicators> {
        match self {
            Self::Rinex(_) => None,
            Self::Ubx(u) => u.rf(),
        }
    }

    /// Adds GLONASS frequency channels learnt from navigation data.
    pub fn add_glonass_channels(&mut self, channels: impl IntoIterator<Item = (u8, i8)>) {
        match self {
            Self::Rinex(r) => r.add_glonass_channels(channels),
            Self::Ubx(u) => u.add_glonass_channels(channels),
        }
    }

    /// The navigation data carried by the input itself (a UBX log's RXM-SFRBX).
    pub fn embedded_nav(&self) -> Option<&NavData> {
        match self {
            Self::Rinex(_) => None,
            Self::Ubx(u) => Some(u.nav()),
        }
    }
}

/// Whether `path` is a UBX log: named `.ubx`, or its first bytes are the UBX sync.
pub fn is_ubx(path: &Path) -> bool {
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("ubx"))
    {
        return true;
    }
    let mut head = [0u8; 2];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut head))
        .is_ok_and(|()| head == SYNC)
}

/// The navigation data of a run, each with its source's name: the RINEX navigation files
/// `nav`, or when none is given, the broadcast data of the UBX `sources`. Errors when neither
/// gives any.
pub fn navigation(nav: &[PathBuf], sources: &[&ObsSource]) -> Result<Vec<(String, NavData)>> {
    if !nav.is_empty() {
        return nav
            .iter()
            .map(|p| Ok((p.display().to_string(), read_nav(p)?)))
            .collect();
    }
    let embedded: Vec<(String, NavData)> = sources
        .iter()
        .filter_map(|s| Some((s.file().to_string(), s.embedded_nav()?.clone())))
        .collect();
    if embedded.is_empty() {
        let names: Vec<&str> = sources.iter().map(|s| s.file()).collect();
        bail!(
            "no navigation file given (--nav) and no UBX log among the observations {names:?} \
             to take broadcast ephemerides from"
        );
    }
    if embedded.iter().all(|(_, n)| n.ephemerides.is_empty()) {
        let (name, _) = &embedded[0];
        bail!(
            "{name}: no complete GPS LNAV or Galileo I/NAV ephemeris in its RXM-SFRBX \
             messages (enable UBX-RXM-SFRBX, or give --nav)"
        );
    }
    Ok(embedded)
}
