//! Reader of the measured irregularity format (SPEC §5.2): CSV with a header naming
//! `s_m,lateral_mm,vertical_mm,crosslevel_mm,gauge_mm` (any subset after `s_m`, any order), `#`
//! comment lines anywhere, s strictly increasing at any regular or irregular spacing. Missing
//! channels are zero and reported as warnings; unknown columns are ignored with a warning.

use super::error::IrregularityError;
use super::sample::Channel;

/// Largest irregularity value accepted (mm).
const MAX_IRREGULARITY_MM: f64 = 1000.0;

/// What a file holds, in SI units, before processing.
#[derive(Debug)]
pub(crate) struct RawIrregularity {
    pub s_m: Vec<f64>,
    pub values_m: Vec<[f64; 4]>,
    pub comments: Vec<String>,
    pub warnings: Vec<String>,
}

/// Parses the text; `file` names it in errors.
pub(crate) fn parse(text: &str, file: &str) -> Result<RawIrregularity, IrregularityError> {
    let line_err = |line: usize, what: String| IrregularityError::Line {
        file: file.to_string(),
        line,
        what,
    };
    let mut comments = Vec::new();
    let mut warnings = Vec::new();
    // Column index → what it holds: None = ignored, Some(None) = s, Some(Some(c)) = channel c.
    let mut columns: Option<Vec<Option<Option<usize>>>> = None;
    let mut s_m = Vec::new();
    let mut values_m = Vec::new();
    for (k, raw_line) in text.lines().enumerate() {
        let line_no = k + 1;
        let line = raw_line.trim();
        if line.is_empty() {
            continue;
        }
        if let Some(c) = line.strip_prefix('#') {
            comments.push(c.trim().to_string());
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let Some(cols) = &columns else {
            let mut cols = Vec::with_capacity(fields.len());
            let mut seen = [false; 5];
            for f in &fields {
                let name = f.to_ascii_lowercase();
                let slot = if name == "s_m" {
                    Some(None)
                } else {
                    Channel::ALL
                        .iter()
                        .position(|c| c.column() == name)
                        .map(Some)
                };
                match slot {
                    Some(which) => {
                        let idx = which.map_or(0, |c| c + 1);
                        if seen[idx] {
                            return Err(line_err(line_no, format!("column {f:?} appears twice")));
                        }
                        seen[idx] = true;
                    }
                    None => warnings.push(format!(
                        "{file}: line {line_no}: unknown column {f:?} ignored"
                    )),
                }
                cols.push(slot);
            }
            if !seen[0] {
                return Err(line_err(
                    line_no,
                    format!(
                        "the header must name s_m (expected s_m,lateral_mm,vertical_mm,crosslevel_mm,gauge_mm), got {line:?}"
                    ),
                ));
            }
            for (c, ch) in Channel::ALL.iter().enumerate() {
                if !seen[c + 1] {
                    warnings.push(format!(
                        "{file}: column {} missing: {} treated as zero",
                        ch.column(),
                        ch.name()
                    ));
                }
            }
            columns = Some(cols);
            continue;
        };
        if fields.len() != cols.len() {
            return Err(line_err(
                line_no,
                format!(
                    "expected {} columns as in the header, found {}",
                    cols.len(),
                    fields.len()
                ),
            ));
        }
        let mut s = f64::NAN;
        let mut v = [0.0; 4];
        for (f, slot) in fields.iter().zip(cols) {
            let Some(which) = slot else { continue };
            let x: f64 = f
                .parse()
                .map_err(|_| line_err(line_no, format!("cannot read a number from {f:?}")))?;
            if !x.is_finite() {
                return Err(line_err(line_no, format!("value {f:?} is not finite")));
            }
            match which {
                None => s = x,
                // A track irregularity is millimetres; beyond a metre it is garbage (and a
                // 1e300 mm value once hung the figure's axis ticks).
                Some(_) if x.abs() > MAX_IRREGULARITY_MM => {
                    return Err(line_err(
                        line_no,
                        format!("value {f:?} mm is beyond ±{MAX_IRREGULARITY_MM} mm"),
                    ));
                }
                Some(c) => v[*c] = x * 1e-3,
            }
        }
        if let Some(&prev) = s_m.last()
            && s <= prev
        {
            return Err(IrregularityError::NotMonotonic {
                file: file.to_string(),
                line: line_no,
                s_m: s,
                previous_m: prev,
            });
        }
        s_m.push(s);
        values_m.push(v);
    }
    if columns.is_none() {
        return Err(IrregularityError::Invalid {
            file: file.to_string(),
            what: "no header line (s_m,lateral_mm,vertical_mm,crosslevel_mm,gauge_mm)".into(),
        });
    }
    if s_m.len() < 2 {
        return Err(IrregularityError::Invalid {
            file: file.to_string(),
            what: format!("needs at least 2 data rows, found {}", s_m.len()),
        });
    }
    Ok(RawIrregularity {
        s_m,
        values_m,
        comments,
        warnings,
    })
}
