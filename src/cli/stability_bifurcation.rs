//! `wheelwear stability --bifurcation-mm A,B,…`: the lateral motion that survives over speed,
//! for several start amplitudes — a brute-force bifurcation diagram of the nonlinear model.
//!
//! A friction-damped vehicle has coexisting attractors: whether a run from a given offset
//! settles into a limit cycle depends on the size of the disturbance as much as on the speed,
//! so one start amplitude bisected for the lowest hunting speed (the `nonlinear_critical_speed`)
//! can miss cycles another start finds. Each run starts with every body offset laterally by the
//! amplitude on ideal straight track and is judged over its last quarter: the largest
//! peak-to-peak lateral displacement of any wheelset; above 1 mm it hunts (a decaying motion
//! leaves hundredths of a millimetre). A run that stops (flange climb, lift) counts as hunting.

use super::scenario_args::progress_bar;
use rayon::prelude::*;
use serde_json::json;
use std::path::Path;
use wheelwear::dynamics::scenario::Scenario;
use wheelwear::dynamics::{RunOptions, simulate};
use wheelwear::output::write_csv;
use wheelwear::report::{Figure, Panel, Series, save};

/// Peak-to-peak above which the motion of a run's last quarter counts as a limit cycle (m).
pub const HUNTING_PEAK_TO_PEAK_M: f64 = 1e-3;

/// The largest peak-to-peak lateral displacement of any wheelset over the last quarter of a run
/// at `speed_mps` from the lateral offset `start_m` (m); `None` if the run stopped early.
pub fn tail_swing_m(
    sc: &Scenario,
    speed_mps: f64,
    start_m: f64,
    run_length_m: f64,
) -> anyhow::Result<Option<f64>> {
    let sys = sc.system(speed_mps, 0.0)?;
    let opts = RunOptions {
        distance_m: run_length_m,
        initial_lateral_m: start_m,
        sample_interval_s: 0.005,
        ..RunOptions::default()
    };
    let r = match simulate(&sys, &opts, &mut |_| {}) {
        Ok(r) => r,
        // A run that cannot even start is an error, not a verdict.
        Err(f) if f.partial.history.samples.is_empty() => anyhow::bail!("{}", f.error),
        Err(_) => return Ok(None),
    };
    Ok(Some(r.history.worst_tail_peak_to_peak_y_m()))
}

/// Parses `2,4,6` (mm, each in (0, 20]).
pub fn parse_amplitudes(text: &str) -> anyhow::Result<Vec<f64>> {
    let a: Vec<f64> = text
        .split(',')
        .map(|t| t.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| {
            anyhow::anyhow!("--bifurcation-mm must be a list like 2,4,6,8, got {text:?}")
        })?;
    anyhow::ensure!(
        !a.is_empty() && a.iter().all(|x| *x > 0.0 && *x <= 20.0),
        "--bifurcation-mm amplitudes must be in (0, 20] mm, got {text:?}"
    );
    Ok(a)
}

/// Runs every (speed, amplitude) pair (in parallel), writes `bifurcation.csv`
/// (`speed_mps,start_mm,tail_peak_to_peak_mm,stopped`) and the figure `bifurcation`, and returns
/// the summary entry: per start amplitude the lowest hunting speed of the scan.
pub fn run(
    sc: &Scenario,
    speeds: &[f64],
    amplitudes_mm: &[f64],
    run_length_m: f64,
    out: &Path,
    quiet: bool,
) -> anyhow::Result<serde_json::Value> {
    let jobs: Vec<(f64, f64)> = speeds
        .iter()
        .flat_map(|&v| amplitudes_mm.iter().map(move |&a| (v, a)))
        .collect();
    let pb = progress_bar(jobs.len() as u64, "bifurcation", quiet);
    let swings: Vec<Option<f64>> = jobs
        .par_iter()
        .map(|&(v, a)| {
            let s = tail_swing_m(sc, v, a * 1e-3, run_length_m);
            pb.inc(1);
            s
        })
        .collect::<anyhow::Result<_>>()?;
    pb.finish_and_clear();
    write_csv(
        &out.join("bifurcation.csv"),
        &["speed_mps", "start_mm", "tail_peak_to_peak_mm", "stopped"],
        jobs.iter().zip(&swings).map(|(&(v, a), s)| {
            vec![
                v,
                a,
                s.map_or(f64::NAN, |s| s * 1e3),
                f64::from(s.is_none()),
            ]
        }),
    )?;
    let hunts = |s: &Option<f64>| s.is_none_or(|s| s > HUNTING_PEAK_TO_PEAK_M);
    let mut lowest = serde_json::Map::new();
    let mut p = Panel::new(
        "speed V (m/s)",
        "peak-to-peak lateral displacement, last quarter of the run (mm)",
    );
    for (k, &a) in amplitudes_mm.iter().enumerate() {
        let runs: Vec<(f64, &Option<f64>)> = jobs
            .iter()
            .zip(&swings)
            .filter(|((_, ja), _)| *ja == a)
            .map(|((v, _), s)| (*v, s))
            .collect();
        let first = runs.iter().find(|(_, s)| hunts(s)).map(|(v, _)| *v);
        lowest.insert(format!("{a}"), json!(first));
        p.series.push(
            Series::line(
                &format!("start {a} mm"),
                runs.iter()
                    .map(|(v, s)| (*v, s.map_or(f64::NAN, |s| s * 1e3)))
                    .collect(),
            )
            .colored(k),
        );
    }
    p.series.push(
        Series::line(
            "hunting threshold",
            vec![
                (speeds[0], HUNTING_PEAK_TO_PEAK_M * 1e3),
                (
                    *speeds.last().expect("non-empty"),
                    HUNTING_PEAK_TO_PEAK_M * 1e3,
                ),
            ],
        )
        .colored(7),
    );
    save(
        &Figure::new(
            "Lateral motion surviving on straight track, by start amplitude",
            p,
        ),
        out,
        "bifurcation",
    )?;
    let any = jobs
        .iter()
        .zip(&swings)
        .filter(|(_, s)| hunts(s))
        .map(|((v, _), _)| *v)
        .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.min(v))));
    Ok(json!({
        "start_amplitudes_mm": amplitudes_mm,
        "run_length_m": run_length_m,
        "lowest_hunting_speed_mps": lowest,
        "lowest_hunting_speed_any_start_mps": any,
    }))
}
