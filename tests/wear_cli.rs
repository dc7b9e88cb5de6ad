//! CLI runs of `wheelwear wear-law` and `wheelwear contact --wear`: files, summary keys, the
//! SPEC law value, mass conservation between wear.csv and the summary, and errors exiting
//! non-zero with the numbers in the message.

mod cli_common;

fn wheelwear(args: &[&str]) -> std::process::Output {
    cli_common::command()
        .args(args)
        .output()
        .expect("binary runs")
}

fn summary(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// The seed law's table hits the SPEC value at 10 N/mm² (the CSV round-trips f64 exactly, the
/// table step is 0.1 so x = 10 is a row up to one rounding: 1e-12).
#[test]
fn wear_law_tabulates_the_seed_law() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("law");
    let o = wheelwear(&["wear-law", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "wear_law.csv",
        "wear_law.png",
        "wear_law.svg",
        "summary.json",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let mut rdr = csv::Reader::from_path(out.join("wear_law.csv")).unwrap();
    let row = rdr
        .records()
        .map(|r| r.unwrap())
        .find(|r| (r[0].parse::<f64>().unwrap() - 10.0).abs() < 1e-9)
        .expect("x = 10 row");
    let v: f64 = row[1].parse().unwrap();
    assert!((v - 0.0558511).abs() < 1e-12, "{v}");
    assert!((summary(&out)["rate_at_10_n_per_mm2"].as_f64().unwrap() - 0.0558511).abs() < 1e-12);
    let bad = wheelwear(&[
        "wear-law",
        "--law",
        "linear",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("linear"));
}

/// `contact --wear`: wear.csv's node masses sum to the summary's mass loss (the per-node mass is
/// depth·ds·2πr·ρ, the inverse of the deposition: 1e-9 relative), figures exist.
#[test]
fn contact_wear_writes_profile_wear_and_conserves_mass() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c");
    let o = wheelwear(&[
        "contact",
        "--load-n",
        "1e5",
        "--rolling-radius-m",
        "0.46",
        "--xi",
        "2e-3",
        "--eta",
        "-1e-3",
        "--phi-per-m",
        "0.8",
        "--wear",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "wear.csv",
        "wear_law.png",
        "wear_elements.svg",
        "wear_depth.png",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let s = summary(&out);
    let mass = s["mass_loss_mg_per_m"].as_f64().unwrap();
    assert!(mass > 0.0);
    assert!(s["type3_elements"].as_u64().is_some());
    let mut rdr = csv::Reader::from_path(out.join("wear.csv")).unwrap();
    assert_eq!(
        rdr.headers().unwrap(),
        vec!["y_mm", "mass_mg_per_m", "depth_mm_per_m"]
    );
    let total: f64 = rdr
        .records()
        .map(|r| r.unwrap()[1].parse::<f64>().unwrap())
        .sum();
    assert!((total - mass).abs() <= 1e-9 * mass, "{total} vs {mass}");
    // A patch beyond the profile is an error naming the position.
    let bad = wheelwear(&[
        "contact",
        "--load-n",
        "1e5",
        "--rolling-radius-m",
        "0.46",
        "--xi",
        "2e-3",
        "--eta",
        "0",
        "--phi-per-m",
        "0",
        "--wear",
        "--wheel-y-mm",
        "58",
        "--out",
        dir.path().join("bad").to_str().unwrap(),
    ]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("58.000 mm"));
}
