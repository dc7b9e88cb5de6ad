//! Wheel–rail forces of one wheelset: normal loads from the wheelset's vertical and roll
//! equilibrium on the rigid contact geometry, load sharing between tread and flange points by
//! Hertzian approach, and the creep forces of the selected tangential model.
//!
//! Vertical and roll positions of a wheelset follow the rigid geometry, so the normal loads are
//! constraint forces: with contact forces F_j = N_j n_j + T_xj e1_j + T_yj e2_j at r_j,
//! `Σ F_z + F_z,ext = m z̈` and `Σ (r × F)_x + M_x,ext = I_x θ̈` give the two wheel loads N_L, N_R
//! (a 2×2 linear system). Creep forces depend on N, so the system is solved once without them,
//! the creep forces are computed with those loads, and the system is solved again with them; the
//! creep forces are then scaled by N_final/N_first (exact in saturation and for the linear theory's
//! N^{2/3} growth to within the small load change). Two points on one wheel (tread + flange) share
//! its load elastically: both points see the same approach Δ of the wheel, N_j = K_j (Δ − g_j)^{3/2}
//! with the Hertz constants K_j and the rigid gaps g_j from the geometry table.
//!
//! Wheel lift: the wheel–rail contact is unilateral (N ≥ 0). Where the 2×2 solve asks a wheel
//! for a negative load, that wheel is lifted: N = 0, no creep forces, and the other wheel carries
//! the vertical balance alone (`N_o = b_z / n_z,o`). The roll balance is then not met: the rigid
//! geometry fixes the roll as a function of Y, so the unbalanced moment (which in reality tips
//! the wheelset about the loaded contact) is not integrated — acceptable for a brief unloading,
//! which is why the run stops only on a lift sustained over a distance (see `simulate`). Both
//! wheels lifted (net upward load) is a failure at once.

// Index loops over fixed-size coordinate arrays read clearer than zipped iterators here.
#![allow(clippy::needless_range_loop)]

use super::creep_table::CreepTable;
use super::kinematics::{ContactAxes, Creep, Wheel, WheelsetMotion, axes, creepages, cross};
use super::rigid_table::{DynSample, DynWheel};
use crate::contact::{FastsimWorkspace, Forces, HertzPatch, Material, TangentialModel};
use crate::geometry::ContactPoint;
use std::sync::Arc;

/// Settings of the contact evaluation.
#[derive(Debug, Clone)]
pub struct ContactModel {
    /// Material.
    pub material: Material,
    /// Friction coefficient.
    pub mu: f64,
    /// Tangential model.
    pub model: TangentialModel,
    /// FASTSIM tabulated on the dynamics grid, used in place of direct FASTSIM when present
    /// (`None`: FASTSIM runs directly on every evaluation).
    pub table: Option<Arc<CreepTable>>,
}

impl ContactModel {
    /// Contact settings; with FASTSIM, its table on the `grid` (shared within the process).
    pub fn new(
        material: Material,
        mu: f64,
        model: TangentialModel,
        grid: [usize; 2],
    ) -> Result<Self, crate::contact::ContactError> {
        let table = match model {
            TangentialModel::Fastsim => Some(CreepTable::shared(&material, grid[0], grid[1])?),
            _ => None,
        };
        Ok(Self {
            material,
            mu,
            model,
            table,
        })
    }
}

/// External loads on a wheelset (everything except the wheel–rail forces), track frame.
#[derive(Debug, Clone, Copy, Default)]
pub struct WheelsetLoads {
    /// Vertical force (N), positive up (gravity and carried loads are negative).
    pub fz_n: f64,
    /// Roll moment about the wheelset centre (N·m).
    pub mx_nm: f64,
    /// Mass × vertical acceleration imposed by the rails (N).
    pub inertia_z_n: f64,
    /// Roll inertia × roll acceleration imposed by the rails (N·m).
    pub inertia_roll_nm: f64,
}

/// One solved contact point.
#[derive(Debug, Clone, Copy)]
pub struct PointResult {
    /// Geometry of the point.
    pub geometry: ContactPoint,
    /// Axes in the track frame.
    pub axes: ContactAxes,
    /// Creepages.
    pub creep: Creep,
    /// Normal load (N).
    pub normal_n: f64,
    /// Creep forces on the wheel in contact axes.
    pub forces: Forces,
    /// Hertz patch.
    pub patch: HertzPatch,
}

/// Most loaded points of one wheel (the rigid model uses two, the elastic one up to
/// `elastic_table::MAX_PATCHES`).
pub const MAX_POINTS: usize = 8;

/// The solved contacts of one wheel (up to `MAX_POINTS` points).
#[derive(Debug, Clone, Copy)]
pub struct WheelResult {
    /// Number of loaded points.
    pub n: usize,
    /// The points (main first).
    pub points: [Option<PointResult>; MAX_POINTS],
    /// Total wheel force on the wheelset in the track frame (N).
    pub force_n: [f64; 3],
    /// Total moment about the wheelset centre (N·m).
    pub moment_nm: [f64; 3],
    /// Spin torque about the axle (N·m).
    pub axle_torque_nm: f64,
    /// Lateral (Y) and vertical (Q) force of the wheel on the rail, track frame (N).
    pub y_n: f64,
    /// Vertical wheel load Q (N).
    pub q_n: f64,
    /// The wheel is lifted (its load from the vertical/roll balance would be negative; Q = 0).
    pub lifted: bool,
}

/// Why a contact evaluation failed.
#[derive(Debug, Clone, PartialEq)]
pub enum ContactFailure {
    /// A wheel lost contact (negative normal load).
    WheelLift(Wheel, f64),
    /// The contact patch could not be solved.
    Patch(Wheel, String),
    /// The wheel left the elastic contact table at lateral displacement Y (m): beyond its
    /// flange tip or its rail's field side.
    OffRail(Wheel, f64),
}

/// Reusable scratch of one wheelset's contact evaluation (no allocation per call).
#[derive(Debug)]
pub struct ContactScratch {
    /// FASTSIM workspace.
    pub fastsim: FastsimWorkspace,
    /// The elastic model's minima and placed patches of the wheel being solved.
    pub place: super::elastic::PlaceScratch,
}

impl ContactScratch {
    /// Scratch with a FASTSIM workspace of `nx` × `ny` elements.
    pub fn new(nx: usize, ny: usize) -> Result<Self, crate::contact::ContactError> {
        Ok(Self {
            fastsim: FastsimWorkspace::new(nx, ny)?,
            place: Default::default(),
        })
    }
}

/// Load fractions of the (up to two) points of a wheel carrying `load_n` in total.
fn load_shares(w: &DynWheel, load_n: f64) -> [f64; 2] {
    if w.n < 2 {
        return [1.0, 0.0];
    }
    let p: [_; 2] = std::array::from_fn(|j| w.points[j].expect("two points"));
    hertz_load_shares(
        [p[0].hertz_constant(), p[1].hertz_constant()],
        [p[0].geometry.gap_m, p[1].geometry.gap_m],
        load_n,
    )
}

/// Load fractions of two points with Hertz constants `k` (N = K δ^{3/2}) and rigid gaps `gaps`
/// (m) carrying `load_n` together: both see the same approach Δ of the wheel,
/// N_j = K_j (Δ − g_j)^{3/2}. f(Δ) = Σ N_j − N is convex and increasing, so Newton's method
/// started right of the root (at the approach at which the nearer point alone carries
/// everything) decreases monotonically onto it; it stops when the step no longer changes Δ
/// (typically 4–8 iterations), safeguarded by bisection toward the smaller gap.
pub fn hertz_load_shares(k: [f64; 2], gaps: [f64; 2], load_n: f64) -> [f64; 2] {
    if load_n <= 0.0 {
        return [1.0, 0.0];
    }
    let g = [gaps[0].max(0.0), gaps[1].max(0.0)];
    let pow15 = |x: f64| x * x.sqrt();
    let (gmin, kmin) = if g[0] <= g[1] {
        (g[0], k[0])
    } else {
        (g[1], k[1])
    };
    let lo = gmin;
    let mut d = gmin + (load_n / kmin).cbrt().powi(2);
    for _ in 0..60 {
        let (mut f, mut df) = (-load_n, 0.0);
        for j in 0..2 {
            let e = (d - g[j]).max(0.0);
            let r = e.sqrt();
            f += k[j] * e * r;
            df += 1.5 * k[j] * r;
        }
        let next = d - f / df.max(1e-300);
        let next = if next > lo { next } else { 0.5 * (lo + d) };
        let done = (d - next).abs() <= 1e-14 * (d - lo).abs();
        d = next;
        if done {
            break;
        }
    }
    let n: [f64; 2] = std::array::from_fn(|j| k[j] * pow15((d - g[j]).max(0.0)));
    let s = n[0] + n[1];
    if s > 0.0 {
        [n[0] / s, n[1] / s]
    } else {
        [1.0, 0.0]
    }
}

/// Solves the normal loads and creep forces of both wheels of a wheelset into `out` (written
/// in place: the two results are ~1.4 kB, and the right-hand side asks for them at every
/// evaluation). On an error `out` is unspecified.
#[allow(clippy::too_many_arguments)]
pub fn solve_wheelset(
    sol: &DynSample,
    wheelset_y_m: f64,
    motion: &WheelsetMotion,
    loads: &WheelsetLoads,
    static_wheel_load_n: f64,
    cm: &ContactModel,
    scratch: &mut ContactScratch,
    out: &mut [WheelResult; 2],
) -> Result<(), ContactFailure> {
    let sides = [
        (Wheel::Left, &sol.wheels[0]),
        (Wheel::Right, &sol.wheels[1]),
    ];
    // Axes of each point.
    let mut ax = [[None::<ContactAxes>; 2]; 2];
    for (i, (wheel, wc)) in sides.iter().enumerate() {
        for (j, p) in wc.points.iter().enumerate() {
            if let Some(p) = p {
                let g = &p.geometry;
                ax[i][j] = Some(axes(
                    *wheel,
                    g.contact_angle_rad,
                    g.y_track_m - wheelset_y_m,
                    g.rolling_radius_m,
                    motion.yaw_rad,
                ));
            }
        }
    }
    // Per unit wheel load: vertical force and roll moment of the normal forces.
    let unit = |i: usize, shares: [f64; 2]| {
        let (mut fz, mut mx) = (0.0, 0.0);
        for (j, a) in ax[i].iter().enumerate() {
            if let Some(a) = a {
                fz += shares[j] * a.n[2];
                mx += shares[j] * cross(a.r, a.n)[0];
            }
        }
        (fz, mx)
    };
    // The 2×2 vertical/roll solve with the unilateral condition N ≥ 0 (module doc): a wheel
    // whose load would be negative is lifted and the other one meets the vertical balance alone.
    // `lifted`: a wheel already lifted in the first pass stays lifted in the second.
    let solve2 = |shares: [[f64; 2]; 2], t_fz: f64, t_mx: f64, lifted: Option<usize>| {
        let (a11, a21) = unit(0, shares[0]);
        let (a12, a22) = unit(1, shares[1]);
        let b1 = loads.inertia_z_n - loads.fz_n - t_fz;
        let b2 = loads.inertia_roll_nm - loads.mx_nm - t_mx;
        let det = a11 * a22 - a12 * a21;
        let n = [(b1 * a22 - a12 * b2) / det, (a11 * b2 - a21 * b1) / det];
        if lifted.is_none() && n[0] > 0.0 && n[1] > 0.0 {
            return Ok(n);
        }
        let lift = lifted.unwrap_or(if n[0] <= n[1] { 0 } else { 1 });
        let n_other = b1 / [a12, a11][lift];
        if n_other > 0.0 {
            let mut out = [0.0; 2];
            out[1 - lift] = n_other;
            Ok(out)
        } else {
            Err(ContactFailure::WheelLift(sides[lift].0, n[lift]))
        }
    };
    let mut shares = [
        load_shares(sides[0].1, static_wheel_load_n),
        load_shares(sides[1].1, static_wheel_load_n),
    ];
    let n_first = solve2(shares, 0.0, 0.0, None)?;
    shares = [
        load_shares(sides[0].1, n_first[0]),
        load_shares(sides[1].1, n_first[1]),
    ];
    let n_first = solve2(shares, 0.0, 0.0, None)?;
    let lifted_first = (0..2).find(|&i| n_first[i] <= 0.0);
    // Creep forces with the first loads.
    let mut res: [[Option<PointResult>; 2]; 2] = [[None; 2]; 2];
    let (mut t_fz, mut t_mx) = (0.0, 0.0);
    for (i, (wheel, wc)) in sides.iter().enumerate() {
        if n_first[i] <= 0.0 {
            continue; // lifted: no contact forces
        }
        for (j, p) in wc.points.iter().enumerate() {
            let Some(p) = p else { continue };
            let nj = n_first[i] * shares[i][j];
            if nj <= 0.0 {
                continue;
            }
            let a = ax[i][j].expect("axes set for every point");
            let creep = creepages(motion, &a);
            let patch = p.patch(nj);
            let c = crate::contact::Creepages {
                xi: creep.xi,
                eta: creep.eta,
                phi_per_m: creep.phi_per_m,
            };
            let forces = match &cm.table {
                Some(t) => t.forces(&patch, &c, cm.mu, &cm.material),
                None => cm
                    .model
                    .forces_at_speed(
                        &patch,
                        &c,
                        cm.mu,
                        &cm.material,
                        &mut scratch.fastsim,
                        motion.speed_mps,
                    )
                    .map_err(|e| ContactFailure::Patch(*wheel, e.to_string()))?,
            };
            let t = tangential_vector(&a, &forces);
            t_fz += t[2];
            t_mx += cross(a.r, t)[0] + forces.mz_nm * a.n[0];
            res[i][j] = Some(PointResult {
                geometry: p.geometry,
                axes: a,
                creep,
                normal_n: nj,
                forces,
                patch,
            });
        }
    }
    let n_final = solve2(shares, t_fz, t_mx, lifted_first)?;
    for w in out.iter_mut() {
        w.reset();
    }
    for (i, (wheel, _)) in sides.iter().enumerate() {
        let w = &mut out[i];
        // A wheel lifted in either pass carries nothing in this evaluation.
        if n_first[i] <= 0.0 || n_final[i] <= 0.0 {
            w.lifted = true;
            continue;
        }
        let scale = n_final[i] / n_first[i];
        for j in 0..2 {
            if let Some(mut r) = res[i][j] {
                r.normal_n *= scale;
                r.forces = Forces {
                    fx_n: r.forces.fx_n * scale,
                    fy_n: r.forces.fy_n * scale,
                    mz_nm: r.forces.mz_nm * scale,
                };
                let t = tangential_vector(&r.axes, &r.forces);
                let f = [
                    r.normal_n * r.axes.n[0] + t[0],
                    r.normal_n * r.axes.n[1] + t[1],
                    r.normal_n * r.axes.n[2] + t[2],
                ];
                let m = cross(r.axes.r, f);
                for k in 0..3 {
                    w.force_n[k] += f[k];
                    w.moment_nm[k] += m[k] + r.forces.mz_nm * r.axes.n[k];
                }
                w.axle_torque_nm += -r.geometry.rolling_radius_m * r.forces.fx_n;
                w.points[w.n] = Some(r);
                w.n += 1;
            }
        }
        // Y and Q act on the rail: opposite to the forces on the wheel. Y is signed toward
        // the field side of this wheel's rail (flange pressing outward is positive).
        let outward = if *wheel == Wheel::Left { 1.0 } else { -1.0 };
        w.y_n = -w.force_n[1] * outward;
        w.q_n = w.force_n[2];
    }
    Ok(())
}

impl WheelResult {
    /// A wheel without contact points or forces.
    pub fn empty() -> Self {
        Self {
            n: 0,
            points: [None; MAX_POINTS],
            force_n: [0.0; 3],
            moment_nm: [0.0; 3],
            axle_torque_nm: 0.0,
            y_n: 0.0,
            q_n: 0.0,
            lifted: false,
        }
    }

    /// Makes this [`Self::empty`].
    fn reset(&mut self) {
        *self = Self::empty();
    }

    /// Makes this equal to [`Self::empty`] without rewriting the unused points (the elastic
    /// right-hand side's form: a whole `empty()` is 2 kB written per wheel and evaluation).
    pub fn clear(&mut self) {
        for p in &mut self.points {
            if p.is_some() {
                *p = None;
            }
        }
        self.n = 0;
        self.force_n = [0.0; 3];
        self.moment_nm = [0.0; 3];
        self.axle_torque_nm = 0.0;
        self.y_n = 0.0;
        self.q_n = 0.0;
        self.lifted = false;
    }
}

fn tangential_vector(a: &ContactAxes, f: &Forces) -> [f64; 3] {
    std::array::from_fn(|k| f.fx_n * a.e1[k] + f.fy_n * a.e2[k])
}

#[cfg(test)]
mod tests {
    use super::hertz_load_shares;

    /// Equal points with equal gaps share equally (symmetry, exact).
    #[test]
    fn equal_points_share_equally() {
        let s = hertz_load_shares([1e10, 1e10], [0.0, 0.0], 80e3);
        assert!((s[0] - 0.5).abs() < 1e-14 && (s[1] - 0.5).abs() < 1e-14);
    }

    /// A second point whose gap exceeds the first point's approach under the whole load stays
    /// unloaded: N = K δ^{3/2} → δ = (N/K)^{2/3} = 8.6e-5 m for 80 kN, K = 1e11.
    #[test]
    fn distant_second_point_carries_nothing() {
        let s = hertz_load_shares([1e11, 1e11], [0.0, 1e-4], 80e3);
        assert_eq!(s, [1.0, 0.0]);
    }

    /// The shares satisfy the common-approach condition: with Δ recovered from point 1,
    /// K1 Δ^{3/2} + K2 (Δ − g2)^{3/2} = N to 1e-12 relative (the Newton iteration runs to
    /// rounding).
    #[test]
    fn shares_have_a_common_approach() {
        let (k, g, n) = ([1.3e11, 0.7e11], [0.0, 2e-5], 95e3);
        let s = hertz_load_shares(k, g, n);
        let d = (s[0] * n / k[0]).powf(2.0 / 3.0);
        let total = k[0] * d.powf(1.5) + k[1] * (d - g[1]).max(0.0).powf(1.5);
        assert!((total - n).abs() < 1e-12 * n, "{total} vs {n}");
        assert!(s[1] > 0.05 && (s[0] + s[1] - 1.0).abs() < 1e-15);
    }
}
