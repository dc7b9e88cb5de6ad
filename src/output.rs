//! Writing results: every file goes to a temporary name in its directory and is renamed into
//! place, so an interrupted run never leaves a half-written result (ARCHITECTURE "Outputs").

use std::io::Write;
use std::path::{Path, PathBuf};

/// Errors writing an output file.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// An I/O failure on a path.
    #[error("cannot write {path}: {source}")]
    Io {
        /// Path being written.
        path: PathBuf,
        /// Underlying error.
        source: std::io::Error,
    },
    /// Serialization failure.
    #[error("cannot serialize {path}: {what}")]
    Serialize {
        /// Path being written.
        path: PathBuf,
        /// Explanation.
        what: String,
    },
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The temporary sibling of `path` used while writing (keeps the extension last).
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("out");
    path.with_file_name(format!(".tmp-{}-{name}", std::process::id()))
}

/// Creates `dir` and its parents.
pub fn ensure_dir(dir: &Path) -> Result<(), OutputError> {
    std::fs::create_dir_all(dir).map_err(io_err(dir))
}

/// Writes `bytes` to `path` atomically (temporary file, fsync, rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        ensure_dir(parent)?;
    }
    let tmp = temp_path(path);
    let mut f = std::fs::File::create(&tmp).map_err(io_err(&tmp))?;
    f.write_all(bytes).map_err(io_err(&tmp))?;
    f.sync_all().map_err(io_err(&tmp))?;
    drop(f);
    std::fs::rename(&tmp, path).map_err(io_err(path))
}

/// Moves an already written temporary file into place.
pub fn commit_temp(tmp: &Path, path: &Path) -> Result<(), OutputError> {
    std::fs::rename(tmp, path).map_err(io_err(path))
}

/// Writes a value as pretty JSON, atomically.
pub fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> Result<(), OutputError> {
    let text = serde_json::to_string_pretty(value).map_err(|e| OutputError::Serialize {
        path: path.to_path_buf(),
        what: e.to_string(),
    })?;
    write_atomic(path, format!("{text}\n").as_bytes())
}

/// Writes a CSV table (header + rows of numbers), atomically. Numbers use Rust's shortest
/// round-trip formatting, so reading the file back gives the same f64 bit for bit.
pub fn write_csv(
    path: &Path,
    header: &[&str],
    rows: impl IntoIterator<Item = Vec<f64>>,
) -> Result<(), OutputError> {
    write_csv_text(
        path,
        header,
        rows.into_iter()
            .map(|r| r.iter().map(f64::to_string).collect()),
    )
}

/// Writes a CSV table of text cells (a header and rows), atomically.
pub fn write_csv_text(
    path: &Path,
    header: &[&str],
    rows: impl IntoIterator<Item = Vec<String>>,
) -> Result<(), OutputError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let ser = |e: csv::Error| OutputError::Serialize {
        path: path.to_path_buf(),
        what: e.to_string(),
    };
    w.write_record(header).map_err(ser)?;
    for row in rows {
        w.write_record(&row).map_err(ser)?;
    }
    let bytes = w.into_inner().map_err(|e| OutputError::Serialize {
        path: path.to_path_buf(),
        what: e.to_string(),
    })?;
    write_atomic(path, &bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_leaves_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.csv");
        write_csv(&p, &["x", "y"], vec![vec![1.0, 0.1 + 0.2]]).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        assert_eq!(text, "x,y\n1,0.30000000000000004\n");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
