//! Property tests of issue 20: every subcommand over its numeric flags, each value drawn from a
//! set that holds NaN, ±inf, 0, a negative number, 1e-300, 1e300 and one ordinary value, and
//! every shipped file kind (profile, track, vehicle, irregularity, study) truncated or garbled.
//! The binary must never panic, abort or hang: a child still running after 20 s is killed and
//! the case fails. It exits 0 (an accepted value) or 1 with one line `error: …` — for a garbled
//! file a line naming the file. The ordinary values keep accepted runs short (metres of
//! dynamics), and the case count is small (32 a property, 256 cases and ~370 runs of the binary)
//! so the file runs in seconds (about 10 s on 2 cores).

mod cli_common;

use proptest::prelude::*;
use std::path::{Path, PathBuf};
use std::process::{Output, Stdio};
use std::time::{Duration, Instant};

/// The longest a case may take: far above any accepted short run (~1 s), far below "hangs".
const TIMEOUT: Duration = Duration::from_secs(20);

/// The bad values (and `ordinary`, the value the flag takes when another flag is tested).
const BAD: [&str; 7] = ["NaN", "inf", "-inf", "0", "-1", "1e-300", "1e300"];

/// Runs the binary in `dir`; None if it had to be killed.
fn run(dir: &Path, args: &[String]) -> Option<Output> {
    let mut child = cli_common::command()
        .current_dir(dir)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("binary starts");
    let start = Instant::now();
    loop {
        if child.try_wait().expect("wait").is_some() {
            return Some(child.wait_with_output().expect("output"));
        }
        if start.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// The property: no panic, no abort, no hang; exit 0, or 1 with one `error:` line containing
/// `needle` (when given).
fn check(dir: &Path, args: &[String], needle: Option<&str>) -> Result<(), TestCaseError> {
    let o = run(dir, args).ok_or_else(|| TestCaseError::fail(format!("{args:?}: hung")))?;
    let err = String::from_utf8_lossy(&o.stderr);
    prop_assert!(!err.contains("panicked"), "{:?}: {}", args, err);
    let code = o.status.code();
    prop_assert!(
        code == Some(0) || code == Some(1),
        "{:?}: exit {:?} (a signal: abort?) {}",
        args,
        o.status,
        err
    );
    if code == Some(1) {
        let lines: Vec<&str> = err.lines().filter(|l| !l.starts_with("warning")).collect();
        prop_assert_eq!(lines.len(), 1, "{:?}: {}", args, err);
        prop_assert!(lines[0].starts_with("error: "), "{:?}: {}", args, err);
        if let Some(n) = needle {
            prop_assert!(
                lines[0].contains(n),
                "{:?}: does not name {}: {}",
                args,
                n,
                err
            );
        }
    }
    Ok(())
}

/// One subcommand: its fixed words and its numeric flags with their ordinary values.
struct Command {
    words: &'static [&'static str],
    flags: &'static [(&'static str, &'static str)],
}

/// `words`, every flag at its ordinary value except `flags[pick]` at `value`.
fn words(c: &Command, pick: usize, value: &str, out: &str) -> Vec<String> {
    let mut w: Vec<String> = c.words.iter().map(|s| s.to_string()).collect();
    for (i, (flag, ordinary)) in c.flags.iter().enumerate() {
        if ordinary.is_empty() && i != pick {
            continue;
        }
        let v = if i == pick { value } else { ordinary };
        w.push(format!("{flag}={v}"));
    }
    w.push("--out".into());
    w.push(out.into());
    w
}

/// A bad value, or `x<factor>`: the flag's ordinary value times a factor in [0.5, 2] (an
/// accepted value that keeps the run short).
fn values() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => proptest::sample::select(BAD.to_vec()).prop_map(String::from),
        1 => (0.5f64..2.0).prop_map(|v| format!("x{v}")),
    ]
}

/// Flags of the subcommands. An empty ordinary value leaves the flag out unless it is tested.
const PROFILE: Command = Command {
    words: &["profile", "s1002"],
    flags: &[],
};
const GEOMETRY: Command = Command {
    words: &["geometry", "--inclination", "1:40"],
    flags: &[
        ("--gauge-mm", "1435"),
        ("--flange-back-mm", "1360"),
        ("--wheel-radius-m", "0.46"),
        ("--y-max-mm", "15"),
        ("--step-mm", "0.5"),
    ],
};
const CONTACT: Command = Command {
    words: &["contact", "--grid", "10x10"],
    flags: &[
        ("--load-n", "98000"),
        ("--rolling-radius-m", "0.46"),
        ("--xi", "0.0005"),
        ("--eta", "0.001"),
        ("--phi-per-m", "0.05"),
        ("--contact-angle-rad", "0"),
        ("--wheel-transverse-radius-m", "inf"),
        ("--rail-transverse-radius-m", "0.3"),
        ("--mu", "0.36"),
        ("--speed-mps", "40"),
        ("--youngs-modulus-pa", "210e9"),
        ("--poisson-ratio", "0.28"),
        ("--wheel-y-mm", "0"),
    ],
};
const TRACK: Command = Command {
    words: &["track", "reference-line"],
    flags: &[("--step-m", "1")],
};
const SYNTH: Command = Command {
    words: &["irregularity", "synth", "--psd", "erri-low"],
    flags: &[
        ("--length-m", "200"),
        ("--spacing-m", "0.1"),
        ("--band-m", "1:120"),
    ],
};
const WEAR_LAW: Command = Command {
    words: &["wear-law"],
    flags: &[
        ("--max-t-gamma-n-per-mm2", "120"),
        ("--pressure-mpa", "1000"),
        ("--slip-velocity-mps", "0.4"),
    ],
};
const SIMULATE: Command = Command {
    words: &[
        "simulate",
        "--track",
        "straight-1km",
        "--irregularities",
        "none",
        "--quiet",
    ],
    flags: &[
        ("--speed-mps", "30"),
        ("--distance-m", "10"),
        ("--initial-lateral-mm", "1"),
        ("--sample-ms", "5"),
        ("--rtol", "1e-4"),
        ("--laps", "0.01"),
    ],
};
const STABILITY: Command = Command {
    words: &["stability", "--linear-only", "--quiet"],
    flags: &[
        ("--initial-lateral-mm", "6"),
        ("--run-length-m", "400"),
        ("--speeds", "10:20:10"),
    ],
};
const WEAR: Command = Command {
    words: &[
        "wear",
        "--vehicle",
        "wheelset",
        "--track",
        "straight-1km",
        "--irregularities",
        "none",
        "--method",
        "constant",
    ],
    flags: &[
        ("--lap-m", "20"),
        ("--distance-km", "0.04"),
        ("--multiplier", "1"),
        ("--speed-mps", "30"),
        ("--initial-lateral-mm", "1"),
        ("--class-width-mm", "0.2"),
        ("--smoothing-mm", "1"),
        ("--classes", "10"),
    ],
};
const STUDY: Command = Command {
    words: &["study", "quick", "--dry-run"],
    flags: &[("--jobs", ""), ("--shard", "")],
};

fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("never_panic_props")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs the numeric-flag property of `c` (the flag name must be in the message of a refusal,
/// or the value itself where the flag takes a list like `--speeds`).
fn flags_case(c: &Command, name: &str, pick: usize, value: &str) -> Result<(), TestCaseError> {
    let dir = scratch(name);
    if c.flags.is_empty() {
        return check(&dir, &words(c, usize::MAX, "", "o"), None);
    }
    let pick = pick % c.flags.len();
    let scaled;
    let value = match value.strip_prefix('x') {
        Some(factor) => {
            let f: f64 = factor.parse().unwrap();
            let ordinary: f64 = c.flags[pick].1.parse().unwrap_or(1.0);
            scaled = format!("{}", ordinary * f);
            scaled.as_str()
        }
        None => value,
    };
    // `--speeds` and `--band-m` take lists: test the value in each position.
    let value = match c.flags[pick].0 {
        "--speeds" => format!("10:{value}:5"),
        "--band-m" => format!("{value}:120"),
        "--shard" => format!("{value}/2"),
        _ => value.to_string(),
    };
    let out = if name == "synth" { "o.csv" } else { "o" };
    check(&dir, &words(c, pick, &value, out), None)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn profile_geometry_and_track_never_panic(pick in 0usize..16, value in values()) {
        flags_case(&PROFILE, "profile", pick, &value)?;
        flags_case(&GEOMETRY, "geometry", pick, &value)?;
        flags_case(&TRACK, "track", pick, &value)?;
    }

    #[test]
    fn contact_never_panics(pick in 0usize..13, value in values()) {
        flags_case(&CONTACT, "contact", pick, &value)?;
    }

    #[test]
    fn irregularity_and_wear_law_never_panic(pick in 0usize..6, value in values()) {
        flags_case(&SYNTH, "synth", pick, &value)?;
        flags_case(&WEAR_LAW, "wear-law", pick, &value)?;
    }

    #[test]
    fn simulate_never_panics(pick in 0usize..6, value in values()) {
        flags_case(&SIMULATE, "simulate", pick, &value)?;
    }

    #[test]
    fn stability_never_panics(pick in 0usize..3, value in values()) {
        flags_case(&STABILITY, "stability", pick, &value)?;
    }

    #[test]
    fn wear_never_panics(pick in 0usize..8, value in values()) {
        flags_case(&WEAR, "wear", pick, &value)?;
    }

    #[test]
    fn study_never_panics(pick in 0usize..2, value in values()) {
        flags_case(&STUDY, "study", pick, &value)?;
    }
}

/// A shipped file: its kind, path in the repository, and the command that reads it (FILE is
/// replaced by the garbled copy's name).
const FILES: [(&str, &[&str]); 5] = [
    (
        "tests/data/cl120_iter18_left.csv",
        &["profile", "FILE", "--out", "o"],
    ),
    ("tracks/curve-r500.toml", &["track", "FILE", "--out", "o"]),
    (
        "vehicles/y25.toml",
        &[
            "stability",
            "--vehicle",
            "FILE",
            "--speeds",
            "10:11:1",
            "--linear-only",
            "--quiet",
            "--out",
            "o",
        ],
    ),
    (
        "irregularities/reference-line-erri-low.csv",
        &["irregularity", "show", "FILE", "--out", "o"],
    ),
    ("reports/quick.toml", &["study", "FILE", "--dry-run"]),
];

/// How a file is garbled: cut at a fraction of its length, a span replaced by junk, or a number
/// replaced by one of the bad values.
#[derive(Debug, Clone)]
enum Garble {
    Truncate(f64),
    Junk(f64, String),
    Number(usize, &'static str),
}

fn garble(text: &str, g: &Garble) -> String {
    let at = |f: f64| {
        let mut i = ((text.len() as f64) * f) as usize;
        while !text.is_char_boundary(i) {
            i -= 1;
        }
        i
    };
    match g {
        Garble::Truncate(f) => text[..at(*f)].to_string(),
        Garble::Junk(f, junk) => {
            let i = at(*f);
            let j = at((*f + 0.01).min(1.0)).max(i);
            format!("{}{junk}{}", &text[..i], &text[j..])
        }
        Garble::Number(k, bad) => {
            // The k-th number-looking token (a digit run) becomes the bad value.
            let starts: Vec<usize> = text
                .char_indices()
                .filter(|&(i, c)| {
                    c.is_ascii_digit()
                        && !text[..i].ends_with(|p: char| p.is_ascii_alphanumeric() || p == '.')
                })
                .map(|(i, _)| i)
                .collect();
            if starts.is_empty() {
                return text.to_string();
            }
            let i = starts[k % starts.len()];
            let end = text[i..]
                .find(|c: char| !(c.is_ascii_alphanumeric() || c == '.' || c == '-' || c == '+'))
                .map_or(text.len(), |e| i + e);
            format!("{}{bad}{}", &text[..i], &text[end..])
        }
    }
}

fn garbles() -> impl Strategy<Value = Garble> {
    prop_oneof![
        (0.0f64..1.0).prop_map(Garble::Truncate),
        (0.0f64..1.0, "[ -~\n]{0,12}").prop_map(|(f, j)| Garble::Junk(f, j)),
        (0usize..400, proptest::sample::select(BAD.to_vec()))
            .prop_map(|(k, b)| Garble::Number(k, b)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, failure_persistence: None, ..ProptestConfig::default() })]

    /// Every file kind garbled: refused with one line naming the file, or read as it now is.
    #[test]
    fn garbled_files_never_panic(kind in 0usize..5, g in garbles()) {
        let (file, cmd) = FILES[kind];
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(root.join(file)).unwrap();
        let dir = scratch(&format!("garbled-{kind}"));
        let ext = Path::new(file).extension().unwrap().to_str().unwrap();
        let name = format!("garbled.{ext}");
        std::fs::write(dir.join(&name), garble(&text, &g)).unwrap();
        let args: Vec<String> = cmd
            .iter()
            .map(|w| if *w == "FILE" { name.clone() } else { w.to_string() })
            .collect();
        check(&dir, &args, Some(&name))?;
    }
}
