//! Grouping a time history into classes for the statistical methods I–IV (SPEC §7).
//!
//! Each sample of one wheelset is reduced to its parameter vector p = (Y_rel, y, ψ, ẏ, ż, ψ̇, θ̇,
//! ω, κ, N_L, N_R) — the kinematics from which the creepages are recomputed on the current
//! profile, and the wheel normal loads. A class carries a representative vector and its sample
//! count (its weight: the class's share of the lap's distance):
//! - I `constant`: one class, the mean of all samples;
//! - II `fixed-interval`: classes [k·w, (k+1)·w) of width w in Y_rel, means;
//! - III `time-classes`: consecutive groups of s samples in time order, means;
//! - IV `lateral-classes`: samples sorted by Y_rel, groups of s samples, component-wise medians.

use super::method::{ClassOptions, Method};
use crate::dynamics::TimeHistory;
use crate::wheel_rail::kinematics::WheelsetMotion;

const NP: usize = 11;

/// One class of samples of one wheelset.
#[derive(Debug, Clone, Copy)]
pub struct ClassState {
    /// Lateral displacement relative to the rails (m): the geometry-table argument.
    pub y_rel_m: f64,
    /// Kinematics for the creepages.
    pub motion: WheelsetMotion,
    /// Normal load of the left and right wheel (N).
    pub wheel_load_n: [f64; 2],
    /// Number of samples in the class.
    pub count: usize,
    /// Smallest and largest Y_rel of the class's samples (m).
    pub y_range_m: (f64, f64),
}

fn params(h: &TimeHistory, w: usize) -> Vec<[f64; NP]> {
    h.samples
        .iter()
        .map(|s| {
            let ws = &s.wheelsets[w];
            [
                ws.y_rel_m,
                ws.y_m,
                ws.yaw_rad,
                ws.y_rate_mps,
                ws.z_rate_mps,
                ws.yaw_rate_rad_s,
                ws.roll_rate_rad_s,
                ws.spin_rad_s,
                ws.curvature_1_per_m,
                ws.wheels[0].normal_n(),
                ws.wheels[1].normal_n(),
            ]
        })
        .collect()
}

fn mean(group: &[[f64; NP]]) -> [f64; NP] {
    let n = group.len() as f64;
    std::array::from_fn(|k| group.iter().map(|p| p[k]).sum::<f64>() / n)
}

fn median(group: &[[f64; NP]], scratch: &mut Vec<f64>) -> [f64; NP] {
    std::array::from_fn(|k| {
        scratch.clear();
        scratch.extend(group.iter().map(|p| p[k]));
        scratch.sort_by(f64::total_cmp);
        let n = scratch.len();
        if n % 2 == 1 {
            scratch[n / 2]
        } else {
            0.5 * (scratch[n / 2 - 1] + scratch[n / 2])
        }
    })
}

fn state(p: [f64; NP], group: &[[f64; NP]], speed_mps: f64) -> ClassState {
    let lo = group.iter().map(|q| q[0]).fold(f64::INFINITY, f64::min);
    let hi = group.iter().map(|q| q[0]).fold(f64::NEG_INFINITY, f64::max);
    ClassState {
        y_rel_m: p[0],
        motion: WheelsetMotion {
            speed_mps,
            y_m: p[1],
            yaw_rad: p[2],
            y_rate_mps: p[3],
            z_rate_mps: p[4],
            yaw_rate_rad_s: p[5],
            roll_rate_rad_s: p[6],
            spin_rad_s: p[7],
            curvature_1_per_m: p[8],
        },
        wheel_load_n: [p[9], p[10]],
        count: group.len(),
        y_range_m: (lo, hi),
    }
}

/// The classes of wheelset `w` (0 = leading) of history `h` for a class-based `method`
/// (an empty list for the other methods or an empty history).
pub fn build_classes(
    h: &TimeHistory,
    w: usize,
    method: Method,
    opts: &ClassOptions,
    speed_mps: f64,
) -> Vec<ClassState> {
    let mut p = params(h, w);
    if p.is_empty() {
        return Vec::new();
    }
    let mut scratch = Vec::new();
    match method {
        Method::Constant => vec![state(mean(&p), &p, speed_mps)],
        Method::FixedInterval => {
            p.sort_by(|a, b| a[0].total_cmp(&b[0]));
            let bin = |q: &[f64; NP]| (q[0] / opts.width_m).floor() as i64;
            p.chunk_by(|a, b| bin(a) == bin(b))
                .map(|g| state(mean(g), g, speed_mps))
                .collect()
        }
        Method::TimeClasses => p
            .chunks(opts.samples_per_class(p.len()))
            .map(|g| state(mean(g), g, speed_mps))
            .collect(),
        Method::LateralClasses => {
            p.sort_by(|a, b| a[0].total_cmp(&b[0]));
            p.chunks(opts.samples_per_class(p.len()))
                .map(|g| state(median(g, &mut scratch), g, speed_mps))
                .collect()
        }
        Method::ClosedLoop | Method::RealTime => Vec::new(),
    }
}

/// The class of every sample of wheelset `w` (time order): the index into what
/// [`build_classes`] returns for the same arguments (same sort, same grouping; ties in Y keep time
/// order in both, the sorts being stable). Empty for the methods without classes.
pub fn class_of_samples(
    h: &TimeHistory,
    w: usize,
    method: Method,
    opts: &ClassOptions,
) -> Vec<usize> {
    let n = h.samples.len();
    let y = |k: usize| h.samples[k].wheelsets[w].y_rel_m;
    let mut order: Vec<usize> = (0..n).collect();
    let mut of = vec![0usize; n];
    match method {
        Method::Constant => {}
        Method::TimeClasses => {
            let size = opts.samples_per_class(n);
            for (k, c) in of.iter_mut().enumerate() {
                *c = k / size;
            }
        }
        Method::FixedInterval => {
            order.sort_by(|&a, &b| y(a).total_cmp(&y(b)));
            let bin = |k: usize| (y(k) / opts.width_m).floor() as i64;
            let mut class = 0;
            for (i, &k) in order.iter().enumerate() {
                if i > 0 && bin(k) != bin(order[i - 1]) {
                    class += 1;
                }
                of[k] = class;
            }
        }
        Method::LateralClasses => {
            order.sort_by(|&a, &b| y(a).total_cmp(&y(b)));
            let size = opts.samples_per_class(n);
            for (i, &k) in order.iter().enumerate() {
                of[k] = i / size;
            }
        }
        Method::ClosedLoop | Method::RealTime => return Vec::new(),
    }
    of
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{Sample, WheelSample, WheelsetSample};

    fn history(ys: &[f64]) -> TimeHistory {
        let wheel = WheelSample {
            points: [None; crate::wheel_rail::rigid::MAX_POINTS],
            y_n: 0.0,
            q_n: 0.0,
        };
        TimeHistory {
            samples: ys
                .iter()
                .enumerate()
                .map(|(i, &y)| Sample {
                    t_s: i as f64,
                    s_m: i as f64,
                    curvature_1_per_m: 0.0,
                    wheelsets: vec![WheelsetSample {
                        y_m: y,
                        yaw_rad: 0.0,
                        y_rel_m: y,
                        y_rate_mps: 0.0,
                        z_rate_mps: 0.0,
                        yaw_rate_rad_s: 0.0,
                        roll_rate_rad_s: 0.0,
                        spin_rad_s: 0.0,
                        curvature_1_per_m: 0.0,
                        wheels: [wheel, wheel],
                        lenoir_n: [[0.0; 3]; 2],
                        lenoir_elastic_n: [[0.0; 3]; 2],
                        lenoir_bound_n: [[0.0; 3]; 2],
                        bogie_yaw_rel_rad: None,
                        bowl_friction_ratio: None,
                    }],
                })
                .collect(),
        }
    }

    /// The four class methods.
    const CLASS_METHODS: [Method; 4] = [
        Method::Constant,
        Method::FixedInterval,
        Method::TimeClasses,
        Method::LateralClasses,
    ];

    /// The Y of a lap of 203 samples sweeping ±1 mm unevenly (m).
    fn sine_ys() -> Vec<f64> {
        (0..203).map(|i| 1e-3 * (0.37 * i as f64).sin()).collect()
    }

    /// Every method's classes hold every sample exactly once (the class weights sum to the lap).
    #[test]
    fn class_counts_sum_to_the_sample_count() {
        let ys = sine_ys();
        let h = history(&ys);
        for m in CLASS_METHODS {
            let c = build_classes(&h, 0, m, &ClassOptions::default(), 40.0);
            assert_eq!(c.iter().map(|c| c.count).sum::<usize>(), 203, "{m:?}");
        }
    }

    /// Method IV takes medians of Y-sorted groups: for Y = 0..9 mm in groups of 5 the medians
    /// are 2 and 7 mm exactly; method II puts each class's mean inside its bin.
    #[test]
    fn lateral_classes_take_medians_and_bins_hold_their_means() {
        let ys: Vec<f64> = [9, 3, 0, 7, 1, 8, 2, 6, 4, 5]
            .iter()
            .map(|&v| v as f64 * 1e-3)
            .collect();
        let h = history(&ys);
        let o = ClassOptions {
            size: Some(5),
            ..Default::default()
        };
        let c = build_classes(&h, 0, Method::LateralClasses, &o, 40.0);
        assert_eq!(c.len(), 2);
        assert!((c[0].y_rel_m - 2e-3).abs() < 1e-15 && (c[1].y_rel_m - 7e-3).abs() < 1e-15);
        let o = ClassOptions {
            width_m: 2.5e-3,
            ..Default::default()
        };
        for c in build_classes(&h, 0, Method::FixedInterval, &o, 40.0) {
            let k = (c.y_range_m.0 / 2.5e-3).floor();
            assert!(c.y_rel_m >= k * 2.5e-3 && c.y_rel_m < (k + 1.0) * 2.5e-3);
        }
    }

    /// Every sample's class holds it: per method the class sizes from the membership are the
    /// classes' counts, and each sample's Y lies in its class's Y range (exact comparisons: the
    /// same numbers, only grouped).
    #[test]
    fn class_of_samples_matches_the_classes() {
        let ys = sine_ys();
        let h = history(&ys);
        for m in CLASS_METHODS {
            let o = ClassOptions::default();
            let c = build_classes(&h, 0, m, &o, 40.0);
            let of = class_of_samples(&h, 0, m, &o);
            let mut counts = vec![0usize; c.len()];
            for (k, &j) in of.iter().enumerate() {
                counts[j] += 1;
                let (lo, hi) = c[j].y_range_m;
                assert!(ys[k] >= lo && ys[k] <= hi, "{m:?}: sample {k}");
            }
            assert_eq!(
                counts,
                c.iter().map(|c| c.count).collect::<Vec<_>>(),
                "{m:?}"
            );
        }
    }
}
