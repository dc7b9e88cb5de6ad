//! The report of a wheel-life ensemble (issue "Wheel life on a network"), written from its stored
//! [`LifeResults`] into a folder: `life.csv` (one row per member: how it ended, its draws, its
//! updates and wall time, each wheel's depth and gauge at its last update), the figures
//! (`figures/*.png|svg`, drawn by `life_figures`), and the pages `index.html` and `index.md`
//! (drawn by `life_page`). [`write_life_report`] returns the numbers as JSON for
//! `summary.json`: the spread of the lives, which limits and wheels ended them, the cases' shares.
//! The fan statistics the figures draw (members interpolated on a distance grid, their type-7
//! spread) are here too: [`fan_grid`], [`fan_stats`].

use super::figure::FigureError;
use super::life_figures;
use super::life_page;
use crate::life::results::{LifeResults, MemberEnd, MemberResult, Spread};
use crate::output::{OutputError, ensure_dir, write_atomic, write_csv_text};
use serde_json::{Map, Value, json};
use std::collections::BTreeMap;
use std::path::Path;

/// Distances of a fan chart's grid (0 to the longest member's last distance).
pub const FAN_GRID: usize = 201;

/// Fewest members at a distance for the band and median to be drawn there.
pub const FAN_MIN_MEMBERS: usize = 2;

/// What can go wrong writing the life report.
#[derive(Debug, thiserror::Error)]
pub enum LifeReportError {
    /// A figure could not be drawn.
    #[error(transparent)]
    Figure(#[from] FigureError),
    /// A file could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// What ended the members' lives, counted.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LifeSummary {
    /// Median and P10–P90 of the lives a limit ended (None: no such member).
    pub life: Option<Spread>,
    /// Members in all.
    pub members: usize,
    /// Members a limit ended.
    pub ended_by_limit: usize,
    /// Per limit kind (`Sh`, `Sd`, `qR`, `wear depth`): how many lives it ended.
    pub limits: BTreeMap<String, usize>,
    /// Per wheel: how many lives a limit on it ended.
    pub wheels: BTreeMap<String, usize>,
    /// Per limit kind, per wheel: how many lives.
    pub limit_wheels: BTreeMap<String, BTreeMap<String, usize>>,
    /// Censored members (0-based indices): the distance cap, pending, failed.
    pub cap: Vec<usize>,
    /// Members not run yet or interrupted.
    pub pending: Vec<usize>,
    /// Members whose run failed.
    pub failed: Vec<usize>,
}

/// The kind of a limit from its text: what precedes the value (`Sh = 36.40 mm > 36 mm` → `Sh`,
/// `wear depth 5.10 mm > 5 mm` → `wear depth`).
pub fn limit_kind(limit: &str) -> String {
    let end = limit
        .find(|c: char| c.is_ascii_digit() || c == '=' || c == '<' || c == '>')
        .unwrap_or(limit.len());
    let k = limit[..end].trim();
    if k.is_empty() { limit.trim() } else { k }.to_string()
}

/// Counts how the members ended.
pub fn summarize(r: &LifeResults) -> LifeSummary {
    let mut s = LifeSummary {
        life: r.life_spread(),
        members: r.members.len(),
        ..LifeSummary::default()
    };
    for (i, m) in r.members.iter().enumerate() {
        match &m.end {
            MemberEnd::Limit { wheel, limit, .. } => {
                let kind = limit_kind(limit);
                s.ended_by_limit += 1;
                *s.limits.entry(kind.clone()).or_default() += 1;
                *s.wheels.entry(wheel.clone()).or_default() += 1;
                *s.limit_wheels
                    .entry(kind)
                    .or_default()
                    .entry(wheel.clone())
                    .or_default() += 1;
            }
            MemberEnd::Cap { .. } => s.cap.push(i),
            MemberEnd::Pending { .. } => s.pending.push(i),
            MemberEnd::Failed { .. } => s.failed.push(i),
        }
    }
    s
}

/// Status word of a member's end (as `life.csv` writes it).
pub fn status(end: &MemberEnd) -> &'static str {
    match end {
        MemberEnd::Limit { .. } => "limit",
        MemberEnd::Cap { .. } => "cap",
        MemberEnd::Failed { .. } => "failed",
        MemberEnd::Pending { .. } => "pending",
    }
}

/// The distance a member reached (km): its life, or where it stopped.
pub fn reached_km(m: &MemberResult) -> f64 {
    match &m.end {
        MemberEnd::Limit { life_km, .. } => *life_km,
        MemberEnd::Cap { distance_km }
        | MemberEnd::Pending { distance_km }
        | MemberEnd::Failed { distance_km, .. } => *distance_km,
    }
}

/// A number as a cell: shortest round-trip text, empty when absent or not finite.
fn cell(x: Option<f64>) -> String {
    x.filter(|v| v.is_finite())
        .map_or(String::new(), |v| v.to_string())
}

/// Parameter keys over all members, in the order first drawn.
fn parameter_keys(r: &LifeResults) -> Vec<String> {
    let mut keys: Vec<String> = Vec::new();
    for (k, _) in r.members.iter().flat_map(|m| &m.draws.parameters) {
        if !keys.contains(k) {
            keys.push(k.clone());
        }
    }
    keys
}

/// The rows of `life.csv`: header and one row per member (cases numbered from 1 in
/// `seed_case<c>`; wheels as labelled in `r.wheels`).
pub fn life_table(r: &LifeResults) -> (Vec<String>, Vec<Vec<String>>) {
    let keys = parameter_keys(r);
    let mut h: Vec<String> = [
        "member",
        "status",
        "life_km",
        "limit_wheel",
        "limit",
        "distance_km",
        "friction",
    ]
    .map(String::from)
    .to_vec();
    h.extend(r.wheels.iter().map(|w| format!("radius_offset_{w}_mm")));
    h.extend(keys.iter().map(|k| format!("param_{k}")));
    h.extend((1..=r.cases.len()).map(|c| format!("seed_case{c}")));
    h.extend(["updates", "fallback_updates", "wall_s"].map(String::from));
    for w in &r.wheels {
        h.extend(["max_depth", "sd", "sh", "qr"].map(|q| format!("{q}_{w}_mm")));
    }
    // The median change of the per-lap wear between updates (`EvolutionRow::wear_rate_change`):
    // above 0.5 the member's update step outran the wear–dynamics feedback.
    h.push("wear_rate_change_median".into());
    let rows = r
        .members
        .iter()
        .map(|m| {
            let (wheel, limit) = match &m.end {
                MemberEnd::Limit { wheel, limit, .. } => (wheel.clone(), limit.clone()),
                _ => (String::new(), String::new()),
            };
            let d = &m.draws;
            let mut row = vec![
                d.member.to_string(),
                status(&m.end).into(),
                cell(m.life_km()),
                wheel,
                limit,
                cell(Some(reached_km(m))),
                cell(d.friction),
            ];
            let offset = |k: usize| d.radius_offset_m.get(k / 2).map(|p| p[k % 2] * 1e3);
            row.extend((0..r.wheels.len()).map(|k| cell(offset(k))));
            let param = |key: &String| d.parameters.iter().find(|p| &p.0 == key).map(|p| p.1);
            row.extend(keys.iter().map(|k| cell(param(k))));
            let seed = |c: usize| d.irregularity_seeds.get(c).copied().flatten();
            row.extend(
                (0..r.cases.len()).map(|c| seed(c).map_or(String::new(), |s| s.to_string())),
            );
            row.push(m.evolution.len().saturating_sub(1).to_string());
            row.push(m.fallback_updates.to_string());
            row.push(cell(Some(m.wall_s)));
            let last = m.evolution.last();
            for k in 0..r.wheels.len() {
                let x = last.and_then(|e| e.wheels.get(k / 2)).map(|p| p[k % 2]);
                row.push(cell(x.map(|x| x.max_depth_m * 1e3)));
                row.extend([x.map(|x| x.sd_mm), x.map(|x| x.sh_mm), x.map(|x| x.qr_mm)].map(cell));
            }
            let changes = crate::longterm::state::sorted_wear_rate_changes(&m.evolution);
            row.push(cell(changes.get(changes.len() / 2).copied()));
            row
        })
        .collect();
    (h, rows)
}

/// The curve's value at `x`, linear between its points (sorted by x); None outside its range
/// or where a neighbouring value is not finite.
pub fn interpolate(c: &[(f64, f64)], x: f64) -> Option<f64> {
    let (first, last) = (c.first()?, c.last()?);
    if !(x >= first.0 && x <= last.0) {
        return None;
    }
    let i = c.partition_point(|p| p.0 < x).min(c.len() - 1);
    let v = if c[i].0 <= x || i == 0 {
        c[i].1
    } else {
        let (a, b) = (c[i - 1], c[i]);
        a.1 + (x - a.0) / (b.0 - a.0) * (b.1 - a.1)
    };
    v.is_finite().then_some(v)
}

/// `n` distances from 0 to the longest curve's last distance; empty when no curve goes past 0.
pub fn fan_grid(curves: &[Vec<(f64, f64)>], n: usize) -> Vec<f64> {
    let end = curves
        .iter()
        .filter_map(|c| c.last())
        .map(|p| p.0)
        .fold(0.0, f64::max);
    if !end.is_finite() || end <= 0.0 || n < 2 {
        return Vec::new();
    }
    (0..n).map(|k| end * k as f64 / (n - 1) as f64).collect()
}

/// At each grid distance, the spread (type-7 median, P10, P90) of the curves that reach it
/// (interpolated linearly); None where none does.
pub fn fan_stats(curves: &[Vec<(f64, f64)>], grid: &[f64]) -> Vec<Option<Spread>> {
    grid.iter()
        .map(|&x| {
            let v: Vec<f64> = curves.iter().filter_map(|c| interpolate(c, x)).collect();
            Spread::of(&v)
        })
        .collect()
}

fn number(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

/// The report's numbers (for `summary.json`).
pub fn summary_json(r: &LifeResults, s: &LifeSummary, figures: &[life_figures::Drawn]) -> Value {
    let per_case = |f: &dyn Fn(usize) -> f64| -> Map<String, Value> {
        r.cases
            .iter()
            .enumerate()
            .map(|(c, x)| (x.name.clone(), number(f(c))))
            .collect()
    };
    let wear = r.case_share_of_wear();
    json!({
        "name": r.name,
        "life_km": s.life.map(|l| json!({"p10": l.p10, "median": l.median, "p90": l.p90, "n": l.n})),
        "members": s.members,
        "members_ended_by_limit": s.ended_by_limit,
        "censored": {"cap": s.cap.len(), "pending": s.pending.len(), "failed": s.failed.len()},
        "limits": s.limits,
        "wheels_ending_life": s.wheels,
        "case_share_of_wear": per_case(&|c| wear[c]),
        "case_share_of_distance": per_case(&|c| r.cases[c].share),
        "max_distance_km": number(r.max_distance_km),
        "figures": figures.iter().map(|f| f.stem.clone()).collect::<Vec<_>>(),
    })
}

/// Writes the life report into `out` (`life.csv`, `figures/`, `index.html`, `index.md`) and
/// returns its numbers. An empty ensemble, or members with only their initial state, still
/// give a report that says there is nothing to show.
pub fn write_life_report(out: &Path, r: &LifeResults) -> Result<Value, LifeReportError> {
    ensure_dir(out)?;
    let (h, rows) = life_table(r);
    let header: Vec<&str> = h.iter().map(String::as_str).collect();
    write_csv_text(&out.join("life.csv"), &header, rows)?;
    let figures = life_figures::all(&out.join("figures"), r)?;
    let s = summarize(r);
    let page = life_page::page(r, &s, &figures);
    write_atomic(&out.join("index.md"), life_page::markdown(&page).as_bytes())?;
    write_atomic(&out.join("index.html"), life_page::html(&page).as_bytes())?;
    Ok(summary_json(r, &s, &figures))
}
