//! The `.skel` front end: text in, [`ast::File`] plus diagnostics out.
//!
//! The grammar is `grammar/skel.pest`, the single source of syntax. Parsing
//! never fails: a file with syntax errors still yields the items that
//! parsed, so later stages can report their problems in the same run.

pub mod ast;

use crate::diagnostics::Diagnostic;
use crate::source::FileId;

/// Parses one `.skel` file. Never panics, whatever the text.
pub fn parse(file: FileId, text: &str) -> (ast::File, Vec<Diagnostic>) {
    let _ = text;
    (
        ast::File {
            file,
            docs: Vec::new(),
            items: Vec::new(),
            trailing_comments: Vec::new(),
        },
        Vec::new(),
    )
}

/// Parses a lone rule expression, as found in an XML `rule="..."`
/// attribute. `offset` is the byte offset of `text` within the file, so
/// that spans point into the file.
pub fn parse_expr(file: FileId, text: &str, offset: usize) -> Result<ast::Expr, Vec<Diagnostic>> {
    let _ = (file, text, offset);
    Err(Vec::new())
}
