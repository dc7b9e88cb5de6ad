//! Profile file formats: CSV (`y_mm,z_mm`, `#` comments), SIMPACK `.prw`/`.prr` point lists, and
//! plain two-column text (whitespace, comma or semicolon separated; `#`, `%`, `//` comments; one
//! optional header line) as exported by measurement tools. All files are in mm; the library
//! works in metres, converted here and nowhere else.
//!
//! SIMPACK files hold `point.begin … point.end` inside `spline.begin … spline.end`, with
//! `units.len.f` the number of file units per metre (1000 for mm, the default). SIMPACK's profile
//! z axis points **down**; since exported files are not always consistent, the reader detects the
//! direction from the shape (a wheel's flange or a rail's head must be the part that sticks out
//! toward the other body) and the writer writes z down.

use super::{Profile, ProfileError, ProfileKind};
use std::io::Write;
use std::path::Path;

/// A profile file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProfileFormat {
    /// CSV with header `y_mm,z_mm`.
    Csv,
    /// SIMPACK `.prw` (wheel) / `.prr` (rail).
    Simpack,
    /// Plain two-column text.
    Plain,
}

impl ProfileFormat {
    /// The format a file name implies (by extension; unknown extensions read as plain text).
    pub fn from_path(path: &Path) -> Self {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .as_deref()
        {
            Some("csv") => Self::Csv,
            Some("prw" | "prr") => Self::Simpack,
            _ => Self::Plain,
        }
    }
}

/// Parses profile text in `format`; `file` names the source in errors. Never panics.
pub fn parse_profile(
    text: &str,
    format: ProfileFormat,
    file: &str,
    kind: ProfileKind,
) -> Result<Profile, ProfileError> {
    let (pts, lines) = match format {
        ProfileFormat::Csv => parse_csv(text, file)?,
        ProfileFormat::Plain => parse_plain(text, file)?,
        ProfileFormat::Simpack => parse_simpack(text, file, kind)?,
    };
    Profile::from_points(file, kind, &pts, Some(&lines))
}

type Points = (Vec<(f64, f64)>, Vec<usize>);

fn number(tok: &str, file: &str, line: usize) -> Result<f64, ProfileError> {
    tok.trim()
        .parse::<f64>()
        .map_err(|_| ProfileError::BadNumber {
            file: file.to_string(),
            line,
            text: tok.trim().to_string(),
        })
}

fn parse_csv(text: &str, file: &str) -> Result<Points, ProfileError> {
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes());
    let header_err = |line: usize, found: String| ProfileError::BadNumber {
        file: file.to_string(),
        line,
        text: format!("header {found:?}, expected y_mm,z_mm"),
    };
    let headers = rdr
        .headers()
        .map_err(|_| header_err(1, String::new()))?
        .clone();
    let hline = headers.position().map_or(1, |p| p.line() as usize);
    if headers.len() != 2 || &headers[0] != "y_mm" || &headers[1] != "z_mm" {
        return Err(header_err(
            hline,
            headers.iter().collect::<Vec<_>>().join(","),
        ));
    }
    let (mut pts, mut lines) = (Vec::new(), Vec::new());
    for rec in rdr.records() {
        let rec = rec.map_err(|e| ProfileError::BadNumber {
            file: file.to_string(),
            line: e.position().map_or(0, |p| p.line() as usize),
            text: "unreadable CSV record".into(),
        })?;
        let line = rec.position().map_or(0, |p| p.line() as usize);
        if rec.len() != 2 {
            return Err(ProfileError::BadColumns {
                file: file.to_string(),
                line,
                found: rec.len(),
            });
        }
        pts.push((
            number(&rec[0], file, line)? * 1e-3,
            number(&rec[1], file, line)? * 1e-3,
        ));
        lines.push(line);
    }
    Ok((pts, lines))
}

fn split_columns(line: &str) -> Vec<&str> {
    line.split(|c: char| c.is_whitespace() || c == ',' || c == ';')
        .filter(|t| !t.is_empty())
        .collect()
}

fn is_comment(line: &str) -> bool {
    let t = line.trim_start();
    t.is_empty() || t.starts_with('#') || t.starts_with('%') || t.starts_with("//")
}

fn parse_plain(text: &str, file: &str) -> Result<Points, ProfileError> {
    let (mut pts, mut lines) = (Vec::new(), Vec::new());
    let mut header_allowed = true;
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        if is_comment(raw) {
            continue;
        }
        let cols = split_columns(raw);
        let parsed: Vec<Option<f64>> = cols.iter().map(|c| c.parse::<f64>().ok()).collect();
        if header_allowed && parsed.iter().any(|v| v.is_none()) {
            header_allowed = false; // one header line (column names) is allowed before the data
            continue;
        }
        header_allowed = false;
        if cols.len() != 2 {
            return Err(ProfileError::BadColumns {
                file: file.to_string(),
                line,
                found: cols.len(),
            });
        }
        pts.push((
            number(cols[0], file, line)? * 1e-3,
            number(cols[1], file, line)? * 1e-3,
        ));
        lines.push(line);
    }
    Ok((pts, lines))
}

fn parse_simpack(text: &str, file: &str, kind: ProfileKind) -> Result<Points, ProfileError> {
    let (mut pts, mut lines) = (Vec::new(), Vec::new());
    let mut units_per_m = 1000.0;
    let mut in_points = false;
    let mut saw_points = false;
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let t = raw.trim();
        if t.starts_with('!') || t.starts_with('#') || t.is_empty() {
            continue;
        }
        if t.starts_with("point.begin") {
            in_points = true;
            saw_points = true;
            continue;
        }
        if t.starts_with("point.end") {
            in_points = false;
            continue;
        }
        if in_points {
            let cols = split_columns(t);
            if cols.len() != 2 {
                return Err(ProfileError::BadColumns {
                    file: file.to_string(),
                    line,
                    found: cols.len(),
                });
            }
            pts.push((number(cols[0], file, line)?, number(cols[1], file, line)?));
            lines.push(line);
        } else if let Some(rest) = t.strip_prefix("units.len.f") {
            let v = rest
                .trim_start_matches([' ', '\t', '='])
                .trim_end_matches(';');
            units_per_m = number(v, file, line)?;
            if !(units_per_m.is_finite() && units_per_m > 0.0) {
                return Err(ProfileError::BadNumber {
                    file: file.to_string(),
                    line,
                    text: v.to_string(),
                });
            }
        }
    }
    if !saw_points {
        return Err(ProfileError::TooFewPoints {
            file: file.to_string(),
            found: 0,
        });
    }
    let scale = 1.0 / units_per_m;
    let mut pts: Vec<(f64, f64)> = pts
        .into_iter()
        .map(|(y, z)| (y * scale, z * scale))
        .collect();
    if z_points_down(&pts, kind) {
        pts.iter_mut().for_each(|p| p.1 = -p.1);
    }
    Ok((pts, lines))
}

/// True when the points look like z-down coordinates: in the z-up frame a wheel's flange (the
/// largest excursion from the value at y ≈ 0) lies below the tread, and a rail's head top is
/// its highest point, near y = 0.
fn z_points_down(pts: &[(f64, f64)], kind: ProfileKind) -> bool {
    if pts.len() < 2 {
        return false;
    }
    let near0 = pts
        .iter()
        .min_by(|a, b| a.0.abs().total_cmp(&b.0.abs()))
        .map_or(0.0, |p| p.1);
    let zmax = pts.iter().map(|p| p.1).fold(f64::MIN, f64::max);
    let zmin = pts.iter().map(|p| p.1).fold(f64::MAX, f64::min);
    match kind {
        ProfileKind::Wheel => zmax - near0 > near0 - zmin,
        ProfileKind::Rail => near0 - zmin < zmax - near0,
    }
}

impl Profile {
    /// Reads a profile file, choosing the format from the extension.
    pub fn read(path: &Path, kind: ProfileKind) -> Result<Self, ProfileError> {
        let text = crate::builtin::read_to_string(path).map_err(|source| ProfileError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let name = path.display().to_string();
        parse_profile(&text, ProfileFormat::from_path(path), &name, kind)
    }

    /// The profile as CSV text (`y_mm,z_mm`, profile frame).
    pub fn to_csv(&self) -> String {
        let mut s = String::with_capacity(self.len() * 24);
        s.push_str(&format!(
            "# {} ({:?} profile frame, SPEC §1.1: y toward the field side, z up)\ny_mm,z_mm\n",
            self.name(),
            self.kind()
        ));
        for (&y, &z) in self.y().iter().zip(self.z()) {
            s.push_str(&format!("{:.9},{:.9}\n", y * 1e3, z * 1e3));
        }
        s
    }

    /// The profile as SIMPACK `.prw`/`.prr` text (mm, z down).
    pub fn to_simpack(&self) -> String {
        let mut s = Vec::new();
        let ty = if self.kind() == ProfileKind::Wheel {
            1
        } else {
            0
        };
        let _ = writeln!(
            s,
            "header.begin\n  version  = 1\n  type     = {ty}\nheader.end\nspline.begin\n  approx.smooth = 0.000000\n  comment       = '{}'\n  units.len.f   = 1000.\n  units.ang.f   =    1.\n  point.begin",
            self.name()
        );
        for (&y, &z) in self.y().iter().zip(self.z()) {
            let _ = writeln!(s, "    {:.9}  {:.9}", y * 1e3, -z * 1e3);
        }
        let _ = writeln!(s, "  point.end\nspline.end");
        String::from_utf8(s).unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Export → import reproduces every point to the 1e-9 mm printed precision.
    #[test]
    fn csv_round_trip_gives_the_same_profile() {
        let p = Profile::s1002();
        let q =
            parse_profile(&p.to_csv(), ProfileFormat::Csv, "x.csv", ProfileKind::Wheel).unwrap();
        assert_eq!(p.len(), q.len());
        for i in 0..p.len() {
            assert!((p.y()[i] - q.y()[i]).abs() < 1e-12 && (p.z()[i] - q.z()[i]).abs() < 1e-12);
        }
    }

    #[test]
    fn simpack_and_csv_of_the_same_points_agree() {
        for p in [Profile::s1002(), Profile::uic60()] {
            let a = parse_profile(&p.to_csv(), ProfileFormat::Csv, "a", p.kind()).unwrap();
            let b = parse_profile(&p.to_simpack(), ProfileFormat::Simpack, "b", p.kind()).unwrap();
            for i in 0..a.len() {
                assert!((a.y()[i] - b.y()[i]).abs() < 1e-12 && (a.z()[i] - b.z()[i]).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn plain_text_with_header_and_decreasing_y_reads() {
        let mut t = String::from("% exported\nY Z\n");
        for i in (0..20).rev() {
            t.push_str(&format!("{}\t{}\n", i as f64, -(i as f64) * 0.1));
        }
        let p = parse_profile(&t, ProfileFormat::Plain, "m.txt", ProfileKind::Rail).unwrap();
        assert_eq!(p.len(), 20);
        assert!(p.y()[0] < p.y()[19]);
    }

    #[test]
    fn bad_number_names_the_line() {
        let t = "y_mm,z_mm\n0,0\n1,abc\n";
        let e = parse_profile(t, ProfileFormat::Csv, "f.csv", ProfileKind::Rail).unwrap_err();
        assert!(e.to_string().contains("line 3"), "{e}");
    }
}
