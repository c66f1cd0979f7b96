//! A fuzz-style test of the command line itself (issue 15): for every
//! command, option values drawn by a seeded RNG (sizes, steps, seeds, signs,
//! huge and tiny numbers, 0, negative, NaN, inf, empty, text), each run under
//! a memory limit (`ulimit -v`) and a time limit. Never a panic or a signal,
//! never a hang, always exit 0–3, and a non-zero exit always says why.
//!
//! `TAKEOFF_FUZZ_SEED` chooses another seed, `TAKEOFF_FUZZ_CASES` the cases
//! per command (default 16: the test runs in well under a minute in release).

use super::common::*;
use rand::seq::IndexedRandom as _;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Address-space limit of every run (KiB for `ulimit -v`): 4 GiB.
const MEMORY_KIB: u64 = 4 << 20;
/// Wall-time limit of every run.
const TIME_LIMIT: Duration = Duration::from_secs(40);

/// Sizes: small valid ones (so fits stay fast), the bounds, and junk.
const SIZES: &[&str] = &[
    "0",
    "1",
    "2",
    "3",
    "4",
    "-1",
    "",
    "NaN",
    "inf",
    "1e3",
    "100001",
    "4000000000",
    "18446744073709551615",
    "18446744073709551616",
    "x",
];
/// Real numbers: signs, huge and tiny, non-finite, junk.
const REALS: &[&str] = &[
    "0", "-0", "1", "-1", "0.5", "0.03", "1e-12", "1e-308", "5e-324", "1e308", "-1e308", "1e400",
    "NaN", "inf", "-inf", "", "abc", "15000", "65", "3",
];
/// Seeds.
const SEEDS: &[&str] = &["0", "1", "18446744073709551615", "-1", "", "1.5"];

/// Runs one command line under the limits and checks it; returns its exit code.
fn check(dir: &Path, args: &[String]) -> i32 {
    let bin = env!("CARGO_BIN_EXE_takeoff");
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {MEMORY_KIB}; exec \"$0\" \"$@\""))
        .arg(bin)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn takeoff");
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > TIME_LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            panic!("takeoff {args:?} hung (killed after {TIME_LIMIT:?})");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let mut err = String::new();
    if let Some(mut e) = child.stderr.take() {
        use std::io::Read as _;
        let _ = e.read_to_string(&mut err);
    }
    let code = status.code();
    assert!(
        !err.contains("panicked"),
        "takeoff {args:?} panicked:\n{err}"
    );
    let Some(code) = code else {
        panic!("takeoff {args:?} was killed by a signal ({status}):\n{err}");
    };
    assert!(
        (0..=3).contains(&code),
        "takeoff {args:?} exited {code}:\n{err}"
    );
    if code != 0 {
        assert!(
            !err.trim().is_empty(),
            "takeoff {args:?} exited {code} with an empty stderr"
        );
    }
    code
}

/// Random options of a fit (each present with probability ½); the GA stays
/// small unless an option under test says otherwise.
fn fit_options(rng: &mut ChaCha8Rng) -> Vec<String> {
    let mut a: Vec<String> = Vec::new();
    let mut opt = |rng: &mut ChaCha8Rng, flag: &str, pool: &[&str], default: Option<&str>| {
        if rng.random_bool(0.12) {
            a.push(flag.into());
            a.push(pool.choose(rng).unwrap().to_string());
        } else if let Some(d) = default {
            a.push(flag.into());
            a.push(d.into());
        }
    };
    opt(rng, "--population", SIZES, Some("8"));
    opt(rng, "--generations", SIZES, Some("2"));
    opt(rng, "--starts", SIZES, Some("1"));
    opt(rng, "--patience", SIZES, Some("2"));
    opt(rng, "--bootstrap", SIZES, Some("0"));
    opt(rng, "--restarts", SIZES, None);
    opt(rng, "--seed", SEEDS, None);
    opt(rng, "--margin", REALS, None);
    opt(rng, "--contact", SIZES, None);
    opt(rng, "--baseline", REALS, None);
    opt(rng, "--angle-tolerance", REALS, None);
    opt(rng, "--vy-tolerance", REALS, None);
    opt(rng, "--rate", REALS, None);
    opt(rng, "--plate", SIZES, None);
    opt(rng, "--travel", &["-y", "+x", "y", "", "-z", "up"], None);
    opt(
        rng,
        "--weights",
        &["1,1", "0,0", "-1,1", "NaN,1", "1e308,1", "", "1"],
        None,
    );
    opt(
        rng,
        "--free",
        &["k", "", "-k", "+vy_m_s", "bogus", "k,k"],
        None,
    );
    if rng.random_bool(0.3) {
        let name = ["k", "mass_kg", "vx_m_s", "angle_of_attack_deg", "mu", "eps"]
            .choose(rng)
            .unwrap();
        a.push("--set".into());
        a.push(format!("{name}={}", REALS.choose(rng).unwrap()));
    }
    a
}

/// The trial a case fits: mostly the demo, sometimes what should be refused.
fn trial(rng: &mut ChaCha8Rng, dir: &Path) -> String {
    let demo = fixture("trials/demo.csv").display().to_string();
    let choices = [
        demo.clone(),
        demo.clone(),
        demo,
        dir.join("huge.csv").display().to_string(),
        dir.join("missing.csv").display().to_string(),
        dir.display().to_string(),
        dir.join("passwd.csv").display().to_string(),
        String::new(),
    ];
    choices.choose(rng).unwrap().clone()
}

/// Fixtures in `dir`: a trial with a cell of 1e308, a text file that is no
/// trial, a manifest, a folder of fit results and a fit result.
fn setup(dir: &Path) {
    let text = std::fs::read_to_string(fixture("trials/demo.csv")).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mid = lines.len() / 2;
    let mut cells: Vec<String> = lines[mid].split(',').map(str::to_string).collect();
    let last = cells.len() - 1;
    cells[last] = "1e308".into();
    lines[mid] = cells.join(",");
    std::fs::write(dir.join("huge.csv"), lines.join("\n") + "\n").unwrap();
    std::fs::copy(fixture("trials/demo.json"), dir.join("huge.json")).unwrap();
    std::fs::write(dir.join("passwd.csv"), "root:x:0:0:root:/root:/bin/bash\n").unwrap();
    for ext in ["csv", "json"] {
        std::fs::copy(
            fixture(&format!("squad/jump01.{ext}")),
            dir.join(format!("jump01.{ext}")),
        )
        .unwrap();
    }
    std::fs::write(
        dir.join("m.csv"),
        "trial,file,mass_kg,vx_m_s,vy_m_s,leg_length_m,angle_of_attack_deg\njump01,jump01.csv,,,,,\n",
    )
    .unwrap();
    std::fs::create_dir_all(dir.join("fits")).unwrap();
    let (c, _, err) = run(
        dir,
        &[
            "fit",
            fixture("trials/demo.csv").to_str().unwrap(),
            "--model",
            "spring-mass",
            "--bootstrap",
            "0",
            "--population",
            "8",
            "--generations",
            "2",
            "--out",
            "fits/fit.json",
        ],
    );
    assert_eq!(c, fit_exit(&fit_file(&dir.join("fits/fit.json"))), "{err}");
    // A result with absurd values for `report`.
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("fits/fit.json")).unwrap()).unwrap();
    v["parameters"]["k"]["value"] = 1e308.into();
    v["rmse_N"] = 1e300.into();
    std::fs::write(dir.join("absurd.json"), v.to_string()).unwrap();
}

fn strings(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

/// One random command line of `command`.
fn case(rng: &mut ChaCha8Rng, dir: &Path, command: &str, i: usize) -> Vec<String> {
    let mut a = strings(&["-q", command]);
    match command {
        "fit" | "diagnose" => {
            a.push(trial(rng, dir));
            a.extend(strings(&["--model", "spring-mass"]));
            a.extend(fit_options(rng));
            if command == "diagnose" {
                a.push("--refit".into());
                a.push(
                    ["0", "1", "-1", "101", "18446744073709551615", ""]
                        .choose(rng)
                        .unwrap()
                        .to_string(),
                );
            } else if rng.random_bool(0.3) {
                a.extend(strings(&["--profile", "k", "--profile-points"]));
                a.push(SIZES.choose(rng).unwrap().to_string());
            }
            if rng.random_bool(0.3) {
                a.extend(strings(&["--out", &format!("out{i}/r.json"), "--force"]));
            }
            if rng.random_bool(0.2) {
                a.extend(strings(&["--report", &format!("rep{i}"), "--force"]));
            }
        }
        "ladder" => {
            a.push(trial(rng, dir));
            a.push("--from".into());
            a.push(
                ["spring-mass", "two-mass", "bogus", ""]
                    .choose(rng)
                    .unwrap()
                    .to_string(),
            );
            a.extend(fit_options(rng));
            a.push("--max-added".into());
            a.push(
                ["0", "1", "-1", "21", "18446744073709551615"]
                    .choose(rng)
                    .unwrap()
                    .to_string(),
            );
            if rng.random_bool(0.3) {
                a.push("--json".into());
            }
        }
        "simulate" => {
            a.extend(strings(&["--model", "spring-mass"]));
            for _ in 0..rng.random_range(0..3) {
                let name = [
                    "k",
                    "vx_m_s",
                    "vy_m_s",
                    "angle_of_attack_deg",
                    "mass_kg",
                    "mu",
                ]
                .choose(rng)
                .unwrap();
                a.push("--set".into());
                a.push(format!("{name}={}", REALS.choose(rng).unwrap()));
            }
            a.push("--dt".into());
            a.push(
                [
                    "0.001", "1e-12", "1e-9", "1e-5", "0", "-1", "NaN", "inf", "1e308", "0.1", "",
                ]
                .choose(rng)
                .unwrap()
                .to_string(),
            );
            if rng.random_bool(0.5) {
                a.extend(strings(&["--out", &format!("sim{i}.csv"), "--force"]));
            }
            if rng.random_bool(0.5) {
                a.push("--json".into());
            }
        }
        "sweep" => {
            a.extend(strings(&["--model", "spring-mass"]));
            let axis = |rng: &mut ChaCha8Rng, lo: &str, hi: &str| {
                let n = [
                    "0",
                    "1",
                    "2",
                    "3",
                    "1001",
                    "-1",
                    "",
                    "x",
                    "18446744073709551615",
                ];
                let from = if rng.random_bool(0.5) {
                    lo
                } else {
                    REALS.choose(rng).unwrap()
                };
                let to = if rng.random_bool(0.5) {
                    hi
                } else {
                    REALS.choose(rng).unwrap()
                };
                format!("{from}:{to}:{}", n.choose(rng).unwrap())
            };
            a.push("--alpha".into());
            a.push(axis(rng, "50", "70"));
            a.push("--stiffness".into());
            a.push(axis(rng, "10000", "30000"));
            a.extend(strings(&["--out", &format!("sw{i}"), "--force"]));
            if rng.random_bool(0.3) {
                a.extend(strings(&["--report", &format!("swr{i}"), "--force"]));
            }
        }
        "batch" => {
            a.push(
                ["m.csv", "missing.csv", "passwd.csv", ""]
                    .choose(rng)
                    .unwrap()
                    .to_string(),
            );
            a.extend(strings(&["--model", "spring-mass"]));
            a.extend(fit_options(rng));
            a.extend(strings(&["--out", &format!("b{i}")]));
            if rng.random_bool(0.5) {
                a.push("--jobs".into());
                a.push(SIZES.choose(rng).unwrap().to_string());
            }
            a.push(["--force", "--resume"].choose(rng).unwrap().to_string());
        }
        "table1" => {
            a.push(
                ["fits", "missing", "", "m.csv", "."]
                    .choose(rng)
                    .unwrap()
                    .to_string(),
            );
            if rng.random_bool(0.5) {
                a.push("--json".into());
            }
            if rng.random_bool(0.3) {
                a.extend(strings(&["--csv", &format!("t{i}.csv"), "--force"]));
            }
        }
        "report" => {
            a.push(
                [
                    "fits/fit.json",
                    "absurd.json",
                    "fits",
                    "missing.json",
                    "m.csv",
                    "",
                ]
                .choose(rng)
                .unwrap()
                .to_string(),
            );
            a.extend(strings(&["--out", &format!("r{i}"), "--force"]));
        }
        "demo" => {
            // The demo's own fit is the full default GA: fuzz what it is
            // given, mostly inputs it must refuse quickly.
            a.push("--trial".into());
            a.push(
                [
                    dir.join("missing.csv").display().to_string(),
                    dir.join("passwd.csv").display().to_string(),
                    dir.display().to_string(),
                    String::new(),
                ]
                .choose(rng)
                .unwrap()
                .clone(),
            );
            a.extend(strings(&["--out", &format!("d{i}")]));
            if rng.random_bool(0.5) {
                a.push("--force".into());
            }
        }
        _ => unreachable!(),
    }
    a
}

#[test]
fn random_option_values_never_panic_hang_or_exit_silently() {
    let seed: u64 = std::env::var("TAKEOFF_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(15);
    let cases: usize = std::env::var("TAKEOFF_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(16);
    let dir = tempfile::tempdir().unwrap();
    setup(dir.path());
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let start = Instant::now();
    let mut n = 0;
    let mut codes = [0usize; 4];
    for command in [
        "fit", "diagnose", "ladder", "simulate", "sweep", "batch", "table1", "report", "demo",
    ] {
        for i in 0..cases {
            let args = case(&mut rng, dir.path(), command, n + i);
            codes[check(dir.path(), &args) as usize] += 1;
        }
        n += cases;
    }
    eprintln!(
        "fuzz: {n} command lines (seed {seed}) in {:.1} s; exit 0/1/2/3: {codes:?}",
        start.elapsed().as_secs_f64()
    );
    // The pools reach past the refusals: some lines do work.
    assert!(codes[0] + codes[3] > 0, "every line was refused: {codes:?}");
}
