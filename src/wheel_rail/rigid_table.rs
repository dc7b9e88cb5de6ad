//! The contact table the equations of motion read: the rigid geometry table of a wheelset with,
//! per contact point, its Hertz constants precomputed, and an interpolation that follows each
//! contact point across the rows.
//!
//! Interpolating rows by point index mixes different points where the main and the second point
//! swap (a contact jump, e.g. tread → flange): halfway between the rows one would get a point
//! that is on neither. Here points of neighbouring rows are matched by their wheel position; a
//! point present in one row only fades out by letting its gap grow to the detection tolerance, so
//! the elastic load sharing (N_j = K_j (Δ − g_j)^{3/2}) hands the load over continuously. Hertz
//! scaling is exact for fixed curvatures: a, b, p0 ∝ N^{1/3}, approach ∝ N^{2/3}, so each point
//! stores its patch at a reference load and the patch at any load is a scaling, not a solve.
//!
//! Between rows every quantity (z, roll, and each matched point's position, radius, angle,
//! curvatures, gap and reference patch) is a cubic Hermite interpolant with the rows' central
//! difference slopes (Catmull–Rom), so the contact geometry, dz/dY, dθ/dY and with them the
//! wheel–rail forces are C¹ in Y across the rows. Linear interpolation was only C⁰ with dz/dY
//! jumping at every row (0.05 mm apart): a wheelset moving at 5 cm/s crossed a kink every
//! millisecond, which capped the step of any error-controlled integrator near 1 ms and upset
//! the Newton iteration of the implicit ones. Hermite basis: p(w) = h00 p_a + h10 h m_a + h01 p_b
//! + h11 h m_b with h00 = 2w³ − 3w² + 1, h10 = w³ − 2w² + w, h01 = −2w³ + 3w², h11 = w³ − w².

use crate::contact::{ContactError, HertzPatch, Material, PrincipalCurvatures, contact_patch};
use crate::geometry::{ContactPoint, ContactSolution, GeometryTable, WheelContact};

/// Reference load for the stored patches (N).
const N_REF: f64 = 50e3;
/// Two points of neighbouring rows are the same point if their wheel positions differ less (m).
const MATCH_M: f64 = 1.5e-3;

/// A contact point with its Hertz data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynPoint {
    /// Geometry.
    pub geometry: ContactPoint,
    /// Patch at the reference load N_REF.
    pub patch_ref: HertzPatch,
}

impl DynPoint {
    /// Hertz constant K in N = K δ^{3/2} (N/m^{3/2}).
    pub fn hertz_constant(&self) -> f64 {
        N_REF / (self.patch_ref.approach_m * self.patch_ref.approach_m.sqrt())
    }

    /// The patch at normal load N (exact Hertz scaling).
    pub fn patch(&self, normal_n: f64) -> HertzPatch {
        let r = (normal_n.max(0.0) / N_REF).cbrt();
        HertzPatch {
            a_m: self.patch_ref.a_m * r,
            b_m: self.patch_ref.b_m * r,
            p0_pa: self.patch_ref.p0_pa * r,
            approach_m: self.patch_ref.approach_m * r * r,
            normal_load_n: normal_n.max(0.0),
        }
    }
}

/// The points of one wheel at one Y (up to two, nearest-to-contact first).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynWheel {
    /// Number of points.
    pub n: usize,
    /// Points.
    pub points: [Option<DynPoint>; 2],
}

/// One interpolated sample of the contact table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynSample {
    /// Lateral displacement (m).
    pub y_m: f64,
    /// Vertical position (m).
    pub z_m: f64,
    /// Roll (rad).
    pub roll_rad: f64,
    /// dz/dY (-).
    pub dz_dy: f64,
    /// dθ/dY (rad/m).
    pub droll_dy: f64,
    /// Wheels (left, right).
    pub wheels: [DynWheel; 2],
}

/// Counts of points whose curvatures needed the near-conformal fallback.
#[derive(Debug, Clone, Copy, Default)]
pub struct TableStats {
    /// Points regularised (A or B ≤ 0 → floored at 5 % of the larger curvature).
    pub regularised_points: usize,
}

/// Interpolated channels of a point: y_wheel, y_rail, y_track, rolling radius, contact angle,
/// wheel and rail transverse curvature (1/m), gap, reference patch a, b and approach.
const NCH: usize = 11;

#[derive(Debug, Clone)]
struct Row {
    y_m: f64,
    z_m: f64,
    roll_rad: f64,
    wheels: [DynWheel; 2],
    /// dz/dY and dθ/dY at the row (central differences).
    dz_dy: f64,
    droll_dy: f64,
    /// d(channel)/dY of each point of each wheel, matched to the neighbouring rows.
    slopes: [[[f64; NCH]; 2]; 2],
}

fn channels(p: &DynPoint) -> [f64; NCH] {
    let g = &p.geometry;
    let inv = |r: f64| if r.is_finite() { 1.0 / r } else { 0.0 };
    [
        g.y_wheel_m,
        g.y_rail_m,
        g.y_track_m,
        g.rolling_radius_m,
        g.contact_angle_rad,
        inv(g.wheel_transverse_radius_m),
        inv(g.rail_transverse_radius_m),
        g.gap_m,
        p.patch_ref.a_m,
        p.patch_ref.b_m,
        p.patch_ref.approach_m,
    ]
}

fn from_channels(c: &[f64; NCH]) -> DynPoint {
    let radius = |k: f64| if k == 0.0 { f64::INFINITY } else { 1.0 / k };
    DynPoint {
        geometry: ContactPoint {
            y_wheel_m: c[0],
            y_rail_m: c[1],
            y_track_m: c[2],
            rolling_radius_m: c[3],
            contact_angle_rad: c[4],
            wheel_transverse_radius_m: radius(c[5]),
            rail_transverse_radius_m: radius(c[6]),
            gap_m: c[7],
        },
        // p0 from a and b keeps N = 2π a b p0 / 3 exact.
        patch_ref: HertzPatch {
            a_m: c[8],
            b_m: c[9],
            p0_pa: 3.0 * N_REF / (2.0 * std::f64::consts::PI * c[8] * c[9]),
            approach_m: c[10],
            normal_load_n: N_REF,
        },
    }
}

/// Index of the point of `w` at the same wheel position as `p` (within MATCH_M), nearest first.
fn matching(w: &DynWheel, p: &DynPoint, used: &[bool; 2]) -> Option<usize> {
    (0..w.n)
        .filter(|&j| !used[j])
        .filter_map(|j| {
            let d = (w.points[j]?.geometry.y_wheel_m - p.geometry.y_wheel_m).abs();
            (d < MATCH_M).then_some((j, d))
        })
        .min_by(|x, y| x.1.total_cmp(&y.1))
        .map(|(j, _)| j)
}

/// Hermite basis (h00, h10, h01, h11) at w and its derivative with respect to w.
fn hermite(w: f64) -> ([f64; 4], [f64; 4]) {
    let (w2, w3) = (w * w, w * w * w);
    (
        [
            2.0 * w3 - 3.0 * w2 + 1.0,
            w3 - 2.0 * w2 + w,
            -2.0 * w3 + 3.0 * w2,
            w3 - w2,
        ],
        [
            6.0 * w2 - 6.0 * w,
            3.0 * w2 - 4.0 * w + 1.0,
            -6.0 * w2 + 6.0 * w,
            3.0 * w2 - 2.0 * w,
        ],
    )
}

/// Central-difference slopes of z, roll and every point's channels (one-sided at the ends and
/// where a point exists on one side only, zero for a point present in this row alone).
fn set_slopes(rows: &mut [Row], step_m: f64) {
    let n = rows.len();
    for i in 0..n {
        let (lo, hi) = (i.saturating_sub(1), (i + 1).min(n - 1));
        let span = (hi - lo) as f64 * step_m;
        let dz = (rows[hi].z_m - rows[lo].z_m) / span;
        let dr = (rows[hi].roll_rad - rows[lo].roll_rad) / span;
        let mut slopes = [[[0.0; NCH]; 2]; 2];
        for (side, slot) in slopes.iter_mut().enumerate() {
            let w = rows[i].wheels[side];
            for (j, p) in w.points.iter().enumerate() {
                let Some(p) = p else { continue };
                let c = channels(p);
                let nb = |k: usize| {
                    (k != i)
                        .then(|| {
                            let o = &rows[k].wheels[side];
                            matching(o, p, &[false; 2])
                                .and_then(|m| o.points[m])
                                .map(|q| channels(&q))
                        })
                        .flatten()
                };
                let (prev, next) = (nb(lo), nb(hi));
                let (a, b, d) = match (prev, next) {
                    (Some(a), Some(b)) => (a, b, 2.0 * step_m),
                    (Some(a), None) => (a, c, step_m),
                    (None, Some(b)) => (c, b, step_m),
                    (None, None) => (c, c, 1.0),
                };
                slot[j] = std::array::from_fn(|k| (b[k] - a[k]) / d);
            }
        }
        let r = &mut rows[i];
        r.dz_dy = dz;
        r.droll_dy = dr;
        r.slopes = slopes;
    }
}

/// The contact table of one wheelset.
#[derive(Debug, Clone)]
pub struct ContactTable {
    rows: Vec<Row>,
    y_max_m: f64,
    reach_m: [f64; 2],
    step_m: f64,
    tol_m: f64,
    /// Fallback counts.
    pub stats: TableStats,
}

fn dyn_wheel(
    w: &WheelContact,
    mat: &Material,
    stats: &mut TableStats,
) -> Result<DynWheel, ContactError> {
    let mut out = DynWheel {
        n: 0,
        points: [None, None],
    };
    for p in &w.points[..(w.n_points as usize).clamp(1, 2)] {
        let curv = PrincipalCurvatures::from_geometry(
            p.rolling_radius_m,
            p.contact_angle_rad,
            p.wheel_transverse_radius_m,
            p.rail_transverse_radius_m,
        )?;
        // The gap bound is NOT applied to the dynamics yet: on new S1002/UIC60 it narrows the
        // centre (|Y| ≤ 0.45 mm at 1:40) and flange-root patches, which moved the validated Y25
        // results (tests/y25_physics.rs linear stability at 120 m/s and the R500 angle of
        // attack). See notes/conformal.md; the wear applies it. (It used to be evaluated here
        // only to be counted: 36 ms per table, 80 % of a method-IV run; the count now lives in
        // the table test.)
        let bp = contact_patch(N_REF, &curv, mat, None)?;
        stats.regularised_points += usize::from(bp.regularised);
        let patch_ref = bp.patch;
        out.points[out.n] = Some(DynPoint {
            geometry: *p,
            patch_ref,
        });
        out.n += 1;
    }
    Ok(out)
}

impl ContactTable {
    /// Builds from a geometry table.
    pub fn new(table: &GeometryTable, mat: &Material) -> Result<Self, ContactError> {
        let mut stats = TableStats::default();
        let rows = table
            .rows()
            .iter()
            .map(|r: &ContactSolution| {
                Ok(Row {
                    y_m: r.y_m,
                    z_m: r.z_m,
                    roll_rad: r.roll_rad,
                    wheels: [
                        dyn_wheel(&r.left, mat, &mut stats)?,
                        dyn_wheel(&r.right, mat, &mut stats)?,
                    ],
                    dz_dy: 0.0,
                    droll_dy: 0.0,
                    slopes: [[[0.0; NCH]; 2]; 2],
                })
            })
            .collect::<Result<Vec<_>, ContactError>>()?;
        let o = table.options();
        // Vertical position relative to the centred wheelset, so the suspension's static
        // deflection (set by the vehicle builder) holds at Y = 0.
        let z0 = table.lookup(0.0).z_m;
        let mut rows = rows;
        rows.iter_mut().for_each(|r| r.z_m -= z0);
        set_slopes(&mut rows, o.step_m);
        Ok(Self {
            rows,
            y_max_m: o.y_max_m,
            reach_m: table.reach_m(),
            step_m: o.step_m,
            tol_m: o.second_point_tol_m,
            stats,
        })
    }

    /// Steepest contact angle (rad) over the table rows of wheel `side` (0 left, 1 right).
    pub fn max_contact_angle_rad(&self, side: usize) -> f64 {
        self.rows
            .iter()
            .flat_map(|r| {
                r.wheels[side]
                    .points
                    .iter()
                    .flatten()
                    .map(|p| p.geometry.contact_angle_rad)
            })
            .fold(0.0, f64::max)
    }

    /// Half-range of the table (m).
    pub fn y_max_m(&self) -> f64 {
        self.y_max_m
    }

    /// Whether the geometry reaches `y_m`: within the half-range, and within the solved rows
    /// where the geometry table's search ended short of it (`GeometryTable::reach_m`).
    pub fn reaches(&self, y_m: f64) -> bool {
        y_m >= -self.reach_m[0] && y_m <= self.reach_m[1]
    }

    /// `y_m` clamped into the reach.
    pub fn clamp_to_reach(&self, y_m: f64) -> f64 {
        y_m.clamp(-self.reach_m[0], self.reach_m[1])
    }

    /// [`Self::lookup`] for a Y that may be NaN: a NaN Y is an error (the lookup alone would
    /// return the first row, the −15 mm flange). No allocation.
    pub fn try_lookup(&self, y_m: f64) -> Result<DynSample, ContactError> {
        if y_m.is_nan() {
            return Err(ContactError::NonFinite {
                what: "lateral displacement Y of the contact-table lookup",
                value: y_m,
            });
        }
        Ok(self.lookup(y_m))
    }

    /// Interpolated sample at Y (clamped to the table range), C¹ in Y. No allocation. Y must not
    /// be NaN (its callers reject NaN states first: `System::rhs` fails with
    /// `RhsFailure::NonFinite`; [`Self::try_lookup`] checks).
    pub fn lookup(&self, y_m: f64) -> DynSample {
        let last = self.rows.len() - 1;
        let t = ((y_m + self.y_max_m) / self.step_m).clamp(0.0, last as f64);
        let t = if t.is_nan() { 0.0 } else { t };
        let i = (t.floor() as usize).min(last - 1);
        let w = t - i as f64;
        let (a, b) = (&self.rows[i], &self.rows[i + 1]);
        let h = self.step_m;
        let (hb, dhb) = hermite(w);
        let cub = |p: f64, mp: f64, q: f64, mq: f64| {
            hb[0] * p + hb[1] * h * mp + hb[2] * q + hb[3] * h * mq
        };
        let dcub = |p: f64, mp: f64, q: f64, mq: f64| {
            (dhb[0] * p + dhb[1] * h * mp + dhb[2] * q + dhb[3] * h * mq) / h
        };
        DynSample {
            y_m: a.y_m + w * (b.y_m - a.y_m),
            z_m: cub(a.z_m, a.dz_dy, b.z_m, b.dz_dy),
            roll_rad: cub(a.roll_rad, a.droll_dy, b.roll_rad, b.droll_dy),
            dz_dy: dcub(a.z_m, a.dz_dy, b.z_m, b.dz_dy),
            droll_dy: dcub(a.roll_rad, a.droll_dy, b.roll_rad, b.droll_dy),
            wheels: [self.blend(a, b, 0, w, &hb), self.blend(a, b, 1, w, &hb)],
        }
    }

    /// The points of wheel `side` between rows a and b: matched points by Hermite
    /// interpolation, points present in one row only fading out (module doc).
    fn blend(&self, ra: &Row, rb: &Row, side: usize, w: f64, hb: &[f64; 4]) -> DynWheel {
        let (a, b) = (&ra.wheels[side], &rb.wheels[side]);
        let h = self.step_m;
        let mut cand: [Option<DynPoint>; 4] = [None; 4];
        let mut k = 0;
        let mut used_b = [false; 2];
        for (ja, pa) in a.points.iter().enumerate() {
            let Some(pa) = pa else { continue };
            cand[k] = Some(match matching(b, pa, &used_b) {
                Some(jb) => {
                    used_b[jb] = true;
                    let pb = b.points[jb].expect("matched point present");
                    let (ca, cb) = (channels(pa), channels(&pb));
                    let (ma, mb) = (&ra.slopes[side][ja], &rb.slopes[side][jb]);
                    let c: [f64; NCH] = std::array::from_fn(|q| {
                        hb[0] * ca[q] + hb[1] * h * ma[q] + hb[2] * cb[q] + hb[3] * h * mb[q]
                    });
                    from_channels(&c)
                }
                None => fade(pa, self.tol_m, w),
            });
            k += 1;
        }
        for (j, pb) in b.points.iter().enumerate() {
            if let (Some(pb), false) = (pb, used_b[j]) {
                cand[k] = Some(fade(pb, self.tol_m, 1.0 - w));
                k += 1;
            }
        }
        let pts = &mut cand[..k];
        pts.sort_by(|x, y| {
            x.map_or(f64::MAX, |p| p.geometry.gap_m)
                .total_cmp(&y.map_or(f64::MAX, |p| p.geometry.gap_m))
        });
        DynWheel {
            n: k.min(2),
            points: [
                pts.first().copied().flatten(),
                pts.get(1).copied().flatten(),
            ],
        }
    }
}

fn fade(p: &DynPoint, tol: f64, w: f64) -> DynPoint {
    let mut q = *p;
    q.geometry.gap_m = p.geometry.gap_m + w * (tol.max(p.geometry.gap_m) - p.geometry.gap_m) * 2.0;
    q
}

#[cfg(test)]
#[path = "rigid_table_tests.rs"]
mod tests;
