//! Renders diagnostics for people (`human`, `short`) and for machines
//! (`json`, `github`, `sarif`). This is the only place diagnostics become
//! text; every command goes through [`render`].
//!
//! Renderers never panic on a bad label (a span outside its file is a bug
//! in a stage, but the user must still see the message): positions are
//! clamped into the file, and a label naming a file the map does not hold
//! is left out.

mod github;
mod json;
mod quote;
mod sarif;
mod window;

use std::borrow::Cow;
use std::ops::Range;

use codespan_reporting::diagnostic as cs;
use codespan_reporting::term;

use super::{Diagnostic, Label, Severity, Tally};
use crate::source::{FileId, SourceMap, Span};

pub use github::github;
pub use json::json;
pub use sarif::{sarif, INFORMATION_URI};

/// The output formats of `skelc check --format`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// For people: source excerpts with labels (codespan-reporting).
    Human,
    /// One line per diagnostic: `file:line:col: error[E0206]: message`.
    Short,
    /// One JSON object (schema in `docs/diagnostics.md`).
    Json,
    /// GitHub Actions workflow annotations (`::error ...::message`).
    Github,
    /// SARIF 2.1.0, for code scanning.
    Sarif,
}

impl Format {
    /// Whether the format is read by programs (printed on stdout) rather
    /// than by people (printed on stderr, beside other messages).
    pub fn is_machine_readable(self) -> bool {
        matches!(self, Format::Json | Format::Github | Format::Sarif)
    }
}

/// Renders all diagnostics of a run in `format`. `color` only affects
/// `human` and is decided by the caller (a terminal, and `NO_COLOR` unset).
/// The `human` output ends with a summary line (`2 errors, 1 warning`)
/// unless there is nothing to report. In every format a quote of the input
/// longer than 80 characters is shortened to its ends (`quote.rs`).
pub fn render(
    format: Format,
    diagnostics: &[Diagnostic],
    sources: &SourceMap,
    color: bool,
) -> String {
    let diagnostics = &*quote::shorten_quotes(diagnostics);
    match format {
        Format::Human => {
            let mut out: String = diagnostics
                .iter()
                .map(|d| human(d, sources, color))
                .collect();
            if let Some(line) = summary(Tally::of(diagnostics)) {
                out.push_str(&line);
                out.push('\n');
            }
            out
        }
        Format::Short => diagnostics.iter().map(|d| short(d, sources)).collect(),
        Format::Json => json(diagnostics, sources),
        Format::Github => github(diagnostics, sources),
        Format::Sarif => sarif(diagnostics, sources),
    }
}

/// The diagnostics of one part of a run over several captures (`skelc
/// build --trc a.trc --trc b.c3d`, `skelc check --trc ...`): those of the
/// skeleton files themselves (`capture: None`), or those found against one
/// capture. Each group names its own map, since captures built in parallel
/// each keep their snippets in a map of their own.
#[derive(Clone, Copy)]
pub struct Group<'a> {
    pub capture: Option<&'a str>,
    pub diagnostics: &'a [Diagnostic],
    pub sources: &'a SourceMap,
}

/// One capture's line in the summary of a run over several captures: the
/// table people read on stderr, and `captures` in `json` and `sarif`.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct CaptureRow {
    /// The capture as named on the command line.
    pub capture: String,
    /// Its frames (rows), when its header could be read.
    pub frames: Option<u64>,
    pub warnings: usize,
    pub errors: usize,
    /// `build` only: the file written, or `null` when nothing was.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub output: Option<Option<String>>,
}

/// Renders a run over several captures in a machine format, as one
/// document: each diagnostic says which capture it was found against
/// (`capture` in `json`, the result's `properties.capture` in `sarif`, the
/// annotation's title in `github`), and `json` and `sarif` add the
/// per-capture summary `captures`. The people formats are the groups one
/// after the other (the CLI heads each with its capture).
pub fn render_groups(
    format: Format,
    groups: &[Group<'_>],
    captures: &[CaptureRow],
    color: bool,
) -> String {
    let shortened: Vec<Cow<'_, [Diagnostic]>> = groups
        .iter()
        .map(|g| quote::shorten_quotes(g.diagnostics))
        .collect();
    let groups: Vec<Group<'_>> = groups
        .iter()
        .zip(&shortened)
        .map(|(g, diagnostics)| Group { diagnostics, ..*g })
        .collect();
    match format {
        Format::Json => json::json_groups(&groups, Some(captures)),
        Format::Sarif => sarif::sarif_groups(&groups, Some(captures)),
        Format::Github => groups
            .iter()
            .map(|g| github::github_group(g.diagnostics, g.sources, g.capture))
            .collect(),
        Format::Human | Format::Short => groups
            .iter()
            .map(|g| render(format, g.diagnostics, g.sources, color))
            .collect(),
    }
}

/// `2 errors, 1 warning`, `1 error`, `3 warnings`; `None` when clean.
pub fn summary(tally: Tally) -> Option<String> {
    let count = |n: usize, word: &str| match n {
        1 => format!("1 {word}"),
        n => format!("{n} {word}s"),
    };
    match (tally.errors, tally.warnings) {
        (0, 0) => None,
        (errors, 0) => Some(count(errors, "error")),
        (0, warnings) => Some(count(warnings, "warning")),
        (errors, warnings) => Some(format!(
            "{}, {}",
            count(errors, "error"),
            count(warnings, "warning")
        )),
    }
}

/// Renders one diagnostic the way a person reads it, through
/// codespan-reporting. `color` is decided by the caller (only on a terminal).
pub fn human(diagnostic: &Diagnostic, sources: &SourceMap, color: bool) -> String {
    let severity = match diagnostic.severity {
        Severity::Error => cs::Severity::Error,
        Severity::Warning => cs::Severity::Warning,
    };
    // Labels whose file the map holds, clamped into it; then the sources
    // as this diagnostic shows them (long lines cut down to windows).
    let kept: Vec<&Label> = diagnostic
        .labels
        .iter()
        .filter(|label| byte_range(label.span, sources).is_some())
        .collect();
    let ranges: Vec<(FileId, Range<usize>)> = kept
        .iter()
        .filter_map(|label| Some((label.span.file, byte_range(label.span, sources)?)))
        .collect();
    let (windowed, shown) = window::Windowed::new(sources, &ranges);
    let labels = kept
        .iter()
        .zip(shown)
        .map(|(label, range)| {
            let style = if label.primary {
                cs::LabelStyle::Primary
            } else {
                cs::LabelStyle::Secondary
            };
            cs::Label::new(style, label.span.file, range).with_message(label.message.clone())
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
    let code = code_with_lint(diagnostic);
    let rendered = cs::Diagnostic::new(severity)
        .with_code(code.clone())
        .with_message(diagnostic.message.clone())
        .with_labels(labels)
        .with_notes(notes);
    let config = term::Config::default();
    let mut out = Vec::new();
    let result = if color {
        let mut writer = term::termcolor::Ansi::new(&mut out);
        term::emit_to_write_style(&mut writer, &config, &windowed, &rendered)
    } else {
        let mut writer = term::termcolor::NoColor::new(&mut out);
        term::emit_to_write_style(&mut writer, &config, &windowed, &rendered)
    };
    if result.is_err() {
        // Cannot happen with clamped labels, but the user must still see
        // the message if it does.
        return format!(
            "{}[{}]: {}\n",
            severity_word(diagnostic.severity),
            code,
            diagnostic.message
        );
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// One line per diagnostic, like compilers' terse output:
/// `file:line:col: error[E0206]: message`, or without the location when the
/// diagnostic has no primary label. Line breaks in the message are written
/// as `\n` so that every diagnostic stays on one line.
pub fn short(diagnostic: &Diagnostic, sources: &SourceMap) -> String {
    let location = diagnostic
        .primary()
        .and_then(|label| locate(label, sources))
        .map(|l| format!("{}:{}:{}: ", l.file, l.start.line, l.start.column))
        .unwrap_or_default();
    format!(
        "{location}{}[{}]: {}\n",
        severity_word(diagnostic.severity),
        diagnostic.code.id,
        one_line(&diagnostic.message)
    )
}

/// `error` or `warning`.
pub fn severity_word(severity: Severity) -> &'static str {
    match severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
    }
}

/// `E0206`, or `W0001(unused_marker)` for a lint, so that people see the
/// name `allow` takes.
fn code_with_lint(diagnostic: &Diagnostic) -> String {
    match diagnostic.code.lint {
        Some(lint) => format!("{}({})", diagnostic.code.id, lint.name),
        None => diagnostic.code.id.to_string(),
    }
}

/// Escapes line breaks so that text fits on one line.
fn one_line(text: &str) -> String {
    text.replace('\r', "\\r").replace('\n', "\\n")
}

/// A line and column as users count them: both 1-based, columns in
/// characters (not bytes), lines of the original file (snippets of large
/// captures keep their real line numbers).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Position {
    pub line: usize,
    pub column: usize,
}

/// Where a label lies. `end` is exclusive: the position just after the
/// last character (equal to `start` for an empty span).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location<'a> {
    pub file: &'a str,
    pub start: Position,
    pub end: Position,
}

/// The user-facing location of a label; `None` when the label names a file
/// the map does not hold.
pub fn locate<'a>(label: &Label, sources: &'a SourceMap) -> Option<Location<'a>> {
    let range = byte_range(label.span, sources)?;
    let file = sources.get(label.span.file);
    let position = |byte: usize| {
        let (line, column) = file.line_column(byte);
        Position { line, column }
    };
    Some(Location {
        file: &file.name,
        start: position(range.start),
        end: position(range.end),
    })
}

/// Where the formats read against the user's repository (GitHub
/// annotations, SARIF) put a label. A std file is shipped inside skelc, in
/// no repository, so an annotation on `std/human` would point at nothing:
/// a label there is put on the `use` that brings the std file in, in the
/// user's file (through the std files that use it in turn), or nowhere
/// when no file of the user's uses it (a std file checked on its own), and
/// its real place is said in words.
pub(super) struct RepositoryLabel<'a> {
    /// Where to point; `None`: at no file.
    pub location: Option<Location<'a>>,
    /// For a label in a std file, where it really is, in words: "in
    /// `std/human` (shipped inside skelc) at line 30, column 22".
    pub std_place: Option<String>,
}

impl RepositoryLabel<'_> {
    /// A label's repository place; `None` when the label names a file the
    /// map does not hold.
    pub(super) fn of<'a>(label: &Label, sources: &'a SourceMap) -> Option<RepositoryLabel<'a>> {
        let at = locate(label, sources)?;
        if !is_shipped_std(at.file) {
            return Some(RepositoryLabel {
                location: Some(at),
                std_place: None,
            });
        }
        Some(RepositoryLabel {
            location: std_use_site(at.file, sources),
            std_place: Some(format!(
                "in `{}` (shipped inside skelc) at line {}, column {}",
                at.file, at.start.line, at.start.column
            )),
        })
    }

    /// The note that names the std place of a label (and what the label
    /// says there), for the message; `None` for a label in the user's files.
    pub(super) fn std_note(&self, label: &Label) -> Option<String> {
        let mut note = self.std_place.clone()?;
        if !label.message.is_empty() {
            note.push_str(": ");
            note.push_str(&label.message);
        }
        Some(note)
    }
}

/// Whether a file of the map is a std file shipped inside skelc (named
/// `std/NAME` by `use` and on the command line alike).
fn is_shipped_std(name: &str) -> bool {
    name.strip_prefix("std/")
        .is_some_and(|n| crate::std_skeletons::get(n.strip_suffix(".skel").unwrap_or(n)).is_some())
}

/// The `"std/NAME"` of the first `use` in a file of the user's that brings
/// the std file `std_file` in, directly or through std files that use it.
fn std_use_site<'a>(std_file: &str, sources: &'a SourceMap) -> Option<Location<'a>> {
    let mut wanted = vec![std_file.to_string()];
    let mut next = 0;
    while let Some(target) = wanted.get(next).cloned() {
        next += 1;
        for id in 0..sources.len() {
            let file = sources.get(FileId(id as u32));
            let Some(range) = use_of(&file.text, &target) else {
                continue;
            };
            if !is_shipped_std(&file.name) {
                let position = |byte: usize| {
                    let (line, column) = file.line_column(byte);
                    Position { line, column }
                };
                return Some(Location {
                    file: &file.name,
                    start: position(range.start),
                    end: position(range.end),
                });
            }
            if !wanted.contains(&file.name) {
                wanted.push(file.name.clone());
            }
        }
    }
    None
}

/// The byte range of the quoted path of the first `use "PATH"` of `text`
/// naming the std file `std_file` (`std/NAME`, also written
/// `std/NAME.skel`).
fn use_of(text: &str, std_file: &str) -> Option<Range<usize>> {
    let quoted = format!("\"{std_file}");
    text.match_indices(&quoted).find_map(|(start, _)| {
        let after = &text[start + quoted.len()..];
        let close = if after.starts_with('"') {
            1
        } else if after.starts_with(".skel\"") {
            ".skel\"".len()
        } else {
            return None;
        };
        text[..start]
            .trim_end()
            .ends_with("use")
            .then(|| start..start + quoted.len() + close)
    })
}

/// The span's byte range clamped into its file and onto character
/// boundaries; `None` when the map does not hold the file.
fn byte_range(span: Span, sources: &SourceMap) -> Option<Range<usize>> {
    if span.file.0 as usize >= sources.len() {
        return None;
    }
    let text = sources.text(span.file);
    let floor = |mut byte: usize| {
        byte = byte.min(text.len());
        while !text.is_char_boundary(byte) {
            byte -= 1;
        }
        byte
    };
    let start = floor(span.start as usize);
    let end = floor(span.end as usize).max(start);
    Some(start..end)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diagnostics::codes;
    use crate::source::FileId;

    #[test]
    fn summary_counts_in_words() {
        let tally = |errors, warnings| Tally { errors, warnings };
        assert_eq!(summary(tally(0, 0)), None);
        assert_eq!(summary(tally(1, 0)).as_deref(), Some("1 error"));
        assert_eq!(summary(tally(0, 3)).as_deref(), Some("3 warnings"));
        assert_eq!(summary(tally(2, 1)).as_deref(), Some("2 errors, 1 warning"));
    }

    #[test]
    fn labels_outside_their_file_render_without_panicking() {
        let mut sources = SourceMap::new();
        let file = sources.add("a.skel", "é\n");
        let diagnostic = Diagnostic::new(&codes::UNKNOWN_NAME, "unknown name `x`")
            .with_primary(
                Span {
                    file,
                    start: 1,
                    end: 99,
                },
                "past the end",
            )
            .with_secondary(
                Span {
                    file: FileId(7),
                    start: 0,
                    end: 1,
                },
                "no such file",
            );
        for format in [
            Format::Human,
            Format::Short,
            Format::Json,
            Format::Github,
            Format::Sarif,
        ] {
            let out = render(format, std::slice::from_ref(&diagnostic), &sources, false);
            assert!(out.contains("unknown name"), "{format:?}: {out}");
        }
        let location = locate(&diagnostic.labels[0], &sources);
        assert_eq!(
            location.map(|l| (l.start, l.end)),
            Some((
                Position { line: 1, column: 1 },
                Position { line: 2, column: 1 }
            ))
        );
        assert_eq!(locate(&diagnostic.labels[1], &sources), None);
    }
}
