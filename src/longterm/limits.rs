//! Reprofiling limits of the wheel gauge parameters: the first distance at which a wheel's flange
//! height Sh, flange thickness Sd or flange slope qR leaves its operational range, i.e. where a
//! workshop would take the wheelset out of service and reprofile it.
//!
//! Limits for standard-gauge freight wheels of diameter D > 840 mm (EN 15313:2016, table of
//! in-service geometric limits, the values UIC 510-2 also gives): Sh ≤ 36 mm, Sd ≥ 22 mm,
//! qR ≥ 6.5 mm. These three miss a hollow tread, which leaves Sh, Sd and qR nearly as new when
//! the hollow is away from the measuring circle (a closed loop over 130 000 km reached a 6.4 mm
//! hollow at Sh 29.9 mm); the AAR condemns a tread worn hollow by 3/16 in (4.8 mm), so a wear
//! depth of more than 5 mm anywhere on the profile counts as a limit too. A wear run ends at the
//! first update past a limit unless told to go on (`past_limits`).

use super::state::{EvolutionRow, WheelRow};

/// Largest flange height in service (mm).
pub const SH_MAX_MM: f64 = 36.0;
/// Smallest flange thickness in service (mm).
pub const SD_MIN_MM: f64 = 22.0;
/// Smallest qR in service (mm).
pub const QR_MIN_MM: f64 = 6.5;
/// Largest wear depth anywhere on the profile (mm): a hollow tread past the AAR's 3/16 in.
pub const DEPTH_MAX_MM: f64 = 5.0;

/// The first time one wheel's gauge parameters leave the limits.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitReached {
    /// Distance at the update that crossed it (km).
    pub distance_km: f64,
    /// Which limit, with the value, e.g. "Sh = 36.4 mm > 36 mm".
    pub what: String,
}

/// Which limit the wheel breaks, if any (the first in the order Sh, Sd, qR, depth).
pub fn broken_by(x: &WheelRow) -> Option<String> {
    broken(x.sh_mm, x.sd_mm, x.qr_mm).or_else(|| {
        (x.max_depth_m * 1e3 > DEPTH_MAX_MM).then(|| {
            format!(
                "wear depth {:.2} mm > {DEPTH_MAX_MM} mm",
                x.max_depth_m * 1e3
            )
        })
    })
}

/// Which gauge limit the parameters (mm) break, if any (the first in the order Sh, Sd, qR).
pub fn broken(sh_mm: f64, sd_mm: f64, qr_mm: f64) -> Option<String> {
    if sh_mm > SH_MAX_MM {
        Some(format!("Sh = {sh_mm:.2} mm > {SH_MAX_MM} mm"))
    } else if sd_mm < SD_MIN_MM {
        Some(format!("Sd = {sd_mm:.2} mm < {SD_MIN_MM} mm"))
    } else if qr_mm < QR_MIN_MM {
        Some(format!("qR = {qr_mm:.2} mm < {QR_MIN_MM} mm"))
    } else {
        None
    }
}

/// The first evolution row at which wheel `side` (0 left, 1 right) of wheelset `w` breaks a
/// limit. Rows whose gauge could not be measured (NaN) break nothing.
pub fn first_reached(rows: &[EvolutionRow], w: usize, side: usize) -> Option<LimitReached> {
    rows.iter().find_map(|r| {
        let x = r.wheels.get(w)?[side];
        broken_by(&x).map(|what| LimitReached {
            distance_km: r.distance_m * 1e-3,
            what,
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(km: f64, sh: f64, sd: f64, qr: f64) -> EvolutionRow {
        let x = WheelRow {
            step_max_depth_m: 0.0,
            max_depth_m: 0.0,
            worn_area_m2: 0.0,
            sh_mm: sh,
            sd_mm: sd,
            qr_mm: qr,
        };
        EvolutionRow {
            iteration: 0,
            distance_m: km * 1e3,
            multiplier: 1.0,
            wheels: vec![[
                x,
                WheelRow {
                    sh_mm: 28.0,
                    sd_mm: 32.5,
                    qr_mm: 10.8,
                    ..x
                },
            ]],
            conicity_3mm: vec![None],
            dynamics_fallback: None,
            wear_rate_change: None,
        }
    }

    /// The new S1002 (Sh 28, Sd 32.5, qR 10.8 mm) is inside; each limit is found at the first
    /// row past it (strictly past: the limit value itself is still in service), and only for the
    /// wheel that broke it.
    #[test]
    fn the_first_row_past_a_limit_is_reported() {
        assert_eq!(broken(28.0, 32.5, 10.79), None);
        assert_eq!(broken(36.0, 22.0, 6.5), None);
        let rows = vec![
            row(0.0, 28.0, 32.5, 10.8),
            row(1e4, 35.9, 30.0, 9.0),
            row(2e4, 36.3, 29.0, 8.0),
            row(3e4, 37.0, 21.0, 6.0),
        ];
        let hit = first_reached(&rows, 0, 0).unwrap();
        assert_eq!(hit.distance_km, 2e4);
        assert!(hit.what.starts_with("Sh = 36.30"), "{}", hit.what);
        assert_eq!(first_reached(&rows, 0, 1), None);
        let thin = vec![row(0.0, 28.0, 32.5, 10.8), row(5.0, 30.0, 21.9, 9.0)];
        assert!(first_reached(&thin, 0, 0).unwrap().what.starts_with("Sd"));
        let steep = vec![row(5.0, 30.0, 25.0, 6.4)];
        assert!(first_reached(&steep, 0, 0).unwrap().what.starts_with("qR"));
        let nan = vec![row(5.0, f64::NAN, f64::NAN, f64::NAN)];
        assert_eq!(first_reached(&nan, 0, 0), None);
        let mut hollow = row(9.0, 29.9, 33.0, 11.0);
        hollow.wheels[0][1].max_depth_m = 5.1e-3;
        let hit = first_reached(&[hollow], 0, 1).unwrap();
        assert!(hit.what.starts_with("wear depth 5.10"), "{}", hit.what);
    }

    /// A run ends at the update that takes a wheel past a limit (well before its distance),
    /// and goes on with `past_limits`; a run inside the limits is not finished.
    #[test]
    fn a_run_ends_at_a_reprofiling_limit_unless_told_to_go_on() {
        use crate::longterm::{LongtermOptions, RunState};
        let mut st = RunState {
            version: crate::longterm::state::STATE_VERSION,
            options: LongtermOptions {
                distance_m: 1e8,
                ..LongtermOptions::default()
            },
            lap_m: 1354.0,
            iteration: 2,
            laps_done: 20.0,
            initial: Vec::new(),
            current: Vec::new(),
            evolution: vec![row(0.0, 28.0, 32.5, 10.8), row(27.08, 30.0, 30.0, 9.0)],
            wall_s: 0.0,
            dynamics_level: 0,
            stage_s: Default::default(),
            last_wear_per_lap_m: None,
            step_scale: 1.0,
        };
        assert!(!st.finished());
        st.evolution.push(row(40.0, 36.5, 30.0, 9.0));
        assert!(st.finished());
        let (wheel, what) = st.limit_stop().unwrap();
        assert_eq!(wheel, "1L");
        assert!(what.starts_with("Sh"), "{what}");
        st.options.past_limits = true;
        assert!(!st.finished());
    }
}
