//! Where a run's wear comes from along the line: the lap a wear run evaluated last, sample by
//! sample and wheel by wheel, aggregated over the track's layout segments (straight, clothoid,
//! curve of radius R).
//!
//! Per sample k and wheel: the frictional work per metre rolled `Tγ_k = Σ_patches Σ_e |τ_e|·|s_e|·A_e`
//! (N, [`crate::contact::FastsimWorkspace::friction_work_n`] after each patch's solve) and the
//! mass the wear law removed, `m_k` (mg over the distance the sample stands for). Per segment j
//! (the samples whose wrapped position falls in it): `Tγ_mean = Σ_k Tγ_k / n_j` (samples are
//! equally spaced in time at constant speed, so this is the distance average), `Tγ_max`, the mass
//! per lap `Σ_k m_k / laps` and its share of the wheel's lap total. The records are taken while
//! the wear is computed (no second contact solve): the closed loop's lap, the class methods'
//! lap (each sample carries its class's values, the class's mass split evenly over its samples),
//! the real-time method's last (possibly fractional) lap.
//!
//! Where the trace comes from a time history, each wheel's row also carries its wheelset's state
//! over the segment: the mean lateral displacement relative to the rails, the mean yaw relative
//! to the track (the angle of attack, signed as the history's yaw), and per direction x, y the
//! share of samples in which the wheel's Lenoir-link axlebox friction slides: the transmitted
//! friction force at its bound, |F| ≥ 0.99·B (`dynamics::lenoir`: below the stick limit f₀·B
//! the slider does not move at all; the share between is the ramp). Empty without Lenoir links.
//! Likewise the yaw of the wheelset's bogie relative to the carbody and the share of samples its
//! centre bowl's yaw friction (plate and side bearers) slides; empty without a bowl.

use super::error::wheel_label;
use crate::dynamics::TimeHistory;
use crate::track::{SegmentKind, Track};

/// What one wheel did at one sample.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SampleWear {
    /// Frictional work per metre rolled, summed over the wheel's loaded patches (N).
    pub t_gamma_n: f64,
    /// Mass removed over the distance the sample stands for (mg).
    pub mass_mg: f64,
}

impl SampleWear {
    /// Adds one patch's work and mass.
    pub fn add(&mut self, t_gamma_n: f64, mass_mg: f64) {
        self.t_gamma_n += t_gamma_n;
        self.mass_mg += mass_mg;
    }
}

/// The evaluated lap: sample positions and, per wheel (wheelset-major: 1L, 1R, 2L, …), what each
/// sample did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LapTrace {
    /// Position of each sample along the track (m; wrapped onto the layout when aggregated).
    pub s_m: Vec<f64>,
    /// Track curvature at each sample (1/m), for the figure.
    pub curvature_1_per_m: Vec<f64>,
    /// `wheels[2·w + side][k]`: wheelset w, side (0 left), sample k.
    pub wheels: Vec<Vec<SampleWear>>,
    /// `y_rel_m[w][k]`: lateral displacement of wheelset w relative to the rails (m), when the
    /// trace comes from a time history (empty otherwise).
    pub y_rel_m: Vec<Vec<f64>>,
    /// `yaw_rad[w][k]`: yaw of wheelset w relative to the track (rad), with `y_rel_m`.
    pub yaw_rad: Vec<Vec<f64>>,
    /// `lenoir_ratio[2·w + side][k]`: the wheel's axlebox Lenoir friction |F|/B in x and y
    /// (None where the bound is zero: no Lenoir link), with `y_rel_m`.
    pub lenoir_ratio: Vec<Vec<[Option<f64>; 2]>>,
    /// `bogie_yaw_rad[w][k]`: yaw of wheelset w's bogie relative to the carbody (rad; None
    /// without a centre bowl), with `y_rel_m`.
    pub bogie_yaw_rad: Vec<Vec<Option<f64>>>,
    /// `bowl_ratio[w][k]`: that bogie's centre-bowl yaw friction |M|/B (None without a bowl).
    pub bowl_ratio: Vec<Vec<Option<f64>>>,
    /// Class methods: `classes[w][c][side]`, what class c of wheelset w did over the lap (its
    /// Tγ and its whole mass); empty for the other methods.
    pub classes: Vec<Vec<[SampleWear; 2]>>,
    /// Laps the recorded masses cover (1, or the real-time method's last fraction).
    pub laps: f64,
}

impl LapTrace {
    /// An empty trace for `n_wheels` wheels over samples at `s_m` with curvature `curvature`.
    pub fn new(s_m: Vec<f64>, curvature: Vec<f64>, n_wheels: usize, laps: f64) -> Self {
        let n = s_m.len();
        Self {
            s_m,
            curvature_1_per_m: curvature,
            wheels: vec![vec![SampleWear::default(); n]; n_wheels],
            y_rel_m: Vec::new(),
            yaw_rad: Vec::new(),
            lenoir_ratio: Vec::new(),
            bogie_yaw_rad: Vec::new(),
            bowl_ratio: Vec::new(),
            classes: Vec::new(),
            laps,
        }
    }

    /// An empty trace over the samples of `h`.
    pub fn of_history(h: &TimeHistory, n_wheels: usize, laps: f64) -> Self {
        let mut t = Self::new(
            h.samples.iter().map(|s| s.s_m).collect(),
            h.samples.iter().map(|s| s.curvature_1_per_m).collect(),
            n_wheels,
            laps,
        );
        t.y_rel_m = (0..n_wheels / 2)
            .map(|w| h.samples.iter().map(|s| s.wheelsets[w].y_rel_m).collect())
            .collect();
        t.yaw_rad = (0..n_wheels / 2)
            .map(|w| h.samples.iter().map(|s| s.wheelsets[w].yaw_rad).collect())
            .collect();
        let per_wheelset = |f: &dyn Fn(&crate::dynamics::WheelsetSample) -> Option<f64>| {
            (0..n_wheels / 2)
                .map(|w| h.samples.iter().map(|s| f(&s.wheelsets[w])).collect())
                .collect::<Vec<Vec<Option<f64>>>>()
        };
        t.bogie_yaw_rad = per_wheelset(&|ws| ws.bogie_yaw_rel_rad);
        t.bowl_ratio = per_wheelset(&|ws| ws.bowl_friction_ratio);
        t.lenoir_ratio = (0..n_wheels)
            .map(|k| {
                h.samples
                    .iter()
                    .map(|s| {
                        let ws = &s.wheelsets[k / 2];
                        let (f, b) = (ws.lenoir_n[k % 2], ws.lenoir_bound_n[k % 2]);
                        std::array::from_fn(|d| (b[d] > 0.0).then(|| f[d].abs() / b[d]))
                    })
                    .collect()
            })
            .collect();
        t
    }

    /// The class methods' lap: every sample of wheelset w takes its class's values,
    /// `class_of[w][k]` the class of sample k and `class_wear[w][c][side]` what class c did
    /// over its whole weight, its mass split evenly over its `count` samples.
    pub fn from_classes(
        h: &TimeHistory,
        class_of: &[Vec<usize>],
        class_wear: &[Vec<[SampleWear; 2]>],
        counts: &[Vec<usize>],
    ) -> Self {
        let mut t = Self::of_history(h, 2 * class_of.len(), 1.0);
        for (w, of) in class_of.iter().enumerate() {
            for (k, &c) in of.iter().enumerate() {
                for (side, cw) in class_wear[w][c].iter().enumerate() {
                    t.wheels[2 * w + side][k] = SampleWear {
                        t_gamma_n: cw.t_gamma_n,
                        mass_mg: cw.mass_mg / counts[w][c].max(1) as f64,
                    };
                }
            }
        }
        t.classes = class_wear.to_vec();
        t
    }

    /// Share of class c of wheelset w in the wheel `side`'s lap mass (0–1; NaN without wear).
    pub fn class_share(&self, w: usize, c: usize, side: usize) -> f64 {
        let total = self.mass_mg_per_lap(2 * w + side);
        let m = self.classes[w][c][side].mass_mg / self.laps;
        if total > 0.0 { m / total } else { f64::NAN }
    }

    /// Lap average of Tγ of wheel `k` (N): the mean over the samples.
    pub fn t_gamma_mean_n(&self, k: usize) -> f64 {
        let w = &self.wheels[k];
        w.iter().map(|s| s.t_gamma_n).sum::<f64>() / w.len().max(1) as f64
    }

    /// Mass of wheel `k` per lap (mg).
    pub fn mass_mg_per_lap(&self, k: usize) -> f64 {
        self.wheels[k].iter().map(|s| s.mass_mg).sum::<f64>() / self.laps
    }
}

/// One row of `sections.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionRow {
    /// Segment number in travel order, from 1.
    pub segment: usize,
    /// `straight`, `clothoid` or `curve`.
    pub kind: &'static str,
    /// Signed radius of a curve (m, positive = left), `None` otherwise.
    pub radius_m: Option<f64>,
    /// Segment length (m).
    pub length_m: f64,
    /// Wheel label (`1L`, `1R`, …).
    pub wheel: String,
    /// Mean Tγ over the segment's samples (N; NaN when no sample fell in it).
    pub t_gamma_mean_n: f64,
    /// Largest Tγ over the segment's samples (N; NaN when none).
    pub t_gamma_max_n: f64,
    /// Mass removed per lap in the segment (mg).
    pub mass_mg_per_lap: f64,
    /// The segment's share of the wheel's lap mass (0–1; NaN when the wheel did not wear).
    pub share_of_wear: f64,
    /// Mean lateral displacement of the wheel's wheelset relative to the rails (mm; NaN without
    /// a time history or sample).
    pub y_mm_mean: f64,
    /// Mean yaw of the wheelset relative to the track, the angle of attack (mrad; NaN as above).
    pub angle_of_attack_mrad_mean: f64,
    /// Share of the samples in which the wheel's axlebox Lenoir friction slides in x and in y
    /// (|F| ≥ [`LENOIR_SLIDING_RATIO`]·B; NaN without Lenoir links).
    pub lenoir_slip_share: [f64; 2],
    /// Mean yaw of the wheelset's bogie relative to the carbody (mrad; NaN without a bowl).
    pub bogie_yaw_mrad_mean: f64,
    /// Share of the samples in which that bogie's centre-bowl friction slides (|M| ≥
    /// [`LENOIR_SLIDING_RATIO`]·B; NaN without a bowl).
    pub bowl_slip_share: f64,
}

/// A Lenoir friction direction counts as sliding at |F| ≥ this × its bound (module doc).
pub const LENOIR_SLIDING_RATIO: f64 = 0.99;

/// The `sections.csv` header.
pub const SECTIONS_HEADER: [&str; 15] = [
    "segment",
    "kind",
    "radius_m",
    "length_m",
    "wheel",
    "t_gamma_mean_n",
    "t_gamma_max_n",
    "mass_mg_per_lap",
    "share_of_wear",
    "y_mm_mean",
    "angle_of_attack_mrad_mean",
    "lenoir_x_slip_share",
    "lenoir_y_slip_share",
    "bogie_yaw_mrad_mean",
    "bowl_slip_share",
];

fn kind_name(k: SegmentKind) -> &'static str {
    match k {
        SegmentKind::Straight => "straight",
        SegmentKind::Clothoid => "clothoid",
        SegmentKind::Curve => "curve",
    }
}

/// The trace aggregated per segment of `track` and wheel: segment-major, wheels in trace order.
/// A wheel's sample counts in the segment under its own wheelset: at `s + x_w`, s the sample's
/// vehicle reference position and `wheelset_x_m[w]` the wheelset's longitudinal position
/// relative to it (+ forward; 0 for a wheelset missing from the slice). The Y25's wheelsets are
/// 6.2 and 8.0 m from the wagon's centre, longer than a short transition.
pub fn sections(trace: &LapTrace, track: &Track, wheelset_x_m: &[f64]) -> Vec<SectionRow> {
    let segs = track.segments();
    let n_ws = trace.wheels.len().div_ceil(2);
    let seg_of: Vec<Vec<usize>> = (0..n_ws)
        .map(|w| {
            let x = wheelset_x_m.get(w).copied().unwrap_or(0.0);
            trace.s_m.iter().map(|&s| track.at(s + x).segment).collect()
        })
        .collect();
    let mut rows = Vec::with_capacity(segs.len() * trace.wheels.len());
    for (j, g) in segs.iter().enumerate() {
        for (k, w) in trace.wheels.iter().enumerate() {
            let (mut n, mut sum, mut max, mut mass) = (0usize, 0.0, f64::NAN, 0.0);
            let (mut y, mut yaw) = (0.0, 0.0);
            let (mut slid, mut with_link) = ([0usize; 2], [0usize; 2]);
            let (mut bogie_yaw, mut bowl_slid, mut with_bowl) = (0.0, 0usize, 0usize);
            let states = !trace.y_rel_m.is_empty();
            for (i, (s, _)) in w
                .iter()
                .zip(&seg_of[k / 2])
                .enumerate()
                .filter(|(_, (_, seg))| **seg == j)
            {
                if states {
                    y += trace.y_rel_m[k / 2][i];
                    yaw += trace.yaw_rad[k / 2][i];
                    if let (Some(r), Some(b)) =
                        (trace.bowl_ratio[k / 2][i], trace.bogie_yaw_rad[k / 2][i])
                    {
                        with_bowl += 1;
                        bowl_slid += usize::from(r >= LENOIR_SLIDING_RATIO);
                        bogie_yaw += b;
                    }
                    for (d, r) in trace.lenoir_ratio[k][i].iter().enumerate() {
                        if let Some(r) = r {
                            with_link[d] += 1;
                            slid[d] += usize::from(*r >= LENOIR_SLIDING_RATIO);
                        }
                    }
                }
                n += 1;
                sum += s.t_gamma_n;
                max = if n == 1 {
                    s.t_gamma_n
                } else {
                    max.max(s.t_gamma_n)
                };
                mass += s.mass_mg;
            }
            let total = trace.mass_mg_per_lap(k);
            let mass = mass / trace.laps;
            rows.push(SectionRow {
                segment: j + 1,
                kind: kind_name(g.kind),
                radius_m: g.radius_m(),
                length_m: g.length_m,
                wheel: wheel_label(k / 2, k % 2),
                t_gamma_mean_n: if n > 0 { sum / n as f64 } else { f64::NAN },
                t_gamma_max_n: max,
                mass_mg_per_lap: mass,
                share_of_wear: if total > 0.0 { mass / total } else { f64::NAN },
                y_mm_mean: mean_of(y * 1e3, if states { n } else { 0 }),
                angle_of_attack_mrad_mean: mean_of(yaw * 1e3, if states { n } else { 0 }),
                lenoir_slip_share: std::array::from_fn(|d| mean_of(slid[d] as f64, with_link[d])),
                bogie_yaw_mrad_mean: mean_of(bogie_yaw * 1e3, with_bowl),
                bowl_slip_share: mean_of(bowl_slid as f64, with_bowl),
            });
        }
    }
    rows
}

fn mean_of(sum: f64, n: usize) -> f64 {
    if n > 0 { sum / n as f64 } else { f64::NAN }
}

/// Histogram of `y_m` in bins of `bin_m` aligned on multiples of it: (lower edge, upper edge,
/// count) from the lowest to the highest occupied bin, empty bins included.
pub fn histogram(y_m: &[f64], bin_m: f64) -> Vec<(f64, f64, usize)> {
    let bin = |y: f64| (y / bin_m).floor() as i64;
    let (Some(lo), Some(hi)) = (
        y_m.iter().filter(|v| v.is_finite()).map(|&y| bin(y)).min(),
        y_m.iter().filter(|v| v.is_finite()).map(|&y| bin(y)).max(),
    ) else {
        return Vec::new();
    };
    let mut counts = vec![0usize; (hi - lo + 1) as usize];
    for &y in y_m.iter().filter(|v| v.is_finite()) {
        counts[(bin(y) - lo) as usize] += 1;
    }
    counts
        .into_iter()
        .enumerate()
        .map(|(i, n)| {
            let b = (lo + i as i64) as f64;
            (b * bin_m, (b + 1.0) * bin_m, n)
        })
        .collect()
}

/// `sections.csv` rows as text fields (empty radius for non-curves, empty for NaN).
pub fn section_fields(rows: &[SectionRow]) -> Vec<Vec<String>> {
    let f = |v: f64| {
        if v.is_finite() {
            format!("{v}")
        } else {
            String::new()
        }
    };
    rows.iter()
        .map(|r| {
            vec![
                r.segment.to_string(),
                r.kind.to_string(),
                r.radius_m.map_or(String::new(), f),
                f(r.length_m),
                r.wheel.clone(),
                f(r.t_gamma_mean_n),
                f(r.t_gamma_max_n),
                f(r.mass_mg_per_lap),
                f(r.share_of_wear),
                f(r.y_mm_mean),
                f(r.angle_of_attack_mrad_mean),
                f(r.lenoir_slip_share[0]),
                f(r.lenoir_slip_share[1]),
                f(r.bogie_yaw_mrad_mean),
                f(r.bowl_slip_share),
            ]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    const LINE: &str = "name = \"t\"\n\
        [[segment]]\ntype = \"straight\"\nlength_m = 100\n\
        [[segment]]\ntype = \"clothoid\"\nlength_m = 50\n\
        [[segment]]\ntype = \"curve\"\nlength_m = 200\nradius_m = 500\nsuperelevation_mm = 100\n\
        [[segment]]\ntype = \"clothoid\"\nlength_m = 50\n\
        [[segment]]\ntype = \"straight\"\nlength_m = 100\n";

    /// A trace every metre of `track` (samples at s + 0.5 m), wheel 0 wearing 1 mg and Tγ = s
    /// at each, wheel 1 twice that.
    fn trace(track: &Track) -> LapTrace {
        let s: Vec<f64> = (0..track.length_m() as usize)
            .map(|i| i as f64 + 0.5)
            .collect();
        let mut t = LapTrace::new(s.clone(), vec![0.0; s.len()], 2, 1.0);
        for (k, &x) in s.iter().enumerate() {
            t.wheels[0][k].add(x, 1.0);
            t.wheels[1][k].add(2.0 * x, 2.0);
        }
        t
    }

    /// A wheel's sample counts where its wheelset is: wheel 0 of wheelset 1 wears only while the
    /// vehicle reference is on the curve (s in [150, 350) m); with the wheelset 50 m ahead, 150 of
    /// those 200 samples are on the curve and 50 on the clothoid after it (shares 0.75 / 0.25),
    /// where at x = 0 the curve holds all of it.
    #[test]
    fn a_wheel_wears_the_segment_under_its_own_wheelset() {
        let track = Track::from_toml_str(LINE, Path::new("")).unwrap();
        let mut t = trace(&track);
        for (k, w) in t.wheels[0].iter_mut().enumerate() {
            let s = t.s_m[k];
            *w = SampleWear::default();
            if (150.0..350.0).contains(&s) {
                w.add(1.0, 1.0);
            }
        }
        let share = |rows: &[SectionRow], seg: usize| {
            rows.iter()
                .find(|r| r.segment == seg && r.wheel == "1L")
                .map(|r| r.share_of_wear)
                .unwrap()
        };
        let at_ref = sections(&t, &track, &[0.0]);
        assert_eq!(share(&at_ref, 3), 1.0);
        let ahead = sections(&t, &track, &[50.0]);
        assert_eq!(share(&ahead, 3), 0.75);
        assert_eq!(share(&ahead, 4), 0.25);
    }

    /// The wheelset's state averages over the segment's own samples: on the curve (s in
    /// [150, 350) m) the wheelset sits 4 mm out at 3 mrad, its bogie yawed 1 mrad against the
    /// body with the bowl sliding, elsewhere at 1 mm and 0 with the bowl at half its bound; the left
    /// axlebox's lateral friction is at its bound (ratio 1) on the curve's first half only and
    /// its longitudinal one at 0.98 (the stick-slip ramp, below the 0.99 of sliding), so the
    /// shares are exact fractions of whole samples. The right wheel has no link (zero bound):
    /// NaN, written as an empty field. A trace without states leaves all four NaN.
    #[test]
    fn wheelset_states_average_over_each_segment() {
        let track = Track::from_toml_str(LINE, Path::new("")).unwrap();
        let mut t = trace(&track);
        let on_curve: Vec<bool> = t.s_m.iter().map(|s| (150.0..350.0).contains(s)).collect();
        t.y_rel_m = vec![
            on_curve
                .iter()
                .map(|&c| if c { 4e-3 } else { 1e-3 })
                .collect(),
        ];
        t.yaw_rad = vec![
            on_curve
                .iter()
                .map(|&c| if c { 3e-3 } else { 0.0 })
                .collect(),
        ];
        t.lenoir_ratio = vec![
            t.s_m
                .iter()
                .map(|&s| {
                    [
                        Some(0.98),
                        Some(if (150.0..250.0).contains(&s) {
                            1.0
                        } else {
                            0.3
                        }),
                    ]
                })
                .collect(),
            vec![[None; 2]; t.s_m.len()],
        ];
        t.bogie_yaw_rad = vec![
            on_curve
                .iter()
                .map(|&c| Some(if c { 1e-3 } else { 0.0 }))
                .collect(),
        ];
        t.bowl_ratio = vec![
            on_curve
                .iter()
                .map(|&c| Some(if c { 1.0 } else { 0.5 }))
                .collect(),
        ];
        let rows = sections(&t, &track, &[0.0]);
        let row = |seg: usize, wheel: &str| {
            rows.iter()
                .find(|r| r.segment == seg && r.wheel == wheel)
                .unwrap()
        };
        let curve = row(3, "1L");
        assert!((curve.y_mm_mean - 4.0).abs() < 1e-12, "{curve:?}");
        assert!((curve.angle_of_attack_mrad_mean - 3.0).abs() < 1e-12);
        assert_eq!(curve.lenoir_slip_share, [0.0, 0.5]);
        assert!((curve.bogie_yaw_mrad_mean - 1.0).abs() < 1e-12);
        assert_eq!(curve.bowl_slip_share, 1.0);
        assert_eq!(row(1, "1L").bowl_slip_share, 0.0);
        let straight = row(1, "1L");
        assert!((straight.y_mm_mean - 1.0).abs() < 1e-12);
        assert_eq!(straight.angle_of_attack_mrad_mean, 0.0);
        assert_eq!(straight.lenoir_slip_share, [0.0, 0.0]);
        assert!(row(3, "1R").lenoir_slip_share.iter().all(|v| v.is_nan()));
        let fields = section_fields(&rows);
        assert_eq!(fields[0].len(), SECTIONS_HEADER.len());
        let r3 = rows
            .iter()
            .position(|r| r.segment == 3 && r.wheel == "1R")
            .unwrap();
        assert_eq!(fields[r3][11], "");
        let bare = sections(&trace(&track), &track, &[0.0]);
        assert!(bare[4].y_mm_mean.is_nan() && bare[4].lenoir_slip_share[1].is_nan());
    }

    /// Sections partition the samples: per wheel the masses sum to the lap total (exactly: the
    /// sums are of small integers), the shares to 1, each segment holds its length in samples,
    /// and the mean and max of Tγ = s are the segment's mid and last sample.
    #[test]
    fn sections_partition_the_lap() {
        let track = Track::from_toml_str(LINE, Path::new("")).unwrap();
        let rows = sections(&trace(&track), &track, &[]);
        assert_eq!(rows.len(), 5 * 2);
        for k in 0..2 {
            let w: Vec<&SectionRow> = rows
                .iter()
                .filter(|r| r.wheel == wheel_label(0, k))
                .collect();
            let total: f64 = w.iter().map(|r| r.mass_mg_per_lap).sum();
            assert_eq!(total, 500.0 * (k + 1) as f64);
            let share: f64 = w.iter().map(|r| r.share_of_wear).sum();
            assert!((share - 1.0).abs() < 1e-12, "shares sum to {share}");
            for r in &w {
                assert_eq!(r.mass_mg_per_lap, r.length_m * (k + 1) as f64);
            }
        }
        let curve = &rows[4];
        assert_eq!(
            (curve.kind, curve.radius_m, curve.wheel.as_str()),
            ("curve", Some(500.0), "1L")
        );
        // Samples 150.5 … 349.5: mean 250, max 349.5.
        assert_eq!(curve.t_gamma_mean_n, 250.0);
        assert_eq!(curve.t_gamma_max_n, 349.5);
        assert_eq!(rows[0].radius_m, None);
    }

    /// A straight-only track gives one section per wheel holding all the wear; samples past the
    /// end (a second lap) wrap onto it.
    #[test]
    fn straight_track_gives_one_section_per_wheel() {
        let text = "name = \"s\"\n[[segment]]\ntype = \"straight\"\nlength_m = 40\n";
        let track = Track::from_toml_str(text, Path::new("")).unwrap();
        let s: Vec<f64> = (0..80).map(|i| i as f64).collect();
        let mut t = LapTrace::new(s, vec![0.0; 80], 2, 2.0);
        for k in 0..80 {
            t.wheels[0][k].add(3.0, 0.25);
            t.wheels[1][k].add(0.0, 0.0);
        }
        let rows = sections(&t, &track, &[]);
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[0].mass_mg_per_lap, 10.0);
        assert_eq!(rows[0].share_of_wear, 1.0);
        assert_eq!(t.t_gamma_mean_n(0), 3.0);
        // A wheel that did not wear has no share rather than 0/0.
        assert!(rows[1].share_of_wear.is_nan() && rows[1].mass_mg_per_lap == 0.0);
        let f = section_fields(&rows);
        assert_eq!(f[0][2], "");
        assert_eq!(f[1][8], "");
    }

    /// The histogram holds every finite sample once, each inside its bin's edges (to 1e-15 m:
    /// the edge k·w and the floor of y/w round independently), and the bins tile the range
    /// without gaps (exact: neighbouring edges are the same product).
    #[test]
    fn histogram_counts_every_sample_in_its_bin() {
        let y: Vec<f64> = (0..997)
            .map(|i| 3e-3 * (0.013 * i as f64).sin() + 1e-3)
            .collect();
        let h = histogram(&y, 1e-4);
        assert_eq!(h.iter().map(|b| b.2).sum::<usize>(), y.len());
        for w in h.windows(2) {
            assert_eq!(w[0].1, w[1].0);
        }
        for &v in &y {
            let b = h.iter().find(|b| v >= b.0 - 1e-15 && v < b.1 + 1e-15);
            assert!(b.is_some_and(|b| b.2 > 0), "{v} has no bin");
        }
        assert!(histogram(&[], 1e-4).is_empty());
    }
}
