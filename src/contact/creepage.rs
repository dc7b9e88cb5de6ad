//! Creepages: the relative velocity of wheel and rail material points at the contact divided by
//! the vehicle speed V, in the contact plane (SPEC §3.2), from the wheelset's full rigid-body
//! kinematics.
//!
//! Frames: track frame x forward, y left, z up; the wheelset frame is the track frame yawed by ψ
//! (positive: nose to the left), x_w = (cos ψ, sin ψ, 0), axle a = (−sin ψ, cos ψ, 0). The contact
//! point sits at `P − C = l·a − r·z` (l: signed arm along the axle, +left; r: rolling radius).
//! The wheelset's angular velocity is `Ω = ω·a + θ̇·x_w + (ψ̇ + V·κ)·z` (ω > 0 rolls forward, κ the
//! track curvature: the track frame itself turns at V·κ), its centre moves at `V·x + ẏ·y`
//! (the κ·y_wheelset term, y/R ≲ 1e-5, is neglected), and the rail is at rest, so the slip
//! velocity is `v = V·x + ẏ·y + Ω × (P − C)`.
//!
//! Contact frame (right-handed, attached to the yawed wheelset): x_c = x_w; normal n (on the
//! wheel, from the rail) = (0, −sin δ, cos δ) on the left wheel and (0, +sin δ, cos δ) on the
//! right in (x_w, a, z), so δ > 0 pushes either wheel toward the track centre; y_c = n × x_c =
//! (0, cos δ, ±sin δ) (upper sign left), i.e. "left" tilted into the contact plane.
//! Then `ξ = v·x_c/V`, `η = v·y_c/V`, `φ = Ω·n/V` (1/m). The normal component of v (the contact
//! point's motion over the profile, which a rigid-contact constraint cancels with the wheelset's
//! vertical motion, not an input here) is discarded by the projection.
//!
//! Classic linearised forms (Wickens; Garg & Dukkipati 1984, §4) for ω = V/r0 and small angles:
//! `ξ = (1 − r/r0) − l(ψ̇/V + κ)`, `η = (ẏ + r0 θ̇)/V − ψ`, `φ = ∓ sin δ / r0 + ψ̇/V + κ`;
//! [`linearised_creepages`] returns them for checks and for the linear stability analysis.

use super::error::{ContactError, finite};

/// Which wheel of the wheelset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Side {
    /// Left wheel (+y side of the track).
    Left,
    /// Right wheel (−y side).
    Right,
}

impl Side {
    /// +1 for the left wheel, −1 for the right.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }
    /// The other wheel.
    pub fn mirrored(self) -> Self {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }
}

/// Creepages in the contact plane (Kalker's ξ, η, φ).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Creepages {
    /// Longitudinal creepage ξ (dimensionless).
    pub xi: f64,
    /// Lateral creepage η, along the contact-plane lateral direction (dimensionless).
    pub eta: f64,
    /// Spin creepage φ (1/m).
    pub phi_per_m: f64,
}

impl Creepages {
    /// Creepages ξ, η (dimensionless) and spin φ (1/m).
    pub const fn new(xi: f64, eta: f64, phi_per_m: f64) -> Self {
        Self { xi, eta, phi_per_m }
    }

    /// Checks that all three are finite.
    pub fn validate(&self) -> Result<(), ContactError> {
        finite("longitudinal creepage xi", self.xi)?;
        finite("lateral creepage eta", self.eta)?;
        finite("spin creepage phi", self.phi_per_m)?;
        Ok(())
    }
}

/// Kinematic state of one wheel–rail contact (track frame, module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelKinematics {
    /// Vehicle (track-frame) forward speed V (m/s).
    pub speed_mps: f64,
    /// Wheelset lateral velocity relative to the track ẏ (m/s, +left).
    pub lateral_velocity_mps: f64,
    /// Wheelset yaw relative to the track ψ (rad, + nose left).
    pub yaw_rad: f64,
    /// Yaw rate relative to the track frame ψ̇ (rad/s).
    pub yaw_rate_rad_s: f64,
    /// Wheelset spin about its axle ω (rad/s, > 0 rolling forward).
    pub rolling_speed_rad_s: f64,
    /// Wheelset roll rate θ̇ about its longitudinal axis (rad/s, + right-hand about x).
    pub roll_rate_rad_s: f64,
    /// Contact angle δ (rad, > 0 when the normal pushes the wheel toward the track centre).
    pub contact_angle_rad: f64,
    /// Rolling radius at the contact r (m).
    pub rolling_radius_m: f64,
    /// Nominal rolling radius r0 (m): pure rolling at ω = V/r0; used by the linearised forms.
    pub nominal_radius_m: f64,
    /// Distance of the contact point from the wheelset centre along the axle l (m, signed +left).
    pub contact_lateral_arm_m: f64,
    /// Track curvature κ = 1/R (1/m, + left-hand curve).
    pub curvature_1_per_m: f64,
    /// Which wheel.
    pub side: Side,
}

impl Default for WheelKinematics {
    /// A centred left wheel at 40 m/s, free rolling on r = r0 = 0.46 m, arm 0.75 m.
    fn default() -> Self {
        Self {
            speed_mps: 40.0,
            lateral_velocity_mps: 0.0,
            yaw_rad: 0.0,
            yaw_rate_rad_s: 0.0,
            rolling_speed_rad_s: 40.0 / 0.46,
            roll_rate_rad_s: 0.0,
            contact_angle_rad: 0.0,
            rolling_radius_m: 0.46,
            nominal_radius_m: 0.46,
            contact_lateral_arm_m: 0.75,
            curvature_1_per_m: 0.0,
            side: Side::Left,
        }
    }
}

impl WheelKinematics {
    /// The same contact seen on the mirrored wheelset (y → −y): the other wheel, with the
    /// lateral quantities, yaw, roll and curvature reversed.
    pub fn mirrored(&self) -> Self {
        Self {
            lateral_velocity_mps: -self.lateral_velocity_mps,
            yaw_rad: -self.yaw_rad,
            yaw_rate_rad_s: -self.yaw_rate_rad_s,
            roll_rate_rad_s: -self.roll_rate_rad_s,
            contact_lateral_arm_m: -self.contact_lateral_arm_m,
            curvature_1_per_m: -self.curvature_1_per_m,
            side: self.side.mirrored(),
            ..*self
        }
    }
}

/// Creepages from the full kinematics (module doc). V must be non-zero: at V = 0 the result is
/// non-finite, which [`super::fastsim`] and the models reject; use [`try_creepages`] to get the
/// error here.
pub fn creepages(k: &WheelKinematics) -> Creepages {
    let v = k.speed_mps;
    let (sp, cp) = k.yaw_rad.sin_cos();
    let (sd, cd) = k.contact_angle_rad.sin_cos();
    let s = k.side.sign();
    let (l, r) = (k.contact_lateral_arm_m, k.rolling_radius_m);
    let yaw_total = k.yaw_rate_rad_s + v * k.curvature_1_per_m;
    // Slip velocity components along (x_w, a, z).
    let vx = v * cp + k.lateral_velocity_mps * sp - r * k.rolling_speed_rad_s - l * yaw_total;
    let va = -v * sp + k.lateral_velocity_mps * cp + r * k.roll_rate_rad_s;
    let vz = l * k.roll_rate_rad_s;
    // Angular velocity about n = (0, −s·sin δ, cos δ).
    let spin = -s * k.rolling_speed_rad_s * sd + yaw_total * cd;
    Creepages {
        xi: vx / v,
        eta: (va * cd + s * vz * sd) / v,
        phi_per_m: spin / v,
    }
}

/// [`creepages`] with validation: finite inputs, V ≠ 0, r > 0.
pub fn try_creepages(k: &WheelKinematics) -> Result<Creepages, ContactError> {
    if !(k.speed_mps.is_finite() && k.speed_mps != 0.0) {
        return Err(ContactError::InvalidSpeed {
            speed_mps: k.speed_mps,
        });
    }
    if !(k.rolling_radius_m.is_finite() && k.rolling_radius_m > 0.0) {
        return Err(ContactError::InvalidRadius {
            what: "rolling radius",
            requirement: "finite and > 0",
            value_m: k.rolling_radius_m,
        });
    }
    for (what, v) in [
        ("lateral velocity", k.lateral_velocity_mps),
        ("yaw", k.yaw_rad),
        ("yaw rate", k.yaw_rate_rad_s),
        ("rolling speed", k.rolling_speed_rad_s),
        ("roll rate", k.roll_rate_rad_s),
        ("contact angle", k.contact_angle_rad),
        ("contact lateral arm", k.contact_lateral_arm_m),
        ("track curvature", k.curvature_1_per_m),
    ] {
        finite(what, v)?;
    }
    let c = creepages(k);
    c.validate()?;
    Ok(c)
}

/// Classic linearised creepages (module doc), assuming ω = V/r0; for checks and linear analysis.
pub fn linearised_creepages(k: &WheelKinematics) -> Creepages {
    let v = k.speed_mps;
    let r0 = k.nominal_radius_m;
    let yaw_term = k.yaw_rate_rad_s / v + k.curvature_1_per_m;
    Creepages {
        xi: 1.0 - k.rolling_radius_m / r0 - k.contact_lateral_arm_m * yaw_term,
        eta: (k.lateral_velocity_mps + r0 * k.roll_rate_rad_s) / v - k.yaw_rad,
        phi_per_m: -k.side.sign() * k.contact_angle_rad.sin() / r0 + yaw_term,
    }
}

#[cfg(test)]
#[path = "creepage_tests.rs"]
mod tests;
