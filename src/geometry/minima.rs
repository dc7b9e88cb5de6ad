//! Every local minimum of one wheel's undeformed vertical gap to its rail at a given lateral
//! position and zero roll: the candidate patches of the elastic contact model (SPEC §6), where
//! the rigid search keeps only the lowest one or two.
//!
//! With the wheelset at side-frame displacement `Y_s` and roll 0, `H(y_p) = ζ(y_p) −
//! z_r(Y_s + o_w + y_p − o_r)` (see `side`); its local minima within `margin` of the lowest are
//! refined to 1e-13 m by the same scan as the rigid search. Each minimum also carries its
//! **tilt coefficient** `b = y_p + z_r'·ζ` (m/rad): rolling the wheelset by θ_s about its centre
//! moves the minimum by `ΔH = P(θ_s) + b·θ_s + O(θ_s²)` once the profile is shifted laterally to
//! `Y_eff = Y_s + o_w (cos θ_s − 1) + r0 sin θ_s`, with `P = o_w sin θ_s + r0 (1 − cos θ_s)` the
//! height change of the point (o_w, 0) on the wheel. It follows from the envelope theorem on
//! `∂H/∂θ_s = η + z_r'(ζ − r0)` and `∂H/∂Y_s = −z_r'` (`side`): b = ∂H/∂θ_s − r0·(−∂H/∂Y_s)·(−1)
//! − o_w. The neglected term is ½θ²(ζ² z_r'' + …): ≤ 3 µm for |θ| ≤ 10 mrad on the 13 mm gauge
//! corner (|ζ| ≤ 35 mm), against penetrations of ~0.1 mm.

//!
//! **Vertex contacts.** A minimum the scan finds at the end of the rail profile is where the
//! wheel touches the rail's end point: a worn flange reaching below the modelled head (the
//! built-in UIC60 ends at its flank tangent point, 14.26 mm below the top; at 1:20 the flank
//! below is vertical and no wheel flank under 90° touches it except at that point). It is kept as
//! a contact on that point (`side::rail_vertex`): the wheel point over the rail's end, H there,
//! and the wheel's slope as the contact's, since a vertex has no tangent of its own. A minimum at
//! the wheel profile's end is no contact.

use super::ContactSearch;
use crate::geometry::side::MAX_MINIMA;
use crate::geometry::{ContactPoint, GeometryError, Side};

/// One local minimum of the gap at zero roll.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GapMinimum {
    /// The point (its `gap_m` is `h_m` minus the lowest minimum's).
    pub point: ContactPoint,
    /// H: wheel height above the rail at this point without the wheelset's vertical position (m).
    pub h_m: f64,
    /// Tilt coefficient b (m/rad, module doc).
    pub tilt_m_per_rad: f64,
}

/// The minima of one wheel, lowest first.
#[derive(Debug, Clone, Copy)]
pub struct WheelMinima {
    /// Number of minima.
    pub n: usize,
    /// Minima; entries beyond `n` are unspecified.
    pub minima: [GapMinimum; MAX_MINIMA],
}

impl ContactSearch {
    /// The wheel's lateral offset o_w (m: track-frame |y| of the wheel profile origin) on `side`.
    pub fn wheel_offset_m(&self, side: Side) -> f64 {
        self.side(side).wheel_offset()
    }

    /// Nominal rolling radius r0 (m).
    pub fn nominal_radius_m(&self) -> f64 {
        self.r0
    }

    /// The local minima of the gap of wheel `side` at side-frame displacement `y_side_m`
    /// (`Y_s = sign·Y`) and zero roll, within `margin_m` of the lowest, excluding minima at the
    /// end of a profile (they are no contact); an error if no wheel point lies over the rail or
    /// the lowest minimum is at a profile's edge or on the flange tip (the wheel has left its
    /// rail).
    pub fn wheel_minima(
        &mut self,
        side: Side,
        y_side_m: f64,
        margin_m: f64,
    ) -> Result<WheelMinima, GeometryError> {
        let y_m = side.sign() * y_side_m;
        let tip_margin = self.opts.flange_tip_margin_m;
        let g = self.side_mut(side);
        let scan = g
            .scan(y_side_m, 0.0, margin_m)
            .ok_or(GeometryError::NoOverlap { y_m, side })?;
        // A minimum at the rail profile's end is a contact on the rail's end point (`rail_vertex`);
        // one at the wheel profile's end is none.
        let mut mins = scan.mins;
        for m in mins[..scan.n].iter_mut() {
            if let Some(v) = g.rail_vertex(y_side_m, m) {
                *m = v;
            }
        }
        mins[..scan.n].sort_by(|a, b| a.h.total_cmp(&b.h));
        let low = mins[0];
        if let Some(which) = low.edge {
            let y_profile_m = if which == "wheel" {
                low.yp
            } else {
                let (a, b) = g.rail().y_range();
                if low.edge_lower { a } else { b }
            };
            return Err(GeometryError::EdgeContact {
                y_m,
                side,
                which,
                y_profile_m,
            });
        }
        if let Some(tip) = g.y_tip
            && low.yp <= tip + tip_margin
        {
            return Err(GeometryError::FlangeTip {
                y_m,
                side,
                y_wheel_m: low.yp,
                y_tip_m: tip,
            });
        }
        let mut out = WheelMinima {
            n: 0,
            minima: [GapMinimum {
                point: ContactPoint::EMPTY,
                h_m: 0.0,
                tilt_m_per_rad: 0.0,
            }; MAX_MINIMA],
        };
        let g = self.side(side);
        for m in mins[..scan.n]
            .iter()
            .filter(|m| m.edge.is_none() && m.h - low.h <= margin_m)
        {
            let point = self.point(side, g, m, m.h - low.h);
            let zeta = g.wheel().z_at(m.yp);
            out.minima[out.n] = GapMinimum {
                point,
                h_m: m.h,
                tilt_m_per_rad: m.yp + m.slope * zeta,
            };
            out.n += 1;
        }
        Ok(out)
    }
}
