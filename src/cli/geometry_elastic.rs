//! `wheelwear geometry --contact elastic`: the quasi-static elastic multi-point contact (SPEC §6)
//! on the rigid table's Y grid. At each Y the wheelset's height z and roll θ are solved
//! (`wheel_rail::elastic::static_pose`: nested bisection) so that each wheel carries the vertical
//! load `--wheel-load-n` (Σ_k N_k cos δ_k = W per wheel, the loading of the Manchester contact
//! benchmark); every minimum of the undeformed gap that then interpenetrates is a Hertz patch
//! (`wheel_rail::elastic_table`), with its load N = K δ^{3/2}.
//!
//! **Sweep.** Y = 0 is solved from the rigid pose; then each side is swept outward from Y = 0,
//! every Y starting from the previous Y's pose (a continuation along the quasi-static branch).
//! In deep flange contact that branch can fold (on S1002 / UIC60 1:40 around Y ≈ 6.3–6.5 mm: two
//! poses carry the same wheel loads, and past the fold the continued branch has none). Where the
//! continued solve finds no pose the row is solved afresh from the rigid pose (a jump to another
//! branch; `restart_y_mm` in summary.json lists those Y); where that fails too the row has no
//! solution (`unsolved_y_mm`): only its `y_mm` is written and the sweep goes on from the last
//! solved pose. Yaw is not modelled (the elastic table has no yaw dimension).
//!
//! **Columns.** The rigid mode's columns (`geometry::HEADER`) describe the elastic solution: z
//! and roll are the solved pose (z on the rigid table's datum), the "main" point of a wheel is
//! its most loaded patch and the "second" point the next loaded one (gap = the patch's vertical
//! gap, negative: interpenetration), the equivalent parameters follow from these main points,
//! `iterations` is 0. Then, per patch k = 1, 2, 3 and wheel, `y_wheel{k}`, `y_rail{k}` (profile
//! frames, the table minimum's positions), `delta{k}` (contact angle, roll included) and
//! `normal{k}` (kN). Patches are the loaded ones (N > 0) ordered along the wheel from the field
//! side toward the flange (profile y decreasing), so patch 1 is the outermost tread patch; a
//! cell is empty where a wheel has no patch k. A fourth loaded patch is counted in summary.json
//! (`rows_with_more_than_3_patches`), not written.

use super::geometry::{Case, HEADER, base_row};
use serde_json::json;
use std::path::Path;
use wheelwear::contact::Material;
use wheelwear::geometry::equivalent::equivalent_params;
use wheelwear::geometry::{
    ConicityMethod, ContactPoint, ContactSolution, EquivalentParams, GeometryError, GeometryTable,
    RailPair, Side, TableOptions, WheelContact, WheelsetProfiles, equivalent_conicity,
};
use wheelwear::output::write_csv_text;
use wheelwear::report::{Figure, Panel, Series, Style, save};
use wheelwear::wheel_rail::elastic::{RelativePose, place, static_pose};
use wheelwear::wheel_rail::elastic_table::{
    CH_RADIUS, CH_RAIL_CURV, CH_WHEEL_CURV, CH_Y_RAIL, CH_Y_WHEEL, ElasticTable,
};

/// Contact angle above which a loaded patch is a flange patch (rad): 45°. Tread patches of new
/// S1002 stay below 0.1 rad, the flank above 1.2 rad; the flange root's patch crosses 45° as it
/// climbs, so the onset is where the contact has moved onto the flank proper.
pub(super) const FLANGE_PATCH_ANGLE_RAD: f64 = std::f64::consts::FRAC_PI_4;
/// Patches per wheel written to the CSV.
const CSV_PATCHES: usize = 3;

/// One loaded patch of a wheel.
#[derive(Debug, Clone, Copy)]
pub(super) struct Patch {
    /// The point (profile positions, rolling radius, contact angle, radii, vertical gap).
    pub(super) point: ContactPoint,
    /// Normal load N (N).
    pub(super) normal_n: f64,
}

/// The static solution at one Y.
#[derive(Debug, Clone)]
pub(super) struct Solved {
    /// Height relative to the rigidly supported centred wheelset (m).
    z_m: f64,
    /// Roll (rad).
    roll_rad: f64,
    /// Solved afresh from the rigid pose because the continued solve found none.
    restarted: bool,
    /// Loaded patches of the left and right wheel, field side first.
    pub(super) wheels: [Vec<Patch>; 2],
}

/// One row of the sweep.
#[derive(Debug, Clone)]
pub(super) struct ElasticRow {
    /// Lateral displacement Y (m).
    pub(super) y_m: f64,
    /// `None` where no static pose was found.
    pub(super) solved: Option<Solved>,
}

/// The elastic solution of one inclination.
pub(super) struct ElasticCase {
    /// Vertical load per wheel (N).
    pub(super) wheel_load_n: f64,
    /// Rows on the rigid table's grid.
    pub(super) rows: Vec<ElasticRow>,
    /// The rows as rigid-style solutions (solved rows only, with their indices into `rows`).
    solutions: Vec<(usize, ContactSolution)>,
    /// Equivalent parameters of `solutions`.
    pub(super) equivalent: Vec<EquivalentParams>,
    /// Points of the elastic table whose curvatures needed the near-conformal floor.
    regularised_points: usize,
    /// Height of the rigidly supported centred wheelset on the rigid table's datum (m).
    z_ref_m: f64,
}

/// The loaded patches of both wheels at a pose, field side first.
fn patches(t: &ElasticTable, y_m: f64, z_m: f64, roll_rad: f64) -> Option<[Vec<Patch>; 2]> {
    let pose = RelativePose {
        y_m,
        z_m,
        roll_rad,
        ..Default::default()
    };
    let mut out = [Vec::new(), Vec::new()];
    for (side, o) in out.iter_mut().enumerate() {
        let (pp, n) = place(t, side, &pose)?;
        for p in &pp[..n] {
            let normal_n = p.normal_n();
            if normal_n <= 0.0 {
                continue;
            }
            let ch = &p.minimum.ch;
            let radius = |k: f64| if k == 0.0 { f64::INFINITY } else { 1.0 / k };
            o.push(Patch {
                point: ContactPoint {
                    y_wheel_m: ch[CH_Y_WHEEL],
                    y_rail_m: ch[CH_Y_RAIL],
                    y_track_m: if side == 0 { p.u_m } else { -p.u_m },
                    rolling_radius_m: ch[CH_RADIUS],
                    contact_angle_rad: p.contact_angle_rad,
                    wheel_transverse_radius_m: radius(ch[CH_WHEEL_CURV]),
                    rail_transverse_radius_m: radius(ch[CH_RAIL_CURV]),
                    gap_m: p.gap_m,
                },
                normal_n,
            });
        }
        o.sort_by(|a, b| b.point.y_wheel_m.total_cmp(&a.point.y_wheel_m));
    }
    Some(out)
}

/// A wheel's contact as the rigid columns show it: the most loaded patch, then the next.
fn wheel_contact(p: &[Patch]) -> WheelContact {
    let mut by_load: Vec<&Patch> = p.iter().collect();
    by_load.sort_by(|a, b| b.normal_n.total_cmp(&a.normal_n));
    let pt = |i: usize| by_load.get(i).map_or(ContactPoint::EMPTY, |q| q.point);
    WheelContact {
        n_points: by_load.len().clamp(1, 2) as u8,
        points: [pt(0), pt(1)],
    }
}

impl ElasticCase {
    /// Builds the elastic table of the wheelset and sweeps the static pose over the rigid
    /// table's Y grid (module doc) for `wheel_load_n` per wheel.
    pub(super) fn solve(
        rigid: &GeometryTable,
        wheels: &WheelsetProfiles,
        rails: &RailPair,
        opts: &TableOptions,
        wheel_load_n: f64,
    ) -> anyhow::Result<Self> {
        let t = ElasticTable::build(wheels, rails, opts, &Material::default())?;
        let ys: Vec<f64> = rigid.solved_rows().iter().map(|r| r.y_m).collect();
        let c = ys.partition_point(|&y| y < 0.0);
        anyhow::ensure!(
            c < ys.len() && ys[c] == 0.0,
            "the geometry table has no row at Y = 0"
        );
        let load = 2.0 * wheel_load_n;
        let mut poses: Vec<Option<(f64, f64, bool)>> = vec![None; ys.len()];
        poses[c] = static_pose(&t, 0.0, load, None).map(|(z, th)| (z, th, false));
        anyhow::ensure!(
            poses[c].is_some(),
            "--wheel-load-n {wheel_load_n:?}: no static pose of the centred wheelset carries this \
             load (too large for the penetrations the vertical bisection brackets, or too small \
             for its resolution)"
        );
        let outward: [Vec<usize>; 2] = [(c + 1..ys.len()).collect(), (0..c).rev().collect()];
        for idx in outward {
            let mut prev = poses[c].map(|(z, th, _)| (z, th));
            for i in idx {
                let pose = match static_pose(&t, ys[i], load, prev) {
                    Some((z, th)) => Some((z, th, false)),
                    None => static_pose(&t, ys[i], load, None).map(|(z, th)| (z, th, true)),
                };
                if let Some((z, th, _)) = pose {
                    prev = Some((z, th));
                }
                poses[i] = pose;
            }
        }
        let rows: Vec<ElasticRow> = ys
            .iter()
            .zip(&poses)
            .map(|(&y_m, p)| ElasticRow {
                y_m,
                solved: p.and_then(|(z_m, roll_rad, restarted)| {
                    Some(Solved {
                        z_m,
                        roll_rad,
                        restarted,
                        wheels: patches(&t, y_m, z_m, roll_rad)?,
                    })
                }),
            })
            .collect();
        let solutions: Vec<(usize, ContactSolution)> = rows
            .iter()
            .enumerate()
            .filter_map(|(i, r)| {
                let s = r.solved.as_ref()?;
                Some((
                    i,
                    ContactSolution {
                        y_m: r.y_m,
                        z_m: s.z_m + t.z_ref_m,
                        roll_rad: s.roll_rad,
                        left: wheel_contact(&s.wheels[0]),
                        right: wheel_contact(&s.wheels[1]),
                        iterations: 0,
                    },
                ))
            })
            .collect();
        let sol: Vec<ContactSolution> = solutions.iter().map(|(_, s)| *s).collect();
        let equivalent = equivalent_params(&sol)
            .map_err(|e| anyhow::anyhow!("elastic sweep around Y = 0: {e}"))?;
        Ok(Self {
            wheel_load_n,
            rows,
            solutions,
            equivalent,
            regularised_points: t.regularised_points,
            z_ref_m: t.z_ref_m,
        })
    }

    /// Equivalent conicity (EN 15302 integration) of the elastic Δr (main patches) at each
    /// amplitude (m); NaN beyond the solved range or the table's ±`reach_m`.
    pub(super) fn conicity(
        &self,
        amplitudes_m: &[f64],
        reach_m: f64,
    ) -> Result<Vec<f64>, GeometryError> {
        let y: Vec<f64> = self.equivalent.iter().map(|e| e.y_m).collect();
        let dr: Vec<f64> = self.equivalent.iter().map(|e| e.dr_m).collect();
        let lo = self.solved_range_m().map_or(0.0, |(a, b)| (-a).min(b));
        Ok(amplitudes_m
            .iter()
            .map(|&a| {
                if a >= reach_m.min(lo) {
                    return f64::NAN;
                }
                equivalent_conicity(&y, &dr, a, ConicityMethod::Integration).unwrap_or(f64::NAN)
            })
            .collect())
    }

    /// Smallest and largest Y of the contiguous solved run through Y = 0 (m).
    fn solved_range_m(&self) -> Option<(f64, f64)> {
        let c = self.rows.partition_point(|r| r.y_m < 0.0);
        self.rows.get(c)?.solved.as_ref()?;
        let hi = self.rows[c..]
            .iter()
            .take_while(|r| r.solved.is_some())
            .last()?;
        let lo = self.rows[..=c]
            .iter()
            .rev()
            .take_while(|r| r.solved.is_some())
            .last()?;
        Some((lo.y_m, hi.y_m))
    }

    /// The rows of the flanging wheel (left for Y ≥ 0, right for Y ≤ 0), outward from Y = 0.
    fn flanging(&self, side: Side) -> Vec<(f64, Option<&[Patch]>)> {
        let c = self.rows.partition_point(|r| r.y_m < 0.0);
        let (range, w): (Vec<&ElasticRow>, usize) = match side {
            Side::Left => (self.rows[c..].iter().collect(), 0),
            Side::Right => (self.rows[..=c].iter().rev().collect(), 1),
        };
        range
            .into_iter()
            .map(|r| (r.y_m, r.solved.as_ref().map(|s| s.wheels[w].as_slice())))
            .collect()
    }

    /// Flange-contact onset (m, signed as Y) of the left / right wheel: the first Y outward from
    /// 0 where that wheel has a loaded patch steeper than `FLANGE_PATCH_ANGLE_RAD`.
    pub(super) fn flange_contact_y_m(&self) -> (Option<f64>, Option<f64>) {
        let onset = |side| {
            self.flanging(side)
                .into_iter()
                .find(|(_, p)| p.is_some_and(|p| p.iter().any(is_flange)))
                .map(|(y, _)| y)
        };
        (onset(Side::Left), onset(Side::Right))
    }

    /// Y intervals (m, first and last row, outward order) where the flanging wheel has ≥ 2
    /// loaded patches; with `flange` only those where one of them is a flange patch.
    fn intervals(&self, side: Side, flange: bool) -> Vec<[f64; 2]> {
        let mut out = Vec::new();
        let mut run: Option<[f64; 2]> = None;
        for (y, p) in self.flanging(side) {
            let hit = p.is_some_and(|p| p.len() >= 2 && (!flange || p.iter().any(is_flange)));
            match (hit, run.as_mut()) {
                (true, Some(r)) => r[1] = y,
                (true, None) => run = Some([y, y]),
                (false, Some(_)) => out.extend(run.take()),
                (false, None) => {}
            }
        }
        out.extend(run);
        out
    }

    /// The headline numbers of summary.json (module doc; definitions written alongside).
    pub(super) fn summary(&self) -> serde_json::Value {
        let mm = |v: Option<f64>| v.map(|v| v * 1e3);
        let ivals = |side, flange| -> Vec<[f64; 2]> {
            self.intervals(side, flange)
                .into_iter()
                .map(|[a, b]| [a * 1e3, b * 1e3])
                .collect()
        };
        let (l, r) = self.flange_contact_y_m();
        let c = self.rows.partition_point(|r| r.y_m < 0.0);
        let y0 = self.rows.get(c).and_then(|r| r.solved.as_ref()).map(|s| {
            let list = |w: &[Patch]| -> Vec<serde_json::Value> {
                w.iter()
                    .map(|p| {
                        json!({
                            "y_wheel_mm": p.point.y_wheel_m * 1e3,
                            "y_rail_mm": p.point.y_rail_m * 1e3,
                            "y_track_mm": p.point.y_track_m * 1e3,
                            "delta_rad": p.point.contact_angle_rad,
                            "normal_kn": p.normal_n * 1e-3,
                        })
                    })
                    .collect()
            };
            json!({
                "z_mm": (s.z_m + self.z_ref_m) * 1e3,
                "roll_rad": s.roll_rad,
                "left": list(&s.wheels[0]),
                "right": list(&s.wheels[1]),
            })
        });
        let ys = |f: &dyn Fn(&ElasticRow) -> bool| -> Vec<f64> {
            self.rows
                .iter()
                .filter(|r| f(r))
                .map(|r| r.y_m * 1e3)
                .collect()
        };
        let more = self
            .rows
            .iter()
            .filter_map(|r| r.solved.as_ref())
            .filter(|s| s.wheels.iter().any(|w| w.len() > CSV_PATCHES))
            .count();
        json!({
            "contact": "elastic",
            "wheel_load_n": self.wheel_load_n,
            "flange_onset_definition": format!(
                "first Y outward from 0 where the flanging wheel (left for Y > 0, right for Y < 0) \
                 has a loaded patch (N > 0) with contact angle above {:.1} deg",
                FLANGE_PATCH_ANGLE_RAD.to_degrees()
            ),
            "flange_onset_y_mm": { "left": mm(l), "right": mm(r) },
            "two_patch_definition": "Y intervals [first, last table row] where the flanging \
                wheel carries two or more loaded patches (N > 0)",
            "two_patch_y_mm": {
                "left": ivals(Side::Left, false),
                "right": ivals(Side::Right, false),
            },
            "tread_and_flange_definition": "the same, where one of the loaded patches is a flange \
                patch (contact angle above the onset's angle)",
            "tread_and_flange_y_mm": {
                "left": ivals(Side::Left, true),
                "right": ivals(Side::Right, true),
            },
            "y0": y0,
            "solved_y_mm": self.solved_range_m().map(|(a, b)| [a * 1e3, b * 1e3]),
            "restart_y_mm": ys(&|r| r.solved.as_ref().is_some_and(|s| s.restarted)),
            "unsolved_y_mm": ys(&|r| r.solved.is_none()),
            "rows_with_more_than_3_patches": more,
            "regularised_points": self.regularised_points,
            "sweep": "Y = 0 from the rigid pose, then outward on each side from the previous \
                Y's pose; where that finds none, afresh from the rigid pose (restart_y_mm)",
        })
    }

    /// Writes geometry.csv: the rigid columns, then the patch columns (module doc).
    pub(super) fn write_csv(&self, path: &Path) -> anyhow::Result<()> {
        let mut header: Vec<String> = HEADER.iter().map(|s| s.to_string()).collect();
        for k in 1..=CSV_PATCHES {
            for q in ["y_wheel", "y_rail", "delta", "normal"] {
                let unit = match q {
                    "delta" => "rad",
                    "normal" => "kn",
                    _ => "mm",
                };
                for side in ["left", "right"] {
                    header.push(format!("{q}{k}_{side}_{unit}"));
                }
            }
        }
        let h: Vec<&str> = header.iter().map(String::as_str).collect();
        let mut eq = self.solutions.iter().zip(&self.equivalent).peekable();
        let mut lines = Vec::with_capacity(self.rows.len());
        for (i, r) in self.rows.iter().enumerate() {
            let mut cells: Vec<String> = Vec::with_capacity(h.len());
            let (Some(s), Some(((j, sol), e))) = (&r.solved, eq.peek()) else {
                cells.push((r.y_m * 1e3).to_string());
                cells.resize(h.len(), String::new());
                lines.push(cells);
                continue;
            };
            debug_assert_eq!(*j, i);
            cells.extend(base_row(sol, e).iter().map(f64::to_string));
            eq.next();
            for k in 0..CSV_PATCHES {
                let p = [s.wheels[0].get(k), s.wheels[1].get(k)];
                let f: [&dyn Fn(&Patch) -> f64; 4] = [
                    &|p| p.point.y_wheel_m * 1e3,
                    &|p| p.point.y_rail_m * 1e3,
                    &|p| p.point.contact_angle_rad,
                    &|p| p.normal_n * 1e-3,
                ];
                for g in f {
                    for q in p {
                        cells.push(q.map_or(String::new(), |q| g(q).to_string()));
                    }
                }
            }
            lines.push(cells);
        }
        write_csv_text(path, &h, lines)?;
        Ok(())
    }
}

fn is_flange(p: &Patch) -> bool {
    p.point.contact_angle_rad > FLANGE_PATCH_ANGLE_RAD
}

/// `patches.{png,svg}`: the loaded patches' positions on the wheel and their normal loads vs Y,
/// per wheel (points: patches appear and vanish, so they are not joined).
pub(super) fn elastic_figure(dir: &Path, cases: &[Case]) -> anyhow::Result<()> {
    let y_axis = "wheelset lateral displacement Y (mm, positive left)";
    let mut pos = Panel::new(
        y_axis,
        "patch position on the wheel y_w (mm, profile frame)",
    );
    let mut load = Panel::new(y_axis, "patch normal load N (kN)");
    let mut title = String::from("Elastic contact patches");
    for (i, c) in cases.iter().enumerate() {
        let Some(e) = &c.elastic else { continue };
        if i == 0 {
            title = format!(
                "Elastic contact patches, {} kN per wheel",
                e.wheel_load_n * 1e-3
            );
        }
        for (j, side) in [Side::Left, Side::Right].into_iter().enumerate() {
            let pts = |f: &dyn Fn(&Patch) -> f64| -> Vec<(f64, f64)> {
                e.rows
                    .iter()
                    .filter_map(|r| Some((r.y_m, r.solved.as_ref()?)))
                    .flat_map(|(y, s)| s.wheels[j].iter().map(move |p| (y * 1e3, f(p))))
                    .collect()
            };
            let lab = format!("{side} wheel, {}", c.label);
            pos = pos.with(
                Series::points(&lab, pts(&|p| p.point.y_wheel_m * 1e3))
                    .styled(Style::Points)
                    .colored(2 * i + j),
            );
            load = load.with(
                Series::points(&lab, pts(&|p| p.normal_n * 1e-3))
                    .styled(Style::Points)
                    .colored(2 * i + j),
            );
        }
    }
    save(&Figure::new(&title, pos).stacked(load), dir, "patches")?;
    Ok(())
}
