//! A token splitter used around the grammar, never instead of it: it finds
//! the whole token at an error position (so that a label covers `}` or
//! `"R.ASIS` exactly), the next statement to resume at after an error, and
//! the nesting depth before pest runs. It knows only token boundaries; what
//! is valid where is the grammar's business.

use std::ops::Range;

/// The kinds of tokens the splitter tells apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TokenKind {
    /// An identifier or keyword.
    Word,
    /// A number, with any letters glued to it (`12`, `-20mm`, `3km`).
    Number,
    /// A string; `terminated` is false when the line ended first.
    String {
        terminated: bool,
    },
    LineComment,
    BlockComment {
        terminated: bool,
    },
    /// Any other single character.
    Punct(char),
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Token {
    pub kind: TokenKind,
    pub range: Range<usize>,
}

/// Splits `text[start..]` into tokens, skipping whitespace.
pub struct Tokens<'t> {
    text: &'t str,
    pos: usize,
}

impl<'t> Tokens<'t> {
    pub fn new(text: &'t str, start: usize) -> Tokens<'t> {
        Tokens { text, pos: start }
    }
}

fn is_word_byte(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

impl Iterator for Tokens<'_> {
    type Item = Token;

    fn next(&mut self) -> Option<Token> {
        let bytes = self.text.as_bytes();
        self.pos = blank_end(bytes, self.pos, |b| b.is_ascii_whitespace());
        // A byte-order mark counts as whitespace.
        if self.text.get(self.pos..)?.starts_with('\u{feff}') {
            self.pos += '\u{feff}'.len_utf8();
            return self.next();
        }
        let start = self.pos;
        let first = *bytes.get(start)?;
        let second = bytes.get(start + 1).copied();
        let end_of = |from: usize, stop: &dyn Fn(u8) -> bool| {
            let mut i = from;
            while bytes.get(i).is_some_and(|&b| !stop(b)) {
                i += 1;
            }
            i
        };
        let (kind, end) = match first {
            b'/' if second == Some(b'/') => (
                TokenKind::LineComment,
                end_of(start, &|b| b == b'\n' || b == b'\r'),
            ),
            b'/' if second == Some(b'*') => match self.text[start + 2..].find("*/") {
                Some(i) => (
                    TokenKind::BlockComment { terminated: true },
                    start + 2 + i + 2,
                ),
                None => (
                    TokenKind::BlockComment { terminated: false },
                    self.text.len(),
                ),
            },
            b'"' => {
                let mut i = start + 1;
                let mut terminated = false;
                while let Some(&b) = bytes.get(i) {
                    match b {
                        b'"' => {
                            terminated = true;
                            i += 1;
                            break;
                        }
                        b'\n' | b'\r' => break,
                        // Skip the escaped character, unless it is a line end.
                        b'\\' if bytes.get(i + 1).is_some_and(|&n| n != b'\n' && n != b'\r') => {
                            i += 2
                        }
                        _ => i += 1,
                    }
                }
                // `i` may sit inside a multi-byte character after an escape.
                while !self.text.is_char_boundary(i) {
                    i += 1;
                }
                (TokenKind::String { terminated }, i)
            }
            b'-' if second.is_some_and(|b| b.is_ascii_digit()) => {
                (TokenKind::Number, end_of(start + 1, &number_stop))
            }
            b if b.is_ascii_digit() => (TokenKind::Number, end_of(start, &number_stop)),
            b if is_word_byte(b) => (TokenKind::Word, end_of(start, &|b| !is_word_byte(b))),
            _ => {
                let c = self.text[start..].chars().next()?;
                (TokenKind::Punct(c), start + c.len_utf8())
            }
        };
        self.pos = end;
        Some(Token {
            kind,
            range: start..end,
        })
    }
}

/// Where the run of `blank` bytes at `from` ends. Most of a formatted
/// file is indentation, and it is scanned before and during parsing, so
/// runs of eight spaces are skipped eight at a time (see
/// docs/performance.md). `blank` must accept a space.
pub fn blank_end(bytes: &[u8], from: usize, blank: impl Fn(u8) -> bool) -> usize {
    let mut i = from;
    loop {
        if bytes.get(i..i + 8) == Some(b"        ") {
            i += 8;
        } else if bytes.get(i).is_some_and(|&b| blank(b)) {
            i += 1;
        } else {
            return i;
        }
    }
}

/// Where a number token ends: digits, letters, `_` and `.` followed by a
/// digit belong to it; so does a sign right after an exponent `e`.
fn number_stop(b: u8) -> bool {
    !(is_word_byte(b) || b == b'.' || b == b'+' || b == b'-')
}

/// The token that covers `pos` or is the first after it, lexing from
/// `from` (a token boundary at or before `pos`). `None` at the end of the
/// text.
pub fn token_at(text: &str, from: usize, pos: usize) -> Option<Token> {
    Tokens::new(text, from).find(|t| t.range.end > pos)
}

/// Whether only spaces and tabs stand between the start of the line and
/// `pos` (a byte-order mark may open the line).
///
/// Scans back only over that indentation: looking for the line start first
/// made every call cost the length of the line, and recovery calls this
/// for each token, so a long line of junk took quadratic time.
pub fn starts_line(text: &str, pos: usize) -> bool {
    let Some(before) = text.get(..pos) else {
        return false;
    };
    let indent = before.trim_end_matches([' ', '\t']);
    let rest = indent.trim_end_matches('\u{feff}');
    rest.is_empty() || rest.ends_with(['\n', '\r'])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<(TokenKind, &str)> {
        Tokens::new(text, 0)
            .map(|t| (t.kind, &text[t.range]))
            .collect()
    }

    #[test]
    fn numbers_keep_their_units_and_exponents() {
        assert_eq!(
            kinds("-20mm 1e-3 3km"),
            vec![
                (TokenKind::Number, "-20mm"),
                (TokenKind::Number, "1e-3"),
                (TokenKind::Number, "3km"),
            ]
        );
    }

    #[test]
    fn an_unterminated_string_stops_at_the_line_end() {
        assert_eq!(
            kinds("\"R.AS\nx"),
            vec![
                (TokenKind::String { terminated: false }, "\"R.AS"),
                (TokenKind::Word, "x"),
            ]
        );
    }

    #[test]
    fn braces_in_strings_and_comments_are_not_tokens() {
        assert_eq!(
            kinds("\"{\" // {\n/* { */ }"),
            vec![
                (TokenKind::String { terminated: true }, "\"{\""),
                (TokenKind::LineComment, "// {"),
                (TokenKind::BlockComment { terminated: true }, "/* { */"),
                (TokenKind::Punct('}'), "}"),
            ]
        );
    }
}
