//! Profile update (SPEC §4.3): accumulated normal depth × multiplier m, smoothed, removed from
//! the profile along its local normal, re-gridded onto a uniform grid and validated.
//!
//! **Smoothing** is a conservative kernel smoothing in arc length s along the profile (so a
//! flange face, where ds ≈ 3·dy, is smoothed over the same material length as the tread): each
//! node k's worn area `a_k = d_k·ds_k` is scattered to its neighbours j with weights
//! `K(s_j − s_k)·ds_j / Σ_j K(s_j − s_k)·ds_j`, so `Σ_j d'_j·ds_j = Σ_k a_k` exactly (near the
//! profile ends the kernel is renormalised, nothing leaks out). Kernels: a moving average
//! `K = 1` for |Δs| ≤ w/2, done in O(n) with prefix sums; and a Gaussian of standard deviation σ
//! built as three such box passes of width 2σ (each adds variance (2σ)²/12, so σ² in total; the
//! central-limit construction of Wells, IEEE PAMI 8 (1986) 234–239: support ±3σ, within a few
//! per cent of exp(−Δs²/2σ²)), default σ = 1 mm (FWHM ≈ 2.4 mm: it removes grid-step and
//! strip-step noise, narrower than a contact patch's 10–20 mm); `none` keeps the raw depth.
//!
//! **Removal**: at node (y, z) with slope angle δ = atan(z'), a layer d along the inward normal
//! moves the point to `(y − d·sin δ, z + d·cos δ)` on a wheel (material above the line: the
//! surface rises, rolling radius r0 − z falls by d·cos δ) and to `(y + d·sin δ, z − d·cos δ)`
//! on a rail (material below). The displaced polyline is re-gridded by linear interpolation at
//! multiples of `grid_dy_m` and rebuilt through [`Profile::with_points`], which re-validates it.
//! Where the displaced nodes stop being increasing in y (a layer thick compared with how fast
//! the depth changes along a steep flange face: the offset curve forms a swallowtail), the new
//! surface is the trimmed offset — at each y the displaced segment farthest into the material
//! (the boundary of the union of the removed layers, as in morphological erosion); the removed
//! area is then smaller than Σ d·ds, which `worn_area_m2` still reports (the layer applied). This
//! happens with large multipliers (method IV, m ≥ 200 over 10⁵ km), the error the original
//! study's multiplier comparison measures.

use super::error::{WearError, check};
use super::patch::{RailWearAccumulator, WearAccumulator};
use crate::profile::{Profile, WheelGauge};

/// Smoothing of the depth before removal (module doc); widths in metres of arc length.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Smoothing {
    /// Raw depth.
    None,
    /// Box kernel of total width `width_m` (m).
    MovingAverage {
        /// Full width (m).
        width_m: f64,
    },
    /// Gaussian of standard deviation `sigma_m` (m): three box passes of width 2σ.
    Gaussian {
        /// Standard deviation (m).
        sigma_m: f64,
    },
}

impl Default for Smoothing {
    fn default() -> Self {
        Self::Gaussian { sigma_m: 1e-3 }
    }
}

/// How a profile update is done.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct UpdateOptions {
    /// Multiplier m applied to the accumulated depth (laps per iteration).
    pub multiplier: f64,
    /// Smoothing of the depth (module doc).
    pub smoothing: Smoothing,
    /// Spacing of the re-gridded profile (m).
    pub grid_dy_m: f64,
}

impl Default for UpdateOptions {
    fn default() -> Self {
        Self {
            multiplier: 1.0,
            smoothing: Smoothing::default(),
            grid_dy_m: super::grid::DEFAULT_GRID_DY_M,
        }
    }
}

/// What a wheel profile update removed, and the new gauge.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct UpdateStats {
    /// Largest normal depth removed (m), after multiplier and smoothing.
    pub max_depth_m: f64,
    /// Worn cross-section area Σ d·ds (m²), after multiplier and smoothing.
    pub worn_area_m2: f64,
    /// EN 15313 gauge of the worn wheel (Sh, Sd, qR in mm).
    pub gauge: WheelGauge,
}

/// What a rail profile update removed.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RailUpdateStats {
    /// Largest normal depth removed (m).
    pub max_depth_m: f64,
    /// Worn cross-section area (m²).
    pub worn_area_m2: f64,
}

fn kernel(smoothing: Smoothing) -> Result<Option<(f64, bool)>, WearError> {
    Ok(match smoothing {
        Smoothing::None => None,
        Smoothing::MovingAverage { width_m } => {
            let w = check("moving-average width (m)", "> 0", width_m, |v| v > 0.0)?;
            Some((0.5 * w, false))
        }
        Smoothing::Gaussian { sigma_m } => {
            let s = check("Gaussian sigma (m)", "> 0", sigma_m, |v| v > 0.0)?;
            Some((s, true))
        }
    })
}

/// One conservative box pass of half-width h (m of arc): source k's area a_k is shared
/// equally (per unit arc) by the nodes within h of it, `out_j = Σ_{|s_k − s_j| ≤ h} a_k/n_k`,
/// `n_k = Σ_{|s_j − s_k| ≤ h} ds_j`. O(n) with prefix sums and two moving window bounds.
fn box_pass(s_m: &[f64], ds_m: &[f64], area: &[f64], h: f64, out: &mut [f64], c: &mut [f64]) {
    let n = area.len();
    let (mut lo, mut hi, mut sum_ds) = (0, 0, 0.0);
    for k in 0..n {
        while hi < n && s_m[hi] <= s_m[k] + h {
            sum_ds += ds_m[hi];
            hi += 1;
        }
        while s_m[lo] < s_m[k] - h {
            sum_ds -= ds_m[lo];
            lo += 1;
        }
        c[k] = if sum_ds > 0.0 { area[k] / sum_ds } else { 0.0 };
    }
    let (mut lo, mut hi, mut sum_c) = (0, 0, 0.0);
    for j in 0..n {
        while hi < n && s_m[hi] <= s_m[j] + h {
            sum_c += c[hi];
            hi += 1;
        }
        while s_m[lo] < s_m[j] - h {
            sum_c -= c[lo];
            lo += 1;
        }
        out[j] = sum_c.max(0.0);
    }
}

/// Conservative smoothing (module doc) of `depth` at arc positions `s_m` with cell lengths
/// `ds_m`, scaled by `multiplier`, into `out` (all the same length).
pub fn smooth_depth(
    s_m: &[f64],
    ds_m: &[f64],
    depth: &[f64],
    multiplier: f64,
    smoothing: Smoothing,
    out: &mut [f64],
) -> Result<(), WearError> {
    let n = depth.len();
    let (h, passes) = match kernel(smoothing)? {
        None => {
            for k in 0..n {
                out[k] = depth[k] * multiplier;
            }
            return Ok(());
        }
        Some((half_width, false)) => (half_width, 1),
        Some((sigma, true)) => (sigma, 3),
    };
    let mut area: Vec<f64> = (0..n).map(|k| depth[k] * ds_m[k] * multiplier).collect();
    let mut c = vec![0.0; n];
    for pass in 0..passes {
        box_pass(s_m, ds_m, &area, h, out, &mut c);
        if pass + 1 < passes {
            for k in 0..n {
                area[k] = out[k] * ds_m[k];
            }
        }
    }
    Ok(())
}

struct Removed {
    profile: Profile,
    max_depth_m: f64,
    worn_area_m2: f64,
}

fn remove(
    profile: &Profile,
    grid_y: &[f64],
    s_m: &[f64],
    ds_m: &[f64],
    depth: &[f64],
    opts: &UpdateOptions,
    material_above: bool,
) -> Result<Removed, WearError> {
    check("wear multiplier", ">= 0", opts.multiplier, |v| v >= 0.0)?;
    let dy = check("re-grid spacing (m)", "in (0, 1 mm]", opts.grid_dy_m, |v| {
        v > 0.0 && v <= 1e-3
    })?;
    let (ya, yb) = profile.y_range();
    let (ga, gb) = (grid_y[0], grid_y[grid_y.len() - 1]);
    if ga < ya - 1e-12 || gb > yb + 1e-12 {
        return Err(WearError::GridMismatch {
            profile: profile.name().to_string(),
            grid_min_mm: ga * 1e3,
            grid_max_mm: gb * 1e3,
            y_min_mm: ya * 1e3,
            y_max_mm: yb * 1e3,
        });
    }
    let n = depth.len();
    let mut d = vec![0.0; n];
    smooth_depth(s_m, ds_m, depth, opts.multiplier, opts.smoothing, &mut d)?;
    let side = if material_above { 1.0 } else { -1.0 };
    let mut moved: Vec<(f64, f64)> = Vec::with_capacity(n);
    for k in 0..n {
        let p = profile.eval(grid_y[k]);
        let inv = 1.0 / (1.0 + p.slope * p.slope).sqrt(); // cos δ
        let (sin, cos) = (p.slope * inv, inv);
        moved.push((grid_y[k] - side * d[k] * sin, p.z + side * d[k] * cos));
    }
    let (y0, y1) = (moved[0].0, moved[n - 1].0);
    if y1 <= y0 {
        return Err(WearError::ProfileLoop {
            y_mm: grid_y[n - 1] * 1e3,
            depth_mm: d[n - 1] * 1e3,
        });
    }
    let k0 = (y0 / dy - 1e-9).ceil() as i64;
    let k1 = (y1 / dy + 1e-9).floor() as i64;
    let pts = if moved.windows(2).all(|w| w[1].0 > w[0].0) {
        let mut pts = Vec::with_capacity((k1 - k0 + 1).max(0) as usize);
        let mut i = 0;
        for k in k0..=k1 {
            let y = (k as f64 * dy).clamp(y0, y1);
            while i + 2 < n && moved[i + 1].0 < y {
                i += 1;
            }
            let ((ya, za), (yb, zb)) = (moved[i], moved[i + 1]);
            let t = ((y - ya) / (yb - ya)).clamp(0.0, 1.0);
            pts.push((y, za + t * (zb - za)));
        }
        pts
    } else {
        envelope(&moved, k0, k1, dy, side)
    };
    let new = profile.with_points(&pts)?;
    Ok(Removed {
        profile: new,
        max_depth_m: d.iter().fold(0.0, |m: f64, &v| m.max(v)),
        worn_area_m2: d.iter().zip(ds_m).map(|(a, b)| a * b).sum(),
    })
}

/// The worn surface where the displaced polyline folds over itself (module doc): at every grid
/// y in [y0, y1] the displaced segment farthest into the material (largest z for a wheel,
/// `side` = +1; smallest for a rail, −1) — the trimmed offset curve, i.e. the boundary of the
/// union of the removed layers. O(n): each segment updates only the grid points it spans.
fn envelope(moved: &[(f64, f64)], k0: i64, k1: i64, dy: f64, side: f64) -> Vec<(f64, f64)> {
    let (y0, y1) = (moved[0].0, moved[moved.len() - 1].0);
    let ys: Vec<f64> = (k0..=k1).map(|k| (k as f64 * dy).clamp(y0, y1)).collect();
    let mut z = vec![f64::NEG_INFINITY; ys.len()];
    for w in moved.windows(2) {
        let ((ya, za), (yb, zb)) = if w[0].0 <= w[1].0 {
            (w[0], w[1])
        } else {
            (w[1], w[0])
        };
        let lo = ((ya / dy - 1e-9).ceil() as i64 - k0).max(0);
        let hi = ((yb / dy + 1e-9).floor() as i64 - k0).min(ys.len() as i64 - 1);
        for j in (lo..=hi).map(|j| j as usize) {
            if ys[j] < ya || ys[j] > yb {
                continue;
            }
            let t = if yb > ya {
                (ys[j] - ya) / (yb - ya)
            } else {
                0.0
            };
            let zj = side * (za + t * (zb - za));
            z[j] = z[j].max(zj);
        }
    }
    ys.into_iter()
        .zip(z)
        .filter(|(_, z)| z.is_finite())
        .map(|(y, z)| (y, side * z))
        .collect()
}

/// Removes the accumulated wheel wear (× multiplier, smoothed) from `profile` (module doc);
/// returns the worn, re-gridded, validated profile and the update's statistics.
pub fn update_profile(
    profile: &Profile,
    acc: &WearAccumulator,
    opts: &UpdateOptions,
) -> Result<(Profile, UpdateStats), WearError> {
    let r = remove(
        profile,
        acc.grid_y_m(),
        acc.grid_s_m(),
        acc.cell_length_m(),
        acc.depth_m(),
        opts,
        true,
    )?;
    let gauge = r.profile.wheel_gauge()?;
    Ok((
        r.profile,
        UpdateStats {
            max_depth_m: r.max_depth_m,
            worn_area_m2: r.worn_area_m2,
            gauge,
        },
    ))
}

/// Removes the accumulated rail wear from a rail `profile` (its own frame, material below).
pub fn update_rail_profile(
    profile: &Profile,
    acc: &RailWearAccumulator,
    opts: &UpdateOptions,
) -> Result<(Profile, RailUpdateStats), WearError> {
    let r = remove(
        profile,
        acc.grid_y_m(),
        acc.grid_s_m(),
        acc.cell_length_m(),
        acc.depth_m(),
        opts,
        false,
    )?;
    Ok((
        r.profile,
        RailUpdateStats {
            max_depth_m: r.max_depth_m,
            worn_area_m2: r.worn_area_m2,
        },
    ))
}

#[cfg(test)]
#[path = "update_tests.rs"]
mod tests;
