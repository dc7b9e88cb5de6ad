//! Every row of the contact tables of the worn wheels in tests/data is the rigid contact: each
//! wheel touches its rail and nowhere penetrates it, checked by sampling the gap densely with
//! the profiles' own splines, independently of the search's scan, brackets and polynomials.
//!
//! Before the scan searched the intervals a curvature bound cannot clear (`side::hidden`), the
//! Y25 table did not build, and tables that did build had rows that converged on a local
//! minimum that was not the lowest: on the worn 1:20 flanges the flange tip, over the lower
//! gauge face near the rail profile's end, or a second dip inside a candidate's bracket, lay
//! up to 0.17 mm below the reported contact (cl_lift 213 km at Y = −7.25 mm: 1.7e-4 m;
//! cl120 iter24 at 7.40 mm: 3.6e-5 m).

use std::path::Path;
use wheelwear::geometry::{
    ContactSearch, ContactSolution, GeometryTable, RailPair, SearchOptions, Side, TableOptions,
    WheelsetProfiles,
};
use wheelwear::profile::{Profile, ProfileKind};

fn wheels(tag: &str) -> WheelsetProfiles {
    let read = |side: &str| {
        let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/data/{tag}_{side}.csv"));
        Profile::builtin_or_file(&p.to_string_lossy(), ProfileKind::Wheel).unwrap()
    };
    WheelsetProfiles::new(read("left"), read("right"), 1.360, 0.46).unwrap()
}

/// The vertical gap of both wheels is sampled every 4 µm over the whole profile, on the rails as
/// the search places them (inclined, resampled to its 0.1 mm grid, offsets from the search). The
/// least sampled gap must lie in [−1e-9, 1e-7] m: below, a point penetrates by more than the
/// search's 1e-10 m tolerance plus rounding; above, the nearest sample misses the contact by at
/// most H''·(2 µm)²/2, ≤ 4e-8 m for |H''| ≤ 2e4 /m, so the wheel does not touch.
fn assert_no_penetration(tag: &str, inclination: f64) {
    let w = wheels(tag);
    let r = RailPair::uic60(inclination.atan(), 1.435).unwrap();
    let table = GeometryTable::build(&w, &r, &TableOptions::default())
        .unwrap_or_else(|e| panic!("{tag}: {e}"));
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
    let (mut low, mut high) = (0.0f64, 0.0f64);
    for row in table.rows() {
        for side in [Side::Left, Side::Right] {
            let (wheel, rail, off) = match side {
                Side::Left => (&w.left, &rail_l, off_l),
                Side::Right => (&w.right, &rail_r, off_r),
            };
            let g = min_gap(
                row,
                side,
                wheel,
                w.offset_m(wheel),
                rail,
                off,
                w.nominal_radius_m,
            );
            assert!(
                (-1e-9..=1e-7).contains(&g),
                "{tag}: Y = {:.3} mm, {side:?}: least sampled gap {g:e} m",
                row.y_m * 1e3
            );
            low = low.min(g);
            high = high.max(g);
        }
    }
    println!(
        "{tag}: least sampled gap over {} rows in [{low:e}, {high:e}] m",
        table.rows().len()
    );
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
    // Side frame (see the `geometry` module doc): displacement s·Y, roll s·θ, u outward.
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

#[test]
fn y25_worn_flange_root_rows_touch_without_penetration() {
    assert_no_penetration("y25_iter23_ws4", 1.0 / 40.0);
}

#[test]
fn worn_1_20_flange_tip_rows_touch_without_penetration() {
    assert_no_penetration("cl_lift_213km_erri", 1.0 / 20.0);
}

#[test]
fn worn_1_20_flange_dip_rows_touch_without_penetration() {
    assert_no_penetration("cl120_iter24", 1.0 / 20.0);
}
