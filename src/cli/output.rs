//! Writing results: atomic files, parameter tables, JSON.

use super::Context;
use std::path::{Path, PathBuf};
use takeoff_model::Model;

/// Where a command that produces one result JSON (`fit`, `diagnose`,
/// `ladder`) puts it: the same four options, with the same meaning, on each.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct ResultOutput {
    /// Print the result as JSON (instead of the text for people).
    #[arg(long)]
    pub json: bool,
    /// Write the result JSON to this file.
    #[arg(long, value_name = "FILE.json")]
    pub out: Option<PathBuf>,
    /// Replace an existing output file.
    #[arg(long)]
    pub force: bool,
    /// Also write a report (SVG figures and index.html) into this folder.
    #[arg(long, value_name = "DIR")]
    pub report: Option<PathBuf>,
    /// Also write the measured and model forces as CSV, sample by sample: time,
    /// Fx and Fy measured and modelled, the residuals, in N and body weights; a
    /// ladder's rungs one after the other, told by the `rung` column
    /// (docs/formats.md).
    #[arg(long, value_name = "FILE.csv")]
    pub curves: Option<PathBuf>,
}

impl ResultOutput {
    /// Refuses, before any work, a report folder that would be overwritten
    /// without `--force`.
    pub fn check_report_target(&self) -> anyhow::Result<()> {
        if let Some(path) = self.curves.as_ref().filter(|p| !self.force && p.exists()) {
            return Err(takeoff_io::IoError::AlreadyExists { path: path.clone() }.into());
        }
        match &self.report {
            Some(dir) => super::report::check_target(dir, self.force),
            None => Ok(()),
        }
    }

    /// Writes the curves to `--curves` (atomically), if given.
    pub fn write_curves(
        &self,
        ctx: &Context,
        curves: impl FnOnce() -> anyhow::Result<takeoff_app::Curves>,
    ) -> anyhow::Result<()> {
        if let Some(path) = &self.curves {
            write_file(path, curves()?.to_csv().as_bytes(), self.force)?;
            ctx.note(format!("wrote the curves to {}", path.display()));
        }
        Ok(())
    }

    /// Writes the document `json` to `--out` (atomically), if given.
    /// When `--out` cannot be written (a full disk, a folder that cannot be
    /// created), the finished result is not thrown away: it is written to
    /// the temporary folder instead and the error says where.
    pub fn write_json(&self, ctx: &Context, json: &impl serde::Serialize) -> anyhow::Result<()> {
        if let Some(out) = &self.out {
            let text = serde_json::to_string_pretty(json)?;
            if let Err(e) = write_file(out, text.as_bytes(), self.force) {
                if !e.chain().any(|c| c.is::<WorkFailed>()) {
                    return Err(e);
                }
                let stem = out
                    .file_stem()
                    .map_or("result".into(), |s| s.to_string_lossy().to_string());
                let rescue = std::env::temp_dir()
                    .join(format!("takeoff-{stem}-{}.json", std::process::id()));
                let kept = match takeoff_io::write_atomic(&rescue, text.as_bytes(), false) {
                    Ok(()) => format!("the finished result was written to {} instead", rescue.display()),
                    Err(_) => "the result could not be kept elsewhere either; run again with --json to print it".into(),
                };
                return Err(WorkFailed(format!("{e:#}; {kept}")).into());
            }
            ctx.note(format!("wrote {}", out.display()));
        }
        Ok(())
    }

    /// Prints `json` with `--json`, else the text for people.
    pub fn print(
        &self,
        json: &impl serde::Serialize,
        text: impl FnOnce() -> String,
    ) -> anyhow::Result<()> {
        if self.json {
            print_out(&format!("{}\n", serde_json::to_string_pretty(json)?))
        } else {
            print_out(&tidy_message(&text()))
        }
    }
}

/// Standard output was closed by its reader (`takeoff … | head`): the
/// command ends quietly with exit 0, as other Unix tools do.
#[derive(Debug)]
pub struct ClosedPipe;

impl std::fmt::Display for ClosedPipe {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("standard output was closed by its reader")
    }
}

impl std::error::Error for ClosedPipe {}

/// The work could not be completed for a reason that is not the input's
/// fault (a full disk, a folder that cannot be written): exit 1.
#[derive(Debug)]
pub struct WorkFailed(pub String);

impl std::fmt::Display for WorkFailed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for WorkFailed {}

/// Writes `text` to the locked standard output and flushes it, checked: a
/// closed pipe is [`ClosedPipe`] (exit 0, nothing said), any other failure
/// (a full disk) is [`WorkFailed`] (exit 1, with the message).
pub fn print_out(text: &str) -> anyhow::Result<()> {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Err(ClosedPipe.into()),
        Err(e) => Err(WorkFailed(format!(
            "cannot write the result to standard output: {e}; free space on the disk it is \
             redirected to, or write the result to a file with --out"
        ))
        .into()),
    }
}

/// Writes one line to standard error, ignoring failures (a closed or full
/// stderr must not stop the work nor panic).
pub fn print_err(text: impl std::fmt::Display) {
    use std::io::Write as _;
    let _ = writeln!(std::io::stderr().lock(), "{text}");
}

/// Writes `bytes` to `path` atomically (a temporary file in the same folder,
/// then a rename), refusing to replace an existing file unless `force`.
pub fn write_file(path: &Path, bytes: &[u8], force: bool) -> anyhow::Result<()> {
    match path.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(dir) => create_folder(dir)?,
        None => {
            clean_stale_temporaries(Path::new("."));
        }
    }
    match takeoff_io::write_atomic(path, bytes, force) {
        Ok(()) => Ok(()),
        Err(e @ takeoff_io::IoError::Write { .. }) => Err(WorkFailed(e.to_string()).into()),
        Err(e) => Err(e.into()),
    }
}

/// Creates `dir` (and its parents), and removes its own stale temporaries
/// ([`clean_stale_temporaries`]); a failure says what to do (exit 1).
pub fn create_folder(dir: &Path) -> anyhow::Result<()> {
    if let Err(e) = std::fs::create_dir_all(dir) {
        let fix = if dir.exists() || e.kind() == std::io::ErrorKind::AlreadyExists {
            "a file of that name is in the way: remove or rename it, or choose another output folder"
        } else if e.kind() == std::io::ErrorKind::PermissionDenied {
            "you may not write there: choose a folder you own (for example in your home folder)"
        } else {
            "check the path and that the disk is not full, or choose another output folder"
        };
        return Err(WorkFailed(format!(
            "cannot create the folder {}: {e}; {fix}",
            dir.display()
        ))
        .into());
    }
    clean_stale_temporaries(dir);
    Ok(())
}

/// Removes the hidden temporaries `.NAME.<pid>.<n>.tmp` that an atomic write
/// killed before its rename left in `dir`: only files of exactly that form
/// whose process is no longer alive (`/proc/<pid>` absent), never a file of a
/// running write. Returns how many were removed; failures are ignored.
pub fn clean_stale_temporaries(dir: &Path) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let mut removed = 0;
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(pid) = name.to_str().and_then(stale_temporary_pid) else {
            continue;
        };
        if pid == std::process::id() || Path::new(&format!("/proc/{pid}")).exists() {
            continue;
        }
        if e.file_type().is_ok_and(|t| t.is_file()) && std::fs::remove_file(e.path()).is_ok() {
            removed += 1;
        }
    }
    removed
}

/// The pid of a temporary name `.NAME.<pid>.<n>.tmp`, if `name` is one.
fn stale_temporary_pid(name: &str) -> Option<u32> {
    let rest = name.strip_prefix('.')?.strip_suffix(".tmp")?;
    let mut parts = rest.rsplitn(3, '.');
    let n = parts.next()?;
    let pid = parts.next()?;
    let stem = parts.next()?;
    if stem.is_empty() || n.is_empty() || !n.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    if pid.is_empty() || !pid.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    pid.parse().ok().filter(|p| *p > 0)
}

/// A number for people in a message: as Rust writes it when short, in
/// scientific notation when huge or tiny (never a 300-digit decimal).
pub fn fmt_num(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-4..1e9).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// A value with a sensible number of significant digits for people.
pub fn fmt_sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if (1e-3..1e6).contains(&a) {
        let digits = (4 - a.log10().floor() as i32 - 1).clamp(0, 6) as usize;
        format!("{v:.digits$}")
    } else {
        format!("{v:.3e}")
    }
}

/// The parameter list for people: `name = value unit`, with defaulted ones marked.
pub fn params_text(model: &Model, params: &[f64], defaulted: &[&str]) -> String {
    let mut out = String::new();
    for (s, v) in model.params().iter().zip(params) {
        let mark = if defaulted.contains(&s.name) {
            format!("  (default: {})", s.default_source)
        } else {
            String::new()
        };
        out += &format!(
            "  {:<22} {:>12} {:<14}{}\n",
            s.name,
            fmt_sig(*v),
            s.unit,
            mark
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits_suit_the_magnitude() {
        assert_eq!(fmt_sig(14600.0), "14600");
        assert_eq!(fmt_sig(0.00336), "0.003360");
        assert_eq!(fmt_sig(5.31), "5.310");
        assert_eq!(fmt_sig(28183829.3), "2.818e7");
        assert_eq!(fmt_num(1e308), "1e308");
        assert_eq!(fmt_num(0.001), "0.001");
        assert_eq!(fmt_num(-3.0), "-3");
    }

    #[test]
    fn only_temporary_names_of_dead_processes_are_stale() {
        assert_eq!(stale_temporary_pid(".fit.json.123.0.tmp"), Some(123));
        assert_eq!(stale_temporary_pid(".a.b.json.9.12.tmp"), Some(9));
        for name in [
            "fit.json",
            ".fit.json.tmp",
            ".fit.json.x.0.tmp",
            "..1.0.tmp",
            ".fit.json.12.tmp",
        ] {
            assert_eq!(stale_temporary_pid(name), None, "{name}");
        }
        let dir = tempfile::tempdir().unwrap();
        let dead = dir.path().join(".fit.json.999999999.0.tmp");
        let alive = dir
            .path()
            .join(format!(".fit.json.{}.0.tmp", std::process::id()));
        let other = dir.path().join("victim.tmp");
        for p in [&dead, &alive, &other] {
            std::fs::write(p, "x").unwrap();
        }
        assert_eq!(clean_stale_temporaries(dir.path()), 1);
        assert!(!dead.exists() && alive.exists() && other.exists());
    }
}

/// A message made safe to print and to store (stderr, summary.csv): control
/// characters (what a binary file's bytes become) replaced by `?`, and any
/// plain decimal of more than 20 integer digits (1e308 printed by `{:.1}`;
/// a u64 the user typed has at most 20) rewritten in scientific notation.
pub fn tidy_message(s: &str) -> String {
    let chars: Vec<char> = s.chars().collect();
    let mut out = String::with_capacity(s.len());
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_ascii_digit() && (i == 0 || !chars[i - 1].is_alphanumeric()) {
            let start = i;
            while i < chars.len() && chars[i].is_ascii_digit() {
                i += 1;
            }
            let int_digits = i - start;
            let mut end = i;
            if end + 1 < chars.len() && chars[end] == '.' && chars[end + 1].is_ascii_digit() {
                end += 1;
                while end < chars.len() && chars[end].is_ascii_digit() {
                    end += 1;
                }
            }
            let token: String = chars[start..end].iter().collect();
            match token.parse::<f64>() {
                Ok(v) if int_digits > 20 => {
                    out += &format!("{v:.3e}");
                    i = end;
                }
                _ => out.push_str(&chars[start..i].iter().collect::<String>()),
            }
            continue;
        }
        out.push(if c.is_control() && c != '\n' && c != '\t' {
            '?'
        } else {
            c
        });
        i += 1;
    }
    out
}

#[cfg(test)]
mod tidy_tests {
    use super::*;

    #[test]
    fn messages_lose_control_characters_and_300_digit_numbers() {
        let huge = format!("peaks at {:.1} N", 1e308);
        assert_eq!(tidy_message(&huge), "peaks at 1.000e308 N");
        assert_eq!(tidy_message("a\u{0}b\u{1}c 12.5 N"), "a?b?c 12.5 N");
        assert_eq!(tidy_message("line 214, fy_N 1800"), "line 214, fy_N 1800");
        assert_eq!(
            tidy_message("--jobs 18446744073709551615"),
            "--jobs 18446744073709551615"
        );
    }
}
