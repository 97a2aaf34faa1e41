//! Limits checked before pest runs. pest and every later tree walk recurse
//! once per nesting level, so a hostile file of 100,000 `{` must be refused
//! by a flat scan, not discovered by a stack overflow.

use super::lexer::{TokenKind, Tokens};
use crate::diagnostics::{codes, Diagnostic};
use crate::source::{FileId, Span};

/// How deeply `{ }` blocks and `( )` calls may nest, together. Real
/// skeletons are a few dozen joints deep.
pub const MAX_NESTING: usize = 256;

/// The longest name (identifier or string) in bytes.
pub const MAX_NAME_BYTES: usize = 1024;

/// Refuses text whose braces and parentheses nest deeper than
/// [`MAX_NESTING`], with the label on the first brace over the limit.
/// `base` is added to spans (for rules inside an XML attribute).
pub fn check_nesting(file: FileId, text: &str, base: usize) -> Result<(), Diagnostic> {
    let mut depth = 0usize;
    for token in Tokens::new(text, 0) {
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
