//! Regression for a worn wheel that has become nearly conformal to a 1:20 rail (profiles of a
//! closed-loop run after 259 km, `tests/data/worn120_*.csv`): its gap to the rail stays within
//! 0.04 mm over 45 mm of the wheel at flange contact, so the rigid search finds four flange
//! minima within the tolerance. Taking the next-lowest of them as the second point dropped the
//! tread, the whole wheel load acted along the flange normal (0.02 m from the wheelset centre)
//! and the roll balance asked the other wheel for a negative load: the dynamics stopped with a
//! spurious wheel lift at s = 244.6 m.

mod common;

use common::root;
use wheelwear::dynamics::{RunOptions, simulate};
use wheelwear::geometry::{
    FLANGE_ANGLE_RAD, GeometryTable, RailPair, TableOptions, WheelsetProfiles,
};
use wheelwear::profile::{Profile, ProfileKind};
use wheelwear::vehicle::GRAVITY_M_S2;

fn worn(side: &str) -> String {
    root()
        .join(format!("tests/data/worn120_{side}.csv"))
        .to_string_lossy()
        .into_owned()
}

/// In every row where the worn left wheel touches with its flange and a tread-part point lies
/// within the second-point tolerance (0.1 mm), the second point is on the tread part (tread +
/// flange), not another minimum of the same conformal flange. Rows Y = 6.310…6.350 mm: there the
/// tread part is within 0.093 mm of touching (gap profile of the diagnosis, /work/notes/robust.md);
/// beyond 6.355 mm it is over 0.1 mm and a second flange minimum is the right second point.
#[test]
fn flange_contact_on_a_conformal_worn_wheel_keeps_a_tread_point() {
    let read = |s: &str| Profile::builtin_or_file(&worn(s), ProfileKind::Wheel).unwrap();
    let wp = WheelsetProfiles::new(read("left"), read("right"), 1.360, 0.46).unwrap();
    let rails = RailPair::uic60(0.05f64.atan(), 1.435).unwrap();
    let opts = TableOptions {
        y_max_m: 6.4e-3,
        step_m: 0.005e-3,
        ..TableOptions::default()
    };
    let table = GeometryTable::build(&wp, &rails, &opts).unwrap();
    let mut flange_rows = 0;
    for row in table
        .rows()
        .iter()
        .filter(|r| r.y_m > 6.3e-3 && r.y_m < 6.3525e-3)
    {
        let l = &row.left;
        if l.main().contact_angle_rad <= FLANGE_ANGLE_RAD {
            continue;
        }
        flange_rows += 1;
        let second = l.second().unwrap_or_else(|| {
            panic!(
                "Y = {:.3} mm: flange contact without a second point",
                row.y_m * 1e3
            )
        });
        assert!(
            second.contact_angle_rad < FLANGE_ANGLE_RAD,
            "Y = {:.3} mm: second point at y_wheel = {:.2} mm, δ = {:.3} rad is on the flange too",
            row.y_m * 1e3,
            second.y_wheel_m * 1e3,
            second.contact_angle_rad
        );
    }
    // Y = 6.310…6.350 mm are 9 flange rows at 0.005 mm; fewer would mean the test no longer
    // looks at the conformal flange.
    assert!(flange_rows >= 8, "only {flange_rows} flange rows");
}

/// Through the stretch of the reference line at 1:20 where the run failed (s = 244.6 m, left
/// flange contact on straight track), both wheels keep a positive load: flange contact on
/// straight track shifts load toward the flanging wheel but never lifts the other one.
#[test]
fn flange_contact_on_straight_track_does_not_lift_the_other_wheel() {
    let sc = common::worn_120_scenario("worn120", true);
    assert!((sc.track.rail_inclination_rad() - 0.05f64.atan()).abs() < 1e-9);
    let sys = sc.system(40.0, 0.0).unwrap();
    let opts = RunOptions {
        distance_m: 260.0,
        ..RunOptions::default()
    };
    let r = simulate(&sys, &opts, &mut |_| {}).unwrap_or_else(|f| panic!("{}", f.error));
    let static_n = 0.5 * sc.model.total_mass_kg() * GRAVITY_M_S2;
    let mut flange_samples = 0;
    let mut min_q = f64::INFINITY;
    for s in &r.history.samples {
        let w = &s.wheelsets[0].wheels;
        if w[0]
            .points
            .iter()
            .flatten()
            .any(|p| p.contact_angle_rad > FLANGE_ANGLE_RAD)
        {
            flange_samples += 1;
        }
        min_q = min_q.min(w[0].q_n).min(w[1].q_n);
    }
    assert!(
        flange_samples > 0,
        "the stretch no longer reaches flange contact"
    );
    // Before the fix the right wheel's load went to −9 kN here. With the tread sharing the
    // flanging wheel's load the least wheel load on this stretch is 50 kN (0.51 of static);
    // 0.25 leaves room for integrator detail while still failing on any lift.
    assert!(
        min_q > 0.25 * static_n,
        "least wheel load {:.1} kN (static {:.1} kN)",
        min_q * 1e-3,
        static_n * 1e-3
    );
}
