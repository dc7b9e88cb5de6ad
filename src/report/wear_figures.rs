//! Figures of one wear run's evaluated lap (from its [`LapTrace`], never recomputed): Tγ along
//! the lap per wheel with the track curvature beneath (`t_gamma`), and for the class methods the
//! lap's lateral-displacement histogram with the class boundaries marked above each class's
//! share of the wear (`classes`). Legends sit in headroom kept free above the data.

use super::figure::{Figure, FigureError, Panel, Series, Style, save};
use crate::longterm::{ClassState, LapTrace, wheel_label};
use std::path::Path;

/// Least headroom above the data for the legend (fraction of the data's maximum), or 0.13
/// per legend entry where that is more (a ~20 px line in a ~300 px panel).
pub const LEGEND_HEADROOM: f64 = 0.45;

/// A y range from 0 to the data's maximum plus room for a legend of `entries` lines.
pub fn with_headroom(max: f64, entries: usize) -> (f64, f64) {
    let top = if max.is_finite() && max > 0.0 {
        max
    } else {
        1.0
    };
    (
        0.0,
        top * (1.0 + LEGEND_HEADROOM.max(0.13 * entries as f64)),
    )
}

/// Step outline of a histogram: (lower edge, upper edge, value) bins → polyline.
pub fn steps(bins: &[(f64, f64, f64)]) -> Vec<(f64, f64)> {
    let mut pts = Vec::with_capacity(2 * bins.len() + 2);
    if let Some(b) = bins.first() {
        pts.push((b.0, 0.0));
    }
    for b in bins {
        pts.push((b.0, b.2));
        pts.push((b.1, b.2));
    }
    if let Some(b) = bins.last() {
        pts.push((b.1, 0.0));
    }
    pts
}

/// Vertical lines at `xs` from 0 to `top`, as one series broken by NaN.
pub fn verticals(xs: &[f64], top: f64) -> Vec<(f64, f64)> {
    xs.iter()
        .flat_map(|&x| [(x, 0.0), (x, top), (f64::NAN, f64::NAN)])
        .collect()
}

/// Horizontal segments (x0, x1, value), as one series broken by NaN.
pub fn segments(segs: &[(f64, f64, f64)]) -> Vec<(f64, f64)> {
    segs.iter()
        .flat_map(|&(a, b, v)| [(a, v), (b, v), (f64::NAN, f64::NAN)])
        .collect()
}

/// Track curvature along the lap (1/km), the panel beneath.
pub fn curvature_panel(s_m: &[f64], curvature_1_per_m: &[f64]) -> Panel {
    let mut p = Panel::new("distance s (m)", "curvature (1/km)").with(
        Series::line(
            "",
            s_m.iter()
                .zip(curvature_1_per_m)
                .map(|(s, k)| (*s, k * 1e3))
                .collect(),
        )
        .colored(7),
    );
    p.weight = 0.45;
    p
}

/// `t_gamma.png/.svg`: Tγ of every wheel along the lap, curvature beneath.
pub fn t_gamma(dir: &Path, trace: &LapTrace, title: &str) -> Result<(), FigureError> {
    let mut p = Panel::new("distance s (m)", "Tγ, frictional work per metre (N)");
    let (mut max, mut min) = (0.0f64, 0.0f64);
    for (k, w) in trace.wheels.iter().enumerate() {
        let pts: Vec<(f64, f64)> = trace
            .s_m
            .iter()
            .zip(w)
            .map(|(s, x)| (*s, x.t_gamma_n))
            .collect();
        max = pts.iter().map(|q| q.1).fold(max, f64::max);
        min = pts.iter().map(|q| q.1).fold(min, f64::min);
        p.series.push(Series::line(&wheel_label(k / 2, k % 2), pts));
    }
    let (_, top) = with_headroom(max, trace.wheels.len());
    p.y_range = Some((min - 0.02 * (top - min), top));
    let fig = Figure::new(title, p).stacked(curvature_panel(&trace.s_m, &trace.curvature_1_per_m));
    save(&fig, dir, "t_gamma").map(|_| ())
}

/// `wheelset{n}.png/.svg`: where wheelset n's wear comes from along the lap — its lateral
/// displacement relative to the rails, its angle of attack and its bogie's yaw against the
/// carbody, both wheels' Tγ, their axlebox Lenoir friction |F|/B in y and the bogie's
/// centre-bowl yaw friction (1 = sliding; without friction elements the panel is left out),
/// curvature beneath. Nothing without a time-history trace.
pub fn wheelset_states(
    dir: &Path,
    trace: &LapTrace,
    w: usize,
    title: &str,
) -> Result<(), FigureError> {
    if trace.y_rel_m.len() <= w || trace.wheels.len() < 2 * w + 2 {
        return Ok(());
    }
    let along = |v: &[f64], k: f64| -> Vec<(f64, f64)> {
        trace.s_m.iter().zip(v).map(|(s, x)| (*s, x * k)).collect()
    };
    let y = Panel::new("vehicle position s (m)", "lateral y (mm)")
        .with(Series::line("y", along(&trace.y_rel_m[w], 1e3)));
    let mut yaw = Panel::new("vehicle position s (m)", "yaw (mrad)")
        .with(Series::line("wheelset to track", along(&trace.yaw_rad[w], 1e3)).colored(1));
    // Samples without the quantity (None) are left out of its line.
    let known = |v: &[Option<f64>], k: f64| -> Vec<(f64, f64)> {
        trace
            .s_m
            .iter()
            .zip(v)
            .filter_map(|(s, x)| x.map(|x| (*s, x * k)))
            .collect()
    };
    if let Some(b) = trace.bogie_yaw_rad.get(w) {
        let pts = known(b, 1e3);
        if !pts.is_empty() {
            yaw.series
                .push(Series::line("bogie to carbody", pts).colored(2));
        }
    }
    let mut tg = Panel::new("vehicle position s (m)", "Tγ (N)");
    let mut lenoir = Panel::new("vehicle position s (m)", "friction |F|/B");
    for side in 0..2 {
        let k = 2 * w + side;
        let label = wheel_label(w, side);
        let t: Vec<f64> = trace.wheels[k].iter().map(|x| x.t_gamma_n).collect();
        tg.series
            .push(Series::line(&label, along(&t, 1.0)).colored(side));
        if let Some(r) = trace.lenoir_ratio.get(k) {
            let r: Vec<Option<f64>> = r.iter().map(|d| d[1]).collect();
            let pts = known(&r, 1.0);
            if !pts.is_empty() {
                lenoir.series.push(Series::line(&label, pts).colored(side));
            }
        }
    }
    if let Some(r) = trace.bowl_ratio.get(w) {
        let pts = known(r, 1.0);
        if !pts.is_empty() {
            lenoir
                .series
                .push(Series::line("centre bowl, yaw", pts).colored(2));
        }
    }
    let mut fig = Figure::new(title, y).stacked(yaw).stacked(tg);
    if !lenoir.series.is_empty() {
        lenoir.y_range = Some((0.0, 1.1));
        fig = fig.stacked(lenoir);
    }
    let fig = fig.stacked(curvature_panel(&trace.s_m, &trace.curvature_1_per_m));
    save(&fig, dir, &format!("wheelset{}", w + 1)).map(|_| ())
}

/// The class-boundary Y values of a wheelset's classes (mm): each class's lowest Y, and the
/// last class's highest.
pub fn boundaries_mm(ranges_mm: &[(f64, f64)]) -> Vec<f64> {
    let mut b: Vec<f64> = ranges_mm.iter().map(|r| r.0).collect();
    if let Some(r) = ranges_mm.iter().map(|r| r.1).reduce(f64::max) {
        b.push(r);
    }
    b
}

/// `classes.png/.svg` of a class method: above, the lap's lateral displacement per wheelset as
/// a histogram (samples per 0.1 mm) with the leading wheelset's class boundaries; below, each
/// class's share of the leading wheels' wear, drawn over the class's Y range.
pub fn classes(
    dir: &Path,
    trace: &LapTrace,
    classes: &[Vec<ClassState>],
    method: &str,
    bin_m: f64,
) -> Result<(), FigureError> {
    let mut hist = Panel::new(
        "lateral displacement Y relative to the rails (mm)",
        "samples per 0.1 mm",
    );
    let hists: Vec<Vec<(f64, f64, f64)>> = trace
        .y_rel_m
        .iter()
        .map(|y| {
            crate::longterm::sections::histogram(y, bin_m)
                .into_iter()
                .map(|(a, b, n)| (a * 1e3, b * 1e3, n as f64))
                .collect()
        })
        .collect();
    let max = hists.iter().flatten().map(|b| b.2).fold(0.0f64, f64::max);
    let ranges: Vec<(f64, f64)> = classes
        .first()
        .map(|cs| {
            cs.iter()
                .map(|c| (c.y_range_m.0 * 1e3, c.y_range_m.1 * 1e3))
                .collect()
        })
        .unwrap_or_default();
    let entries = trace.y_rel_m.len() + 1;
    let (_, top) = with_headroom(max, entries);
    hist.series.push(
        Series::line(
            &format!("class boundaries, ws1 ({method})"),
            verticals(&boundaries_mm(&ranges), max.max(1.0)),
        )
        .styled(Style::Dashed)
        .colored(7),
    );
    // Drawn after the boundaries, so the histogram stays on top.
    for (w, bins) in hists.iter().enumerate() {
        hist.series
            .push(Series::line(&format!("ws{}", w + 1), steps(bins)).colored(w));
    }
    hist.y_range = Some((0.0, top));
    let mut share = Panel::new(
        "lateral displacement Y of the class's samples (mm)",
        "share of the wheel's wear (%)",
    );
    let mut smax = 0.0f64;
    if !trace.classes.is_empty() {
        for side in 0..2 {
            let segs: Vec<(f64, f64, f64)> = ranges
                .iter()
                .enumerate()
                .map(|(c, r)| (r.0, r.1, 100.0 * trace.class_share(0, c, side)))
                .collect();
            smax = segs.iter().map(|s| s.2).fold(smax, f64::max);
            share
                .series
                .push(Series::line(&wheel_label(0, side), segments(&segs)).colored(2 * side + 1));
        }
    }
    share.y_range = Some(with_headroom(smax, 2));
    share.x_range = None;
    let n = ranges.len();
    let fig = Figure::new(
        &format!("The lap's lateral displacement and each class's wear ({method}, {n} classes)"),
        hist,
    )
    .stacked(share);
    save(&fig, dir, "classes").map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The step outline of a histogram encloses the bins' area: the polyline's integral equals
    /// Σ count·width (exact for these binary widths).
    #[test]
    fn step_outline_encloses_the_bins() {
        let bins = [(0.0, 0.5, 2.0), (0.5, 1.0, 4.0), (1.0, 1.5, 1.0)];
        let p = steps(&bins);
        let area: f64 = p
            .windows(2)
            .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
            .sum();
        assert_eq!(area, 3.5);
        assert_eq!(
            boundaries_mm(&[(0.0, 1.0), (1.0, 2.5)]),
            vec![0.0, 1.0, 2.5]
        );
        let (lo, hi) = with_headroom(10.0, 2);
        assert!(lo == 0.0 && hi > 10.0 * 1.4);
    }
}
