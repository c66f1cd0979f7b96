//! Choosing a model and setting its parameters: `--model`, `--effects`, `--set
//! NAME=VALUE` of every command.

use anyhow::{bail, Context as _};
use takeoff_model::{Model, Registry};

/// A model by name: a preset, or a list of effects. Neither: the command's default.
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct ModelSpec {
    /// A preset: `spring-mass`, `spring-mass-lengthening` or `two-mass` (or a
    /// comma-separated list of effects).
    pub model: Option<String>,
    /// A list of effects instead of a preset, e.g. `leg-spring,leg-lengthening,cop-shift`,
    /// in any order (the same set is the same model); `discovered:FILE.json` adds the
    /// effect `takeoff diagnose --save-effect` wrote. Known: leg-spring, leg-lengthening,
    /// swing-mass, cop-shift, leg-damping, stiffening-spring.
    pub effects: Option<Vec<String>>,
}

/// A model with a full parameter vector and which values were defaulted.
pub struct Resolved {
    /// The model.
    pub model: Model,
    /// Parameter values in the model's order.
    pub params: Vec<f64>,
    /// Names of the parameters that took their declared default.
    pub defaulted: Vec<&'static str>,
}

/// Parses `NAME=VALUE` pairs.
pub fn parse_sets(sets: &[String]) -> anyhow::Result<Vec<(String, f64)>> {
    sets.iter()
        .map(|s| {
            let (name, value) = s
                .split_once('=')
                .with_context(|| format!("--set {s}: expected NAME=VALUE, for example --set k=15000"))?;
            let v: f64 = value.trim().parse().with_context(|| {
                format!("--set {s}: `{value}` is not a number (use a dot for decimals: --set k=14600.5)")
            })?;
            if !v.is_finite() {
                bail!("--set {s}: the value must be finite");
            }
            Ok((name.trim().to_string(), v))
        })
        .collect()
}

/// The effect names of `list` with every `discovered:FILE.json` read and
/// registered under its effect's name, and the registry holding them.
pub fn with_discovered(list: &[String]) -> anyhow::Result<(Vec<String>, Registry)> {
    let mut registry = Registry::builtin();
    let mut names = Vec::with_capacity(list.len());
    for item in list {
        let item = item.trim();
        let Some(file) = item.strip_prefix("discovered:") else {
            names.push(item.to_string());
            continue;
        };
        let path = std::path::Path::new(file);
        let text = std::fs::read_to_string(path).with_context(|| {
            format!(
                "--effects {item}: cannot read {} (write one with `takeoff diagnose TRIAL --save-effect {}`)",
                path.display(),
                path.display()
            )
        })?;
        let spec: takeoff_model::DiscoveredSpec = serde_json::from_str(&text).map_err(|e| {
            anyhow::anyhow!(
                "{}:{}:{}: not a discovered effect ({e}); the file `takeoff diagnose --save-effect` writes has `variable`, `shape`, `amplitude` and `amplitude_limit`",
                path.display(),
                e.line(),
                e.column()
            )
        })?;
        let effect = takeoff_model::Discovered::new(spec)
            .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        names.push(takeoff_model::Effect::name(&effect).to_string());
        registry.register(std::sync::Arc::new(effect));
    }
    Ok((names, registry))
}

impl ModelSpec {
    /// A preset by name (`two-mass`).
    pub fn preset(name: &str) -> ModelSpec {
        ModelSpec {
            model: Some(name.to_string()),
            effects: None,
        }
    }

    /// A list of effects (`leg-spring,leg-lengthening,cop-shift`).
    pub fn effects(list: &[&str]) -> ModelSpec {
        ModelSpec {
            model: None,
            effects: Some(list.iter().map(|s| s.to_string()).collect()),
        }
    }

    /// Whether it names a model (else the command's default is used).
    pub fn is_given(&self) -> bool {
        self.model.is_some() || self.effects.is_some()
    }

    /// The model named (`default` when neither a preset nor effects are given). A
    /// preset name may also be a list of effects (`--model leg-spring,cop-shift`), and
    /// an effect list may hold `discovered:FILE.json`.
    pub fn model(&self, default: &str) -> anyhow::Result<Model> {
        match (&self.model, &self.effects) {
            (_, Some(list)) => {
                let (names, registry) = with_discovered(list)?;
                Ok(Model::from_effect_names(&names, &registry)?)
            }
            (Some(name), None) => match Model::preset(name) {
                Ok(m) => Ok(m),
                // `--model leg-spring,cop-shift` (or one effect): the same spec as `--effects`.
                Err(_)
                    if name.contains(',')
                        || name.starts_with("discovered:")
                        || Registry::builtin().get(name.trim()).is_ok() =>
                {
                    let list: Vec<String> = name.split(',').map(str::to_string).collect();
                    let (names, registry) = with_discovered(&list)?;
                    Ok(Model::from_effect_names(&names, &registry)?)
                }
                Err(e) => Err(e.into()),
            },
            (None, None) => Ok(Model::preset(default)?),
        }
    }

    /// The model and its parameters: defaults, then `base` (e.g. a trial's touch-down
    /// state), then `sets` (`--set`). Checks bounds.
    pub fn resolve(
        &self,
        default: &str,
        base: &[(String, f64)],
        sets: &[(String, f64)],
    ) -> anyhow::Result<Resolved> {
        let model = self.model(default)?;
        let mut params = model.defaults();
        let mut given = vec![false; params.len()];
        for (name, value) in base.iter().chain(sets.iter()) {
            let i = model
                .index_of(name)
                .map_err(|e| anyhow::anyhow!("{e}{}", suggestion(name, &model)))?;
            params[i] = *value;
            given[i] = true;
        }
        model.check(&params)?;
        let defaulted = model
            .params()
            .iter()
            .zip(&given)
            .filter(|(_, g)| !**g)
            .map(|(s, _)| s.name)
            .collect();
        Ok(Resolved {
            model,
            params,
            defaulted,
        })
    }
}

/// " (did you mean `x`?)" for the closest parameter name, if any is close.
fn suggestion(name: &str, model: &Model) -> String {
    let best = model
        .params()
        .iter()
        .map(|s| (edit_distance(name, s.name), s.name))
        .min();
    match best {
        Some((d, n)) if d <= 3 => format!(" (did you mean `{n}`?)"),
        _ => String::new(),
    }
}

/// Levenshtein distance, for "did you mean" hints.
fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_parse_and_bad_ones_say_how_to_fix_them() {
        let ok = parse_sets(&["k=15000".into(), " eps = 0.003 ".into()]).unwrap();
        assert_eq!(
            ok,
            vec![("k".to_string(), 15000.0), ("eps".to_string(), 0.003)]
        );
        let e = parse_sets(&["k:15000".into()]).unwrap_err().to_string();
        assert!(e.contains("NAME=VALUE"), "{e}");
        let e = parse_sets(&["k=15,5".into()]).unwrap_err().to_string();
        assert!(e.contains("dot"), "{e}");
    }

    #[test]
    fn misspelt_parameters_get_a_suggestion() {
        let m = Model::preset("two-mass").unwrap();
        assert_eq!(suggestion("lamda", &m), " (did you mean `lambda`?)");
        assert_eq!(suggestion("zzzzzzzzzz", &m), "");
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }
}
