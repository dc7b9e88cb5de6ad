//! What a run gives back: the history, the step and solver counters, where the time went by
//! stage, and — when it stops early — the error naming t, s and the wheel.

use super::history::TimeHistory;
use super::system::Counters;

/// What stopped a run early.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum DynamicsError {
    /// The integrator failed.
    #[error("integrator failed at t = {t_s:.4} s, s = {s_m:.2} m: {message}")]
    Solver {
        /// Time (s).
        t_s: f64,
        /// Distance (m).
        s_m: f64,
        /// diffsol's message.
        message: String,
    },
    /// A wheelset went beyond the range of the contact geometry.
    #[error(
        "derailment at t = {t_s:.4} s, s = {s_m:.2} m: wheelset {wheelset} at Y = {y_mm:.2} mm is beyond the flange (outside the reach of its contact geometry)"
    )]
    BeyondFlange {
        /// Time (s).
        t_s: f64,
        /// Distance (m).
        s_m: f64,
        /// Wheelset (1-based).
        wheelset: usize,
        /// Lateral displacement (mm).
        y_mm: f64,
    },
    /// A contact failed.
    #[error("contact failure at t = {t_s:.4} s, s = {s_m:.2} m, wheel {wheel}: {what}")]
    Contact {
        /// Time (s).
        t_s: f64,
        /// Distance (m).
        s_m: f64,
        /// Wheel label, e.g. `1L`.
        wheel: String,
        /// What failed.
        what: String,
    },
    /// Nadal's limit exceeded over the derailment distance.
    #[error(
        "flange climb at t = {t_s:.4} s, s = {s_m:.2} m, wheel {wheel}: Y/Q = {y_over_q:.3} above Nadal's limit {limit:.3} for {distance_m:.1} m"
    )]
    FlangeClimb {
        /// Time (s).
        t_s: f64,
        /// Distance (m).
        s_m: f64,
        /// Wheel label.
        wheel: String,
        /// Y/Q reached.
        y_over_q: f64,
        /// Nadal's limit.
        limit: f64,
        /// Distance over the limit (m).
        distance_m: f64,
    },
    /// Invalid run options.
    #[error("{0}")]
    Invalid(String),
}

/// Where the wall time went.
#[derive(Debug, Clone, Copy, Default, serde::Serialize)]
pub struct Timing {
    /// Whole run (s).
    pub total_s: f64,
    /// Recording samples (contact detail at each sample) (s).
    pub sampling_s: f64,
    /// Integrator including its right-hand side calls (s).
    pub integrator_s: f64,
    /// Of the integrator: all right-hand side evaluations, the Jacobians' included (s).
    pub rhs_s: f64,
    /// Of the integrator: the finite-difference Jacobians (their right-hand sides included) (s).
    pub jacobian_s: f64,
    /// Of the integrator: factorising and solving the Newton matrix (s).
    pub linear_solver_s: f64,
    /// The right-hand sides' time by stage (`rhs_s` split by the shares measured on every 16th
    /// evaluation; the FASTSIM table's fill, when cold, falls in `wheel_rail_s`).
    pub rhs_stages: RhsStages,
}

/// The right-hand sides' time by stage (s), in the order they run.
#[derive(Debug, Clone, Copy, Default, serde::Serialize)]
pub struct RhsStages {
    /// Track geometry and irregularity lookups at the evaluation's time.
    pub track_s: f64,
    /// Body coordinates and each wheelset's contact-geometry lookup.
    pub kinematics_s: f64,
    /// Suspension elements (springs, dampers, friction states), gravity and inertia loads.
    pub suspension_s: f64,
    /// Wheel–rail normal loads and creep forces.
    pub wheel_rail_s: f64,
    /// Accelerations from the loads.
    pub accelerations_s: f64,
}

impl RhsStages {
    /// `rhs_s` split by the stage shares (in the order of the fields).
    pub fn split(rhs_s: f64, shares: [f64; super::system::RHS_STAGES]) -> Self {
        Self {
            track_s: rhs_s * shares[0],
            kinematics_s: rhs_s * shares[1],
            suspension_s: rhs_s * shares[2],
            wheel_rail_s: rhs_s * shares[3],
            accelerations_s: rhs_s * shares[4],
        }
    }
}

/// The result of a run.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// Recorded history.
    pub history: TimeHistory,
    /// Simulated time (s).
    pub simulated_s: f64,
    /// Integrator steps.
    pub steps: u64,
    /// Jacobians formed by the implicit integrators (finite differences, n + 1 right-hand
    /// sides each).
    pub jacobian_evaluations: u64,
    /// Right-hand side evaluations spent on recording samples (included in `counters`).
    pub sample_evaluations: u64,
    /// Right-hand side counters.
    pub counters: Counters,
    /// What the integrator did (error-test and Newton failures, Newton-matrix set-ups).
    pub solver: SolverCounters,
    /// Per accepted step, when `RunOptions::record_steps` is set: time at its end (s) and the
    /// cumulative Newton failures and error-test failures up to it.
    pub step_log: Vec<(f64, u32, u32)>,
    /// Wall time per stage.
    pub timing: Timing,
}

/// The integrator's own counters (diffsol's statistics; zero for the explicit method where a
/// counter does not apply).
#[derive(Debug, Clone, Copy, Default, serde::Serialize)]
pub struct SolverCounters {
    /// Steps rejected by the local error test.
    pub error_test_failures: u64,
    /// Newton iterations over all steps.
    pub newton_iterations: u64,
    /// Newton convergence failures.
    pub newton_failures: u64,
    /// Newton-matrix factorisations (LU of M − cJ), with or without a new Jacobian.
    pub linear_solver_setups: u64,
}

/// A failed run: the error and everything recorded before it.
#[derive(Debug, Clone)]
pub struct RunFailure {
    /// What happened.
    pub error: DynamicsError,
    /// The partial result.
    pub partial: RunResult,
}
