//! The elastic contact is continuous in the wheel profile where a worn 1:20 wheel offers more
//! minima than a table row used to keep (`wheel_rail::elastic_table`, "Truncation").
//!
//! Profiles: `tests/data/cl120_1360km_{a,b}_*.csv`, two points 0.125 µm of wear apart (0.30 and
//! 0.31 of one 0.0125 mm update) on the 1:20 closed loop from start 0 at ≈ 1 360 km (reference
//! line, 40 m/s, ERRI-low). At the tread → flange hand-over of 1L (Y ≈ 6.3–6.4 mm) eight minima
//! lie within 50 µm. With four kept per row the two tables' lateral forces differed by up to
//! 6.8 kN and one lap's wear on 1L by a factor 2.3 (10.7 against
//! 24.4·10⁻³ mm² before this change); the wear-change
//! control then saw the per-lap wear change by 0.7–1.1 at every update, whatever the step.

mod common;

use common::{one_lap_row, root, worn_120_scenario};
use wheelwear::contact::material::Material;
use wheelwear::geometry::{RailPair, TableOptions, WheelsetProfiles};
use wheelwear::profile::{Profile, ProfileKind};
use wheelwear::wheel_rail::elastic_table::{CH_H, CH_SLOPE, ElasticTable};

fn table(stem: &str) -> ElasticTable {
    let read = |side: &str| {
        let p = root().join(format!("tests/data/{stem}_{side}.csv"));
        Profile::builtin_or_file(&p.to_string_lossy(), ProfileKind::Wheel).unwrap()
    };
    let w = WheelsetProfiles::new(read("left"), read("right"), 1.360, 0.46).unwrap();
    let rails = RailPair::uic60(0.05f64.atan(), 1.435).unwrap();
    ElasticTable::build(&w, &rails, &TableOptions::default(), &Material::default()).unwrap()
}

/// Total normal load (N) and its lateral part (N) of wheel 1L at side-frame position `y_m` when
/// its lowest minimum is 80 µm into the rail (a loaded wheel's approach): a static probe of the
/// force field the dynamics move in, without the dynamics.
fn probe(t: &ElasticTable, y_m: f64) -> (f64, f64) {
    let m = t.lookup(0, y_m).unwrap();
    let low = (0..m.n)
        .map(|k| m.minima[k].ch[CH_H])
        .fold(f64::INFINITY, f64::min);
    let (mut n, mut fy) = (0.0, 0.0);
    for k in 0..m.n {
        let d = low + 80e-6 - m.minima[k].ch[CH_H];
        if d > 0.0 {
            let q = m.minima[k].hertz_constant() * d * d.sqrt();
            n += q;
            fy += q * m.minima[k].ch[CH_SLOPE].atan().sin();
        }
    }
    (n, fy)
}

/// 0.125 µm of wear moves the probe's lateral force by at most 1 kN across the hand-over
/// (Y 6.0–6.8 mm, every 2 µm). The physical bound: the probe's stiffness 1.5 N/δ ≤ 1.5 ·
/// 260 kN / 80 µm times 0.125 µm is 0.61 kN. Measured 0.33 kN (at Y = 6.384 mm, 47 kN); with four
/// minima a row it was 6.8 kN (Y = 6.374 mm).
#[test]
fn the_force_field_is_continuous_in_the_profile_at_the_worn_hand_over() {
    let (a, b) = (table("cl120_1360km_a"), table("cl120_1360km_b"));
    let mut worst = (0.0f64, 0.0);
    for i in 0..=400 {
        let y = 6.0e-3 + i as f64 * 2e-6;
        let (pa, pb) = (probe(&a, y), probe(&b, y));
        let d = (pa.1 - pb.1).abs();
        if d > worst.0 {
            worst = (d, y);
        }
        assert!(pa.0 > 0.0 && pb.0 > 0.0);
    }
    println!(
        "largest change of the lateral force {:.3} kN at Y = {:.3} mm",
        worst.0 * 1e-3,
        worst.1 * 1e3
    );
    assert!(worst.0 < 1e3, "{:.0} N at Y = {} m", worst.0, worst.1);
}

/// One closed-loop lap on each profile, from every start of the set: 1L's worn area agrees
/// within 2 % (measured 25.86 / 25.95·10⁻³ mm², 0.35 %; across a whole 0.0125 mm update the
/// lap's wear grows smoothly from 23.7 to 28.8·10⁻³ mm², so 0.01 of it is worth 0.2 %: 2 % is
/// ten times that, where four minima a row gave 133 %).
#[test]
fn a_lap_wears_alike_on_profiles_a_tenth_of_a_micrometre_apart() {
    for start in [0.0, 1e-9, 1e-6, 1e-4, 1e-3] {
        let area = |stem: &str| {
            one_lap_row(worn_120_scenario(stem, true), start).wheels[0][0].worn_area_m2
        };
        let (a, b) = (area("cl120_1360km_a"), area("cl120_1360km_b"));
        println!(
            "start {start:e} m: 1L {:.3e} / {:.3e} mm²",
            a * 1e6,
            b * 1e6
        );
        assert!((a - b).abs() < 0.02 * a, "start {start}: {a} / {b} m²");
    }
}
