//! The geometry table the dynamics reads in its right-hand side (SPEC §2): contact solutions on a
//! uniform grid Y ∈ [−Y_max, +Y_max], built by a sweep from Y = 0 outward with warm starts
//! extrapolated from the two previous rows (`θ_t = 2θ_{t−1} − θ_{t−2}`), rebuilt after a profile
//! update warm-started from the previous solution at the same Y.
//!
//! `lookup` interpolates linearly between the two neighbouring rows in O(1) without
//! allocation. Transverse radii are interpolated as curvatures (1/ρ) so that flat (∞) rows
//! stay finite-safe. Near a contact-position jump the interpolated contact position lies between
//! the two real positions, where there is no contact: a known compromise of tabulated geometry,
//! kept small by the fine grid (0.05 mm default); `jumps()` lists where it happens. A second
//! point is taken from the nearer row (interpolated when both rows have one). Outside the table
//! the end rows are returned (the dynamics must stop earlier, e.g. on a flange-climb check).

use super::conicity::{ConicityMethod, equivalent_conicity};
use super::equivalent::{EquivalentParams, equivalent_params};
use super::search::{ContactPoint, ContactSearch, ContactSolution, SearchOptions, WheelContact};
use super::setup::{RailPair, WheelsetProfiles};
use super::{GeometryError, Side, invalid};

/// Options of a geometry table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableOptions {
    /// Half-range of the table (m), default 15 mm.
    pub y_max_m: f64,
    /// Row spacing (m), default 0.05 mm; `y_max_m` must be a multiple of it.
    pub step_m: f64,
    /// Second-point gap tolerance (m), overrides the search option (default 0.1 mm).
    pub second_point_tol_m: f64,
    /// A change of the contact position on the wheel larger than this between two rows (m) is
    /// a jump candidate, confirmed by bisection (default 1 mm).
    pub jump_threshold_m: f64,
    /// The contact search options.
    pub search: SearchOptions,
}

impl Default for TableOptions {
    fn default() -> Self {
        Self {
            y_max_m: 0.015,
            step_m: 0.05e-3,
            second_point_tol_m: 1e-4,
            jump_threshold_m: 1e-3,
            search: SearchOptions::default(),
        }
    }
}

/// A jump of one wheel's contact position between two neighbouring rows.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ContactJump {
    /// Which wheel.
    pub side: Side,
    /// Y of the row before (m).
    pub y_from_m: f64,
    /// Y of the row after (m).
    pub y_to_m: f64,
    /// Wheel contact position before → after (m, profile frame).
    pub y_wheel_m: (f64, f64),
    /// Rail contact position before → after (m, profile frame).
    pub y_rail_m: (f64, f64),
}

/// A run of rows where one wheel has two contact points.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TwoPointInterval {
    /// Which wheel.
    pub side: Side,
    /// First Y with two points (m).
    pub y_start_m: f64,
    /// Last Y with two points (m).
    pub y_end_m: f64,
}

/// Tabulated rigid contact geometry over Y.
#[derive(Debug, Clone)]
pub struct GeometryTable {
    wheels: WheelsetProfiles,
    rails: RailPair,
    opts: TableOptions,
    n_half: usize,
    rows: Vec<ContactSolution>,
    /// How far the solved rows reach on the negative and the positive side (m, magnitudes):
    /// `y_max_m` unless the search failed beyond [`MIN_REACH_M`] (see [`Self::build`]).
    reach_m: [f64; 2],
}

/// Smallest reach a table must have on each side (m): a contact search that fails closer to the
/// centre than this is an error; beyond it the table ends where the search last succeeded.
/// Flange contact starts at 6–7 mm on new and worn S1002 / UIC60 pairs, and a wheelset that
/// gets 2 mm further has climbed its flange; a worn wheel's flange can reach there below the
/// modelled rail head (the built-in UIC60 ends at its 1:20 flank, 14.26 mm below the top).
pub const MIN_REACH_M: f64 = 8e-3;

/// Contact angle (rad, 55°) from which a wheel is on its flange flank (S1002's flank is 70°; on
/// the root the angle climbs from ≈ 30°): a lateral force of at least tan 55° = 1.4 times the
/// wheel load. An elastic table whose centred row has a wheel this steep is refused as jammed
/// (`wheel_rail::elastic_table`).
pub const FLANK_ANGLE_RAD: f64 = 55.0 * std::f64::consts::PI / 180.0;

/// `wheel L / wheel R on rail L / rail R`, each pair once when both sides are the same.
fn profile_names(wheels: &WheelsetProfiles, rails: &RailPair) -> String {
    let pair = |l: &str, r: &str| {
        if l == r {
            l.to_string()
        } else {
            format!("{l} / {r}")
        }
    };
    format!(
        "wheel profile {} on rail {}",
        pair(wheels.left.name(), wheels.right.name()),
        pair(rails.left.name(), rails.right.name())
    )
}

impl GeometryTable {
    /// Builds the table (sweep from Y = 0 outward).
    pub fn build(
        wheels: &WheelsetProfiles,
        rails: &RailPair,
        opts: &TableOptions,
    ) -> Result<Self, GeometryError> {
        let o = *opts;
        if !(o.y_max_m > 0.0 && o.y_max_m <= 0.05 && o.step_m > 0.0 && o.step_m <= o.y_max_m) {
            return Err(invalid(format!(
                "table range must be 0 < step ≤ Y_max ≤ 50 mm, got Y_max = {} m, step = {} m",
                o.y_max_m, o.step_m
            )));
        }
        let n = (o.y_max_m / o.step_m).round();
        if (n * o.step_m - o.y_max_m).abs() > 1e-9 * o.y_max_m || n > 100_000.0 {
            return Err(invalid(format!(
                "Y_max = {} m must be a multiple of the step {} m (≤ 100000 rows a side)",
                o.y_max_m, o.step_m
            )));
        }
        if o.jump_threshold_m.is_nan() || o.jump_threshold_m <= 0.0 {
            return Err(invalid(format!(
                "jump threshold must be > 0, got {} m",
                o.jump_threshold_m
            )));
        }
        let n_half = n as usize;
        // A search error names the profiles (a garbled wheel file said only "at Y = 0 mm the
        // left wheel and its rail do not overlap").
        let named = |e: GeometryError| GeometryError::Table {
            profiles: profile_names(wheels, rails),
            source: Box::new(e),
        };
        let mut search = Self::search(wheels, rails, &o).map_err(named)?;
        let y_of = |i: usize| (i as f64 - n_half as f64) * o.step_m;
        let mut rows = vec![search.solve(0.0, 0.0, None).map_err(named)?; 2 * n_half + 1];
        let mut reach_m = [o.y_max_m; 2];
        for (side, dir) in [(1usize, 1i64), (0, -1)] {
            for k in 1..=n_half {
                let i = (n_half as i64 + dir * k as i64) as usize;
                let prev = |j: usize| rows[(n_half as i64 + dir * (k - j) as i64) as usize];
                let warm = if k >= 2 {
                    let (a, b) = (prev(1), prev(2));
                    (2.0 * a.z_m - b.z_m, 2.0 * a.roll_rad - b.roll_rad)
                } else {
                    (prev(1).z_m, prev(1).roll_rad)
                };
                match search.solve(y_of(i), 0.0, Some(warm)) {
                    Ok(sol) => rows[i] = sol,
                    // Beyond the smallest reach the table ends here: the rows further out repeat
                    // the last solved one (as a lookup beyond the table's end does), and the
                    // dynamics treat a wheelset beyond the reach as beyond its flange.
                    Err(_) if (k - 1) as f64 * o.step_m >= MIN_REACH_M => {
                        reach_m[side] = (k - 1) as f64 * o.step_m;
                        let last = prev(1);
                        for k2 in k..=n_half {
                            rows[(n_half as i64 + dir * k2 as i64) as usize] = last;
                        }
                        break;
                    }
                    Err(e) => return Err(named(e)),
                }
            }
        }
        Ok(Self {
            wheels: wheels.clone(),
            rails: rails.clone(),
            opts: o,
            n_half,
            rows,
            reach_m,
        })
    }

    fn search(
        wheels: &WheelsetProfiles,
        rails: &RailPair,
        o: &TableOptions,
    ) -> Result<ContactSearch, GeometryError> {
        let mut s = o.search;
        s.second_point_tol_m = o.second_point_tol_m;
        ContactSearch::new(wheels, rails, &s)
    }

    /// Rebuilds for new wheel profiles (after wear), each row warm-started from the previous
    /// solution at the same Y (rows beyond a shortened reach stay copies of its last row, so the
    /// reach stays). On error the table is left unchanged.
    pub fn rebuild(&mut self, wheels: &WheelsetProfiles) -> Result<(), GeometryError> {
        let mut search = Self::search(wheels, &self.rails, &self.opts)?;
        let rows = self
            .rows
            .iter()
            .map(|r| search.solve(r.y_m, 0.0, Some((r.z_m, r.roll_rad))))
            .collect::<Result<Vec<_>, _>>()?;
        self.rows = rows;
        self.wheels = wheels.clone();
        Ok(())
    }

    /// The solution at `y_m` by linear interpolation between rows (O(1), no allocation).
    pub fn lookup(&self, y_m: f64) -> ContactSolution {
        let last = self.rows.len() - 1;
        let t = (y_m + self.opts.y_max_m) / self.opts.step_m;
        let t = if t.is_nan() {
            0.0
        } else {
            t.clamp(0.0, last as f64)
        };
        let i = (t.floor() as usize).min(last - 1);
        let w = t - i as f64;
        let (a, b) = (&self.rows[i], &self.rows[i + 1]);
        let lerp = |p: f64, q: f64| p + w * (q - p);
        ContactSolution {
            y_m: lerp(a.y_m, b.y_m),
            z_m: lerp(a.z_m, b.z_m),
            roll_rad: lerp(a.roll_rad, b.roll_rad),
            left: lerp_wheel(&a.left, &b.left, w),
            right: lerp_wheel(&a.right, &b.right, w),
            iterations: if w < 0.5 { a.iterations } else { b.iterations },
        }
    }

    /// How far the solved rows reach, negative and positive side (m, magnitudes): the half-range
    /// unless the contact search failed beyond [`MIN_REACH_M`] on that side.
    pub fn reach_m(&self) -> [f64; 2] {
        self.reach_m
    }

    /// The rows, sorted by Y, over the whole half-range: beyond a shortened reach
    /// ([`Self::reach_m`]) they are copies of the last solved row, its Y included (an index
    /// lookup beyond the reach sees the last contact). For anything that reads Y as data use
    /// [`Self::solved_rows`].
    pub fn rows(&self) -> &[ContactSolution] {
        &self.rows
    }

    /// The rows the contact search solved, sorted by Y, strictly increasing: the rows within
    /// `[−reach_m[0], reach_m[1]]`.
    pub fn solved_rows(&self) -> &[ContactSolution] {
        let k = |r: f64| ((r / self.opts.step_m).round() as usize).min(self.n_half);
        &self.rows[self.n_half - k(self.reach_m[0])..=self.n_half + k(self.reach_m[1])]
    }

    /// The options the table was built with.
    pub fn options(&self) -> &TableOptions {
        &self.opts
    }

    /// The wheel profiles of the current rows.
    pub fn wheels(&self) -> &WheelsetProfiles {
        &self.wheels
    }

    /// The rails.
    pub fn rails(&self) -> &RailPair {
        &self.rails
    }

    /// Equivalent parameters per row.
    pub fn equivalent(&self) -> Vec<EquivalentParams> {
        // The grid always holds Y = 0 and ≥ 3 rows, the only failure conditions.
        equivalent_params(self.solved_rows()).unwrap_or_default()
    }

    /// (Y, Δr) of the solved rows (m).
    pub fn dr_series(&self) -> (Vec<f64>, Vec<f64>) {
        self.solved_rows()
            .iter()
            .map(|r| {
                (
                    r.y_m,
                    r.left.main().rolling_radius_m - r.right.main().rolling_radius_m,
                )
            })
            .unzip()
    }

    /// Equivalent conicity (EN 15302 integration method) at each amplitude (m); NaN where
    /// [`Self::try_conicity`] fails (amplitude beyond the table).
    pub fn conicity(&self, amplitudes_m: &[f64]) -> Vec<f64> {
        let (y, dr) = self.dr_series();
        amplitudes_m
            .iter()
            .map(|&a| {
                equivalent_conicity(&y, &dr, a, ConicityMethod::Integration).unwrap_or(f64::NAN)
            })
            .collect()
    }

    /// Equivalent conicity at each amplitude (m) by the chosen method, or the first error.
    pub fn try_conicity(
        &self,
        amplitudes_m: &[f64],
        method: ConicityMethod,
    ) -> Result<Vec<f64>, GeometryError> {
        let (y, dr) = self.dr_series();
        let reach = self.reach_m[0].min(self.reach_m[1]);
        amplitudes_m
            .iter()
            .map(|&a| {
                if a >= reach {
                    return Err(GeometryError::Conicity {
                        amplitude_m: a,
                        what: format!("amplitude beyond the table's ±{} mm", reach * 1e3),
                    });
                }
                equivalent_conicity(&y, &dr, a, method)
            })
            .collect()
    }

    /// Smallest |Y| (signed as Y) where the left / right wheel has a contact point with contact
    /// angle above 0.5 rad (flange contact); left searched at Y ≥ 0, right at Y ≤ 0.
    pub fn flange_contact_y_m(&self) -> (Option<f64>, Option<f64>) {
        let flange = |w: &WheelContact| {
            w.points[..w.n_points as usize]
                .iter()
                .any(|p| p.contact_angle_rad > 0.5)
        };
        let c = self.n_half;
        let left = self.rows[c..]
            .iter()
            .find(|r| flange(&r.left))
            .map(|r| r.y_m);
        let right = self.rows[..=c]
            .iter()
            .rev()
            .find(|r| flange(&r.right))
            .map(|r| r.y_m);
        (left, right)
    }

    /// Discontinuities of the main contact position on the wheel. Rows whose positions differ by
    /// more than the threshold are candidates; each is bisected in Y (down to 1e-12 m) with the
    /// contact search, and kept only if the change stays above half the threshold — a steep but
    /// continuous change (e.g. the other wheel while one flange climbs) shrinks away. The
    /// reported Y interval is the narrowed one.
    pub fn jumps(&self) -> Vec<ContactJump> {
        let mut out = Vec::new();
        let Ok(mut search) = Self::search(&self.wheels, &self.rails, &self.opts) else {
            return out;
        };
        let thr = self.opts.jump_threshold_m;
        for side in [Side::Left, Side::Right] {
            let pos = |c: &ContactSolution| c.wheel(side).main().y_wheel_m;
            for w in self.rows.windows(2) {
                let (mut a, mut b) = (w[0], w[1]);
                if (pos(&b) - pos(&a)).abs() <= thr {
                    continue;
                }
                while b.y_m - a.y_m > 1e-12 {
                    let mid = 0.5 * (a.y_m + b.y_m);
                    let Ok(m) = search.solve(mid, 0.0, Some((a.z_m, a.roll_rad))) else {
                        break;
                    };
                    if (pos(&m) - pos(&a)).abs() > (pos(&b) - pos(&m)).abs() {
                        b = m;
                    } else {
                        a = m;
                    }
                    if (pos(&b) - pos(&a)).abs() <= 0.5 * thr {
                        break;
                    }
                }
                if (pos(&b) - pos(&a)).abs() > 0.5 * thr {
                    let (p, q) = (a.wheel(side).main(), b.wheel(side).main());
                    out.push(ContactJump {
                        side,
                        y_from_m: a.y_m,
                        y_to_m: b.y_m,
                        y_wheel_m: (p.y_wheel_m, q.y_wheel_m),
                        y_rail_m: (p.y_rail_m, q.y_rail_m),
                    });
                }
            }
        }
        out
    }

    /// Runs of rows where a wheel has two contact points.
    pub fn two_point_intervals(&self) -> Vec<TwoPointInterval> {
        let mut out = Vec::new();
        for side in [Side::Left, Side::Right] {
            let mut start: Option<f64> = None;
            let mut last = 0.0;
            for r in &self.rows {
                if r.wheel(side).n_points == 2 {
                    start.get_or_insert(r.y_m);
                    last = r.y_m;
                } else if let Some(s) = start.take() {
                    out.push(TwoPointInterval {
                        side,
                        y_start_m: s,
                        y_end_m: last,
                    });
                }
            }
            if let Some(s) = start {
                out.push(TwoPointInterval {
                    side,
                    y_start_m: s,
                    y_end_m: last,
                });
            }
        }
        out
    }
}

fn curvature(rho: f64) -> f64 {
    if rho.is_infinite() { 0.0 } else { 1.0 / rho }
}

fn radius(kappa: f64) -> f64 {
    if kappa == 0.0 {
        f64::INFINITY
    } else {
        1.0 / kappa
    }
}

fn lerp_point(p: &ContactPoint, q: &ContactPoint, w: f64) -> ContactPoint {
    let l = |a: f64, b: f64| a + w * (b - a);
    ContactPoint {
        y_wheel_m: l(p.y_wheel_m, q.y_wheel_m),
        y_rail_m: l(p.y_rail_m, q.y_rail_m),
        y_track_m: l(p.y_track_m, q.y_track_m),
        rolling_radius_m: l(p.rolling_radius_m, q.rolling_radius_m),
        contact_angle_rad: l(p.contact_angle_rad, q.contact_angle_rad),
        wheel_transverse_radius_m: radius(l(
            curvature(p.wheel_transverse_radius_m),
            curvature(q.wheel_transverse_radius_m),
        )),
        rail_transverse_radius_m: radius(l(
            curvature(p.rail_transverse_radius_m),
            curvature(q.rail_transverse_radius_m),
        )),
        gap_m: l(p.gap_m, q.gap_m),
    }
}

fn lerp_wheel(a: &WheelContact, b: &WheelContact, w: f64) -> WheelContact {
    let main = lerp_point(&a.points[0], &b.points[0], w);
    let near = if w < 0.5 { a } else { b };
    let second = match (a.n_points, b.n_points) {
        (2, 2) => Some(lerp_point(&a.points[1], &b.points[1], w)),
        _ if near.n_points == 2 => Some(near.points[1]),
        _ => None,
    };
    WheelContact {
        n_points: if second.is_some() { 2 } else { 1 },
        points: [main, second.unwrap_or(ContactPoint::EMPTY)],
    }
}
