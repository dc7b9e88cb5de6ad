//! The closed loop's wear-change step control (`LongtermOptions::max_wear_change`): where the
//! per-lap wear moves between updates by more than the tolerance, the next max-depth step
//! shrinks (never below a quarter of it), and a run saved and resumed under the control continues
//! bit for bit (the step scale and the last per-lap wear are in the checkpoint). Suspended
//! wheelset on the R500 test curve, 25 m/s, no irregularities (~1 s a lap).

use std::path::Path;
use wheelwear::dynamics::scenario::Scenario;
use wheelwear::geometry::TableOptions;
use wheelwear::longterm::settings::{DEFAULT_MAX_WEAR_CHANGE, Settings};
use wheelwear::longterm::{LongtermOptions, Method, RunState, Step, WearRun};
use wheelwear::track::Track;
use wheelwear::vehicle::load_vehicle;

const STEP_M: f64 = 0.05e-3;

fn scenario() -> Scenario {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let model = load_vehicle(&root.join("vehicles/wheelset.toml"), &[]).unwrap();
    let track = Track::from_file(&root.join("tracks/curve-r500.toml")).unwrap();
    Scenario::new(model, track, None, TableOptions::default()).unwrap()
}

fn options(tolerance: Option<f64>) -> LongtermOptions {
    LongtermOptions {
        method: Method::ClosedLoop,
        step: Step::MaxDepth {
            max_depth_step_m: STEP_M,
        },
        distance_m: 5000e3,
        speed_mps: 25.0,
        max_wear_change: tolerance,
        ..LongtermOptions::default()
    }
}

/// The largest depth step of each update (m), both wheels.
fn steps(run: &WearRun) -> Vec<f64> {
    run.state()
        .evolution
        .iter()
        .skip(1)
        .map(|r| {
            r.wheels[0][0]
                .step_max_depth_m
                .max(r.wheels[0][1].step_max_depth_m)
        })
        .collect()
}

/// New profiles conform fast on the curve: the per-lap wear moves by more than 0.05 between the
/// first updates, so with that tolerance the third update's step is below the 0.05 mm bound (and
/// not below the control's floor), while the uncontrolled run keeps taking the bound. The first updates
/// are identical (there is no earlier lap to compare its wear with).
#[test]
fn a_tight_wear_change_tolerance_shortens_the_step() {
    let mut free = WearRun::new(scenario(), options(None)).unwrap();
    let mut held = WearRun::new(scenario(), options(Some(0.05))).unwrap();
    for _ in 0..3 {
        free.step(&mut |_| {}).unwrap();
        held.step(&mut |_| {}).unwrap();
    }
    let (f, h) = (steps(&free), steps(&held));
    assert!(f.iter().all(|d| (d - STEP_M).abs() < 1e-12), "{f:?}");
    assert_eq!(f[0].to_bits(), h[0].to_bits());
    let change = held.state().evolution[2].wear_rate_change.unwrap();
    assert!(change > 0.05, "the test needs a moving wear rate: {change}");
    let floor = STEP_M * wheelwear::longterm::method::MIN_STEP_SCALE;
    assert!(h[2] < STEP_M * 0.99 && h[2] >= floor * 0.99, "{h:?}");
    assert!(held.state().step_scale < 1.0);
}

/// Stopped after two updates, saved, loaded and resumed, the controlled run's third update is
/// the uninterrupted run's, bit for bit.
#[test]
fn a_controlled_run_resumes_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let mut straight = WearRun::new(scenario(), options(Some(0.05))).unwrap();
    for _ in 0..3 {
        straight.step(&mut |_| {}).unwrap();
    }
    let mut first = WearRun::new(scenario(), options(Some(0.05))).unwrap();
    for _ in 0..2 {
        first.step(&mut |_| {}).unwrap();
    }
    first.state().save(dir.path()).unwrap();
    let state = RunState::load(dir.path()).unwrap();
    let mut resumed = WearRun::resume(scenario(), state).unwrap();
    resumed.step(&mut |_| {}).unwrap();
    assert_eq!(straight.state().evolution, resumed.state().evolution);
    assert_eq!(
        straight.state().step_scale.to_bits(),
        resumed.state().step_scale.to_bits()
    );
}

/// The control needs the max-depth step and a tolerance in (0, 2].
#[test]
fn the_control_refuses_a_multiplier_and_a_bad_tolerance() {
    let mut o = options(Some(0.3));
    o.step = Step::Multiplier { laps: 10.0 };
    assert!(
        o.validate()
            .unwrap_err()
            .to_string()
            .contains("max depth step")
    );
    for bad in [0.0, -0.1, 2.5, f64::NAN] {
        let e = options(Some(bad)).validate().unwrap_err().to_string();
        assert!(
            e.contains("max wear change must be in (0, 2]"),
            "{bad}: {e}"
        );
    }
}

/// The settings (flags, config and study keys, service profiles) turn the control on by default
/// with the adaptive step, at [`DEFAULT_MAX_WEAR_CHANGE`]; 0 turns it off (the fixed step); a
/// multiplier runs without it; a value given is kept.
#[test]
fn the_adaptive_closed_loop_runs_the_control_by_default() {
    let tol = |s: Settings| s.options(1354.0).unwrap().max_wear_change;
    assert_eq!(tol(Settings::default()), Some(DEFAULT_MAX_WEAR_CHANGE));
    let off = Settings {
        max_wear_change: Some(0.0),
        ..Settings::default()
    };
    assert_eq!(tol(off), None);
    let given = Settings {
        max_wear_change: Some(0.15),
        max_depth_step_mm: Some(0.025),
        ..Settings::default()
    };
    assert_eq!(tol(given), Some(0.15));
    let multiplier = Settings {
        multiplier: Some(10.0),
        ..Settings::default()
    };
    assert_eq!(tol(multiplier), None);
    let method_iv = Settings {
        method: Some("lateral-classes".into()),
        ..Settings::default()
    };
    assert_eq!(tol(method_iv), None);
}
