//! Benchmarks of identification: one two-mass trial with all nine effect
//! parameters (and the touch-down alignment) free on one core, the shipped
//! 30-jump squad on two cores, a full diagnosis, and the diagnosis of real
//! stances (Fukuchi et al. 2017, `fixtures/real/fukuchi2017`) on one core at
//! the default settings (issue 12: at most 3 s each).
//!
//! Every fixture and Fukuchi stance is fitted once at the defaults on one
//! core by `fit-all` (issue 13: at most 1 s each).
//!
//! `discover` times the search for a missing force alone (issue 14: it adds at
//! most 1 s to a diagnosis on one core) on the discovery fixtures and the
//! Fukuchi stances.
//!
//! Run: `cargo bench -p takeoff-fit [fit1|fit-all|squad|diagnose|diagnose-real|discover]`. The trials are
//! the shipped fixtures (read here with takeoff-io, a dev-dependency only).

#[path = "../tests/fixture/mod.rs"]
mod fixture;

use fixture::{problem, problem_of, root};
use std::path::{Path, PathBuf};
use std::time::Instant;
use takeoff_fit::diagnose::{candidates_for, diagnose, DiagnoseOptions};
use takeoff_fit::{fit, FitOptions, FitProblem};
use takeoff_model::{Model, Registry};

/// The CSVs of `dir` (relative to the repository) whose names pass `keep`, sorted.
fn csvs(dir: &str, keep: impl Fn(&str) -> bool) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join(dir))
        .expect("fixture folder")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .filter(|p| keep(&p.file_name().unwrap_or_default().to_string_lossy()))
        .collect();
    v.sort();
    v
}

/// The model a fixture's truth names (`NAME.truth.json`: `effects`), else two-mass.
fn truth_model(csv: &Path) -> Model {
    let truth = csv.with_extension("truth.json");
    let Ok(text) = std::fs::read_to_string(truth) else {
        return Model::preset("two-mass").expect("preset");
    };
    // The effects list, read without a JSON dependency: `"effects": ["a", "b"]`.
    let list = text
        .split_once("\"effects\"")
        .and_then(|(_, r)| r.split_once('['))
        .and_then(|(_, r)| r.split_once(']'))
        .map(|(l, _)| l.to_string())
        .expect("effects in the truth file");
    let names: Vec<String> = list
        .split(',')
        .map(|n| n.trim().trim_matches('"').to_string())
        .filter(|n| !n.is_empty())
        .collect();
    Model::from_effect_names(&names, &Registry::builtin()).expect("model")
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let which: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let want = |s: &str| which.is_empty() || which.iter().any(|w| w == s);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .expect("pool");
    if want("fit1") {
        let p = root().join("fixtures/trials/demo.csv");
        for (label, boot) in [
            ("without bootstrap", 0usize),
            ("with 200 bootstrap replicates", 200),
        ] {
            let mut times = Vec::new();
            let mut evals = 0;
            for _ in 0..3 {
                let pr = problem(&p, "two-mass");
                let mut o = FitOptions::new(1);
                o.bootstrap = boot;
                let t = Instant::now();
                let r = one.install(|| fit(&pr, &o, &|_| {}));
                times.push(t.elapsed().as_secs_f64());
                evals = r.result.n_evaluations;
            }
            let min = times.iter().cloned().fold(f64::MAX, f64::min);
            println!(
                "fit1: two-mass, 10 free, 1 core, {label}: {:.3} s median of 3 (min {min:.3}), {evals} simulations",
                median(times)
            );
        }
    }
    if want("fit-all") {
        // Issue 13: every fixture (the model its truth names) and every
        // Fukuchi stance (two-mass), one core, the default settings (6
        // starts, 200 bootstrap replicates); the faster of two runs, since
        // the machine is shared.
        let mut files = csvs("fixtures/hidden", |_| true);
        files.extend(csvs("fixtures/realistic", |_| true));
        files.extend(csvs("fixtures/real/fukuchi2017", |n| n.contains("_stance")));
        let mut worst = (0.0, String::new());
        println!("| fixture | model | fit (s) | simulations | minima | status |");
        println!("|---|---|---:|---:|---:|---|");
        for f in &files {
            let name = f
                .strip_prefix(root())
                .unwrap_or(f)
                .display()
                .to_string()
                .trim_start_matches("../../fixtures/")
                .to_string();
            let model = truth_model(f);
            let model_name = model.name().to_string();
            let Some(p) = problem_of(f, model) else {
                println!("| {name} | {model_name} | not read with the defaults | | | |");
                continue;
            };
            let mut best = f64::INFINITY;
            let mut last = None;
            for _ in 0..2 {
                let o = FitOptions::new(1);
                let t = Instant::now();
                let r = one
                    .install(|| fit(&p.with_data(p.fx().to_vec(), p.fy().to_vec()), &o, &|_| {}));
                best = best.min(t.elapsed().as_secs_f64());
                last = Some(r.result);
            }
            let r = last.expect("ran");
            println!(
                "| {name} | {model_name} | {best:.2} | {} | {} | {} |",
                r.n_evaluations,
                r.minima.len(),
                r.status
            );
            if best > worst.0 {
                worst = (best, name);
            }
        }
        println!(
            "fit-all: slowest fit {:.2} s ({}) (issue 13: at most 1 s)",
            worst.0, worst.1
        );
    }
    if want("squad") {
        let dir = root().join("fixtures/squad");
        let problems: Vec<FitProblem> = (1..=30)
            .map(|j| problem(&dir.join(format!("jump{j:02}.csv")), "two-mass"))
            .collect();
        let mut o = FitOptions::new(1);
        o.bootstrap = 0;
        let t = Instant::now();
        let results: Vec<_> = two.install(|| {
            use rayon::prelude::*;
            problems.par_iter().map(|p| fit(p, &o, &|_| {})).collect()
        });
        let evals: usize = results.iter().map(|r| r.result.n_evaluations).sum();
        println!(
            "squad: 30 two-mass jumps, 2 cores, no bootstrap: {:.2} s, {evals} simulations ({:.0} per jump)",
            t.elapsed().as_secs_f64(),
            evals as f64 / 30.0
        );
    }
    if want("diagnose-real") {
        let dir = root().join("fixtures/real/fukuchi2017");
        let mut worst: f64 = 0.0;
        for name in [
            "RBDS008_rearfoot_stance001",
            "RBDS008_rearfoot_stance003",
            "RBDS008_rearfoot_stance005",
            "RBDS002_forefoot_stance001",
            "RBDS002_forefoot_stance002",
        ] {
            for preset in ["spring-mass", "two-mass"] {
                let p = problem(&dir.join(format!("{name}.csv")), preset);
                let mut o = FitOptions::new(1);
                o.bootstrap = 0;
                let t0 = Instant::now();
                let r = one.install(|| fit(&p, &o, &|_| {}));
                let t1 = t0.elapsed().as_secs_f64();
                let cands = candidates_for(p.model(), &Registry::builtin());
                let d = one.install(|| {
                    diagnose(
                        &p,
                        &r.result,
                        &r.artefacts,
                        &cands,
                        &DiagnoseOptions::new(1),
                        &|_| {},
                    )
                });
                let t2 = t0.elapsed().as_secs_f64() - t1;
                worst = worst.max(t2);
                println!(
                    "diagnose-real: {name} from {preset}, 1 core: fit {t1:.2} s + diagnosis {t2:.2} s; {} refitted; verdict: {}",
                    d.candidates.iter().filter(|c| c.rmse_after_n.is_some()).count(),
                    d.verdict
                );
            }
        }
        println!("diagnose-real: slowest diagnosis {worst:.2} s (issue 12: at most 3 s)");
    }
    if want("discover") {
        let mut cases: Vec<(PathBuf, &str)> = csvs("fixtures/discovery", |_| true)
            .into_iter()
            .map(|p| (p, "two-mass"))
            .collect();
        let real = root().join("fixtures/real/fukuchi2017");
        for name in [
            "RBDS008_rearfoot_stance001",
            "RBDS008_rearfoot_stance003",
            "RBDS002_forefoot_stance001",
        ] {
            for preset in ["spring-mass", "two-mass"] {
                cases.push((real.join(format!("{name}.csv")), preset));
            }
        }
        let mut times = Vec::new();
        for (path, preset) in &cases {
            let Some(p) = problem_of(path, Model::preset(preset).expect("preset")) else {
                continue;
            };
            let mut o = FitOptions::new(1);
            o.bootstrap = 0;
            let r = one.install(|| fit(&p, &o, &|_| {}));
            let f = r.artefacts.forces();
            let (fx, fy) = (p.fx(), p.fy());
            let rx: Vec<f64> = (0..p.n_samples()).map(|i| f[i].x - fx[i]).collect();
            let ry: Vec<f64> = (0..p.n_samples()).map(|i| f[i].y - fy[i]).collect();
            let noise = takeoff_fit::diagnose::noise_floor(&p, &rx, &ry).pooled();
            let t0 = Instant::now();
            let mf = one.install(|| {
                takeoff_fit::discover::discover(&p, &r.result, &r.artefacts, noise, &o, &|_| {})
            });
            let t = t0.elapsed().as_secs_f64();
            times.push(t);
            let what = match &mf {
                Some(m) if m.present => format!(
                    "present, top {}, {} refits",
                    m.depends_on.first().map_or("none", |d| d.variable.as_str()),
                    m.depends_on
                        .iter()
                        .filter(|d| d.refit_rmse_n.is_some())
                        .count()
                ),
                Some(_) => "not present".to_string(),
                None => "no estimate".to_string(),
            };
            println!(
                "discover: {} from {preset}, 1 core: {t:.2} s ({what})",
                path.file_stem().unwrap_or_default().to_string_lossy()
            );
        }
        let worst = times.iter().cloned().fold(0.0, f64::max);
        println!(
            "discover: median {:.2} s, slowest {worst:.2} s over {} cases (issue 14: at most 1 s)",
            median(times.clone()),
            times.len()
        );
    }
    if want("diagnose") {
        for (name, preset) in [("cop-shift", "two-mass"), ("paper-ladder", "spring-mass")] {
            let p = problem(&root().join(format!("fixtures/hidden/{name}.csv")), preset);
            let mut o = FitOptions::new(1);
            o.bootstrap = 0;
            let t0 = Instant::now();
            let r = two.install(|| fit(&p, &o, &|_| {}));
            let t1 = t0.elapsed().as_secs_f64();
            let cands = candidates_for(p.model(), &Registry::builtin());
            let d = two.install(|| {
                diagnose(
                    &p,
                    &r.result,
                    &r.artefacts,
                    &cands,
                    &DiagnoseOptions::new(1),
                    &|_| {},
                )
            });
            let t2 = t0.elapsed().as_secs_f64() - t1;
            println!(
                "diagnose: {name} from {preset}, 2 cores: fit {t1:.2} s + diagnosis (screen of {} candidates, refits of the top 3) {t2:.2} s = {:.2} s; verdict: {}",
                d.candidates.len(),
                t1 + t2,
                d.verdict
            );
        }
    }
}
