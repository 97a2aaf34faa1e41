//! `--format json`: one object holding every diagnostic and the counts.
//! The schema is documented in `docs/diagnostics.md`; its keys are a
//! contract with the pipelines that read it.

use serde::Serialize;

use super::{locate, CaptureRow, Group, Position};
use crate::diagnostics::{Diagnostic, Severity, Tally};
use crate::source::SourceMap;

#[derive(Serialize)]
struct Report<'a> {
    diagnostics: Vec<JsonDiagnostic<'a>>,
    errors: usize,
    warnings: usize,
    /// A run over several captures: one entry per capture.
    #[serde(skip_serializing_if = "Option::is_none")]
    captures: Option<&'a [CaptureRow]>,
}

#[derive(Serialize)]
struct JsonDiagnostic<'a> {
    code: &'a str,
    severity: Severity,
    message: &'a str,
    labels: Vec<JsonLabel<'a>>,
    notes: &'a [String],
    help: Option<&'a str>,
    /// A run over several captures: the capture it was found against
    /// (absent for the skeleton files' own diagnostics).
    #[serde(skip_serializing_if = "Option::is_none")]
    capture: Option<&'a str>,
}

#[derive(Serialize)]
struct JsonLabel<'a> {
    file: &'a str,
    start: Position,
    end: Position,
    message: &'a str,
    primary: bool,
}

/// Renders every diagnostic as one JSON object, followed by a newline.
pub fn json(diagnostics: &[Diagnostic], sources: &SourceMap) -> String {
    let group = Group {
        capture: None,
        diagnostics,
        sources,
    };
    json_groups(&[group], None)
}

/// [`json`] over the groups of a run over several captures, with the
/// per-capture summary when there is one.
pub fn json_groups(groups: &[Group<'_>], captures: Option<&[CaptureRow]>) -> String {
    let all = groups.iter().flat_map(|g| g.diagnostics);
    let tally = Tally {
        errors: all.clone().filter(|d| d.is_error()).count(),
        warnings: all.filter(|d| !d.is_error()).count(),
    };
    let report = Report {
        diagnostics: groups
            .iter()
            .flat_map(|group| {
                group
                    .diagnostics
                    .iter()
                    .map(move |d| diagnostic(d, group.sources, group.capture))
            })
            .collect(),
        errors: tally.errors,
        warnings: tally.warnings,
        captures,
    };
    // Serializing plain structs of strings and numbers cannot fail.
    let mut out = serde_json::to_string_pretty(&report).unwrap_or_default();
    out.push('\n');
    out
}

fn diagnostic<'a>(
    d: &'a Diagnostic,
    sources: &'a SourceMap,
    capture: Option<&'a str>,
) -> JsonDiagnostic<'a> {
    JsonDiagnostic {
        code: d.code.id,
        severity: d.severity,
        message: &d.message,
        labels: d
            .labels
            .iter()
            .filter_map(|label| {
                let location = locate(label, sources)?;
                Some(JsonLabel {
                    file: location.file,
                    start: location.start,
                    end: location.end,
                    message: &label.message,
                    primary: label.primary,
                })
            })
            .collect(),
        notes: &d.notes,
        help: d.help.as_deref(),
        capture,
    }
}
