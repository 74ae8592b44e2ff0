//! Conversions between device logs, sensor CSV, navigation CSV and export formats.
