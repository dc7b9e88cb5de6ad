//! Parameter files with command-line overrides: a TOML document is read into a value tree,
//! `--set a.b.c=value` replaces existing leaves (dotted path; an unknown key is an error naming
//! it), and the result is deserialised into the typed, unit-named parameter structs
//! (`deny_unknown_fields`), so a misspelt key in a file is an error too.

use std::path::{Path, PathBuf};

/// Errors reading or overriding a parameter file.
#[derive(Debug, thiserror::Error)]
pub enum ParamError {
    /// The file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// File path.
        path: PathBuf,
        /// Underlying error.
        source: std::io::Error,
    },
    /// TOML syntax or type error (the message names the key and line).
    #[error("{file}: {message}")]
    Toml {
        /// File name.
        file: String,
        /// Parser message.
        message: String,
    },
    /// An override names a key that does not exist.
    #[error("--set {assignment}: no key {key:?} in {file} (known keys here: {known})")]
    UnknownKey {
        /// The whole assignment.
        assignment: String,
        /// The missing path component.
        key: String,
        /// File name.
        file: String,
        /// Keys available at that level.
        known: String,
    },
    /// An override is not `key=value`.
    #[error("--set {assignment}: expected key=value, e.g. primary.lateral_stiffness_n_per_m=0")]
    BadAssignment {
        /// The assignment.
        assignment: String,
    },
    /// A value is outside its physical range.
    #[error("{file}: {key} = {value}: {why}")]
    OutOfRange {
        /// File name.
        file: String,
        /// Dotted key.
        key: String,
        /// Value given.
        value: f64,
        /// What the range is.
        why: String,
    },
}

/// Reads a TOML file into a value tree.
pub fn read_tree(path: &Path) -> Result<toml::Table, ParamError> {
    let text = crate::builtin::read_to_string(path).map_err(|source| ParamError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_tree(&text, &path.display().to_string())
}

/// Parses TOML text into a value tree; `file` names it in errors.
pub fn parse_tree(text: &str, file: &str) -> Result<toml::Table, ParamError> {
    text.parse::<toml::Table>().map_err(|e| ParamError::Toml {
        file: file.to_string(),
        message: e.to_string(),
    })
}

/// Applies `key.path=value` overrides to existing leaves of `tree`.
pub fn apply_overrides(
    tree: &mut toml::Table,
    sets: &[String],
    file: &str,
) -> Result<(), ParamError> {
    for assignment in sets {
        let (path, raw) = assignment
            .split_once('=')
            .ok_or_else(|| ParamError::BadAssignment {
                assignment: assignment.clone(),
            })?;
        let keys: Vec<&str> = path.trim().split('.').collect();
        let mut table = &mut *tree;
        for (i, key) in keys.iter().enumerate() {
            let known = || table_keys(table);
            let unknown = |known: String| ParamError::UnknownKey {
                assignment: assignment.clone(),
                key: keys[..=i].join("."),
                file: file.to_string(),
                known,
            };
            if i + 1 == keys.len() {
                let k = known();
                let slot = table.get_mut(*key).ok_or_else(|| unknown(k))?;
                *slot = parse_like(raw.trim(), slot);
            } else {
                let k = known();
                table = match table.get_mut(*key) {
                    Some(toml::Value::Table(t)) => t,
                    _ => return Err(unknown(k)),
                };
            }
        }
    }
    Ok(())
}

fn table_keys(t: &toml::Table) -> String {
    t.keys().cloned().collect::<Vec<_>>().join(", ")
}

/// Parses `raw` as a TOML value (number, bool, array, quoted string), coerced to the type of
/// `old` where that is lossless (an integer given for a float key becomes a float, also inside
/// arrays); anything unparseable is kept as a bare string (e.g. a file path).
fn parse_like(raw: &str, old: &toml::Value) -> toml::Value {
    let parsed = format!("v = {raw}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"));
    let Some(new) = parsed else {
        return toml::Value::String(raw.trim_matches('"').into());
    };
    coerce(new, old)
}

fn coerce(new: toml::Value, old: &toml::Value) -> toml::Value {
    match (new, old) {
        (toml::Value::Integer(i), toml::Value::Float(_)) => toml::Value::Float(i as f64),
        (toml::Value::Array(a), toml::Value::Array(o)) if !o.is_empty() => {
            toml::Value::Array(a.into_iter().map(|v| coerce(v, &o[0])).collect())
        }
        (v, _) => v,
    }
}

/// Deserialises a value tree into `T`, naming the file in errors.
pub fn from_tree<T: serde::de::DeserializeOwned>(
    tree: toml::Table,
    file: &str,
) -> Result<T, ParamError> {
    toml::Value::Table(tree)
        .try_into()
        .map_err(|e: toml::de::Error| ParamError::Toml {
            file: file.to_string(),
            message: e.to_string(),
        })
}

/// Checks `lo < value ≤ hi` style ranges with a message naming the key.
pub fn check_range(
    file: &str,
    key: &str,
    value: f64,
    ok: bool,
    why: &str,
) -> Result<(), ParamError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(ParamError::OutOfRange {
            file: file.to_string(),
            key: key.to_string(),
            value,
            why: why.to_string(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn override_replaces_existing_leaf_and_rejects_unknown() {
        let mut t = parse_tree("[primary]\nlateral_stiffness_n_per_m = 1.0e6\n", "v.toml").unwrap();
        apply_overrides(
            &mut t,
            &["primary.lateral_stiffness_n_per_m=0".into()],
            "v.toml",
        )
        .unwrap();
        assert_eq!(
            t["primary"]["lateral_stiffness_n_per_m"].as_float(),
            Some(0.0)
        );
        let e = apply_overrides(
            &mut t,
            &["primary.lateral_stifness_n_per_m=0".into()],
            "v.toml",
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("primary.lateral_stifness_n_per_m"),
            "{e}"
        );
        assert!(apply_overrides(&mut t, &["nokey".into()], "v.toml").is_err());
        let mut t = parse_tree("a = [0.1, 0.2]\nb = \"s1002\"\n", "v.toml").unwrap();
        apply_overrides(
            &mut t,
            &["a=[1, 0.5]".into(), "b=worn.csv".into()],
            "v.toml",
        )
        .unwrap();
        assert_eq!(t["a"].as_array().unwrap()[0].as_float(), Some(1.0));
        assert_eq!(t["b"].as_str(), Some("worn.csv"));
    }
}
