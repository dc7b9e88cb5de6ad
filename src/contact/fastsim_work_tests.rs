//! The work identity of steady rolling (SPEC §3.3) and CONTACT's exact theory as independent
//! references for FASTSIM's slip work.

use super::tests::tread_patch;
use super::*;

const MU: f64 = 0.36;

struct Solved {
    forces: Forces,
    slip_area: f64,
    friction_work_n: f64,
    creep_work_n: f64,
}

fn solve(patch: &HertzPatch, cr: Creepages, n: usize) -> Solved {
    let mut ws = FastsimWorkspace::new(n, n).unwrap();
    let f = fastsim(patch, &cr, MU, &Material::default(), &mut ws).unwrap();
    Solved {
        forces: f,
        slip_area: ws.slip_area_fraction(),
        friction_work_n: ws.friction_work_n(),
        creep_work_n: -(f.fx_n * cr.xi + f.fy_n * cr.eta + f.mz_nm * cr.phi_per_m),
    }
}

/// The creepage set of the issue, scaled to the patch so that each is meant: pure ξ, η, φ,
/// combined with and without spin, near saturation (|F| > 0.9 μN), each from a small to a large
/// slip zone. `c_m` is √(ab): spin is given as c·φ, comparable to ξ and η.
fn creepage_set(c_m: f64) -> Vec<Creepages> {
    let mut out = Vec::new();
    for s in [2e-4, 1e-3, 3e-3, 1e-2] {
        out.push(Creepages::new(s, 0.0, 0.0));
        out.push(Creepages::new(0.0, s, 0.0));
        out.push(Creepages::new(0.0, 0.0, s / c_m));
        out.push(Creepages::new(s, s / 3.0, 0.0));
        out.push(Creepages::new(s, -s, 0.3 * s / c_m));
        out.push(Creepages::new(0.7 * s, 0.0, 0.5 * s / c_m));
    }
    out
}

/// Work identity: Σ|t||s|A = −(Fx ξ + Fy η + Mz φ). The two sides are computed independently —
/// the right from the summed forces, the left from the slips the strips assign — and agree
/// only if the rigid slip (ξ − φy, η + φx), the moment's lever arms and the slips' scaling are
/// consistent. The balance is exact on the grid apart from strips whose balance is negative
/// under strong spin (clamped to zero), so the 3 % (20×20, slip area ≥ 10 %) and 1 %
/// (100×100) hold with a wide margin; a small slip zone must stay within 15 % and never give zero
/// work while the creep forces do work. a/b spans 0.2 to 5.
#[test]
fn friction_work_equals_creep_force_work() {
    let mut worst = [0.0_f64; 3];
    let mut cases = 0;
    for ratio in [0.2_f64, 0.5, 1.0, 2.0, 5.0] {
        let (a, b) = (6e-3 * ratio.sqrt(), 6e-3 / ratio.sqrt());
        let patch = HertzPatch::on_ellipse(a, b, 1e5);
        for cr in creepage_set(patch.c_m()) {
            for (n, k) in [(20, 0), (100, 1)] {
                let s = solve(&patch, cr, n);
                assert!(s.creep_work_n > 0.0, "{cr:?}: {}", s.creep_work_n);
                assert!(
                    s.friction_work_n > 0.0,
                    "zero wear at {cr:?}, a/b {ratio}, {n}"
                );
                let err = (s.friction_work_n - s.creep_work_n).abs() / s.creep_work_n;
                let (slot, tol) = match (k, s.slip_area >= 0.1) {
                    (0, true) => (0, 0.03),
                    (0, false) => (2, 0.15),
                    _ => (1, 0.01),
                };
                worst[slot] = worst[slot].max(err);
                assert!(
                    err < tol,
                    "a/b {ratio}, {cr:?}, {n}×{n}: slip work {} vs creep work {} (slip area {})",
                    s.friction_work_n,
                    s.creep_work_n,
                    s.slip_area
                );
                cases += 1;
            }
        }
    }
    eprintln!(
        "{cases} cases; worst |slip work/creep work − 1|: 20×20 {:.2e}, 100×100 {:.2e}, small slip zone {:.2e}",
        worst[0], worst[1], worst[2]
    );
}

/// Near saturation the slip work tends to μN·|w| (every cell slides at the rigid slip) and the
/// identity still holds: |F| > 0.9 μN here.
#[test]
fn friction_work_near_saturation_is_the_sliding_work() {
    let patch = tread_patch();
    let cr = Creepages::new(0.02, 0.01, 0.0);
    let s = solve(&patch, cr, 20);
    let f = s.forces.fx_n.hypot(s.forces.fy_n);
    assert!(f > 0.9 * MU * 1e5, "{f}");
    let err = (s.friction_work_n - s.creep_work_n).abs() / s.creep_work_n;
    assert!(err < 0.03, "{} vs {}", s.friction_work_n, s.creep_work_n);
    // Upper bound: no more than μN times the rigid slip's magnitude.
    assert!(s.friction_work_n <= MU * 1e5 * cr.xi.hypot(cr.eta) * (1.0 + 1e-9));
}

struct Reference {
    case: usize,
    model: String,
    grid: String,
    creep: Creepages,
    fx_n: f64,
    fy_n: f64,
    mz_nm: f64,
    slip_area: f64,
    friction_work_n: f64,
    creep_work_n: f64,
}

fn references() -> Vec<Reference> {
    let text = include_str!("../../tests/data/contact_exact_steady_rolling.csv");
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            let v = |i: usize| c[i].parse::<f64>().unwrap();
            Reference {
                case: c[0].parse().unwrap(),
                creep: Creepages::new(v(1), v(2), v(3)),
                model: c[4].to_string(),
                grid: c[5].to_string(),
                fx_n: v(6),
                fy_n: v(7),
                mz_nm: v(8),
                slip_area: v(9),
                friction_work_n: v(10),
                creep_work_n: v(11),
            }
        })
        .collect()
}

/// Beside CONTACT (`tests/data/contact_exact_steady_rolling.csv`, from
/// `shared/reference/contact_exact/`): eight steady-rolling cases on one Hertzian patch.
/// - The forces against CONTACT's own FASTSIM (three flexibilities, 200×200): the same theory,
///   so they agree to the grids' difference — within 1 % of |F| at our 100×100.
/// - The forces against the exact theory (100×100): FASTSIM's known error, a few per cent
///   without spin and up to ~10 % with it (Kalker 1990; Vollebregt's comparisons) — 12 % of
///   |F| bounds all eight.
/// - The slip work at 20×20 against the exact theory's creep-force work (the limit its own
///   friction work converges to from below as the slip zone is resolved): FASTSIM's force
///   error carries into the work, so the same 12 % (case 1, a 2 % slip zone: the exact 100×100
///   dissipation is still half its limit, and ours is not zero).
#[test]
fn slip_work_and_forces_beside_contacts_exact_theory() {
    let patch = tread_patch();
    let refs = references();
    assert_eq!(refs.len(), 24);
    eprintln!(
        "case | exact F (N) | ours F, 100² | exact work (lim) | ours work 20² / 100² | CONTACT FASTSIM work"
    );
    for r in refs
        .iter()
        .filter(|r| r.model.starts_with("exact") && r.grid == "100x100")
    {
        let fast = refs
            .iter()
            .find(|q| q.case == r.case && q.model.starts_with("fastsim"))
            .unwrap();
        let s20 = solve(&patch, r.creep, 20);
        let s100 = solve(&patch, r.creep, 100);
        let f = &s100.forces;
        let mag = |x: f64, y: f64| x.hypot(y);
        let ref_f = mag(r.fx_n, r.fy_n);
        let d_fast = mag(f.fx_n - fast.fx_n, f.fy_n - fast.fy_n) / mag(fast.fx_n, fast.fy_n);
        let d_exact = mag(f.fx_n - r.fx_n, f.fy_n - r.fy_n) / ref_f;
        let w_err = (s20.friction_work_n - r.creep_work_n).abs() / r.creep_work_n;
        eprintln!(
            "{} | {:.0} | {:.0} (vs CONTACT FASTSIM {:+.2} %, vs exact {:+.2} %) | {:.3} ({:.3}) | {:.3} / {:.3} ({:+.1} %) | {:.3}; Mz {:.2} vs {:.2} N·m; slip area {:.3} vs {:.3}",
            r.case,
            ref_f,
            mag(f.fx_n, f.fy_n),
            100.0 * d_fast,
            100.0 * d_exact,
            r.friction_work_n,
            r.creep_work_n,
            s20.friction_work_n,
            s100.friction_work_n,
            100.0 * w_err,
            fast.friction_work_n,
            f.mz_nm,
            r.mz_nm,
            s100.slip_area,
            r.slip_area,
        );
        assert!(d_fast < 0.01, "case {}: {d_fast}", r.case);
        assert!(d_exact < 0.12, "case {}: {d_exact}", r.case);
        assert!(w_err < 0.12, "case {}: {w_err}", r.case);
    }
}
