//! The closed loop over a mix of service cases (`longterm::mixed`) against the plain closed
//! loop it generalises: one case at share 1 is the plain closed loop bit for bit; two cases at
//! shares s and 1 − s wear, in their first update, the share-weighted sum of what each wears
//! alone; a mix stopped, saved and resumed continues bit for bit; bad shares are refused with
//! the case named. Suspended wheelset, reference line (ERRI-low, 40 m/s) and the R500 test
//! curve (25 m/s), adaptive 0.05 mm step.

use std::path::Path;
use wheelwear::dynamics::scenario::Scenario;
use wheelwear::geometry::TableOptions;
use wheelwear::longterm::{LongtermOptions, Method, MixCase, MixedRun, Step, WearRun};
use wheelwear::track::{Irregularity, IrregularityOptions, Track};
use wheelwear::vehicle::load_vehicle;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn scenario(track: &str, irregular: bool) -> Scenario {
    let model = load_vehicle(&root().join("vehicles/wheelset.toml"), &[]).unwrap();
    let track = Track::from_file(&root().join(format!("tracks/{track}.toml"))).unwrap();
    let irr = irregular.then(|| {
        Irregularity::from_csv(
            track.irregularity_path().unwrap(),
            &IrregularityOptions::default(),
        )
        .unwrap()
    });
    Scenario::new(model, track, irr, TableOptions::default()).unwrap()
}

fn options(speed_mps: f64) -> LongtermOptions {
    LongtermOptions {
        method: Method::ClosedLoop,
        step: Step::MaxDepth {
            max_depth_step_m: 0.05e-3,
        },
        distance_m: 3000e3,
        speed_mps,
        ..LongtermOptions::default()
    }
}

fn line(share: f64) -> MixCase {
    MixCase {
        name: "reference line".into(),
        share,
        scenario: scenario("reference-line", true),
        options: options(40.0),
    }
}

fn curve(share: f64) -> MixCase {
    MixCase {
        name: "R500".into(),
        share,
        scenario: scenario("curve-r500", false),
        options: options(25.0),
    }
}

fn bits(run: &WearRun) -> Vec<u64> {
    run.scenario()
        .wheels
        .iter()
        .flat_map(|w| [&w.left, &w.right])
        .flat_map(|p| p.y().iter().chain(p.z()).map(|v| v.to_bits()))
        .collect()
}

#[test]
fn one_case_at_share_one_is_the_plain_closed_loop_bit_for_bit() {
    let mut plain = WearRun::new(scenario("reference-line", true), options(40.0)).unwrap();
    let mut mix = MixedRun::new(vec![line(1.0)]).unwrap();
    for _ in 0..3 {
        plain.step(&mut |_| {}).unwrap();
        mix.step(&|_| {}).unwrap();
    }
    assert_eq!(bits(&plain), bits(mix.leader()));
    assert_eq!(plain.state().evolution, mix.leader().state().evolution);
    assert_eq!(plain.state().laps_done, mix.leader().state().laps_done);
}

/// The cases' laps are independent runs on the same profiles, and the mix only weights their
/// accumulated depths: the sum differs from s·A/L_A + (1 − s)·B/L_B only by the rounding of the
/// weights k_c = s_c·L_1/L_c (a few ulp), so 1e-12 of the largest depth rate is already loose.
#[test]
fn two_cases_wear_the_share_weighted_sum_of_their_single_runs() {
    let first = |cases: Vec<MixCase>| {
        let mut run = MixedRun::new(cases).unwrap();
        run.step(&|_| {}).unwrap();
        run.last_wear_per_m().unwrap().to_vec()
    };
    let s = 0.3;
    let a = first(vec![line(1.0)]);
    let b = first(vec![curve(1.0)]);
    let mixed = first(vec![line(s), curve(1.0 - s)]);
    for (w, pair) in mixed.iter().enumerate() {
        for side in 0..2 {
            let (m, a, b) = (&pair[side], &a[w][side], &b[w][side]);
            assert_eq!(m.len(), a.len());
            let scale = m.iter().fold(0.0f64, |x, v| x.max(v.abs()));
            assert!(scale > 0.0, "wheel {w}/{side} wore nothing");
            for k in 0..m.len() {
                let want = s * a[k] + (1.0 - s) * b[k];
                assert!(
                    (m[k] - want).abs() <= 1e-12 * scale,
                    "wheel {w}/{side} node {k}: mix {} vs s·A + (1 − s)·B {want}",
                    m[k]
                );
            }
        }
    }
    // The curve wears more per metre than the line; the mix lies between them.
    let total = |x: &Vec<[Vec<f64>; 2]>| x[0].iter().flatten().sum::<f64>();
    let (ta, tb, tm) = (total(&a), total(&b), total(&mixed));
    assert!(ta.min(tb) < tm && tm < ta.max(tb), "{ta} {tm} {tb}");
}

#[test]
fn a_resumed_mix_continues_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let mut straight = MixedRun::new(vec![line(0.6), curve(0.4)]).unwrap();
    for _ in 0..3 {
        straight.step(&|_| {}).unwrap();
    }
    let mut first = MixedRun::new(vec![line(0.6), curve(0.4)]).unwrap();
    first.step(&|_| {}).unwrap();
    first.save(dir.path()).unwrap();
    drop(first);
    let state = MixedRun::load(dir.path()).unwrap();
    let mut resumed = MixedRun::resume(vec![line(0.6), curve(0.4)], state).unwrap();
    for _ in 0..2 {
        resumed.step(&|_| {}).unwrap();
    }
    assert_eq!(bits(straight.leader()), bits(resumed.leader()));
    assert_eq!(
        straight.leader().state().evolution,
        resumed.leader().state().evolution
    );
    assert_eq!(straight.case_mass_mg(), resumed.case_mass_mg());
    // Both cases contributed wear to both wheels.
    for c in straight.case_mass_mg() {
        assert!(c[0][0] > 0.0 && c[0][1] > 0.0);
    }
}

#[test]
fn shares_must_be_positive_and_sum_to_one() {
    let e = MixedRun::new(vec![line(0.6), curve(0.3)]).err().unwrap();
    assert!(e.to_string().contains("sum to 0.9"), "{e}");
    let e = MixedRun::new(vec![line(1.2), curve(-0.2)]).err().unwrap();
    assert!(e.to_string().contains("share must be in (0, 1]"), "{e}");
    let e = MixedRun::new(vec![]).err().unwrap();
    assert!(e.to_string().contains("at least one case"), "{e}");
}
