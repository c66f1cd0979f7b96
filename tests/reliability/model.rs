//! The model's edge cases through the binary (issue 15): what `takeoff
//! simulate` says of a body falling through the ground, a steep leg's short
//! stance, a non-integer coupling exponent, and the end of a two-mass stance.
//! The numbers come from the model crate's tests
//! (`crates/takeoff-model/tests/edge_cases.rs`, `polar_reference.rs`): the
//! polar equations of motion and references at rtol 1e-13.

use super::common::*;

/// `takeoff simulate` with `args` and `--json`: (exit code, the summary).
fn simulate(dir: &std::path::Path, args: &[&str]) -> (i32, serde_json::Value) {
    let mut all = vec!["simulate"];
    all.extend_from_slice(args);
    all.push("--json");
    let (c, out, err) = run(dir, &all);
    assert!(!err.contains("panicked"), "{err}");
    let v = serde_json::from_str(&out).unwrap_or_else(|e| panic!("not JSON ({e}): {out}\n{err}"));
    (c, v)
}

/// The collapsing body: soft, slow, falling, flat, heavy.
const FALLING: [&str; 10] = [
    "--set",
    "k=1000",
    "--set",
    "vx_m_s=3",
    "--set",
    "vy_m_s=-1",
    "--set",
    "angle_of_attack_deg=50",
    "--set",
    "mass_kg=90",
];

#[test]
fn a_body_falling_through_the_ground_is_a_collapse_not_a_take_off() {
    // Before issue 15: "took-off" at 431.5 ms, exit 0, leg angle −180°,
    // c.g. height −4e-14 m (two-mass: 843 ms, −0.011 m). Now the body on
    // the ground is a collapse, exit 1, with either model.
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec!["--model", "spring-mass-lengthening"];
    args.extend_from_slice(&FALLING);
    let (c, v) = simulate(dir.path(), &args);
    assert_eq!(c, 1, "{v}");
    assert_eq!(v["outcome"]["kind"], "collapsed");
    assert_eq!(
        v["outcome"]["reason"],
        "the body mass reached the ground: the leg collapsed"
    );
    assert_eq!(v["took_off"], false);
    assert!(v["x_jump_m"].is_null());
    // Two-mass: under the paper's criterion the body reaches the ground; under
    // the default, the ground-force criterion, the swing mass's rebound lets
    // the ground go at 25.9 ms while the leg is still compressed, which is no
    // take-off either (crates/takeoff-model/tests/edge_cases.rs).
    for (criterion, reason) in [
        ("leg-force", "the body mass reached the ground: the leg collapsed"),
        (
            "ground-force",
            "the ground force returned to zero while the leg was still being compressed: the swing mass lifted the foot before take-off",
        ),
    ] {
        let mut args = vec!["--model", "two-mass", "--take-off", criterion];
        args.extend_from_slice(&FALLING);
        let (c, v) = simulate(dir.path(), &args);
        assert_eq!(c, 1, "{criterion}: {v}");
        assert_eq!(v["outcome"]["kind"], "collapsed", "{criterion}");
        assert_eq!(v["outcome"]["reason"], reason, "{criterion}");
        assert_eq!(v["took_off"], false, "{criterion}");
    }
}

#[test]
fn a_steep_legs_short_stance_takes_off() {
    // Source: the polar spring–mass equations at rtol 1e-13: take-off at
    // 6.125192645 ms for α0 = 89° (the independent value 6.125 ms);
    // before issue 15, "never-loaded" at 10 ms.
    let dir = tempfile::tempdir().unwrap();
    let (c, v) = simulate(
        dir.path(),
        &["--model", "spring-mass", "--set", "angle_of_attack_deg=89"],
    );
    assert_eq!(c, 0, "{v}");
    assert_eq!(v["outcome"]["kind"], "took-off");
    let t = v["contact_time_s"].as_f64().unwrap();
    assert!((t - 6.125_192_645e-3).abs() < 1e-8, "{t}");
}

#[test]
fn a_non_integer_coupling_exponent_keeps_the_grf_within_1e6_of_its_peak() {
    // Source: the same model at rtol 1e-13, atol 1e-15 (two-mass, paper
    // means, k = 15 kN/m, ν = 2.25): Fy 11112.8175 N at 5 ms, 2839.6919 N at
    // 10 ms, 1891.0866 N at 11 ms, peak |GRF| 12161.49 N. Before issue 15
    // the default missed by up to 9.7e-6 of the peak (0.12 N).
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("nu.csv");
    let (c, out, err) = run(
        dir.path(),
        &[
            "simulate",
            "--model",
            "two-mass",
            "--set",
            "k=15000",
            "--set",
            "nu=2.25",
            "--out",
            csv.to_str().unwrap(),
            "--dt",
            "0.001",
        ],
    );
    assert_eq!(c, 0, "{out}\n{err}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut rows = text.lines();
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "fy_N").unwrap();
    let fy: Vec<f64> = rows
        .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
        .collect();
    let bound = 1e-6 * 12_161.49;
    for (i, reference) in [(5, 11_112.817_5), (10, 2_839.691_9), (11, 1_891.086_6)] {
        // (The CSV rounds to 0.1 mN.)
        assert!(
            (fy[i] - reference).abs() < bound + 1e-4,
            "{i} ms: {} vs {reference}",
            fy[i]
        );
    }
}

#[test]
fn the_take_off_criterion_is_the_ground_force_unless_the_papers_is_asked_for() {
    // Source: docs/physics.md §2.6. With a swing mass the ground lets go
    // after the leg force has returned to zero (the coupling still presses):
    // 1.46 ms later at simulate's defaults, and 1.7 mm shorter (the leg in
    // tension for the last part). Without one the two are the same instant.
    let dir = tempfile::tempdir().unwrap();
    let (c, ground) = simulate(dir.path(), &["--model", "two-mass"]);
    assert_eq!(c, 0, "{ground}");
    let (c, paper) = simulate(
        dir.path(),
        &["--model", "two-mass", "--take-off", "leg-force"],
    );
    assert_eq!(c, 0, "{paper}");
    assert_eq!(ground["take_off"], "ground-force");
    assert_eq!(paper["take_off"], "leg-force");
    let t = |v: &serde_json::Value| v["contact_time_s"].as_f64().unwrap();
    let x = |v: &serde_json::Value| v["x_jump_m"].as_f64().unwrap();
    let dt = t(&ground) - t(&paper);
    assert!((dt - 1.46e-3).abs() < 0.02e-3, "{dt}");
    let dx = x(&ground) - x(&paper);
    assert!((dx + 1.67e-3).abs() < 0.1e-3, "{dx}");
    let (_, a) = simulate(dir.path(), &["--model", "spring-mass"]);
    let (_, b) = simulate(
        dir.path(),
        &["--model", "spring-mass", "--take-off", "leg-force"],
    );
    assert_eq!(t(&a), t(&b));
    assert_eq!(x(&a), x(&b));
}
