//! Regression tests of issue 20, one per crash or silent NaN found with a handful of bad inputs:
//! each now ends with exit code 1 and one line naming the input (or, in the library, a typed
//! error), never a panic, an abort or a plausible number made from NaN.

mod cli_common;

use std::path::Path;
use std::process::Output;

fn wheelwear(dir: &Path, args: &[&str]) -> Output {
    cli_common::command()
        .current_dir(dir)
        .args(args)
        .output()
        .expect("binary runs")
}

/// Exit code 1 and one line `error: …` that contains `needle`.
fn fails_naming(o: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.starts_with("warning")).collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(
        lines[0].starts_with("error: ") && lines[0].contains(needle),
        "{err}"
    );
}

/// `stability --speeds 10:120:1e-300` asked for 1e302 speeds: a capacity overflow panic.
#[test]
fn stability_scan_with_a_tiny_step_is_an_error() {
    let d = tempfile::tempdir().unwrap();
    let o = wheelwear(d.path(), &["stability", "--speeds", "10:120:1e-300"]);
    fails_naming(&o, "--speeds");
}

/// `track FILE --step-m 1e-300` asked for 1e303 rows: a capacity overflow panic.
#[test]
fn track_table_with_a_tiny_step_is_an_error() {
    let d = tempfile::tempdir().unwrap();
    let o = wheelwear(
        d.path(),
        &[
            "track",
            "reference-line",
            "--step-m",
            "1e-300",
            "--out",
            "o",
        ],
    );
    fails_naming(&o, "--step-m");
}

/// A 1e12 m straight made the segment index allocate 4 TB (abort); the track file is refused,
/// naming the file. A long run on a sane track is refused before its history is allocated.
#[test]
fn huge_tracks_and_runs_are_errors() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(
        d.path().join("long.toml"),
        "name = \"long\"\n[[segment]]\ntype = \"straight\"\nlength_m = 1e12\n",
    )
    .unwrap();
    let o = wheelwear(
        d.path(),
        &["simulate", "--track", "long.toml", "--out", "o"],
    );
    fails_naming(&o, "long.toml");
    let o = wheelwear(
        d.path(),
        &[
            "simulate",
            "--track",
            "straight-1km",
            "--distance-m",
            "1e12",
            "--out",
            "o",
        ],
    );
    fails_naming(&o, "samples");
}

/// A huge `--max-t-gamma-n-per-mm2` built an unbounded table in memory (a row per 0.1 N/mm²).
#[test]
fn wear_law_table_is_bounded() {
    let d = tempfile::tempdir().unwrap();
    let o = wheelwear(
        d.path(),
        &["wear-law", "--max-t-gamma-n-per-mm2", "1e300", "--out", "o"],
    );
    fails_naming(&o, "--max-t-gamma-n-per-mm2");
}

/// Error text: a track without `name` named neither file nor line; a missing file said the OS
/// text twice ("No such file or directory (os error 2): No such file or directory (os error 2)").
#[test]
fn errors_name_the_input_once() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(
        d.path().join("noname.toml"),
        "[[segment]]\ntype = \"straight\"\nlength_m = 10\n",
    )
    .unwrap();
    let o = wheelwear(d.path(), &["track", "noname.toml", "--out", "o"]);
    fails_naming(&o, "noname.toml");
    assert!(String::from_utf8_lossy(&o.stderr).contains("`name`"));
    let o = wheelwear(d.path(), &["track", "missing.toml", "--out", "o"]);
    fails_naming(&o, "missing.toml: No such file or directory");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.matches("No such file").count(), 1, "{err}");
    assert!(!err.contains("os error"), "{err}");
    // An unknown name lists the built-ins.
    let o = wheelwear(d.path(), &["simulate", "--vehicle", "y26", "--out", "o"]);
    fails_naming(&o, "wheelset, y25, y25-tare");
}

/// The right-hand side rejects a NaN lateral state with a typed failure before the contact
/// table's lookup (which would read NaN as its first row, the −15 mm flange).
#[test]
fn the_equations_reject_a_nan_lateral_state() {
    use wheelwear::dynamics::scenario::Scenario;
    use wheelwear::dynamics::system::RhsFailure;
    use wheelwear::geometry::TableOptions;
    use wheelwear::track::Track;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let model =
        wheelwear::vehicle::load_vehicle(&root.join("vehicles/wheelset.toml"), &[]).unwrap();
    let track = Track::from_file(&root.join("tracks/straight-1km.toml")).unwrap();
    let sc = Scenario::new(model, track, None, TableOptions::default()).unwrap();
    let sys = sc.system(30.0, 0.0).unwrap();
    let mut x = sys.initial_state(0.0);
    let mut dx = vec![0.0; x.len()];
    sys.rhs(&x, 0.0, &mut dx);
    assert!(sys.take_failure().is_none());
    let body = sc.model.wheelsets[0].body;
    let y = sys.layout.pos[body][0].expect("the wheelset's lateral coordinate is free");
    x[y] = f64::NAN;
    sys.rhs(&x, 0.0, &mut dx);
    assert!(
        matches!(sys.take_failure(), Some(RhsFailure::NonFinite)),
        "a NaN lateral state must fail as non-finite"
    );
}
