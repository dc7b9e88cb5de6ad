//! The figures of a wheel-life ensemble, drawn from its stored [`LifeResults`] (never
//! recomputed): fan charts against distance (`fan_max_depth`, `fan_sd`, `fan_sh`, `fan_qr`,
//! `fan_conicity`: every member as a thin line, the median and the P10–P90 band of the members
//! still running, the reprofiling limit dashed), the members' lives (`life`) and each case's
//! share of the distance and of the wear (`case_shares`). The fan statistics are
//! `life::fan_stats`.

use super::figure::{Figure, FigureError, Panel, Series, Style, save};
use super::life::{FAN_GRID, FAN_MIN_MEMBERS, fan_grid, fan_stats};
pub use super::life_page::Drawn;
use crate::life::results::{LifeResults, MemberEnd, MemberResult, Spread};
use crate::longterm::limits::{DEPTH_MAX_MM, QR_MIN_MM, SD_MIN_MM, SH_MAX_MM};
use crate::longterm::{EvolutionRow, WheelRow, wheel_label};
use std::path::Path;

/// A quantity of the evolution rows a fan chart shows.
#[derive(Debug, Clone, Copy)]
pub struct Quantity {
    /// Figure stem.
    pub stem: &'static str,
    /// Name with unit.
    pub label: &'static str,
    /// Reprofiling limit: value (mm), parameter, sense (`≤` a largest, `≥` a smallest value).
    pub limit: Option<(f64, &'static str, &'static str)>,
    /// A wheel's value; None: a wheelset's equivalent conicity.
    pub wheel: Option<fn(&WheelRow) -> f64>,
}

/// The fan charts' quantities, in the report's order: max depth, Sd, Sh, qR, conicity.
pub const QUANTITIES: [Quantity; 5] = [
    Quantity {
        stem: "fan_max_depth",
        label: "max wear depth (mm)",
        limit: Some((DEPTH_MAX_MM, "depth", "≤")),
        wheel: Some(|x| x.max_depth_m * 1e3),
    },
    Quantity {
        stem: "fan_sd",
        label: "flange thickness Sd (mm)",
        limit: Some((SD_MIN_MM, "Sd", "≥")),
        wheel: Some(|x| x.sd_mm),
    },
    Quantity {
        stem: "fan_sh",
        label: "flange height Sh (mm)",
        limit: Some((SH_MAX_MM, "Sh", "≤")),
        wheel: Some(|x| x.sh_mm),
    },
    Quantity {
        stem: "fan_qr",
        label: "qR (mm)",
        limit: Some((QR_MIN_MM, "qR", "≥")),
        wheel: Some(|x| x.qr_mm),
    },
    Quantity {
        stem: "fan_conicity",
        label: "equivalent conicity at 3 mm (-)",
        limit: None,
        wheel: None,
    },
];

/// Which wheel (or wheelset) of a member a curve follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pick {
    /// One wheel: wheelset index (0-based), side (0 left, 1 right).
    Wheel(usize, usize),
    /// The vehicle's worst wheel at each update (max depth, min Sd, max Sh, min qR).
    Worst,
    /// A wheelset (conicity), 0-based.
    Wheelset(usize),
}

impl Quantity {
    /// The limit as it reads, e.g. `limit Sd ≥ 22 mm`.
    pub fn limit_text(&self) -> Option<String> {
        self.limit
            .map(|(v, what, sense)| format!("limit {what} {sense} {v} mm"))
    }

    /// The value of one evolution row (NaN where it does not exist or was not measured).
    pub fn value(&self, row: &EvolutionRow, pick: Pick) -> f64 {
        let nan = f64::NAN;
        match (self.wheel, pick) {
            (Some(f), Pick::Wheel(w, s)) => row.wheels.get(w).map_or(nan, |p| f(&p[s.min(1)])),
            (Some(f), Pick::Worst) => {
                // The worst is the one nearest its limit; f64::max and min skip NaN (a wheel
                // not measured), NaN only when all are.
                let vals = row.wheels.iter().flatten().map(f);
                match self.limit {
                    Some((_, _, "≥")) => vals.fold(nan, f64::min),
                    _ => vals.fold(nan, f64::max),
                }
            }
            (None, Pick::Wheelset(w)) => row.conicity_3mm.get(w).copied().flatten().unwrap_or(nan),
            _ => nan,
        }
    }
}

/// A member's curve (distance km, value) over its evolution rows.
pub fn curve(m: &MemberResult, q: &Quantity, pick: Pick) -> Vec<(f64, f64)> {
    m.evolution
        .iter()
        .map(|r| (r.distance_m * 1e-3, q.value(r, pick)))
        .collect()
}

/// A dashed straight line from `a` to `b` (the figure dashes every other segment).
fn dashed(a: (f64, f64), b: (f64, f64)) -> Vec<(f64, f64)> {
    (0..=60)
        .map(|k| {
            let t = k as f64 / 60.0;
            (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
        })
        .collect()
}

/// A y range over the finite values (and the limit) with room above for a legend.
fn range_with_legend(vals: impl Iterator<Item = f64>, entries: usize) -> Option<(f64, f64)> {
    let (lo, hi) = vals
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return None;
    }
    let span = if hi > lo {
        hi - lo
    } else {
        lo.abs().max(1.0) * 0.1
    };
    Some((lo - 0.04 * span, hi + span * 0.13 * (entries as f64 + 1.0)))
}

/// One fan panel; also the last distance where the band is drawn.
fn fan_panel(
    q: &Quantity,
    curves: &[Vec<(f64, f64)>],
    grid: &[f64],
    y_label: &str,
) -> (Panel, Option<f64>) {
    let stats = fan_stats(curves, grid);
    let mut p = Panel::new("distance (km)", y_label);
    for (i, c) in curves.iter().enumerate() {
        let label = if i == 0 { "members" } else { "" };
        p.series.push(
            Series::line(label, c.clone())
                .styled(Style::Thin)
                .colored(5),
        );
    }
    let shown = |s: &Option<Spread>| s.filter(|s| s.n >= FAN_MIN_MEMBERS);
    let rows: Vec<(f64, f64, f64)> = grid
        .iter()
        .zip(&stats)
        .map(|(&x, s)| shown(s).map_or((x, f64::NAN, f64::NAN), |s| (x, s.p10, s.p90)))
        .collect();
    let band_end = rows.iter().rev().find(|r| r.1.is_finite()).map(|r| r.0);
    p.series.push(Series::band("P10–P90", &rows).colored(0));
    let median = grid
        .iter()
        .zip(&stats)
        .map(|(&x, s)| (x, shown(s).map_or(f64::NAN, |s| s.median)));
    p.series
        .push(Series::line("median", median.collect()).colored(0));
    let mut vals: Vec<f64> = curves.iter().flatten().map(|c| c.1).collect();
    if let (Some((lim, ..)), Some(text), Some(&end)) = (q.limit, q.limit_text(), grid.last()) {
        p.series.push(
            Series::line(&text, dashed((0.0, lim), (end, lim)))
                .styled(Style::Dashed)
                .colored(1),
        );
        vals.push(lim);
    }
    p.y_range = range_with_legend(vals.into_iter(), 4);
    p.x_range = grid.last().map(|&e| (0.0, e * 1.02));
    (p, band_end)
}

/// The fan charts (those with something to show: a member past its initial row).
pub fn fan_figures(dir: &Path, r: &LifeResults) -> Result<Vec<Drawn>, FigureError> {
    let wheelsets = r
        .members
        .iter()
        .flat_map(|m| m.evolution.first())
        .map(|e| e.wheels.len())
        .fold(r.wheels.len().div_ceil(2), usize::max);
    let mut out = Vec::new();
    for q in &QUANTITIES {
        let picks: Vec<(Pick, String)> = if q.wheel.is_none() {
            vec![(Pick::Wheelset(0), "wheelset 1".into())]
        } else {
            let mut v = vec![
                (Pick::Wheel(0, 0), wheel_label(0, 0)),
                (Pick::Wheel(0, 1), wheel_label(0, 1)),
            ];
            if wheelsets > 1 {
                v.push((Pick::Worst, "worst wheel".into()));
            }
            v
        };
        let mut panels = Vec::new();
        let mut band_end: Option<f64> = None;
        for (pick, name) in &picks {
            let curves: Vec<Vec<(f64, f64)>> =
                r.members.iter().map(|m| curve(m, q, *pick)).collect();
            let grid = fan_grid(&curves, FAN_GRID);
            if grid.is_empty() || !curves.iter().flatten().any(|c| c.1.is_finite()) {
                continue;
            }
            let (p, end) = fan_panel(q, &curves, &grid, &format!("{name}: {}", q.label));
            band_end = band_end.into_iter().chain(end).reduce(f64::max);
            panels.push(p);
        }
        let mut panels = panels.into_iter();
        let Some(first) = panels.next() else {
            continue;
        };
        let title = format!(
            "{}: {} against distance, {} members",
            r.name,
            q.label,
            r.members.len()
        );
        let fig = panels.fold(Figure::new(&title, first), Figure::stacked);
        save(&fig, dir, q.stem)?;
        let stops = match band_end {
            Some(x) => format!(
                "the band and median stop at {x:.0} km, past which fewer than {FAN_MIN_MEMBERS} members remain"
            ),
            None => format!("no distance has {FAN_MIN_MEMBERS} members, so there is no band"),
        };
        let limit = q
            .limit_text()
            .map_or(String::new(), |t| format!("; dashed: reprofiling {t}"));
        out.push(Drawn {
            stem: q.stem.into(),
            caption: format!(
                "{} against distance ({}): members, median and P10–P90 band; {stops}{limit}.",
                q.label,
                picks
                    .iter()
                    .map(|p| p.1.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            ),
        });
    }
    Ok(out)
}

/// Points of one kind of end: legend label, palette colour, (km, member index).
type Group = (&'static str, usize, Vec<(f64, f64)>);

/// `life`: each member's life (a point per member at y = its index), censored members at the
/// distance they reached, and the median, P10 and P90 of the lives.
pub fn life_figure(dir: &Path, r: &LifeResults) -> Result<Option<Drawn>, FigureError> {
    let n = r.members.len();
    if n == 0 {
        return Ok(None);
    }
    let mut groups: [Group; 4] = [
        ("life: a limit reached", 0, Vec::new()),
        ("censored: distance cap (life longer)", 2, Vec::new()),
        ("censored: pending (life longer)", 3, Vec::new()),
        ("censored: failed run", 1, Vec::new()),
    ];
    for (i, m) in r.members.iter().enumerate() {
        let (g, x) = match &m.end {
            MemberEnd::Limit { life_km, .. } => (0, *life_km),
            MemberEnd::Cap { distance_km } => (1, *distance_km),
            MemberEnd::Pending { distance_km } => (2, *distance_km),
            MemberEnd::Failed { distance_km, .. } => (3, *distance_km),
        };
        groups[g].2.push((x, i as f64));
    }
    let x_max = groups
        .iter()
        .flat_map(|g| g.2.iter().map(|p| p.0))
        .fold(0.0, f64::max);
    let x_max = if x_max > 0.0 { x_max } else { 1.0 };
    let top = n as f64 - 0.5;
    let mut p = Panel::new("distance (km)", "member");
    if let Some(s) = r.life_spread() {
        p.series.push(
            Series::line(
                &format!("median {:.0} km", s.median),
                vec![(s.median, -0.5), (s.median, top)],
            )
            .colored(4),
        );
        let mut q = dashed((s.p10, -0.5), (s.p10, top));
        q.push((f64::NAN, f64::NAN));
        q.extend(dashed((s.p90, -0.5), (s.p90, top)));
        let label = format!("P10 {:.0} km, P90 {:.0} km", s.p10, s.p90);
        p.series
            .push(Series::line(&label, q).styled(Style::Dashed).colored(4));
    }
    let entries = 2 + groups.iter().filter(|g| !g.2.is_empty()).count();
    for (label, color, pts) in groups.iter().filter(|g| !g.2.is_empty()) {
        if *color == 2 || *color == 3 {
            // A short tail to the right: the life is at least this long.
            let tail = pts
                .iter()
                .flat_map(|&(x, y)| [(x, y), (x + 0.05 * x_max, y), (f64::NAN, f64::NAN)]);
            p.series
                .push(Series::line("", tail.collect()).colored(*color));
        }
        let style = if *color == 0 {
            Style::Marks
        } else {
            Style::Rings
        };
        let dots = Series::points(label, pts.clone()).styled(style);
        p.series.push(dots.colored(*color));
    }
    p.x_range = Some((0.0, x_max * 1.1));
    p.y_range = Some((
        -0.5 - 0.02 * n as f64,
        top + (n as f64).max(1.0) * 0.13 * entries as f64,
    ));
    let fig = Figure::new(&format!("{}: wheel life of {n} members", r.name), p);
    save(&fig, dir, "life")?;
    Ok(Some(Drawn {
        stem: "life".into(),
        caption: "Each member's life (distance to the first reprofiling limit), one point per member; censored members as rings at the distance they reached (a tail to the right: the life is longer); vertical lines at the median (solid), P10 and P90 (dashed) of the lives ended by a limit.".into(),
    }))
}

/// `case_shares`: per case (numbered from 1), bars of its share of the distance and of the
/// wear (mass removed from all wheels over all members).
pub fn case_shares_figure(dir: &Path, r: &LifeResults) -> Result<Option<Drawn>, FigureError> {
    if r.cases.is_empty() {
        return Ok(None);
    }
    let wear = r.case_share_of_wear();
    let bars = |off: f64, share: &dyn Fn(usize) -> f64| -> Vec<(f64, f64, f64)> {
        (0..r.cases.len())
            .flat_map(|c| {
                let (x, h) = (c as f64 + 1.0 + off, 100.0 * share(c));
                [
                    (x - 0.18, 0.0, h),
                    (x + 0.18, 0.0, h),
                    (f64::NAN, f64::NAN, f64::NAN),
                ]
            })
            .collect()
    };
    let names = r
        .cases
        .iter()
        .enumerate()
        .map(|(c, x)| format!("{} = {}", c + 1, x.name));
    let mut x_label = format!("case: {}", names.collect::<Vec<_>>().join(", "));
    if x_label.chars().count() > 100 {
        x_label = "case number (names in the case-share table)".into();
    }
    let mut p = Panel::new(&x_label, "share (%)");
    p.series
        .push(Series::band("share of the distance", &bars(-0.2, &|c| r.cases[c].share)).colored(0));
    p.series
        .push(Series::band("share of the wear", &bars(0.2, &|c| wear[c])).colored(1));
    let max = r
        .cases
        .iter()
        .map(|c| 100.0 * c.share)
        .chain(wear.iter().map(|w| 100.0 * w))
        .fold(0.0, f64::max);
    p.y_range = Some((0.0, if max > 0.0 { max * 1.4 } else { 100.0 }));
    p.x_range = Some((0.4, r.cases.len() as f64 + 0.6));
    let title = format!("{}: the cases' shares of distance and wear", r.name);
    let fig = Figure::new(&title, p);
    save(&fig, dir, "case_shares")?;
    let none = if wear.iter().all(|w| w.is_nan()) {
        " No member removed any mass yet, so there are no wear bars."
    } else {
        ""
    };
    Ok(Some(Drawn {
        stem: "case_shares".into(),
        caption: format!(
            "Per case, its share of the distance (left bar) and of the mass worn off all wheels over all members (right bar).{none}"
        ),
    }))
}

/// Every figure with something to show, in the report's order.
pub fn all(dir: &Path, r: &LifeResults) -> Result<Vec<Drawn>, FigureError> {
    let mut v = fan_figures(dir, r)?;
    v.extend(life_figure(dir, r)?);
    v.extend(case_shares_figure(dir, r)?);
    Ok(v)
}
