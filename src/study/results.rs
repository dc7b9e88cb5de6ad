//! A finished wear run's stored results read back from its folder (what `wheelwear wear` wrote:
//! `summary.json`, `wear_*.csv`, `profile_*.csv`, `profile_new_*.csv`, `evolution.csv`,
//! `classes.csv`, `lateral.csv`, `sections.csv`), and the worn-area error of SPEC §7 between two runs:
//! `Error% = (Σ_j D_m,j − Σ_j D_ref,j) / Σ_j D_ref,j × 100`, the sums over the profile grid j.

use super::StudyError;
use std::path::Path;

/// One curve per wheel: y (mm, profile frame) and a value (mm).
#[derive(Debug, Clone, PartialEq)]
pub struct WheelCurve {
    /// Wheel label (`1L`, `1R`, `2L`, …).
    pub wheel: String,
    /// Profile y (mm).
    pub y_mm: Vec<f64>,
    /// Depth or z (mm).
    pub v_mm: Vec<f64>,
}

/// What a run left on disk.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// `summary.json`.
    pub summary: serde_json::Value,
    /// Wear depth per wheel.
    pub depth: Vec<WheelCurve>,
    /// Profiles the run started from, per wheel.
    pub profile_new: Vec<WheelCurve>,
    /// Worn profiles, per wheel.
    pub profile_worn: Vec<WheelCurve>,
    /// `evolution.csv` columns.
    pub evolution_columns: Vec<String>,
    /// `evolution.csv` rows.
    pub evolution: Vec<Vec<f64>>,
    /// `classes.csv` rows (class, wheelset, y_min, y_max, y, count, then Tγ and share of the
    /// wear per side when written), methods I–IV.
    pub classes: Vec<Vec<f64>>,
    /// `lateral.csv` rows (wheelset, y_min_mm, y_max_mm, samples); empty for older runs.
    pub lateral: Vec<Vec<f64>>,
    /// `sections.csv` rows; empty for older runs.
    pub sections: Vec<SectionResult>,
}

/// One row of a run's `sections.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionResult {
    /// Segment number from 1.
    pub segment: usize,
    /// `straight`, `clothoid`, `curve`.
    pub kind: String,
    /// Signed curve radius (m).
    pub radius_m: Option<f64>,
    /// Segment length (m).
    pub length_m: f64,
    /// Wheel label.
    pub wheel: String,
    /// Mean Tγ (N).
    pub t_gamma_mean_n: f64,
    /// Mass per lap (mg).
    pub mass_mg_per_lap: f64,
    /// Share of the wheel's lap mass.
    pub share_of_wear: f64,
}

fn read_sections(path: &Path) -> Result<Vec<SectionResult>, StudyError> {
    let mut r = csv::Reader::from_path(path).map_err(|e| err(path, e.to_string()))?;
    let mut out = Vec::new();
    for (i, rec) in r.records().enumerate() {
        let rec = rec.map_err(|e| err(path, e.to_string()))?;
        let f = |k: usize| rec.get(k).and_then(|x| x.trim().parse::<f64>().ok());
        let bad = || err(path, format!("line {}: expected 9 fields", i + 2));
        out.push(SectionResult {
            segment: f(0).ok_or_else(bad)? as usize,
            kind: rec.get(1).ok_or_else(bad)?.to_string(),
            radius_m: f(2),
            length_m: f(3).unwrap_or(f64::NAN),
            wheel: rec.get(4).ok_or_else(bad)?.to_string(),
            t_gamma_mean_n: f(5).unwrap_or(f64::NAN),
            mass_mg_per_lap: f(7).unwrap_or(f64::NAN),
            share_of_wear: f(8).unwrap_or(f64::NAN),
        });
    }
    Ok(out)
}

impl RunResult {
    /// Number of wheels.
    pub fn wheels(&self) -> usize {
        self.depth.len()
    }
    /// A number of `summary.json` by JSON pointer (`/max_depth_mm/left`).
    pub fn number(&self, pointer: &str) -> Option<f64> {
        self.summary.pointer(pointer).and_then(|v| v.as_f64())
    }
    /// A column of `evolution.csv`.
    pub fn evolution_column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.evolution_columns.iter().position(|c| c == name)?;
        Some(self.evolution.iter().map(|r| r[i]).collect())
    }
}

fn err(path: &Path, message: impl Into<String>) -> StudyError {
    StudyError::Results {
        path: path.display().to_string(),
        message: message.into(),
    }
}

/// Reads a CSV of numbers: (header, rows).
fn read_numbers(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), StudyError> {
    let mut r = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(path)
        .map_err(|e| err(path, e.to_string()))?;
    let header: Vec<String> = r
        .headers()
        .map_err(|e| err(path, e.to_string()))?
        .iter()
        .map(str::to_string)
        .collect();
    let mut rows = Vec::new();
    for (i, rec) in r.records().enumerate() {
        let rec = rec.map_err(|e| err(path, e.to_string()))?;
        let row = rec
            .iter()
            .map(|x| match x.trim() {
                "" | "NaN" | "nan" => Ok(f64::NAN),
                t => t.parse::<f64>(),
            })
            .collect::<Result<Vec<f64>, _>>()
            .map_err(|e| err(path, format!("line {}: {e}", i + 2)))?;
        rows.push(row);
    }
    Ok((header, rows))
}

fn curve(path: &Path, wheel: &str) -> Result<WheelCurve, StudyError> {
    let (h, rows) = read_numbers(path)?;
    if h.len() < 2 {
        return Err(err(path, "expected two columns"));
    }
    Ok(WheelCurve {
        wheel: wheel.to_string(),
        y_mm: rows.iter().map(|r| r[0]).collect(),
        v_mm: rows.iter().map(|r| r[1]).collect(),
    })
}

fn file(kind: &str, w: usize, side: &str) -> String {
    if w == 0 {
        format!("{kind}_{side}.csv")
    } else {
        format!("{kind}_ws{}_{side}.csv", w + 1)
    }
}

/// Reads the results a finished run wrote into `dir`.
pub fn load_run(dir: &Path) -> Result<RunResult, StudyError> {
    let sp = dir.join("summary.json");
    let text = std::fs::read(&sp).map_err(|e| err(&sp, e.to_string()))?;
    let summary: serde_json::Value =
        serde_json::from_slice(&text).map_err(|e| err(&sp, e.to_string()))?;
    let n_wheels = summary
        .get("per_wheel")
        .and_then(|v| v.as_array())
        .map_or(2, Vec::len);
    let mut depth = Vec::new();
    let mut profile_new = Vec::new();
    let mut profile_worn = Vec::new();
    for k in 0..n_wheels {
        let (w, side) = (k / 2, if k % 2 == 0 { "left" } else { "right" });
        let label = crate::longterm::wheel_label(w, k % 2);
        depth.push(curve(&dir.join(file("wear", w, side)), &label)?);
        profile_worn.push(curve(&dir.join(file("profile", w, side)), &label)?);
        profile_new.push(curve(&dir.join(file("profile_new", w, side)), &label)?);
    }
    let (evolution_columns, evolution) = read_numbers(&dir.join("evolution.csv"))?;
    let cp = dir.join("classes.csv");
    let classes = if cp.exists() {
        read_numbers(&cp)?.1
    } else {
        Vec::new()
    };
    let lp = dir.join("lateral.csv");
    let lateral = if lp.exists() {
        read_numbers(&lp)?.1
    } else {
        Vec::new()
    };
    let sp = dir.join("sections.csv");
    let sections = if sp.exists() {
        read_sections(&sp)?
    } else {
        Vec::new()
    };
    Ok(RunResult {
        summary,
        depth,
        profile_new,
        profile_worn,
        evolution_columns,
        evolution,
        classes,
        lateral,
        sections,
    })
}

/// SPEC §7's worn-area error of `run` against `reference` (%): the depths summed over the
/// profile grid. The reference is interpolated linearly onto the run's grid when the grids
/// differ. `None` when the reference has no wear.
pub fn error_percent(run: &WheelCurve, reference: &WheelCurve) -> Option<f64> {
    let same_grid = run.y_mm.len() == reference.y_mm.len()
        && run
            .y_mm
            .iter()
            .zip(&reference.y_mm)
            .all(|(a, b)| (a - b).abs() < 1e-9);
    let sum_run: f64 = run.v_mm.iter().sum();
    let sum_ref: f64 = if same_grid {
        reference.v_mm.iter().sum()
    } else {
        run.y_mm.iter().map(|&y| interpolate(reference, y)).sum()
    };
    (sum_ref > 0.0).then(|| (sum_run - sum_ref) / sum_ref * 100.0)
}

/// Linear interpolation of a curve at `y` (0 outside it: no wear beyond the grid).
fn interpolate(c: &WheelCurve, y: f64) -> f64 {
    let n = c.y_mm.len();
    if n == 0 || y < c.y_mm[0] || y > c.y_mm[n - 1] {
        return 0.0;
    }
    let i = c.y_mm.partition_point(|&v| v <= y).clamp(1, n - 1);
    let (y0, y1) = (c.y_mm[i - 1], c.y_mm[i]);
    let t = if y1 > y0 { (y - y0) / (y1 - y0) } else { 0.0 };
    c.v_mm[i - 1] + t * (c.v_mm[i] - c.v_mm[i - 1])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(y: &[f64], v: &[f64]) -> WheelCurve {
        WheelCurve {
            wheel: "1L".into(),
            y_mm: y.to_vec(),
            v_mm: v.to_vec(),
        }
    }

    /// Doubling every depth is +100 % exactly (sums of binary-exact numbers).
    #[test]
    fn doubled_depth_is_plus_one_hundred_percent() {
        let r = c(&[0.0, 1.0, 2.0], &[0.25, 0.5, 0.25]);
        let m = c(&[0.0, 1.0, 2.0], &[0.5, 1.0, 0.5]);
        assert_eq!(error_percent(&m, &r), Some(100.0));
        assert_eq!(error_percent(&r, &r), Some(0.0));
    }

    /// A reference on a grid twice as fine, linear in y, interpolates exactly onto the coarse
    /// grid: the error is 0 to rounding (1e-12 is a few ulps of the sums).
    #[test]
    fn reference_on_another_grid_is_interpolated() {
        let r = c(&[0.0, 0.5, 1.0, 1.5, 2.0], &[0.0, 0.5, 1.0, 1.5, 2.0]);
        let m = c(&[0.0, 1.0, 2.0], &[0.0, 1.0, 2.0]);
        assert!(error_percent(&m, &r).unwrap().abs() < 1e-12);
    }

    /// No reference wear gives no error rather than a division by zero.
    #[test]
    fn unworn_reference_gives_no_error() {
        let r = c(&[0.0, 1.0], &[0.0, 0.0]);
        assert_eq!(error_percent(&r, &r), None);
    }
}
