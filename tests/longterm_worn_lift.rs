//! Regression for the closed loop on worn 1:20 wheels stopping with "wheel lift (Q = 0)
//! sustained over 2.2 m" on the inner wheel of the R588 curve of the reference line (40 m/s,
//! 286 mm cant deficiency). Profiles: the checkpoints before the failing iterations,
//! `tests/data/cl_lift_798km_noirr_*` (no irregularities, iteration 25, 798 km) and
//! `cl_lift_213km_erri_*` (ERRI irregularities, iteration 11, 213 km).
//!
//! On these wheels the tread → flange hand-over of the outer (right) wheel at Y ≈ −6.39 mm is a
//! contact "wall": beyond it the rigid geometry rides on the 72° flange alone and rises 25–37 mm
//! per mm of Y, and within ~30 µm of Y the flange's Hertz share goes from 0 to 250 kN. The
//! default BDF position tolerance (10 µm) does not resolve that: the run sat inside the wall
//! with 250–330 kN on the flange — ~150 kN of unbalanced lateral force, yet Y still for 0.1 s —
//! and the roll balance left the inner wheel nothing. The quasi-static inner wheel load is
//! 58 kN, so the lift is not physical; the closed loop now runs such a lap again with the
//! position tolerance at 0.1 µm (then Tsit45), see `longterm::run`.

mod common;

use common::{one_lap_fallback, worn_120_scenario_with};
use wheelwear::dynamics::scenario::Scenario;
use wheelwear::dynamics::{RunOptions, simulate};
use wheelwear::longterm::{LongtermOptions, Method, Step, WearRun};
use wheelwear::vehicle::GRAVITY_M_S2;

/// The reference line at 1:20 with the suspended wheelset on the worn profiles `stem`, with the
/// rigid normal model (these regressions are of its contact wall).
fn scenario(stem: &str, irregularities: bool) -> Scenario {
    worn_120_scenario_with(stem, irregularities, &["contact.normal_model=rigid"])
}

/// Initial lateral offsets of the wheelset (m): a result must not hinge on the last bits of
/// the start (issue 19: the rigid lap flipped from pass to fail at 1e-9 m).
const STARTS_M: [f64; 5] = [0.0, 1e-9, 1e-6, 1e-4, 1e-3];

/// The quasi-static inner wheel load in the R588 curve (N): the load transfer of the 286 mm
/// cant deficiency, ΔQ = Σ m a h / (2b), from the vehicle data.
fn quasi_static_inner_load_n(sc: &Scenario) -> f64 {
    let v = 40.0f64;
    let tp = sc.track.at(1080.0);
    let (sphi, cphi) = tp.cant_rad.sin_cos();
    let k = tp.curvature_1_per_m;
    let a = v * v * k * cphi - GRAVITY_M_S2 * sphi;
    let m = &sc.model;
    let mut moment = m.bodies[0].mass_kg * a * m.wheelsets[0].nominal_radius_m;
    for c in &m.carried {
        moment += c.mass_kg * a * c.height_m;
    }
    let weight_n = m.total_mass_kg() * (GRAVITY_M_S2 * cphi + v * v * k * sphi);
    0.5 * weight_n - moment / 1.5
}

/// With the elastic normal model there is no contact wall: from every start of the set, the
/// default integrator runs the closed-loop lap of both failed runs' profiles with no fallback,
/// and the inner wheel keeps its load through the R588 curve: least load above half the
/// quasi-static one, mean within 5 % of it (measured 57.0–57.4 kN without irregularities and
/// 58.3 kN with them against the 57.7 kN balance, least 41–45 kN with them; the rigid model's
/// mean was 64.1 kN, +11 %).
#[test]
fn elastic_worn_lift_laps_need_no_fallback_from_any_start() {
    for (stem, irr) in [("cl_lift_798km_noirr", false), ("cl_lift_213km_erri", true)] {
        for start in STARTS_M {
            let sc = worn_120_scenario_with(stem, irr, &["contact.normal_model=elastic"]);
            let q_qs = quasi_static_inner_load_n(&sc);
            let sys = sc.system(40.0, 0.0).unwrap();
            let opts = RunOptions {
                distance_m: 1110.0,
                initial_lateral_m: start,
                ..RunOptions::default()
            };
            let r = simulate(&sys, &opts, &mut |_| {})
                .unwrap_or_else(|f| panic!("{stem}, start {start} m: {}", f.error));
            let q: Vec<f64> = r
                .history
                .samples
                .iter()
                .filter(|s| s.s_m > 1050.0)
                .map(|s| s.wheelsets[0].wheels[0].q_n)
                .collect();
            let min_q = q.iter().cloned().fold(f64::INFINITY, f64::min);
            let mean = q.iter().sum::<f64>() / q.len() as f64;
            println!(
                "{stem}, start {start:e} m: inner wheel least {:.1} kN, mean {:.1} kN, \
                 quasi-static {:.1} kN",
                min_q * 1e-3,
                mean * 1e-3,
                q_qs * 1e-3
            );
            assert!(
                min_q > 0.5 * q_qs,
                "{stem}, start {start}: least {min_q:.0} N"
            );
            assert!(
                (mean - q_qs).abs() < 0.05 * q_qs,
                "{stem}, start {start}: mean {mean:.0} N vs {q_qs:.0} N"
            );
            drop(sys);
            assert_eq!(
                one_lap_fallback(sc, start),
                None,
                "{stem}, start {start}: the lap needed a fallback"
            );
        }
    }
}

/// The rigid normal model, kept selectable, does not resolve this wall: it is ill-posed there.
/// Its lap on the 798 km profiles with positions resolved to 0.1 µm (the fallback chain's first
/// stage) gave, from the five starts of the set, a least inner-wheel load through the R588 curve
/// of 64.1 kN (start 0, the one trajectory an earlier test of this file checked), a 2.2 m wheel
/// lift at s = 1076 m (1e-9 m), 17.3, 27.6 and 13.7 kN (1e-6, 1e-4, 1e-3 m), against the
/// 57.7 kN balance — decided by the last bits of the start, so no physical bound holds for it
/// from every start, and that test was removed (the elastic test above holds the bound, and a
/// tighter mean, from each). What does hold from every start is that one closed-loop iteration
/// on the profiles of each failed run completes, with the fallback chain as its safety net
/// (before the chain both stopped with the 2.2 m wheel lift on wheel 1L, at s = 1055 m and
/// 1119 m of this lap).
#[test]
fn rigid_closed_loop_runs_the_lap_that_lifted_the_inner_wheel_from_any_start() {
    for (stem, irr) in [("cl_lift_798km_noirr", false), ("cl_lift_213km_erri", true)] {
        for start in STARTS_M {
            let sc = scenario(stem, irr);
            let lap_m = sc.track.length_m();
            let o = LongtermOptions {
                method: Method::ClosedLoop,
                step: Step::Multiplier { laps: 1.0 },
                distance_m: lap_m,
                initial_lateral_m: start,
                ..LongtermOptions::default()
            };
            let mut run = WearRun::new(sc, o).unwrap();
            let row = run
                .step(&mut |_| {})
                .unwrap_or_else(|e| panic!("{stem}, start {start} m: {e}"));
            assert_eq!(row.iteration, 1, "{stem}, start {start} m");
        }
    }
}
