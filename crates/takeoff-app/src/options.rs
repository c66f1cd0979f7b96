//! The options of the commands, as plain data with the commands' defaults: how to read a
//! trial ([`ReadSettings`]), how to fit ([`FitOptions`]), diagnose ([`DiagnoseOptions`])
//! and walk a ladder ([`LadderOptions`]). Each is checked where it is used, with a message
//! that names the option as the command line spells it.

use crate::limits::{count, memory};
use crate::model::ModelSpec;
use takeoff_fit::touchdown_check::CheckOptions;
use takeoff_fit::Weights;
use takeoff_io::{ContactOptions, TrialMeta};

/// How to read a trial: the file's layout, the contact, and the values that replace the
/// sidecar's.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReadSettings {
    /// For a C3D or OpenSim trial: the force plate to read, counted from 1 (default: the
    /// plate with the largest vertical impulse, i.e. the take-off). `--plate`.
    pub plate: Option<usize>,
    /// For a C3D trial: the direction of travel as a lab axis, e.g. `+y` or `-x`
    /// (default: inferred from the markers, else the plate's long axis). `--travel`.
    pub travel: Option<String>,
    /// For a text or OpenSim file: which columns hold the time and the forces,
    /// `time=NAME[:s|ms|frame],fx=[-]NAME[*FACTOR][:N|kN|daN|lbf],fy=…` (docs/formats.md).
    /// `--columns`.
    pub columns: Option<String>,
    /// The sampling rate in Hz, for columns with time in frames or without a time
    /// column. `--rate`.
    pub rate_hz: Option<f64>,
    /// For a text file: the separator, `comma`, `tab` or `semicolon` (default: detected).
    /// `--delimiter`.
    pub delimiter: Option<String>,
    /// Which contact to use when the recording holds several (1 = first). `--contact`.
    pub contact: Option<usize>,
    /// The unloaded plate's force in N, for a plate zeroed before the trial: not
    /// estimated from the flight. `--baseline`.
    pub baseline_n: Option<f64>,
    /// Values that replace the trial's (`--set NAME=VALUE`, in the unit of the name):
    /// the touch-down values (`mass_kg`, `vx_m_s`, `vy_m_s`, `leg_length_m`,
    /// `angle_of_attack_deg`) replace the sidecar's; the others are model parameters,
    /// fixed at that value.
    pub set: Vec<(String, f64)>,
    /// Sidecar values from elsewhere (a squad manifest's row), under `set`.
    pub meta: TrialMeta,
}

impl ReadSettings {
    /// Checks the counts (`--plate`, `--contact`).
    pub fn check_limits(&self) -> anyhow::Result<()> {
        if let Some(p) = self.plate {
            count("plate", p, 1, 10_000, "plates are counted from 1")?;
        }
        if let Some(c) = self.contact {
            count("contact", c, 1, 1_000_000, "contacts are counted from 1")?;
        }
        Ok(())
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

    /// Text and OpenSim reading options: the columns, the rate, the separator.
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
            rate_hz: self.rate_hz,
        })
    }

    /// Contact detection options.
    pub fn contact(&self) -> anyhow::Result<ContactOptions> {
        if let Some(b) = self.baseline_n.filter(|b| !b.is_finite()) {
            anyhow::bail!(
                "--baseline {b}: give the unloaded plate's force in N, e.g. --baseline 0"
            );
        }
        Ok(ContactOptions {
            which: self.contact,
            baseline_n: self.baseline_n,
            ..ContactOptions::default()
        })
    }

    /// The io crate's options: the layout, the contact and the overrides (`meta` with
    /// the touch-down values of `set` over it).
    pub fn read_options(&self) -> anyhow::Result<takeoff_io::ReadOptions> {
        Ok(takeoff_io::ReadOptions {
            c3d: self.c3d()?,
            text: self.text()?,
            contact: self.contact()?,
            overrides: crate::trial::meta_overrides(&self.set, &self.meta),
        })
    }
}

/// How to fit (`takeoff fit`'s options, with its defaults).
#[derive(Debug, Clone, PartialEq)]
pub struct FitOptions {
    /// The model; default two-mass.
    pub model: ModelSpec,
    /// Parameters to fit. `None`: every effect parameter and `touchdown_shift_s` (the
    /// touch-down parameters stay fixed). `+NAME` adds to that list, `-NAME` removes from
    /// it, plain names replace it; plain names and `+`/`-` together start from the plain
    /// names. `--free`.
    pub free: Option<Vec<String>>,
    /// Seed of the genetic algorithm and the bootstrap: the same seed gives the same
    /// result. `--seed`, default 1.
    pub seed: u64,
    /// Block-bootstrap replicates for the parameter intervals (0 to skip); default 200.
    pub bootstrap: usize,
    /// Weights of the Fx and Fy residuals; default 1, 1.
    pub weights: [f64; 2],
    /// Compare the forces up to this long after the measured take-off, s; default 0.03.
    pub margin_s: f64,
    /// GA population size.
    pub population: usize,
    /// GA generations.
    pub generations: usize,
    /// Levenberg–Marquardt starts from the GA's basins.
    pub starts: usize,
    /// Reruns of the whole fit with the seeds seed+1 … seed+N; default 0.
    pub restarts: usize,
    /// Levenberg–Marquardt evaluation budget per start, × (free parameters + 1); default 30.
    pub patience: usize,
    /// Record the wall time in the result (it then differs between reruns).
    pub timing: bool,
    /// Warn when an estimate from the record differs from the given angle of attack by
    /// more than this, deg.
    pub angle_tolerance_deg: f64,
    /// Warn when an estimate from the record differs from the given vy by more than
    /// this, m/s.
    pub vy_tolerance_m_s: f64,
    /// The stance is symmetric (running, hopping), so the vertical impulse gives vy.
    pub symmetric_stance: bool,
    /// Profile likelihoods of these free parameters (`takeoff fit --profile`).
    pub profile: Vec<String>,
    /// Grid points of each profile on each side of the optimum.
    pub profile_points: usize,
    /// When the model's foot leaves the ground (`--take-off`): when the vertical GRF
    /// returns to zero (the default), or the paper's criterion, when the leg force does
    /// (docs/physics.md §2.6). The two differ only with a swing mass.
    pub takeoff: takeoff_model::TakeOff,
}

impl Default for FitOptions {
    fn default() -> FitOptions {
        FitOptions {
            model: ModelSpec::default(),
            free: None,
            seed: 1,
            bootstrap: 200,
            weights: [1.0, 1.0],
            margin_s: 0.03,
            population: takeoff_fit::GaSettings::DEFAULT.population,
            generations: takeoff_fit::GaSettings::DEFAULT.generations,
            starts: takeoff_fit::DEFAULT_LM_STARTS,
            restarts: 0,
            patience: 30,
            timing: false,
            angle_tolerance_deg: takeoff_fit::touchdown_check::ANGLE_TOLERANCE_DEG,
            vy_tolerance_m_s: takeoff_fit::touchdown_check::VY_TOLERANCE_M_S,
            symmetric_stance: false,
            profile: Vec::new(),
            profile_points: takeoff_fit::profile::ProfileOptions::DEFAULT.points,
            takeoff: takeoff_model::TakeOff::default(),
        }
    }
}

/// The default model of the commands that fit one (`fit`, `diagnose`, `batch`).
pub const DEFAULT_MODEL: &str = "two-mass";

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

impl FitOptions {
    /// The free parameter names for `model`: the default list ([`default_free`]) changed
    /// by `free`. Unknown names are an error that lists the model's parameters.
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

    /// The residual weights, checked.
    pub fn weights(&self) -> anyhow::Result<Weights> {
        let [fx, fy] = self.weights;
        // Finite and at most 1000 each: only their ratio matters, and a
        // weight like 1e308 overflows the residuals' squares.
        if !(fx >= 0.0 && fy >= 0.0 && fx + fy > 0.0 && fx <= 1000.0 && fy <= 1000.0) {
            anyhow::bail!(
                "--weights {fx},{fy}: expected two non-negative numbers FX,FY of at most 1000, not both 0, e.g. --weights 1,2"
            );
        }
        Ok(Weights { fx, fy })
    }

    /// Checks every size option against a stated bound and the memory the machine can
    /// hold ([`crate::limits`]), before any work.
    pub fn check_limits(&self) -> anyhow::Result<()> {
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
        if !self.profile.is_empty() {
            count(
                "profile-points",
                self.profile_points,
                1,
                1000,
                "each point is a refit of the other parameters",
            )?;
        }
        Ok(())
    }

    /// The fit crate's options.
    pub fn fit_options(&self) -> anyhow::Result<takeoff_fit::FitOptions> {
        self.check_limits()?;
        let mut o = takeoff_fit::FitOptions::new(self.seed);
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
        if !(self.margin_s >= 0.0 && self.margin_s <= 0.5) {
            anyhow::bail!("--margin {} s: choose between 0 and 0.5 s", self.margin_s);
        }
        Ok(o)
    }

    /// How the touch-down state is checked against the record.
    pub fn touchdown_check(&self) -> anyhow::Result<CheckOptions> {
        if !(self.angle_tolerance_deg > 0.0 && self.angle_tolerance_deg.is_finite()) {
            anyhow::bail!(
                "--angle-tolerance {}: give a positive number of degrees, e.g. 3",
                self.angle_tolerance_deg
            );
        }
        if !(self.vy_tolerance_m_s > 0.0 && self.vy_tolerance_m_s.is_finite()) {
            anyhow::bail!(
                "--vy-tolerance {}: give a positive velocity in m/s, e.g. 0.15",
                self.vy_tolerance_m_s
            );
        }
        Ok(CheckOptions {
            angle_of_attack_deg: self.angle_tolerance_deg,
            vy_m_s: self.vy_tolerance_m_s,
            symmetric_stance: self.symmetric_stance,
        })
    }

    /// The diagnosis's options with these fitting options (the refits without a
    /// bootstrap).
    pub fn diagnose_options(
        &self,
        refit: usize,
    ) -> anyhow::Result<takeoff_fit::diagnose::DiagnoseOptions> {
        let mut opts = takeoff_fit::diagnose::DiagnoseOptions::new(self.seed);
        opts.refit_top = refit;
        opts.fit = self.fit_options()?;
        opts.fit.bootstrap = 0;
        opts.touchdown = self.touchdown_check()?;
        Ok(opts)
    }
}

/// How to diagnose (`takeoff diagnose`).
#[derive(Debug, Clone, PartialEq)]
pub struct DiagnoseOptions {
    /// How the model is fitted first (its default model: two-mass).
    pub fit: FitOptions,
    /// How many of the best-screened candidates to refit; default 3.
    pub refit: usize,
}

impl Default for DiagnoseOptions {
    fn default() -> DiagnoseOptions {
        DiagnoseOptions {
            fit: FitOptions::default(),
            refit: 3,
        }
    }
}

impl DiagnoseOptions {
    /// Checks `refit` and the fitting options.
    pub fn check_limits(&self) -> anyhow::Result<()> {
        self.fit.check_limits()?;
        count(
            "refit",
            self.refit,
            0,
            100,
            "each candidate refitted is a whole fit; the default is 3",
        )
    }
}

/// How to walk a ladder (`takeoff ladder`).
#[derive(Debug, Clone, PartialEq)]
pub struct LadderOptions {
    /// The model to start from (any model spec); default spring-mass. Its `model` field
    /// of `fit` is not used.
    pub from: ModelSpec,
    /// Fit the paper's fixed ladder instead: spring-mass → spring-mass-lengthening →
    /// two-mass.
    pub paper: bool,
    /// Most effects to add; default 4.
    pub max_added: usize,
    /// How each rung is fitted.
    pub fit: FitOptions,
}

/// The default first rung of a ladder.
pub const DEFAULT_LADDER_FROM: &str = "spring-mass";

impl Default for LadderOptions {
    fn default() -> LadderOptions {
        LadderOptions {
            from: ModelSpec::default(),
            paper: false,
            max_added: 4,
            fit: FitOptions::default(),
        }
    }
}

impl LadderOptions {
    /// Checks `max_added` and the fitting options.
    pub fn check_limits(&self) -> anyhow::Result<()> {
        self.fit.check_limits()?;
        count(
            "max-added",
            self.max_added,
            0,
            20,
            "each rung adds one effect; the library has fewer",
        )
    }
}
