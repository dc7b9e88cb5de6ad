//! The study's class figures (SPEC §8 "class populations for methods II–IV"), from the runs'
//! stored `lateral.csv` and `classes.csv`: for each distinct lap (runs whose leading wheelset
//! saw the same lateral-displacement histogram ran the same dynamics) the histogram of that
//! lap's Y with every method's class boundaries marked, above each class's share of the leading
//! wheelset's wear, one series per method (the first run of each method on that lap).

use super::figure::{Figure, FigureError, Panel, Series, Style, save};
use super::wear_figures::{boundaries_mm, segments, steps, verticals, with_headroom};
use crate::study::RunResult;
use std::path::Path;

/// A run on a lap: (label, method, results).
type Member<'a> = (&'a str, &'a str, &'a RunResult);
/// Histogram bins (lower, upper edge mm, samples).
type Bins = Vec<(f64, f64, f64)>;

/// At most this many figures (distinct laps), in plan order.
pub const MAX_FIGURES: usize = 6;

/// Histogram bins of the leading wheelset: (lower, upper edge mm, samples).
fn leading_histogram(r: &RunResult) -> Bins {
    r.lateral
        .iter()
        .filter(|row| row.len() >= 4 && row[0] == 1.0)
        .map(|row| (row[1], row[2], row[3]))
        .collect()
}

/// Each leading-wheelset class's (y_min, y_max) (mm) and share (%) of the wheelset's lap wear:
/// the two wheels' shares weighted by their lap masses from summary.json; NaN when unknown.
fn leading_classes(r: &RunResult) -> Vec<(f64, f64, f64)> {
    let tot = |k: usize| {
        r.number(&format!("/per_wheel/{k}/mass_mg_per_lap"))
            .unwrap_or(f64::NAN)
    };
    let (tl, tr) = (tot(0), tot(1));
    r.classes
        .iter()
        .filter(|c| c.len() >= 6 && c[1] == 1.0)
        .map(|c| {
            let share = if c.len() >= 10 {
                100.0 * (c[8] * tl + c[9] * tr) / (tl + tr)
            } else {
                f64::NAN
            };
            (c[2], c[3], share)
        })
        .collect()
}

/// The class figures (`classes`, `classes_2`, …) with their captions; none when no run has
/// classes and a lap histogram.
pub fn classes(
    dir: &Path,
    runs: &[(&str, &RunResult)],
) -> Result<Vec<(String, String)>, FigureError> {
    // Distinct laps in plan order, each with the first run of every method on it.
    let mut laps: Vec<(Bins, Vec<Member>)> = Vec::new();
    for &(label, r) in runs {
        let h = leading_histogram(r);
        let method = r.summary["method"].as_str().unwrap_or("?");
        if h.is_empty() || r.classes.is_empty() {
            continue;
        }
        match laps.iter_mut().find(|(lh, _)| *lh == h) {
            Some((_, members)) => {
                if !members.iter().any(|m| m.1 == method) {
                    members.push((label, method, r));
                }
            }
            None => laps.push((h, vec![(label, method, r)])),
        }
    }
    let mut out = Vec::new();
    for (i, (h, members)) in laps.iter().take(MAX_FIGURES).enumerate() {
        let max = h.iter().map(|b| b.2).fold(0.0f64, f64::max);
        let mut hist = Panel::new(
            "lateral displacement Y of the leading wheelset (mm)",
            "samples per 0.1 mm",
        );
        for (k, (label, method, r)) in members.iter().enumerate() {
            let ranges: Vec<(f64, f64)> = leading_classes(r).iter().map(|c| (c.0, c.1)).collect();
            hist.series.push(
                Series::line(
                    &format!("{method} boundaries ({label})"),
                    verticals(&boundaries_mm(&ranges), max * (1.0 - 0.12 * k as f64)),
                )
                .styled(Style::Dashed)
                .colored(k + 1),
            );
        }
        hist.series
            .push(Series::line("samples", steps(h)).colored(0));
        hist.y_range = Some(with_headroom(max, members.len() + 1));
        let mut share = Panel::new(
            "lateral displacement Y of the class's samples (mm)",
            "share of the leading wheelset's wear (%)",
        );
        let mut smax = 0.0f64;
        for (k, (_, method, r)) in members.iter().enumerate() {
            let segs = leading_classes(r);
            if segs.len() <= 1 {
                // Method I's one class holds all the wear: a 100 % line says nothing and would
                // flatten the others' shares.
                continue;
            }
            smax = segs
                .iter()
                .map(|s| s.2)
                .filter(|v| v.is_finite())
                .fold(smax, f64::max);
            share
                .series
                .push(Series::line(method, segments(&segs)).colored(k + 1));
        }
        share.y_range = Some(with_headroom(smax, members.len()));
        let stem = if i == 0 {
            "classes".to_string()
        } else {
            format!("classes_{}", i + 1)
        };
        let labels: Vec<&str> = members.iter().map(|m| m.0).collect();
        save(
            &Figure::new(
                "The lap's lateral displacement, the class boundaries and each class's wear",
                hist,
            )
            .stacked(share),
            dir,
            &stem,
        )?;
        out.push((
            stem,
            format!(
                "Lateral displacement of the leading wheelset over the lap, with the class \
                 boundaries of each method, above each class's share of the wear (runs: {})",
                labels.join(", ")
            ),
        ));
    }
    Ok(out)
}
