//! Convergence of the wear stage's resolution on one closed-loop lap: the same lap's dynamics
//! (the sample interval only changes what is recorded, not the integration) worn with FASTSIM
//! grids of 10×10 … 30×30 and sample intervals of 2.5 … 10 ms, against the default (20×20,
//! 5 ms). Prints per wheel the worn area, the max depth and the L1 distance of the depth
//! distribution from the default's, relative to the default's total.
//!
//! `cargo run --release --example wear_resolution -- TRACK SPEED_MPS [LEFT.csv RIGHT.csv]`

use wheelwear::longterm::{LongtermOptions, Settings, Step, WearRun, wear_depth};

fn lap(
    settings: &Settings,
    grid: usize,
    sample_s: f64,
) -> anyhow::Result<Vec<(f64, f64, Vec<f64>)>> {
    let sc = settings.scenario(&mut |_| {})?;
    let options = LongtermOptions {
        step: Step::Multiplier { laps: 1.0 },
        fastsim_grid: [grid, grid],
        sample_interval_s: sample_s,
        ..settings.options(sc.track.length_m())?
    };
    let mut run = WearRun::new(sc, options)?;
    run.step(&mut |_| {})?;
    let init = run.initial_profiles().to_vec();
    let w = &run.scenario().wheels[0];
    Ok([(&init[0][0], &w.left), (&init[0][1], &w.right)]
        .into_iter()
        .map(|(a, b)| {
            let d = wear_depth(a, b);
            let ys: Vec<f64> = (-700..=500).map(|k| k as f64 * 1e-4).collect();
            let dist = ys.iter().map(|&y| a.z_at(y) - b.z_at(y)).collect();
            (d.worn_area_m2, d.max_depth_m, dist)
        })
        .collect())
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let mut set = Vec::new();
    if args.len() > 4 {
        set.push(format!("wheelset.wheel_profile_left={}", args[3]));
        set.push(format!("wheelset.wheel_profile_right={}", args[4]));
    }
    let settings = Settings {
        vehicle: Some("wheelset".into()),
        track: Some(
            args.get(1)
                .cloned()
                .unwrap_or("reference-line".into())
                .into(),
        ),
        speed_mps: Some(args.get(2).map_or(Ok(40.0), |s| s.parse())?),
        set,
        ..Settings::default()
    };
    let base = lap(&settings, 20, 0.005)?;
    for (grid, sample) in [
        (20, 0.005),
        (10, 0.005),
        (14, 0.005),
        (30, 0.005),
        (20, 0.0025),
        (20, 0.01),
        (14, 0.01),
    ] {
        let t = std::time::Instant::now();
        let r = lap(&settings, grid, sample)?;
        let wall = t.elapsed().as_secs_f64();
        let mut line = format!(
            "grid {grid:>2}x{grid:<2} sample {:>4.1} ms ({wall:.2} s):",
            sample * 1e3
        );
        for (side, ((a, m, d), (a0, m0, d0))) in r.iter().zip(&base).enumerate() {
            let l1: f64 = d.iter().zip(d0).map(|(x, y)| (x - y).abs()).sum();
            let tot: f64 = d0.iter().map(|x| x.abs()).sum();
            line += &format!(
                "  {}: area {:+.2} %, max {:+.2} %, L1 {:.2} %",
                ["1L", "1R"][side],
                100.0 * (a / a0 - 1.0),
                100.0 * (m / m0 - 1.0),
                100.0 * l1 / tot
            );
        }
        println!("{line}");
    }
    Ok(())
}
