//! The library's diagnostics as the protocol's: severities, codes with a
//! link to their explanation, ranges in UTF-16, and the labels in other
//! files (an imported file, the capture) as related information.

use std::path::{Path, PathBuf};

use lsp_types::{
    CodeDescription, DiagnosticRelatedInformation, DiagnosticSeverity, Location, NumberOrString,
    Range, Uri,
};

use super::analysis::{normalize, Analysis};
use super::position::LineIndex;
use crate::diagnostics::{Diagnostic, Severity};
use crate::source::{FileId, SourceMap, Span};
use crate::syntax::ast;

/// Where a code's explanation is published: the project's pages
/// (`docs/diagnostics.md` lists every code; `skelc explain CODE` prints
/// the same text, and hovering the diagnostic shows it).
pub fn explanation_uri(code: &str) -> Option<Uri> {
    let base = env!("CARGO_PKG_HOMEPAGE").trim_end_matches('/');
    format!("{base}/explain/{code}").parse().ok()
}

/// The file a name of the source map stands for: `std/NAME` is the
/// binary's copy (see [`super::std_files`]), anything else a path.
pub fn path_of_name(name: &str) -> Option<PathBuf> {
    if let Some(std) = name.strip_prefix("std/") {
        return super::std_files::path(std.strip_suffix(".skel").unwrap_or(std));
    }
    let path = Path::new(name);
    path.is_absolute().then(|| path.to_path_buf())
}

/// A span of any file of `sources` as a protocol location.
pub fn location(sources: &SourceMap, span: Span) -> Option<Location> {
    let file = sources.get(span.file);
    let path = path_of_name(&file.name)?;
    if !path.is_file() {
        // A described text (a C3D's parameters) is no file to open.
        return None;
    }
    let uri = super::uri::from_path(&path)?;
    let index = LineIndex::new(&file.text);
    let mut range = index.range(&file.text, span.range());
    // A snippet (a capture's row) starts further down its file.
    range.start.line += file.first_line as u32;
    range.end.line += file.first_line as u32;
    Some(Location::new(uri, range))
}

/// Converts every diagnostic of `analysis` for its root document.
pub fn diagnostics(analysis: &Analysis, index: &LineIndex) -> Vec<lsp_types::Diagnostic> {
    analysis
        .diagnostics
        .iter()
        .map(|d| diagnostic(d, analysis, index))
        .collect()
}

fn diagnostic(d: &Diagnostic, analysis: &Analysis, index: &LineIndex) -> lsp_types::Diagnostic {
    let sources = &analysis.sources;
    let text = sources.text(analysis.root);
    let in_root = |span: &Span| span.file == analysis.root;
    let primary = d.primary().or(d.labels.first());
    let (range, elsewhere) = match primary {
        Some(label) if in_root(&label.span) => (index.range(text, label.span.range()), None),
        Some(label) => {
            // A problem in another file shows where this document reaches
            // it: a label here, else the `use` of that file, else the top.
            let here = d
                .labels
                .iter()
                .find(|l| in_root(&l.span))
                .map(|l| l.span.range())
                .or_else(|| use_of(analysis, label.span.file))
                .unwrap_or(0..0);
            (index.range(text, here), Some(label.span.file))
        }
        None => (Range::default(), None),
    };
    let mut message = String::new();
    if let Some(file) = elsewhere {
        message.push_str(&format!("in `{}`: ", sources.name(file)));
    }
    message.push_str(&d.message);
    if let Some(label) = primary.filter(|l| !l.message.is_empty()) {
        message.push_str(&format!("\n{}", label.message));
    }
    for note in &d.notes {
        message.push_str(&format!("\nnote: {note}"));
    }
    if let Some(help) = &d.help {
        message.push_str(&format!("\nhelp: {help}"));
    }
    let related: Vec<DiagnosticRelatedInformation> = d
        .labels
        .iter()
        .filter(|l| !std::ptr::eq(*l, primary.unwrap_or(*l)) || elsewhere.is_some())
        .filter_map(|l| {
            let location = if in_root(&l.span) {
                let uri = super::uri::from_path(Path::new(sources.name(analysis.root)))?;
                Location::new(uri, index.range(text, l.span.range()))
            } else {
                location(sources, l.span)?
            };
            Some(DiagnosticRelatedInformation {
                location,
                message: if l.message.is_empty() {
                    d.message.clone()
                } else {
                    l.message.clone()
                },
            })
        })
        .collect();
    lsp_types::Diagnostic {
        range,
        severity: Some(match d.severity {
            Severity::Error => DiagnosticSeverity::ERROR,
            Severity::Warning => DiagnosticSeverity::WARNING,
        }),
        code: Some(NumberOrString::String(d.code.id.to_string())),
        code_description: explanation_uri(d.code.id).map(|href| CodeDescription { href }),
        source: Some("skelc".into()),
        message,
        related_information: (!related.is_empty()).then_some(related),
        tags: None,
        data: None,
    }
}

/// The byte range of the root's `use` that loads `file` directly.
fn use_of(analysis: &Analysis, file: FileId) -> Option<std::ops::Range<usize>> {
    let wanted = analysis.sources.name(file);
    let root_name = analysis.sources.name(analysis.root);
    analysis.ast.items.iter().find_map(|item| match item {
        ast::Item::Use(u) if loaded_name(root_name, &u.path) == wanted => Some(u.path_span.range()),
        _ => None,
    })
}

/// The name the resolver gives the file `use "PATH"` of `from` loads.
pub fn loaded_name(from: &str, path: &str) -> String {
    if let Some(std) = path.strip_prefix("std/") {
        return format!("std/{}", std.strip_suffix(".skel").unwrap_or(std));
    }
    let base = Path::new(from).parent().unwrap_or(Path::new(""));
    let mut full = normalize(&base.join(path));
    if full.extension().is_none() {
        full.set_extension("skel");
    }
    full.display().to_string()
}
