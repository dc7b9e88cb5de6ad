//! The life report's two readable pages, `index.md` and `index.html` (self-contained: inline
//! style, no external resources, figures linked as `figures/<stem>.png` with their SVG): the
//! cases, the life summary (median and P10–P90, which limits and wheels ended the lives, the
//! censored members), the cases' shares of distance and wear, the figures and the members.

use super::life::{FAN_GRID, LifeSummary, reached_km, status};
use crate::life::results::{LifeResults, MemberEnd};

/// A figure written: its stem under `figures/` and its caption.
#[derive(Debug, Clone, PartialEq)]
pub struct Drawn {
    /// File stem (`figures/<stem>.png` and `.svg`).
    pub stem: String,
    /// What it shows.
    pub caption: String,
}

/// One piece of the page.
pub(crate) enum Block {
    /// A section heading.
    Heading(String),
    /// A paragraph of text.
    Para(String),
    /// A table: header and rows.
    Table(Vec<String>, Vec<Vec<String>>),
    /// A figure.
    Figure(Drawn),
}

/// The page: a title and its blocks in order.
pub(crate) struct Page {
    title: String,
    blocks: Vec<Block>,
}

fn km(x: f64) -> String {
    if !x.is_finite() {
        String::new()
    } else if x.abs() >= 100.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.2}")
    }
}

fn pct(x: f64) -> String {
    if x.is_finite() {
        format!("{:.1}", 100.0 * x)
    } else {
        "–".into()
    }
}

fn members(ix: &[usize]) -> String {
    let list: Vec<String> = ix.iter().map(usize::to_string).collect();
    let s = if ix.len() == 1 { "" } else { "s" };
    format!("member{s} {}", list.join(", "))
}

fn strings<const N: usize>(v: [&str; N]) -> Vec<String> {
    v.map(String::from).to_vec()
}

fn life_blocks(r: &LifeResults, s: &LifeSummary, b: &mut Vec<Block>) {
    b.push(Block::Heading("Life".into()));
    let n = r.members.len();
    b.push(Block::Para(match s.life {
        Some(l) => format!(
            "Life (distance to the first reprofiling limit): median {} km, P10–P90 {}–{} km, over the {} of {n} members a limit ended (type-7 quantiles).",
            km(l.median), km(l.p10), km(l.p90), s.ended_by_limit
        ),
        None if n == 0 => "The ensemble has no members: there is nothing to show.".into(),
        None => format!("None of the {n} members reached a reprofiling limit: there is no life to show."),
    }));
    if !s.limits.is_empty() {
        let rows = s
            .limit_wheels
            .iter()
            .map(|(k, w)| {
                let wheels: Vec<String> = w.iter().map(|(w, c)| format!("{w}: {c}")).collect();
                vec![
                    k.clone(),
                    s.limits.get(k).copied().unwrap_or(0).to_string(),
                    wheels.join(", "),
                ]
            })
            .collect();
        b.push(Block::Table(
            strings(["limit", "lives ended", "on wheels"]),
            rows,
        ));
    }
    let mut censored = Vec::new();
    if !s.cap.is_empty() {
        censored.push(format!(
            "{} reached the distance cap of {} km first ({})",
            s.cap.len(),
            km(r.max_distance_km),
            members(&s.cap)
        ));
    }
    if !s.pending.is_empty() {
        censored.push(format!(
            "{} pending or interrupted ({})",
            s.pending.len(),
            members(&s.pending)
        ));
    }
    if !s.failed.is_empty() {
        censored.push(format!(
            "{} failed ({})",
            s.failed.len(),
            members(&s.failed)
        ));
    }
    if !censored.is_empty() {
        b.push(Block::Para(format!(
            "Censored members: {}. Their lives are not in the median and band above; those that stopped at the cap or are pending would have lived longer, so the spread understates the life.",
            censored.join("; ")
        )));
    }
}

fn case_blocks(r: &LifeResults, b: &mut Vec<Block>) {
    b.push(Block::Heading("Cases".into()));
    if r.cases.is_empty() {
        b.push(Block::Para("The service profile has no cases.".into()));
        return;
    }
    let head = strings([
        "case",
        "name",
        "track",
        "length (m)",
        "speed (km/h)",
        "share (%)",
        "irregularities",
        "friction",
        "vehicle",
    ]);
    let rows = r
        .cases
        .iter()
        .enumerate()
        .map(|(c, x)| {
            vec![
                (c + 1).to_string(),
                x.name.clone(),
                x.track.clone(),
                format!("{:.0}", x.track_length_m),
                format!("{:.1}", x.speed_mps * 3.6),
                pct(x.share),
                x.irregularities.clone(),
                x.friction
                    .map_or("member's draw or vehicle's".into(), |f| format!("{f}")),
                x.vehicle.clone(),
            ]
        })
        .collect();
    b.push(Block::Table(head, rows));
    b.push(Block::Heading("Shares of distance and wear".into()));
    let wear = r.case_share_of_wear();
    let rows = r
        .cases
        .iter()
        .zip(&wear)
        .enumerate()
        .map(|(c, (x, w))| {
            let ratio = if x.share > 0.0 && w.is_finite() {
                format!("{:.2}", w / x.share)
            } else {
                "–".into()
            };
            vec![
                (c + 1).to_string(),
                x.name.clone(),
                pct(x.share),
                pct(*w),
                ratio,
            ]
        })
        .collect();
    let head = strings([
        "case",
        "name",
        "share of distance (%)",
        "share of wear (%)",
        "wear / distance",
    ]);
    b.push(Block::Table(head, rows));
    b.push(Block::Para(
        "The share of the wear is the case's part of the mass its laps removed from all wheels, summed over all members (– where nothing was removed yet).".into(),
    ));
}

fn member_rows(r: &LifeResults) -> Vec<Vec<String>> {
    r.members
        .iter()
        .map(|m| {
            let (wheel, limit, note) = match &m.end {
                MemberEnd::Limit { wheel, limit, .. } => {
                    (wheel.clone(), limit.clone(), String::new())
                }
                MemberEnd::Failed { error, .. } => (String::new(), String::new(), error.clone()),
                _ => Default::default(),
            };
            vec![
                m.draws.member.to_string(),
                status(&m.end).into(),
                km(reached_km(m)),
                wheel,
                limit,
                m.draws
                    .friction
                    .map_or(String::new(), |f| format!("{f:.3}")),
                m.evolution.len().saturating_sub(1).to_string(),
                m.fallback_updates.to_string(),
                format!("{:.1}", m.wall_s),
                note,
            ]
        })
        .collect()
}

/// How to read a fan chart (said once on the page, above the figures).
fn fan_reading() -> String {
    format!(
        "Fan charts: every member as a thin line; the median and the P10–P90 band (type-7 quantiles) of the members still running at each of {FAN_GRID} distances from 0 to the longest member's last update, each member interpolated linearly between its updates. Members drop out as a limit ends their life, so past the first lives the band describes the longer-lived members only."
    )
}

/// The page of a life report.
pub(crate) fn page(r: &LifeResults, s: &LifeSummary, figures: &[Drawn]) -> Page {
    let mut b = vec![Block::Para(format!(
        "{} members, each run to its first reprofiling limit or to {} km; one row per member in life.csv (its draws, how it ended, each wheel's depth and gauge at its last update).",
        r.members.len(),
        km(r.max_distance_km)
    ))];
    case_blocks(r, &mut b);
    life_blocks(r, s, &mut b);
    b.push(Block::Heading("Figures".into()));
    if figures.iter().any(|f| f.stem.starts_with("fan_")) {
        b.push(Block::Para(fan_reading()));
    } else {
        b.push(Block::Para(
            "No member has an update past its initial state: there are no fan charts to show."
                .into(),
        ));
    }
    if figures.is_empty() {
        b.push(Block::Para("There is nothing to draw.".into()));
    }
    b.extend(figures.iter().cloned().map(Block::Figure));
    b.push(Block::Heading("Members".into()));
    if r.members.is_empty() {
        b.push(Block::Para("No members.".into()));
    } else {
        let head = strings([
            "member",
            "status",
            "life or reached (km)",
            "wheel",
            "limit",
            "friction",
            "updates",
            "fallback updates",
            "wall (s)",
            "error",
        ]);
        b.push(Block::Table(head, member_rows(r)));
    }
    Page {
        title: format!("Wheel life: {}", r.name),
        blocks: b,
    }
}

/// A figure's alt text: its caption up to the first colon.
fn alt(f: &Drawn) -> &str {
    f.caption.split(':').next().unwrap_or("figure")
}

fn md_cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

/// `index.md`.
pub(crate) fn markdown(p: &Page) -> String {
    let mut s = format!("# {}\n\n", p.title);
    for b in &p.blocks {
        match b {
            Block::Heading(h) => s += &format!("## {h}\n\n"),
            Block::Para(t) => s += &format!("{t}\n\n"),
            Block::Figure(f) => {
                s += &format!(
                    "![{a}](figures/{0}.png)\n\n*{c}* ([SVG](figures/{0}.svg))\n\n",
                    f.stem,
                    a = alt(f),
                    c = f.caption
                )
            }
            Block::Table(h, rows) => {
                let h: Vec<String> = h.iter().map(|x| md_cell(x)).collect();
                s += &format!(
                    "| {} |\n|{}|\n",
                    h.join(" | "),
                    vec!["---"; h.len()].join("|")
                );
                for r in rows {
                    s += &format!(
                        "| {} |\n",
                        r.iter().map(|x| md_cell(x)).collect::<Vec<_>>().join(" | ")
                    );
                }
                s += "\n";
            }
        }
    }
    s
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `index.html` (self-contained; its load handler counts images and broken images into
/// `data-images` and `data-broken-images` on the body, for a headless browser to check).
pub(crate) fn html(p: &Page) -> String {
    let title = esc(&p.title);
    let mut s = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{title}</title>\n<style>\
         body{{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}}\
         img{{max-width:100%;border:1px solid #ddd}}figure{{margin:1.5em 0}}\
         table{{border-collapse:collapse;font-size:0.85em;margin:0.5em 0 1.5em}}\
         td,th{{border:1px solid #ccc;padding:2px 6px;text-align:right}}th{{background:#f3f3f3}}</style>\n\
         <script>window.addEventListener('load',function(){{var im=document.images,bad=0;\
         for(var i=0;i<im.length;i++){{if(!(im[i].complete&&im[i].naturalWidth>0))bad++;}}\
         document.body.setAttribute('data-images',im.length);\
         document.body.setAttribute('data-broken-images',bad);}});</script>\n\
         </head><body>\n<h1>{title}</h1>\n"
    );
    for b in &p.blocks {
        match b {
            Block::Heading(h) => s += &format!("<h2>{}</h2>\n", esc(h)),
            Block::Para(t) => s += &format!("<p>{}</p>\n", esc(t)),
            Block::Figure(f) => {
                s += &format!(
                    "<figure><img src=\"figures/{0}.png\" alt=\"{a}\"><figcaption>{c} (<a href=\"figures/{0}.svg\">SVG</a>)</figcaption></figure>\n",
                    f.stem,
                    a = esc(alt(f)),
                    c = esc(&f.caption)
                )
            }
            Block::Table(h, rows) => {
                s += "<table><tr>";
                for x in h {
                    s += &format!("<th>{}</th>", esc(x));
                }
                s += "</tr>\n";
                for r in rows {
                    s += "<tr>";
                    for x in r {
                        s += &format!("<td>{}</td>", esc(x));
                    }
                    s += "</tr>\n";
                }
                s += "</table>\n";
            }
        }
    }
    s += "</body></html>\n";
    s
}
