//! The study report: from a study folder's stored results (never recomputing physics) the
//! figures (`figures/*.png|svg`), the tables (`tables/*.csv`: runs, Error% per group, maximum
//! depth, timing), `report.json` (the report data: `results` — independent of how the study was
//! run — and `timing`), and the two readable pages `index.html` (self-contained: inline style,
//! figures linked as PNG with their SVG, tables, the study file, versions, wall times) and
//! `index.md`. The worn-area error is SPEC §7's Error% against each group's reference run.

use super::figure::FigureError;
use super::study_figures::{self as figs, Drawn};
use crate::output::{OutputError, write_atomic, write_csv_text as write_csv, write_json};
use crate::study::{Plan, RunResult, StudyError, error_percent, load_run};
use serde_json::{Value, json};
use std::path::Path;

/// What can go wrong writing the report.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A figure could not be drawn.
    #[error(transparent)]
    Figure(#[from] FigureError),
    /// A file could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A stored result could not be read.
    #[error(transparent)]
    Study(#[from] StudyError),
}

/// What the report found.
#[derive(Debug, Clone, Default)]
pub struct ReportOutcome {
    /// Figure stems written (under `figures/` or `static/`).
    pub figures: Vec<String>,
    /// Runs without results (not run yet, or in another shard).
    pub missing: Vec<String>,
    /// Runs that failed, with their error.
    pub failed: Vec<(String, String)>,
}

/// Reference figures of the setup stage (`static/…`): (section, caption, path stem).
const STATIC_FIGURES: &[(&str, &str, &str)] = &[
    ("profiles", "S1002 wheel profile", "static/s1002/profile"),
    (
        "profiles",
        "UIC60 rail profile (1:40)",
        "static/uic60/profile",
    ),
    (
        "geometry",
        "Rolling-radius difference Δr versus Y, 1:20 and 1:40",
        "static/geometry/dr",
    ),
    (
        "geometry",
        "Contact angle difference and δ0 versus Y",
        "static/geometry/contact_angle",
    ),
    (
        "geometry",
        "Equivalent conicity versus amplitude",
        "static/geometry/conicity",
    ),
    (
        "geometry",
        "Contact points on wheel and rail versus Y",
        "static/geometry/contact_map",
    ),
    (
        "patch",
        "Contact patch: pressure",
        "static/contact/pressure",
    ),
    (
        "patch",
        "Contact patch: traction and slip",
        "static/contact/traction",
    ),
    (
        "patch",
        "Mass worn per element",
        "static/contact/wear_elements",
    ),
    (
        "patch",
        "Wear depth of the patch at its Y",
        "static/contact/wear_depth",
    ),
    (
        "wear-law",
        "Wear law: rate versus Tγ/A",
        "static/wear-law/wear_law",
    ),
];

/// A page section: heading, figures (stem, caption), tables (title, csv path).
pub(crate) struct Section {
    pub(crate) heading: String,
    pub(crate) text: String,
    pub(crate) figures: Vec<(String, String)>,
    pub(crate) tables: Vec<(String, String)>,
}

/// Writes the report of the study in `dir` (plan `plan`, study file `study_text`; `meta`:
/// versions, jobs and wall times shown on the page).
pub fn write_study_report(
    dir: &Path,
    plan: &Plan,
    study_text: &str,
    meta: &Value,
) -> Result<ReportOutcome, ReportError> {
    let mut out = ReportOutcome::default();
    let mut results: Vec<Option<RunResult>> = Vec::new();
    for r in &plan.runs {
        let rd = dir.join("runs").join(&r.id);
        if rd.join("summary.json").exists() {
            results.push(Some(load_run(&rd)?));
        } else {
            if let Ok(e) = std::fs::read_to_string(rd.join("error.txt")) {
                out.failed.push((r.id.clone(), e.trim().to_string()));
            } else {
                out.missing.push(r.id.clone());
            }
            results.push(None);
        }
    }
    let fig_dir = dir.join("figures");
    let sel = &plan.report;
    let mut sections = Vec::new();
    for sec in ["profiles", "geometry", "patch", "wear-law"] {
        if !sel.figure(sec) {
            continue;
        }
        let figures: Vec<(String, String)> = STATIC_FIGURES
            .iter()
            .filter(|(s, _, stem)| *s == sec && dir.join(format!("{stem}.png")).exists())
            .map(|(_, c, stem)| (stem.to_string(), c.to_string()))
            .collect();
        out.figures.extend(figures.iter().map(|f| f.0.clone()));
        if !figures.is_empty() {
            sections.push(Section {
                heading: static_heading(sec).into(),
                text: String::new(),
                figures,
                tables: vec![],
            });
        }
    }
    let mut group_json = Vec::new();
    for g in &plan.groups {
        let mut drawn = Vec::new();
        let mut rows = Vec::new();
        let mut members_json = Vec::new();
        for m in &g.members {
            let Some(r) = &results[m.run] else { continue };
            let reference = m.reference.and_then(|i| results[i].as_ref());
            let error_pct =
                [0, 1].map(|s| reference.and_then(|rf| error_percent(&r.depth[s], &rf.depth[s])));
            let x = g
                .trend
                .as_ref()
                .and_then(|k| m.values.get(k))
                .and_then(|v| v.parse::<f64>().ok());
            rows.push(vec![
                m.label.clone(),
                m.reference
                    .map_or(String::new(), |i| plan.runs[i].label.clone()),
                num(error_pct[0]),
                num(error_pct[1]),
                num(r.number("/max_depth_mm/left")),
                num(r.number("/max_depth_mm/right")),
                num(r.number("/worn_area_mm2/left")),
                num(r.number("/worn_area_mm2/right")),
                num(r.number("/wall_s")),
                // Runs can end early at a reprofiling limit: the Error% then compares different
                // distances, which these two columns show.
                num(r.number("/distance_km")),
                num(reference.and_then(|rf| rf.number("/distance_km"))),
            ]);
            members_json.push(json!({
                "label": m.label,
                "run": plan.runs[m.run].id,
                "reference": m.reference.map(|i| plan.runs[i].id.clone()),
                "error_pct": {"1L": error_pct[0], "1R": error_pct[1]},
            }));
            drawn.push(Drawn {
                label: &m.label,
                result: r,
                error_pct,
                x,
            });
        }
        group_json.push(json!({"name": g.name, "title": g.title, "members": members_json}));
        if drawn.is_empty() {
            continue;
        }
        let mut figures = Vec::new();
        let mut push = |stem: String, caption: &str| {
            out.figures.push(format!("figures/{stem}"));
            figures.push((format!("figures/{stem}"), caption.to_string()));
        };
        if sel.figure("wear-depth") {
            push(
                figs::wear_depth(&fig_dir, g, &drawn)?,
                "Wear depth versus profile position per run",
            );
        }
        if sel.figure("worn-profiles") {
            push(
                figs::worn_profiles(&fig_dir, g, &drawn)?,
                "New versus worn profiles",
            );
        }
        if sel.figure("evolution") {
            push(
                figs::evolution(&fig_dir, g, &drawn)?,
                "Evolution of max depth, conicity, Sd, Sh and qR with distance",
            );
        }
        if sel.figure("trend")
            && let Some(stem) = figs::trend(&fig_dir, g, &drawn)?
        {
            push(
                stem,
                "Max depth, Error% and wall time against the varied quantity",
            );
        }
        let mut tables = Vec::new();
        if sel.table("error") {
            let path = format!("tables/{}_error.csv", g.name);
            write_csv(
                &dir.join(&path),
                &[
                    "run",
                    "reference",
                    "error_1L_pct",
                    "error_1R_pct",
                    "max_depth_1L_mm",
                    "max_depth_1R_mm",
                    "worn_area_1L_mm2",
                    "worn_area_1R_mm2",
                    "wall_s",
                    "distance_km",
                    "reference_distance_km",
                ],
                rows,
            )?;
            tables.push((
                "Worn-area error against the reference (SPEC §7 Error%), maximum depth, wall time"
                    .to_string(),
                path,
            ));
        }
        sections.push(Section {
            heading: g.title.clone(),
            text: format!(
                "{} runs{}",
                drawn.len(),
                if g.members.iter().any(|m| m.reference.is_some()) {
                    "; Error% against each run's reference"
                } else {
                    ""
                }
            ),
            figures,
            tables,
        });
    }
    if let Some(path) = &plan.report.seed_table {
        sections.push(super::seed::section(dir, path, plan, &results)?);
    }
    // Study-wide tables and the class populations.
    let mut tables = Vec::new();
    let mut run_json = Vec::new();
    let mut timing_json = Vec::new();
    let mut run_rows = Vec::new();
    let mut depth_rows = Vec::new();
    let mut timing_rows = Vec::new();
    let max_wheels = results
        .iter()
        .flatten()
        .map(RunResult::wheels)
        .max()
        .unwrap_or(2);
    for (spec, r) in plan.runs.iter().zip(&results) {
        let Some(r) = r else { continue };
        let s = &r.summary;
        let text = |p: &str| {
            s.pointer(p).map_or(String::new(), |v| {
                v.as_str().map_or(v.to_string(), str::to_string)
            })
        };
        let per_wheel: Vec<(String, Option<f64>, Option<f64>)> = (0..r.wheels())
            .map(|k| {
                (
                    r.depth[k].wheel.clone(),
                    r.number(&format!("/per_wheel/{k}/max_depth_mm")),
                    r.number(&format!("/per_wheel/{k}/worn_area_mm2")),
                )
            })
            .collect();
        let km = r.number("/distance_km");
        let wall = r.number("/wall_s");
        run_rows.push(vec![
            spec.id.clone(),
            spec.label.clone(),
            text("/method"),
            num(km),
            num(r.number("/speed_mps")),
            text("/rail_inclination"),
            text("/irregularities"),
            text("/vehicle"),
            num(r.number("/iterations")),
            num(r.number("/max_depth_mm/left")),
            num(r.number("/max_depth_mm/right")),
            num(r.number("/worn_area_mm2/left")),
            num(r.number("/worn_area_mm2/right")),
            num(r.number("/conicity_3mm_initial")),
            num(r.number("/conicity_3mm_final")),
            num(r.number("/flange_thickness_mm_final/left")),
            num(r.number("/flange_thickness_mm_final/right")),
            num(r.number("/reprofiling_limit/distance_km")),
            s.pointer("/reprofiling_limit")
                .filter(|v| !v.is_null())
                .map_or(String::new(), |l| {
                    format!(
                        "{}: {}",
                        l["wheel"].as_str().unwrap_or("?"),
                        l["what"].as_str().unwrap_or("?")
                    )
                }),
        ]);
        let mut d = vec![spec.label.clone()];
        for k in 0..max_wheels {
            d.push(num(per_wheel.get(k).and_then(|w| w.1)));
        }
        depth_rows.push(d);
        let per_1000 = match (wall, km) {
            (Some(w), Some(k)) if k > 0.0 => Some(w / k * 1000.0),
            _ => None,
        };
        timing_rows.push(vec![
            spec.label.clone(),
            text("/method"),
            num(km),
            num(r.number("/iterations")),
            num(wall),
            num(per_1000),
        ]);
        run_json.push(json!({
            "id": spec.id,
            "label": spec.label,
            "method": s.get("method"),
            "distance_km": km,
            "iterations": s.get("iterations"),
            "max_depth_mm": s.get("max_depth_mm"),
            "worn_area_mm2": s.get("worn_area_mm2"),
            "per_wheel": per_wheel.iter().map(|w| json!({"wheel": w.0, "max_depth_mm": w.1, "worn_area_mm2": w.2})).collect::<Vec<_>>(),
            "conicity_3mm_initial": s.get("conicity_3mm_initial"),
            "conicity_3mm_final": s.get("conicity_3mm_final"),
            "flange_thickness_mm_final": s.get("flange_thickness_mm_final"),
            "reprofiling_limit": s.get("reprofiling_limit"),
        }));
        timing_json.push(json!({"id": spec.id, "wall_s": wall, "wall_s_per_1000_km": per_1000}));
    }
    if sel.table("runs") {
        write_csv(
            &dir.join("tables/runs.csv"),
            &[
                "id",
                "label",
                "method",
                "distance_km",
                "speed_mps",
                "rail_inclination",
                "irregularities",
                "vehicle",
                "iterations",
                "max_depth_1L_mm",
                "max_depth_1R_mm",
                "worn_area_1L_mm2",
                "worn_area_1R_mm2",
                "conicity_3mm_initial",
                "conicity_3mm_final",
                "flange_thickness_1L_mm_final",
                "flange_thickness_1R_mm_final",
                "reprofiling_limit_km",
                "reprofiling_limit",
            ],
            run_rows,
        )?;
        tables.push(("All runs".to_string(), "tables/runs.csv".to_string()));
    }
    if sel.table("max-depth") {
        let mut h = vec!["run".to_string()];
        for k in 0..max_wheels {
            h.push(format!(
                "max_depth_{}_mm",
                crate::longterm::wheel_label(k / 2, k % 2)
            ));
        }
        let h: Vec<&str> = h.iter().map(String::as_str).collect();
        write_csv(&dir.join("tables/max_depth.csv"), &h, depth_rows)?;
        tables.push((
            "Maximum wear depth per wheel".to_string(),
            "tables/max_depth.csv".to_string(),
        ));
    }
    if sel.table("timing") {
        write_csv(
            &dir.join("tables/timing.csv"),
            &[
                "run",
                "method",
                "distance_km",
                "iterations",
                "wall_s",
                "wall_s_per_1000_km",
            ],
            timing_rows,
        )?;
        tables.push((
            "Wall time per run (one core each)".to_string(),
            "tables/timing.csv".to_string(),
        ));
    }
    let mut figures = Vec::new();
    if sel.figure("classes") {
        let with: Vec<(&str, &RunResult)> = plan
            .runs
            .iter()
            .zip(&results)
            .filter_map(|(s, r)| {
                r.as_ref()
                    .filter(|r| !r.classes.is_empty())
                    .map(|r| (s.label.as_str(), r))
            })
            .collect();
        for (stem, caption) in super::class_figures::classes(&fig_dir, &with)? {
            out.figures.push(format!("figures/{stem}"));
            figures.push((format!("figures/{stem}"), caption));
        }
    }
    sections.push(Section {
        heading: "All runs".into(),
        text: String::new(),
        figures,
        tables,
    });
    write_json(
        &dir.join("report.json"),
        &json!({
            "study": plan.name,
            "results": {"runs": run_json, "groups": group_json},
            "timing": timing_json,
            "missing": out.missing,
            "failed": out.failed,
            "meta": meta,
        }),
    )?;
    let page = Page {
        dir,
        plan,
        study_text,
        meta,
        sections: &sections,
        outcome: &out,
    };
    write_atomic(&dir.join("index.md"), page.markdown()?.as_bytes())?;
    write_atomic(&dir.join("index.html"), page.html()?.as_bytes())?;
    Ok(out)
}

fn static_heading(sec: &str) -> &'static str {
    match sec {
        "profiles" => "Profiles",
        "geometry" => "Contact geometry: ORE curves and equivalent conicity, 1:20 and 1:40",
        "patch" => "A contact patch and its wear",
        _ => "Wear law",
    }
}

/// A number for a table (empty when absent or not finite).
fn num(v: Option<f64>) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{}", (x * 1e6).round() / 1e6),
        _ => String::new(),
    }
}

struct Page<'a> {
    dir: &'a Path,
    plan: &'a Plan,
    study_text: &'a str,
    meta: &'a Value,
    sections: &'a [Section],
    outcome: &'a ReportOutcome,
}

fn read_table(path: &Path) -> Result<(Vec<String>, Vec<Vec<String>>), StudyError> {
    let bad = |e: csv::Error| StudyError::Results {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let mut r = csv::Reader::from_path(path).map_err(bad)?;
    let h = r
        .headers()
        .map_err(bad)?
        .iter()
        .map(str::to_string)
        .collect();
    let mut rows = Vec::new();
    for rec in r.records() {
        rows.push(rec.map_err(bad)?.iter().map(str::to_string).collect());
    }
    Ok((h, rows))
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

impl Page<'_> {
    fn meta_lines(&self) -> Vec<(String, String)> {
        let mut v = Vec::new();
        if let Value::Object(m) = self.meta {
            for (k, x) in m {
                v.push((k.clone(), x.as_str().map_or(x.to_string(), str::to_string)));
            }
        }
        v.push((
            "runs".into(),
            format!(
                "{} in the plan, {} with results, {} missing, {} failed",
                self.plan.runs.len(),
                self.plan.runs.len() - self.outcome.missing.len() - self.outcome.failed.len(),
                self.outcome.missing.len(),
                self.outcome.failed.len()
            ),
        ));
        v
    }

    fn markdown(&self) -> Result<String, StudyError> {
        let mut s = format!(
            "# {}\n\n",
            if self.plan.title.is_empty() {
                &self.plan.name
            } else {
                &self.plan.title
            }
        );
        if !self.plan.description.is_empty() {
            s += &format!("{}\n\n", self.plan.description.trim());
        }
        for (k, v) in self.meta_lines() {
            s += &format!("- **{k}**: {v}\n");
        }
        for (id, e) in &self.outcome.failed {
            s += &format!("- **failed** `{id}`: {e}\n");
        }
        for sec in self.sections {
            s += &format!("\n## {}\n\n", sec.heading);
            if !sec.text.is_empty() {
                s += &format!("{}\n\n", sec.text);
            }
            for (stem, cap) in &sec.figures {
                s += &format!("![{cap}]({stem}.png)\n\n*{cap}* ([SVG]({stem}.svg))\n\n");
            }
            for (title, path) in &sec.tables {
                let (h, rows) = read_table(&self.dir.join(path))?;
                s += &format!(
                    "**{title}** ([CSV]({path}))\n\n| {} |\n|{}|\n",
                    h.join(" | "),
                    vec!["---"; h.len()].join("|")
                );
                for r in rows {
                    s += &format!("| {} |\n", r.join(" | "));
                }
                s += "\n";
            }
        }
        s += &format!(
            "\n## Study file\n\n```toml\n{}\n```\n",
            self.study_text.trim_end()
        );
        Ok(s)
    }

    fn html(&self) -> Result<String, StudyError> {
        let title = esc(if self.plan.title.is_empty() {
            &self.plan.name
        } else {
            &self.plan.title
        });
        let mut s = format!(
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{title}</title>\n<style>\
             body{{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}}\
             img{{max-width:100%;border:1px solid #ddd}}figure{{margin:1.5em 0}}\
             table{{border-collapse:collapse;font-size:0.85em;margin:0.5em 0 1.5em}}\
             td,th{{border:1px solid #ccc;padding:2px 6px;text-align:right}}th{{background:#f3f3f3}}\
             pre{{background:#f7f7f7;padding:1em;overflow-x:auto}}nav a{{margin-right:1em}}</style>\n\
             <script>window.addEventListener('load',function(){{var im=document.images,bad=0;\
             for(var i=0;i<im.length;i++){{if(!(im[i].complete&&im[i].naturalWidth>0))bad++;}}\
             document.body.setAttribute('data-images',im.length);\
             document.body.setAttribute('data-broken-images',bad);}});</script>\n\
             </head><body>\n<h1>{title}</h1>\n"
        );
        if !self.plan.description.is_empty() {
            s += &format!("<p>{}</p>\n", esc(self.plan.description.trim()));
        }
        s += "<ul>\n";
        for (k, v) in self.meta_lines() {
            s += &format!("<li><b>{}</b>: {}</li>\n", esc(&k), esc(&v));
        }
        for (id, e) in &self.outcome.failed {
            s += &format!(
                "<li><b>failed</b> <code>{}</code>: {}</li>\n",
                esc(id),
                esc(e)
            );
        }
        s += "</ul>\n<nav>";
        for (i, sec) in self.sections.iter().enumerate() {
            s += &format!("<a href=\"#s{i}\">{}</a>", esc(&sec.heading));
        }
        s += "<a href=\"#study\">Study file</a></nav>\n";
        for (i, sec) in self.sections.iter().enumerate() {
            s += &format!("<h2 id=\"s{i}\">{}</h2>\n", esc(&sec.heading));
            if !sec.text.is_empty() {
                s += &format!("<p>{}</p>\n", esc(&sec.text));
            }
            for (stem, cap) in &sec.figures {
                s += &format!(
                    "<figure><img src=\"{stem}.png\" alt=\"{c}\"><figcaption>{c} (<a href=\"{stem}.svg\">SVG</a>)</figcaption></figure>\n",
                    c = esc(cap)
                );
            }
            for (title, path) in &sec.tables {
                let (h, rows) = read_table(&self.dir.join(path))?;
                s += &format!(
                    "<p><b>{}</b> (<a href=\"{path}\">CSV</a>)</p>\n<table><tr>",
                    esc(title)
                );
                for x in h {
                    s += &format!("<th>{}</th>", esc(&x));
                }
                s += "</tr>\n";
                for r in rows {
                    s += "<tr>";
                    for x in r {
                        s += &format!("<td>{}</td>", esc(&x));
                    }
                    s += "</tr>\n";
                }
                s += "</table>\n";
            }
        }
        s += &format!(
            "<h2 id=\"study\">Study file</h2>\n<pre>{}</pre>\n</body></html>\n",
            esc(self.study_text)
        );
        Ok(s)
    }
}
