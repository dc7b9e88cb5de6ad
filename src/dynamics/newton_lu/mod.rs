//! Sparse LU of the Newton matrix A = I − c·J of the vehicle's first-order equations.
//!
//! BDF and ESDIRK solve A δ = r at every Newton iteration and factorise A whenever the step or
//! the Jacobian changes. For a multibody vehicle most of J is zero by topology: a position row
//! is the identity on its velocity (q̇ = v), a friction state reaches only its element's two
//! bodies, a body only the bodies it is connected to. For the Y25 wagon (76 states, ≈ 670
//! nonzeros) a dense LU spends almost all of its 2n³/3 flops on zeros; it was 28 % of the run.
//!
//! This solver factorises P A Q = L U (Duff, Erisman & Reid, *Direct Methods for Sparse
//! Matrices*, 2nd ed. 2017, ch. 7–10):
//! - **Q, the elimination order**, is chosen symbolically by Markowitz's criterion on the
//!   diagonal: at each step the diagonal entry whose row count r and column count c in the
//!   active submatrix minimise (r − 1)(c − 1), the fill of each elimination added to the
//!   pattern. It is computed from the exact nonzeros of A and recomputed only when A shows a
//!   nonzero outside the pattern it was made for (the pattern is the union of all seen).
//! - **The numeric factorisation follows the symbolic one** (P = Q, static pivots) through
//!   precomputed entry lists, as long as every pivot passes a threshold test with τ = 0.1: it
//!   dominates its column (|l| ≤ 1/τ) *or* its row (|u/pivot| ≤ 1/τ). Either bound limits the
//!   growth of an entry per step to (1 + 1/τ) times an existing one. The row test is what
//!   keeps the position pivots (row [1 … −c], column c·∂v̇/∂q ≫ 1 at stiff contact) on the
//!   diagonal, where eliminating them is the classical reduction to M + cD + c²K.
//! - **If a pivot fails the test**, the matrix is refactorised densely with threshold partial
//!   pivoting (row swaps) that skips exact zeros — the same arithmetic on the nonzeros as dense
//!   Gaussian elimination with those pivots.
//!
//! Storage is allocated in `set_sparsity` and when the pattern grows; a factorisation on a
//! known pattern (the dense fallback included) and every solve allocate nothing.

use diffsol::{Context, LaError, LaLinearOp, Matrix, MatrixCommon, NalgebraMat, Vector};
use diffsol_la::error::LinearSolverError;
use factors::Packed;
use std::cell::RefCell;
use symbolic::{FactorPattern, markowitz_order, symbolic};

mod factors;
mod symbolic;

/// Threshold of the pivot test (see the module doc).
const PIVOT_THRESHOLD: f64 = 0.1;

/// Counts of the solver's work, for tests and diagnostics.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct LuCounters {
    /// Factorisations.
    pub factorisations: usize,
    /// Symbolic analyses (the pattern grew).
    pub orderings: usize,
    /// Factorisations that fell back to dense partial pivoting.
    pub pivoting_fallbacks: usize,
}

/// Sparse LU for [`NalgebraMat`], a drop-in [`diffsol_la::LinearSolver`] for BDF and ESDIRK.
#[derive(Default)]
pub struct NewtonLu {
    n: usize,
    /// The matrix as diffsol writes it (dense, column-major).
    a: Option<NalgebraMat<f64>>,
    /// Row-major working matrix in factor coordinates, becoming L (below the diagonal) and U.
    w: Vec<f64>,
    /// Column j of the factors is column `order[j]` of A.
    order: Vec<usize>,
    /// Row i of the factors is row `rows[i]` of A.
    rows: Vec<usize>,
    /// Words per bitset row.
    words: usize,
    /// Pattern of A (row bitsets, A's coordinates; the diagonal always in), union of all seen.
    pattern: Vec<u64>,
    /// (index in w, index in A) of every pattern entry.
    gather: Vec<(usize, usize)>,
    /// Indices in w of the symbolic fill (zeroed before each factorisation).
    fill: Vec<usize>,
    /// The symbolic factors for the static pivots.
    symbolic: FactorPattern,
    /// The nonzeros of the last factorisation, packed for the solves.
    factors: Packed,
    /// 0, 1, …, n − 1 (the dense fallback packs whole rows and columns).
    all: Vec<usize>,
    /// Nonzero columns of the pivot row (the dense fallback's scratch).
    nz: Vec<usize>,
    /// Solve scratch (the permuted right-hand side).
    y: RefCell<Vec<f64>>,
    /// Whether the last factorisation found a nonzero finite pivot in every column.
    factored: bool,
    /// Work counts.
    pub counters: LuCounters,
}

impl NewtonLu {
    /// A solver for n × n matrices (outside diffsol: tests and benches).
    pub fn with_size(n: usize) -> Self {
        let mut lu = Self::default();
        lu.init(n, NalgebraMat::zeros(n, n, Default::default()));
        lu
    }

    fn init(&mut self, n: usize, a: NalgebraMat<f64>) {
        let words = n.div_ceil(64);
        self.n = n;
        self.a = Some(a);
        self.w = vec![0.0; n * n];
        self.order = (0..n).collect();
        self.rows = (0..n).collect();
        self.words = words;
        self.pattern = vec![0; n * words];
        self.gather.clear();
        self.fill.clear();
        self.symbolic = FactorPattern::default();
        self.factors = Packed::new(n);
        self.all = (0..n).collect();
        self.nz = Vec::with_capacity(n);
        self.y = RefCell::new(vec![0.0; n]);
        self.factored = false;
        self.counters = LuCounters::default();
    }

    /// Nonzeros of L and U (without U's diagonal) of the last factorisation.
    pub fn factor_nonzeros(&self) -> usize {
        self.factors.nonzeros()
    }

    /// Factorises the n × n column-major matrix `a`.
    pub fn factor_slice(&mut self, a: &[f64]) {
        let n = self.n;
        assert_eq!(a.len(), n * n, "matrix is not {n} × {n}");
        self.counters.factorisations += 1;
        let nonzeros = a.iter().filter(|v| **v != 0.0).count();
        if self.symbolic.l_start.is_empty() || self.gather_into_w(a) != nonzeros {
            self.add_to_pattern(a);
            self.analyse();
            self.gather_into_w(a);
        }
        self.rows.copy_from_slice(&self.order);
        self.factored = self.eliminate_static();
        if self.factored {
            let sym = &self.symbolic;
            self.factors.pack(n, &self.w, |k| sym.l(k), |k| sym.u(k));
        } else {
            self.counters.pivoting_fallbacks += 1;
            self.factored = self.eliminate_pivoting(a);
            if self.factored {
                let all = &self.all;
                self.factors
                    .pack(n, &self.w, |k| &all[k + 1..], |k| &all[k + 1..]);
            }
        }
    }

    /// Writes A's pattern entries into w (and zeros into the fill); returns how many of them
    /// are nonzero.
    fn gather_into_w(&mut self, a: &[f64]) -> usize {
        let mut nonzeros = 0;
        for &(wi, ai) in &self.gather {
            let v = a[ai];
            nonzeros += usize::from(v != 0.0);
            self.w[wi] = v;
        }
        for &wi in &self.fill {
            self.w[wi] = 0.0;
        }
        nonzeros
    }

    /// Adds A's nonzeros (and the diagonal) to the pattern.
    fn add_to_pattern(&mut self, a: &[f64]) {
        let (n, words) = (self.n, self.words);
        for c in 0..n {
            for (r, &v) in a[c * n..(c + 1) * n].iter().enumerate() {
                if v != 0.0 || r == c {
                    self.pattern[r * words + c / 64] |= 1 << (c % 64);
                }
            }
        }
    }

    /// Markowitz order, symbolic factors, gather and fill lists for the current pattern.
    fn analyse(&mut self) {
        self.counters.orderings += 1;
        self.order = markowitz_order(self.n, self.words, &self.pattern);
        let s = symbolic(self.n, self.words, &self.pattern, &self.order);
        (self.symbolic, self.gather, self.fill) = (s.factors, s.gather, s.fill);
    }

    /// Elimination with the symbolic pivots; false if a pivot fails the threshold test.
    fn eliminate_static(&mut self) -> bool {
        let n = self.n;
        let (w, fp) = (&mut self.w, &self.symbolic);
        for k in 0..n {
            let pivot = w[k * n + k];
            let size = pivot.abs();
            if !(size > 0.0 && size.is_finite()) {
                return false;
            }
            let dominates_column = fp
                .l(k)
                .iter()
                .all(|&i| size >= PIVOT_THRESHOLD * w[i * n + k].abs());
            if !dominates_column
                && !fp
                    .u(k)
                    .iter()
                    .all(|&j| size >= PIVOT_THRESHOLD * w[k * n + j].abs())
            {
                return false;
            }
            for &i in fp.l(k) {
                let l = w[i * n + k] / pivot;
                w[i * n + k] = l;
                if l != 0.0 {
                    for &j in fp.u(k) {
                        w[i * n + j] -= l * w[k * n + j];
                    }
                }
            }
        }
        true
    }

    /// Dense elimination of A(order, order) with threshold partial pivoting (row swaps),
    /// skipping exact zeros; false if a column has no nonzero finite pivot.
    fn eliminate_pivoting(&mut self, a: &[f64]) -> bool {
        let n = self.n;
        let w = &mut self.w;
        for (i, &r) in self.order.iter().enumerate() {
            for (wij, &c) in w[i * n..(i + 1) * n].iter_mut().zip(&self.order) {
                *wij = a[c * n + r];
            }
        }
        let nz = &mut self.nz;
        for k in 0..n {
            let (mut big, mut at) = (0.0f64, k);
            for i in k..n {
                let v = w[i * n + k].abs();
                if v > big {
                    (big, at) = (v, i);
                }
            }
            if !(big > 0.0 && big.is_finite()) {
                return false;
            }
            let diag = w[k * n + k].abs();
            let dominates_row = w[k * n + k + 1..(k + 1) * n]
                .iter()
                .all(|v| diag >= PIVOT_THRESHOLD * v.abs());
            if diag < PIVOT_THRESHOLD * big && !dominates_row {
                for j in 0..n {
                    w.swap(k * n + j, at * n + j);
                }
                self.rows.swap(k, at);
            }
            let pivot = w[k * n + k];
            nz.clear();
            nz.extend((k + 1..n).filter(|&j| w[k * n + j] != 0.0));
            let (head, tail) = w.split_at_mut((k + 1) * n);
            let row_k = &head[k * n..];
            for wi in tail.chunks_exact_mut(n) {
                if wi[k] == 0.0 {
                    continue;
                }
                let l = wi[k] / pivot;
                wi[k] = l;
                for &j in nz.iter() {
                    wi[j] -= l * row_k[j];
                }
            }
        }
        true
    }

    /// Solves A x = b in place: L U z = P b, x = Q z.
    pub fn solve_slice(&self, b: &mut [f64]) -> Result<(), LaError> {
        self.permuted(b, &self.rows, &self.order, |y| self.factors.solve(y))
    }

    /// Solves Aᵀ x = b in place: Uᵀ Lᵀ (Pᵀx) = Qᵀ b.
    pub fn solve_transpose_slice(&self, b: &mut [f64]) -> Result<(), LaError> {
        self.permuted(b, &self.order, &self.rows, |y| {
            self.factors.solve_transpose(y)
        })
    }

    /// y = b gathered by `from`, `solve` on y, b scattered from y by `to`.
    fn permuted(
        &self,
        b: &mut [f64],
        from: &[usize],
        to: &[usize],
        solve: impl FnOnce(&mut [f64]),
    ) -> Result<(), LaError> {
        if !self.factored {
            return Err(LinearSolverError::LuSolveFailed.into());
        }
        let mut y = self.y.borrow_mut();
        for (yi, &r) in y.iter_mut().zip(from) {
            *yi = b[r];
        }
        solve(&mut y);
        for (&c, &yi) in to.iter().zip(y.iter()) {
            b[c] = yi;
        }
        Ok(())
    }
}

type Ctx = diffsol::NalgebraContext;
type Vec64 = diffsol::NalgebraVec<f64>;

impl diffsol_la::LinearSolver<NalgebraMat<f64>> for NewtonLu {
    fn set_sparsity<C: LaLinearOp<T = f64, V = Vec64, M = NalgebraMat<f64>, C = Ctx>>(
        &mut self,
        op: &C,
    ) {
        assert_eq!(
            op.context().nbatch(),
            1,
            "NewtonLu solves one system at a time"
        );
        let n = op.nrows();
        let a = NalgebraMat::new_from_sparsity(n, op.ncols(), op.sparsity(), *op.context());
        self.init(n, a);
    }

    fn set_linearisation<C: LaLinearOp<T = f64, V = Vec64, M = NalgebraMat<f64>, C = Ctx>>(
        &mut self,
        op: &C,
    ) {
        let mut a = self
            .a
            .take()
            .expect("NewtonLu: set_sparsity was not called");
        op.matrix_inplace(&mut a);
        self.factor_slice(a.inner().as_slice());
        self.a = Some(a);
    }

    fn solve_in_place(&self, b: &mut Vec64) -> Result<(), LaError> {
        self.solve_slice(b.inner_mut().as_mut_slice())
    }

    fn solve_transpose_in_place(&self, b: &mut Vec64) -> Result<(), LaError> {
        self.solve_transpose_slice(b.inner_mut().as_mut_slice())
    }
}

#[cfg(test)]
mod tests;
