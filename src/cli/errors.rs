//! How the binary prints an error: the chain of causes on one line, each cause once. The
//! library's errors already say their cause (`cannot read F: No such file or directory`), and
//! anyhow's `{:#}` would repeat it; the OS error code and TOML's source excerpt are dropped, so
//! the line names the input, the line/key and what is wrong, once.

/// A command line clap refuses: help and version are printed as asked (exit 0); an error is
/// one line `error: …` naming the flag and value, exit code 1 as for every other error (clap's
/// own text spreads over lines and exits with 2).
pub fn usage(e: &clap::Error) -> std::process::ExitCode {
    use clap::error::ErrorKind;
    if matches!(
        e.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        let _ = e.print();
        return if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
            std::process::ExitCode::FAILURE
        } else {
            std::process::ExitCode::SUCCESS
        };
    }
    let text = e.render().to_string();
    let first = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty())
        .unwrap_or("invalid command line");
    let first = first.strip_prefix("error: ").unwrap_or(first);
    eprintln!("error: {first} (see --help)");
    std::process::ExitCode::FAILURE
}

/// One line for `e`: causes joined by `: `, a cause already in the text skipped.
pub fn one_line(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let c = clean(&cause.to_string());
        if c.is_empty() || text.contains(&c) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&c);
    }
    text
}

/// The text without ` (os error N)` and without the excerpt lines of a TOML error (`  |`,
/// `3 | key = x`), its remaining lines joined with `: `.
fn clean(text: &str) -> String {
    let mut s = text.to_string();
    while let Some(i) = s.find(" (os error ") {
        let end = s[i..].find(')').map_or(s.len(), |j| i + j + 1);
        s.replace_range(i..end, "");
    }
    let excerpt = |l: &str| {
        let t = l
            .trim_start()
            .trim_start_matches(|c: char| c.is_ascii_digit());
        t.trim_start().starts_with('|')
    };
    s.lines()
        .map(str::trim_end)
        .filter(|l| !l.trim().is_empty() && !excerpt(l))
        .collect::<Vec<_>>()
        .join(": ")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The two messages of issue 20: a missing file said the OS text twice, a TOML error
    /// spread over five lines.
    #[test]
    fn causes_once_on_one_line() {
        let io = std::io::Error::from(std::io::ErrorKind::NotFound);
        let os = std::io::Error::from_raw_os_error(2);
        #[derive(Debug, thiserror::Error)]
        #[error("cannot read x.toml: {source}")]
        struct E {
            source: std::io::Error,
        }
        let e = anyhow::Error::new(E { source: os });
        assert_eq!(
            one_line(&e),
            "cannot read x.toml: No such file or directory"
        );
        let e = anyhow::Error::new(io).context("reading");
        assert_eq!(one_line(&e), "reading: entity not found");
        let toml = "x.toml: TOML parse error at line 1, column 1\n  |\n1 | [[segment]]\n  | ^\nmissing field `name`\n";
        assert_eq!(
            clean(toml),
            "x.toml: TOML parse error at line 1, column 1: missing field `name`"
        );
    }
}
