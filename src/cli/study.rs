//! `wheelwear study [FILE] [--jobs N] [--shard K/N] [--resume] [--out DIR]`, `wheelwear study
//! merge DIR...` and `wheelwear report DIR`: a study's runs in parallel (rayon, one run per core
//! by default, each a `wheelwear wear` case with its own checkpoint in `DIR/runs/<id>/`), a setup
//! stage writing the reference figures (profiles, geometry for 1:20 and 1:40, a contact patch, the
//! wear law) into `DIR/static/`, and the report (`index.html`, `index.md`, figures, tables).

use anyhow::Context;
use clap::{Args, Subcommand};
use serde_json::json;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use wheelwear::builtin::{Kind, resolve};
use wheelwear::output::write_atomic;
use wheelwear::study::{
    CaseEnd, Plan, PlanControl, PlanCounts, PlanProgress, RunSpec, StudySource, canonical_settings,
    parse_shard, parse_study, resolve_plan_paths, run_dir, run_plan,
};

/// The built-in default study (the README's main job).
const DEFAULT_STUDY: &str = "quick";

/// Arguments of `wheelwear study`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct StudyArgs {
    #[command(subcommand)]
    command: Option<StudyCommand>,
    /// Study file (TOML) or built-in name (quick, paper, velocity, irregularity) [default: quick].
    file: Option<PathBuf>,
    /// Runs at the same time [default: one per core].
    #[arg(long)]
    jobs: Option<usize>,
    /// Run only every N-th run starting at K (1-based), e.g. `--shard 2/4` on node 2 of 4.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Keep finished runs and continue interrupted ones from their checkpoints.
    #[arg(long)]
    resume: bool,
    /// Output folder [default: reports/out/<study name>].
    #[arg(long)]
    out: Option<PathBuf>,
    /// No progress display.
    #[arg(long)]
    quiet: bool,
    /// Parse the study and resolve its files, print the plan's runs, run nothing.
    #[arg(long)]
    dry_run: bool,
    /// Stop every run after this many profile updates (checkpoints kept; continue with --resume).
    #[arg(long, value_name = "N", hide = true)]
    stop_after_updates: Option<u64>,
}

#[derive(Debug, Subcommand)]
enum StudyCommand {
    /// Join the results of a study's shards (same study file) into one report.
    Merge {
        /// Output folders of the shards.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Folder of the joined report [default: the first DIR].
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// Arguments of `wheelwear report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Output folder of a study.
    dir: PathBuf,
}

/// The reference figures of the report (cheap: ~0.5 s).
fn setup_stage(out: &Path) -> anyhow::Result<()> {
    let st = out.join("static");
    let p = |d: &str| st.join(d).display().to_string();
    let words: Vec<Vec<String>> = vec![
        vec!["profile".into(), "s1002".into(), "--out".into(), p("s1002")],
        vec![
            "profile".into(),
            "uic60".into(),
            "--inclination".into(),
            "1:40".into(),
            "--out".into(),
            p("uic60"),
        ],
        vec![
            "geometry".into(),
            "--inclination".into(),
            "1:20,1:40".into(),
            "--out".into(),
            p("geometry"),
        ],
        // A tread contact at the static wheel load of a 20 t axle with moderate creepages.
        vec![
            "contact".into(),
            "--load-n".into(),
            "98066".into(),
            "--rolling-radius-m".into(),
            "0.46".into(),
            "--xi".into(),
            "0.0005".into(),
            "--eta".into(),
            "0.001".into(),
            "--phi-per-m".into(),
            "0.05".into(),
            "--wear".into(),
            "--out".into(),
            p("contact"),
        ],
        vec!["wear-law".into(), "--out".into(), p("wear-law")],
    ];
    for w in words {
        let w: Vec<&str> = w.iter().map(String::as_str).collect();
        super::run_words(&w).with_context(|| format!("setup stage: wheelwear {}", w.join(" ")))?;
    }
    Ok(())
}

/// `wheelwear study`.
pub fn run(a: StudyArgs) -> anyhow::Result<()> {
    if let Some(StudyCommand::Merge { dirs, out }) = a.command {
        return merge(&dirs, out);
    }
    let start = std::time::Instant::now();
    // A file, or a built-in by name (`quick`, `paper`, ...; `wheelwear list`); the default is
    // the built-in quick study.
    let path = match &a.file {
        Some(f) => resolve(Kind::Study, &f.to_string_lossy(), Path::new(""))?,
        None => wheelwear::builtin::by_name(Kind::Study, DEFAULT_STUDY)
            .map(wheelwear::builtin::Builtin::path)
            .context("the default study is not built in")?,
    };
    let text = wheelwear::builtin::read_to_string(&path)
        .with_context(|| format!("cannot read {}", path.display()))?
        .into_owned();
    let source = path.display().to_string();
    let mut plan =
        parse_study(&text, &canonical_settings).with_context(|| format!("study {source}"))?;
    // Relative paths in a study are relative to the study file's folder.
    resolve_plan_paths(&mut plan, path.parent().unwrap_or(Path::new("")))
        .with_context(|| format!("study {source}"))?;
    if a.dry_run {
        println!("study {} ({source}): {} runs", plan.name, plan.runs.len());
        for r in &plan.runs {
            println!("  {} {}", r.id, toml::Value::Table(r.settings.clone()));
        }
        return Ok(());
    }
    let shard = a.shard.as_deref().map(parse_shard).transpose()?;
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    anyhow::ensure!(jobs >= 1, "--jobs must be at least 1");
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("reports/out").join(&plan.name));
    let show = !a.quiet && std::io::stderr().is_terminal();
    let multi = indicatif::MultiProgress::new();
    if !show {
        multi.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let overall = multi.add(indicatif::ProgressBar::new(0));
    overall.set_style(
        indicatif::ProgressStyle::with_template(
            "study {pos}/{len} runs [{bar:30}] {elapsed} ETA {eta}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let bars = Bars {
        plan: &plan,
        jobs,
        out: &out,
        quiet: a.quiet,
        show,
        multi: &multi,
        overall: &overall,
    };
    let control = PlanControl {
        jobs,
        shard,
        resume: a.resume,
        stop_after_updates: a.stop_after_updates,
    };
    let study = StudySource {
        text: &text,
        name: &source,
    };
    let outcome = run_plan(&plan, study, &out, control, &bars)?;
    overall.finish_and_clear();
    let report = &outcome.report;
    if !a.quiet {
        println!(
            "report: {} ({} figures; {} runs missing{}) in {:.1} s",
            out.join("index.html").display(),
            report.figures.len(),
            report.missing.len(),
            if shard.is_some() && !report.missing.is_empty() {
                " — in other shards or stopped: join them with `wheelwear study merge`"
            } else {
                ""
            },
            start.elapsed().as_secs_f64()
        );
    }
    let failures = outcome.failures;
    anyhow::ensure!(
        failures.is_empty(),
        "{} runs failed (the report lists them):\n{}",
        failures.len(),
        failures.join("\n")
    );
    Ok(())
}

/// The study's progress display: one bar per running run above the overall bar, a line per
/// finished run.
struct Bars<'a> {
    plan: &'a Plan,
    jobs: usize,
    out: &'a Path,
    quiet: bool,
    show: bool,
    multi: &'a indicatif::MultiProgress,
    overall: &'a indicatif::ProgressBar,
}

impl PlanProgress for Bars<'_> {
    type Run = indicatif::ProgressBar;

    fn setup(&self, out: &Path) -> Result<(), String> {
        setup_stage(out).map_err(|e| super::errors::one_line(&e))
    }

    fn start(&self, c: &PlanCounts) {
        self.overall.set_length(c.todo as u64);
        if !self.quiet {
            println!(
                "study {}: {} runs in the plan, {} in this shard, {} to run ({} finished kept), {} at a time -> {}",
                self.plan.name,
                c.plan,
                c.shard,
                c.todo,
                c.kept,
                self.jobs,
                self.out.display()
            );
        }
    }

    fn run_started(&self, spec: &RunSpec) -> indicatif::ProgressBar {
        let pb = self
            .multi
            .insert_before(self.overall, indicatif::ProgressBar::new(1));
        pb.set_style(
            indicatif::ProgressStyle::with_template("{prefix:28!} [{bar:25}] {percent:>3}% {msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        pb.set_prefix(spec.label.clone());
        pb
    }

    fn run_progress(&self, pb: &indicatif::ProgressBar, done: f64, total: f64, msg: &str) {
        pb.set_length(total.max(1.0) as u64);
        pb.set_position(done as u64);
        pb.set_message(msg.to_string());
    }

    fn run_finished(
        &self,
        spec: &RunSpec,
        pb: indicatif::ProgressBar,
        result: &Result<CaseEnd, String>,
        wall_s: f64,
    ) {
        pb.finish_and_clear();
        self.multi.remove(&pb);
        self.overall.inc(1);
        let line = match result {
            Ok(CaseEnd::Finished) => format!("  done    {} ({wall_s:.1} s)", spec.id),
            Ok(CaseEnd::Stopped { distance_m }) => format!(
                "  stopped {} at {:.1} km as asked (checkpoint kept)",
                spec.id,
                distance_m * 1e-3
            ),
            Err(msg) => format!("  FAILED  {}: {msg}", spec.id),
        };
        if self.show {
            let _ = self.multi.println(line);
        } else if !self.quiet {
            println!("{line}");
        }
    }

    fn warning(&self, spec: &RunSpec, message: &str) {
        self.multi
            .suspend(|| eprintln!("warning: {}: {message}", spec.id));
    }
}

/// Reads a study folder's plan and study file.
fn read_study(dir: &Path) -> anyhow::Result<(Plan, String)> {
    let p = dir.join("plan.json");
    let plan: Plan = serde_json::from_slice(
        &std::fs::read(&p)
            .with_context(|| format!("{} is not a study folder (no plan.json)", dir.display()))?,
    )
    .with_context(|| format!("reading {}", p.display()))?;
    let text = std::fs::read_to_string(dir.join("study.toml")).unwrap_or_default();
    Ok((plan, text))
}

/// The meta block of an earlier report, if any.
fn old_meta(dir: &Path) -> serde_json::Value {
    std::fs::read(dir.join("report.json"))
        .ok()
        .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok())
        .and_then(|v| v.get("meta").cloned())
        .unwrap_or_else(|| json!({}))
}

/// Copies the folder `from` into `to`, recursively (shards merged into one folder).
pub(super) fn copy_dir(from: &Path, to: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(to)?;
    for e in std::fs::read_dir(from)? {
        let e = e?;
        let target = to.join(e.file_name());
        if e.file_type()?.is_dir() {
            copy_dir(&e.path(), &target)?;
        } else {
            std::fs::copy(e.path(), &target)?;
        }
    }
    Ok(())
}

/// `wheelwear study merge DIR... [--out OUT]`.
fn merge(dirs: &[PathBuf], out: Option<PathBuf>) -> anyhow::Result<()> {
    let (plan, text) = read_study(&dirs[0])?;
    let out = out.unwrap_or_else(|| dirs[0].clone());
    for d in dirs {
        let (p, _) = read_study(d)?;
        anyhow::ensure!(
            p == plan,
            "{} holds another study than {}: only shards of one study merge",
            d.display(),
            dirs[0].display()
        );
    }
    let mut found = 0;
    for d in dirs {
        if *d == out {
            continue;
        }
        for r in &plan.runs {
            let (from, to) = (run_dir(d, r), run_dir(&out, r));
            if from.join("summary.json").exists() && !to.join("summary.json").exists() {
                if to.exists() {
                    std::fs::remove_dir_all(&to)?;
                }
                copy_dir(&from, &to)?;
                found += 1;
            }
        }
        if d.join("static").exists() && !out.join("static").exists() {
            copy_dir(&d.join("static"), &out.join("static"))?;
        }
    }
    write_atomic(&out.join("study.toml"), text.as_bytes())?;
    wheelwear::output::write_json(&out.join("plan.json"), &plan)?;
    let mut m = old_meta(&dirs[0]);
    if let Some(o) = m.as_object_mut() {
        o.insert(
            "shard".into(),
            json!(format!("merged from {} folders", dirs.len())),
        );
    }
    let outcome = wheelwear::report::study::write_study_report(&out, &plan, &text, &m)?;
    println!(
        "merged {found} runs from {} folders -> {} ({} runs missing)",
        dirs.len(),
        out.join("index.html").display(),
        outcome.missing.len()
    );
    Ok(())
}

/// `wheelwear report DIR`.
pub fn report(a: ReportArgs) -> anyhow::Result<()> {
    let (plan, text) = read_study(&a.dir)?;
    let outcome =
        wheelwear::report::study::write_study_report(&a.dir, &plan, &text, &old_meta(&a.dir))?;
    println!(
        "report: {} ({} figures, {} runs missing, {} failed)",
        a.dir.join("index.html").display(),
        outcome.figures.len(),
        outcome.missing.len(),
        outcome.failed.len()
    );
    Ok(())
}
