//! `wheelwear wear --depth vertical`: the seed's convention changes only the reported depth
//! (`max_depth_mm`, `wear_*.csv`), never the run: the worn profiles and `evolution.csv` are
//! byte-identical to the default (normal) run's.

use std::path::Path;
mod cli_common;

fn run(out: &Path, extra: &[&str]) -> serde_json::Value {
    let o = cli_common::command()
        .args([
            "wear",
            "--vehicle",
            "vehicles/wheelset.toml",
            "--irregularities",
            "none",
        ])
        .args(["--track", "tracks/curve-r500.toml", "--distance-km", "1.24"])
        .args([
            "--multiplier",
            "1",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ])
        .args(extra)
        .output()
        .expect("binary runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

/// Same run, two conventions: identical profiles and evolution; the reported maxima are the
/// summary's `max_depth_mm_vertical` / `_normal` of either run (exactly: the same function on
/// the same profiles), the vertical one never below the normal one (1/cos δ ≥ 1).
#[test]
fn vertical_depth_changes_only_the_reported_depth() {
    let dir = tempfile::tempdir().unwrap();
    let (n, v) = (dir.path().join("normal"), dir.path().join("vertical"));
    let sn = run(&n, &[]);
    let sv = run(&v, &["--depth", "vertical"]);
    for f in ["profile_left.csv", "profile_right.csv", "evolution.csv"] {
        assert_eq!(
            std::fs::read(n.join(f)).unwrap(),
            std::fs::read(v.join(f)).unwrap(),
            "{f} differs"
        );
    }
    assert_eq!(sn["depth_convention"], "normal");
    assert_eq!(sv["depth_convention"], "vertical");
    for side in ["left", "right"] {
        assert_eq!(sn["max_depth_mm"][side], sn["max_depth_mm_normal"][side]);
        assert_eq!(sv["max_depth_mm"][side], sn["max_depth_mm_vertical"][side]);
        let (dn, dv) = (
            sn["max_depth_mm"][side].as_f64().unwrap(),
            sv["max_depth_mm"][side].as_f64().unwrap(),
        );
        assert!(dn > 0.0 && dv >= dn, "{side}: normal {dn}, vertical {dv}");
    }
    let o = cli_common::command()
        .args(["wear", "--depth", "sideways", "--out"])
        .arg(dir.path().join("bad"))
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("sideways"));
}
