//! Regressions from the 1:20 closed loop after the geom-speed/robust/dyn-speed merges (worn
//! profiles of `wear --inclination 1:20`, `tests/data/cl120_iter{18,24}_*.csv`, see
//! /work/notes/cl120.md).
//!
//! * iter24 (1020.8 km): on the worn right flange root two gap minima lie 0.14 mm apart inside
//!   one half of a 0.5 mm scan bracket (y_wheel = −39.34 / −39.48 mm). Newton from the
//!   half's midpoint found either, depending on the roll, so the scan reported the higher one
//!   (3.5 µm higher) at some rolls, F of the roll search jumped and the search did not
//!   converge at Y = −6.900 mm.
//! * iter18 (476.4 km, kept for reproduction): at Y = −6.30 mm the right wheel's main point is
//!   on the flange root (δ = 0.4994 rad), second point on the flange (δ 1.058), the tread
//!   (δ 0.03, within the tolerance) not reported — the cause of that wheel lift; not fixed here
//!   (a 0.2 rad tread split fixed it but made other closed-loop runs fail earlier).

use std::path::Path;
use wheelwear::geometry::{GeometryTable, RailPair, TableOptions, WheelsetProfiles};
use wheelwear::profile::{Profile, ProfileKind};

fn wheels(tag: &str) -> WheelsetProfiles {
    let read = |side: &str| {
        let p = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("tests/data/cl120_{tag}_{side}.csv"));
        Profile::builtin_or_file(&p.to_string_lossy(), ProfileKind::Wheel).unwrap()
    };
    WheelsetProfiles::new(read("left"), read("right"), 1.360, 0.46).unwrap()
}

fn rails_1_20() -> RailPair {
    RailPair::uic60(0.05f64.atan(), 1.435).unwrap()
}

/// The default table (±15 mm, 0.05 mm rows, the closed loop's) builds on the iter24 profiles,
/// and at Y = −6.900 mm the right wheel touches at the lower of the two close minima
/// (−39.34 mm, not −39.48 mm; they differ by 3.5 µm in gap, so the tolerance of 0.05 mm on the
/// position separates them with margin).
#[test]
fn two_minima_in_one_scan_half_bracket_do_not_stall_the_roll_search() {
    let table = GeometryTable::build(&wheels("iter24"), &rails_1_20(), &TableOptions::default())
        .expect("the table builds");
    let row = table
        .rows()
        .iter()
        .find(|r| (r.y_m + 6.9e-3).abs() < 1e-9)
        .unwrap();
    let yw = row.right.main().y_wheel_m * 1e3;
    assert!((yw + 39.34).abs() < 0.05, "right main at {yw:.3} mm");
}
