//! A study file (TOML) expanded into its plan of wear runs.
//!
//! A study is a `base` case (any setting of `wheelwear wear`, the flag names with `_`) and one or
//! more `[[group]]`s. A group's runs are the product of its `[[group.case]]` list (named sets of
//! settings; one empty case when absent) and its `[group.vary]` table (each key a list of values;
//! the Cartesian product of all keys). Keys `set.<path>` add a vehicle-file override
//! `--set <path>=<value>`; the value `"default"` removes a key (back to the built-in default).
//! Runs with identical settings are run once and shared by the groups that list them. A group's
//! `reference` table names, for every run, the run it is compared with (SPEC §7's Error%): the
//! run's own settings with the reference's keys replaced; a reference not in the plan is added.
//! Runs are numbered in file order; `--shard K/N` takes every N-th run starting at K.

use super::StudyError;
use serde::Deserialize;
use std::collections::BTreeMap;

/// The study file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// Short name (the default output folder `reports/out/<name>`).
    pub name: String,
    /// One-line title of the report.
    #[serde(default)]
    pub title: String,
    /// What the study asks (shown at the top of the report).
    #[serde(default)]
    pub description: String,
    /// Settings every run starts from.
    #[serde(default)]
    pub base: toml::Table,
    /// The comparisons.
    #[serde(default)]
    pub group: Vec<GroupFile>,
    /// Which figures and tables the report holds.
    #[serde(default)]
    pub report: ReportSelection,
}

/// One comparison in the study file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroupFile {
    /// Identifier (file names of the group's figures and tables).
    pub name: String,
    /// Heading in the report.
    #[serde(default)]
    pub title: String,
    /// Named sets of settings (`name` is the label, the rest are settings).
    #[serde(default)]
    pub case: Vec<toml::Table>,
    /// Key → list of values; the product of all keys.
    #[serde(default)]
    pub vary: toml::Table,
    /// Settings that turn a run into its reference run.
    #[serde(default)]
    pub reference: Option<toml::Table>,
    /// Numeric key plotted on the x axis of the trend figure (default: the only numeric key of
    /// `vary`, if there is exactly one).
    #[serde(default)]
    pub trend: Option<String>,
}

/// Figures and tables to produce (names in [`FIGURES`] and [`TABLES`]; all when absent).
#[derive(Debug, Clone, Default, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct ReportSelection {
    /// Figure names.
    pub figures: Option<Vec<String>>,
    /// Table names.
    pub tables: Option<Vec<String>>,
    /// A published table to set beside the results (CSV, path relative to the working
    /// directory; see `report::seed`), e.g. `reports/seed_table4.csv`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed_table: Option<String>,
}

/// Figure names a study can ask for.
pub const FIGURES: &[&str] = &[
    "profiles",
    "geometry",
    "patch",
    "wear-law",
    "classes",
    "wear-depth",
    "worn-profiles",
    "evolution",
    "trend",
];
/// Table names a study can ask for.
pub const TABLES: &[&str] = &["runs", "error", "max-depth", "timing"];

impl ReportSelection {
    /// Whether figure `name` is asked for.
    pub fn figure(&self, name: &str) -> bool {
        self.figures
            .as_ref()
            .is_none_or(|f| f.iter().any(|x| x == name))
    }
    /// Whether table `name` is asked for.
    pub fn table(&self, name: &str) -> bool {
        self.tables
            .as_ref()
            .is_none_or(|f| f.iter().any(|x| x == name))
    }
}

/// One run of the plan.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunSpec {
    /// Position in the plan (0-based; shards split on it).
    pub index: usize,
    /// Folder name under `DIR/runs/`.
    pub id: String,
    /// Label of the run where it first appears.
    pub label: String,
    /// The run's `wheelwear wear` settings.
    pub settings: toml::Table,
}

impl RunSpec {
    /// A rough CPU cost of the run (s on a 2020s core; only the order matters), so that the
    /// runner can start the longest runs first (longest-processing-time-first scheduling: the
    /// last run to finish is a short one, and every core stays busy to the end). Measured on
    /// the suspended wheelset over the reference line at 40 m/s: closed loop ≈ 0.005 s/km at
    /// 1:40 and a 0.05 mm depth step on new wheels, rising as they wear (0.013 s/km by
    /// 37 000 km: laps on hollow treads need the tight fallbacks; 1:20 ≈ 8× 1:40 from the start),
    /// methods I–IV ≈ 25 ms per update of m laps, real-time ≈ 20 s/km; the Y25 wagon ≈ 8× the
    /// wheelset.
    pub fn cost_estimate(&self) -> f64 {
        let num = |k: &str| {
            self.settings
                .get(k)
                .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
        };
        let text = |k: &str| self.settings.get(k).and_then(|v| v.as_str());
        let km = num("distance_km").unwrap_or(1.354);
        let steep = text("inclination") == Some("1:20");
        let wagon = text("vehicle").is_some_and(|v| v.contains("y25"));
        let base = match text("method").unwrap_or("closed-loop") {
            "real-time" => 20.0 * km,
            "closed-loop" => {
                let step = num("max_depth_step_mm").unwrap_or(0.05);
                let worn = 1.0 + km / 50_000.0;
                0.005 * km * worn * (0.05 / step.max(1e-3)) * if steep { 8.0 } else { 1.0 }
            }
            _ => {
                let m = num("multiplier").unwrap_or(100.0).max(1e-3);
                2.0 + 0.025 * (km / (1.354 * m)).ceil()
            }
        };
        base * if wagon { 8.0 } else { 1.0 }
    }
}

/// One comparison of the plan.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GroupPlan {
    /// Identifier.
    pub name: String,
    /// Heading.
    pub title: String,
    /// (run index, label in this group, varied values as key → shown value).
    pub members: Vec<Member>,
    /// Key of the trend figure's x axis.
    pub trend: Option<String>,
}

/// A run as a member of a group.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Member {
    /// Index into [`Plan::runs`].
    pub run: usize,
    /// Label in this group.
    pub label: String,
    /// The varied keys' values (as written in the study file).
    pub values: BTreeMap<String, String>,
    /// Index of the reference run, if the group has a reference.
    pub reference: Option<usize>,
}

/// The expanded study.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Plan {
    /// Study name.
    pub name: String,
    /// Title.
    pub title: String,
    /// Description.
    pub description: String,
    /// All runs, each once.
    pub runs: Vec<RunSpec>,
    /// The comparisons.
    pub groups: Vec<GroupPlan>,
    /// Figures and tables.
    pub report: ReportSelection,
}

/// Parses a study file. `canonical` turns a run's settings into a canonical string (it also
/// validates them: unknown keys and bad values are errors) so equal runs are recognised.
pub fn parse_study(
    text: &str,
    canonical: &dyn Fn(&toml::Table) -> Result<String, String>,
) -> Result<Plan, StudyError> {
    let f: StudyFile = toml::from_str(text).map_err(|e| StudyError::File(e.to_string()))?;
    for n in f.report.figures.iter().flatten() {
        if !FIGURES.contains(&n.as_str()) {
            return Err(StudyError::File(format!(
                "unknown figure `{n}` in [report] (known: {})",
                FIGURES.join(", ")
            )));
        }
    }
    for n in f.report.tables.iter().flatten() {
        if !TABLES.contains(&n.as_str()) {
            return Err(StudyError::File(format!(
                "unknown table `{n}` in [report] (known: {})",
                TABLES.join(", ")
            )));
        }
    }
    if f.group.is_empty() {
        return Err(StudyError::File("the study has no [[group]]".into()));
    }
    let mut plan = Plan {
        name: f.name.clone(),
        title: f.title.clone(),
        description: f.description.clone(),
        runs: Vec::new(),
        groups: Vec::new(),
        report: f.report.clone(),
    };
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    let mut names = std::collections::BTreeSet::new();
    for g in &f.group {
        if !names.insert(g.name.clone()) {
            return Err(StudyError::File(format!("two groups named `{}`", g.name)));
        }
        let mut add = |settings: toml::Table, label: &str| -> Result<usize, StudyError> {
            let key = canonical(&settings)
                .map_err(|e| StudyError::File(format!("group `{}`, run `{label}`: {e}", g.name)))?;
            Ok(*seen.entry(key).or_insert_with(|| {
                let index = plan.runs.len();
                plan.runs.push(RunSpec {
                    index,
                    id: format!("{index:03}-{}", slug(&format!("{} {label}", g.name))),
                    label: label.to_string(),
                    settings,
                });
                index
            }))
        };
        let mut members = Vec::new();
        for (case_label, case, values) in expand_group(g, &f.base)? {
            let run = add(case.clone(), &case_label)?;
            let reference = match &g.reference {
                None => None,
                Some(r) => {
                    let mut s = case;
                    apply(&mut s, r, &g.name)?;
                    Some(add(s, &format!("{case_label} (reference)"))?)
                }
            };
            members.push(Member {
                run,
                label: case_label,
                values,
                reference,
            });
        }
        let trend = match &g.trend {
            Some(t) => Some(t.clone()),
            None => {
                let numeric: Vec<&String> = g
                    .vary
                    .iter()
                    .filter(|(_, v)| {
                        v.as_array().is_some_and(|a| {
                            a.len() > 1 && a.iter().all(|x| x.is_integer() || x.is_float())
                        })
                    })
                    .map(|(k, _)| k)
                    .collect();
                (numeric.len() == 1 && g.vary.len() == 1).then(|| numeric[0].clone())
            }
        };
        plan.groups.push(GroupPlan {
            name: g.name.clone(),
            title: if g.title.is_empty() {
                g.name.clone()
            } else {
                g.title.clone()
            },
            members,
            trend,
        });
    }
    Ok(plan)
}

/// (label, settings, varied values) of every run of a group, in file order.
type Expanded = Vec<(String, toml::Table, BTreeMap<String, String>)>;

fn expand_group(g: &GroupFile, base: &toml::Table) -> Result<Expanded, StudyError> {
    let cases: Vec<toml::Table> = if g.case.is_empty() {
        vec![toml::Table::new()]
    } else {
        g.case.clone()
    };
    let mut axes: Vec<(&String, &Vec<toml::Value>)> = Vec::new();
    for (k, v) in &g.vary {
        let a = v.as_array().filter(|a| !a.is_empty()).ok_or_else(|| {
            StudyError::File(format!(
                "group `{}`: vary.{k} must be a non-empty list of values",
                g.name
            ))
        })?;
        axes.push((k, a));
    }
    let combos = axes.iter().map(|(_, a)| a.len()).product::<usize>();
    let mut out = Vec::new();
    for case in &cases {
        let mut case = case.clone();
        let name = case.remove("name");
        let case_name = match name {
            None => String::new(),
            Some(toml::Value::String(s)) => s,
            Some(v) => {
                return Err(StudyError::File(format!(
                    "group `{}`: case name must be a string, got {v}",
                    g.name
                )));
            }
        };
        for c in 0..combos {
            let mut s = base.clone();
            apply(&mut s, &case, &g.name)?;
            let mut rest = c;
            let mut values = BTreeMap::new();
            let mut parts = vec![];
            if !case_name.is_empty() {
                parts.push(case_name.clone());
            }
            for (k, a) in &axes {
                let v = &a[rest % a.len()];
                rest /= a.len();
                let mut one = toml::Table::new();
                one.insert((*k).clone(), v.clone());
                apply(&mut s, &one, &g.name)?;
                let shown = show(v);
                parts.push(label_part(k, &shown));
                values.insert((*k).clone(), shown);
            }
            let label = if parts.is_empty() {
                g.name.clone()
            } else {
                parts.join(" · ")
            };
            out.push((label, s, values));
        }
    }
    Ok(out)
}

/// Applies `over` onto `s`: `set.<path>` keys become `--set` entries, `"default"` removes.
fn apply(s: &mut toml::Table, over: &toml::Table, group: &str) -> Result<(), StudyError> {
    for (k, v) in over {
        if let Some(path) = k.strip_prefix("set.") {
            let entry = format!("{path}={}", set_value(v));
            let list = s.entry("set").or_insert_with(|| toml::Value::Array(vec![]));
            let arr = list.as_array_mut().ok_or_else(|| {
                StudyError::File(format!("group `{group}`: `set` must be a list"))
            })?;
            arr.retain(|e| e.as_str().is_none_or(|e| e.split('=').next() != Some(path)));
            arr.push(toml::Value::String(entry));
        } else if v.as_str() == Some("default") {
            s.remove(k);
        } else {
            s.insert(k.clone(), v.clone());
        }
    }
    Ok(())
}

/// A TOML value as `--set` writes it (`[1, 2]`, `0.5`, `text`).
fn set_value(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

fn show(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// How a varied value reads in a run's label (`1:40`, `40 m/s`, `m 100`, `no irregularities`).
fn label_part(key: &str, shown: &str) -> String {
    match key {
        "inclination" => shown.to_string(),
        "speed_mps" => format!("{shown} m/s"),
        "multiplier" => format!("m {shown}"),
        "distance_km" => format!("{shown} km"),
        "irregularities" => match shown {
            "default" => "measured irregularities".into(),
            "none" => "no irregularities".into(),
            path => format!(
                "irregularities {}",
                std::path::Path::new(path)
                    .file_stem()
                    .map_or(path.into(), |s| s.to_string_lossy())
            ),
        },
        _ => format!("{} {shown}", key.rsplit('.').next().unwrap_or(key)),
    }
}

/// A file-name-safe form of a label.
pub fn slug(label: &str) -> String {
    let mut s = String::new();
    for c in label.chars() {
        if c.is_ascii_alphanumeric() || c == '.' {
            s.push(c.to_ascii_lowercase());
        } else if !s.ends_with('-') {
            s.push('-');
        }
    }
    let s = s.trim_matches('-').to_string();
    s.chars().take(60).collect()
}

/// Parses `K/N` (1 ≤ K ≤ N).
pub fn parse_shard(text: &str) -> Result<(usize, usize), StudyError> {
    let bad = || StudyError::Shard(text.to_string());
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let k: usize = k.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if n == 0 || k == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// Whether run `index` belongs to shard `k` of `n`.
pub fn in_shard(index: usize, (k, n): (usize, usize)) -> bool {
    index % n == k - 1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(settings: &str) -> RunSpec {
        RunSpec {
            index: 0,
            id: "x".into(),
            label: "x".into(),
            settings: settings.parse().unwrap(),
        }
    }

    /// The estimate orders the paper study's runs as their measured wall times do (session 4,
    /// 2 cores): 130 000 km closed loop (> 460 s) > 1:20 closed loop at 13 000 km (> 230 s) ≈
    /// real-time over 13 km (267 s) > method IV m = 1 (≈ 300 s) ≫ method IV m = 1000 (5 s);
    /// and the wagon costs more than the wheelset.
    #[test]
    fn cost_estimate_puts_the_long_runs_first() {
        let long = spec("method = \"closed-loop\"\ndistance_km = 130000\nmax_depth_step_mm = 0.1");
        let steep = spec("method = \"closed-loop\"\ndistance_km = 13000\ninclination = \"1:20\"");
        let rt = spec("method = \"real-time\"\ndistance_km = 13");
        let iv1 = spec("method = \"lateral-classes\"\ndistance_km = 13000\nmultiplier = 1");
        let iv1000 = spec("method = \"lateral-classes\"\ndistance_km = 13000\nmultiplier = 1000");
        let c = |s: &RunSpec| s.cost_estimate();
        assert!(
            c(&long) > c(&steep) && c(&steep) > c(&iv1000),
            "{} {}",
            c(&long),
            c(&steep)
        );
        assert!(c(&rt) > 10.0 * c(&iv1000) && c(&iv1) > 10.0 * c(&iv1000));
        let wagon = spec("vehicle = \"vehicles/y25.toml\"\nmethod = \"closed-loop\"");
        let ws = spec("vehicle = \"vehicles/wheelset.toml\"\nmethod = \"closed-loop\"");
        assert!(c(&wagon) > c(&ws));
    }
}
