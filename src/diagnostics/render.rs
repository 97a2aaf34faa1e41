//! Renders diagnostics for people (`human`, `short`) and for machines
//! (`json`, `github`, `sarif`). This is the only place diagnostics become
//! text.

use codespan_reporting::diagnostic as cs;
use codespan_reporting::term;

use super::{Diagnostic, Severity};
use crate::source::SourceMap;

/// The output formats of `skelc check --format`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    Human,
    Short,
    Json,
    Github,
    Sarif,
}

/// Renders one diagnostic the way a person reads it, through
/// codespan-reporting. `color` is decided by the caller (only on a terminal).
pub fn human(diagnostic: &Diagnostic, sources: &SourceMap, color: bool) -> String {
    let severity = match diagnostic.severity {
        Severity::Error => cs::Severity::Error,
        Severity::Warning => cs::Severity::Warning,
    };
    let labels = diagnostic
        .labels
        .iter()
        .map(|label| {
            let style = if label.primary {
                cs::LabelStyle::Primary
            } else {
                cs::LabelStyle::Secondary
            };
            cs::Label::new(style, label.span.file, label.span.range())
                .with_message(label.message.clone())
        })
        .collect();
    let mut notes: Vec<String> = diagnostic
        .notes
        .iter()
        .map(|n| format!("note: {n}"))
        .collect();
    if let Some(help) = &diagnostic.help {
        notes.push(format!("help: {help}"));
    }
    let code = match diagnostic.code.lint {
        Some(lint) => format!("{}({})", diagnostic.code.id, lint.name),
        None => diagnostic.code.id.to_string(),
    };
    let rendered = cs::Diagnostic::new(severity)
        .with_code(code.clone())
        .with_message(diagnostic.message.clone())
        .with_labels(labels)
        .with_notes(notes);
    let config = term::Config::default();
    let mut out = Vec::new();
    let result = if color {
        let mut writer = term::termcolor::Ansi::new(&mut out);
        term::emit_to_write_style(&mut writer, &config, sources, &rendered)
    } else {
        let mut writer = term::termcolor::NoColor::new(&mut out);
        term::emit_to_write_style(&mut writer, &config, sources, &rendered)
    };
    if result.is_err() {
        // A label outside its file is a bug in a stage, but the user must
        // still see the message.
        return format!(
            "{}[{}]: {}\n",
            severity_word(diagnostic.severity),
            code,
            diagnostic.message
        );
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// `error` or `warning`.
pub fn severity_word(severity: Severity) -> &'static str {
    match severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
    }
}
