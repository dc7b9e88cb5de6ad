//! Physical checks of the vehicle dynamics (suspended wheelset): Klingel's kinematic
//! oscillation against the geometry stage's own conicity, curving toward the outer rail with
//! flange contact at high cant deficiency and none at balanced speed, static equilibrium of the
//! wheel loads, a trailed wheelset's zero net longitudinal creep force, stability trends, and
//! bit-identical reruns.

use std::path::Path;
use wheelwear::dynamics::scenario::Scenario;
use wheelwear::dynamics::stability::{critical_speed, linear_growth_rate};
use wheelwear::dynamics::{RunOptions, RunResult, simulate};
use wheelwear::geometry::TableOptions;
use wheelwear::track::Track;
use wheelwear::vehicle::{GRAVITY_M_S2, load_vehicle};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn scenario(track: &str, sets: &[&str]) -> Scenario {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let model = load_vehicle(&root().join("vehicles/wheelset.toml"), &sets).unwrap();
    let track = Track::from_file(&root().join("tracks").join(track)).unwrap();
    Scenario::new(model, track, None, TableOptions::default()).unwrap()
}

fn run(sc: &Scenario, v: f64, distance_m: f64, y0_m: f64) -> RunResult {
    let sys = sc.system(v, 0.0).unwrap();
    simulate(
        &sys,
        &RunOptions {
            distance_m,
            initial_lateral_m: y0_m,
            ..RunOptions::default()
        },
        &mut |_| {},
    )
    .unwrap()
}

/// Without primary stiffness at low speed the wheelset oscillates kinematically with Klingel's
/// wavelength 2π√(r0 b0/γe), γe the EN 15302 conicity of the geometry table at the oscillation's
/// 1 mm amplitude. 10 % covers the spin and gravitational-stiffness terms the formula neglects.
#[test]
fn free_wheelset_oscillates_with_klingels_wavelength() {
    let free = [
        "primary.longitudinal_stiffness_n_per_m=0",
        "primary.lateral_stiffness_n_per_m=0",
        "primary.longitudinal_damping_n_s_per_m=0",
        "primary.lateral_damping_n_s_per_m=0",
    ];
    let sc = scenario("straight-1km.toml", &free);
    let r = run(&sc, 5.0, 40.0, 1e-3);
    let ys: Vec<(f64, f64)> = r
        .history
        .samples
        .iter()
        .map(|s| (s.s_m, s.wheelsets[0].y_m))
        .collect();
    let crossings: Vec<f64> = ys
        .windows(2)
        .filter(|w| (w[0].1 < 0.0) != (w[1].1 < 0.0))
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * w[0].1 / (w[0].1 - w[1].1))
        .collect();
    assert!(crossings.len() >= 5, "{crossings:?}");
    let wavelength = (crossings[4] - crossings[0]) / 2.0;
    let table = &sc.tables[0];
    let conicity = table.conicity(&[1e-3])[0];
    let row0 = table.lookup(0.0);
    let b0 = 0.5 * (row0.left.points[0].y_track_m - row0.right.points[0].y_track_m);
    let expected = 2.0 * std::f64::consts::PI * (0.46 * b0 / conicity).sqrt();
    assert!(
        (wavelength - expected).abs() / expected < 0.10,
        "wavelength {wavelength:.3} m vs Klingel {expected:.3} m (conicity {conicity:.3}, b0 {b0:.3})"
    );
}

/// In the R500 left curve (120 mm cant) at 45 m/s (476 mm cant deficiency) the wheelset moves
/// toward the outer (right) rail into flange contact (contact angle > 0.5 rad); at the balanced
/// speed (19.8 m/s) it stays on the tread. (At 40 m/s, 369 mm, it sits on the flange root at
/// Y ≈ −5.9 mm, δ ≈ 0.47 rad: just short of the geometry stage's 0.5 rad flange threshold.)
#[test]
fn curving_goes_to_the_outer_flange_only_with_cant_deficiency() {
    let sc = scenario("curve-r500.toml", &[]);
    let in_curve = |r: &RunResult| {
        r.history
            .samples
            .iter()
            .filter(|s| (s.curvature_1_per_m - 1.0 / 500.0).abs() < 1e-9 && s.s_m > 220.0)
            .cloned()
            .collect::<Vec<_>>()
    };
    let fast = run(&sc, 45.0, 420.0, 0.0);
    let c = in_curve(&fast);
    assert!(!c.is_empty());
    let flange_right = c
        .iter()
        .filter(|s| s.wheelsets[0].wheels[1].flange())
        .count() as f64
        / c.len() as f64;
    let mean_y = c.iter().map(|s| s.wheelsets[0].y_m).sum::<f64>() / c.len() as f64;
    assert!(mean_y < -4e-3, "mean y {mean_y}");
    assert!(
        flange_right > 0.8,
        "outer flange contact in {flange_right:.2} of the curve"
    );
    let slow = run(&sc, 19.8, 420.0, 0.0);
    let c = in_curve(&slow);
    assert!(
        c.iter()
            .all(|s| !s.wheelsets[0].wheels[0].flange() && !s.wheelsets[0].wheels[1].flange()),
        "flange contact at balanced speed"
    );
}

/// On a straight at 20 m/s the wheelset is centred (after the start-up), the wheel loads sum to
/// the axle load within 0.5 %, and the net longitudinal creep force of the trailed wheelset
/// averages to under 0.5 % of the wheel load (no traction, no braking).
#[test]
fn straight_running_is_centred_and_in_equilibrium() {
    let sc = scenario("straight-1km.toml", &[]);
    let r = run(&sc, 20.0, 200.0, 0.0);
    let tail = &r.history.samples[r.history.samples.len() / 2..];
    assert!(tail.iter().all(|s| s.wheelsets[0].y_m.abs() < 1e-3));
    let weight = sc.model.total_mass_kg() * GRAVITY_M_S2;
    let q: f64 = tail
        .iter()
        .map(|s| s.wheelsets[0].wheels.iter().map(|w| w.q_n).sum::<f64>())
        .sum::<f64>()
        / tail.len() as f64;
    assert!(
        (q - weight).abs() / weight < 5e-3,
        "ΣQ {q} vs weight {weight}"
    );
    let fx: f64 = tail
        .iter()
        .map(|s| {
            s.wheelsets[0]
                .wheels
                .iter()
                .flat_map(|w| w.points.iter().flatten().map(|p| p.fx_n))
                .sum::<f64>()
        })
        .sum::<f64>()
        / tail.len() as f64;
    assert!(
        fx.abs() < 5e-3 * weight / 2.0,
        "mean net longitudinal creep force {fx} N"
    );
}

/// Linear critical speed rises with the primary longitudinal (yaw) stiffness and falls with
/// conicity (1:40 rails: γe(3 mm) = 0.18; 1:20 rails: 0.009), Wickens' classic trends.
#[test]
fn critical_speed_rises_with_yaw_stiffness_and_falls_with_conicity() {
    let speeds: Vec<f64> = (1..=24).map(|k| 5.0 * k as f64).collect();
    let vc = |sc: &Scenario| {
        critical_speed(&speeds, 0.5, &mut |v| linear_growth_rate(sc, v))
            .unwrap()
            .unwrap_or(f64::INFINITY)
    };
    let soft = vc(&scenario(
        "straight-1km.toml",
        &["primary.longitudinal_stiffness_n_per_m=2e5"],
    ));
    let stiff = vc(&scenario(
        "straight-1km.toml",
        &["primary.longitudinal_stiffness_n_per_m=4e5"],
    ));
    assert!(
        soft.is_finite() && stiff > soft,
        "soft {soft} stiff {stiff}"
    );
    let text = std::fs::read_to_string(root().join("tracks/straight-1km.toml")).unwrap();
    let text = if text.contains("rail_inclination") {
        text.replace("\"1:40\"", "\"1:20\"")
    } else {
        text.replacen("\n", "\nrail_inclination = \"1:20\"\n", 1)
    };
    let model = load_vehicle(
        &root().join("vehicles/wheelset.toml"),
        &["primary.longitudinal_stiffness_n_per_m=2e5".into()],
    )
    .unwrap();
    let low_conicity = Scenario::new(
        model,
        Track::from_toml_str(&text, &root().join("tracks")).unwrap(),
        None,
        TableOptions::default(),
    )
    .unwrap();
    assert!(
        vc(&low_conicity) > soft,
        "1:20 rails must be more stable than 1:40"
    );
}

/// The same inputs give bit-identical histories.
#[test]
fn reruns_are_bit_identical() {
    let sc = scenario("reference-line.toml", &[]);
    let a = run(&sc, 30.0, 60.0, 1e-3);
    let b = run(&sc, 30.0, 60.0, 1e-3);
    assert_eq!(a.history, b.history);
}
