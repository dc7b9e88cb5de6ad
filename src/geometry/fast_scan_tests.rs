//! The fast contact search (tracking between iterations, one verification scan, candidates
//! skipped by the curvature bound, polynomial evaluation) against the reference search (a full
//! scan with the profiles' own splines and every candidate refined, at every iteration), over
//! dense sweeps in Y (tests only).

use super::*;
use crate::profile::{Profile, parse_inclination};

/// S1002 worn flat on its tread: around y = 3 mm the tread is ground down onto its tangent
/// there (the tread is convex toward the rail, so the tangent lies on the axle side of it and
/// the change removes material), fully over ±10 mm and blended back with a raised cosine over
/// 2 mm on each side: a flat band with two short, sharply curved transitions (the spline's
/// curvature peaks there) — the kind of shape where a second minimum or a jump of the contact
/// appears that tracking alone would miss.
fn flattened_s1002() -> Profile {
    let p = Profile::s1002();
    let (yc, flat, blend) = (3e-3, 10e-3, 2e-3);
    let e = p.eval(yc);
    let pts: Vec<(f64, f64)> = p
        .y()
        .iter()
        .zip(p.z())
        .map(|(&y, &z)| {
            let d = (y - yc).abs();
            let phi = if d <= flat {
                1.0
            } else if d < flat + blend {
                0.5 * (1.0 + (std::f64::consts::PI * (d - flat) / blend).cos())
            } else {
                0.0
            };
            let tangent = e.z + e.slope * (y - yc);
            (y, z + phi * (tangent - z))
        })
        .collect();
    p.with_points(&pts).unwrap().with_name("S1002 flattened")
}

/// Solves `ys` in order with each solve warm-started from the previous one (as the table and
/// the dynamics do), with the fast search and with the reference search.
fn compare(wheel: &Profile, inc: &str, ys: &[f64]) -> (usize, f64) {
    let w = WheelsetProfiles::s1002()
        .with_profiles(wheel.clone(), wheel.clone())
        .unwrap();
    let r = RailPair::uic60(parse_inclination(inc).unwrap(), 1.435).unwrap();
    let mut fast = ContactSearch::new(&w, &r, &SearchOptions::default()).unwrap();
    let mut reference = fast.clone();
    reference.set_full_scan(true);
    let (mut wf, mut wr) = (None, None);
    let (mut solved, mut worst) = (0, 0.0f64);
    for &y in ys {
        let (a, b) = (fast.solve(y, 0.0, wf), reference.solve(y, 0.0, wr));
        let (a, b) = match (a, b) {
            (Ok(a), Ok(b)) => (a, b),
            (Err(ea), Err(eb)) => {
                assert_eq!(
                    std::mem::discriminant(&ea),
                    std::mem::discriminant(&eb),
                    "{} {inc} Y = {y}: {ea} vs {eb}",
                    wheel.name()
                );
                (wf, wr) = (None, None);
                continue;
            }
            (a, b) => panic!(
                "{} {inc} Y = {y}: fast {a:?}, reference {b:?}",
                wheel.name()
            ),
        };
        solved += 1;
        (wf, wr) = (Some((a.z_m, a.roll_rad)), Some((b.z_m, b.roll_rad)));
        for side in [Side::Left, Side::Right] {
            let (p, q) = (a.wheel(side), b.wheel(side));
            assert_eq!(
                p.n_points,
                q.n_points,
                "{} {inc} Y = {y} {side}: {p:?} vs {q:?}",
                wheel.name()
            );
            for i in 0..p.n_points as usize {
                let (p, q) = (&p.points[i], &q.points[i]);
                let d = (p.y_wheel_m - q.y_wheel_m)
                    .abs()
                    .max((p.y_rail_m - q.y_rail_m).abs());
                worst = worst.max(d);
                assert!(
                    d < 1e-9,
                    "{} {inc} Y = {y} {side} point {i}: {p:?} vs {q:?}",
                    wheel.name()
                );
            }
        }
    }
    (solved, worst)
}

/// Dense sweeps (every 0.01 mm over ±8 mm, both inclinations, new and flattened wheels), once in
/// order and once in a scrambled order (each solve warm-started from an unrelated Y, so that
/// tracking starts from the wrong minima and the verification scan has to catch it): the fast
/// search finds the same contact points as the reference search — same number of points on
/// each wheel, positions on wheel and rail within 1e-9 m. Both converge the gap to 1e-10 m;
/// on these treads the contact moves ≲ 1.5 m per rad of roll and the roll error is ≲ 1.4e-10
/// rad (gap / lever arm 0.75 m), so 1e-9 m is a few times what convergence alone allows.
#[test]
fn fast_search_finds_the_reference_contact_points_on_dense_sweeps() {
    let ys: Vec<f64> = (0..=1600).map(|i| (i as f64 - 800.0) * 1e-5).collect();
    // A fixed permutation (multiplicative step coprime to 1601).
    let scrambled: Vec<f64> = (0..ys.len()).map(|i| ys[(i * 611) % ys.len()]).collect();
    for wheel in [Profile::s1002(), flattened_s1002()] {
        for inc in ["1:40", "1:20"] {
            for (order, list) in [("sweep", &ys), ("scrambled", &scrambled)] {
                let (solved, worst) = compare(&wheel, inc, list);
                eprintln!(
                    "{} {inc} {order}: {solved} of {} solved, worst position difference {worst:.2e} m",
                    wheel.name(),
                    list.len()
                );
                assert!(solved > list.len() * 9 / 10);
            }
        }
    }
}

/// The flattened profile really differs from S1002 on the tread (otherwise the test above
/// would test nothing new): material is only removed (z rises: the rolling radius r0 − z
/// shrinks), by more than 0.05 mm at the band's ends.
#[test]
fn flattened_profile_is_worn_on_the_tread() {
    let (a, b) = (Profile::s1002(), flattened_s1002());
    let removed = a
        .z()
        .iter()
        .zip(b.z())
        .map(|(x, y)| y - x)
        .fold(0.0f64, f64::max);
    let added = a
        .z()
        .iter()
        .zip(b.z())
        .map(|(x, y)| x - y)
        .fold(0.0f64, f64::max);
    eprintln!("largest removed depth {removed:e} m, largest added {added:e} m");
    assert!(removed > 5e-5);
    assert!(added <= 0.0);
}
