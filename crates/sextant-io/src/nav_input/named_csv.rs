//! CSV files with a header of unit-suffixed names (`t_s, lat_deg, …`): columns are found by
//! name in any order, unknown columns are ignored, known quantities with an unknown unit
//! suffix are refused.

use std::path::Path;

use super::error::{quote, NavInputError, NavInputErrorKind};
use super::text::{comma_fields, finite_f64, parse_f64, LineReader};

/// One wanted quantity: accepted column names with their factor to the reader's unit.
pub(crate) struct Want {
    /// (column name, scale) alternatives, e.g. `[("lat_deg", 1.0), ("lat_rad", 57.29…)]`.
    pub(crate) names: &'static [(&'static str, f64)],
    /// Whether every row must have a finite value.
    pub(crate) required: bool,
    /// The unit-less prefix (`lat_`): a column starting with it but matching no name is an
    /// unknown unit; empty to skip that check.
    pub(crate) prefix: &'static str,
    /// Accepted units, for the message.
    pub(crate) accepted: &'static str,
}

/// A named-column CSV reader producing `N` values per row (NaN where an optional value is
/// absent, empty or NaN).
pub(crate) struct NamedCsv<const N: usize> {
    pub(crate) lines: LineReader,
    wants: &'static [Want; N],
    /// Header column → (slot, scale).
    targets: Vec<Option<(usize, f64)>>,
    /// Header name of each slot's column ("" when absent).
    slot_names: [String; N],
}

impl<const N: usize> NamedCsv<N> {
    /// Opens `path` and maps its header; `what` describes the file for an empty-file error.
    pub(crate) fn open(
        path: &Path,
        wants: &'static [Want; N],
        what: &'static str,
    ) -> Result<Self, NavInputError> {
        let mut lines = LineReader::open(path)?;
        if !lines.next_line()? {
            return Err(lines.error(None, NavInputErrorKind::Empty { expected: what }));
        }
        let header: Vec<String> = lines
            .text()?
            .split(',')
            .map(|s| s.trim().to_string())
            .collect();
        let mut targets = vec![None; header.len()];
        let mut slot_names: [String; N] = std::array::from_fn(|_| String::new());
        for (c, name) in header.iter().enumerate() {
            if let Some(first) = header[..c].iter().position(|n| n == name) {
                return Err(lines.error(
                    Some(name),
                    NavInputErrorKind::Syntax {
                        problem: format!("duplicate column (first is column {})", first + 1),
                    },
                ));
            }
            let lower = name.to_ascii_lowercase();
            let found = wants.iter().enumerate().find_map(|(slot, want)| {
                want.names
                    .iter()
                    .find(|(n, _)| *n == lower)
                    .map(|&(_, scale)| (slot, scale))
            });
            if let Some((slot, scale)) = found {
                if !slot_names[slot].is_empty() {
                    return Err(lines.error(
                        Some(name),
                        NavInputErrorKind::Syntax {
                            problem: format!(
                                "column '{}' already gives this quantity",
                                slot_names[slot]
                            ),
                        },
                    ));
                }
                targets[c] = Some((slot, scale));
                slot_names[slot] = name.clone();
            } else if let Some(want) = wants
                .iter()
                .find(|w| !w.prefix.is_empty() && lower.starts_with(w.prefix))
            {
                return Err(lines.error(
                    Some(name),
                    NavInputErrorKind::UnknownUnit {
                        unit: name[want.prefix.len()..].to_string(),
                        accepted: want.accepted,
                    },
                ));
            }
        }
        for (slot, want) in wants.iter().enumerate() {
            if want.required && slot_names[slot].is_empty() {
                let names: Vec<&str> = want.names.iter().map(|(n, _)| *n).collect();
                return Err(lines.error(
                    Some(want.names[0].0),
                    NavInputErrorKind::MissingColumn {
                        expected: names.join(" or "),
                    },
                ));
            }
        }
        Ok(Self {
            lines,
            wants,
            targets,
            slot_names,
        })
    }

    /// Whether the file has a column for `slot`.
    pub(crate) fn has(&self, slot: usize) -> bool {
        !self.slot_names[slot].is_empty()
    }

    /// The header name of `slot`'s column.
    pub(crate) fn name(&self, slot: usize) -> &str {
        &self.slot_names[slot]
    }

    /// Requires slots to be present all together or not at all (e.g. the three velocity axes).
    pub(crate) fn all_or_none(&self, slots: &[usize]) -> Result<bool, NavInputError> {
        let present = slots.iter().filter(|&&s| self.has(s)).count();
        if present == 0 || present == slots.len() {
            return Ok(present > 0);
        }
        let missing = slots.iter().find(|&&s| !self.has(s)).map_or(0, |&s| s);
        let names: Vec<&str> = slots.iter().map(|&s| self.wants[s].names[0].0).collect();
        Err(NavInputError::new(
            self.lines.file(),
            1,
            Some(self.wants[missing].names[0].0),
            NavInputErrorKind::MissingColumn {
                expected: format!("all of {} or none", names.join(", ")),
            },
        ))
    }

    /// Reads the next row. Optional values that are absent, empty or NaN read as NaN.
    pub(crate) fn next_row(&mut self) -> Result<Option<[f64; N]>, NavInputError> {
        if !self.lines.next_line()? {
            return Ok(None);
        }
        let mut out = [f64::NAN; N];
        let mut count = 0;
        for (c, field) in comma_fields(self.lines.line()).enumerate() {
            count = c + 1;
            let Some(&Some((slot, scale))) = self.targets.get(c) else {
                continue;
            };
            let name = &self.slot_names[slot];
            out[slot] = if self.wants[slot].required {
                finite_f64(field).map_err(|k| self.lines.error(Some(name), k))?
            } else {
                optional_f64(field).map_err(|k| self.lines.error(Some(name), k))?
            } * scale;
        }
        if count != self.targets.len() {
            return Err(self.lines.error(
                None,
                NavInputErrorKind::FieldCount {
                    expected: self.targets.len().to_string(),
                    found: count,
                },
            ));
        }
        Ok(Some(out))
    }
}

/// An optional value: empty or NaN → NaN; infinity and text are errors.
fn optional_f64(field: &[u8]) -> Result<f64, NavInputErrorKind> {
    if field.is_empty() {
        return Ok(f64::NAN);
    }
    match parse_f64(field) {
        Some(v) if v.is_infinite() => Err(NavInputErrorKind::NotFinite { text: quote(field) }),
        Some(v) => Ok(v),
        None => Err(NavInputErrorKind::NonNumeric { text: quote(field) }),
    }
}
