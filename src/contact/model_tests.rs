use super::super::hertz::{PrincipalCurvatures, hertz_patch};
use super::*;

fn patch() -> HertzPatch {
    let c = PrincipalCurvatures::from_geometry(0.46, 0.0, f64::INFINITY, 0.3).unwrap();
    hertz_patch(1e5, &c, &Material::default()).unwrap()
}

fn unit_polach() -> PolachParams {
    PolachParams {
        k_a: 1.0,
        k_s: 1.0,
        mu0: 0.36,
        a_ratio: 1.0,
        b_s_per_m: 0.0,
        speed_mps: 40.0,
    }
}

#[test]
fn names_parse_and_unknown_names_are_errors() {
    assert_eq!(
        TangentialModel::from_name("linear"),
        Ok(TangentialModel::Linear)
    );
    assert_eq!(
        TangentialModel::from_name(" FASTSIM "),
        Ok(TangentialModel::Fastsim)
    );
    assert_eq!(
        TangentialModel::from_name("polach"),
        Ok(TangentialModel::Polach(PolachParams::dry()))
    );
    assert_eq!(
        TangentialModel::from_name("polach-wet"),
        Ok(TangentialModel::Polach(PolachParams::wet()))
    );
    let e = TangentialModel::from_name("carter").unwrap_err();
    assert!(e.to_string().contains("carter"));
}

/// FASTSIM and linear Kalker agree in the no-slip limit to FASTSIM's discretisation error
/// 1/(2ny²) (see fastsim tests); the Mz–η coupling has the same sign in both (FASTSIM's
/// simplified-theory value is known to differ in size, so only the sign is checked).
#[test]
fn linear_matches_fastsim_for_tiny_creepage() {
    let p = patch();
    let m = Material::default();
    let mut ws = FastsimWorkspace::new(20, 20).unwrap();
    let c = Creepages::new(1e-6, -2e-6, 0.0);
    let l = TangentialModel::Linear
        .forces(&p, &c, 0.36, &m, &mut ws)
        .unwrap();
    let f = TangentialModel::Fastsim
        .forces(&p, &c, 0.36, &m, &mut ws)
        .unwrap();
    let tol = 1.0 / 800.0 + 1e-9;
    assert!((f.fx_n / l.fx_n - 1.0).abs() < tol && (f.fy_n / l.fy_n - 1.0).abs() < tol);
    assert!(f.mz_nm.signum() == l.mz_nm.signum() && l.mz_nm != 0.0);
}

/// Polach with k_A = k_S = 1 and constant friction is linear Kalker at small creepage: the
/// first neglected terms are O(ε²) ≈ 1e-6 here (ξ, η = 1e-6), and the spin term's series
/// likewise — 1e-4 relative leaves room for rounding of the near-cancelling K_M polynomial.
#[test]
fn polach_reduces_to_linear_kalker_at_small_creepage() {
    let p = patch();
    let m = Material::default();
    let mut ws = FastsimWorkspace::new(4, 4).unwrap();
    let model = TangentialModel::Polach(unit_polach());
    for c in [
        Creepages::new(1e-6, 0.0, 0.0),
        Creepages::new(0.0, 1e-6, 0.0),
        Creepages::new(0.0, 0.0, 1e-5),
    ] {
        let l = TangentialModel::Linear
            .forces(&p, &c, 0.36, &m, &mut ws)
            .unwrap();
        let q = model.forces(&p, &c, 0.36, &m, &mut ws).unwrap();
        let rel = |x: f64, y: f64| {
            if y == 0.0 {
                x.abs()
            } else {
                (x / y - 1.0).abs()
            }
        };
        assert!(
            rel(q.fx_n, l.fx_n) < 1e-4 && rel(q.fy_n, l.fy_n) < 1e-4,
            "{c:?}: {q:?} {l:?}"
        );
        assert!(rel(q.mz_nm, l.mz_nm) < 1e-12);
    }
}

/// Saturation with falling friction: at ξ = 1 and V = 40 m/s the slip velocity is 40 m/s, so
/// μ = μ0[(1−A)e^{−40B} + A] and F → μN up to the arctan tail 2/(π k_S ε) (< 0.1 % here).
#[test]
fn polach_saturates_at_falling_friction() {
    let p = patch();
    let m = Material::default();
    let mut ws = FastsimWorkspace::new(4, 4).unwrap();
    let dry = PolachParams::dry();
    let model = TangentialModel::Polach(dry);
    let f = model
        .forces_at_speed(&p, &Creepages::new(1.0, 0.0, 0.0), 0.36, &m, &mut ws, 40.0)
        .unwrap();
    let mu = 0.36 * ((1.0 - dry.a_ratio) * (-dry.b_s_per_m * 40.0).exp() + dry.a_ratio);
    assert!(
        (-f.fx_n / (mu * p.normal_load_n) - 1.0).abs() < 2e-3,
        "{f:?}"
    );
    // Friction falls with speed: the same creepage gives less force at higher speed.
    let mut last = f64::INFINITY;
    for v in [0.0, 5.0, 10.0, 20.0, 40.0] {
        let g = model
            .forces_at_speed(&p, &Creepages::new(0.02, 0.0, 0.0), 0.36, &m, &mut ws, v)
            .unwrap();
        assert!(-g.fx_n < last);
        last = -g.fx_n;
    }
}

/// Kalker's sign convention and symmetry hold for every model: reversing ξ reverses Fx,
/// reversing η and φ together reverses Fy (exact algebraic symmetries: 1e-12 relative).
#[test]
fn every_model_is_odd_in_the_creepages() {
    let p = patch();
    let m = Material::default();
    let mut ws = FastsimWorkspace::new(20, 20).unwrap();
    let base = Creepages::new(1e-3, 2e-3, 0.5);
    for model in [
        TangentialModel::Linear,
        TangentialModel::Fastsim,
        TangentialModel::Polach(PolachParams::dry()),
        TangentialModel::Polach(PolachParams::wet()),
    ] {
        let f = model.forces(&p, &base, 0.36, &m, &mut ws).unwrap();
        let gx = model
            .forces(
                &p,
                &Creepages::new(-base.xi, base.eta, base.phi_per_m),
                0.36,
                &m,
                &mut ws,
            )
            .unwrap();
        let gy = model
            .forces(
                &p,
                &Creepages::new(base.xi, -base.eta, -base.phi_per_m),
                0.36,
                &m,
                &mut ws,
            )
            .unwrap();
        let tol = 1e-12 * f.fx_n.hypot(f.fy_n);
        assert!(f.fx_n < 0.0 && f.fy_n < 0.0, "{}: {f:?}", model.name());
        assert!((f.fx_n + gx.fx_n).abs() < tol, "{}", model.name());
        assert!((f.fy_n + gy.fy_n).abs() < tol, "{}", model.name());
    }
}

#[test]
fn models_reject_bad_friction_and_parameters() {
    let p = patch();
    let m = Material::default();
    let mut ws = FastsimWorkspace::new(4, 4).unwrap();
    for model in [
        TangentialModel::Linear,
        TangentialModel::Polach(PolachParams::dry()),
    ] {
        assert!(matches!(
            model.forces(&p, &Creepages::new(1e-3, 0.0, 0.0), 0.0, &m, &mut ws),
            Err(ContactError::InvalidFriction { .. })
        ));
    }
    let bad = TangentialModel::Polach(PolachParams {
        k_a: -1.0,
        ..PolachParams::dry()
    });
    let e = bad
        .forces(&p, &Creepages::new(1e-3, 0.0, 0.0), 0.3, &m, &mut ws)
        .unwrap_err();
    assert!(e.to_string().contains("k_A"), "{e}");
}
