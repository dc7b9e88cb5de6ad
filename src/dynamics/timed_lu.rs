//! A timing wrapper around a linear solver, so a run can say how much of its time the Newton
//! matrix's factorisations and solves took (MuJoCo-style stage timing).
//!
//! diffsol constructs the solver itself (`Default`), so the time is accumulated in a
//! thread-local counter: a run reads it before and after, on the thread it runs on (the study
//! runner runs one simulation per thread at a time). Forming the matrix (the Jacobian and
//! M − cJ, inside the set-up) is not counted. Forwarding changes no result.

use diffsol::{LaError, LaLinearOp, NalgebraContext, NalgebraMat, NalgebraVec};
use std::cell::Cell;
use std::time::Instant;

thread_local! {
    static SECONDS: Cell<f64> = const { Cell::new(0.0) };
}

/// Seconds spent in linear solvers on this thread so far.
pub fn linear_solver_seconds() -> f64 {
    SECONDS.with(Cell::get)
}

fn timed<R>(f: impl FnOnce() -> R) -> R {
    let t0 = Instant::now();
    let r = f();
    SECONDS.with(|s| s.set(s.get() + t0.elapsed().as_secs_f64()));
    r
}

/// An operator whose matrix formation is timed into `seconds`.
struct Forming<'a, C> {
    op: &'a C,
    seconds: &'a Cell<f64>,
}

impl<C: LaLinearOp> LaLinearOp for Forming<'_, C> {
    type T = C::T;
    type V = C::V;
    type M = C::M;
    type C = C::C;

    fn nrows(&self) -> usize {
        self.op.nrows()
    }

    fn ncols(&self) -> usize {
        self.op.ncols()
    }

    fn context(&self) -> &Self::C {
        self.op.context()
    }

    fn matrix_inplace(&self, y: &mut Self::M) {
        let t0 = Instant::now();
        self.op.matrix_inplace(y);
        self.seconds
            .set(self.seconds.get() + t0.elapsed().as_secs_f64());
    }

    fn sparsity(&self) -> Option<<Self::M as diffsol::Matrix>::Sparsity> {
        self.op.sparsity()
    }
}

/// `LS` with its set-ups and solves timed.
#[derive(Default)]
pub struct Timed<LS>(LS);

impl<LS: diffsol_la::LinearSolver<NalgebraMat<f64>>> diffsol_la::LinearSolver<NalgebraMat<f64>>
    for Timed<LS>
{
    fn set_sparsity<
        C: LaLinearOp<T = f64, V = NalgebraVec<f64>, M = NalgebraMat<f64>, C = NalgebraContext>,
    >(
        &mut self,
        op: &C,
    ) {
        self.0.set_sparsity(op)
    }

    fn set_linearisation<
        C: LaLinearOp<T = f64, V = NalgebraVec<f64>, M = NalgebraMat<f64>, C = NalgebraContext>,
    >(
        &mut self,
        op: &C,
    ) {
        // The time of forming the matrix (the Jacobian, M − cJ) is not the solver's.
        let forming = Cell::new(0.0);
        timed(|| {
            self.0.set_linearisation(&Forming {
                op,
                seconds: &forming,
            })
        });
        SECONDS.with(|s| s.set(s.get() - forming.get()));
    }

    fn solve_in_place(&self, b: &mut NalgebraVec<f64>) -> Result<(), LaError> {
        timed(|| self.0.solve_in_place(b))
    }

    fn solve_transpose_in_place(&self, b: &mut NalgebraVec<f64>) -> Result<(), LaError> {
        timed(|| self.0.solve_transpose_in_place(b))
    }
}
