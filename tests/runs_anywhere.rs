//! Issue 20: `cargo install` and then `wheelwear study` from another folder failed — every run
//! said `cannot read vehicles/wheelset.toml`. The built binary is run here from an empty
//! temporary folder (no repository file beside it): `list`, the built-in quick study (every run
//! stopped after one update, so it takes seconds), `wear` and `simulate` on their defaults with
//! short distances, and names of built-ins. Results land in the folder it runs from.

mod cli_common;

use std::path::Path;
use std::process::Output;

fn run_ok(dir: &Path, args: &[&str]) -> Output {
    let o = cli_common::command()
        .current_dir(dir)
        .args(args)
        .output()
        .expect("binary runs");
    assert!(
        o.status.success(),
        "{args:?}: {}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

#[test]
fn the_binary_runs_from_an_empty_folder() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    let list = String::from_utf8(run_ok(dir, &["list"]).stdout).unwrap();
    for name in [
        "wheelset",
        "y25-tare",
        "reference-line",
        "reference-line-erri-low",
        "quick",
        "paper",
    ] {
        assert!(list.contains(name), "{list}");
    }
    // The default study (built-in quick), each run stopped after its first update: the plan
    // resolves its vehicle, track and irregularities among the built-ins.
    run_ok(dir, &["study", "--stop-after-updates", "1", "--quiet"]);
    let out = dir.join("reports/out/quick");
    assert!(out.join("index.html").exists());
    let plan = json(&out.join("plan.json"));
    let runs = plan["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 8);
    assert!(
        runs.iter()
            .all(|r| r["settings"]["vehicle"] == "builtin:/vehicles/wheelset.toml"),
        "{plan}"
    );
    assert!(out.join("runs").read_dir().unwrap().count() == 8);
    // `wear` on its defaults (the Y25 wagon on the reference line with its irregularities),
    // one update of a 100 m lap.
    run_ok(
        dir,
        &[
            "wear",
            "--distance-km",
            "0.1",
            "--lap-m",
            "100",
            "--out",
            "w",
        ],
    );
    assert!(json(&dir.join("w/summary.json"))["iterations"].as_u64() >= Some(1));
    // `simulate` on its defaults (the wheelset on the reference line), 20 m; and by names.
    run_ok(dir, &["simulate", "--distance-m", "20", "--out", "s"]);
    run_ok(
        dir,
        &[
            "simulate",
            "--vehicle",
            "y25-tare",
            "--track",
            "curve-r500",
            "--irregularities",
            "reference-line-erri-high",
            "--distance-m",
            "10",
            "--out",
            "s2",
        ],
    );
    assert!(dir.join("s2/history.csv").exists());
    // A file of a built-in's name wins over the built-in.
    std::fs::write(
        dir.join("straight-1km"),
        "name = \"mine\"\n[[segment]]\ntype = \"straight\"\nlength_m = 7\n",
    )
    .unwrap();
    run_ok(dir, &["track", "straight-1km", "--out", "t"]);
    assert_eq!(json(&dir.join("t/summary.json"))["length_m"], 7.0);
}
