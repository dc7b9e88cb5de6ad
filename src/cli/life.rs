//! `wheelwear life [FILE] [--members N] [--jobs J] [--shard K/N] [--resume] --out DIR` and
//! `wheelwear life merge DIR... [--out OUT]`: a service profile's ensemble (`wheelwear::life`), its
//! members in parallel with a progress line each, then `life.csv`, the report and
//! `summary.json`; `merge` joins the member folders of shards (same profile) into one report.

use super::study::copy_dir;
use anyhow::Context;
use clap::{Args, Subcommand};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use wheelwear::builtin::{Kind, resolve};
use wheelwear::life::runner::{member_dir, write_report};
use wheelwear::life::{
    LifeControl, LifeProgress, MemberEnd, ServiceProfile, read_results, run_life,
};
use wheelwear::output::write_atomic;

/// The built-in service profile used without FILE.
const DEFAULT_PROFILE: &str = "network";

/// Arguments of `wheelwear life`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct LifeArgs {
    #[command(subcommand)]
    command: Option<LifeCommand>,
    /// Service profile (TOML) or built-in name [default: network].
    file: Option<PathBuf>,
    /// Ensemble members (overrides the profile's `ensemble.members`; ≥ 1).
    #[arg(long)]
    members: Option<usize>,
    /// Members run at the same time [default: one per core].
    #[arg(long)]
    jobs: Option<usize>,
    /// Run only the members k with k mod N = K − 1 (1-based K), e.g. a Slurm array task.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Keep finished members and continue interrupted ones from their checkpoints.
    #[arg(long)]
    resume: bool,
    /// Largest wear depth of one profile update (mm; overrides the profile's
    /// `max_depth_step_mm`): halve it to check the life's convergence in the update step.
    #[arg(long, value_name = "MM", value_parser = super::number::finite)]
    max_depth_step_mm: Option<f64>,
    /// Shorten the update step while the per-lap wear changes between updates by more than this
    /// (relative L1; overrides the profile's `max_wear_change`; 0 = off, the fixed step)
    /// [default: 0.3].
    #[arg(long, value_name = "CHANGE", value_parser = super::number::finite)]
    max_wear_change: Option<f64>,
    /// Output folder [default: reports/out/life/<profile name>].
    #[arg(long)]
    out: Option<PathBuf>,
    /// No progress display.
    #[arg(long)]
    quiet: bool,
    /// Stop every member after this many updates (checkpoints kept; continue with --resume).
    #[arg(long, value_name = "N", hide = true)]
    stop_after_updates: Option<u64>,
}

#[derive(Debug, Subcommand)]
enum LifeCommand {
    /// Join the member folders of a life run's shards (same service profile) into one report.
    Merge {
        /// Output folders of the shards.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Folder of the joined report [default: the first DIR].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Members of the ensemble [default: as many as the folders hold].
        #[arg(long)]
        members: Option<usize>,
    },
}

/// The members' progress: a bar per running member above the overall bar.
struct Bars {
    multi: indicatif::MultiProgress,
    overall: indicatif::ProgressBar,
    bars: Mutex<std::collections::HashMap<usize, indicatif::ProgressBar>>,
    max_km: f64,
    show: bool,
    quiet: bool,
}

impl Bars {
    fn bar(&self, member: usize) -> indicatif::ProgressBar {
        let mut bars = self.bars.lock().unwrap_or_else(|e| e.into_inner());
        bars.entry(member)
            .or_insert_with(|| {
                let pb = self
                    .multi
                    .insert_before(&self.overall, indicatif::ProgressBar::new_spinner());
                pb.set_style(
                    indicatif::ProgressStyle::with_template("member {prefix:>3} {pos:>7} km {msg}")
                        .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner()),
                );
                pb.set_prefix(member.to_string());
                pb
            })
            .clone()
    }
}

impl LifeProgress for Bars {
    fn update(&self, member: usize, distance_km: f64, message: &str) {
        let pb = self.bar(member);
        pb.set_position(distance_km.min(self.max_km) as u64);
        pb.set_message(message.to_string());
    }

    fn done(&self, member: usize, end: &MemberEnd) {
        if let Some(pb) = self
            .bars
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .remove(&member)
        {
            pb.finish_and_clear();
            self.multi.remove(&pb);
        }
        self.overall.inc(1);
        let line = match end {
            MemberEnd::Limit {
                life_km,
                wheel,
                limit,
            } => format!("  member {member}: life {life_km:.0} km, wheel {wheel}: {limit}"),
            MemberEnd::Cap { distance_km } => {
                format!("  member {member}: no limit within {distance_km:.0} km (censored)")
            }
            MemberEnd::Failed { distance_km, error } => {
                format!("  member {member}: FAILED at {distance_km:.0} km: {error}")
            }
            MemberEnd::Pending { distance_km } => format!(
                "  member {member}: stopped at {distance_km:.0} km as asked (checkpoint kept)"
            ),
        };
        if self.show {
            let _ = self.multi.println(line);
        } else if !self.quiet {
            println!("{line}");
        }
    }

    fn warning(&self, message: &str) {
        self.multi.suspend(|| eprintln!("warning: {message}"));
    }
}

fn read_profile(path: &Path) -> anyhow::Result<ServiceProfile> {
    let text = wheelwear::builtin::read_to_string(path)
        .with_context(|| format!("cannot read service profile {}", path.display()))?;
    Ok(ServiceProfile::from_toml_str(
        &text,
        &path.display().to_string(),
    )?)
}

/// `wheelwear life`.
pub fn run(a: LifeArgs) -> anyhow::Result<()> {
    if let Some(LifeCommand::Merge { dirs, out, members }) = a.command {
        return merge(&dirs, out, members);
    }
    let start = std::time::Instant::now();
    let path = match &a.file {
        Some(f) => resolve(Kind::Service, &f.to_string_lossy(), Path::new(""))?,
        None => wheelwear::builtin::by_name(Kind::Service, DEFAULT_PROFILE)
            .map(wheelwear::builtin::Builtin::path)
            .context("the default service profile is not built in")?,
    };
    let mut profile = read_profile(&path)?;
    if let Some(step) = a.max_depth_step_mm {
        anyhow::ensure!(
            step > 0.0 && step <= 10.0,
            "--max-depth-step-mm must be in (0, 10] mm, got {step}"
        );
        profile.max_depth_step_mm = Some(step);
    }
    if let Some(c) = a.max_wear_change {
        anyhow::ensure!(
            (0.0..=2.0).contains(&c),
            "--max-wear-change must be in [0, 2] (0: off), got {c}"
        );
        profile.max_wear_change = Some(c);
    }
    let shard = a
        .shard
        .as_deref()
        .map(wheelwear::study::parse_shard)
        .transpose()?;
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    anyhow::ensure!(jobs >= 1, "--jobs must be at least 1");
    if a.members == Some(0) {
        anyhow::bail!("--members must be ≥ 1, got 0");
    }
    let out = a.out.clone().unwrap_or_else(|| {
        PathBuf::from("reports/out/life").join(wheelwear::study::plan::slug(&profile.name))
    });
    let n = a.members.unwrap_or(profile.members());
    let show = !a.quiet && std::io::stderr().is_terminal();
    let multi = indicatif::MultiProgress::new();
    if !show {
        multi.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let overall = multi.add(indicatif::ProgressBar::new(n as u64));
    overall.set_style(
        indicatif::ProgressStyle::with_template("life {pos}/{len} members {elapsed}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    if !a.quiet {
        println!(
            "life {}: {} cases, {n} members, {jobs} at a time -> {}",
            profile.name,
            profile.cases.len(),
            out.display()
        );
    }
    let bars = Bars {
        multi,
        overall,
        bars: Mutex::new(Default::default()),
        max_km: profile.max_distance_km(),
        show,
        quiet: a.quiet,
    };
    let control = LifeControl {
        members: a.members,
        jobs,
        shard,
        resume: a.resume,
        stop_after_updates: a.stop_after_updates,
    };
    let base = path.parent().unwrap_or(Path::new(""));
    let outcome = run_life(&profile, base, &out, &control, &bars)?;
    bars.overall.finish_and_clear();
    if !a.quiet {
        let s = &outcome.summary;
        println!(
            "report: {} — life median {} km (P10 {} – P90 {}), {} run, {} kept, {:.1} s",
            out.join("index.html").display(),
            s["life_km"]["median"],
            s["life_km"]["p10"],
            s["life_km"]["p90"],
            outcome.ran,
            outcome.kept,
            start.elapsed().as_secs_f64()
        );
    }
    let failed: Vec<String> = outcome
        .results
        .members
        .iter()
        .filter_map(|m| match &m.end {
            MemberEnd::Failed { error, .. } => Some(format!("member {}: {error}", m.draws.member)),
            _ => None,
        })
        .collect();
    anyhow::ensure!(
        failed.is_empty(),
        "{} members failed (the report lists them):\n{}",
        failed.len(),
        failed.join("\n")
    );
    Ok(())
}

/// `wheelwear life merge DIR... [--out OUT] [--members N]`.
fn merge(dirs: &[PathBuf], out: Option<PathBuf>, members: Option<usize>) -> anyhow::Result<()> {
    let out = out.unwrap_or_else(|| dirs[0].clone());
    let read = |d: &Path| -> anyhow::Result<String> {
        std::fs::read_to_string(d.join("service.json"))
            .with_context(|| format!("{} is not a life folder (no service.json)", d.display()))
    };
    let service = read(&dirs[0])?;
    let profile: ServiceProfile = serde_json::from_str(&service)
        .with_context(|| format!("reading {}", dirs[0].join("service.json").display()))?;
    let mut n = 0;
    for d in dirs {
        anyhow::ensure!(
            read(d)? == service,
            "{} holds another service profile than {}: only shards of one profile merge",
            d.display(),
            dirs[0].display()
        );
        if d != &out {
            for f in ["service.json", "cases.json"] {
                write_atomic(&out.join(f), &std::fs::read(d.join(f))?)?;
            }
            if d.join("tracks").exists() {
                copy_dir(&d.join("tracks"), &out.join("tracks"))?;
            }
        }
        let m = d.join("members");
        if let Ok(entries) = std::fs::read_dir(&m) {
            for e in entries {
                let e = e?;
                let name = e.file_name().to_string_lossy().into_owned();
                let Some(k) = name.strip_prefix('m').and_then(|k| k.parse::<usize>().ok()) else {
                    continue;
                };
                n = n.max(k + 1);
                let target = member_dir(&out, k);
                let finished = e.path().join("result.json").exists();
                if d != &out && (finished || !target.join("result.json").exists()) {
                    copy_dir(&e.path(), &target)?;
                }
            }
        }
    }
    let n = members.unwrap_or(n);
    anyhow::ensure!(n >= 1, "the folders hold no member");
    let results = read_results(&out, &profile, n)?;
    let summary = write_report(&out, &results)?;
    wheelwear::output::write_json(&out.join("summary.json"), &summary)?;
    println!(
        "merged {n} members from {} folders -> {}",
        dirs.len(),
        out.join("index.html").display()
    );
    Ok(())
}
