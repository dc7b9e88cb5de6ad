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
//! intervals whose curvature bound allows a lower minimum (`side::hidden`).

use std::path::Path;
use wheelwear::geometry::{
    ContactSearch, ContactSolution, GeometryTable, RailPair, SearchOptions, Side, TableOptions,
    WheelsetProfiles,
};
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

/// Every row is the rigid contact: the wheel touches its rail and nowhere penetrates it. The
/// vertical gap of both wheels is sampled every 4 µm over the whole profile with the profiles'
/// own splines (independent of the search's scan, brackets and polynomial form), on the rails
/// as the search places them (inclined, resampled to its 0.1 mm grid, offsets from the search).
/// The sampled minimum must lie in [−1e-9, 1e-7] m: below, a point penetrates by more than the
/// search's 1e-10 m tolerance plus rounding (the bug left 5.8e-6 m); above, the nearest sample
/// misses the contact by at most H''·(2 µm)²/2, ≤ 4e-8 m for |H''| ≤ 2e4 /m, so no contact.
#[test]
fn every_row_touches_both_rails_without_penetration() {
    let (w, r) = (wheels(), rails());
    let opts = TableOptions::default();
    let table = GeometryTable::build(&w, &r, &opts).unwrap();
    let search = ContactSearch::new(&w, &r, &SearchOptions::default()).unwrap();
    let (off_l, off_r) = search.rail_offsets_m();
    let grid = SearchOptions::default().rail_grid_m;
    let placed = |p: &Profile| {
        p.rotated(r.inclination_rad)
            .unwrap()
            .resampled(grid)
            .unwrap()
    };
    let (rail_l, rail_r) = (placed(&r.left), placed(&r.right));
    let (mut worst_low, mut worst_high) = (0.0f64, 0.0f64);
    for row in table.rows() {
        for side in [Side::Left, Side::Right] {
            let (wheel, rail, off) = match side {
                Side::Left => (&w.left, &rail_l, off_l),
                Side::Right => (&w.right, &rail_r, off_r),
            };
            let g = min_gap(row, side, wheel, w.offset_m(wheel), rail, off, 0.46);
            assert!(
                (-1e-9..=1e-7).contains(&g),
                "Y = {:.3} mm, {side:?}: least sampled gap {g:e} m",
                row.y_m * 1e3
            );
            worst_low = worst_low.min(g);
            worst_high = worst_high.max(g);
        }
    }
    println!("least sampled gap over all rows: [{worst_low:e}, {worst_high:e}] m");
}

/// The least vertical gap (m) between a wheel and its rail at a solution, sampled every 4 µm.
fn min_gap(
    s: &ContactSolution,
    side: Side,
    wheel: &Profile,
    off_w: f64,
    rail: &Profile,
    off_r: f64,
    r0: f64,
) -> f64 {
    // Side frame (see `geometry` docs): displacement s·Y, roll s·θ, u outward.
    let sg = side.sign();
    let (n, c) = (sg * s.roll_rad).sin_cos();
    let (w0, w1) = wheel.y_range();
    let (r_lo, r_hi) = rail.y_range();
    let steps = ((w1 - w0) / 4e-6) as usize;
    let mut least = f64::INFINITY;
    for k in 0..=steps {
        let yp = w0 + (w1 - w0) * k as f64 / steps as f64;
        let zeta = wheel.z_at(yp) - r0;
        let eta = off_w + yp;
        let yr = sg * s.y_m + eta * c - zeta * n - off_r;
        if yr < r_lo || yr > r_hi {
            continue;
        }
        let z = s.z_m + r0 + eta * n + zeta * c;
        least = least.min(z - rail.z_at(yr));
    }
    least
}
