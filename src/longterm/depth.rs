//! Total wear of a wheel from its initial and current profiles: the normal depth on the initial
//! profile's points, `d(y) = (z_worn(y) − z_new(y))·cos δ(y)` with δ = atan z_new'(y) (to first
//! order in d the distance along the normal between the two curves; wheel material lies above
//! the line, so wear raises z), the worn area `A = ∫ (z_worn − z_new) dy = ∫ d ds`
//! (trapezoidal over the points) and the largest depth.
//!
//! [`DepthConvention::Vertical`] reports the seed's convention instead, `z_worn(y) − z_new(y)`
//! at the same y: larger than the normal depth by 1/cos δ (+6 % at 20°, ×2.9 on the 70° flank).
//! The convention changes only what is reported; the profiles, the updates and the run's own
//! checks (the reprofiling depth limit, the adaptive step) always use the normal depth.

use crate::profile::Profile;

/// How a wear depth is measured.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum DepthConvention {
    /// Along the initial profile's normal (wheelwear's default).
    #[default]
    Normal,
    /// Vertically, z_worn − z_new at the same lateral position (the seed's convention).
    Vertical,
}

impl DepthConvention {
    /// From `normal` or `vertical`.
    pub fn from_name(name: &str) -> Result<Self, String> {
        match name {
            "normal" => Ok(Self::Normal),
            "vertical" => Ok(Self::Vertical),
            other => Err(format!(
                "unknown depth convention {other:?}: expected normal or vertical"
            )),
        }
    }

    /// `normal` or `vertical`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Normal => "normal",
            Self::Vertical => "vertical",
        }
    }
}

/// Depth of wear per lateral position of the initial profile.
#[derive(Debug, Clone, PartialEq)]
pub struct WearDepth {
    /// Lateral positions (m, wheel profile frame).
    pub y_m: Vec<f64>,
    /// Normal depth removed (m).
    pub depth_m: Vec<f64>,
    /// Worn area (m²).
    pub worn_area_m2: f64,
    /// Largest depth (m).
    pub max_depth_m: f64,
}

/// The wear of `current` relative to `initial` on the initial profile's points inside the
/// current profile's lateral range, as the normal depth.
pub fn wear_depth(initial: &Profile, current: &Profile) -> WearDepth {
    wear_depth_as(initial, current, DepthConvention::Normal)
}

/// [`wear_depth`] with the depth measured by `convention` (the worn area is the same).
pub fn wear_depth_as(
    initial: &Profile,
    current: &Profile,
    convention: DepthConvention,
) -> WearDepth {
    let (lo, hi) = current.y_range();
    let (mut y, mut d, mut dz) = (Vec::new(), Vec::new(), Vec::new());
    for (&yi, &zi) in initial.y().iter().zip(initial.z()) {
        if yi < lo || yi > hi {
            continue;
        }
        let slope = initial.eval(yi).slope;
        let delta_z = current.z_at(yi) - zi;
        y.push(yi);
        dz.push(delta_z);
        d.push(match convention {
            DepthConvention::Normal => delta_z / (1.0 + slope * slope).sqrt(),
            DepthConvention::Vertical => delta_z,
        });
    }
    let area = y
        .windows(2)
        .zip(dz.windows(2))
        .map(|(a, b)| 0.5 * (b[0] + b[1]) * (a[1] - a[0]))
        .sum();
    let max = d.iter().fold(0.0f64, |m, &v| m.max(v));
    WearDepth {
        y_m: y,
        depth_m: d,
        worn_area_m2: area,
        max_depth_m: max,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A profile raised uniformly by h has depth h·cos δ everywhere and worn area h·(y range):
    /// exact up to rounding; the largest depth is h·cos δ_min, and S1002's flattest slope
    /// (0.0089) makes that 4e-5·h short of h, hence the 1e-4 relative bound.
    #[test]
    fn uniform_lift_gives_cosine_depth_and_rectangle_area() {
        let s = Profile::s1002();
        let h = 1e-4;
        let pts: Vec<(f64, f64)> = s.y().iter().zip(s.z()).map(|(&y, &z)| (y, z + h)).collect();
        let w = s.with_points(&pts).unwrap();
        let d = wear_depth(&s, &w);
        let (a, b) = s.y_range();
        assert!((d.worn_area_m2 - h * (b - a)).abs() < 1e-12 * (b - a));
        assert!((d.max_depth_m - h).abs() < 1e-4 * h);
        let k = d
            .y_m
            .iter()
            .position(|&y| (y - 0.015).abs() < 1e-9)
            .unwrap();
        let slope = s.eval(0.015).slope;
        assert!((d.depth_m[k] - h / (1.0 + slope * slope).sqrt()).abs() < 1e-15);
    }

    /// The unworn profile has zero wear.
    #[test]
    fn identical_profiles_have_no_wear() {
        let s = Profile::s1002();
        let d = wear_depth(&s, &s);
        assert_eq!(d.worn_area_m2, 0.0);
        assert_eq!(d.max_depth_m, 0.0);
    }

    /// The vertical depth of a uniform vertical lift h is h everywhere (the lift itself, exact)
    /// and the normal depth times √(1 + slope²) at every point (to rounding, 1e-15 relative);
    /// the worn area does not depend on the convention.
    #[test]
    fn vertical_depth_is_the_lift_and_normal_times_secant() {
        let s = Profile::s1002();
        let h = 1e-4;
        let pts: Vec<(f64, f64)> = s.y().iter().zip(s.z()).map(|(&y, &z)| (y, z + h)).collect();
        let w = s.with_points(&pts).unwrap();
        let n = wear_depth(&s, &w);
        let v = wear_depth_as(&s, &w, DepthConvention::Vertical);
        assert_eq!(n.worn_area_m2, v.worn_area_m2);
        for ((y, dn), dv) in n.y_m.iter().zip(&n.depth_m).zip(&v.depth_m) {
            assert!((dv - h).abs() < 1e-15, "y = {y}: {dv}");
            let slope = s.eval(*y).slope;
            assert!((dn * (1.0 + slope * slope).sqrt() - dv).abs() <= 1e-15 * dv.abs().max(h));
        }
        assert!(v.max_depth_m >= n.max_depth_m);
        assert_eq!(
            DepthConvention::from_name("vertical"),
            Ok(DepthConvention::Vertical)
        );
        assert!(DepthConvention::from_name("sideways").is_err());
    }
}
