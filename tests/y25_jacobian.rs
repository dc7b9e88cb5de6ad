//! The grouped finite-difference Jacobian (`dynamics::fd_jacobian`) equals the
//! column-by-column one on the Y25 wagon and on the suspended wheelset: the vehicle-topology
//! sparsity it groups by misses no dependency.

use std::path::Path;
use wheelwear::dynamics::fd_jacobian::{FdJacobian, Structure};
use wheelwear::dynamics::scenario::Scenario;
use wheelwear::geometry::TableOptions;
use wheelwear::track::{Irregularity, IrregularityOptions, Track};
use wheelwear::vehicle::load_vehicle;

fn scenario(vehicle: &str) -> Scenario {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let model = load_vehicle(&root.join("vehicles").join(vehicle), &[]).unwrap();
    let track = Track::from_file(&root.join("tracks/reference-line.toml")).unwrap();
    let irr = Irregularity::from_csv(
        track.irregularity_path().unwrap(),
        &IrregularityOptions::default(),
    )
    .unwrap();
    Scenario::new(model, track, Some(irr), TableOptions::default()).unwrap()
}

/// Both Jacobians at a state off the centre with non-zero velocities and friction states
/// (every friction element part-way to its bound), in the R588 curve (s = 950 m).
fn jacobians(vehicle: &str) -> (Vec<f64>, Vec<f64>, usize, usize) {
    let sc = scenario(vehicle);
    let sys = sc.system(40.0, 950.0).unwrap();
    let mut x = sys.initial_state(0.003);
    let n = x.len();
    for (i, xi) in x.iter_mut().enumerate() {
        // A deterministic spread of small values over every state.
        let r = ((i * 7919) % 101) as f64 / 101.0 - 0.5;
        if i >= sys.layout.nq {
            *xi += 0.02 * r;
        } else {
            *xi += 2e-4 * r;
        }
    }
    let typical: Vec<f64> = (0..n)
        .map(|i| if i < sys.layout.nq { 1e-2 } else { 1.0 })
        .collect();
    let st = Structure::of(sys.model, &sys.layout);
    let groups = st.groups.len();
    let plain = FdJacobian::new(typical.clone(), None);
    let grouped = FdJacobian::new(typical, Some(st));
    let (mut a, mut b) = (vec![0.0; n * n], vec![0.0; n * n]);
    let mut e = vec![0.0; n];
    for j in 0..n {
        e[j] = 1.0;
        plain
            .borrow_mut()
            .product(&sys, &x, 0.0, &e, &mut a[j * n..(j + 1) * n]);
        grouped
            .borrow_mut()
            .product(&sys, &x, 0.0, &e, &mut b[j * n..(j + 1) * n]);
        e[j] = 0.0;
    }
    assert!(sys.take_failure().is_none());
    (a, b, n, groups)
}

/// Y25: every entry agrees to 1e-9 of its column's largest entry. Rows a column does not reach
/// compute bitwise the same with or without the other columns of its group perturbed, so the
/// only difference is rounding in sums that mix them (none is expected); a missed dependency
/// would show as an entry of the column's own size. The grouping must also be a real saving:
/// fewer than 2/3 of the 76 columns.
#[test]
fn grouped_jacobian_equals_column_by_column_on_the_y25() {
    let (a, b, n, groups) = jacobians("y25.toml");
    assert!(groups < 2 * n / 3, "{groups} groups for {n} states");
    for j in 0..n {
        let col = &a[j * n..(j + 1) * n];
        let scale = col.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-12);
        for i in 0..n {
            let d = (a[j * n + i] - b[j * n + i]).abs();
            assert!(
                d <= 1e-9 * scale,
                "J[{i},{j}]: {} vs {}",
                a[j * n + i],
                b[j * n + i]
            );
        }
    }
}

/// The column groups that reach only a few bodies leave most suspension elements untouched,
/// and their loads are reused from the base point (`System::rhs_group`): the equality above
/// holds with that reuse, and here it must be a real saving — on the Y25 (10 elements, 44
/// groups) more than half of all element evaluations of a Jacobian are reused (measured: 254 of
/// 440). An element marked clean although a group perturbs one of its bodies would break the
/// equality above.
#[test]
fn y25_column_groups_reuse_most_element_loads() {
    let sc = scenario("y25.toml");
    let sys = sc.system(40.0, 950.0).unwrap();
    let st = Structure::of(sys.model, &sys.layout);
    let ne = sys.model.elements.len();
    assert!(ne <= 32);
    let clean: u32 = (0..st.groups.len())
        .map(|c| st.clean_elements(c).count_ones())
        .sum();
    let total = (st.groups.len() * ne) as u32;
    assert!(
        2 * clean > total,
        "{clean} of {total} element evaluations reused"
    );
    for c in 0..st.groups.len() {
        for &j in &st.groups[c] {
            // A perturbed friction state's own element is never clean.
            for (ie, states) in sys.layout.friction.iter().enumerate() {
                if states.contains(&Some(j)) {
                    assert_eq!(st.clean_elements(c) >> ie & 1, 0, "group {c}, element {ie}");
                }
            }
        }
    }
}

/// The suspended wheelset is one body: no two columns are disjoint, every group is a single
/// column, and the Jacobian is bitwise the column-by-column one (its results are unchanged).
#[test]
fn suspended_wheelset_jacobian_is_bitwise_unchanged() {
    let (a, b, n, groups) = jacobians("wheelset.toml");
    assert_eq!(groups, n);
    assert_eq!(a, b);
}

/// The Y25's Newton matrix I − cJ, at step coefficients from the smallest to the largest the
/// BDF takes (c = h·β, h 0.05–5 ms), factorised by the sparse LU: static pivots pass the
/// threshold test (no dense fallback), the factors keep fewer than a quarter of the n² entries
/// (the topology's sparsity survives the fill; dense would be n²), and the solution is the
/// dense LU's to 1e-10 relative (the matrix is well conditioned at these c; the two LUs round
/// differently, nothing else).
#[test]
fn y25_newton_matrix_factorises_sparsely_and_solves_as_dense_lu() {
    use nalgebra::{DMatrix, DVector};
    use wheelwear::dynamics::newton_lu::NewtonLu;
    let (jac, _, n, _) = jacobians("y25.toml");
    let j = DMatrix::from_column_slice(n, n, &jac);
    let mut lu = NewtonLu::with_size(n);
    for c in [5e-5, 5e-4, 5e-3] {
        let a = DMatrix::<f64>::identity(n, n) - j.clone() * c;
        lu.factor_slice(a.as_slice());
        assert_eq!(lu.counters.pivoting_fallbacks, 0, "c = {c}");
        assert!(
            lu.factor_nonzeros() < n * n / 4,
            "c = {c}: {} nonzeros in L + U of {}",
            lu.factor_nonzeros(),
            n * n
        );
        let b = DVector::from_fn(n, |i, _| ((i * 31 % 17) as f64 - 8.0) / 8.0);
        let mut x = b.clone();
        lu.solve_slice(x.as_mut_slice()).unwrap();
        let dense = a.clone().lu().solve(&b).unwrap();
        let err = (&x - &dense).norm() / dense.norm();
        assert!(err < 1e-10, "c = {c}: relative difference {err}");
    }
}
