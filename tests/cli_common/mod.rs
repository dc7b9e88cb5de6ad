//! The binary as the CLI tests run it: with its own creep-table cache under the target folder
//! (`WHEELWEAR_CACHE_DIR`), so no test reads or writes the user's `$HOME/.cache/wheelwear`.

use std::path::PathBuf;
use std::process::Command;

/// The test's cache folder (kept between runs: a warm cache changes no result, only time).
pub fn cache_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("wheelwear-cache")
}

/// `wheelwear` with the test cache.
pub fn command() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_wheelwear"));
    c.env("WHEELWEAR_CACHE_DIR", cache_dir());
    c
}
