//! The Y25 closed loop (reference line, 40 m/s, 1:40, ERRI-low) stopped at 3 642 km: "wheel 1R:
//! the wheel left its rail at Y = −7.30 mm (beyond the elastic contact table)", every fallback
//! too. The worn 1R flange of the leading wheelset (`tests/data/y25_3642km_ws1_*.csv`) reaches
//! the end of the modelled UIC60 head (its flank ends 14.26 mm below the top), where the scan
//! flagged the gap minimum at the rail's end and the table ended at 7.20 mm. Now such a minimum
//! is a contact — on the rail's end point, or on the tangent point just inside it that the scan
//! stepped over (`geometry::minima`, vertex contacts) — and the table goes on.

mod common;

use wheelwear::contact::material::Material;
use wheelwear::geometry::table::FLANK_ANGLE_RAD;
use wheelwear::geometry::{RailPair, TableOptions};
use wheelwear::wheel_rail::elastic::{RelativePose, place};
use wheelwear::wheel_rail::elastic_table::{CH_H, CH_SLOPE, ElasticTable};

fn table() -> ElasticTable {
    let w = common::worn_wheels("y25_3642km_ws1");
    let rails = RailPair::uic60(0.025f64.atan(), 1.435).unwrap();
    ElasticTable::build(&w, &rails, &TableOptions::default(), &Material::default()).unwrap()
}

/// The right wheel's table reaches its whole range, and from 7.20 mm (where it used to end) to
/// 9 mm the lowest minimum is on the flank (≥ 55°).
#[test]
fn the_worn_flange_table_goes_on_past_the_rail_heads_end() {
    let t = table();
    common::assert_whole_range(&t);
    for i in 0..=36 {
        let y = 7.2e-3 + i as f64 * 0.05e-3;
        let m = t.lookup(1, y).unwrap().minima[0];
        assert!(
            m.ch[CH_SLOPE].atan().abs() >= FLANK_ANGLE_RAD,
            "Y = {y}: {m:?}"
        );
    }
}

/// Pressed further onto its flank the wheel's flank patch carries more: at a fixed wheelset
/// height its normal load rises strictly with Y past 7.20 mm (the rail resists the flange),
/// where before the wheel was off its rail.
#[test]
fn the_flank_pushes_back() {
    let t = table();
    let y0 = 7.2e-3;
    let h0 = t.lookup(1, y0).unwrap().minima[0].ch[CH_H];
    let flank_load = |y_side: f64| {
        // Right wheel: side-frame Y = −Y; a height that puts the flank minimum 20 µm in at y0.
        let pose = RelativePose {
            y_m: -y_side,
            z_m: -(t.z_ref_m + h0) - 20e-6,
            ..RelativePose::default()
        };
        let (pp, n) = place(&t, 1, &pose).expect("on the rail");
        pp[..n].iter().map(|p| p.normal_n()).fold(0.0, f64::max)
    };
    let loads: Vec<f64> = [0.0, 0.02e-3, 0.05e-3, 0.1e-3, 0.5e-3]
        .iter()
        .map(|d| flank_load(y0 + d))
        .collect();
    assert!(loads[0] > 0.0, "{loads:?}");
    assert!(loads.windows(2).all(|w| w[1] > w[0]), "{loads:?}");
}
