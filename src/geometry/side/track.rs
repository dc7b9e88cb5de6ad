//! Tracking: between the Newton steps of one solve (and from one warm-started solve to the
//! next) the local minima of the gap move continuously with Y and θ, so the minima found last
//! time are re-refined where they now are (Newton on H' from the old position, inside a bracket
//! of ± one scan step) instead of scanning the whole wheel again.
//!
//! Tracking alone cannot see a minimum appear elsewhere (a second contact point coming within
//! reach, or the lowest minimum jumping to another part of the profile), so the search never
//! accepts a tracked result: it confirms the converged roll with one full `scan` and falls back
//! to scanning every step when that scan disagrees (see `search`). Tracking gives up (returns
//! `None`, the caller scans) when there is nothing to track, when a tracked point has left the
//! rail, or when the lowest tracked point is not stationary (H' ≠ 0: it ran into its bracket
//! end, i.e. moved by more than a scan step or ceased to be a minimum).

use super::{Scan, SideGeom};

/// |H'| above this at the lowest tracked point means it is not a refined interior minimum
/// (Newton stops at |Δy| < 1e-13 m, where |H'| ≈ H''·1e-13 ≪ 1e-9 for any H'' < 1e4 /m).
const STATIONARY_SLOPE: f64 = 1e-9;

impl SideGeom {
    /// Re-refines the remembered interior minima at a new position, lowest first; `None` when
    /// the caller must scan instead.
    pub fn track(&mut self, ys: f64, ths: f64) -> Option<Scan> {
        if self.full_scan || self.last.n == 0 {
            return None;
        }
        let (n_s, c) = ths.sin_cos();
        let mut scan = self.last;
        for i in 0..scan.n {
            let m = scan.mins[i];
            if !self.over_rail(ys, n_s, c, m.yp) {
                return None;
            }
            scan.mins[i] = self.refine(ys, ths, m, Some(m.yp));
        }
        scan.mins[..scan.n].sort_by(|a, b| a.h.total_cmp(&b.h));
        let slope = scan.mins[0].dh_dyp.abs();
        if slope > STATIONARY_SLOPE || slope.is_nan() {
            return None;
        }
        self.remember(&scan);
        Some(scan)
    }
}
