//! The sparse Newton LU against nalgebra's dense LU with partial pivoting, an independent
//! implementation: same solutions, on sparse matrices shaped like I − cJ and on ones that need
//! row swaps.

use super::NewtonLu;
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

/// A deterministic pseudo-random sequence in [−1, 1).
fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

/// I − cJ with J of a mechanical first-order system: nq positions whose rows are the identity
/// on their velocity, a sparse random velocity block coupled to the positions (stiffness
/// c·k ≫ 1 at large c), as the vehicle's Newton matrix is.
fn newton_like(nq: usize, extra: usize, c: f64, density: f64, seed: &mut u64) -> DMatrix<f64> {
    let n = 2 * nq + extra;
    let mut a = DMatrix::<f64>::identity(n, n);
    for i in 0..nq {
        a[(i, nq + i)] = -c;
    }
    for i in nq..n {
        for j in 0..n {
            if (lcg(seed) + 1.0) / 2.0 < density {
                // stiffness 1e6, damping 1e3, friction-like couplings 1e2
                let scale = if j < nq { 1e6 } else { 1e3 };
                a[(i, j)] -= c * scale * lcg(seed);
            }
        }
    }
    a
}

fn solve_both(a: &DMatrix<f64>, b: &DVector<f64>) -> (DVector<f64>, DVector<f64>, DVector<f64>) {
    let n = a.nrows();
    let mut lu = NewtonLu::with_size(n);
    lu.factor_slice(a.as_slice());
    let mut x = b.clone();
    lu.solve_slice(x.as_mut_slice()).expect("solve");
    let mut xt = b.clone();
    lu.solve_transpose_slice(xt.as_mut_slice())
        .expect("transpose solve");
    let dense = a.clone().lu().solve(b).expect("dense solve");
    (x, xt, dense)
}

/// Relative residual ‖A x − b‖ / (‖A‖ ‖x‖): backward stability puts it at a small multiple of
/// the machine epsilon (2.2e-16) for a stable factorisation, whatever the conditioning; 1e-12
/// leaves a factor of ~5000 for growth and n = 100.
fn backward_error(a: &DMatrix<f64>, x: &DVector<f64>, b: &DVector<f64>) -> f64 {
    (a * x - b).norm() / (a.norm() * x.norm()).max(1e-300)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Solutions of A x = b and Aᵀ x = b are backward stable and equal the dense LU's up to the
    /// conditioning (cond · 1e-12, from nalgebra's own condition estimate).
    #[test]
    fn sparse_solves_match_dense_lu(
        nq in 2usize..30,
        extra in 0usize..30,
        c in 1e-5f64..1e-2,
        density in 0.02f64..0.3,
        seed0 in any::<u64>(),
    ) {
        let mut seed = seed0;
        let a = newton_like(nq, extra, c, density, &mut seed);
        let n = a.nrows();
        let b = DVector::from_fn(n, |_, _| lcg(&mut seed));
        let (x, xt, dense) = solve_both(&a, &b);
        prop_assert!(backward_error(&a, &x, &b) < 1e-12, "A x = b: {}", backward_error(&a, &x, &b));
        let at = a.transpose();
        prop_assert!(backward_error(&at, &xt, &b) < 1e-12, "Aᵀ x = b: {}", backward_error(&at, &xt, &b));
        let sv = a.clone().singular_values();
        let cond = sv.max() / sv.min();
        prop_assert!((&x - &dense).norm() <= 1e-12 * cond.max(1.0) * dense.norm());
    }
}

/// A zero diagonal (a permutation-like matrix) fails the static pivot test: the dense fallback
/// swaps rows and still solves exactly.
#[test]
fn zero_diagonal_falls_back_to_row_swaps() {
    let n = 6;
    let mut a = DMatrix::<f64>::zeros(n, n);
    for i in 0..n {
        a[(i, (i + 1) % n)] = 1.0 + i as f64;
        a[(i, i)] = if i % 2 == 0 { 0.0 } else { 1e-3 };
    }
    let b = DVector::from_fn(n, |i, _| i as f64 - 2.5);
    let mut lu = NewtonLu::with_size(n);
    lu.factor_slice(a.as_slice());
    assert_eq!(lu.counters.pivoting_fallbacks, 1);
    let mut x = b.clone();
    lu.solve_slice(x.as_mut_slice()).unwrap();
    assert!(
        backward_error(&a, &x, &b) < 1e-14,
        "{}",
        backward_error(&a, &x, &b)
    );
    let mut xt = b.clone();
    lu.solve_transpose_slice(xt.as_mut_slice()).unwrap();
    assert!(backward_error(&a.transpose(), &xt, &b) < 1e-14);
}

/// The order is analysed once per pattern: refactorising new values on the same (or a
/// smaller) pattern reuses it; a nonzero outside it triggers a new analysis, and the solve is
/// still right.
#[test]
fn pattern_is_analysed_once_and_again_when_it_grows() {
    let mut seed = 7;
    let a = newton_like(10, 4, 1e-3, 0.1, &mut seed);
    let n = a.nrows();
    let mut lu = NewtonLu::with_size(n);
    lu.factor_slice(a.as_slice());
    let scaled = &a * 1.5;
    lu.factor_slice(scaled.as_slice());
    assert_eq!(lu.counters.orderings, 1);
    let mut grown = a.clone();
    let (i, j) = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .find(|&(i, j)| a[(i, j)] == 0.0)
        .unwrap();
    grown[(i, j)] = 0.3;
    lu.factor_slice(grown.as_slice());
    assert_eq!(lu.counters.orderings, 2);
    let b = DVector::from_fn(n, |k, _| (k as f64).sin());
    let mut x = b.clone();
    lu.solve_slice(x.as_mut_slice()).unwrap();
    assert!(backward_error(&grown, &x, &b) < 1e-13);
}

/// A singular matrix (a zero column) is reported by the solve, not returned as numbers.
#[test]
fn singular_matrix_is_an_error() {
    let mut a = DMatrix::<f64>::identity(4, 4);
    a[(2, 2)] = 0.0;
    let mut lu = NewtonLu::with_size(4);
    lu.factor_slice(a.as_slice());
    let mut b = vec![1.0; 4];
    assert!(lu.solve_slice(&mut b).is_err());
}
