//! Imported receptance CSV (`track.receptance_file`): a measured receptance or one computed
//! by other software replaces the built-in FE for the directions it holds.
//!
//! Layout: lines starting with `#` are comments; the first other line is a header naming the
//! columns (any order, comma-separated):
//!
//! ```text
//! # transfer_distance_m = 0.6        (optional: distance of the transfer columns, m)
//! frequency_hz,vertical_re,vertical_im,lateral_re,lateral_im
//! 50,-1.2e-9,-3.1e-10,-2.5e-9,-4.0e-10
//! ```
//!
//! `frequency_hz` (Hz, positive, strictly increasing) is required, and at least one direction
//! as a pair `<direction>_re`, `<direction>_im` (receptance, m/N) with direction `vertical` or
//! `lateral`. Optional transfer receptances: `vertical_transfer_re/_im`,
//! `lateral_transfer_re/_im` (m/N, to the point `transfer_distance_m` along the rail).
//! Errors give the line and column (1-based, characters) and what was wrong; the problem
//! layer adds the file name.

use nalgebra::Complex;

use super::{LoadedProblem, ProblemError};
use crate::numerics::Receptance;

/// Receptances read from a CSV file.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedReceptance {
    /// Vertical point receptance, if given.
    pub vertical: Option<Receptance>,
    /// Lateral point receptance, if given.
    pub lateral: Option<Receptance>,
    /// Vertical transfer receptance, if given.
    pub vertical_transfer: Option<Receptance>,
    /// Lateral transfer receptance, if given.
    pub lateral_transfer: Option<Receptance>,
    /// Distance of the transfer point from the contact, m, if given.
    pub transfer_distance: Option<f64>,
}

/// A bad line of a receptance file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("line {line}, column {column}: {message}")]
pub struct ReceptanceFileError {
    /// 1-based line.
    pub line: usize,
    /// 1-based character column.
    pub column: usize,
    /// What was wrong, and what was expected.
    pub message: String,
}

fn err(line: usize, column: usize, message: impl Into<String>) -> ReceptanceFileError {
    ReceptanceFileError {
        line,
        column,
        message: message.into(),
    }
}

const PAIRS: [&str; 4] = [
    "vertical",
    "lateral",
    "vertical_transfer",
    "lateral_transfer",
];

/// Parses the text of a receptance CSV.
pub fn parse(text: &str) -> Result<ImportedReceptance, ReceptanceFileError> {
    let mut header: Option<Vec<String>> = None;
    let mut distance = None;
    let mut freq_col = 0;
    let mut pair_cols: [Option<(usize, usize)>; 4] = [None; 4];
    let mut freqs: Vec<f64> = Vec::new();
    let mut data: [Vec<Complex<f64>>; 4] = Default::default();
    let mut header_line = 0;
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let trimmed = raw.trim();
        if trimmed.is_empty() {
            continue;
        }
        if let Some(comment) = trimmed.strip_prefix('#') {
            if let Some((key, value)) = comment.split_once('=') {
                if key.trim() == "transfer_distance_m" {
                    let col = raw.find('=').map_or(1, |c| c + 2);
                    let d: f64 = value.trim().parse().map_err(|_| {
                        err(
                            line,
                            col,
                            format!(
                                "transfer_distance_m: expected a number in m, found {:?}",
                                value.trim()
                            ),
                        )
                    })?;
                    if !(d.is_finite() && d >= 0.0) {
                        return Err(err(
                            line,
                            col,
                            "transfer_distance_m: expected a non-negative distance in m",
                        ));
                    }
                    distance = Some(d);
                }
            }
            continue;
        }
        let fields = split_fields(raw);
        match &header {
            None => {
                let names: Vec<String> = fields
                    .iter()
                    .map(|(_, f)| f.trim().to_ascii_lowercase())
                    .collect();
                freq_col = names
                    .iter()
                    .position(|n| n == "frequency_hz")
                    .ok_or_else(|| {
                        err(
                            line,
                            1,
                            format!(
                                "the header must name a `frequency_hz` column; found {names:?}"
                            ),
                        )
                    })?;
                for (p, name) in PAIRS.iter().enumerate() {
                    let re = names.iter().position(|n| *n == format!("{name}_re"));
                    let im = names.iter().position(|n| *n == format!("{name}_im"));
                    match (re, im) {
                        (Some(r), Some(i)) => pair_cols[p] = Some((r, i)),
                        (None, None) => {}
                        _ => {
                            return Err(err(
                                line,
                                1,
                                format!("columns {name}_re and {name}_im must both be given"),
                            ))
                        }
                    }
                }
                if pair_cols[0].is_none() && pair_cols[1].is_none() {
                    return Err(err(
                        line,
                        1,
                        "the header must name vertical_re/vertical_im or lateral_re/lateral_im",
                    ));
                }
                header_line = line;
                header = Some(names);
            }
            Some(names) => {
                if fields.len() != names.len() {
                    return Err(err(
                        line,
                        1,
                        format!(
                            "expected {} fields as in the header (line {header_line}), found {}",
                            names.len(),
                            fields.len()
                        ),
                    ));
                }
                let number = |col: usize, what: &str| -> Result<f64, ReceptanceFileError> {
                    let (start, s) = &fields[col];
                    let v: f64 = s.trim().parse().map_err(|_| {
                        err(
                            line,
                            start + 1,
                            format!("{what}: expected a number, found {:?}", s.trim()),
                        )
                    })?;
                    if v.is_finite() {
                        Ok(v)
                    } else {
                        Err(err(
                            line,
                            start + 1,
                            format!("{what}: expected a finite number, found {v}"),
                        ))
                    }
                };
                let f = number(freq_col, "frequency_hz")?;
                let fcol = fields[freq_col].0 + 1;
                if f <= 0.0 {
                    return Err(err(
                        line,
                        fcol,
                        format!("frequency_hz: expected a positive frequency in Hz, found {f}"),
                    ));
                }
                if let Some(&last) = freqs.last() {
                    if f <= last {
                        return Err(err(line, fcol, format!("frequency_hz: frequencies must increase strictly; {f} Hz follows {last} Hz")));
                    }
                }
                freqs.push(f);
                for (p, cols) in pair_cols.iter().enumerate() {
                    if let Some((r, i)) = cols {
                        let re = number(*r, &format!("{}_re", PAIRS[p]))?;
                        let im = number(*i, &format!("{}_im", PAIRS[p]))?;
                        data[p].push(Complex::new(re, im));
                    }
                }
            }
        }
    }
    if header.is_none() {
        return Err(err(
            1,
            1,
            "no header line (frequency_hz, vertical_re, ...) found",
        ));
    }
    if freqs.len() < 8 {
        return Err(err(
            header_line.max(1),
            1,
            format!("expected at least 8 frequencies, found {}", freqs.len()),
        ));
    }
    // A receptance that is zero at every frequency is a rigid track: nothing to fit, and
    // the coupled system would have no rail motion at all. Refuse it where it was read.
    for (p, cols) in pair_cols.iter().enumerate() {
        if cols.is_some() && data[p].iter().all(|z| z.norm() == 0.0) {
            return Err(err(
                header_line.max(1),
                1,
                format!(
                    "{name}: a non-zero receptance in m/N at some frequency (zero throughout \
                     is a rigid track; leave the columns out to use the built-in FE)",
                    name = PAIRS[p]
                ),
            ));
        }
    }
    let make = |p: usize| {
        pair_cols[p].map(|_| Receptance {
            frequencies: freqs.clone(),
            values: data[p].clone(),
        })
    };
    Ok(ImportedReceptance {
        vertical: make(0),
        lateral: make(1),
        vertical_transfer: make(2),
        lateral_transfer: make(3),
        transfer_distance: distance,
    })
}

/// Comma-separated fields with their 0-based character offsets.
fn split_fields(line: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, ch) in line.char_indices() {
        if ch == ',' {
            out.push((start, &line[start..i]));
            start = i + 1;
        }
    }
    out.push((start, &line[start..]));
    out
}

/// Reads `track.receptance_file` of a loaded problem, if it names one. Errors name the data
/// file, line and column.
// ProblemError is the problem layer's one error type (its size is shared by every loader).
#[allow(clippy::result_large_err)]
pub fn load(loaded: &LoadedProblem) -> Result<Option<ImportedReceptance>, ProblemError> {
    let Some(path) = &loaded.problem.track.receptance_file else {
        return Ok(None);
    };
    let source = loaded.read_data_file(path, "track.receptance_file")?;
    parse(&source.text)
        .map(Some)
        .map_err(|e| ProblemError::Syntax {
            location: source.location_at(e.line, Some(e.column)),
            field: "track.receptance_file".to_string(),
            message: e.message,
        })
}
