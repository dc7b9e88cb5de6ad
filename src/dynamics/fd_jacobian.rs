//! Finite-difference Jacobians for the implicit integrators.
//!
//! J·v ≈ (f(x + h v) − f(x)) / h with f(x) kept between calls. The step is
//! h = √ε_mach · max(Σ|x_i v_i|, Σ s_i |v_i|) / |v|², for a unit vector e_j
//! h = √ε_mach · max(|x_j|, s_j) (Dennis & Schnabel 1996, §5.4), with the state's typical sizes
//! s (the absolute tolerances × 1e3) as the floor, so a near-zero state does not get a step at
//! rounding level.
//!
//! diffsol builds the dense Jacobian from n products with the unit vectors e_0 … e_{n−1} at one
//! (t, x). On the first of them the whole Jacobian is formed here by *column grouping*
//! (Curtis, Powell & Reid 1974): columns whose non-zero rows are disjoint are perturbed together
//! in one right-hand side, each by its own h_j, and every row's difference is divided by the h of
//! the one column of the group that reaches it. The structure is the vehicle's topology (see
//! [`Structure::of`]): a body's coordinates reach its own rows and those of the bodies an element
//! connects it to (the wheelset's wheel loads include its suspension forces, so a frame's
//! coordinates reach the wheelset's contact), plus the friction states of its elements; a
//! friction state reaches its element's two bodies and its own element's states. For the Y25
//! (76 states) this is 45 right-hand sides per Jacobian instead of 77; the suspended wheelset
//! (one body) has no disjoint columns, so every group is one column and its Jacobian is bitwise
//! the column-by-column one. Other products (non-unit v) are direct differences.

// Index loops over parallel state vectors read clearer than zipped iterators here.
#![allow(clippy::needless_range_loop)]

use super::system::{Layout, System};
use crate::vehicle::{Attach, Model};
use std::cell::RefCell;

/// Which rows every state column can reach, and the column groups built from it.
#[derive(Debug, Clone)]
pub struct Structure {
    /// `groups[c]`: the columns perturbed together in group c.
    pub groups: Vec<Vec<usize>>,
    /// `owner[c][i]`: the column of group c that reaches row i, or `usize::MAX`.
    owner: Vec<Vec<usize>>,
    /// `clean[c]`: the elements (bit i: element i) that no column of group c reaches — neither
    /// a coordinate of a body they attach to nor one of their own friction states — whose loads
    /// the group's evaluation takes from the base point (`System::rhs_group`); 0 when the
    /// structure was built from a bare pattern.
    clean: Vec<u32>,
}

impl Structure {
    /// States of each body: its coordinates, velocities and (wheelset) spin.
    fn body_states(model: &Model, layout: &Layout) -> Vec<Vec<usize>> {
        let mut body_states: Vec<Vec<usize>> = vec![Vec::new(); model.bodies.len()];
        for (b, states) in body_states.iter_mut().enumerate() {
            for i in layout.pos[b].iter().flatten() {
                states.push(*i);
                states.push(i + layout.nq);
            }
        }
        for (w, ws) in model.wheelsets.iter().enumerate() {
            body_states[ws.body].push(layout.spin[w]);
        }
        body_states
    }

    /// Rows reached by each column (sorted), from the model's topology.
    pub fn pattern(model: &Model, layout: &Layout) -> Vec<Vec<usize>> {
        let n = layout.n;
        let nb = model.bodies.len();
        let body_states = Self::body_states(model, layout);
        let mut neighbours: Vec<Vec<usize>> = (0..nb).map(|b| vec![b]).collect();
        for e in &model.elements {
            if let Attach::Body(a) = e.a {
                neighbours[a].push(e.b);
                neighbours[e.b].push(a);
            }
        }
        let element_states =
            |ie: usize| -> Vec<usize> { layout.friction[ie].iter().flatten().copied().collect() };
        let touches = |ie: usize, b: usize| {
            let e = &model.elements[ie];
            e.b == b || e.a == Attach::Body(b)
        };
        let mut rows: Vec<Vec<usize>> = vec![Vec::new(); n];
        for b in 0..nb {
            let mut r: Vec<usize> = Vec::new();
            for &nbr in &neighbours[b] {
                r.extend(&body_states[nbr]);
            }
            for ie in 0..model.elements.len() {
                if touches(ie, b) {
                    r.extend(element_states(ie));
                }
            }
            for &col in &body_states[b] {
                rows[col] = r.clone();
            }
        }
        for (ie, e) in model.elements.iter().enumerate() {
            let mut r = element_states(ie);
            r.extend(&body_states[e.b]);
            if let Attach::Body(a) = e.a {
                r.extend(&body_states[a]);
            }
            for col in element_states(ie) {
                rows[col] = r.clone();
            }
        }
        for r in &mut rows {
            r.sort_unstable();
            r.dedup();
        }
        rows
    }

    /// Greedy grouping (columns in state order) of a pattern over n rows.
    pub fn from_pattern(rows: &[Vec<usize>]) -> Self {
        let n = rows.len();
        let mut groups: Vec<Vec<usize>> = Vec::new();
        let mut owner: Vec<Vec<usize>> = Vec::new();
        for (j, r) in rows.iter().enumerate() {
            let c = (0..groups.len()).find(|&c| r.iter().all(|&i| owner[c][i] == usize::MAX));
            let c = c.unwrap_or_else(|| {
                groups.push(Vec::new());
                owner.push(vec![usize::MAX; n]);
                groups.len() - 1
            });
            groups[c].push(j);
            for &i in r {
                owner[c][i] = j;
            }
        }
        let clean = vec![0; groups.len()];
        Self {
            groups,
            owner,
            clean,
        }
    }

    /// The elements (bit i: element i) group c leaves untouched.
    pub fn clean_elements(&self, c: usize) -> u32 {
        self.clean[c]
    }

    /// The grouping of a model, with the elements each group leaves untouched.
    pub fn of(model: &Model, layout: &Layout) -> Self {
        let mut st = Self::from_pattern(&Self::pattern(model, layout));
        let body_states = Self::body_states(model, layout);
        let mut body_of = vec![usize::MAX; layout.n];
        for (b, states) in body_states.iter().enumerate() {
            for &i in states {
                body_of[i] = b;
            }
        }
        let mut element_of = vec![usize::MAX; layout.n];
        for (ie, states) in layout.friction.iter().enumerate() {
            for &i in states.iter().flatten() {
                element_of[i] = ie;
            }
        }
        for (c, group) in st.groups.iter().enumerate() {
            let mut dirty_body = vec![false; model.bodies.len()];
            let mut dirty_element = vec![false; model.elements.len()];
            for &j in group {
                if body_of[j] != usize::MAX {
                    dirty_body[body_of[j]] = true;
                }
                if element_of[j] != usize::MAX {
                    dirty_element[element_of[j]] = true;
                }
            }
            // A mask bit per element; elements beyond its width are always evaluated.
            for (ie, e) in model.elements.iter().enumerate().take(u32::BITS as usize) {
                let reached = dirty_element[ie]
                    || dirty_body[e.b]
                    || matches!(e.a, Attach::Body(a) if dirty_body[a]);
                if !reached {
                    st.clean[c] |= 1 << ie;
                }
            }
        }
        st
    }
}

/// Cached f(t, x), the grouped Jacobian at that point, and scratch of the products.
pub struct FdJacobian {
    t: f64,
    x: Vec<f64>,
    f0: Vec<f64>,
    xp: Vec<f64>,
    f1: Vec<f64>,
    typical: Vec<f64>,
    valid: bool,
    structure: Option<Structure>,
    /// Column-major n × n Jacobian at (t, x), valid with `jac_valid`.
    jac: Vec<f64>,
    jac_valid: bool,
    /// Jacobians begun (products at a new (t, x)).
    pub jacobians: u64,
    /// Products computed.
    pub products: u64,
    /// Seconds spent in products (their right-hand sides included).
    pub seconds: f64,
}

impl FdJacobian {
    /// Scratch for n states with typical sizes `typical` (> 0); with `structure`, full
    /// Jacobians are formed by column groups.
    pub fn new(typical: Vec<f64>, structure: Option<Structure>) -> RefCell<Self> {
        let n = typical.len();
        RefCell::new(Self {
            t: f64::NAN,
            x: vec![0.0; n],
            f0: vec![0.0; n],
            xp: vec![0.0; n],
            f1: vec![0.0; n],
            typical,
            valid: false,
            structure,
            jac: Vec::new(),
            jac_valid: false,
            jacobians: 0,
            products: 0,
            seconds: 0.0,
        })
    }

    /// The step for perturbing state j alone: √ε · max(|x_j|, s_j).
    fn step(&self, x: &[f64], j: usize) -> f64 {
        1.5e-8 * x[j].abs().max(self.typical[j])
    }

    /// J(t, x)·v into `jv`.
    pub fn product(&mut self, sys: &System, x: &[f64], t: f64, v: &[f64], jv: &mut [f64]) {
        let t0 = std::time::Instant::now();
        self.product_untimed(sys, x, t, v, jv);
        self.seconds += t0.elapsed().as_secs_f64();
    }

    fn product_untimed(&mut self, sys: &System, x: &[f64], t: f64, v: &[f64], jv: &mut [f64]) {
        self.products += 1;
        if !(self.valid && self.t == t && self.x == x) {
            self.x.copy_from_slice(x);
            self.t = t;
            sys.rhs_pinned(x, t, &mut self.f0);
            self.valid = true;
            self.jac_valid = false;
            self.jacobians += 1;
        }
        let n = x.len();
        if self.structure.is_some() {
            let mut unit = None;
            let mut others = false;
            for (i, &vi) in v.iter().enumerate() {
                if vi != 0.0 {
                    if vi == 1.0 && unit.is_none() {
                        unit = Some(i);
                    } else {
                        others = true;
                        break;
                    }
                }
            }
            if let (Some(j), false) = (unit, others) {
                if !self.jac_valid {
                    self.grouped(sys, x, t);
                }
                jv.copy_from_slice(&self.jac[j * n..(j + 1) * n]);
                return;
            }
        }
        let (mut vv, mut xv, mut sv) = (0.0, 0.0, 0.0);
        for i in 0..n {
            vv += v[i] * v[i];
            xv += (x[i] * v[i]).abs();
            sv += self.typical[i] * v[i].abs();
        }
        if vv == 0.0 {
            jv.iter_mut().for_each(|j| *j = 0.0);
            return;
        }
        let h = 1.5e-8 * xv.max(sv) / vv;
        for i in 0..n {
            self.xp[i] = x[i] + h * v[i];
        }
        sys.rhs(&self.xp, t, &mut self.f1);
        for i in 0..n {
            jv[i] = (self.f1[i] - self.f0[i]) / h;
        }
    }

    /// Forms the whole Jacobian at (self.t, self.x) by column groups.
    fn grouped(&mut self, sys: &System, x: &[f64], t: f64) {
        let n = x.len();
        let st = self
            .structure
            .take()
            .expect("grouped Jacobian needs a structure");
        self.jac.clear();
        self.jac.resize(n * n, 0.0);
        for (c, group) in st.groups.iter().enumerate() {
            self.xp.copy_from_slice(x);
            for &j in group {
                self.xp[j] = x[j] + self.step(x, j);
            }
            sys.rhs_group(&self.xp, t, &mut self.f1, st.clean[c]);
            for i in 0..n {
                let j = st.owner[c][i];
                if j != usize::MAX {
                    // The step actually taken, (x + h) − x, as in the column-by-column product.
                    let h = self.step(x, j);
                    self.jac[j * n + i] = (self.f1[i] - self.f0[i]) / h;
                }
            }
        }
        self.structure = Some(st);
        self.jac_valid = true;
    }
}
