//! Limits checked before pest runs. pest and every later tree walk recurse
//! once per nesting level, so a hostile file of 100,000 `{` must be refused
//! by a flat scan, not discovered by a stack overflow.

use super::lexer::{TokenKind, Tokens};
use crate::diagnostics::{codes, Diagnostic};
use crate::source::{FileId, Span};

/// How deeply `{ }` blocks and `( )` calls may nest, together. Real
/// skeletons are a few dozen joints deep.
pub const MAX_NESTING: usize = 256;

/// The longest joint, marker, marker set or skeleton name, in bytes: the
/// one name limit (E0004) of both front ends, `.skel` (identifiers and
/// quoted names) and XML (element and attribute names, names inside rules).
/// Maya handles long names badly; a longer name is a broken file.
pub const MAX_NAME_BYTES: usize = 256;

/// The longest string read before parsing (a quoted name or a `use`
/// path), in bytes: a bound for hostile input. A string used as a name is
/// then held to [`MAX_NAME_BYTES`] like any name.
pub const MAX_STRING_BYTES: usize = 4096;

/// E0004 for a `what` (`name`, `joint name`, `string`) of `bytes` bytes
/// over its limit, labelled at `span`; the one wording of both front ends.
pub fn too_long(what: &str, bytes: usize, limit: usize, span: Span) -> Diagnostic {
    Diagnostic::new(
        &codes::NAME_TOO_LONG,
        format!("a {what} of {bytes} bytes is longer than the {limit} bytes skelc accepts"),
    )
    .with_primary(span, format!("this {what}"))
    .with_help(format!("use a shorter {what}"))
}

/// Refuses text whose braces and parentheses nest deeper than
/// [`MAX_NESTING`] (label on the first brace over the limit), or that holds
/// a name longer than [`MAX_NAME_BYTES`]: such a file is broken or
/// hostile, and refusing it before pest runs keeps a 50 MB line fast.
/// `base` is added to spans (for rules inside an XML attribute).
pub fn check_nesting(file: FileId, text: &str, base: usize) -> Result<(), Diagnostic> {
    let mut depth = 0usize;
    for token in Tokens::new(text, 0) {
        let long = match token.kind {
            TokenKind::Word => token.range.len() > MAX_NAME_BYTES,
            TokenKind::String { .. } => token.range.len() > MAX_STRING_BYTES + 2,
            _ => false,
        };
        if long {
            let start = base + token.range.start;
            // The label covers the start of the name; the rest would not
            // fit on any screen.
            let shown = text[token.range.start..]
                .char_indices()
                .nth(16)
                .map_or(token.range.len(), |(i, _)| i);
            let (what, limit) = match token.kind {
                TokenKind::String { .. } => ("string", MAX_STRING_BYTES),
                _ => ("name", MAX_NAME_BYTES),
            };
            return Err(too_long(
                what,
                token.range.len(),
                limit,
                Span::new(file, start..start + shown),
            ));
        }
        match token.kind {
            TokenKind::Punct('{' | '(') => {
                depth += 1;
                if depth > MAX_NESTING {
                    let what = if text[token.range.clone()].starts_with('{') {
                        "joint blocks"
                    } else {
                        "calls"
                    };
                    let range = base + token.range.start..base + token.range.end;
                    return Err(Diagnostic::new(
                        &codes::NESTING_TOO_DEEP,
                        format!("{what} are nested more than {MAX_NESTING} levels deep"),
                    )
                    .with_primary(
                        Span::new(file, range),
                        format!("this is level {depth}"),
                    )
                    .with_note(format!(
                        "skelc accepts at most {MAX_NESTING} levels of `{{ }}` blocks and `( )` calls together"
                    ))
                    .with_help("flatten the hierarchy, or check the program that wrote this file"));
                }
            }
            TokenKind::Punct('}' | ')') => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    Ok(())
}
