//! Contact hot paths: Hertz ellipse (target < 1 µs), FASTSIM 20×20 (target < 10 µs), linear
//! Kalker and Polach, and the gap-bounded patch the wear stage builds for every loaded point
//! (new S1002 on UIC60 1:40: at Y = 0.4 mm the bound acts, at 3 mm it only checks).
//! `cargo bench --bench contact`.

use criterion::{Criterion, black_box, criterion_group, criterion_main};
use std::time::Duration;
use wheelwear::contact::{
    ContactGap, Creepages, FastsimWorkspace, Material, PolachParams, PrincipalCurvatures,
    TangentialModel, contact_patch, fastsim, hertz_patch,
};
use wheelwear::geometry::{ContactSearch, RailPair, SearchOptions, WheelsetProfiles};
use wheelwear::profile::parse_inclination;

fn benches(c: &mut Criterion) {
    let mat = Material::default();
    let curv = PrincipalCurvatures::from_geometry(0.46, 0.02, f64::INFINITY, 0.3).unwrap();
    let flange = PrincipalCurvatures::from_geometry(0.48, 1.2, -0.02, 0.013).unwrap();
    let patch = hertz_patch(1e5, &curv, &mat).unwrap();
    let creep = Creepages {
        xi: 1e-3,
        eta: -5e-4,
        phi_per_m: 0.3,
    };
    let mut g = c.benchmark_group("contact");
    g.measurement_time(Duration::from_secs(2)).sample_size(20);
    g.bench_function("hertz_tread", |b| {
        b.iter(|| hertz_patch(black_box(1e5), black_box(&curv), &mat).unwrap())
    });
    g.bench_function("hertz_flange", |b| {
        b.iter(|| hertz_patch(black_box(3e4), black_box(&flange), &mat).unwrap())
    });
    let mut ws = FastsimWorkspace::new(20, 20).unwrap();
    g.bench_function("fastsim_20x20", |b| {
        b.iter(|| fastsim(black_box(&patch), black_box(&creep), 0.36, &mat, &mut ws).unwrap())
    });
    let mut small = FastsimWorkspace::new(1, 1).unwrap();
    g.bench_function("linear", |b| {
        b.iter(|| {
            TangentialModel::Linear
                .forces(black_box(&patch), black_box(&creep), 0.36, &mat, &mut small)
                .unwrap()
        })
    });
    let polach = TangentialModel::Polach(PolachParams::dry());
    g.bench_function("polach", |b| {
        b.iter(|| {
            polach
                .forces(black_box(&patch), black_box(&creep), 0.36, &mat, &mut small)
                .unwrap()
        })
    });
    let w = WheelsetProfiles::s1002();
    let r = RailPair::uic60(parse_inclination("1:40").unwrap(), 1.435).unwrap();
    let rail = r.left.rotated(r.inclination_rad).unwrap();
    let mut search = ContactSearch::new(&w, &r, &SearchOptions::default()).unwrap();
    for (name, y_m) in [("patch_gap_bounded", 0.4e-3), ("patch_gap_checked", 3e-3)] {
        let p = search.solve(y_m, 0.0, None).unwrap().left.points[0];
        let curv = PrincipalCurvatures::from_geometry(
            p.rolling_radius_m,
            p.contact_angle_rad,
            p.wheel_transverse_radius_m,
            p.rail_transverse_radius_m,
        )
        .unwrap();
        let gap = ContactGap {
            wheel: &w.left,
            y_wheel_m: p.y_wheel_m,
            rail: &rail,
            y_rail_m: p.y_rail_m,
        };
        g.bench_function(name, |b| {
            b.iter(|| contact_patch(black_box(8e4), &curv, &mat, Some(&gap)).unwrap())
        });
    }
    g.finish();
}

criterion_group!(contact, benches);
criterion_main!(contact);
