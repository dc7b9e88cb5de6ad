//! Layered track geometry as functions of distance s (SPEC §5.1): curvature κ(s), superelevation
//! h(s), cant angle φ(s), heading θ(s) and plan position (x, y).
//!
//! - Straights: κ = h = 0. Circular curves: κ = 1/R (positive = left-hand curve), h constant.
//!   Clothoids: κ and h vary linearly in s between the neighbouring segments' values, so
//!   dκ/ds = Δκ/L and dh/ds = Δh/L are piecewise constant.
//! - Cant angle `φ = asin(h / e)` with `e` the distance between the rail centres, taken as
//!   gauge + 65 mm (1.500 m for standard gauge: the UIC convention of 1500 mm between the running
//!   circles / rail axes, with the 60E1 head 72 mm wide). **Sign:** φ > 0 means the RIGHT rail is
//!   higher (h > 0), as SPEC §5.1. In the track frame (x forward, y left, z up) the track plane is
//!   then rotated by **−φ about +x** (right-hand rule); a left curve (κ > 0) with the outer (right)
//!   rail raised has φ > 0.
//! - Heading `θ(s) = θ_a + κ_a t + ½ (dκ/ds) t²` (exact); plan position exact for straights and arcs,
//!   and for clothoids a cubic Hermite interpolation between nodes at ≤ 1 m computed by 5-point
//!   Gauss–Legendre quadrature of (cos θ, sin θ) (see `plan.rs`).
//! - Laps: the track repeats. `at(s)` for s outside [0, L) uses `s mod L`, so curvature, cant,
//!   heading and plan position are those of the first lap (the plan position does not advance
//!   from lap to lap; only curvature and cant matter to the dynamics).
//! - Cant deficiency `d = e V² κ / g − h` (m; positive in a left curve run faster than balance,
//!   negative in a right curve run faster than balance: the sign of the curve direction), balanced
//!   speed `V = √(g h / (e κ))`, the small-angle (tan φ ≈ h/e) form used on railways (EN 13803).

use super::error::TrackError;
use super::file;
pub use super::segment::{Segment, SegmentKind};
use std::path::{Path, PathBuf};

/// Standard gravity (m/s²).
pub const GRAVITY_MPS2: f64 = 9.80665;
/// Rail-centre distance minus gauge (m): half a 60E1 head each side, rounded so standard gauge
/// gives the conventional 1.500 m.
pub const RAIL_CENTRE_OFFSET_M: f64 = 0.065;

/// The track geometry at one distance s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackPoint {
    /// Plan curvature κ (1/m; positive = left-hand curve).
    pub curvature_1_per_m: f64,
    /// dκ/ds (1/m²).
    pub dcurvature_ds_1_per_m2: f64,
    /// Cant angle φ = asin(h/e) (rad; positive = right rail raised, i.e. the track plane rotated
    /// by −φ about the forward +x axis).
    pub cant_rad: f64,
    /// dφ/ds (rad/m).
    pub dcant_ds_rad_per_m: f64,
    /// Superelevation h (m; positive = right rail raised).
    pub superelevation_m: f64,
    /// Heading θ (rad, counter-clockwise from the plan +x axis).
    pub heading_rad: f64,
    /// Plan position x (m).
    pub x_m: f64,
    /// Plan position y (m).
    pub y_m: f64,
    /// Index (0-based) of the segment holding s.
    pub segment: usize,
}

/// A validated track layout, ready for O(1) lookups at any distance.
#[derive(Debug, Clone)]
pub struct Track {
    name: String,
    gauge_m: f64,
    rail_centre_m: f64,
    rail_inclination_rad: f64,
    rail_profile: String,
    irregularities: Option<PathBuf>,
    segments: Vec<Segment>,
    starts_m: Vec<f64>,
    length_m: f64,
    /// Clothoid plan nodes `[x, y, cos θ, sin θ]`.
    nodes: Vec<[f64; 4]>,
    /// Segment index at the start of each [`BUCKET_M`] bucket of s (O(1) segment search).
    buckets: Vec<u32>,
    /// Cant angle at the start of each segment and whether it is constant over it (rad).
    cant_start: Vec<(f64, bool)>,
}

/// Width of the segment-search buckets (m).
const BUCKET_M: f64 = 1.0;

impl Track {
    /// Reads and validates a track file; relative paths inside it are taken from its directory.
    pub fn from_file(path: &Path) -> Result<Self, TrackError> {
        let text = crate::builtin::read_to_string(path).map_err(|source| TrackError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let base = path.parent().unwrap_or(Path::new(""));
        Self::build(&text, base, &path.display().to_string())
    }

    /// Parses and validates TOML text; relative paths inside it are taken from `base_dir`.
    pub fn from_toml_str(text: &str, base_dir: &Path) -> Result<Self, TrackError> {
        Self::build(text, base_dir, "<input>")
    }

    fn build(text: &str, base: &Path, label: &str) -> Result<Self, TrackError> {
        let p = file::parse(text, label)?;
        let builtin = matches!(
            p.rail_profile.to_ascii_lowercase().as_str(),
            "uic60" | "60e1" | "s1002"
        );
        let rail_profile = if builtin {
            p.rail_profile
        } else {
            crate::builtin::join(base, &p.rail_profile)
                .display()
                .to_string()
        };
        let mut segments = p.segments;
        let nodes = super::plan::build(&mut segments);
        let starts_m = segments.iter().map(|g| g.s_start_m).collect();
        let length_m: f64 = segments.iter().map(|g| g.length_m).sum();
        let rail_centre_m = p.gauge_m + RAIL_CENTRE_OFFSET_M;
        let n_buckets = (length_m / BUCKET_M).ceil() as usize + 1;
        let buckets = (0..n_buckets)
            .map(|b| {
                let s = b as f64 * BUCKET_M;
                let i = segments
                    .partition_point(|g| g.s_start_m <= s)
                    .saturating_sub(1);
                i.min(segments.len() - 1) as u32
            })
            .collect();
        let cant_start = segments
            .iter()
            .map(|g| {
                (
                    (g.superelevation_m[0] / rail_centre_m).asin(),
                    g.superelevation_m[0] == g.superelevation_m[1],
                )
            })
            .collect();
        Ok(Self {
            name: p.name,
            gauge_m: p.gauge_m,
            rail_centre_m,
            rail_inclination_rad: p.rail_inclination_rad,
            rail_profile,
            irregularities: p.irregularities.map(|f| crate::builtin::join(base, &f)),
            segments,
            starts_m,
            length_m,
            nodes,
            buckets,
            cant_start,
        })
    }

    /// Name from the file.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Length of one lap (m).
    pub fn length_m(&self) -> f64 {
        self.length_m
    }
    /// Track gauge (m).
    pub fn gauge_m(&self) -> f64 {
        self.gauge_m
    }
    /// Distance between the rail centres e used for the cant angle (m): gauge + 0.065 m.
    pub fn rail_centre_distance_m(&self) -> f64 {
        self.rail_centre_m
    }
    /// Rail inclination toward the track centre (rad; atan(1/40) for "1:40").
    pub fn rail_inclination_rad(&self) -> f64 {
        self.rail_inclination_rad
    }
    /// The rail profile: a built-in name (`uic60`) or a path resolved against the track file's directory.
    pub fn rail_profile_spec(&self) -> &str {
        &self.rail_profile
    }
    /// The irregularity file resolved against the track file's directory, if the file names one.
    pub fn irregularity_path(&self) -> Option<&Path> {
        self.irregularities.as_deref()
    }
    /// The segments in travel order.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }
    /// Smallest |R| of the circular curves (m), None on a track without curves.
    pub fn min_radius_m(&self) -> Option<f64> {
        self.segments
            .iter()
            .filter_map(|g| g.radius_m())
            .map(f64::abs)
            .reduce(f64::min)
    }
    /// Largest |h| (m).
    pub fn max_superelevation_m(&self) -> f64 {
        self.segments
            .iter()
            .flat_map(|g| g.superelevation_m)
            .fold(0.0, |a: f64, h| a.max(h.abs()))
    }

    /// `s mod L` in [0, L) (laps repeat the track).
    #[inline]
    pub fn wrap_m(&self, s_m: f64) -> f64 {
        if (0.0..self.length_m).contains(&s_m) {
            return s_m;
        }
        // floor-based reduction (cheaper than fmod), then a guard against rounding to L.
        let r = s_m - super::interp::fast_floor(s_m / self.length_m) * self.length_m;
        if (0.0..self.length_m).contains(&r) {
            r
        } else {
            s_m.rem_euclid(self.length_m)
                .min(self.length_m * (1.0 - f64::EPSILON))
        }
    }

    /// Index of the segment holding the wrapped distance `s` (bucket start, then a short scan).
    #[inline]
    fn segment_index(&self, s: f64) -> usize {
        let b = ((s / BUCKET_M) as usize).min(self.buckets.len() - 1);
        let mut i = self.buckets[b] as usize;
        while i + 1 < self.starts_m.len() && self.starts_m[i + 1] <= s {
            i += 1;
        }
        i
    }

    /// The geometry at distance `s_m` (wrapped onto one lap). Allocation-free.
    #[inline]
    pub fn at(&self, s_m: f64) -> TrackPoint {
        let s = self.wrap_m(s_m);
        let i = self.segment_index(s);
        let g = &self.segments[i];
        let t = (s - g.s_start_m).clamp(0.0, g.length_m);
        let [dk, dh] = g.slopes;
        let kappa = g.curvature_1_per_m[0] + dk * t;
        let h = g.superelevation_m[0] + dh * t;
        let heading = g.heading_start_rad + g.curvature_1_per_m[0] * t + 0.5 * dk * t * t;
        let [x, y] = self.position(g, t, heading);
        let (cant0, constant) = self.cant_start[i];
        let (cant, dcant) = if constant {
            (cant0, 0.0)
        } else {
            let ratio = h / self.rail_centre_m;
            (
                ratio.asin(),
                dh / (self.rail_centre_m * (1.0 - ratio * ratio).sqrt()),
            )
        };
        TrackPoint {
            curvature_1_per_m: kappa,
            dcurvature_ds_1_per_m2: dk,
            cant_rad: cant,
            dcant_ds_rad_per_m: dcant,
            superelevation_m: h,
            heading_rad: heading,
            x_m: x,
            y_m: y,
            segment: i,
        }
    }

    #[inline]
    fn position(&self, g: &Segment, t: f64, heading: f64) -> [f64; 2] {
        let [x0, y0] = g.start_xy_m;
        let [s0, c0] = g.sin_cos_start;
        match g.kind {
            SegmentKind::Straight => [x0 + t * c0, y0 + t * s0],
            SegmentKind::Curve => {
                let k = g.curvature_1_per_m[0];
                let (s1, c1) = heading.sin_cos();
                [x0 + (s1 - s0) / k, y0 - (c1 - c0) / k]
            }
            SegmentKind::Clothoid => {
                let step = g.node_step_m;
                let j = ((t / step) as usize).min(g.node_count - 2);
                let u = (t - j as f64 * step) / step;
                let a = self.nodes[g.first_node + j];
                let b = self.nodes[g.first_node + j + 1];
                let (u2, u3) = (u * u, u * u * u);
                let h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
                let h10 = (u3 - 2.0 * u2 + u) * step;
                let h01 = -2.0 * u3 + 3.0 * u2;
                let h11 = (u3 - u2) * step;
                [
                    h00 * a[0] + h10 * a[2] + h01 * b[0] + h11 * b[2],
                    h00 * a[1] + h10 * a[3] + h01 * b[1] + h11 * b[3],
                ]
            }
        }
    }

    /// Cant deficiency `e V² κ / g − h` at `s_m` for `speed_mps` (m): positive when a left curve
    /// is run above its balanced speed (negative for a right curve likewise).
    pub fn cant_deficiency_m(&self, s_m: f64, speed_mps: f64) -> f64 {
        let p = self.at(s_m);
        self.rail_centre_m * speed_mps * speed_mps * p.curvature_1_per_m / GRAVITY_MPS2
            - p.superelevation_m
    }

    /// Speed at which the cant balances the centripetal acceleration, `√(g h / (e κ))` (m/s);
    /// None on straight track (κ = 0) or where the cant leans out of the curve (h κ < 0).
    pub fn balanced_speed_mps(&self, s_m: f64) -> Option<f64> {
        let p = self.at(s_m);
        if p.curvature_1_per_m == 0.0 {
            return None;
        }
        let v2 = GRAVITY_MPS2 * p.superelevation_m / (self.rail_centre_m * p.curvature_1_per_m);
        (v2 >= 0.0).then(|| v2.sqrt())
    }
}
