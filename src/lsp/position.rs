//! Byte offsets (the spans of every stage) and the protocol's positions:
//! 0-based lines and UTF-16 code units within a line.
//!
//! The protocol's lines end at `\n`, `\r\n` or a lone `\r`, so a `\r\n`
//! pair is one line end and no position lies between its two bytes. A
//! position past the end of its line means the line's end, a line past
//! the last means the end of the text, and a character in the middle of a
//! surrogate pair means the start of that character: every position the
//! client sends names a character boundary of the text.

use lsp_types::{Position, Range};

/// Where each line of a text starts, to convert offsets both ways.
#[derive(Debug, Clone)]
pub struct LineIndex {
    /// Byte offset of each line's first character.
    starts: Vec<usize>,
    /// Byte offset of each line's end (before its line terminator).
    ends: Vec<usize>,
}

impl LineIndex {
    pub fn new(text: &str) -> LineIndex {
        let bytes = text.as_bytes();
        let mut starts = vec![0];
        let mut ends = Vec::new();
        let mut i = 0;
        while i < bytes.len() {
            match bytes[i] {
                b'\n' => {
                    ends.push(i);
                    starts.push(i + 1);
                }
                b'\r' => {
                    ends.push(i);
                    if bytes.get(i + 1) == Some(&b'\n') {
                        i += 1;
                    }
                    starts.push(i + 1);
                }
                _ => {}
            }
            i += 1;
        }
        ends.push(bytes.len());
        LineIndex { starts, ends }
    }

    /// How many lines the protocol sees (a text ending in a line break has
    /// an empty last line).
    pub fn line_count(&self) -> usize {
        self.starts.len()
    }

    /// The byte range of a 0-based line, without its line terminator.
    pub fn line(&self, line: usize) -> Option<std::ops::Range<usize>> {
        Some(*self.starts.get(line)?..*self.ends.get(line)?)
    }

    /// The protocol position of a byte offset. An offset inside a
    /// character (or inside a `\r\n` pair) counts from the character's
    /// start; an offset past the end is the end.
    pub fn position(&self, text: &str, offset: usize) -> Position {
        let offset = floor_char_boundary(text, offset.min(text.len()));
        let line = match self.starts.binary_search(&offset) {
            Ok(line) => line,
            Err(next) => next.saturating_sub(1),
        };
        let start = self.starts[line];
        let end = self.ends[line].max(start);
        let upto = offset.min(end);
        let character: usize = text
            .get(start..upto)
            .unwrap_or("")
            .chars()
            .map(char::len_utf16)
            .sum();
        Position::new(line as u32, character as u32)
    }

    /// The byte offset of a protocol position, clamped as the protocol
    /// says (see the module's comment).
    pub fn offset(&self, text: &str, position: Position) -> usize {
        let line = position.line as usize;
        let Some(range) = self.line(line) else {
            return text.len();
        };
        let wanted = position.character as usize;
        let mut units = 0;
        for (i, c) in text.get(range.clone()).unwrap_or("").char_indices() {
            let next = units + c.len_utf16();
            if next > wanted {
                return range.start + i;
            }
            units = next;
        }
        range.end
    }

    pub fn range(&self, text: &str, bytes: std::ops::Range<usize>) -> Range {
        Range::new(
            self.position(text, bytes.start),
            self.position(text, bytes.end),
        )
    }

    /// The byte range of a protocol range; a reversed range is emptied at
    /// its start.
    pub fn bytes(&self, text: &str, range: Range) -> std::ops::Range<usize> {
        let start = self.offset(text, range.start);
        let end = self.offset(text, range.end);
        start.min(end)..end.max(start)
    }
}

/// The largest character boundary at or before `offset`.
fn floor_char_boundary(text: &str, mut offset: usize) -> usize {
    while offset > 0 && !text.is_char_boundary(offset) {
        offset -= 1;
    }
    offset
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utf16_columns_count_surrogate_pairs_twice() {
        let text = "a😀b\né";
        let index = LineIndex::new(text);
        assert_eq!(index.position(text, 5), Position::new(0, 3));
        assert_eq!(index.offset(text, Position::new(0, 3)), 5);
        // Inside the pair: the start of the character.
        assert_eq!(index.offset(text, Position::new(0, 2)), 1);
        // A byte offset inside the emoji counts from its start.
        assert_eq!(index.position(text, 3), Position::new(0, 1));
        assert_eq!(index.position(text, text.len()), Position::new(1, 1));
    }

    #[test]
    fn crlf_and_lone_cr_end_lines_and_past_the_end_clamps() {
        let text = "ab\r\ncd\ref";
        let index = LineIndex::new(text);
        assert_eq!(index.line_count(), 3);
        assert_eq!(index.offset(text, Position::new(0, 9)), 2);
        assert_eq!(index.offset(text, Position::new(1, 0)), 4);
        assert_eq!(index.offset(text, Position::new(2, 1)), 8);
        assert_eq!(index.offset(text, Position::new(7, 0)), text.len());
        // Between the `\r` and the `\n`: the end of line 0.
        assert_eq!(index.position(text, 3), Position::new(0, 2));
    }
}
