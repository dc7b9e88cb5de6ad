use super::*;
use crate::contact::{Creepages, FastsimWorkspace};
use crate::wear::testkit::{R0_M, slipping, solved_patch, y_at_slope_angle};

fn s1002() -> Profile {
    Profile::s1002()
}

/// Σ_e W_e (mg per metre rolled) computed independently of the accumulator: T = |t|·A,
/// x = T·|γ|/A in N/mm² (A in mm²), W = (K1 x + K2 x²)·A over dissipating elements only.
fn hand_mass_rate(ws: &FastsimWorkspace) -> f64 {
    let (k1, k2) = (4.8044e-3, 7.8071e-5);
    (0..ws.len())
        .filter(|&e| ws.dissipates(e))
        .map(|e| {
            let a_mm2 = ws.area_m2()[e] * 1e6;
            let t_n = ws.tx_pa()[e].hypot(ws.ty_pa()[e]) * ws.area_m2()[e];
            let gamma = ws.slip_x()[e].hypot(ws.slip_y()[e]);
            let x = t_n * gamma / a_mm2;
            (k1 * x + k2 * x * x) * a_mm2
        })
        .sum()
}

/// A hand-computed element (T, γ, A from the map) reproduces the law's value; the only
/// difference is the order of two multiplications, so 1e-13 relative.
#[test]
fn hand_computed_element_reproduces_the_law() {
    let p = s1002();
    let mut ws = FastsimWorkspace::new(20, 20).unwrap();
    solved_patch(&p, 0.0, 1e5, slipping(), &mut ws);
    let law = WearLaw::seed();
    let e = (0..ws.len())
        .filter(|&e| ws.sliding()[e])
        .max_by(|&a, &b| ws.slip(a).total_cmp(&ws.slip(b)))
        .expect("the creepages produce a slip region");
    let a_mm2 = ws.area_m2()[e] * 1e6;
    let t_n = ws.traction_pa(e) * ws.area_m2()[e];
    let x = t_n * ws.slip(e) / a_mm2;
    let w = element_wear(&ws, e, &law, 40.0);
    assert!(
        (w.t_gamma_over_a_n_per_mm2 - x).abs() <= 1e-13 * x,
        "{w:?} vs x = {x}"
    );
    let expect = (4.8044e-3 * x + 7.8071e-5 * x * x) * a_mm2;
    assert!((w.mass_mg_per_m - expect).abs() <= 1e-13 * expect);
    // Adhesion elements contribute nothing.
    let stuck = (0..ws.len()).find(|&e| !ws.dissipates(e)).unwrap();
    assert_eq!(element_wear(&ws, stuck, &law, 40.0), ElementWear::default());
}

/// Mass conservation: Σ W_e·distance = ρ·(Σ depth·ds·2π r) (Pappus per cell) and = the
/// accumulator's mass. The deposition divides by exactly the quantities the check multiplies
/// by, so only rounding over ~1300 cells remains: 1e-9 relative.
fn check_conservation(y: f64, lateral_direction: f64) {
    let p = s1002();
    let mut ws = FastsimWorkspace::new(20, 20).unwrap();
    let (patch, mut place) = solved_patch(&p, y, 6e4, slipping(), &mut ws);
    place.lateral_direction = lateral_direction;
    let mut acc = WearAccumulator::new(&p, 1e-4).unwrap();
    let d = 250.0;
    let w = acc
        .add_patch(&ws, &patch, &place, &WearLaw::seed(), d)
        .unwrap();
    let expect = hand_mass_rate(&ws) * d;
    assert!(expect > 0.0);
    assert!(
        (w.mass_mg - expect).abs() <= 1e-9 * expect,
        "{} vs {expect}",
        w.mass_mg
    );
    assert!((acc.mass_mg() - expect).abs() <= 1e-9 * expect);
    let from_depth = STEEL_DENSITY_MG_PER_MM3 * 1e9 * acc.worn_volume_m3(R0_M);
    assert!(
        (from_depth - expect).abs() <= 1e-9 * expect,
        "y = {y}: depth gives {from_depth} mg, elements {expect} mg"
    );
    assert!(w.sliding_elements > 0 && w.sliding_elements <= ws.len());
}

#[test]
fn tread_contact_conserves_mass() {
    check_conservation(0.0, 1.0);
}

/// Flange contact, δ = 1 rad: the strips lie along the steep face, ds ≈ 1.85·dy.
#[test]
fn flange_contact_conserves_mass() {
    let y = y_at_slope_angle(&s1002(), 1.0, -0.040, -0.028);
    check_conservation(y, 1.0);
    check_conservation(y, -1.0);
}

/// Largest arc cell (m) among the cells that received wear.
fn worn_cell_max(acc: &WearAccumulator) -> f64 {
    (0..acc.depth_m().len())
        .filter(|&k| acc.depth_m()[k] > 0.0)
        .map(|k| acc.cell_length_m()[k])
        .fold(0.0, f64::max)
}

/// Mass-weighted arc centroid of the deposited wear (m) relative to the contact point.
fn centroid_offset(acc: &WearAccumulator, y0: f64) -> f64 {
    let s0 = acc.arc_at_m(y0);
    let (mut m, mut ms) = (0.0, 0.0);
    for k in 0..acc.depth_m().len() {
        let w = acc.depth_m()[k] * acc.cell_length_m()[k] * (R0_M - acc.grid_z_m()[k]);
        m += w;
        ms += w * acc.grid_s_m()[k];
    }
    ms / m - s0
}

/// A patch symmetric about its centre line (pure longitudinal creepage) centred at y0 puts
/// the centroid of its wear at y0: each strip's mass is moved at most half a cell (0.05 mm of
/// arc) to its node, so the bound is half the largest cell. Contact angle ≈ 0 (y = 0 on the
/// tread, δ = 0.034 rad: S1002 has no flat point) and 1 rad (flange face).
#[test]
fn symmetric_patch_wear_is_centred_on_the_contact_point() {
    let p = s1002();
    let creep = Creepages {
        xi: 3e-3,
        eta: 0.0,
        phi_per_m: 0.0,
    };
    for (angle, y0) in [(0.0, 0.0), (1.0, y_at_slope_angle(&p, 1.0, -0.040, -0.028))] {
        let mut ws = FastsimWorkspace::new(20, 20).unwrap();
        let (patch, place) = solved_patch(&p, y0, 6e4, creep, &mut ws);
        let mut acc = WearAccumulator::new(&p, 1e-4).unwrap();
        acc.add_patch(&ws, &patch, &place, &WearLaw::seed(), 1.0)
            .unwrap();
        let half_cell = 0.5 * worn_cell_max(&acc);
        let off = centroid_offset(&acc, y0);
        assert!(
            off.abs() <= half_cell,
            "angle {angle}: centroid off by {off} m"
        );
        let y_centroid = acc.y_at_arc_m(acc.arc_at_m(y0) + off);
        assert!((y_centroid - y0).abs() <= half_cell, "{y_centroid} vs {y0}");
    }
}

/// Exact mass-weighted lateral offset of a patch's wear in the contact plane (m): Σ W_j y_j / Σ W_j.
fn strip_centroid(ws: &FastsimWorkspace) -> f64 {
    let (mut m, mut my) = (0.0, 0.0);
    for e in 0..ws.len() {
        let w = element_wear(ws, e, &WearLaw::seed(), 40.0).mass_mg_per_m;
        m += w;
        my += w * ws.y_m()[e];
    }
    my / m
}

/// With spin the wear is lopsided across the patch. The deposited centroid follows the strips'
/// exact centroid with the sign of lateral_direction (flipping it mirrors the wear about the
/// contact point), within the half-cell bound above; on a 0.02 mm grid the 0.12 mm offset spans
/// several cells, so the check can fail.
#[test]
fn lateral_direction_mirrors_the_wear() {
    let p = s1002();
    let mut ws = FastsimWorkspace::new(20, 20).unwrap();
    let creep = Creepages {
        xi: 1e-3,
        eta: 0.0,
        phi_per_m: 3.0,
    };
    let (patch, place) = solved_patch(&p, 0.0, 1e5, creep, &mut ws);
    let exact = strip_centroid(&ws);
    for dir in [1.0, -1.0] {
        let mut acc = WearAccumulator::new(&p, 2e-5).unwrap();
        let pl = PatchPlacement {
            lateral_direction: dir,
            ..place
        };
        acc.add_patch(&ws, &patch, &pl, &WearLaw::seed(), 1.0)
            .unwrap();
        let half_cell = 0.5 * worn_cell_max(&acc);
        assert!(
            exact.abs() > 4.0 * half_cell,
            "spin should shift the wear: {exact}"
        );
        let off = centroid_offset(&acc, 0.0);
        assert!(
            (off - dir * exact).abs() <= half_cell,
            "dir {dir}: {off} vs {exact}"
        );
    }
}

/// Nearly full adhesion (creepage far below saturation, no cell at the traction bound): the
/// creep force still does work, −Fx·ξ, and steady rolling dissipates it in the slip zone at
/// the trailing edge, which no cell resolves (SPEC §3.3). So the patch wears, and in the law's
/// linear range its mass per metre is K1 × that work: W = Σ(K1·x + K2·x²)·A with Σ x·A = the
/// work (N), and K2·x/K1 < 1e-3 here (x ≈ 0.02 N/mm²). Zero creepage gives exactly nothing.
#[test]
fn nearly_full_adhesion_wears_by_its_creep_force_work() {
    let p = s1002();
    let mut ws = FastsimWorkspace::new(20, 20).unwrap();
    let mut creep = Creepages {
        xi: 1e-5,
        eta: 0.0,
        phi_per_m: 0.0,
    };
    let (patch, place) = solved_patch(&p, 0.0, 1e5, creep, &mut ws);
    assert!(
        ws.sliding().iter().all(|s| !s),
        "precondition: no cell at the bound"
    );
    let mat = crate::contact::Material::default();
    let f = crate::contact::fastsim(&patch, &creep, 0.36, &mat, &mut ws).unwrap();
    let work_n = -f.fx_n * creep.xi;
    let mut acc = WearAccumulator::new(&p, 1e-4).unwrap();
    let w = acc
        .add_patch(&ws, &patch, &place, &WearLaw::seed(), 1.0)
        .unwrap();
    let expect = 4.8044e-3 * work_n;
    assert!(
        (w.mass_mg - expect).abs() < 1e-3 * expect,
        "{} mg vs K1·work {expect} mg",
        w.mass_mg
    );
    assert_eq!(w.sliding_elements, ws.ny(), "one trailing cell per strip");
    creep.xi = 0.0;
    let (patch, place) = solved_patch(&p, 0.0, 1e5, creep, &mut ws);
    let mut acc = WearAccumulator::new(&p, 1e-4).unwrap();
    let w = acc
        .add_patch(&ws, &patch, &place, &WearLaw::seed(), 1e3)
        .unwrap();
    assert_eq!(w, PatchWear::default());
    assert!(acc.depth_m().iter().all(|&d| d == 0.0));
}

/// Tread and flange patches accumulate into one accumulator additively; scale and clear act
/// on everything (exact arithmetic on identical inputs, so 1e-12 relative).
#[test]
fn patches_add_and_scale_linearly() {
    let p = s1002();
    let mut ws = FastsimWorkspace::new(20, 20).unwrap();
    let mut acc = WearAccumulator::new(&p, 1e-4).unwrap();
    let (pt, lt) = solved_patch(&p, 0.0, 8e4, slipping(), &mut ws);
    let a = acc
        .add_patch(&ws, &pt, &lt, &WearLaw::seed(), 10.0)
        .unwrap()
        .mass_mg;
    let yf = y_at_slope_angle(&p, 1.0, -0.040, -0.028);
    let (pf, lf) = solved_patch(&p, yf, 3e4, slipping(), &mut ws);
    let b = acc
        .add_patch(&ws, &pf, &lf, &WearLaw::seed(), 10.0)
        .unwrap()
        .mass_mg;
    assert!((acc.mass_mg() - (a + b)).abs() <= 1e-12 * (a + b));
    let area = acc.worn_area_m2();
    let max = acc.max_depth_m();
    acc.scale(3.0);
    assert!((acc.worn_area_m2() - 3.0 * area).abs() <= 1e-12 * area);
    assert!((acc.max_depth_m() - 3.0 * max).abs() <= 1e-12 * max);
    acc.clear();
    assert_eq!(acc.worn_area_m2(), 0.0);
    assert_eq!(acc.mass_mg(), 0.0);
}

/// Wear must land on the profile: a patch beyond the grid, a stale workspace, or a bad
/// lateral direction are errors, and nothing is accumulated.
#[test]
fn misplaced_patches_are_errors() {
    let p = s1002();
    let mut ws = FastsimWorkspace::new(20, 20).unwrap();
    let (patch, place) = solved_patch(&p, 0.0, 1e5, slipping(), &mut ws);
    let mut acc = WearAccumulator::new(&p, 1e-4).unwrap();
    let law = WearLaw::seed();
    let off = PatchPlacement {
        y_wheel_m: 0.059,
        ..place
    };
    assert!(matches!(
        acc.add_patch(&ws, &patch, &off, &law, 1.0),
        Err(WearError::PatchOutsideProfile { .. })
    ));
    let bigger = HertzPatch {
        a_m: patch.a_m * 1.1,
        ..patch
    };
    assert!(matches!(
        acc.add_patch(&ws, &bigger, &place, &law, 1.0),
        Err(WearError::WorkspaceMismatch { .. })
    ));
    let sideways = PatchPlacement {
        lateral_direction: 0.5,
        ..place
    };
    assert!(acc.add_patch(&ws, &patch, &sideways, &law, 1.0).is_err());
    assert_eq!(acc.mass_mg(), 0.0);
    assert!(acc.depth_m().iter().all(|&d| d == 0.0));
}

/// Rail side: per wheel passage each metre of rail loses W_T (mg/m), so ρ·Σ depth·ds·1 m
/// equals the mass per metre × passages (same rounding argument: 1e-9).
#[test]
fn rail_accumulator_conserves_mass_per_passage() {
    let rail = Profile::uic60();
    let mut ws = FastsimWorkspace::new(20, 20).unwrap();
    let (patch, _) = solved_patch(&s1002(), 0.0, 1e5, slipping(), &mut ws);
    let mut acc = RailWearAccumulator::new(&rail, 1e-4).unwrap();
    let place = RailPlacement {
        y_rail_m: 0.002,
        lateral_direction: -1.0,
    };
    let w = acc
        .add_patch(&ws, &patch, &place, &WearLaw::seed(), 40.0, 1e4)
        .unwrap();
    let expect = hand_mass_rate(&ws) * 1e4;
    assert!((w.mass_mg - expect).abs() <= 1e-9 * expect);
    let from_depth = STEEL_DENSITY_MG_PER_MM3 * 1e9 * acc.worn_area_m2();
    assert!(
        (from_depth - expect).abs() <= 1e-9 * expect,
        "{from_depth} vs {expect}"
    );
}

/// The mass a patch removes per metre must not depend on the grid (issue 18): between 20×20
/// and 80×80 it changes by less than 3 % for CONTACT's eight steady-rolling cases (the patch of
/// `tests/data/contact_exact_steady_rolling.csv`). The linear part of the law integrates the
/// strips' energy balance, itself a midpoint sum of smooth tractions (O(n⁻¹·⁵) at the elliptic
/// edge); the quadratic part depends on how concentrated the slip power is, which the grid
/// resolves — 3 % is the bound. A small slip zone still wears (case 1: ξ = 1e-4).
#[test]
fn patch_mass_loss_converges_with_the_grid() {
    use crate::contact::{Material, PrincipalCurvatures, fastsim, hertz_patch};
    let curv = PrincipalCurvatures::from_geometry(0.46, 0.0, f64::INFINITY, 0.3).unwrap();
    let mat = Material::default();
    let patch = hertz_patch(1e5, &curv, &mat).unwrap();
    let law = WearLaw::seed();
    let cases = [
        (1e-4, 0.0, 0.0),
        (1e-3, 0.0, 0.0),
        (3e-3, 0.0, 0.0),
        (0.0, 1e-3, 0.0),
        (3e-3, 1e-3, 0.0),
        (1e-3, -1e-3, 0.3),
        (0.0, 0.0, 0.5),
        (2e-3, 0.0, 1.0),
    ];
    for (k, (xi, eta, phi)) in cases.into_iter().enumerate() {
        let creep = Creepages::new(xi, eta, phi);
        let mass = |n: usize| {
            let mut ws = FastsimWorkspace::new(n, n).unwrap();
            fastsim(&patch, &creep, 0.36, &mat, &mut ws).unwrap();
            (0..ws.len())
                .map(|e| element_wear(&ws, e, &law, 40.0).mass_mg_per_m)
                .sum::<f64>()
        };
        let (m20, m80) = (mass(20), mass(80));
        let change = (m20 - m80).abs() / m80;
        eprintln!(
            "case {}: {m20:.4e} mg/m at 20×20, {m80:.4e} at 80×80 ({:+.2} %)",
            k + 1,
            100.0 * (m20 / m80 - 1.0)
        );
        assert!(m20 > 0.0 && change < 0.03, "case {}: {m20} vs {m80}", k + 1);
    }
}

/// The patch's frictional work summed with its wear, Σ |t|·|γ|·A over the dissipating
/// elements it visits, equals FASTSIM's own Σ −t·s·A over every element (the strips' energy
/// balance): the local slip is antiparallel to the traction on every dissipating cell, and the
/// adhesion cells the wear skips carry no slip. Pure creepage, combined creepage, strong spin
/// and a near-adhesion case (the work on the trailing cells alone); only summation order
/// differs, so 1e-12 relative.
#[test]
fn wear_sums_the_same_friction_work_as_fastsim() {
    let p = s1002();
    let mut ws = FastsimWorkspace::new(20, 20).unwrap();
    let law = WearLaw::seed();
    for (xi, eta, phi) in [
        (2e-3, 0.0, 0.0),
        (1e-3, -2e-3, 0.1),
        (0.0, 5e-4, 2.0),
        (-3e-5, 1e-5, 0.0),
    ] {
        let creep = Creepages {
            xi,
            eta,
            phi_per_m: phi,
        };
        let (patch, place) = solved_patch(&p, 0.0, 8e4, creep, &mut ws);
        let mut acc = WearAccumulator::new(&p, 1e-4).unwrap();
        let w = acc.add_patch(&ws, &patch, &place, &law, 1.0).unwrap();
        let expect = ws.friction_work_n();
        assert!(expect > 0.0, "{creep:?}");
        assert!(
            (w.friction_work_n - expect).abs() <= 1e-12 * expect,
            "{creep:?}: {} vs {expect}",
            w.friction_work_n
        );
    }
}
