//! A wear run from Rust, without the CLI: the built-in suspended wheelset on the built-in
//! reference line (with its ERRI-low irregularities) at 40 m/s, 1:40 rails, closed loop with an
//! adaptive step of at most 0.05 mm of depth per update, over `DISTANCE_KM` (default 50 km,
//! first argument to change it). It prints one line per update and, at the end, where each
//! leading wheel's wear came from along the line (the run's last lap, by track section).
//!
//! `cargo run --release --example wear_case [-- DISTANCE_KM]`

use wheelwear::longterm::{Settings, WearRun, sections};

fn main() -> anyhow::Result<()> {
    let distance_km: f64 = match std::env::args().nth(1) {
        Some(a) => a.parse()?,
        None => 50.0,
    };
    // What `wheelwear wear --vehicle wheelset --track reference-line --max-depth-step-mm 0.05
    // --distance-km D` would run: built-ins by name (a file of that name in the working
    // directory would win), everything not given at its default. `wheelwear::study::run_case`
    // would run it into a folder with checkpoints, result files and figures; here the loop is
    // driven by hand to print every update.
    let settings = Settings {
        vehicle: Some("wheelset".into()),
        track: Some("reference-line".into()),
        max_depth_step_mm: Some(0.05),
        distance_km: Some(distance_km),
        ..Settings::default()
    };
    let scenario = settings.scenario(&mut |w| eprintln!("warning: {w}"))?;
    let options = settings.options(scenario.track.length_m())?;
    let mut run = WearRun::new(scenario, options)?;
    while !run.state().finished() {
        let row = run.step(&mut |_| {})?;
        let [left, right] = row.wheels[0];
        println!(
            "update {:>3}: {:>7.1} km, m = {:>6.1} laps, max depth 1L {:.4} mm, 1R {:.4} mm",
            row.iteration,
            row.distance_m * 1e-3,
            row.multiplier,
            left.max_depth_m * 1e3,
            right.max_depth_m * 1e3
        );
    }
    let t = &run.state().stage_s;
    println!(
        "time: dynamics {:.1} s, wear {:.1} s, profile updates {:.1} s, tables {:.1} s",
        t.dynamics_s, t.wear_s, t.profile_update_s, t.tables_s
    );
    // Where the leading wheels' wear came from on the last lap.
    if let Some(trace) = run.lap_trace() {
        // The suspended wheelset sits at the vehicle reference (x = 0).
        for row in sections(trace, &run.scenario().track, &[0.0]) {
            if row.wheel.starts_with('1') && row.share_of_wear > 0.1 {
                println!(
                    "{}: segment {} ({}{}) carries {:.0} % of the wear, mean Tγ {:.1} N",
                    row.wheel,
                    row.segment,
                    row.kind,
                    row.radius_m
                        .map_or(String::new(), |r| format!(" R{:.0}", r.abs())),
                    100.0 * row.share_of_wear,
                    row.t_gamma_mean_n
                );
            }
        }
    }
    Ok(())
}
