//! The coarse scan of the vertical gap H over the wheel profile (spacing s = 0.5 mm), its
//! discrete local minima, and which of them are worth refining.
//!
//! The scan samples H at the wheel points over the rail and takes every sample lower than
//! its neighbours as a candidate (the `MAX_MINIMA` lowest). Refining a candidate (Newton on
//! H' in its bracket [y_{k−1}, y_{k+1}]) is the expensive part, and most candidates are
//! irrelevant: only the lowest minimum (the contact) and minima within `margin` of it (second
//! points) matter. A candidate can be skipped without refining it when its bracket provably
//! holds nothing that low: on each half of the bracket H lies above its chord minus
//! `K s²/8` (linear interpolation error, K ≥ |H''| on the bracket), and the chord lies above
//! the candidate's sample h_k, so every refined value there is ≥ h_k − K s²/8. With
//! (see `side`) `H'' = w''c − z_r''u'² + z_r'w''n`, `u' = c − w'n`,
//! `K = W2 (c + R1 |n|) + R2 (c + W1 |n|)²`, where W1, W2 bound |w'|, |w''| on the wheel bracket
//! and R1, R2 bound |z_r'|, |z_r''| over the rail positions the bracket maps to (u of the three
//! samples, widened by the bow of u between samples, |u''| s²/8 = W2 |n| s²/8). A candidate is
//! skipped when h_k − K s²/8 > (lowest refined value so far) + margin: it can then be neither
//! the contact nor a second point, which is all the search reports. On a new tread the bound
//! is below 1e-6 m, so the tread candidate is refined and distant ones (flange root, field
//! side) are skipped; where a second point can exist (the bound straddles the margin) the
//! candidate is refined exactly as without the shortcut. Candidates at the end of the scanned
//! range are always refined. In the reference mode (`full_scan`) every candidate is refined.
//! Minima the samples do not show as candidates, or that a candidate's refinement can miss,
//! are searched afterwards on the same kind of bound (`hidden`).

use super::{MAX_MINIMA, Minimum, Scan, SideGeom};

impl SideGeom {
    /// Scans H over the wheel and refines the lowest local minima that can lie within
    /// `margin_m` of the lowest one (the others are dropped). Returns `None` when no wheel point
    /// lies over the rail.
    pub fn scan(&mut self, ys: f64, ths: f64, margin_m: f64) -> Option<Scan> {
        let (n_s, c) = ths.sin_cos();
        let n = self.scan_z.len();
        // Index window: invert u ≈ Y_s + η c + r0 n (|ζ n| ≤ 40 mm · |n| covered by the margin).
        let margin = 0.04 * n_s.abs() + 2.0 * self.scan_h;
        let to_k =
            |u: f64| (((u - ys - self.r0 * n_s) / c - self.off_w) - self.scan_y0) / self.scan_h;
        let k_lo = to_k(self.off_r + self.rail_lo - margin).floor().max(0.0);
        let k_hi = to_k(self.off_r + self.rail_hi + margin).ceil();
        if !(k_hi >= 0.0 && k_lo <= (n - 1) as f64) {
            return None;
        }
        let (k_lo, k_hi) = (k_lo as usize, (k_hi as usize).min(n - 1));
        // Sample H (slot k + 1 of the scratch; the slots just outside the window are +∞).
        let (lo, hi) = (self.rail_lo, self.rail_hi);
        let yr0 = ys - self.off_r;
        let h0 = self.r0;
        self.scratch[k_lo] = f64::INFINITY;
        self.scratch[k_hi + 2] = f64::INFINITY;
        let etas = &self.scan_eta[k_lo..=k_hi];
        let zetas = &self.scan_zeta[k_lo..=k_hi];
        let out = &mut self.scratch[k_lo + 1..=k_hi + 1];
        let mut any = false;
        match self.rail_poly.uniform() {
            // The hot loop: branch-free, the rail polynomial evaluated inline.
            Some((ry0, inv, segs)) if !self.full_scan => {
                let last = segs.len() as i64 - 1;
                for ((&eta, &zeta), o) in etas.iter().zip(zetas).zip(out.iter_mut()) {
                    let yr = yr0 + eta * c - zeta * n_s;
                    let i = (((yr - ry0) * inv) as i64).clamp(0, last) as usize;
                    let [yi, c0, c1, c2, c3] = segs[i];
                    let t = yr - yi;
                    let zr = c0 + t * (c1 + t * (c2 + t * c3));
                    let inside = yr >= lo && yr <= hi;
                    any |= inside;
                    *o = if inside {
                        h0 + eta * n_s + zeta * c - zr
                    } else {
                        f64::INFINITY
                    };
                }
            }
            _ => {
                let (full, rail, poly) = (self.full_scan, &self.rail, &self.rail_poly);
                let rail_z = |yr: f64| if full { rail.z_at(yr) } else { poly.z(yr) };
                for ((&eta, &zeta), o) in etas.iter().zip(zetas).zip(out.iter_mut()) {
                    let yr = yr0 + eta * c - zeta * n_s;
                    *o = if yr >= lo && yr <= hi {
                        any = true;
                        h0 + eta * n_s + zeta * c - rail_z(yr)
                    } else {
                        f64::INFINITY
                    };
                }
            }
        }
        if !any {
            return None;
        }
        let mut scan = Scan::default();
        for k in k_lo..=k_hi {
            let (left, h, right) = (self.scratch[k], self.scratch[k + 1], self.scratch[k + 2]);
            if !(h <= left && h < right) {
                continue;
            }
            // Keep the MAX_MINIMA lowest (insertion into the sorted fixed array).
            let mut pos = scan.n;
            while pos > 0 && scan.mins[pos - 1].h > h {
                pos -= 1;
            }
            if pos >= MAX_MINIMA {
                continue;
            }
            let end = scan.n.min(MAX_MINIMA - 1);
            for j in (pos..end).rev() {
                scan.mins[j + 1] = scan.mins[j];
            }
            let (edge, edge_lower) = if !left.is_finite() {
                (Some(if k == 0 { "wheel" } else { "rail" }), true)
            } else if !right.is_finite() {
                (Some(if k + 1 >= n { "wheel" } else { "rail" }), false)
            } else {
                (None, false)
            };
            scan.mins[pos] = Minimum {
                yp: self.scan_y0 + k as f64 * self.scan_h,
                h,
                edge,
                edge_lower,
                ..Minimum::default()
            };
            scan.n = (scan.n + 1).min(MAX_MINIMA);
        }
        // Refine in ascending order of the sampled value, skipping what provably cannot come
        // within `margin_m` of the lowest refined value (module doc).
        // Scan indices of the refined and skipped candidates (`hidden`).
        let (mut refined, mut skipped) = ([0usize; MAX_MINIMA], [0usize; MAX_MINIMA]);
        let (mut n_refined, mut n_skipped) = (0, 0);
        let index = |m: &Minimum| ((m.yp - self.scan_y0) / self.scan_h).round() as usize;
        let mut best = f64::INFINITY;
        let mut kept = 0;
        for i in 0..scan.n {
            let m = scan.mins[i];
            if !self.full_scan
                && m.edge.is_none()
                && m.h > best + margin_m
                && m.h - self.dip_bound(ys, n_s, c, m.yp) > best + margin_m
            {
                skipped[n_skipped] = index(&m);
                n_skipped += 1;
                continue;
            }
            refined[n_refined] = index(&m);
            n_refined += 1;
            // Newton starts at the bracket half's midpoint, as in the reference mode: where a
            // half holds two minima (nearly conformal contact) the start decides which one is
            // found, and the scan must decide it the same way whatever was tracked before.
            let r = self.refine(ys, ths, m, None);
            best = best.min(r.h);
            scan.mins[kept] = r;
            kept += 1;
        }
        // A lower minimum between samples outside every bracket (worn profiles).
        self.hidden_minima(
            (ys, n_s, c),
            (k_lo, k_hi),
            &refined[..n_refined],
            &skipped[..n_skipped],
            &mut scan,
            &mut kept,
            best,
        );
        scan.n = kept;
        // Refinement can reorder nearly equal minima.
        scan.mins[..scan.n].sort_by(|a, b| a.h.total_cmp(&b.h));
        self.remember(&scan);
        Some(scan)
    }

    /// `K s²/8` of the module doc for the bracket around the scan point `yp`: how far the
    /// refined minimum in the bracket can lie below the sampled value (m), plus rounding slack.
    fn dip_bound(&self, ys: f64, n_s: f64, c: f64, yp: f64) -> f64 {
        let s = self.scan_h;
        let (w2, w1) = self.wheel_poly.bounds(yp - s, yp + s);
        let u_at = |y: f64| ys + (self.off_w + y) * c - (self.wheel_poly.z(y) - self.r0) * n_s;
        let (ua, um, ub) = (u_at(yp - s), u_at(yp), u_at(yp + s));
        let bow = w2 * n_s.abs() * s * s / 8.0 + 1e-9;
        let (r2, r1) = self.rail_poly.bounds(
            ua.min(um).min(ub) - bow - self.off_r,
            ua.max(um).max(ub) + bow - self.off_r,
        );
        let du = c + w1 * n_s.abs();
        let k = w2 * (c + r1 * n_s.abs()) + r2 * du * du;
        k * s * s / 8.0 + 1e-12
    }
}
