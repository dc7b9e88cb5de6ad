//! The long-distance wear loop (SPEC §7): iterations of m laps each, the wheel profiles updated
//! after every iteration (every sample for `real-time`), every wheel wearing its own profile.
//!
//! Per iteration:
//! - `closed-loop`: geometry tables of the current profiles → dynamics over one lap → every
//!   sample's loaded points (tread and flange) through Hertz + FASTSIM 20 × 20 + the wear law,
//!   each sample rolling L/n (n samples in the lap) → depth × m → update;
//! - methods I–IV: the dynamics ran once, on the initial profiles; its classes (per wheelset)
//!   are evaluated on the current profiles (contact table at the class's Y, loads shared by
//!   Hertz approach, creepages from the class's kinematics), class weight = count·L/n;
//! - `real-time`: the same history replayed sample by sample, each sample's points found by a
//!   direct contact search on the current profiles at its Y, the profile updated after every
//!   sample; one iteration = one lap (the checkpoint and evolution row are written per lap).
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
use crate::contact::Creepages;
use crate::dynamics::kinematics::WheelsetMotion;
use crate::dynamics::scenario::Scenario;
use crate::dynamics::simulate::Integrator;
use crate::dynamics::{DynamicsError, RunOptions, TimeHistory, WheelsetSample, simulate};
use crate::geometry::{ContactSearch, Side, WheelsetProfiles};
use crate::profile::Profile;
use crate::wear::{UpdateOptions, WearAccumulator, update_profile};
use std::time::Instant;

/// A fallback of the closed loop's dynamics: how a lap that stopped is run again.
#[derive(Debug, Clone, Copy)]
struct Fallback {
    /// Name in notes and errors.
    name: &'static str,
    integrator: Integrator,
    /// Absolute tolerance of positions (m), `None`: the default.
    atol_position_m: Option<f64>,
    /// Relative tolerance, `None`: the default.
    rtol: Option<f64>,
}

impl Fallback {
    fn options(&self, base: &RunOptions) -> RunOptions {
        RunOptions {
            integrator: self.integrator,
            atol_position_m: self.atol_position_m.unwrap_or(base.atol_position_m),
            rtol: self.rtol.unwrap_or(base.rtol),
            ..base.clone()
        }
    }
}

/// Fallbacks of a lap that stopped, in order. On worn, nearly conformal 1:20 wheels the
/// tread → flange hand-over is a contact "wall" a few tens of µm wide (the flange's Hertz load
/// rises from 0 to 250 kN within ~30 µm of Y: 1e10 N/m), narrower than the default position
/// tolerance of 10 µm. BDF then steps across it with samples inside the wall whose flange load
/// (250–330 kN) violates the lateral balance by ~150 kN and lifts the other wheel for metres
/// (/work/notes/robust2.md); with positions to 0.1 µm, or the explicit Tsit45 whose stability
/// limit resolves the wall anyway, the same lap runs with brief unloadings only.
///
/// The last, tight Tsit45 (rtol 1e-6, positions to 0.1 µm) is for laps on hollow-worn 1:20
/// treads where every other attempt lifts the inner wheel in the R588 curve for > 2 m on one
/// trajectory and not on its neighbours (the same lap from the profiles rounded to CSV precision
/// runs through with plain Tsit45): a knife edge of the integration, not a derailment.
const FALLBACKS: [Fallback; 3] = [
    Fallback {
        name: "BDF, position tolerance 1e-7 m",
        integrator: Integrator::Bdf,
        atol_position_m: Some(1e-7),
        rtol: None,
    },
    Fallback {
        name: "Tsit45",
        integrator: Integrator::Tsit45,
        atol_position_m: None,
        rtol: None,
    },
    Fallback {
        name: "Tsit45, rtol 1e-6, position tolerance 1e-7 m",
        integrator: Integrator::Tsit45,
        atol_position_m: Some(1e-7),
        rtol: Some(1e-6),
    },
];

/// Largest slip of a wheelset's spin from free rolling, |ω·r0/V − 1|, a lap may show. The
/// physical spread is the rolling-radius difference: ≈ 0.035 for a saturated flange contact at
/// r = 0.476 m (free wheelset, no traction or braking); 0.1 is three times that. BDF at its
/// default spin tolerance has been seen to let the spin run away to ~2× free rolling during a
/// flange-only, inner-wheel-lifted stretch on worn 1:20 wheels (ξ ≈ −0.8 on both treads, 0.4 mm
/// of wear in one lap; the recorded wheel–rail torque braked the wheelset while the integrated
/// spin accelerated — tests/longterm_spin_runaway.rs); Tsit45 keeps it within 0.6 rad/s there.
const MAX_SPIN_SLIP: f64 = 0.1;

/// Half-range (m) of the geometry tables the statistical methods keep after an update. They
/// read the tables only for the evolution row's equivalent conicity at 3 mm amplitude (each
/// class's contact is searched directly at its Y) and for the classes' warm starts; ±6 mm holds
/// a 3 mm oscillation whose centre a worn, asymmetric wheelset shifts by up to 3 mm, and costs
/// 241 rows instead of the dynamics' 601.
const CENTRE_TABLE_M: f64 = 6e-3;

/// The first sample whose spin breaks [`MAX_SPIN_SLIP`], as a contact failure naming it.
fn spin_runaway(h: &TimeHistory, radii_m: &[f64], speed_mps: f64) -> Option<DynamicsError> {
    for s in &h.samples {
        for (w, ws) in s.wheelsets.iter().enumerate() {
            let r0 = radii_m.get(w).copied().unwrap_or(0.46);
            let slip = ws.spin_rad_s * r0 / speed_mps - 1.0;
            if slip.abs() > MAX_SPIN_SLIP {
                return Some(DynamicsError::Contact {
                    t_s: s.t_s,
                    s_m: s.s_m,
                    wheel: format!("{n}L/{n}R", n = w + 1),
                    what: format!(
                        "gross slip: spin {:.3}× free rolling (|ω·r0/V − 1| = {:.3} > \
                         {MAX_SPIN_SLIP}), an integrator spin runaway",
                        1.0 + slip,
                        slip.abs()
                    ),
                });
            }
        }
    }
    None
}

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

    /// The dynamics over one lap. A lap that stops (wheel lift, flange climb, integrator
    /// failure, …) is run again with the fallbacks of [`FALLBACKS`]; the first one that runs the
    /// lap is used and named in the returned note, with its level in the chain (0 the default).
    /// The chain starts at `level` (the closed loop passes the level of its last lap that
    /// needed a fallback, see `RunState::dynamics_level`) and wraps round to the attempts
    /// before it. Every attempt is deterministic and
    /// the level is in the checkpoint, so a resumed run takes the same path bit for bit. If all
    /// fail, the error of the first attempt is returned with those of the others appended.
    fn dynamics(
        &self,
        progress: &mut dyn FnMut(f64),
        level: usize,
    ) -> Result<(TimeHistory, Option<String>, usize), LongtermError> {
        let it = self.state.iteration + 1;
        let km = self.state.distance_m() * 1e-3;
        let o = &self.state.options;
        let sys = self
            .sc
            .system(o.speed_mps, 0.0)
            .map_err(|error| LongtermError::Scenario {
                iteration: it,
                distance_km: km,
                error,
            })?;
        let base = RunOptions {
            distance_m: self.state.lap_m,
            sample_interval_s: o.sample_interval_s,
            initial_lateral_m: o.initial_lateral_m,
            ..RunOptions::default()
        };
        let mut first: Option<DynamicsError> = None;
        let mut failed: Vec<String> = Vec::new();
        // The chain from `level` on, then the attempts before it (a lap the kept fallback cannot
        // run may still run the default way).
        let chain: Vec<(usize, Option<&Fallback>)> = std::iter::once(None)
            .chain(FALLBACKS.iter().map(Some))
            .enumerate()
            .collect();
        let start = level.min(FALLBACKS.len());
        for &(k, fb) in chain[start..].iter().chain(&chain[..start]) {
            let ro = fb.map_or_else(|| base.clone(), |f| f.options(&base));
            let radii: Vec<f64> = self
                .sc
                .model
                .wheelsets
                .iter()
                .map(|w| w.nominal_radius_m)
                .collect();
            let run = simulate(&sys, &ro, progress)
                .map_err(|f| f.error)
                .and_then(|r| match spin_runaway(&r.history, &radii, o.speed_mps) {
                    Some(e) => Err(e),
                    None => Ok(r),
                });
            match run {
                Ok(r) if r.history.samples.is_empty() => {
                    return Err(LongtermError::Invalid(
                        "the dynamics recorded no sample".into(),
                    ));
                }
                Ok(r) => {
                    let name = fb.map_or("the default BDF", |f| f.name);
                    let note = match (&first, fb) {
                        (Some(e), _) => Some(format!("lap run with {name} after: {e}")),
                        (None, Some(_)) => Some(format!(
                            "lap run with {name} (kept from an earlier lap that needed it)"
                        )),
                        (None, None) => None,
                    };
                    return Ok((r.history, note, k));
                }
                Err(e) => match (&first, fb) {
                    (None, _) => first = Some(e),
                    (Some(_), fb) => {
                        failed.push(format!("{}: {e}", fb.map_or("the default BDF", |f| f.name)))
                    }
                },
            }
        }
        let error = first.expect("at least one attempt was made");
        Err(LongtermError::Dynamics {
            iteration: it,
            distance_km: km,
            error,
            retries: failed.join("; "),
        })
    }

    /// Methods I–IV and real-time: the dynamics on the initial profiles, once per session.
    fn prepare(&mut self, progress: &mut dyn FnMut(f64)) -> Result<(), LongtermError> {
        if self.history.is_some() {
            return Ok(());
        }
        let (it, dist) = (self.state.iteration, self.state.distance_m());
        if it > 0 {
            let w = Self::wheelsets(&self.sc, &self.initial)?;
            Self::set_fresh(&mut self.sc, w, it, dist, true)?;
        }
        let h = self.dynamics(progress, 0).map(|(h, _, _)| h);
        if it > 0 {
            let cur: Vec<[Profile; 2]> = self
                .sc
                .wheels
                .iter()
                .zip(&self.state.current)
                .map(|(_, p)| Ok([p[0].profile()?, p[1].profile()?]))
                .collect::<Result<_, LongtermError>>()?;
            let w = Self::wheelsets(&self.sc, &cur)?;
            Self::set_fresh(&mut self.sc, w, it, dist, false)?;
        }
        let h = h?;
        let o = &self.state.options;
        self.classes = (0..self.sc.wheels.len())
            .map(|w| build_classes(&h, w, o.method, &o.classes, o.speed_mps))
            .collect();
        self.history = Some(h);
        Ok(())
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
                        let lp = LoadedPoint {
                            geometry: p.geometry(),
                            normal_n: p.normal_n,
                            creep: Creepages {
                                xi: p.xi,
                                eta: p.eta,
                                phi_per_m: p.phi_per_m,
                            },
                        };
                        let pwr = pw.add(&mut acc, profile, side, &lp, d, v).map_err(|e| {
                            this.wheel_err(w, side, format!("at s = {:.1} m: {e}", s.s_m))
                        })?;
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

    /// Methods I–IV: each class on the current profiles, weighted by its count.
    fn accumulate_classes(&mut self) -> Result<Vec<[WearAccumulator; 2]>, LongtermError> {
        let mut accs = self.accumulators()?;
        // Taken out of `self` while `add` borrows it mutably.
        let classes = std::mem::take(&mut self.classes);
        let result = self.add_classes(&classes, &mut accs);
        self.classes = classes;
        let class_wear = result?;
        if let Some(h) = &self.history {
            let o = &self.state.options;
            let of: Vec<Vec<usize>> = (0..self.classes.len())
                .map(|w| super::classes::class_of_samples(h, w, o.method, &o.classes))
                .collect();
            let counts: Vec<Vec<usize>> = self
                .classes
                .iter()
                .map(|cs| cs.iter().map(|c| c.count).collect())
                .collect();
            self.lap = Some(LapTrace::from_classes(h, &of, &class_wear, &counts));
        }
        Ok(accs)
    }

    /// The wear of every class of every wheelset into `accs`, and what each class did (per
    /// wheelset, class, side). Each class's contact is found directly at its Y, warm-started
    /// from the centre table's row nearest to it (the sweep's solution there, or its end row).
    #[allow(clippy::needless_range_loop)] // side indexes accumulators, profiles and wheels alike
    fn add_classes(
        &mut self,
        classes: &[Vec<ClassState>],
        accs: &mut [[WearAccumulator; 2]],
    ) -> Result<Vec<Vec<[SampleWear; 2]>>, LongtermError> {
        let mut done: Vec<Vec<[SampleWear; 2]>> = classes
            .iter()
            .map(|cs| vec![[SampleWear::default(); 2]; cs.len()])
            .collect();
        let n: usize = classes
            .first()
            .map_or(0, |c| c.iter().map(|c| c.count).sum());
        let d = self.state.lap_m / n.max(1) as f64;
        for (w, cs) in classes.iter().enumerate() {
            let mut search = self.contact_search(w, &self.sc.wheels[w])?;
            for (ci, c) in cs.iter().enumerate() {
                let guess = self.sc.tables[w].lookup(c.y_rel_m);
                let at = format!("class at Y = {:.3} mm", c.y_rel_m * 1e3);
                let sol = search
                    .solve(c.y_rel_m, 0.0, Some((guess.z_m, guess.roll_rad)))
                    .map_err(|e| {
                        self.wheel_err(w, 0, format!("contact search at the {at}: {e}"))
                    })?;
                for side in 0..2 {
                    let wc = sol.wheel(if side == 0 { Side::Left } else { Side::Right });
                    let cands = from_search(wc, &self.pw.material)
                        .map_err(|e| self.wheel_err(w, side, e))?;
                    let pts = loaded_points(side, &cands, c.wheel_load_n[side], &c.motion, sol.y_m);
                    for p in pts.iter().flatten() {
                        let pwr = self
                            .add(&mut accs[w][side], w, side, p, d * c.count as f64, 0.0)
                            .map_err(|e| match e {
                                LongtermError::Wheel {
                                    iteration,
                                    distance_km,
                                    wheel,
                                    what,
                                } => LongtermError::Wheel {
                                    iteration,
                                    distance_km,
                                    wheel,
                                    what: format!("{at}: {what}"),
                                },
                                other => other,
                            })?;
                        done[w][ci][side].add(self.pw.last_friction_work_n(), pwr.mass_mg);
                    }
                }
            }
        }
        Ok(done)
    }

    fn multiplier(&self, accs: &[[WearAccumulator; 2]]) -> Result<f64, LongtermError> {
        let left = self.state.laps_left();
        let o = &self.state.options;
        Ok(match o.step {
            Step::Multiplier { laps } => laps.min(left),
            Step::MaxDepth { max_depth_step_m } => {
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
        let mut retry = None;
        let accs = match method {
            Method::ClosedLoop => {
                let (h, note, level) = self.dynamics(progress, self.state.dynamics_level)?;
                self.state.stage_s.dynamics_s += start.elapsed().as_secs_f64();
                self.state.dynamics_level = level;
                retry = note;
                let wear = Instant::now();
                let accs = self.accumulate_history(&h)?;
                self.state.stage_s.wear_s += wear.elapsed().as_secs_f64();
                accs
            }
            Method::RealTime => {
                self.prepare(progress)?;
                self.state.stage_s.dynamics_s += start.elapsed().as_secs_f64();
                return self.real_time_lap(progress, start);
            }
            _ => {
                self.prepare(progress)?;
                self.state.stage_s.dynamics_s += start.elapsed().as_secs_f64();
                let wear = Instant::now();
                let accs = self.accumulate_classes()?;
                self.state.stage_s.wear_s += wear.elapsed().as_secs_f64();
                accs
            }
        };
        let update = Instant::now();
        let m = self.multiplier(&accs)?;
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
        let row = self.state.evolution.last_mut().expect("just pushed");
        row.dynamics_fallback = retry;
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
        })
    }

    /// Real-time: replays the history sample by sample on the current profiles.
    fn real_time_lap(
        &mut self,
        progress: &mut dyn FnMut(f64),
        start: Instant,
    ) -> Result<&EvolutionRow, LongtermError> {
        let h = self.history.take().expect("prepared");
        let wear = Instant::now();
        let r = self.real_time_samples(&h, progress);
        // Real-time updates the profile after every sample: the wear and the updates together.
        self.state.stage_s.wear_s += wear.elapsed().as_secs_f64();
        self.history = Some(h);
        let (new, frac) = r?;
        let steps: Vec<[f64; 2]> = new
            .iter()
            .enumerate()
            .map(|(w, p)| {
                let d = |side: usize| wear_depth(self.profile(w, side), &p[side]).max_depth_m;
                [d(0), d(1)]
            })
            .collect();
        self.finish_update(new, frac, &steps, start)
    }

    /// A direct contact search of wheelset `w` on the profiles `wp`, with the options of the
    /// geometry tables.
    fn contact_search(
        &self,
        w: usize,
        wp: &WheelsetProfiles,
    ) -> Result<ContactSearch, LongtermError> {
        let mut opts = self.sc.table_options.search;
        opts.second_point_tol_m = self.sc.table_options.second_point_tol_m;
        ContactSearch::new(wp, &self.sc.rails, &opts)
            .map_err(|e| self.wheel_err(w, 0, format!("contact search setup: {e}")))
    }

    /// [`Self::contact_search`] of wheelset `w` with the profiles `p` (left, right).
    fn contact_search_with(
        &self,
        w: usize,
        p: &[Profile; 2],
    ) -> Result<ContactSearch, LongtermError> {
        let wp = self.sc.wheels[w]
            .with_profiles(p[0].clone(), p[1].clone())
            .map_err(|e| LongtermError::Invalid(e.to_string()))?;
        self.contact_search(w, &wp)
    }

    #[allow(clippy::needless_range_loop)] // side indexes accumulators, profiles and wheels alike
    fn real_time_samples(
        &mut self,
        h: &TimeHistory,
        progress: &mut dyn FnMut(f64),
    ) -> Result<(Vec<[Profile; 2]>, f64), LongtermError> {
        let frac = self.state.laps_left().min(1.0);
        let n = h.samples.len();
        let d = self.state.lap_m / n as f64 * frac;
        let v = self.state.options.speed_mps;
        let nw = self.sc.wheels.len();
        let mut profiles: Vec<[Profile; 2]> = (0..nw)
            .map(|w| [self.profile(w, 0).clone(), self.profile(w, 1).clone()])
            .collect();
        let mut searches = (0..nw)
            .map(|w| self.contact_search_with(w, &profiles[w]))
            .collect::<Result<Vec<_>, _>>()?;
        let mut warm: Vec<Option<(f64, f64)>> = vec![None; nw];
        let dy = self.state.options.grid_dy_m;
        let uo = self.update_options(1.0);
        let mut trace = LapTrace::of_history(h, 2 * nw, frac);
        for (k, s) in h.samples.iter().enumerate() {
            for w in 0..nw {
                let ws = &s.wheelsets[w];
                let sol = searches[w].solve(ws.y_rel_m, 0.0, warm[w]).map_err(|e| {
                    self.wheel_err(w, 0, format!("contact search at s = {:.1} m: {e}", s.s_m))
                })?;
                warm[w] = Some((sol.z_m, sol.roll_rad));
                let motion = motion_of(ws, v);
                let mut changed = false;
                for side in 0..2 {
                    let wc = sol.wheel(if side == 0 { Side::Left } else { Side::Right });
                    let cands = from_search(wc, &self.pw.material)
                        .map_err(|e| self.wheel_err(w, side, e))?;
                    let pts =
                        loaded_points(side, &cands, ws.wheels[side].normal_n(), &motion, sol.y_m);
                    if pts.iter().all(Option::is_none) {
                        continue;
                    }
                    let prof = &profiles[w][side];
                    let mut acc = WearAccumulator::new(prof, dy)
                        .map_err(|e| self.wheel_err(w, side, e.to_string()))?;
                    for p in pts.iter().flatten() {
                        let pwr = self.pw.add(&mut acc, prof, side, p, d, v).map_err(|e| {
                            self.wheel_err(w, side, format!("at s = {:.1} m: {e}", s.s_m))
                        })?;
                        trace.wheels[2 * w + side][k]
                            .add(self.pw.last_friction_work_n(), pwr.mass_mg);
                    }
                    if acc.mass_mg() > 0.0 {
                        let (np, _) = update_profile(prof, &acc, &uo)
                            .map_err(|e| self.wheel_err(w, side, e.to_string()))?;
                        profiles[w][side] = np;
                        changed = true;
                    }
                }
                if changed {
                    searches[w] = self.contact_search_with(w, &profiles[w])?;
                }
            }
            if k % 64 == 0 {
                progress(k as f64 / n as f64);
            }
        }
        progress(1.0);
        self.lap = Some(trace);
        Ok((profiles, frac))
    }
}
