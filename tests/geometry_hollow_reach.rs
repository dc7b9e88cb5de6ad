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
use wheelwear::geometry::table::{FLANK_ANGLE_RAD, MIN_FLANK_REACH_M, MIN_REACH_M};
use wheelwear::geometry::{
    ContactSearch, GeometryTable, RailPair, Side, TableOptions, WheelsetProfiles,
};
use wheelwear::profile::{Profile, ProfileKind};
use wheelwear::wheel_rail::elastic_table::{CH_SLOPE, ElasticTable, MARGIN_M};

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

/// A search that fails closer to the centre than the smallest reach is an error unless the wheel
/// is on its flank there, beyond the flangeway clearance (`FLANK_ANGLE_RAD`,
/// `MIN_FLANK_REACH_M`). The same hollow wheels in a gauge narrowed by 2 mm build, the right
/// wheel's reach about 1 mm shorter than in the nominal gauge; narrowed by 6 mm (each flange
/// 3 mm closer) they meet the end of the rail profile before 8 mm, on the flank (82°), and the
/// table ends there (until the flank criterion this was refused); narrowed by 15 mm the flank
/// is met inside the clearance and the table is refused.
#[test]
fn a_failure_inside_the_smallest_reach_is_an_error_off_the_flank() {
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
    let t = ElasticTable::build(&wheels(), &gauge(1.429), &o, &mat)
        .expect("6 mm narrower ends on the flank");
    let reach = t.range_m(1).1;
    assert!(
        reach > MIN_FLANK_REACH_M && reach < MIN_REACH_M,
        "{reach} m"
    );
    let lowest = t.lookup(1, reach).unwrap().minima[0];
    assert!(lowest.ch[CH_SLOPE].atan().abs() >= FLANK_ANGLE_RAD);
    let e = ElasticTable::build(&wheels(), &gauge(1.420), &o, &mat)
        .expect_err("15 mm narrower is on the flank inside the clearance")
        .to_string();
    assert!(e.contains("end of the rail profile"), "{e}");
}

/// A wheel profile cut short on its field side (`tests/data/cl120_iter18_left.csv` kept up to
/// y = 24.5 mm, the cut the garbled-file property found): the table's reach ends where the
/// contact leaves the wheel, and the rows beyond it are copies of the last solved row — its Y
/// included. Everything that reads Y as data (Δr(Y), the equivalent parameters, the conicity)
/// reads the solved rows only, which increase strictly; the conicity at the amplitudes inside
/// the reach is then a number (it was refused with "y must be strictly increasing", the copies'
/// repeated Y).
#[test]
fn a_wheel_cut_short_gives_its_conicity_inside_the_reach() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/cl120_iter18_left.csv");
    let full = Profile::builtin_or_file(&path.to_string_lossy(), ProfileKind::Wheel).unwrap();
    let pts: Vec<(f64, f64)> = full
        .y()
        .iter()
        .zip(full.z())
        .map(|(&y, &z)| (y, z))
        .filter(|p| p.0 <= 24.5e-3 + 1e-9)
        .collect();
    let cut = Profile::from_points("cut", ProfileKind::Wheel, &pts, None).unwrap();
    let wheels = WheelsetProfiles::new(cut.clone(), cut, 1.360, 0.46).unwrap();
    let o = TableOptions::default();
    let t = GeometryTable::build(&wheels, &rails(), &o).expect("the table builds");
    let reach = t.reach_m();
    assert!(
        reach.iter().any(|&r| r < o.y_max_m) && reach.iter().all(|&r| r >= MIN_REACH_M),
        "reach {reach:?} m: the cut must shorten one side (else this test tests nothing)"
    );
    assert_eq!(
        t.rows().len(),
        2 * (o.y_max_m / o.step_m).round() as usize + 1
    );
    let s = t.solved_rows();
    assert!(s.windows(2).all(|w| w[1].y_m > w[0].y_m));
    assert!((s[0].y_m + reach[0]).abs() < 1e-12 && (s[s.len() - 1].y_m - reach[1]).abs() < 1e-12);
    assert_eq!(t.equivalent().len(), s.len());
    let amps = [1e-3, 2e-3, 4e-3, 6e-3];
    let c = t
        .try_conicity(&amps, Default::default())
        .expect("the conicity inside the reach");
    assert!(c.iter().all(|v| v.is_finite() && *v > 0.0), "{c:?}");
}
