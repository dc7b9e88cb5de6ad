//! The figures of one wear case, drawn from the finished run (its scenario, state and last lap):
//! the wear depth of every wheel in the chosen depth convention, new versus worn profiles of the
//! leading wheelset, the evolution with distance (depth, conicity at 3 mm, Sd, Sh, qR), Tγ along
//! the last evaluated lap and, for methods I–IV, the lateral displacement with its classes.

use super::figure::FigureError;
use super::{Figure, Panel, Series, Style, save, wear_figures};
use crate::longterm::{
    DepthConvention, EvolutionRow, WearRun, WheelRow, wear_depth_as, wheel_label,
};
use crate::profile::Profile;
use std::path::Path;

/// Writes the case's figures into `out` (`wear_depth`, `profiles`, `evolution`, `t_gamma`,
/// `classes`), each as PNG and SVG.
pub fn case_figures(
    out: &Path,
    run: &WearRun,
    convention: DepthConvention,
) -> Result<(), FigureError> {
    let sc = run.scenario();
    let st = run.state();
    let km = st.distance_m() * 1e-3;
    let label = |w: usize, s: usize| wheel_label(w, s);
    let current = |w: usize, s: usize| {
        if s == 0 {
            &sc.wheels[w].left
        } else {
            &sc.wheels[w].right
        }
    };
    let mut depth = Panel::new(
        "wheel profile y (mm), flange at negative y",
        &format!("wear depth, {} (mm)", convention.name()),
    );
    for w in 0..sc.wheels.len() {
        for s in 0..2 {
            let d = wear_depth_as(&run.initial_profiles()[w][s], current(w, s), convention);
            let pts = d
                .y_m
                .iter()
                .zip(&d.depth_m)
                .map(|(y, v)| (y * 1e3, v * 1e3))
                .collect();
            depth.series.push(Series::line(&label(w, s), pts));
        }
    }
    let title = format!("Wear depth after {km:.1} km ({})", st.options.method.name());
    save(&Figure::new(&title, depth), out, "wear_depth")?;
    let mut prof = Panel::new("wheel profile y (mm)", "z (mm), up");
    let mut diff = Panel::new("wheel profile y (mm)", "z worn − z new (mm)");
    for s in 0..2 {
        let p0 = &run.initial_profiles()[0][s];
        let p1 = current(0, s);
        let pts = |p: &Profile| {
            p.y()
                .iter()
                .zip(p.z())
                .map(|(y, z)| (y * 1e3, z * 1e3))
                .collect::<Vec<_>>()
        };
        prof.series
            .push(Series::line(&format!("{} new", label(0, s)), pts(p0)).colored(2 * s));
        prof.series.push(
            Series::line(&format!("{} worn", label(0, s)), pts(p1))
                .styled(Style::Dashed)
                .colored(2 * s + 1),
        );
        let (lo, hi) = p1.y_range();
        let d = p0
            .y()
            .iter()
            .filter(|y| **y >= lo && **y <= hi)
            .map(|&y| (y * 1e3, (p1.z_at(y) - p0.z_at(y)) * 1e3))
            .collect();
        diff.series
            .push(Series::line(&label(0, s), d).colored(2 * s + 1));
    }
    let fig = Figure::new(
        &format!("New versus worn profiles, leading wheelset, {km:.1} km"),
        prof,
    )
    .stacked(diff);
    save(&fig, out, "profiles")?;
    let ev = &st.evolution;
    let x = |r: &EvolutionRow| r.distance_m * 1e-3;
    let per_wheel = |f: &dyn Fn(&WheelRow) -> f64, y: &str| {
        let mut p = Panel::new("distance (km)", y);
        for w in 0..sc.wheels.len() {
            for s in 0..2 {
                p.series.push(Series::line(
                    &label(w, s),
                    ev.iter().map(|r| (x(r), f(&r.wheels[w][s]))).collect(),
                ));
            }
        }
        p
    };
    let mut con = Panel::new("distance (km)", "equivalent conicity at 3 mm (-)");
    for w in 0..sc.wheels.len() {
        con.series.push(Series::line(
            &format!("ws{}", w + 1),
            ev.iter()
                .map(|r| (x(r), r.conicity_3mm[w].unwrap_or(f64::NAN)))
                .collect(),
        ));
    }
    let fig = Figure::new(
        &format!("Evolution with distance ({})", st.options.method.name()),
        per_wheel(&|w| w.max_depth_m * 1e3, "max wear depth (mm)"),
    )
    .stacked(con)
    .stacked(per_wheel(&|w| w.sd_mm, "flange thickness Sd (mm)"))
    .stacked(per_wheel(&|w| w.sh_mm, "flange height Sh (mm)"))
    .stacked(per_wheel(&|w| w.qr_mm, "qR (mm)"));
    save(&fig, out, "evolution")?;
    if let Some(t) = run.lap_trace() {
        let m = st.options.method.name();
        wear_figures::t_gamma(out, t, &format!("Tγ along the last evaluated lap ({m})"))?;
        for w in 0..t.y_rel_m.len() {
            let title = format!("Wheelset {} along the last evaluated lap ({m})", w + 1);
            wear_figures::wheelset_states(out, t, w, &title)?;
        }
        if st.options.method.uses_classes() && !run.classes().is_empty() {
            let bin = crate::longterm::results::LATERAL_BIN_M;
            wear_figures::classes(out, t, run.classes(), m, bin)?;
        }
    }
    Ok(())
}
