//! Options shared by every command that fits: `fit`, `batch`, `diagnose`, `ladder`.

use takeoff_fit::{FitOptions, Weights};
use takeoff_io::ContactOptions;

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
}

/// The default free list of `model`: every effect parameter and the touch-down shift.
pub fn default_free(model: &takeoff_model::Model) -> Vec<String> {
    model.params()[takeoff_model::TOUCHDOWN_LEN..]
        .iter()
        .map(|s| s.name.to_string())
        .chain(std::iter::once(
            takeoff_fit::TOUCHDOWN_SHIFT.name.to_string(),
        ))
        .collect()
}

impl FitArgs {
    /// The free parameter names for `model`: the default list
    /// ([`default_free`]) changed by `--free` (see its help). Unknown names are
    /// an error that lists the model's parameters.
    pub fn free_names(&self, model: &takeoff_model::Model) -> anyhow::Result<Vec<String>> {
        let Some(list) = &self.free else {
            return Ok(default_free(model));
        };
        let known: Vec<&str> = model
            .params()
            .iter()
            .map(|s| s.name)
            .chain(std::iter::once(takeoff_fit::TOUCHDOWN_SHIFT.name))
            .collect();
        let items: Vec<(char, &str)> = list
            .iter()
            .map(|s| s.trim())
            .filter(|s| !s.is_empty())
            .map(|s| match s.chars().next() {
                Some(c @ ('+' | '-')) => (c, s[1..].trim()),
                // U+2212, the minus sign a word processor writes.
                Some('\u{2212}') => ('-', s['\u{2212}'.len_utf8()..].trim()),
                _ => ('=', s),
            })
            .collect();
        for (_, name) in &items {
            if !known.contains(name) {
                anyhow::bail!(
                    "--free: `{name}` is not a parameter of the {} model; its parameters: {}",
                    model.name(),
                    known.join(", ")
                );
            }
        }
        let plain: Vec<String> = items
            .iter()
            .filter(|(op, _)| *op == '=')
            .map(|(_, n)| n.to_string())
            .collect();
        // Only `+`/`-` items change the defaults; plain names, or none at all
        // (`--free ""`, which the fit refuses with the fix), replace them.
        let only_changes = !items.is_empty() && plain.is_empty();
        let mut free = if only_changes {
            default_free(model)
        } else {
            plain
        };
        for (op, name) in &items {
            match op {
                '+' if !free.iter().any(|f| f == name) => free.push(name.to_string()),
                '-' => free.retain(|f| f != name),
                _ => {}
            }
        }
        // In the model's order, the shift last, whatever order they were named in.
        free.sort_by_key(|f| known.iter().position(|k| k == f));
        free.dedup();
        Ok(free)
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
        // Finite and at most 1000 each: only their ratio matters, and a
        // weight like 1e308 overflows the residuals' squares.
        if !(fx >= 0.0 && fy >= 0.0 && fx + fy > 0.0 && fx <= 1000.0 && fy <= 1000.0) {
            return Err(anyhow::anyhow!(
                "--weights {}: expected two non-negative numbers FX,FY of at most 1000, not both 0, e.g. --weights 1,2",
                self.weights
            ));
        }
        Ok(Weights { fx, fy })
    }

    /// Checks every size option against a stated bound and the memory the
    /// machine can hold ([`super::limits`]), before any work.
    pub fn check_limits(&self) -> anyhow::Result<()> {
        use super::limits::{count, memory};
        // Memory first: the estimate says more than the bound.
        memory(
            "population",
            self.population,
            self.population as f64,
            320.0,
            "individuals",
            |n| {
                format!(
                    "give --population {:.0} or less (the default is 100)",
                    n.floor().min(100_000.0)
                )
            },
        )?;
        memory(
            "bootstrap",
            self.bootstrap,
            self.bootstrap as f64,
            256.0,
            "replicates",
            |n| {
                format!(
                    "give --bootstrap {:.0} or less (the default is 200)",
                    n.floor().min(100_000.0)
                )
            },
        )?;
        count(
            "population",
            self.population,
            4,
            100_000,
            "a larger GA does not find a better minimum and takes days; the default is 100",
        )?;
        count(
            "generations",
            self.generations,
            1,
            100_000,
            "each generation simulates the whole population; the default is 40",
        )?;
        count(
            "bootstrap",
            self.bootstrap,
            0,
            100_000,
            "each replicate is a refit; 200, the default, gives the 95% intervals to about 1%",
        )?;
        count(
            "starts",
            self.starts,
            1,
            1000,
            "each start is a refinement; the default is 6",
        )?;
        count(
            "restarts",
            self.restarts,
            0,
            1000,
            "each restart is a whole fit; 3 shows the spread",
        )?;
        count(
            "patience",
            self.patience,
            1,
            100_000,
            "the budget per start is this × (free parameters + 1) simulations; the default is 30",
        )?;
        if let Some(p) = self.plate {
            count("plate", p, 1, 10_000, "plates are counted from 1")?;
        }
        if let Some(c) = self.contact {
            count("contact", c, 1, 1_000_000, "contacts are counted from 1")?;
        }
        Ok(())
    }

    /// The fit options.
    pub fn options(&self) -> anyhow::Result<FitOptions> {
        self.check_limits()?;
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
        if self.starts == 0 {
            anyhow::bail!("--starts 0: give at least 1 (the GA's best alone)");
        }
        o.lm_starts = self.starts;
        o.restarts = self.restarts;
        if !(self.margin >= 0.0 && self.margin <= 0.5) {
            anyhow::bail!("--margin {} s: choose between 0 and 0.5 s", self.margin);
        }
        Ok(o)
    }

    /// How the touch-down state is checked against the record.
    pub fn touchdown_check(&self) -> anyhow::Result<takeoff_fit::touchdown_check::CheckOptions> {
        if !(self.angle_tolerance > 0.0 && self.angle_tolerance.is_finite()) {
            anyhow::bail!(
                "--angle-tolerance {}: give a positive number of degrees, e.g. 3",
                self.angle_tolerance
            );
        }
        if !(self.vy_tolerance > 0.0 && self.vy_tolerance.is_finite()) {
            anyhow::bail!(
                "--vy-tolerance {}: give a positive velocity in m/s, e.g. 0.15",
                self.vy_tolerance
            );
        }
        Ok(takeoff_fit::touchdown_check::CheckOptions {
            angle_of_attack_deg: self.angle_tolerance,
            vy_m_s: self.vy_tolerance,
            symmetric_stance: self.symmetric_stance,
        })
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
        w.fit.free_names(&model)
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
