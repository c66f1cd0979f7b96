//! The ladder at the library's level, on the shipped hidden-effect
//! fixtures: from the spring–mass model it adds the effect the record holds
//! and then stops, and the paper's ladder (spring–mass → lengthening →
//! two-mass) never ends a rung above the one before. Each ladder is pinned
//! whole to its golden copy (`tests/golden/ladder-*.json`; regression values,
//! see `crates/testing/golden.rs`), so that the rungs' numbers and words are
//! held in this crate's own suite, which its mutation runs use.

#[path = "fixture/mod.rs"]
mod fixture;
#[path = "../../testing/golden.rs"]
mod golden;

use takeoff_fit::diagnose::{candidates_for, DiagnoseOptions};
use takeoff_fit::ladder::{ladder, paper_ladder};
use takeoff_model::{Model, Registry};

/// The problem of `fixtures/hidden/NAME.csv` with `start`'s parameters free.
fn problem(name: &str, start: &str) -> takeoff_fit::FitProblem {
    let path = fixture::root().join(format!("fixtures/hidden/{name}.csv"));
    fixture::problem_of(&path, Model::preset(start).unwrap()).unwrap()
}

#[test]
fn a_ladder_from_the_spring_mass_adds_the_hidden_lengthening_and_stops() {
    // Source: fixtures/hidden/leg-lengthening.truth.json: a lengthening leg
    // and nothing else, so one rung is added and the last fits to the noise.
    let p = problem("leg-lengthening", "spring-mass");
    let opts = DiagnoseOptions::new(1);
    let cands = candidates_for(p.model(), &Registry::builtin());
    let rungs = ladder(&p, &cands, &opts.fit, &opts, 3, &|_| {}).unwrap();
    let added: Vec<Option<&str>> = rungs.iter().map(|r| r.added.as_deref()).collect();
    assert_eq!(added, [None, Some("leg-lengthening")]);
    assert!(rungs[1].rmse_n < 0.5 * rungs[0].rmse_n);
    assert!(rungs[1].bic < rungs[0].bic);
    assert!(
        rungs[1].verdict.starts_with("no effect is missing"),
        "{}",
        rungs[1].verdict
    );
    assert!(
        rungs[1].significant.is_empty(),
        "{:?}",
        rungs[1].significant
    );
    golden::pin("ladder-leg-lengthening", &rungs);
}

#[test]
fn the_papers_ladder_never_climbs_to_a_worse_fit() {
    // Source: nesting: each preset contains the one before, and each rung
    // is fitted also from the previous optimum, so its RMSE (the same data and
    // weights: the cost's root) is never above the previous rung's (fixtures/hidden/swing-mass: a two-mass record).
    let p = problem("swing-mass", "spring-mass");
    let opts = DiagnoseOptions::new(1);
    let touchdown = p.base()[..takeoff_model::TOUCHDOWN_LEN].to_vec();
    let rungs = paper_ladder(&p, &touchdown, &opts.fit, &opts, &|_| {}).unwrap();
    let models: Vec<&str> = rungs.iter().map(|r| r.model.as_str()).collect();
    assert_eq!(
        models,
        ["spring-mass", "spring-mass-lengthening", "two-mass"]
    );
    for w in rungs.windows(2) {
        assert!(
            w[1].rmse_n <= w[0].rmse_n * (1.0 + 1e-12),
            "{}: {} N above {} N",
            w[1].model,
            w[1].rmse_n,
            w[0].rmse_n
        );
    }
    assert!(
        rungs[2].verdict.starts_with("no effect is missing"),
        "{}",
        rungs[2].verdict
    );
    golden::pin("ladder-paper-swing-mass", &rungs);
}
