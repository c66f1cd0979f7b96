//! Profile likelihoods, the identifiability tool of Data2Dynamics and pyPESTO
//! (Raue et al. 2009, *Bioinformatics* 25:1923): one free parameter is fixed
//! on a grid that runs from the optimum to each of its bounds, the others are
//! re-optimised by Levenberg–Marquardt at each grid point, starting from the
//! neighbouring point's optimum (continuation), and the cost is recorded.
//!
//! The likelihood is Gaussian on the noise the residual holds, with the
//! residual's autocorrelation counted the way the diagnosis counts it: the
//! m compared samples carry the information of n_eff = Σ n(1 − ρ)/(1 + ρ)
//! independent ones over Fx and Fy (ρ the lag-1 autocorrelation of the
//! optimum's residual, capped at exp(−dt / 5 ms): [`crate::stats::effective_samples`]),
//! so −2 ln L = n_eff ln(SSR/m) + const and
//! Δ(−2 ln L) = n_eff ln(SSR(θ)/SSR̂). The 95% profile interval is where
//! Δ(−2 ln L) < χ²₁(0.95) = 3.84; a side whose grid reaches the bound
//! without crossing is open to that bound.

use crate::fit::FitArtefacts;
use crate::identifiability::fmt;
use crate::lm;
use crate::problem::FitProblem;
use crate::result::FitResult;
use crate::stats;
use serde::{Deserialize, Serialize};

/// χ²₁(0.95): the 95% threshold of Δ(−2 ln L) for one parameter.
pub const THRESHOLD_95: f64 = 3.841_458_820_694_124;

/// How a profile is computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileOptions {
    /// Grid points on each side of the optimum (the last one on the bound).
    pub points: usize,
    /// Levenberg–Marquardt evaluation budget per grid point, as a multiple
    /// of (free parameters + 1).
    pub patience: usize,
}

impl ProfileOptions {
    /// 8 points per side, patience 10: about 0.5 s per parameter of the
    /// two-mass model on a Fukuchi stance (docs/uncertainty.md).
    pub const DEFAULT: ProfileOptions = ProfileOptions {
        points: 8,
        patience: 10,
    };
}

/// The profile likelihood of one free parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Profile {
    /// Grid values in the declared unit, ascending, the optimum among them.
    pub values: Vec<f64>,
    /// The cost (sum of squared weighted residuals) re-optimised over the
    /// other free parameters at each value; `null` where every simulation failed.
    pub costs: Vec<Option<f64>>,
    /// Δ(−2 ln L) = n_eff ln(cost / lowest cost) at each value (the lowest
    /// cost: the fit's optimum's, or a lower one the profile found).
    pub delta: Vec<Option<f64>>,
    /// The threshold of Δ(−2 ln L): χ²₁(0.95) = 3.84.
    pub threshold: f64,
    /// The estimate (the optimum's value).
    pub optimum: f64,
    /// The effective samples the likelihood counts.
    pub effective_samples: f64,
    /// The 95% profile interval's lower end; `null`: open to the lower bound.
    pub lower: Option<f64>,
    /// Its upper end; `null`: open to the upper bound.
    pub upper: Option<f64>,
    /// n_eff ln(lowest cost / the fit's optimum's cost) when below −0.5: the
    /// profile found a better minimum than the fit did; else `null`.
    pub below_optimum: Option<f64>,
}

impl Profile {
    /// True when open to the lower bound.
    pub fn open_lower(&self) -> bool {
        self.lower.is_none()
    }
    /// True when open to the upper bound.
    pub fn open_upper(&self) -> bool {
        self.upper.is_none()
    }
    /// The interval when closed on both sides.
    pub fn interval(&self) -> Option<[f64; 2]> {
        Some([self.lower?, self.upper?])
    }
    /// "[a, b] unit", an open end written "open to the lower (upper) bound".
    pub fn interval_text(&self, unit: &str) -> String {
        let end = |v: Option<f64>, which: &str| {
            v.map(fmt)
                .unwrap_or_else(|| format!("open to the {which} bound"))
        };
        format!(
            "[{}, {}] {unit}",
            end(self.lower, "lower"),
            end(self.upper, "upper")
        )
    }
}

/// Profiles of a fit (`profiles` of a fit result): name → profile.
pub type Profiles = crate::identifiability::Named<Profile>;

/// Why a profile could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProfileError {
    /// The parameter is not free in this fit.
    #[error("--profile {name}: not a free parameter of this fit (free: {free}); free it with --free +{name} or profile one of those")]
    NotFree {
        /// The name asked for.
        name: String,
        /// The free parameters.
        free: String,
    },
}

/// Profiles `names` of the fit of `problem` (its result `result` and the
/// optimum's artefacts `art`), stores them in `result.profiles` and draws
/// the verdicts again with them. `progress(name, done, of)` after each grid point.
pub fn profile_into(
    problem: &FitProblem,
    result: &mut FitResult,
    art: &FitArtefacts,
    names: &[&str],
    opts: &ProfileOptions,
    progress: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<(), ProfileError> {
    for name in names {
        let p = profile(problem, result, art, name, opts, &|d, of| {
            progress(name, d, of)
        })?;
        result.profiles.set(name, p);
    }
    result.identifiability = crate::identifiability::of(result, problem.specs());
    Ok(())
}

/// The profile of free parameter `name` of the fit of `problem` (its result
/// `result`, the optimum's artefacts `art`). `progress(done, of)` after each grid point.
pub fn profile(
    problem: &FitProblem,
    result: &FitResult,
    art: &FitArtefacts,
    name: &str,
    opts: &ProfileOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Profile, ProfileError> {
    let specs = problem.free_specs();
    let names: Vec<&str> = specs.iter().map(|s| s.name).collect();
    let Some(j) = names.iter().position(|n| *n == name) else {
        return Err(ProfileError::NotFree {
            name: name.to_string(),
            free: names.join(", "),
        });
    };
    let spec = specs[j].clone();
    art.assert_fits(problem);
    let s_hat = art.search()[j];
    let cost_hat = art.cost().max(1e-300);
    let n_eff = effective_samples(problem, art.residuals());
    let (lo, hi) = problem.search_range(j);
    let range = hi - lo;
    // The first step: half the Jacobian standard error, else 1e-3 of the range.
    let se = result
        .parameters
        .get(name)
        .and_then(|p| p.stderr)
        .map(|e| match spec.scale {
            takeoff_model::Scale::Linear => e,
            takeoff_model::Scale::Log => {
                e / (result.parameters.value(name).unwrap_or(1.0) * std::f64::consts::LN_10)
            }
        })
        .filter(|e| e.is_finite() && *e > 0.0)
        .unwrap_or(2e-3 * range);
    let h0 = (0.5 * se).max(1e-4 * range);
    let others: Vec<&str> = names
        .iter()
        .enumerate()
        .filter(|&(i, _)| i != j)
        .map(|(_, n)| *n)
        .collect();
    let total = 2 * opts.points.max(1);
    let done = std::sync::atomic::AtomicUsize::new(0);
    let side = |dir: f64| -> Vec<(f64, Option<f64>)> {
        let dist = if dir < 0.0 { s_hat - lo } else { hi - s_hat };
        let n = opts.points.max(1);
        if dist <= 1e-9 * range {
            done.fetch_add(n, std::sync::atomic::Ordering::Relaxed);
            return Vec::new();
        }
        let h0 = h0.min(dist);
        let g = if n > 1 {
            (dist / h0).powf(1.0 / (n - 1) as f64)
        } else {
            1.0
        };
        let mut start: Vec<f64> = (0..names.len())
            .filter(|&i| i != j)
            .map(|i| art.search()[i])
            .collect();
        let mut out = Vec::new();
        for i in 0..n {
            let s = if i + 1 == n {
                s_hat + dir * dist
            } else {
                s_hat + dir * h0 * g.powi(i as i32)
            };
            let cost = cost_at(
                problem,
                art.params(),
                j,
                s,
                &others,
                &mut start,
                opts.patience,
            );
            out.push((s, cost));
            let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            progress(d, total);
            // Well past the threshold: the rest of this side says nothing more
            // (its points are counted done, and said so).
            if cost.is_some_and(|c| n_eff * (c.max(1e-300) / cost_hat).ln() > 4.0 * THRESHOLD_95) {
                let skipped = n - 1 - i;
                let d = done.fetch_add(skipped, std::sync::atomic::Ordering::Relaxed) + skipped;
                progress(d, total);
                break;
            }
        }
        out
    };
    let (down, up) = rayon::join(|| side(-1.0), || side(1.0));
    // Δ from the lowest cost seen: a grid point below the fit's optimum
    // (another basin, reached by the continuation) is the better estimate.
    let cost_min = down
        .iter()
        .chain(&up)
        .filter_map(|&(_, c)| c)
        .fold(cost_hat, f64::min)
        .max(1e-300);
    let delta = |c: Option<f64>| c.map(|c| n_eff * (c.max(1e-300) / cost_min).ln());
    let mut grid: Vec<(f64, Option<f64>)> = down.into_iter().rev().collect();
    grid.push((s_hat, Some(cost_hat)));
    grid.extend(up);
    let deltas: Vec<Option<f64>> = grid.iter().map(|&(_, c)| delta(c)).collect();
    // Walking out from the lowest point to each side, the first crossing of
    // the threshold, interpolated on the search scale; none: open.
    let pts: Vec<(f64, f64)> = grid
        .iter()
        .zip(&deltas)
        .filter_map(|(&(s, _), d)| d.map(|d| (s, d)))
        .collect();
    let i_min = (0..pts.len())
        .min_by(|&a, &b| pts[a].1.total_cmp(&pts[b].1))
        .unwrap_or(0);
    let cross = |order: &mut dyn Iterator<Item = usize>| -> Option<f64> {
        let mut prev = pts[i_min];
        for i in order {
            let (s, d) = pts[i];
            if d >= THRESHOLD_95 {
                // Linear in √Δ: exact where the profile is quadratic.
                let r = |x: f64| x.max(0.0).sqrt();
                let f = (r(THRESHOLD_95) - r(prev.1)) / (r(d) - r(prev.1)).max(1e-300);
                return Some(prev.0 + f.clamp(0.0, 1.0) * (s - prev.0));
            }
            prev = (s, d);
        }
        None
    };
    let lower = cross(&mut (0..i_min).rev()).map(|s| spec.from_search(s));
    let upper = cross(&mut (i_min + 1..pts.len())).map(|s| spec.from_search(s));
    let lowest = n_eff * (cost_min / cost_hat).ln();
    Ok(Profile {
        values: grid.iter().map(|&(s, _)| spec.from_search(s)).collect(),
        costs: grid.iter().map(|&(_, c)| c).collect(),
        delta: deltas,
        threshold: THRESHOLD_95,
        optimum: art.params()[problem.free()[j]],
        effective_samples: n_eff,
        lower,
        upper,
        below_optimum: (lowest < -0.5).then_some(lowest),
    })
}

/// The cost with free parameter `j` fixed at search coordinate `s` and the
/// `others` re-optimised from `start` (updated to their optimum).
fn cost_at(
    problem: &FitProblem,
    best: &[f64],
    j: usize,
    s: f64,
    others: &[&str],
    start: &mut Vec<f64>,
    patience: usize,
) -> Option<f64> {
    let i = problem.free()[j];
    let spec = &problem.specs()[i];
    let mut base = best.to_vec();
    base[i] = spec.from_search(s).clamp(spec.lower, spec.upper);
    if others.is_empty() {
        let c = problem.evaluate(&base).cost();
        return c.is_finite().then_some(c);
    }
    let reduced = problem
        .with_model(problem.model().clone(), base, others)
        .ok()?;
    let out = lm::refine(&reduced, start, patience);
    if !out.cost.is_finite() {
        return None;
    }
    *start = out.search;
    Some(out.cost)
}

/// n_eff over Fx and Fy of the residual `r` (Fx samples, then Fy).
pub(crate) fn effective_samples(problem: &FitProblem, r: &[f64]) -> f64 {
    let n = problem.n_samples();
    let rho_max = stats::max_lag1(problem.measurement().dt());
    let lag1 = |v: &[f64]| {
        stats::autocorrelation(v, 1)
            .first()
            .copied()
            .unwrap_or(0.0)
            .min(rho_max)
    };
    stats::effective_samples(n, lag1(&r[..n])) + stats::effective_samples(n, lag1(&r[n..]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The search coordinate of each grid value of `p` next to its optimum
    /// (below, above), minus the optimum's.
    fn first_steps(p: &Profile) -> (f64, f64) {
        let i = p.values.iter().position(|&v| v == p.optimum).unwrap();
        (p.optimum - p.values[i - 1], p.values[i + 1] - p.optimum)
    }

    #[test]
    fn the_first_step_is_half_the_standard_error_and_without_one_a_thousandth_of_the_range() {
        // Source: the rule in `profile`: h0 = max(SE/2, 1e-4 of the range),
        // the standard error replaced by 2e-3 of the range where it is not
        // positive (or missing). k is linear (search = value), its range
        // 99 000 N/m: SE 1000 → 500; SE 10 → the floor 9.9; SE 0 or none →
        // 99.
        let (problem, out) = crate::synth::spring_mass_fitted(6);
        let opts = ProfileOptions {
            points: 3,
            patience: 10,
        };
        let (lo, hi) = problem.search_range(0);
        let range = hi - lo;
        assert_eq!(range, 99_000.0);
        for (stderr, step) in [
            (Some(1000.0), 500.0),
            (Some(10.0), 9.9),
            (Some(0.0), 99.0),
            (None, 99.0),
        ] {
            let mut result = out.result.clone();
            for (name, r) in result.parameters.0.iter_mut() {
                if name == "k" {
                    r.stderr = stderr;
                }
            }
            let p = profile(&problem, &result, &out.artefacts, "k", &opts, &|_, _| {}).unwrap();
            let (down, up) = first_steps(&p);
            assert!((down / step - 1.0).abs() < 1e-6, "{stderr:?}: {down}");
            assert!((up / step - 1.0).abs() < 1e-6, "{stderr:?}: {up}");
        }
    }

    #[test]
    fn a_smooth_residuals_correlation_is_capped_at_five_milliseconds() {
        // Source: the module docs' rule by hand: ρ is capped at
        // exp(−dt / 5 ms); at the synthetic record's 1 kHz (dt = 1 ms) that
        // is e^(−0.2) = 0.818 731, so a residual whose lag-1 correlation is
        // about 1 (a slow sine) counts n (1 − 0.818 731)/(1 + 0.818 731) =
        // 0.099 668 n samples per component, not the 0.999 clamp's 0.0005 n
        // (nor the 0.000 5 n of a cap of e^(−dt), 0.999). A white
        // residual (alternating signs: ρ < 0, taken as 0) counts n.
        let (problem, _, _) = crate::synth::spring_mass_at_truth(2, |_| {});
        let n = problem.n_samples();
        assert!((problem.measurement().dt() - 1e-3).abs() < 1e-9);
        let rho = (-0.2f64).exp();
        let smooth: Vec<f64> = (0..2 * n).map(|k| (k as f64 * 1e-3).sin() + 2.0).collect();
        let want = 2.0 * n as f64 * (1.0 - rho) / (1.0 + rho);
        let got = effective_samples(&problem, &smooth);
        assert!((got - want).abs() < 1e-9 * want, "{got} vs {want}");
        assert!((want / (2 * n) as f64 - 0.099_668).abs() < 1e-6);
        let white: Vec<f64> = (0..2 * n)
            .map(|k| if k % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        assert_eq!(effective_samples(&problem, &white), (2 * n) as f64);
    }

    #[test]
    fn each_side_of_the_grid_ends_on_its_bound() {
        // Source: the grid's rule: the last of a side's points is the bound
        // (unless the side stopped early, which it does not here: steps of
        // 9.9 N/m about the optimum leave Δ far below the threshold). Two
        // points a side: lower bound, k − 9.9, k, k + 9.9, upper bound.
        let (problem, out) = crate::synth::spring_mass_fitted(6);
        let mut result = out.result.clone();
        for (name, r) in result.parameters.0.iter_mut() {
            if name == "k" {
                r.stderr = Some(10.0);
            }
        }
        let opts = ProfileOptions {
            points: 2,
            patience: 10,
        };
        let p = profile(&problem, &result, &out.artefacts, "k", &opts, &|_, _| {}).unwrap();
        let (lo, hi) = problem.search_range(0);
        let k = p.optimum;
        let want = [lo, k - 9.9, k, k + 9.9, hi];
        assert_eq!(p.values.len(), 5, "{:?}", p.values);
        for (v, w) in p.values.iter().zip(want) {
            assert!((v - w).abs() < 1e-6, "{:?} vs {want:?}", p.values);
        }
    }

    #[test]
    fn a_log_scale_parameter_s_first_step_is_its_standard_error_in_decades() {
        // Source: the rule in `profile` on the search scale s = log10 d:
        // ds = dd / (d ln 10), so a standard error of 20% of d is
        // 0.2 / ln 10 = 0.086 859 decades and the first step half of it,
        // 0.043 429 decades either side (the floor, 1e-4 of the 5 decades
        // of 1e5–1e10, is 5e-4). The two-mass model with only d free (so
        // each grid point is one simulation), at its defaults on its own
        // record; the standard error is set on a fit's result by hand.
        let (problem, art) =
            crate::synth::preset_at_truth("two-mass", &["d"], 3, crate::ProblemSettings::DEFAULT);
        let (lo, hi) = problem.search_range(0);
        assert!(((hi - lo) - 5.0).abs() < 1e-12, "{lo}..{hi}");
        let d = problem.base()[problem.free()[0]];
        let (_, out) = crate::synth::spring_mass_fitted(6);
        let mut result = out.result.clone();
        let mut r = result.parameters.get("k").unwrap().clone();
        r.value = d;
        r.stderr = Some(0.2 * d);
        result.parameters.0.push(("d".to_string(), r));
        let opts = ProfileOptions {
            points: 2,
            patience: 10,
        };
        let prof = profile(&problem, &result, &art, "d", &opts, &|_, _| {}).unwrap();
        let i = (0..prof.values.len())
            .min_by(|&a, &b| {
                (prof.values[a] / d - 1.0)
                    .abs()
                    .total_cmp(&(prof.values[b] / d - 1.0).abs())
            })
            .unwrap();
        let decades = |v: f64| (v / d).log10();
        let want = 0.1 / std::f64::consts::LN_10;
        assert!((want - 0.043_429).abs() < 1e-6, "{want}");
        assert!(
            (decades(prof.values[i - 1]) + want).abs() < 1e-9,
            "{:?}",
            prof.values
        );
        assert!(
            (decades(prof.values[i + 1]) - want).abs() < 1e-9,
            "{:?}",
            prof.values
        );
    }

    #[test]
    fn a_profile_that_finds_a_lower_cost_than_its_estimate_says_by_how_much() {
        // Source: the Profile docs: below_optimum = n_eff ln(lowest cost /
        // the estimate's cost) when below −0.5. Profiled from a point 10 SE
        // off the optimum (k moved), the grid towards the optimum reaches a
        // far lower cost; at the optimum itself (tests/profile.rs) it is null.
        let (problem, out) = crate::synth::spring_mass_fitted(6);
        let se = out.result.parameters.get("k").unwrap().stderr.unwrap();
        let mut s = out.artefacts.search().to_vec();
        s[0] += 10.0 * se;
        let off = crate::FitArtefacts::at(&problem, &s);
        let opts = ProfileOptions::DEFAULT;
        let p = profile(&problem, &out.result, &off, "k", &opts, &|_, _| {}).unwrap();
        let lowest = p
            .costs
            .iter()
            .flatten()
            .copied()
            .fold(f64::INFINITY, f64::min);
        let want = p.effective_samples * (lowest / off.cost()).ln();
        assert!(want < -10.0, "{want}");
        let got = p.below_optimum.expect("a lower cost is reported");
        assert!((got / want - 1.0).abs() < 1e-12, "{got} vs {want}");
        // Δ counts from the lowest cost: 0 there.
        assert!(p.delta.iter().flatten().any(|&d| d == 0.0));
    }

    #[test]
    fn the_progress_counts_every_grid_point_once_also_those_a_side_skips() {
        // A side well past the threshold skips its remaining points and
        // counts them done: the count ends at the total, never beyond.
        let (problem, out) = crate::synth::spring_mass_fitted(6);
        let seen = std::sync::Mutex::new(Vec::new());
        let p = profile(
            &problem,
            &out.result,
            &out.artefacts,
            "k",
            &ProfileOptions::DEFAULT,
            &|d, of| seen.lock().unwrap().push((d, of)),
        )
        .unwrap();
        let seen = seen.into_inner().unwrap();
        let total = seen[0].1;
        assert!(
            seen.iter().all(|&(d, of)| of == total && d <= total),
            "{seen:?}"
        );
        assert_eq!(seen.iter().map(|s| s.0).max(), Some(total), "{seen:?}");
        assert!(
            p.costs.len() < total,
            "no side skipped: {} of {total}",
            p.costs.len()
        );
    }
}
