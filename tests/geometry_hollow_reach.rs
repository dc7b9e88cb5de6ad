//! A contact table on wheels worn hollow ends where the geometry ends instead of failing the run.
//! Profiles: member 4 of the built-in `network` ensemble at 36 528 km (`tests/data/
//! hollow_36528km_*.csv`; 1R worn 3.9 mm deep, the wheels drawn 0.15 mm larger (left) and 0.19 mm
//! smaller (right) than nominal), 1:40 rails.
//! At Y = −10.5 mm the worn right flange reaches below the built-in UIC60 head, which ends at its
//! 1:20 flank 14.26 mm below the top: the contact search finds the gap minimum at the end of the
//! rail profile and refuses the row. The ensemble member stopped there, at the build of the
//! elastic table, which covers ±(15 + 6) mm of side-frame position whether or not the dynamics
//! can get there; now the table ends at the last solved row and a wheelset that went beyond it
//! would stop the dynamics as off its rail.

use std::path::Path;
use wheelwear::contact::material::Material;
use wheelwear::geometry::table::MIN_REACH_M;
use wheelwear::geometry::{
    ContactSearch, GeometryTable, RailPair, Side, TableOptions, WheelsetProfiles,
};
use wheelwear::profile::{Profile, ProfileKind};
use wheelwear::wheel_rail::elastic_table::{ElasticTable, MARGIN_M};

fn wheels() -> WheelsetProfiles {
    let read = |side: &str| {
        let p = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("tests/data/hollow_36528km_{side}.csv"));
        Profile::builtin_or_file(&p.to_string_lossy(), ProfileKind::Wheel).unwrap()
    };
    WheelsetProfiles::new(read("left"), read("right"), 1.360, 0.46).unwrap()
}

fn rails() -> RailPair {
    RailPair::uic60(0.025f64.atan(), 1.435).unwrap()
}

/// The elastic table (what the dynamics read) builds; the right wheel's side ends at the last
/// solved row, beyond the smallest reach and short of the table's Y_max + 6 mm (the left wheel
/// and the other direction reach it), and one step further the gap minimum lies at the end of
/// the rail profile — the reason it stops there. The rigid table's rows stop short of that
/// (its wheelset-frame Y does not include the roll's r0·θ shift), so it reaches its ±15 mm.
#[test]
fn a_table_on_hollow_wheels_ends_where_the_rail_head_ends() {
    let o = TableOptions::default();
    let mat = Material::new(210e9, 0.28).unwrap();
    let t = ElasticTable::build(&wheels(), &rails(), &o, &mat).expect("the table builds");
    let full = o.y_max_m + 6e-3;
    let close = |a: f64, b: f64| (a - b).abs() < 1e-9;
    let ((l0, l1), (r0, r1)) = (t.range_m(0), t.range_m(1));
    assert!(
        close(l0, -full) && close(l1, full) && close(r0, -full),
        "{:?}",
        t.range_m(0)
    );
    assert!(r1 >= MIN_REACH_M && r1 < full, "right wheel reaches {r1} m");
    let mut search = ContactSearch::new(&wheels(), &rails(), &o.search).unwrap();
    let beyond = search.wheel_minima(Side::Right, r1 + o.step_m, MARGIN_M);
    let e = beyond
        .expect_err("one step beyond the reach the search fails")
        .to_string();
    assert!(e.contains("end of the rail profile"), "{e}");
    let rigid = GeometryTable::build(&wheels(), &rails(), &o).unwrap();
    assert_eq!(rigid.reach_m(), [o.y_max_m; 2]);
}

/// A search that fails closer to the centre than the smallest reach is still an error: the
/// same hollow wheels in a gauge narrowed by 6 mm (each flange 3 mm closer to its rail) meet the
/// end of the rail profile before 8 mm, and the table is refused; narrowed by 2 mm they still
/// build, the right wheel's reach about 1 mm shorter than in the nominal gauge.
#[test]
fn a_failure_inside_the_smallest_reach_is_an_error() {
    let o = TableOptions::default();
    let mat = Material::new(210e9, 0.28).unwrap();
    let gauge = |g: f64| RailPair::uic60(0.025f64.atan(), g).unwrap();
    let nominal = ElasticTable::build(&wheels(), &rails(), &o, &mat)
        .unwrap()
        .range_m(1)
        .1;
    let narrower = ElasticTable::build(&wheels(), &gauge(1.433), &o, &mat)
        .expect("2 mm narrower still reaches 8 mm")
        .range_m(1)
        .1;
    assert!(
        narrower >= MIN_REACH_M && (nominal - narrower - 1e-3).abs() < 0.5e-3,
        "reach {narrower} m against {nominal} m in the nominal gauge"
    );
    let e = ElasticTable::build(&wheels(), &gauge(1.429), &o, &mat)
        .expect_err("6 mm narrower fails before 8 mm")
        .to_string();
    assert!(e.contains("end of the rail profile"), "{e}");
}
