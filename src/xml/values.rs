//! Attribute values as XML delivers them (entities decoded, whitespace
//! normalized) together with where each of their bytes was in the file, so
//! that a name inside `rule="avg(LASI, &quot;R.ASIS&quot;)"` is underlined
//! at its own place in the XML.

use std::ops::Range;

/// A decoded attribute value and the file offset of each of its bytes.
#[derive(Debug, Clone, PartialEq)]
pub struct AttributeText {
    /// The value with entities decoded and whitespace normalized.
    pub text: String,
    /// `origins[i]` is the file offset of the raw text that produced byte
    /// `i` of `text`; one extra entry holds the end of the raw value, so
    /// that an end offset `text.len()` maps too.
    origins: Vec<usize>,
    /// Set when positions inside the value are unknown: every range then
    /// maps to the whole value.
    whole: Option<Range<usize>>,
}

impl AttributeText {
    /// Decodes the raw value `raw`, found at byte `offset` of the file.
    /// Returns `None` when the raw text holds a reference this decoder does
    /// not understand (XML parsers reject those before we get here).
    pub fn decode(raw: &str, offset: usize) -> Option<AttributeText> {
        let mut text = String::with_capacity(raw.len());
        let mut origins = Vec::with_capacity(raw.len() + 1);
        let mut rest = raw.char_indices().peekable();
        while let Some((i, c)) = rest.next() {
            let at = offset + i;
            let decoded = match c {
                '&' => {
                    let end = raw.get(i..)?.find(';')? + i;
                    let reference = raw.get(i + 1..end)?;
                    // Skip the reference's characters; the loop resumes after `;`.
                    while rest.peek().is_some_and(|(j, _)| *j <= end) {
                        rest.next();
                    }
                    decode_reference(reference)?
                }
                // XML attribute-value normalization: a line end (CRLF
                // counts as one) and each tab become one space.
                '\r' => {
                    if rest.peek().is_some_and(|(_, n)| *n == '\n') {
                        rest.next();
                    }
                    ' '
                }
                '\n' | '\t' => ' ',
                other => other,
            };
            for _ in 0..decoded.len_utf8() {
                origins.push(at);
            }
            text.push(decoded);
        }
        origins.push(offset + raw.len());
        Some(AttributeText {
            text,
            origins,
            whole: None,
        })
    }

    /// A value whose inner positions are unknown; every range maps to
    /// `whole`, the value's range in the file.
    pub fn opaque(text: &str, whole: Range<usize>) -> AttributeText {
        AttributeText {
            text: text.to_string(),
            origins: Vec::new(),
            whole: Some(whole),
        }
    }

    /// The file offset of byte `index` of the decoded text.
    pub fn origin(&self, index: usize) -> usize {
        let last = self.origins.last().copied().unwrap_or(0);
        self.origins.get(index).copied().unwrap_or(last)
    }

    /// The file range of a range of the decoded text. An end that falls
    /// inside a reference extends to the end of that reference.
    pub fn file_range(&self, range: Range<usize>) -> Range<usize> {
        if let Some(whole) = &self.whole {
            return whole.clone();
        }
        let start = self.origin(range.start);
        let end = if range.end > range.start {
            // The last byte's origin, then to the start of the next one.
            let last = self.origin(range.end - 1);
            let next = self.origin(range.end);
            next.max(last + 1)
        } else {
            start
        };
        start..end
    }

    /// The whitespace-separated words of the value, with their ranges in
    /// the decoded text.
    pub fn words(&self) -> Vec<(&str, Range<usize>)> {
        let mut words = Vec::new();
        let mut start = None;
        for (i, c) in self.text.char_indices() {
            match (c.is_whitespace(), start) {
                (true, Some(s)) => {
                    words.push((&self.text[s..i], s..i));
                    start = None;
                }
                (false, None) => start = Some(i),
                _ => {}
            }
        }
        if let Some(s) = start {
            words.push((&self.text[s..], s..self.text.len()));
        }
        words
    }
}

fn decode_reference(reference: &str) -> Option<char> {
    match reference {
        "lt" => Some('<'),
        "gt" => Some('>'),
        "amp" => Some('&'),
        "apos" => Some('\''),
        "quot" => Some('"'),
        _ => {
            let number = reference.strip_prefix('#')?;
            let code = match number.strip_prefix('x') {
                Some(hex) => u32::from_str_radix(hex, 16).ok()?,
                None => number.parse().ok()?,
            };
            char::from_u32(code)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_values_map_one_to_one() {
        let value = AttributeText::decode("LSHO RSHO", 10).unwrap();
        assert_eq!(value.text, "LSHO RSHO");
        assert_eq!(value.file_range(5..9), 15..19);
        let words = value.words();
        assert_eq!(words, vec![("LSHO", 0..4), ("RSHO", 5..9)]);
    }

    #[test]
    fn entities_map_back_to_their_whole_reference() {
        // avg(&quot;R.ASIS&quot;, LASI)
        let raw = "avg(&quot;R.ASIS&quot;, LASI)";
        let value = AttributeText::decode(raw, 0).unwrap();
        assert_eq!(value.text, "avg(\"R.ASIS\", LASI)");
        // The quoted string `"R.ASIS"` covers both references.
        let start = value.text.find('"').unwrap();
        let end = value.text.rfind('"').unwrap() + 1;
        assert_eq!(&raw[value.file_range(start..end)], "&quot;R.ASIS&quot;");
        let lasi = value.text.find("LASI").unwrap();
        assert_eq!(&raw[value.file_range(lasi..lasi + 4)], "LASI");
    }

    #[test]
    fn line_ends_and_tabs_become_spaces() {
        let value = AttributeText::decode("A\r\nB\tC", 0).unwrap();
        assert_eq!(value.text, "A B C");
        assert_eq!(value.file_range(2..3), 3..4);
        assert_eq!(value.file_range(4..5), 5..6);
    }

    #[test]
    fn numeric_references_decode() {
        let value = AttributeText::decode("&#65;&#x42;", 0).unwrap();
        assert_eq!(value.text, "AB");
        assert_eq!(value.file_range(1..2), 5..11);
    }

    #[test]
    fn unknown_references_are_refused() {
        assert_eq!(AttributeText::decode("&nope;", 0), None);
        assert_eq!(AttributeText::decode("a & b", 0), None);
    }
}
