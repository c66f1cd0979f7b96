//! What can go wrong reading a document or drawing a report.

use takeoff_model::ModelError;

/// An error of this crate.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// The text is not JSON.
    #[error("{0}")]
    NotJson(#[source] serde_json::Error),
    /// A JSON object without a `kind`.
    #[error("it has no `kind` (one of {}): a result written before takeoff's results had a kind must be written again by the command that made it", kinds.join(", "))]
    NoKind {
        /// The kinds of document there are.
        kinds: &'static [&'static str],
    },
    /// A document without a `schema_version`.
    #[error("the {kind} document has no schema_version")]
    NoSchemaVersion {
        /// Its kind.
        kind: String,
    },
    /// A document newer than this build reads.
    #[error("the {kind} document has schema version {version}; this takeoff reads up to {supported}: update takeoff")]
    TooNew {
        /// Its kind.
        kind: String,
        /// Its schema version.
        version: u64,
        /// The newest schema version this build reads.
        supported: u32,
    },
    /// A `kind` that names no document.
    #[error("`{kind}` is not a kind of takeoff result (one of {})", kinds.join(", "))]
    UnknownKind {
        /// The kind found.
        kind: String,
        /// The kinds of document there are.
        kinds: &'static [&'static str],
    },
    /// A document that lacks a field or holds a wrong one.
    #[error("not a complete {kind} document: {source}")]
    Incomplete {
        /// Its kind.
        kind: String,
        /// What serde found.
        source: serde_json::Error,
    },
    /// A result's model that the built-in effects cannot rebuild.
    #[error("cannot rebuild the model {model} from its effects: {source}")]
    Rebuild {
        /// The model's name.
        model: String,
        /// Why.
        source: ModelError,
    },
    /// A result whose recorded discovered force is not a valid definition.
    #[error("cannot rebuild the discovered force of the model {model}: {message}; the result's `discovered_effects` was edited or damaged, so run the fit again")]
    Discovered {
        /// The model's name.
        model: String,
        /// What is wrong with the definition.
        message: String,
    },
    /// A result whose parameters do not fit its model.
    #[error("the result holds {held} model parameters, the model {model} has {wanted}")]
    ParameterCount {
        /// Parameters in the result.
        held: usize,
        /// The model's name.
        model: String,
        /// Parameters of the model.
        wanted: usize,
    },
    /// A fitted model that cannot be simulated again.
    #[error("cannot simulate the fitted {model}: {source}")]
    Simulate {
        /// The model's name.
        model: String,
        /// Why.
        source: ModelError,
    },
    /// A fit whose model could not be simulated again (the reason as recorded).
    #[error("{0}")]
    NotSimulated(String),
    /// A sweep grid whose axes and values disagree.
    #[error("the grid's axis values do not match its axes")]
    GridAxes,
    /// A sweep grid with a field of the wrong size.
    #[error("the grid's {field} holds {cells} cells, its axes {expected}")]
    GridCells {
        /// The field.
        field: &'static str,
        /// Its cells.
        cells: usize,
        /// Cells of the axes.
        expected: usize,
    },
    /// A model error (a parameter the maps need, a sweep).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// plotters could not draw a figure.
    #[error("drawing: {0}")]
    Draw(String),
}
