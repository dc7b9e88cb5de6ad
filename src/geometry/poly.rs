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
