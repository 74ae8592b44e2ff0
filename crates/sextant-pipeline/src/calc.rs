//! One-shot calculators: attitude conversions, geodesy, world models, noise units, file inspection.
