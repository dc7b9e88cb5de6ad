//! `wheelwear study` on a reduced study (4 short wear runs on 100 m straight laps with a 3 mm
//! initial offset, so the wheelset hunts down and wears both tread and flange root): every figure
//! exists in both formats, decodes and is not blank; index.html references only files that exist;
//! `--jobs 1` and `--jobs 2` give identical results; two shards merged give the same report data
//! as one run; an interrupted study resumes without redoing finished runs; bad study files are
//! refused with the key named; the page renders in headless Chromium with no missing image
//! (skipped, saying so, where Chromium is not installed).

mod cli_common;

use std::path::{Path, PathBuf};
use std::process::Output;
use std::sync::OnceLock;

const STUDY: &str = r#"
name = "mini"
title = "Reduced study for the tests"
description = "Constant parameters against the closed loop at two speeds, two multipliers."

[base]
vehicle = "vehicles/wheelset.toml"
track = "tracks/straight-1km.toml"
irregularities = "none"
lap_m = 100
initial_lateral_mm = 3
speed_mps = 30
distance_km = 40

[[group]]
name = "methods"
title = "Method comparison"
reference = { method = "closed-loop" }
[[group.case]]
name = "closed loop"
method = "closed-loop"
multiplier = 200
[[group.case]]
name = "method I"
method = "constant"
multiplier = 200
[group.vary]
speed_mps = [30, 20]

[[group]]
name = "multiplier"
title = "Multiplier comparison"
reference = { multiplier = 100 }
[[group.case]]
name = "method I"
method = "constant"
speed_mps = 30
[group.vary]
multiplier = [100, 200]
"#;

fn wheelwear(args: &[&str]) -> Output {
    cli_common::command()
        .args(args)
        .output()
        .expect("binary runs")
}

fn run_ok(args: &[&str]) -> Output {
    let o = wheelwear(args);
    assert!(
        o.status.success(),
        "{args:?}: {}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// A scratch folder under the target dir (kept for inspection after a failure).
fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("study_cli")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn study_file() -> &'static PathBuf {
    static F: OnceLock<PathBuf> = OnceLock::new();
    F.get_or_init(|| {
        let d = scratch("file");
        let f = d.join("mini.toml");
        std::fs::write(&f, STUDY).unwrap();
        f
    })
}

/// The whole study at --jobs 2, run once and shared by the tests.
fn full_run() -> &'static PathBuf {
    static D: OnceLock<PathBuf> = OnceLock::new();
    D.get_or_init(|| {
        let out = scratch("full");
        let f = study_file().display().to_string();
        run_ok(&[
            "study",
            &f,
            "--jobs",
            "2",
            "--quiet",
            "--out",
            &out.display().to_string(),
        ]);
        out
    })
}

fn report_results(dir: &Path) -> serde_json::Value {
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("report.json")).unwrap()).unwrap();
    v["results"].clone()
}

fn files_under(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut v = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            v.extend(files_under(&p, ext));
        } else if p.extension().is_some_and(|x| x == ext) {
            v.push(p);
        }
    }
    v.sort();
    v
}

/// Decodes a PNG and counts its distinct colours (a blank image has one).
fn png_colours(p: &Path) -> usize {
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(p).unwrap()));
    let mut r = dec.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size()];
    let info = r.next_frame(&mut buf).unwrap();
    let px = info.color_type.samples();
    let mut set = std::collections::HashSet::new();
    for c in buf[..info.buffer_size()].chunks(px) {
        set.insert(c.to_vec());
        if set.len() > 10 {
            break;
        }
    }
    set.len()
}

/// Every PNG of the report decodes and holds more than a handful of colours (axes, text and at
/// least one series), has its SVG, and every `src`/`href` of index.html names an existing file.
#[test]
fn report_figures_decode_and_index_links_exist() {
    let out = full_run();
    let pngs = files_under(&out.join("figures"), "png");
    // 4 per group (wear depth, worn profiles, evolution, trend for the multiplier group only:
    // 3 + 4) and the class figure is absent (no class methods) — at least 7.
    assert!(pngs.len() >= 7, "figures: {pngs:?}");
    for p in pngs.iter().chain(&files_under(&out.join("static"), "png")) {
        assert!(png_colours(p) > 5, "{} looks blank", p.display());
        let svg = std::fs::read_to_string(p.with_extension("svg")).unwrap();
        assert!(
            svg.contains("<svg") && svg.contains("</svg>"),
            "{}",
            p.display()
        );
    }
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    let mut refs = 0;
    for attr in ["src=\"", "href=\""] {
        for part in html.split(attr).skip(1) {
            let target = part.split('"').next().unwrap();
            if target.starts_with('#') {
                continue;
            }
            assert!(
                out.join(target).exists(),
                "index.html names a missing {target}"
            );
            refs += 1;
        }
    }
    assert!(refs > 20, "only {refs} references in index.html");
    let md = std::fs::read_to_string(out.join("index.md")).unwrap();
    assert!(md.contains("Error%") && md.contains("Method comparison"));
    for t in [
        "runs.csv",
        "max_depth.csv",
        "timing.csv",
        "methods_error.csv",
        "multiplier_error.csv",
    ] {
        assert!(out.join("tables").join(t).exists(), "{t}");
    }
}

/// The multiplier group's reference is its own m = 100 run (error exactly 0) and the method
/// group's closed-loop runs are their own references; the shared run (method I, 30 m/s, m = 200)
/// is run once although both groups list it.
#[test]
fn references_and_shared_runs_are_matched() {
    let out = full_run();
    let plan: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("plan.json")).unwrap()).unwrap();
    // methods: 2 cases × 2 speeds; multiplier: m = 100 (new) and m = 200 (shared).
    assert_eq!(plan["runs"].as_array().unwrap().len(), 5);
    let r = report_results(out);
    for g in r["groups"].as_array().unwrap() {
        for m in g["members"].as_array().unwrap() {
            let e = m["error_pct"]["1L"]
                .as_f64()
                .expect("every reference wears");
            if m["run"] == m["reference"] {
                assert_eq!(e, 0.0, "{m}");
            } else {
                assert!(e.is_finite(), "{m}");
            }
        }
    }
}

/// Parallel = serial: the runs are independent and deterministic, so one or two at a time give
/// the same report data and byte-identical wear tables.
#[test]
fn parallel_runs_equal_serial_runs() {
    let full = full_run();
    let serial = scratch("serial");
    let f = study_file().display().to_string();
    run_ok(&[
        "study",
        &f,
        "--jobs",
        "1",
        "--quiet",
        "--out",
        &serial.display().to_string(),
    ]);
    assert_eq!(report_results(full), report_results(&serial));
    for p in files_under(&full.join("runs"), "csv") {
        let rel = p.strip_prefix(full).unwrap();
        if rel.starts_with("runs") && !rel.to_string_lossy().contains("checkpoint") {
            assert_eq!(
                std::fs::read(&p).unwrap(),
                std::fs::read(serial.join(rel)).unwrap(),
                "{}",
                rel.display()
            );
        }
    }
}

/// Two shards run separately and merged give the same report data as the whole study.
#[test]
fn merged_shards_equal_one_run() {
    let full = full_run();
    let (a, b, m) = (scratch("shard1"), scratch("shard2"), scratch("merged"));
    let f = study_file().display().to_string();
    let o = run_ok(&[
        "study",
        &f,
        "--shard",
        "1/2",
        "--out",
        &a.display().to_string(),
    ]);
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("merge"),
        "a partial report says so"
    );
    run_ok(&[
        "study",
        &f,
        "--shard",
        "2/2",
        "--quiet",
        "--out",
        &b.display().to_string(),
    ]);
    let partial: serde_json::Value =
        serde_json::from_slice(&std::fs::read(a.join("report.json")).unwrap()).unwrap();
    assert_eq!(
        partial["missing"].as_array().unwrap().len(),
        2,
        "shard 1 of 2 holds 3 of 5 runs"
    );
    run_ok(&[
        "study",
        "merge",
        &a.display().to_string(),
        &b.display().to_string(),
        "--out",
        &m.display().to_string(),
    ]);
    assert_eq!(report_results(full), report_results(&m));
}

/// An interrupted study (every run stopped after one update) resumes from the checkpoints to the
/// same results; a second resume redoes nothing (finished runs' files untouched).
#[test]
fn interrupted_study_resumes_without_redoing_finished_runs() {
    let full = full_run();
    let d = scratch("resume");
    let f = study_file().display().to_string();
    let ds = d.display().to_string();
    run_ok(&[
        "study",
        &f,
        "--quiet",
        "--stop-after-updates",
        "1",
        "--out",
        &ds,
    ]);
    let partial: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("report.json")).unwrap()).unwrap();
    assert_eq!(
        partial["missing"].as_array().unwrap().len(),
        5,
        "no run finished"
    );
    run_ok(&["study", &f, "--resume", "--quiet", "--out", &ds]);
    assert_eq!(report_results(full), report_results(&d));
    let summaries: Vec<(PathBuf, Vec<u8>)> = files_under(&d.join("runs"), "json")
        .into_iter()
        .filter(|p| p.ends_with("summary.json"))
        .map(|p| (p.clone(), std::fs::read(&p).unwrap()))
        .collect();
    assert_eq!(summaries.len(), 5);
    let o = run_ok(&["study", &f, "--resume", "--out", &ds]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("0 to run (5 finished kept)"));
    for (p, bytes) in summaries {
        assert_eq!(
            std::fs::read(&p).unwrap(),
            bytes,
            "{} was rewritten",
            p.display()
        );
    }
}

/// `wheelwear report DIR` regenerates the same report data from the stored results.
#[test]
fn report_regenerates_from_stored_results() {
    let full = full_run();
    let before = report_results(full);
    run_ok(&["report", &full.display().to_string()]);
    assert_eq!(before, report_results(full));
}

/// Unknown keys anywhere in a study file, unknown figure names and a bad shard are refused,
/// naming what is wrong.
#[test]
fn bad_study_files_are_refused_with_the_key_named() {
    let d = scratch("bad");
    let cases = [
        (
            STUDY.replace("lap_m = 100", "lap_m = 100\nspeeed_mps = 3"),
            "speeed_mps",
        ),
        (
            STUDY.replace(
                "[[group]]\nname = \"methods\"",
                "[[group]]\ncolour = 1\nname = \"methods\"",
            ),
            "colour",
        ),
        (
            format!("{STUDY}\n[report]\nfigures = [\"wear-depht\"]\n"),
            "wear-depht",
        ),
        (
            STUDY.replace("multiplier = [100, 200]", "multiplier = [100, -2]"),
            "multiplier",
        ),
    ];
    for (i, (text, key)) in cases.iter().enumerate() {
        let f = d.join(format!("bad{i}.toml"));
        std::fs::write(&f, text).unwrap();
        let o = wheelwear(&[
            "study",
            &f.display().to_string(),
            "--out",
            &d.join("o").display().to_string(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(key), "case {i}: {err}");
    }
    let o = wheelwear(&[
        "study",
        &study_file().display().to_string(),
        "--shard",
        "3/2",
    ]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("K/N"));
}

/// The page renders in headless Chromium and every image loads (the page's own load handler
/// counts images whose natural width is 0 into `data-broken-images`).
#[test]
fn html_report_renders_in_headless_chromium_without_missing_images() {
    let Some(chromium) = cli_common::chromium() else {
        eprintln!("SKIPPED: no Chromium on this machine (.ci/run installs Debian's chromium)");
        return;
    };
    let out = full_run();
    let profile = scratch("chromium-profile");
    let (n, broken, dom) = cli_common::render_images(chromium, &out.join("index.html"), &profile);
    assert_eq!(broken, 0, "rendered DOM: {dom}");
    assert!(n >= 15 && n != usize::MAX, "only {n} images rendered");
}

/// Issue 19: a study's `integrator` and `rtol` (in `[base]` or per run) reach each run and its
/// summary.json; a bad integrator name is refused naming the key and the value.
#[test]
fn study_integrator_and_rtol_reach_the_runs() {
    let d = scratch("integrator");
    let text = r#"
name = "integrators"
[base]
vehicle = "vehicles/wheelset.toml"
track = "tracks/straight-1km.toml"
irregularities = "none"
lap_m = 100
initial_lateral_mm = 3
distance_km = 0.2
multiplier = 1
integrator = "tsit45"

[[group]]
name = "integrators"
[[group.case]]
name = "tsit45 tight"
rtol = 1e-7
[[group.case]]
name = "bdf"
integrator = "bdf"
"#;
    let f = d.join("integrators.toml");
    std::fs::write(&f, text).unwrap();
    let out = d.join("out");
    run_ok(&[
        "study",
        &f.display().to_string(),
        "--jobs",
        "2",
        "--quiet",
        "--out",
        &out.display().to_string(),
    ]);
    let summary = |id: &str| -> serde_json::Value {
        let p = out.join("runs").join(id).join("summary.json");
        serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap()
    };
    let tight = summary("000-integrators-tsit45-tight");
    assert_eq!(tight["integrator"], "tsit45");
    assert_eq!(tight["rtol"].as_f64(), Some(1e-7));
    let bdf = summary("001-integrators-bdf");
    assert_eq!(bdf["integrator"], "bdf");
    assert_eq!(bdf["rtol"].as_f64(), Some(1e-4));
    let bad = d.join("bad.toml");
    std::fs::write(&bad, text.replace("\"tsit45\"", "\"rk4\"")).unwrap();
    let o = wheelwear(&["study", &bad.display().to_string(), "--dry-run"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("--integrator") && err.contains("\"rk4\""),
        "{err}"
    );
}
