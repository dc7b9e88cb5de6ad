//! A contact table on wheels worn hollow touches the end of the rail head instead of failing the
//! run.
//! Profiles: member 4 of the built-in `network` ensemble at 36 528 km (`tests/data/
//! hollow_36528km_*.csv`; 1R worn 3.9 mm deep, the wheels drawn 0.15 mm larger (left) and 0.19 mm
//! smaller (right) than nominal), 1:40 rails.
//! At Y = −10.5 mm the worn right flange reaches below the built-in UIC60 head, which ends at its
//! 1:20 flank 14.26 mm below the top: the contact search finds the gap minimum at the end of the
//! rail profile and refuses the row. The ensemble member stopped there, at the build of the
//! elastic table, which covers ±(15 + 6) mm of side-frame position whether or not the dynamics
//! can get there; then the table ended at the last solved row; now the row is a contact on the
//! rail's end point (`geometry::minima`, vertex contacts).

mod common;

use std::path::Path;
use wheelwear::contact::material::Material;
use wheelwear::geometry::table::{FLANK_ANGLE_RAD, MIN_REACH_M};
use wheelwear::geometry::{GeometryTable, RailPair, TableOptions, WheelsetProfiles};
use wheelwear::profile::{Profile, ProfileKind};
use wheelwear::wheel_rail::elastic_table::{CH_SLOPE, CH_Y_RAIL, CH_Y_WHEEL, ElasticTable};

fn wheels() -> WheelsetProfiles {
    common::worn_wheels("hollow_36528km")
}

fn rails() -> RailPair {
    RailPair::uic60(0.025f64.atan(), 1.435).unwrap()
}

/// The elastic table (what the dynamics read) builds over its whole range on both wheels: where
/// the right wheel's worn flange reaches the end of the rail head (10.5 mm, the row the member
/// stopped at) its lowest minimum is the contact on the rail's end point — on the flank, its
/// contact angle the wheel's own slope there (closed form, 1e-9: a vertex has no tangent). The
/// rigid table (no vertex contacts) reaches its ±15 mm: in wheelset-frame Y with the roll it
/// stays short of the rail's end.
#[test]
fn a_table_on_hollow_wheels_touches_the_end_of_the_rail_head() {
    let o = TableOptions::default();
    let mat = Material::new(210e9, 0.28).unwrap();
    let t = ElasticTable::build(&wheels(), &rails(), &o, &mat).expect("the table builds");
    common::assert_whole_range(&t);
    let m = t.lookup(1, 10.5e-3).unwrap().minima[0];
    assert!(m.ch[CH_SLOPE].atan().abs() >= FLANK_ANGLE_RAD);
    let slope = wheels().right.eval(m.ch[CH_Y_WHEEL]).slope;
    assert!(
        (m.ch[CH_SLOPE] - slope).abs() < 1e-8 * slope.abs(),
        "{} vs {slope}",
        m.ch[CH_SLOPE]
    );
    // On the rail's end point: within one resampling step (0.1 mm) of the inclined profile's end.
    let (lo, hi) = rails().right.rotated(0.025f64.atan()).unwrap().y_range();
    let y_rail = m.ch[CH_Y_RAIL];
    assert!(
        (y_rail - lo).abs().min((y_rail - hi).abs()) < 0.1e-3,
        "y_rail {y_rail}"
    );
    let rigid = GeometryTable::build(&wheels(), &rails(), &o).unwrap();
    assert_eq!(rigid.reach_m(), [o.y_max_m; 2]);
}

/// Narrowing the gauge moves the flank contact toward the centre by half the narrowing on each
/// wheel (2 mm: 1 mm, 6 mm: 3 mm; the first Y, every 5 µm, where the right wheel's lowest minimum
/// is on its flank — a rigid-geometry closed form, to one 5 µm sample); narrowed by 15 mm the
/// centred wheelset is on its flanks already and the table is refused as jammed.
#[test]
fn a_narrow_gauge_moves_the_flank_contact_and_a_jammed_wheelset_is_refused() {
    let o = TableOptions::default();
    let mat = Material::new(210e9, 0.28).unwrap();
    let gauge = |g: f64| RailPair::uic60(0.025f64.atan(), g).unwrap();
    let onset = |g: f64| {
        let t = ElasticTable::build(&wheels(), &gauge(g), &o, &mat).unwrap();
        (0..4000)
            .map(|i| i as f64 * 5e-6)
            .find(|&y| {
                t.lookup(1, y).unwrap().minima[0].ch[CH_SLOPE].atan().abs() >= FLANK_ANGLE_RAD
            })
            .expect("a flank contact")
    };
    let nominal = onset(1.435);
    for (g, shift) in [(1.433, 1e-3), (1.429, 3e-3)] {
        let y = onset(g);
        assert!(
            (nominal - y - shift).abs() <= 5.01e-6,
            "gauge {g}: {y} against {nominal}"
        );
    }
    let e = ElasticTable::build(&wheels(), &gauge(1.420), &o, &mat)
        .expect_err("15 mm narrower is jammed")
        .to_string();
    assert!(e.contains("jammed"), "{e}");
}

/// A wheel profile cut short on its field side (`tests/data/cl120_iter18_left.csv` kept up to
/// y = 24.5 mm, the cut the garbled-file property found): the table's reach ends where the
/// contact leaves the wheel, and the rows beyond it are copies of the last solved row — its Y
/// included. Everything that reads Y as data (Δr(Y), the equivalent parameters, the conicity)
/// reads the solved rows only, which increase strictly; the conicity at the amplitudes inside
/// the reach is then a number (it was refused with "y must be strictly increasing", the copies'
/// repeated Y).
#[test]
fn a_wheel_cut_short_gives_its_conicity_inside_the_reach() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/cl120_iter18_left.csv");
    let full = Profile::builtin_or_file(&path.to_string_lossy(), ProfileKind::Wheel).unwrap();
    let pts: Vec<(f64, f64)> = full
        .y()
        .iter()
        .zip(full.z())
        .map(|(&y, &z)| (y, z))
        .filter(|p| p.0 <= 24.5e-3 + 1e-9)
        .collect();
    let cut = Profile::from_points("cut", ProfileKind::Wheel, &pts, None).unwrap();
    let wheels = WheelsetProfiles::new(cut.clone(), cut, 1.360, 0.46).unwrap();
    let o = TableOptions::default();
    let t = GeometryTable::build(&wheels, &rails(), &o).expect("the table builds");
    let reach = t.reach_m();
    assert!(
        reach.iter().any(|&r| r < o.y_max_m) && reach.iter().all(|&r| r >= MIN_REACH_M),
        "reach {reach:?} m: the cut must shorten one side (else this test tests nothing)"
    );
    assert_eq!(
        t.rows().len(),
        2 * (o.y_max_m / o.step_m).round() as usize + 1
    );
    let s = t.solved_rows();
    assert!(s.windows(2).all(|w| w[1].y_m > w[0].y_m));
    assert!((s[0].y_m + reach[0]).abs() < 1e-12 && (s[s.len() - 1].y_m - reach[1]).abs() < 1e-12);
    assert_eq!(t.equivalent().len(), s.len());
    let amps = [1e-3, 2e-3, 4e-3, 6e-3];
    let c = t
        .try_conicity(&amps, Default::default())
        .expect("the conicity inside the reach");
    assert!(c.iter().all(|v| v.is_finite() && *v > 0.0), "{c:?}");
}
