//! The result files of a long-distance wear run (everything but the figures):
//! - `summary.json`: method, distance, iterations, wall time, leading-wheelset max depth and worn
//!   area (`left`/`right`), `per_wheel` for every wheel, conicity at 3 mm initial/final, final
//!   flange thickness, plus the caller's keys;
//! - `wear_left.csv`, `wear_right.csv` (leading wheelset; `wear_ws{n}_{side}.csv` for the
//!   others): `y_mm,depth_mm`, total normal depth removed on the initial profile's points;
//! - `profile_left.csv`, `profile_right.csv` (`profile_ws{n}_{side}.csv`): the worn profiles;
//! - `profile_new_left.csv`, … : the profiles the run started from;
//! - `evolution.csv`: one row per update;
//! - `classes.csv` (methods I–IV): class, wheelset, Y range and representative Y, count, and
//!   the class's Tγ and share of each wheel's wear on the last evaluated lap;
//! - `lateral.csv`: histogram of the last evaluated lap's lateral displacement per wheelset;
//! - `sections.csv`: the last evaluated lap per track segment and wheel (see `sections`), and
//!   in the summary per wheel the lap averages `t_gamma_mean_n` and `mass_mg_per_lap`.

use super::depth::{DepthConvention, wear_depth, wear_depth_as};
use super::error::{LongtermError, wheel_label};
use super::run::WearRun;
use crate::output::{write_atomic, write_csv, write_json};
use serde_json::{Value, json};
use std::path::Path;

const SIDES: [&str; 2] = ["left", "right"];

/// Bin width of `lateral.csv` (m): 0.1 mm, half the width of method II's default classes.
pub const LATERAL_BIN_M: f64 = 1e-4;

fn io(e: crate::output::OutputError) -> LongtermError {
    LongtermError::Io(e.to_string())
}

fn stem(kind: &str, w: usize, side: usize) -> String {
    if w == 0 {
        format!("{kind}_{}.csv", SIDES[side])
    } else {
        format!("{kind}_ws{}_{}.csv", w + 1, SIDES[side])
    }
}

/// A closed-loop update whose per-lap wear differs from the previous update's by more than this
/// ([`super::state::wear_rate_change`]) extrapolated a wear rate that did not hold: counted in
/// the summary's `wear_rate_change.updates_over_0_5`.
pub const COARSE_STEP_CHANGE: f64 = 0.5;

/// `evolution.csv` column names for `n` wheelsets.
pub fn evolution_header(n: usize) -> Vec<String> {
    let mut h = vec![
        "iteration".into(),
        "distance_km".into(),
        "multiplier".into(),
    ];
    for w in 0..n {
        for side in 0..2 {
            let l = wheel_label(w, side);
            for c in [
                "step_max_depth_mm",
                "max_depth_mm",
                "worn_area_mm2",
                "sh_mm",
                "sd_mm",
                "qr_mm",
            ] {
                h.push(format!("{l}_{c}"));
            }
        }
        h.push(format!("ws{}_conicity_3mm", w + 1));
    }
    h.push("wear_rate_change".into());
    h
}

/// Writes the result files into `dir` and returns the summary (with `extra`'s keys merged),
/// depths as normal depths.
pub fn write_results(dir: &Path, run: &WearRun, extra: Value) -> Result<Value, LongtermError> {
    write_results_as(dir, run, extra, DepthConvention::Normal)
}

#[allow(clippy::needless_range_loop)] // wheel index w and side index both address several arrays
/// [`write_results`] with `max_depth_mm` and `wear_*.csv` in the depth `convention`; the
/// summary holds both conventions' maxima (`max_depth_mm_normal`, `max_depth_mm_vertical`)
/// and names the one reported (`depth_convention`).
pub fn write_results_as(
    dir: &Path,
    run: &WearRun,
    extra: Value,
    convention: DepthConvention,
) -> Result<Value, LongtermError> {
    let st = run.state();
    let sc = run.scenario();
    let nw = sc.wheels.len();
    let mut per_wheel = Vec::new();
    // (wheel, the first update past a limit) of every wheel that passed one.
    let mut limits = Vec::new();
    for w in 0..nw {
        for side in 0..2 {
            let cur = if side == 0 {
                &sc.wheels[w].left
            } else {
                &sc.wheels[w].right
            };
            let d = wear_depth_as(&run.initial_profiles()[w][side], cur, convention);
            let dn = wear_depth(&run.initial_profiles()[w][side], cur);
            let dv = wear_depth_as(
                &run.initial_profiles()[w][side],
                cur,
                DepthConvention::Vertical,
            );
            let rows = d
                .y_m
                .iter()
                .zip(&d.depth_m)
                .map(|(y, v)| vec![y * 1e3, v * 1e3]);
            write_csv(
                &dir.join(stem("wear", w, side)),
                &["y_mm", "depth_mm"],
                rows,
            )
            .map_err(io)?;
            write_atomic(&dir.join(stem("profile", w, side)), cur.to_csv().as_bytes())
                .map_err(io)?;
            write_atomic(
                &dir.join(stem("profile_new", w, side)),
                run.initial_profiles()[w][side].to_csv().as_bytes(),
            )
            .map_err(io)?;
            let limit = super::limits::first_reached(&st.evolution, w, side);
            let lap = run.lap_trace();
            let k = 2 * w + side;
            let g0 = run.initial_profiles()[w][side].wheel_gauge();
            let g = cur.wheel_gauge();
            per_wheel.push(json!({
                "wheel": wheel_label(w, side),
                "wheelset": w + 1,
                "side": SIDES[side],
                "max_depth_mm": d.max_depth_m * 1e3,
                "max_depth_mm_normal": dn.max_depth_m * 1e3,
                "max_depth_mm_vertical": dv.max_depth_m * 1e3,
                "worn_area_mm2": d.worn_area_m2 * 1e6,
                "flange_thickness_mm_initial": g0.as_ref().map(|g| g.flange_thickness_mm).ok(),
                "flange_thickness_mm_final": g.as_ref().map(|g| g.flange_thickness_mm).ok(),
                "flange_height_mm_final": g.as_ref().map(|g| g.flange_height_mm).ok(),
                "qr_mm_final": g.as_ref().map(|g| g.qr_mm).ok(),
                // The last evaluated lap (null when this session evaluated none).
                "t_gamma_mean_n": lap.map(|t| t.t_gamma_mean_n(k)),
                "mass_mg_per_lap": lap.map(|t| t.mass_mg_per_lap(k)),
                // The first update past a reprofiling limit (EN 15313), or null.
                "reprofiling_limit": limit
                    .as_ref()
                    .map(|l| json!({"distance_km": l.distance_km, "what": l.what})),
            }));
            if let Some(l) = limit {
                limits.push((wheel_label(w, side), l));
            }
        }
    }
    let hdr = evolution_header(nw);
    let hdr: Vec<&str> = hdr.iter().map(String::as_str).collect();
    let rows = st.evolution.iter().map(|r| {
        let mut v = vec![r.iteration as f64, r.distance_m * 1e-3, r.multiplier];
        for (w, pair) in r.wheels.iter().enumerate() {
            for x in pair {
                v.extend([
                    x.step_max_depth_m * 1e3,
                    x.max_depth_m * 1e3,
                    x.worn_area_m2 * 1e6,
                    x.sh_mm,
                    x.sd_mm,
                    x.qr_mm,
                ]);
            }
            v.push(r.conicity_3mm[w].unwrap_or(f64::NAN));
        }
        v.push(r.wear_rate_change.unwrap_or(f64::NAN));
        v
    });
    write_csv(&dir.join("evolution.csv"), &hdr, rows).map_err(io)?;
    if st.options.method.uses_classes() && !run.classes().is_empty() {
        // What each class did on the last evaluated lap (NaN when this session evaluated none).
        let lap = run.lap_trace().filter(|t| !t.classes.is_empty());
        let rows = run.classes().iter().enumerate().flat_map(|(w, cs)| {
            cs.iter().enumerate().map(move |(k, c)| {
                let did = |f: &dyn Fn(&super::sections::LapTrace, usize) -> f64, side| {
                    lap.map_or(f64::NAN, |t| f(t, side))
                };
                let t_gamma =
                    |t: &super::sections::LapTrace, side: usize| t.classes[w][k][side].t_gamma_n;
                let share = |t: &super::sections::LapTrace, side| t.class_share(w, k, side);
                vec![
                    (k + 1) as f64,
                    (w + 1) as f64,
                    c.y_range_m.0 * 1e3,
                    c.y_range_m.1 * 1e3,
                    c.y_rel_m * 1e3,
                    c.count as f64,
                    did(&t_gamma, 0),
                    did(&t_gamma, 1),
                    did(&share, 0),
                    did(&share, 1),
                ]
            })
        });
        write_csv(
            &dir.join("classes.csv"),
            &[
                "class",
                "wheelset",
                "y_min_mm",
                "y_max_mm",
                "y_mm",
                "count",
                "t_gamma_left_n",
                "t_gamma_right_n",
                "share_of_wear_left",
                "share_of_wear_right",
            ],
            rows,
        )
        .map_err(io)?;
    }
    if let Some(t) = run.lap_trace() {
        // The lap's lateral displacement per wheelset in 0.1 mm bins (the class figures).
        let rows = t.y_rel_m.iter().enumerate().flat_map(|(w, y)| {
            super::sections::histogram(y, LATERAL_BIN_M)
                .into_iter()
                .map(move |(lo, hi, n)| vec![(w + 1) as f64, lo * 1e3, hi * 1e3, n as f64])
        });
        write_csv(
            &dir.join("lateral.csv"),
            &["wheelset", "y_min_mm", "y_max_mm", "samples"],
            rows,
        )
        .map_err(io)?;
    }
    if let Some(t) = run.lap_trace() {
        let x: Vec<f64> = (sc.model.wheelsets.iter())
            .map(|w| sc.model.bodies[w.body].x_m)
            .collect();
        let rows = super::sections::sections(t, &sc.track, &x);
        crate::output::write_csv_text(
            &dir.join("sections.csv"),
            &super::sections::SECTIONS_HEADER,
            super::sections::section_fields(&rows),
        )
        .map_err(io)?;
    }
    let first = st.evolution.first();
    let last = st.evolution.last();
    let lr = |f: &dyn Fn(usize) -> Value| json!({"left": f(0), "right": f(1)});
    let mut summary = json!({
        "method": st.options.method.name(),
        "distance_km": st.distance_m() * 1e-3,
        "iterations": st.iteration,
        "laps": st.laps_done,
        "lap_m": st.lap_m,
        "speed_mps": st.options.speed_mps,
        "step": st.options.step,
        "wall_s": st.wall_s,
        "stage_wall_s": {
            "dynamics": st.stage_s.dynamics_s,
            "wear": st.stage_s.wear_s,
            "profile_update": st.stage_s.profile_update_s,
            "tables": st.stage_s.tables_s,
        },
        "max_depth_mm": lr(&|s| per_wheel[s]["max_depth_mm"].clone()),
        "depth_convention": convention.name(),
        "max_depth_mm_normal": lr(&|s| per_wheel[s]["max_depth_mm_normal"].clone()),
        "max_depth_mm_vertical": lr(&|s| per_wheel[s]["max_depth_mm_vertical"].clone()),
        "worn_area_mm2": lr(&|s| per_wheel[s]["worn_area_mm2"].clone()),
        "flange_thickness_mm_final": lr(&|s| per_wheel[s]["flange_thickness_mm_final"].clone()),
        "t_gamma_mean_n": lr(&|s| per_wheel[s]["t_gamma_mean_n"].clone()),
        "conicity_3mm_initial": first.and_then(|r| r.conicity_3mm[0]),
        "conicity_3mm_final": last.and_then(|r| r.conicity_3mm[0]),
        "conicity_3mm_per_wheelset": {
            "initial": first.map(|r| r.conicity_3mm.clone()),
            "final": last.map(|r| r.conicity_3mm.clone()),
        },
        // The run ended at a reprofiling limit before its distance (see `limits`).
        "stopped_at_reprofiling_limit": st.stopped_at_limit().is_some(),
        // The earliest wheel past a reprofiling limit (see `limits`), or null.
        "reprofiling_limit": limits
            .iter()
            .min_by(|a, b| a.1.distance_km.total_cmp(&b.1.distance_km))
            .map(|(wheel, l)| json!({"distance_km": l.distance_km, "wheel": wheel, "what": l.what})),
        "per_wheel": per_wheel,
    });
    // Laps the default dynamics could not run (closed loop; see `run::FALLBACKS`).
    let fallbacks: Vec<Value> = st
        .evolution
        .iter()
        .filter_map(|r| {
            r.dynamics_fallback
                .as_ref()
                .map(|n| json!({"iteration": r.iteration, "note": n}))
        })
        .collect();
    if let (Some(m), false) = (summary.as_object_mut(), fallbacks.is_empty()) {
        m.insert("dynamics_fallbacks".into(), Value::Array(fallbacks));
    }
    // How much each update's per-lap wear differed from the one before (closed loop).
    let changes = super::state::sorted_wear_rate_changes(&st.evolution);
    if let (Some(m), false) = (summary.as_object_mut(), changes.is_empty()) {
        m.insert(
            "wear_rate_change".into(),
            json!({
                "median": changes[changes.len() / 2],
                "max": changes[changes.len() - 1],
                "updates_over_0_5": changes.iter().filter(|&&c| c > COARSE_STEP_CHANGE).count(),
                "updates": changes.len(),
            }),
        );
    }
    if let (Some(m), Value::Object(e)) = (summary.as_object_mut(), extra) {
        m.extend(e);
    }
    write_json(&dir.join("summary.json"), &summary).map_err(io)?;
    Ok(summary)
}
