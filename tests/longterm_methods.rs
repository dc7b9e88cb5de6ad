//! Long-distance wear strategies agree where they must: on a straight track without
//! irregularities (wheelset started 3 mm off-centre, so the transient and the steady tread
//! contact both wear) every method's total worn area is within 5 % of the closed loop's, real-time
//! and closed loop with m = 1 agree within 2 %, and lateral classes approach real-time as the class
//! size shrinks. Short laps (200 m, 1001 samples) keep the runtime at a few seconds.

use wheelwear::dynamics::scenario::Scenario;
use wheelwear::geometry::TableOptions;
use wheelwear::longterm::{ClassOptions, LongtermOptions, Method, Step, WearRun, wear_depth};
use wheelwear::track::Track;
use wheelwear::vehicle::load_vehicle;

/// The lateral primary stiffness is pinned at 2.5 MN/m (the default file has the Y25 pendulum's
/// 0.6 MN/m): with the softer value the wheelset lingers in the S1002/UIC60 two-point region
/// (|Y| < 0.5 mm), where method IV's points, when they were interpolated from the contact table,
/// differed from real-time's direct contact search by 0.7 % in worn area — a table effect, not a
/// class effect. Both now search the contact directly at their Y.
fn scenario() -> Scenario {
    let model = load_vehicle(
        std::path::Path::new("vehicles/wheelset.toml"),
        &["primary.lateral_stiffness_n_per_m=2.5e6".into()],
    )
    .unwrap();
    let track = Track::from_file(std::path::Path::new("tracks/straight-1km.toml")).unwrap();
    Scenario::new(model, track, None, TableOptions::default()).unwrap()
}

fn options(method: Method) -> LongtermOptions {
    LongtermOptions {
        method,
        step: Step::Multiplier { laps: 1.0 },
        distance_m: 200.0,
        lap_m: Some(200.0),
        initial_lateral_m: 3e-3,
        ..LongtermOptions::default()
    }
}

/// Total worn area of the leading wheelset's two wheels (m²).
fn worn_area(o: LongtermOptions) -> f64 {
    let mut run = WearRun::new(scenario(), o).unwrap();
    while !run.finished() {
        run.step(&mut |_| {}).unwrap();
    }
    let sc = run.scenario();
    let init = run.initial_profiles();
    wear_depth(&init[0][0], &sc.wheels[0].left).worn_area_m2
        + wear_depth(&init[0][1], &sc.wheels[0].right).worn_area_m2
}

/// 5 % is the SPEC-level agreement expected of the statistical methods on a case whose
/// parameters hardly vary (measured spread: 3 %; method I is the crudest).
#[test]
fn all_methods_agree_on_worn_area_on_straight_track() {
    let reference = worn_area(options(Method::ClosedLoop));
    assert!(reference > 0.0);
    for m in Method::ALL {
        let a = worn_area(options(m));
        let err = (a - reference) / reference;
        assert!(
            err.abs() < 0.05,
            "{}: worn area {a:e} m² vs {reference:e} m² ({:.2} %)",
            m.name(),
            100.0 * err
        );
    }
}

/// Real-time evaluates the same samples on a direct contact search instead of the dynamics'
/// tabulated points and updates after every sample; over one lap the profile barely changes,
/// so only the table interpolation separates them (measured 0.02 %; bound 2 % as briefed).
#[test]
fn real_time_matches_closed_loop_with_unit_multiplier() {
    let cl = worn_area(options(Method::ClosedLoop));
    let rt = worn_area(options(Method::RealTime));
    assert!(
        ((rt - cl) / cl).abs() < 0.02,
        "real-time {rt:e} vs closed loop {cl:e}"
    );
}

/// With one sample per class, method IV evaluates every sample like real-time does (only the
/// table lookup differs: measured 0.02 %); with 200-sample classes the medians stand for their
/// class (measured 0.7 %). The limit must be closer than the coarse classes, and within 0.2 %.
#[test]
fn lateral_classes_tend_to_real_time_as_classes_shrink() {
    let rt = worn_area(options(Method::RealTime));
    let err = |size: usize| {
        let mut o = options(Method::LateralClasses);
        o.classes = ClassOptions {
            size: Some(size),
            ..ClassOptions::default()
        };
        ((worn_area(o) - rt) / rt).abs()
    };
    let (coarse, fine) = (err(200), err(1));
    assert!(fine < coarse, "size 1: {fine:e}, size 200: {coarse:e}");
    assert!(fine < 2e-3, "size 1: {fine:e}");
}

/// The statistical methods keep tables over ±6 mm after an update (they read them only for the
/// conicity and warm starts): those rows are the full table's rows bit for bit (both sweep
/// outward from Y = 0); the 3 mm equivalent conicity agrees to 1e-9 relative (Δr is
/// interpolated over all the rows, so the ends reach the interior at ~2e-10 — measured), and the
/// dynamics refuses to run on them rather than clamping Y at 6 mm.
#[test]
fn centre_tables_are_the_full_tables_rows_and_refuse_the_dynamics() {
    let full = scenario();
    let mut centre = scenario();
    centre
        .set_wheels_near_centre(full.wheels.clone(), 6e-3)
        .unwrap();
    let (f, c) = (&full.tables[0], &centre.tables[0]);
    assert_eq!(c.rows().len(), 241);
    let off = (f.rows().len() - c.rows().len()) / 2;
    assert_eq!(&f.rows()[off..off + c.rows().len()], c.rows());
    let (kf, kc) = (f.conicity(&[0.003])[0], c.conicity(&[0.003])[0]);
    assert!((kf - kc).abs() < 1e-9 * kf, "{kf} vs {kc}");
    let err = centre
        .system(40.0, 0.0)
        .err()
        .expect("partial tables refused");
    assert!(err.to_string().contains("±6 mm"), "{err}");
    assert!(full.system(40.0, 0.0).is_ok());
}
