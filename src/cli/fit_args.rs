//! Options shared by every command that fits: `fit`, `batch`, `diagnose`, `ladder`.

use super::take_off::TakeOffArg;
use takeoff_app::{FitOptions, ModelSpec, ReadSettings};

/// Fitting options.
#[derive(Debug, Clone, clap::Args)]
pub struct FitArgs {
    /// Parameters to fit, comma-separated. The default: every effect parameter and
    /// touchdown_shift_s (the alignment of the model's touch-down with the detected
    /// one); the touch-down parameters stay fixed. `+NAME` adds to the default list
    /// (`--free +angle_of_attack_deg,+vy_m_s`), `-NAME` removes from it
    /// (`--free -touchdown_shift_s`), plain names replace it (`--free k,eps`: only
    /// those); plain names and `+`/`-` together start from the plain names.
    #[arg(
        long,
        value_name = "NAMES",
        value_delimiter = ',',
        allow_hyphen_values = true
    )]
    pub free: Option<Vec<String>>,
    /// Seed of the genetic algorithm and the bootstrap: the same seed gives the same result.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Block-bootstrap replicates for the parameter intervals (0 to skip).
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub bootstrap: usize,
    /// Weights of the Fx and Fy residuals, `FX,FY`.
    #[arg(long, value_name = "FX,FY", default_value = "1,1")]
    pub weights: String,
    /// Compare the forces up to this long after the measured take-off (s).
    #[arg(long, value_name = "SECONDS", default_value_t = 0.03)]
    pub margin: f64,
    /// GA population size.
    #[arg(long, value_name = "N", default_value_t = takeoff_fit::GaSettings::DEFAULT.population)]
    pub population: usize,
    /// GA generations.
    #[arg(long, value_name = "N", default_value_t = takeoff_fit::GaSettings::DEFAULT.generations)]
    pub generations: usize,
    /// Levenberg–Marquardt starts from the GA: its individuals are grouped into
    /// basins, and the best two of the best basin and the best of each next one
    /// are refined, N in all (1: the GA's best alone). The result lists the
    /// distinct minima they end in (`minima`).
    #[arg(long, value_name = "N", default_value_t = takeoff_fit::DEFAULT_LM_STARTS)]
    pub starts: usize,
    /// Rerun the whole fit (GA and refinements) N more times with the seeds
    /// seed+1 … seed+N: the result keeps the best minimum of all runs and reports
    /// the spread of the runs' optima (`restarts`: the RMSE and each free
    /// parameter's range, how many runs reached the best). Applies to every fit
    /// the command runs.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub restarts: usize,
    /// Levenberg–Marquardt evaluation budget per start, as a multiple of (free parameters + 1).
    #[arg(long, value_name = "N", default_value_t = 30)]
    pub patience: usize,
    /// For a C3D or OpenSim trial: the force plate to read, counted from 1 (default:
    /// the plate with the largest vertical impulse, i.e. the take-off).
    #[arg(long, value_name = "N")]
    pub plate: Option<usize>,
    /// For a C3D trial: the direction of travel as a lab axis, e.g. `+y` or
    /// `-x` (default: inferred from the markers, else the plate's long axis).
    #[arg(long, value_name = "AXIS", allow_hyphen_values = true)]
    pub travel: Option<String>,
    /// For a text or OpenSim file: which columns hold the time and the forces,
    /// `time=NAME[:s|ms|frame],fx=[-]NAME[*FACTOR][:N|kN|daN|lbf],fy=…`, names
    /// in any case, e.g. `time=Time:frame,fx=Fx,fy=Fy` (fx fore-aft, + forward;
    /// fy vertical, + up; `-` flips a sign; see docs/formats.md).
    #[arg(long, value_name = "MAPPING")]
    pub columns: Option<String>,
    /// The sampling rate in Hz, for `--columns` with time in frames
    /// (`time=NAME:frame`) or without a time column.
    #[arg(long, value_name = "HZ")]
    pub rate: Option<f64>,
    /// For a text file: the separator, `comma`, `tab` or `semicolon` (default:
    /// detected from the header line).
    #[arg(long, value_name = "SEP")]
    pub delimiter: Option<String>,
    /// Which contact to use when the recording holds several (1 = first).
    #[arg(long, value_name = "N")]
    pub contact: Option<usize>,
    /// The unloaded plate's force in N, for a plate zeroed before the trial
    /// (`--baseline 0`): not estimated from the flight, and a contact cut off
    /// by the start or end of the record is used, with a warning.
    #[arg(long, value_name = "NEWTONS", allow_negative_numbers = true)]
    pub baseline: Option<f64>,
    /// Record the wall time in the result (it then differs between reruns).
    #[arg(long)]
    pub timing: bool,
    /// Warn when an estimate from the record differs from the given angle of
    /// attack by more than this (deg).
    #[arg(long, value_name = "DEG", default_value_t = takeoff_fit::touchdown_check::ANGLE_TOLERANCE_DEG)]
    pub angle_tolerance: f64,
    /// Warn when an estimate from the record differs from the given vy by more than this (m/s).
    #[arg(long, value_name = "M_S", default_value_t = takeoff_fit::touchdown_check::VY_TOLERANCE_M_S)]
    pub vy_tolerance: f64,
    /// The stance is symmetric (running, hopping: the c.g. leaves as fast as it
    /// lands), so the vertical impulse gives vy; not for a take-off.
    #[arg(long)]
    pub symmetric_stance: bool,
    /// When the model's foot leaves the ground: when the vertical GRF returns to
    /// zero, or the paper's criterion, when the leg force does (the two differ
    /// only with a swing mass; docs/physics.md §2.6).
    #[arg(long, value_name = "CRITERION", value_enum, default_value_t = TakeOffArg::GroundForce)]
    pub take_off: TakeOffArg,
}

impl FitArgs {
    /// The residual weights `FX,FY` as two numbers (checked by the app crate).
    pub fn weights(&self) -> anyhow::Result<[f64; 2]> {
        let parts: Vec<&str> = self.weights.split(',').collect();
        let bad = || {
            anyhow::anyhow!(
                "--weights {}: expected two non-negative numbers FX,FY, e.g. --weights 1,2",
                self.weights
            )
        };
        if parts.len() != 2 {
            return Err(bad());
        }
        let fx: f64 = parts[0].trim().parse().map_err(|_| bad())?;
        let fy: f64 = parts[1].trim().parse().map_err(|_| bad())?;
        Ok([fx, fy])
    }

    /// The fitting options of these arguments with the model `model`.
    pub fn options(&self, model: ModelSpec) -> anyhow::Result<FitOptions> {
        Ok(FitOptions {
            model,
            free: self.free.clone(),
            seed: self.seed,
            bootstrap: self.bootstrap,
            weights: self.weights()?,
            margin_s: self.margin,
            population: self.population,
            generations: self.generations,
            starts: self.starts,
            restarts: self.restarts,
            patience: self.patience,
            timing: self.timing,
            angle_tolerance_deg: self.angle_tolerance,
            vy_tolerance_m_s: self.vy_tolerance,
            symmetric_stance: self.symmetric_stance,
            profile: Vec::new(),
            profile_points: takeoff_fit::profile::ProfileOptions::DEFAULT.points,
            takeoff: self.take_off.into(),
        })
    }

    /// How to read the trial: these reading options, and `set` (`--set`, parsed).
    pub fn read_settings(&self, set: Vec<(String, f64)>) -> ReadSettings {
        ReadSettings {
            plate: self.plate,
            travel: self.travel.clone(),
            columns: self.columns.clone(),
            rate_hz: self.rate,
            delimiter: self.delimiter.clone(),
            contact: self.contact,
            baseline_n: self.baseline,
            set,
            meta: takeoff_io::TrialMeta::default(),
        }
    }

    /// Checks every size option before any work.
    pub fn check_limits(&self) -> anyhow::Result<()> {
        self.options(ModelSpec::default())?.check_limits()?;
        self.read_settings(Vec::new()).check_limits()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Wrap {
        #[command(flatten)]
        fit: FitArgs,
    }

    /// The free list of the two-mass model for `takeoff … ARGS`.
    fn free(args: &[&str]) -> anyhow::Result<Vec<String>> {
        let w = Wrap::try_parse_from(std::iter::once("t").chain(args.iter().copied())).unwrap();
        let model = takeoff_model::Model::preset("two-mass").unwrap();
        w.fit.options(ModelSpec::default())?.free_names(&model)
    }

    const DEFAULT: [&str; 10] = [
        "k",
        "eps",
        "mu",
        "lambda",
        "c",
        "d",
        "nu",
        "v2",
        "v2_angle_deg",
        "touchdown_shift_s",
    ];

    #[test]
    fn without_free_the_effect_parameters_and_the_shift_are_free() {
        assert_eq!(free(&[]).unwrap(), DEFAULT);
    }

    // Before issue 12, `--free angle_of_attack_deg` silently fixed k at its
    // default: a plain list still replaces, `+` adds, `-` removes.
    #[test]
    fn plus_adds_to_the_defaults_and_minus_removes() {
        let f = free(&["--free", "+angle_of_attack_deg,+vy_m_s"]).unwrap();
        let mut expected: Vec<&str> = vec!["vy_m_s", "angle_of_attack_deg"];
        expected.extend(DEFAULT);
        assert_eq!(f, expected, "model order: touch-down first, shift last");
        let f = free(&["--free", "-touchdown_shift_s"]).unwrap();
        assert_eq!(f, DEFAULT[..9]);
        let f = free(&["--free", "angle_of_attack_deg"]).unwrap();
        assert_eq!(f, ["angle_of_attack_deg"]);
        let f = free(&["--free", "k,eps,+vy_m_s,-eps"]).unwrap();
        assert_eq!(f, ["vy_m_s", "k"]);
        // The minus sign U+2212 as a word processor writes it.
        let f = free(&["--free", "\u{2212}touchdown_shift_s"]).unwrap();
        assert_eq!(f, DEFAULT[..9]);
    }

    #[test]
    fn an_unknown_name_is_an_error_that_lists_the_parameters() {
        let e = free(&["--free", "+alpha"]).unwrap_err().to_string();
        assert!(
            e.contains("`alpha` is not a parameter of the two-mass model"),
            "{e}"
        );
        assert!(
            e.contains("mass_kg, vx_m_s, vy_m_s, leg_length_m, angle_of_attack_deg, k, eps"),
            "{e}"
        );
        assert!(e.ends_with("touchdown_shift_s"), "{e}");
    }
}
