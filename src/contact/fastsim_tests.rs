use super::super::hertz::{PrincipalCurvatures, hertz_patch};
use super::*;

/// The 100 kN tread patch of CONTACT's reference cases: wheel r = 0.46 m flat laterally, rail
/// crown 0.3 m.
pub(super) fn tread_patch() -> HertzPatch {
    let c = PrincipalCurvatures::from_geometry(0.46, 0.0, f64::INFINITY, 0.3).unwrap();
    hertz_patch(1e5, &c, &Material::default()).unwrap()
}

fn run(patch: &HertzPatch, cr: Creepages, n: usize) -> (Forces, FastsimWorkspace) {
    let mut ws = FastsimWorkspace::new(n, n).unwrap();
    let f = fastsim(patch, &cr, 0.36, &Material::default(), &mut ws).unwrap();
    (f, ws)
}

/// No-slip limit: FASTSIM's flexibilities are fitted so the continuum equals Kalker's linear
/// theory exactly; on the grid the midpoint rule is exact along each strip (linear traction)
/// and overestimates ∫(1 − y²/b²)dy across strips by exactly 1/(2·ny²) = 0.125 % for 20×20.
/// So the ratio must be 1 + 1/(2ny²) to rounding (1e-9) — far inside the brief's 2 %.
#[test]
fn no_slip_limit_equals_linear_kalker() {
    let p = tread_patch();
    let mat = Material::default();
    let k = kalker_coefficients(p.a_m / p.b_m, mat.poisson_ratio);
    let gc2 = mat.shear_modulus_pa() * p.a_m * p.b_m;
    let n = 20;
    let expected = 1.0 + 1.0 / (2.0 * (n * n) as f64);
    let (f, ws) = run(&p, Creepages::new(1e-6, 0.0, 0.0), n);
    assert!(
        ws.sliding().iter().all(|s| !s),
        "tiny creepage must not slide"
    );
    let rx = f.fx_n / (-gc2 * k.c11 * 1e-6);
    assert!(
        (rx - expected).abs() < 1e-9 && (rx - 1.0).abs() < 0.02,
        "Fx ratio {rx}"
    );
    let (f, _) = run(&p, Creepages::new(0.0, 1e-6, 0.0), n);
    let ry = f.fy_n / (-gc2 * k.c22 * 1e-6);
    assert!((ry - expected).abs() < 1e-9, "Fy ratio {ry}");
    // Kalker's Mz–η coupling: the lateral traction builds up toward the trailing edge, so the
    // resultant acts behind the centre: Mz = +G c³ C23 η in the continuum (Kalker's sign).
    assert!(f.mz_nm > 0.0);
}

/// Small pure spin: Fy = −G c³ C23 φ (continuum identity of the L3 fit). On 40×40 the midpoint
/// errors are 1/(2nx²) along x and O(ny^-2) across, ≈ 0.1 %; 0.5 % bounds both. Mz < 0 for
/// φ > 0 (the spin moment opposes the spin).
#[test]
fn pure_spin_gives_lateral_force_and_moment_of_the_right_sign() {
    let p = tread_patch();
    let mat = Material::default();
    let k = kalker_coefficients(p.a_m / p.b_m, mat.poisson_ratio);
    let c = p.c_m();
    let phi = 1e-4;
    let (f, _) = run(&p, Creepages::new(0.0, 0.0, phi), 40);
    let lin = -mat.shear_modulus_pa() * c.powi(3) * k.c23 * phi;
    assert!(((f.fy_n - lin) / lin).abs() < 5e-3, "{} vs {lin}", f.fy_n);
    assert!(f.mz_nm < 0.0 && f.fx_n.abs() < 1e-9 * f.fy_n.abs());
    // Large spin (flange-like): still a negative lateral force, now saturating.
    let (g, ws) = run(&p, Creepages::new(0.0, 0.0, 2.0), 20);
    assert!(g.fy_n < 0.0 && g.mz_nm < 0.0, "{g:?}");
    assert!(g.fy_n.abs() < 0.36 * p.normal_load_n && ws.slip_area_fraction() > 0.5);
}

/// Full slip: every element at the bound, so |F| = μ·Σ p_e A_e = μN (the pressure is normalised
/// exactly): only rounding and the few leading-edge cells still in adhesion remain — 0.5 %.
#[test]
fn full_slip_force_is_mu_n() {
    let p = tread_patch();
    for cr in [
        Creepages::new(0.5, 0.0, 0.0),
        Creepages::new(0.0, -0.5, 0.0),
        Creepages::new(0.3, 0.3, 0.1),
    ] {
        let (f, ws) = run(&p, cr, 20);
        let mag = f.fx_n.hypot(f.fy_n);
        assert!(
            ((mag - 0.36 * p.normal_load_n) / (0.36 * p.normal_load_n)).abs() < 5e-3,
            "{cr:?}: {f:?}"
        );
        assert!(ws.slip_area_fraction() > 0.99);
        let load: f64 = (0..ws.len())
            .map(|e| ws.pressure_pa()[e] * ws.area_m2()[e])
            .sum();
        assert!((load - p.normal_load_n).abs() < 1e-9 * p.normal_load_n);
    }
}

/// The creep-force curve rises monotonically from zero and saturates at μN; the slip zone grows
/// from the trailing edge (in every strip the sliding cells are a trailing block).
#[test]
fn creep_force_curve_is_monotonic_and_saturates() {
    let p = tread_patch();
    let mut last = 0.0;
    let mut frac_last = 0.0;
    for i in 0..60 {
        let xi = 1e-5 * 1.2f64.powi(i);
        let (f, ws) = run(&p, Creepages::new(xi, 0.0, 0.0), 20);
        let fx = -f.fx_n;
        // Strictly rising while any element adheres; flat (to rounding) once all slide.
        if ws.slip_area_fraction() < 1.0 {
            assert!(fx > last, "not increasing at ξ = {xi}: {fx} ≤ {last}");
        } else {
            assert!(fx >= last * (1.0 - 1e-12), "decreasing at ξ = {xi}");
        }
        assert!(ws.slip_area_fraction() >= frac_last);
        for j in 0..ws.ny() {
            let first = (0..ws.nx()).position(|i| ws.sliding()[ws.index(j, i)]);
            if let Some(s) = first {
                assert!((s..ws.nx()).all(|i| ws.sliding()[ws.index(j, i)]));
            }
        }
        last = fx;
        frac_last = ws.slip_area_fraction();
    }
    assert!(((last - 0.36 * p.normal_load_n) / (0.36 * p.normal_load_n)).abs() < 5e-3);
}

/// Continuum simplified theory for pure ξ (independent of the grid): in strip j adhesion holds
/// for distances t ≤ t* = 2a_j/(1 + κ²) from the leading edge, κ = ξa/(L1 μ p0), with
/// p_x = −tξ/L1, and sliding beyond. The grid converges to it at roughly n^-1.5 (the
/// square-root pressure edge limits the midpoint rule): 8.7, 1.2, 0.47, 0.19, 0.06 % for
/// n = 5…80; 0.2 % at 80 leaves margin for that rate, and every refinement must improve.
#[test]
fn partial_slip_converges_to_the_continuum_simplified_theory() {
    let p = tread_patch();
    let mat = Material::default();
    let (a, b) = (p.a_m, p.b_m);
    let k = kalker_coefficients(a / b, mat.poisson_ratio);
    let l1 = 8.0 * a / (3.0 * k.c11 * mat.shear_modulus_pa());
    let (xi, mu) = (1e-3, 0.36);
    let kap = xi * a / (l1 * mu * p.p0_pa);
    // Gauss–Chebyshev-free fine quadrature over y (Simpson, 4000 panels) and exact-in-t pieces.
    let ns = 4000;
    let mut fx = 0.0;
    for s in 0..=ns {
        let y = -b + 2.0 * b * s as f64 / ns as f64;
        let aj = a * (1.0 - (y / b).powi(2)).max(0.0).sqrt();
        if aj == 0.0 {
            continue; // the ellipse's lateral tips carry nothing
        }
        let ts = 2.0 * aj / (1.0 + kap * kap);
        // ∫_{t*}^{2aj} √(t(2aj − t)) dt = half-disc segment area of radius aj.
        let seg = |t: f64| {
            let u = (t - aj) / aj;
            let u = u.clamp(-1.0, 1.0);
            0.5 * aj * aj * (u * (1.0 - u * u).sqrt() + u.asin())
        };
        let slide = mu * p.p0_pa / a * (seg(2.0 * aj) - seg(ts));
        let strip = xi / l1 * ts * ts / 2.0 + slide;
        let w = if s == 0 || s == ns {
            1.0
        } else if s % 2 == 1 {
            4.0
        } else {
            2.0
        };
        fx -= w * strip;
    }
    fx *= 2.0 * b / ns as f64 / 3.0;
    let mut prev_err = f64::INFINITY;
    let mut table = Vec::new();
    for n in [5, 10, 20, 40, 80] {
        let (f, _) = run(&p, Creepages::new(xi, 0.0, 0.0), n);
        let err = (f.fx_n - fx).abs() / fx.abs();
        table.push((n, f.fx_n, err));
        assert!(err < prev_err * 1.05, "no convergence at {n}: {table:?}");
        prev_err = err;
    }
    eprintln!("continuum Fx = {fx:.2} N; grid, Fx, rel err: {table:?}");
    assert!(prev_err < 2e-3, "{table:?}");
}

/// Exact symmetries of the simplified theory on a y-symmetric grid: FASTSIM is odd in the
/// creepages, and mirroring y maps (ξ, η, φ) → (ξ, −η, −φ). Hence reversing ξ reverses Fx
/// (keeping Fy, Mz), reversing η and φ reverses Fy and Mz. Only summation order differs: 1e-10.
#[test]
fn reversing_creepages_reverses_forces() {
    let p = tread_patch();
    let base = Creepages::new(2e-3, -1.5e-3, 0.4);
    let (f, _) = run(&p, base, 20);
    let (g, _) = run(&p, Creepages::new(-base.xi, base.eta, base.phi_per_m), 20);
    let (h, _) = run(&p, Creepages::new(base.xi, -base.eta, -base.phi_per_m), 20);
    let tol = 1e-10 * f.fx_n.hypot(f.fy_n);
    assert!((f.fx_n + g.fx_n).abs() < tol && (f.fy_n - g.fy_n).abs() < tol);
    assert!((f.fx_n - h.fx_n).abs() < tol && (f.fy_n + h.fy_n).abs() < tol);
    assert!((f.mz_nm + h.mz_nm).abs() < tol * p.a_m);
}

/// Sliding elements carry traction at the bound opposite to their slip, and the recorded slip
/// approaches the rigid slip (ξ) deep in full slip.
#[test]
fn sliding_traction_opposes_slip_and_slip_tends_to_rigid_slip() {
    let p = tread_patch();
    let (_, ws) = run(&p, Creepages::new(0.05, 0.02, 0.0), 20);
    for e in 0..ws.len() {
        if ws.sliding()[e] {
            let dot = ws.tx_pa()[e] * ws.slip_x()[e] + ws.ty_pa()[e] * ws.slip_y()[e];
            assert!(dot < 0.0);
            let t = ws.traction_pa(e);
            assert!((t - 0.36 * ws.pressure_pa()[e]).abs() <= 1e-9 * t.max(1.0));
        } else {
            assert_eq!((ws.slip_x()[e], ws.slip_y()[e]), (0.0, 0.0));
        }
    }
    let (_, ws) = run(&p, Creepages::new(0.2, 0.0, 0.0), 20);
    let centre = ws.index(ws.ny() / 2, ws.nx() / 2);
    // The bound changes along the strip by O(μp/a·dx), so slip = ξ ± L1·Δbound/h ≈ 1 %.
    assert!(
        (ws.slip_x()[centre] - 0.2).abs() < 0.01 * 0.2,
        "{}",
        ws.slip_x()[centre]
    );
    assert!(ws.friction_work_n() > 0.0);
}

#[test]
fn bad_inputs_are_errors_and_zero_load_is_zero_force() {
    let p = tread_patch();
    let m = Material::default();
    let mut ws = FastsimWorkspace::new(20, 20).unwrap();
    let c = Creepages::new(1e-3, 0.0, 0.0);
    for mu in [0.0, -0.1, f64::NAN] {
        assert!(matches!(
            fastsim(&p, &c, mu, &m, &mut ws),
            Err(ContactError::InvalidFriction { .. })
        ));
    }
    let nan = Creepages::new(f64::NAN, 0.0, 0.0);
    assert!(matches!(
        fastsim(&p, &nan, 0.3, &m, &mut ws),
        Err(ContactError::NonFinite { .. })
    ));
    let bad = HertzPatch { a_m: -1.0, ..p };
    assert!(matches!(
        fastsim(&bad, &c, 0.3, &m, &mut ws),
        Err(ContactError::InvalidPatch { .. })
    ));
    assert!(matches!(
        FastsimWorkspace::new(0, 20),
        Err(ContactError::InvalidGrid { .. })
    ));
    let zero = HertzPatch {
        a_m: 0.0,
        b_m: 0.0,
        p0_pa: 0.0,
        approach_m: 0.0,
        normal_load_n: 0.0,
    };
    let f = fastsim(&zero, &c, 0.3, &m, &mut ws).unwrap();
    assert_eq!(f, Forces::default());
    assert_eq!(ws.slip_area_fraction(), 0.0);
}

/// A workspace reused across patches and creepages (its grid and pressure are kept while the
/// patch stays the same) gives bit for bit what a fresh workspace gives, in every output array,
/// through a sequence that returns to an earlier patch, a zero load and a change of only N.
#[test]
fn reused_workspace_gives_a_fresh_workspaces_results_bit_for_bit() {
    let mat = Material::default();
    let p1 = tread_patch();
    let p2 = HertzPatch {
        a_m: p1.a_m * 1.3,
        ..p1
    };
    let p3 = HertzPatch {
        normal_load_n: p1.normal_load_n * 0.9,
        ..p1
    };
    let zero = HertzPatch {
        normal_load_n: 0.0,
        ..p1
    };
    let c = [
        Creepages::new(1e-4, -2e-4, 0.2),
        Creepages::new(3e-3, 1e-3, -1.5),
        Creepages::new(-0.02, 0.0, 4.0),
    ];
    let mut reused = FastsimWorkspace::new(12, 9).unwrap();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for (p, cr) in [
        (p1, c[0]),
        (p1, c[1]),
        (p2, c[1]),
        (p1, c[2]),
        (zero, c[0]),
        (p1, c[0]),
        (p3, c[2]),
    ] {
        let mut fresh = FastsimWorkspace::new(12, 9).unwrap();
        let a = fastsim(&p, &cr, 0.36, &mat, &mut reused).unwrap();
        let b = fastsim(&p, &cr, 0.36, &mat, &mut fresh).unwrap();
        assert_eq!(
            [a.fx_n, a.fy_n, a.mz_nm].map(f64::to_bits),
            [b.fx_n, b.fy_n, b.mz_nm].map(f64::to_bits)
        );
        for (x, y) in [
            (reused.pressure_pa(), fresh.pressure_pa()),
            (reused.x_m(), fresh.x_m()),
            (reused.area_m2(), fresh.area_m2()),
            (reused.tx_pa(), fresh.tx_pa()),
            (reused.slip_x(), fresh.slip_x()),
        ] {
            assert_eq!(bits(x), bits(y));
        }
    }
}

/// The stretched unit grid (the wear stage's workspace) is the ellipse's own grid to rounding:
/// the same cell centres, areas and pressures, and so the same forces, slips and friction work,
/// to 1e-12 relative, on an elongated and a wide patch with combined creepage and spin.
#[test]
fn stretched_grid_is_the_ellipses_grid_to_rounding() {
    let mat = Material::default();
    let tread = tread_patch();
    let curv = PrincipalCurvatures::from_geometry(0.48, 1.2, -0.02, 0.013).unwrap();
    let flange = hertz_patch(3e4, &curv, &mat).unwrap();
    let cr = Creepages {
        xi: 1e-3,
        eta: -2e-3,
        phi_per_m: 0.6,
    };
    for patch in [tread, flange] {
        let mut a = FastsimWorkspace::new(20, 20).unwrap();
        let mut b = FastsimWorkspace::stretched(20, 20).unwrap();
        let fa = fastsim(&patch, &cr, 0.36, &mat, &mut a).unwrap();
        let fb = fastsim(&patch, &cr, 0.36, &mat, &mut b).unwrap();
        let close = |u: f64, v: f64, scale: f64| (u - v).abs() <= 1e-12 * scale;
        let fmax = fa.fx_n.abs().max(fa.fy_n.abs());
        assert!(
            close(fa.fx_n, fb.fx_n, fmax) && close(fa.fy_n, fb.fy_n, fmax),
            "{fa:?} {fb:?}"
        );
        assert!(close(
            a.friction_work_n(),
            b.friction_work_n(),
            a.friction_work_n()
        ));
        for e in 0..a.len() {
            assert!(close(a.x_m()[e], b.x_m()[e], patch.a_m));
            assert!(close(a.area_m2()[e], b.area_m2()[e], a.area_m2()[e]));
            assert!(close(a.pressure_pa()[e], b.pressure_pa()[e], patch.p0_pa));
        }
    }
}
