//! The equations of motion of a vehicle model on a track, as a first-order ODE ẋ = f(t, x).
//!
//! State: the free coordinates of every body (positions, then velocities), the spin excess
//! Δω = ω − V/r0 of every wheelset, and the internal states of friction elements. Each right-hand
//! side evaluation runs named stages: track lookup, body kinematics (wheelset z and roll from the
//! geometry table and the irregularities), suspension forces, wheel–rail forces, accelerations.
//! Newton–Euler in track-following coordinates with small angles; gravity and the centrifugal
//! pseudo-force on canted track act on every body: F_y = m(g sin φ − V²κ cos φ),
//! F_z = −m(g cos φ + V²κ sin φ); the yaw of every body is relative to the local track tangent,
//! so its absolute yaw acceleration carries the term V²κ'(s); wheelsets carry the gyroscopic
//! coupling I_y ω of their spin (Garg & Dukkipati 1984; Iwnicki 2006, ch. 9).

// Index loops over fixed-size coordinate arrays read clearer than zipped iterators here.
#![allow(clippy::needless_range_loop)]

use super::contact_memo::{ForceMemo, GeometryMemo, key};
use super::scenario::ScenarioError;
use super::suspension::{ElementLoad, MAX_FRICTION_STATES, element_load};
use crate::track::{Irregularity, IrregularitySample, Track, TrackPoint};
use crate::vehicle::{Attach, GRAVITY_M_S2, Model, NDOF, NormalModel};
use crate::wheel_rail::elastic::{RelativePose, solve_wheelset_elastic, static_pose};
use crate::wheel_rail::elastic_table::ElasticTable;
use crate::wheel_rail::kinematics::WheelsetMotion;
use crate::wheel_rail::rigid::{
    ContactModel, ContactScratch, WheelResult, WheelsetLoads, solve_wheelset,
};
use crate::wheel_rail::rigid_table::{ContactTable, DynSample};
use std::cell::{Cell, RefCell};
use std::time::Instant;

mod evaluate;
mod initial_state;

use super::layout::STAGE_SAMPLE_EVERY;
pub use super::layout::{Counters, Layout, RHS_STAGES, RhsFailure};

/// Half the distance between the rail contact lines, for cross-level → roll (m).
pub const HALF_RAIL_BASE_M: f64 = 0.75;

/// Per-wheelset contact geometry of one evaluation (stage 2), used in stage 4.
struct WheelsetGeo {
    /// The table sample at y_rel.
    sol: DynSample,
    /// Vertical and roll accelerations the irregularities impose (m/s², rad/s²).
    zdd: f64,
    rdd: f64,
    /// Lateral velocity and displacement relative to the rails (m/s, m).
    ydot_rel: f64,
    y_rel: f64,
    /// Pose and rates relative to the rails (elastic normal model only).
    rel: RelativePose,
}

/// Per-wheelset detail of one evaluation, kept for recording.
#[derive(Debug, Clone, Copy)]
pub struct WheelsetState {
    /// Lateral displacement relative to the track centre line (m).
    pub y_m: f64,
    /// Yaw relative to the track (rad).
    pub yaw_rad: f64,
    /// Lateral displacement relative to the rails (m), the geometry-table argument.
    pub y_rel_m: f64,
    /// Spin (rad/s).
    pub spin_rad_s: f64,
    /// Kinematics used for the creepages.
    pub motion: WheelsetMotion,
    /// Contact geometry at y_rel.
    pub geometry: DynSample,
    /// Solved wheels (left, right).
    pub wheels: [WheelResult; 2],
    /// The wheels' patches came from the elastic normal model (each its own Hertz patch).
    pub elastic: bool,
    /// Lenoir friction of the (left, right) axlebox, (x, y, z), as transmitted (N); 0 without.
    pub axlebox_friction_n: [[f64; 3]; 2],
    /// Elastic Lenoir force before the safety clamp (N), same layout.
    pub axlebox_friction_elastic_n: [[f64; 3]; 2],
    /// Friction bound μ_L × spring force of the same (N).
    pub axlebox_friction_bound_n: [[f64; 3]; 2],
    /// Yaw of the bogie carrying this wheelset relative to the carbody (rad; None without a
    /// centre bowl): the bodies' yaws relative to their own track points plus the track's
    /// heading change between them (mean curvature × distance).
    pub bogie_yaw_rel_rad: Option<f64>,
    /// The bogie's centre-bowl yaw friction |M|/B (None without a bowl): 1 slides.
    pub bowl_friction_ratio: Option<f64>,
}

/// Half the base of the central differences that give the irregularity rates (m).
const IRREGULARITY_HALF_BASE_M: f64 = 0.5;

/// Most bodies and elements a system takes (stack arrays in the right-hand side).
pub const MAX_BODIES: usize = 16;
/// Most suspension elements.
pub const MAX_ELEMENTS: usize = 32;

/// Track points and irregularity samples at one time.
struct TrackAt {
    /// Time (s) they are for (NaN: none yet).
    t: f64,
    /// Track point under each body.
    body: Vec<TrackPoint>,
    /// Track point of each element not at a body's x.
    element: Vec<Option<TrackPoint>>,
    /// Irregularities under each wheelset at s, s + 0.5 m, s − 0.5 m.
    irregularity: Vec<[IrregularitySample; 3]>,
}

/// A vehicle on a track at a constant speed: the ODE and its scratch.
pub struct System<'a> {
    /// The model.
    pub model: &'a Model,
    /// The track.
    pub track: &'a Track,
    /// Irregularities (None: ideal track).
    pub irregularity: Option<&'a Irregularity>,
    /// Contact table of each wheelset.
    pub tables: &'a [ContactTable],
    /// Elastic contact table of each wheelset (`NormalModel::Elastic`; empty with the rigid one).
    pub elastic_tables: &'a [ElasticTable],
    /// Contact settings.
    pub contact: ContactModel,
    /// Speed (m/s).
    pub speed_mps: f64,
    /// Distance at t = 0 (m).
    pub s0_m: f64,
    /// State layout.
    pub layout: Layout,
    static_wheel_load_n: Vec<f64>,
    /// The wheelsets' height and roll are states loaded by elastic patches (else they follow
    /// the rigid table).
    elastic: bool,
    /// Each wheelset's rigid-table row at Y = 0, the stand-in the elastic model's evaluations
    /// carry instead of a lookup they do not use.
    centre_samples: Vec<DynSample>,
    /// Per element: the body whose longitudinal position equals the element's (its track point
    /// is the body's), else None (looked up per call).
    element_track_body: Vec<Option<usize>>,
    /// Per wheelset: element indices of its (left, right) axlebox.
    axleboxes: Vec<[Option<usize>; 2]>,
    /// Per wheelset: the centre bowl of the bogie its axleboxes hang from — (bowl element, bogie
    /// body, carbody body) — for the record; None without a bowl.
    bowls: Vec<Option<[usize; 3]>>,
    scratch: RefCell<Vec<ContactScratch>>,
    /// Track and irregularity lookups of the last time evaluated (the Newton iterations and the
    /// Jacobian's perturbed evaluations of one step share t).
    at_t: RefCell<TrackAt>,
    /// Per wheelset: contact geometry at its y_rel, irregularity accelerations (z̈, θ̈) and
    /// ẏ_rel and y_rel, filled in stage 2 of each evaluation.
    geo: RefCell<Vec<WheelsetGeo>>,
    jv_scratch: RefCell<(Vec<f64>, Vec<f64>, Vec<f64>)>,
    /// Exact memos of the per-wheelset geometry lookup and wheel–rail forces.
    geometry_memo: RefCell<GeometryMemo>,
    force_memo: RefCell<ForceMemo>,
    /// The current evaluation is the one a Jacobian differences against (see `rhs_pinned`).
    pinned: Cell<bool>,
    /// Every element's loads in the pinned evaluation, and the elements (bit i: element i) a
    /// column group's evaluation takes from it (see `rhs_group`).
    element_memo: RefCell<Vec<ElementLoad>>,
    clean_elements: Cell<u32>,
    /// Per wheelset: the wheel–rail results of the current evaluation (solved in place).
    wheels: RefCell<Vec<[WheelResult; 2]>>,
    rhs_seconds: Cell<f64>,
    /// Seconds per stage (`RHS_STAGES`) summed over the evaluations that time their stages.
    stage_seconds: Cell<[f64; RHS_STAGES]>,
    counters: Cell<Counters>,
    failure: RefCell<Option<RhsFailure>>,
}

impl<'a> System<'a> {
    /// Assembles the system; `tables[w]` is the geometry table of wheelset w, `elastic_tables[w]`
    /// its elastic table (one per wheelset with the elastic normal model, else none).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        model: &'a Model,
        track: &'a Track,
        irregularity: Option<&'a Irregularity>,
        tables: &'a [ContactTable],
        elastic_tables: &'a [ElasticTable],
        contact: ContactModel,
        speed_mps: f64,
        s0_m: f64,
    ) -> Result<Self, ScenarioError> {
        let layout = Layout::of(model);
        let n = model.wheelsets.len();
        let elastic = model.contact.normal_model == NormalModel::Elastic;
        if elastic && elastic_tables.len() != n {
            return Err(ScenarioError::ElasticTables {
                wheelsets: n,
                tables: elastic_tables.len(),
            });
        }
        let static_wheel_load_n = vec![0.5 * model.total_mass_kg() * GRAVITY_M_S2 / n as f64; n];
        let g = model.contact.dynamics_grid;
        let scratch = (0..n)
            .map(|_| ContactScratch::new(g[0], g[1]))
            .collect::<Result<Vec<_>, _>>()?;
        let nstate = layout.n;
        // The two model builders (suspended wheelset: 1 body, 2 elements; Y25: 7 and 10) stay
        // far inside the stack arrays of the right-hand side.
        debug_assert!(model.bodies.len() <= MAX_BODIES && model.elements.len() <= MAX_ELEMENTS);
        let element_track_body = model
            .elements
            .iter()
            .map(|e| model.bodies.iter().position(|b| b.x_m == e.point_m[0]))
            .collect();
        let axleboxes: Vec<[Option<usize>; 2]> = model
            .wheelsets
            .iter()
            .map(|ws| {
                let find = |left: bool| {
                    model.elements.iter().position(|e| {
                        e.b == ws.body
                            && matches!(e.law, crate::vehicle::Law::Y25Axlebox(_))
                            && (e.point_m[1] > 0.0) == left
                    })
                };
                [find(true), find(false)]
            })
            .collect();
        let bowls = axleboxes
            .iter()
            .map(|ab: &[Option<usize>; 2]| {
                let crate::vehicle::Attach::Body(bogie) = model.elements[ab[0]?].a else {
                    return None;
                };
                let ie = model.elements.iter().position(|e| {
                    e.b == bogie && matches!(e.law, crate::vehicle::Law::CentreBowl(_))
                })?;
                match model.elements[ie].a {
                    crate::vehicle::Attach::Body(car) => Some([ie, bogie, car]),
                    crate::vehicle::Attach::Ground => None,
                }
            })
            .collect();
        Ok(Self {
            model,
            track,
            irregularity,
            tables,
            elastic_tables,
            contact,
            speed_mps,
            s0_m,
            layout,
            static_wheel_load_n,
            elastic,
            centre_samples: tables.iter().map(|t| t.lookup(0.0)).collect(),
            element_track_body,
            axleboxes,
            bowls,
            scratch: RefCell::new(scratch),
            at_t: RefCell::new(TrackAt {
                t: f64::NAN,
                body: Vec::with_capacity(model.bodies.len()),
                element: Vec::with_capacity(model.elements.len()),
                irregularity: Vec::with_capacity(n),
            }),
            geo: RefCell::new(Vec::with_capacity(n)),
            jv_scratch: RefCell::new((vec![0.0; nstate], vec![0.0; nstate], vec![0.0; nstate])),
            geometry_memo: RefCell::new(GeometryMemo::new(n)),
            force_memo: RefCell::new(ForceMemo::new(n)),
            pinned: Cell::new(false),
            element_memo: RefCell::new(vec![ElementLoad::default(); model.elements.len()]),
            clean_elements: Cell::new(0),
            wheels: RefCell::new(vec![[WheelResult::empty(); 2]; n]),
            rhs_seconds: Cell::new(0.0),
            stage_seconds: Cell::new([0.0; RHS_STAGES]),
            counters: Cell::new(Counters::default()),
            failure: RefCell::new(None),
        })
    }

    /// Flange angle (rad) of wheel `side` (0 left, 1 right) of wheelset `w`: the steepest contact
    /// angle in its contact table.
    pub fn flange_angle_rad(&self, w: usize, side: usize) -> f64 {
        self.tables[w].max_contact_angle_rad(side)
    }

    /// State indices of the wheelsets' height and roll when the elastic contact loads them
    /// (their tolerance is the contact's, see `simulate::DEFAULT_ATOL_CONTACT`); empty with the
    /// rigid normal model, where they are not states.
    pub fn contact_position_states(&self) -> Vec<usize> {
        if !self.elastic {
            return Vec::new();
        }
        self.model
            .wheelsets
            .iter()
            .flat_map(|ws| [self.layout.pos[ws.body][1], self.layout.pos[ws.body][2]])
            .flatten()
            .collect()
    }

    /// Counters so far.
    pub fn counters(&self) -> Counters {
        self.counters.get()
    }

    /// The first failure recorded since the last call (and clears it).
    pub fn take_failure(&self) -> Option<RhsFailure> {
        self.failure.borrow_mut().take()
    }

    fn fail(&self, f: RhsFailure) {
        let mut slot = self.failure.borrow_mut();
        if slot.is_none() {
            *slot = Some(f);
        }
    }

    /// Distance along the track at time t (m).
    pub fn s_at(&self, t: f64) -> f64 {
        self.s0_m + self.speed_mps * t
    }

    fn irregularity_at(&self, s: f64) -> IrregularitySample {
        self.irregularity.map_or(
            IrregularitySample {
                lateral_m: 0.0,
                vertical_m: 0.0,
                crosslevel_m: 0.0,
                gauge_m: 0.0,
            },
            |i| i.at(s),
        )
    }

    /// Refreshes the track and irregularity lookups for time t (no-op if they are for t).
    fn refresh_track(&self, t: f64) {
        let mut at = self.at_t.borrow_mut();
        if at.t == t {
            return;
        }
        let m = self.model;
        let s = self.s_at(t);
        at.t = t;
        at.body.clear();
        at.body
            .extend(m.bodies.iter().map(|b| self.track.at(s + b.x_m)));
        at.element.clear();
        at.element.extend(
            m.elements
                .iter()
                .zip(&self.element_track_body)
                .map(|(e, tb)| tb.is_none().then(|| self.track.at(s + e.point_m[0]))),
        );
        at.irregularity.clear();
        // Irregularity rates by central differences over ±0.5 m (see `evaluate`).
        let ds = IRREGULARITY_HALF_BASE_M;
        at.irregularity.extend(m.wheelsets.iter().map(|ws| {
            let sb = s + m.bodies[ws.body].x_m;
            [
                self.irregularity_at(sb),
                self.irregularity_at(sb + ds),
                self.irregularity_at(sb - ds),
            ]
        }));
    }

    /// f(t, x) into dx.
    pub fn rhs(&self, x: &[f64], t: f64, dx: &mut [f64]) {
        let t0 = Instant::now();
        self.evaluate(x, t, dx, None);
        self.rhs_seconds
            .set(self.rhs_seconds.get() + t0.elapsed().as_secs_f64());
    }

    /// Seconds spent in [`Self::rhs`] and [`Self::rhs_pinned`] (the integrator's evaluations;
    /// recording's [`Self::detail`] not included).
    pub fn rhs_seconds(&self) -> f64 {
        self.rhs_seconds.get()
    }

    /// The share of each stage ([`RHS_STAGES`]) in the integrator's evaluations' time,
    /// measured on every 16th evaluation (recording's not included; zeros before any was timed).
    pub fn rhs_stage_shares(&self) -> [f64; RHS_STAGES] {
        let s = self.stage_seconds.get();
        let total: f64 = s.iter().sum();
        if total > 0.0 {
            s.map(|x| x / total)
        } else {
            [0.0; RHS_STAGES]
        }
    }

    /// ẋ = f(t, x) for the point a Jacobian is differenced about: its per-wheelset contact is
    /// kept in the memo's pinned entries, so every column group that leaves a wheelset's
    /// contact arguments unchanged reuses it (`contact_memo`). Same result as [`Self::rhs`].
    pub fn rhs_pinned(&self, x: &[f64], t: f64, dx: &mut [f64]) {
        self.pinned.set(true);
        self.rhs(x, t, dx);
        self.pinned.set(false);
    }

    /// ẋ = f(t, x) for a column group of the Jacobian: the elements of `clean` (bit i: element
    /// i; elements ≥ 32 are always evaluated) reach none of the group's perturbed states, so their
    /// loads are taken from the pinned evaluation at the base point — computed from bitwise the
    /// same inputs, so the same result as [`Self::rhs`] (as with the contact memo). Must follow a
    /// [`Self::rhs_pinned`] at the same t, and the clean elements' states must be those of its x.
    pub fn rhs_group(&self, x: &[f64], t: f64, dx: &mut [f64], clean: u32) {
        self.clean_elements.set(clean);
        self.rhs(x, t, dx);
        self.clean_elements.set(0);
    }

    /// Finite-difference Jacobian–vector product J·v ≈ (f(x + h v) − f(x)) / h.
    pub fn jv(&self, x: &[f64], t: f64, v: &[f64], jv: &mut [f64]) {
        let mut s = self.jv_scratch.borrow_mut();
        let (xp, f0, f1) = &mut *s;
        let vmax = v.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        if vmax == 0.0 {
            jv.iter_mut().for_each(|j| *j = 0.0);
            return;
        }
        let xmax = x.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        let h = 1e-7 * (1e-3 + xmax) / vmax;
        for i in 0..x.len() {
            xp[i] = x[i] + h * v[i];
        }
        self.evaluate(x, t, f0, None);
        self.evaluate(xp, t, f1, None);
        for i in 0..x.len() {
            jv[i] = (f1[i] - f0[i]) / h;
        }
    }
}

/// Roll of the rails from the cross-level irregularity (rad): cross-level is the right rail's
/// height minus the left's, so it rolls the wheelset negatively.
fn crosslevel_roll(i: &IrregularitySample) -> f64 {
    -i.crosslevel_m / (2.0 * HALF_RAIL_BASE_M)
}

/// Adds force f and moment `mo` (element frame ≈ body frame) applied at `point` to body b,
/// with `sign` (+1 on B, −1 on A).
#[allow(clippy::too_many_arguments)]
fn apply(
    gf: &mut [[f64; NDOF]],
    m: &Model,
    b: usize,
    point: [f64; 3],
    f: [f64; 3],
    mo: [f64; 3],
    sign: f64,
) {
    let body = &m.bodies[b];
    let d = [point[0] - body.x_m, point[1], point[2] - body.height_m];
    let fs = [sign * f[0], sign * f[1], sign * f[2]];
    let r = crate::wheel_rail::kinematics::cross(d, fs);
    gf[b][0] += fs[1];
    gf[b][1] += fs[2];
    gf[b][2] += r[0] + sign * mo[0];
    gf[b][3] += r[1] + sign * mo[1];
    gf[b][4] += r[2] + sign * mo[2];
}
