//! Options shared by every command that fits: `fit`, `batch`, `diagnose`, `ladder`.

use takeoff_fit::{FitOptions, Weights};
use takeoff_io::ContactOptions;

/// Fitting options.
#[derive(Debug, Clone, clap::Args)]
pub struct FitArgs {
    /// Parameters to fit, comma-separated (default: every effect parameter and
    /// touchdown_shift_s, the alignment of the model's touch-down with the
    /// detected one; touch-down parameters stay fixed unless named here).
    #[arg(long, value_name = "NAMES", value_delimiter = ',')]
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
    /// Levenberg–Marquardt evaluation budget per start, as a multiple of (free parameters + 1).
    #[arg(long, value_name = "N", default_value_t = 30)]
    pub patience: usize,
    /// For a C3D or OpenSim trial: the force plate to read, counted from 1 (default:
    /// the plate with the largest vertical impulse, i.e. the take-off).
    #[arg(long, value_name = "N")]
    pub plate: Option<usize>,
    /// For a C3D trial: the direction of travel as a lab axis, e.g. `+y` or
    /// `-x` (default: inferred from the markers, else the plate's long axis).
    #[arg(long, value_name = "AXIS")]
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
}

impl FitArgs {
    /// The free parameter names for `model`.
    pub fn free_names(&self, model: &takeoff_model::Model) -> Vec<String> {
        match &self.free {
            Some(list) => list
                .iter()
                .map(|s| s.trim().to_string())
                .filter(|s| !s.is_empty())
                .collect(),
            None => model.params()[takeoff_model::TOUCHDOWN_LEN..]
                .iter()
                .map(|s| s.name.to_string())
                .chain(std::iter::once(
                    takeoff_fit::TOUCHDOWN_SHIFT.name.to_string(),
                ))
                .collect(),
        }
    }

    /// The residual weights.
    pub fn weights(&self) -> anyhow::Result<Weights> {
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
        if !(fx >= 0.0 && fy >= 0.0 && fx + fy > 0.0) {
            return Err(bad());
        }
        Ok(Weights { fx, fy })
    }

    /// The fit options.
    pub fn options(&self) -> anyhow::Result<FitOptions> {
        let mut o = FitOptions::new(self.seed);
        o.bootstrap = self.bootstrap;
        o.ga.population = self.population;
        o.ga.generations = self.generations;
        o.ga.validate()
            .map_err(|e| anyhow::anyhow!("GA settings: {e}"))?;
        o.record_timing = self.timing;
        if self.patience == 0 {
            anyhow::bail!("--patience 0: give at least 1");
        }
        o.lm_patience = self.patience;
        if !(self.margin >= 0.0 && self.margin <= 0.5) {
            anyhow::bail!("--margin {} s: choose between 0 and 0.5 s", self.margin);
        }
        Ok(o)
    }

    /// C3D reading options.
    pub fn c3d(&self) -> anyhow::Result<takeoff_io::C3dOptions> {
        let travel = match &self.travel {
            Some(t) => Some(
                t.parse::<takeoff_io::TravelDirection>()
                    .map_err(|e| anyhow::anyhow!("--travel {t}: {e}"))?,
            ),
            None => None,
        };
        Ok(takeoff_io::C3dOptions {
            plate: self.plate,
            travel,
        })
    }

    /// Text and OpenSim reading options: `--columns`, `--rate`, `--delimiter`.
    pub fn text(&self) -> anyhow::Result<takeoff_io::TextOptions> {
        let columns = match &self.columns {
            Some(c) => Some(
                c.parse::<takeoff_io::ColumnMap>()
                    .map_err(|e| anyhow::anyhow!("--columns {c}: {e}"))?,
            ),
            None => None,
        };
        let delimiter = match &self.delimiter {
            Some(d) => Some(
                d.parse::<takeoff_io::Delimiter>()
                    .map_err(|e| anyhow::anyhow!("--delimiter {e}"))?,
            ),
            None => None,
        };
        Ok(takeoff_io::TextOptions {
            delimiter,
            columns,
            rate_hz: self.rate,
        })
    }

    /// Contact detection options.
    pub fn contact(&self) -> anyhow::Result<ContactOptions> {
        if let Some(b) = self.baseline.filter(|b| !b.is_finite()) {
            anyhow::bail!(
                "--baseline {b}: give the unloaded plate's force in N, e.g. --baseline 0"
            );
        }
        Ok(ContactOptions {
            which: self.contact,
            baseline_n: self.baseline,
            ..ContactOptions::default()
        })
    }
}
