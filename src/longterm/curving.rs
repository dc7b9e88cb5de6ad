//! Steady curving, curve by curve and wheel by wheel, from a recorded [`TimeHistory`].
//!
//! **Window.** For every constant-radius curve segment of the track (its body only, clothoids
//! excluded) of length L starting at s₀, a wheelset's samples are those whose own position
//! `s_w = s + x_w` (s the vehicle reference of the sample, x_w the wheelset's longitudinal
//! position, + forward), wrapped onto one lap, lies in `[s₀ + 0.2 L, s₀ + L]`: the first
//! [`ENTRY_FRACTION`] of the body is left out as the transient of entering it. Each wheelset has
//! its own samples (its own window in time); over several laps every pass is pooled. Samples are
//! equally spaced in time at constant speed, so every mean is a distance average.
//!
//! **Per wheelset** (σ = −sgn κ, +1 in a right-hand curve, −1 in a left-hand one):
//! - angle of attack `α = σ·ψ` (mrad), ψ the recorded yaw relative to the local track tangent
//!   at the wheelset (`ws{i}_yaw_mrad` of `history.csv`, + counter-clockwise seen from above,
//!   i.e. leading end toward the left, track frame x forward, y left, z up). **α > 0: the
//!   wheelset's leading end points toward the outer rail** (under-radial, the flange of the outer
//!   wheel attacks the rail); α = 0 radial; α < 0 over-radial (toward the inner rail);
//! - lateral position `y = σ·y_track` (mm), y_track the displacement from the track centre line
//!   (`ws{i}_y_mm`, + left): **y > 0 toward the outer rail**.
//!
//! **Per wheel** (labels `1L`, `1R`, … of [`crate::longterm::wheel_label`]; left and right are
//! the track's, so mirroring a curve swaps the outer wheel from R to L):
//! - `Y/Q` = Y/Q with Y the lateral force on the rail, + pushing the rail outward (away from the
//!   track centre), Q the vertical force; mean and max over the samples with Q > 0 (a lifted
//!   wheel has no quotient: such samples are left out of Y/Q and counted as `lifted_samples`);
//! - `Q` mean (kN);
//! - `Tγ` mean (N): the frictional work per metre rolled, summed over the wheel's loaded
//!   contact patches, `Tγ = Σ_patches Σ_e |τ_e|·|s_e|·A_e` — the wear law's own Tγ
//!   ([`crate::contact::FastsimWorkspace::friction_work_n`] after FASTSIM on the wear's grid, as
//!   [`crate::longterm::PointWear`] computes it for the wear). In steady rolling it equals the
//!   creep-force work `−(Fx·ξ + Fy·η + Mz·φ)`, spin included (`contact::fastsim_work_tests`);
//!   [`WearTGamma`] evaluates it through `PointWear` itself, [`curving`] takes any evaluator.
//!
//! **Per curve**: segment number (from 1, travel order), signed radius (m, + left as the track
//! file), cant = superelevation of the outer rail over the inner (mm, + outer raised), cant
//! deficiency `e V²/(g |R|) − cant` (mm, + above the balanced speed; the track's
//! [`Track::cant_deficiency_m`] times sgn κ).

use super::{LoadedPoint, LongtermOptions, PointWear, wheel_label};
use crate::dynamics::history::{PointSample, TimeHistory};
use crate::profile::Profile;
use crate::track::{SegmentKind, Track};
use crate::wear::WearAccumulator;

/// Share of a curve body, from its start, left out as the transient of entering it.
pub const ENTRY_FRACTION: f64 = 0.2;

/// What stops the curving summary.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CurvingError {
    /// The history's wheelsets and the given positions differ in number.
    #[error("the history holds {history} wheelsets, {positions} wheelset positions were given")]
    WheelsetCount {
        /// Wheelsets in the samples.
        history: usize,
        /// Positions given.
        positions: usize,
    },
    /// The Tγ of a contact patch could not be evaluated.
    #[error("Tγ of wheel {wheel} at s = {s_m:.2} m: {message}")]
    TGamma {
        /// Wheel label (`1L`, …).
        wheel: String,
        /// Vehicle reference position of the sample (m).
        s_m: f64,
        /// What failed.
        message: String,
    },
    /// The Tγ evaluator could not be set up.
    #[error("Tγ evaluator: {0}")]
    Setup(String),
}

/// One wheel in one curve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WheelCurving {
    /// Label (`1L`, `1R`, …).
    pub wheel: String,
    /// Whether it runs on the outer rail.
    pub outer: bool,
    /// Mean Y/Q over the samples with Q > 0 (NaN without any).
    pub y_over_q_mean: f64,
    /// Largest Y/Q over the same (NaN without any).
    pub y_over_q_max: f64,
    /// Mean vertical wheel force Q (kN).
    pub q_mean_kn: f64,
    /// Mean Tγ summed over the wheel's patches (N).
    pub t_gamma_mean_n: f64,
    /// Samples in the window with Q ≤ 0 (left out of Y/Q).
    pub lifted_samples: usize,
}

/// One wheelset in one curve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WheelsetCurving {
    /// Wheelset number (from 1, leading first).
    pub wheelset: usize,
    /// Mean angle of attack (mrad; + leading end toward the outer rail).
    pub angle_of_attack_mrad: f64,
    /// Mean lateral position from the track centre line (mm; + toward the outer rail).
    pub y_mm: f64,
    /// Mean yaw of the wheelset's bogie relative to the carbody (mrad; + toward the curve's
    /// inside, = sgn(curvature) × yaw: the chord geometry gives the leading bogie +a_p/R and the
    /// trailing one −a_p/R, a_p the pivots' half-spacing; NaN without a centre bowl).
    pub bogie_yaw_rel_mrad: f64,
    /// Samples of this wheelset in the window.
    pub samples: usize,
    /// Wheels (left, right).
    pub wheels: [WheelCurving; 2],
}

/// One curve body.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CurveCurving {
    /// Segment number in travel order (from 1).
    pub segment: usize,
    /// Signed radius (m; + left-hand curve).
    pub radius_m: f64,
    /// Cant: outer rail over inner (mm).
    pub cant_mm: f64,
    /// Speed (m/s).
    pub speed_mps: f64,
    /// Cant deficiency (mm; + above the balanced speed).
    pub cant_deficiency_mm: f64,
    /// Evaluated window [start, end] of the body (m along the track).
    pub window_m: [f64; 2],
    /// Wheelsets, leading first.
    pub wheelsets: Vec<WheelsetCurving>,
}

/// What the summary needs besides the history.
#[derive(Debug, Clone, Copy)]
pub struct CurvingSetup<'a> {
    /// The track run.
    pub track: &'a Track,
    /// Longitudinal position of each wheelset relative to the vehicle reference (m, + forward).
    pub wheelset_x_m: &'a [f64],
    /// Speed (m/s).
    pub speed_mps: f64,
}

/// Running sums of one wheelset in one curve.
#[derive(Debug, Clone, Copy, Default)]
struct Sums {
    n: usize,
    psi: f64,
    y: f64,
    /// Bogie yaw relative to the carbody: sum and count of the samples that have one.
    bogie: f64,
    nb: usize,
    /// Per wheel: Y/Q sum, Y/Q max, Y/Q count, Q sum, Tγ sum.
    wheel: [[f64; 5]; 2],
}

/// The per-curve summary of `h` (module doc). `t_gamma(wheelset, side, point)` gives the Tγ of
/// one loaded point (N; wheelset from 0, side 0 left). Curves no wheelset reached have
/// `samples = 0` and NaN means.
pub fn curving(
    h: &TimeHistory,
    setup: &CurvingSetup,
    mut t_gamma: impl FnMut(usize, usize, &PointSample) -> Result<f64, String>,
) -> Result<Vec<CurveCurving>, CurvingError> {
    let track = setup.track;
    let n_ws = setup.wheelset_x_m.len();
    if let Some(s) = h.samples.iter().find(|s| s.wheelsets.len() != n_ws) {
        return Err(CurvingError::WheelsetCount {
            history: s.wheelsets.len(),
            positions: n_ws,
        });
    }
    let segs = track.segments();
    // Curve index of each segment, and each curve's window and σ.
    let mut curve_of = vec![None; segs.len()];
    let mut windows = Vec::new();
    for (j, g) in segs.iter().enumerate() {
        if g.kind == SegmentKind::Curve {
            curve_of[j] = Some(windows.len());
            let w0 = g.s_start_m + ENTRY_FRACTION * g.length_m;
            windows.push((j, [w0, g.s_start_m + g.length_m]));
        }
    }
    let sigma = |j: usize| -segs[j].curvature_1_per_m[0].signum();
    let mut sums = vec![vec![Sums::default(); n_ws]; windows.len()];
    for s in &h.samples {
        for (w, (ws, &x)) in s.wheelsets.iter().zip(setup.wheelset_x_m).enumerate() {
            let sw = track.wrap_m(s.s_m + x);
            let j = track.at(sw).segment;
            let Some(c) = curve_of[j] else { continue };
            if sw < windows[c].1[0] {
                continue;
            }
            let sg = sigma(j);
            let acc = &mut sums[c][w];
            acc.n += 1;
            acc.psi += sg * ws.yaw_rad;
            acc.y += sg * ws.y_m;
            if let Some(b) = ws.bogie_yaw_rel_rad {
                acc.bogie -= sg * b;
                acc.nb += 1;
            }
            for (side, wh) in ws.wheels.iter().enumerate() {
                let a = &mut acc.wheel[side];
                if wh.q_n > 0.0 {
                    let yq = wh.y_n / wh.q_n;
                    a[0] += yq;
                    a[1] = if a[2] == 0.0 { yq } else { a[1].max(yq) };
                    a[2] += 1.0;
                }
                a[3] += wh.q_n;
                for p in wh.points.iter().flatten() {
                    a[4] += t_gamma(w, side, p).map_err(|message| CurvingError::TGamma {
                        wheel: wheel_label(w, side),
                        s_m: s.s_m,
                        message,
                    })?;
                }
            }
        }
    }
    let v = setup.speed_mps;
    Ok(windows
        .iter()
        .zip(&sums)
        .map(|(&(j, window_m), per_ws)| {
            let g = &segs[j];
            let sg = sigma(j);
            let mid = g.s_start_m + 0.5 * g.length_m;
            let mean = |sum: f64, n: f64| if n > 0.0 { sum / n } else { f64::NAN };
            CurveCurving {
                segment: j + 1,
                radius_m: 1.0 / g.curvature_1_per_m[0],
                // σ = −sgn κ and the superelevation is + right raised: outer raised is −σ·h.
                cant_mm: -sg * g.superelevation_m[0] * 1e3,
                speed_mps: v,
                cant_deficiency_mm: -sg * track.cant_deficiency_m(mid, v) * 1e3,
                window_m,
                wheelsets: per_ws
                    .iter()
                    .enumerate()
                    .map(|(w, a)| {
                        let n = a.n as f64;
                        WheelsetCurving {
                            wheelset: w + 1,
                            angle_of_attack_mrad: mean(a.psi, n) * 1e3,
                            y_mm: mean(a.y, n) * 1e3,
                            bogie_yaw_rel_mrad: mean(a.bogie, a.nb as f64) * 1e3,
                            samples: a.n,
                            wheels: std::array::from_fn(|side| {
                                let b = &a.wheel[side];
                                WheelCurving {
                                    wheel: wheel_label(w, side),
                                    // σ = +1 (right-hand curve): the left wheel is outer.
                                    outer: (side == 0) == (sg > 0.0),
                                    y_over_q_mean: mean(b[0], b[2]),
                                    y_over_q_max: if b[2] > 0.0 { b[1] } else { f64::NAN },
                                    q_mean_kn: mean(b[3], n) * 1e-3,
                                    t_gamma_mean_n: mean(b[4], n),
                                    lifted_samples: a.n - b[2] as usize,
                                }
                            }),
                        }
                    })
                    .collect(),
            }
        })
        .collect())
}

/// The wear's Tγ of a recorded point: [`PointWear`] on the wear run's defaults
/// ([`LongtermOptions::default`]: FASTSIM grid, law, wear grid), the scenario's material,
/// friction and rails (the same patch bound as the wear), the wheel's own profile. The wear it
/// deposits into its scratch accumulators is discarded; only Tγ is read.
#[derive(Debug, Clone)]
pub struct WearTGamma {
    pw: PointWear,
    profiles: Vec<[Profile; 2]>,
    accs: Vec<[WearAccumulator; 2]>,
    distance_m: f64,
    speed_mps: f64,
}

impl WearTGamma {
    /// The evaluator for the scenario's wheels at `speed_mps`, each sample standing for
    /// `distance_m` rolled (only the discarded mass depends on it).
    pub fn new(
        sc: &crate::dynamics::scenario::Scenario,
        speed_mps: f64,
        distance_m: f64,
    ) -> Result<Self, CurvingError> {
        let o = LongtermOptions::default();
        let setup = |e: String| CurvingError::Setup(e);
        let mut pw = PointWear::new(o.fastsim_grid, o.law, sc.contact.material, sc.contact.mu)
            .map_err(setup)?;
        pw.set_rails(&sc.rails).map_err(setup)?;
        let profiles: Vec<[Profile; 2]> = sc
            .wheels
            .iter()
            .map(|p| [p.left.clone(), p.right.clone()])
            .collect();
        let accs = profiles
            .iter()
            .map(|[l, r]| {
                let acc = |p: &Profile| WearAccumulator::new(p, o.grid_dy_m);
                Ok([acc(l)?, acc(r)?])
            })
            .collect::<Result<_, crate::wear::WearError>>()
            .map_err(|e| setup(e.to_string()))?;
        Ok(Self {
            pw,
            profiles,
            accs,
            distance_m,
            speed_mps,
        })
    }

    /// Tγ of point `p` on wheel `side` of wheelset `w` (N; 0 for an unloaded point).
    pub fn eval(&mut self, w: usize, side: usize, p: &PointSample) -> Result<f64, String> {
        let lp = LoadedPoint::of_sample(p);
        let (profile, acc) = (&self.profiles[w][side], &mut self.accs[w][side]);
        let (d, v) = (self.distance_m, self.speed_mps);
        self.pw
            .add_on(acc, profile, side, &lp, p.patch_axes_m, d, v)?;
        Ok(self.pw.last_friction_work_n())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::history::{Sample, WheelSample, WheelsetSample};

    fn wheelset(yaw_rad: f64, y_m: f64, y_n: [f64; 2], q_n: [f64; 2]) -> WheelsetSample {
        let wheel = |i: usize| WheelSample {
            points: [None; crate::wheel_rail::rigid::MAX_POINTS],
            y_n: y_n[i],
            q_n: q_n[i],
        };
        WheelsetSample {
            y_m,
            yaw_rad,
            y_rel_m: y_m,
            y_rate_mps: 0.0,
            z_rate_mps: 0.0,
            yaw_rate_rad_s: 0.0,
            roll_rate_rad_s: 0.0,
            spin_rad_s: 0.0,
            curvature_1_per_m: 0.0,
            wheels: [wheel(0), wheel(1)],
            lenoir_n: [[0.0; 3]; 2],
            lenoir_elastic_n: [[0.0; 3]; 2],
            lenoir_bound_n: [[0.0; 3]; 2],
            bogie_yaw_rel_rad: None,
            bowl_friction_ratio: None,
        }
    }

    /// A right-hand curve body on [20, 70] m: only samples of a wheelset at s + x in
    /// [30, 70] m count (the first 20 % is the entry), and a right-hand curve's σ = +1 makes
    /// the yaw and y their own signs; the left wheel is the outer one; a lifted wheel is left
    /// out of Y/Q but not of Q.
    #[test]
    fn window_is_the_body_after_its_first_fifth_and_signs_follow_the_curve() {
        let toml = "name = \"t\"\n[[segment]]\ntype = \"straight\"\nlength_m = 20\n\
                    [[segment]]\ntype = \"curve\"\nlength_m = 50\nradius_m = -500\n\
                    superelevation_mm = -100\n[[segment]]\ntype = \"straight\"\nlength_m = 30\n";
        let track = Track::from_toml_str(toml, std::path::Path::new("")).unwrap();
        // Wheelset 1 at +5 m, wheelset 2 at −5 m; samples every metre of the reference.
        let x = [5.0, -5.0];
        let samples = (0..100)
            .map(|k| Sample {
                t_s: k as f64,
                s_m: k as f64,
                curvature_1_per_m: 0.0,
                wheelsets: vec![
                    wheelset(2e-3, 4e-3, [20e3, -5e3], [100e3, 80e3]),
                    wheelset(-1e-3, 1e-3, [1e4, 0.0], [9e4, 9e4 * f64::from(k != 40)]),
                ],
            })
            .collect();
        let h = TimeHistory { samples };
        let (track, wheelset_x_m, speed_mps) = (&track, &x[..], 20.0);
        let setup = CurvingSetup {
            track,
            wheelset_x_m,
            speed_mps,
        };
        let c = curving(&h, &setup, |_, _, _| Ok(1.0)).unwrap();
        assert_eq!(c.len(), 1);
        let c = &c[0];
        assert_eq!((c.segment, c.radius_m, c.cant_mm), (2, -500.0, 100.0));
        // s + x in [30, 70): 40 samples each (s = 25..64 and 35..74; 70 is the next segment).
        assert_eq!(c.wheelsets[0].samples, 40);
        assert_eq!(c.wheelsets[1].samples, 40);
        assert!((c.wheelsets[0].angle_of_attack_mrad - 2.0).abs() < 1e-12);
        assert!((c.wheelsets[0].y_mm - 4.0).abs() < 1e-12);
        assert!((c.wheelsets[1].angle_of_attack_mrad + 1.0).abs() < 1e-12);
        let [l, r] = &c.wheelsets[0].wheels;
        assert!(l.outer && !r.outer && l.wheel == "1L" && r.wheel == "1R");
        assert!((l.y_over_q_mean - 0.2).abs() < 1e-12 && (l.q_mean_kn - 100.0).abs() < 1e-9);
        let r2 = &c.wheelsets[1].wheels[1];
        assert_eq!(r2.lifted_samples, 1);
        assert!((r2.q_mean_kn - 90.0 * 39.0 / 40.0).abs() < 1e-9);
        assert_eq!(l.t_gamma_mean_n, 0.0, "no point was loaded: Tγ is 0");
        // e V²/(g R) − cant.
        let d = 1.5 * 400.0 / (crate::track::GRAVITY_MPS2 * 500.0) * 1e3 - 100.0;
        assert!((c.cant_deficiency_mm - d).abs() < 1e-9, "{c:?}");
    }
}
