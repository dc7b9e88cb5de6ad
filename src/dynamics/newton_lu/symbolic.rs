//! Symbolic analysis of the Newton LU: Markowitz's order on the diagonal and the fill it
//! produces (Duff, Erisman & Reid 2017, ch. 7), on bitset rows.

/// Whether bit i of a bitset is set.
pub(super) fn bit(set: &[u64], i: usize) -> bool {
    set[i / 64] >> (i % 64) & 1 == 1
}

/// Column patterns of L and row patterns of U, in factor coordinates.
#[derive(Default, Clone)]
pub(super) struct FactorPattern {
    /// Rows i > k of L's column k: `l_row[l_start[k]..l_start[k + 1]]`.
    pub(super) l_start: Vec<usize>,
    pub(super) l_row: Vec<usize>,
    /// Columns j > k of U's row k: `u_col[u_start[k]..u_start[k + 1]]`.
    pub(super) u_start: Vec<usize>,
    pub(super) u_col: Vec<usize>,
}

impl FactorPattern {
    pub(super) fn l(&self, k: usize) -> &[usize] {
        &self.l_row[self.l_start[k]..self.l_start[k + 1]]
    }
    pub(super) fn u(&self, k: usize) -> &[usize] {
        &self.u_col[self.u_start[k]..self.u_start[k + 1]]
    }
}

/// The symbolic factorisation of `pattern` (row bitsets, A's coordinates) in `order`: the
/// patterns of L and U, the (index in the factor matrix, index in column-major A) of every
/// entry of A, and the indices of the fill.
pub(super) struct Symbolic {
    pub(super) factors: FactorPattern,
    pub(super) gather: Vec<(usize, usize)>,
    pub(super) fill: Vec<usize>,
}

/// Symbolic elimination of `pattern` in `order` (no pivoting).
pub(super) fn symbolic(n: usize, words: usize, pattern: &[u64], order: &[usize]) -> Symbolic {
    // Pattern in factor coordinates, then elimination on the bitsets.
    let mut rows = vec![0u64; n * words];
    for i in 0..n {
        for j in 0..n {
            if bit(&pattern[order[i] * words..], order[j]) {
                rows[i * words + j / 64] |= 1 << (j % 64);
            }
        }
    }
    let original = rows.clone();
    for k in 0..n {
        let row_k: Vec<u64> = rows[k * words..(k + 1) * words].to_vec();
        for i in k + 1..n {
            if bit(&rows[i * words..], k) {
                for (w, &rk) in rows[i * words..(i + 1) * words].iter_mut().zip(&row_k) {
                    *w |= rk;
                }
            }
        }
    }
    let mut fp = FactorPattern::default();
    let (mut gather, mut fill) = (Vec::new(), Vec::new());
    for k in 0..n {
        fp.l_start.push(fp.l_row.len());
        fp.u_start.push(fp.u_col.len());
        fp.l_row
            .extend((k + 1..n).filter(|&i| bit(&rows[i * words..], k)));
        fp.u_col
            .extend((k + 1..n).filter(|&j| bit(&rows[k * words..], j)));
        for j in 0..n {
            if bit(&original[k * words..], j) {
                gather.push((k * n + j, order[j] * n + order[k]));
            } else if bit(&rows[k * words..], j) {
                fill.push(k * n + j);
            }
        }
    }
    fp.l_start.push(fp.l_row.len());
    fp.u_start.push(fp.u_col.len());
    Symbolic {
        factors: fp,
        gather,
        fill,
    }
}

/// Symbolic Markowitz order on the diagonal of `pattern` (row bitsets), with fill.
pub(super) fn markowitz_order(n: usize, words: usize, pattern: &[u64]) -> Vec<usize> {
    let mut row = pattern.to_vec();
    let mut col = vec![0u64; n * words];
    for r in 0..n {
        for c in 0..n {
            if bit(&row[r * words..], c) {
                col[c * words + r / 64] |= 1 << (r % 64);
            }
        }
    }
    let mut active = vec![!0u64; words];
    if !n.is_multiple_of(64) {
        active[words - 1] = (1u64 << (n % 64)) - 1;
    }
    let count = |set: &[u64], active: &[u64]| -> u64 {
        set.iter()
            .zip(active)
            .map(|(s, a)| u64::from((s & a).count_ones()))
            .sum()
    };
    let mut order = Vec::with_capacity(n);
    for _ in 0..n {
        let mut best = (u64::MAX, 0);
        for k in (0..n).filter(|&k| bit(&active, k)) {
            let r = count(&row[k * words..(k + 1) * words], &active);
            let c = count(&col[k * words..(k + 1) * words], &active);
            let cost = (r - 1) * (c - 1);
            if cost < best.0 {
                best = (cost, k);
            }
        }
        let k = best.1;
        order.push(k);
        active[k / 64] &= !(1u64 << (k % 64));
        // Fill: every row with an entry in column k gets row k's entries, and every column
        // with an entry in row k gets column k's entries.
        let row_k: Vec<u64> = row[k * words..(k + 1) * words].to_vec();
        let col_k: Vec<u64> = col[k * words..(k + 1) * words].to_vec();
        for i in (0..n).filter(|&i| i != k) {
            if bit(&col_k, i) {
                for (w, &rk) in row[i * words..(i + 1) * words].iter_mut().zip(&row_k) {
                    *w |= rk;
                }
            }
            if bit(&row_k, i) {
                for (w, &ck) in col[i * words..(i + 1) * words].iter_mut().zip(&col_k) {
                    *w |= ck;
                }
            }
        }
    }
    order
}
