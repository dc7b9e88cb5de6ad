use super::*;
use crate::profile::ProfileKind;
use std::f64::consts::PI;

const R_RAIL: f64 = 0.300;
/// Concave wheel arc 0.1 mm larger than the rail: B = ½(1/R_r − 1/R_w) ≈ 5.6e-4 /m, so Hertz
/// alone spreads the patch over ~0.2 m.
const R_WHEEL: f64 = 0.3001;
/// Half-width of the wheel's conformal arc; beyond it the wheel continues along its tangents.
const L_ARC: f64 = 0.008;

/// Wheel (z up, concave arc of R_WHEEL for |y| ≤ L_ARC, then straight tangents) and a convex
/// rail arc of R_RAIL, both over ±60 mm sampled every 0.1 mm.
fn profiles() -> (Profile, Profile) {
    let ys: Vec<f64> = (-600..=600).map(|k| k as f64 * 1e-4).collect();
    let wheel_z = |y: f64| {
        let arc = |u: f64| R_WHEEL - (R_WHEEL * R_WHEEL - u * u).sqrt();
        if y.abs() <= L_ARC {
            -arc(y)
        } else {
            let slope = L_ARC / (R_WHEEL * R_WHEEL - L_ARC * L_ARC).sqrt();
            -arc(L_ARC) - slope * (y.abs() - L_ARC)
        }
    };
    let rail_z = |y: f64| -(R_RAIL - (R_RAIL * R_RAIL - y * y).sqrt());
    let pts = |f: &dyn Fn(f64) -> f64| ys.iter().map(|&y| (y, f(y))).collect::<Vec<_>>();
    (
        Profile::from_points("conformal wheel", ProfileKind::Wheel, &pts(&wheel_z), None).unwrap(),
        Profile::from_points("round rail", ProfileKind::Rail, &pts(&rail_z), None).unwrap(),
    )
}

/// The analytic gap of the two curves above (vertical, at the contact point the tangents are
/// horizontal so tangent offset = y to O(y·slope²) ≈ 1e-4 relative here).
fn analytic_gap(y: f64) -> f64 {
    let (w, r) = (R_WHEEL, R_RAIL);
    let arc = |rad: f64, u: f64| rad - (rad * rad - u * u).sqrt();
    let wheel = if y.abs() <= L_ARC {
        -arc(w, y)
    } else {
        -arc(w, L_ARC) - L_ARC / (w * w - L_ARC * L_ARC).sqrt() * (y.abs() - L_ARC)
    };
    wheel + arc(r, y)
}

fn curvatures() -> PrincipalCurvatures {
    PrincipalCurvatures::from_geometry(0.46, 0.0, -R_WHEEL, R_RAIL).unwrap()
}

/// Nearly equal cylinders over a finite conformal arc: Hertz alone gives b far beyond the arc;
/// bounded, b equals the analytic interpenetration half-width at the patch's own approach
/// (solved here by bisection on the closed-form gap — independent of the marching in the code;
/// 1 % covers the 0.25 mm march step with linear interpolation on a 9 mm width and the spline's
/// sampling), and the load is conserved exactly (p0 = 3N/(2πab) to rounding).
#[test]
fn nearly_equal_cylinders_are_bounded_by_the_interpenetration_width_at_equal_load() {
    let (wheel, rail) = profiles();
    let gap = ContactGap {
        wheel: &wheel,
        y_wheel_m: 0.0,
        rail: &rail,
        y_rail_m: 0.0,
    };
    let mat = Material::default();
    let n = 100e3;
    let free = contact_patch(n, &curvatures(), &mat, None).unwrap();
    assert!(free.patch.b_m > 0.1, "Hertz alone: {:?}", free.patch);
    let bounded = contact_patch(n, &curvatures(), &mat, Some(&gap)).unwrap();
    assert!(bounded.gap_bounded && !bounded.regularised);
    let p = bounded.patch;
    let (mut lo, mut hi) = (0.0, 0.05);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if analytic_gap(mid) < p.approach_m {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    assert!(p.b_m > L_ARC && p.b_m < 0.05, "{p:?}");
    assert!(
        (p.b_m - lo).abs() < 0.01 * lo,
        "b = {} vs width {lo}",
        p.b_m
    );
    assert_eq!(p.normal_load_n, n);
    let load = 2.0 * PI * p.a_m * p.b_m * p.p0_pa / 3.0;
    assert!((load - n).abs() < 1e-9 * n, "{load}");
    assert!(p.p0_pa > free.patch.p0_pa);
}

/// A purely quadratic gap never triggers the bound: the Hertz ellipse lies inside the
/// interpenetration ellipse. Two circles of clearly different radii (rail 0.3 m, flat wheel)
/// return the Hertz patch bit for bit.
#[test]
fn a_non_conformal_contact_is_returned_bit_identical() {
    let (_, rail) = profiles();
    let ys: Vec<(f64, f64)> = (-600..=600).map(|k| (k as f64 * 1e-4, 0.0)).collect();
    let flat = Profile::from_points("flat wheel", ProfileKind::Wheel, &ys, None).unwrap();
    let gap = ContactGap {
        wheel: &flat,
        y_wheel_m: 0.0,
        rail: &rail,
        y_rail_m: 0.0,
    };
    let curv = PrincipalCurvatures::from_geometry(0.46, 0.0, f64::INFINITY, R_RAIL).unwrap();
    let mat = Material::default();
    for n in [1e3, 50e3, 200e3] {
        let free = hertz_patch(n, &curv, &mat).unwrap();
        let b = contact_patch(n, &curv, &mat, Some(&gap)).unwrap();
        assert!(!b.gap_bounded);
        assert_eq!(b.patch, free);
    }
}

/// The gap along the tangent reproduces the local curvature: g(t) ≈ B t² for small t (B from
/// the two radii; at t = 1 mm the quartic term is ~1e-5 relative, the spline's second derivative
/// error on a 0.1 mm grid ~1e-4).
#[test]
fn gap_is_quadratic_with_the_hertz_curvature_near_the_point() {
    let (wheel, rail) = profiles();
    let gap = ContactGap {
        wheel: &wheel,
        y_wheel_m: 0.0,
        rail: &rail,
        y_rail_m: 0.0,
    };
    let b = curvatures().b_per_m;
    for t in [-1e-3, 1e-3] {
        let g = gap.gap_m(t);
        assert!(
            (g - b * t * t).abs() < 1e-3 * b * t * t,
            "{g} vs {}",
            b * t * t
        );
    }
}
