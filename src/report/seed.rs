//! The seed paper's published Table 4 (maximum wear depth per method, rail inclination and
//! wheel after 13 000 km, read from a CSV such as `reports/seed_table4.csv`) beside wheelwear's
//! results for the same cases, with the ratio, and a paragraph generated from the numbers on the
//! measured factors of the difference: the depth convention (the seed measures vertically,
//! wheelwear along the normal — both are in every run's summary), where along the line the
//! leading wheels wear (`sections.csv`: share of the wear and Tγ per track section), and the
//! vehicle. A case whose published value is unknown is shown as such, never filled in.

use super::study::{ReportError, Section};
use crate::output::write_csv_text;
use crate::study::{Plan, RunResult};
use std::path::Path;

/// The report section: `tables/seed_table4.csv` and the paragraph. A table file that cannot be
/// read gives a section saying so (the rest of the report does not depend on it).
pub(crate) fn section(
    dir: &Path,
    path: &str,
    plan: &Plan,
    results: &[Option<RunResult>],
) -> Result<Section, ReportError> {
    let heading = "The seed's Table 4 beside wheelwear (maximum depth per method)".to_string();
    let seed = crate::builtin::read_to_string(std::path::Path::new(path))
        .map_err(|e| e.to_string())
        .and_then(|t| read_seed_table(&t));
    let seed = match seed {
        Ok(s) => s,
        Err(e) => {
            return Ok(Section {
                heading,
                text: format!("The published table {path} could not be read: {e}."),
                figures: vec![],
                tables: vec![],
            });
        }
    };
    let c = compare(&seed, plan, results);
    let table = "tables/seed_table4.csv".to_string();
    write_csv_text(&dir.join(&table), &c.header, c.rows)?;
    Ok(Section {
        heading,
        text: c.text,
        figures: vec![],
        tables: vec![(
            format!(
                "The seed's published maximum depths ({path}) and wheelwear's for the same cases"
            ),
            table,
        )],
    })
}

/// One published row: method (I–IV), inclination, distance, max depth right and left (mm).
#[derive(Debug, Clone, PartialEq)]
pub struct SeedRow {
    /// Method numeral, `I` … `IV`.
    pub method: String,
    /// Rail inclination, e.g. `1:40`.
    pub inclination: String,
    /// Distance (km).
    pub distance_km: f64,
    /// Published maximum depth of the right and left wheel (mm), `None` where unknown.
    pub depth_mm: [Option<f64>; 2],
}

/// Reads the published table (`#` comments; columns
/// `method,inclination,distance_km,max_depth_right_mm,max_depth_left_mm`, empty = unknown).
pub fn read_seed_table(text: &str) -> Result<Vec<SeedRow>, String> {
    let mut r = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let mut out = Vec::new();
    for (i, rec) in r.records().enumerate() {
        let rec = rec.map_err(|e| e.to_string())?;
        let field = |k: usize| rec.get(k).map(str::trim).unwrap_or("");
        let num = |k: usize| -> Result<Option<f64>, String> {
            match field(k) {
                "" => Ok(None),
                t => t
                    .parse()
                    .map(Some)
                    .map_err(|e| format!("row {}: {t:?}: {e}", i + 1)),
            }
        };
        out.push(SeedRow {
            method: field(0).to_string(),
            inclination: field(1).to_string(),
            distance_km: num(2)?.ok_or(format!("row {}: no distance", i + 1))?,
            depth_mm: [num(3)?, num(4)?],
        });
    }
    Ok(out)
}

/// wheelwear's name of a method numeral.
pub fn method_name(numeral: &str) -> Option<&'static str> {
    Some(match numeral {
        "I" => "constant",
        "II" => "fixed-interval",
        "III" => "time-classes",
        "IV" => "lateral-classes",
        _ => return None,
    })
}

/// The comparison: table header, rows, and the paragraph.
#[derive(Debug, Clone, Default)]
pub struct Comparison {
    /// Column names.
    pub header: Vec<&'static str>,
    /// One row per published case and wheel.
    pub rows: Vec<Vec<String>>,
    /// The generated paragraph.
    pub text: String,
}

fn fmt(v: Option<f64>, digits: usize) -> String {
    v.filter(|x| x.is_finite())
        .map_or(String::new(), |x| format!("{x:.digits$}"))
}

/// The first run of the plan (plan order) of the seed row's method, inclination and distance.
fn matching<'a>(
    row: &SeedRow,
    plan: &'a Plan,
    results: &'a [Option<RunResult>],
) -> Option<(&'a str, &'a RunResult)> {
    let name = method_name(&row.method)?;
    plan.runs.iter().zip(results).find_map(|(spec, r)| {
        let r = r.as_ref()?;
        let s = &r.summary;
        (s["method"] == name
            && s["rail_inclination"] == row.inclination.as_str()
            && r.number("/distance_km")
                .is_some_and(|d| (d - row.distance_km).abs() < 1e-6 * row.distance_km))
        .then_some((spec.label.as_str(), r))
    })
}

/// Builds the table and the paragraph.
pub fn compare(seed: &[SeedRow], plan: &Plan, results: &[Option<RunResult>]) -> Comparison {
    let mut c = Comparison {
        header: vec![
            "method",
            "inclination",
            "distance_km",
            "wheel",
            "seed_max_depth_mm",
            "wheelwear_run",
            "wheelwear_max_depth_normal_mm",
            "wheelwear_max_depth_vertical_mm",
            "ratio_vertical_to_seed",
            "note",
        ],
        ..Default::default()
    };
    let (mut secant, mut ratios) = (Vec::new(), Vec::new());
    let mut first_run: Option<(&str, &RunResult)> = None;
    for row in seed {
        let m = matching(row, plan, results);
        for (k, side) in ["right", "left"].iter().enumerate() {
            let published = row.depth_mm[k];
            let n = m.and_then(|(_, r)| r.number(&format!("/max_depth_mm_normal/{side}")));
            let v = m.and_then(|(_, r)| r.number(&format!("/max_depth_mm_vertical/{side}")));
            let ratio = v.zip(published).map(|(v, p)| v / p);
            if let (Some(n), Some(v)) = (n, v)
                && n > 0.0
            {
                secant.push(v / n);
            }
            ratios.extend(ratio);
            let note = match (published, m) {
                (None, _) => "published value not found in the sources searched",
                (_, None) => "no wheelwear run of this case in the study",
                _ => "",
            };
            c.rows.push(vec![
                row.method.clone(),
                row.inclination.clone(),
                format!("{}", row.distance_km),
                side.to_string(),
                fmt(published, 4),
                m.map_or(String::new(), |(l, _)| l.to_string()),
                fmt(n, 4),
                fmt(v, 4),
                fmt(ratio, 2),
                note.to_string(),
            ]);
        }
        if first_run.is_none() && row.depth_mm.iter().any(Option::is_some) {
            first_run = m;
        }
    }
    c.text = paragraph(&secant, &ratios, first_run, seed);
    c
}

fn range(v: &[f64]) -> Option<(f64, f64)> {
    let lo = v.iter().copied().reduce(f64::min)?;
    let hi = v.iter().copied().reduce(f64::max)?;
    Some((lo, hi))
}

fn section_name(s: &crate::study::SectionResult) -> String {
    match s.radius_m {
        Some(r) => format!("the R{:.0} curve (segment {})", r.abs(), s.segment),
        None => format!("the {} of segment {}", s.kind, s.segment),
    }
}

fn paragraph(
    secant: &[f64],
    ratios: &[f64],
    run: Option<(&str, &RunResult)>,
    seed: &[SeedRow],
) -> String {
    let known = seed
        .iter()
        .filter(|r| r.depth_mm.iter().any(Option::is_some))
        .map(|r| format!("{} at {}", r.method, r.inclination))
        .collect::<Vec<_>>();
    let mut t = format!(
        "The seed's Table 4 is known here for {} only; the other cases are listed without a \
         published value. ",
        if known.is_empty() {
            "no case".to_string()
        } else {
            known.join(" and ")
        }
    );
    if let Some((lo, hi)) = range(ratios) {
        t += &format!(
            "Measured as the seed measures (vertically), wheelwear's maximum depth is {lo:.2}–{hi:.2} \
             times the published one. "
        );
    }
    if let Some((lo, hi)) = range(secant) {
        t += &format!(
            "Depth convention: the vertical maxima are {:.2}–{:.2} % larger than the normal ones \
             (1/cos δ at the deepest point), so the convention accounts for at most that much of \
             the difference. ",
            (lo - 1.0) * 100.0,
            (hi - 1.0) * 100.0
        );
    }
    if let Some((label, r)) = run.filter(|(_, r)| !r.sections.is_empty()) {
        t += &format!("Track sections (run {label}, its last evaluated lap): ");
        let mut parts = Vec::new();
        let mut curves_dominate = true;
        for wheel in ["1L", "1R"] {
            let rows: Vec<_> = r.sections.iter().filter(|s| s.wheel == wheel).collect();
            let total_len: f64 = rows.iter().map(|s| s.length_m).sum();
            let curved: Vec<_> = rows.iter().filter(|s| s.kind != "straight").collect();
            let curved_len: f64 = curved.iter().map(|s| s.length_m).sum();
            let curved_share: f64 = curved.iter().map(|s| s.share_of_wear).sum();
            curves_dominate &= curved_share > 0.5 && curved_len < 0.5 * total_len;
            let top = rows
                .iter()
                .filter(|s| s.share_of_wear.is_finite())
                .max_by(|a, b| a.share_of_wear.total_cmp(&b.share_of_wear));
            let straight_tg = {
                let st: Vec<_> = rows.iter().filter(|s| s.kind == "straight").collect();
                let len: f64 = st.iter().map(|s| s.length_m).sum();
                (len > 0.0).then(|| {
                    st.iter()
                        .filter(|s| s.t_gamma_mean_n.is_finite())
                        .map(|s| s.t_gamma_mean_n * s.length_m)
                        .sum::<f64>()
                        / len
                })
            };
            if let Some(top) = top {
                parts.push(format!(
                    "on wheel {wheel}, the curves and transitions ({:.0} % of the line) carry {:.0} % of the \
                     wear, most of it {} ({:.0} %, mean Tγ {:.0} N{})",
                    100.0 * curved_len / total_len.max(1e-9),
                    100.0 * curved_share,
                    section_name(top),
                    100.0 * top.share_of_wear,
                    top.t_gamma_mean_n,
                    straight_tg.map_or(String::new(), |x| format!(
                        " against {x:.1} N on the straights"
                    )),
                ));
            }
        }
        t += &parts.join("; ");
        t += ". ";
        if curves_dominate {
            t += "A difference of Tγ in the curves (the vehicle's curving, the cant \
                  deficiency, the creep forces there) therefore moves the result far more \
                  than the straights do. ";
        }
    }
    if let Some((_, r)) = run {
        let v = r.summary["vehicle"].as_str().unwrap_or("?");
        t += &format!(
            "Vehicle: these runs use {v}, the seed's study the Y25 wagon; the vehicle's part \
             of the difference is not measured in this study."
        );
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shipped table reads back with the four published numbers of method IV and no value
    /// for I–III (unknown, not zero).
    #[test]
    fn shipped_seed_table_reads_back() {
        let text = include_str!("../../reports/seed_table4.csv");
        let rows = read_seed_table(text).unwrap();
        assert_eq!(rows.len(), 8);
        let iv: Vec<_> = rows.iter().filter(|r| r.method == "IV").collect();
        assert_eq!(iv[0].depth_mm, [Some(0.214), Some(0.254)]);
        assert_eq!(iv[1].depth_mm, [Some(0.194), Some(0.173)]);
        assert!(
            rows.iter()
                .filter(|r| r.method != "IV")
                .all(|r| r.depth_mm == [None, None])
        );
        assert!(rows.iter().all(|r| method_name(&r.method).is_some()));
    }
}
