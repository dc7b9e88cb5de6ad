//! The track layout file (TOML, SPEC §5.1): top-level `name`, `gauge_mm` (default 1435),
//! `rail_inclination` (default `"1:40"`), `rail_profile` (default `"uic60"` or a path relative to
//! the file), optional `irregularities` (a CSV path relative to the file), then `[[segment]]`
//! tables in travel order with `type = "straight" | "clothoid" | "curve"`, `length_m`, and for
//! curves `radius_m` (positive = left-hand curve) and `superelevation_mm` (positive raises the
//! right rail). Unknown keys and impossible values are errors naming the segment.
//!
//! A clothoid takes its end values of curvature and superelevation from its neighbours, so it
//! must sit between two non-clothoid segments whose values differ.

use super::error::TrackError;
use super::layout::{Segment, SegmentKind};
use serde::Deserialize;

/// Largest superelevation accepted (mm): EN 13803 allows 180 mm on ballasted track; 200 mm is
/// kept as the hard bound of the task so nothing physical is refused.
pub const MAX_SUPERELEVATION_MM: f64 = 200.0;
/// Longest track accepted (m): 10 000 km, more than any line a lap stands for; the segment
/// search keeps an index entry per metre (a 1e12 m straight once asked for 4 TB).
pub const MAX_LENGTH_M: f64 = 1.0e7;
/// Smallest curve radius accepted (m): below ~50 m only tramways run; 10 m is a hard plausibility bound.
pub const MIN_RADIUS_M: f64 = 10.0;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TrackFile {
    name: String,
    #[serde(default = "default_gauge_mm")]
    gauge_mm: f64,
    #[serde(default = "default_inclination")]
    rail_inclination: String,
    #[serde(default = "default_rail_profile")]
    rail_profile: String,
    irregularities: Option<String>,
    #[serde(default)]
    segment: Vec<toml::Table>,
}

fn default_gauge_mm() -> f64 {
    1435.0
}
fn default_inclination() -> String {
    "1:40".into()
}
fn default_rail_profile() -> String {
    "uic60".into()
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSegment {
    #[serde(rename = "type")]
    kind: String,
    length_m: f64,
    radius_m: Option<f64>,
    superelevation_mm: Option<f64>,
}

/// The validated top-level fields and segments of a file (segment plan positions not yet built).
#[derive(Debug)]
pub(crate) struct ParsedTrack {
    pub name: String,
    pub gauge_m: f64,
    pub rail_inclination_rad: f64,
    pub rail_profile: String,
    pub irregularities: Option<String>,
    pub segments: Vec<Segment>,
}

/// Parses and validates the TOML text; `file` names it in error messages.
pub(crate) fn parse(text: &str, file: &str) -> Result<ParsedTrack, TrackError> {
    let raw: TrackFile = toml::from_str(text).map_err(|e| TrackError::Parse {
        file: file.to_string(),
        what: e.to_string().trim_end().to_string(),
    })?;
    let field = |field: &str, what: String| TrackError::Field {
        file: file.to_string(),
        field: field.to_string(),
        what,
    };
    if raw.name.trim().is_empty() {
        return Err(field("name", "must not be empty".into()));
    }
    if !(raw.gauge_mm.is_finite() && (600.0..=2000.0).contains(&raw.gauge_mm)) {
        return Err(field(
            "gauge_mm",
            format!("{} mm is outside 600..2000 mm", raw.gauge_mm),
        ));
    }
    let rail_inclination_rad = crate::profile::parse_inclination(&raw.rail_inclination)
        .map_err(|e| field("rail_inclination", e.to_string()))?;
    if raw.rail_profile.trim().is_empty() {
        return Err(field("rail_profile", "must not be empty".into()));
    }
    if raw.segment.is_empty() {
        return Err(field("segment", "the track has no [[segment]]".into()));
    }
    let mut rows = Vec::with_capacity(raw.segment.len());
    for (i, table) in raw.segment.into_iter().enumerate() {
        let kind_text = table
            .get("type")
            .and_then(|v| v.as_str())
            .unwrap_or("?")
            .to_string();
        let seg_err = |what: String| TrackError::Segment {
            file: file.to_string(),
            index: i + 1,
            kind: kind_text.clone(),
            what,
        };
        let r: RawSegment = toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| seg_err(e.message().trim_end().to_string()))?;
        let kind = match r.kind.as_str() {
            "straight" => SegmentKind::Straight,
            "clothoid" => SegmentKind::Clothoid,
            "curve" => SegmentKind::Curve,
            other => {
                return Err(seg_err(format!(
                    "type must be straight, clothoid or curve, got {other:?}"
                )));
            }
        };
        if !(r.length_m.is_finite() && r.length_m > 0.0) {
            return Err(seg_err(format!(
                "length_m must be positive, got {}",
                r.length_m
            )));
        }
        let (curvature, superelevation_m) = match kind {
            SegmentKind::Curve => {
                let radius = r
                    .radius_m
                    .ok_or_else(|| seg_err("a curve needs radius_m".into()))?;
                if !(radius.is_finite() && radius.abs() >= MIN_RADIUS_M) {
                    return Err(seg_err(format!(
                        "radius_m must be finite with |R| >= {MIN_RADIUS_M} m, got {radius}"
                    )));
                }
                let h = r.superelevation_mm.unwrap_or(0.0);
                if !(h.is_finite() && h.abs() <= MAX_SUPERELEVATION_MM) {
                    return Err(seg_err(format!(
                        "superelevation_mm must be within ±{MAX_SUPERELEVATION_MM} mm, got {h}"
                    )));
                }
                (1.0 / radius, h * 1e-3)
            }
            _ => {
                if r.radius_m.is_some() || r.superelevation_mm.is_some() {
                    return Err(seg_err(format!(
                        "a {} takes no radius_m or superelevation_mm",
                        r.kind
                    )));
                }
                (0.0, 0.0)
            }
        };
        rows.push((kind, r.length_m, curvature, superelevation_m, kind_text));
    }
    let total_m: f64 = rows.iter().map(|r| r.1).sum();
    if total_m.is_nan() || total_m > MAX_LENGTH_M {
        return Err(field(
            "segment",
            format!("the track is {total_m} m long, more than {MAX_LENGTH_M} m"),
        ));
    }
    let mut segments = Vec::with_capacity(rows.len());
    let mut s = 0.0;
    for i in 0..rows.len() {
        let (kind, length_m, kappa, h, ref kind_text) = rows[i];
        let seg_err = |what: String| TrackError::Segment {
            file: file.to_string(),
            index: i + 1,
            kind: kind_text.clone(),
            what,
        };
        let (k0, k1, h0, h1) = if kind == SegmentKind::Clothoid {
            let prev = i.checked_sub(1).map(|j| &rows[j]);
            let next = rows.get(i + 1);
            let (Some(p), Some(n)) = (prev, next) else {
                return Err(seg_err(
                    "a clothoid must lie between two segments (it joins nothing here)".into(),
                ));
            };
            if p.0 == SegmentKind::Clothoid || n.0 == SegmentKind::Clothoid {
                return Err(seg_err(
                    "two clothoids in a row: a clothoid must join a straight or curve on each side"
                        .into(),
                ));
            }
            if p.2 == n.2 && p.3 == n.3 {
                return Err(seg_err(format!(
                    "joins two segments of equal curvature {} 1/m and superelevation {} mm: use a straight or curve",
                    p.2,
                    p.3 * 1e3
                )));
            }
            (p.2, n.2, p.3, n.3)
        } else {
            (kappa, kappa, h, h)
        };
        segments.push(Segment::new(kind, s, length_m, [k0, k1], [h0, h1]));
        s += length_m;
    }
    Ok(ParsedTrack {
        name: raw.name,
        gauge_m: raw.gauge_mm * 1e-3,
        rail_inclination_rad,
        rail_profile: raw.rail_profile,
        irregularities: raw.irregularities,
        segments,
    })
}
