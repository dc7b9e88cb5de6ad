//! The binary as the CLI tests run it: with its own creep-table cache under the target folder
//! (`WHEELWEAR_CACHE_DIR`), so no test reads or writes the user's `$HOME/.cache/wheelwear`.

use std::path::PathBuf;
use std::process::Command;

/// The test's cache folder (kept between runs: a warm cache changes no result, only time).
#[allow(dead_code)] // the report tests include `cli_common` for the Chromium helpers only
pub fn cache_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("wheelwear-cache")
}

/// `wheelwear` with the test cache.
#[allow(dead_code)] // the report tests include `cli_common` for the Chromium helpers only
pub fn command() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_wheelwear"));
    c.env("WHEELWEAR_CACHE_DIR", cache_dir());
    c
}

/// The first Chromium found (`chromium`, `chromium-browser`, `google-chrome`), if any.
#[allow(dead_code)] // not every test binary that includes `cli_common` renders HTML
pub fn chromium() -> Option<&'static str> {
    ["chromium", "chromium-browser", "google-chrome"]
        .into_iter()
        .find(|c| {
            Command::new(c)
                .arg("--version")
                .output()
                .is_ok_and(|o| o.status.success())
        })
}

/// Renders `page` (an HTML file) in headless `chromium` with a fresh profile in `profile_dir`
/// and returns the page's counts of images and of broken images (its script writes them into
/// `data-images` and `data-broken-images` once loaded), with the DOM's start for messages.
#[allow(dead_code)] // not every test binary that includes `cli_common` renders HTML
pub fn render_images(
    chromium: &str,
    page: &std::path::Path,
    profile_dir: &std::path::Path,
) -> (usize, usize, String) {
    let url = format!("file://{}", page.canonicalize().unwrap().display());
    let o = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--allow-file-access-from-files",
            "--virtual-time-budget=10000",
            &format!("--user-data-dir={}", profile_dir.display()),
            "--dump-dom",
            &url,
        ])
        .output()
        .unwrap();
    let dom = String::from_utf8_lossy(&o.stdout).into_owned();
    let count = |key: &str| -> usize {
        dom.split(&format!("{key}=\""))
            .nth(1)
            .and_then(|s| s.split('"').next())
            .and_then(|s| s.parse().ok())
            .unwrap_or(usize::MAX)
    };
    let (images, broken) = (count("data-images"), count("data-broken-images"));
    (images, broken, dom.chars().take(600).collect())
}
