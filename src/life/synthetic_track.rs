//! A line built from a curve-radius distribution: for each radius R_i with share s_i of the
//! line's length L, a left-hand and a right-hand curve of equivalent length s_i·L/2 each (the
//! circular part plus half of each transition: a clothoid's curvature ramps linearly, so half of
//! its length counts as curve), the rest straight (less the transitions' other halves), split
//! evenly between the curves (the line is longer than L only where that leaves less than the
//! 10 m needed between two curves so the transitions of a reverse curve never touch; the line
//! starts and ends with half such a straight, which a lap joins).
//!
//! Cant by rule, from the equilibrium cant at the case speed V (quasi-static balance of gravity
//! and centripetal acceleration over the rail-head distance G = 1500 mm):
//! `h_eq = G·V² / (g·R)`; `balanced`: h = min(h_eq, h_max); `deficiency`: h = clamp(h_eq − I,
//! 0, h_max) for a cant deficiency I; `none`: h = 0. Transitions ramp the cant at 1:400
//! (0.4 m per mm of cant; an assumed design value of the order of the normal limits for mixed
//! traffic), at least 20 m, at most half the curve's equivalent length.

use super::profile::CurveDistribution;
use std::fmt::Write;

/// Rail-head centre distance of standard gauge (mm), the lever arm of cant.
pub const RAIL_HEAD_DISTANCE_MM: f64 = 1500.0;
/// Gravity (m/s²).
pub const GRAVITY_MPS2: f64 = 9.81;
/// Transition length per mm of cant (m): a 1:400 ramp.
pub const RAMP_M_PER_MM: f64 = 0.4;
/// Shortest transition (m).
pub const MIN_TRANSITION_M: f64 = 20.0;
/// Shortest straight between two curves (m).
pub const MIN_STRAIGHT_M: f64 = 10.0;
/// Default line length (m).
pub const DEFAULT_LENGTH_M: f64 = 2000.0;
/// Default largest cant (mm).
pub const DEFAULT_MAX_CANT_MM: f64 = 150.0;

/// The equilibrium cant (mm) of radius `radius_m` at `speed_mps`.
pub fn equilibrium_cant_mm(radius_m: f64, speed_mps: f64) -> f64 {
    RAIL_HEAD_DISTANCE_MM * speed_mps * speed_mps / (GRAVITY_MPS2 * radius_m)
}

impl CurveDistribution {
    /// The cant (mm) the rule gives radius `radius_m` at `speed_mps`.
    pub fn cant_mm(&self, radius_m: f64, speed_mps: f64) -> f64 {
        let h_max = self.max_cant_mm.unwrap_or(DEFAULT_MAX_CANT_MM);
        let h_eq = equilibrium_cant_mm(radius_m, speed_mps);
        match self.cant.as_deref().unwrap_or("balanced") {
            "none" => 0.0,
            "deficiency" => (h_eq - self.cant_deficiency_mm.unwrap_or(0.0)).clamp(0.0, h_max),
            _ => h_eq.min(h_max),
        }
    }

    /// The line as a track file (TOML), named `name`, at `speed_mps` (for the cant).
    pub fn track_toml(&self, name: &str, speed_mps: f64) -> String {
        let length = self.length_m.unwrap_or(DEFAULT_LENGTH_M);
        // Per radius: equivalent length of each of its two curves, its cant and transition.
        let curves: Vec<(f64, f64, f64, f64)> = self
            .radius_m
            .iter()
            .zip(&self.share)
            .map(|(&r, &s)| {
                let equivalent = 0.5 * s * length;
                let h = self.cant_mm(r, speed_mps);
                let transition = (RAMP_M_PER_MM * h)
                    .max(MIN_TRANSITION_M)
                    .min(0.5 * equivalent);
                (r, h, equivalent, transition)
            })
            .collect();
        // A curve occupies its equivalent length plus one transition (two halves outside it).
        let occupied: f64 = curves.iter().map(|c| 2.0 * (c.2 + c.3)).sum();
        let gaps = 2 * self.radius_m.len();
        let straight = ((length - occupied).max(0.0) / gaps as f64).max(MIN_STRAIGHT_M);
        let mut t = String::new();
        let _ = writeln!(
            t,
            "# Built by wheelwear from a curve-radius distribution: radii {:?} m, shares {:?} of \
             {length} m, cant rule {}, at {speed_mps} m/s.",
            self.radius_m,
            self.share,
            self.cant.as_deref().unwrap_or("balanced")
        );
        let _ = writeln!(t, "name = {name:?}\n");
        let seg = |t: &mut String, kind: &str, len: f64, curve: Option<(f64, f64)>| {
            let _ = writeln!(t, "[[segment]]\ntype = \"{kind}\"\nlength_m = {len}");
            if let Some((r, h)) = curve {
                let _ = writeln!(t, "radius_m = {r}\nsuperelevation_mm = {h}");
            }
            t.push('\n');
        };
        // The line starts and ends with half a straight (a lap joins them into one).
        let mut first = true;
        for &(r, h, equivalent, transition) in &curves {
            let circular = equivalent - transition;
            for hand in [1.0, -1.0] {
                let gap = if first { 0.5 * straight } else { straight };
                first = false;
                seg(&mut t, "straight", gap, None);
                seg(&mut t, "clothoid", transition, None);
                seg(&mut t, "curve", circular, Some((hand * r, hand * h)));
                seg(&mut t, "clothoid", transition, None);
            }
        }
        seg(&mut t, "straight", 0.5 * straight, None);
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::Track;

    fn dist(radii: &[f64], shares: &[f64]) -> CurveDistribution {
        CurveDistribution {
            radius_m: radii.to_vec(),
            share: shares.to_vec(),
            cant: None,
            cant_deficiency_mm: None,
            max_cant_mm: None,
            length_m: None,
        }
    }

    /// R1000 at 30 m/s: h_eq = 1500·900 / (9.81·1000) = 137.6 mm, under the 150 mm cap; the
    /// built line's curvature integrates to the shares (clothoids half), both hands equally.
    #[test]
    fn built_line_holds_the_asked_curve_shares_and_balanced_cant() {
        let d = dist(&[1000.0, 500.0], &[0.5, 0.2]);
        assert!((d.cant_mm(1000.0, 30.0) - 137.614).abs() < 1e-3);
        assert_eq!(d.cant_mm(500.0, 30.0), 150.0);
        let track =
            Track::from_toml_str(&d.track_toml("t", 30.0), std::path::Path::new("")).unwrap();
        assert!(
            (track.length_m() - 2000.0).abs() < 1e-6,
            "{}",
            track.length_m()
        );
        // Σ |κ| ds over the line = Σ_i s_i L / R_i (each radius's equivalent length over R).
        let (mut integral, mut signed) = (0.0, 0.0);
        // Midpoint sums at 1 cm: exact on the constant-curvature parts and on the linear
        // clothoids; 1e-3 leaves room only for the segment joins falling inside a step.
        let ds = 0.01;
        let n = (track.length_m() / ds) as usize;
        for k in 0..n {
            let c = track.at((k as f64 + 0.5) * ds).curvature_1_per_m;
            integral += c.abs() * ds;
            signed += c * ds;
        }
        let want = 0.5 * 2000.0 / 1000.0 + 0.2 * 2000.0 / 500.0;
        assert!(
            (integral - want).abs() < 1e-3 * want,
            "{integral} vs {want}"
        );
        assert!(
            signed.abs() < 1e-6 * want,
            "left and right curves balance: {signed}"
        );
    }

    #[test]
    fn deficiency_rule_takes_the_deficiency_off_the_equilibrium_cant() {
        let mut d = dist(&[1000.0], &[1.0]);
        d.cant = Some("deficiency".into());
        d.cant_deficiency_mm = Some(100.0);
        assert!((d.cant_mm(1000.0, 30.0) - 37.614).abs() < 1e-3);
        assert_eq!(d.cant_mm(3000.0, 10.0), 0.0);
        d.cant = Some("none".into());
        assert_eq!(d.cant_mm(300.0, 40.0), 0.0);
    }
}
