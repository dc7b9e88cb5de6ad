//! Normal contact: the Hertz ellipse of two elastic bodies of revolution (SPEC §3.1).
//!
//! Relative principal curvatures: `A = ½·cos δ / r` in the rolling direction (the wheel's rolling
//! circle seen in the tilted contact plane; the rail is straight) and `B = ½(1/ρ_w + 1/ρ_r)`
//! laterally, with signed transverse radii (convex positive, a concave wheel negative, ∞ flat).
//!
//! With `k' = β/α` the axis ratio (minor/major), `m = e² = 1 − k'²`, the Hertz relation
//! (Johnson, *Contact Mechanics*, 1985, eq. 4.39a–c) is
//! `B_s/A_s = (K − D)/(k'² D)`, `D = (K − E)/m`, where `A_s ≤ B_s` are the two curvatures; the
//! major axis α lies along the smaller curvature. It is solved numerically for k' (secant steps in
//! ln k' from Greenwood's estimate k' ≈ (A_s/B_s)^{2/3}; ≈ 5 steps to 1e-13), then
//! `α³ = 3N·D / (2π·E*·A_s)`, `β = k'α`, `p0 = 3N/(2παβ)` and the approach
//! `δ = p0·β·K/E*` (Johnson eq. 4.39c). Since a, b ∝ N^{1/3} and δ ∝ N^{2/3}, the inverse is
//! `N = N_1·(δ/δ_1)^{3/2}` and the contact stiffness `dN/dδ = 3N/(2δ)`.
//!
//! Near-conformal contact (A ≤ 0 or B ≤ 0) is outside Hertz theory: [`hertz_patch`] returns
//! [`ContactError::NonConvexCurvature`]. A caller that prefers to continue may opt in to
//! [`PrincipalCurvatures::regularised`], which raises the smaller curvature to a stated fraction of
//! the larger one (an explicit, documented fallback — never applied silently). Ratios beyond
//! [`MAX_CURVATURE_RATIO`] are rejected too.

use super::elliptic::complete_k_e_d;
use super::error::{ContactError, finite};
use super::material::Material;
use std::f64::consts::PI;

/// Largest curvature ratio B/A (or A/B) accepted: axis ratio ≈ 1/460, far beyond wheel–rail use.
pub const MAX_CURVATURE_RATIO: f64 = 1e4;

/// Relative principal curvatures of the contact (1/m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrincipalCurvatures {
    /// Rolling-direction relative curvature A (1/m).
    pub a_per_m: f64,
    /// Lateral relative curvature B (1/m).
    pub b_per_m: f64,
}

fn curvature_of(what: &'static str, radius_m: f64) -> Result<f64, ContactError> {
    if radius_m.is_nan() || radius_m == 0.0 {
        return Err(ContactError::InvalidRadius {
            what,
            requirement: "non-zero (signed; inf for flat)",
            value_m: radius_m,
        });
    }
    Ok(1.0 / radius_m) // ±inf → 0
}

impl PrincipalCurvatures {
    /// SPEC §3.1 curvatures from the rolling radius (m, > 0), contact angle (rad, |δ| < π/2) and
    /// the signed transverse radii of wheel and rail (m; convex +, concave −, `f64::INFINITY` flat).
    pub fn from_geometry(
        rolling_radius_m: f64,
        contact_angle_rad: f64,
        wheel_transverse_radius_m: f64,
        rail_transverse_radius_m: f64,
    ) -> Result<Self, ContactError> {
        if !(rolling_radius_m.is_finite() && rolling_radius_m > 0.0) {
            return Err(ContactError::InvalidRadius {
                what: "rolling radius",
                requirement: "finite and > 0",
                value_m: rolling_radius_m,
            });
        }
        if !(contact_angle_rad.is_finite() && contact_angle_rad.abs() < 0.5 * PI) {
            return Err(ContactError::InvalidContactAngle {
                angle_rad: contact_angle_rad,
            });
        }
        let kw = curvature_of("wheel transverse radius", wheel_transverse_radius_m)?;
        let kr = curvature_of("rail transverse radius", rail_transverse_radius_m)?;
        Ok(Self {
            a_per_m: 0.5 * contact_angle_rad.cos() / rolling_radius_m,
            b_per_m: 0.5 * (kw + kr),
        })
    }

    /// Opt-in fallback for near-conformal contact: the smaller curvature is raised to at least
    /// `min_fraction` (0 < f ≤ 1) of the larger, which must itself be positive.
    pub fn regularised(&self, min_fraction: f64) -> Result<Self, ContactError> {
        if !(min_fraction > 0.0 && min_fraction <= 1.0) {
            return Err(ContactError::InvalidParameter {
                what: "curvature floor fraction",
                requirement: "in (0, 1]",
                value: min_fraction,
            });
        }
        let big = self.a_per_m.max(self.b_per_m);
        if !(big.is_finite() && big > 0.0) {
            return Err(ContactError::NonConvexCurvature {
                a_per_m: self.a_per_m,
                b_per_m: self.b_per_m,
            });
        }
        Ok(Self {
            a_per_m: self.a_per_m.max(min_fraction * big),
            b_per_m: self.b_per_m.max(min_fraction * big),
        })
    }
}

/// The Hertz contact ellipse.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzPatch {
    /// Semi-axis in the rolling direction (m).
    pub a_m: f64,
    /// Semi-axis in the lateral (contact-plane) direction (m).
    pub b_m: f64,
    /// Peak pressure p0 = 3N/(2πab) (Pa).
    pub p0_pa: f64,
    /// Normal approach (mutual penetration of distant points) δ (m).
    pub approach_m: f64,
    /// Normal load N (N).
    pub normal_load_n: f64,
}

impl HertzPatch {
    /// The patch of semi-axes a × b carrying N under Hertz's elliptic pressure,
    /// p0 = 3N/(2πab), with no approach set: for the tangential problem alone (FASTSIM needs
    /// only a, b, p0 and N).
    pub fn on_ellipse(a_m: f64, b_m: f64, normal_load_n: f64) -> Self {
        Self {
            a_m,
            b_m,
            p0_pa: 3.0 * normal_load_n / (2.0 * PI * a_m * b_m),
            approach_m: 0.0,
            normal_load_n,
        }
    }

    /// Geometric mean semi-axis c = √(ab) (m).
    pub fn c_m(&self) -> f64 {
        (self.a_m * self.b_m).sqrt()
    }
    /// Contact area πab (m²).
    pub fn area_m2(&self) -> f64 {
        PI * self.a_m * self.b_m
    }
    /// Normal contact stiffness dN/dδ = 3N/(2δ) (N/m); 0 for an unloaded patch.
    pub fn stiffness_n_per_m(&self) -> f64 {
        if self.approach_m > 0.0 {
            1.5 * self.normal_load_n / self.approach_m
        } else {
            0.0
        }
    }
    /// True for the zero patch of an unloaded contact.
    pub fn is_unloaded(&self) -> bool {
        self.normal_load_n == 0.0
    }
}

/// Axis ratio k' = minor/major of the ellipse for a curvature ratio `r = B_s/A_s ≥ 1`, with
/// `(K, D)` at the solution.
fn axis_ratio(r: f64) -> Result<(f64, f64, f64), ContactError> {
    let ratio_of = |s: f64| {
        let kp = s.exp();
        let (k, _, d) = complete_k_e_d(kp);
        ((k - d) / (kp * kp * d), k, d)
    };
    if r - 1.0 <= 1e-14 {
        let (k, _, d) = complete_k_e_d(1.0);
        return Ok((1.0, k, d));
    }
    let target = r.ln();
    // Greenwood's estimate b/a ≈ (A/B)^{2/3}; ln(B/A) vs ln k' is close to a straight line of
    // slope −3/2, so secant steps in s = ln k' converge in a handful of iterations.
    let mut s0 = -target / 1.5;
    let (r0, _, _) = ratio_of(s0);
    let mut f0 = r0.ln() - target;
    let mut s1 = (s0 - f0 / -1.5).min(0.0);
    for _ in 0..60 {
        let (r1, k1, d1) = ratio_of(s1);
        let f1 = r1.ln() - target;
        if f1.abs() < 1e-14 {
            return Ok((s1.exp(), k1, d1));
        }
        let slope = if (s1 - s0).abs() > 0.0 {
            (f1 - f0) / (s1 - s0)
        } else {
            -1.5
        };
        let slope = if slope < -0.1 { slope } else { -1.5 }; // ln R decreases with s
        let s2 = (s1 - f1 / slope).min(0.0);
        if (s2 - s1).abs() < 1e-15 {
            return Ok((s2.exp(), k1, d1));
        }
        s0 = s1;
        f0 = f1;
        s1 = s2;
    }
    Err(ContactError::NotConverged {
        ratio: r,
        iterations: 60,
    })
}

fn check_load(normal_load_n: f64) -> Result<(), ContactError> {
    finite("normal load", normal_load_n)?;
    if normal_load_n < 0.0 {
        return Err(ContactError::NegativeLoad {
            load_n: normal_load_n,
        });
    }
    Ok(())
}

fn check_curvatures(curv: &PrincipalCurvatures) -> Result<(f64, f64, bool), ContactError> {
    let (a, b) = (
        finite("curvature A", curv.a_per_m)?,
        finite("curvature B", curv.b_per_m)?,
    );
    if !(a > 0.0 && b > 0.0) {
        return Err(ContactError::NonConvexCurvature {
            a_per_m: a,
            b_per_m: b,
        });
    }
    let ratio = b / a;
    if !(1.0 / MAX_CURVATURE_RATIO..=MAX_CURVATURE_RATIO).contains(&ratio) {
        return Err(ContactError::CurvatureRatioOutOfRange {
            ratio,
            max: MAX_CURVATURE_RATIO,
        });
    }
    // (smaller, larger, major axis along rolling?)
    Ok(if a <= b { (a, b, true) } else { (b, a, false) })
}

/// Hertz ellipse for normal load N (N, ≥ 0; 0 gives the zero patch) — see the module doc.
pub fn hertz_patch(
    normal_load_n: f64,
    curv: &PrincipalCurvatures,
    mat: &Material,
) -> Result<HertzPatch, ContactError> {
    check_load(normal_load_n)?;
    mat.validate()?;
    let (a_small, a_large, major_rolling) = check_curvatures(curv)?;
    if normal_load_n == 0.0 {
        return Ok(HertzPatch {
            a_m: 0.0,
            b_m: 0.0,
            p0_pa: 0.0,
            approach_m: 0.0,
            normal_load_n: 0.0,
        });
    }
    let (kp, k, d) = axis_ratio(a_large / a_small)?;
    let e_star = mat.combined_modulus_pa();
    let major = (3.0 * normal_load_n * d / (2.0 * PI * e_star * a_small)).cbrt();
    let minor = kp * major;
    let p0 = 3.0 * normal_load_n / (2.0 * PI * major * minor);
    let approach = p0 * minor * k / e_star;
    let (a_m, b_m) = if major_rolling {
        (major, minor)
    } else {
        (minor, major)
    };
    Ok(HertzPatch {
        a_m,
        b_m,
        p0_pa: p0,
        approach_m: approach,
        normal_load_n,
    })
}

/// Normal load (N) that produces the approach δ (m, ≥ 0): `N = (δ/δ_1)^{3/2}` with δ_1 the
/// approach under 1 N.
pub fn normal_load_from_approach(
    approach_m: f64,
    curv: &PrincipalCurvatures,
    mat: &Material,
) -> Result<f64, ContactError> {
    finite("approach", approach_m)?;
    if approach_m < 0.0 {
        return Err(ContactError::InvalidParameter {
            what: "approach",
            requirement: ">= 0 m (negative is separation: no contact)",
            value: approach_m,
        });
    }
    let unit = hertz_patch(1.0, curv, mat)?;
    Ok((approach_m / unit.approach_m).powf(1.5))
}

#[cfg(test)]
#[path = "hertz_tests.rs"]
mod tests;
