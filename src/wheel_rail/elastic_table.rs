//! The table the elastic contact model reads: per wheel, over the wheel's side-frame lateral
//! position at zero roll, every local minimum of the undeformed vertical gap to its rail within
//! `MARGIN_M` of the lowest (up to `MAX_PATCHES`), each with its geometry, its tilt coefficient
//! (`geometry::minima`: how the minimum moves when the wheelset rolls) and its Hertz patch at a
//! reference load.
//!
//! Unlike the rigid table there is no vertical position or roll in a row: the wheelset's height
//! and roll are states of the equations of motion, and `elastic` places each wheel's minima at
//! the actual height and roll through `Y_eff`, `P(θ)` and the tilt coefficients. Rows are swept
//! outward from Y = 0 until the wheel leaves its rail (flange tip or profile edge) or the range
//! reaches `y_max + EXTRA_RANGE_M` (rolling by θ shifts the wheel by ≈ r0·θ: 4.6 mm at 10 mrad).
//!
//! Between rows each minimum is a cubic Hermite interpolant of its channels with central
//! difference slopes (Catmull–Rom), matched across rows by wheel position as in `rigid_table`;
//! a minimum present in one row only fades out by rising `FADE_M` above its height across the
//! interval, so its load (∝ penetration^{3/2}) falls to zero continuously.
//!
//! **Truncation.** On worn 1:20 wheels eight minima or more lie within 50 µm of each other at the
//! tread → flange hand-over (three tread bands, flange root and flank; the 1:20 closed loop from
//! start 0 at ≈ 1 360 km, Y = 6.30 mm: 0, 2.3, 4.0, 27.7, 33.7, 41.7, 44.5, 49.9 µm), all of them
//! penetrating under a 100 kN wheel. With four kept per row, which four changed with a fraction
//! of a µm of profile (at Y = 6.40 mm the fourth and fifth were 0.1 µm apart), the rows' minima
//! were paired differently with their neighbours', and the lateral force between two rows
//! changed by kN: in the R1040 curve the wheelset found another equilibrium, and one lap's wear
//! on 1L went from 10.7·10⁻³ to 24.4·10⁻³ mm² for 0.125 µm more wear on the profile. A row now
//! keeps `MAX_PATCHES` = 8 (the scan offers up to 12) and the same lap is continuous in the
//! profile. Beyond eight the cut is still hard. A smooth lift of the kept minima toward the cut
//! (a smoothstep over 20 µm of height to the 0.2 mm fade) was tried and removed: its slope (up
//! to 15 mm of lift per mm of relative height) is a force the contact angle does not carry (not
//! conservative), and on worn
//! flanges it drove a chatter of the wheel load between 0 and 835 kN at ≈ 315 Hz (R588, 1R,
//! s.d. 114 kN against 28 kN without it). Rows with at most four minima (new profiles) are as
//! before.
//!
//! **Ends.** Rows are swept outward until the wheel leaves its rail (flange tip, the wheel
//! profile's end); a worn flange that reaches the end of the modelled rail head touches the
//! rail's end point (`geometry::minima`, vertex contacts), which is a contact, not an end. A
//! wheelset whose centred row already has a wheel on its flange flank (`FLANK_ANGLE_RAD`) is
//! jammed between its rails: refused.
//!
//! Hertz scaling is exact for fixed curvatures: a, b ∝ N^{1/3}, approach ∝ N^{2/3}; each minimum
//! stores its patch at N_REF, bounded by the real gap between the profiles as the wear bounds
//! its patches (`contact::conformal`: on a near-conformal worn tread the lateral semi-axis is
//! at most the interpenetration width), so the patch the equations of motion load is the one
//! the wear is computed on (the recorded samples carry its semi-axes).

// Index loops pair minima of two rows by position; zipped iterators would hide the pairing.
#![allow(clippy::needless_range_loop)]

use crate::contact::{
    ContactError, ContactGap, HertzPatch, Material, PrincipalCurvatures, contact_patch,
};
use crate::geometry::table::FLANK_ANGLE_RAD;
use crate::geometry::{
    ContactSearch, GeometryError, RailPair, Side, TableOptions, WheelMinima, WheelsetProfiles,
};
use crate::profile::Profile;

/// Reference load of the stored patches (N).
pub const N_REF: f64 = 50e3;
/// Most minima kept per wheel and row (module doc, "Truncation": a worn 1:20 wheel shows eight
/// within 50 µm).
pub const MAX_PATCHES: usize = 8;
/// Minima higher than the lowest by more than this are dropped (m): a patch needs a penetration
/// of ~0.1 mm, and rolling by 10 mrad moves a flank minimum by ≈ 0.8 mm against the tread one.
pub const MARGIN_M: f64 = 2e-3;
/// A minimum missing from a neighbouring row rises by this much across the interval (m): twice
/// the penetration under a 100 kN wheel load, so it is unloaded before the next row.
const FADE_M: f64 = 0.2e-3;
/// The table extends this far beyond the rigid table's ±Y_max (m).
const EXTRA_RANGE_M: f64 = 6e-3;
/// Two minima of neighbouring rows are the same minimum if their wheel positions differ less (m).
const MATCH_M: f64 = 1.5e-3;
/// Left-over minima of neighbouring rows whose heights differ less are one sliding minimum (m):
/// the steepest flank (z_r' ≈ 2.8) over one 0.05 mm row changes H by 0.14 mm.
const JUMP_MATCH_M: f64 = 0.3e-3;

/// Channels of a minimum, in order.
pub const NCH: usize = 12;
/// Wheel profile y (m).
pub const CH_Y_WHEEL: usize = 0;
/// Rail profile y (m).
pub const CH_Y_RAIL: usize = 1;
/// Side-frame lateral position of the point in the track (m).
pub const CH_U: usize = 2;
/// H: gap without the wheelset's vertical position (m).
pub const CH_H: usize = 3;
/// Rail slope z_r' at the point (side frame).
pub const CH_SLOPE: usize = 4;
/// Tilt coefficient b (m/rad).
pub const CH_TILT: usize = 5;
/// Rolling radius (m).
pub const CH_RADIUS: usize = 6;
/// Wheel transverse curvature (1/m, convex +).
pub const CH_WHEEL_CURV: usize = 7;
/// Rail transverse curvature (1/m, convex +).
pub const CH_RAIL_CURV: usize = 8;
/// ln of the reference patch semi-axis a (a in m). The three patch channels are kept as
/// logarithms: a cubic interpolant between a wide and a narrow (gap-bounded) patch overshoots,
/// and in linear values it went below zero (b = −3 µm at 11 678 km of a 1:40 closed loop); in
/// logarithms it stays positive and the ratios vary smoothly.
pub const CH_A: usize = 9;
/// ln of the reference patch semi-axis b (b in m).
pub const CH_B: usize = 10;
/// ln of the reference patch approach (m).
pub const CH_APPROACH: usize = 11;

/// One minimum of a wheel at one lateral position (interpolated).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableMinimum {
    /// Channels (`CH_*`).
    pub ch: [f64; NCH],
    /// dH/dY_eff (−z_r' by the envelope theorem; from the interpolant).
    pub dh_dy: f64,
}

impl TableMinimum {
    /// All channels zero (storage before a lookup fills it).
    pub const ZERO: Self = Self {
        ch: [0.0; NCH],
        dh_dy: 0.0,
    };

    /// Hertz constant K in N = K δ^{3/2} (N/m^{3/2}).
    pub fn hertz_constant(&self) -> f64 {
        let d = self.ch[CH_APPROACH].exp();
        N_REF / (d * d.sqrt())
    }

    /// The patch at normal load N (exact Hertz scaling).
    pub fn patch(&self, normal_n: f64) -> HertzPatch {
        let n = normal_n.max(0.0);
        let r = (n / N_REF).cbrt();
        let (a, b) = (self.ch[CH_A].exp() * r, self.ch[CH_B].exp() * r);
        HertzPatch {
            a_m: a,
            b_m: b,
            p0_pa: if n > 0.0 {
                3.0 * n / (2.0 * std::f64::consts::PI * a * b)
            } else {
                0.0
            },
            approach_m: self.ch[CH_APPROACH].exp() * r * r,
            normal_load_n: n,
        }
    }
}

/// The minima of one wheel at one lateral position, lowest first.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableWheel {
    /// Number of minima.
    pub n: usize,
    /// Minima (`n` valid).
    pub minima: [TableMinimum; MAX_PATCHES],
}

#[derive(Debug, Clone, Copy)]
struct Row {
    n: usize,
    ch: [[f64; NCH]; MAX_PATCHES],
    slopes: [[f64; NCH]; MAX_PATCHES],
    /// `pairs(self, next row)`, kept at build time so that a lookup does not pair again.
    to_next: [Option<usize>; MAX_PATCHES],
}

/// The rows of one wheel.
#[derive(Debug, Clone)]
struct SideRows {
    /// Side-frame Y of row 0 (m).
    y0_m: f64,
    rows: Vec<Row>,
}

/// The elastic contact table of one wheelset.
#[derive(Debug, Clone)]
pub struct ElasticTable {
    sides: [SideRows; 2],
    step_m: f64,
    /// Wheel profile offsets o_w (left, right) (m).
    pub wheel_offset_m: [f64; 2],
    /// Nominal rolling radius r0 (m).
    pub nominal_radius_m: f64,
    /// Vertical position of the rigidly supported centred wheelset (m): the reference of the
    /// wheelset's vertical state (the suspension's static deflection holds there).
    pub z_ref_m: f64,
    /// Points whose Hertz curvatures needed the near-conformal floor.
    pub regularised_points: usize,
}

/// Why the elastic table could not be built.
#[derive(Debug, thiserror::Error)]
pub enum ElasticTableError {
    /// The geometry failed.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// A patch failed.
    #[error("elastic contact table: {0}")]
    Contact(#[from] ContactError),
    /// The centred wheelset already has a wheel on its flange flank.
    #[error(
        "the centred wheelset is jammed between its rails: the {side:?} wheel touches at \
         {angle_deg:.0}°, on its flange flank (gauge too narrow or flanges too thick)"
    )]
    Jammed {
        /// The wheel.
        side: Side,
        /// Its contact angle at Y = 0 (degrees).
        angle_deg: f64,
    },
}

fn row_of(
    m: &WheelMinima,
    sign: f64,
    mat: &Material,
    profiles: (&Profile, &Profile),
    reg: &mut usize,
) -> Result<Row, ContactError> {
    let mut row = Row {
        n: 0,
        ch: [[0.0; NCH]; MAX_PATCHES],
        slopes: [[0.0; NCH]; MAX_PATCHES],
        to_next: [None; MAX_PATCHES],
    };
    let inv = |r: f64| if r.is_finite() { 1.0 / r } else { 0.0 };
    for g in m.minima[..m.n].iter().take(MAX_PATCHES) {
        let p = &g.point;
        let curv = PrincipalCurvatures::from_geometry(
            p.rolling_radius_m,
            p.contact_angle_rad,
            p.wheel_transverse_radius_m,
            p.rail_transverse_radius_m,
        )?;
        let gap = ContactGap {
            wheel: profiles.0,
            y_wheel_m: p.y_wheel_m,
            rail: profiles.1,
            y_rail_m: p.y_rail_m,
        };
        let bp = contact_patch(N_REF, &curv, mat, Some(&gap))?;
        *reg += usize::from(bp.regularised);
        let mut c = [0.0; NCH];
        c[CH_Y_WHEEL] = p.y_wheel_m;
        c[CH_Y_RAIL] = p.y_rail_m;
        c[CH_U] = sign * p.y_track_m;
        c[CH_H] = g.h_m;
        c[CH_SLOPE] = p.contact_angle_rad.tan();
        c[CH_TILT] = g.tilt_m_per_rad;
        c[CH_RADIUS] = p.rolling_radius_m;
        c[CH_WHEEL_CURV] = inv(p.wheel_transverse_radius_m);
        c[CH_RAIL_CURV] = inv(p.rail_transverse_radius_m);
        c[CH_A] = bp.patch.a_m.ln();
        c[CH_B] = bp.patch.b_m.ln();
        c[CH_APPROACH] = bp.patch.approach_m.ln();
        row.ch[row.n] = c;
        row.n += 1;
    }
    Ok(row)
}

/// For each minimum of row `a`, its match in row `b`: first the nearest at the same wheel
/// position (within MATCH_M); then minima left over on both sides are paired lowest with lowest
/// when their heights differ by less than JUMP_MATCH_M — the lowest minimum sliding across a
/// near-conformal stretch of profile between two rows (the rigid table's contact jump: at the
/// flange root of S1002 on 1:40 it moves 4.7 mm along the wheel within one 0.05 mm row) is one
/// minimum, not one fading out while another fades in.
fn pairs(a: &Row, b: &Row) -> [Option<usize>; MAX_PATCHES] {
    let mut out = [None; MAX_PATCHES];
    let mut used = [false; MAX_PATCHES];
    for ja in 0..a.n {
        let y = a.ch[ja][CH_Y_WHEEL];
        let m = (0..b.n)
            .filter(|&j| !used[j])
            .map(|j| (j, (b.ch[j][CH_Y_WHEEL] - y).abs()))
            .filter(|&(_, d)| d < MATCH_M)
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .map(|(j, _)| j);
        if let Some(jb) = m {
            used[jb] = true;
            out[ja] = Some(jb);
        }
    }
    // Rows keep their minima lowest first, so the left-overs are visited in order of height.
    for ja in 0..a.n {
        if out[ja].is_some() {
            continue;
        }
        if let Some(jb) = (0..b.n).find(|&j| !used[j])
            && (a.ch[ja][CH_H] - b.ch[jb][CH_H]).abs() < JUMP_MATCH_M
        {
            used[jb] = true;
            out[ja] = Some(jb);
        }
    }
    out
}

fn set_slopes(rows: &mut [Row], step_m: f64) {
    let n = rows.len();
    for i in 0..n {
        let (lo, hi) = (i.saturating_sub(1), (i + 1).min(n - 1));
        let (to_lo, to_hi) = (pairs(&rows[i], &rows[lo]), pairs(&rows[i], &rows[hi]));
        let mut slopes = [[0.0; NCH]; MAX_PATCHES];
        for j in 0..rows[i].n {
            let c = rows[i].ch[j];
            let prev = (lo != i)
                .then_some(to_lo[j])
                .flatten()
                .map(|m| rows[lo].ch[m]);
            let next = (hi != i)
                .then_some(to_hi[j])
                .flatten()
                .map(|m| rows[hi].ch[m]);
            let (a, b, d) = match (prev, next) {
                (Some(a), Some(b)) => (a, b, 2.0 * step_m),
                (Some(a), None) => (a, c, step_m),
                (None, Some(b)) => (c, b, step_m),
                (None, None) => (c, c, 1.0),
            };
            slopes[j] = std::array::from_fn(|k| (b[k] - a[k]) / d);
        }
        rows[i].slopes = slopes;
        rows[i].to_next = to_hi;
    }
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

impl ElasticTable {
    /// Builds the table of a wheelset on its rails over ±(Y_max + 6 mm) at the rigid table's step
    /// (as far as each wheel stays on its rail).
    pub fn build(
        wheels: &WheelsetProfiles,
        rails: &RailPair,
        opts: &TableOptions,
        mat: &Material,
    ) -> Result<Self, ElasticTableError> {
        let mut search = ContactSearch::new(wheels, rails, &opts.search)?;
        // The rails the real-gap bound of the patches marches along, as the wear's.
        let inclined = rails.inclined_for_gap().map_err(GeometryError::from)?;
        let z_ref_m = search.solve(0.0, 0.0, None)?.z_m;
        let step = opts.step_m;
        let n_half = ((opts.y_max_m + EXTRA_RANGE_M) / step).round() as i64;
        let mut reg = 0;
        let mut sides = Vec::with_capacity(2);
        for side in [Side::Left, Side::Right] {
            // Sweep outward from 0 in both directions until the wheel leaves its rail.
            let mut up = Vec::new();
            let mut down = Vec::new();
            for (dir, out) in [(1i64, &mut up), (-1, &mut down)] {
                for k in 0..=n_half {
                    if dir < 0 && k == 0 {
                        continue;
                    }
                    let ys = (dir * k) as f64 * step;
                    match search.wheel_minima(side, ys, MARGIN_M) {
                        Ok(m) => {
                            let (wheel, rail) = match side {
                                Side::Left => (&wheels.left, &inclined[0]),
                                Side::Right => (&wheels.right, &inclined[1]),
                            };
                            out.push(row_of(&m, side.sign(), mat, (wheel, rail), &mut reg)?)
                        }
                        // Beyond the smallest reach of a contact table the wheel may leave
                        // its rail — or a worn flange reach below the modelled rail head: the
                        // table ends there, as the rigid table does (`MIN_REACH_M`).
                        Err(_) if k as f64 * step > crate::geometry::table::MIN_REACH_M => break,
                        Err(e) => return Err(e.into()),
                    }
                }
            }
            let y0_m = -(down.len() as f64) * step;
            let mut rows: Vec<Row> = down.into_iter().rev().collect();
            rows.extend(up);
            set_slopes(&mut rows, step);
            sides.push(SideRows { y0_m, rows });
        }
        // A wheel on its flank at Y = 0: the wheelset is jammed between its rails.
        for (side, rows) in [Side::Left, Side::Right].into_iter().zip(&sides) {
            let centre = &rows.rows[(-rows.y0_m / step).round() as usize];
            let angle = centre.ch[0][CH_SLOPE].atan().abs();
            // Rows keep their minima lowest first: ch[0] is the centred wheel's contact.
            if centre.n > 0 && angle >= FLANK_ANGLE_RAD {
                return Err(ElasticTableError::Jammed {
                    side,
                    angle_deg: angle.to_degrees(),
                });
            }
        }
        let right = sides.pop().expect("two sides");
        let left = sides.pop().expect("two sides");
        Ok(Self {
            sides: [left, right],
            step_m: step,
            wheel_offset_m: [
                search.wheel_offset_m(Side::Left),
                search.wheel_offset_m(Side::Right),
            ],
            nominal_radius_m: search.nominal_radius_m(),
            z_ref_m,
            regularised_points: reg,
        })
    }

    /// Side-frame range (m) covered for wheel `side` (0 left, 1 right).
    pub fn range_m(&self, side: usize) -> (f64, f64) {
        let s = &self.sides[side];
        (s.y0_m, s.y0_m + (s.rows.len() - 1) as f64 * self.step_m)
    }

    /// The minima of wheel `side` at side-frame position `y_side_m`, C¹ in it; `None` outside
    /// the table (the wheel has left its rail) or for a NaN position. No allocation.
    pub fn lookup(&self, side: usize, y_side_m: f64) -> Option<TableWheel> {
        let mut out = TableWheel {
            n: 0,
            minima: [TableMinimum::ZERO; MAX_PATCHES],
        };
        self.lookup_into(side, y_side_m, &mut out).then_some(out)
    }

    /// [`Self::lookup`] into `out` (the right-hand side's form: no copy of the minima); `false`
    /// outside the table, `out` then unchanged.
    pub fn lookup_into(&self, side: usize, y_side_m: f64, out: &mut TableWheel) -> bool {
        let s = &self.sides[side];
        let last = s.rows.len() - 1;
        let t = (y_side_m - s.y0_m) / self.step_m;
        if !(t >= 0.0 && t <= last as f64) {
            return false;
        }
        let i = (t.floor() as usize).min(last - 1);
        let w = t - i as f64;
        let (ra, rb) = (&s.rows[i], &s.rows[i + 1]);
        let h = self.step_m;
        let (hb, dhb) = hermite(w);
        // Candidates: a's minima (matched to b's or fading) then b's unmatched ones, each as
        // (height, source): source < MAX_PATCHES is a's minimum, else b's minimum − MAX_PATCHES.
        let mut cand = [(0.0f64, 0usize); 2 * MAX_PATCHES];
        let mut k = 0;
        let mut used_b = [false; MAX_PATCHES];
        let to_b = &ra.to_next;
        for ja in 0..ra.n {
            let ca = &ra.ch[ja];
            let h_k = match to_b[ja] {
                Some(jb) => {
                    used_b[jb] = true;
                    let (cb, ma, mb) = (&rb.ch[jb], &ra.slopes[ja], &rb.slopes[jb]);
                    blend(&hb, h, (ca, ma), (cb, mb), CH_H)
                }
                None => faded(ca[CH_H], w),
            };
            cand[k] = (h_k, ja);
            k += 1;
        }
        for jb in 0..rb.n {
            if !used_b[jb] {
                cand[k] = (faded(rb.ch[jb][CH_H], 1.0 - w), MAX_PATCHES + jb);
                k += 1;
            }
        }
        let c = &mut cand[..k];
        // Stable, as the sort of the whole minima was: equal heights keep their source order.
        c.sort_by(|x, y| x.0.total_cmp(&y.0));
        let n = k.min(MAX_PATCHES);
        for (slot, &(_, src)) in out.minima.iter_mut().zip(&c[..n]) {
            *slot = if src < MAX_PATCHES {
                let ja = src;
                let ca = &ra.ch[ja];
                match to_b[ja] {
                    Some(jb) => {
                        let (cb, ma, mb) = (&rb.ch[jb], &ra.slopes[ja], &rb.slopes[jb]);
                        TableMinimum {
                            ch: std::array::from_fn(|q| blend(&hb, h, (ca, ma), (cb, mb), q)),
                            dh_dy: blend(&dhb, h, (ca, ma), (cb, mb), CH_H) / h,
                        }
                    }
                    None => fade(ca, w, -ca[CH_SLOPE], FADE_M / h),
                }
            } else {
                let cb = &rb.ch[src - MAX_PATCHES];
                fade(cb, 1.0 - w, -cb[CH_SLOPE], -FADE_M / h)
            };
        }
        out.n = n;
        true
    }
}

/// Cubic Hermite blend of channel `q` between rows a and b (values, slopes per m) with basis
/// `b` (`hermite`'s values, or its derivatives) over a row step `h`.
fn blend(
    b: &[f64; 4],
    h: f64,
    (ca, ma): (&[f64; NCH], &[f64; NCH]),
    (cb, mb): (&[f64; NCH], &[f64; NCH]),
    q: usize,
) -> f64 {
    b[0] * ca[q] + b[1] * h * ma[q] + b[2] * cb[q] + b[3] * h * mb[q]
}

/// The height of a minimum missing from the neighbouring row, `w` of the way toward it.
fn faded(h_m: f64, w: f64) -> f64 {
    h_m + FADE_M * w
}

/// A minimum of one row only, `w` of the way toward the row that lacks it: it rises by FADE_M·w.
/// `dh_dy` is its own slope plus the fade's rate (`fade_rate`, per m of Y).
fn fade(c: &[f64; NCH], w: f64, own_dh_dy: f64, fade_rate: f64) -> TableMinimum {
    let mut ch = *c;
    ch[CH_H] = faded(ch[CH_H], w);
    TableMinimum {
        ch,
        dh_dy: own_dh_dy + fade_rate,
    }
}

#[cfg(test)]
#[path = "elastic_table_tests.rs"]
mod tests;
