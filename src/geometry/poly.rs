//! A profile's natural cubic spline re-expressed as one cubic polynomial per knot interval,
//! `z(y) = c0 + c1 t + c2 t² + c3 t³`, `t = y − y_i`, for the contact search's hot path.
//!
//! From the spline's knot values z_i and knot second derivatives M_i (Press et al., *Numerical
//! Recipes* §3.3): `c0 = z_i`, `c1 = (z_{i+1} − z_i)/h − h(2M_i + M_{i+1})/6`, `c2 = M_i/2`,
//! `c3 = (M_{i+1} − M_i)/(6h)`. This is the same polynomial as `CubicSpline::eval` (agreement to
//! rounding, ~1e-16 relative), evaluated by Horner's rule without divisions; on a uniform grid the
//! interval is found in O(1), else by bisection. Beyond the end knots the value is continued
//! linearly with the end slope and z'' = 0, as `CubicSpline::eval` does.
//!
//! It also gives bounds used by the scan: z'' of a cubic spline is piecewise linear, so
//! max |z''| over a range is attained at a knot or at the range's ends (exact); |z'| is bounded
//! by its knot values plus `max|z''|·h/2` (its deviation between knots, conservative).

use crate::profile::{Profile, SplinePoint};

/// Piecewise-cubic coefficients of a profile's spline.
#[derive(Debug, Clone)]
pub(crate) struct Poly {
    y: Vec<f64>,
    /// Per interval: [y_i, c0, c1, c2, c3] (one load for the knot and its coefficients).
    c: Vec<[f64; 5]>,
    /// 1 / knot spacing when the grid is uniform.
    inv_dy: Option<f64>,
    /// z'' at each knot (= M_i).
    m: Vec<f64>,
    /// z' at each knot.
    s: Vec<f64>,
}

impl Poly {
    /// Converts a profile's spline.
    pub fn new(p: &Profile) -> Self {
        let y = p.y().to_vec();
        let z = p.z();
        let n = y.len();
        // The spline's z'' at a knot is M_i exactly (A = 1, B = 0 or A = 0, B = 1 there).
        let m: Vec<f64> = y.iter().map(|&v| p.eval(v).second).collect();
        let s: Vec<f64> = y.iter().map(|&v| p.eval(v).slope).collect();
        let c = (0..n - 1)
            .map(|i| {
                let h = y[i + 1] - y[i];
                [
                    y[i],
                    z[i],
                    (z[i + 1] - z[i]) / h - h * (2.0 * m[i] + m[i + 1]) / 6.0,
                    0.5 * m[i],
                    (m[i + 1] - m[i]) / (6.0 * h),
                ]
            })
            .collect();
        let dy = (y[n - 1] - y[0]) / (n - 1) as f64;
        let uniform = y
            .iter()
            .enumerate()
            .all(|(i, &v)| (v - (y[0] + i as f64 * dy)).abs() <= 1e-9 * dy);
        Self {
            inv_dy: uniform.then_some(1.0 / dy),
            y,
            c,
            m,
            s,
        }
    }

    /// Interval index holding `y` (clamped to the ends).
    #[inline(always)]
    fn interval(&self, y: f64) -> usize {
        let last = self.c.len() - 1;
        match self.inv_dy {
            // `as i64` truncates toward zero (NaN → 0): the floor for y ≥ y_0 in one
            // instruction, clamped to the intervals.
            Some(inv) => (((y - self.y[0]) * inv) as i64).clamp(0, last as i64) as usize,
            None => (self.y.partition_point(|&v| v <= y).max(1) - 1).min(last),
        }
    }

    /// z (m) at y.
    #[inline(always)]
    pub fn z(&self, y: f64) -> f64 {
        let n = self.y.len();
        if y < self.y[0] || y > self.y[n - 1] {
            return self.eval(y).z;
        }
        let [yi, c0, c1, c2, c3] = self.c[self.interval(y)];
        let t = y - yi;
        c0 + t * (c1 + t * (c2 + t * c3))
    }

    /// The uniform grid as (y_0, 1/spacing, per-interval [y_i, c0, c1, c2, c3]) for a caller's
    /// own tight loop, or `None` on a non-uniform grid.
    #[inline]
    pub fn uniform(&self) -> Option<(f64, f64, &[[f64; 5]])> {
        self.inv_dy.map(|inv| (self.y[0], inv, &self.c[..]))
    }

    /// z, z', z'' at y.
    #[inline(always)]
    pub fn eval(&self, y: f64) -> SplinePoint {
        let n = self.y.len();
        if y < self.y[0] || y > self.y[n - 1] {
            let (y_end, z_end, slope) = if y < self.y[0] {
                (self.y[0], self.c[0][1], self.c[0][2])
            } else {
                (self.y[n - 1], self.end_z(), self.end_slope())
            };
            return SplinePoint {
                z: z_end + slope * (y - y_end),
                slope,
                second: 0.0,
            };
        }
        let [yi, c0, c1, c2, c3] = self.c[self.interval(y)];
        let t = y - yi;
        SplinePoint {
            z: c0 + t * (c1 + t * (c2 + t * c3)),
            slope: c1 + t * (2.0 * c2 + 3.0 * c3 * t),
            second: 2.0 * c2 + 6.0 * c3 * t,
        }
    }

    fn end_z(&self) -> f64 {
        let n = self.y.len();
        let [yi, c0, c1, c2, c3] = self.c[n - 2];
        let t = self.y[n - 1] - yi;
        c0 + t * (c1 + t * (c2 + t * c3))
    }

    fn end_slope(&self) -> f64 {
        let n = self.y.len();
        let [yi, _, c1, c2, c3] = self.c[n - 2];
        let t = self.y[n - 1] - yi;
        c1 + t * (2.0 * c2 + 3.0 * c3 * t)
    }

    /// Signed ranges over [a, b]: ((min z'', max z''), (lower, upper bound of z')). z'' is
    /// exact (piecewise linear: extremes at knots or at the range's ends); z' is bounded by its
    /// knot and end values ∓ `max|z''|·h/2`. Beyond the end knots z'' = 0 and z' = end slope.
    pub fn ranges(&self, a: f64, b: f64) -> ((f64, f64), (f64, f64)) {
        let n = self.y.len();
        let outside = a < self.y[0] || b > self.y[n - 1];
        let (a, b) = (a.max(self.y[0]), b.min(self.y[n - 1]));
        if b < a || b.is_nan() || a.is_nan() {
            let e = self.eval(a.min(b));
            return ((0.0, 0.0), (e.slope, e.slope));
        }
        let (ea, eb) = (self.eval(a), self.eval(b));
        let (mut d2lo, mut d2hi) = (ea.second.min(eb.second), ea.second.max(eb.second));
        let (mut d1lo, mut d1hi) = (ea.slope.min(eb.slope), ea.slope.max(eb.slope));
        if outside {
            d2lo = d2lo.min(0.0);
            d2hi = d2hi.max(0.0);
        }
        let (ia, ib) = (self.interval(a), self.interval(b));
        let mut h_max: f64 = 0.0;
        for i in ia..=ib.min(n - 2) {
            h_max = h_max.max(self.y[i + 1] - self.y[i]);
            for j in [i, i + 1] {
                if self.y[j] >= a && self.y[j] <= b {
                    d2lo = d2lo.min(self.m[j]);
                    d2hi = d2hi.max(self.m[j]);
                    d1lo = d1lo.min(self.s[j]);
                    d1hi = d1hi.max(self.s[j]);
                }
            }
        }
        let bow = 0.5 * d2lo.abs().max(d2hi.abs()) * h_max;
        ((d2lo, d2hi), (d1lo - bow, d1hi + bow))
    }

    /// [`Self::ranges`] of every cell of a uniform grid (cell = the knot spacing on a uniform
    /// grid, else 0.1 mm) over the knot range, for [`CellRanges::ranges`].
    pub fn cell_ranges(&self) -> CellRanges {
        let n = self.y.len();
        let (y0, y1) = (self.y[0], self.y[n - 1]);
        let cell = self.inv_dy.map_or(1e-4, |inv| 1.0 / inv);
        let cells = ((y1 - y0) / cell).ceil().max(1.0) as usize;
        CellRanges {
            y0,
            y1,
            inv: 1.0 / cell,
            cells: (0..cells)
                .map(|k| {
                    let a = y0 + k as f64 * cell;
                    let b = (y0 + (k + 1) as f64 * cell).min(y1);
                    let ((d2lo, d2hi), (d1lo, d1hi)) = self.ranges(a, b);
                    [d2lo, d2hi, d1lo, d1hi]
                })
                .collect(),
        }
    }

    /// (max |z''|, a bound on max |z'|) over [a, b] (clamped to the knot range; beyond the ends
    /// the continuation is linear, z'' = 0, slope = end slope).
    pub fn bounds(&self, a: f64, b: f64) -> (f64, f64) {
        let n = self.y.len();
        let (a, b) = (a.max(self.y[0]), b.min(self.y[n - 1]));
        if b < a || b.is_nan() || a.is_nan() {
            return (0.0, 0.0);
        }
        let (ea, eb) = (self.eval(a), self.eval(b));
        let mut m2 = ea.second.abs().max(eb.second.abs());
        let mut m1 = ea.slope.abs().max(eb.slope.abs());
        let (ia, ib) = (self.interval(a), self.interval(b));
        let mut h_max: f64 = 0.0;
        for i in ia..=ib.min(n - 2) {
            h_max = h_max.max(self.y[i + 1] - self.y[i]);
            for j in [i, i + 1] {
                if self.y[j] >= a && self.y[j] <= b {
                    m2 = m2.max(self.m[j].abs());
                    m1 = m1.max(self.s[j].abs());
                }
            }
        }
        (m2, m1 + 0.5 * m2 * h_max)
    }
}

/// Precomputed signed ranges of z'' and z' per cell of a uniform grid (`Poly::cell_ranges`):
/// the ranges over [a, b] are the union of the cells' that [a, b] touches — conservative (the
/// cells reach up to one cell beyond [a, b]) and without evaluating the spline.
#[derive(Debug, Clone)]
pub(crate) struct CellRanges {
    y0: f64,
    y1: f64,
    inv: f64,
    /// Per cell: [min z'', max z'', lower bound of z', upper bound of z'].
    cells: Vec<[f64; 4]>,
}

impl CellRanges {
    /// ((min z'', max z''), (lower, upper bound of z')) over [a, b], or `None` when [a, b] is
    /// not inside the knot range (or not a range): the caller then uses [`Poly::ranges`], which
    /// also knows the linear continuation beyond the ends.
    #[inline]
    pub fn ranges(&self, a: f64, b: f64) -> Option<((f64, f64), (f64, f64))> {
        if !(a >= self.y0 && b <= self.y1 && a <= b) {
            return None;
        }
        let last = self.cells.len() - 1;
        let ka = (((a - self.y0) * self.inv) as usize).min(last);
        let kb = (((b - self.y0) * self.inv) as usize).min(last);
        let mut r = self.cells[ka];
        for c in &self.cells[ka + 1..=kb] {
            r = [
                r[0].min(c[0]),
                r[1].max(c[1]),
                r[2].min(c[2]),
                r[3].max(c[3]),
            ];
        }
        Some(((r[0], r[1]), (r[2], r[3])))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The polynomial form is the spline itself: z, z', z'' agree with `Profile::eval` to
    /// rounding on both built-in profiles (inside and beyond the ends). Tolerances: z to 1e-15 m
    /// (values ~0.03 m, a few ulps), slope 1e-11 (|z'| ≤ 24, the /h of c1 amplifies rounding of
    /// z by 1/h = 1e4), z'' 1e-6 /m (|z''| up to 2e5 /m at the S1002 flange back).
    #[test]
    fn polynomial_form_equals_the_spline() {
        for p in [Profile::s1002(), Profile::uic60().rotated(0.025).unwrap()] {
            let q = Poly::new(&p);
            let (a, b) = p.y_range();
            for k in 0..=20_000 {
                let y = a - 1e-3 + (b - a + 2e-3) * k as f64 / 20_000.0;
                let (e, f) = (p.eval(y), q.eval(y));
                assert!((e.z - f.z).abs() < 1e-15, "{} z at {y}", p.name());
                assert!((e.slope - f.slope).abs() < 1e-11, "{} z' at {y}", p.name());
                assert!(
                    (e.second - f.second).abs() < 1e-6,
                    "{} z'' at {y}",
                    p.name()
                );
                assert_eq!(f.z, q.z(y));
            }
        }
    }

    /// The signed ranges hold on a dense sample of S1002 windows (exact for z'', conservative for
    /// z'; same tolerances as the absolute bounds: rounding of values up to 2e5 /m).
    #[test]
    fn signed_ranges_cover_every_sample_in_the_window() {
        let p = Profile::s1002();
        let q = Poly::new(&p);
        for w in 0..262 {
            let a = -0.0705 + w as f64 * 0.5e-3;
            let ((d2lo, d2hi), (d1lo, d1hi)) = q.ranges(a, a + 0.5e-3);
            for k in 0..=100 {
                let e = q.eval(a + 0.5e-3 * k as f64 / 100.0);
                let tol2 = 1e-12 * d2lo.abs().max(d2hi.abs()) + 1e-12;
                assert!(
                    e.second >= d2lo - tol2 && e.second <= d2hi + tol2,
                    "z'' at {a}"
                );
                assert!(
                    e.slope >= d1lo - 1e-12 && e.slope <= d1hi + 1e-12,
                    "z' at {a}"
                );
            }
        }
    }

    /// The cell ranges contain the exact z'' range of every window (a union of exact ranges over
    /// cells covering it) and bound every sampled z', on the inclined rail (uniform 0.1 mm knots, as the search
    /// places it) and on S1002 (non-uniform knots), and are not much looser: on windows of
    /// 0.5 mm the z'' range widens by at most the variation over one cell on each side.
    #[test]
    fn cell_ranges_contain_the_exact_ranges() {
        let rail = Profile::uic60()
            .rotated(0.025)
            .and_then(|r| r.resampled(1e-4))
            .unwrap();
        for p in [rail, Profile::s1002()] {
            let q = Poly::new(&p);
            let cr = q.cell_ranges();
            let (lo, hi) = p.y_range();
            let mut n = 0;
            for k in 0..2000 {
                let a = lo + (hi - lo - 6e-4) * k as f64 / 2000.0;
                let b = a + 5e-4 + 1e-4 * (k % 7) as f64 / 7.0;
                let Some(((c2lo, c2hi), (c1lo, c1hi))) = cr.ranges(a, b) else {
                    continue;
                };
                n += 1;
                let ((e2lo, e2hi), _) = q.ranges(a, b);
                let tol = 1e-12 * (e2lo.abs() + e2hi.abs()) + 1e-12;
                assert!(
                    c2lo <= e2lo + tol && c2hi >= e2hi - tol,
                    "{} z'' at {a}",
                    p.name()
                );
                // z' is bounded, not exact, either way (a cell's bow uses its own z'', so the
                // union can be tighter than the window's bound): check it on samples.
                for i in 0..=50 {
                    let e = q.eval(a + (b - a) * i as f64 / 50.0);
                    assert!(
                        e.slope >= c1lo - 1e-12 && e.slope <= c1hi + 1e-12,
                        "{} z' at {a}",
                        p.name()
                    );
                }
                let ((w2lo, w2hi), _) = q.ranges(a - 2e-4, b + 2e-4);
                assert!(
                    c2lo >= w2lo - tol && c2hi <= w2hi + tol,
                    "{} loose at {a}",
                    p.name()
                );
            }
            assert!(n > 1900, "{} windows checked: {n}", p.name());
            assert!(cr.ranges(lo - 1e-3, lo).is_none());
        }
    }

    /// The bounds hold on a dense sample: no sampled |z''| or |z'| exceeds the bound of any
    /// window containing it (exactly for z'', which is piecewise linear; the slope bound is
    /// conservative by construction).
    #[test]
    fn bounds_cover_every_sample_in_the_window() {
        let p = Profile::s1002();
        let q = Poly::new(&p);
        for w in 0..260 {
            let a = -0.070 + w as f64 * 0.5e-3;
            let (m2, m1) = q.bounds(a, a + 0.5e-3);
            for k in 0..=100 {
                let e = q.eval(a + 0.5e-3 * k as f64 / 100.0);
                assert!(e.second.abs() <= m2 * (1.0 + 1e-12) + 1e-12, "z'' at {a}");
                assert!(e.slope.abs() <= m1 * (1.0 + 1e-12) + 1e-12, "z' at {a}");
            }
        }
    }
}
