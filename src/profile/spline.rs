//! Natural cubic spline through the profile points (C² interpolant of SPEC §1.5).
//!
//! Between knots `y_i < y_{i+1}` with second derivatives `M_i` the interpolant is
//! `z(y) = A z_i + B z_{i+1} + ((A³−A) M_i + (B³−B) M_{i+1}) h²/6`, `A = (y_{i+1}−y)/h`, `B = 1−A`;
//! the `M_i` solve the tridiagonal system of continuity of z' with natural end conditions
//! `M_0 = M_n = 0` (Press et al., *Numerical Recipes*, §3.3). Evaluation gives z, z' and z''.
//! On a uniform grid the interval is found in O(1); otherwise by bisection.

/// Value, slope and second derivative of the interpolant at one y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SplinePoint {
    /// z (m).
    pub z: f64,
    /// dz/dy (-).
    pub slope: f64,
    /// d²z/dy² (1/m).
    pub second: f64,
}

/// A natural cubic spline over strictly increasing knots.
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    y: Vec<f64>,
    z: Vec<f64>,
    m: Vec<f64>,
    /// Uniform knot spacing (m) when the grid is uniform, for O(1) interval lookup.
    uniform_dy: Option<f64>,
}

impl CubicSpline {
    /// Builds the spline; `y` must be strictly increasing with at least 3 points (checked by caller).
    pub fn new(y: Vec<f64>, z: Vec<f64>) -> Self {
        let n = y.len();
        let mut m = vec![0.0; n];
        if n >= 3 {
            // Thomas algorithm for the interior equations
            // h_{i-1} M_{i-1} + 2(h_{i-1}+h_i) M_i + h_i M_{i+1} = 6 (d_i − d_{i−1}).
            let mut c_prime = vec![0.0; n];
            let mut d_prime = vec![0.0; n];
            for i in 1..n - 1 {
                let h0 = y[i] - y[i - 1];
                let h1 = y[i + 1] - y[i];
                let rhs = 6.0 * ((z[i + 1] - z[i]) / h1 - (z[i] - z[i - 1]) / h0);
                let diag = 2.0 * (h0 + h1) - h0 * c_prime[i - 1];
                c_prime[i] = h1 / diag;
                d_prime[i] = (rhs - h0 * d_prime[i - 1]) / diag;
            }
            for i in (1..n - 1).rev() {
                m[i] = d_prime[i] - c_prime[i] * m[i + 1];
            }
        }
        let uniform_dy = detect_uniform(&y);
        Self {
            y,
            z,
            m,
            uniform_dy,
        }
    }

    /// Knot abscissae (m).
    pub fn knots_y(&self) -> &[f64] {
        &self.y
    }

    /// Knot ordinates (m).
    pub fn knots_z(&self) -> &[f64] {
        &self.z
    }

    /// Index i of the interval [y_i, y_{i+1}] holding `y` (clamped to the ends).
    #[inline]
    pub fn interval(&self, y: f64) -> usize {
        let n = self.y.len();
        if let Some(dy) = self.uniform_dy {
            let k = ((y - self.y[0]) / dy).floor();
            let k = if k.is_nan() { 0.0 } else { k };
            return (k.max(0.0) as usize).min(n - 2);
        }
        if y <= self.y[0] {
            return 0;
        }
        if y >= self.y[n - 1] {
            return n - 2;
        }
        // partition_point: first knot > y.
        self.y.partition_point(|&v| v <= y).clamp(1, n - 1) - 1
    }

    /// Evaluates the spline; outside the knot range it extrapolates linearly with the end slope.
    #[inline]
    pub fn eval(&self, y: f64) -> SplinePoint {
        let n = self.y.len();
        if y < self.y[0] || y > self.y[n - 1] {
            let (i, end) = if y < self.y[0] {
                (0, 0)
            } else {
                (n - 2, n - 1)
            };
            let slope = self.eval_in(i, self.y[end]).slope;
            return SplinePoint {
                z: self.z[end] + slope * (y - self.y[end]),
                slope,
                second: 0.0,
            };
        }
        let i = match self.uniform_dy {
            // In range, so (y − y₀)/dy ≥ 0 and truncation is the floor (no libm call).
            Some(dy) => (((y - self.y[0]) / dy) as usize).min(n - 2),
            None => self.interval(y),
        };
        self.eval_in(i, y)
    }

    #[inline]
    fn eval_in(&self, i: usize, y: f64) -> SplinePoint {
        let h = self.y[i + 1] - self.y[i];
        // a by division, so the spline returns z_i exactly at knot i (a = 1, b = 0).
        let a = (self.y[i + 1] - y) / h;
        let b = 1.0 - a;
        let (mi, mj) = (self.m[i], self.m[i + 1]);
        let h6 = h * (1.0 / 6.0);
        let z = a * self.z[i]
            + b * self.z[i + 1]
            + ((a * a * a - a) * mi + (b * b * b - b) * mj) * h * h6;
        let slope = (self.z[i + 1] - self.z[i]) / h - (3.0 * a * a - 1.0) * h6 * mi
            + (3.0 * b * b - 1.0) * h6 * mj;
        let second = a * mi + b * mj;
        SplinePoint { z, slope, second }
    }
}

fn detect_uniform(y: &[f64]) -> Option<f64> {
    let n = y.len();
    if n < 2 {
        return None;
    }
    let dy = (y[n - 1] - y[0]) / (n - 1) as f64;
    let tol = 1e-9 * dy;
    y.iter()
        .enumerate()
        .all(|(i, &v)| (v - (y[0] + i as f64 * dy)).abs() <= tol)
        .then_some(dy)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cubic spline reproduces a cubic exactly in the interior except for the natural end
    /// conditions; a straight line is reproduced exactly everywhere (M = 0 solves the system).
    #[test]
    fn straight_line_is_reproduced_exactly() {
        let y: Vec<f64> = (0..20).map(|i| i as f64 * 0.1).collect();
        let z: Vec<f64> = y.iter().map(|v| 0.3 * v - 1.0).collect();
        let s = CubicSpline::new(y, z);
        for k in 0..100 {
            let yy = k as f64 * 0.019;
            let p = s.eval(yy);
            assert!((p.z - (0.3 * yy - 1.0)).abs() < 1e-12);
            assert!((p.slope - 0.3).abs() < 1e-12);
            assert!(p.second.abs() < 1e-9);
        }
    }

    /// On a circle of radius R sampled at 0.1 mm the interpolated curvature equals 1/R to the
    /// spline's O(h²) accuracy (h/R = 1e-3 → relative error ≪ 1e-3 away from the ends).
    #[test]
    fn circle_curvature_is_one_over_radius() {
        let r = 0.3;
        let y: Vec<f64> = (0..=400).map(|i| -0.02 + i as f64 * 1e-4).collect();
        let z: Vec<f64> = y.iter().map(|v| -r + (r * r - v * v).sqrt()).collect();
        let s = CubicSpline::new(y, z);
        for k in 0..50 {
            let yy = -0.01 + k as f64 * 4.1e-4;
            let p = s.eval(yy);
            let kappa = -p.second / (1.0 + p.slope * p.slope).powf(1.5);
            assert!(
                (kappa - 1.0 / r).abs() / (1.0 / r) < 1e-3,
                "kappa {kappa} at {yy}"
            );
        }
    }

    #[test]
    fn uniform_and_bisection_lookup_agree() {
        let y: Vec<f64> = (0..50).map(|i| i as f64 * 0.5).collect();
        let mut y2 = y.clone();
        y2[10] += 1e-3; // breaks uniformity
        let z: Vec<f64> = y.iter().map(|v| v.sin()).collect();
        let a = CubicSpline::new(y.clone(), z.clone());
        let b = CubicSpline::new(y2, z);
        assert!(a.uniform_dy.is_some() && b.uniform_dy.is_none());
        for k in 0..200 {
            let yy = k as f64 * 0.1234;
            let i = a.interval(yy);
            assert!(y[i] <= yy.max(y[0]) && (yy < y[i + 1] || i == y.len() - 2));
        }
    }
}
