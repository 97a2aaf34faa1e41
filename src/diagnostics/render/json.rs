//! `--format json`: one object holding every diagnostic and the counts.
//! The schema is documented in `docs/diagnostics.md`; its keys are a
//! contract with the pipelines that read it.

use serde::Serialize;

use super::{locate, Position};
use crate::diagnostics::{Diagnostic, Severity, Tally};
use crate::source::SourceMap;

#[derive(Serialize)]
struct Report<'a> {
    diagnostics: Vec<JsonDiagnostic<'a>>,
    errors: usize,
    warnings: usize,
}

#[derive(Serialize)]
struct JsonDiagnostic<'a> {
    code: &'a str,
    severity: Severity,
    message: &'a str,
    labels: Vec<JsonLabel<'a>>,
    notes: &'a [String],
    help: Option<&'a str>,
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
    let tally = Tally::of(diagnostics);
    let report = Report {
        diagnostics: diagnostics
            .iter()
            .map(|d| JsonDiagnostic {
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
            })
            .collect(),
        errors: tally.errors,
        warnings: tally.warnings,
    };
    // Serializing plain structs of strings and numbers cannot fail.
    let mut out = serde_json::to_string_pretty(&report).unwrap_or_default();
    out.push('\n');
    out
}
