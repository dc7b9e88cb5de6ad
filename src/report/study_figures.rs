//! The figures of a study report (SPEC §8), drawn from the runs' stored results: per comparison
//! group the wear depth per run, new versus worn profiles, the evolution of maximum depth,
//! conicity, Sd, Sh and qR with distance, and the trend of depth, Error% and wall time against the
//! varied quantity (the class figures are in `class_figures`).

use super::figure::{Figure, FigureError, Panel, Series, Style, save};
use crate::study::{GroupPlan, RunResult};
use std::path::Path;

/// A run as the figures see it: label, results, worn-area errors of the leading wheels (%).
pub struct Drawn<'a> {
    /// Label in the group.
    pub label: &'a str,
    /// The run's results.
    pub result: &'a RunResult,
    /// Error% of the leading left and right wheels against the reference.
    pub error_pct: [Option<f64>; 2],
    /// The trend key's value.
    pub x: Option<f64>,
}

fn xy(y: &[f64], v: &[f64]) -> Vec<(f64, f64)> {
    y.iter().copied().zip(v.iter().copied()).collect()
}

/// Wear depth of the leading wheels, one series per run (figure `<group>_wear_depth`).
pub fn wear_depth(dir: &Path, g: &GroupPlan, runs: &[Drawn]) -> Result<String, FigureError> {
    let mut panels = [
        Panel::new(
            "wheel 1L profile y (mm), flange at negative y",
            "depth 1L (mm)",
        ),
        Panel::new(
            "wheel 1R profile y (mm), flange at negative y",
            "depth 1R (mm)",
        ),
    ];
    for (i, r) in runs.iter().enumerate() {
        for (s, p) in panels.iter_mut().enumerate() {
            let c = &r.result.depth[s];
            p.series
                .push(Series::line(r.label, xy(&c.y_mm, &c.v_mm)).colored(i));
        }
    }
    let [a, b] = panels;
    let fig = Figure::new(&format!("{}: wear depth, leading wheelset", g.title), a).stacked(b);
    let stem = format!("{}_wear_depth", g.name);
    save(&fig, dir, &stem)?;
    Ok(stem)
}

/// New versus worn leading-wheel profiles (figure `<group>_worn_profiles`).
pub fn worn_profiles(dir: &Path, g: &GroupPlan, runs: &[Drawn]) -> Result<String, FigureError> {
    let mut panels = [
        Panel::new("wheel 1L profile y (mm)", "z 1L (mm), up"),
        Panel::new("wheel 1R profile y (mm)", "z 1R (mm), up"),
    ];
    for (s, p) in panels.iter_mut().enumerate() {
        if let Some(first) = runs.first() {
            let c = &first.result.profile_new[s];
            p.series.push(
                Series::line("new", xy(&c.y_mm, &c.v_mm))
                    .styled(Style::Dashed)
                    .colored(9),
            );
        }
        for (i, r) in runs.iter().enumerate() {
            let c = &r.result.profile_worn[s];
            p.series
                .push(Series::line(r.label, xy(&c.y_mm, &c.v_mm)).colored(i));
        }
    }
    let [a, b] = panels;
    let fig = Figure::new(&format!("{}: new versus worn profiles", g.title), a).stacked(b);
    let stem = format!("{}_worn_profiles", g.name);
    save(&fig, dir, &stem)?;
    Ok(stem)
}

/// Evolution with distance of the leading wheelset (figure `<group>_evolution`): max depth
/// (1L solid, 1R dashed), conicity at 3 mm, Sd, Sh, qR of 1L.
pub fn evolution(dir: &Path, g: &GroupPlan, runs: &[Drawn]) -> Result<String, FigureError> {
    let rows: [(&str, &str); 4] = [
        ("ws1_conicity_3mm", "equivalent conicity at 3 mm (-)"),
        ("1L_sd_mm", "flange thickness Sd 1L (mm)"),
        ("1L_sh_mm", "flange height Sh 1L (mm)"),
        ("1L_qr_mm", "qR 1L (mm)"),
    ];
    let mut depth = Panel::new("distance (km)", "max depth (mm): 1L solid, 1R dashed");
    let mut others: Vec<Panel> = rows
        .iter()
        .map(|(_, l)| Panel::new("distance (km)", l))
        .collect();
    for (i, r) in runs.iter().enumerate() {
        let Some(km) = r.result.evolution_column("distance_km") else {
            continue;
        };
        for (s, style) in [(0, Style::Line), (1, Style::Dashed)] {
            let col = format!("1{}_max_depth_mm", if s == 0 { "L" } else { "R" });
            if let Some(v) = r.result.evolution_column(&col) {
                let label = if s == 0 { r.label } else { "" };
                depth
                    .series
                    .push(Series::line(label, xy(&km, &v)).styled(style).colored(i));
            }
        }
        for (p, (col, _)) in others.iter_mut().zip(rows) {
            if let Some(v) = r.result.evolution_column(col) {
                p.series.push(Series::line("", xy(&km, &v)).colored(i));
            }
        }
    }
    let mut fig = Figure::new(
        &format!("{}: evolution with distance, leading wheelset", g.title),
        depth,
    );
    for p in others {
        fig = fig.stacked(p);
    }
    let stem = format!("{}_evolution", g.name);
    save(&fig, dir, &stem)?;
    Ok(stem)
}

/// Max depth, Error% and wall time against the group's varied quantity (figure `<group>_trend`).
pub fn trend(dir: &Path, g: &GroupPlan, runs: &[Drawn]) -> Result<Option<String>, FigureError> {
    let Some(key) = &g.trend else {
        return Ok(None);
    };
    let log = key == "multiplier";
    let x_label = if log {
        "log10 of the multiplier m (laps per update)".to_string()
    } else {
        key.clone()
    };
    let pts = |f: &dyn Fn(&Drawn) -> Option<f64>| -> Vec<(f64, f64)> {
        let mut v: Vec<(f64, f64)> = runs
            .iter()
            .filter_map(|r| {
                let x = r.x?;
                let x = if log { x.log10() } else { x };
                Some((x, f(r)?))
            })
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v
    };
    if pts(&|_| Some(0.0)).len() < 2 {
        return Ok(None);
    }
    let mut depth = Panel::new(&x_label, "max depth (mm)");
    let mut error = Panel::new(&x_label, "worn-area error vs reference (%)");
    for (s, name) in [(0, "1L"), (1, "1R")] {
        let ptr = format!("/max_depth_mm/{}", if s == 0 { "left" } else { "right" });
        let d = pts(&|r| r.result.number(&ptr));
        depth.series.push(Series::line(name, d.clone()).colored(s));
        depth.series.push(Series::points("", d).colored(s));
        let e = pts(&|r| r.error_pct[s]);
        if !e.is_empty() {
            error.series.push(Series::line(name, e.clone()).colored(s));
            error.series.push(Series::points("", e).colored(s));
        }
    }
    let mut wall = Panel::new(&x_label, "wall time (s)");
    let w = pts(&|r| r.result.number("/wall_s"));
    wall.series.push(Series::line("wall", w.clone()).colored(2));
    wall.series.push(Series::points("", w).colored(2));
    let mut fig = Figure::new(&format!("{}: trend against {key}", g.title), depth);
    if !error.series.is_empty() {
        fig = fig.stacked(error);
    }
    fig = fig.stacked(wall);
    let stem = format!("{}_trend", g.name);
    save(&fig, dir, &stem)?;
    Ok(Some(stem))
}
