//! The options that choose a model and set its parameters, shared by every
//! command: `--model`, `--effects`, `--set NAME=VALUE`.

pub use takeoff_app::parse_sets;
use takeoff_app::ModelSpec;

/// Model selection and parameter values.
#[derive(Debug, Clone, clap::Args)]
pub struct ModelArgs {
    /// A preset: spring-mass, spring-mass-lengthening or two-mass (or a comma-separated
    /// list of effects, as --effects takes). Default: two-mass, for every command that
    /// takes it.
    #[arg(long, value_name = "MODEL", conflicts_with = "effects")]
    pub model: Option<String>,
    /// A comma-separated list of effects instead of a preset, e.g.
    /// `leg-spring,leg-lengthening,cop-shift`, in any order (the same set is
    /// the same model). Known: leg-spring, leg-lengthening, swing-mass,
    /// cop-shift, leg-damping, stiffening-spring.
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    pub effects: Option<Vec<String>>,
    /// Set a parameter, in the unit of its name or declaration (repeatable):
    /// `--set k=15000 --set angle_of_attack_deg=62`.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
}

impl ModelArgs {
    /// The model these options name (none: the command's default).
    pub fn spec(&self) -> ModelSpec {
        ModelSpec {
            model: self.model.clone(),
            effects: self.effects.clone(),
        }
    }

    /// The `--set` values, parsed.
    pub fn sets(&self) -> anyhow::Result<Vec<(String, f64)>> {
        parse_sets(&self.set)
    }
}
