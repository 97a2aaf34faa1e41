//! `--format github`: GitHub Actions workflow commands, one line per
//! diagnostic, which GitHub shows as annotations on the pull request:
//!
//! ```text
//! ::error title=skelc (E0206),file=a.skel,line=3,col=18,endLine=3,endColumn=22::unknown name `LKNEE`
//! ```
//!
//! The escaping follows `@actions/core` (`toolkit/packages/core/src/command.ts`):
//! in the message `%`, `\r` and `\n` are percent-encoded; in properties
//! `:` and `,` are too.

use super::RepositoryLabel;
use crate::diagnostics::{Diagnostic, Severity};
use crate::source::SourceMap;

/// Renders every diagnostic as one workflow-command line. Notes and the
/// help follow the message on their own lines of the annotation.
pub fn github(diagnostics: &[Diagnostic], sources: &SourceMap) -> String {
    github_group(diagnostics, sources, None)
}

/// [`github`] for the diagnostics found against one capture of a run over
/// several: the capture is named in each annotation's title.
pub fn github_group(
    diagnostics: &[Diagnostic],
    sources: &SourceMap,
    capture: Option<&str>,
) -> String {
    diagnostics
        .iter()
        .map(|d| annotation(d, sources, capture))
        .collect()
}

fn annotation(diagnostic: &Diagnostic, sources: &SourceMap, capture: Option<&str>) -> String {
    let command = match diagnostic.severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
    };
    let title = match capture {
        Some(capture) => format!("skelc ({}) {capture}", diagnostic.code.id),
        None => format!("skelc ({})", diagnostic.code.id),
    };
    let mut properties = vec![("title", title)];
    let primary = diagnostic
        .primary()
        .and_then(|l| Some((l, RepositoryLabel::of(l, sources)?)));
    if let Some(location) = primary.as_ref().and_then(|(_, place)| place.location) {
        properties.push(("file", location.file.to_string()));
        properties.push(("line", location.start.line.to_string()));
        properties.push(("col", location.start.column.to_string()));
        properties.push(("endLine", location.end.line.to_string()));
        properties.push(("endColumn", location.end.column.to_string()));
    }
    let properties: Vec<String> = properties
        .into_iter()
        .map(|(key, value)| format!("{key}={}", escape_property(&value)))
        .collect();
    let mut message = diagnostic.message.clone();
    if let Some(note) = primary.and_then(|(label, place)| place.std_note(label)) {
        message.push_str("\nnote: ");
        message.push_str(&note);
    }
    for note in &diagnostic.notes {
        message.push_str("\nnote: ");
        message.push_str(note);
    }
    if let Some(help) = &diagnostic.help {
        message.push_str("\nhelp: ");
        message.push_str(help);
    }
    format!(
        "::{command} {}::{}\n",
        properties.join(","),
        escape_data(&message)
    )
}

/// Escapes a command's message (`escapeData` in `@actions/core`).
pub fn escape_data(text: &str) -> String {
    text.replace('%', "%25")
        .replace('\r', "%0D")
        .replace('\n', "%0A")
}

/// Escapes a property value (`escapeProperty` in `@actions/core`).
pub fn escape_property(text: &str) -> String {
    escape_data(text).replace(':', "%3A").replace(',', "%2C")
}
