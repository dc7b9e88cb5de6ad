//! `wheelwear simulate --curving`: the per-curve summary's files, the quasi-static curving
//! theory's bounds on the angle of attack, and mirror symmetry (a left-hand curve and its
//! right-hand image). All runs: the R500 test curve at 25 m/s on ideal track (~1 s each).

mod cli_common;

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

const HEADER: &str = "segment,radius_m,cant_mm,speed_mps,cant_deficiency_mm,wheelset,\
                      angle_of_attack_mrad,y_mm,wheel,y_over_q_mean,y_over_q_max,q_mean_kn,\
                      t_gamma_mean_n,samples,bogie_yaw_rel_mrad";

/// One `simulate --curving` run kept for the tests that read it.
struct Run {
    dir: tempfile::TempDir,
    summary: Value,
}

impl Run {
    fn new(vehicle: &str, track: &Path, curving: bool) -> Self {
        let dir = tempfile::tempdir().unwrap();
        let mut args = vec!["simulate", "--vehicle", vehicle, "--track"];
        args.push(track.to_str().unwrap());
        args.extend(["--irregularities", "none", "--speed-mps", "25", "--quiet"]);
        args.extend(["--out", dir.path().to_str().unwrap()]);
        if curving {
            args.push("--curving");
        }
        let o = cli_common::command()
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(&args)
            .output()
            .expect("binary runs");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = std::fs::read_to_string(dir.path().join("summary.json")).unwrap();
        let summary = serde_json::from_str(&text).unwrap();
        Self { dir, summary }
    }
    /// The one curve of the R500 test track.
    fn curve(&self) -> &Value {
        let c = self.summary["curving"].as_array().expect("curving array");
        assert_eq!(c.len(), 1, "{c:?}");
        &c[0]
    }
    fn ws(&self, w: usize) -> &Value {
        &self.curve()["wheelsets"][w]
    }
}

fn r500() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tracks/curve-r500.toml")
}

/// The R500 test curve mirrored: radius and superelevation negated (a right-hand curve with the
/// left rail raised), written next to the run.
fn r500_mirrored(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(r500()).unwrap();
    let mirrored = text
        .replace("radius_m = 500", "radius_m = -500")
        .replace("superelevation_mm = 120", "superelevation_mm = -120");
    assert_ne!(mirrored, text);
    let p = dir.join("curve-r500-right.toml");
    std::fs::write(&p, mirrored).unwrap();
    p
}

fn wheelset_left() -> &'static Run {
    static R: OnceLock<Run> = OnceLock::new();
    R.get_or_init(|| Run::new("vehicles/wheelset.toml", &r500(), true))
}

fn y25_left() -> &'static Run {
    static R: OnceLock<Run> = OnceLock::new();
    R.get_or_init(|| Run::new("vehicles/y25.toml", &r500(), true))
}

fn vehicle_key(file: &str, table: &str, key: &str) -> f64 {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let v: toml::Value = toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    v[table][key].as_float().unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn curving_flag_writes_the_documented_columns_and_summary_key() {
    let run = wheelset_left();
    let csv = std::fs::read_to_string(run.dir.path().join("curving.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(HEADER));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // One curve × one wheelset × two wheels.
    assert_eq!(rows.len(), 2, "{csv}");
    let c = run.curve();
    let ws = run.ws(0);
    for (row, label) in rows.iter().zip(["1L", "1R"]) {
        assert_eq!(row.len(), 15);
        assert_eq!(row[14], "", "the suspended wheelset has no bogie");
        assert_eq!((row[0], row[1], row[5], row[8]), ("3", "500", "1", label));
        let num = |k: usize| row[k].parse::<f64>().unwrap();
        assert_eq!(num(6), f(&ws["angle_of_attack_mrad"]));
        assert_eq!(num(2), f(&c["cant_mm"]));
        assert!(num(12) >= 0.0 && num(11) > 0.0 && num(13) > 0.0, "{row:?}");
    }
    let wheels = ws["wheels"].as_array().unwrap();
    assert_eq!(
        (wheels[0]["wheel"].as_str(), wheels[1]["wheel"].as_str()),
        (Some("1L"), Some("1R"))
    );
    // Left-hand curve: the right wheel is the outer one.
    assert_eq!(
        (wheels[0]["outer"].as_bool(), wheels[1]["outer"].as_bool()),
        (Some(false), Some(true))
    );
    // The body is 300 m from s = 160 m; its first 20 % is left out.
    let w = &c["window_m"];
    assert!(
        (f(&w[0]) - 220.0).abs() < 1e-9 && (f(&w[1]) - 460.0).abs() < 1e-9,
        "{w}"
    );
    assert!(
        run.summary["curving_conventions"]
            .as_str()
            .unwrap()
            .contains("20 %")
    );
    for ext in ["png", "svg"] {
        assert!(run.dir.path().join(format!("curving.{ext}")).is_file());
    }
}

#[test]
fn simulate_without_curving_writes_no_curving_outputs() {
    let straight = Path::new(env!("CARGO_MANIFEST_DIR")).join("tracks/straight-1km.toml");
    let dir = tempfile::tempdir().unwrap();
    let o = cli_common::command()
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "simulate",
            "--track",
            straight.to_str().unwrap(),
            "--irregularities",
            "none",
        ])
        .args([
            "--distance-m",
            "10",
            "--quiet",
            "--out",
            dir.path().to_str().unwrap(),
        ])
        .output()
        .expect("binary runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!dir.path().join("curving.csv").exists());
    let s: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    assert!(
        s.get("curving").is_none() && s.get("creep_table").is_some(),
        "{s}"
    );
}

/// A bogie of wheelbase 2a in a curve of radius R: relative to the track tangents at their own
/// positions, which differ by 2a/R, the two wheelsets of a RIGID bogie differ in yaw by exactly
/// 2a/R. Centred on the chord, the leading one would have a/R; with the trailing wheelset radial
/// (0), the leading one has 2a/R — the range for a rigid bogie. The primary's yaw
/// flexibility lets the creep moments turn each wheelset toward radial, so the difference of a
/// real bogie's angles is less than 2a/R but keeps its sign, and the leading wheelset stays
/// under-radial (α > 0, toward the outer rail) below 2a/R. Above the balanced speed (71 mm cant
/// deficiency here) the wheelsets shift outward and the outer wheels carry more load.
#[test]
fn y25_leading_wheelsets_are_under_radial_within_the_rigid_bogie_bound() {
    let run = y25_left();
    let a = 0.5 * vehicle_key("vehicles/y25.toml", "bogie", "wheelbase_m");
    let rigid_mrad = 2.0 * a / 500.0 * 1e3;
    assert!(f(&run.curve()["cant_deficiency_mm"]) > 0.0);
    for (lead, trail) in [(0, 1), (2, 3)] {
        let al = f(&run.ws(lead)["angle_of_attack_mrad"]);
        let at = f(&run.ws(trail)["angle_of_attack_mrad"]);
        assert!(
            al > 0.0 && al < rigid_mrad,
            "ws{}: {al} mrad, 2a/R = {rigid_mrad}",
            lead + 1
        );
        assert!(
            al - at > 0.0 && al - at <= rigid_mrad,
            "ws{}−ws{}: {al} − {at}",
            lead + 1,
            trail + 1
        );
        assert!(f(&run.ws(lead)["y_mm"]) > 0.0, "ws{} not outward", lead + 1);
    }
    for w in 0..4 {
        let wh = &run.ws(w)["wheels"];
        let (l, r) = (f(&wh[0]["q_mean_kn"]), f(&wh[1]["q_mean_kn"]));
        assert!(r > l, "ws{}: outer (right) Q {r} kN ≤ inner {l} kN", w + 1);
    }
}

/// The suspended wheelset's frame follows the track tangent, so radial is zero yaw against it.
/// Steady, the only yaw moments are the primary's −k_ψ ψ (k_ψ = 2 k_x s², longitudinal springs
/// k_x at ±s) and the creep moments, the longitudinal ones at most μ ΣQ b0 (b0 = 0.75 m, half the
/// rolling-circle distance): |α| ≤ μ ΣQ b0 / k_ψ. Needing little moment, the wheelset rolls near
/// the pure-rolling line, where the rolling-radius difference is 2 r0 b0 / R (1.38 mm); it is
/// read from the history over the same window (within 10 %: the creep the spin and the
/// lateral load leave).
#[test]
fn suspended_wheelset_runs_near_radial_on_the_pure_rolling_line() {
    let run = wheelset_left();
    let file = "vehicles/wheelset.toml";
    let k_psi = 2.0
        * vehicle_key(file, "primary", "longitudinal_stiffness_n_per_m")
        * vehicle_key(file, "primary", "semi_spacing_m").powi(2);
    let mu = vehicle_key(file, "contact", "friction_coefficient");
    let r0 = vehicle_key(file, "wheelset", "nominal_radius_m");
    let ws = run.ws(0);
    let q: f64 = (0..2).map(|k| f(&ws["wheels"][k]["q_mean_kn"]) * 1e3).sum();
    let bound_mrad = mu * q * 0.75 / k_psi * 1e3;
    let alpha = f(&ws["angle_of_attack_mrad"]);
    assert!(alpha.abs() < bound_mrad, "{alpha} mrad, bound {bound_mrad}");
    assert!(f(&ws["y_mm"]) > 0.0);
    let h = std::fs::read_to_string(run.dir.path().join("history.csv")).unwrap();
    let mut lines = h.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|c| *c == name).unwrap();
    let (s, rl, rr) = (col("s_m"), col("ws1l_r_mm"), col("ws1r_r_mm"));
    let (mut sum, mut n) = (0.0, 0.0);
    for l in lines {
        let v: Vec<f64> = l
            .split(',')
            .map(|x| x.parse().unwrap_or(f64::NAN))
            .collect();
        if (220.0..460.0).contains(&v[s]) {
            sum += v[rr] - v[rl];
            n += 1.0;
        }
    }
    let pure = 2.0 * r0 * 0.75 / 500.0 * 1e3;
    assert!(
        ((sum / n) - pure).abs() < 0.1 * pure,
        "Δr {} mm vs {pure}",
        sum / n
    );
}

/// How close a mirrored run must come: relative, and absolute floors per quantity.
struct Tolerance {
    rel: f64,
    aoa_mrad: f64,
    y_mm: f64,
    y_over_q: f64,
    q_kn: f64,
    t_gamma_n: f64,
}

/// Mirror check: the right-hand image of the curve must give the same angles and lateral
/// positions (curve-relative signs) and the L and R wheels' values swapped.
fn assert_mirrored(left: &Run, right: &Run, tol: &Tolerance) {
    let close = |a: f64, b: f64, abs: f64, what: &str| {
        let bound = abs + tol.rel * a.abs().max(b.abs());
        assert!((a - b).abs() <= bound, "{what}: {a} vs {b}");
    };
    assert_eq!(f(&left.curve()["radius_m"]), -f(&right.curve()["radius_m"]));
    let n = left.curve()["wheelsets"].as_array().unwrap().len();
    for w in 0..n {
        let (l, r) = (left.ws(w), right.ws(w));
        for (key, abs) in [("angle_of_attack_mrad", tol.aoa_mrad), ("y_mm", tol.y_mm)] {
            close(f(&l[key]), f(&r[key]), abs, &format!("ws{} {key}", w + 1));
        }
        for side in 0..2 {
            let (a, b) = (&l["wheels"][side], &r["wheels"][1 - side]);
            assert_eq!(a["outer"], b["outer"]);
            let keys = [
                ("y_over_q_mean", tol.y_over_q),
                ("q_mean_kn", tol.q_kn),
                ("t_gamma_mean_n", tol.t_gamma_n),
            ];
            for (key, abs) in keys {
                let what = format!("{} {key}", a["wheel"]);
                close(f(&a[key]), f(&b[key]), abs, &what);
            }
        }
    }
}

/// Vehicle, track, profiles and contact are mirror-symmetric, so the exact motion is; the runs
/// differ only by integration error (rtol 1e-4: the adaptive steps are not bit-for-bit mirrored).
/// Measured ≤ 1.3e-4 relative on every mean; 1e-3 (with µ-sized floors) is still far below what
/// a swapped wheel label (outer 110 kN vs inner 87 kN) or a sign slip would give.
#[test]
fn mirrored_curve_mirrors_the_suspended_wheelsets_curving() {
    let dir = tempfile::tempdir().unwrap();
    let right = Run::new("vehicles/wheelset.toml", &r500_mirrored(dir.path()), true);
    let tol = Tolerance {
        rel: 1e-3,
        aoa_mrad: 1e-3,
        y_mm: 1e-3,
        y_over_q: 1e-4,
        q_kn: 1e-3,
        t_gamma_n: 1e-3,
    };
    assert_mirrored(wheelset_left(), &right, &tol);
    let (a, b) = (
        &wheelset_left().ws(0)["wheels"][0],
        &right.ws(0)["wheels"][1],
    );
    let (ma, mb) = (f(&a["y_over_q_max"]), f(&b["y_over_q_max"]));
    assert!((ma - mb).abs() < 1e-4, "Y/Q max {ma} vs {mb}");
}

/// The Y25's Lenoir links and centre bowl are friction elements with a range of stick
/// equilibria: which one a bogie settles in depends on the path, and the mirrored run's path
/// differs by integration error. Measured: means within 1.1 % (Tγ), 2 % / 0.013 mrad (trailing
/// angle); 3 % with floors of 0.03 mrad, 0.05 mm, 0.01 Y/Q, 1 kN/1 N. The maxima of Y/Q follow
/// the stick-slip peaks and are not compared.
#[test]
fn mirrored_curve_mirrors_the_y25_wagons_curving() {
    let dir = tempfile::tempdir().unwrap();
    let right = Run::new("vehicles/y25.toml", &r500_mirrored(dir.path()), true);
    let tol = Tolerance {
        rel: 0.03,
        aoa_mrad: 0.03,
        y_mm: 0.05,
        y_over_q: 0.01,
        q_kn: 1.0,
        t_gamma_n: 1.0,
    };
    assert_mirrored(y25_left(), &right, &tol);
}

/// The Y25's bogies yaw against the carbody by the chord geometry of a curve: with pivots at
/// ±a_p = ±7.1 m on R500 the leading bogie turns +a_p/R = 14.2 mrad toward the inside and the
/// trailing one −a_p/R. Their difference is 2a_p/R plus the difference of the two bogies' own
/// yaws against their track tangents (each about its wheelsets' mean angle of attack, ~1 mrad),
/// hence 10 %; each alone also carries the carbody's yaw against the chord (its two bogies sit at
/// different lateral offsets), hence 20 %. Both wheelsets of a bogie report the same bogie.
#[test]
fn y25_bogies_yaw_against_the_carbody_by_the_chord_geometry() {
    let run = y25_left();
    let a_p = vehicle_key("vehicles/y25.toml", "carbody", "bogie_semi_spacing_m");
    let chord = a_p / 500.0 * 1e3;
    let b = |w: usize| f(&run.ws(w)["bogie_yaw_rel_mrad"]);
    assert!(b(0).is_finite() && b(2).is_finite());
    assert!((b(0) - b(1)).abs() < 1e-2 * chord, "{} {}", b(0), b(1));
    assert!((b(2) - b(3)).abs() < 1e-2 * chord, "{} {}", b(2), b(3));
    assert!(
        ((b(0) - b(2)) / (2.0 * chord) - 1.0).abs() < 0.10,
        "{} {} against ±{chord}",
        b(0),
        b(2)
    );
    assert!((b(0) / chord - 1.0).abs() < 0.2 && (b(2) / chord + 1.0).abs() < 0.2);
}
