//! Bounds on the size and step options, checked before any work: a size
//! that the machine cannot hold (or that no fit needs) is bad input (exit 2)
//! with a message naming the option, the limit and why.
//!
//! Memory is estimated as items × bytes per item and compared with a
//! ceiling: half the memory available (`MemAvailable` of /proc/meminfo), a
//! quarter of the process's address-space limit (`ulimit -v`) when one is
//! set, and at most [`MAX_CEILING`].

use anyhow::bail;

/// The largest memory ceiling, whatever the machine has: 4 GiB.
pub const MAX_CEILING: u64 = 4 << 30;

/// The memory a command may plan to use, and how it was found.
#[derive(Debug, Clone)]
pub struct Ceiling {
    /// Bytes.
    pub bytes: u64,
    /// Where the number comes from, for the message.
    pub source: String,
}

/// Reads the ceiling from /proc (Linux); elsewhere [`MAX_CEILING`].
pub fn ceiling() -> Ceiling {
    let mut bytes = MAX_CEILING;
    let mut source = "the most any run may plan for".to_string();
    if let Some(avail) = proc_value("/proc/meminfo", "MemAvailable:").map(|kib| kib * 1024 / 2) {
        if avail < bytes {
            bytes = avail;
            source = "half the available memory, /proc/meminfo MemAvailable".into();
        }
    }
    if let Some(limit) = address_space_limit().map(|b| b / 4) {
        if limit < bytes {
            bytes = limit;
            source = "a quarter of the address-space limit (ulimit -v)".into();
        }
    }
    Ceiling { bytes, source }
}

/// The first number after `key` in the file `path`.
fn proc_value(path: &str, key: &str) -> Option<u64> {
    let text = std::fs::read_to_string(path).ok()?;
    let line = text.lines().find(|l| l.starts_with(key))?;
    line[key.len()..].split_whitespace().next()?.parse().ok()
}

/// The soft address-space limit in bytes, if one is set.
fn address_space_limit() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/limits").ok()?;
    let line = text.lines().find(|l| l.starts_with("Max address space"))?;
    line["Max address space".len()..]
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// Bytes for people: `3.9 GiB`, `512 MiB`.
pub fn gib(bytes: f64) -> String {
    if bytes >= (1u64 << 40) as f64 {
        format!("{:.2e} GiB", bytes / (1u64 << 30) as f64)
    } else if bytes >= (1u64 << 30) as f64 {
        format!("{:.1} GiB", bytes / (1u64 << 30) as f64)
    } else {
        format!("{:.0} MiB", (bytes / (1u64 << 20) as f64).ceil())
    }
}

/// Checks a count option `--flag value` against `min..=max`; `why` says
/// what the upper bound protects (shown with it).
pub fn count(flag: &str, value: usize, min: usize, max: usize, why: &str) -> anyhow::Result<()> {
    if value < min {
        bail!("--{flag} {value}: give at least {min}");
    }
    if value > max {
        bail!("--{flag} {value}: at most {max} ({why})");
    }
    Ok(())
}

/// Checks that `items` × `bytes_each` of `--flag value` fits under the
/// ceiling; the message gives the estimate, the ceiling and the largest
/// value that fits.
pub fn memory(
    flag: &str,
    value: impl std::fmt::Display,
    items: f64,
    bytes_each: f64,
    what: &str,
    fix: impl Fn(f64) -> String,
) -> anyhow::Result<()> {
    let c = ceiling();
    let need = items * bytes_each;
    if need.is_nan() || need > c.bytes as f64 {
        bail!(
            "--{flag} {value} needs about {} of memory ({} {what} × {bytes_each:.0} B), more than the \
             {} this run may use ({}); {}",
            gib(need),
            if items < 1e9 { format!("{items:.0}") } else { format!("{items:.3e}") },
            gib(c.bytes as f64),
            c.source,
            fix(c.bytes as f64 / bytes_each)
        );
    }
    Ok(())
}

/// The most threads the global pool may have, from `RAYON_NUM_THREADS`
/// (the fit's GA and profiles run on it): as for `--jobs`, each is a
/// thread, and more than the cores only waits (5000 made a spring-mass
/// fit of the demo take over a minute instead of 0.3 s).
pub const MAX_THREADS: usize = 256;

/// Checks `RAYON_NUM_THREADS` before any work: unset, empty or 0 lets
/// rayon use one thread per core; a whole number up to [`MAX_THREADS`] is
/// used as it is; anything else is bad input, named with the fix.
pub fn threads_from_env() -> anyhow::Result<()> {
    let value = match std::env::var("RAYON_NUM_THREADS") {
        Ok(v) => v,
        Err(std::env::VarError::NotPresent) => return Ok(()),
        Err(std::env::VarError::NotUnicode(_)) => bail!(
            "RAYON_NUM_THREADS is not text; give a thread count from 1 to {MAX_THREADS}, or unset it"
        ),
    };
    let trimmed = value.trim();
    if trimmed.is_empty() {
        return Ok(());
    }
    let shown: String = trimmed.chars().take(24).collect();
    let Ok(n) = trimmed.parse::<u64>() else {
        bail!(
            "RAYON_NUM_THREADS={shown}: not a whole number of threads; give 1 to {MAX_THREADS} (0 or unset: one per core)"
        );
    };
    if n > MAX_THREADS as u64 {
        bail!(
            "RAYON_NUM_THREADS={n}: at most {MAX_THREADS} (each is a thread; more than the cores only waits); give fewer, or unset it for one per core"
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_and_memory_are_refused_with_the_option_the_limit_and_why() {
        let e = count("population", 4_000_000_000, 4, 100_000, "no fit needs more")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("--population 4000000000: at most 100000 (no fit needs more)"),
            "{e}"
        );
        let e = memory("dt", "1e-12", 1e12, 400.0, "samples", |n| {
            format!("at most {n:.0}")
        })
        .unwrap_err()
        .to_string();
        assert!(e.contains("--dt 1e-12 needs about"), "{e}");
        assert!(
            e.contains("GiB") && e.contains("1.000e12 samples × 400 B"),
            "{e}"
        );
        assert!(memory("dt", 0.001, 1000.0, 400.0, "samples", |_| String::new()).is_ok());
        let c = ceiling();
        assert!(c.bytes > 0 && c.bytes <= MAX_CEILING);
    }
}
