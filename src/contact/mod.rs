//! One wheel–rail contact patch (SPEC §3): Hertz normal contact, creepages from the wheelset
//! kinematics, Kalker's linear coefficients, and tangential contact by FASTSIM (with linear
//! Kalker and Polach's method behind the same interface).
//!
//! Pipeline per contact: [`PrincipalCurvatures::from_geometry`] → [`hertz_patch`] (ellipse
//! a × b, p0, approach) → [`creepages`] (ξ, η, φ) → [`TangentialModel::forces`] (or [`fastsim`]
//! directly) filling a reusable [`FastsimWorkspace`] with per-element pressure, traction, slip and
//! the slip/adhesion flag, which the wear stage reads.
//!
//! Frames and signs: patch x along the rolling direction (+ toward the leading edge), y lateral
//! in the contact plane (+ toward the track's left, tilted by the contact angle), z the normal
//! into the wheel. Forces act on the wheel with Kalker's signs (positive creepage → negative
//! force). SI units throughout.

pub mod conformal;
pub mod creepage;
pub mod elliptic;
pub mod error;
pub mod fastsim;
pub mod hertz;
pub mod kalker;
pub mod material;
pub mod model;

pub use conformal::{BoundedPatch, ContactGap, contact_patch};
pub use creepage::{
    Creepages, Side, WheelKinematics, creepages, linearised_creepages, try_creepages,
};
pub use error::ContactError;
pub use fastsim::{FastsimWorkspace, Forces, fastsim};
pub use hertz::{HertzPatch, PrincipalCurvatures, hertz_patch, normal_load_from_approach};
pub use kalker::{
    KalkerCoefficients, kalker_coefficients, kalker_creep_coefficients,
    kalker_creep_coefficients_ln, try_kalker_coefficients,
};
pub use material::Material;
pub use model::{PolachParams, TangentialModel};
