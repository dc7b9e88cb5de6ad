//! CLI runs of `wheelwear contact`: the outputs exist, the figures decode, the summary is
//! consistent with the element map, and bad input fails with a non-zero exit and a clear message.

mod cli_common;

use std::path::Path;

fn wheelwear(args: &[&str]) -> std::process::Output {
    cli_common::command()
        .args(args)
        .output()
        .expect("binary runs")
}

fn base(out: &str) -> Vec<&str> {
    vec![
        "contact",
        "--load-n",
        "1e5",
        "--rolling-radius-m",
        "0.46",
        "--xi",
        "0.001",
        "--eta",
        "-0.0005",
        "--phi-per-m",
        "0.3",
        "--out",
        out,
    ]
}

/// Decodes a PNG and checks it is not blank (many non-white pixels: axes, text, colour map).
fn check_png(path: &Path) {
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = dec.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert!(info.width >= 800 && info.height >= 600);
    let non_white = buf[..info.buffer_size()]
        .chunks(3)
        .filter(|c| c != &[255, 255, 255])
        .count();
    assert!(
        non_white > 5000,
        "{}: only {non_white} non-white pixels",
        path.display()
    );
}

#[test]
fn fastsim_run_writes_summary_patch_map_and_figures() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c");
    let o = wheelwear(&base(out.to_str().unwrap()));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for stem in ["pressure", "traction", "centre_strip"] {
        check_png(&out.join(format!("{stem}.png")));
        let svg = std::fs::read_to_string(out.join(format!("{stem}.svg"))).unwrap();
        assert!(svg.contains("<svg"));
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for key in [
        "a_mm",
        "b_mm",
        "p0_mpa",
        "fx_n",
        "fy_n",
        "mz_nm",
        "slip_area_fraction",
    ] {
        assert!(s[key].as_f64().is_some_and(f64::is_finite), "{key} missing");
    }
    // p0 = 3N/(2πab): the summary's own numbers must satisfy it (rounding only).
    let (a, b, p0) = (
        s["a_mm"].as_f64().unwrap(),
        s["b_mm"].as_f64().unwrap(),
        s["p0_mpa"].as_f64().unwrap(),
    );
    assert!((p0 - 3.0 * 1e5 / (2.0 * std::f64::consts::PI * a * b)).abs() < 1e-6 * p0);
    // Kalker's signs: ξ > 0 gives Fx < 0 on the wheel.
    assert!(s["fx_n"].as_f64().unwrap() < 0.0);
    let text = std::fs::read_to_string(out.join("patch.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "x_mm,y_mm,pressure_mpa,tx_mpa,ty_mpa,slip,sliding"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 400);
    // The sliding share of rows is the slip area fraction only by area; both must be in (0, 1).
    let sliding = rows.iter().filter(|r| r[6] == 1.0).count();
    assert!(sliding > 0 && sliding < 400);
    let frac = s["slip_area_fraction"].as_f64().unwrap();
    assert!(frac > 0.0 && frac < 1.0);
}

#[test]
fn models_and_grid_flags_are_honoured() {
    let dir = tempfile::tempdir().unwrap();
    let mut fx = Vec::new();
    for (model, grid) in [
        ("linear", "10x10"),
        ("polach-wet", "8x12"),
        ("fastsim", "40"),
    ] {
        let out = dir.path().join(model);
        let mut args = base(out.to_str().unwrap());
        args.extend([
            "--model",
            model,
            "--grid",
            grid,
            "--wheel-transverse-radius-m",
            "inf",
        ]);
        let o = wheelwear(&args);
        assert!(
            o.status.success(),
            "{model}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        let model_name = if model == "polach-wet" {
            "polach"
        } else {
            model
        };
        assert_eq!(s["model"], model_name);
        fx.push(s["fx_n"].as_f64().unwrap());
    }
    // Linear (no saturation) gives the largest |Fx| of the three at this partial-slip creepage.
    assert!(
        fx[0].abs() > fx[1].abs() && fx[0].abs() > fx[2].abs(),
        "{fx:?}"
    );
}

/// Every bad input exits non-zero with a message that names the problem and the value.
#[test]
fn bad_inputs_fail_with_clear_messages() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bad");
    let out = out.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--load-n", "-5"], "-5"),
        (vec!["--mu", "0"], "friction"),
        (vec!["--mu", "-0.2"], "friction"),
        (vec!["--rolling-radius-m", "0"], "rolling radius"),
        (
            vec!["--rail-transverse-radius-m", "0"],
            "rail transverse radius",
        ),
        (vec!["--xi", "NaN"], "finite"),
        (vec!["--load-n", "nan"], "finite"),
        (vec!["--wheel-transverse-radius-m", "-0.3"], "conformal"),
        (vec!["--grid", "0x20"], "grid"),
        (vec!["--grid", "axb"], "grid"),
        (vec!["--model", "carter"], "carter"),
        (vec!["--contact-angle-rad", "2"], "contact angle"),
        (vec!["--load-n", "0"], "load"),
    ];
    for (extra, needle) in cases {
        let mut args = base(out);
        // Replace the flag's value in the base arguments (clap rejects repeated flags).
        for pair in extra.chunks(2) {
            if let Some(k) = args.iter().position(|a| *a == pair[0]) {
                args[k + 1] = pair[1];
            } else {
                args.extend(pair);
            }
        }
        let o = wheelwear(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{extra:?} should fail");
        assert!(
            err.to_lowercase().contains(&needle.to_lowercase()),
            "{extra:?}: message lacks '{needle}': {err}"
        );
        assert!(!err.contains("panicked"), "{extra:?} panicked: {err}");
    }
}
