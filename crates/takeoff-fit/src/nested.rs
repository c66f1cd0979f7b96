//! Nested never worse: a model that extends another is fitted also from the
//! smaller model's optimum, with the new parameters at their neutral values
//! (the values at which their effects have no influence,
//! [`takeoff_model::ParamSpec::neutral`]; the default where an effect
//! declares none), and keeps the better result.
//!
//! * [`fit_extending`]: one [`fit()`] of the larger problem whose
//!   [`FitOptions::warm_starts`] hold each parent's optimum extended by
//!   neutral values (and any further starts, the diagnosis screen's optimum);
//!   then the guarantee in code: if the fit ended above its parent's cost
//!   (possible only through the refinement's evaluation budget, or a new
//!   parameter held on a bound), the refinement from the parent's optimum
//!   itself is kept when it is lower, and a note says so.
//! * [`fit_nested`]: a model that contains smaller presets (a user's
//!   `--effects` superset, `two-mass`, `two-mass+cop-shift`) is fitted
//!   through the chain of the presets it contains, each warm-starting the
//!   next: spring-mass → spring-mass-lengthening → two-mass → the model.
//!
//! The ladder's rungs, every diagnosis refit (an effect or the touch-down
//! state) and the paper's ladder go through [`fit_extending`]
//! (docs/diagnosis.md, "Nested never worse").

use crate::fit::{fit, refine_from, FitOptions, FitOutcome, FitProgress};
use crate::problem::{FitProblem, TOUCHDOWN_SHIFT};
use takeoff_model::{Model, PRESETS};

/// Share of a new parameter's search range that a warm start keeps it off
/// a bound: the bound transform of the refinement (`lm.rs`, s = lo + (hi −
/// lo)(1 + sin z)/2) has a vanishing derivative on a bound, so a parameter
/// started exactly there (a neutral value of 0 = the lower bound: the leg
/// damping's b, the CoP shift, the stiffening k2; the swing mass's μ at its
/// bound 1e-9) could never leave it. 1e-3 of the range moves a cost by far
/// less than the refinement then gains (b = 3 N s/m, a CoP shift of 0.2 mm,
/// μ = 0.001).
pub const OFF_BOUND_SHARE: f64 = 1e-3;

/// A smaller model's optimum that a larger fit starts from.
#[derive(Debug, Clone)]
pub struct Parent<'a> {
    /// The smaller model (the same model when only more parameters are freed).
    pub model: &'a Model,
    /// Its optimum: the model's parameters, then the touch-down shift
    /// ([`crate::FitResult::values`]).
    pub values: &'a [f64],
    /// Its cost: the sum of squared weighted residuals on the same
    /// measurement ([`crate::FitArtefacts::cost`]).
    pub cost: f64,
}

/// A fit that extends a parent, and what the guarantee had to do.
#[derive(Debug)]
pub struct Extended {
    /// The fit kept.
    pub outcome: FitOutcome,
    /// Set when the fit ended above the parent's cost and the refinement
    /// from the parent's optimum was kept instead: says so, with the costs.
    pub note: Option<String>,
}

/// The parent's optimum as a full parameter vector of `full`'s model (new
/// parameters at their neutral values), and the same with every new free
/// parameter that lies on a bound moved [`OFF_BOUND_SHARE`] inside.
fn starts_from(full: &FitProblem, parent: &Parent) -> Option<(Vec<f64>, Vec<f64>)> {
    let model = full.model();
    let mut exact = model.nested_start(parent.model, parent.values)?;
    if exact.len() == model.len() {
        exact.push(TOUCHDOWN_SHIFT.default);
    }
    // Fixed parameters the parent does not have take the problem's values
    // (a `--set` of a new effect's parameter), not the neutral ones.
    let specs = model.params();
    let free = full.free();
    for (i, s) in specs.iter().enumerate() {
        if parent.model.index_of(s.name).is_err() && !free.contains(&i) {
            exact[i] = full.base()[i];
        }
    }
    let mut inside = exact.clone();
    let search = full.search_from_params(&exact);
    let mut moved = false;
    for (j, &i) in free.iter().enumerate() {
        let is_new = i < specs.len() && parent.model.index_of(specs[i].name).is_err();
        if !is_new {
            continue;
        }
        let (lo, hi) = full.search_range(j);
        let u = (search[j] - lo) / (hi - lo);
        if !(OFF_BOUND_SHARE..=1.0 - OFF_BOUND_SHARE).contains(&u) {
            let s = lo + u.clamp(OFF_BOUND_SHARE, 1.0 - OFF_BOUND_SHARE) * (hi - lo);
            let mut probe = full.search_from_params(&inside);
            probe[j] = s;
            inside[i] = full.params_from_search(&probe)[i];
            moved = true;
        }
    }
    if !moved {
        inside.clone_from(&exact);
    }
    Some((exact, inside))
}

/// Fits `full` (a model that extends each parent's, or frees more of the
/// same model) by one [`fit()`] whose warm starts are every parent's
/// optimum extended by neutral values, then `extra` (full parameter
/// vectors: the diagnosis screen's optimum). If the best cost is above the
/// lowest parent's, the refinement from that parent's optimum itself (no
/// parameter moved off a bound) is kept when it is lower, and
/// [`Extended::note`] says so.
///
/// With `global` false the GA is skipped: only the warm starts are refined
/// (each by Levenberg–Marquardt) and the best kept.
pub fn fit_extending(
    full: &FitProblem,
    parents: &[Parent],
    extra: &[Vec<f64>],
    opts: &FitOptions,
    global: bool,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> Extended {
    let mut exact_starts = Vec::new();
    let mut warm = Vec::new();
    for p in parents {
        if let Some((exact, inside)) = starts_from(full, p) {
            warm.push(inside);
            exact_starts.push((exact, p.cost));
        }
    }
    warm.extend(extra.iter().cloned());
    let outcome = if global {
        let mut fo = opts.clone();
        fo.warm_starts.extend(warm);
        fit(full, &fo, progress)
    } else {
        let mut best: Option<FitOutcome> = None;
        for w in &warm {
            let r = refine_from(full, w, opts, progress);
            if best
                .as_ref()
                .is_none_or(|b| r.artefacts.cost() < b.artefacts.cost())
            {
                best = Some(r);
            }
        }
        match best {
            Some(b) => b,
            None => fit(full, opts, progress),
        }
    };
    guarantee(full, outcome, &exact_starts, opts, progress)
}

/// The guarantee in code: `outcome` above the lowest parent cost falls back
/// to the refinement from that parent's exact optimum, when lower.
fn guarantee(
    full: &FitProblem,
    outcome: FitOutcome,
    exact_starts: &[(Vec<f64>, f64)],
    opts: &FitOptions,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> Extended {
    let Some((exact, parent_cost)) = exact_starts
        .iter()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .cloned()
    else {
        return Extended {
            outcome,
            note: None,
        };
    };
    let cost = outcome.artefacts.cost();
    if cost <= parent_cost {
        return Extended {
            outcome,
            note: None,
        };
    }
    let fallback = refine_from(full, &exact, opts, progress);
    let fb = fallback.artefacts.cost();
    if fb < cost {
        let note = format!(
            "the fit of {} ended above its parent's cost ({cost:.6e} > {parent_cost:.6e}): the refinement from the parent's optimum ({fb:.6e}) is kept",
            full.model().name()
        );
        Extended {
            outcome: fallback,
            note: Some(note),
        }
    } else {
        Extended {
            outcome,
            note: None,
        }
    }
}

/// The presets `model` contains other than itself, smallest first: the
/// chain a nested fit walks (spring-mass, spring-mass-lengthening, two-mass).
pub fn preset_chain(model: &Model) -> Vec<Model> {
    PRESETS
        .iter()
        .filter_map(|(name, _)| Model::preset(name).ok())
        .filter(|p| model.contains(p) && p.effect_names().len() < model.effect_names().len())
        .collect()
}

/// Fits `problem` through the chain of the presets its model contains
/// ([`preset_chain`]): the smallest fitted by [`fit()`], each next one by
/// [`fit_extending`] from the previous optimum, and `problem` itself last.
/// Each link frees the problem's free parameters that its model has (the
/// touch-down shift too, when free) and holds the others at the problem's
/// values. Without a smaller preset (spring-mass, a user effect's model
/// without the leg spring) it is [`fit()`].
///
/// The guarantee: the cost is at most the lowest cost of every link, so at
/// most the cost of each preset the model contains, as fitted on this chain
/// (not as a fit of that preset alone with other seeds or starts would end).
pub fn fit_nested(
    problem: &FitProblem,
    opts: &FitOptions,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> Extended {
    let chain = preset_chain(problem.model());
    if chain.is_empty() {
        return Extended {
            outcome: fit(problem, opts, progress),
            note: None,
        };
    }
    let mut notes = Vec::new();
    let mut previous: Option<(Model, FitOutcome)> = None;
    for link in chain {
        let Some(p) = link_problem(problem, &link) else {
            continue;
        };
        let out = match &previous {
            None => fit(&p, opts, progress),
            Some((m, o)) => {
                let parent = Parent {
                    model: m,
                    values: o.artefacts.params(),
                    cost: o.artefacts.cost(),
                };
                let e = fit_extending(&p, &[parent], &[], opts, true, progress);
                notes.extend(e.note);
                e.outcome
            }
        };
        previous = Some((link, out));
    }
    let Some((m, o)) = previous else {
        return Extended {
            outcome: fit(problem, opts, progress),
            note: None,
        };
    };
    let parent = Parent {
        model: &m,
        values: o.artefacts.params(),
        cost: o.artefacts.cost(),
    };
    let mut e = fit_extending(problem, &[parent], &[], opts, true, progress);
    notes.extend(e.note.take());
    e.note = (!notes.is_empty()).then(|| notes.join("; "));
    e
}

/// The problem of the smaller model `link` on `problem`'s measurement: the
/// values of `problem`'s start by name, its free parameters that `link` has.
fn link_problem(problem: &FitProblem, link: &Model) -> Option<FitProblem> {
    let model = problem.model();
    let base = problem.base();
    let mut start: Vec<f64> = link
        .params()
        .iter()
        .map(|s| model.index_of(s.name).map(|i| base[i]))
        .collect::<Result<_, _>>()
        .ok()?;
    start.push(base[model.len()]);
    let specs = model.params();
    let free: Vec<&str> = problem
        .free()
        .iter()
        .map(|&i| specs.get(i).map_or(TOUCHDOWN_SHIFT.name, |s| s.name))
        .filter(|n| *n == TOUCHDOWN_SHIFT.name || link.index_of(n).is_ok())
        .collect();
    problem.with_model(link.clone(), start, &free).ok()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ga::GaSettings;
    use crate::problem::ProblemSettings;
    use crate::synth::{record, Recording};

    /// A two-mass trial at the defaults (Table 1's means), and the problem
    /// of `model` on it with every effect parameter free.
    fn problem(model: &Model) -> (FitProblem, Vec<f64>) {
        let truth_model = Model::preset("two-mass").unwrap();
        let truth = truth_model.defaults();
        let trial = record(&truth_model, &truth, &Recording::new(3)).unwrap();
        let meas = trial.measurement(75.0, "nested test");
        let free: Vec<&str> = model.params()[takeoff_model::TOUCHDOWN_LEN..]
            .iter()
            .map(|s| s.name)
            .collect();
        let base = model
            .nested_start(&truth_model, &truth)
            .unwrap_or(model.defaults());
        let p =
            FitProblem::new(model.clone(), base, &free, meas, ProblemSettings::DEFAULT).unwrap();
        (p, truth)
    }

    /// A search that cannot find much: 4 individuals, 1 generation, one
    /// refinement of 2 × (n + 1) evaluations.
    fn poor() -> FitOptions {
        let mut o = FitOptions::new(5);
        o.ga = GaSettings {
            population: 4,
            generations: 1,
            stall_generations: 1,
            ..GaSettings::DEFAULT
        };
        o.lm_starts = 1;
        o.lm_patience = 2;
        o.bootstrap = 0;
        o
    }

    #[test]
    fn a_warm_start_from_the_parent_keeps_a_poor_search_at_the_parents_cost() {
        // The parent: the two-mass model at its truth (cost = the noise's).
        // The same model with a poor search from scratch ends far above it;
        // with the parent's optimum as a warm start, never above it.
        let tm = Model::preset("two-mass").unwrap();
        let (p, truth) = problem(&tm);
        let mut values = truth.clone();
        values.push(0.0);
        let parent_cost = p.evaluate(&values).cost();
        let alone = fit(&p, &poor(), &|_| {});
        assert!(
            alone.artefacts.cost() > 10.0 * parent_cost,
            "the poor search alone: {} vs {parent_cost}",
            alone.artefacts.cost()
        );
        let parent = Parent {
            model: &tm,
            values: &values,
            cost: parent_cost,
        };
        let e = fit_extending(
            &p,
            std::slice::from_ref(&parent),
            &[],
            &poor(),
            true,
            &|_| {},
        );
        assert!(e.outcome.artefacts.cost() <= parent_cost, "{e:?}");
        // Without the GA, the warm start alone.
        let e = fit_extending(&p, &[parent], &[], &poor(), false, &|_| {});
        assert!(e.outcome.artefacts.cost() <= parent_cost);
        // Without the GA and without a parent, the better of two starts'
        // refinements, in either order: the truth's, not the poor search's.
        let far = alone.artefacts.params().to_vec();
        for extra in [[far.clone(), values.clone()], [values.clone(), far]] {
            let e = fit_extending(&p, &[], &extra, &poor(), false, &|_| {});
            let cost = e.outcome.artefacts.cost();
            assert!(cost <= parent_cost, "{cost} vs {parent_cost}");
        }
    }

    #[test]
    fn a_fit_above_its_parent_falls_back_to_the_parents_optimum_and_says_so() {
        let tm = Model::preset("two-mass").unwrap();
        let (p, truth) = problem(&tm);
        let mut values = truth.clone();
        values.push(0.0);
        let parent_cost = p.evaluate(&values).cost();
        let worse = fit(&p, &poor(), &|_| {});
        let e = guarantee(&p, worse, &[(values, parent_cost)], &poor(), &|_| {});
        assert!(e.outcome.artefacts.cost() <= parent_cost);
        let note = e.note.expect("the fallback is noted");
        assert!(note.contains("above its parent's cost"), "{note}");
    }

    #[test]
    fn the_parents_optimum_extended_by_neutral_values_costs_what_the_parent_did() {
        // Source: ParamSpec::neutral, the value at which an effect has no
        // influence: the spring-mass-lengthening optimum in the two-mass
        // model, with μ at its bound 1e-9 (the neutral 0 lies below it),
        // simulates the same stance to 1e-6 of the cost. The start moved off
        // the bounds has μ = 1e-3 of its range inside.
        let sml = Model::preset("spring-mass-lengthening").unwrap();
        let tm = Model::preset("two-mass").unwrap();
        let (ps, _) = problem(&sml);
        let (pt, _) = problem(&tm);
        let r = fit(
            &ps,
            &FitOptions {
                bootstrap: 0,
                ..FitOptions::new(1)
            },
            &|_| {},
        );
        let parent = Parent {
            model: &sml,
            values: r.artefacts.params(),
            cost: r.artefacts.cost(),
        };
        let (exact, inside) = starts_from(&pt, &parent).unwrap();
        let ce = pt.evaluate(&exact).cost();
        assert!(
            (ce - parent.cost).abs() <= 1e-6 * parent.cost,
            "{ce} vs {}",
            parent.cost
        );
        let mu = tm.index_of("mu").unwrap();
        assert_eq!(exact[mu], 1e-9);
        assert!((inside[mu] - 1e-3).abs() < 1e-6, "{}", inside[mu]);
        // A fit through the chain is never above the chain's smaller models.
        let e = fit_nested(
            &pt,
            &FitOptions {
                bootstrap: 0,
                ..FitOptions::new(1)
            },
            &|_| {},
        );
        assert!(e.outcome.artefacts.cost() <= parent.cost);
        assert_eq!(
            preset_chain(&tm)
                .iter()
                .map(|m| m.name().to_string())
                .collect::<Vec<_>>(),
            ["spring-mass", "spring-mass-lengthening"]
        );
    }

    #[test]
    fn only_a_new_parameter_on_a_bound_is_moved_off_it_the_others_start_where_they_are() {
        // Source: by hand from the swing mass's declarations: started from
        // spring-mass-lengthening's defaults, the two-mass model's new
        // parameters are c = 0 (its lower bound; range 0–2e8, so moved to
        // 1e-3 of it: 2e5), μ = 1e-9 (its lower bound; moved to ≈ 1e-3) and,
        // well inside their ranges, λ = 0.252 (0.224 of 0.05–0.95), log10 d
        // = 7.45 (0.49 of 5–10), ν = 3 (0.4 of 1–6), v2 = 5.31 (0.354 of
        // 0–15): those start where they are.
        let sml = Model::preset("spring-mass-lengthening").unwrap();
        let tm = Model::preset("two-mass").unwrap();
        let (pt, _) = problem(&tm);
        let mut values = sml.defaults();
        values.push(0.0);
        let parent = Parent {
            model: &sml,
            values: &values,
            cost: 1.0,
        };
        let (exact, inside) = starts_from(&pt, &parent).unwrap();
        let at = |v: &[f64], name: &str| v[tm.index_of(name).unwrap()];
        assert_eq!(at(&exact, "c"), 0.0);
        assert!(
            (at(&inside, "c") - 2e5).abs() < 1e-6,
            "{}",
            at(&inside, "c")
        );
        assert_eq!(at(&exact, "mu"), 1e-9);
        assert!(
            (at(&inside, "mu") - 1e-3).abs() < 1e-6,
            "{}",
            at(&inside, "mu")
        );
        for (name, value) in [
            ("lambda", 0.252),
            ("d", 10f64.powf(7.45)),
            ("nu", 3.0),
            ("v2", 5.31),
        ] {
            assert!((at(&exact, name) / value - 1.0).abs() < 1e-12, "{name}");
            assert_eq!(at(&inside, name), at(&exact, name), "{name}");
        }
    }
}
