//! `wheelwear simulate --curving`: the per-curve summary of [`wheelwear::longterm::curving`]
//! (angle of attack and lateral position per wheelset, Y/Q, Q and Tγ per wheel, over each curve
//! body after its first 20 %) as `curving.csv`, the summary's `curving` array, and the figure
//! `curving.png/.svg` (angle of attack, lateral position and outer-wheel Tγ per wheelset against
//! the curve radius, with the rigid-bogie references a/R and 2a/R).

use std::path::Path;
use wheelwear::dynamics::TimeHistory;
use wheelwear::dynamics::scenario::Scenario;
use wheelwear::longterm::curving::{
    CurveCurving, CurvingSetup, ENTRY_FRACTION, WearTGamma, curving,
};
use wheelwear::output::write_csv_text;
use wheelwear::report::{Figure, Panel, Series, Style, save};

/// The `curving.csv` header.
pub const CURVING_HEADER: [&str; 15] = [
    "segment",
    "radius_m",
    "cant_mm",
    "speed_mps",
    "cant_deficiency_mm",
    "wheelset",
    "angle_of_attack_mrad",
    "y_mm",
    "wheel",
    "y_over_q_mean",
    "y_over_q_max",
    "q_mean_kn",
    "t_gamma_mean_n",
    "samples",
    "bogie_yaw_rel_mrad",
];

/// What the summary's `curving` array and the files say about their conventions.
pub const CONVENTIONS: &str = "per constant-radius curve body, its first 20 % left out as the \
    entry transient; each wheelset at its own position; angle_of_attack_mrad > 0: leading end \
    toward the outer rail (under-radial), = -sgn(curvature) x yaw relative to the track tangent; \
    bogie_yaw_rel_mrad: the wheelset's bogie relative to the carbody, > 0 toward the curve's \
    inside (chord geometry: +a_p/R leading, -a_p/R trailing bogie), empty without a centre bowl; \
    y_mm > 0 toward the outer rail; radius_m > 0 left-hand curve; cant_mm outer rail over inner; \
    cant_deficiency_mm > 0 above the balanced speed; Y/Q with Y > 0 pushing the rail outward, over \
    samples with Q > 0; t_gamma_mean_n: the wear law's T-gamma (FASTSIM friction work per metre, \
    spin included) summed over the wheel's patches";

/// The summary of a run's history on the scenario's track at `speed_mps`, the history sampled
/// every `sample_s`.
pub fn summarise(
    sc: &Scenario,
    h: &TimeHistory,
    speed_mps: f64,
    sample_s: f64,
) -> anyhow::Result<Vec<CurveCurving>> {
    let x: Vec<f64> = sc
        .model
        .wheelsets
        .iter()
        .map(|w| sc.model.bodies[w.body].x_m)
        .collect();
    let mut tg = WearTGamma::new(sc, speed_mps, speed_mps * sample_s)?;
    let setup = CurvingSetup {
        track: &sc.track,
        wheelset_x_m: &x,
        speed_mps,
    };
    Ok(curving(h, &setup, |w, side, p| tg.eval(w, side, p))?)
}

/// Half the spacing of the two leading wheelsets (m): half the bogie wheelbase a of a bogie
/// vehicle (the leading pair are one bogie's), None with a single wheelset.
pub fn half_wheelbase_m(sc: &Scenario) -> Option<f64> {
    let m = &sc.model;
    let x = |k: usize| m.bodies[m.wheelsets[k].body].x_m;
    (m.wheelsets.len() >= 2).then(|| 0.5 * (x(0) - x(1)))
}

/// The summary's `curving` array.
pub fn json(curves: &[CurveCurving]) -> serde_json::Value {
    serde_json::to_value(curves).unwrap_or(serde_json::Value::Null)
}

/// Writes `curving.csv` (one row per curve and wheel) and the figure.
pub fn write(
    out: &Path,
    curves: &[CurveCurving],
    half_wheelbase_m: Option<f64>,
) -> anyhow::Result<()> {
    let f = |v: f64| {
        if v.is_finite() {
            format!("{v}")
        } else {
            String::new()
        }
    };
    let mut rows = Vec::new();
    for c in curves {
        for ws in &c.wheelsets {
            for wh in &ws.wheels {
                rows.push(vec![
                    c.segment.to_string(),
                    f(c.radius_m),
                    f(c.cant_mm),
                    f(c.speed_mps),
                    f(c.cant_deficiency_mm),
                    ws.wheelset.to_string(),
                    f(ws.angle_of_attack_mrad),
                    f(ws.y_mm),
                    wh.wheel.clone(),
                    f(wh.y_over_q_mean),
                    f(wh.y_over_q_max),
                    f(wh.q_mean_kn),
                    f(wh.t_gamma_mean_n),
                    ws.samples.to_string(),
                    f(ws.bogie_yaw_rel_mrad),
                ]);
            }
        }
    }
    write_csv_text(&out.join("curving.csv"), &CURVING_HEADER, rows)?;
    if !curves.is_empty() {
        save(&figure(curves, half_wheelbase_m), out, "curving")?;
    }
    Ok(())
}

/// Angle of attack, lateral position and outer-wheel Tγ of every wheelset against |R|, with
/// a/R and 2a/R (rigid bogie: chord and trailing-radial values) beneath the angles.
fn figure(curves: &[CurveCurving], half_wheelbase_m: Option<f64>) -> Figure {
    let n = curves.first().map_or(0, |c| c.wheelsets.len());
    let (lo, hi) = curves
        .iter()
        .map(|c| c.radius_m.abs())
        .fold((f64::MAX, 0.0f64), |m, r| (m.0.min(r), m.1.max(r)));
    let x_range = (0.9 * lo, 1.1 * hi);
    let panel = |y: &str, f: &dyn Fn(&CurveCurving, usize) -> f64, what: &str| {
        let mut p = Panel::new("curve radius |R| (m)", y);
        p.x_range = Some(x_range);
        p.series = (0..n)
            .map(|w| {
                Series::points(
                    &format!("ws{}{what}", w + 1),
                    curves.iter().map(|c| (c.radius_m.abs(), f(c, w))).collect(),
                )
                .styled(Style::Marks)
                .colored(w)
            })
            .collect();
        p
    };
    let mut aoa = panel(
        "angle of attack (mrad, + toward outer rail)",
        &|c, w| c.wheelsets[w].angle_of_attack_mrad,
        "",
    );
    if let Some(a) = half_wheelbase_m {
        let r: Vec<f64> = (0..=40)
            .map(|k| x_range.0 + (x_range.1 - x_range.0) * f64::from(k) / 40.0)
            .collect();
        let bounds = [
            (1.0, "a/R (chord)", 6),
            (2.0, "2a/R (rigid, trailing radial)", 7),
        ];
        for (k, label, color) in bounds {
            let pts = r.iter().map(|&r| (r, k * a / r * 1e3)).collect();
            aoa.series.push(
                Series::line(label, pts)
                    .styled(Style::Dashed)
                    .colored(color),
            );
        }
    }
    let y = panel(
        "lateral position y (mm, + toward outer rail)",
        &|c, w| c.wheelsets[w].y_mm,
        "",
    );
    let outer = |c: &CurveCurving, w: usize| {
        let ws = &c.wheelsets[w];
        ws.wheels
            .iter()
            .find(|wh| wh.outer)
            .map_or(f64::NAN, |wh| wh.t_gamma_mean_n)
    };
    let tg = panel("Tγ outer wheel (N)", &outer, " outer");
    let title = format!(
        "Steady curving per curve body (first {:.0} % of each body left out), {} m/s",
        ENTRY_FRACTION * 100.0,
        curves.first().map_or(0.0, |c| c.speed_mps)
    );
    Figure::new(&title, aoa).stacked(y).stacked(tg)
}
