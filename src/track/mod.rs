//! Track: layered geometry (straights, clothoids, circular curves with superelevation) as
//! functions of the distance s (SPEC §5.1), and the four irregularity channels (lateral, vertical,
//! cross-level, gauge) from measured-format files or PSD synthesis (SPEC §5.2).
//!
//! Hot lookups [`Track::at`] and [`Irregularity::at`] are allocation-free and wrap s around the
//! lap length, so a run of several laps sees the track repeated.

mod error;
mod file;
mod interp;
mod irregularity;
mod irregularity_csv;
mod layout;
mod plan;
mod process;
mod psd;
mod sample;
mod segment;
pub mod spectrum;
mod synth;

pub use error::{IrregularityError, TrackError};
pub use file::{MAX_LENGTH_M, MAX_SUPERELEVATION_MM, MIN_RADIUS_M};
pub use irregularity::Irregularity;
pub use layout::{GRAVITY_MPS2, RAIL_CENTRE_OFFSET_M, Segment, SegmentKind, Track, TrackPoint};
pub use psd::Psd;
pub use sample::{Channel, Interpolation, IrregularityOptions, IrregularitySample, RailOffsets};
pub use synth::synthesize;

#[cfg(test)]
mod tests_irregularity;
#[cfg(test)]
mod tests_layout;
