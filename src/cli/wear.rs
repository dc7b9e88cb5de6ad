//! `wheelwear wear`: long-distance wheel wear (SPEC §7) by one of six strategies, with
//! checkpoints after every profile update, `--resume`, a progress bar, and the results in
//! `--out DIR`: summary.json, wear_left/right.csv, profile_left/right.csv, evolution.csv,
//! sections.csv, lateral.csv and figures (wear depth, new versus worn profiles, evolution, Tγ
//! along the lap, the lap's lateral displacement with the class boundaries and class shares).
//!
//! Settings come from `--config FILE` (TOML, the flag names with `_`, unknown keys are errors)
//! overridden by flags. With no option at all it runs the built-in default case and says so.

use anyhow::Context;
use clap::Args;
use serde_json::json;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use wheelwear::dynamics::scenario::Scenario;
use wheelwear::geometry::TableOptions;
use wheelwear::longterm::{ClassOptions, LongtermOptions, Method, RunState, Step, WearRun};
use wheelwear::output::write_atomic;
use wheelwear::profile::parse_inclination;
use wheelwear::track::Track;
use wheelwear::wear::{Smoothing, WearLaw};

/// Default vehicle: the Y25 wagon (the original study's vehicle; every one of its eight wheels
/// wears its own profile).
const DEFAULT_VEHICLE: &str = "vehicles/y25.toml";
/// Distance of the default case (km): about a minute of wall time on the reference line
/// (~20 adaptive updates of the wagon).
const DEFAULT_CASE_KM: f64 = 1000.0;
/// Default adaptive step of the closed loop (mm).
const DEFAULT_STEP_MM: f64 = 0.05;
/// Default multiplier of methods I–IV (laps per update).
const DEFAULT_MULTIPLIER: f64 = 100.0;

/// Settings of a run: the flags, a config file, or the checkpoint's copy.
#[derive(Debug, Clone, Default, PartialEq, Args, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    /// Vehicle file (TOML) or built-in name [default: vehicles/y25.toml, the laden Y25 wagon].
    #[arg(long)]
    pub vehicle: Option<PathBuf>,
    /// Track file (TOML) or built-in name [default: tracks/reference-line.toml].
    #[arg(long)]
    pub track: Option<PathBuf>,
    /// Speed (m/s) [default: 40].
    #[arg(long)]
    pub speed_mps: Option<f64>,
    /// Rail inclination, e.g. 1:40 or 1:20 (overrides the track file's).
    #[arg(long)]
    pub inclination: Option<String>,
    /// Irregularity file (CSV, mm) or `none` [default: the track file's].
    #[arg(long)]
    pub irregularities: Option<String>,
    /// closed-loop (default), constant, fixed-interval, time-classes, lateral-classes, real-time.
    #[arg(long)]
    pub method: Option<String>,
    /// Laps per update m (> 0) [default: adaptive for the closed loop, 100 for I–IV, 1 real-time].
    #[arg(long, conflicts_with = "max_depth_step_mm")]
    pub multiplier: Option<f64>,
    /// Closed loop: choose m so the largest depth increment stays below this (mm) [default 0.05].
    #[arg(long)]
    pub max_depth_step_mm: Option<f64>,
    /// Distance to wear (km) [default: one lap].
    #[arg(long)]
    pub distance_km: Option<f64>,
    /// Override a vehicle-file key, e.g. `--set wheelset.wheel_profile_left=worn.csv`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    #[serde(default)]
    pub set: Vec<String>,
    /// Lap length (m) [default: the track length].
    #[arg(long)]
    pub lap_m: Option<f64>,
    /// Initial lateral offset of the wheelsets at each lap start (mm) [default 0].
    #[arg(long)]
    pub initial_lateral_mm: Option<f64>,
    /// Number of classes of methods III and IV [default 50].
    #[arg(long)]
    pub classes: Option<usize>,
    /// Samples per class of methods III and IV (overrides --classes).
    #[arg(long)]
    pub class_size: Option<usize>,
    /// Class width in Y of method II (mm) [default 0.2].
    #[arg(long)]
    pub class_width_mm: Option<f64>,
    /// Wear law: seed (SPEC T-gamma), usfd, usfd-published, archard [default seed].
    #[arg(long)]
    pub wear_law: Option<String>,
    /// Gaussian smoothing of the depth before removal, σ (mm; 0 = none) [default 1].
    #[arg(long)]
    pub smoothing_mm: Option<f64>,
    /// Go on past the reprofiling limits (EN 15313: Sh > 36, Sd < 22, qR < 6.5 mm; a wear
    /// depth over 5 mm, a hollow tread) instead of ending the run at the first update that
    /// takes a wheel past one.
    #[arg(long)]
    #[serde(default)]
    pub past_limits: bool,
    /// How the reported depth is measured: normal (to the initial profile, default) or vertical
    /// (z_worn − z_new at the same y, the seed's convention). Only max_depth_mm, wear_*.csv and
    /// the wear-depth figure change; the run itself (profiles, limits, steps) does not.
    #[arg(long, value_name = "normal|vertical")]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth: Option<String>,
}

impl Settings {
    fn merged_over(self, base: Settings) -> Settings {
        let mut set = base.set;
        set.extend(self.set);
        Settings {
            vehicle: self.vehicle.or(base.vehicle),
            track: self.track.or(base.track),
            speed_mps: self.speed_mps.or(base.speed_mps),
            inclination: self.inclination.or(base.inclination),
            irregularities: self.irregularities.or(base.irregularities),
            method: self.method.or(base.method),
            // A step given on the command line replaces the config's, whichever kind.
            multiplier: if self.max_depth_step_mm.is_some() {
                self.multiplier
            } else {
                self.multiplier.or(base.multiplier)
            },
            max_depth_step_mm: if self.multiplier.is_some() {
                self.max_depth_step_mm
            } else {
                self.max_depth_step_mm.or(base.max_depth_step_mm)
            },
            distance_km: self.distance_km.or(base.distance_km),
            set,
            lap_m: self.lap_m.or(base.lap_m),
            initial_lateral_mm: self.initial_lateral_mm.or(base.initial_lateral_mm),
            classes: self.classes.or(base.classes),
            class_size: self.class_size.or(base.class_size),
            class_width_mm: self.class_width_mm.or(base.class_width_mm),
            wear_law: self.wear_law.or(base.wear_law),
            smoothing_mm: self.smoothing_mm.or(base.smoothing_mm),
            past_limits: self.past_limits || base.past_limits,
            depth: self.depth.or(base.depth),
        }
    }
}

/// Arguments of `wheelwear wear`.
#[derive(Debug, Args)]
pub struct WearArgs {
    /// Settings file (TOML; same names as the flags with `_`; flags override it).
    #[arg(long)]
    pub config: Option<PathBuf>,
    #[command(flatten)]
    pub settings: Settings,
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

fn read_config(path: &Path) -> anyhow::Result<Settings> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read config {}", path.display()))?;
    toml::from_str(&text).with_context(|| format!("config {}", path.display()))
}

/// The track file with its rail inclination replaced.
fn track_with_inclination(path: &Path, inclination: &str) -> anyhow::Result<Track> {
    parse_inclination(inclination)?;
    let text = wheelwear::builtin::read_to_string(path)
        .with_context(|| format!("cannot read track {}", path.display()))?;
    let mut table: toml::Table =
        toml::from_str(&text).with_context(|| format!("track {}", path.display()))?;
    table.insert(
        "rail_inclination".into(),
        toml::Value::String(inclination.to_string()),
    );
    let base = path.parent().unwrap_or(Path::new(""));
    Track::from_toml_str(&toml::to_string(&table)?, base)
        .with_context(|| format!("track {} at inclination {inclination}", path.display()))
}

fn scenario(s: &Settings) -> anyhow::Result<Scenario> {
    let args = super::scenario_args::ScenarioArgs {
        vehicle: s.vehicle.clone().unwrap_or_else(|| DEFAULT_VEHICLE.into()),
        track: s
            .track
            .clone()
            .unwrap_or_else(|| "tracks/reference-line.toml".into()),
        irregularities: s.irregularities.clone(),
        creep_model: None,
        sets: s.set.clone(),
    };
    let sc = args.scenario(&[])?;
    match &s.inclination {
        None => Ok(sc),
        Some(inc) => {
            let track = track_with_inclination(&args.track_path()?, inc)?;
            Ok(Scenario::new(
                sc.model,
                track,
                sc.irregularity,
                TableOptions::default(),
            )?)
        }
    }
}

pub(crate) fn options(s: &Settings, track_length_m: f64) -> anyhow::Result<LongtermOptions> {
    let method = Method::from_name(s.method.as_deref().unwrap_or("closed-loop"))?;
    let step = match (s.multiplier, s.max_depth_step_mm, method) {
        (Some(m), _, _) => Step::Multiplier { laps: m },
        (None, Some(d), _) => Step::MaxDepth {
            max_depth_step_m: d * 1e-3,
        },
        (None, None, Method::ClosedLoop) => Step::MaxDepth {
            max_depth_step_m: DEFAULT_STEP_MM * 1e-3,
        },
        (None, None, Method::RealTime) => Step::Multiplier { laps: 1.0 },
        (None, None, _) => Step::Multiplier {
            laps: DEFAULT_MULTIPLIER,
        },
    };
    let lap_m = s.lap_m;
    let distance_m = match s.distance_km {
        Some(d) => d * 1e3,
        None => lap_m.unwrap_or(track_length_m),
    };
    let smoothing = match s.smoothing_mm {
        None => Smoothing::default(),
        Some(0.0) => Smoothing::None,
        Some(v) => {
            anyhow::ensure!(v > 0.0, "--smoothing-mm must be ≥ 0, got {v}");
            Smoothing::Gaussian { sigma_m: v * 1e-3 }
        }
    };
    let o = LongtermOptions {
        method,
        step,
        distance_m,
        speed_mps: s.speed_mps.unwrap_or(40.0),
        lap_m,
        initial_lateral_m: s.initial_lateral_mm.unwrap_or(0.0) * 1e-3,
        classes: ClassOptions {
            count: s.classes.unwrap_or(50),
            size: s.class_size,
            width_m: s.class_width_mm.unwrap_or(0.2) * 1e-3,
        },
        law: WearLaw::from_name(s.wear_law.as_deref().unwrap_or("seed"))?,
        smoothing,
        past_limits: s.past_limits,
        ..LongtermOptions::default()
    };
    o.validate()?;
    depth_convention(s)?;
    super::wear_checks::check(s, track_length_m)?;
    Ok(o)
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

/// How a case ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CaseEnd {
    /// The distance was reached and the results written.
    Finished,
    /// Stopped after the asked number of updates; the checkpoint continues it.
    Stopped {
        /// Distance done (m).
        distance_m: f64,
    },
}

/// Runs (or continues, when `DIR/checkpoint` holds one and `resume` is set) one wear case into
/// `out`: checkpoint after every update, results and figures at the end. `progress(done_m,
/// total_m, message)` is called during the run.
pub fn run_case(
    settings: &Settings,
    out: &Path,
    resume: bool,
    stop_after_updates: Option<u64>,
    progress: &(dyn Fn(f64, f64, &str) + Sync),
) -> anyhow::Result<CaseEnd> {
    let start = std::time::Instant::now();
    let state = if resume && out.join("checkpoint").join("settings.json").exists() {
        Some(RunState::load(out)?)
    } else {
        None
    };
    let sc = scenario(settings)?;
    let vehicle = sc.model.name.clone();
    let track_name = sc.track.name().to_string();
    let mut run = match state {
        Some(st) => WearRun::resume(sc, st)?,
        None => {
            let o = options(settings, sc.track.length_m())?;
            let r = WearRun::new(sc, o)?;
            write_atomic(
                &out.join("checkpoint").join("settings.json"),
                &serde_json::to_vec_pretty(settings)?,
            )?;
            r.state().save(out)?;
            r
        }
    };
    let o = run.state().options.clone();
    let mut updates = 0u64;
    loop {
        let st = run.state();
        if st.finished() {
            break;
        }
        if stop_after_updates.is_some_and(|n| updates >= n) {
            return Ok(CaseEnd::Stopped {
                distance_m: st.distance_m(),
            });
        }
        updates += 1;
        let done = st.distance_m();
        let lap = st.lap_m;
        let last = st.evolution.last().map_or(0.0, |r| {
            r.wheels
                .iter()
                .flat_map(|p| p.iter().map(|w| w.max_depth_m))
                .fold(0.0, f64::max)
        });
        let msg = format!(
            "{} it {} · {:.1}/{:.1} km · max depth {:.4} mm",
            o.method.name(),
            st.iteration + 1,
            done * 1e-3,
            o.distance_m * 1e-3,
            last * 1e3
        );
        progress(done, o.distance_m, &msg);
        let step = run.step(&mut |f| progress(done + f * lap, o.distance_m, &msg));
        if let Err(e) = step {
            anyhow::bail!(
                "{e} (last checkpoint kept in {}; continue with --resume)",
                out.join("checkpoint").display()
            );
        }
        run.state().save(out)?;
    }
    write_results(
        out,
        &run,
        settings,
        &vehicle,
        &track_name,
        start.elapsed().as_secs_f64(),
    )?;
    Ok(CaseEnd::Finished)
}

/// `wheelwear wear`.
pub fn run(a: WearArgs) -> anyhow::Result<()> {
    let default_case =
        a.config.is_none() && a.resume.is_none() && a.settings == Settings::default();
    let (settings, out) = match &a.resume {
        Some(dir) => {
            anyhow::ensure!(
                a.config.is_none() && a.settings == Settings::default(),
                "--resume takes the settings from the checkpoint: give no other settings"
            );
            let text = std::fs::read(dir.join("checkpoint").join("settings.json"))
                .with_context(|| format!("{} holds no checkpoint", dir.display()))?;
            let s: Settings = serde_json::from_slice(&text)?;
            let out = a.out.clone().unwrap_or(dir.clone());
            if out != *dir {
                copy_checkpoint(dir, &out)?;
            }
            (s, out)
        }
        None => {
            let base = match &a.config {
                Some(p) => read_config(p)?,
                None => Settings::default(),
            };
            let mut s = a.settings.clone().merged_over(base);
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
        let sc = scenario(&settings)?;
        let o = options(&settings, sc.track.length_m())?;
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
    let progress = |done: f64, total: f64, msg: &str| {
        pb.set_length(total.max(1.0) as u64);
        pb.set_position(done as u64);
        pb.set_message(msg.to_string());
    };
    let end = run_case(
        &settings,
        &out,
        a.resume.is_some(),
        a.stop_after_updates,
        &progress,
    );
    let end = match end {
        Ok(e) => e,
        Err(e) => {
            pb.abandon();
            return Err(e);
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
        CaseEnd::Finished => {
            let st = RunState::load(&out)?;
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
            if let Some((wheel, what)) = st.stopped_at_limit() {
                println!(
                    "ended at a reprofiling limit: wheel {wheel} {what} at {:.1} km                      (--past-limits goes on)",
                    st.distance_m() * 1e-3
                );
            }
        }
    }
    Ok(())
}

/// Copies `from/checkpoint` to `to/checkpoint` (resume into another directory).
fn copy_checkpoint(from: &Path, to: &Path) -> anyhow::Result<()> {
    let src = from.join("checkpoint");
    let dst = to.join("checkpoint");
    std::fs::create_dir_all(&dst)?;
    for e in std::fs::read_dir(&src)? {
        let e = e?;
        if e.file_type()?.is_file() {
            std::fs::copy(e.path(), dst.join(e.file_name()))?;
        }
    }
    Ok(())
}

fn write_results(
    out: &Path,
    run: &WearRun,
    settings: &Settings,
    vehicle: &str,
    track: &str,
    session_s: f64,
) -> anyhow::Result<()> {
    let sc = run.scenario();
    let extra = json!({
        "vehicle": vehicle,
        "track": track,
        "rail_inclination": format!("1:{:.0}", 1.0 / sc.track.rail_inclination_rad().tan()),
        "irregularities": sc.irregularity.is_some(),
        "session_wall_s": session_s,
        "settings": settings,
    });
    let depth = depth_convention(settings)?;
    wheelwear::longterm::write_results_as(out, run, extra, depth)?;
    figures(out, run, depth)?;
    Ok(())
}

/// The `--depth` convention (normal by default).
fn depth_convention(s: &Settings) -> anyhow::Result<wheelwear::longterm::DepthConvention> {
    s.depth.as_deref().map_or(Ok(Default::default()), |d| {
        wheelwear::longterm::DepthConvention::from_name(d).map_err(anyhow::Error::msg)
    })
}

fn figures(
    out: &Path,
    run: &WearRun,
    convention: wheelwear::longterm::DepthConvention,
) -> anyhow::Result<()> {
    use wheelwear::longterm::wear_depth_as;
    use wheelwear::report::{Figure, Panel, Series, Style, save};
    let sc = run.scenario();
    let st = run.state();
    let km = st.distance_m() * 1e-3;
    let label = |w: usize, s: usize| wheelwear::longterm::wheel_label(w, s);
    let current = |w: usize, s: usize| {
        if s == 0 {
            &sc.wheels[w].left
        } else {
            &sc.wheels[w].right
        }
    };
    let mut depth = Panel::new(
        "wheel profile y (mm), flange at negative y",
        &format!("wear depth, {} (mm)", convention.name()),
    );
    for w in 0..sc.wheels.len() {
        for s in 0..2 {
            let d = wear_depth_as(&run.initial_profiles()[w][s], current(w, s), convention);
            let pts = d
                .y_m
                .iter()
                .zip(&d.depth_m)
                .map(|(y, v)| (y * 1e3, v * 1e3))
                .collect();
            depth.series.push(Series::line(&label(w, s), pts));
        }
    }
    let title = format!("Wear depth after {km:.1} km ({})", st.options.method.name());
    save(&Figure::new(&title, depth), out, "wear_depth")?;
    let mut prof = Panel::new("wheel profile y (mm)", "z (mm), up");
    let mut diff = Panel::new("wheel profile y (mm)", "z worn − z new (mm)");
    for s in 0..2 {
        let p0 = &run.initial_profiles()[0][s];
        let p1 = current(0, s);
        let pts = |p: &wheelwear::profile::Profile| {
            p.y()
                .iter()
                .zip(p.z())
                .map(|(y, z)| (y * 1e3, z * 1e3))
                .collect::<Vec<_>>()
        };
        prof.series
            .push(Series::line(&format!("{} new", label(0, s)), pts(p0)).colored(2 * s));
        prof.series.push(
            Series::line(&format!("{} worn", label(0, s)), pts(p1))
                .styled(Style::Dashed)
                .colored(2 * s + 1),
        );
        let (lo, hi) = p1.y_range();
        let d = p0
            .y()
            .iter()
            .filter(|y| **y >= lo && **y <= hi)
            .map(|&y| (y * 1e3, (p1.z_at(y) - p0.z_at(y)) * 1e3))
            .collect();
        diff.series
            .push(Series::line(&label(0, s), d).colored(2 * s + 1));
    }
    let fig = Figure::new(
        &format!("New versus worn profiles, leading wheelset, {km:.1} km"),
        prof,
    )
    .stacked(diff);
    save(&fig, out, "profiles")?;
    let ev = &st.evolution;
    let x = |r: &wheelwear::longterm::EvolutionRow| r.distance_m * 1e-3;
    let per_wheel = |f: &dyn Fn(&wheelwear::longterm::WheelRow) -> f64, y: &str| {
        let mut p = Panel::new("distance (km)", y);
        for w in 0..sc.wheels.len() {
            for s in 0..2 {
                p.series.push(Series::line(
                    &label(w, s),
                    ev.iter().map(|r| (x(r), f(&r.wheels[w][s]))).collect(),
                ));
            }
        }
        p
    };
    let mut con = Panel::new("distance (km)", "equivalent conicity at 3 mm (-)");
    for w in 0..sc.wheels.len() {
        con.series.push(Series::line(
            &format!("ws{}", w + 1),
            ev.iter()
                .map(|r| (x(r), r.conicity_3mm[w].unwrap_or(f64::NAN)))
                .collect(),
        ));
    }
    let fig = Figure::new(
        &format!("Evolution with distance ({})", st.options.method.name()),
        per_wheel(&|w| w.max_depth_m * 1e3, "max wear depth (mm)"),
    )
    .stacked(con)
    .stacked(per_wheel(&|w| w.sd_mm, "flange thickness Sd (mm)"))
    .stacked(per_wheel(&|w| w.sh_mm, "flange height Sh (mm)"))
    .stacked(per_wheel(&|w| w.qr_mm, "qR (mm)"));
    save(&fig, out, "evolution")?;
    if let Some(t) = run.lap_trace() {
        use wheelwear::report::wear_figures;
        let m = st.options.method.name();
        wear_figures::t_gamma(out, t, &format!("Tγ along the last evaluated lap ({m})"))?;
        if st.options.method.uses_classes() && !run.classes().is_empty() {
            let bin = wheelwear::longterm::results::LATERAL_BIN_M;
            wear_figures::classes(out, t, run.classes(), m, bin)?;
        }
    }
    Ok(())
}
