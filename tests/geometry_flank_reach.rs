//! A worn 1:20 flange that reaches the end of the modelled rail head keeps its contact instead of
//! ending the contact table. Profiles: the suspended wheelset's
//! wheels of the 1:20 closed loop after update 106 (2 486 km; reference line, 40 m/s, ERRI-low;
//! `tests/data/cl120_2486km_*.csv`). The run stopped at that update: "at Y = 7.800 mm the left
//! wheel meets its rail only at the end of the rail profile" — the built-in UIC60 head ends at its
//! 1:20 flank tangent point. There the scan's lowest sample was the rail's end, and the tangent
//! point 0.5 mm inside it lay between that sample and the next: `geometry::minima` now looks
//! there before it takes the end point itself as the contact (a vertex contact, as on the hollow
//! wheels of `geometry_hollow_reach.rs`).

mod common;

use wheelwear::contact::material::Material;
use wheelwear::geometry::table::FLANK_ANGLE_RAD;
use wheelwear::geometry::{GeometryTable, RailPair, TableOptions, WheelsetProfiles};
use wheelwear::profile::{Profile, ProfileKind};
use wheelwear::wheel_rail::elastic_table::{CH_H, CH_SLOPE, CH_Y_WHEEL, ElasticTable};

fn wheels(worn: bool) -> WheelsetProfiles {
    if worn {
        common::worn_wheels("cl120_2486km")
    } else {
        let s1002 = || Profile::builtin_or_file("s1002", ProfileKind::Wheel).unwrap();
        WheelsetProfiles::new(s1002(), s1002(), 1.360, 0.46).unwrap()
    }
}

fn rails() -> RailPair {
    RailPair::uic60(0.05f64.atan(), 1.435).unwrap()
}

/// The elastic table reaches its whole range (Y_max + 6 mm). At 7.80 mm, the row the run
/// stopped at, the left wheel's lowest minimum is the tangent point just inside the rail's end
/// that the scan stepped over: it continues its neighbours (the wheel point within 0.1 mm of
/// the mean of the rows at 7.75 and 7.85 mm, the contact angle within 1°), on the flank, with
/// the contact angle the wheel's slope (a tangent point, to the golden-section search that finds
/// it: 1e-4 relative). Across the hand-over, sampled every 1 µm, the lowest height moves no
/// faster than the steeper of the two samples' own derivatives dH/dY (5 % + 0.01 for the change
/// between samples): no jump.
#[test]
fn a_worn_1_20_flange_at_the_end_of_the_rail_head_keeps_its_contact() {
    let o = TableOptions::default();
    let t = ElasticTable::build(&wheels(true), &rails(), &o, &Material::default())
        .expect("the table builds");
    common::assert_whole_range(&t);
    let at = |y: f64| t.lookup(0, y).unwrap().minima[0];
    let (m, before, after) = (at(7.8e-3), at(7.75e-3), at(7.85e-3));
    let mid = 0.5 * (before.ch[CH_Y_WHEEL] + after.ch[CH_Y_WHEEL]);
    assert!((m.ch[CH_Y_WHEEL] - mid).abs() < 0.1e-3, "{m:?}");
    let angle = |m: &wheelwear::wheel_rail::elastic_table::TableMinimum| m.ch[CH_SLOPE].atan();
    assert!((angle(&m) - 0.5 * (angle(&before) + angle(&after))).abs() < 1f64.to_radians());
    assert!(angle(&m).abs() >= FLANK_ANGLE_RAD);
    let wheel_slope = wheels(true).left.eval(m.ch[CH_Y_WHEEL]).slope;
    let mismatch = (m.ch[CH_SLOPE] - wheel_slope).abs() / wheel_slope.abs();
    assert!(mismatch < 1e-4, "slope mismatch {mismatch}");
    let lowest = |y: f64| t.lookup(0, y).unwrap().minima[0];
    let mut prev = lowest(7.6e-3);
    for i in 1..=400 {
        let y = 7.6e-3 + i as f64 * 1e-6;
        let m = lowest(y);
        let rate = (m.ch[CH_H] - prev.ch[CH_H]).abs() / 1e-6;
        let bound = 1.05 * m.dh_dy.abs().max(prev.dh_dy.abs()) + 0.01;
        assert!(
            rate <= bound,
            "Y = {y}: the lowest height moves {rate} against {bound}"
        );
        prev = m;
    }
    // The rigid table's rows (wheelset-frame Y, no roll shift) stay short of the end.
    let rigid = GeometryTable::build(&wheels(true), &rails(), &o).unwrap();
    assert_eq!(rigid.reach_m(), [o.y_max_m; 2]);
}
