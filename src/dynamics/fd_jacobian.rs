//! Finite-difference Jacobian–vector products for the implicit integrators, J·v ≈
//! (f(x + h v) − f(x)) / h with f(x) kept between calls: diffsol builds the dense Jacobian from
//! n products with the unit vectors at one (t, x), so f(x) is evaluated once per Jacobian, not
//! once per column (n + 1 right-hand sides per Jacobian instead of 2n). The step is
//! h = √ε_mach · max(Σ|x_i v_i|, Σ s_i |v_i|) / |v|², for a unit vector e_j
//! h = √ε_mach · max(|x_j|, s_j) (Dennis & Schnabel 1996, §5.4), with the state's typical sizes
//! s (the absolute tolerances × 1e3) as the floor, so a near-zero state does not get a step at
//! rounding level.

// Index loops over parallel state vectors read clearer than zipped iterators here.
#![allow(clippy::needless_range_loop)]

use super::system::System;
use std::cell::RefCell;

/// Cached f(t, x) and scratch of the products.
pub struct FdJacobian {
    t: f64,
    x: Vec<f64>,
    f0: Vec<f64>,
    xp: Vec<f64>,
    f1: Vec<f64>,
    typical: Vec<f64>,
    valid: bool,
    /// Jacobians begun (products at a new (t, x)).
    pub jacobians: u64,
    /// Products computed.
    pub products: u64,
}

impl FdJacobian {
    /// Scratch for n states with typical sizes `typical` (> 0).
    pub fn new(typical: Vec<f64>) -> RefCell<Self> {
        let n = typical.len();
        RefCell::new(Self {
            t: f64::NAN,
            x: vec![0.0; n],
            f0: vec![0.0; n],
            xp: vec![0.0; n],
            f1: vec![0.0; n],
            typical,
            valid: false,
            jacobians: 0,
            products: 0,
        })
    }

    /// J(t, x)·v into `jv`.
    pub fn product(&mut self, sys: &System, x: &[f64], t: f64, v: &[f64], jv: &mut [f64]) {
        self.products += 1;
        if !(self.valid && self.t == t && self.x == x) {
            self.x.copy_from_slice(x);
            self.t = t;
            sys.rhs(x, t, &mut self.f0);
            self.valid = true;
            self.jacobians += 1;
        }
        let (mut vv, mut xv, mut sv) = (0.0, 0.0, 0.0);
        for i in 0..x.len() {
            vv += v[i] * v[i];
            xv += (x[i] * v[i]).abs();
            sv += self.typical[i] * v[i].abs();
        }
        if vv == 0.0 {
            jv.iter_mut().for_each(|j| *j = 0.0);
            return;
        }
        let h = 1.5e-8 * xv.max(sv) / vv;
        for i in 0..x.len() {
            self.xp[i] = x[i] + h * v[i];
        }
        sys.rhs(&self.xp, t, &mut self.f1);
        for i in 0..x.len() {
            jv[i] = (self.f1[i] - self.f0[i]) / h;
        }
    }
}
