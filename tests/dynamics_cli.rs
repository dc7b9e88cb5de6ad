//! CLI runs of `wheelwear simulate` and `wheelwear stability`: outputs and bad input.

mod cli_common;

fn wheelwear(args: &[&str]) -> std::process::Output {
    cli_common::command()
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .expect("binary runs")
}

#[test]
fn simulate_writes_history_summary_and_figures() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let o = wheelwear(&[
        "simulate",
        "--track",
        "tracks/straight-1km.toml",
        "--irregularities",
        "none",
        "--speed-mps",
        "20",
        "--distance-m",
        "20",
        "--initial-lateral-mm",
        "1",
        "--out",
        out,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    for k in [
        "simulated_s",
        "wall_s",
        "realtime_factor",
        "rhs_evaluations",
        "steps",
        "max_abs_y_mm",
        "flange_contact_fraction",
    ] {
        assert!(s.get(k).is_some(), "summary lacks {k}");
    }
    assert!((s["simulated_s"].as_f64().unwrap() - 1.0).abs() < 1e-9);
    // The right-hand sides' time by stage: every stage took some time on the sampled
    // evaluations, and the stages split rhs_s (shares of one total: the sum is rhs_s to
    // rounding).
    let t = &s["timing_s"];
    let stages = &t["rhs_stages"];
    let names = [
        "track_s",
        "kinematics_s",
        "suspension_s",
        "wheel_rail_s",
        "accelerations_s",
    ];
    let parts: Vec<f64> = names.iter().map(|k| stages[k].as_f64().unwrap()).collect();
    assert!(parts.iter().all(|p| *p > 0.0), "{stages}");
    let rhs_s = t["rhs_s"].as_f64().unwrap();
    assert!(
        (parts.iter().sum::<f64>() - rhs_s).abs() <= 1e-9 * rhs_s,
        "{t}"
    );
    // The FASTSIM table's nodes were computed here or read from the cache (either way some
    // were needed), and only computing them takes time.
    let ct = &s["creep_table"];
    let (computed, cached) = (
        ct["nodes_computed"].as_u64().unwrap(),
        ct["nodes_from_cache"].as_u64().unwrap(),
    );
    assert!(computed + cached > 0, "{ct}");
    let fill_s = ct["fill_s"].as_f64().unwrap();
    assert!(fill_s >= 0.0 && (computed > 0 || fill_s == 0.0), "{ct}");
    let h = std::fs::read_to_string(dir.path().join("history.csv")).unwrap();
    let header = h.lines().next().unwrap();
    assert!(
        header.starts_with("t_s,s_m,")
            && header.contains("ws1_y_mm")
            && header.contains("ws1_yaw_mrad")
            && header.contains("ws1l_xi")
    );
    assert_eq!(h.lines().count(), 1 + 201, "1 s at 5 ms plus the start");
    for f in [
        "lateral",
        "yaw",
        "creepages",
        "normal_loads",
        "y_over_q",
        "solver_effort",
    ] {
        assert!(
            dir.path().join(format!("{f}.png")).is_file()
                && dir.path().join(format!("{f}.svg")).is_file(),
            "{f}"
        );
    }
    // The solver-effort table's 10 m bins hold every accepted step, Newton failure and
    // rejected step the summary counts (20 m: two bins, the last step's end time in the second).
    let e = std::fs::read_to_string(dir.path().join("solver_effort.csv")).unwrap();
    let mut lines = e.lines();
    assert_eq!(
        lines.next().unwrap(),
        "s_m,steps,newton_failures,rejected_steps"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() == 2 || rows.len() == 3, "{} bins", rows.len());
    let sum = |k: usize| rows.iter().map(|r| r[k]).sum::<f64>();
    assert_eq!(sum(1), s["steps"].as_f64().unwrap());
    assert_eq!(sum(2), s["solver"]["newton_failures"].as_f64().unwrap());
    assert_eq!(sum(3), s["solver"]["error_test_failures"].as_f64().unwrap());
    assert_eq!(rows[0][0], 0.0);
}

#[test]
fn bad_vehicle_and_speed_are_errors_naming_the_problem() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let cases: [(&[&str], &str); 4] = [
        (&["--set", "wheelset.mass_kg=-1400"], "wheelset.mass_kg"),
        (&["--set", "primary.no_such_key=1"], "primary.no_such_key"),
        (&["--speed-mps", "0"], "speed"),
        (&["--speed-mps", "130"], "speed"),
    ];
    for (extra, word) in cases {
        let mut args = vec!["simulate", "--distance-m", "5", "--out", out];
        args.extend_from_slice(extra);
        let o = wheelwear(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success() && err.contains(word),
            "{extra:?}: {err}"
        );
    }
    let missing = dir.path().join("v.toml");
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/vehicles/wheelset.toml"
    ))
    .unwrap()
    .replace("semi_spacing_m = 1.0\n", "");
    std::fs::write(&missing, text).unwrap();
    let o = wheelwear(&[
        "simulate",
        "--vehicle",
        missing.to_str().unwrap(),
        "--distance-m",
        "5",
        "--out",
        out,
    ]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("semi_spacing_m"));
}

#[test]
fn stability_reports_a_critical_speed_for_a_soft_wheelset() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let o = wheelwear(&[
        "stability",
        "--speeds",
        "10:120:10",
        "--linear-only",
        "--set",
        "primary.longitudinal_stiffness_n_per_m=2e5",
        "--out",
        out,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    let v = s["critical_speed_mps"]
        .as_f64()
        .expect("a critical speed in range");
    assert!(v > 10.0 && v < 120.0, "{v}");
}

/// `--bifurcation-mm` runs every speed of the scan from every start amplitude: one CSV row per
/// pair, the figure, and in the summary the lowest hunting speed per amplitude. The soft
/// wheelset (primary yaw stiffness 0.2 MN/m, as above: linearly unstable from well below
/// 60 m/s) hunts at 60 m/s from both starts and runs quietly at 10 m/s; amplitudes outside
/// (0, 20] mm are an error naming the flag.
#[test]
fn stability_bifurcation_scans_every_speed_from_every_start() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let o = wheelwear(&[
        "stability",
        "--speeds",
        "10:60:50",
        "--linear-only",
        "--bifurcation-mm",
        "2,5",
        "--run-length-m",
        "200",
        "--set",
        "primary.longitudinal_stiffness_n_per_m=2e5",
        "--out",
        out,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(dir.path().join("bifurcation.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "speed_mps,start_mm,tail_peak_to_peak_mm,stopped"
    );
    assert_eq!(lines.count(), 4, "2 speeds × 2 starts");
    assert!(dir.path().join("bifurcation.png").is_file());
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    let b = &s["bifurcation"];
    assert_eq!(
        b["lowest_hunting_speed_mps"]["2"].as_f64(),
        Some(60.0),
        "{b}"
    );
    assert_eq!(
        b["lowest_hunting_speed_mps"]["5"].as_f64(),
        Some(60.0),
        "{b}"
    );
    assert_eq!(b["lowest_hunting_speed_any_start_mps"].as_f64(), Some(60.0));
    let bad = wheelwear(&["stability", "--bifurcation-mm", "0,4", "--out", out]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--bifurcation-mm"));
}
