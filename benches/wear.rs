//! Wear hot paths: one solved 20×20 patch → wheel profile accumulation (target < 10 µs), one
//! sample's point as the closed loop wears it (a new patch: grid, FASTSIM, wear), and one
//! profile update with the default Gaussian smoothing and re-grid (target < 1 ms).
//! `cargo bench --bench wear`.

use criterion::{Criterion, black_box, criterion_group, criterion_main};
use std::time::Duration;
use wheelwear::contact::{
    Creepages, FastsimWorkspace, Material, PrincipalCurvatures, fastsim, hertz_patch,
};
use wheelwear::profile::Profile;
use wheelwear::wear::{
    PatchPlacement, Smoothing, UpdateOptions, WearAccumulator, WearLaw, smooth_depth,
    update_profile,
};

fn benches(c: &mut Criterion) {
    let mat = Material::default();
    let wheel = Profile::s1002();
    let curv = PrincipalCurvatures::from_geometry(0.46, 0.034, 0.32, 0.3).unwrap();
    let patch = hertz_patch(1e5, &curv, &mat).unwrap();
    let creep = Creepages {
        xi: 2e-3,
        eta: -1e-3,
        phi_per_m: 0.8,
    };
    let mut ws = FastsimWorkspace::new(20, 20).unwrap();
    fastsim(&patch, &creep, 0.36, &mat, &mut ws).unwrap();
    let place = PatchPlacement {
        y_wheel_m: 0.0,
        profile_slope_angle_rad: 0.034,
        rolling_radius_m: 0.46,
        lateral_direction: 1.0,
    };
    let law = WearLaw::seed();
    let mut acc = WearAccumulator::new(&wheel, 1e-4).unwrap();
    let mut g = c.benchmark_group("wear");
    g.measurement_time(Duration::from_secs(2)).sample_size(20);
    g.bench_function("add_patch_20x20", |b| {
        b.iter(|| {
            acc.add_patch(black_box(&ws), &patch, black_box(&place), &law, 1.0)
                .unwrap()
        })
    });
    // The wear stage as the closed loop runs it: every sample brings a new patch (its grid is
    // rebuilt), FASTSIM solves it and its wear is deposited. Two patches alternate.
    // The wear stage's workspace stretches the unit grid (`FastsimWorkspace::stretched`).
    let other = hertz_patch(7e4, &curv, &mat).unwrap();
    let mut flip = false;
    let mut stretched = FastsimWorkspace::stretched(20, 20).unwrap();
    g.bench_function("sample_point_fastsim_and_wear_20x20", |b| {
        b.iter(|| {
            flip = !flip;
            let p = if flip { &patch } else { &other };
            fastsim(black_box(p), black_box(&creep), 0.36, &mat, &mut stretched).unwrap();
            acc.add_patch(&stretched, p, black_box(&place), &law, 1.0)
                .unwrap()
        })
    });
    fastsim(&patch, &creep, 0.36, &mat, &mut ws).unwrap();
    acc.clear();
    acc.add_patch(&ws, &patch, &place, &law, 1e6).unwrap();
    let opts = UpdateOptions::default();
    let mut out = vec![0.0; acc.depth_m().len()];
    g.bench_function("smooth_gaussian_1mm", |b| {
        b.iter(|| {
            smooth_depth(
                acc.grid_s_m(),
                acc.cell_length_m(),
                black_box(acc.depth_m()),
                1.0,
                Smoothing::default(),
                &mut out,
            )
            .unwrap()
        })
    });
    g.bench_function("update_profile", |b| {
        b.iter(|| update_profile(black_box(&wheel), &acc, &opts).unwrap())
    });
    // A uniform layer everywhere: the smoothing's worst case (every node is a source).
    let mut full = WearAccumulator::new(&wheel, 1e-4).unwrap();
    let layer = vec![1e-5; full.depth_m().len()];
    full.add_depth_m(&layer, 0.46).unwrap();
    g.bench_function("update_profile_uniform_layer", |b| {
        b.iter(|| update_profile(black_box(&wheel), &full, &opts).unwrap())
    });
    g.bench_function("part_wheel_gauge", |b| {
        b.iter(|| black_box(&wheel).wheel_gauge().unwrap())
    });
    let pts: Vec<(f64, f64)> = wheel
        .y()
        .iter()
        .copied()
        .zip(wheel.z().iter().copied())
        .collect();
    g.bench_function("part_profile_from_points", |b| {
        b.iter(|| wheel.with_points(black_box(&pts)).unwrap())
    });
    g.finish();
}

criterion_group!(wear, benches);
criterion_main!(wear);
