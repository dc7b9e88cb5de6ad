//! Beyond an elastic table that ends on the flange flank the rail's flank goes on. The Y25 closed
//! loop (reference line, 40 m/s, 1:40, ERRI-low) stopped at 3 642 km: "wheel 1R: the wheel left
//! its rail at Y = −7.30 mm (beyond the elastic contact table)", every fallback too. The worn 1R
//! flange of the leading wheelset (`tests/data/y25_3642km_ws1_*.csv`) meets the end of the
//! modelled UIC60 head (its flank ends 14.26 mm below the top; the real 60E1 flank goes on,
//! straight) at a side-frame position of 7.20 mm on a 76° flank, so its table ends there. Up to
//! `FLANK_EXTENSION_M` beyond, a lookup now keeps the last row's minima lowered along their own
//! slopes (the rail's flank continued along its tangent) instead of putting the wheel off its
//! rail; the run goes on (past 3 668 km with no fallback, README "Session 14").

use std::path::Path;
use wheelwear::contact::material::Material;
use wheelwear::geometry::table::{FLANK_ANGLE_RAD, MIN_REACH_M};
use wheelwear::geometry::{RailPair, TableOptions, WheelsetProfiles};
use wheelwear::profile::{Profile, ProfileKind};
use wheelwear::wheel_rail::elastic::{RelativePose, place};
use wheelwear::wheel_rail::elastic_table::{CH_H, CH_SLOPE, ElasticTable, FLANK_EXTENSION_M};

fn table() -> ElasticTable {
    let read = |side: &str| {
        let p = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("tests/data/y25_3642km_ws1_{side}.csv"));
        Profile::builtin_or_file(&p.to_string_lossy(), ProfileKind::Wheel).unwrap()
    };
    let w = WheelsetProfiles::new(read("left"), read("right"), 1.360, 0.46).unwrap();
    let rails = RailPair::uic60(0.025f64.atan(), 1.435).unwrap();
    ElasticTable::build(&w, &rails, &TableOptions::default(), &Material::default()).unwrap()
}

/// The right wheel's table ends short of the smallest reach on the flank. Beyond it, each minimum
/// is the last row's lowered by its own slope (closed form, to rounding: 1e-15 m), at the end
/// the lookup is continuous over ±1 nm of Y (H falls by z_r'·2 nm = 8.3 nm across it on the
/// 76° flank: 12 nm allowed; the interpolant's slope there is the last rows' one-sided
/// difference, the extension's the envelope theorem's −z_r'), and past `FLANK_EXTENSION_M` and below the near end it is off the rail.
#[test]
fn a_table_ending_on_the_flank_continues_along_the_rail_flank() {
    let t = table();
    let (lo, hi) = t.range_m(1);
    assert!(hi < MIN_REACH_M && hi > 6e-3, "right wheel ends at {hi} m");
    let end = t.lookup(1, hi).unwrap();
    let flank = end.minima[0];
    assert!(flank.ch[CH_SLOPE].atan().abs() >= FLANK_ANGLE_RAD);
    for dy in [1e-6, 0.1e-3, 1.9e-3] {
        let b = t.lookup(1, hi + dy).expect("beyond the end, on the flank");
        assert_eq!(b.n, end.n);
        let m = b
            .minima
            .iter()
            .take(b.n)
            .find(|m| m.ch[CH_SLOPE] == flank.ch[CH_SLOPE])
            .unwrap();
        let want = flank.ch[CH_H] - flank.ch[CH_SLOPE] * dy;
        assert!(
            (m.ch[CH_H] - want).abs() < 1e-15,
            "{} vs {want}",
            m.ch[CH_H]
        );
        assert_eq!(m.dh_dy, -flank.ch[CH_SLOPE]);
    }
    let (a, b) = (
        t.lookup(1, hi - 1e-9).unwrap(),
        t.lookup(1, hi + 1e-9).unwrap(),
    );
    assert!(
        (a.minima[0].ch[CH_H] - b.minima[0].ch[CH_H]).abs() < 1.2e-8,
        "{:?}\n{:?}",
        &a.minima[..a.n]
            .iter()
            .map(|m| (m.ch[CH_H], m.ch[CH_SLOPE]))
            .collect::<Vec<_>>(),
        &b.minima[..b.n]
            .iter()
            .map(|m| (m.ch[CH_H], m.ch[CH_SLOPE]))
            .collect::<Vec<_>>()
    );
    assert!(t.lookup(1, hi + FLANK_EXTENSION_M + 1e-6).is_none());
    assert!(t.lookup(1, lo - 1e-6).is_none());
}

/// Pressed further onto the continued flank the wheel's flank patch carries more: at a fixed
/// wheelset height its normal load rises strictly with Y beyond the end (the rail resists the
/// flange), where before the wheel was off its rail.
#[test]
fn the_continued_flank_pushes_back() {
    let t = table();
    let (_, hi) = t.range_m(1);
    let flank_load = |y_side: f64| {
        // Right wheel: side-frame Y = −Y; a height that puts the flank minimum 20 µm in at the end.
        let h_end = t.lookup(1, hi).unwrap().minima[0].ch[CH_H];
        let pose = RelativePose {
            y_m: -y_side,
            z_m: -(t.z_ref_m + h_end) - 20e-6,
            ..RelativePose::default()
        };
        let (pp, n) = place(&t, 1, &pose).expect("on the rail");
        pp[..n].iter().map(|p| p.normal_n()).fold(0.0, f64::max)
    };
    let loads: Vec<f64> = [0.0, 0.02e-3, 0.05e-3, 0.1e-3]
        .iter()
        .map(|d| flank_load(hi + d))
        .collect();
    assert!(loads[0] > 0.0, "{loads:?}");
    assert!(loads.windows(2).all(|w| w[1] > w[0]), "{loads:?}");
}
