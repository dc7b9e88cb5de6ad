//! Wheel life on a network (SPEC §7, the closed loop over a load collective): a service profile
//! — a list of cases (track, speed, share of the distance, optional friction, vehicle or load
//! state, irregularities), a synthetic case built from a curve-radius distribution — run as a
//! mixed closed loop (`longterm::mixed`) to the first reprofiling limit, as an ensemble of
//! members that differ in what the profile says is uncertain (irregularity realisations,
//! friction, wheel radii, vehicle parameters). Members are independent runs: they run in
//! parallel, checkpoint after every update, resume bit for bit and shard over a job array.

pub mod results;

pub use results::{CaseInfo, LifeResults, MemberDraws, MemberEnd, MemberResult, Spread};

pub mod members;
pub mod profile;
pub mod runner;
pub mod synthetic_track;

pub use profile::{ProfileError, ServiceProfile};
pub use runner::{LifeControl, LifeOutcome, LifeProgress, read_results, run_life};

/// What stops a life run (a failing member does not: it is recorded as failed).
#[derive(Debug, thiserror::Error)]
pub enum LifeError {
    /// The service profile.
    #[error(transparent)]
    Profile(#[from] ProfileError),
    /// A case's settings or the files they name.
    #[error(transparent)]
    Settings(#[from] crate::longterm::SettingsError),
    /// The wear loop.
    #[error(transparent)]
    Longterm(#[from] crate::longterm::LongtermError),
    /// Writing a file.
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
    /// Values that do not go together (the message says which).
    #[error("{0}")]
    Invalid(String),
    /// One case of the profile.
    #[error("case {case}: {error}")]
    Case {
        /// The case's name.
        case: String,
        /// What is wrong there.
        error: Box<LifeError>,
    },
    /// A folder or file.
    #[error("{what} {}: {source}", path.display())]
    Io {
        /// What was being done.
        what: &'static str,
        /// The path.
        path: std::path::PathBuf,
        /// Underlying error.
        source: std::io::Error,
    },
    /// The worker threads.
    #[error(transparent)]
    Pool(#[from] rayon::ThreadPoolBuildError),
    /// The report.
    #[error("report: {0}")]
    Report(String),
}
