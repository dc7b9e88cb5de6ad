//! Hidden minima: local minima of the gap H that the coarse scan (spacing s = 0.5 mm) does not
//! sample as discrete minima, found by branch and bound on a curvature bound.
//!
//! The scan refines each discrete minimum k inside its bracket [y_{k−1}, y_{k+1}]. A worn
//! profile can hold a lower minimum between two samples outside every bracket: on the worn
//! Y25 flange root (`tests/data/y25_iter23_ws4_*`) H ripples with a ~0.7 mm period and ~10 µm
//! amplitude, and the minimum at y_w = −33.68 mm lies in [−34.0, −33.5] mm while the samples
//! −34.5 and −34.0 mm are within 1e-11 m of each other: whichever of them is the lower decides
//! whether the bracket covers that minimum. The scan's lowest minimum then jumped by 5.8 µm as
//! the roll changed by < 1e-17 rad, the roll function F of the search was discontinuous, and the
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
//! Which scan intervals [y_j, y_{j+1}] are searched, given the lowest refined minimum `best`:
//! - in a candidate's bracket that `dip_bound` ruled out (`scan`): none;
//! - in a refined candidate's bracket: those where H is not strictly convex (lower bound of
//!   H'' ≤ 0). Where it is, the half holds one stationary point and the refinement found it;
//!   where it is not, the refinement can miss a lower one: two minima in one half (worn 1:20
//!   flange, cl120 iter24), or H' ≥ 0 at both ends of the half with a dip between them (the
//!   flange tip of a worn 1:20 wheel over the lower gauge face, 0.17 mm below the reported
//!   contact at Y = −7.25 mm in `tests/data/cl_lift_213km_erri_*`);
//! - where the rail's profile ends inside the interval: the part over the rail, from the end
//!   point (`rail_end`) on, once a slope bound |H'| ≤ |n| + |w'|c + |z_r'|(c + |w'||n|) cannot
//!   rule it out (a minimum at the rail's end itself is not stationary and is not added);
//! - all others, whose bound lies below `best`.
//!
//! A searched interval is bisected (bound re-evaluated on each half: a pruned half cannot hold
//! a value below `best`) down to s/16; a leaf where H' goes from − to + is refined by the same
//! Newton as the candidates. A minimum lower than `best` (and not one already in the scan)
//! joins it and becomes the contact. What can still be missed is a dip inside one leaf with two
//! stationary points: ≤ M (s/16)²/8, 0.03 µm at the Y25 ripple's M ≈ 300 /m, where the missed
//! dip was 5.8 µm. The first, cheaper bound per interval uses the wheel's ranges precomputed
//! per scan interval and the rail's over its whole profile; only intervals it cannot rule out
//! get the exact one. On new profiles nothing is found, and every result is bit-identical.

use super::{MAX_MINIMA, Minimum, Scan, SideGeom};

/// Bisection depth of a scan interval that may hide a minimum: leaves are s/2^DEPTH long.
const DEPTH: usize = 4;

/// Rounding slack (m) of the lower bounds: H is a difference of terms ~0.5 m, rounding
/// ~1e-16 m, so 1e-12 m never prunes a real dip and costs nothing.
const SLACK_M: f64 = 1e-12;

/// Minima closer than this on the wheel (m) are the same stationary point (Newton stops at
/// |Δy| < 1e-13 m; distinct minima are ≥ µm apart, the ripple's 0.65 mm here).
const SAME_POINT_M: f64 = 1e-8;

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
    /// The wheel's signed ranges ((min w'', max w''), (lower, upper bound of w')) on the
    /// interval, as `Poly::ranges` gives them.
    pub ranges: ((f64, f64), (f64, f64)),
}

impl SideGeom {
    /// Looks for minima lower than `best` (m) in the scan intervals [y_j, y_{j+1}], j in
    /// `k_lo..k_hi` (module doc), and appends them to `scan.mins[..kept]` (replacing the highest
    /// when full). Candidate k's bracket is the intervals j = k − 1 and j = k: `skipped`
    /// candidates (ruled out by `dip_bound`) cover theirs; `refined` ones only where H is
    /// convex. Returns the new lowest value.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn hidden_minima(
        &self,
        (ys, n_s, c): (f64, f64, f64),
        (k_lo, k_hi): (usize, usize),
        refined: &[usize],
        skipped: &[usize],
        scan: &mut Scan,
        kept: &mut usize,
        mut best: f64,
    ) -> f64 {
        let s = self.scan_h;
        let an = n_s.abs();
        let brackets = |ks: &[usize], j: usize| ks.iter().any(|&k| j == k || j + 1 == k);
        for j in k_lo..k_hi {
            let (mut ha, mut hb) = (self.scratch[j + 1], self.scratch[j + 2]);
            let (mut a, mut b) = (
                self.scan_y0 + j as f64 * s,
                self.scan_y0 + (j + 1) as f64 * s,
            );
            let iv = self.intervals[j];
            let mut convex_known = false;
            // Whether [a, b] is still the whole scan interval (its wheel ranges precomputed).
            let mut whole = true;
            if ha.is_finite() && hb.is_finite() {
                let du = c + iv.w1_abs * an;
                let quick =
                    iv.w2_max * c + an * self.rail_d1_abs * iv.w2_abs + self.rail_d2_neg * du * du;
                if !may_dip_below(ha.min(hb), quick.max(0.0) * s * s / 8.0, best)
                    || brackets(skipped, j)
                {
                    continue;
                }
                convex_known = brackets(refined, j);
            } else if ha.is_finite() || hb.is_finite() {
                // The rail ends inside the interval: bound on the part over the rail, from its
                // end point. First a slope bound |H'| ≤ |n| + |w'|c + |z_r'|(c + |w'||n|).
                let lip = an + iv.w1_abs * c + self.rail_d1_abs * (c + iv.w1_abs * an);
                if !may_dip_below(ha.min(hb), lip * s, best) {
                    continue;
                }
                let Some((e, he)) = self.rail_end(ys, n_s, c, a, b, ha.is_finite()) else {
                    continue;
                };
                whole = false;
                if ha.is_finite() {
                    (b, hb) = (e, he);
                } else {
                    (a, ha) = (e, he);
                }
            } else {
                continue;
            }
            // The wheel's ranges on the whole scan interval are precomputed; a part of it (the
            // rail ends inside) gets its own.
            let wheel = if whole {
                iv.ranges
            } else {
                self.wheel_poly.ranges(a, b)
            };
            let (k_min, k_max) = self.curvature_range_with(ys, n_s, c, a, b, wheel);
            let m = k_max.max(0.0);
            if !may_dip_below(ha.min(hb), m * (b - a) * (b - a) / 8.0, best) {
                continue;
            }
            // A refined half where H is strictly convex holds one minimum, the one refined.
            if convex_known && k_min > 0.0 {
                continue;
            }
            if let Some(q) = self.search_interval(ys, n_s, c, (a, ha), (b, hb), m, best) {
                // In a refined half the search finds that candidate's own minimum again (lower
                // by rounding, ~1e-19 m): not a new one.
                if scan.mins[..*kept]
                    .iter()
                    .any(|p| (p.yp - q.yp).abs() < SAME_POINT_M)
                {
                    continue;
                }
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

    /// The point of [a, b] where the wheel leaves the rail's profile range, on the rail side
    /// (`a_on`: a is over the rail), and H there; regula falsi (Illinois) on the rail
    /// position y_r(y_p), which is nearly linear (dy_r/dy_p = c − w'n).
    #[allow(clippy::too_many_arguments)]
    fn rail_end(
        &self,
        ys: f64,
        n_s: f64,
        c: f64,
        a: f64,
        b: f64,
        a_on: bool,
    ) -> Option<(f64, f64)> {
        let yr = |y: f64| {
            ys + (self.off_w + y) * c - (self.wheel_poly.z(y) - self.r0) * n_s - self.off_r
        };
        let off = if a_on { b } else { a };
        let target = if yr(off) > self.rail_hi {
            self.rail_hi
        } else {
            self.rail_lo
        };
        // g < 0 on the rail side, > 0 off it.
        let sign = if target == self.rail_hi { 1.0 } else { -1.0 };
        let g = |y: f64| sign * (yr(y) - target);
        let (mut on, mut out) = if a_on { (a, b) } else { (b, a) };
        let (mut g_on, mut g_out) = (g(on), g(out));
        if !(g_on <= 0.0 && g_out > 0.0) {
            return None;
        }
        let mut side = 0;
        for _ in 0..60 {
            if (out - on).abs() < 1e-12 {
                break;
            }
            let x = on - g_on * (out - on) / (g_out - g_on);
            let x = if x > on.min(out) && x < on.max(out) {
                x
            } else {
                0.5 * (on + out)
            };
            let gx = g(x);
            if gx <= 0.0 {
                (on, g_on) = (x, gx);
                if side == -1 {
                    g_out *= 0.5;
                }
                side = -1;
            } else {
                (out, g_out) = (x, gx);
                if side == 1 {
                    g_on *= 0.5;
                }
                side = 1;
            }
        }
        let h = self.h_at(ys, n_s, c, on);
        h.is_finite().then_some((on, h))
    }

    /// Lower and upper bounds of H'' (1/m) over the wheel range [a, b] (module doc).
    #[cfg(test)]
    fn curvature_range(&self, ys: f64, n_s: f64, c: f64, a: f64, b: f64) -> (f64, f64) {
        self.curvature_range_with(ys, n_s, c, a, b, self.wheel_poly.ranges(a, b))
    }

    /// [`Self::curvature_range`] given the wheel's signed ranges on [a, b]; the rail's come from
    /// its precomputed cells (a conservative union) where the window lies on the rail.
    #[allow(clippy::too_many_arguments)]
    fn curvature_range_with(
        &self,
        ys: f64,
        n_s: f64,
        c: f64,
        a: f64,
        b: f64,
        wheel: ((f64, f64), (f64, f64)),
    ) -> (f64, f64) {
        let ((w2lo, w2hi), (w1lo, w1hi)) = wheel;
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
        let (ra, rb) = (ua.min(ub) - bow - self.off_r, ua.max(ub) + bow - self.off_r);
        let ((r2lo, r2hi), (r1lo, r1hi)) = self
            .rail_cells
            .ranges(ra, rb)
            .unwrap_or_else(|| self.rail_poly.ranges(ra, rb));
        // H'' = w''c − z_r''u'² + z_r'w''n: each term's range from its factors' (bilinear
        // terms take their extremes at the corners).
        let t2 = [r2lo * du2_hi, r2lo * du2_lo, r2hi * du2_hi, r2hi * du2_lo].map(|v| -v);
        let t3 = [r1lo * w2lo, r1lo * w2hi, r1hi * w2lo, r1hi * w2hi].map(|v| v * n_s);
        let lo = |t: [f64; 4]| t.into_iter().fold(f64::INFINITY, f64::min);
        let hi = |t: [f64; 4]| t.into_iter().fold(f64::NEG_INFINITY, f64::max);
        (w2lo * c + lo(t2) + lo(t3), w2hi * c + hi(t2) + hi(t3))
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

#[cfg(test)]
#[path = "hidden_tests.rs"]
mod tests;
