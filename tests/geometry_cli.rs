//! CLI runs of `wheelwear geometry`: outputs for one and two inclinations, worn-profile files,
//! and bad input reaching the user as a non-zero exit with a message naming the Y.

mod cli_common;

fn wheelwear(args: &[&str]) -> std::process::Output {
    cli_common::command()
        .args(args)
        .output()
        .expect("binary runs")
}

fn read_csv(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn two_inclinations_write_tables_figures_and_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("g");
    let o = wheelwear(&[
        "geometry",
        "--inclination",
        "1:40,1:20",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "geometry.csv",
        "geometry_1-40.csv",
        "geometry_1-20.csv",
        "conicity.csv",
        "conicity_1-40.csv",
        "conicity_1-20.csv",
        "summary.json",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    for stem in ["dr", "contact_angle", "contact_map", "conicity"] {
        for ext in ["png", "svg"] {
            assert!(out.join(format!("{stem}.{ext}")).is_file(), "{stem}.{ext}");
        }
    }
    let (h, rows) = read_csv(&out.join("geometry.csv"));
    for col in [
        "y_mm",
        "z_mm",
        "roll_rad",
        "r_left_mm",
        "r_right_mm",
        "dr_mm",
        "delta_left_rad",
        "delta_right_rad",
        "y_wheel_left_mm",
        "y_wheel_right_mm",
        "y_rail_left_mm",
        "y_rail_right_mm",
        "points_left",
        "points_right",
        "gap2_left_mm",
    ] {
        assert!(h.iter().any(|c| c == col), "column {col}");
    }
    // ±15 mm at 0.1 mm: 301 rows; Δr = r_L − r_R column consistent (same numbers, 1e-9 mm).
    assert_eq!(rows.len(), 301);
    for r in &rows {
        assert!((r[5] - (r[3] - r[4])).abs() < 1e-9);
    }
    // The unsuffixed files are the first inclination's.
    let a = std::fs::read_to_string(out.join("geometry.csv")).unwrap();
    let b = std::fs::read_to_string(out.join("geometry_1-40.csv")).unwrap();
    assert_eq!(a, b);
    let (_, con) = read_csv(&out.join("conicity.csv"));
    assert_eq!(con.first().unwrap()[0], 1.0);
    assert_eq!(con.last().unwrap()[0], 10.0);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let c3 = s["conicity_3mm"].as_f64().unwrap();
    assert!(c3 > 0.1 && c3 < 0.25, "{c3}");
    let l = s["flange_contact_y_mm"]["left"].as_f64().unwrap();
    let r = s["flange_contact_y_mm"]["right"].as_f64().unwrap();
    assert!(l > 5.0 && l < 8.0 && (l + r).abs() < 1e-9, "{l} {r}");
    assert!(s["wall_s"].as_f64().unwrap() >= 0.0);
    assert_eq!(s["cases"].as_array().unwrap().len(), 2);
}

/// A worn wheel written as CSV `y_mm,z_mm` is read back with the same geometry as the built-in
/// it came from (0.1 mm points of the same S1002 → same spline): equal summaries.
#[test]
fn wheel_files_in_profile_csv_format_are_accepted() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("wheel");
    assert!(
        wheelwear(&["profile", "s1002", "--out", p.to_str().unwrap()])
            .status
            .success()
    );
    let f = p.join("profile.csv");
    let g1 = dir.path().join("a");
    let g2 = dir.path().join("b");
    let o = wheelwear(&[
        "geometry",
        "--wheel",
        f.to_str().unwrap(),
        "--wheel-right",
        f.to_str().unwrap(),
        "--y-max-mm",
        "5",
        "--out",
        g1.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        wheelwear(&["geometry", "--y-max-mm", "5", "--out", g2.to_str().unwrap()])
            .status
            .success()
    );
    let c = |d: &std::path::Path| {
        let s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap())
                .unwrap();
        s["conicity_3mm"].as_f64().unwrap()
    };
    assert!((c(&g1) - c(&g2)).abs() < 1e-9);
}

#[test]
fn gauge_too_wide_fails_with_a_message_naming_the_y() {
    let dir = tempfile::tempdir().unwrap();
    let o = wheelwear(&[
        "geometry",
        "--gauge-mm",
        "1700",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("Y = ") && err.contains("never touch"), "{err}");
}

#[test]
fn bad_arguments_are_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    for args in [
        vec!["geometry", "--inclination", "1:2", "--out", d],
        vec!["geometry", "--step-mm", "0.07", "--out", d],
        vec!["geometry", "--wheel", "/nonexistent.csv", "--out", d],
        vec!["geometry", "--wheel-radius-m", "-1", "--out", d],
    ] {
        let o = wheelwear(&args);
        assert!(!o.status.success(), "{args:?}");
        assert!(
            String::from_utf8_lossy(&o.stderr).starts_with("error:"),
            "{args:?}"
        );
    }
}
