//! One wheel over its rail in the side frame: the vertical gap as a function of the position on
//! the wheel profile, its local minima, and their refinement (the hot path of the search).
//!
//! For a wheel profile point `y_p` (profile height ζ, offset `o_w`, η = o_w + y_p) and wheelset
//! displacement `Y_s = s·Y`, roll `θ_s = s·θ` (c = cos θ_s, n = sin θ_s), the point lies at
//! `u = Y_s + η c − (ζ − r0) n`, `z = z_w + r0 + η n + (ζ − r0) c` (z_w the wheelset's vertical
//! position). The vertical gap to the rail is `g = z_w + H(y_p)`, `H = r0 + η n + (ζ − r0) c −
//! z_r(u − o_r)`. The contact is the minimum of H over y_p: `H' = 0`, found on a coarse scan and
//! refined by safeguarded Newton on H' with the analytic H''. By the envelope theorem the
//! sensitivity of the minimum to roll is the partial derivative at fixed y_p:
//! `∂H/∂θ_s = η c − (ζ − r0) n − z_r'·(−η n − (ζ − r0) c)`.
//!
//! The hot path evaluates both profiles through [`Poly`] (the same splines as cubic polynomials
//! per interval, no divisions); the reference mode (`full_scan`, for tests) uses the profiles'
//! own spline evaluation and refines every candidate of every scan without shortcuts. The scan
//! itself is in [`scan`], the refinement of one minimum in [`refine`].

mod hidden;
mod refine;
mod scan;
mod track;

use hidden::IntervalBounds;

use super::poly::{CellRanges, Poly};
use super::setup::PlacedRail;
use crate::profile::{Profile, SplinePoint};

/// At most this many local minima are kept per scan (the lowest ones). Not 4: a worn, nearly
/// conformal flange alone can offer four minima within 0.04 mm, which crowded the tread minimum
/// out of the scan (the second-point choice in `search` needs to see it); 12, not 8: the elastic
/// table keeps 8 and needs the next one to fade its kept ones toward the cut.
pub(crate) const MAX_MINIMA: usize = 12;

/// |z''| below this (1/m) counts as flat: transverse radius beyond 10 km → `f64::INFINITY`.
pub(crate) const FLAT_CURVATURE_PER_M: f64 = 1e-4;

/// A fresh refinement samples H at (scan step)/SUBDIVISIONS over its bracket first (`refine`).
const SUBDIVISIONS: usize = 16;

/// A local minimum of the gap function (refined).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Minimum {
    /// Wheel profile y (m).
    pub yp: f64,
    /// Rail profile y (m).
    pub yr: f64,
    /// Side-frame lateral position (m).
    pub u: f64,
    /// H: wheel height above the rail without the wheelset's vertical position (m).
    pub h: f64,
    /// ∂H/∂θ_s (m/rad).
    pub dh_dtheta: f64,
    /// Rail slope at the point in the side frame (= the common tangent).
    pub slope: f64,
    /// H' at the point (≈ 0 at a refined interior minimum).
    pub dh_dyp: f64,
    /// Set when the minimum lies at the end of the scanned range: "wheel" or "rail".
    pub edge: Option<&'static str>,
    /// The edge is the lower (negative y_p) end of the range.
    pub edge_lower: bool,
}

/// Result of one scan: the lowest local minima, sorted by `h`.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Scan {
    /// Number of valid entries in `mins`.
    pub n: usize,
    /// Minima, lowest first.
    pub mins: [Minimum; MAX_MINIMA],
}

/// Geometry of one side, with its scratch.
#[derive(Debug, Clone)]
pub(crate) struct SideGeom {
    wheel: Profile,
    rail: Profile,
    wheel_poly: Poly,
    rail_poly: Poly,
    /// The rail's z'', z' ranges per knot cell (`hidden`).
    rail_cells: CellRanges,
    off_w: f64,
    off_r: f64,
    r0: f64,
    scan_y0: f64,
    scan_h: f64,
    scan_z: Vec<f64>,
    /// η = o_w + y_p and ζ = z_w − r0 at the scan points.
    scan_eta: Vec<f64>,
    scan_zeta: Vec<f64>,
    rail_lo: f64,
    rail_hi: f64,
    /// Wheel bounds per scan interval [y_j, y_{j+1}] (`hidden`).
    intervals: Vec<IntervalBounds>,
    /// max(−z_r'', 0) over the whole rail (1/m).
    rail_d2_neg: f64,
    /// A bound on |z_r'| over the whole rail.
    rail_d1_abs: f64,
    /// The flange tip (lowest wheel point at y < 0), if interior to the profile.
    pub y_tip: Option<f64>,
    /// H at scan point k in slot k + 1 (slots 0 and n + 1 and those outside the scanned window
    /// hold +∞ while the scan uses them).
    scratch: Vec<f64>,
    /// The interior minima of the last scan or track, for tracking in the next evaluation.
    last: Scan,
    /// Reference mode: spline evaluation, every candidate refined from its bracket's midpoint.
    full_scan: bool,
    /// Fallback mode of the search: fresh refinements first sample their bracket at s/8
    /// (`refine`), so that of two minima in one half-bracket the lower is found.
    fine: bool,
}

impl SideGeom {
    /// Prepares one side; `scan_step_m` is the coarse scan spacing.
    pub fn new(wheel: &Profile, off_w: f64, rail: &PlacedRail, r0: f64, scan_step_m: f64) -> Self {
        let (w0, w1) = wheel.y_range();
        let n = ((w1 - w0) / scan_step_m).floor() as usize + 1;
        let scan_z: Vec<f64> = (0..n)
            .map(|k| wheel.z_at(w0 + k as f64 * scan_step_m))
            .collect();
        let tip = (0..n)
            .filter(|&k| w0 + k as f64 * scan_step_m < 0.0)
            .min_by(|&a, &b| scan_z[a].total_cmp(&scan_z[b]));
        let y_tip = tip.filter(|&k| k > 0).map(|k| w0 + k as f64 * scan_step_m);
        let (rail_lo, rail_hi) = rail.profile.y_range();
        let wheel_poly = Poly::new(wheel);
        let rail_poly = Poly::new(&rail.profile);
        let intervals = (0..n)
            .map(|j| {
                // The interval's ends exactly as `hidden` computes them.
                let a = w0 + j as f64 * scan_step_m;
                let b = w0 + (j + 1) as f64 * scan_step_m;
                let ranges = wheel_poly.ranges(a, b);
                let ((d2lo, d2hi), (d1lo, d1hi)) = ranges;
                IntervalBounds {
                    w2_max: d2hi,
                    w2_abs: d2lo.abs().max(d2hi.abs()),
                    w1_abs: d1lo.abs().max(d1hi.abs()),
                    ranges,
                }
            })
            .collect();
        let ((r2lo, _), (r1lo, r1hi)) = rail_poly.ranges(rail_lo, rail_hi);
        let rail_cells = rail_poly.cell_ranges();
        Self {
            wheel: wheel.clone(),
            rail: rail.profile.clone(),
            wheel_poly,
            rail_poly,
            rail_cells,
            off_w,
            off_r: rail.offset_m,
            r0,
            scan_y0: w0,
            scan_h: scan_step_m,
            scan_eta: (0..n)
                .map(|k| off_w + (w0 + k as f64 * scan_step_m))
                .collect(),
            scan_zeta: scan_z.iter().map(|z| z - r0).collect(),
            scan_z,
            rail_lo,
            rail_hi,
            intervals,
            rail_d2_neg: (-r2lo).max(0.0),
            rail_d1_abs: r1lo.abs().max(r1hi.abs()),
            y_tip,
            scratch: vec![f64::INFINITY; n + 2],
            last: Scan::default(),
            full_scan: false,
            fine: false,
        }
    }

    /// Lateral offset o_w of the wheel profile origin from the wheelset centre (m).
    pub fn wheel_offset(&self) -> f64 {
        self.off_w
    }

    /// The wheel profile.
    pub fn wheel(&self) -> &Profile {
        &self.wheel
    }

    /// The placed rail profile.
    pub fn rail(&self) -> &Profile {
        &self.rail
    }

    /// Rail offset (m).
    pub fn rail_offset(&self) -> f64 {
        self.off_r
    }

    /// Switches the reference mode (see the module doc) on or off.
    #[cfg(test)]
    pub fn set_full_scan(&mut self, on: bool) {
        self.full_scan = on;
    }

    /// Whether the fallback mode is on.
    pub fn fine(&self) -> bool {
        self.fine
    }

    /// Switches the search's fallback mode (field `fine`) on or off.
    pub fn set_fine(&mut self, on: bool) {
        self.fine = on;
    }

    /// Forgets the tracked minima (called at the start of a cold solve, so that it does not
    /// depend on what was solved before).
    pub fn forget(&mut self) {
        self.last.n = 0;
    }

    /// Remembers the interior refined minima of a scan or track: the candidates the next
    /// `track` follows.
    fn remember(&mut self, scan: &Scan) {
        self.last.n = 0;
        for m in &scan.mins[..scan.n] {
            if m.edge.is_none() {
                self.last.mins[self.last.n] = *m;
                self.last.n += 1;
            }
        }
    }

    #[inline]
    fn wheel_at(&self, yp: f64) -> SplinePoint {
        if self.full_scan {
            self.wheel.eval(yp)
        } else {
            self.wheel_poly.eval(yp)
        }
    }

    #[inline]
    fn rail_at(&self, yr: f64) -> SplinePoint {
        if self.full_scan {
            self.rail.eval(yr)
        } else {
            self.rail_poly.eval(yr)
        }
    }

    #[inline]
    fn wheel_z(&self, yp: f64) -> f64 {
        if self.full_scan {
            self.wheel.z_at(yp)
        } else {
            self.wheel_poly.z(yp)
        }
    }

    /// Point data at y_p: (H, H', H'', ∂H/∂θ_s, u, y_r, rail slope).
    #[inline]
    fn point(&self, ys: f64, n_s: f64, c: f64, yp: f64) -> [f64; 7] {
        let w = self.wheel_at(yp);
        let zeta = w.z - self.r0;
        let eta = self.off_w + yp;
        let u = ys + eta * c - zeta * n_s;
        let yr = u - self.off_r;
        let r = self.rail_at(yr);
        let du = c - w.slope * n_s;
        let dz = n_s + w.slope * c;
        let h = self.r0 + eta * n_s + zeta * c - r.z;
        let g1 = dz - r.slope * du;
        let g2 = w.second * c - r.second * du * du + r.slope * w.second * n_s;
        let dth = eta * c - zeta * n_s + r.slope * (eta * n_s + zeta * c);
        [h, g1, g2, dth, u, yr, r.slope]
    }

    /// H at y_p (m); +∞ where the wheel point is not over the rail.
    fn h_at(&self, ys: f64, n_s: f64, c: f64, yp: f64) -> f64 {
        let zeta = self.wheel_z(yp) - self.r0;
        let eta = self.off_w + yp;
        let yr = ys + eta * c - zeta * n_s - self.off_r;
        if !(yr >= self.rail_lo && yr <= self.rail_hi) {
            return f64::INFINITY;
        }
        let zr = if self.full_scan {
            self.rail.z_at(yr)
        } else {
            self.rail_poly.z(yr)
        };
        self.r0 + eta * n_s + zeta * c - zr
    }

    /// A gap minimum the scan flagged at the rail profile's end, made exact as a contact on the
    /// rail's end point (its vertex) at zero roll: the wheel point over the end found by
    /// bisection between the flagged sample (over the rail) and its neighbour off it, H there,
    /// and the wheel's own slope as the contact's (a vertex has no tangent: the normal is the
    /// wheel's). `None` for other minima or where no neighbour lies off the rail.
    pub(crate) fn rail_vertex(&self, ys: f64, m: &Minimum) -> Option<Minimum> {
        if m.edge != Some("rail") {
            return None;
        }
        let (w0, w1) = self.wheel.y_range();
        let inside = m.yp;
        let outside = if m.edge_lower {
            (m.yp - self.scan_h).max(w0)
        } else {
            (m.yp + self.scan_h).min(w1)
        };
        let over = |y: f64| self.h_at(ys, 0.0, 1.0, y).is_finite();
        if !over(inside) || over(outside) {
            return None;
        }
        let (mut a, mut b) = (inside, outside);
        for _ in 0..60 {
            let mid = 0.5 * (a + b);
            if over(mid) {
                a = mid;
            } else {
                b = mid;
            }
        }
        let yp = a;
        let h_vertex = self.h_at(ys, 0.0, 1.0, yp);
        // A tangent minimum just inside the end, between the flagged sample and the next one in,
        // is the contact where it is lower (the scan saw one local minimum, at the edge): sample
        // two scan steps inward at 1/16 step and refine the lowest by golden section.
        let dir = (inside - outside).signum();
        let n = 32;
        let dy = 2.0 * self.scan_h / n as f64;
        let (mut best, mut kb) = (h_vertex, 0usize);
        for k in 1..=n {
            let h = self.h_at(ys, 0.0, 1.0, yp + dir * k as f64 * dy);
            if h < best {
                (best, kb) = (h, k);
            }
        }
        if kb > 0 && kb < n {
            let (mut lo, mut hi) = (
                yp + dir * (kb - 1) as f64 * dy,
                yp + dir * (kb + 1) as f64 * dy,
            );
            let g = 0.5 * (5f64.sqrt() - 1.0);
            let f = |y: f64| self.h_at(ys, 0.0, 1.0, y);
            for _ in 0..60 {
                let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
                if f(x1) < f(x2) {
                    hi = x2;
                } else {
                    lo = x1;
                }
            }
            let y = 0.5 * (lo + hi);
            return Some(self.minimum_at(y, self.point(ys, 0.0, 1.0, y), None, false));
        }
        let p = self.point(ys, 0.0, 1.0, yp);
        let w = self.wheel.eval(yp);
        let zeta = w.z - self.r0;
        let eta = self.off_w + yp;
        Some(Minimum {
            yp,
            yr: p[5],
            u: p[4],
            h: p[0],
            // ∂H/∂θ_s at zero roll with the wheel's slope for the common tangent (`side` doc).
            dh_dtheta: eta + w.slope * zeta,
            slope: w.slope,
            dh_dyp: p[1],
            edge: None,
            edge_lower: m.edge_lower,
        })
    }

    fn over_rail(&self, ys: f64, n_s: f64, c: f64, yp: f64) -> bool {
        let zeta = self.wheel_z(yp) - self.r0;
        let yr = ys + (self.off_w + yp) * c - zeta * n_s - self.off_r;
        yr >= self.rail_lo && yr <= self.rail_hi
    }

    fn minimum_at(
        &self,
        yp: f64,
        p: [f64; 7],
        edge: Option<&'static str>,
        edge_lower: bool,
    ) -> Minimum {
        Minimum {
            yp,
            edge_lower,
            h: p[0],
            dh_dtheta: p[3],
            u: p[4],
            yr: p[5],
            slope: p[6],
            dh_dyp: p[1],
            edge,
        }
    }
}
