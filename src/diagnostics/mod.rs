//! The one diagnostic type every stage reports with, and its renderers.
//!
//! Stages build [`Diagnostic`] values and hand them on; nothing is printed
//! below the CLI. Rendering (human, short, json, github, sarif) happens only
//! at the edge, in [`render`].

pub mod codes;
pub mod render;
pub mod words;

pub use codes::{Code, Lint};

use crate::source::Span;

/// How bad a problem is, after lint levels have been applied.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    Warning,
    Error,
}

/// A place in a file and what is wrong (or relevant) there.
#[derive(Debug, Clone, PartialEq)]
pub struct Label {
    pub span: Span,
    pub message: String,
    /// The primary label says where the problem is; secondary labels point
    /// at the places that contributed.
    pub primary: bool,
}

/// One problem, from any stage.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    pub code: &'static Code,
    pub severity: Severity,
    /// Lowercase, no trailing period, stands alone (rustc's message grammar).
    pub message: String,
    pub labels: Vec<Label>,
    /// Other facts that contributed (`note: ...`).
    pub notes: Vec<String>,
    /// How to fix it, when a fix is known (`help: ...`).
    pub help: Option<String>,
}

impl Diagnostic {
    /// A diagnostic with the code's default severity.
    pub fn new(code: &'static Code, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            code,
            severity: code.severity,
            message: message.into(),
            labels: Vec::new(),
            notes: Vec::new(),
            help: None,
        }
    }

    /// Adds the primary label.
    pub fn with_primary(mut self, span: Span, message: impl Into<String>) -> Diagnostic {
        self.labels.push(Label {
            span,
            message: message.into(),
            primary: true,
        });
        self
    }

    /// Adds a secondary label.
    pub fn with_secondary(mut self, span: Span, message: impl Into<String>) -> Diagnostic {
        self.labels.push(Label {
            span,
            message: message.into(),
            primary: false,
        });
        self
    }

    pub fn with_note(mut self, note: impl Into<String>) -> Diagnostic {
        self.notes.push(note.into());
        self
    }

    pub fn with_help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }

    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }

    /// The primary label, if any.
    pub fn primary(&self) -> Option<&Label> {
        self.labels.iter().find(|l| l.primary)
    }
}

/// Keeps the first `max` diagnostics of each code and drops the rest,
/// noting the count on the last one kept. Each diagnostic shows its source
/// line, so thousands of one mistake on one long line (a mangled file)
/// would print that line thousands of times; ten show the problem.
pub fn limit_repeats(diagnostics: &mut Vec<Diagnostic>, max: usize) {
    let mut seen: std::collections::HashMap<&'static str, usize> = std::collections::HashMap::new();
    diagnostics.retain(|d| {
        let count = seen.entry(d.code.id).or_insert(0);
        *count += 1;
        *count <= max
    });
    for (code, count) in seen {
        if count <= max {
            continue;
        }
        if let Some(last) = diagnostics.iter_mut().rev().find(|d| d.code.id == code) {
            last.notes.push(format!(
                "{} like this one {} not shown; only the first {max} are",
                words::count(count - max, &format!("more `{code}` problem")),
                words::is_are(count - max)
            ));
        }
    }
}

/// Which warnings are silenced or promoted, from `allow` in a skeleton and
/// `--allow NAME` / `--deny warnings` on the command line.
#[derive(Debug, Clone, Default)]
pub struct LintLevels {
    /// Lint names allowed everywhere (`--allow NAME`).
    pub allowed: Vec<String>,
    /// `--deny warnings`: every warning that is not allowed becomes an error.
    pub deny_warnings: bool,
    /// What denied warnings, when it is not `--deny warnings` on the
    /// command line (`deny = ["warnings"]` in a project file), for the note.
    pub denied_by: Option<String>,
}

impl LintLevels {
    pub fn is_allowed(&self, lint: &str) -> bool {
        self.allowed.iter().any(|a| a == lint)
    }

    /// Drops allowed warnings and applies `--deny warnings`. Errors always
    /// pass through unchanged.
    pub fn apply(&self, diagnostics: Vec<Diagnostic>) -> Vec<Diagnostic> {
        diagnostics
            .into_iter()
            .filter(|d| d.is_error() || d.code.lint.is_none_or(|l| !self.is_allowed(l.name)))
            .map(|mut d| {
                if self.deny_warnings && d.severity == Severity::Warning {
                    d.severity = Severity::Error;
                    let cause = self.denied_by.as_deref().unwrap_or("`--deny warnings`");
                    d.notes
                        .push(format!("this warning is an error because of {cause}"));
                }
                d
            })
            .collect()
    }
}

/// Counts of errors and warnings, for summaries and exit codes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Tally {
    pub errors: usize,
    pub warnings: usize,
}

impl Tally {
    pub fn of(diagnostics: &[Diagnostic]) -> Tally {
        let errors = diagnostics.iter().filter(|d| d.is_error()).count();
        Tally {
            errors,
            warnings: diagnostics.len() - errors,
        }
    }
}
