//! Where a missing `{` or `}` belongs, found by indentation.
//!
//! The parser notices a missing brace late: a forgotten inner `}` makes
//! every later `}` close the block before it, so only the last block is
//! left open at the end of the file; a forgotten `{` leaves one `}` too
//! many, which closes nothing at the top of the file. As rustc does for
//! unclosed delimiters, skelc then reads the indentation: a line indented
//! no deeper than the line that opened the current block should have
//! closed it, and a `}` indented deeper than the line of the block it
//! closes belongs to a block whose `{` is missing. This runs only after
//! the parser reported a brace problem, and only trusts blocks whose
//! lines are indented deeper than their opening line.

use std::ops::Range;

use super::lexer::{self, Token, TokenKind, Tokens};
use super::{ITEM_WORDS, STATEMENT_WORDS};

/// Where a brace is missing.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) enum Missing {
    /// A block's `}`: it belongs at `at` (after the last code of the
    /// block), before the line whose first token is `line`.
    Close {
        at: usize,
        open: Range<usize>,
        line: Range<usize>,
    },
    /// A joint's `{`: it belongs at `at`, the end of the joint's head
    /// (which starts at `head`); `child` is the first line indented as
    /// its child, and `close` the `}` indented like the joint.
    Open {
        at: usize,
        head: Range<usize>,
        child: Range<usize>,
        close: Range<usize>,
    },
}

/// One open `{` while the text is walked.
struct Open {
    brace: Range<usize>,
    /// The indentation of the line the `{` stands on.
    indent: usize,
    /// Whether the block's first line is indented deeper than that: only
    /// then does its indentation say anything. `None` until that line.
    indented: Option<bool>,
}

/// The width of the indentation of the line holding `pos` (a tab counts
/// four columns).
fn indent_of(text: &str, pos: usize) -> usize {
    let line_start = text[..pos].rfind(['\n', '\r']).map_or(0, |i| i + 1);
    text[line_start..]
        .chars()
        .take_while(|c| *c == ' ' || *c == '\t')
        .map(|c| if c == '\t' { 4 } else { 1 })
        .sum()
}

/// The code tokens of the text (comments left out), each with whether it
/// starts its line.
fn code_tokens(text: &str) -> Vec<(Token, bool)> {
    let mut previous_end: Option<usize> = None;
    Tokens::new(text, 0)
        .filter_map(|token| {
            let line_start = match previous_end {
                Some(end) => text[end..token.range.start].contains(['\n', '\r']),
                None => lexer::starts_line(text, token.range.start),
            };
            previous_end = Some(token.range.end);
            match token.kind {
                TokenKind::LineComment | TokenKind::BlockComment { .. } => None,
                _ => Some((token, line_start)),
            }
        })
        .collect()
}

/// The largest file whose indentation is read: skeleton files are a few
/// kilobytes, and the walk keeps every token of the file in memory (a
/// hostile 16 MiB file of braces would take hundreds of megabytes).
const MAX_BYTES: usize = 1 << 20;

/// The first missing brace the indentation shows, if it shows one.
pub(super) fn locate(text: &str) -> Option<Missing> {
    if text.len() > MAX_BYTES {
        return None;
    }
    let tokens = code_tokens(text);
    let mut stack: Vec<Open> = Vec::new();
    // The indentation of the line being walked: measured once, at its
    // first token (measuring at every `{` of a long line would be
    // quadratic).
    let mut line_indent = 0;
    for (i, (token, line_start)) in tokens.iter().enumerate() {
        let indent = if *line_start {
            line_indent = indent_of(text, token.range.start);
            Some(line_indent)
        } else {
            None
        };
        let is_close = token.kind == TokenKind::Punct('}');
        if let (Some(indent), Some(top)) = (indent, stack.last_mut()) {
            if top.indented.is_none() && !is_close {
                top.indented = Some(indent > top.indent);
            }
            let starts_statement = token.kind == TokenKind::Word
                && (ITEM_WORDS.contains(&&text[token.range.clone()])
                    || STATEMENT_WORDS.contains(&&text[token.range.clone()]));
            if starts_statement && top.indented == Some(true) && indent <= top.indent {
                let at = i
                    .checked_sub(1)
                    .and_then(|p| tokens.get(p))
                    .map_or(token.range.start, |(t, _)| t.range.end);
                return Some(Missing::Close {
                    at,
                    open: top.brace.clone(),
                    line: token.range.clone(),
                });
            }
            if is_close && top.indented == Some(true) && indent > top.indent {
                if let Some(missing) = missing_open(text, &tokens, i, top, indent) {
                    return Some(missing);
                }
            }
        }
        match token.kind {
            TokenKind::Punct('{') => stack.push(Open {
                brace: token.range.clone(),
                indent: line_indent,
                indented: None,
            }),
            TokenKind::Punct('}') => {
                stack.pop();
            }
            _ => {}
        }
    }
    None
}

/// For a `}` (token `close`) indented at `indent`, deeper than the line of
/// the block `open` it closes: the last joint line of that block indented
/// like the `}`, without a `{`, whose next line is indented deeper.
fn missing_open(
    text: &str,
    tokens: &[(Token, bool)],
    close: usize,
    open: &Open,
    indent: usize,
) -> Option<Missing> {
    let close_range = tokens.get(close)?.0.range.clone();
    // The block's line starts, walked back from the `}` to the `{` only,
    // so that every block is walked once.
    let line_starts: Vec<usize> = (0..close)
        .rev()
        .take_while(|&j| tokens[j].0.range.start > open.brace.end)
        .filter(|&j| tokens[j].1)
        .collect();
    for (k, &j) in line_starts.iter().enumerate() {
        let (token, _) = &tokens[j];
        if &text[token.range.clone()] != "joint" || indent_of(text, token.range.start) != indent {
            continue;
        }
        // The line after the joint's: the one before it in this reversed
        // list, or else the `}` itself.
        let next_line = match k.checked_sub(1) {
            Some(previous) => line_starts[previous],
            None => close,
        };
        let child = &tokens[next_line].0;
        if indent_of(text, child.range.start) <= indent {
            return None;
        }
        // The head's line holds no `{`: its last code token is the one
        // before the next line.
        let last = &tokens[next_line - 1].0;
        if tokens[j..next_line]
            .iter()
            .any(|(t, _)| t.kind == TokenKind::Punct('{'))
        {
            return None;
        }
        return Some(Missing::Open {
            at: last.range.end,
            head: token.range.clone(),
            child: child.range.clone(),
            close: close_range,
        });
    }
    None
}

/// The text with the missing brace written in, at the same byte offsets
/// (the brace replaces the one whitespace byte after `at`), so that the
/// spans of a second parse point into the original text. `None` when no
/// whitespace follows `at`.
pub(super) fn patched(text: &str, missing: &Missing) -> Option<String> {
    let (at, brace) = match missing {
        Missing::Close { at, .. } => (*at, "}"),
        Missing::Open { at, .. } => (*at, "{"),
    };
    let next = text.as_bytes().get(at)?;
    if !matches!(next, b' ' | b'\t' | b'\n' | b'\r') {
        return None;
    }
    let mut out = String::with_capacity(text.len());
    out.push_str(&text[..at]);
    out.push_str(brace);
    out.push_str(&text[at + 1..]);
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_inner_close_is_found_before_the_line_that_dedents() {
        let text = "skeleton s {\n    joint r = A {\n        joint a = B {\n            joint b = C\n        joint c = D\n    }\n}\n";
        let Some(Missing::Close { at, open, line }) = locate(text) else {
            panic!("no missing `}}` found");
        };
        assert_eq!(&text[..at].lines().last(), &Some("            joint b = C"));
        assert_eq!(&text[open.start..open.end], "{");
        assert_eq!(indent_of(text, open.start), 8);
        assert_eq!(&text[line.clone()], "joint");
        assert_eq!(indent_of(text, line.start), 8);
    }

    #[test]
    fn a_missing_open_is_found_on_the_joint_line_indented_like_the_close() {
        let text = "skeleton s {\n    joint r = A {\n        joint a = B\n            joint b = C\n        }\n        joint c = D\n    }\n}\n";
        let Some(Missing::Open { at, .. }) = locate(text) else {
            panic!("no missing `{{` found");
        };
        assert!(text[..at].ends_with("joint a = B"));
        let missing = locate(text).expect("found above");
        let fixed = patched(text, &missing).expect("a newline follows the head");
        assert!(fixed.contains("joint a = B{"));
        assert_eq!(fixed.len(), text.len());
    }

    #[test]
    fn well_formed_and_flat_files_show_nothing() {
        assert_eq!(
            locate("skeleton s {\n    joint a = B {\n        joint c = D\n    }\n}\n"),
            None
        );
        assert_eq!(
            locate("skeleton s {\njoint a = B {\njoint c = D\n}\n"),
            None
        );
    }
}
