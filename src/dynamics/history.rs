//! The recorded time history: samples at a fixed interval (default 5 ms) with, per wheelset,
//! lateral displacement and yaw, and per wheel and contact point the channels of SPEC §6
//! (creepages, normal load, contact position on wheel and rail, contact angle, rolling radius,
//! flange flag), plus Y and Q. Written as `history.csv`.

use super::system::WheelsetState;
use crate::geometry::ContactPoint;
use crate::output::{OutputError, write_csv};
use crate::wheel_rail::kinematics::Creep;
use crate::wheel_rail::rigid::MAX_POINTS;
use std::path::Path;

/// Contact angle above which a point counts as flange contact (rad), as in the geometry stage.
pub const FLANGE_ANGLE_RAD: f64 = 0.5;

/// One loaded contact point of one sample.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PointSample {
    /// Wheel profile lateral position (m, wheel profile frame).
    pub y_wheel_m: f64,
    /// Rail profile lateral position (m, rail profile frame).
    pub y_rail_m: f64,
    /// Rolling radius (m).
    pub rolling_radius_m: f64,
    /// Contact angle (rad).
    pub contact_angle_rad: f64,
    /// Wheel transverse radius (m, signed).
    pub wheel_transverse_radius_m: f64,
    /// Rail transverse radius (m, signed).
    pub rail_transverse_radius_m: f64,
    /// Normal load (N).
    pub normal_n: f64,
    /// Longitudinal creepage.
    pub xi: f64,
    /// Lateral creepage.
    pub eta: f64,
    /// Spin (1/m).
    pub phi_per_m: f64,
    /// Longitudinal creep force on the wheel (N).
    pub fx_n: f64,
    /// Lateral creep force on the wheel (N).
    pub fy_n: f64,
    /// Semi-axes (a along the rail, b across) of the patch the dynamics loaded (m), when it
    /// came from the elastic normal model: the wear takes this patch as it is (the same patch
    /// for both). `None` with the rigid one (the wear solves its own Hertz patch).
    #[serde(default)]
    pub patch_axes_m: Option<[f64; 2]>,
}

impl PointSample {
    /// The point's geometry for a contact computation.
    pub fn geometry(&self) -> ContactPoint {
        ContactPoint {
            y_wheel_m: self.y_wheel_m,
            y_rail_m: self.y_rail_m,
            y_track_m: 0.0,
            rolling_radius_m: self.rolling_radius_m,
            contact_angle_rad: self.contact_angle_rad,
            wheel_transverse_radius_m: self.wheel_transverse_radius_m,
            rail_transverse_radius_m: self.rail_transverse_radius_m,
            gap_m: 0.0,
        }
    }
    /// Creepages of the point.
    pub fn creep(&self) -> Creep {
        Creep {
            xi: self.xi,
            eta: self.eta,
            phi_per_m: self.phi_per_m,
        }
    }
}

/// One wheel in one sample.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WheelSample {
    /// Loaded points (main first): two at most with the rigid normal model, up to
    /// `MAX_POINTS` with the elastic one (largest load first).
    pub points: [Option<PointSample>; MAX_POINTS],
    /// Lateral force on the rail, positive pushing the rail outward (N).
    pub y_n: f64,
    /// Vertical force on the rail (N).
    pub q_n: f64,
}

impl WheelSample {
    /// Total normal load of the wheel (N).
    pub fn normal_n(&self) -> f64 {
        self.points.iter().flatten().map(|p| p.normal_n).sum()
    }
    /// Whether any loaded point is on the flange.
    pub fn flange(&self) -> bool {
        self.points
            .iter()
            .flatten()
            .any(|p| p.contact_angle_rad > FLANGE_ANGLE_RAD)
    }
}

/// One wheelset in one sample.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WheelsetSample {
    /// Lateral displacement relative to the track centre line (m).
    pub y_m: f64,
    /// Yaw relative to the track (rad).
    pub yaw_rad: f64,
    /// Lateral displacement relative to the rails (m): the geometry-table argument.
    pub y_rel_m: f64,
    /// Lateral velocity (m/s).
    pub y_rate_mps: f64,
    /// Vertical velocity (m/s).
    pub z_rate_mps: f64,
    /// Yaw rate (rad/s).
    pub yaw_rate_rad_s: f64,
    /// Roll rate (rad/s).
    pub roll_rate_rad_s: f64,
    /// Spin (rad/s).
    pub spin_rad_s: f64,
    /// Track curvature at the wheelset (1/m).
    pub curvature_1_per_m: f64,
    /// Wheels (left, right).
    pub wheels: [WheelSample; 2],
    /// Lenoir friction force of the (left, right) axlebox in x, y, z as transmitted (N); zero
    /// for vehicles without Lenoir links.
    #[serde(default)]
    pub lenoir_n: [[f64; 3]; 2],
    /// The same before the safety clamp: the integrated elastic force (N).
    #[serde(default)]
    pub lenoir_elastic_n: [[f64; 3]; 2],
    /// Current Lenoir bound μ_L × vertical spring force, same layout (N).
    #[serde(default)]
    pub lenoir_bound_n: [[f64; 3]; 2],
    /// Yaw of the wheelset's bogie relative to the carbody (rad; None without a centre bowl).
    #[serde(default)]
    pub bogie_yaw_rel_rad: Option<f64>,
    /// The bogie's centre-bowl yaw friction |M|/B (None without a bowl; 1 slides).
    #[serde(default)]
    pub bowl_friction_ratio: Option<f64>,
}

/// One sample of the history.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Sample {
    /// Time (s).
    pub t_s: f64,
    /// Distance along the track (m).
    pub s_m: f64,
    /// Track curvature at the vehicle reference (1/m).
    pub curvature_1_per_m: f64,
    /// Wheelsets, leading first.
    pub wheelsets: Vec<WheelsetSample>,
}

/// Converts the solver's per-wheelset detail into a sample.
pub fn sample_from(t_s: f64, s_m: f64, curvature: f64, detail: &[WheelsetState]) -> Sample {
    let wheelsets = detail
        .iter()
        .map(|d| WheelsetSample {
            y_m: d.y_m,
            yaw_rad: d.yaw_rad,
            y_rel_m: d.y_rel_m,
            y_rate_mps: d.motion.y_rate_mps,
            z_rate_mps: d.motion.z_rate_mps,
            yaw_rate_rad_s: d.motion.yaw_rate_rad_s,
            roll_rate_rad_s: d.motion.roll_rate_rad_s,
            spin_rad_s: d.motion.spin_rad_s,
            curvature_1_per_m: d.motion.curvature_1_per_m,
            lenoir_n: d.axlebox_friction_n,
            lenoir_elastic_n: d.axlebox_friction_elastic_n,
            lenoir_bound_n: d.axlebox_friction_bound_n,
            bogie_yaw_rel_rad: d.bogie_yaw_rel_rad,
            bowl_friction_ratio: d.bowl_friction_ratio,
            wheels: std::array::from_fn(|i| {
                let w = &d.wheels[i];
                WheelSample {
                    points: std::array::from_fn(|j| {
                        w.points[j].map(|p| PointSample {
                            y_wheel_m: p.geometry.y_wheel_m,
                            y_rail_m: p.geometry.y_rail_m,
                            rolling_radius_m: p.geometry.rolling_radius_m,
                            contact_angle_rad: p.geometry.contact_angle_rad,
                            wheel_transverse_radius_m: p.geometry.wheel_transverse_radius_m,
                            rail_transverse_radius_m: p.geometry.rail_transverse_radius_m,
                            normal_n: p.normal_n,
                            xi: p.creep.xi,
                            eta: p.creep.eta,
                            phi_per_m: p.creep.phi_per_m,
                            fx_n: p.forces.fx_n,
                            fy_n: p.forces.fy_n,
                            patch_axes_m: d.elastic.then_some([p.patch.a_m, p.patch.b_m]),
                        })
                    }),
                    y_n: w.y_n,
                    q_n: w.q_n,
                }
            }),
        })
        .collect();
    Sample {
        t_s,
        s_m,
        curvature_1_per_m: curvature,
        wheelsets,
    }
}

/// A time history.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TimeHistory {
    /// Samples in time order.
    pub samples: Vec<Sample>,
}

const WHEEL_COLS: [&str; 16] = [
    "xi",
    "eta",
    "phi_per_m",
    "normal_kn",
    "y_wheel_mm",
    "y_rail_mm",
    "delta_rad",
    "r_mm",
    "flange",
    "y_kn",
    "q_kn",
    "y_over_q",
    "points",
    "normal2_kn",
    "y_wheel2_mm",
    "delta2_rad",
];

impl TimeHistory {
    /// Column names of `history.csv` for `n` wheelsets.
    pub fn header(n: usize) -> Vec<String> {
        let mut h = vec![
            "t_s".to_string(),
            "s_m".to_string(),
            "curvature_1_per_m".to_string(),
        ];
        for i in 1..=n {
            h.push(format!("ws{i}_y_mm"));
            h.push(format!("ws{i}_yaw_mrad"));
        }
        for i in 1..=n {
            for side in ["l", "r"] {
                for c in WHEEL_COLS {
                    h.push(format!("ws{i}{side}_{c}"));
                }
            }
        }
        for i in 1..=n {
            for side in ["l", "r"] {
                for d in ["x", "y", "z"] {
                    h.push(format!("ws{i}{side}_lenoir_{d}_kn"));
                }
                h.push(format!("ws{i}{side}_lenoir_bound_z_kn"));
            }
        }
        h
    }

    /// Writes `history.csv`.
    pub fn write_csv(&self, path: &Path) -> Result<(), OutputError> {
        let n = self.samples.first().map_or(0, |s| s.wheelsets.len());
        let header = Self::header(n);
        let hdr: Vec<&str> = header.iter().map(String::as_str).collect();
        let rows = self.samples.iter().map(|s| {
            let mut r = vec![s.t_s, s.s_m, s.curvature_1_per_m];
            for w in &s.wheelsets {
                r.push(w.y_m * 1e3);
                r.push(w.yaw_rad * 1e3);
            }
            for w in &s.wheelsets {
                for wh in &w.wheels {
                    let main = wh.points[0];
                    let second = wh.points[1];
                    let p = main.unwrap_or(PointSample {
                        y_wheel_m: f64::NAN,
                        y_rail_m: f64::NAN,
                        rolling_radius_m: f64::NAN,
                        contact_angle_rad: f64::NAN,
                        wheel_transverse_radius_m: f64::NAN,
                        rail_transverse_radius_m: f64::NAN,
                        normal_n: 0.0,
                        xi: f64::NAN,
                        eta: f64::NAN,
                        phi_per_m: f64::NAN,
                        fx_n: 0.0,
                        fy_n: 0.0,
                        patch_axes_m: None,
                    });
                    r.extend([
                        p.xi,
                        p.eta,
                        p.phi_per_m,
                        wh.normal_n() * 1e-3,
                        p.y_wheel_m * 1e3,
                        p.y_rail_m * 1e3,
                        p.contact_angle_rad,
                        p.rolling_radius_m * 1e3,
                        f64::from(u8::from(wh.flange())),
                        wh.y_n * 1e-3,
                        wh.q_n * 1e-3,
                        wh.y_n / wh.q_n,
                    ]);
                    r.push(wh.points.iter().flatten().count() as f64);
                    match second {
                        Some(q) => {
                            r.extend([q.normal_n * 1e-3, q.y_wheel_m * 1e3, q.contact_angle_rad])
                        }
                        None => r.extend([0.0, f64::NAN, f64::NAN]),
                    }
                }
            }
            for w in &s.wheelsets {
                for side in 0..2 {
                    r.extend(w.lenoir_n[side].iter().map(|f| f * 1e-3));
                    r.push(w.lenoir_bound_n[side][2] * 1e-3);
                }
            }
            r
        });
        write_csv(path, &hdr, rows)
    }

    /// Largest |y| of any wheelset (m).
    pub fn max_abs_y_m(&self) -> f64 {
        self.samples
            .iter()
            .flat_map(|s| s.wheelsets.iter().map(|w| w.y_m.abs()))
            .fold(0.0, f64::max)
    }

    /// Peak-to-peak lateral displacement of wheelset `w` over the last quarter of the samples
    /// (m): what is left of a motion once its start has died out (a limit cycle keeps it).
    pub fn tail_peak_to_peak_y_m(&self, w: usize) -> f64 {
        let tail = &self.samples[self.samples.len() * 3 / 4..];
        let (lo, hi) = tail
            .iter()
            .map(|s| s.wheelsets[w].y_m)
            .fold((f64::MAX, f64::MIN), |m, y| (m.0.min(y), m.1.max(y)));
        if tail.is_empty() { 0.0 } else { hi - lo }
    }

    /// [`Self::tail_peak_to_peak_y_m`] of the wheelset that swings most (on a wagon one bogie
    /// may hunt while the other is quiet).
    pub fn worst_tail_peak_to_peak_y_m(&self) -> f64 {
        let n = self.samples.first().map_or(0, |s| s.wheelsets.len());
        (0..n)
            .map(|w| self.tail_peak_to_peak_y_m(w))
            .fold(0.0, f64::max)
    }

    /// Fraction of wheel-samples in flange contact.
    pub fn flange_contact_fraction(&self) -> f64 {
        let (mut n, mut f) = (0usize, 0usize);
        for s in &self.samples {
            for w in &s.wheelsets {
                for wh in &w.wheels {
                    n += 1;
                    f += usize::from(wh.flange());
                }
            }
        }
        if n == 0 { 0.0 } else { f as f64 / n as f64 }
    }
}
