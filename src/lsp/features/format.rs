//! Whole-document formatting through the `format` stage.

use super::*;

/// The whole document in `skelc fmt`'s layout; `None` when it has syntax
/// errors (never formatted, as with `skelc fmt`) or is already formatted.
pub(super) fn format(document: &Document) -> Option<Vec<TextEdit>> {
    let analysis = analysis_of(document)?;
    if crate::lsp::is_xml_name(&document.name()) {
        return None;
    }
    let root = analysis.root;
    let syntax_error = analysis.diagnostics.iter().any(|d| {
        d.is_error()
            && d.code.id.starts_with("E01")
            && d.primary().is_some_and(|l| l.span.file == root)
    });
    if syntax_error {
        return None;
    }
    let formatted = crate::format::format_file(&analysis.ast);
    if formatted == document.text {
        return Some(Vec::new());
    }
    let end = document.index.position(&document.text, document.text.len());
    Some(vec![TextEdit::new(
        Range::new(Position::new(0, 0), end),
        formatted,
    )])
}
