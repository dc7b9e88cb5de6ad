//! CLI runs of `wheelwear track` and `wheelwear irregularity synth|show`: outputs, shipped data
//! reproducible from the documented commands, and errors reaching the user with a non-zero exit
//! code and a message naming the file and the segment or line.

mod cli_common;

use std::path::Path;

fn wheelwear(args: &[&str]) -> std::process::Output {
    cli_common::command()
        .args(args)
        .output()
        .expect("binary runs")
}

fn root(p: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(p)
        .to_str()
        .unwrap()
        .to_string()
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// The reference line: every output file, the summary headline numbers of SPEC §5.1, and the
/// table at the middle of curve 11 (s = 1048 + 62 m): κ = 1/588, cant 130 mm (written with
/// shortest round-trip formatting, so equal to 1e-15 relative).
#[test]
fn track_writes_table_figures_and_summary_for_the_reference_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ref");
    let o = wheelwear(&[
        "track",
        &root("tracks/reference-line.toml"),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "track.csv",
        "summary.json",
        "geometry.png",
        "geometry.svg",
        "plan.png",
        "plan.svg",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let s = json(&out.join("summary.json"));
    assert_eq!(s["length_m"], 1354.0);
    assert_eq!(s["segments"], 13);
    assert_eq!(s["min_radius_m"], 500.0);
    assert_eq!(s["max_cant_mm"], 150.0);
    let text = std::fs::read_to_string(out.join("track.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("s_m,curvature_1_per_m,cant_mm,x_m,y_m,heading_rad")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 1355);
    let r = &rows[1110];
    assert_eq!(r[0], 1110.0);
    assert!((r[1] * 588.0 - 1.0).abs() < 1e-15 && (r[2] - 130.0).abs() < 1e-12);
    assert_eq!(rows[1354][0], 1354.0);
}

/// Shipped files are what the documented commands write (same seeds → same bytes), and `show`
/// reports RMS values within 2 % of the target band integral (1354 m is short: the Riemann sum
/// over ΔΩ = 2π/1354 rad/m misses up to ~1.5 % at the long-wavelength edge).
#[test]
fn shipped_irregularities_are_reproduced_by_synth_and_shown_with_their_target() {
    let dir = tempfile::tempdir().unwrap();
    for (psd, seed) in [("erri-low", "1"), ("erri-high", "2")] {
        let f = dir.path().join(format!("{psd}.csv"));
        let o = wheelwear(&[
            "irregularity",
            "synth",
            "--psd",
            psd,
            "--length-m",
            "1354",
            "--spacing-m",
            "0.1",
            "--seed",
            seed,
            "--band-m",
            "1:120",
            "--out",
            f.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let shipped =
            std::fs::read(root(&format!("irregularities/reference-line-{psd}.csv"))).unwrap();
        assert!(
            std::fs::read(&f).unwrap() == shipped,
            "{psd}: shipped file differs from synth output"
        );
        let out = dir.path().join(format!("show-{psd}"));
        let o = wheelwear(&[
            "irregularity",
            "show",
            f.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        for x in [
            "channels.png",
            "channels.svg",
            "psd.png",
            "psd.svg",
            "summary.json",
        ] {
            assert!(out.join(x).is_file(), "{x} missing");
        }
        let s = json(&out.join("summary.json"));
        assert_eq!(s["target_psd"], psd);
        for ch in ["lateral", "vertical", "crosslevel", "gauge"] {
            let (got, want) = (
                s["rms_mm"][ch].as_f64().unwrap(),
                s["target_rms_mm"][ch].as_f64().unwrap(),
            );
            assert!(
                (got / want - 1.0).abs() < 0.02,
                "{psd} {ch}: {got} vs {want}"
            );
        }
    }
}

/// A measured file with missing channels is shown with warnings in the summary; bad inputs fail
/// with the file and the segment or line named.
#[test]
fn bad_inputs_fail_naming_file_and_place() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let partial = d.join("partial.csv");
    std::fs::write(
        &partial,
        "# partial record\ns_m,vertical_mm\n0,1\n0.3,2\n0.9,1\n1.5,0\n2.0,-1\n2.8,0\n3.1,1\n4,0\n",
    )
    .unwrap();
    let out = d.join("p");
    let o = wheelwear(&[
        "irregularity",
        "show",
        partial.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        json(&out.join("summary.json"))["warnings"]
            .as_array()
            .unwrap()
            .len(),
        3
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("lateral_mm missing"));

    let order = d.join("order.csv");
    std::fs::write(&order, "s_m,lateral_mm\n0,1\n2,1\n# note\n1,0\n").unwrap();
    let bad_track = d.join("bad.toml");
    std::fs::write(&bad_track, "name = \"b\"\n[[segment]]\ntype = \"straight\"\nlength_m = 10\n[[segment]]\ntype = \"curve\"\nlength_m = 10\nradius_m = 0\n").unwrap();
    let (o_, b_) = (order.to_str().unwrap(), bad_track.to_str().unwrap());
    let cases: Vec<(Vec<&str>, &str, &str)> = vec![
        (vec!["irregularity", "show", o_, "--out", "x"], o_, "line 5"),
        (vec!["track", b_, "--out", "x"], b_, "segment 2 (curve)"),
        (
            vec![
                "irregularity",
                "synth",
                "--psd",
                "fra-9",
                "--length-m",
                "10",
                "--out",
                "x.csv",
            ],
            "fra-9",
            "",
        ),
        (
            vec![
                "irregularity",
                "synth",
                "--psd",
                "erri-low",
                "--length-m",
                "10",
                "--spacing-m",
                "0.6",
                "--out",
                "x.csv",
            ],
            "Nyquist",
            "",
        ),
    ];
    for (args, a, b) in cases {
        let o = wheelwear(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} was accepted");
        assert!(err.contains(a) && err.contains(b), "{args:?}: {err}");
    }
}
