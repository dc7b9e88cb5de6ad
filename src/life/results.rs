//! What a life run leaves: per member its draws, how it ended and its evolution rows (read back
//! from `members/<k>/`), and the ensemble's statistics — the life (distance to the first
//! reprofiling limit), its median and P10–P90, which limit and wheel end it, the share of the
//! wear each case contributes. `life.csv` holds one row per member.

use crate::longterm::EvolutionRow;
use serde::{Deserialize, Serialize};

/// One case of the service profile as the report describes it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseInfo {
    /// Name.
    pub name: String,
    /// Share of the distance.
    pub share: f64,
    /// Track (file, built-in name, or `synthetic: …` for a curve-radius distribution).
    pub track: String,
    /// Track length (m).
    pub track_length_m: f64,
    /// Speed (m/s).
    pub speed_mps: f64,
    /// Vehicle file or built-in.
    pub vehicle: String,
    /// Irregularities: a file, `none`, or `psd:<class>` (a realisation per member).
    pub irregularities: String,
    /// Friction coefficient when the case fixes it (else the member's draw or the vehicle's).
    pub friction: Option<f64>,
}

/// What one member drew from the profile's uncertainty ranges.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MemberDraws {
    /// Member index (0-based).
    pub member: usize,
    /// Friction coefficient of the cases that do not fix their own (None: the vehicle's).
    pub friction: Option<f64>,
    /// Wheel radius offset per wheelset and wheel (left, right), m (+: larger wheel).
    pub radius_offset_m: Vec<[f64; 2]>,
    /// Vehicle-file parameters drawn (`key`, value).
    pub parameters: Vec<(String, f64)>,
    /// Irregularity seed per case (None: the case's record is not synthesized).
    pub irregularity_seeds: Vec<Option<u64>>,
}

/// How a member ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "kebab-case")]
pub enum MemberEnd {
    /// A wheel passed a reprofiling limit: the member's life.
    Limit {
        /// Distance at the update that crossed it (km).
        life_km: f64,
        /// Which wheel (`1L`, …).
        wheel: String,
        /// Which limit, with its value.
        limit: String,
    },
    /// The distance cap was reached before any limit (the life is longer: censored).
    Cap {
        /// Distance reached (km).
        distance_km: f64,
    },
    /// The run failed (the message says where); the distance it reached.
    Failed {
        /// Distance reached (km).
        distance_km: f64,
        /// What stopped it.
        error: String,
    },
    /// Not run yet, or interrupted (in another shard, or stopped).
    Pending {
        /// Distance reached so far (km).
        distance_km: f64,
    },
}

/// One member's results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MemberResult {
    /// What it drew.
    pub draws: MemberDraws,
    /// How it ended.
    pub end: MemberEnd,
    /// Evolution rows (the initial state first): depth, area, Sh, Sd, qR per wheel, conicity.
    pub evolution: Vec<EvolutionRow>,
    /// Per case, wheelset and wheel: mass its laps removed (mg).
    pub case_mass_mg: Vec<Vec<[f64; 2]>>,
    /// Updates with a dynamics fallback.
    pub fallback_updates: usize,
    /// Wall time (s).
    pub wall_s: f64,
}

/// Everything a life report shows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LifeResults {
    /// The service profile's name.
    pub name: String,
    /// Its cases.
    pub cases: Vec<CaseInfo>,
    /// Wheel labels (`1L`, `1R`, …), in evolution-row order (wheelset, left then right).
    pub wheels: Vec<String>,
    /// Members, by index.
    pub members: Vec<MemberResult>,
    /// Distance cap of a member (km).
    pub max_distance_km: f64,
}

/// Median and P10–P90 of a sample (linear interpolation between order statistics, the
/// "type 7" quantile of R and NumPy's default).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// 10th percentile.
    pub p10: f64,
    /// Median.
    pub median: f64,
    /// 90th percentile.
    pub p90: f64,
    /// Sample size.
    pub n: usize,
}

/// The q-quantile (q in [0, 1]) of `sorted` (ascending, not empty), type 7.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * q.clamp(0.0, 1.0);
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

impl Spread {
    /// The spread of `values` (NaN dropped); None when none is left.
    pub fn of(values: &[f64]) -> Option<Self> {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| !x.is_nan()).collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        Some(Self {
            p10: quantile(&v, 0.1),
            median: quantile(&v, 0.5),
            p90: quantile(&v, 0.9),
            n: v.len(),
        })
    }
}

impl MemberResult {
    /// The member's life (km) if a limit ended it.
    pub fn life_km(&self) -> Option<f64> {
        match &self.end {
            MemberEnd::Limit { life_km, .. } => Some(*life_km),
            _ => None,
        }
    }
}

impl LifeResults {
    /// Spread of the members' lives (those a limit ended).
    pub fn life_spread(&self) -> Option<Spread> {
        let lives: Vec<f64> = self
            .members
            .iter()
            .filter_map(MemberResult::life_km)
            .collect();
        Spread::of(&lives)
    }

    /// Per wheel (label), the spread over the members of the worn area (mm²) at `distance_km`,
    /// each member's evolution interpolated linearly between its updates (members that did not
    /// reach the distance left out) — to set the spread of the life beside the spread of the
    /// wear at a short distance.
    pub fn worn_area_spread_at(&self, distance_km: f64) -> Vec<(String, Option<Spread>)> {
        let x = distance_km * 1e3;
        self.wheels
            .iter()
            .enumerate()
            .map(|(i, label)| {
                let (w, side) = (i / 2, i % 2);
                let values: Vec<f64> = self
                    .members
                    .iter()
                    .filter_map(|m| {
                        let rows = &m.evolution;
                        let k = rows.iter().position(|r| r.distance_m >= x)?;
                        let area = |r: &EvolutionRow| r.wheels.get(w).map(|p| p[side].worn_area_m2);
                        if k == 0 {
                            return area(&rows[0]).map(|a| a * 1e6);
                        }
                        let (r0, r1) = (&rows[k - 1], &rows[k]);
                        let t = (x - r0.distance_m) / (r1.distance_m - r0.distance_m);
                        Some((area(r0)? + t * (area(r1)? - area(r0)?)) * 1e6)
                    })
                    .collect();
                (label.clone(), Spread::of(&values))
            })
            .collect()
    }

    /// Per case, its share of the mass removed from all wheels over all members.
    pub fn case_share_of_wear(&self) -> Vec<f64> {
        let mut per_case = vec![0.0; self.cases.len()];
        for m in &self.members {
            for (c, wheels) in m.case_mass_mg.iter().enumerate() {
                if let Some(x) = per_case.get_mut(c) {
                    *x += wheels.iter().flatten().sum::<f64>();
                }
            }
        }
        let total: f64 = per_case.iter().sum();
        per_case
            .iter()
            .map(|x| if total > 0.0 { x / total } else { f64::NAN })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Type-7 quantiles of 1..=10: P10 = 1.9, median 5.5, P90 = 9.1 (R's `quantile(1:10,
    /// c(.1,.5,.9))`).
    #[test]
    fn quantiles_match_r_type_7() {
        let v: Vec<f64> = (1..=10).map(f64::from).collect();
        let s = Spread::of(&v).unwrap();
        assert!((s.p10 - 1.9).abs() < 1e-12 && (s.median - 5.5).abs() < 1e-12);
        assert!((s.p90 - 9.1).abs() < 1e-12 && s.n == 10);
        assert_eq!(Spread::of(&[f64::NAN]), None);
        assert_eq!(Spread::of(&[3.0]).unwrap().p90, 3.0);
    }

    fn member(areas_mm2: &[(f64, f64)]) -> MemberResult {
        use crate::longterm::WheelRow;
        let row = |(km, a): (f64, f64)| EvolutionRow {
            iteration: 0,
            distance_m: km * 1e3,
            multiplier: 1.0,
            wheels: vec![
                [WheelRow {
                    step_max_depth_m: 0.0,
                    max_depth_m: 0.0,
                    worn_area_m2: a * 1e-6,
                    sh_mm: 28.0,
                    sd_mm: 32.5,
                    qr_mm: 10.8,
                }; 2],
            ],
            conicity_3mm: vec![None],
            dynamics_fallback: None,
            wear_rate_change: None,
        };
        MemberResult {
            draws: MemberDraws::default(),
            end: MemberEnd::Cap { distance_km: 0.0 },
            evolution: areas_mm2.iter().copied().map(row).collect(),
            case_mass_mg: Vec::new(),
            fallback_updates: 0,
            wall_s: 0.0,
        }
    }

    /// Linear interpolation between the updates bracketing 1500 km: (1000 km, 4 mm²) and
    /// (2000 km, 8 mm²) give 6 mm²; (0, 0) and (3000 km, 9 mm²) give 4.5 mm²; a member that
    /// stopped at 1000 km is left out.
    #[test]
    fn worn_area_spread_interpolates_between_updates() {
        let r = LifeResults {
            name: "t".into(),
            cases: Vec::new(),
            wheels: vec!["1L".into(), "1R".into()],
            members: vec![
                member(&[(0.0, 0.0), (1000.0, 4.0), (2000.0, 8.0)]),
                member(&[(0.0, 0.0), (3000.0, 9.0)]),
                member(&[(0.0, 0.0), (1000.0, 5.0)]),
            ],
            max_distance_km: 1e4,
        };
        let s = r.worn_area_spread_at(1500.0);
        let (label, spread) = &s[0];
        let spread = spread.unwrap();
        assert_eq!(label, "1L");
        assert_eq!(spread.n, 2);
        assert!((spread.median - 5.25).abs() < 1e-12, "{spread:?}");
        assert!((spread.p10 - 4.65).abs() < 1e-12 && (spread.p90 - 5.85).abs() < 1e-12);
    }
}
