//! Elastic multi-point wheel–rail forces of one wheelset (SPEC §6): the wheelset's height z and
//! roll θ are states; every local minimum of each wheel's undeformed gap that interpenetrates the
//! rail is a patch with its own normal load from its penetration.
//!
//! Placement (`geometry::minima`): for wheel side s (+1 left, −1 right) with side-frame
//! displacement `Y_s = s·Y` and roll `θ_s = s·θ`, the table is read at
//! `Y_eff = Y_s + o_w (cos θ_s − 1) + r0 sin θ_s` and minimum k sits at the vertical gap
//! `g_k = z + z_ref + P(θ_s) + H_k(Y_eff) + b_k θ_s`, `P = o_w sin θ_s + r0 (1 − cos θ_s)`.
//! Its rail point moves by `Δu = −ζ_k θ_s` (ζ_k the wheel profile height there), which turns the
//! contact angle to `atan(z_r' + z_r''·Δu)`.
//!
//! Normal problem: the approach along the normal is `δ_k = −g_k cos γ_k` and the load Hertz's
//! with Hunt & Crossley's (1975) damping, `N_k = K_k δ_k^{3/2} (1 + α δ̇_k)⁺`, K_k from the
//! minimum's curvatures (`N = K δ^{3/2}`, Johnson 1985 §4.2). The load and its slope vanish at
//! δ = 0, so a patch appears and vanishes without a jump (C¹ in the states). α = 5 s/m damps the
//! wheelset's vertical mode on the contact stiffness (1.5 N/δ ≈ 1.5 GN/m at 100 kN) by ≈ 17 %.
//!
//! Tangential problem and totals as in the rigid model: creepages from the wheelset kinematics at
//! each patch, the creep forces of the selected model with the patch's Hertz ellipse, forces and
//! moments summed about the wheelset centre. No wheel lift special case: a wheel whose minima
//! all have g > 0 carries nothing.

// Index loops over fixed-size coordinate arrays read clearer than zipped iterators here.
#![allow(clippy::needless_range_loop)]

use super::elastic_table::{
    CH_H, CH_RADIUS, CH_RAIL_CURV, CH_SLOPE, CH_TILT, CH_U, CH_WHEEL_CURV, CH_Y_RAIL, CH_Y_WHEEL,
    ElasticTable, TableMinimum, TableWheel,
};
use super::kinematics::{Wheel, WheelsetMotion, axes, creepages, cross};
use super::rigid::{
    ContactFailure, ContactModel, ContactScratch, MAX_POINTS, PointResult, WheelResult,
};
use crate::contact::Creepages;

/// Floor of the transverse curvature sum k_w + k_r (1/m) in the second-order tilt term: a relative
/// radius of 0.5 m at most, so a conformal minimum sinks by at most 25 µm at 10 mrad of roll.
const MIN_CURVATURE_SUM_PER_M: f64 = 2.0;

/// Hunt–Crossley damping coefficient α (s/m) of the normal load (module doc).
pub const CONTACT_DAMPING_S_PER_M: f64 = 5.0;

/// Position and velocity of a wheelset relative to its rails.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RelativePose {
    /// Lateral displacement Y (m).
    pub y_m: f64,
    /// Vertical position relative to the rigidly supported centred wheelset (m).
    pub z_m: f64,
    /// Roll θ (rad, positive raises the left wheel).
    pub roll_rad: f64,
    /// Ẏ (m/s).
    pub y_rate_mps: f64,
    /// ż (m/s).
    pub z_rate_mps: f64,
    /// θ̇ (rad/s).
    pub roll_rate_rad_s: f64,
}

/// One patch placed at the wheelset's pose, before its load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlacedPatch {
    /// The table's minimum.
    pub minimum: TableMinimum,
    /// Vertical gap g (m), negative when interpenetrating.
    pub gap_m: f64,
    /// ġ (m/s).
    pub gap_rate_mps: f64,
    /// Contact angle in the track frame (rad, positive pushing the wheel toward the centre).
    pub contact_angle_rad: f64,
    /// Lateral arm of the point from the wheelset centre, track frame (m).
    pub arm_m: f64,
    /// Side-frame position of the point on the rail (m).
    pub u_m: f64,
}

impl PlacedPatch {
    /// Normal approach δ (m, ≥ 0).
    pub fn approach_m(&self) -> f64 {
        (-self.gap_m * self.contact_angle_rad.cos()).max(0.0)
    }

    /// Normal load N = K δ^{3/2} (1 + α δ̇)⁺ (N).
    pub fn normal_n(&self) -> f64 {
        let c = self.contact_angle_rad.cos();
        let d = (-self.gap_m * c).max(0.0);
        if d == 0.0 {
            return 0.0;
        }
        let d_rate = -self.gap_rate_mps * c;
        self.minimum.hertz_constant()
            * d
            * d.sqrt()
            * (1.0 + CONTACT_DAMPING_S_PER_M * d_rate).max(0.0)
    }
}

/// The patches of wheel `side` (0 left, 1 right) at `pose`: every minimum of the table placed at
/// the wheelset's height and roll (module doc), loaded or not. `None` when the wheel has left
/// the table (beyond its flange or field side).
pub fn place(
    table: &ElasticTable,
    side: usize,
    pose: &RelativePose,
) -> Option<([PlacedPatch; MAX_POINTS], usize)> {
    let mut scratch = PlaceScratch::default();
    let n = place_into(table, side, pose, &mut scratch)?;
    Some((scratch.placed, n))
}

/// Reusable storage of [`place_into`]: the table's minima and the placed patches of one wheel.
#[derive(Debug, Clone, Copy)]
pub struct PlaceScratch {
    /// The table's minima at the wheel's position.
    pub minima: TableWheel,
    /// The placed patches (the first `n` that [`place_into`] returns are valid).
    pub placed: [PlacedPatch; MAX_POINTS],
}

impl Default for PlaceScratch {
    fn default() -> Self {
        let minimum = TableMinimum::ZERO;
        Self {
            minima: TableWheel {
                n: 0,
                minima: [minimum; super::elastic_table::MAX_PATCHES],
            },
            placed: [PlacedPatch {
                minimum,
                gap_m: f64::INFINITY,
                gap_rate_mps: 0.0,
                contact_angle_rad: 0.0,
                arm_m: 0.0,
                u_m: 0.0,
            }; MAX_POINTS],
        }
    }
}

/// [`place`] into `scratch` (the right-hand side's form: nothing copied or cleared per call);
/// returns the number of patches, `scratch.placed[..n]`.
pub fn place_into(
    table: &ElasticTable,
    side: usize,
    pose: &RelativePose,
    scratch: &mut PlaceScratch,
) -> Option<usize> {
    let s = if side == 0 { 1.0 } else { -1.0 };
    let ow = table.wheel_offset_m[side];
    let r0 = table.nominal_radius_m;
    let th = s * pose.roll_rad;
    let th_rate = s * pose.roll_rate_rad_s;
    let (sn, c) = th.sin_cos();
    let y_eff = s * pose.y_m + ow * (c - 1.0) + r0 * sn;
    let y_eff_rate = s * pose.y_rate_mps + (-ow * sn + r0 * c) * th_rate;
    let p = ow * sn + r0 * (1.0 - c);
    let p_rate = (ow * c + r0 * sn) * th_rate;
    if !table.lookup_into(side, y_eff, &mut scratch.minima) {
        return None;
    }
    let w = &scratch.minima;
    let out = &mut scratch.placed;
    let n = w.n.min(MAX_POINTS);
    for k in 0..n {
        let m = w.minima[k];
        let ch = &m.ch;
        let zeta = r0 - ch[CH_RADIUS];
        // Second order in the tilt: the minimum slides along the profile by θ b'/H'' and sinks by
        // ½ θ² b'²/H'' (b' = db/dy_p ≈ 1 + z_r'², H'' = (1 + z_r'²)^{3/2} (k_w + k_r)), with the
        // curvature sum floored at MIN_CURVATURE_SUM_PER_M where the profiles are conformal.
        let slope = ch[CH_SLOPE];
        let q = 1.0 + slope * slope;
        let k_sum = (ch[CH_WHEEL_CURV] + ch[CH_RAIL_CURV]).max(MIN_CURVATURE_SUM_PER_M);
        let c2 = q.sqrt() / k_sum;
        let gap = pose.z_m + table.z_ref_m + p + ch[CH_H] + ch[CH_TILT] * th - 0.5 * c2 * th * th;
        let gap_rate = pose.z_rate_mps + p_rate + m.dh_dy * y_eff_rate + ch[CH_TILT] * th_rate
            - c2 * th * th_rate;
        let d2 = -ch[CH_RAIL_CURV] * (1.0 + slope * slope).powf(1.5);
        let du = -zeta * th;
        let eta = ow + ch[CH_Y_WHEEL];
        out[k] = PlacedPatch {
            minimum: m,
            gap_m: gap,
            gap_rate_mps: gap_rate,
            contact_angle_rad: (slope + d2 * du).atan(),
            arm_m: s * (eta * c - (zeta - r0) * sn),
            u_m: ch[CH_U] + du,
        };
    }
    Some(n)
}

/// Solves the normal loads and creep forces of both wheels of a wheelset at `pose` into `out`
/// (in place, no allocation). A wheel beyond the table is an error.
pub fn solve_wheelset_elastic(
    table: &ElasticTable,
    pose: &RelativePose,
    motion: &WheelsetMotion,
    cm: &ContactModel,
    scratch: &mut ContactScratch,
    out: &mut [WheelResult; 2],
) -> Result<(), ContactFailure> {
    for (i, wheel) in [Wheel::Left, Wheel::Right].into_iter().enumerate() {
        let w = &mut out[i];
        w.clear();
        let Some(n) = place_into(table, i, pose, &mut scratch.place) else {
            return Err(ContactFailure::OffRail(wheel, pose.y_m));
        };
        for pp in &scratch.place.placed[..n] {
            let normal_n = pp.normal_n();
            if normal_n <= 0.0 {
                continue;
            }
            let a = axes(
                wheel,
                pp.contact_angle_rad,
                pp.arm_m,
                pp.minimum.ch[CH_RADIUS],
                motion.yaw_rad,
            );
            let creep = creepages(motion, &a);
            let patch = pp.minimum.patch(normal_n);
            let c = Creepages {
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
                    .map_err(|e| ContactFailure::Patch(wheel, e.to_string()))?,
            };
            let t: [f64; 3] =
                std::array::from_fn(|k| forces.fx_n * a.e1[k] + forces.fy_n * a.e2[k]);
            let f: [f64; 3] = std::array::from_fn(|k| normal_n * a.n[k] + t[k]);
            let m = cross(a.r, f);
            for k in 0..3 {
                w.force_n[k] += f[k];
                w.moment_nm[k] += m[k] + forces.mz_nm * a.n[k];
            }
            w.axle_torque_nm += -pp.minimum.ch[CH_RADIUS] * forces.fx_n;
            w.points[w.n] = Some(PointResult {
                geometry: crate::geometry::ContactPoint {
                    y_wheel_m: pp.minimum.ch[CH_Y_WHEEL],
                    y_rail_m: pp.minimum.ch[CH_Y_RAIL],
                    y_track_m: if i == 0 { pp.u_m } else { -pp.u_m },
                    rolling_radius_m: pp.minimum.ch[CH_RADIUS],
                    contact_angle_rad: pp.contact_angle_rad,
                    wheel_transverse_radius_m: radius(pp.minimum.ch[CH_WHEEL_CURV]),
                    rail_transverse_radius_m: radius(pp.minimum.ch[CH_RAIL_CURV]),
                    gap_m: pp.gap_m,
                },
                axes: a,
                creep,
                normal_n,
                forces,
                patch,
            });
            w.n += 1;
        }
        // Main point first (the recorded samples' and the CSV's convention): by load, largest
        // first; the totals above do not depend on the order.
        w.points[..w.n].sort_unstable_by(|a, b| {
            let load = |p: &Option<PointResult>| p.map_or(0.0, |p| p.normal_n);
            load(b).total_cmp(&load(a))
        });
        let outward = if i == 0 { 1.0 } else { -1.0 };
        w.y_n = -w.force_n[1] * outward;
        w.q_n = w.force_n[2];
        w.lifted = w.n == 0;
    }
    Ok(())
}

fn radius(k: f64) -> f64 {
    if k == 0.0 { f64::INFINITY } else { 1.0 / k }
}

/// The static pose (z, θ) of a wheelset at lateral displacement `y_m` whose wheels each carry
/// half of `load_n` vertically, the loading of the contact-geometry benchmarks (Shackleton &
/// Iwnicki 2008: "10 kN per wheel"). Balancing the roll moment about the centre instead would
/// have no solution in deep flange contact: a normal steeper than atan(a/r0) ≈ 58° passes on
/// the far side of the centre, so the flange and the other wheel's tread both roll the
/// wheelset the same way and the other wheel lifts. `start` (z, θ) centres the roll bracket;
/// `None` when the wheelset leaves the table or no bracket holds the balance.
pub fn static_pose(
    table: &ElasticTable,
    y_m: f64,
    load_n: f64,
    start: Option<(f64, f64)>,
) -> Option<(f64, f64)> {
    // [vertical residual, left-minus-right vertical load, deepest approach].
    let balance = |z: f64, th: f64| -> Option<[f64; 3]> {
        let pose = RelativePose {
            y_m,
            z_m: z,
            roll_rad: th,
            ..Default::default()
        };
        let (mut fz, mut diff, mut deepest) = (0.0, 0.0, 0.0f64);
        for side in 0..2 {
            let (pp, n) = place(table, side, &pose)?;
            let wheel = if side == 0 { Wheel::Left } else { Wheel::Right };
            for p in &pp[..n] {
                let nn = p.normal_n();
                deepest = deepest.max(p.approach_m());
                if nn > 0.0 {
                    let a = axes(
                        wheel,
                        p.contact_angle_rad,
                        p.arm_m,
                        p.minimum.ch[CH_RADIUS],
                        0.0,
                    );
                    fz += nn * a.n[2];
                    diff += if side == 0 { nn * a.n[2] } else { -nn * a.n[2] };
                }
            }
        }
        Some([fz - load_n, diff, deepest])
    };
    // Start from the rigid pose (both wheels just touching: the roll at which the two wheels'
    // lowest gaps are equal, by bisection, as `geometry::search` solves it) sunk by 0.05 mm, the
    // approach of a Hertz point under ~50 kN.
    let lowest = |th: f64, side: usize| -> Option<f64> {
        let pose = RelativePose {
            y_m,
            roll_rad: th,
            ..Default::default()
        };
        let (pp, n) = place(table, side, &pose)?;
        pp[..n].iter().map(|p| p.gap_m).reduce(f64::min)
    };
    let rigid = || -> Option<(f64, f64)> {
        let f = |th: f64| Some(lowest(th, 0)? - lowest(th, 1)?);
        // ±20 mrad: the rigid roll at 10 mm of Y, inside the table for Y_eff ≈ Y ± r0·θ.
        let (mut a, mut b) = (-0.02, 0.02);
        let fa = f(a)?;
        for _ in 0..50 {
            let m = 0.5 * (a + b);
            if (f(m)? < 0.0) == (fa < 0.0) {
                a = m;
            } else {
                b = m;
            }
        }
        let th = 0.5 * (a + b);
        Some((-lowest(th, 0)? - 5e-5, th))
    };
    // Nested bisection, robust where Newton is not: with one wheel just unloaded the Jacobian
    // loses rank, and a stiff contact's δ^{3/2} changes its slope by orders of magnitude within
    // a step. For a fixed roll the vertical force grows monotonically as the wheelset sinks, so
    // z(θ) is found by bisection; the left-minus-right load then falls monotonically with the
    // roll's transfer of load between the wheels, so θ is found by bisection on the difference.
    let solve_z = |th: f64| -> Option<(f64, [f64; 3])> {
        let top = -lowest(th, 0)?.min(lowest(th, 1)?);
        let (mut hi, mut lo) = (top, top - 1e-5);
        let mut f_lo = balance(lo, th)?;
        let mut grow = 0;
        while f_lo[0] < 0.0 {
            lo = top - (top - lo) * 2.0;
            f_lo = balance(lo, th)?;
            grow += 1;
            if grow > 30 {
                return None;
            }
        }
        let mut best = f_lo;
        for _ in 0..200 {
            let m = 0.5 * (hi + lo);
            if m == hi || m == lo {
                break;
            }
            let f = balance(m, th)?;
            if f[0] < 0.0 {
                hi = m;
            } else {
                lo = m;
                best = f;
            }
            if f[0].abs() < 1e-10 * load_n {
                return Some((m, f));
            }
        }
        Some((lo, best))
    };
    let th_rigid = match start {
        Some((_, th)) => th,
        None => rigid()?.1,
    };
    let moment = |th: f64| Some(solve_z(th)?.1[1]);
    // (the left-minus-right load, named for its role as the roll residual)
    // A continuation (`start` given) keeps to its branch with a narrow bracket: in deep flange
    // contact the load balance can have more than one roll (module doc of `static_pose`).
    let half = if start.is_some() { 2e-5 } else { 2e-3 };
    let (mut a, mut b) = (th_rigid - half, th_rigid + half);
    let (mut ma, mut mb) = (moment(a)?, moment(b)?);
    let mut widen = 0;
    while (ma < 0.0) == (mb < 0.0) {
        widen += 1;
        if widen > 6 {
            return None;
        }
        let w = b - a;
        a -= w;
        b += w;
        ma = moment(a)?;
        mb = moment(b)?;
    }
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m == a || m == b {
            break;
        }
        let mm = moment(m)?;
        if mm.abs() < 1e-10 * load_n {
            a = m;
            b = m;
            break;
        }
        if (mm < 0.0) == (ma < 0.0) {
            a = m;
            ma = mm;
        } else {
            b = m;
        }
    }
    let th = 0.5 * (a + b);
    let (z, f) = solve_z(th)?;
    // Converged in the force and, for a very stiff contact, to the resolution of θ.
    (f[0].abs() < 1e-6 * load_n && (f[1].abs() < 1e-6 * load_n || b - a < 1e-14)).then_some((z, th))
}

#[cfg(test)]
#[path = "elastic_tests.rs"]
mod tests;
