//! The navigation filter of `sextant live`: the pass-through or the AHRS of
//! [`sextant_pipeline::live`], or the GNSS/INS of [`super::ins`] (as `sextant ins`), all
//! behind the pipeline's [`Filter`] trait.

pub use sextant_pipeline::live::{AhrsFilter, Filter, PassThrough, Solution};

/// Which filter `sextant live` runs.
#[derive(Debug, Clone)]
pub enum FilterKind {
    /// Re-emit fixes.
    PassThrough,
    /// The AHRS with these parameters; `use_mag` false gives the 6-axis filter.
    Ahrs {
        /// Filter parameters (`sextant ahrs --config` keys).
        params: Box<sextant_pipeline::ahrs::Params>,
        /// Use the magnetometer.
        use_mag: bool,
    },
    /// The GNSS/INS (as `sextant ins`) with this configuration (`sextant ins --config` keys);
    /// see [`super::ins`].
    Ins(Box<super::super::ins::config::Config>),
}

/// The filter for `kind`.
pub fn make_filter(kind: FilterKind) -> anyhow::Result<Box<dyn Filter>> {
    Ok(match kind {
        FilterKind::PassThrough => Box::new(PassThrough::default()),
        FilterKind::Ahrs { params, use_mag } => Box::new(AhrsFilter::new(*params, use_mag)?),
        FilterKind::Ins(cfg) => super::ins::make_ins(&cfg)?,
    })
}
