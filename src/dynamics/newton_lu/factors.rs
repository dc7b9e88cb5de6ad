//! The packed factors of the Newton LU and the triangular solves on them.

/// The nonzeros of L (unit lower, by columns and again by rows) and U (strictly upper by rows,
/// its diagonal apart), as (index, value) runs starting at `*_start[k]`.
#[derive(Default)]
pub(super) struct Packed {
    l_start: Vec<usize>,
    l: Vec<(usize, f64)>,
    /// L again by rows (row i: columns j < i), for the forward solve's dot products.
    lr_start: Vec<usize>,
    lr: Vec<(usize, f64)>,
    u_start: Vec<usize>,
    u: Vec<(usize, f64)>,
    diag: Vec<f64>,
}

impl Packed {
    /// Storage for n × n factors.
    pub(super) fn new(n: usize) -> Self {
        Self {
            l_start: vec![0; n + 1],
            l: Vec::with_capacity(n * n),
            lr_start: vec![0; n + 2],
            lr: Vec::with_capacity(n * n),
            u_start: vec![0; n + 1],
            u: Vec::with_capacity(n * n),
            diag: vec![0.0; n],
        }
    }

    /// Nonzeros of L and U without U's diagonal.
    pub(super) fn nonzeros(&self) -> usize {
        self.l.len() + self.u.len()
    }

    /// Packs the nonzeros of the factors in the row-major n × n `w`, visiting L's column k at
    /// rows `l_rows(k)` and U's row k at columns `u_cols(k)`.
    pub(super) fn pack<'p>(
        &mut self,
        n: usize,
        w: &[f64],
        l_rows: impl Fn(usize) -> &'p [usize],
        u_cols: impl Fn(usize) -> &'p [usize],
    ) {
        self.l.clear();
        self.u.clear();
        for k in 0..n {
            self.l_start[k] = self.l.len();
            self.u_start[k] = self.u.len();
            for &i in l_rows(k) {
                let v = w[i * n + k];
                if v != 0.0 {
                    self.l.push((i, v));
                }
            }
            for &j in u_cols(k) {
                let v = w[k * n + j];
                if v != 0.0 {
                    self.u.push((j, v));
                }
            }
            self.diag[k] = w[k * n + k];
        }
        self.l_start[n] = self.l.len();
        self.u_start[n] = self.u.len();
        // L by rows: count, prefix-sum, scatter (columns come out ascending in each row).
        self.lr_start.iter_mut().for_each(|s| *s = 0);
        for &(i, _) in &self.l {
            self.lr_start[i + 2] += 1;
        }
        for i in 2..n + 2 {
            self.lr_start[i] += self.lr_start[i - 1];
        }
        self.lr.clear();
        self.lr.resize(self.l.len(), (0, 0.0));
        for k in 0..n {
            for &(i, v) in &self.l[self.l_start[k]..self.l_start[k + 1]] {
                let at = &mut self.lr_start[i + 1];
                self.lr[*at] = (k, v);
                *at += 1;
            }
        }
    }

    /// y ← U⁻¹ L⁻¹ y.
    pub(super) fn solve(&self, y: &mut [f64]) {
        for i in 0..y.len() {
            let mut acc = y[i];
            for &(j, l) in &self.lr[self.lr_start[i]..self.lr_start[i + 1]] {
                acc -= l * y[j];
            }
            y[i] = acc;
        }
        for k in (0..y.len()).rev() {
            let mut acc = y[k];
            for &(j, u) in &self.u[self.u_start[k]..self.u_start[k + 1]] {
                acc -= u * y[j];
            }
            y[k] = acc / self.diag[k];
        }
    }

    /// y ← L⁻ᵀ U⁻ᵀ y.
    pub(super) fn solve_transpose(&self, y: &mut [f64]) {
        for k in 0..y.len() {
            y[k] /= self.diag[k];
            let yk = y[k];
            for &(j, u) in &self.u[self.u_start[k]..self.u_start[k + 1]] {
                y[j] -= u * yk;
            }
        }
        for k in (0..y.len()).rev() {
            let mut acc = y[k];
            for &(i, l) in &self.l[self.l_start[k]..self.l_start[k + 1]] {
                acc -= l * y[i];
            }
            y[k] = acc;
        }
    }
}
