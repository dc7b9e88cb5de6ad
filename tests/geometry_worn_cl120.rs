//! Regressions from the 1:20 closed loop after the geom-speed/robust/dyn-speed merges (worn
//! profiles of `wear --inclination 1:20`, `tests/data/cl120_iter{18,24}_*.csv`, see
//! /work/notes/cl120.md).
//!
//! * iter24 (1020.8 km): on the worn right flange root two gap minima lie 0.14 mm apart inside
//!   one half of a 0.5 mm scan bracket (y_wheel = −39.34 / −39.48 mm). Newton from the
//!   half's midpoint found either, depending on the roll, so the scan reported the higher one
//!   (3.5 µm higher) at some rolls, F of the roll search jumped and the search did not
//!   converge at Y = −6.900 mm.
//! * iter18 (476.4 km): at Y = −6.30 mm the right wheel's lowest point is on the flange root
//!   (δ = 0.4994 rad) with the tread (δ 0.03) and the flange (δ 1.06) both within the
//!   second-point tolerance; the tread/flange split at 0.5 rad counted the root as tread and
//!   took the flange as the second point, the load acted along steep normals only and the
//!   dynamics lifted the left wheel.

use std::path::Path;
use wheelwear::geometry::{
    FLANGE_ANGLE_RAD, GeometryTable, RailPair, TREAD_ANGLE_RAD, TableOptions, WheelsetProfiles,
};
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

/// Every two-point row of the right wheel near its flange contact (Y = −6.20 … −6.40 mm) whose
/// main point is on the flange root (TREAD_ANGLE_RAD ≤ δ < FLANGE_ANGLE_RAD, where the old split
/// counted it as tread) has its second point on the tread: two points on the root and flange
/// alone give the wheel no roll arm and lift the other wheel. (Where the main point is on the
/// flange proper the tread may be beyond the 0.1 mm tolerance, then another flange minimum is
/// the right second point.)
#[test]
fn flange_root_contact_on_a_worn_wheel_keeps_a_tread_point() {
    let opts = TableOptions {
        y_max_m: 6.4e-3,
        step_m: 0.01e-3,
        ..TableOptions::default()
    };
    let table = GeometryTable::build(&wheels("iter18"), &rails_1_20(), &opts).unwrap();
    let mut checked = 0;
    for row in table.rows().iter().filter(|r| r.y_m <= -6.2e-3) {
        let w = &row.right;
        let Some(second) = w.second() else { continue };
        let main = w.main().contact_angle_rad;
        if !(TREAD_ANGLE_RAD..FLANGE_ANGLE_RAD).contains(&main) {
            continue;
        }
        checked += 1;
        assert!(
            second.contact_angle_rad < TREAD_ANGLE_RAD,
            "Y = {:.2} mm: main δ = {:.4}, second δ = {:.4} at y_wheel = {:.2} mm: no tread point",
            row.y_m * 1e3,
            w.main().contact_angle_rad,
            second.contact_angle_rad,
            second.y_wheel_m * 1e3
        );
    }
    // The row of the failure (−6.30 mm) is such a row.
    assert!(
        checked >= 3,
        "only {checked} rows with a flange-root main point"
    );
}
