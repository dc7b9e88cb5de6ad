//! The files a study names, resolved against the study file's folder: a run's `vehicle`, `track`
//! and `irregularities` (unless `none`) become the paths to read — a file beside the study (or
//! relative to it, `../vehicles/wheelset.toml`) wins, otherwise the built-in it names
//! ([`crate::builtin::resolve`]). A built-in study resolves among the built-ins, so the shipped
//! studies run the same from the repository and from any other folder.

use super::{Plan, StudyError};
use crate::builtin::{Kind, resolve};
use std::path::Path;

/// The settings keys that name files, with the kind of file each names.
const PATH_KEYS: [(&str, Kind); 3] = [
    ("vehicle", Kind::Vehicle),
    ("track", Kind::Track),
    ("irregularities", Kind::Irregularity),
];

/// Rewrites every run's file names in `plan` into the paths to read, relative to `base` (the
/// study file's folder, or the built-in study's virtual folder).
pub fn resolve_plan_paths(plan: &mut Plan, base: &Path) -> Result<(), StudyError> {
    for run in &mut plan.runs {
        for (key, kind) in PATH_KEYS {
            let Some(toml::Value::String(spec)) = run.settings.get(key) else {
                continue;
            };
            if key == "irregularities" && spec == "none" {
                continue;
            }
            let path = resolve(kind, spec, base)
                .map_err(|e| StudyError::File(format!("run `{}`: {key}: {e}", run.label)))?;
            run.settings.insert(
                key.to_string(),
                toml::Value::String(path.display().to_string()),
            );
        }
    }
    if let Some(spec) = &plan.report.seed_table {
        let path = resolve(Kind::Table, spec, base)
            .map_err(|e| StudyError::File(format!("[report] seed_table: {e}")))?;
        plan.report.seed_table = Some(path.display().to_string());
    }
    Ok(())
}
