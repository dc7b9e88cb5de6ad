//! The bounds a dynamics run is checked against before it integrates: a positive distance and
//! sample interval, and a history of at most [`MAX_SAMPLES`] samples (the history keeps every
//! sample: a 1e12 m run once asked for terabytes, a NaN or zero speed for an endless run).

use super::DynamicsError;

/// Most samples of one run's history (~1 GB for the Y25 wagon; 2.8 h at the default 5 ms).
pub const MAX_SAMPLES: usize = 2_000_000;

/// Checks a run of `distance_m` at `speed_mps` sampled every `sample_interval_s`.
pub fn check(distance_m: f64, speed_mps: f64, sample_interval_s: f64) -> Result<(), DynamicsError> {
    if !(distance_m > 0.0 && sample_interval_s > 0.0) {
        return Err(DynamicsError::Invalid(format!(
            "distance ({distance_m} m) and sample interval ({sample_interval_s} s) must be > 0"
        )));
    }
    let samples = distance_m / speed_mps / sample_interval_s;
    if samples.is_nan() || samples > MAX_SAMPLES as f64 {
        return Err(DynamicsError::Invalid(format!(
            "{distance_m} m at {speed_mps} m/s sampled every {sample_interval_s} s gives {samples:e} samples (at most {MAX_SAMPLES}): shorten the run or sample less often"
        )));
    }
    Ok(())
}
