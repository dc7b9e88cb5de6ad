//! Hidden minima: local minima of the gap H that the coarse scan (spacing s = 0.5 mm) does not
//! sample as discrete minima, found by branch and bound on a curvature bound.
//!
//! The scan refines each discrete minimum k inside its bracket [y_{k−1}, y_{k+1}]. A worn
//! profile can hold a lower minimum between two samples outside every bracket: on the worn
//! Y25 flange root (`tests/data/y25_iter23_ws4_*`) H ripples with a ~0.7 mm period and ~10 µm
//! amplitude, and the minimum at y_w = −33.68 mm lies in [−34.0, −33.5] mm while the samples
//! −34.5 and −34.0 mm are within 1e-11 m of each other: whichever of them is the lower decides
//! whether the bracket covers that minimum. The scan's lowest minimum then jumped by 5.8 µm as
//! the roll changed by 1e-17 rad, the roll function F of the search was discontinuous, and the
//! search could not converge.
//!
//! Bound: on [a, b] the error of H against its chord e = H − chord has e(a) = e(b) = 0 and
//! e'' = H'' ≤ M, so e + M(x − a)(b − x)/2 is concave and ≥ 0: H ≥ min(H(a), H(b)) − M(b − a)²/8.
//! Only positive curvature lets H dip below its samples. M is an upper bound of
//! `H'' = w''c − z_r''u'² + z_r'w''n` (`side`), `u' = c − w'n`, by interval arithmetic over
//! the signed ranges of w'', w' on [a, b] and of z_r'', z_r' over the rail positions [a, b]
//! maps to (the chord of u widened by its bow |w''n|(b − a)²/8). Unlike |w''| + |z_r''| this
//! lets the conformal curvatures of tread and rail head cancel, so on a new tread nothing
//! near the contact needs a look.
//!
//! Each scan interval no candidate bracket covers whose bound lies below the lowest refined
//! minimum `best` is bisected (bound re-evaluated on each half, a pruned half cannot hold a
//! value below `best`) down to s/16; a leaf where H' goes from − to + is refined by the same
//! Newton as the candidates. A minimum lower than `best` joins the scan (it becomes the
//! contact). What can still be missed is a dip inside one leaf with two stationary points:
//! ≤ M (s/16)²/8, 0.03 µm at the Y25 ripple's M ≈ 300 /m, where the dip was 5.8 µm.
//! A first, cheaper bound per interval uses the wheel's ranges precomputed per scan interval
//! and the rail's over its whole profile; only intervals it cannot rule out get the exact one.

use super::{MAX_MINIMA, Minimum, Scan, SideGeom};

/// Bisection depth of a scan interval that may hide a minimum: leaves are s/2^DEPTH long.
const DEPTH: usize = 4;

/// Rounding slack (m) of the lower bounds: H is a difference of terms ~0.5 m, rounding
/// ~1e-16 m, so 1e-12 m never prunes a real dip and costs nothing.
const SLACK_M: f64 = 1e-12;

/// Whether H can fall below `bound` on an interval whose end values' minimum is `lo` and whose
/// dip below the chord is at most `dip` (all m); false for NaN (an off-rail sample).
fn may_dip_below(lo: f64, dip: f64, bound: f64) -> bool {
    lo - dip - SLACK_M < bound
}

/// Wheel data of one scan interval for the quick bound.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct IntervalBounds {
    /// max w'' on the interval (1/m, signed).
    pub w2_max: f64,
    /// max |w''| (1/m).
    pub w2_abs: f64,
    /// A bound on max |w'|.
    pub w1_abs: f64,
}

impl SideGeom {
    /// Looks for minima lower than `best` (m) in the scan intervals [y_j, y_{j+1}], j in
    /// `k_lo..k_hi`, that no candidate bracket covers (`covered`: the candidates' scan
    /// indices; candidate k covers j = k − 1 and j = k), and appends them to `scan.mins[..kept]`
    /// (replacing the highest when full). Returns the new lowest value.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn hidden_minima(
        &self,
        (ys, n_s, c): (f64, f64, f64),
        (k_lo, k_hi): (usize, usize),
        covered: &[usize],
        scan: &mut Scan,
        kept: &mut usize,
        mut best: f64,
    ) -> f64 {
        let s = self.scan_h;
        let s2 = s * s / 8.0;
        let an = n_s.abs();
        for j in k_lo..k_hi {
            let (ha, hb) = (self.scratch[j + 1], self.scratch[j + 2]);
            let lo = ha.min(hb);
            let iv = self.intervals[j];
            let du = c + iv.w1_abs * an;
            let quick =
                iv.w2_max * c + an * self.rail_d1_abs * iv.w2_abs + self.rail_d2_neg * du * du;
            // NaN-safe: an off-rail sample (+∞) or no possible dip below `best` → next.
            if !may_dip_below(lo, quick.max(0.0) * s2, best) || ha.max(hb) == f64::INFINITY {
                continue;
            }
            if covered.iter().any(|&k| j == k || j + 1 == k) {
                continue;
            }
            let a = self.scan_y0 + j as f64 * s;
            let b = self.scan_y0 + (j + 1) as f64 * s;
            let m = self.curvature_max(ys, n_s, c, a, b);
            if !may_dip_below(lo, m * s2, best) {
                continue;
            }
            if let Some(q) = self.search_interval(ys, n_s, c, (a, ha), (b, hb), m, best) {
                best = q.h;
                if *kept < MAX_MINIMA {
                    scan.mins[*kept] = q;
                    *kept += 1;
                } else if let Some(worst) = scan.mins[..*kept]
                    .iter_mut()
                    .max_by(|p, r| p.h.total_cmp(&r.h))
                {
                    *worst = q;
                }
            }
        }
        best
    }

    /// An upper bound M (1/m, ≥ 0) of H'' over the wheel range [a, b] (module doc).
    fn curvature_max(&self, ys: f64, n_s: f64, c: f64, a: f64, b: f64) -> f64 {
        let ((w2lo, w2hi), (w1lo, w1hi)) = self.wheel_poly.ranges(a, b);
        let (p, q) = (w1lo * n_s, w1hi * n_s);
        let (du_lo, du_hi) = (c - p.max(q), c - p.min(q));
        let du2_hi = (du_lo * du_lo).max(du_hi * du_hi);
        let du2_lo = if du_lo <= 0.0 && du_hi >= 0.0 {
            0.0
        } else {
            (du_lo * du_lo).min(du_hi * du_hi)
        };
        let u_at = |y: f64| ys + (self.off_w + y) * c - (self.wheel_poly.z(y) - self.r0) * n_s;
        let (ua, ub) = (u_at(a), u_at(b));
        let bow = w2lo.abs().max(w2hi.abs()) * n_s.abs() * (b - a) * (b - a) / 8.0 + 1e-9;
        let ((r2lo, r2hi), (r1lo, r1hi)) = self
            .rail_poly
            .ranges(ua.min(ub) - bow - self.off_r, ua.max(ub) + bow - self.off_r);
        let t1 = w2hi * c;
        let t2 = (-r2lo * du2_hi)
            .max(-r2lo * du2_lo)
            .max(-r2hi * du2_hi)
            .max(-r2hi * du2_lo);
        let t3 = [r1lo * w2lo, r1lo * w2hi, r1hi * w2lo, r1hi * w2hi]
            .into_iter()
            .map(|v| v * n_s)
            .fold(f64::NEG_INFINITY, f64::max);
        (t1 + t2 + t3).max(0.0)
    }

    /// Branch and bound over [a, b] (H known at both ends, M its curvature bound): the lowest
    /// refined minimum below `best`, if any.
    #[allow(clippy::too_many_arguments)]
    fn search_interval(
        &self,
        ys: f64,
        n_s: f64,
        c: f64,
        (a, ha): (f64, f64),
        (b, hb): (f64, f64),
        m: f64,
        best: f64,
    ) -> Option<Minimum> {
        // Depth first: at most one entry per level waits, plus the one being split.
        let mut stack = [(0.0, 0.0, 0.0, 0.0, 0usize); DEPTH + 2];
        stack[0] = (a, ha, b, hb, 0);
        let mut top = 1;
        let mut bound = best;
        let mut found = None;
        while top > 0 {
            top -= 1;
            let (a, ha, b, hb, depth) = stack[top];
            let w = b - a;
            if !may_dip_below(ha.min(hb), m * w * w / 8.0, bound) {
                continue;
            }
            if depth == DEPTH {
                let (pa, pb) = (self.point(ys, n_s, c, a), self.point(ys, n_s, c, b));
                if !(pa[1] < 0.0 && pb[1] > 0.0) {
                    continue;
                }
                let (x, p) = self.local_min(ys, n_s, c, (a, pa), (b, pb), None);
                if x > a && x < b && p[0] < bound && self.over_rail(ys, n_s, c, x) {
                    bound = p[0];
                    found = Some(self.minimum_at(x, p, None, false));
                }
                continue;
            }
            let xm = 0.5 * (a + b);
            let hm = self.h_at(ys, n_s, c, xm);
            if !hm.is_finite() {
                continue;
            }
            stack[top] = (a, ha, xm, hm, depth + 1);
            stack[top + 1] = (xm, hm, b, hb, depth + 1);
            top += 2;
        }
        found
    }
}
