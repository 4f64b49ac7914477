//! `c3c-diagnostics/1`: errors and lint findings (`c3c lint --format json`).

use super::Format;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Diagnostics {
    /// Every diagnostic, in the order found.
    pub diagnostics: Vec<Diagnostic>,
    /// Number of diagnostics of severity `error`.
    pub errors: usize,
    /// Always `"c3c-diagnostics/1"`.
    #[serde(deserialize_with = "super::check_format::<_, Diagnostics>")]
    #[schemars(extend("const" = "c3c-diagnostics/1"))]
    pub format: String,
    /// Number of diagnostics of severity `warning`.
    pub warnings: usize,
}

impl Format for Diagnostics {
    const FORMAT: &'static str = "c3c-diagnostics/1";
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    Warning,
    Error,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Diagnostic {
    /// The stable code, `E0100` or `W0001` (see `docs/lints.md`).
    pub code: String,
    pub help: Option<String>,
    /// The primary label (`null` for a diagnostic about a whole run).
    pub location: Option<Label>,
    pub message: String,
    /// The code's kebab-case name.
    pub name: String,
    pub notes: Vec<String>,
    /// Secondary labels.
    pub related: Vec<Label>,
    pub severity: Severity,
}

/// A labelled range of a source file; lines and columns count from 1, columns in characters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Label {
    pub column: usize,
    pub end_column: usize,
    pub end_line: usize,
    /// The file's name as given on the command line.
    pub file: String,
    pub line: usize,
    pub message: String,
}
