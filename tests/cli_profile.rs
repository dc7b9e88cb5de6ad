//! CLI runs of `wheelwear profile`: outputs, and every validation error reaching the user with
//! a non-zero exit code and a message naming the file (and line where there is one).

mod cli_common;

use std::path::Path;

fn wheelwear(args: &[&str]) -> std::process::Output {
    cli_common::command()
        .args(args)
        .output()
        .expect("binary runs")
}

#[test]
fn s1002_export_writes_csv_figures_and_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s1002");
    let o = wheelwear(&["profile", "s1002", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["profile.csv", "profile.png", "profile.svg", "summary.json"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["points"], 1301);
    assert!((s["flange_height_mm"].as_f64().unwrap() - 28.0).abs() < 0.1);
    assert!((s["flange_thickness_mm"].as_f64().unwrap() - 32.5).abs() < 0.1);
    assert!((s["qr_mm"].as_f64().unwrap() - 10.8).abs() < 0.3);
    // Reading the exported CSV back gives the same summary geometry.
    let o2 = wheelwear(&[
        "profile",
        out.join("profile.csv").to_str().unwrap(),
        "--out",
        dir.path().join("again").to_str().unwrap(),
    ]);
    assert!(
        o2.status.success(),
        "{}",
        String::from_utf8_lossy(&o2.stderr)
    );
    let s2: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("again/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(s2["points"], 1301);
    assert!(
        (s2["flange_thickness_mm"].as_f64().unwrap() - s["flange_thickness_mm"].as_f64().unwrap())
            .abs()
            < 1e-6
    );
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

fn good_rows(n: usize) -> String {
    (0..n)
        .map(|i| format!("{},{}\n", i as f64 - 5.0, -0.01 * (i as f64 - 5.0).powi(2)))
        .collect()
}

/// Each bad file fails with exit code ≠ 0 and names the file, and the line where one exists.
#[test]
fn bad_profiles_fail_with_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cases: Vec<(String, Option<&str>)> = vec![
        (d.join("missing.csv").to_str().unwrap().to_string(), None),
        (
            write(
                d,
                "number.csv",
                &format!("y_mm,z_mm\n{}1.0,x2\n", good_rows(12)),
            ),
            Some("line 14"),
        ),
        (
            write(d, "few.csv", &format!("# few\ny_mm,z_mm\n{}", good_rows(5))),
            None,
        ),
        (
            write(
                d,
                "nan.csv",
                &format!("y_mm,z_mm\n{}100,NaN\n", good_rows(12)),
            ),
            Some("line 14"),
        ),
        (
            write(
                d,
                "order.csv",
                &format!("y_mm,z_mm\n{}3.5,0\n", good_rows(12)),
            ),
            Some("line 14"),
        ),
        (
            write(
                d,
                "dup.csv",
                &format!("y_mm,z_mm\n{}6,-0.01\n", &good_rows(12)),
            ),
            None,
        ),
        (
            write(
                d,
                "cross.csv",
                &format!("y_mm,z_mm\n{}0.5,1\n0.5,-1\n", good_rows(12)),
            ),
            Some("line"),
        ),
        (
            write(
                d,
                "columns.txt",
                &format!("{}1 2 3\n", good_rows(12).replace(',', " ")),
            ),
            Some("line 13"),
        ),
    ];
    for (path, line) in cases {
        let o = wheelwear(&["profile", &path, "--out", d.join("out").to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{path} was accepted");
        assert!(
            err.contains(&path),
            "{path}: message does not name the file: {err}"
        );
        if let Some(l) = line {
            assert!(err.contains(l), "{path}: message does not name {l}: {err}");
        }
    }
}
