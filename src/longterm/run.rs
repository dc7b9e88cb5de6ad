//! The long-distance wear loop (SPEC §7): iterations of m laps each, the wheel profiles updated
//! after every iteration (every sample for `real-time`), every wheel wearing its own profile.
//!
//! Per iteration, through the method's `strategy::Strategy`:
//! - `closed-loop` (`lap_dynamics.rs`; the fallback chain in `dynamics::fallback`): tables of
//!   the current profiles → dynamics over one lap → every sample's patches (the dynamics' own
//!   with the elastic contact) through FASTSIM 20 × 20 + the wear law, each sample rolling L/n →
//!   depth × m → update;
//! - methods I–IV (`class_wear.rs`): the dynamics once, on the initial profiles; its classes
//!   evaluated on the current profiles, class weight = count·L/n;
//! - `real-time` (`real_time.rs`): the same history replayed sample by sample on the current
//!   profiles, updated after every sample; one iteration = one lap.
//!
//! The last iteration covers what is left of the distance (m may be fractional there). After
//! each update the tables are rebuilt from scratch (not warm-started: a resumed run must meet
//! exactly the tables of an uninterrupted one).

use super::classes::{ClassState, build_classes};
use super::depth::wear_depth;
use super::error::{LongtermError, wheel_label};
use super::method::{LongtermOptions, Method, Step};
use super::point_wear::{LoadedPoint, PointWear};
use super::recompute::{from_search, loaded_points};
use super::sections::{LapTrace, SampleWear};
use super::state::{EvolutionRow, ProfileData, RunState, STATE_VERSION, WheelRow};
use crate::dynamics::scenario::Scenario;
use crate::dynamics::{RunOptions, TimeHistory, WheelsetSample};
use crate::geometry::{ContactSearch, Side, WheelsetProfiles};
use crate::profile::Profile;
use crate::wear::{UpdateOptions, WearAccumulator, update_profile};
use crate::wheel_rail::kinematics::WheelsetMotion;
use std::time::Instant;

#[path = "class_wear.rs"]
mod class_wear;
#[path = "lap_dynamics.rs"]
mod lap_dynamics;
#[path = "real_time.rs"]
mod real_time;
#[path = "strategy.rs"]
mod strategy;
use strategy::LapWear;

/// Half-range (m) of the geometry tables the statistical methods keep after an update. They
/// read the tables only for the evolution row's equivalent conicity at 3 mm amplitude (each
/// class's contact is searched directly at its Y) and for the classes' warm starts; ±6 mm holds
/// a 3 mm oscillation whose centre a worn, asymmetric wheelset shifts by up to 3 mm, and costs
/// 241 rows instead of the dynamics' 601.
const CENTRE_TABLE_M: f64 = 6e-3;

/// A long-distance wear run over a scenario.
pub struct WearRun {
    sc: Scenario,
    state: RunState,
    initial: Vec<[Profile; 2]>,
    pw: PointWear,
    history: Option<TimeHistory>,
    classes: Vec<Vec<ClassState>>,
    /// What each sample of the last evaluated lap did (see `sections`).
    lap: Option<LapTrace>,
}

fn motion_of(ws: &WheelsetSample, speed_mps: f64) -> WheelsetMotion {
    WheelsetMotion {
        speed_mps,
        y_m: ws.y_m,
        y_rate_mps: ws.y_rate_mps,
        z_rate_mps: ws.z_rate_mps,
        yaw_rad: ws.yaw_rad,
        yaw_rate_rad_s: ws.yaw_rate_rad_s,
        roll_rate_rad_s: ws.roll_rate_rad_s,
        spin_rad_s: ws.spin_rad_s,
        curvature_1_per_m: ws.curvature_1_per_m,
    }
}

impl WearRun {
    /// A fresh run on the scenario's current wheel profiles.
    pub fn new(sc: Scenario, options: LongtermOptions) -> Result<Self, LongtermError> {
        options.validate()?;
        let lap_m = options.lap_m.unwrap_or(sc.track.length_m());
        let profiles: Vec<[ProfileData; 2]> = sc
            .wheels
            .iter()
            .map(|w| [ProfileData::of(&w.left), ProfileData::of(&w.right)])
            .collect();
        let state = RunState {
            version: STATE_VERSION,
            options,
            lap_m,
            iteration: 0,
            laps_done: 0.0,
            initial: profiles.clone(),
            current: profiles,
            evolution: Vec::new(),
            wall_s: 0.0,
            dynamics_level: 0,
            stage_s: Default::default(),
            last_wear_per_lap_m: None,
            step_scale: 1.0,
        };
        Self::resume(sc, state)
    }

    /// Continues from a checkpointed state (the scenario must be the one the run started with).
    pub fn resume(mut sc: Scenario, state: RunState) -> Result<Self, LongtermError> {
        state.options.validate()?;
        if state.current.len() != sc.wheels.len() || state.initial.len() != sc.wheels.len() {
            return Err(LongtermError::Invalid(format!(
                "the checkpoint holds {} wheelsets, the vehicle has {}",
                state.current.len(),
                sc.wheels.len()
            )));
        }
        let to_profiles = |d: &[[ProfileData; 2]]| -> Result<Vec<[Profile; 2]>, LongtermError> {
            d.iter()
                .map(|p| Ok([p[0].profile()?, p[1].profile()?]))
                .collect()
        };
        let initial = to_profiles(&state.initial)?;
        let current = to_profiles(&state.current)?;
        let o = &state.options;
        let mut pw = PointWear::new(o.fastsim_grid, o.law, sc.contact.material, sc.contact.mu)
            .map_err(LongtermError::Invalid)?;
        pw.set_rails(&sc.rails).map_err(LongtermError::Invalid)?;
        let wheels = Self::wheelsets(&sc, &current)?;
        // Methods I–IV and real-time run the dynamics on these tables at iteration 0 only.
        let for_dynamics = state.options.method == Method::ClosedLoop || state.iteration == 0;
        Self::set_fresh(
            &mut sc,
            wheels,
            state.iteration,
            state.distance_m(),
            for_dynamics,
        )?;
        let mut run = Self {
            sc,
            state,
            initial,
            pw,
            history: None,
            classes: Vec::new(),
            lap: None,
        };
        if run.state.evolution.is_empty() {
            let rows = vec![[0.0; 2]; run.sc.wheels.len()];
            let row = run.row(0, 0.0, &rows)?;
            run.state.evolution.push(row);
        }
        Ok(run)
    }

    fn wheelsets(
        sc: &Scenario,
        profiles: &[[Profile; 2]],
    ) -> Result<Vec<WheelsetProfiles>, LongtermError> {
        sc.wheels
            .iter()
            .zip(profiles)
            .map(|(w, p)| {
                w.with_profiles(p[0].clone(), p[1].clone())
                    .map_err(|e| LongtermError::Invalid(e.to_string()))
            })
            .collect()
    }

    /// Fresh tables of `wheels`: over the full range when the dynamics will run on them
    /// (`for_dynamics`), else over ±[`CENTRE_TABLE_M`] only (the statistical methods read
    /// nothing else from them).
    fn set_fresh(
        sc: &mut Scenario,
        wheels: Vec<WheelsetProfiles>,
        iteration: u64,
        distance_m: f64,
        for_dynamics: bool,
    ) -> Result<(), LongtermError> {
        sc.tables.clear();
        let r = if for_dynamics {
            sc.set_wheels(wheels)
        } else {
            sc.set_wheels_near_centre(wheels, CENTRE_TABLE_M)
        };
        r.map_err(|error| LongtermError::Scenario {
            iteration,
            distance_km: distance_m * 1e-3,
            error,
        })
    }

    /// The run's state (what a checkpoint holds).
    pub fn state(&self) -> &RunState {
        &self.state
    }

    /// The scenario with the current profiles and their tables.
    pub fn scenario(&self) -> &Scenario {
        &self.sc
    }

    /// The initial wheel profiles per wheelset (left, right).
    pub fn initial_profiles(&self) -> &[[Profile; 2]] {
        &self.initial
    }

    /// The classes of each wheelset (methods I–IV, after the first iteration).
    pub fn classes(&self) -> &[Vec<ClassState>] {
        &self.classes
    }

    /// What each sample of the last lap this session evaluated did, per wheel (`None` before
    /// the first step of a session).
    pub fn lap_trace(&self) -> Option<&LapTrace> {
        self.lap.as_ref()
    }

    /// Whether the distance is reached.
    pub fn finished(&self) -> bool {
        self.state.finished()
    }

    /// Adds `wall_s` of wall time to the state.
    pub fn add_wall_s(&mut self, wall_s: f64) {
        self.state.wall_s += wall_s;
    }

    fn wheel_err(&self, w: usize, side: usize, what: String) -> LongtermError {
        LongtermError::Wheel {
            iteration: self.state.iteration + 1,
            distance_km: self.state.distance_m() * 1e-3,
            wheel: wheel_label(w, side),
            what,
        }
    }

    fn accumulators(&self) -> Result<Vec<[WearAccumulator; 2]>, LongtermError> {
        let dy = self.state.options.grid_dy_m;
        self.sc
            .wheels
            .iter()
            .enumerate()
            .map(|(w, p)| {
                let acc = |side: usize, pr: &Profile| {
                    WearAccumulator::new(pr, dy).map_err(|e| self.wheel_err(w, side, e.to_string()))
                };
                Ok([acc(0, &p.left)?, acc(1, &p.right)?])
            })
            .collect()
    }

    fn add(
        &mut self,
        acc: &mut WearAccumulator,
        w: usize,
        side: usize,
        p: &LoadedPoint,
        distance_m: f64,
        at_s_m: f64,
    ) -> Result<crate::wear::PatchWear, LongtermError> {
        let profile = if side == 0 {
            &self.sc.wheels[w].left
        } else {
            &self.sc.wheels[w].right
        };
        let v = self.state.options.speed_mps;
        match self.pw.add(acc, profile, side, p, distance_m, v) {
            Ok(w) => Ok(w),
            Err(e) => Err(self.wheel_err(w, side, format!("at s = {at_s_m:.1} m: {e}"))),
        }
    }

    /// Closed loop: every loaded point of every sample of a fresh lap on the current profiles.
    /// The wheels are independent, so each is accumulated on its own thread (rayon) with its own
    /// evaluator, in sample order as before: the result is bitwise the sequential one. Of
    /// several failing wheels, the first in wheel order is reported.
    fn accumulate_history(
        &mut self,
        h: &TimeHistory,
    ) -> Result<Vec<[WearAccumulator; 2]>, LongtermError> {
        use rayon::prelude::*;
        let accs = self.accumulators()?;
        let d = self.state.lap_m / h.samples.len() as f64;
        let v = self.state.options.speed_mps;
        let this = &*self;
        let jobs: Vec<(usize, usize, WearAccumulator)> = accs
            .into_iter()
            .enumerate()
            .flat_map(|(w, [l, r])| [(w, 0, l), (w, 1, r)])
            .collect();
        let done: Vec<Result<(WearAccumulator, Vec<SampleWear>), LongtermError>> = jobs
            .into_par_iter()
            .map(|(w, side, mut acc)| {
                let mut pw = this.pw.clone();
                let profile = this.profile(w, side);
                let mut rec = vec![SampleWear::default(); h.samples.len()];
                for (s, rec) in h.samples.iter().zip(&mut rec) {
                    for p in s.wheelsets[w].wheels[side].points.iter().flatten() {
                        let lp = LoadedPoint::of_sample(p);
                        let at = |e| this.wheel_err(w, side, format!("at s = {:.1} m: {e}", s.s_m));
                        let pwr = pw.add_on(&mut acc, profile, side, &lp, p.patch_axes_m, d, v);
                        let pwr = pwr.map_err(at)?;
                        rec.add(pw.last_friction_work_n(), pwr.mass_mg);
                    }
                }
                Ok((acc, rec))
            })
            .collect();
        let mut out = Vec::with_capacity(done.len() / 2);
        let mut trace = LapTrace::of_history(h, done.len(), 1.0);
        let mut it = done.into_iter();
        while let (Some(l), Some(r)) = (it.next(), it.next()) {
            let ((l, lr), (r, rr)) = (l?, r?);
            let k = 2 * out.len();
            (trace.wheels[k], trace.wheels[k + 1]) = (lr, rr);
            out.push([l, r]);
        }
        self.lap = Some(trace);
        Ok(out)
    }

    fn multiplier(&self, accs: &[[WearAccumulator; 2]]) -> Result<f64, LongtermError> {
        let left = self.state.laps_left();
        let o = &self.state.options;
        Ok(match o.step {
            Step::Multiplier { laps } => laps.min(left),
            Step::MaxDepth { max_depth_step_m } => {
                let max_depth_step_m = max_depth_step_m * self.state.step_scale;
                let mut d1 = 0.0f64;
                for (w, pair) in accs.iter().enumerate() {
                    for (side, acc) in pair.iter().enumerate() {
                        let (_, st) =
                            update_profile(self.profile(w, side), acc, &self.update_options(1.0))
                                .map_err(|e| self.wheel_err(w, side, e.to_string()))?;
                        d1 = d1.max(st.max_depth_m);
                    }
                }
                if d1 > 0.0 {
                    (max_depth_step_m / d1).max(1.0).min(left)
                } else {
                    left
                }
            }
        })
    }

    fn profile(&self, w: usize, side: usize) -> &Profile {
        if side == 0 {
            &self.sc.wheels[w].left
        } else {
            &self.sc.wheels[w].right
        }
    }

    fn update_options(&self, m: f64) -> UpdateOptions {
        UpdateOptions {
            multiplier: m,
            smoothing: self.state.options.smoothing,
            grid_dy_m: self.state.options.grid_dy_m,
        }
    }

    /// One iteration (for `real-time` one lap); returns its evolution row. The caller saves the
    /// checkpoint (`state().save(dir)`).
    pub fn step(&mut self, progress: &mut dyn FnMut(f64)) -> Result<&EvolutionRow, LongtermError> {
        if self.finished() {
            return Err(LongtermError::Invalid("the run is already finished".into()));
        }
        let start = Instant::now();
        let method = self.state.options.method;
        match strategy::of(method).lap_wear(self, progress, start)? {
            LapWear::Accumulated { accs, note } => self.apply(&accs, note, start),
            LapWear::Updated => Ok(self
                .state
                .evolution
                .last()
                .expect("the strategy pushed its row")),
        }
    }

    /// The closed loop's lap on the current profiles, accumulated but not applied: the wear of
    /// one lap per wheel and the note of the fallback that ran it, if one did (a mixed run
    /// weights several cases' laps before it applies their sum with [`Self::apply`]).
    pub(super) fn closed_loop_lap(
        &mut self,
        progress: &mut dyn FnMut(f64),
        start: Instant,
    ) -> Result<(Vec<[WearAccumulator; 2]>, Option<String>), LongtermError> {
        if self.state.options.method != Method::ClosedLoop {
            return Err(LongtermError::Invalid(format!(
                "a mixed run needs the closed loop, got {}",
                self.state.options.method.name()
            )));
        }
        match strategy::of(Method::ClosedLoop).lap_wear(self, progress, start)? {
            LapWear::Accumulated { accs, note } => Ok((accs, note)),
            LapWear::Updated => unreachable!("the closed loop leaves its wear to the loop"),
        }
    }

    /// Applies one lap's accumulated wear `accs` (per wheelset, left and right, on the current
    /// profiles): the update's laps m, the profiles updated, their tables rebuilt and the
    /// evolution row pushed, with the fallback note `retry` of the lap.
    pub(super) fn apply(
        &mut self,
        accs: &[[WearAccumulator; 2]],
        retry: Option<String>,
        start: Instant,
    ) -> Result<&EvolutionRow, LongtermError> {
        let update = Instant::now();
        let per_lap: Vec<[Vec<f64>; 2]> = accs
            .iter()
            .map(|p| [p[0].depth_m().to_vec(), p[1].depth_m().to_vec()])
            .collect();
        let ds: Vec<[&[f64]; 2]> = accs
            .iter()
            .map(|p| [p[0].cell_length_m(), p[1].cell_length_m()])
            .collect();
        let change = self
            .state
            .last_wear_per_lap_m
            .as_ref()
            .and_then(|before| super::state::wear_rate_change(&per_lap, before, &ds));
        if let (Some(tol), Some(c)) = (self.state.options.max_wear_change, change) {
            // The wear rate this lap found against the last one: shorten the step where it
            // moved by more than the tolerance, lengthen it back where it did not.
            let factor = if c > 0.0 {
                (tol / c).clamp(0.5, 1.5)
            } else {
                1.5
            };
            self.state.step_scale =
                (self.state.step_scale * factor).clamp(super::method::MIN_STEP_SCALE, 1.0);
        }
        let m = self.multiplier(accs)?;
        let mut new = Vec::with_capacity(accs.len());
        let mut steps = Vec::with_capacity(accs.len());
        for (w, pair) in accs.iter().enumerate() {
            let mut out: [Option<Profile>; 2] = [None, None];
            let mut st = [0.0; 2];
            for (side, acc) in pair.iter().enumerate() {
                let (p, s) = update_profile(self.profile(w, side), acc, &self.update_options(m))
                    .map_err(|e| self.wheel_err(w, side, e.to_string()))?;
                st[side] = s.max_depth_m;
                out[side] = Some(p);
            }
            let [Some(l), Some(r)] = out else {
                unreachable!("both sides updated")
            };
            new.push([l, r]);
            steps.push(st);
        }
        self.state.stage_s.profile_update_s += update.elapsed().as_secs_f64();
        self.finish_update(new, m, &steps, start)?;
        self.state.last_wear_per_lap_m = Some(per_lap);
        let row = self.state.evolution.last_mut().expect("just pushed");
        row.dynamics_fallback = retry;
        row.wear_rate_change = change;
        Ok(row)
    }

    fn finish_update(
        &mut self,
        new: Vec<[Profile; 2]>,
        m: f64,
        steps: &[[f64; 2]],
        start: Instant,
    ) -> Result<&EvolutionRow, LongtermError> {
        let tables = Instant::now();
        let wheels = Self::wheelsets(&self.sc, &new)?;
        let it = self.state.iteration + 1;
        let for_dynamics = self.state.options.method == Method::ClosedLoop;
        Self::set_fresh(
            &mut self.sc,
            wheels,
            it,
            self.state.distance_m(),
            for_dynamics,
        )?;
        self.state.laps_done += m;
        self.state.iteration = it;
        self.state.current = new
            .iter()
            .map(|p| [ProfileData::of(&p[0]), ProfileData::of(&p[1])])
            .collect();
        let row = self.row(it, m, steps)?;
        self.state.stage_s.tables_s += tables.elapsed().as_secs_f64();
        self.state.evolution.push(row);
        self.state.wall_s += start.elapsed().as_secs_f64();
        Ok(self.state.evolution.last().expect("just pushed"))
    }

    /// Takes the current profiles, iteration and distance of `leader` (a mixed run's first
    /// case, which applied the update) and rebuilds this case's tables on them: a mixed run's
    /// other cases run their next lap on the profiles the mix wore.
    pub(super) fn follow(&mut self, leader: &WearRun) -> Result<(), LongtermError> {
        let tables = Instant::now();
        let new: Vec<[Profile; 2]> = leader
            .sc
            .wheels
            .iter()
            .map(|w| [w.left.clone(), w.right.clone()])
            .collect();
        let wheels = Self::wheelsets(&self.sc, &new)?;
        let it = leader.state.iteration;
        // The leader built its tables fresh on these profiles (`set_fresh`): where the inputs
        // match, its tables are the ones a fresh build here would give.
        self.sc.tables.clear();
        self.sc
            .set_wheels_like(wheels, &leader.sc)
            .map_err(|error| LongtermError::Scenario {
                iteration: it,
                distance_km: leader.state.distance_m() * 1e-3,
                error,
            })?;
        self.state.iteration = it;
        self.state.current = leader.state.current.clone();
        self.state.stage_s.tables_s += tables.elapsed().as_secs_f64();
        Ok(())
    }

    /// The closed loop's fallback level (how many attempts of the dynamics' chain the next lap
    /// skips; a mixed run checkpoints it per case).
    pub(super) fn dynamics_level(&self) -> usize {
        self.state.dynamics_level
    }

    fn row(
        &self,
        iteration: u64,
        m: f64,
        steps: &[[f64; 2]],
    ) -> Result<EvolutionRow, LongtermError> {
        let mut wheels = Vec::new();
        let mut conicity = Vec::new();
        for (w, wp) in self.sc.wheels.iter().enumerate() {
            let mut pair = [WheelRow {
                step_max_depth_m: 0.0,
                max_depth_m: 0.0,
                worn_area_m2: 0.0,
                sh_mm: 0.0,
                sd_mm: 0.0,
                qr_mm: 0.0,
            }; 2];
            for (side, cur) in [&wp.left, &wp.right].into_iter().enumerate() {
                let d = wear_depth(&self.initial[w][side], cur);
                let g = cur.wheel_gauge().map_err(|e| {
                    self.wheel_err(w, side, format!("gauge of the worn profile: {e}"))
                })?;
                pair[side] = WheelRow {
                    step_max_depth_m: steps[w][side],
                    max_depth_m: d.max_depth_m,
                    worn_area_m2: d.worn_area_m2,
                    sh_mm: g.flange_height_mm,
                    sd_mm: g.flange_thickness_mm,
                    qr_mm: g.qr_mm,
                };
            }
            wheels.push(pair);
            let c = self.sc.tables[w].conicity(&[0.003])[0];
            conicity.push(c.is_finite().then_some(c));
        }
        Ok(EvolutionRow {
            iteration,
            distance_m: self.state.distance_m(),
            multiplier: m,
            wheels,
            conicity_3mm: conicity,
            dynamics_fallback: None,
            wear_rate_change: None,
        })
    }
}
