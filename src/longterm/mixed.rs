//! The closed loop over a mix of service cases (a load collective, weighted track cases): the
//! wheels of one vehicle run several tracks, speeds, frictions or load states, each for a share
//! of the distance, and wear one set of profiles.
//!
//! Per update every case c runs one closed-loop lap of its own track (length L_c) on the current
//! profiles — the cases in parallel, each wheel's wear as the plain closed loop accumulates it
//! (A_c, per lap of c) — and the wear per metre of the mix is the share-weighted sum
//!
//! ```text
//! w = Σ_c s_c · A_c / L_c ,    Σ_c s_c = 1 ,
//! ```
//!
//! the shares s_c being fractions of the distance. The update then runs exactly as the plain
//! closed loop's (`WearRun::apply`) on `A = Σ_c k_c A_c` with `k_c = s_c · (L_1 / L_c)`, i.e. in
//! laps of the first case: its multiplier m = D / L_1 comes from the adaptive depth step, and the
//! profiles lose m·A. With one case at share 1, k_1 = 1 exactly and the mixed loop is the plain
//! closed loop bit for bit. The weighting treats the cases' wear as additive on one profile over
//! one update — the assumption of every weighted-track-case method — which holds when an update
//! changes the profiles little (the adaptive step of 0.05 mm).
//!
//! The first case leads: its run holds the distance, the step, the evolution rows and the limits;
//! the others follow its profiles (`WearRun::follow`). A checkpoint (`DIR/checkpoint/mix.json`)
//! holds the leader's state, each case's fallback level and the wear each case contributed, so a
//! resumed mix continues bit for bit.

use super::error::LongtermError;
use super::method::{LongtermOptions, Method};
use super::run::WearRun;
use super::state::{EvolutionRow, RunState, StageSeconds};
use crate::dynamics::scenario::Scenario;
use crate::output::write_atomic;
use crate::wear::WearAccumulator;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Version of the mixed checkpoint format.
pub const MIX_STATE_VERSION: u32 = 1;

/// Largest deviation of the shares' sum from 1 accepted (rounding of decimal shares).
pub const SHARE_SUM_TOLERANCE: f64 = 1e-9;

/// One service case of a mix: its scenario (vehicle, track, irregularities), its options (speed,
/// integrator; the first case's also the step, distance and limits) and its share of the
/// distance.
pub struct MixCase {
    /// Name (for messages and reports).
    pub name: String,
    /// Share of the distance, in (0, 1].
    pub share: f64,
    /// Vehicle, track and irregularities of the case.
    pub scenario: Scenario,
    /// Options of the case's laps (closed loop).
    pub options: LongtermOptions,
}

/// Everything a mixed run's checkpoint holds.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MixState {
    /// Format version.
    pub version: u32,
    /// Case names, in order (a resumed mix must have the same).
    pub names: Vec<String>,
    /// Shares of the distance.
    pub shares: Vec<f64>,
    /// The first case's run: distance, profiles, evolution.
    pub leader: RunState,
    /// Per case, the closed loop's fallback level.
    pub levels: Vec<usize>,
    /// Per case, wheelset and wheel (left, right): mass the case's laps removed so far (mg).
    pub case_mass_mg: Vec<Vec<[f64; 2]>>,
    /// Per case, where its own time went (s).
    pub case_stage_s: Vec<StageSeconds>,
}

/// One case's lap: its accumulated wear per wheelset (left, right) and its fallback note.
type CaseLap = (Vec<[WearAccumulator; 2]>, Option<String>);

/// A closed loop over a mix of cases.
pub struct MixedRun {
    runs: Vec<WearRun>,
    names: Vec<String>,
    shares: Vec<f64>,
    case_mass_mg: Vec<Vec<[f64; 2]>>,
    last_wear_per_m: Option<Vec<[Vec<f64>; 2]>>,
}

fn invalid(what: String) -> LongtermError {
    LongtermError::Invalid(what)
}

/// Checks the cases' names, shares and vehicles against each other.
fn check_cases(cases: &[MixCase]) -> Result<(), LongtermError> {
    let Some(first) = cases.first() else {
        return Err(invalid("a mix needs at least one case".into()));
    };
    for c in cases {
        if !(c.share.is_finite() && c.share > 0.0 && c.share <= 1.0) {
            return Err(invalid(format!(
                "case {:?}: share must be in (0, 1], got {}",
                c.name, c.share
            )));
        }
        if c.options.method != Method::ClosedLoop {
            return Err(invalid(format!(
                "case {:?}: a mix runs the closed loop, got method {}",
                c.name,
                c.options.method.name()
            )));
        }
        let (n, n0) = (c.scenario.wheels.len(), first.scenario.wheels.len());
        if n != n0 {
            return Err(invalid(format!(
                "case {:?}: its vehicle has {n} wheelsets, case {:?}'s {n0}: one vehicle's wheels \
                 wear in a mix",
                c.name, first.name
            )));
        }
        if c.options.grid_dy_m != first.options.grid_dy_m {
            return Err(invalid(format!(
                "case {:?}: wear grid {} m differs from case {:?}'s {} m",
                c.name, c.options.grid_dy_m, first.name, first.options.grid_dy_m
            )));
        }
    }
    let sum: f64 = cases.iter().map(|c| c.share).sum();
    if (sum - 1.0).abs() > SHARE_SUM_TOLERANCE {
        return Err(invalid(format!(
            "the shares sum to {sum:.4}, not 1 ({})",
            cases
                .iter()
                .map(|c| format!("{} {}", c.name, c.share))
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    Ok(())
}

/// The state a following case starts or resumes from: the leader's profiles and iteration, its
/// own options, lap and fallback level.
fn follower_state(
    leader: &RunState,
    options: LongtermOptions,
    lap_m: f64,
    level: usize,
) -> RunState {
    RunState {
        laps_done: leader.distance_m() / lap_m,
        lap_m,
        options,
        evolution: Vec::new(),
        wall_s: 0.0,
        dynamics_level: level,
        stage_s: StageSeconds::default(),
        last_wear_per_lap_m: None,
        step_scale: 1.0,
        ..leader.clone()
    }
}

impl MixedRun {
    /// A fresh mix on the first case's vehicle profiles (every case wears those).
    pub fn new(cases: Vec<MixCase>) -> Result<Self, LongtermError> {
        check_cases(&cases)?;
        let n = cases.len();
        let mut it = cases.into_iter();
        let first = it.next().expect("checked: one case at least");
        let (mut names, mut shares) = (vec![first.name], vec![first.share]);
        let leader = WearRun::new(first.scenario, first.options)?;
        let nw = leader.scenario().wheels.len();
        let mut runs = vec![leader];
        for c in it {
            let lap_m = c.options.lap_m.unwrap_or(c.scenario.track.length_m());
            let st = follower_state(runs[0].state(), c.options, lap_m, 0);
            runs.push(WearRun::resume(c.scenario, st)?);
            names.push(c.name);
            shares.push(c.share);
        }
        Ok(Self {
            runs,
            names,
            shares,
            case_mass_mg: vec![vec![[0.0; 2]; nw]; n],
            last_wear_per_m: None,
        })
    }

    /// Continues a checkpointed mix; `cases` must be the ones it started with (names, shares).
    pub fn resume(cases: Vec<MixCase>, state: MixState) -> Result<Self, LongtermError> {
        check_cases(&cases)?;
        if state.version != MIX_STATE_VERSION {
            return Err(LongtermError::Io(format!(
                "mixed checkpoint version {} (this program reads {MIX_STATE_VERSION})",
                state.version
            )));
        }
        let names: Vec<String> = cases.iter().map(|c| c.name.clone()).collect();
        let shares: Vec<f64> = cases.iter().map(|c| c.share).collect();
        if names != state.names || shares != state.shares || state.levels.len() != cases.len() {
            return Err(invalid(format!(
                "the checkpoint holds the cases {:?} at shares {:?}, the mix is {names:?} at {shares:?}",
                state.names, state.shares
            )));
        }
        let mut runs = Vec::with_capacity(cases.len());
        for (c, case) in cases.into_iter().enumerate() {
            let run = if c == 0 {
                let mut st = state.leader.clone();
                st.dynamics_level = state.levels[0];
                WearRun::resume(case.scenario, st)?
            } else {
                let lap_m = case.options.lap_m.unwrap_or(case.scenario.track.length_m());
                let mut st = follower_state(&state.leader, case.options, lap_m, state.levels[c]);
                st.stage_s = state.case_stage_s.get(c).copied().unwrap_or_default();
                WearRun::resume(case.scenario, st)?
            };
            runs.push(run);
        }
        Ok(Self {
            runs,
            names,
            shares,
            case_mass_mg: state.case_mass_mg,
            last_wear_per_m: None,
        })
    }

    /// The checkpoint of the mix as it stands.
    pub fn state(&self) -> MixState {
        MixState {
            version: MIX_STATE_VERSION,
            names: self.names.clone(),
            shares: self.shares.clone(),
            leader: self.runs[0].state().clone(),
            levels: self.runs.iter().map(WearRun::dynamics_level).collect(),
            case_mass_mg: self.case_mass_mg.clone(),
            case_stage_s: self.runs.iter().map(|r| r.state().stage_s).collect(),
        }
    }

    /// The first case's run: the mix's distance, profiles and evolution rows.
    pub fn leader(&self) -> &WearRun {
        &self.runs[0]
    }

    /// Every case's run (the first leads).
    pub fn runs(&self) -> &[WearRun] {
        &self.runs
    }

    /// Case names.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Case shares of the distance.
    pub fn shares(&self) -> &[f64] {
        &self.shares
    }

    /// Per case, wheelset and wheel: the mass its laps removed so far (mg).
    pub fn case_mass_mg(&self) -> &[Vec<[f64; 2]>] {
        &self.case_mass_mg
    }

    /// The wear per metre of the last update (before it was applied), per wheelset and wheel:
    /// normal depth on the wear grid of the profile it was worn on (m per m), `Σ_c s_c A_c / L_c`.
    pub fn last_wear_per_m(&self) -> Option<&[[Vec<f64>; 2]]> {
        self.last_wear_per_m.as_deref()
    }

    /// Whether the distance or a reprofiling limit is reached.
    pub fn finished(&self) -> bool {
        self.runs[0].finished()
    }

    /// One update: every case's lap on the current profiles (in parallel), their weighted sum
    /// applied. `progress` receives the fraction of the update's laps done.
    pub fn step(
        &mut self,
        progress: &(dyn Fn(f64) + Sync),
    ) -> Result<&EvolutionRow, LongtermError> {
        use rayon::prelude::*;
        if self.finished() {
            return Err(invalid("the run is already finished".into()));
        }
        let start = Instant::now();
        let n = self.runs.len();
        let done = AtomicUsize::new(0);
        let laps: Vec<Result<CaseLap, LongtermError>> = self
            .runs
            .par_iter_mut()
            .map(|r| {
                let out = r.closed_loop_lap(&mut |_| {}, start);
                progress((done.fetch_add(1, Ordering::Relaxed) + 1) as f64 / n as f64);
                out
            })
            .collect();
        let mut accs = Vec::with_capacity(n);
        for (c, lap) in laps.into_iter().enumerate() {
            accs.push(lap.map_err(|e| self.in_case(c, e))?);
        }
        let lap0 = self.runs[0].state().lap_m;
        let k: Vec<f64> = (0..n)
            .map(|c| self.shares[c] * (lap0 / self.runs[c].state().lap_m))
            .collect();
        let mut mix = accs[0].0.clone();
        for pair in &mut mix {
            pair.iter_mut().for_each(|a| a.scale(k[0]));
        }
        for (c, (acc, _)) in accs.iter().enumerate().skip(1) {
            for (w, pair) in acc.iter().enumerate() {
                for side in 0..2 {
                    mix[w][side]
                        .add_scaled(&pair[side], k[c])
                        .map_err(|e| self.in_case(c, invalid(e.to_string())))?;
                }
            }
        }
        self.last_wear_per_m = Some(
            mix.iter()
                .map(|p| {
                    p.clone()
                        .map(|a| a.depth_m().iter().map(|d| d / lap0).collect())
                })
                .collect(),
        );
        let notes: Vec<String> = accs
            .iter()
            .enumerate()
            .filter_map(|(c, (_, note))| {
                note.as_ref()
                    .map(|t| format!("case {}: {t}", self.names[c]))
            })
            .collect();
        let note = if n == 1 {
            accs[0].1.clone()
        } else {
            (!notes.is_empty()).then(|| notes.join("; "))
        };
        let m = self.runs[0].apply(&mix, note, start)?.multiplier;
        for (c, (acc, _)) in accs.iter().enumerate() {
            for (pair, mass) in acc.iter().zip(&mut self.case_mass_mg[c]) {
                for (a, mass) in pair.iter().zip(mass) {
                    *mass += k[c] * a.mass_mg() * m;
                }
            }
        }
        let (leader, rest) = self.runs.split_at_mut(1);
        let names = &self.names;
        let followed: Vec<Result<(), LongtermError>> =
            rest.par_iter_mut().map(|r| r.follow(&leader[0])).collect();
        for (c, f) in followed.into_iter().enumerate() {
            f.map_err(|e| in_case(names, c + 1, e))?;
        }
        Ok(self.runs[0]
            .state()
            .evolution
            .last()
            .expect("apply pushed the row"))
    }

    fn in_case(&self, c: usize, e: LongtermError) -> LongtermError {
        in_case(&self.names, c, e)
    }

    /// Writes `dir/checkpoint/` (the current profiles as CSV for people, then `mix.json`), each
    /// file atomically, `mix.json` last.
    pub fn save(&self, dir: &Path) -> Result<(), LongtermError> {
        let st = self.state();
        st.leader.save(dir)?;
        let json = serde_json::to_vec(&st).map_err(|e| LongtermError::Io(e.to_string()))?;
        write_atomic(&dir.join("checkpoint").join("mix.json"), &json)
            .map_err(|e| LongtermError::Io(e.to_string()))
    }

    /// Reads `dir/checkpoint/mix.json`.
    pub fn load(dir: &Path) -> Result<MixState, LongtermError> {
        let path = dir.join("checkpoint").join("mix.json");
        let text = std::fs::read(&path)
            .map_err(|e| LongtermError::Io(format!("cannot read {}: {e}", path.display())))?;
        serde_json::from_slice(&text)
            .map_err(|e| LongtermError::Io(format!("{}: {e}", path.display())))
    }
}

fn in_case(names: &[String], c: usize, e: LongtermError) -> LongtermError {
    if names.len() == 1 {
        e
    } else {
        LongtermError::Case {
            case: names[c].clone(),
            error: Box::new(e),
        }
    }
}
