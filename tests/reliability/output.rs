//! Issue 15, the binary's part: output that cannot be written, sizes taken
//! without a bound, report ranges, trial names and excerpts, `demo` without
//! `--force`, stale temporaries, stale batch results, and the messages.

use super::common::*;
use std::path::Path;
use std::process::{Command, Stdio};

/// A fit that takes a fraction of a second.
const SMALL: [&str; 12] = [
    "--model",
    "spring-mass",
    "--bootstrap",
    "0",
    "--population",
    "8",
    "--generations",
    "3",
    "--starts",
    "1",
    "--patience",
    "3",
];

fn takeoff() -> Command {
    Command::new(env!("CARGO_BIN_EXE_takeoff"))
}

fn demo() -> String {
    fixture("trials/demo.csv").display().to_string()
}

fn no_panic(code: i32, err: &str) {
    assert!(!err.contains("panicked"), "{err}");
    assert!((0..=3).contains(&code), "exit {code}: {err}");
}

#[test]
fn a_full_disk_on_stdout_is_exit_1_with_the_message() {
    let full = std::fs::File::create("/dev/full").unwrap();
    let mut args = vec!["fit".to_string(), demo(), "--json".into()];
    args.extend(SMALL.iter().map(|s| s.to_string()));
    let o = takeoff()
        .args(&args)
        .stdout(full)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("cannot write the result to standard output") && err.contains("No space"),
        "{err}"
    );
    no_panic(1, &err);
}

#[test]
fn a_closed_pipe_ends_quietly_with_exit_0() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sw");
    let sweep = [
        "sweep",
        "--model",
        "spring-mass",
        "--alpha",
        "50:60:3",
        "--stiffness",
        "10000:20000:3",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ];
    let trial = fixture("hidden/paper-ladder.csv").display().to_string();
    let ladder = [
        "ladder",
        &trial,
        "--json",
        "--population",
        "8",
        "--generations",
        "2",
        "--starts",
        "1",
        "--max-added",
        "1",
    ];
    for args in [&sweep[..], &ladder[..]] {
        let mut child = takeoff()
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // The reader goes away before anything is written (`| head -c 0`).
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {err}");
        assert!(!err.contains("panicked") && !err.contains("error"), "{err}");
    }
}

#[test]
fn a_full_stderr_does_not_panic() {
    let full = std::fs::File::create("/dev/full").unwrap();
    let o = takeoff()
        .args(["fit", "/nonexistent.csv"])
        .stderr(full)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn sizes_beyond_the_machine_are_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    // "Before any work": the trial and the manifest named here do not
    // exist, so a command that read them before checking its sizes would
    // fail on the file ("cannot read"), not on the size. (No clock: the
    // order of the checks is what is tested.)
    let d = "never-read/trial.csv".to_string();
    for (args, needles) in [
        (
            vec!["fit", &d, "--bootstrap", "18446744073709551615"],
            vec!["--bootstrap 18446744073709551615", "memory", "GiB"],
        ),
        (
            vec!["fit", &d, "--population", "4000000000"],
            vec!["--population 4000000000", "memory", "GiB"],
        ),
        (
            vec!["fit", &d, "--population", "200000"],
            vec!["--population 200000: at most 100000"],
        ),
        (
            vec!["simulate", "--dt", "1e-12", "--out", "x.csv"],
            vec!["--dt 1e-12", "memory", "give --dt"],
        ),
        (
            vec!["fit", &d, "--generations", "0"],
            vec!["--generations 0: give at least 1"],
        ),
        (
            vec!["fit", &d, "--restarts", "18446744073709551615"],
            vec!["--restarts", "at most 1000"],
        ),
        (
            vec!["fit", &d, "--profile", "k", "--profile-points", "100000"],
            vec!["--profile-points 100000: at most 1000"],
        ),
        (
            vec![
                "batch",
                "never-read/m.csv",
                "--out",
                "f",
                "--jobs",
                "18446744073709551615",
            ],
            vec!["--jobs"],
        ),
    ] {
        let (c, _, err) = run(dir.path(), &args);
        assert_eq!(c, 2, "{args:?}: {err}");
        assert!(
            !err.contains("cannot read") && !err.contains("does not exist"),
            "{args:?} read its input before checking its sizes: {err}"
        );
        for n in needles {
            assert!(err.contains(n), "{args:?}: `{n}` not in {err}");
        }
    }
    assert!(!dir.path().join("x.csv").exists());
}

#[test]
fn a_report_of_absurd_values_finishes() {
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec!["fit".to_string(), demo(), "--out".into(), "fit.json".into()];
    args.extend(SMALL.iter().map(|s| s.to_string()));
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let (c, _, err) = run(dir.path(), &refs);
    assert_eq!(c, 0, "{err}");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("fit.json")).unwrap())
            .unwrap();
    v["parameters"]["k"]["value"] = 1e308.into();
    v["rmse_N"] = 1e308.into();
    v["parameters"]["touchdown_shift_s"]["value"] = (-1e300).into();
    std::fs::write(dir.path().join("k308.json"), v.to_string()).unwrap();
    let start = std::time::Instant::now();
    let (c, _, err) = run(dir.path(), &["report", "k308.json"]);
    assert!(start.elapsed().as_secs() < 60, "the report hung");
    no_panic(c, &err);
    assert!(c == 0 || !err.is_empty(), "exit {c} without a message");
}

/// A manifest of the squad's jump01 under `name`, in `dir`.
fn manifest(dir: &Path, rows: &[(&str, &str)]) {
    let mut m = String::from("trial,file,mass_kg,vx_m_s,vy_m_s,leg_length_m,angle_of_attack_deg\n");
    for (trial, file) in rows {
        m += &format!("{trial},{file},,,,,\n");
    }
    std::fs::write(dir.join("m.csv"), m).unwrap();
}

fn copy_jump(dir: &Path, j: &str) {
    for ext in ["csv", "json"] {
        std::fs::copy(
            fixture(&format!("squad/{j}.{ext}")),
            dir.join(format!("{j}.{ext}")),
        )
        .unwrap();
    }
}

#[test]
fn trial_names_that_are_not_plain_file_names_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    copy_jump(dir.path(), "jump01");
    let victim = dir.path().join("victim.json");
    std::fs::write(&victim, "precious").unwrap();
    let escaped = format!("{}/ESCAPED", dir.path().display());
    for name in [
        escaped.as_str(),
        "../UP",
        "../victim",
        ".",
        "..",
        "sub/x",
        "summary",
    ] {
        manifest(dir.path(), &[(name, "jump01.csv")]);
        for extra in [&[][..], &["--force"], &["--resume"]] {
            let mut args = vec!["batch", "m.csv", "--out", "fits"];
            args.extend_from_slice(&SMALL);
            args.extend_from_slice(extra);
            let (c, _, err) = run(dir.path(), &args);
            assert_eq!(c, 2, "{name}: {err}");
            assert!(
                err.contains("m.csv line 2") && err.contains("plain file name"),
                "{name}: {err}"
            );
        }
    }
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    assert!(!dir.path().join("ESCAPED.json").exists());
    assert!(!dir.path().join("fits").exists(), "nothing is written");
}

#[test]
fn a_file_that_is_no_trial_is_not_quoted() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("passwd.csv"),
        "root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1:daemon:/usr/sbin:/usr/sbin/nologin\n",
    )
    .unwrap();
    manifest(dir.path(), &[("jump01", "passwd.csv")]);
    let mut args = vec!["batch", "m.csv", "--out", "fits"];
    args.extend_from_slice(&SMALL);
    let (c, _, err) = run(dir.path(), &args);
    assert_eq!(c, 1, "{err}");
    let summary = std::fs::read_to_string(dir.path().join("fits/summary.csv")).unwrap();
    for text in [&err, &summary] {
        assert!(!text.contains("root:x"), "{text}");
        assert!(text.contains("does not look like a trial table"), "{text}");
    }
}

#[test]
fn demo_does_not_replace_an_earlier_demo_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("D");
    std::fs::create_dir(&out).unwrap();
    for name in ["fit.json", "index.html"] {
        std::fs::write(out.join(name), "earlier").unwrap();
        let (c, _, err) = run(dir.path(), &["demo", "--out", "D"]);
        assert_eq!(c, 2, "{err}");
        assert!(
            err.contains("already holds") && err.contains("--force"),
            "{err}"
        );
        assert_eq!(std::fs::read_to_string(out.join(name)).unwrap(), "earlier");
    }
    let (_, out_help, _) = run(dir.path(), &["demo", "--help"]);
    assert!(out_help.contains("--force"), "{out_help}");
}

#[test]
fn stale_temporaries_of_dead_writes_are_removed_by_the_next_run() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    let dead = out.join(".fit.json.999999999.0.tmp");
    let alive = out.join(format!(".fit.json.{}.0.tmp", std::process::id()));
    let unrelated = out.join(".notes.tmp");
    for p in [&dead, &alive, &unrelated] {
        std::fs::write(p, "partial").unwrap();
    }
    let mut args = vec![
        "fit".to_string(),
        demo(),
        "--out".into(),
        "out/fit.json".into(),
    ];
    args.extend(SMALL.iter().map(|s| s.to_string()));
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let (c, _, err) = run(dir.path(), &refs);
    assert_eq!(c, 0, "{err}");
    assert!(!dead.exists(), "the dead write's temporary is left");
    assert!(alive.exists() && unrelated.exists());
}

#[test]
fn a_resumed_batch_refits_results_made_from_other_inputs_or_settings() {
    let dir = tempfile::tempdir().unwrap();
    copy_jump(dir.path(), "jump01");
    copy_jump(dir.path(), "jump02");
    manifest(
        dir.path(),
        &[("jump01", "jump01.csv"), ("jump02", "jump02.csv")],
    );
    let batch = |extra: &[&str]| {
        let mut args = vec!["batch", "m.csv", "--out", "fits", "--jobs", "1"];
        // SMALL without its --model when the case gives one.
        let skip = if extra.contains(&"--model") { 2 } else { 0 };
        args.extend_from_slice(&SMALL[skip..]);
        args.extend_from_slice(extra);
        run(dir.path(), &args)
    };
    let (c, _, err) = batch(&[]);
    assert_eq!(c, batch_exit(&dir.path().join("fits")), "{err}");
    let v: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("fits/jump01.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(v["provenance"]["key"].as_str().unwrap().len(), 64);
    // Unchanged: both kept.
    let (c, out, err) = batch(&["--resume"]);
    assert_eq!(c, batch_exit(&dir.path().join("fits")), "{err}");
    assert!(out.contains("2 kept from an earlier run"), "{out}");
    // A corrected sidecar: that jump is refitted, and the line says why.
    let sidecar = dir.path().join("jump01.json");
    let text = std::fs::read_to_string(&sidecar).unwrap();
    let mut meta: serde_json::Value = serde_json::from_str(&text).unwrap();
    meta["mass_kg"] = (meta["mass_kg"].as_f64().unwrap() + 1.0).into();
    std::fs::write(&sidecar, meta.to_string()).unwrap();
    let (c, out, err) = batch(&["--resume"]);
    assert_eq!(c, batch_exit(&dir.path().join("fits")), "{err}");
    assert!(out.contains("1 kept from an earlier run"), "{out}");
    assert!(
        err.contains("jump01: refitted: the earlier result was made with another sidecar"),
        "{err}"
    );
    // Another seed, another model: every jump refitted.
    for (extra, part) in [
        (&["--seed", "7"][..], "settings"),
        (&["--model", "two-mass"][..], "model"),
    ] {
        let mut args = vec!["--resume"];
        args.extend_from_slice(extra);
        let (c, out, err) = batch(&args);
        assert_eq!(c, batch_exit(&dir.path().join("fits")), "{err}");
        assert!(
            !out.contains("kept from an earlier run"),
            "{extra:?}: {out}"
        );
        assert!(err.contains(part), "{extra:?}: {err}");
    }
    // A changed manifest mass.
    std::fs::write(
        dir.path().join("m.csv"),
        "trial,file,mass_kg,vx_m_s,vy_m_s,leg_length_m,angle_of_attack_deg\njump01,jump01.csv,70,,,,\njump02,jump02.csv,,,,,\n",
    )
    .unwrap();
    let (_, _, err) = batch(&["--resume", "--model", "two-mass"]);
    assert!(
        err.contains("jump01: refitted") && err.contains("manifest row"),
        "{err}"
    );
    assert!(!err.contains("jump02: refitted"), "{err}");
}

#[test]
fn table1_refuses_fits_of_different_models() {
    let dir = tempfile::tempdir().unwrap();
    let fits = dir.path().join("fits");
    std::fs::create_dir(&fits).unwrap();
    for (model, name) in [("spring-mass", "a.json"), ("two-mass", "b.json")] {
        let mut args = vec![
            "fit".to_string(),
            demo(),
            "--out".into(),
            format!("fits/{name}"),
        ];
        args.extend(SMALL.iter().map(|s| s.to_string()));
        args[5] = model.into();
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let (c, _, err) = run(dir.path(), &refs);
        assert_eq!(c, fit_exit(&fit_file(&fits.join(name))), "{err}");
    }
    let (c, _, err) = run(dir.path(), &["table1", "fits"]);
    assert_eq!(c, 2, "{err}");
    assert!(
        err.contains("2 models") && err.contains("spring-mass: 1") && err.contains("two-mass: 1"),
        "{err}"
    );
}

#[test]
fn messages_say_why_once_with_the_fix() {
    let dir = tempfile::tempdir().unwrap();
    // Not "X because: X".
    let (c, _, err) = run(dir.path(), &["fit", "/nonexistent.csv"]);
    assert_eq!(c, 2);
    assert_eq!(err.matches("No such file or directory").count(), 1, "{err}");
    // A dimensionless value out of range.
    let (c, _, err) = run(dir.path(), &["simulate", "--set", "mu=-1"]);
    assert_eq!(c, 2);
    assert!(err.contains("mu = -1 is outside"), "{err}");
    // --travel -y as the help writes it is accepted; --plate on a CSV is not.
    let d = demo();
    let mut args = vec!["fit", &d, "--travel", "-y"];
    args.extend_from_slice(&SMALL);
    let (c, _, err) = run(dir.path(), &args);
    assert_eq!(c, 0, "{err}");
    let mut args = vec!["fit", &d, "--plate", "3"];
    args.extend_from_slice(&SMALL);
    let (c, _, err) = run(dir.path(), &args);
    assert_eq!(c, 2, "{err}");
    assert!(
        err.contains("--plate 3") && err.contains("one plate"),
        "{err}"
    );
    // A folder that cannot be created: exit 1, the fix, and the result kept.
    std::fs::write(dir.path().join("afile"), "").unwrap();
    let mut args = vec!["fit", &d, "--out", "afile/fit.json"];
    args.extend_from_slice(&SMALL);
    let (c, _, err) = run(dir.path(), &args);
    assert_eq!(c, 1, "{err}");
    assert!(
        err.contains("cannot create the folder afile")
            && err.contains("remove or rename it")
            && err.contains("was written to"),
        "{err}"
    );
    assert_eq!(err.matches("File exists").count(), 1, "{err}");
    let kept = err
        .split("was written to ")
        .nth(1)
        .and_then(|s| s.split(" instead").next())
        .unwrap();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(kept).unwrap()).unwrap();
    assert!(v["parameters"]["k"].is_object());
    let _ = std::fs::remove_file(kept);
}

#[test]
fn a_cost_that_is_not_finite_is_never_converged_and_says_why() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(fixture("trials/demo.csv")).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let col = lines[0].split(',').position(|c| c == "fy_N").unwrap();
    // The sample of the largest force becomes 1e308.
    let peak = (1..lines.len())
        .max_by(|&a, &b| {
            let f = |i: usize| {
                lines[i]
                    .split(',')
                    .nth(col)
                    .unwrap()
                    .parse::<f64>()
                    .unwrap()
            };
            f(a).total_cmp(&f(b))
        })
        .unwrap();
    let mut cells: Vec<String> = lines[peak].split(',').map(str::to_string).collect();
    cells[col] = "1e308".into();
    lines[peak] = cells.join(",");
    std::fs::write(dir.path().join("huge.csv"), lines.join("\n") + "\n").unwrap();
    std::fs::copy(fixture("trials/demo.json"), dir.path().join("huge.json")).unwrap();
    let mut args = vec!["fit", "huge.csv", "--json", "--report", "R"];
    args.extend_from_slice(&SMALL);
    let start = std::time::Instant::now();
    let (c, out, err) = run(dir.path(), &args);
    assert!(start.elapsed().as_secs() < 60, "fit --report hung");
    no_panic(c, &err);
    assert_ne!(c, 0, "{out}");
    assert!(!err.trim().is_empty(), "exit {c} with an empty stderr");
    assert!(!err.contains("000000000000000000"), "{err}");
    if let Ok(v) = serde_json::from_str::<serde_json::Value>(&out) {
        // The reader let the cell through: the fit must not call itself done.
        assert_eq!(v["converged"], false, "{out}");
        assert!(!v["termination"].as_str().unwrap().starts_with("converged"));
    }
}

#[test]
fn a_resumed_batch_refits_when_a_discovered_effect_file_changes() {
    // The effect file decides the fit as much as the trial does: --resume
    // compares its contents, not its name.
    let dir = tempfile::tempdir().unwrap();
    copy_jump(dir.path(), "jump01");
    manifest(dir.path(), &[("jump01", "jump01.csv")]);
    let effect = dir.path().join("push.json");
    let spec = |centre: f64| {
        format!(
            "{{\"variable\": \"time\", \"shape\": {{\"kind\": \"bump\", \"centre\": {centre}, \"width\": 0.02}}, \"amplitude\": 400.0, \"amplitude_limit\": 4000.0}}"
        )
    };
    std::fs::write(&effect, spec(0.08)).unwrap();
    let effects = format!("leg-spring,discovered:{}", effect.display());
    let batch = |resume: bool| {
        let mut args = vec![
            "batch",
            "m.csv",
            "--out",
            "fits",
            "--jobs",
            "1",
            "--effects",
            &effects,
            "--bootstrap",
            "0",
            "--population",
            "20",
            "--generations",
            "5",
        ];
        if resume {
            args.push("--resume");
        }
        run(dir.path(), &args)
    };
    let (c, _, err) = batch(false);
    assert_eq!(c, batch_exit(&dir.path().join("fits")), "{err}");
    let (_, out, err) = batch(true);
    assert!(out.contains("1 kept from an earlier run"), "{out}\n{err}");
    // The same name, another bump: refitted, and the line says why.
    std::fs::write(&effect, spec(0.05)).unwrap();
    let (_, out, err) = batch(true);
    assert!(!out.contains("kept from an earlier run"), "{out}");
    assert!(
        err.contains("jump01: refitted: the earlier result was made with another effect file"),
        "{err}"
    );
}
