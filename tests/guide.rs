//! The documentation's transcripts are runs of the binary: every ```` ```console ````
//! block of `docs/guide.md` and `README.md` is executed and its output compared with
//! what the page shows, so that a number in the docs cannot go stale.
//!
//! A block holds commands (`$ takeoff ARGS`) each followed by the standard output
//! the page shows for it. As in snapbox and trycmd, a line `...` stands for any
//! number of lines and `[..]` inside a line for any characters, so a page may
//! abbreviate an output without the test losing the numbers it does show. The
//! commands of one block run one after another in one temporary folder (a later
//! command may read what an earlier one wrote), with `fixtures/` linked into it,
//! so the paths read as they do from the repository root.
//!
//! When the tool's output changes on purpose, run the failing command as shown
//! and paste its output into the page (keeping the `...` elisions).

use std::path::{Path, PathBuf};
use std::process::Command;

/// One command of a transcript and the output the page shows for it.
struct Step {
    /// Where the command stands: `FILE:LINE`.
    origin: String,
    /// The arguments after `takeoff`.
    args: Vec<String>,
    /// The shown standard output, with `...` and `[..]` elisions.
    expected: String,
}

/// The `console` blocks of a Markdown file, each a list of steps.
fn transcripts(path: &Path) -> Vec<Vec<Step>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let name = path.file_name().unwrap().to_string_lossy().into_owned();
    let mut blocks = Vec::new();
    let mut current: Option<Vec<Step>> = None;
    for (i, line) in text.lines().enumerate() {
        let trimmed = line.trim_start();
        match &mut current {
            None if trimmed == "```console" => current = Some(Vec::new()),
            None => {}
            Some(_) if trimmed.starts_with("```") => blocks.push(current.take().unwrap()),
            Some(steps) => {
                if let Some(cmd) = line.strip_prefix("$ ") {
                    let mut words = cmd.split_whitespace();
                    assert_eq!(
                        words.next(),
                        Some("takeoff"),
                        "{name}:{}: a transcript runs takeoff only: {line}",
                        i + 1
                    );
                    assert!(
                        !cmd.contains(['"', '\'', '|', '>', '<']),
                        "{name}:{}: a transcript's command is plain words (no quotes, pipes or redirections): {line}",
                        i + 1
                    );
                    steps.push(Step {
                        origin: format!("{name}:{}", i + 1),
                        args: words.map(str::to_string).collect(),
                        expected: String::new(),
                    });
                } else {
                    let step = steps.last_mut().unwrap_or_else(|| {
                        panic!("{name}:{}: output before the first `$ takeoff` line", i + 1)
                    });
                    step.expected.push_str(line);
                    step.expected.push('\n');
                }
            }
        }
    }
    assert!(current.is_none(), "{name}: a console block is not closed");
    blocks
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs every transcript of `file`; returns the mismatches, each with its origin
/// and the diff.
fn check(file: &str) -> (usize, Vec<String>) {
    let blocks = transcripts(&repo().join(file));
    let mut failures = Vec::new();
    let mut n = 0;
    for steps in blocks {
        let dir = tempfile::tempdir().unwrap();
        std::os::unix::fs::symlink(repo().join("fixtures"), dir.path().join("fixtures")).unwrap();
        for step in steps {
            n += 1;
            let out = Command::new(env!("CARGO_BIN_EXE_takeoff"))
                .args(&step.args)
                .current_dir(dir.path())
                .output()
                .unwrap();
            let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
            if let Err(e) = snapbox::Assert::new().try_eq(
                Some(&step.origin),
                stdout.into(),
                step.expected.clone().into(),
            ) {
                failures.push(format!(
                    "{} `takeoff {}` (exit {:?}; stderr: {}):\n{e}",
                    step.origin,
                    step.args.join(" "),
                    out.status.code(),
                    String::from_utf8_lossy(&out.stderr).trim()
                ));
            }
        }
    }
    (n, failures)
}

#[test]
fn the_guide_shows_what_the_commands_print() {
    let (n, failures) = check("docs/guide.md");
    // The guide walks the ladder, the diagnosis, the final fit and the squad:
    // a page that lost its transcripts would pass trivially, so count them.
    assert!(n >= 8, "docs/guide.md has only {n} transcript commands");
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn the_readme_shows_what_the_commands_print() {
    let (_, failures) = check("README.md");
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn transcripts_are_parsed_with_their_elisions() {
    let dir = tempfile::tempdir().unwrap();
    let page = dir.path().join("page.md");
    std::fs::write(
        &page,
        "text\n```console\n$ takeoff fit a.csv --model spring-mass\nline one\n...\n$ takeoff table1 fits\nrow [..]\n```\n```json\n{}\n```\n",
    )
    .unwrap();
    let blocks = transcripts(&page);
    assert_eq!(blocks.len(), 1);
    assert_eq!(blocks[0].len(), 2);
    assert_eq!(
        blocks[0][0].args,
        ["fit", "a.csv", "--model", "spring-mass"]
    );
    assert_eq!(blocks[0][0].expected, "line one\n...\n");
    assert_eq!(blocks[0][0].origin, "page.md:3");
    assert_eq!(blocks[0][1].expected, "row [..]\n");
    // The elisions match as snapbox defines them, and a changed number does not.
    let a = snapbox::Assert::new();
    assert!(a
        .try_eq(None, "line one\nx\ny\n".into(), "line one\n...\n".into())
        .is_ok());
    assert!(a
        .try_eq(None, "RMSE 7.1 N\n".into(), "RMSE 7.0 N\n".into())
        .is_err());
}
