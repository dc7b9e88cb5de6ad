//! Kalker's linear creep coefficients C11, C22, C23, C33 versus the ellipse ratio a/b and
//! Poisson's ratio ν.
//!
//! Data: Kalker (1990), *Three-dimensional elastic bodies in rolling contact*, Table E.3 (the same
//! numbers as `shared/reference/kalker_coefficients.csv` for C11, C22, C23; C33 — not in that
//! file — copied from the same table, see the note). Linear theory: `Fx = −G c² C11 ξ`,
//! `Fy = −G c² C22 η − G c³ C23 φ`, `Mz = G c³ C23 η − G c⁴ C33 φ` (Kalker's signs), c = √(ab).
//!
//! Interpolation: for each of the three tabulated ν (0, 0.25, 0.5), C is linear in ln(a/b)
//! between table rows; then 1/C is interpolated quadratically (Lagrange) in ν through the three
//! values, as SPEC §3.3 prescribes.
//!
//! Outside the table (a/b < 0.1 or > 10) each coefficient is extended as the power law through
//! the two outermost rows (linear in ln C vs ln(a/b)). This follows Kalker's thin-strip
//! asymptotics to within the log factors: C11, C22 → constants (π²/(4(1−ν)), π²/4) as a/b → 0
//! (local exponents 0.03), C23 ∝ √(a/b) (exponent 0.35 at the edge), C33 ∝ b/a (exponent −0.96);
//! for a/b → ∞ all grow like √(a/b)/ln. Beyond a/b ∈ [0.01, 100] (one decade past the table) the
//! ratio is clamped: no wheel–rail ellipse is that slender, and power laws should not be trusted
//! further.

/// Linear creep coefficients (dimensionless).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KalkerCoefficients {
    /// Longitudinal C11.
    pub c11: f64,
    /// Lateral C22.
    pub c22: f64,
    /// Lateral–spin coupling C23 (= −C32 with Kalker's sign convention).
    pub c23: f64,
    /// Spin C33.
    pub c33: f64,
}

/// Tabulated a/b: 0.1 … 1.0, then 1/(b/a) for b/a = 0.9 … 0.1.
const RATIO: [f64; 19] = [
    0.1,
    0.2,
    0.3,
    0.4,
    0.5,
    0.6,
    0.7,
    0.8,
    0.9,
    1.0,
    1.0 / 0.9,
    1.0 / 0.8,
    1.0 / 0.7,
    1.0 / 0.6,
    1.0 / 0.5,
    1.0 / 0.4,
    1.0 / 0.3,
    1.0 / 0.2,
    1.0 / 0.1,
];

/// Columns ν = 0, 0.25, 0.5 (Kalker 1990, Table E.3).
#[rustfmt::skip]
const C11: [[f64; 3]; 19] = [
    [2.51, 3.31, 4.85], [2.59, 3.37, 4.81], [2.68, 3.44, 4.80], [2.78, 3.53, 4.82],
    [2.88, 3.62, 4.83], [2.98, 3.72, 4.91], [3.09, 3.81, 4.97], [3.19, 3.91, 5.05],
    [3.29, 4.01, 5.12], [3.40, 4.12, 5.20], [3.51, 4.22, 5.30], [3.65, 4.36, 5.42],
    [3.82, 4.54, 5.58], [4.06, 4.78, 5.80], [4.37, 5.10, 6.11], [4.84, 5.57, 6.57],
    [5.57, 6.34, 7.34], [6.96, 7.78, 8.82], [10.7, 11.7, 12.9],
];
/// Table data, not π (3.14 is Kalker's C22 value).
#[rustfmt::skip]
#[allow(clippy::approx_constant)]
const C22: [[f64; 3]; 19] = [
    [2.51, 2.52, 2.53], [2.59, 2.63, 2.66], [2.68, 2.75, 2.81], [2.78, 2.88, 2.98],
    [2.88, 3.01, 3.14], [2.98, 3.14, 3.31], [3.09, 3.28, 3.48], [3.19, 3.41, 3.65],
    [3.29, 3.54, 3.82], [3.40, 3.67, 3.98], [3.51, 3.81, 4.16], [3.65, 3.99, 4.39],
    [3.82, 4.21, 4.67], [4.06, 4.50, 5.04], [4.37, 4.90, 5.56], [4.84, 5.48, 6.31],
    [5.57, 6.40, 7.51], [6.96, 8.14, 9.79], [10.7, 12.8, 16.0],
];
#[rustfmt::skip]
const C23: [[f64; 3]; 19] = [
    [0.334, 0.473, 0.731], [0.483, 0.603, 0.809], [0.607, 0.715, 0.889], [0.720, 0.823, 0.977],
    [0.827, 0.929, 1.07], [0.930, 1.03, 1.18], [1.03, 1.14, 1.29], [1.13, 1.25, 1.40],
    [1.23, 1.36, 1.51], [1.33, 1.47, 1.63], [1.44, 1.59, 1.77], [1.58, 1.75, 1.94],
    [1.76, 1.95, 2.18], [2.01, 2.23, 2.50], [2.35, 2.62, 2.96], [2.88, 3.24, 3.70],
    [3.79, 4.32, 5.01], [5.72, 6.63, 7.89], [12.2, 14.6, 18.0],
];
/// C33 (spin moment), same table; not part of the shared CSV (see `notes/contact.md`).
#[rustfmt::skip]
const C33: [[f64; 3]; 19] = [
    [6.42, 8.28, 11.7], [3.46, 4.27, 5.66], [2.49, 2.96, 3.72], [2.02, 2.32, 2.77],
    [1.74, 1.93, 2.22], [1.56, 1.68, 1.86], [1.43, 1.50, 1.60], [1.34, 1.37, 1.42],
    [1.27, 1.27, 1.27], [1.21, 1.19, 1.16], [1.16, 1.11, 1.06], [1.10, 1.04, 0.954],
    [1.05, 0.965, 0.852], [1.01, 0.892, 0.751], [0.958, 0.819, 0.650], [0.912, 0.747, 0.549],
    [0.868, 0.674, 0.446], [0.828, 0.601, 0.341], [0.795, 0.526, 0.228],
];

/// ln of every tabulated ratio, computed once.
static LN_RATIO: std::sync::LazyLock<[f64; 19]> = std::sync::LazyLock::new(|| RATIO.map(f64::ln));

/// Smallest / largest a/b used; beyond, the ratio is clamped (module doc).
pub const RATIO_CLAMP: (f64, f64) = (0.01, 100.0);

/// Where `ln(a/b)` falls: (row k, weight t) with the value `(1−t)·row[k] + t·row[k+1]`, and
/// whether it is outside the table (then t extrapolates the end pair in log–log); and ln of the
/// clamped ratio.
fn locate_ln(a_over_b: f64) -> ((usize, f64, bool), f64) {
    let g = a_over_b.clamp(RATIO_CLAMP.0, RATIO_CLAMP.1);
    let x = g.ln();
    // The first row above g (RATIO ascends), by bisection; a NaN g finds row 0 and t = NaN, so
    // the coefficients are NaN.
    let k = match RATIO.partition_point(|&r| r <= g) {
        0 => 0,
        i if i == RATIO.len() => RATIO.len() - 2,
        i => i - 1,
    }
    .min(RATIO.len() - 2);
    let (x0, x1) = (LN_RATIO[k], LN_RATIO[k + 1]);
    let t = (x - x0) / (x1 - x0);
    ((k, t, !(0.0..=1.0).contains(&t)), x)
}

fn at_ratio(col: &[[f64; 3]; 19], k: usize, t: f64, outside: bool, j: usize) -> f64 {
    let (c0, c1) = (col[k][j], col[k + 1][j]);
    if outside {
        (c0.ln() + t * (c1.ln() - c0.ln())).exp()
    } else {
        c0 + t * (c1 - c0)
    }
}

/// Quadratic Lagrange interpolation of 1/C through ν = 0, 0.25, 0.5.
fn in_nu(c: [f64; 3], nu: f64) -> f64 {
    let l0 = (nu - 0.25) * (nu - 0.5) / 0.125;
    let l1 = -nu * (nu - 0.5) / 0.0625;
    let l2 = nu * (nu - 0.25) / 0.125;
    1.0 / (l0 / c[0] + l1 / c[1] + l2 / c[2])
}

fn coefficient(col: &[[f64; 3]; 19], (k, t, out): (usize, f64, bool), nu: f64) -> f64 {
    let c = [0, 1, 2].map(|j| at_ratio(col, k, t, out, j));
    in_nu(c, nu)
}

/// [`kalker_coefficients`] for input that may be garbage: a NaN ratio or ν is an error.
pub fn try_kalker_coefficients(
    a_over_b: f64,
    poisson_ratio: f64,
) -> Result<KalkerCoefficients, super::ContactError> {
    for (what, value) in [
        ("ellipse axis ratio a/b", a_over_b),
        ("Poisson's ratio", poisson_ratio),
    ] {
        if value.is_nan() {
            return Err(super::ContactError::NonFinite { what, value });
        }
    }
    Ok(kalker_coefficients(a_over_b, poisson_ratio))
}

/// Kalker's C11, C22, C23, C33 for the ellipse ratio a/b (rolling/lateral) and Poisson's ratio
/// ν ∈ [0, 0.5]. A ratio beyond [`RATIO_CLAMP`] (±∞ and 0 included) is treated as the clamp
/// limit; ν is clamped to [0, 0.5] (validated upstream by [`super::Material`]). A NaN ratio or ν
/// gives NaN coefficients — never a plausible value; [`try_kalker_coefficients`] makes it an
/// error.
pub fn kalker_coefficients(a_over_b: f64, poisson_ratio: f64) -> KalkerCoefficients {
    let (at, nu) = table_point(a_over_b, poisson_ratio);
    KalkerCoefficients {
        c11: coefficient(&C11, at, nu),
        c22: coefficient(&C22, at, nu),
        c23: coefficient(&C23, at, nu),
        c33: coefficient(&C33, at, nu),
    }
}

/// Kalker's C11, C22, C23 alone (the creep coefficients, without the spin-moment C33), as
/// [`kalker_coefficients`] computes them.
pub fn kalker_creep_coefficients(a_over_b: f64, poisson_ratio: f64) -> [f64; 3] {
    kalker_creep_coefficients_ln(a_over_b, poisson_ratio).0
}

/// [`kalker_creep_coefficients`], and ln of the ratio as clamped to
/// [`RATIO_CLAMP`]: the logarithm the lookup takes anyway, for a caller that needs it too.
pub fn kalker_creep_coefficients_ln(a_over_b: f64, poisson_ratio: f64) -> ([f64; 3], f64) {
    let (at, ln_g, nu) = table_point_ln(a_over_b, poisson_ratio);
    ([&C11, &C22, &C23].map(|col| coefficient(col, at, nu)), ln_g)
}

/// Where the ratio falls in the table, and the clamped ν (NaN stays NaN, so the coefficients
/// are NaN: a NaN ratio once read as 1, a NaN ν as 0.25, plausible numbers from garbage).
fn table_point(a_over_b: f64, poisson_ratio: f64) -> ((usize, f64, bool), f64) {
    let (at, _, nu) = table_point_ln(a_over_b, poisson_ratio);
    (at, nu)
}

/// [`table_point`], and ln of the clamped ratio it located.
fn table_point_ln(a_over_b: f64, poisson_ratio: f64) -> ((usize, f64, bool), f64, f64) {
    let nu = poisson_ratio.clamp(0.0, 0.5);
    let (at, ln_g) = locate_ln(a_over_b);
    (at, ln_g, nu)
}

#[cfg(test)]
#[path = "kalker_tests.rs"]
mod tests;
