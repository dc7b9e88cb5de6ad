use super::*;
use crate::contact::{Material, PrincipalCurvatures, contact_patch};
use crate::geometry::{GeometryTable, RailPair, TableOptions, WheelsetProfiles};

fn table(incl: f64, mat: &Material) -> (ElasticTable, GeometryTable) {
    let rails = RailPair::uic60(incl.atan(), 1.435).unwrap();
    let w = WheelsetProfiles::s1002();
    let o = TableOptions::default();
    (
        ElasticTable::build(&w, &rails, &o, mat).unwrap(),
        GeometryTable::build(&w, &rails, &o).unwrap(),
    )
}

fn loads(t: &ElasticTable, y: f64, z: f64, th: f64) -> [f64; 2] {
    let pose = RelativePose {
        y_m: y,
        z_m: z,
        roll_rad: th,
        ..Default::default()
    };
    std::array::from_fn(|side| {
        let (pp, n) = place(t, side, &pose).unwrap();
        pp[..n].iter().map(|p| p.normal_n()).sum()
    })
}

/// Centred on new profiles, each wheel carries half the load through one patch whose approach is
/// Hertz's for that load and the point's curvatures (`contact_patch` directly, independent of the
/// table's scaling): δ = −g cos γ within 1e-6 relative (the pose is solved to 1e-9 of the load;
/// δ ∝ N^{2/3}). Roll is zero by symmetry.
#[test]
fn centred_wheelset_sinks_by_the_hertz_approach() {
    let mat = Material::default();
    // 1:20: a single tread point at the centre (on 1:40 S1002 touches at two points 11 mm apart
    // within 8 µm, and both carry load).
    let (t, rigid) = table(1.0 / 20.0, &mat);
    let load = 2.0 * 100e3;
    let (z, th) = static_pose(&t, 0.0, load, None).unwrap();
    assert!(th.abs() < 1e-9, "roll {th}");
    let p = rigid.lookup(0.0).left.points[0];
    let curv = PrincipalCurvatures::from_geometry(
        p.rolling_radius_m,
        p.contact_angle_rad,
        p.wheel_transverse_radius_m,
        p.rail_transverse_radius_m,
    )
    .unwrap();
    let hertz = contact_patch(100e3 / p.contact_angle_rad.cos(), &curv, &mat, None).unwrap();
    let pose = RelativePose {
        y_m: 0.0,
        z_m: z,
        roll_rad: th,
        ..Default::default()
    };
    let (pp, n) = place(&t, 0, &pose).unwrap();
    let loaded: Vec<_> = pp[..n].iter().filter(|p| p.normal_n() > 0.0).collect();
    assert_eq!(loaded.len(), 1);
    let d = loaded[0].approach_m();
    let rel = (d - hertz.patch.approach_m).abs() / hertz.patch.approach_m;
    assert!(
        rel < 1e-6,
        "approach {d} vs Hertz {}",
        hertz.patch.approach_m
    );
}

/// Mirror symmetry of the new profiles: at −Y the static pose is the mirror of +Y's (same height,
/// opposite roll) and the wheel loads swap, to the pose's convergence (1e-9 of the load) and the
/// rail placement's rounding.
#[test]
fn mirrored_displacement_mirrors_the_loads() {
    let (t, _) = table(1.0 / 40.0, &Material::default());
    let load = 2.0 * 100e3;
    for y in [1e-3, 4.5e-3, 6.3e-3, 8e-3] {
        let (za, ta) = static_pose(&t, y, load, None).unwrap();
        let (zb, tb) = static_pose(&t, -y, load, None).unwrap();
        assert!(
            (za - zb).abs() < 1e-9 && (ta + tb).abs() < 1e-8,
            "Y {y}: {za} {zb} {ta} {tb}"
        );
        let (la, lb) = (loads(&t, y, za, ta), loads(&t, -y, zb, tb));
        assert!((la[0] - lb[1]).abs() < 1e-5 * load && (la[1] - lb[0]).abs() < 1e-5 * load);
    }
}

/// A very stiff contact (E × 10⁶: approach × 10⁻⁴) is the rigid one: the static pose tends to the
/// rigid table's z and roll. The bound: the approach under 100 kN falls to ≈ 20 nm, and the
/// elastic placement carries its own ≤ 3 µm second-order error (`geometry::minima`), which a roll
/// difference turns into ≤ 3 µm / 0.75 m = 4 µrad.
#[test]
fn stiff_contact_tends_to_the_rigid_pose() {
    let stiff = Material {
        youngs_modulus_pa: 210e9 * 1e6,
        ..Material::default()
    };
    let (t, rigid) = table(1.0 / 40.0, &stiff);
    for y in [0.0, 2e-3, 5e-3, 7e-3, -3e-3] {
        let (z, th) = static_pose(&t, y, 2.0 * 100e3, None).unwrap();
        let r = rigid.lookup(y);
        assert!(
            (z + t.z_ref_m - r.z_m).abs() < 5e-6,
            "Y {y}: z {} vs {}",
            z + t.z_ref_m,
            r.z_m
        );
        assert!(
            (th - r.roll_rad).abs() < 1e-5,
            "Y {y}: roll {th} vs {}",
            r.roll_rad
        );
    }
}

/// The loads are continuous in the pose across the flange contact (Y 5–8 mm, where the rigid
/// table hands the load from tread to flange within one 0.05 mm row): along the path of the
/// rigid pose sunk by 50 µm (continuous in Y), the largest change of a wheel load between
/// neighbouring points of a sweep halves when the sweep's step halves (a Lipschitz function),
/// where a jump would keep it. Ratio bound 0.6 for the ideal 0.5, allowing the curvature of the
/// load curve over 0.5 µm. (The quasi-static pose under fixed wheel loads is not this path: it can
/// fold in deep flange contact, where two poses carry the same loads; see `static_pose`.)
#[test]
fn flange_contact_takes_its_load_continuously() {
    let (t, rigid) = table(1.0 / 40.0, &Material::default());
    let worst_step = |step: f64| {
        let mut prev: Option<[f64; 2]> = None;
        let mut worst: f64 = 0.0;
        let n = (3e-3 / step).round() as usize;
        for i in 0..=n {
            let y = 5.0e-3 + i as f64 * step;
            let r = rigid.lookup(y);
            let l = loads(&t, y, r.z_m - t.z_ref_m - 5e-5, r.roll_rad);
            if let Some(p) = prev {
                worst = worst.max((l[0] - p[0]).abs()).max((l[1] - p[1]).abs());
            }
            prev = Some(l);
        }
        worst
    };
    let (coarse, fine) = (worst_step(0.5e-6), worst_step(0.25e-6));
    assert!(
        fine < 0.6 * coarse,
        "largest step {fine} N at 0.25 µm, {coarse} N at 0.5 µm"
    );
}

/// Mirror symmetry of the whole wheel–rail force, not only the normal loads: a pose and motion
/// reflected (Y, θ, Ẏ, θ̇, yaw, yaw rate, curvature → their negatives) gives the left wheel's
/// forces on the right wheel, reflected (lateral force, roll and yaw moments change sign). The
/// FASTSIM creep table is read at mirrored creepages (η and φ change sign), which it treats
/// alike to rounding.
#[test]
fn mirrored_motion_mirrors_the_wheel_forces() {
    use crate::contact::TangentialModel;
    use crate::wheel_rail::kinematics::WheelsetMotion;
    let mat = Material::default();
    let (t, _) = table(1.0 / 40.0, &mat);
    let cm = ContactModel::new(mat, 0.36, TangentialModel::Fastsim, [10, 10]).unwrap();
    let mut scratch = ContactScratch::new(10, 10).unwrap();
    for (y, th) in [(1e-3, 1e-4), (4e-3, 2e-3), (6.5e-3, 9e-3)] {
        let (z, th0) = static_pose(&t, y, 2.0 * 100e3, None).unwrap();
        let solve = |s: f64, scratch: &mut ContactScratch| {
            let pose = RelativePose {
                y_m: s * y,
                z_m: z - 1e-6,
                roll_rad: s * (th0 + th * 1e-2),
                y_rate_mps: s * 0.02,
                z_rate_mps: 1e-3,
                roll_rate_rad_s: s * 0.01,
            };
            let motion = WheelsetMotion {
                speed_mps: 30.0,
                y_m: s * y,
                y_rate_mps: s * 0.02,
                z_rate_mps: 1e-3,
                yaw_rad: s * 2e-3,
                yaw_rate_rad_s: s * 0.01,
                roll_rate_rad_s: s * 0.01,
                spin_rad_s: 30.0 / 0.46 * (1.0 + 1e-3),
                curvature_1_per_m: s / 1000.0,
            };
            let mut out = [WheelResult::empty(); 2];
            solve_wheelset_elastic(&t, &pose, &motion, &cm, scratch, &mut out).unwrap();
            out
        };
        let a = solve(1.0, &mut scratch);
        let b = solve(-1.0, &mut scratch);
        for (wa, wb) in [(&a[0], &b[1]), (&a[1], &b[0])] {
            let scale = wa.force_n[2].abs().max(1.0);
            let f = [
                wa.force_n[0] - wb.force_n[0],
                wa.force_n[1] + wb.force_n[1],
                wa.force_n[2] - wb.force_n[2],
                wa.moment_nm[0] + wb.moment_nm[0],
                wa.moment_nm[2] + wb.moment_nm[2],
            ];
            assert!(
                f.iter().all(|d| d.abs() < 1e-6 * scale),
                "Y {y}: differences {f:?} (load {scale})"
            );
        }
    }
}
