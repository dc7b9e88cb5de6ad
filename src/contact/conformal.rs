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
//! interpenetration half-width of a patch centred there is `w(δ) = min(t₊, t₋)` with
//! `g(t₊) = g(−t₋) = δ` (first crossings either side; the profile's end counts as an infinite
//! gap), i.e. the first crossing of the envelope `G(t) = max_{|s| ≤ t} g(s)`. If Hertz gives
//! `b ≤ w(δ)` — always for a quadratic gap, since the Hertz ellipse lies inside the
//! interpenetration ellipse `A x² + B y² < δ` — the patch is returned unchanged (bit-identical).
//! Otherwise the lateral curvature is raised to the smallest `B_eff ≥ B` with
//! `b(B_eff) ≤ w(δ(B_eff))` (bisection in ln B: raising B narrows b and deepens δ, so the two
//! meet), i.e. an equivalent Hertz ellipse whose width is its own interpenetration width. The
//! normal load is conserved: the patch is Hertz's at the same N, so p0 = 3N/(2πab) rises as b
//! falls. The envelope is sampled once per patch (step b_Hertz/40, 0.02–0.25 mm) and reused by
//! every trial of the bisection. Limitations: the patch stays centred at the rigid contact point
//! (the interpenetration interval may be off-centre by ½|t₊ − t₋|; centring it would widen the
//! patch to ½(t₊ + t₋)), and the table's load scaling (a, b ∝ N^{1/3}) is exact only for the
//! unbounded patch.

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

/// One profile's normal deviation (m, +z side positive) from its tangent at the contact point,
/// at tangent offset t: solve `c·(d + s₀·(z(y₀+d) − z₀)) = t` for the lateral offset d by Newton,
/// warm-started from the previous offset (the march moves outward in small steps, so 1–2
/// iterations suffice).
#[derive(Clone, Copy)]
struct Tangent<'a> {
    p: &'a Profile,
    y0: f64,
    z0: f64,
    s0: f64,
    c: f64,
    lo: f64,
    hi: f64,
    /// The last two solved (t, d), newest last, for the start of the next solve.
    prev: [(f64, f64); 2],
    solved: u8,
}

impl<'a> Tangent<'a> {
    fn new(p: &'a Profile, y0: f64) -> Self {
        let e0 = p.eval(y0);
        let (lo, hi) = p.y_range();
        Self {
            p,
            y0,
            z0: e0.z,
            s0: e0.slope,
            c: 1.0 / (1.0 + e0.slope * e0.slope).sqrt(),
            lo,
            hi,
            prev: [(0.0, 0.0); 2],
            solved: 0,
        }
    }

    /// `None` beyond the profile's ends or where it turns back over itself.
    fn deviation(&mut self, t: f64) -> Option<f64> {
        // Start: the parabola through (0, 0) and the last two solutions (error O(h³) along the
        // march), the line through the last one, or the tangent's own offset.
        let [(t1, d1), (t2, d2)] = self.prev;
        let mut d = match self.solved {
            0 => t * self.c,
            1 => d2 * (t / t2),
            _ => d1 * t * (t - t2) / (t1 * (t1 - t2)) + d2 * t * (t - t1) / (t2 * (t2 - t1)),
        };
        for _ in 0..8 {
            let y = self.y0 + d;
            if !(self.lo..=self.hi).contains(&y) {
                return None;
            }
            let e = self.p.eval(y);
            let f = self.c * (d + self.s0 * (e.z - self.z0)) - t;
            let df = self.c * (1.0 + self.s0 * e.slope);
            if df < 0.05 {
                return None;
            }
            let step = f / df;
            if step.abs() < 1e-10 {
                // Converged: the deviation at d, from this evaluation (the step left out moves
                // it by |Δslope·step| < 1e-10 m, ≪ any approach δ of 1e-6 m and more).
                self.push(t, d);
                return Some(self.c * (e.z - self.z0 - self.s0 * d));
            }
            d -= step;
        }
        let y = self.y0 + d;
        if !(self.lo..=self.hi).contains(&y) {
            return None;
        }
        self.push(t, d);
        Some(self.c * (self.p.eval(y).z - self.z0 - self.s0 * d))
    }

    fn push(&mut self, t: f64, d: f64) {
        if self.solved > 0 && t == self.prev[1].0 {
            return;
        }
        self.prev = [self.prev[1], (t, d)];
        self.solved = (self.solved + 1).min(2);
    }
}

impl ContactGap<'_> {
    /// Undeformed gap (m) at tangent offset t (m); +∞ beyond either profile's end.
    pub fn gap_m(&self, t_m: f64) -> f64 {
        let w = Tangent::new(self.wheel, self.y_wheel_m).deviation(t_m);
        let r = Tangent::new(self.rail, self.y_rail_m).deviation(t_m);
        match (w, r) {
            (Some(w), Some(r)) => w - r,
            _ => f64::INFINITY,
        }
    }
}

/// Samples of the gap envelope a patch can be tested against (at most this many steps a side).
const MAX_STEPS: usize = 1024;

/// The gap envelope `G(t_k) = max_{|t| ≤ t_k} g(t)` on the grid t_k = k·h, marched outward on
/// demand and kept, so every trial patch of the bisection reuses the samples of the ones before
/// (no allocation: a fixed array on the stack). A patch of half-width b at approach δ fits
/// inside the interpenetration zone iff the first crossing G = δ (linear interpolation; the
/// last finite sample where a profile ends) lies at or beyond b.
struct GapEnvelope<'a> {
    sides: [[Tangent<'a>; 2]; 2],
    h: f64,
    n: usize,
    env: [f64; MAX_STEPS + 1],
}

impl<'a> GapEnvelope<'a> {
    /// Step limit/40 clamped to 0.02–0.25 mm, `limit` the widest patch that will be tested.
    fn new(gap: &ContactGap<'a>, limit_m: f64) -> Self {
        let w = Tangent::new(gap.wheel, gap.y_wheel_m);
        let r = Tangent::new(gap.rail, gap.y_rail_m);
        Self {
            sides: [[w, r], [w, r]],
            h: (limit_m / 40.0).clamp(2e-5, 2.5e-4),
            n: 0,
            env: [0.0; MAX_STEPS + 1],
        }
    }

    fn extend(&mut self) {
        let t = (self.n + 1) as f64 * self.h;
        let mut g = self.env[self.n];
        for (k, dir) in [1.0, -1.0].into_iter().enumerate() {
            let [w, r] = &mut self.sides[k];
            let gk = match (w.deviation(dir * t), r.deviation(dir * t)) {
                (Some(w), Some(r)) => w - r,
                _ => f64::INFINITY,
            };
            g = g.max(gk);
        }
        self.n += 1;
        self.env[self.n] = g;
    }

    /// Whether a patch of half-width `b_m` at approach `approach_m` fits (struct doc).
    fn fits(&mut self, approach_m: f64, b_m: f64) -> bool {
        while (self.n as f64) * self.h < b_m && self.env[self.n] < approach_m {
            if self.n == MAX_STEPS {
                return false;
            }
            self.extend();
        }
        let k = self.env[..=self.n].partition_point(|&g| g < approach_m);
        if k > self.n {
            return true;
        }
        let (g0, g1) = (self.env[k - 1], self.env[k]);
        let t0 = (k - 1) as f64 * self.h;
        let crossing = if g1.is_finite() {
            t0 + (approach_m - g0) / (g1 - g0) * self.h
        } else {
            t0
        };
        crossing >= b_m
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
    if patch.is_unloaded() {
        return Ok(out(patch, false));
    }
    let mut env = GapEnvelope::new(gap, patch.b_m);
    if env.fits(patch.approach_m, patch.b_m) {
        return Ok(out(patch, false));
    }
    let mut at = |b_per_m: f64| -> Result<(HertzPatch, bool), ContactError> {
        let c = PrincipalCurvatures {
            a_per_m: curv.a_per_m,
            b_per_m,
        };
        let p = hertz_patch(normal_load_n, &c, mat)?;
        let fits = env.fits(p.approach_m, p.b_m);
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
        // b ∝ B^(-1/2…-1/3): 1e-7 in B is ≪ the march's interpolation error in b.
        if hi / lo - 1.0 < 1e-7 {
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
