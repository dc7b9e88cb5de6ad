//! Track irregularities (SPEC §5.2): four channels as functions of s, in metres inside —
//! lateral alignment (positive toward +y, the left), vertical level (positive up), cross-level
//! (height of the right rail minus the left one, positive like superelevation) and gauge
//! deviation (positive = wider). Per rail, with e the rail-centre distance:
//! `z_right = v + c/2`, `z_left = v − c/2`, `y_left = a + g/2`, `y_right = a − g/2`.
//!
//! Sources: the measured CSV format (`irregularity_csv.rs`), or PSD synthesis (`synth.rs`).
//! Optional processing at load: a wavelength band-pass (resampled onto a uniform grid at the
//! median spacing, end-to-end linear trend removed so the periodic extension is continuous, then
//! an FFT brick-wall filter keeping λ_min ≤ λ ≤ λ_max) and mean removal (trapezoidal mean in s).
//! Lookups interpolate linearly or by natural cubic spline and wrap s onto the file's span
//! `[s_0, s_last)` (period `s_last − s_0`), so laps repeat the record.

use super::error::IrregularityError;
use super::interp::Grid4;
use super::irregularity_csv;
use super::process::{band_pass, trapezoid_mean};
use super::sample::{Interpolation, IrregularityOptions, IrregularitySample};
use std::path::Path;

/// Irregularities along the track, ready for allocation-free lookups.
#[derive(Debug, Clone)]
pub struct Irregularity {
    name: String,
    grid: Grid4,
    s0_m: f64,
    period_m: f64,
    comments: Vec<String>,
    warnings: Vec<String>,
}

impl Irregularity {
    /// Reads a measured-format CSV (mm, `s_m` in m) and applies `opts`; warnings (missing or
    /// unknown columns) are kept in [`Irregularity::warnings`].
    pub fn from_csv(path: &Path, opts: &IrregularityOptions) -> Result<Self, IrregularityError> {
        let text =
            crate::builtin::read_to_string(path).map_err(|source| IrregularityError::Io {
                path: path.to_path_buf(),
                source,
            })?;
        Self::from_csv_str(&text, &path.display().to_string(), opts)
    }

    /// Parses CSV text; `name` labels it in errors and warnings.
    pub fn from_csv_str(
        text: &str,
        name: &str,
        opts: &IrregularityOptions,
    ) -> Result<Self, IrregularityError> {
        let raw = irregularity_csv::parse(text, name)?;
        let mut irr = Self::from_samples(name, raw.s_m, raw.values_m, opts)?;
        irr.comments = raw.comments;
        irr.warnings = raw.warnings;
        Ok(irr)
    }

    /// Builds from samples (s in m strictly increasing, values in m) and applies `opts`.
    pub fn from_samples(
        name: &str,
        s_m: Vec<f64>,
        values_m: Vec<[f64; 4]>,
        opts: &IrregularityOptions,
    ) -> Result<Self, IrregularityError> {
        let invalid = |what: String| IrregularityError::Invalid {
            file: name.to_string(),
            what,
        };
        if s_m.len() < 2 || s_m.len() != values_m.len() {
            return Err(invalid(format!(
                "needs at least 2 samples with as many values ({} s, {} values)",
                s_m.len(),
                values_m.len()
            )));
        }
        if let Some(i) = (1..s_m.len()).find(|&i| s_m[i] <= s_m[i - 1] || s_m[i].is_nan()) {
            return Err(invalid(format!(
                "s must increase strictly: sample {i} has s = {} after {}",
                s_m[i],
                s_m[i - 1]
            )));
        }
        if s_m
            .iter()
            .chain(values_m.iter().flatten())
            .any(|v| !v.is_finite())
        {
            return Err(invalid("a value is not finite".into()));
        }
        let (mut s_m, mut values_m) = (s_m, values_m);
        if let Some(band) = opts.band_m {
            (s_m, values_m) = band_pass(name, &s_m, &values_m, band, opts.interpolation)?;
        }
        if opts.zero_mean {
            let mean = trapezoid_mean(&s_m, &values_m);
            for v in &mut values_m {
                for c in 0..4 {
                    v[c] -= mean[c];
                }
            }
        }
        let s0_m = s_m[0];
        let period_m = s_m[s_m.len() - 1] - s0_m;
        Ok(Self {
            name: name.to_string(),
            grid: Grid4::new(s_m, values_m, opts.interpolation == Interpolation::Cubic),
            s0_m,
            period_m,
            comments: Vec::new(),
            warnings: Vec::new(),
        })
    }

    /// The channels at `s_m`, wrapped onto `[s_0, s_last)`. Allocation-free.
    #[inline]
    pub fn at(&self, s_m: f64) -> IrregularitySample {
        let d = s_m - self.s0_m;
        let u = if (0.0..self.period_m).contains(&d) {
            s_m
        } else {
            // floor-based reduction (cheaper than fmod); rounding may land on the period itself,
            // which the interpolant handles (it is the last sample).
            self.s0_m + (d - super::interp::fast_floor(d / self.period_m) * self.period_m)
        };
        let [a, v, c, g] = self.grid.eval(u);
        IrregularitySample {
            lateral_m: a,
            vertical_m: v,
            crosslevel_m: c,
            gauge_m: g,
        }
    }

    /// Length of the record, the wrap period (m).
    pub fn length_m(&self) -> f64 {
        self.period_m
    }
    /// First s of the record (m).
    pub fn start_m(&self) -> f64 {
        self.s0_m
    }
    /// Name (file path or label).
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Sample positions (m).
    pub fn s_m(&self) -> &[f64] {
        self.grid.s()
    }
    /// Sample values `[lateral, vertical, crosslevel, gauge]` (m).
    pub fn values_m(&self) -> &[[f64; 4]] {
        self.grid.values()
    }
    /// Warnings from reading (missing channels set to zero, ignored columns).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }
    /// The file's `#` comment lines (without the `#`).
    pub fn comments(&self) -> &[String] {
        &self.comments
    }
    /// Replaces the comment lines written by [`Irregularity::write_csv`].
    pub fn set_comments(&mut self, comments: Vec<String>) {
        self.comments = comments;
    }
    /// The value of a `key = value` comment line, if present.
    pub fn comment_value(&self, key: &str) -> Option<&str> {
        self.comments.iter().find_map(|c| {
            let (k, v) = c.split_once('=')?;
            (k.trim() == key).then(|| v.trim())
        })
    }
    /// RMS of each channel over the record (trapezoidal in s, about zero) (m).
    pub fn rms_m(&self) -> [f64; 4] {
        let sq: Vec<[f64; 4]> = self
            .values_m()
            .iter()
            .map(|v| [v[0] * v[0], v[1] * v[1], v[2] * v[2], v[3] * v[3]])
            .collect();
        trapezoid_mean(self.s_m(), &sq).map(f64::sqrt)
    }

    /// Writes the measured format: comments, header, s in m (µm resolution) and channels in mm
    /// with 4 decimals (0.1 µm, far below measurement resolution), atomically.
    pub fn write_csv(&self, path: &Path) -> Result<(), IrregularityError> {
        use std::fmt::Write;
        let mut text = String::new();
        for c in &self.comments {
            let _ = writeln!(text, "# {c}");
        }
        text.push_str("s_m,lateral_mm,vertical_mm,crosslevel_mm,gauge_mm\n");
        for (s, v) in self.s_m().iter().zip(self.values_m()) {
            let s_text = format!("{s:.6}");
            let s_text = s_text.trim_end_matches('0').trim_end_matches('.');
            let _ = write!(text, "{s_text}");
            for x in v {
                let mm = x * 1e3;
                // Avoid "-0.0000" for tiny negatives so the file reads cleanly.
                let mm = if mm.abs() < 5e-5 { 0.0 } else { mm };
                let _ = write!(text, ",{mm:.4}");
            }
            text.push('\n');
        }
        crate::output::write_atomic(path, text.as_bytes())?;
        Ok(())
    }
}
