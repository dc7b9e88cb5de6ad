//! Errors of the long-distance wear loop: bad options, and failures during the loop that name
//! the iteration, the distance reached and the wheel (`1L` = leading wheelset, left wheel).

use crate::dynamics::DynamicsError;
use crate::dynamics::scenario::ScenarioError;

/// What stopped a long-distance wear run.
#[derive(Debug, thiserror::Error)]
pub enum LongtermError {
    /// An option is outside its range.
    #[error("invalid long-term option: {0}")]
    Invalid(String),
    /// An unknown method name.
    #[error(
        "unknown method {0:?}: expected closed-loop, constant, fixed-interval, time-classes, \
         lateral-classes or real-time"
    )]
    UnknownMethod(String),
    /// The dynamics failed (derailment, contact failure, integrator).
    #[error(
        "iteration {iteration} at {distance_km:.3} km: dynamics stopped: {error}{}",
        retried(retries)
    )]
    Dynamics {
        /// Iteration (1-based) during which it happened.
        iteration: u64,
        /// Distance done before that iteration (km).
        distance_km: f64,
        /// Underlying error of the default run (names the wheel).
        error: DynamicsError,
        /// The fallbacks tried and how each failed ("" if none was tried).
        retries: String,
    },
    /// A contact or wear evaluation on one wheel failed.
    #[error("iteration {iteration} at {distance_km:.3} km, wheel {wheel}: {what}")]
    Wheel {
        /// Iteration (1-based).
        iteration: u64,
        /// Distance done before that iteration (km).
        distance_km: f64,
        /// Wheel label, e.g. `1L`.
        wheel: String,
        /// What failed.
        what: String,
    },
    /// Rebuilding the scenario (geometry tables) on the worn profiles failed.
    #[error("iteration {iteration} at {distance_km:.3} km: geometry on the worn profiles: {error}")]
    Scenario {
        /// Iteration (1-based).
        iteration: u64,
        /// Distance done (km).
        distance_km: f64,
        /// Underlying error (names the wheelset).
        error: ScenarioError,
    },
    /// Reading or writing a checkpoint or result.
    #[error("{0}")]
    Io(String),
    /// A failure in one case of a mixed run (`mixed`).
    #[error("case {case}: {error}")]
    Case {
        /// The case's name.
        case: String,
        /// What failed there.
        error: Box<LongtermError>,
    },
}

fn retried(retries: &str) -> String {
    if retries.is_empty() {
        String::new()
    } else {
        format!(" (fallbacks failed too: {retries})")
    }
}

/// Label of a wheel: wheelset index (0-based) and side (0 left, 1 right) → `1L`, `2R`, …
pub fn wheel_label(wheelset: usize, side: usize) -> String {
    format!("{}{}", wheelset + 1, if side == 0 { "L" } else { "R" })
}
