//! One module per subcommand: each exposes `Args` (clap) and `run`.

pub mod ahrs;
pub mod allan;
pub mod attitude;
pub mod bad_rows;
pub mod bar;
pub mod budget;
pub mod calibrate;
pub mod convert;
pub mod demo;
pub mod geo;
pub mod geo_world;
pub mod ins;
pub mod inspect;
pub mod live;
pub mod noise;
pub mod plot;
pub mod report;
pub mod rtk;
pub mod simulate;
pub mod spp;

/// Parses `argv` as the arguments `A` of the subcommand `name`, as clap does for the binary.
#[cfg(test)]
pub fn try_parse_args<A: clap::Args>(name: &'static str, argv: &[&str]) -> Result<A, clap::Error> {
    let command = A::augment_args(clap::Command::new(name));
    let matches =
        command.try_get_matches_from(std::iter::once(name).chain(argv.iter().copied()))?;
    A::from_arg_matches(&matches)
}
