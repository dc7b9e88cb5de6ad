use super::*;
use crate::contact::FastsimWorkspace;
use crate::wear::WearLaw;
use crate::wear::testkit::{R0_M, slipping, solved_patch, y_at_slope_angle};

fn none() -> UpdateOptions {
    UpdateOptions {
        smoothing: Smoothing::None,
        ..Default::default()
    }
}

fn uniform_acc(p: &Profile, depth_m: f64) -> WearAccumulator {
    let mut acc = WearAccumulator::new(p, 1e-4).unwrap();
    let d = vec![depth_m; acc.depth_m().len()];
    acc.add_depth_m(&d, R0_M).unwrap();
    acc
}

/// A uniform 0.1 mm normal layer off S1002: on the tread the surface rises by d/cos δ at the
/// same y (a parallel curve; curvature adds O(d²κ) ≈ 3e-8 m with κ ≈ 3 1/m, hence 1e-7 m),
/// i.e. by 0.1 mm where the tread is flattest and the rolling radius r0 − z falls by as much.
/// The vertical-only removal would differ by d(1/cos δ − 1) ≈ 5.6e-8 m at y = 0, so the
/// profile-normal check is made where the slope is largest (1:15 cone, y = 45 mm: 2.2e-7 m).
/// Both raw and with the default Gaussian smoothing (the layer is uniform away from the ends).
#[test]
fn uniform_layer_lowers_the_tread_by_its_thickness() {
    let p = Profile::s1002();
    let d = 1e-4;
    let acc = uniform_acc(&p, d);
    for opts in [none(), UpdateOptions::default()] {
        let (worn, stats) = update_profile(&p, &acc, &opts).unwrap();
        for y in [-0.02, -0.01, 0.0, 0.015, 0.03, 0.045, 0.05] {
            let s = p.eval(y).slope;
            let rise = worn.z_at(y) - p.z_at(y);
            let expect = d * (1.0 + s * s).sqrt();
            assert!(
                (rise - expect).abs() < 1e-7,
                "{opts:?} y = {y}: {rise} vs {expect}"
            );
        }
        // Flattest tread point (slope 0.0089): rolling radius −0.1 mm to 1e-7 m.
        let y = 0.015;
        let dr = (R0_M - worn.z_at(y)) - (R0_M - p.z_at(y));
        assert!((dr + d).abs() < 1e-7, "{dr}");
        assert!(worn.y().windows(2).all(|w| w[1] > w[0]));
        assert!((stats.max_depth_m - d).abs() < 1e-3 * d || opts.smoothing != Smoothing::None);
        // Sh grows by the tread's vertical rise minus the tip's (both ≈ d): unchanged to 1e-3 mm.
        let g0 = p.wheel_gauge().unwrap();
        assert!((stats.gauge.flange_height_mm - g0.flange_height_mm).abs() < 2e-3);
    }
    // The 1:15 cone: normal removal rises by d·√(1 + 1/225) = d + 2.2e-7 m, resolved at 1e-8.
    let (worn, _) = update_profile(&p, &acc, &none()).unwrap();
    let rise = worn.z_at(0.045) - p.z_at(0.045);
    assert!((rise - d).abs() > 1.5e-7 && (rise - d * (1.0 + 1.0 / 225.0_f64).sqrt()).abs() < 3e-8);
}

/// Flange-face wear (a Gaussian band at the Sd point, δ ≈ 1.2 rad) thins the flange: at fixed z
/// the face moves by d/sin δ toward the flange back, so Sd falls by that (±10 %: the band's
/// depth varies over the face's 0.2 mm lateral shift and the gauge bisection is finer), while
/// Sh moves < 2e-3 mm (the band is 4σ from the tip).
#[test]
fn flange_face_wear_reduces_flange_thickness() {
    let p = Profile::s1002();
    let g0 = p.wheel_gauge().unwrap();
    let y_sd = p.y_range().0 + g0.flange_thickness_mm * 1e-3;
    let mut acc = WearAccumulator::new(&p, 1e-4).unwrap();
    let d0 = 2e-4;
    let band: Vec<f64> = acc
        .grid_y_m()
        .iter()
        .map(|&y| d0 * (-((y - y_sd) / 3e-3).powi(2) / 2.0).exp())
        .collect();
    acc.add_depth_m(&band, R0_M).unwrap();
    let (worn, stats) = update_profile(&p, &acc, &none()).unwrap();
    let delta = p.eval(y_sd).slope.atan();
    let expect = d0 / delta.sin() * 1e3;
    let drop = g0.flange_thickness_mm - stats.gauge.flange_thickness_mm;
    assert!(
        (drop - expect).abs() < 0.1 * expect,
        "Sd drop {drop} mm vs {expect} mm"
    );
    assert!((stats.gauge.flange_height_mm - g0.flange_height_mm).abs() < 2e-3);
    assert_eq!(worn.wheel_gauge().unwrap(), stats.gauge);
}

/// The same through the physics: a flange contact (δ = 1 rad) worn over a distance and
/// multiplied; Sd decreases and the profile stays valid.
#[test]
fn flange_contact_wear_reduces_sd() {
    let p = Profile::s1002();
    let y = y_at_slope_angle(&p, 1.0, -0.040, -0.028);
    let mut ws = FastsimWorkspace::new(20, 20).unwrap();
    let (patch, place) = solved_patch(&p, y, 4e4, slipping(), &mut ws);
    let mut acc = WearAccumulator::new(&p, 1e-4).unwrap();
    acc.add_patch(&ws, &patch, &place, &WearLaw::seed(), 1e4)
        .unwrap();
    let opts = UpdateOptions {
        multiplier: 5e-5 / acc.max_depth_m(),
        ..Default::default()
    };
    let (_, stats) = update_profile(&p, &acc, &opts).unwrap();
    let g0 = p.wheel_gauge().unwrap();
    assert!(
        stats.gauge.flange_thickness_mm < g0.flange_thickness_mm - 1e-3,
        "{stats:?}"
    );
}

/// Smoothing conserves the worn area Σ d·ds (the scatter weights of every source node sum to
/// one; rounding only, the brief asks 1e-6, it holds to 1e-12) for a real patch and both
/// kernels, and spreads a narrow band (its peak falls).
#[test]
fn smoothing_conserves_worn_area() {
    let p = Profile::s1002();
    let mut ws = FastsimWorkspace::new(20, 20).unwrap();
    let mut acc = WearAccumulator::new(&p, 1e-4).unwrap();
    let (pt, lt) = solved_patch(&p, 0.0, 1e5, slipping(), &mut ws);
    acc.add_patch(&ws, &pt, &lt, &WearLaw::seed(), 1e3).unwrap();
    let yf = y_at_slope_angle(&p, 1.0, -0.040, -0.028);
    let (pf, lf) = solved_patch(&p, yf, 3e4, slipping(), &mut ws);
    acc.add_patch(&ws, &pf, &lf, &WearLaw::seed(), 1e3).unwrap();
    let area = acc.worn_area_m2();
    for sm in [
        Smoothing::Gaussian { sigma_m: 1e-3 },
        Smoothing::Gaussian { sigma_m: 3e-3 },
        Smoothing::MovingAverage { width_m: 4e-3 },
    ] {
        let mut out = vec![0.0; acc.depth_m().len()];
        smooth_depth(
            acc.grid_s_m(),
            acc.cell_length_m(),
            acc.depth_m(),
            2.0,
            sm,
            &mut out,
        )
        .unwrap();
        let a: f64 = out
            .iter()
            .zip(acc.cell_length_m())
            .map(|(d, s)| d * s)
            .sum();
        assert!(
            (a - 2.0 * area).abs() < 1e-12 * area,
            "{sm:?}: {a} vs {}",
            2.0 * area
        );
        let peak = out.iter().fold(0.0, |m: f64, &v| m.max(v));
        assert!(peak < 2.0 * acc.max_depth_m(), "{sm:?}");
    }
}

/// A deep spike at one node of the steep flange face folds the displaced polyline (the node
/// moves 2 mm·sin δ sideways past its neighbours): the update trims the swallowtail. The worn
/// profile is valid, never below the new one (wear only removes: z_worn ≥ z_new to rounding),
/// and no point of it lies farther from the new profile than the 2 mm layer (distance to the
/// old polyline on its 0.1 mm nodes; 1e-5 m covers the chord error of that polyline). Away from
/// the spike (|Δy| > 3 mm) the profile is untouched to rounding. A NaN multiplier is an error.
#[test]
fn folding_removal_is_trimmed_to_the_eroded_surface() {
    let p = Profile::s1002();
    let mut acc = WearAccumulator::new(&p, 1e-4).unwrap();
    let mut d = vec![0.0; acc.depth_m().len()];
    let k = acc.grid_y_m().iter().position(|&y| y >= -0.045).unwrap();
    let (y_spike, layer) = (acc.grid_y_m()[k], 2e-3);
    d[k] = layer;
    acc.add_depth_m(&d, R0_M).unwrap();
    let (worn, _) = update_profile(&p, &acc, &none()).unwrap();
    let nodes: Vec<(f64, f64)> = p.y().iter().copied().zip(p.z().iter().copied()).collect();
    let mut moved = 0.0f64;
    for (&y, &z) in worn.y().iter().zip(worn.z()) {
        let z_new = p.z_at(y);
        assert!(z >= z_new - 1e-12, "below the new profile at y = {y}");
        let dist = nodes
            .iter()
            .map(|&(yn, zn)| ((yn - y).powi(2) + (zn - z).powi(2)).sqrt())
            .fold(f64::INFINITY, f64::min);
        assert!(
            dist <= layer + 1e-5,
            "{dist} m from the new profile at y = {y}"
        );
        if (y - y_spike).abs() > 3e-3 {
            assert!(
                (z - z_new).abs() < 1e-12,
                "changed far from the spike at y = {y}"
            );
        }
        moved = moved.max(z - z_new);
    }
    assert!(moved > 1e-4, "the spike removed nothing: {moved}");
    let bad = UpdateOptions {
        multiplier: f64::NAN,
        ..none()
    };
    assert!(update_profile(&p, &acc, &bad).is_err());
}

/// Rail: material lies below the line, so a uniform layer lowers the crown by d. At u = 0 the
/// slope is zero and the node moves straight down by d; the re-grid hits that node exactly, so
/// only rounding remains (1e-9 m).
#[test]
fn rail_layer_lowers_the_crown() {
    let rail = Profile::uic60();
    let mut acc = RailWearAccumulator::new(&rail, 1e-4).unwrap();
    let d = vec![1e-4; acc.depth_m().len()];
    acc.add_depth_m(&d).unwrap();
    let (worn, stats) = update_rail_profile(&rail, &acc, &none()).unwrap();
    assert!((worn.z_at(0.0) - rail.z_at(0.0) + 1e-4).abs() < 1e-9);
    assert!((stats.max_depth_m - 1e-4).abs() < 1e-15);
}

/// The Gaussian's width is what it says: a single-node spike on the tread (ds ≈ dy = 0.1 mm)
/// spreads to arc variance σ² = 1 mm². Each discrete box pass over the 2σ/ds + 1 = 21 nodes
/// within ±σ has variance (21² − 1)/12·ds² = 0.367 mm², three passes 1.10 mm²: 15 % bounds it.
#[test]
fn gaussian_smoothing_has_the_stated_variance() {
    let p = Profile::s1002();
    let acc = WearAccumulator::new(&p, 1e-4).unwrap();
    let k = acc.grid_y_m().iter().position(|&y| y >= 0.01).unwrap();
    let mut d = vec![0.0; acc.depth_m().len()];
    d[k] = 1e-5;
    let mut out = vec![0.0; d.len()];
    let s = acc.grid_s_m();
    let ds = acc.cell_length_m();
    smooth_depth(
        s,
        ds,
        &d,
        1.0,
        Smoothing::Gaussian { sigma_m: 1e-3 },
        &mut out,
    )
    .unwrap();
    let m: f64 = (0..d.len()).map(|j| out[j] * ds[j]).sum();
    let var: f64 = (0..d.len())
        .map(|j| out[j] * ds[j] * (s[j] - s[k]).powi(2))
        .sum::<f64>()
        / m;
    assert!((var - 1e-6).abs() < 0.15e-6, "variance {var} m²");
}

/// The update is consistent: removing a worn layer (1 mm peaks on the tread, the flange root
/// and the flank, default smoothing) in n thin updates converges as n grows — the profile after
/// 64 and after 256 updates differs by less than 5 µm anywhere, and the worn area by < 0.1 %
/// (their largest distance from the single update, on the steep flank at y = −38 mm, is 232,
/// 237 and 239 µm after 16, 64 and 256 updates: a thick layer removed along the old normals
/// is the first-order error, and it converges). So a
/// closed loop's dependence on its update step comes from the wear–dynamics feedback, not from
/// the update's mechanics (no per-update smoothing or re-gridding drift).
#[test]
fn thin_updates_converge_to_one_removal() {
    let p0 = Profile::s1002();
    let layer = |acc: &WearAccumulator, total_m: f64| -> Vec<f64> {
        acc.grid_y_m()
            .iter()
            .map(|&y| {
                let g = |c: f64, s: f64| (-(y - c) * (y - c) / (2.0 * s * s)).exp();
                total_m * (g(0.0, 8e-3) + g(-0.030, 3e-3) + 0.7 * g(-0.036, 2e-3))
            })
            .collect()
    };
    let worn = |n: usize| -> Profile {
        let mut p = p0.clone();
        for _ in 0..n {
            let mut acc = WearAccumulator::new(&p, 1e-4).unwrap();
            let d = layer(&acc, 1e-3 / n as f64);
            acc.add_depth_m(&d, R0_M).unwrap();
            p = update_profile(&p, &acc, &UpdateOptions::default())
                .unwrap()
                .0;
        }
        p
    };
    let ys: Vec<f64> = (-400..=500).map(|k| k as f64 * 1e-4).collect();
    let gap = |a: &Profile, b: &Profile| {
        ys.iter()
            .map(|&y| (a.z_at(y) - b.z_at(y)).abs())
            .fold(0.0, f64::max)
    };
    let area = |p: &Profile| {
        ys.iter()
            .map(|&y| (p.z_at(y) - p0.z_at(y)) * 1e-4)
            .sum::<f64>()
    };
    let (one, fine, finer) = (worn(1), worn(64), worn(256));
    assert!(gap(&fine, &finer) < 5e-6, "{}", gap(&fine, &finer));
    assert!((area(&fine) / area(&finer) - 1.0).abs() < 1e-3);
    assert!(
        gap(&one, &finer) > 1e-4,
        "a single thick update differs on the flank"
    );
}
