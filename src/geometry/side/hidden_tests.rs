//! Tests of the hidden-minimum search: the curvature bounds hold on dense samples, the rail end
//! is found, and the scan's lowest minimum is continuous in the roll where it used to jump.

use super::super::SideGeom;
use crate::geometry::setup::place_rail;
use crate::geometry::{RailPair, WheelsetProfiles};
use crate::profile::{Profile, ProfileKind};

/// The worn left wheel of the Y25 regression (tests/data, see tests/geometry_worn_y25.rs).
fn y25_left() -> Profile {
    let p = format!(
        "{}/tests/data/y25_iter23_ws4_left.csv",
        env!("CARGO_MANIFEST_DIR")
    );
    Profile::builtin_or_file(&p, ProfileKind::Wheel).unwrap()
}

/// The left side of a wheelset with `wheel` on 1:40 UIC60 rails, as `ContactSearch` builds it.
fn side(wheel: &Profile) -> SideGeom {
    let w = WheelsetProfiles::new(wheel.clone(), wheel.clone(), 1.360, 0.46).unwrap();
    let r = RailPair::uic60(0.025f64.atan(), 1.435).unwrap();
    let rail = place_rail(&r.left, r.inclination_rad, r.gauge_m, 1e-4).unwrap();
    SideGeom::new(wheel, w.offset_m(wheel), &rail, 0.46, 0.5e-3)
}

/// Positions covering tread, flange root and flange contact, rolls up to 0.05 rad.
const CASES: [(f64, f64); 8] = [
    (0.0, 0.0),
    (3e-3, 1e-3),
    (-8e-3, -0.01),
    (6.2e-3, 6.7146535254554e-4),
    (7.5e-3, 0.006),
    (9e-3, 0.05),
    (-3e-3, -0.05),
    (5e-3, 0.02),
];

/// On every scan interval over the rail, new and worn wheels: H'' sampled at 65 points (the
/// analytic H'' of `point`, evaluated directly, not by intervals) lies in the interval-arithmetic
/// range, and the least sampled H is above the end values' minimum minus M(b − a)²/8 — the
/// bound the pruning relies on. Tolerances: H'' to 1e-9 relative + 1e-9 /m (it reaches 2e5 /m
/// at the S1002 flange back; the ranges are exact or conservative, only rounding is allowed);
/// H to 1e-15 m (rounding of terms ~0.5 m).
#[test]
fn curvature_range_bounds_the_sampled_gap_curvature() {
    for wheel in [Profile::s1002(), y25_left()] {
        let g = side(&wheel);
        let (mut intervals, mut tightest) = (0, f64::INFINITY);
        for (ys, th) in CASES {
            let (n_s, c) = th.sin_cos();
            for j in 0..g.intervals.len() - 1 {
                let a = g.scan_y0 + j as f64 * g.scan_h;
                let b = a + g.scan_h;
                if !(g.over_rail(ys, n_s, c, a) && g.over_rail(ys, n_s, c, b)) {
                    continue;
                }
                intervals += 1;
                let (lo, hi) = g.curvature_range(ys, n_s, c, a, b);
                let tol = 1e-9 * (lo.abs() + hi.abs()) + 1e-9;
                let (ha, hb) = (g.h_at(ys, n_s, c, a), g.h_at(ys, n_s, c, b));
                let floor = ha.min(hb) - hi.max(0.0) * (b - a) * (b - a) / 8.0;
                for k in 0..=64 {
                    let y = a + (b - a) * k as f64 / 64.0;
                    let p = g.point(ys, n_s, c, y);
                    assert!(
                        p[2] >= lo - tol && p[2] <= hi + tol,
                        "{} Y {ys} θ {th} y_p {y}: H'' {} not in [{lo}, {hi}]",
                        wheel.name(),
                        p[2]
                    );
                    assert!(
                        p[0] >= floor - 1e-15,
                        "{} y_p {y}: H below the bound",
                        wheel.name()
                    );
                    tightest = tightest.min(p[0] - floor);
                }
            }
        }
        eprintln!(
            "{}: {intervals} intervals, least margin above the dip bound {tightest:e} m",
            wheel.name()
        );
        assert!(intervals > 500);
    }
}

/// Where the rail ends inside a scan interval, `rail_end` returns a point over the rail whose
/// rail position is within 1e-9 m of the rail's end (the wheel's y_r(y_p) has slope ≈ 1, and
/// the iteration stops at a 1e-12 m bracket), and H there.
#[test]
fn rail_end_is_found_inside_the_interval() {
    let g = side(&Profile::s1002());
    let mut found = 0;
    for (ys, th) in CASES {
        let (n_s, c) = th.sin_cos();
        for j in 0..g.intervals.len() - 1 {
            let a = g.scan_y0 + j as f64 * g.scan_h;
            let b = a + g.scan_h;
            let (on_a, on_b) = (g.over_rail(ys, n_s, c, a), g.over_rail(ys, n_s, c, b));
            if on_a == on_b {
                continue;
            }
            let (e, h) = g.rail_end(ys, n_s, c, a, b, on_a).expect("crossing");
            assert!(e >= a && e <= b && g.over_rail(ys, n_s, c, e));
            let yr = ys + (g.off_w + e) * c - (g.wheel_z(e) - g.r0) * n_s - g.off_r;
            let d = (yr - g.rail_lo).abs().min((yr - g.rail_hi).abs());
            assert!(d < 1e-9, "Y {ys} θ {th}: rail end missed by {d:e} m");
            assert_eq!(h, g.h_at(ys, n_s, c, e));
            found += 1;
        }
    }
    // Each case crosses at least one rail end (most both: 15 of 16 with this S1002 set).
    assert!(found > CASES.len(), "{found} crossings");
}

/// The Y25 failure itself: at Y = 6.2 mm the left wheel's lowest gap minimum, scanned at 401
/// rolls within ±2e-9 rad of the roll where the search stalled (it jumped by 5.8 µm there), is
/// the ripple minimum at y_w = −33.68 mm every time and changes between neighbouring rolls by no
/// more than |∂H/∂θ|·Δθ (≤ 0.5 m/rad · 1e-11 rad) plus 1e-13 m of refinement noise.
#[test]
fn lowest_minimum_is_continuous_in_the_roll_at_the_old_jump() {
    let mut g = side(&y25_left());
    let th0 = 6.7146535254554e-4;
    let mut last: Option<(f64, f64)> = None;
    for k in 0..=400 {
        let th = th0 + (k as f64 - 200.0) * 1e-11;
        let s = g.scan(6.2e-3, th, 1e-4).unwrap();
        let m = s.mins[0];
        assert!(
            (m.yp + 33.68e-3).abs() < 0.05e-3,
            "θ {th}: lowest at {} mm",
            m.yp * 1e3
        );
        if let Some((t, h)) = last {
            let allowed = m.dh_dtheta.abs() * (th - t).abs() + 1e-13;
            assert!(
                (m.h - h).abs() <= allowed,
                "θ {th}: H jumps by {:e} m",
                m.h - h
            );
        }
        last = Some((th, m.h));
    }
}
