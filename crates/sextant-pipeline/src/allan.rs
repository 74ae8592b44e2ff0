//! Allan-variance runs over sensor columns and noise identification.
