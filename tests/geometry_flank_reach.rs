//! A contact table on a worn 1:20 flange ends where the flange meets the end of the rail head,
//! short of the smallest reach, instead of failing the run. Profiles: the suspended wheelset's
//! wheels of the 1:20 closed loop after update 106 (2 486 km; reference line, 40 m/s, ERRI-low;
//! `tests/data/cl120_2486km_*.csv`). The run stopped at that update: "at Y = 7.800 mm the left
//! wheel meets its rail only at the end of the rail profile" — the built-in UIC60 head ends at its
//! 1:20 flank, which the 1:20 inclination makes vertical, and the elastic contact table had to
//! reach 8 mm (`MIN_REACH_M`). The row before has the left wheel on its flange flank, ≥ 55°
//! (`FLANK_ANGLE_RAD`): a lateral force of at least 1.4 times the wheel load, which no running
//! wheelset passes without climbing, so the table may end there.

use std::path::Path;
use wheelwear::contact::material::Material;
use wheelwear::geometry::table::{FLANK_ANGLE_RAD, MIN_REACH_M};
use wheelwear::geometry::{
    ContactSearch, GeometryTable, RailPair, Side, TableOptions, WheelsetProfiles,
};
use wheelwear::profile::{Profile, ProfileKind};
use wheelwear::wheel_rail::elastic_table::{CH_SLOPE, ElasticTable, MARGIN_M};

fn wheels(worn: bool) -> WheelsetProfiles {
    let read = |side: &str| {
        let name = if worn {
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join(format!("tests/data/cl120_2486km_{side}.csv"))
                .to_string_lossy()
                .into_owned()
        } else {
            "s1002".into()
        };
        Profile::builtin_or_file(&name, ProfileKind::Wheel).unwrap()
    };
    WheelsetProfiles::new(read("left"), read("right"), 1.360, 0.46).unwrap()
}

fn rails() -> RailPair {
    RailPair::uic60(0.05f64.atan(), 1.435).unwrap()
}

/// The elastic table (what the dynamics read) on the worn wheels: the left wheel's rows end
/// between 6 mm and the smallest reach, at a row whose lowest gap minimum is on the flank, and
/// one step further the gap minimum lies at the end of the rail profile — why it ends there. The
/// other direction and the right wheel reach Y_max + 6 mm. (The rigid table reaches its ±15 mm:
/// its wheelset-frame Y leaves out the roll's r0·θ shift, as in `geometry_hollow_reach.rs`.)
#[test]
fn a_worn_1_20_flange_on_the_rail_heads_end_ends_the_table_there() {
    let o = TableOptions::default();
    let mat = Material::new(210e9, 0.28).unwrap();
    let t = ElasticTable::build(&wheels(true), &rails(), &o, &mat).expect("the table builds");
    let full = o.y_max_m + 6e-3;
    let ((l0, l1), (r0, r1)) = (t.range_m(0), t.range_m(1));
    let close = |a: f64, b: f64| (a - b).abs() < 1e-9;
    assert!(close(l0, -full) && close(r0, -full) && close(r1, full));
    assert!(l1 < MIN_REACH_M && l1 > 6e-3, "left wheel reaches {l1} m");
    let lowest = t.lookup(0, l1).expect("the last row").minima[0];
    let angle = lowest.ch[CH_SLOPE].atan().abs();
    assert!(angle >= FLANK_ANGLE_RAD, "{} deg", angle.to_degrees());
    let mut search = ContactSearch::new(&wheels(true), &rails(), &o.search).unwrap();
    let e = search
        .wheel_minima(Side::Left, l1 + o.step_m, MARGIN_M)
        .expect_err("one step beyond the reach the search fails")
        .to_string();
    assert!(e.contains("end of the rail profile"), "{e}");
    let rigid = GeometryTable::build(&wheels(true), &rails(), &o).unwrap();
    assert_eq!(rigid.reach_m(), [o.y_max_m; 2]);
}

/// On the new wheels the flank never ends a table: both sides reach Y_max (the new S1002's 70°
/// flank meets the rail's R13 corner well inside the head).
#[test]
fn new_wheels_reach_the_whole_table() {
    let o = TableOptions::default();
    let t = GeometryTable::build(&wheels(false), &rails(), &o).unwrap();
    assert_eq!(t.reach_m(), [o.y_max_m; 2]);
}
