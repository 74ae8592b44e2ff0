//! One-shot calculators: attitude conversions, geodesy, world models, noise units, file
//! inspection. Each takes typed inputs and returns its result as data; front ends format it.

pub mod attitude;
pub mod geo;
pub mod inspect;
pub mod noise;
pub mod world;
