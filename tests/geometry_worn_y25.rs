//! Regression from the Y25 closed loop (`wear --vehicle vehicles/y25.toml`, reference line,
//! 40 m/s, 1:40): iteration 23 (1140.5 km) stopped with "contact search did not converge at
//! Y = 6.200 mm" on wheelset 4's worn profiles (`tests/data/y25_iter23_ws4_*.csv`, the profiles
//! after that iteration's wear update, dumped from inside the run; see /work/notes/geomconv.md).
//!
//! The worn left flange root ripples (gap minima ~0.7 mm apart, ~10 µm deep). At Y = 6.2 mm the
//! lowest minimum, y_wheel = −33.68 mm, lies between two scan samples outside every candidate's
//! bracket whenever the sample at −34.5 mm is (by 1e-11 m) lower than the one at −34.0 mm. The
//! scan then reported −33.03 mm, 5.8 µm higher, the roll function jumped, and the roll bracket
//! collapsed onto the jump with 1.3 / 4.5 µm left. The scan now also searches the uncovered
//! intervals whose curvature bound allows a lower minimum (`side::hidden`). That every row of
//! this table is a contact without penetration is checked in `geometry_worn_penetration`.

use std::path::Path;
use wheelwear::geometry::{GeometryTable, RailPair, TableOptions, WheelsetProfiles};
use wheelwear::profile::{Profile, ProfileKind};

fn wheels() -> WheelsetProfiles {
    let read = |side: &str| {
        let p = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("tests/data/y25_iter23_ws4_{side}.csv"));
        Profile::builtin_or_file(&p.to_string_lossy(), ProfileKind::Wheel).unwrap()
    };
    WheelsetProfiles::new(read("left"), read("right"), 1.360, 0.46).unwrap()
}

fn rails() -> RailPair {
    RailPair::uic60(0.025f64.atan(), 1.435).unwrap()
}

/// The closed loop's table (±15 mm, 0.05 mm rows) builds on the failing profiles, every row,
/// and at Y = 6.2 mm the left wheel touches at the ripple minimum −33.68 mm. The neighbouring
/// minima the old scan reported are at −33.03 and −34.48 mm, so 0.05 mm separates them.
#[test]
fn a_minimum_between_scan_samples_does_not_stall_the_roll_search() {
    let opts = TableOptions::default();
    assert!((opts.step_m - 0.05e-3).abs() < 1e-12 && (opts.y_max_m - 15e-3).abs() < 1e-12);
    let table = GeometryTable::build(&wheels(), &rails(), &opts).expect("the table builds");
    assert_eq!(table.rows().len(), 601);
    let row = table
        .rows()
        .iter()
        .find(|r| (r.y_m - 6.2e-3).abs() < 1e-9)
        .unwrap();
    let yw = row.left.main().y_wheel_m * 1e3;
    assert!((yw + 33.68).abs() < 0.05, "left main at {yw:.3} mm");
}
