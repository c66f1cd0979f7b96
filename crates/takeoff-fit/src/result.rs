//! The result of a fit, serialisable (schema in docs/formats.md).

use crate::experimental::Experimental;
use crate::termination::Termination;
use serde::{Deserialize, Serialize};

/// One parameter of a fitted model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParamResult {
    /// Value in the declared unit.
    pub value: f64,
    /// Declared unit.
    pub unit: String,
    /// True when fitted, false when held fixed.
    pub free: bool,
    /// Standard error from the Jacobian (assumes white residuals); `null`
    /// when fixed, at a bound, or not identifiable.
    pub stderr: Option<f64>,
    /// 95% interval from the Jacobian (±1.96 standard errors on the search scale).
    pub ci95: Option<[f64; 2]>,
    /// 95% interval from the moving-block bootstrap (percentiles), if run.
    pub ci95_bootstrap: Option<[f64; 2]>,
    /// True when the value lies on (within 1e-4 of the range of) a bound.
    pub at_bound: bool,
    /// Why there is no error bar, or other remarks.
    pub note: Option<String>,
    /// Where the value came from; `null` in documents written before it existed.
    #[serde(default)]
    pub source: Option<ParamSource>,
}

/// Where a parameter's value came from (`parameters.NAME.source` of a fit).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ParamSource {
    /// The trial's sidecar JSON.
    Sidecar,
    /// The C3D file (its stored body mass).
    C3d,
    /// Given for the run: `--set`, or a squad manifest's row.
    Set,
    /// Estimated from the record.
    Estimated,
    /// Fitted (a free parameter).
    Fitted,
    /// The parameter's declared default.
    Default,
}

impl ParamSource {
    /// Its name as serialised.
    pub fn as_str(self) -> &'static str {
        match self {
            ParamSource::Sidecar => "sidecar",
            ParamSource::C3d => "c3d",
            ParamSource::Set => "set",
            ParamSource::Estimated => "estimated",
            ParamSource::Fitted => "fitted",
            ParamSource::Default => "default",
        }
    }
}

/// Parameters in the model's order, serialised as a JSON object name → result.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Parameters(pub Vec<(String, ParamResult)>);

impl Parameters {
    /// The result of parameter `name`.
    pub fn get(&self, name: &str) -> Option<&ParamResult> {
        self.0.iter().find(|(n, _)| n == name).map(|(_, r)| r)
    }
    /// Value of parameter `name`.
    pub fn value(&self, name: &str) -> Option<f64> {
        self.get(name).map(|r| r.value)
    }
    /// Values in order.
    pub fn values(&self) -> Vec<f64> {
        self.0.iter().map(|(_, r)| r.value).collect()
    }
}

impl Serialize for Parameters {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl<'de> Deserialize<'de> for Parameters {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        ordered_entries(d, "an object of parameter results").map(Parameters)
    }
}

/// The entries of a JSON object in the order the file gives them (the
/// model's order, which a map type would lose), each value a `T`; `expecting`
/// names what a value of another kind should have been. Hand-written because
/// serde's maps do not keep order without a map crate's feature for this one
/// use.
fn ordered_entries<'de, D: serde::Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
    expecting: &'static str,
) -> Result<Vec<(String, T)>, D::Error> {
    struct V<T>(&'static str, std::marker::PhantomData<T>);
    impl<'de, T: Deserialize<'de>> serde::de::Visitor<'de> for V<T> {
        type Value = Vec<(String, T)>;
        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str(self.0)
        }
        fn visit_map<A: serde::de::MapAccess<'de>>(
            self,
            mut a: A,
        ) -> Result<Self::Value, A::Error> {
            let mut out = Vec::new();
            while let Some((k, v)) = a.next_entry::<String, T>()? {
                out.push((k, v));
            }
            Ok(out)
        }
    }
    d.deserialize_map(V(expecting, std::marker::PhantomData))
}

/// A pair of strongly correlated free parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CorrelatedPair {
    /// First parameter.
    pub a: String,
    /// Second parameter.
    pub b: String,
    /// Correlation coefficient.
    pub rho: f64,
}

/// Correlations of the free, interior parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Correlation {
    /// Parameter names (rows and columns).
    pub names: Vec<String>,
    /// Correlation matrix (row-major, as nested arrays).
    pub matrix: Vec<Vec<f64>>,
    /// Pairs with |ρ| > 0.9.
    pub flagged: Vec<CorrelatedPair>,
}

/// One local refinement start.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StartReport {
    /// Cost (sum of squared residuals in body weights) at the GA individual.
    pub start_cost: f64,
    /// Cost after Levenberg–Marquardt.
    pub cost: f64,
    /// Residual evaluations of this refinement.
    pub evaluations: usize,
    /// Why it stopped.
    pub termination: Termination,
    /// Converged?
    pub converged: bool,
}

/// Values by name in a fixed order, serialised as a JSON object name → value.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NamedValues<T>(pub Vec<(String, T)>);

impl<T: Copy> NamedValues<T> {
    /// The value of `name`.
    pub fn get(&self, name: &str) -> Option<T> {
        self.0.iter().find(|(n, _)| n == name).map(|(_, v)| *v)
    }
}

impl<T: Serialize> Serialize for NamedValues<T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for NamedValues<T> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        ordered_entries(d, "an object of values by name").map(NamedValues)
    }
}

/// Where a local refinement started.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StartSource {
    /// The best individual (or the runner-up) of a cluster of the GA's
    /// individuals: one basin of the cost.
    GaCluster,
    /// A full parameter vector given by the caller (a smaller model's optimum, say).
    WarmStart,
    /// The parameters a refinement alone started from (no GA).
    Given,
}

/// One start that ended in a minimum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct MinimumStart {
    /// Seed of the run it belongs to (the fit's seed, or a restart's).
    pub seed: u64,
    /// Where it started.
    pub source: StartSource,
    /// Which one of its kind, from 1: the GA cluster (1 = the cluster of the
    /// GA's best) or the warm start.
    pub index: usize,
}

/// One distinct local minimum the refinements ended in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Minimum {
    /// Sum of squared residuals (body weights) at its best end point.
    pub cost: f64,
    /// RMSE over both components there (N).
    #[serde(rename = "rmse_N")]
    pub rmse_n: f64,
    /// The free parameters' values there, in the declared units.
    pub parameters: NamedValues<f64>,
    /// How many starts ended in it.
    pub starts: usize,
    /// True when its cost cannot be told from the best's (the difference is
    /// within the 95% threshold of a χ² test with one degree of freedom on the
    /// noise variance the best residual holds); the best's is `true`.
    pub equal_to_best: bool,
    /// Where those starts came from, in the order they were refined.
    pub from: Vec<MinimumStart>,
}

/// The spread of the optimum over complete reruns with other seeds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RestartsReport {
    /// The seeds of every run, the fit's own first.
    pub seeds: Vec<u64>,
    /// The seed of the run whose best minimum is the result.
    pub best_seed: u64,
    /// How many runs ended (with their best) in the overall best minimum.
    pub reached_best: usize,
    /// The RMSE of each run's best minimum, [lowest, highest] (N).
    #[serde(rename = "rmse_N")]
    pub rmse_n: [f64; 2],
    /// Per free parameter, [lowest, highest] over the runs' best minima.
    pub parameters: NamedValues<[f64; 2]>,
}

/// The settings a fit ran with (recorded so that a rerun can be verified).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitSettingsRecord {
    /// GA settings.
    pub ga: crate::ga::GaSettings,
    /// Number of Levenberg–Marquardt starts from the GA's clusters (two in
    /// the best one, one in each of the next), warm starts not counted.
    pub lm_starts: usize,
    /// Bootstrap replicates (0: none).
    pub bootstrap_replicates: usize,
    /// Bootstrap block length (s).
    pub bootstrap_block_s: f64,
    /// Residual weights.
    pub weights: crate::problem::Weights,
    /// Samples after the measured take-off that are compared too (s).
    pub margin_s: f64,
    /// Integrator settings.
    pub simulation: takeoff_model::SimSettings,
}

/// Summary numbers of the fitted model's simulation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelSummary {
    /// Did the fitted model take off?
    pub took_off: bool,
    /// Model contact time (s).
    pub contact_time_s: Option<f64>,
    /// Model jump distance (m).
    pub x_jump_m: Option<f64>,
    /// Model take-off velocity [vx, vy] (m/s).
    pub takeoff_velocity_m_s: Option<[f64; 2]>,
    /// Maximum leg shortening (m).
    pub dr_max_m: f64,
    /// Active peak (N).
    #[serde(rename = "f_max_N")]
    pub f_max_n: f64,
    /// Passive peak (N).
    #[serde(rename = "passive_peak_N")]
    pub passive_peak_n: Option<f64>,
}

/// Everything a fit produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitResult {
    /// Tool that produced it.
    pub tool: String,
    /// Its version.
    pub tool_version: String,
    /// Model name.
    pub model: String,
    /// Its effects, in order.
    pub effects: Vec<String>,
    /// The definitions of the discovered forces among `effects` (none for a
    /// model of the library's effects only), so that the document rebuilds
    /// its model on its own (`takeoff report`, a ladder's rungs).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub discovered_effects: Vec<takeoff_model::DiscoveredSpec>,
    /// Random seed of the GA and the bootstrap.
    pub seed: u64,
    /// Checksum of the input data.
    pub input_checksum: String,
    /// Every parameter, fixed and free.
    pub parameters: Parameters,
    /// Names of the free parameters.
    pub free: Vec<String>,
    /// Correlations of the free parameters.
    pub correlation: Correlation,
    /// Which interval reports show first, and why.
    pub uncertainty_shown_first: String,
    /// Per free parameter, whether the record determines it: `{verdict,
    /// reason}` (`crate::identifiability`); empty in documents written before it existed.
    #[serde(default)]
    pub identifiability: crate::identifiability::Identifiability,
    /// Profile likelihoods of the parameters asked for (`--profile`), by
    /// name; empty when none were.
    #[serde(default)]
    pub profiles: crate::profile::Profiles,
    /// The clip levels of a saturated plate at which the residuals were censored
    /// ([`crate::Censoring`]); `null` when no sample was (and in documents written before
    /// it existed).
    #[serde(default)]
    pub censored: Option<crate::Censoring>,
    /// Root-mean-square error over both components (N).
    #[serde(rename = "rmse_N")]
    pub rmse_n: f64,
    /// The same in body weights.
    pub rmse_bw: f64,
    /// RMSE of Fx (N).
    #[serde(rename = "rmse_fx_N")]
    pub rmse_fx_n: f64,
    /// RMSE of Fy (N).
    #[serde(rename = "rmse_fy_N")]
    pub rmse_fy_n: f64,
    /// RMSE of Fx in body weights.
    pub rmse_fx_bw: f64,
    /// RMSE of Fy in body weights.
    pub rmse_fy_bw: f64,
    /// Coefficient of determination over both components.
    pub r_squared: f64,
    /// Akaike information criterion (Gaussian likelihood of the weighted residuals).
    pub aic: f64,
    /// Bayesian information criterion.
    pub bic: f64,
    /// Compared samples per component.
    pub n_samples: usize,
    /// Free parameters.
    pub n_free: usize,
    /// True when the best minimum is reproducible: reached by at least two
    /// starts, and its best refinement converged (`termination`). A fit whose
    /// best was reached once is `false` here though its refinement converged;
    /// `status` says which.
    pub converged: bool,
    /// Why the best refinement stopped.
    pub termination: Termination,
    /// The search's outcome in words: how many starts, how many reached the
    /// best, and whether its refinement converged ("converged: best of 4
    /// starts, reached by 2", "best of 4 starts, reached once: …").
    pub status: String,
    /// Simulations of the problem run until the result was made: the GA,
    /// every refinement with its finite-difference Jacobians, the optimum
    /// (once: its residuals, forces and summary come from one simulation),
    /// the Jacobian there, and one simulation for the RMSE of each further
    /// distinct minimum (and of each restart's best that is not one). Not counted: the bootstrap's replicates (two
    /// simulations each, on copies of the problem). A problem fitted twice
    /// (a diagnosis's local and global refit of one candidate) counts both fits.
    pub n_evaluations: usize,
    /// Simulations that did not take off or diverged.
    pub n_failed_simulations: usize,
    /// GA generations run.
    pub ga_generations: usize,
    /// Best GA cost per generation.
    pub ga_history: Vec<f64>,
    /// The local refinements.
    pub starts: Vec<StartReport>,
    /// The distinct minima the refinements ended in, best first (at least
    /// the best).
    pub minima: Vec<Minimum>,
    /// The spread of the optimum over reruns with other seeds; `None` when
    /// none were asked for.
    pub restarts: Option<RestartsReport>,
    /// Settings.
    pub settings: FitSettingsRecord,
    /// Measured contact time (s).
    pub measured_contact_time_s: f64,
    /// The fitted model's take-off.
    pub model_summary: ModelSummary,
    /// Values derived from the measured forces alone (Table 1, right column).
    pub experimental: Option<Experimental>,
    /// Wall time (s); present only when asked for, since it differs between
    /// runs and would break byte-identical results.
    pub wall_time_s: Option<f64>,
}

impl FitResult {
    /// Sets every parameter's `source`: `fitted` when free, else what
    /// `fixed` says of its name (the trial's sidecar, `--set`, …), else
    /// `default`. The fit itself marks only `fitted` and `default`; the caller
    /// knows where the fixed values came from.
    pub fn label_sources(&mut self, fixed: impl Fn(&str) -> Option<ParamSource>) {
        for (name, p) in self.parameters.0.iter_mut() {
            p.source = Some(if p.free {
                ParamSource::Fitted
            } else {
                fixed(name).unwrap_or(ParamSource::Default)
            });
        }
    }

    /// Every parameter value: the model's, then `touchdown_shift_s`.
    pub fn values(&self) -> Vec<f64> {
        self.parameters.values()
    }

    /// The model's parameter vector (without the touch-down shift).
    pub fn model_values(&self) -> Vec<f64> {
        self.parameters
            .0
            .iter()
            .filter(|(n, _)| n != crate::problem::TOUCHDOWN_SHIFT.name)
            .map(|(_, r)| r.value)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_parameter_is_labelled_fitted_fixed_by_its_source_or_default() {
        // Source: `label_sources`' rule: free → fitted; fixed → what the
        // caller says of its name (the sidecar's mass here), else default.
        let (_, out) = crate::synth::spring_mass_fitted(4);
        let mut r = out.result;
        r.label_sources(|name| (name == "mass_kg").then_some(ParamSource::Sidecar));
        let source = |n: &str| r.parameters.get(n).unwrap().source;
        assert_eq!(source("k"), Some(ParamSource::Fitted));
        assert_eq!(source("mass_kg"), Some(ParamSource::Sidecar));
        assert_eq!(source("leg_length_m"), Some(ParamSource::Default));
        assert!(r.parameters.0.iter().all(|(_, p)| p.source.is_some()));
    }

    #[test]
    fn named_values_keep_the_file_s_order_and_name_what_they_expected() {
        // The order of a document's object is the model's order: kept as
        // written, not sorted.
        let v: NamedValues<f64> = serde_json::from_str(r#"{"k": 2.0, "alpha0": 1.0}"#).unwrap();
        assert_eq!(v.0, vec![("k".into(), 2.0), ("alpha0".into(), 1.0)]);
        assert_eq!(v.get("alpha0"), Some(1.0));
        assert_eq!(
            serde_json::to_string(&v).unwrap(),
            r#"{"k":2.0,"alpha0":1.0}"#
        );
        // Another kind of value is refused, naming what was expected.
        let e = serde_json::from_str::<NamedValues<f64>>("[1.0]").unwrap_err();
        assert!(e.to_string().contains("an object of values by name"), "{e}");
        let e = serde_json::from_str::<Parameters>("[1.0]").unwrap_err();
        assert!(
            e.to_string().contains("an object of parameter results"),
            "{e}"
        );
    }
}
