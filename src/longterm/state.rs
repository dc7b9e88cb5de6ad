//! The state of a long-distance wear run — what a checkpoint holds: the options, the iteration
//! counter, distance and laps done, the initial and current profiles of every wheel, the
//! evolution rows and the wall time spent. There is no random state (irregularities come from a
//! file or a seeded synthesis outside the loop; the loop itself draws nothing).
//!
//! Checkpoints go to `DIR/checkpoint/`: one CSV per current wheel profile (for people) and
//! `state.json` (for `--resume`), each written atomically, `state.json` last, so an interrupted
//! run always leaves the previous complete checkpoint. Floats round-trip exactly through JSON
//! (serde_json's `float_roundtrip`), so a resumed run continues bit for bit. Geometry tables are
//! always built fresh (never warm-started from the previous table), so the state above
//! determines everything that follows.

use super::error::LongtermError;
use super::method::LongtermOptions;
use crate::output::write_atomic;
use crate::profile::{Profile, ProfileKind};
use std::path::Path;

/// Version of the checkpoint format.
pub const STATE_VERSION: u32 = 1;

/// A wheel profile's points (m, profile frame).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ProfileData {
    /// Profile name.
    pub name: String,
    /// Lateral positions (m).
    pub y_m: Vec<f64>,
    /// Heights (m).
    pub z_m: Vec<f64>,
}

impl ProfileData {
    /// The points of a profile.
    pub fn of(p: &Profile) -> Self {
        Self {
            name: p.name().to_string(),
            y_m: p.y().to_vec(),
            z_m: p.z().to_vec(),
        }
    }

    /// The profile again (a wheel profile).
    pub fn profile(&self) -> Result<Profile, LongtermError> {
        let pts: Vec<(f64, f64)> = self
            .y_m
            .iter()
            .copied()
            .zip(self.z_m.iter().copied())
            .collect();
        Profile::from_points(&self.name, ProfileKind::Wheel, &pts, None)
            .map_err(|e| LongtermError::Io(format!("checkpoint profile {}: {e}", self.name)))
    }
}

/// One wheel in one evolution row.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WheelRow {
    /// Largest depth added by this update (m).
    pub step_max_depth_m: f64,
    /// Largest total normal depth since the start (m).
    pub max_depth_m: f64,
    /// Total worn area since the start (m²).
    pub worn_area_m2: f64,
    /// Flange height Sh (mm).
    pub sh_mm: f64,
    /// Flange thickness Sd (mm).
    pub sd_mm: f64,
    /// qR (mm).
    pub qr_mm: f64,
}

/// The state after one profile update.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EvolutionRow {
    /// Updates done (0 = the initial state).
    pub iteration: u64,
    /// Distance done (m).
    pub distance_m: f64,
    /// Laps of this update.
    pub multiplier: f64,
    /// Per wheelset, per wheel (left, right).
    pub wheels: Vec<[WheelRow; 2]>,
    /// Equivalent conicity at 3 mm amplitude per wheelset (None beyond the table).
    pub conicity_3mm: Vec<Option<f64>>,
    /// Closed loop: set when the default dynamics stopped and a fallback ran the lap (which
    /// one, and why); absent from checkpoints of laps run the default way.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dynamics_fallback: Option<String>,
    /// Closed loop: how much the per-lap wear this update applied differs from the previous
    /// update's, [`wear_rate_change`] over every wheel (0 same, 2 disjoint; None for the first
    /// update and the statistical methods). Large values say the update step outruns the
    /// wear–dynamics feedback: the wear rate the next lap finds is not the one extrapolated.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wear_rate_change: Option<f64>,
}

/// The recorded [`EvolutionRow::wear_rate_change`]s of `rows`, sorted (ascending): what the
/// summary's and the reports' median and maximum are taken from.
pub fn sorted_wear_rate_changes(rows: &[EvolutionRow]) -> Vec<f64> {
    let mut c: Vec<f64> = rows.iter().filter_map(|r| r.wear_rate_change).collect();
    c.sort_by(f64::total_cmp);
    c
}

/// Relative L1 change between two updates' per-lap depth distributions, per wheel on the same
/// grid: `Σ_k |a_k − b_k| ds_k / (½ Σ_k (|a_k| + |b_k|) ds_k)` summed over all wheels' nodes —
/// 0 for the same wear, 2/3 when it doubles or halves, 2 for disjoint bands. None when the
/// grids differ (node counts) or nothing wore.
pub fn wear_rate_change(
    now: &[[Vec<f64>; 2]],
    before: &[[Vec<f64>; 2]],
    ds: &[[&[f64]; 2]],
) -> Option<f64> {
    if now.len() != before.len() || now.len() != ds.len() {
        return None;
    }
    let (mut diff, mut size) = (0.0, 0.0);
    for ((a, b), d) in now.iter().zip(before).zip(ds) {
        for side in 0..2 {
            let (a, b, d) = (&a[side], &b[side], d[side]);
            if a.len() != b.len() || a.len() != d.len() {
                return None;
            }
            for ((x, y), s) in a.iter().zip(b).zip(d) {
                diff += (x - y).abs() * s;
                size += 0.5 * (x.abs() + y.abs()) * s;
            }
        }
    }
    (size > 0.0).then(|| diff / size)
}

/// Everything needed to continue a run.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunState {
    /// Format version.
    pub version: u32,
    /// Options of the run.
    pub options: LongtermOptions,
    /// Lap length used (m).
    pub lap_m: f64,
    /// Updates done.
    pub iteration: u64,
    /// Laps done (distance / lap).
    pub laps_done: f64,
    /// Initial profiles per wheelset (left, right).
    pub initial: Vec<[ProfileData; 2]>,
    /// Current profiles per wheelset (left, right).
    pub current: Vec<[ProfileData; 2]>,
    /// One row per update, the initial state first.
    pub evolution: Vec<EvolutionRow>,
    /// Wall time spent so far (s), summed over resumed sessions.
    pub wall_s: f64,
    /// Closed loop: how many attempts of the dynamics' chain (default, then the fallbacks) the
    /// next lap skips — the level of the last lap that needed a fallback (0: start with the
    /// default). Profiles only wear on, so a lap that needed a fallback is followed by laps that
    /// would mostly fail the same way; starting there saves the failed attempts.
    #[serde(default)]
    pub dynamics_level: usize,
    /// Wall time by stage of the loop (s), summed over resumed sessions (older checkpoints: 0).
    #[serde(default)]
    pub stage_s: StageSeconds,
    /// Closed loop: the per-lap normal depth (m) per wheelset and wheel on the grid of the last
    /// applied update, for that update's successor's [`EvolutionRow::wear_rate_change`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub last_wear_per_lap_m: Option<Vec<[Vec<f64>; 2]>>,
    /// Closed loop with `max_wear_change`: the fraction of the max-depth step the next update
    /// takes (1 without the control).
    #[serde(default = "one")]
    pub step_scale: f64,
}

fn one() -> f64 {
    1.0
}

/// Where a wear run's wall time goes, stage by stage of [`super::WearRun::step`] (s).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StageSeconds {
    /// The dynamics: the closed loop's laps, the other methods' one pass (with its fallbacks).
    pub dynamics_s: f64,
    /// Contact patches and the wear law over the lap's samples or classes (the wear stage).
    pub wear_s: f64,
    /// Multiplying, smoothing and removing the accumulated depth from the profiles.
    pub profile_update_s: f64,
    /// Rebuilding the contact geometry tables of the worn profiles, gauges and conicity.
    pub tables_s: f64,
}

impl RunState {
    /// Distance done (m).
    pub fn distance_m(&self) -> f64 {
        self.laps_done * self.lap_m
    }

    /// Laps still to run.
    pub fn laps_left(&self) -> f64 {
        (self.options.distance_m / self.lap_m - self.laps_done).max(0.0)
    }

    /// Whether the run is over: the requested distance is reached (to 1e-9 lap), or — unless
    /// the options say `past_limits` — a wheel is past a reprofiling limit.
    pub fn finished(&self) -> bool {
        self.laps_left() <= 1e-9 || (!self.options.past_limits && self.limit_stop().is_some())
    }

    /// [`Self::limit_stop`] of a run that ended there, before its distance.
    pub fn stopped_at_limit(&self) -> Option<(String, String)> {
        (self.laps_left() > 1e-9)
            .then(|| self.limit_stop())
            .flatten()
    }

    /// The wheel (label) and limit of the last update if it is past a reprofiling limit
    /// (`limits`), the first such wheel.
    pub fn limit_stop(&self) -> Option<(String, String)> {
        let r = self.evolution.last()?;
        r.wheels.iter().enumerate().find_map(|(w, pair)| {
            pair.iter().enumerate().find_map(|(side, x)| {
                super::limits::broken_by(x).map(|what| (super::error::wheel_label(w, side), what))
            })
        })
    }

    /// Writes `dir/checkpoint/` (profile CSVs, then `state.json`), each file atomically.
    pub fn save(&self, dir: &Path) -> Result<(), LongtermError> {
        let cp = dir.join("checkpoint");
        let io = |e: crate::output::OutputError| LongtermError::Io(e.to_string());
        for (w, pair) in self.current.iter().enumerate() {
            for (i, p) in pair.iter().enumerate() {
                let text = p.profile()?.to_csv();
                let side = if i == 0 { "left" } else { "right" };
                write_atomic(
                    &cp.join(format!("profile_ws{}_{side}.csv", w + 1)),
                    text.as_bytes(),
                )
                .map_err(io)?;
            }
        }
        let json = serde_json::to_vec(self).map_err(|e| LongtermError::Io(e.to_string()))?;
        write_atomic(&cp.join("state.json"), &json).map_err(io)
    }

    /// Reads `dir/checkpoint/state.json`.
    pub fn load(dir: &Path) -> Result<Self, LongtermError> {
        let path = dir.join("checkpoint").join("state.json");
        let text = std::fs::read(&path)
            .map_err(|e| LongtermError::Io(format!("cannot read {}: {e}", path.display())))?;
        let s: Self = serde_json::from_slice(&text)
            .map_err(|e| LongtermError::Io(format!("{}: {e}", path.display())))?;
        if s.version != STATE_VERSION {
            return Err(LongtermError::Io(format!(
                "{}: checkpoint version {} (this program reads {STATE_VERSION})",
                path.display(),
                s.version
            )));
        }
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The change metric's closed forms: the same wear 0; twice (or half) the wear
    /// |2 − 1| / ½(2 + 1) = 2/3; two disjoint bands of equal size 2; the cell lengths weight the
    /// nodes (a node twice as long counts twice); different grids or no wear give None.
    #[test]
    fn wear_rate_change_has_its_closed_forms() {
        let w = |a: &[f64], b: &[f64]| vec![[a.to_vec(), b.to_vec()]];
        let ds = [1.0, 1.0, 2.0];
        let d: Vec<[&[f64]; 2]> = vec![[&ds, &ds]];
        let a = w(&[1.0, 2.0, 0.0], &[0.0, 0.0, 3.0]);
        assert_eq!(wear_rate_change(&a, &a, &d), Some(0.0));
        let twice = w(&[2.0, 4.0, 0.0], &[0.0, 0.0, 6.0]);
        let c = wear_rate_change(&twice, &a, &d).unwrap();
        assert!((c - 2.0 / 3.0).abs() < 1e-15, "{c}");
        let half = w(&[0.5, 1.0, 0.0], &[0.0, 0.0, 1.5]);
        assert!((wear_rate_change(&half, &a, &d).unwrap() - 2.0 / 3.0).abs() < 1e-15);
        let x = w(&[1.0, 0.0, 0.0], &[0.0, 0.0, 0.0]);
        let y = w(&[0.0, 1.0, 0.0], &[0.0, 0.0, 0.0]);
        assert_eq!(wear_rate_change(&x, &y, &d), Some(2.0));
        // Weighting: a change on the long node counts double.
        let z = w(&[1.0, 2.0, 0.0], &[0.0, 0.0, 4.0]);
        let c = wear_rate_change(&z, &a, &d).unwrap();
        let expect = (1.0 * 2.0) / (0.5 * (1.0 + 1.0 + 2.0 + 2.0 + (4.0 + 3.0) * 2.0));
        assert!((c - expect).abs() < 1e-15, "{c} vs {expect}");
        let short = w(&[1.0, 2.0], &[0.0, 0.0]);
        assert_eq!(wear_rate_change(&short, &a, &d), None);
        let zero = w(&[0.0; 3], &[0.0; 3]);
        assert_eq!(wear_rate_change(&zero, &zero, &d), None);
    }

    /// Floats with 17 significant digits survive the JSON round trip bit for bit (what makes a
    /// resumed run identical); a value like 0.1 + 0.2 needs all 17 digits.
    #[test]
    fn profile_points_round_trip_exactly_through_json() {
        let p = ProfileData {
            name: "x".into(),
            y_m: vec![0.1 + 0.2, -0.07 - 1e-17, 1.0 / 3.0, 5e-324],
            z_m: vec![std::f64::consts::PI, 1e-17 / 3.0, 2.0f64.sqrt(), -0.0],
        };
        let back: ProfileData = serde_json::from_str(&serde_json::to_string(&p).unwrap()).unwrap();
        for (a, b) in p
            .y_m
            .iter()
            .chain(&p.z_m)
            .zip(back.y_m.iter().chain(&back.z_m))
        {
            assert_eq!(a.to_bits(), b.to_bits());
        }
    }
}
