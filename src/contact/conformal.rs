//! Hertz patches bounded by the real gap between the profiles (near-conformal contact).
//!
//! Hertz's ellipse rests on a quadratic gap `g(y) = B y²` with `B = ½(1/ρ_w + 1/ρ_r)` taken at
//! the contact point. On worn, near-conformal treads the transverse curvature sum tends to zero,
//! so the lateral semi-axis `b ∝ B^{-1/3}`-ish grows without bound (151 mm was seen on a worn
//! 1:40 tread) although the profiles separate a few millimetres away. A real patch can never be
//! wider than the zone where the undeformed gap is smaller than the elastic approach δ: the
//! interpenetration region of the rigid bodies. That is the idea of the semi-Hertzian and
//! multi-Hertzian methods — Piotrowski & Kik (2008), "A simplified model of wheel/rail contact
//! mechanics for non-Hertzian problems and its application in rail vehicle dynamic simulations",
//! Vehicle System Dynamics 46:27–48 (contact area from the interpenetration region); Ayasse &
//! Chollet (2005), "Determination of the wheel rail contact patch in semi-Hertzian conditions"
//! (STRIPES), VSD 43:161–172.
//!
//! Here the Hertz ellipse is kept (FASTSIM and the wear mapping need one) and only bounded:
//! with the exact gap `g(t) = h_w(t) − h_r(t)`, `h` the deviation of each profile (its own frame,
//! z up) from its tangent at the contact point, measured along the common tangent t, the
//! interpenetration half-width is `w(δ) = ½(t₊ + t₋)` with `g(t₊) = g(−t₋) = δ` (first crossings
//! either side; the profile's end counts as an infinite gap). If Hertz gives `b ≤ w(δ)` — always
//! for a quadratic gap, since the Hertz ellipse lies inside the interpenetration ellipse
//! `A x² + B y² < δ` — the patch is returned unchanged (bit-identical). Otherwise the lateral
//! curvature is raised to the smallest `B_eff ≥ B` with `b(B_eff) ≤ w(δ(B_eff))` (bisection in
//! ln B: raising B narrows b and deepens δ, so the two meet), i.e. an equivalent Hertz ellipse
//! whose width is its own interpenetration width. The normal load is conserved: the patch is
//! Hertz's at the same N, so p0 = 3N/(2πab) rises as b falls. Limitations: the patch stays
//! centred at the rigid contact point (the interpenetration interval may be off-centre by
//! ½|t₊ − t₋|), and the table's load scaling (a, b ∝ N^{1/3}) is exact only for the unbounded
//! patch.

use super::error::ContactError;
use super::hertz::{HertzPatch, MAX_CURVATURE_RATIO, PrincipalCurvatures, hertz_patch};
use super::material::Material;
use crate::profile::Profile;

/// The two profiles around one contact point, each in its own frame (lateral y increasing in the
/// same physical direction for wheel and rail, z up; wheel z is the radius reduction).
#[derive(Debug, Clone, Copy)]
pub struct ContactGap<'a> {
    /// Wheel profile (wheel profile frame).
    pub wheel: &'a Profile,
    /// Contact point on the wheel profile (m).
    pub y_wheel_m: f64,
    /// Inclined rail profile (the geometry's rail frame).
    pub rail: &'a Profile,
    /// Contact point on the rail profile (m).
    pub y_rail_m: f64,
}

/// Normal deviation (m, +z side positive) of `p` from its tangent at `y0`, at tangent offset t
/// (m); `None` beyond the profile's ends or where it turns back over itself.
fn deviation(p: &Profile, y0: f64, t: f64) -> Option<f64> {
    let e0 = p.eval(y0);
    let c = 1.0 / (1.0 + e0.slope * e0.slope).sqrt();
    let (lo, hi) = p.y_range();
    let mut d = t * c;
    for _ in 0..6 {
        let y = y0 + d;
        if !(lo..=hi).contains(&y) {
            return None;
        }
        let e = p.eval(y);
        let f = c * (d + e0.slope * (e.z - e0.z)) - t;
        let df = c * (1.0 + e0.slope * e.slope);
        if df < 0.05 {
            return None;
        }
        d -= f / df;
    }
    let y = y0 + d;
    if !(lo..=hi).contains(&y) {
        return None;
    }
    Some(c * (p.eval(y).z - e0.z - e0.slope * d))
}

impl ContactGap<'_> {
    /// Undeformed gap (m) at tangent offset t (m); +∞ beyond either profile's end.
    pub fn gap_m(&self, t_m: f64) -> f64 {
        match (
            deviation(self.wheel, self.y_wheel_m, t_m),
            deviation(self.rail, self.y_rail_m, t_m),
        ) {
            (Some(w), Some(r)) => w - r,
            _ => f64::INFINITY,
        }
    }

    /// Half-width (m) of the interval around t = 0 where the gap stays below `approach_m`,
    /// capped at `limit_m` per side; marched in steps of `limit/40` (0.02–0.25 mm) with linear
    /// interpolation at the crossing.
    pub fn interpenetration_half_width_m(&self, approach_m: f64, limit_m: f64) -> f64 {
        let h = (limit_m / 40.0).clamp(2e-5, 2.5e-4);
        let mut ext = [limit_m; 2];
        for (k, dir) in [1.0, -1.0].into_iter().enumerate() {
            let (mut t, mut g) = (0.0, 0.0);
            while t < limit_m {
                let tn = (t + h).min(limit_m);
                let gn = self.gap_m(dir * tn);
                if gn >= approach_m {
                    ext[k] = if gn.is_finite() {
                        t + (approach_m - g) / (gn - g) * (tn - t)
                    } else {
                        t
                    };
                    break;
                }
                (t, g) = (tn, gn);
            }
        }
        0.5 * (ext[0] + ext[1])
    }
}

/// A patch and how it was obtained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundedPatch {
    /// The contact ellipse.
    pub patch: HertzPatch,
    /// The local curvatures were not Hertz-admissible: raised to 5 % of the larger one.
    pub regularised: bool,
    /// The lateral semi-axis was bounded by the interpenetration width (module doc).
    pub gap_bounded: bool,
}

/// Hertz patch at load N (N) with the near-conformal handling every caller shares: the 5 %
/// curvature floor when Hertz rejects the local curvatures, then (with the profiles) the
/// interpenetration bound of the module doc.
pub fn contact_patch(
    normal_load_n: f64,
    curv: &PrincipalCurvatures,
    mat: &Material,
    gap: Option<&ContactGap>,
) -> Result<BoundedPatch, ContactError> {
    let (patch, curv, regularised) = match hertz_patch(normal_load_n, curv, mat) {
        Ok(p) => (p, *curv, false),
        Err(_) => {
            let r = curv.regularised(0.05)?;
            (hertz_patch(normal_load_n, &r, mat)?, r, true)
        }
    };
    let out = |patch, gap_bounded| BoundedPatch {
        patch,
        regularised,
        gap_bounded,
    };
    let Some(gap) = gap else {
        return Ok(out(patch, false));
    };
    if patch.is_unloaded()
        || gap.interpenetration_half_width_m(patch.approach_m, patch.b_m) >= patch.b_m
    {
        return Ok(out(patch, false));
    }
    let at = |b_per_m: f64| -> Result<(HertzPatch, bool), ContactError> {
        let c = PrincipalCurvatures {
            a_per_m: curv.a_per_m,
            b_per_m,
        };
        let p = hertz_patch(normal_load_n, &c, mat)?;
        let fits = gap.interpenetration_half_width_m(p.approach_m, p.b_m) >= p.b_m;
        Ok((p, fits))
    };
    // Bracket: lo does not fit, hi fits (raising B narrows b and deepens δ).
    let b_max = curv.a_per_m * MAX_CURVATURE_RATIO * 0.999;
    let mut lo = curv.b_per_m;
    let mut hi = lo;
    let mut best = loop {
        hi = (hi * 2.0).min(b_max);
        let (p, fits) = at(hi)?;
        if fits || hi >= b_max {
            break p;
        }
        lo = hi;
    };
    for _ in 0..80 {
        if hi / lo - 1.0 < 1e-10 {
            break;
        }
        let mid = (lo * hi).sqrt();
        let (p, fits) = at(mid)?;
        if fits {
            hi = mid;
            best = p;
        } else {
            lo = mid;
        }
    }
    Ok(out(best, true))
}

#[cfg(test)]
#[path = "conformal_tests.rs"]
mod tests;
