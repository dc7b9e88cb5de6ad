//! The rigid wheelset's roll follows from its two contact points.
//!
//! With each wheel touching at one point, the contact constraint — no relative velocity along
//! either contact normal — fixes roll θ and height z for a lateral shift Y. A material point of
//! the wheel at (y_i, −r_i) from the wheelset centre moves at (Ẏ + r_i θ̇, ż + y_i θ̇); the left
//! normal is (−sin γ_L, cos γ_L), the right one (sin γ_R, cos γ_R) (γ: contact angle, positive
//! towards the flange). Eliminating ż:
//!
//! dθ/dY = (tan γ_L + tan γ_R) / (b_L + b_R − r_L tan γ_L − r_R tan γ_R),
//!
//! b the lateral distances of the contacts from the wheelset centre. This is derived from the
//! constraint, not from the table's code, which finds z and θ by a minimum-gap search: its rows
//! must satisfy it. On the 70° flank the denominator nearly vanishes (r tan γ ≈ 1.30 m against
//! b_L + b_R ≈ 1.48 m), which is why the wheelset rolls by 16 mrad per mm of lateral displacement
//! there (notes/y25speed2.md: the flange contact the Y25's Newton iterations struggle with).

use wheelwear::geometry::{GeometryTable, RailPair, TableOptions, WheelsetProfiles};

fn table(inclination: f64) -> GeometryTable {
    let wheels = WheelsetProfiles::s1002();
    let rails = RailPair::uic60(inclination.atan(), 1.435).unwrap();
    let opts = TableOptions {
        y_max_m: 10.5e-3,
        step_m: 0.01e-3,
        ..TableOptions::default()
    };
    GeometryTable::build(&wheels, &rails, &opts).unwrap()
}

/// Row by row over |Y| ≤ 10 mm (rows every 0.01 mm), wherever both wheels touch at one point in
/// the row and its two neighbours with contact angles within 0.02 rad of the row's (away from
/// contact jumps), the table's dθ/dY by central difference equals the constraint's within
/// 2 % + S·|θ|. The 2 % covers the central difference (h²θ'''/6: about 1 % where θ' changes
/// fastest) and the search's convergence; measured off the flank: ≤ 1.35 %. S = d ln θ'/dγ:
/// the formula takes γ in the track frame, the table reports the profile's angle, and the two
/// may differ by the roll θ; off the flank S·|θ| is negligible, on it (S ≈ 20 per rad, θ ≈
/// 4 mrad) it is the measured 2–7 %.
#[test]
fn rigid_wheelset_roll_follows_its_contact_angles() {
    for inclination in [1.0 / 40.0, 1.0 / 20.0] {
        let t = table(inclination);
        let rows = t.rows();
        let (mut checked, mut flank_max) = (0, 0.0f64);
        for k in 1..rows.len() - 1 {
            let (prev, row, next) = (&rows[k - 1], &rows[k], &rows[k + 1]);
            if row.y_m.abs() > 10e-3 {
                continue;
            }
            let single = [prev, row, next]
                .iter()
                .all(|r| r.left.n_points == 1 && r.right.n_points == 1);
            let smooth = [prev, next].iter().all(|r| {
                (r.left.main().contact_angle_rad - row.left.main().contact_angle_rad).abs() < 0.02
                    && (r.right.main().contact_angle_rad - row.right.main().contact_angle_rad).abs()
                        < 0.02
            });
            if !(single && smooth) {
                continue;
            }
            let (l, r) = (row.left.main(), row.right.main());
            let (tl, tr) = (l.contact_angle_rad.tan(), r.contact_angle_rad.tan());
            let (bl, br) = (l.y_track_m - row.y_m, row.y_m - r.y_track_m);
            let denominator = bl + br - l.rolling_radius_m * tl - r.rolling_radius_m * tr;
            let theory = (tl + tr) / denominator;
            let table = (next.roll_rad - prev.roll_rad) / (next.y_m - prev.y_m);
            // d ln θ' / dγ of the steeper wheel: how much an angle difference of the order of
            // the roll itself (wheelset frame vs track frame) moves the constraint's value.
            let (t, radius) = if tl > tr {
                (tl, l.rolling_radius_m)
            } else {
                (tr, r.rolling_radius_m)
            };
            let sensitivity = (1.0 + t * t) * (1.0 / (tl + tr) + radius / denominator);
            let tolerance = 0.02 + sensitivity * row.roll_rad.abs();
            assert!(
                (table / theory - 1.0).abs() <= tolerance,
                "1:{:.0}, Y = {:.3} mm: table dθ/dY = {table:.5} rad/m, constraint {theory:.5} \
                 (tolerance {tolerance:.3})",
                1.0 / inclination,
                row.y_m * 1e3
            );
            checked += 1;
            if l.contact_angle_rad > 1.1 || r.contact_angle_rad > 1.1 {
                flank_max = flank_max.max(theory.abs());
            }
        }
        // Most rows qualify, and the flank rows show the near-singular roll rate.
        assert!(
            checked > 200,
            "1:{:.0}: {checked} rows checked",
            1.0 / inclination
        );
        assert!(
            flank_max > 10.0,
            "1:{:.0}: flank roll rate {flank_max} rad/m",
            1.0 / inclination
        );
    }
}
