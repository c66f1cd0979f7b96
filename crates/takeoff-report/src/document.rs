//! The result documents: one type per result file, written by the commands
//! and read back by `takeoff report` through the same type.
//!
//! | file | type | `kind` | written by |
//! |---|---|---|---|
//! | a fit result | [`FitDocument`] | `fit` | `takeoff fit --out`, `batch` (one per jump), `demo` |
//! | a diagnosis | [`DiagnosisDocument`] | `diagnosis` | `takeoff diagnose --out`, `demo` |
//! | a ladder | [`LadderDocument`] | `ladder` | `takeoff ladder --out`, `demo` |
//! | `summary.json` of a batch folder | [`BatchDocument`] | `batch` | `takeoff batch` |
//! | `grid.json` of a sweep folder | [`SweepDocument`] | `sweep` | `takeoff sweep` |
//!
//! Every document starts with `kind` and `schema_version`; [`Document::from_json`]
//! dispatches on `kind` and refuses a schema newer than [`SCHEMA_VERSION`].
//! A document carries everything needed to redraw it: the trial's path (and
//! its checksum, the fit's `input_checksum`), the options the trial was read
//! with (`read_options`), the contact that was found (`contact`) and the
//! model (`model` and its `effects`, rebuilt with the built-in registry).
//! The field names and their meaning are listed in `docs/formats.md`; a test
//! holds that list to these types.
//!
//! `read_options` is kept as JSON this crate does not interpret: the options
//! belong to the trial reader (`takeoff-io`), which this crate does not depend
//! on, so the binary writes them and gives them back to the reader.

use crate::error::ReportError;
use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use takeoff_fit::diagnose::{DiagnoseOptions, Diagnosis};
use takeoff_fit::ladder::Rung;
use takeoff_fit::FitResult;
use takeoff_model::SweepGrid;

/// The schema version this build writes and the newest it reads.
pub const SCHEMA_VERSION: u32 = 1;

/// The tool that writes the documents (`tool`).
pub const TOOL: &str = "takeoff";

/// Its version (`tool_version`): the workspace's.
pub const TOOL_VERSION: &str = env!("CARGO_PKG_VERSION");

fn tool() -> String {
    TOOL.to_string()
}

/// A marker type for one document kind: serialised as its name, and
/// deserialised only from its name, so that a document read as the wrong
/// type fails with a message instead of being misread.
macro_rules! kind_marker {
    ($(#[$doc:meta])* $name:ident = $text:literal) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
        pub struct $name;

        impl $name {
            /// The `kind` as written.
            pub const NAME: &'static str = $text;
        }

        impl Serialize for $name {
            fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str($text)
            }
        }

        impl<'de> Deserialize<'de> for $name {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let kind = String::deserialize(d)?;
                if kind == $text {
                    Ok($name)
                } else {
                    Err(D::Error::custom(format!(
                        "the document's kind is `{kind}`, expected `{}`",
                        $text
                    )))
                }
            }
        }
    };
}

kind_marker!(
    /// `"kind": "fit"`.
    FitKind = "fit"
);
kind_marker!(
    /// `"kind": "diagnosis"`.
    DiagnosisKind = "diagnosis"
);
kind_marker!(
    /// `"kind": "ladder"`.
    LadderKind = "ladder"
);
kind_marker!(
    /// `"kind": "batch"`.
    BatchKind = "batch"
);
kind_marker!(
    /// `"kind": "sweep"`.
    SweepKind = "sweep"
);

/// The contact found in the trial, on the recording's own time base.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactRecord {
    /// Touch-down (s, recording time): the fit's time zero.
    pub touchdown_s: f64,
    /// Take-off (s, recording time).
    pub takeoff_s: f64,
    /// Contact time (s).
    pub contact_time_s: f64,
    /// Force that starts the contact (N).
    #[serde(rename = "threshold_on_N")]
    pub threshold_on_n: f64,
    /// Force that ends the contact (N).
    #[serde(rename = "threshold_off_N")]
    pub threshold_off_n: f64,
    /// Baseline of the unloaded plate (N).
    #[serde(rename = "baseline_N")]
    pub baseline_n: f64,
    /// Standard deviation of the force in flight (N).
    #[serde(rename = "noise_sd_N")]
    pub noise_sd_n: f64,
}

/// A fit result (`takeoff fit --out`): the fit crate's [`FitResult`] with
/// the trial it was fitted to.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitDocument {
    /// Always `fit`.
    pub kind: FitKind,
    /// [`SCHEMA_VERSION`] when written.
    pub schema_version: u32,
    /// The result, its fields at the top level of the document.
    #[serde(flatten)]
    pub result: FitResult,
    /// The trial file as given on the command line.
    pub trial: String,
    /// The options the trial was read with (opaque here; see the module docs).
    pub read_options: serde_json::Value,
    /// The contact that was fitted.
    pub contact: ContactRecord,
    /// What decided the result, as hashes (written by `takeoff batch`, which
    /// keeps a result on `--resume` only when every part matches); absent
    /// from the documents of the other commands.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub provenance: Option<Provenance>,
}

/// What decided a fit result: each part as a SHA-256 (hex) of its
/// content, and one key over them all.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Provenance {
    /// The SHA-256 of the parts, `name=value` a line in their (sorted) order.
    pub key: String,
    /// Each part by name: `trial` and `sidecar` (the files' contents),
    /// `manifest_row`, `model` (model, effects, `--set`), `free`,
    /// `settings` (the seed and every fitting and reading option) and
    /// `tool_version` (the version itself).
    pub parts: std::collections::BTreeMap<String, String>,
}

impl Provenance {
    /// The names of the parts that differ from `other`'s (present in one
    /// only, or with another value).
    pub fn changed(&self, other: &Provenance) -> Vec<String> {
        let mut names: Vec<String> = self
            .parts
            .iter()
            .filter(|(k, v)| other.parts.get(*k) != Some(*v))
            .map(|(k, _)| k.clone())
            .collect();
        for k in other.parts.keys() {
            if !self.parts.contains_key(k) {
                names.push(k.clone());
            }
        }
        names
    }
}

impl FitDocument {
    /// A fit document of the current schema.
    pub fn new(
        result: FitResult,
        trial: String,
        read_options: serde_json::Value,
        contact: ContactRecord,
    ) -> FitDocument {
        FitDocument {
            kind: FitKind,
            schema_version: SCHEMA_VERSION,
            result,
            trial,
            read_options,
            contact,
            provenance: None,
        }
    }
}

/// How a diagnosis splits the contact into phases: the passive (impact)
/// phase from touch-down, at most a third of the contact; the late phase
/// before take-off; the active phase between them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PhaseRule {
    /// Length of the passive phase (s).
    pub passive_s: f64,
    /// Length of the late phase (s).
    pub late_s: f64,
}

impl PhaseRule {
    /// The phases a diagnosis with `opts` uses.
    pub fn of(opts: &DiagnoseOptions) -> PhaseRule {
        PhaseRule {
            passive_s: opts.passive_s,
            late_s: opts.late_s,
        }
    }

    /// The phases (name, from, to in s from touch-down) of a contact of
    /// `contact_time_s`, as the diagnosis bounds them.
    pub fn bounds(&self, contact_time_s: f64) -> [(&'static str, f64, f64); 3] {
        let p = self.passive_s.min(contact_time_s / 3.0);
        let l = (contact_time_s - self.late_s).max(p);
        [
            ("passive", 0.0, p),
            ("active", p, l),
            ("late", l, contact_time_s),
        ]
    }

    /// A phase's name for people: the late phase says how long it is.
    pub fn label(&self, phase: &str) -> String {
        if phase == "late" {
            format!("last {:.0} ms", self.late_s * 1e3)
        } else {
            phase.to_string()
        }
    }
}

impl Default for PhaseRule {
    /// The phases of a diagnosis with its default options
    /// ([`DiagnoseOptions::new`]: 40 and 30 ms), for a fit drawn without one.
    fn default() -> PhaseRule {
        PhaseRule::of(&DiagnoseOptions::new(0))
    }
}

/// A diagnosis (`takeoff diagnose --out`): the fit crate's [`Diagnosis`]
/// with the phases it used and the fit it diagnosed.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DiagnosisDocument {
    /// Always `diagnosis`.
    pub kind: DiagnosisKind,
    /// [`SCHEMA_VERSION`] when written.
    pub schema_version: u32,
    /// `takeoff` (absent from documents written before issue 16).
    #[serde(default = "tool")]
    pub tool: String,
    /// The version that wrote it (empty for documents written before issue 16).
    #[serde(default)]
    pub tool_version: String,
    /// The trial file as given (that of the fit; empty before issue 16).
    #[serde(default)]
    pub trial: String,
    /// The diagnosis, its fields at the top level of the document.
    #[serde(flatten)]
    pub diagnosis: Diagnosis,
    /// How it split the contact into phases.
    pub phase_rule: PhaseRule,
    /// The fit that was diagnosed.
    pub fit: FitDocument,
}

impl DiagnosisDocument {
    /// A diagnosis document of the current schema.
    pub fn new(diagnosis: Diagnosis, phase_rule: PhaseRule, fit: FitDocument) -> DiagnosisDocument {
        DiagnosisDocument {
            kind: DiagnosisKind,
            schema_version: SCHEMA_VERSION,
            tool: fit.result.tool.clone(),
            tool_version: fit.result.tool_version.clone(),
            trial: fit.trial.clone(),
            diagnosis,
            phase_rule,
            fit,
        }
    }
}

/// Which ladder was walked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Sequence {
    /// The paper's fixed sequence (`--paper`).
    Paper,
    /// The best significant candidate added rung by rung.
    Automatic,
}

impl Sequence {
    /// As written.
    pub fn as_str(self) -> &'static str {
        match self {
            Sequence::Paper => "paper",
            Sequence::Automatic => "automatic",
        }
    }
}

/// A ladder (`takeoff ladder --out`): every rung with its fit.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct LadderDocument {
    /// Always `ladder`.
    pub kind: LadderKind,
    /// [`SCHEMA_VERSION`] when written.
    pub schema_version: u32,
    /// `takeoff` (absent from documents written before issue 16).
    #[serde(default = "tool")]
    pub tool: String,
    /// The version that wrote it (empty before issue 16).
    #[serde(default)]
    pub tool_version: String,
    /// The trial file as given on the command line.
    pub trial: String,
    /// The last rung's model: where the ladder ended (empty before issue 16).
    #[serde(default)]
    pub model: String,
    /// Which ladder.
    pub sequence: Sequence,
    /// The options the trial was read with (opaque here; see the module docs).
    pub read_options: serde_json::Value,
    /// The contact every rung was fitted to.
    pub contact: ContactRecord,
    /// The rungs, first to last.
    pub rungs: Vec<Rung>,
}

impl LadderDocument {
    /// A ladder document of the current schema.
    pub fn new(
        trial: String,
        sequence: Sequence,
        read_options: serde_json::Value,
        contact: ContactRecord,
        rungs: Vec<Rung>,
    ) -> LadderDocument {
        LadderDocument {
            kind: LadderKind,
            schema_version: SCHEMA_VERSION,
            tool: tool(),
            tool_version: TOOL_VERSION.to_string(),
            trial,
            model: rungs.last().map(|r| r.model.clone()).unwrap_or_default(),
            sequence,
            read_options,
            contact,
            rungs,
        }
    }
}

/// One jump of a batch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BatchJump {
    /// The trial's name in the manifest.
    pub trial: String,
    /// `fitted`, `not-converged` or `failed`.
    pub status: String,
    /// Why it ended as it did.
    pub message: String,
    /// Its fit document, relative to the batch folder (none when it failed).
    pub result: Option<String>,
}

/// `summary.json` of a batch folder: every jump of the manifest, in its order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BatchDocument {
    /// Always `batch`.
    pub kind: BatchKind,
    /// [`SCHEMA_VERSION`] when written.
    pub schema_version: u32,
    /// `takeoff` (absent from documents written before issue 16).
    #[serde(default = "tool")]
    pub tool: String,
    /// The version that wrote it (empty before issue 16).
    #[serde(default)]
    pub tool_version: String,
    /// No one trial: always `null` (the jumps' documents name theirs).
    #[serde(default)]
    pub trial: Option<String>,
    /// The model fitted to every jump (`null` when no jump was fitted, and before
    /// issue 16).
    #[serde(default)]
    pub model: Option<String>,
    /// The manifest as given on the command line.
    pub manifest: String,
    /// The jumps.
    pub jumps: Vec<BatchJump>,
}

impl BatchDocument {
    /// A batch document of the current schema.
    pub fn new(manifest: String, model: Option<String>, jumps: Vec<BatchJump>) -> BatchDocument {
        BatchDocument {
            kind: BatchKind,
            schema_version: SCHEMA_VERSION,
            tool: tool(),
            tool_version: TOOL_VERSION.to_string(),
            trial: None,
            model,
            manifest,
            jumps,
        }
    }
}

/// `grid.json` of a sweep folder: the model crate's [`SweepGrid`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepDocument {
    /// Always `sweep`.
    pub kind: SweepKind,
    /// [`SCHEMA_VERSION`] when written.
    pub schema_version: u32,
    /// `takeoff` (absent from documents written before issue 16).
    #[serde(default = "tool")]
    pub tool: String,
    /// The version that wrote it (empty before issue 16).
    #[serde(default)]
    pub tool_version: String,
    /// No trial: always `null`.
    #[serde(default)]
    pub trial: Option<String>,
    /// The grid, its fields at the top level of the document.
    #[serde(flatten)]
    pub grid: SweepGrid,
}

impl SweepDocument {
    /// A sweep document of the current schema.
    pub fn new(grid: SweepGrid) -> SweepDocument {
        SweepDocument {
            kind: SweepKind,
            schema_version: SCHEMA_VERSION,
            tool: tool(),
            tool_version: TOOL_VERSION.to_string(),
            trial: None,
            grid,
        }
    }
}

/// Any result document, told by its `kind`.
#[derive(Debug, Clone)]
pub enum Document {
    /// A fit.
    Fit(Box<FitDocument>),
    /// A diagnosis.
    Diagnosis(Box<DiagnosisDocument>),
    /// A ladder.
    Ladder(Box<LadderDocument>),
    /// A batch summary.
    Batch(BatchDocument),
    /// A sweep grid.
    Sweep(Box<SweepDocument>),
}

/// The kinds, as written.
pub const KINDS: [&str; 5] = [
    FitKind::NAME,
    DiagnosisKind::NAME,
    LadderKind::NAME,
    BatchKind::NAME,
    SweepKind::NAME,
];

impl Document {
    /// Reads a document from its JSON text, choosing the type by `kind`.
    pub fn from_json(text: &str) -> Result<Document, ReportError> {
        let v: serde_json::Value = serde_json::from_str(text).map_err(ReportError::NotJson)?;
        let kind = match v.get("kind") {
            Some(serde_json::Value::String(k)) => k.clone(),
            _ => return Err(ReportError::NoKind { kinds: &KINDS }),
        };
        let version = v
            .get("schema_version")
            .and_then(serde_json::Value::as_u64)
            .ok_or_else(|| ReportError::NoSchemaVersion { kind: kind.clone() })?;
        if version > u64::from(SCHEMA_VERSION) {
            return Err(ReportError::TooNew {
                kind,
                version,
                supported: SCHEMA_VERSION,
            });
        }
        let incomplete = |source| ReportError::Incomplete {
            kind: kind.clone(),
            source,
        };
        Ok(match kind.as_str() {
            FitKind::NAME => {
                Document::Fit(Box::new(serde_json::from_value(v).map_err(incomplete)?))
            }
            DiagnosisKind::NAME => {
                Document::Diagnosis(Box::new(serde_json::from_value(v).map_err(incomplete)?))
            }
            LadderKind::NAME => {
                Document::Ladder(Box::new(serde_json::from_value(v).map_err(incomplete)?))
            }
            BatchKind::NAME => Document::Batch(serde_json::from_value(v).map_err(incomplete)?),
            SweepKind::NAME => {
                Document::Sweep(Box::new(serde_json::from_value(v).map_err(incomplete)?))
            }
            _ => {
                return Err(ReportError::UnknownKind {
                    kind,
                    kinds: &KINDS,
                })
            }
        })
    }

    /// The document's kind, as written.
    pub fn kind(&self) -> &'static str {
        match self {
            Document::Fit(_) => FitKind::NAME,
            Document::Diagnosis(_) => DiagnosisKind::NAME,
            Document::Ladder(_) => LadderKind::NAME,
            Document::Batch(_) => BatchKind::NAME,
            Document::Sweep(_) => SweepKind::NAME,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_kind_reads_only_its_own_name() {
        assert_eq!(serde_json::to_string(&FitKind).unwrap(), "\"fit\"");
        assert!(serde_json::from_str::<FitKind>("\"fit\"").is_ok());
        let e = serde_json::from_str::<FitKind>("\"ladder\"").unwrap_err();
        assert!(e.to_string().contains("expected `fit`"), "{e}");
    }

    #[test]
    fn documents_without_a_kind_or_too_new_are_refused() {
        let e = Document::from_json(r#"{"rungs": []}"#).unwrap_err();
        assert!(e.to_string().contains("no `kind`"), "{e}");
        let e = Document::from_json(r#"{"kind": "fit", "schema_version": 99}"#).unwrap_err();
        assert!(e.to_string().contains("schema version 99"), "{e}");
        let e = Document::from_json(r#"{"kind": "plot", "schema_version": 1}"#).unwrap_err();
        assert!(e.to_string().contains("not a kind"), "{e}");
    }

    #[test]
    fn the_phases_are_bounded_as_the_diagnosis_bounds_them() {
        // DiagnoseOptions::new: a passive phase of 40 ms (at most a third of
        // the contact) and a late phase of 30 ms.
        let rule = PhaseRule::default();
        assert_eq!(
            rule.bounds(0.120),
            [
                ("passive", 0.0, 0.040),
                ("active", 0.040, 0.120 - 0.030),
                ("late", 0.120 - 0.030, 0.120)
            ]
        );
        assert_eq!(rule.bounds(0.090)[0].2, 0.030);
        assert_eq!(rule.label("late"), "last 30 ms");
        let short = PhaseRule {
            passive_s: 0.025,
            late_s: 0.020,
        };
        assert_eq!(short.bounds(0.120)[1], ("active", 0.025, 0.120 - 0.020));
        assert_eq!(short.label("late"), "last 20 ms");
    }

    #[test]
    fn a_batch_summary_round_trips() {
        let doc = BatchDocument::new(
            "m.csv".into(),
            Some("two-mass".into()),
            vec![BatchJump {
                trial: "jump01".into(),
                status: "fitted".into(),
                message: "converged".into(),
                result: Some("jump01.json".into()),
            }],
        );
        let text = serde_json::to_string(&doc).unwrap();
        assert!(
            text.starts_with(r#"{"kind":"batch","schema_version":1,"#),
            "{text}"
        );
        match Document::from_json(&text).unwrap() {
            Document::Batch(b) => assert_eq!(b, doc),
            other => panic!("read as {}", other.kind()),
        }
    }
}
