//! `wheelwear wear`: long-distance wheel wear (SPEC §7) by one of six strategies, with
//! checkpoints after every profile update, `--resume`, a progress bar, and the results in
//! `--out DIR`: summary.json, wear_left/right.csv, profile_left/right.csv, evolution.csv,
//! sections.csv, lateral.csv and figures (wear depth, new versus worn profiles, evolution, Tγ
//! along the lap, the lap's lateral displacement with the class boundaries and class shares).
//!
//! Settings come from `--config FILE` (TOML, the flag names with `_`, unknown keys are errors)
//! overridden by flags. With no option at all it runs the built-in default case and says so.
//! The run itself is the library's (`wheelwear::study::run_case`); this file parses, shows
//! progress and prints.

use super::wear_flags::SettingsArgs;
use anyhow::Context;
use clap::Args;
use std::io::IsTerminal;
use std::path::PathBuf;
use wheelwear::longterm::RunState;
use wheelwear::longterm::settings::{DEFAULT_CASE_KM, DEFAULT_STEP_MM, Settings};
use wheelwear::study::{CaseControl, CaseEnd, CaseProgress, copy_checkpoint, run_case};

/// Arguments of `wheelwear wear`.
#[derive(Debug, Args)]
pub struct WearArgs {
    /// Settings file (TOML; same names as the flags with `_`; flags override it).
    #[arg(long)]
    pub config: Option<PathBuf>,
    #[command(flatten)]
    pub settings: SettingsArgs,
    /// Continue the run checkpointed in DIR (its settings; results go to DIR unless --out).
    #[arg(long, value_name = "DIR")]
    pub resume: Option<PathBuf>,
    /// Output directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Stop after this many updates in this session (checkpoint kept; continue with --resume).
    #[arg(long, value_name = "N")]
    pub stop_after_updates: Option<u64>,
}

fn bar(len_m: f64, quiet: bool) -> indicatif::ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let pb = indicatif::ProgressBar::new(len_m.max(1.0) as u64);
    pb.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {percent}% ETA {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    pb
}

/// A case's progress on a bar; input warnings on stderr.
pub struct BarProgress<'a>(pub &'a indicatif::ProgressBar);

impl CaseProgress for BarProgress<'_> {
    fn progress(&self, done_m: f64, total_m: f64, message: &str) {
        self.0.set_length(total_m.max(1.0) as u64);
        self.0.set_position(done_m as u64);
        self.0.set_message(message.to_string());
    }
    fn warning(&self, message: &str) {
        self.0.suspend(|| eprintln!("warning: {message}"));
    }
}

/// `wheelwear wear`.
pub fn run(a: WearArgs) -> anyhow::Result<()> {
    let flags = a.settings.to_settings();
    let no_flags = flags == Settings::default();
    let default_case = a.config.is_none() && a.resume.is_none() && no_flags;
    let (settings, out) = match &a.resume {
        Some(dir) => {
            anyhow::ensure!(
                a.config.is_none() && no_flags,
                "--resume takes the settings from the checkpoint: give no other settings"
            );
            let s = Settings::from_checkpoint(dir)?;
            let out = a.out.clone().unwrap_or(dir.clone());
            if out != *dir {
                copy_checkpoint(dir, &out)?;
            }
            (s, out)
        }
        None => {
            let base = match &a.config {
                Some(p) => Settings::from_config(p)?,
                None => Settings::default(),
            };
            let mut s = flags.merged_over(base);
            if default_case {
                s.distance_km = Some(DEFAULT_CASE_KM);
            }
            let out = a
                .out
                .clone()
                .context("--out DIR is required (or --resume DIR)")?;
            if out.join("checkpoint").exists() {
                std::fs::remove_dir_all(out.join("checkpoint"))
                    .with_context(|| format!("clearing the old checkpoint in {}", out.display()))?;
            }
            (s, out)
        }
    };
    if default_case {
        let sc = settings.scenario(&mut |w| eprintln!("warning: {w}"))?;
        let o = settings.options(sc.track.length_m())?;
        println!(
            "default case: {} on {}, {} m/s, rail inclination 1:{:.0}, {}, \
             adaptive step ≤ {DEFAULT_STEP_MM} mm, {DEFAULT_CASE_KM} km (give --distance-km etc. to change)",
            sc.model.name,
            sc.track.name(),
            o.speed_mps,
            1.0 / sc.track.rail_inclination_rad().tan(),
            o.method.name()
        );
    }
    let pb = bar(1.0, a.quiet);
    let control = CaseControl {
        resume: a.resume.is_some(),
        stop_after_updates: a.stop_after_updates,
    };
    let end = match run_case(&settings, &out, control, &BarProgress(&pb)) {
        Ok(e) => e,
        Err(e) => {
            pb.abandon();
            return Err(e.into());
        }
    };
    pb.finish_and_clear();
    match end {
        CaseEnd::Stopped { distance_m } => println!(
            "stopped after {} updates at {:.3} km as asked; continue with --resume {}",
            a.stop_after_updates.unwrap_or(0),
            distance_m * 1e-3,
            out.display()
        ),
        CaseEnd::Finished => print_finished(&out)?,
    }
    Ok(())
}

/// The closing lines of a finished case: distance, updates, depths, where the time went.
fn print_finished(out: &std::path::Path) -> anyhow::Result<()> {
    let st = RunState::load(out)?;
    let last = st.evolution.last().context("no evolution row")?;
    println!(
        "{}: {:.1} km in {} updates, {:.1} s; max depth {:.4} / {:.4} mm (leading left / right) -> {}",
        st.options.method.name(),
        st.distance_m() * 1e-3,
        st.iteration,
        st.wall_s,
        last.wheels[0][0].max_depth_m * 1e3,
        last.wheels[0][1].max_depth_m * 1e3,
        out.display()
    );
    let t = &st.stage_s;
    let pct = |x: f64| 100.0 * x / st.wall_s.max(f64::MIN_POSITIVE);
    println!(
        "where the time went: dynamics {:.0} %, wear (contact + law) {:.0} %, profile update {:.0} %, tables {:.0} %",
        pct(t.dynamics_s),
        pct(t.wear_s),
        pct(t.profile_update_s),
        pct(t.tables_s)
    );
    let changes = wheelwear::longterm::state::sorted_wear_rate_changes(&st.evolution);
    let floor = wheelwear::longterm::method::MIN_STEP_SCALE;
    let at_floor = st.options.max_wear_change.is_some() && st.step_scale <= floor * (1.0 + 1e-9);
    if let Some(note) = changes
        .get(changes.len() / 2)
        .and_then(|&median| change_note(median, at_floor))
    {
        println!("{note}");
    }
    if let Some((wheel, what)) = st.stopped_at_limit() {
        println!(
            "ended at a reprofiling limit: wheel {wheel} {what} at {:.1} km                      (--past-limits goes on)",
            st.distance_m() * 1e-3
        );
    }
    Ok(())
}

/// The closing note on the per-update change of the per-lap wear (median `median`), if it is
/// over [`wheelwear::longterm::results::COARSE_STEP_CHANGE`]: with the wear-change control at
/// its smallest step (`at_floor`) a smaller step does not remove the change — measured on the
/// 1:40 wheels at 13 000 km, 0.02–0.44 between updates of one lap each (README, "Session 14") —
/// so the advice is to compare starts or an ensemble, not to halve the step.
fn change_note(median: f64, at_floor: bool) -> Option<String> {
    if median.is_nan() || median <= wheelwear::longterm::results::COARSE_STEP_CHANGE {
        return None;
    }
    let head = format!(
        "note: an update's per-lap wear differs from the one before by {median:.2} (median, 0 = same, 2 = disjoint)"
    );
    Some(if at_floor {
        format!(
            "{head} with the wear-change control at its smallest step ({} of --max-depth-step-mm): on these worn \
             wheels one lap's wear moves with µm of profile, so the run is one sample of a scattered answer; \
             compare --initial-lateral-mm starts or an ensemble (`wheelwear life`) before quoting one number",
            wheelwear::longterm::method::MIN_STEP_SCALE
        )
    } else {
        format!(
            "{head}: the update step outruns the wear-dynamics feedback; halve --max-depth-step-mm and compare"
        )
    })
}

#[cfg(test)]
mod tests {
    use super::change_note;

    /// Below the threshold nothing is said; above it the advice depends on whether the control
    /// can still shorten the step: halving is advised only where it can.
    #[test]
    fn the_note_advises_halving_only_where_the_step_can_still_shrink() {
        assert_eq!(change_note(0.3, false), None);
        assert_eq!(change_note(0.3, true), None);
        assert_eq!(change_note(f64::NAN, true), None);
        let free = change_note(0.62, false).unwrap();
        assert!(free.contains("0.62") && free.contains("halve"), "{free}");
        let floor = change_note(0.62, true).unwrap();
        assert!(
            floor.contains("0.62") && !floor.contains("halve") && floor.contains("ensemble"),
            "{floor}"
        );
    }
}
