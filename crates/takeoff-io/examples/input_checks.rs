//! Reads every trial file under a folder (default `../shared/realdata`) and counts what the
//! input checks say of them: refused (and why), impossible forces (spikes, ceilings), clipped
//! channels, and the braking statistic of `check_braking` (the mean fx of the contact's
//! first half in body weights, for the files whose contact is found). A check run by hand on
//! real recordings, so that no real stance is newly refused:
//!
//! ```text
//! cargo run --release -p takeoff-io --example input_checks -- ../shared/realdata
//! ```

use std::path::{Path, PathBuf};

use takeoff_io::checks::find_impossible_force;
use takeoff_io::{detect_contact, read_trial_file, ContactOptions, TrialWarning};

fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = entries.flatten().map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            walk(&p, out);
        } else if matches!(
            p.extension()
                .and_then(|e| e.to_str())
                .map(str::to_ascii_lowercase)
                .as_deref(),
            Some("csv" | "c3d")
        ) {
            out.push(p);
        }
    }
}

fn main() {
    let root = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "../shared/realdata".to_string());
    let mut files = Vec::new();
    walk(Path::new(&root), &mut files);
    let (mut read, mut refused, mut spikes, mut clipped, mut with_contact) = (0, 0, 0, 0, 0);
    let mut early_bw: Vec<(f64, String)> = Vec::new();
    for f in &files {
        match read_trial_file(f, &Default::default()) {
            Ok(t) => {
                read += 1;
                if let Some(bad) = find_impossible_force(&t.fx_n, &t.fy_n, None) {
                    spikes += 1;
                    println!("impossible force: {}: {:?}", f.display(), bad);
                }
                if t.warnings
                    .iter()
                    .any(|w| matches!(w, TrialWarning::Clipped { .. }))
                {
                    clipped += 1;
                    println!("clipped: {}", f.display());
                }
                if let Ok(c) = detect_contact(&t.time_s, &t.fy_n, &ContactOptions::default()) {
                    with_contact += 1;
                    let (a, b) = (c.i_touchdown, c.i_takeoff);
                    let mid = a + (b + 1 - a) / 2;
                    let early = t.fx_n[a..mid].iter().sum::<f64>() / (mid - a) as f64;
                    let peak = t.fy_n[a..=b].iter().copied().fold(f64::MIN, f64::max);
                    // Body weight unknown here: the peak of a running stance is 2–3 BW, so
                    // the share of the peak ×2.5 is the order of BW.
                    early_bw.push((early / peak * 2.5, f.display().to_string()));
                }
            }
            Err(e) => {
                let msg = e.to_string();
                // The realdata folders also hold files that are not stances (summaries).
                if msg.contains("above 50 kN")
                    || msg.contains("times its neighbours")
                    || msg.contains("milliseconds")
                    || msg.contains("UTF-8")
                {
                    refused += 1;
                    println!("REFUSED by a new check: {}: {msg}", f.display());
                }
            }
        }
    }
    early_bw.sort_by(|a, b| b.0.total_cmp(&a.0));
    println!(
        "{} files, {read} read, {refused} refused by the new checks, {spikes} with an impossible force, {clipped} clipped, {with_contact} with one contact",
        files.len()
    );
    println!("largest forward mean fx of the first half (≈ BW, from the peak):");
    for (v, f) in early_bw.iter().take(5) {
        println!("  {v:+.3}  {f}");
    }
}
