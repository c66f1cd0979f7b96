//! Which free parameters the record determines: a verdict per parameter
//! (`identified`, `weakly identified`, `not identified`) with the reason in
//! words, from what the fit measured at its optimum (bounds, the Jacobian
//! interval, the bootstrap, the correlations) and, where one was computed,
//! the parameter's profile likelihood ([`crate::profile`]).
//!
//! The rules (docs/uncertainty.md), in the order they are tried:
//!
//! * **not identified**: the optimum lies on a bound; the profile is flat
//!   (it stays below the 95% threshold up to both bounds); JᵀJ is singular
//!   (no Jacobian interval); the Jacobian 95% interval leaves the bounds;
//!   the bootstrap interval has zero width, reaches a bound, or spans nine
//!   tenths of the bounds ([`SPAN_LIMIT`]); the estimate lies outside its
//!   own reported interval. With a profile that closes on both sides, the
//!   profile decides instead of the Jacobian and bootstrap approximations.
//! * **weakly identified**: the profile is open on one side; the reported
//!   95% interval is wider, on the search scale, than half the parameter's
//!   typical range (`ParamSpec::typical`); or the parameter is nearly
//!   collinear with another: |ρ| > 0.95 ([`RHO_LIMIT`]); with a profile,
//!   whose refits of the others carry the collinearity into its width, the
//!   profile interval's width alone.
//! * **identified** otherwise.

use crate::profile::Profile;
use crate::result::FitResult;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use takeoff_model::ParamSpec;

/// A correlation beyond this with another free parameter makes a parameter
/// weakly identified: the record then determines a combination of the two
/// better than either. For a pair the variance inflation factor is
/// 1/(1 − ρ²), 10.3 at 0.95: the conventional limit of 10 of regression
/// diagnostics (Kutner et al., *Applied Linear Statistical Models*, 5th
/// ed., §10.5). Pairwise, not the multiple VIF, so that the reason names
/// the partner the user can see in the correlation line (in the two-mass
/// model the multiple VIF exceeds 10 for every parameter, the well
/// determined k included).
pub const RHO_LIMIT: f64 = 0.95;

/// A bootstrap interval as wide as this share of the bounds (on the search
/// scale) makes a parameter not identified: the resampled records scatter
/// it over nearly everything the bounds allow, so its value is the bounds',
/// not the record's. The reported interval, widened to cover other minima
/// of equal cost, is not used: those minima are a finding of the search.
pub const SPAN_LIMIT: f64 = 0.9;

/// The verdict on one free parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Verdict {
    /// The record determines it: a closed interval, narrower than half its
    /// typical range, not collinear with the others.
    #[serde(rename = "identified")]
    Identified,
    /// Determined only roughly: a wide interval, a profile open on one
    /// side, or nearly collinear with another parameter.
    #[serde(rename = "weakly identified")]
    Weak,
    /// Not determined by the record: its value is not a finding.
    #[serde(rename = "not identified")]
    NotIdentified,
}

impl Verdict {
    /// Its name as serialised.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Identified => "identified",
            Verdict::Weak => "weakly identified",
            Verdict::NotIdentified => "not identified",
        }
    }
    /// One character for tables: ` ` identified, `?` weakly, `!` not identified.
    pub fn marker(self) -> char {
        match self {
            Verdict::Identified => ' ',
            Verdict::Weak => '?',
            Verdict::NotIdentified => '!',
        }
    }
}

/// A free parameter's verdict and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParamVerdict {
    /// The verdict.
    pub verdict: Verdict,
    /// Why, in words.
    pub reason: String,
}

/// Values keyed by free-parameter name, in the free list's order, serialised
/// as a JSON object name → value.
#[derive(Debug, Clone, PartialEq)]
pub struct Named<T>(pub Vec<(String, T)>);

impl<T> Default for Named<T> {
    fn default() -> Self {
        Named(Vec::new())
    }
}

impl<T> Named<T> {
    /// The value of `name`.
    pub fn get(&self, name: &str) -> Option<&T> {
        self.0.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }
    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
    /// Sets the value of `name` (replacing it, else appended).
    pub fn set(&mut self, name: &str, value: T) {
        match self.0.iter_mut().find(|(n, _)| n == name) {
            Some((_, v)) => *v = value,
            None => self.0.push((name.to_string(), value)),
        }
    }
}

impl<T: Serialize> Serialize for Named<T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Named<T> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de>> serde::de::Visitor<'de> for V<T> {
            type Value = Named<T>;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("an object keyed by parameter name")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut a: A,
            ) -> Result<Named<T>, A::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = a.next_entry::<String, T>()? {
                    out.push((k, v));
                }
                Ok(Named(out))
            }
        }
        d.deserialize_map(V(std::marker::PhantomData))
    }
}

/// The verdict of every free parameter (`identifiability` of a fit result).
pub type Identifiability = Named<ParamVerdict>;

/// What the fit measured of one free parameter, on the search scale unless
/// said otherwise: the facts a verdict is drawn from.
#[derive(Debug, Clone, PartialEq)]
pub struct Facts {
    /// The estimate's search coordinate.
    pub estimate: f64,
    /// `Some(true)` on the lower bound, `Some(false)` on the upper, `None` inside.
    pub on_bound: Option<bool>,
    /// The Jacobian 95% interval as computed (±1.96 SE), before any clipping
    /// to the bounds; `None` when JᵀJ is singular (or the parameter is on a bound).
    pub jacobian: Option<[f64; 2]>,
    /// The bootstrap's 95% percentile interval, if it ran.
    pub bootstrap: Option<[f64; 2]>,
    /// The interval reported as the 95% interval (after widening to the
    /// minima of equal cost).
    pub reported: Option<[f64; 2]>,
    /// The parameter it is most correlated with (name, ρ), if it has a
    /// Jacobian column and another parameter does.
    pub collinearity: Option<(String, f64)>,
}

/// The verdict on the parameter declared by `spec` with facts `f` and
/// profile `profile` (if one was computed).
pub fn assess(spec: &ParamSpec, f: &Facts, profile: Option<&Profile>) -> ParamVerdict {
    let (lo, hi) = (spec.to_search(spec.lower), spec.to_search(spec.upper));
    let v = |s: f64| fmt(spec.from_search(s));
    let iv = |i: [f64; 2]| format!("[{}, {}]", v(i[0]), v(i[1]));
    let not = |reason: String| ParamVerdict {
        verdict: Verdict::NotIdentified,
        reason,
    };
    let weak = |reason: String| ParamVerdict {
        verdict: Verdict::Weak,
        reason,
    };
    if let Some(lower) = f.on_bound {
        let (which, b) = if lower {
            ("lower", spec.lower)
        } else {
            ("upper", spec.upper)
        };
        return not(format!(
            "at its {which} bound {} {}: the record does not hold it inside the bounds",
            fmt(b),
            spec.unit
        ));
    }
    let profile_closed = match profile {
        Some(p) if p.open_lower() && p.open_upper() => {
            return not(format!(
                "not identified (structurally or practically — the profile is flat): the cost stays within the 95% threshold from {} to {}",
                fmt(p.values.first().copied().unwrap_or(spec.lower)),
                fmt(p.values.last().copied().unwrap_or(spec.upper))
            ))
        }
        Some(p) if p.open_lower() || p.open_upper() => {
            return weak(format!(
                "the profile likelihood is open to the {} bound (95% profile interval {})",
                if p.open_lower() { "lower" } else { "upper" },
                p.interval_text(spec.unit)
            ))
        }
        Some(p) if p.below_optimum.is_some() => {
            return weak(format!(
                "the profile reached a lower cost than the fit's optimum (Δ(−2 ln L) {:.1}): the estimate is not the record's best; 95% profile interval {}",
                p.below_optimum.unwrap_or(0.0),
                p.interval_text(spec.unit)
            ))
        }
        Some(_) => true,
        None => false,
    };
    if !profile_closed {
        let Some(j) = f.jacobian else {
            return not(
                "JᵀJ is singular: the record does not determine it apart from the other free parameters"
                    .into(),
            );
        };
        let width = hi - lo;
        if j[0] < lo - 1e-9 * width || j[1] > hi + 1e-9 * width {
            return not(format!(
                "its Jacobian 95% interval {} leaves the bounds [{}, {}] {}",
                iv(j),
                fmt(spec.lower),
                fmt(spec.upper),
                spec.unit
            ));
        }
        if let Some(b) = f.bootstrap {
            if b[1] - b[0] <= 1e-9 * width {
                return not(format!(
                    "the bootstrap replicates did not move it (zero-width interval at {}): the resampled records do not measure it",
                    v(b[0])
                ));
            }
            // A percentile interval ends on a bound when at least 2.5% of
            // the replicates ended there: those records put the parameter
            // on the bound, as the on-bound rule above does for the fit's
            // own record (Jacobian intervals are not clipped, so only the
            // bootstrap's can end exactly on one).
            let on_lower = b[0] <= lo + 1e-9 * width;
            let on_upper = b[1] >= hi - 1e-9 * width;
            if (on_lower || on_upper) && b[1] - b[0] < SPAN_LIMIT * width {
                let (which, bound) = if on_lower {
                    ("lower", spec.lower)
                } else {
                    ("upper", spec.upper)
                };
                return not(format!(
                    "its bootstrap 95% interval {} reaches its {which} bound {} {}: resampled records put it on the bound, so the record does not exclude {} = {}",
                    iv(b),
                    fmt(bound),
                    spec.unit,
                    spec.name,
                    fmt(bound)
                ));
            }
            if b[1] - b[0] >= SPAN_LIMIT * width {
                return not(format!(
                    "its bootstrap 95% interval {} spans its bounds [{}, {}] {}: the resampled records put it anywhere",
                    iv(b),
                    fmt(spec.lower),
                    fmt(spec.upper),
                    spec.unit
                ));
            }
        }
        if let Some(r) = f.reported {
            if f.estimate < r[0] || f.estimate > r[1] {
                return not(format!(
                    "the estimate {} lies outside its own 95% interval {}",
                    v(f.estimate),
                    iv(r)
                ));
            }
        }
    }
    let (tlo, thi) = (
        spec.to_search(spec.typical.0),
        spec.to_search(spec.typical.1),
    );
    let interval = match profile {
        Some(p) => p
            .interval()
            .map(|i| [spec.to_search(i[0]), spec.to_search(i[1])]),
        None => f.reported,
    };
    if let Some(i) = interval {
        if i[1] - i[0] > 0.5 * (thi - tlo) {
            return weak(format!(
                "its 95% interval {} is wider than half its typical range {}–{} {}",
                iv(i),
                fmt(spec.typical.0),
                fmt(spec.typical.1),
                spec.unit
            ));
        }
    }
    // A profile re-optimises the others: collinearity shows in its width.
    if let (None, Some((partner, rho))) = (profile, &f.collinearity) {
        if rho.abs() > RHO_LIMIT {
            return weak(format!(
                "nearly collinear with {partner} (ρ = {rho:+.3}, beyond ±{RHO_LIMIT}): the record determines a combination of the two better than either"
            ));
        }
    }
    ParamVerdict {
        verdict: Verdict::Identified,
        reason: match (profile, interval) {
            (Some(p), _) => format!(
                "the profile likelihood closes on both sides (95% profile interval {})",
                p.interval_text(spec.unit)
            ),
            (None, Some(i)) => format!("95% interval {} {}", iv(i), spec.unit),
            (None, None) => "interior, with a finite interval".into(),
        },
    }
}

/// The verdict of every free parameter of `result` (its parameters,
/// correlations and profiles); `specs` declares its parameters (the
/// problem's [`crate::FitProblem::specs`]).
pub fn of(result: &FitResult, specs: &[ParamSpec]) -> Identifiability {
    let corr = &result.correlation;
    let n = corr.names.len();
    let rho = DMatrix::from_fn(n, n, |a, b| {
        corr.matrix
            .get(a)
            .and_then(|r| r.get(b))
            .copied()
            .unwrap_or(f64::NAN)
    });
    let mut out = Identifiability::default();
    for name in &result.free {
        let (Some(spec), Some(p)) = (
            specs.iter().find(|s| s.name == name.as_str()),
            result.parameters.get(name),
        ) else {
            continue;
        };
        let est = spec.to_search(p.value);
        let to_s = |c: [f64; 2]| [spec.to_search(c[0]), spec.to_search(c[1])];
        let on_bound = p.at_bound.then(|| {
            (est - spec.to_search(spec.lower)).abs() <= (spec.to_search(spec.upper) - est).abs()
        });
        let se_s = p.stderr.map(|e| match spec.scale {
            takeoff_model::Scale::Linear => e,
            takeoff_model::Scale::Log => e / (p.value * std::f64::consts::LN_10),
        });
        let collinearity = corr.names.iter().position(|c| c == name).and_then(|a| {
            (0..n)
                .filter(|&b| b != a)
                .max_by(|&x, &y| rho[(a, x)].abs().total_cmp(&rho[(a, y)].abs()))
                .map(|b| (corr.names[b].clone(), rho[(a, b)]))
        });
        let f = Facts {
            estimate: est,
            on_bound,
            jacobian: se_s.map(|se| [est - 1.96 * se, est + 1.96 * se]),
            bootstrap: p.ci95_bootstrap.map(to_s),
            reported: p.ci95_bootstrap.or(p.ci95).map(to_s),
            collinearity,
        };
        out.set(name, assess(spec, &f, result.profiles.get(name)));
    }
    out
}

/// A number with four significant digits, as in the tables.
pub(crate) fn fmt(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        format!("{v:.3e}")
    } else {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.digits$}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use takeoff_model::Model;

    fn spec(name: &str) -> ParamSpec {
        let m = Model::preset("two-mass").unwrap();
        m.params().iter().find(|s| s.name == name).unwrap().clone()
    }

    fn facts(estimate: f64, iv: [f64; 2]) -> Facts {
        Facts {
            estimate,
            on_bound: None,
            jacobian: Some(iv),
            bootstrap: Some(iv),
            reported: Some(iv),
            collinearity: Some(("k".into(), 0.5)),
        }
    }

    #[test]
    fn each_rule_gives_its_verdict() {
        // lambda: linear, bounds 0.05–0.95, typical 0.1–0.45 (half: 0.175).
        let l = spec("lambda");
        let ok = assess(&l, &facts(0.3, [0.25, 0.35]), None);
        assert_eq!(ok.verdict, Verdict::Identified, "{}", ok.reason);
        let wide = assess(&l, &facts(0.3, [0.1, 0.5]), None);
        assert_eq!(wide.verdict, Verdict::Weak);
        assert!(
            wide.reason.contains("wider than half its typical range"),
            "{}",
            wide.reason
        );
        let leaves = assess(&l, &facts(0.3, [-0.2, 0.8]), None);
        assert_eq!(leaves.verdict, Verdict::NotIdentified);
        assert!(
            leaves.reason.contains("leaves the bounds"),
            "{}",
            leaves.reason
        );
        let mut zero = facts(0.3, [0.25, 0.35]);
        zero.bootstrap = Some([0.3, 0.3]);
        let z = assess(&l, &zero, None);
        assert_eq!(z.verdict, Verdict::NotIdentified);
        assert!(z.reason.contains("zero-width"), "{}", z.reason);
        // Bounds 0.05–0.95 (width 0.9): a bootstrap interval 0.82 wide
        // spans more than 0.9 × 0.9 = 0.81 of them, one 0.80 wide does not
        // (and is only wider than half the typical range).
        let mut span = facts(0.5, [0.45, 0.55]);
        span.bootstrap = Some([0.08, 0.90]);
        let sp = assess(&l, &span, None);
        assert_eq!(sp.verdict, Verdict::NotIdentified, "{}", sp.reason);
        assert!(sp.reason.contains("spans its bounds"), "{}", sp.reason);
        span.bootstrap = Some([0.10, 0.90]);
        span.reported = Some([0.10, 0.90]);
        let sp = assess(&l, &span, None);
        assert_eq!(sp.verdict, Verdict::Weak, "{}", sp.reason);
        // A bootstrap interval ending on the lower bound 0.05 (within 1e-9
        // of the width 0.9) is not identified; one ending 0.001 above it is
        // only wide.
        let mut reach = facts(0.3, [0.25, 0.35]);
        reach.bootstrap = Some([0.05, 0.35]);
        let r = assess(&l, &reach, None);
        assert_eq!(r.verdict, Verdict::NotIdentified, "{}", r.reason);
        assert!(
            r.reason.contains("reaches its lower bound 0.05000")
                && r.reason.contains("does not exclude lambda = 0.05000"),
            "{}",
            r.reason
        );
        reach.bootstrap = Some([0.051, 0.35]);
        let r = assess(&l, &reach, None);
        assert_eq!(r.verdict, Verdict::Identified, "{}", r.reason);
        reach.bootstrap = Some([0.25, 0.95]);
        let r = assess(&l, &reach, None);
        assert!(r.reason.contains("reaches its upper bound"), "{}", r.reason);
        let outside = assess(&l, &facts(0.2, [0.25, 0.35]), None);
        assert_eq!(outside.verdict, Verdict::NotIdentified);
        assert!(
            outside.reason.contains("outside its own"),
            "{}",
            outside.reason
        );
        let mut bound = facts(0.95, [0.25, 0.35]);
        bound.on_bound = Some(false);
        let b = assess(&l, &bound, None);
        assert!(
            b.reason.starts_with("at its upper bound 0.9500"),
            "{}",
            b.reason
        );
        let mut singular = facts(0.3, [0.25, 0.35]);
        singular.jacobian = None;
        assert_eq!(assess(&l, &singular, None).verdict, Verdict::NotIdentified);
        let mut collinear = facts(0.3, [0.25, 0.35]);
        collinear.collinearity = Some(("mu".into(), -0.96));
        let c = assess(&l, &collinear, None);
        assert_eq!(c.verdict, Verdict::Weak);
        assert!(
            c.reason.starts_with("nearly collinear with mu (ρ = -0.960"),
            "{}",
            c.reason
        );
        // 0.94: the pair's VIF 8.6, below the limit 10.
        collinear.collinearity = Some(("mu".into(), 0.94));
        assert_eq!(assess(&l, &collinear, None).verdict, Verdict::Identified);
    }

    #[test]
    fn a_log_parameter_is_judged_in_decades() {
        // d: log scale, typical 1e6–1e9 (3 decades; half: 1.5 decades).
        let d = spec("d");
        let f = |a: f64, b: f64| facts(7.0, [a, b]);
        assert_eq!(assess(&d, &f(6.5, 7.9), None).verdict, Verdict::Identified);
        assert_eq!(assess(&d, &f(6.0, 7.6), None).verdict, Verdict::Weak);
    }

    #[test]
    fn verdicts_serialise_as_words() {
        let v = ParamVerdict {
            verdict: Verdict::Weak,
            reason: "r".into(),
        };
        let mut n = Identifiability::default();
        n.set("k", v);
        let j = serde_json::to_string(&n).unwrap();
        assert_eq!(j, r#"{"k":{"verdict":"weakly identified","reason":"r"}}"#);
        let back: Identifiability = serde_json::from_str(&j).unwrap();
        assert_eq!(back, n);
    }

    fn profile(lower: Option<f64>, upper: Option<f64>, below: Option<f64>) -> Profile {
        Profile {
            values: vec![0.1, 0.3, 0.5],
            costs: vec![Some(1.0); 3],
            delta: vec![Some(0.0); 3],
            threshold: 3.841,
            optimum: 0.3,
            effective_samples: 50.0,
            lower,
            upper,
            below_optimum: below,
        }
    }

    #[test]
    fn a_profile_decides_the_verdict_on_each_side_of_its_rules() {
        // Source: the rules (module docs): a profile closed on both sides
        // decides over the Jacobian and bootstrap approximations; flat
        // (open both ways) is not identified; open one way, or below the
        // fit's optimum, is weakly identified; closed but wider than half
        // the typical range (lambda: 0.175) is weak by width.
        let l = spec("lambda");
        // The Jacobian interval leaves the bounds: without a profile, not
        // identified; a closed profile overrides it.
        let leaving = facts(0.3, [-0.2, 0.8]);
        assert_eq!(assess(&l, &leaving, None).verdict, Verdict::NotIdentified);
        let closed = assess(&l, &leaving, Some(&profile(Some(0.25), Some(0.35), None)));
        assert_eq!(closed.verdict, Verdict::Identified, "{}", closed.reason);
        assert_eq!(
            closed.reason,
            "the profile likelihood closes on both sides (95% profile interval [0.2500, 0.3500] 1)"
        );
        let ok = facts(0.3, [0.25, 0.35]);
        let flat = assess(&l, &ok, Some(&profile(None, None, None)));
        assert_eq!(flat.verdict, Verdict::NotIdentified);
        assert!(
            flat.reason.contains("the profile is flat")
                && flat.reason.contains("from 0.1000 to 0.5000"),
            "{}",
            flat.reason
        );
        let low = assess(&l, &ok, Some(&profile(None, Some(0.35), None)));
        assert_eq!(low.verdict, Verdict::Weak);
        assert!(
            low.reason.contains("open to the lower bound"),
            "{}",
            low.reason
        );
        let up = assess(&l, &ok, Some(&profile(Some(0.25), None, None)));
        assert_eq!(up.verdict, Verdict::Weak);
        assert!(
            up.reason.contains("open to the upper bound"),
            "{}",
            up.reason
        );
        let below = assess(&l, &ok, Some(&profile(Some(0.25), Some(0.35), Some(-4.8))));
        assert_eq!(below.verdict, Verdict::Weak);
        assert!(
            below
                .reason
                .contains("lower cost than the fit's optimum (Δ(−2 ln L) -4.8)"),
            "{}",
            below.reason
        );
        // Width: 0.35 wide is more than 0.175, 0.17 wide is not.
        let wide = assess(&l, &ok, Some(&profile(Some(0.10), Some(0.45), None)));
        assert_eq!(wide.verdict, Verdict::Weak);
        assert!(
            wide.reason.contains("wider than half its typical range"),
            "{}",
            wide.reason
        );
        let narrow = assess(&l, &ok, Some(&profile(Some(0.20), Some(0.37), None)));
        assert_eq!(narrow.verdict, Verdict::Identified, "{}", narrow.reason);
    }

    #[test]
    fn a_jacobian_interval_on_a_bound_stays_inside_and_one_beyond_either_bound_leaves() {
        // Source: the rule "the Jacobian 95% interval leaves the bounds",
        // with a tolerance of 1e-9 of the bounds' width for rounding: an
        // interval ending exactly on a bound (lambda: 0.05 and 0.95) does not
        // leave them; one 1e-6 beyond either end does, each end on its own.
        let l = spec("lambda");
        let mut f = facts(0.5, [0.05, 0.95]);
        f.bootstrap = None;
        f.reported = Some([0.45, 0.55]);
        let on = assess(&l, &f, None);
        assert!(!on.reason.contains("leaves the bounds"), "{}", on.reason);
        for j in [[0.05 - 1e-6, 0.55], [0.45, 0.95 + 1e-6]] {
            f.jacobian = Some(j);
            let r = assess(&l, &f, None);
            assert_eq!(r.verdict, Verdict::NotIdentified, "{j:?}: {}", r.reason);
            assert!(
                r.reason.contains("leaves the bounds"),
                "{j:?}: {}",
                r.reason
            );
        }
    }

    #[test]
    fn an_estimate_beyond_either_end_of_its_interval_is_outside_and_one_on_an_end_is_not() {
        // Source: the rule "the estimate lies outside its own 95% interval":
        // 0.36 above [0.25, 0.35] and 0.24 below are outside; 0.35 and
        // 0.25, on its ends, are inside.
        let l = spec("lambda");
        for estimate in [0.36, 0.24] {
            let r = assess(&l, &facts(estimate, [0.25, 0.35]), None);
            assert_eq!(r.verdict, Verdict::NotIdentified, "{estimate}");
            assert!(
                r.reason.contains("outside its own"),
                "{estimate}: {}",
                r.reason
            );
        }
        for estimate in [0.35, 0.25] {
            let on_end = assess(&l, &facts(estimate, [0.25, 0.35]), None);
            assert!(
                !on_end.reason.contains("outside its own"),
                "{estimate}: {}",
                on_end.reason
            );
        }
    }

    #[test]
    fn a_bootstrap_over_the_whole_bounds_spans_them_rather_than_reaching_one() {
        // Source: the rules' order: an interval from bound to bound (0.05 to
        // 0.95, all of lambda's width) reaches both bounds, but the reason
        // is that it spans them (nine tenths or more), not that it touches
        // one.
        let l = spec("lambda");
        let mut f = facts(0.5, [0.45, 0.55]);
        f.bootstrap = Some([0.05, 0.95]);
        let r = assess(&l, &f, None);
        assert_eq!(r.verdict, Verdict::NotIdentified);
        assert!(r.reason.contains("spans its bounds"), "{}", r.reason);
    }

    #[test]
    fn verdicts_have_their_words_and_marks_and_names_their_values() {
        // Source: the table's legend (docs/uncertainty.md).
        assert_eq!(Verdict::Identified.as_str(), "identified");
        assert_eq!(Verdict::Weak.as_str(), "weakly identified");
        assert_eq!(Verdict::NotIdentified.as_str(), "not identified");
        assert_eq!(Verdict::Identified.marker(), ' ');
        assert_eq!(Verdict::Weak.marker(), '?');
        assert_eq!(Verdict::NotIdentified.marker(), '!');
        let mut n: Named<u32> = Named::default();
        assert!(n.is_empty());
        n.set("k", 1);
        n.set("mu", 2);
        n.set("k", 3);
        assert!(!n.is_empty());
        assert_eq!(n.0.len(), 2, "setting a name again replaces its value");
        assert_eq!(n.get("k"), Some(&3));
        assert_eq!(n.get("mu"), Some(&2));
        assert_eq!(n.get("nu"), None);
    }

    #[test]
    fn a_fits_jacobian_interval_is_the_estimate_plus_and_minus_1_96_standard_errors() {
        // Source: by hand: k (linear, bounds 1 000–100 000 N/m) at 95 000
        // with SE 3 000 has the interval 95 000 ± 5 880, whose upper end
        // 100 880 leaves the upper bound; with SE 2 000, ± 3 920, it stays
        // inside (98 920). At 7 000 with SE 3 000 the lower end 1 120 stays
        // inside; at 6 000, 120 leaves the lower bound.
        let (problem, out) = crate::synth::spring_mass_fitted(6);
        let verdict = |value: f64, se: f64| {
            let mut result = out.result.clone();
            for (name, r) in result.parameters.0.iter_mut() {
                if name == "k" {
                    r.value = value;
                    r.stderr = Some(se);
                    r.ci95 = None;
                    r.ci95_bootstrap = None;
                    r.at_bound = false;
                }
            }
            result.profiles = Default::default();
            of(&result, problem.specs()).get("k").unwrap().clone()
        };
        for (value, se, leaves) in [
            (95_000.0, 3_000.0, true),
            (95_000.0, 2_000.0, false),
            (7_000.0, 3_000.0, false),
            (6_000.0, 3_000.0, true),
        ] {
            let v = verdict(value, se);
            assert_eq!(
                v.reason.contains("leaves the bounds"),
                leaves,
                "k = {value} ± {se}: {}",
                v.reason
            );
            if leaves {
                assert_eq!(v.verdict, Verdict::NotIdentified);
            }
        }
    }

    #[test]
    fn a_log_scale_parameter_s_interval_is_taken_on_its_search_scale() {
        // Source: by hand (the delta method). k declared on a log scale
        // (bounds 10³–10⁵ N/m: search 3–5) at 50 000 N/m: SE 20 000 is
        // 20 000/(50 000 ln 10) = 0.1737 decades, the interval
        // 4.699 ± 0.340 reaches 5.039, beyond the upper bound; SE 15 000
        // (0.1303 decades, ± 0.255) stays inside, at 4.954.
        let (problem, out) = crate::synth::spring_mass_fitted(6);
        let mut specs = problem.specs().to_vec();
        for s in specs.iter_mut().filter(|s| s.name == "k") {
            s.scale = takeoff_model::Scale::Log;
        }
        for (se, leaves) in [(20_000.0, true), (15_000.0, false)] {
            let mut result = out.result.clone();
            for (name, r) in result.parameters.0.iter_mut() {
                if name == "k" {
                    r.value = 50_000.0;
                    r.stderr = Some(se);
                    r.ci95 = None;
                    r.ci95_bootstrap = None;
                    r.at_bound = false;
                }
            }
            result.profiles = Default::default();
            let v = of(&result, &specs).get("k").unwrap().clone();
            assert_eq!(
                v.reason.contains("leaves the bounds"),
                leaves,
                "SE {se}: {}",
                v.reason
            );
        }
    }
}
