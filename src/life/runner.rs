//! Running a service profile's ensemble into a folder (`wheelwear life`): the profile stored
//! (`service.json`; a resumed run must have the same, whatever its member count), this shard's
//! members in parallel — each a mixed closed loop (`longterm::mixed`) in `members/m<k>/`,
//! checkpointed after every update, to its first reprofiling limit or the distance cap — then
//! `life.csv`, the report and `summary.json` over every member found.
//!
//! A member's folder holds `member.json` (its draws), `checkpoint/` (while it runs), and when it
//! ends `result.json` (how it ended, its evolution, the wear per case), the wear run's result
//! files (`summary.json`, `evolution.csv`, worn profiles and depths) and, if it failed,
//! `error.txt`. With `resume`, members with a `result.json` are kept and members with a
//! checkpoint continue it bit for bit; members are independent, so neither the order, the
//! number of jobs nor the sharding changes a result.

use super::members::{draws, member_cases};
use super::results::{CaseInfo, LifeResults, MemberDraws, MemberEnd, MemberResult};
use super::{LifeError, ServiceProfile};
use crate::longterm::{MixedRun, wheel_label, write_results};
use crate::output::{write_atomic, write_json};
use crate::study::in_shard;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Distance (km) at which the summary sets the members' spread of worn area beside their
/// spread of life.
pub const WEAR_SPREAD_KM: f64 = 1500.0;

/// How to run an ensemble.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LifeControl {
    /// Members (None: the profile's).
    pub members: Option<usize>,
    /// Members run at once (each also runs its cases in parallel).
    pub jobs: usize,
    /// Run only the members of shard k of n (1-based k), `index % n == k − 1`.
    pub shard: Option<(usize, usize)>,
    /// Keep finished members and continue checkpointed ones.
    pub resume: bool,
    /// Stop each member after this many updates in this session (its checkpoint continues it).
    pub stop_after_updates: Option<u64>,
}

impl Default for LifeControl {
    fn default() -> Self {
        Self {
            members: None,
            jobs: 1,
            shard: None,
            resume: false,
            stop_after_updates: None,
        }
    }
}

/// Receives the members' progress.
pub trait LifeProgress: Sync {
    /// Member `member` did an update: `distance_km` so far; `message` says depth and gauge.
    fn update(&self, member: usize, distance_km: f64, message: &str);
    /// Member `member` ended (or stopped: [`MemberEnd::Pending`]).
    fn done(&self, member: usize, end: &MemberEnd);
    /// A warning about an input.
    fn warning(&self, message: &str) {
        let _ = message;
    }
}

/// What a life run did.
#[derive(Debug, Clone)]
pub struct LifeOutcome {
    /// Everything found in the folder after the run.
    pub results: LifeResults,
    /// Members run (or continued) in this session.
    pub ran: usize,
    /// Finished members kept from an earlier session.
    pub kept: usize,
    /// The report's numbers (also in `summary.json`).
    pub summary: serde_json::Value,
}

/// The folder of member `k`.
pub fn member_dir(out: &Path, k: usize) -> PathBuf {
    out.join("members").join(format!("m{k:03}"))
}

fn io<'a>(what: &'static str, path: &'a Path) -> impl FnOnce(std::io::Error) -> LifeError + 'a {
    move |source| LifeError::Io {
        what,
        path: path.to_path_buf(),
        source,
    }
}

/// The profile as stored and compared on resume: everything but the member count.
fn stored(p: &ServiceProfile) -> String {
    let mut p = p.clone();
    p.ensemble.members = None;
    serde_json::to_string_pretty(&p).unwrap_or_default()
}

/// Runs the ensemble of `p` (its relative paths against `base`) into `out`.
pub fn run_life(
    p: &ServiceProfile,
    base: &Path,
    out: &Path,
    control: &LifeControl,
    progress: &dyn LifeProgress,
) -> Result<LifeOutcome, LifeError> {
    let start = Instant::now();
    let n = control.members.unwrap_or(p.members());
    if n == 0 {
        return Err(LifeError::Invalid("--members must be ≥ 1, got 0".into()));
    }
    if let Some((k, of)) = control.shard
        && !(of >= 1 && (1..=of).contains(&k))
    {
        return Err(LifeError::Invalid(format!(
            "--shard must be K/N with 1 ≤ K ≤ N, got {k}/{of}"
        )));
    }
    let service = out.join("service.json");
    if control.resume && service.exists() {
        let old = std::fs::read_to_string(&service).map_err(io("reading", &service))?;
        if old != stored(p) {
            return Err(LifeError::Invalid(format!(
                "{} holds another service profile: run without --resume (or use another --out)",
                out.display()
            )));
        }
    } else if !control.resume && out.join("members").exists() {
        let m = out.join("members");
        std::fs::remove_dir_all(&m).map_err(io("clearing", &m))?;
    }
    write_atomic(&service, stored(p).as_bytes())?;
    // Member 0's cases, built once before the members run: checks every file the profile names,
    // and gives the vehicle's wheelset count for the radius draws.
    let tracks = out.join("tracks");
    let mut warn = |m: &str| progress.warning(m);
    let (cases, infos) = member_cases(p, &draws(p, 0, 0), base, &tracks, &mut warn)?;
    let wheelsets = cases[0].scenario.wheels.len();
    drop(cases);
    write_json(&out.join("cases.json"), &infos)?;
    let mine: Vec<usize> = (0..n)
        .filter(|&k| control.shard.is_none_or(|shard| in_shard(k, shard)))
        .collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(control.jobs.max(1))
        .build()?;
    let ran: Vec<Result<bool, LifeError>> = pool.install(|| {
        use rayon::prelude::*;
        mine.par_iter()
            .map(|&k| run_member(p, base, out, k, wheelsets, control, progress))
            .collect()
    });
    let mut kept = 0;
    let mut count = 0;
    for r in ran {
        if r? {
            count += 1;
        } else {
            kept += 1;
        }
    }
    let results = read_results(out, p, n)?;
    let mut summary = write_report(out, &results)?;
    summary["wall_s"] = json!(start.elapsed().as_secs_f64());
    summary["members_run"] = json!(count);
    summary["members_kept"] = json!(kept);
    write_json(&out.join("summary.json"), &summary)?;
    Ok(LifeOutcome {
        results,
        ran: count,
        kept,
        summary,
    })
}

/// Runs (or continues) member `k`; false when a finished member was kept.
fn run_member(
    p: &ServiceProfile,
    base: &Path,
    out: &Path,
    k: usize,
    wheelsets: usize,
    control: &LifeControl,
    progress: &dyn LifeProgress,
) -> Result<bool, LifeError> {
    let dir = member_dir(out, k);
    if control.resume && dir.join("result.json").exists() {
        return Ok(false);
    }
    let d = draws(p, k, wheelsets);
    write_json(&dir.join("member.json"), &d)?;
    let start = Instant::now();
    let mut warn = |m: &str| progress.warning(&format!("member {k}: {m}"));
    let (cases, _) = member_cases(p, &d, base, &out.join("tracks"), &mut warn)?;
    let checkpoint = dir.join("checkpoint").join("mix.json");
    let mut run = if control.resume && checkpoint.exists() {
        MixedRun::resume(cases, MixedRun::load(&dir)?)?
    } else {
        MixedRun::new(cases)?
    };
    let mut updates = 0u64;
    let mut failure = None;
    while !run.finished() {
        if control.stop_after_updates.is_some_and(|s| updates >= s) {
            let distance_km = run.leader().state().distance_m() * 1e-3;
            progress.done(k, &MemberEnd::Pending { distance_km });
            return Ok(true);
        }
        match run.step(&|_| {}) {
            Ok(_) => {}
            Err(e) => {
                failure = Some(e.to_string());
                break;
            }
        }
        run.save(&dir)?;
        updates += 1;
        let st = run.leader().state();
        progress.update(k, st.distance_m() * 1e-3, &gauge_message(st));
    }
    let st = run.leader().state();
    let distance_km = st.distance_m() * 1e-3;
    let end = match (failure, st.stopped_at_limit()) {
        (Some(error), _) => {
            write_atomic(&dir.join("error.txt"), error.as_bytes())?;
            MemberEnd::Failed { distance_km, error }
        }
        (None, Some((wheel, limit))) => MemberEnd::Limit {
            life_km: distance_km,
            wheel,
            limit,
        },
        (None, None) => MemberEnd::Cap { distance_km },
    };
    let extra = json!({
        "member": k,
        "cases": run.names(),
        "shares": run.shares(),
        "case_mass_mg": run.case_mass_mg(),
        "note": "sections.csv, lateral.csv and t_gamma describe the first case's last lap only",
    });
    write_results(&dir, run.leader(), extra)?;
    let result = MemberResult {
        draws: d,
        end: end.clone(),
        evolution: st.evolution.clone(),
        case_mass_mg: run.case_mass_mg().to_vec(),
        fallback_updates: st
            .evolution
            .iter()
            .filter(|r| r.dynamics_fallback.is_some())
            .count(),
        wall_s: st.wall_s.max(start.elapsed().as_secs_f64()),
    };
    // Compact: it holds every evolution row.
    let bytes = serde_json::to_vec(&result).map_err(|e| LifeError::Invalid(e.to_string()))?;
    write_atomic(&dir.join("result.json"), &bytes)?;
    progress.done(k, &end);
    Ok(true)
}

/// The progress line of an update: the worst wheel's depth, Sd and qR.
fn gauge_message(st: &crate::longterm::RunState) -> String {
    let Some(r) = st.evolution.last() else {
        return String::new();
    };
    let mut worst = (0, 0, f64::NEG_INFINITY);
    for (w, pair) in r.wheels.iter().enumerate() {
        for (s, x) in pair.iter().enumerate() {
            if x.max_depth_m > worst.2 {
                worst = (w, s, x.max_depth_m);
            }
        }
    }
    let x = r.wheels[worst.0][worst.1];
    format!(
        "update {}, {} depth {:.2} mm, Sd {:.1}, Sh {:.1}, qR {:.1} mm",
        r.iteration,
        wheel_label(worst.0, worst.1),
        x.max_depth_m * 1e3,
        x.sd_mm,
        x.sh_mm,
        x.qr_mm
    )
}

/// Everything `out` holds of members 0..n: finished members from `result.json`, running or
/// stopped ones from their checkpoint (pending), absent ones pending at 0 km.
pub fn read_results(out: &Path, p: &ServiceProfile, n: usize) -> Result<LifeResults, LifeError> {
    let path = out.join("cases.json");
    let text = std::fs::read(&path).map_err(io("reading", &path))?;
    let cases: Vec<CaseInfo> = serde_json::from_slice(&text)
        .map_err(|e| LifeError::Invalid(format!("{}: {e}", path.display())))?;
    let mut members = Vec::with_capacity(n);
    let mut wheels = Vec::new();
    for k in 0..n {
        let dir = member_dir(out, k);
        let result = dir.join("result.json");
        let m = if result.exists() {
            let text = std::fs::read(&result).map_err(io("reading", &result))?;
            serde_json::from_slice(&text)
                .map_err(|e| LifeError::Invalid(format!("{}: {e}", result.display())))?
        } else {
            let draws = std::fs::read(dir.join("member.json"))
                .ok()
                .and_then(|t| serde_json::from_slice(&t).ok())
                .unwrap_or(MemberDraws {
                    member: k,
                    ..MemberDraws::default()
                });
            match MixedRun::load(&dir) {
                Ok(st) => MemberResult {
                    draws,
                    end: MemberEnd::Pending {
                        distance_km: st.leader.distance_m() * 1e-3,
                    },
                    evolution: st.leader.evolution.clone(),
                    case_mass_mg: st.case_mass_mg,
                    fallback_updates: 0,
                    wall_s: st.leader.wall_s,
                },
                Err(_) => MemberResult {
                    draws,
                    end: MemberEnd::Pending { distance_km: 0.0 },
                    evolution: Vec::new(),
                    case_mass_mg: Vec::new(),
                    fallback_updates: 0,
                    wall_s: 0.0,
                },
            }
        };
        if wheels.is_empty()
            && let Some(r) = m.evolution.first()
        {
            wheels = (0..r.wheels.len())
                .flat_map(|w| [wheel_label(w, 0), wheel_label(w, 1)])
                .collect();
        }
        members.push(m);
    }
    Ok(LifeResults {
        name: p.name.clone(),
        cases,
        wheels,
        members,
        max_distance_km: p.max_distance_km(),
    })
}

/// Writes `life.csv`, the figures and the pages; returns the report's numbers.
pub fn write_report(out: &Path, r: &LifeResults) -> Result<serde_json::Value, LifeError> {
    let mut v = crate::report::life::write_life_report(out, r)
        .map_err(|e| LifeError::Report(e.to_string()))?;
    // The members' spread of life beside their spread of wear at 1500 km (the default study's
    // distance): (P90 − P10) / median of each.
    let relative = |s: &super::Spread| (s.p90 - s.p10) / s.median;
    let areas: serde_json::Map<String, serde_json::Value> = r
        .worn_area_spread_at(WEAR_SPREAD_KM)
        .into_iter()
        .map(|(wheel, s)| {
            let v = s.map_or(serde_json::Value::Null, |s| {
                json!({"p10": s.p10, "median": s.median, "p90": s.p90, "n": s.n,
                       "relative_spread": relative(&s)})
            });
            (wheel, v)
        })
        .collect();
    v["worn_area_mm2_at_1500km"] = serde_json::Value::Object(areas);
    // Per wheel, the lives it ended (a member stops at its first limit, so the other wheels'
    // lives are only known to be longer).
    let by_wheel: serde_json::Map<String, serde_json::Value> = r
        .wheels
        .iter()
        .map(|label| {
            let lives: Vec<f64> = r
                .members
                .iter()
                .filter_map(|m| match &m.end {
                    MemberEnd::Limit { life_km, wheel, .. } if wheel == label => Some(*life_km),
                    _ => None,
                })
                .collect();
            let v = super::Spread::of(&lives).map_or(
                serde_json::Value::Null,
                |s| json!({"p10": s.p10, "median": s.median, "p90": s.p90, "n": s.n}),
            );
            (label.clone(), v)
        })
        .collect();
    v["life_km_by_wheel"] = serde_json::Value::Object(by_wheel);
    v["life_relative_spread"] = json!(r.life_spread().map(|s| relative(&s)));
    v["name"] = json!(r.name);
    v["members"] = json!(r.members.len());
    Ok(v)
}
