//! Hunting stability on straight track.
//!
//! *Linear*: eigenvalues of the Jacobian of the full equations of motion about the centred
//! position (finite differences of the right-hand side), scanned over speed; the critical speed is
//! the lowest speed at which an eigenvalue's real part becomes positive (bisection between scan
//! points). *Independent check*: Wickens' two-degree-of-freedom wheelset (SPEC §6),
//! `m ÿ + (2f22/V + c_y) ẏ − 2 f22 ψ + k_y y = 0`,
//! `I ψ̈ + (2 f11 b0²/V + c_ψ) ψ̇ + (2 f11 b0 λ / r0) y + k_ψ ψ = 0`, whose kinematic limit
//! (m = I = k = 0) is Klingel's oscillation with wavelength 2π√(r0 b0 / λ).
//! *Nonlinear*: constant-speed runs from a large initial offset, stepping the speed down from the
//! highest unstable one; the nonlinear critical speed is the lowest speed at which the oscillation
//! does not decay (a limit cycle survives).

use nalgebra::DMatrix;

/// Parameters of Wickens' linear wheelset.
#[derive(Debug, Clone, Copy)]
pub struct WickensWheelset {
    /// Mass (kg).
    pub mass_kg: f64,
    /// Yaw inertia (kg·m²).
    pub yaw_inertia_kg_m2: f64,
    /// Longitudinal creep coefficient f11 = G c² C11 (N).
    pub f11_n: f64,
    /// Lateral creep coefficient f22 = G c² C22 (N).
    pub f22_n: f64,
    /// Equivalent conicity λ.
    pub conicity: f64,
    /// Half distance between the contact points (m).
    pub b0_m: f64,
    /// Nominal rolling radius (m).
    pub r0_m: f64,
    /// Lateral stiffness to the frame, total (N/m).
    pub lateral_stiffness_n_per_m: f64,
    /// Yaw stiffness to the frame, total (N·m/rad).
    pub yaw_stiffness_n_m_per_rad: f64,
    /// Lateral damping (N·s/m).
    pub lateral_damping_n_s_per_m: f64,
    /// Yaw damping (N·m·s/rad).
    pub yaw_damping_n_m_s_per_rad: f64,
}

impl WickensWheelset {
    /// State matrix A of ẋ = A x with x = (y, ψ, ẏ, ψ̇) at speed V.
    pub fn state_matrix(&self, speed_mps: f64) -> DMatrix<f64> {
        let v = speed_mps;
        let (m, i) = (self.mass_kg, self.yaw_inertia_kg_m2);
        let mut a = DMatrix::zeros(4, 4);
        a[(0, 2)] = 1.0;
        a[(1, 3)] = 1.0;
        a[(2, 0)] = -self.lateral_stiffness_n_per_m / m;
        a[(2, 1)] = 2.0 * self.f22_n / m;
        a[(2, 2)] = -(2.0 * self.f22_n / v + self.lateral_damping_n_s_per_m) / m;
        a[(3, 0)] = -2.0 * self.f11_n * self.b0_m * self.conicity / (self.r0_m * i);
        a[(3, 1)] = -self.yaw_stiffness_n_m_per_rad / i;
        a[(3, 3)] =
            -(2.0 * self.f11_n * self.b0_m * self.b0_m / v + self.yaw_damping_n_m_s_per_rad) / i;
        a
    }

    /// Largest real part of the eigenvalues at speed V (1/s).
    pub fn max_real_part(&self, speed_mps: f64) -> f64 {
        max_real_part(&self.state_matrix(speed_mps))
    }

    /// Klingel's kinematic wavelength 2π√(r0 b0 / λ) (m).
    pub fn kinematic_wavelength_m(&self) -> f64 {
        2.0 * std::f64::consts::PI * (self.r0_m * self.b0_m / self.conicity).sqrt()
    }
}

/// Eigenvalues of a square matrix; None if the QR iteration does not converge. The matrix is
/// balanced first (Parlett–Reinsch: a similarity transform, same eigenvalues): the vehicle
/// Jacobians mix rows of very different scale (mm-sized positions, dimensionless friction
/// states, 1e4 1/s creep rates), on which nalgebra's unbalanced Schur iteration can cycle
/// without end.
pub fn eigenvalues(a: &DMatrix<f64>) -> Option<Vec<nalgebra::Complex<f64>>> {
    // Balancing never ends on a matrix with inf, NaN or entries whose squares overflow (a
    // 1e-300 kg·m² inertia in a garbled vehicle file): none then.
    if a.iter().any(|x| x.is_nan() || x.abs() > 1e100) {
        return None;
    }
    let mut b = a.clone();
    nalgebra::linalg::balancing::balance_parlett_reinsch(&mut b);
    let n = b.nrows();
    // Deflation at machine precision first; a looser (still 1e-12 relative) criterion if the
    // iteration stalls on a nearly defective cluster (the stuck sliders' zero eigenvalues).
    [f64::EPSILON, 1e-12].iter().find_map(|&eps| {
        nalgebra::linalg::Schur::try_new(b.clone(), eps, 1000 * n.max(1))
            .map(|s| s.complex_eigenvalues().iter().copied().collect())
    })
}

/// Largest real part of the eigenvalues of a square matrix; NaN if they cannot be computed.
pub fn max_real_part(a: &DMatrix<f64>) -> f64 {
    eigenvalues(a).map_or(f64::NAN, |e| {
        e.iter().map(|c| c.re).fold(f64::NEG_INFINITY, f64::max)
    })
}

/// Eigenvalues of modulus below this (1/s) are neutral modes, not motion: every stuck friction
/// slider adds one (any slider position is an equilibrium while it sticks).
pub const NEUTRAL_EIGENVALUE_1_PER_S: f64 = 1e-6;

/// Errors of the stability analysis.
#[derive(Debug, thiserror::Error)]
pub enum StabilityError {
    /// The scenario could not be set up at that speed.
    #[error(transparent)]
    Scenario(#[from] super::scenario::ScenarioError),
    /// A growth rate is NaN: the eigenvalues could not be computed, or the state is not finite.
    #[error(
        "the linear growth rate at {speed_mps} m/s is NaN (eigenvalues not computed or the equations not finite there)"
    )]
    NotANumber {
        /// Speed (m/s).
        speed_mps: f64,
    },
}

/// The lowest speed in `speeds` (increasing) at which `growth(V) > 0`, refined by bisection
/// between the last stable and the first unstable speed to `tol_mps`; None if stable everywhere.
/// An error of `growth`, or a NaN growth rate, is an error (a NaN once counted as stable).
pub fn critical_speed<E: From<StabilityError>>(
    speeds: &[f64],
    tol_mps: f64,
    growth: &mut dyn FnMut(f64) -> Result<f64, E>,
) -> Result<Option<f64>, E> {
    let mut unstable = |v: f64| -> Result<bool, E> {
        let g = growth(v)?;
        if g.is_nan() {
            return Err(StabilityError::NotANumber { speed_mps: v }.into());
        }
        Ok(g > 0.0)
    };
    let mut prev: Option<f64> = None;
    for &v in speeds {
        if unstable(v)? {
            let Some(mut lo) = prev else {
                return Ok(Some(v));
            };
            let mut hi = v;
            while hi - lo > tol_mps {
                let mid = 0.5 * (lo + hi);
                if unstable(mid)? { hi = mid } else { lo = mid }
            }
            return Ok(Some(0.5 * (lo + hi)));
        }
        prev = Some(v);
    }
    Ok(None)
}

/// Finite-difference Jacobian of f at x (columns by forward differences with step h_i).
pub fn jacobian(
    n: usize,
    x: &[f64],
    f: &mut dyn FnMut(&[f64], &mut [f64]),
    steps: &[f64],
) -> DMatrix<f64> {
    let mut f0 = vec![0.0; n];
    let mut f1 = vec![0.0; n];
    f(x, &mut f0);
    let mut xp = x.to_vec();
    let mut j = DMatrix::zeros(n, n);
    for c in 0..n {
        xp[c] = x[c] + steps[c];
        f(&xp, &mut f1);
        xp[c] = x[c];
        for r in 0..n {
            j[(r, c)] = (f1[r] - f0[r]) / steps[c];
        }
    }
    j
}

/// Largest real part (1/s) of the eigenvalues of the full model linearised about the centred
/// state on the scenario's track at distance 0 (use a straight track), at speed V.
pub fn linear_growth_rate(
    sc: &super::scenario::Scenario,
    speed_mps: f64,
) -> Result<f64, StabilityError> {
    let sys = sc.system(speed_mps, 0.0)?;
    let x0 = sys.initial_state(0.0);
    let n = x0.len();
    let l = &sys.layout;
    let steps: Vec<f64> = (0..n)
        .map(|i| {
            if i < l.nq {
                1e-6
            } else if i < 2 * l.nq {
                1e-5
            } else {
                1e-4
            }
        })
        .collect();
    let j = jacobian(n, &x0, &mut |x, dx| sys.rhs(x, 0.0, dx), &steps);
    // A non-finite Jacobian (a 1e-300 kg·m² inertia divides to inf) is an error before the
    // eigenvalues: balancing a matrix with inf or NaN in it never ends.
    if j.iter().any(|x| !x.is_finite()) {
        return Err(StabilityError::NotANumber { speed_mps });
    }
    let rate = eigenvalues(&j).map_or(f64::NAN, |e| {
        e.iter()
            .filter(|c| c.norm() >= NEUTRAL_EIGENVALUE_1_PER_S)
            .map(|c| c.re)
            .fold(f64::NEG_INFINITY, f64::max)
    });
    // No eigenvalues: an error.
    if rate.is_nan() {
        return Err(StabilityError::NotANumber { speed_mps });
    }
    Ok(rate)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wheelset() -> WickensWheelset {
        WickensWheelset {
            mass_kg: 1400.0,
            yaw_inertia_kg_m2: 700.0,
            f11_n: 8.0e6,
            f22_n: 7.0e6,
            conicity: 0.15,
            b0_m: 0.75,
            r0_m: 0.46,
            lateral_stiffness_n_per_m: 5.0e6,
            yaw_stiffness_n_m_per_rad: 1.0e7,
            lateral_damping_n_s_per_m: 0.0,
            yaw_damping_n_m_s_per_rad: 0.0,
        }
    }

    /// With tiny masses and no suspension the eigenvalue's imaginary part is the kinematic
    /// frequency V·√(λ/(r0 b0)) = 2πV/λ_K; 1e-3 relative covers the O(m) inertia correction.
    #[test]
    fn kinematic_limit_is_klingels_oscillation() {
        let w = WickensWheelset {
            mass_kg: 1e-3,
            yaw_inertia_kg_m2: 1e-3,
            lateral_stiffness_n_per_m: 0.0,
            yaw_stiffness_n_m_per_rad: 0.0,
            ..wheelset()
        };
        let v = 10.0;
        let ev = w.state_matrix(v).complex_eigenvalues();
        let omega = ev.iter().map(|c| c.im.abs()).fold(0.0, f64::max);
        let expected = 2.0 * std::f64::consts::PI * v / w.kinematic_wavelength_m();
        assert!(
            (omega - expected).abs() / expected < 1e-3,
            "{omega} vs {expected}"
        );
    }

    /// Classic trends: the critical speed rises with the yaw stiffness and falls with conicity
    /// (Wickens 1965); the suspended wheelset is stable at low speed.
    #[test]
    fn critical_speed_rises_with_yaw_stiffness_and_falls_with_conicity() {
        let speeds: Vec<f64> = (1..=300).map(|v| v as f64).collect();
        let vc = |w: WickensWheelset| {
            critical_speed(&speeds, 0.01, &mut |v| {
                Ok::<_, StabilityError>(w.max_real_part(v))
            })
            .unwrap()
            .unwrap_or(f64::INFINITY)
        };
        let base = vc(wheelset());
        assert!(base.is_finite() && base > 1.0, "{base}");
        assert!(
            vc(WickensWheelset {
                yaw_stiffness_n_m_per_rad: 2.0e7,
                ..wheelset()
            }) > base
        );
        assert!(
            vc(WickensWheelset {
                conicity: 0.3,
                ..wheelset()
            }) < base
        );
    }

    /// Issue 20: a NaN growth rate counted as stable (NaN > 0 is false), so a scan whose
    /// eigenvalues failed reported "no critical speed". Now it is an error naming the speed,
    /// and an error of the growth function stops the scan.
    #[test]
    fn a_nan_growth_rate_is_an_error_not_stable() {
        let speeds = [10.0, 20.0, 30.0];
        let e = critical_speed(&speeds, 0.1, &mut |v| {
            Ok::<_, StabilityError>(if v > 15.0 { f64::NAN } else { -1.0 })
        })
        .unwrap_err();
        assert!(e.to_string().contains("20 m/s"), "{e}");
        let r: Result<Option<f64>, StabilityError> =
            critical_speed(&speeds, 0.1, &mut |v| Ok(v - 25.0));
        assert!((r.unwrap().unwrap() - 25.0).abs() <= 0.1);
    }
}
