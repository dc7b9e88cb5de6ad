//! `sections.csv` of `wheelwear wear`: one row per track segment and wheel whose masses sum to
//! the run's mass per lap, whatever the method; on a straight track a single section per wheel;
//! and the mass per lap agrees with what the worn profile actually lost (an independent path:
//! the profile update, not the law's per-element sums).

use std::path::Path;
mod cli_common;

fn run(args: &[&str], out: &Path) -> serde_json::Value {
    let o = cli_common::command()
        .args([
            "wear",
            "--vehicle",
            "vehicles/wheelset.toml",
            "--irregularities",
            "none",
        ])
        .args(["--quiet", "--out", out.to_str().unwrap()])
        .args(args)
        .output()
        .expect("binary runs");
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

/// (segment, kind, wheel, mass_mg_per_lap, share_of_wear) of every row.
fn rows(out: &Path) -> Vec<(usize, String, String, f64, f64)> {
    let mut r = csv::Reader::from_path(out.join("sections.csv")).unwrap();
    // The contract's nine columns first, the wheelset and suspension states after them.
    assert_eq!(
        r.headers().unwrap().iter().collect::<Vec<_>>(),
        [
            "segment",
            "kind",
            "radius_m",
            "length_m",
            "wheel",
            "t_gamma_mean_n",
            "t_gamma_max_n",
            "mass_mg_per_lap",
            "share_of_wear",
            "y_mm_mean",
            "angle_of_attack_mrad_mean",
            "lenoir_x_slip_share",
            "lenoir_y_slip_share",
            "bogie_yaw_mrad_mean",
            "bowl_slip_share"
        ]
    );
    r.records()
        .map(|x| {
            let x = x.unwrap();
            let f = |i: usize| x[i].parse::<f64>().unwrap_or(f64::NAN);
            (
                x[0].parse().unwrap(),
                x[1].to_string(),
                x[4].to_string(),
                f(7),
                f(8),
            )
        })
        .collect()
}

/// Per wheel the sections' masses sum to summary.json's `mass_mg_per_lap` within 0.5 % (the
/// contract; in fact to rounding, the same per-sample numbers summed in another order) and the
/// shares to 1; `t_gamma_mean_n` is in the summary per wheel and for the leading wheelset.
fn check_sums(out: &Path, s: &serde_json::Value, segments: usize) {
    let rows = rows(out);
    let per_wheel = s["per_wheel"].as_array().unwrap();
    assert_eq!(rows.len(), segments * per_wheel.len());
    for w in per_wheel {
        let label = w["wheel"].as_str().unwrap();
        let total = w["mass_mg_per_lap"].as_f64().unwrap();
        assert!(total > 0.0, "{label} did not wear");
        let sum: f64 = rows.iter().filter(|r| r.2 == label).map(|r| r.3).sum();
        assert!(
            (sum - total).abs() <= 5e-3 * total,
            "{label}: sections {sum} mg, run {total} mg"
        );
        let share: f64 = rows.iter().filter(|r| r.2 == label).map(|r| r.4).sum();
        assert!((share - 1.0).abs() < 5e-3, "{label}: shares sum to {share}");
        assert!(w["t_gamma_mean_n"].as_f64().unwrap() > 0.0);
    }
    for side in ["left", "right"] {
        assert!(s["t_gamma_mean_n"][side].as_f64().unwrap() > 0.0);
    }
}

/// Closed loop, one lap at m = 1 on the R500 curve: the sections sum to the run's lap mass, and
/// that mass is what the profile lost, ρ·A·2π·r0 from the worn area A of summary.json (within
/// 2 %: A is the vertical area ∫(z_worn − z_new) dy on the new profile's points while the mass
/// goes with 2π(r0 − z) over the arc length, and the update re-grids the worn profile — terms of
/// the order of the tread slope and z/r0, ~1 %).
#[test]
fn closed_loop_sections_sum_to_the_lap_and_to_the_profile_loss() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cl");
    let s = run(
        &[
            "--track",
            "tracks/curve-r500.toml",
            "--distance-km",
            "0.62",
            "--multiplier",
            "1",
        ],
        &out,
    );
    assert_eq!(s["iterations"], 1);
    check_sums(&out, &s, 5);
    let rho_mg_per_m3 = 7.8e9;
    for (k, side) in ["left", "right"].iter().enumerate() {
        let area_m2 = s["worn_area_mm2"][side].as_f64().unwrap() * 1e-6;
        let lost_mg = rho_mg_per_m3 * area_m2 * 2.0 * std::f64::consts::PI * 0.46;
        let lap = s["per_wheel"][k]["mass_mg_per_lap"].as_f64().unwrap();
        assert!(
            (lost_mg - lap).abs() <= 0.02 * lap,
            "{side}: profile lost {lost_mg} mg, the lap wore {lap} mg"
        );
    }
    for f in ["t_gamma.png", "t_gamma.svg", "lateral.csv"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
}

/// Method IV on the R500 curve (each sample carries its class's values) and the closed loop on
/// a straight track (a single section per wheel holding all the wear).
#[test]
fn class_method_and_straight_track_sections() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("iv");
    let s = run(
        &[
            "--track",
            "tracks/curve-r500.toml",
            "--distance-km",
            "1.24",
            "--method",
            "lateral-classes",
            "--multiplier",
            "1",
        ],
        &out,
    );
    check_sums(&out, &s, 5);
    assert!(out.join("classes.png").is_file());
    let classes = std::fs::read_to_string(out.join("classes.csv")).unwrap();
    assert!(
        classes
            .lines()
            .next()
            .unwrap()
            .ends_with("share_of_wear_left,share_of_wear_right")
    );
    let out = dir.path().join("straight");
    let s = run(
        &[
            "--track",
            "tracks/straight-1km.toml",
            "--lap-m",
            "100",
            "--initial-lateral-mm",
            "3",
            "--distance-km",
            "0.2",
        ],
        &out,
    );
    check_sums(&out, &s, 1);
    assert!(rows(&out).iter().all(|r| r.1 == "straight" && r.4 == 1.0));
}

/// Real-time over a tenth of a lap (every sample of the lap replayed, each rolling a tenth of
/// its distance): its sections sum to its mass per lap (the recorded masses divided by the 0.1
/// lap they cover), and that per-lap mass is the closed loop's on the same lap within 1 % (the
/// two find their contacts differently — direct search at each sample's Y on a profile worn
/// sample by sample, against the dynamics' table — and measure 0.04 % apart). Both on the rigid
/// normal model: real-time recomputes every contact rigidly (`longterm::recompute`), so against
/// the elastic closed loop it differs by the models' own difference (wheel 1 in this R500:
/// 104.5 against 95.2 mg per lap, the elastic patches' load split and gap-bounded ellipses).
#[test]
fn real_time_sections_scale_to_a_lap() {
    let dir = tempfile::tempdir().unwrap();
    let rt = dir.path().join("rt");
    let case = [
        "--contact",
        "rigid",
        "--track",
        "tracks/curve-r500.toml",
        "--distance-km",
    ];
    let s = run(
        &[&case[..], &["0.062", "--method", "real-time"]].concat(),
        &rt,
    );
    assert!((s["laps"].as_f64().unwrap() - 0.1).abs() < 1e-9);
    check_sums(&rt, &s, 5);
    let cl = dir.path().join("cl");
    let c = run(&[&case[..], &["0.62", "--multiplier", "1"]].concat(), &cl);
    for k in 0..2 {
        let (a, b) = (
            s["per_wheel"][k]["mass_mg_per_lap"].as_f64().unwrap(),
            c["per_wheel"][k]["mass_mg_per_lap"].as_f64().unwrap(),
        );
        assert!(
            (a - b).abs() <= 0.01 * b,
            "wheel {k}: real-time {a}, closed loop {b}"
        );
    }
}
