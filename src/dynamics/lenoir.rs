//! Regularised elasto-plastic (stick–slip) friction element: a stick spring k in series with a
//! Coulomb slider whose bound B(t) = μ·N(t) follows a varying normal load (the Lenoir link's
//! vertical spring force, the centre plate's load).
//!
//! Elastic force F = k (u − z) (u: relative displacement across the element, z: slider position;
//! the element pushes back with −F). With f = F / B and the relative velocity w = u̇ the slider
//! moves by the flow rule
//!
//! ż = ½ (w + √(w² + ε²) · sgn f) · |f|ⁿ + (F / k) · max(0, −Ḃ / B) · |f|ⁿ
//!
//! so Ḟ = k (w − ż). Properties (tested below):
//! - *stick*: for |f| ≪ 1 the slider hardly moves, the element is the spring k (a linearisation
//!   about the centred state sees k, not a damper);
//! - *slip*: with w and F of the same sign and |f| → 1 the slider follows u (ż → w), F → ±B;
//! - *reversal*: with w against F the first term vanishes (up to ε), the element unloads with
//!   its full stiffness k, as an ideal elasto-plastic element does (Dahl's symmetric law would
//!   unload with 2k);
//! - *bound*: at f = ±1 the first term is ≥ w (resp. ≤ w) because √(w² + ε²) ≥ |w|, and the
//!   second term scales F down with B when the normal load falls, so |F| ≤ B is invariant of
//!   the exact ODE; the returned force is additionally clamped to ±B against the integrator's
//!   local error.
//!
//! Regularisation: ε (m/s or rad/s) rounds the direction switch at w = 0 (C∞ in w); the price is
//! a creep ż = ½ ε |f|ⁿ sgn f at rest, negligible for |f| well below 1. The exponent n sets how
//! sharp the stick→slip knee is (n → ∞: ideal elasto-plastic; n = 1 with the symmetric form:
//! Dahl 1968); the law is C^(n−1) in F. Similar smooth elasto-plastic laws: Bouc–Wen with
//! β = γ (Wen 1976), Bliman & Sorine (1995).
//!
//! The state integrated is q = F / R, F scaled by a reference load R (the element's static
//! normal load), so that the integrator's absolute tolerances (set for dimensionless states) mean
//! a fraction of that load.

/// Parameters of one elasto-plastic friction direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElastoPlastic {
    /// Stick stiffness k (N/m, or N·m/rad for a torsional element).
    pub stiffness: f64,
    /// Knee exponent n (≥ 1).
    pub exponent: f64,
    /// Regularisation velocity ε of the direction switch (m/s or rad/s).
    pub smoothing: f64,
    /// Reference load R of the state q = F / R (N or N·m), > 0.
    pub reference: f64,
}

/// Force and state rate of an element.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FrictionOutput {
    /// Elastic force F = q·R before the safety clamp (N or N·m).
    pub elastic: f64,
    /// Force transmitted, F clamped to ±B (N or N·m); the element acts with −force on B.
    pub force: f64,
    /// dq/dt (1/s).
    pub q_rate: f64,
}

impl ElastoPlastic {
    /// Evaluates the element for state q, bound B ≥ 0, its rate Ḃ, and relative velocity w.
    pub fn eval(&self, q: f64, bound: f64, bound_rate: f64, w: f64) -> FrictionOutput {
        let elastic = q * self.reference;
        let b = bound.max(0.0);
        if b <= 0.0 {
            // No normal load: the slider is free, the spring relaxes with the motion.
            return FrictionOutput {
                elastic,
                force: 0.0,
                q_rate: 0.0,
            };
        }
        // The flow rule only needs |f| up to a little above 1 (only integrator error gets there);
        // capping it keeps the ODE from becoming needlessly stiff after a sudden unloading.
        let f = (elastic / b).clamp(-1.5, 1.5);
        let fa = f.abs();
        let pow = if self.exponent == 4.0 {
            let f2 = fa * fa;
            f2 * f2
        } else {
            fa.powf(self.exponent)
        };
        let speed = (w * w + self.smoothing * self.smoothing).sqrt();
        let flow = 0.5 * (w + speed * f.signum()) * pow;
        let unload = (elastic / self.stiffness) * (-bound_rate / b).max(0.0) * pow;
        let zdot = flow + unload;
        FrictionOutput {
            elastic,
            force: elastic.clamp(-b, b),
            q_rate: self.stiffness * (w - zdot) / self.reference,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> ElastoPlastic {
        ElastoPlastic {
            stiffness: 5e6,
            exponent: 4.0,
            smoothing: 1e-5,
            reference: 60e3,
        }
    }

    /// Integrates the element (RK4, 1 µs steps, well below every time constant) through
    /// displacement u(t) and bound B(t); returns (u, F) pairs and the largest |F|/B.
    fn run(
        p: &ElastoPlastic,
        u: impl Fn(f64) -> (f64, f64),
        b: impl Fn(f64) -> (f64, f64),
        t_end: f64,
    ) -> (Vec<(f64, f64)>, f64) {
        let h = 1e-6;
        let mut q = 0.0;
        let mut out = Vec::new();
        let mut worst: f64 = 0.0;
        let rate = |t: f64, q: f64| {
            let (bb, bd) = b(t);
            p.eval(q, bb, bd, u(t).1).q_rate
        };
        let n = (t_end / h) as usize;
        for i in 0..n {
            let t = i as f64 * h;
            let k1 = rate(t, q);
            let k2 = rate(t + 0.5 * h, q + 0.5 * h * k1);
            let k3 = rate(t + 0.5 * h, q + 0.5 * h * k2);
            let k4 = rate(t + h, q + h * k3);
            q += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            let e = q * p.reference;
            worst = worst.max(e.abs() / b(t + h).0);
            if i % 100 == 0 {
                out.push((u(t + h).0, e));
            }
        }
        (out, worst)
    }

    /// Small motion sticks: the force is k·u to 0.1 % while |F| < 0.2 B (|f|⁴ < 1.6e-3 is the
    /// slip fraction of the motion there, plus the ε creep, 1e-5 m/s × 0.002⁴·½ → nothing).
    #[test]
    fn small_motion_is_a_spring_of_the_stick_stiffness() {
        let p = law();
        let a = 0.2 * 7e3 / p.stiffness;
        let om = 2.0 * std::f64::consts::PI * 3.0;
        let (hist, _) = run(
            &p,
            |t| (a * (om * t).sin(), a * om * (om * t).cos()),
            |_| (7e3, 0.0),
            0.3,
        );
        for (u, f) in hist {
            assert!((f - p.stiffness * u).abs() <= 2e-3 * 7e3, "{u} {f}");
        }
    }

    /// Large motion slips at the bound: over a 3 Hz cycle of ±5 mm the force reaches ±B within
    /// 0.5 % (the knee |f|⁴ → 1 approaches B exponentially over a few e_max = B/k) and never
    /// exceeds it (tolerance 1e-9: the RK4 step error).
    #[test]
    fn slip_saturates_at_the_bound_and_never_exceeds_it() {
        let p = law();
        let om = 2.0 * std::f64::consts::PI * 3.0;
        let a = 5e-3;
        let (hist, worst) = run(
            &p,
            |t| (a * (om * t).sin(), a * om * (om * t).cos()),
            |_| (7e3, 0.0),
            0.4,
        );
        let fmax = hist.iter().map(|h| h.1.abs()).fold(0.0, f64::max);
        assert!(fmax > 0.995 * 7e3 && worst <= 1.0 + 1e-9, "{fmax} {worst}");
    }

    /// Reversal from slip unloads with the stick stiffness k (elasto-plastic), not 2k (Dahl):
    /// after pushing into slip and reversing, ΔF/Δu over the first 0.1 e_max is k within 2 %.
    #[test]
    fn reversal_unloads_with_the_stick_stiffness() {
        let p = law();
        let v = 0.02;
        let t_rev = 0.1;
        let u = move |t: f64| {
            if t < t_rev {
                (v * t, v)
            } else {
                (v * t_rev - v * (t - t_rev), -v)
            }
        };
        let (hist, _) = run(&p, u, |_| (7e3, 0.0), t_rev + 0.1 * 7e3 / p.stiffness / v);
        let i_rev = (t_rev / 1e-4) as usize;
        let (u0, f0) = hist[i_rev];
        let (u1, f1) = *hist.last().unwrap();
        let k = (f1 - f0) / (u1 - u0);
        assert!((k / p.stiffness - 1.0).abs() < 0.02, "{k}");
    }

    /// A falling normal load while slipping (B halves in 20 ms) keeps |F| ≤ B: the unloading
    /// term scales F with B (tolerance 1e-6 covers the RK4 error at the fastest unloading).
    #[test]
    fn falling_normal_load_keeps_the_force_within_the_bound() {
        let p = law();
        let v = 0.02;
        let b = |t: f64| {
            if t < 0.05 {
                (7e3, 0.0)
            } else if t < 0.07 {
                (7e3 - 3.5e3 * (t - 0.05) / 0.02, -3.5e3 / 0.02)
            } else {
                (3.5e3, 0.0)
            }
        };
        let (_, worst) = run(&p, |t| (v * t, v), b, 0.09);
        assert!(worst <= 1.0 + 1e-6, "{worst}");
    }

    /// Steady sliding at w: F = B·(2w / (w + √(w² + ε²)))^(1/n) < B, within 1e-6 of B at
    /// w = 1 cm/s for ε = 1e-5 (the closed form of the steady flow rule).
    #[test]
    fn steady_sliding_force_matches_the_flow_rule_closed_form() {
        let p = law();
        let w = 0.01;
        let ratio: f64 = 2.0 * w / (w + (w * w + p.smoothing * p.smoothing).sqrt());
        let f = ratio.powf(1.0 / p.exponent);
        let out = p.eval(f * 7e3 / p.reference, 7e3, 0.0, w);
        assert!(out.q_rate.abs() < 1e-9 * p.stiffness / p.reference);
        assert!(f < 1.0 && f > 1.0 - 1e-6);
    }
}
