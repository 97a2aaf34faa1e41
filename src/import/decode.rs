//! The text of an OpenSim model that is not all UTF-8. Models are UTF-8,
//! but lab tools and editors on Windows write the free text of a model
//! (its `<credits>` and `<publications>`, comments) in Windows-1252, so a
//! model whose every joint, body and marker is fine would be refused for
//! an accent in an author's name. Such a byte is read as its Windows-1252
//! character, with a warning; a byte anywhere else (a name, a number, a
//! tag) is still refused (E0001): what the skeleton is built from must be
//! the bytes the file holds.

use std::ops::Range;

use crate::diagnostics::{codes, Diagnostic};
use crate::source::{FileId, Span};

/// The elements of an OpenSim model that hold free text, from which no
/// joint, body or marker is read.
const FREE_TEXT: [&str; 2] = ["credits", "publications"];

/// A model's text in which some bytes were read as Windows-1252.
#[derive(Debug, Clone, PartialEq)]
pub struct Decoded {
    pub text: String,
    /// The free texts that held such bytes, in the file's order.
    pub places: Vec<Reread>,
}

/// One free text (an element's text or a comment) that held bytes that are
/// not UTF-8.
#[derive(Debug, Clone, PartialEq)]
pub struct Reread {
    /// What holds them: "`<publications>`" or "a comment".
    pub place: String,
    /// The bytes, in the file's order.
    pub bytes: Vec<RereadByte>,
}

/// A byte that is not UTF-8, read as Windows-1252.
#[derive(Debug, Clone, PartialEq)]
pub struct RereadByte {
    pub byte: u8,
    /// Its offset in the file.
    pub offset: usize,
    /// The character it was read as.
    pub read_as: char,
    /// That character in [`Decoded::text`].
    pub range: Range<usize>,
}

/// Why a model that is not valid UTF-8 is refused (E0001).
#[derive(Debug, Clone, PartialEq)]
pub enum Refused {
    /// Not an OpenSim model, not XML, a NUL byte, or a byte that has no
    /// Windows-1252 character: refused as any file that is not UTF-8.
    Plain,
    /// The first byte that is not UTF-8 and lies outside free text, at this
    /// offset of the file (bytes before it, in free text, would be read).
    OutsideFreeText { offset: usize },
}

/// The text of `bytes`, an OpenSim model that is not valid UTF-8, when
/// every byte that is not UTF-8 lies in free text: read as Windows-1252
/// there.
pub fn decode(bytes: &[u8]) -> Result<Decoded, Refused> {
    if bytes.contains(&0) {
        return Err(Refused::Plain);
    }
    let (text, reread) = read_as_windows_1252(bytes).ok_or(Refused::Plain)?;
    if reread.is_empty() || super::detect(&text) != Some(super::Kind::OpenSim) {
        return Err(Refused::Plain);
    }
    let free_texts = free_texts(&text).ok_or(Refused::Plain)?;
    // Bytes in the same free text make one place, labelled together.
    let mut places: Vec<(usize, Reread)> = Vec::new();
    for byte in reread {
        let holder = free_texts
            .iter()
            .position(|(_, range)| range.start <= byte.range.start && byte.range.end <= range.end)
            .ok_or(Refused::OutsideFreeText {
                offset: byte.offset,
            })?;
        match places.last_mut() {
            Some((last, place)) if *last == holder => place.bytes.push(byte),
            _ => places.push((
                holder,
                Reread {
                    place: free_texts[holder].0.clone(),
                    bytes: vec![byte],
                },
            )),
        }
    }
    Ok(Decoded {
        text,
        places: places.into_iter().map(|(_, place)| place).collect(),
    })
}

/// The free texts of a model (comments, and the text of [`FREE_TEXT`]
/// elements), each with what holds it; `None` when `text` is not XML.
fn free_texts(text: &str) -> Option<Vec<(String, Range<usize>)>> {
    let document =
        roxmltree::Document::parse_with_options(text, crate::xml::parsing_options()).ok()?;
    let found = document
        .descendants()
        .filter_map(|node| {
            if node.is_comment() {
                return Some(("a comment".to_string(), node.range()));
            }
            let element = node.parent_element()?;
            let name = element.tag_name().name();
            (node.is_text() && FREE_TEXT.contains(&name))
                .then(|| (format!("`<{name}>`"), node.range()))
        })
        .collect();
    Some(found)
}

/// `bytes` as text, each byte that is not part of valid UTF-8 read as its
/// Windows-1252 character; `None` when one has none (0x81, 0x8D, 0x8F,
/// 0x90, 0x9D).
fn read_as_windows_1252(bytes: &[u8]) -> Option<(String, Vec<RereadByte>)> {
    let mut text = String::with_capacity(bytes.len() + 16);
    let mut reread = Vec::new();
    let mut rest = bytes;
    let mut offset = 0;
    loop {
        match std::str::from_utf8(rest) {
            Ok(valid) => {
                text.push_str(valid);
                return Some((text, reread));
            }
            Err(error) => {
                let (valid, after) = rest.split_at(error.valid_up_to());
                text.push_str(std::str::from_utf8(valid).ok()?);
                offset += valid.len();
                let bad = error.error_len().unwrap_or(after.len());
                for &byte in &after[..bad] {
                    let read_as = windows_1252(byte)?;
                    let start = text.len();
                    text.push(read_as);
                    reread.push(RereadByte {
                        byte,
                        offset,
                        read_as,
                        range: start..text.len(),
                    });
                    offset += 1;
                }
                rest = &after[bad..];
            }
        }
    }
}

/// The Windows-1252 character of a byte that is not ASCII.
fn windows_1252(byte: u8) -> Option<char> {
    /// 0x80 to 0x9F; `None` for the five bytes Windows-1252 leaves out.
    const HIGH: [Option<char>; 32] = [
        Some('€'),
        None,
        Some('‚'),
        Some('ƒ'),
        Some('„'),
        Some('…'),
        Some('†'),
        Some('‡'),
        Some('ˆ'),
        Some('‰'),
        Some('Š'),
        Some('‹'),
        Some('Œ'),
        None,
        Some('Ž'),
        None,
        None,
        Some('‘'),
        Some('’'),
        Some('“'),
        Some('”'),
        Some('•'),
        Some('–'),
        Some('—'),
        Some('˜'),
        Some('™'),
        Some('š'),
        Some('›'),
        Some('œ'),
        None,
        Some('ž'),
        Some('Ÿ'),
    ];
    match byte {
        0x80..=0x9F => HIGH[usize::from(byte - 0x80)],
        // 0xA0 to 0xFF are Latin-1, the code points of the same number.
        0xA0..=0xFF => Some(char::from(byte)),
        _ => None,
    }
}

impl Decoded {
    /// One warning per free text that held bytes read as Windows-1252,
    /// naming the first byte and labelling each, in `file` (the model,
    /// holding [`Decoded::text`]).
    pub fn warnings(&self, file: FileId) -> Vec<Diagnostic> {
        self.places
            .iter()
            .filter_map(|place| {
                let (first, others) = place.bytes.split_first()?;
                let bytes = if others.is_empty() {
                    format!(
                        "the byte 0x{:02X} at byte offset {}, which is not UTF-8",
                        first.byte, first.offset
                    )
                } else {
                    format!(
                        "{} bytes that are not UTF-8 (the first, 0x{:02X}, at byte offset {})",
                        place.bytes.len(),
                        first.byte,
                        first.offset
                    )
                };
                let mut warning = Diagnostic::new(
                    &codes::WINDOWS_1252_TEXT,
                    format!("{} holds {bytes}: read as Windows-1252", place.place),
                )
                .with_primary(
                    Span::new(file, first.range.clone()),
                    format!("0x{:02X}, read as `{}`", first.byte, first.read_as),
                );
                for other in others {
                    warning = warning.with_secondary(
                        Span::new(file, other.range.clone()),
                        format!("0x{:02X}, read as `{}`", other.byte, other.read_as),
                    );
                }
                Some(warning.with_help(
                    "re-save the model as UTF-8; only free text is read this way, names and numbers must be UTF-8",
                ))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MODEL: &[u8] = b"<OpenSimDocument><Model name=\"a\"><publications>Ren\xe9 \x93Gait\x94</publications><!-- caf\xe9 --><BodySet/></Model></OpenSimDocument>\n";

    #[test]
    fn free_text_is_read_as_windows_1252_and_each_place_is_one_warning() {
        let decoded = decode(MODEL).expect("only free text holds them");
        assert!(decoded
            .text
            .contains("<publications>René “Gait”</publications><!-- café -->"));
        let places: Vec<(&str, Vec<u8>)> = decoded
            .places
            .iter()
            .map(|p| (p.place.as_str(), p.bytes.iter().map(|b| b.byte).collect()))
            .collect();
        assert_eq!(
            places,
            [
                ("`<publications>`", vec![0xE9, 0x93, 0x94]),
                ("a comment", vec![0xE9])
            ]
        );
        let first = &decoded.places[0].bytes[0];
        assert_eq!(MODEL[first.offset], 0xE9);
        assert_eq!(&decoded.text[first.range.clone()], "é");
        let warnings = decoded.warnings(FileId(0));
        assert_eq!(warnings.len(), 2);
        assert_eq!(
            warnings[1].message,
            "a comment holds the byte 0xE9 at byte offset 81, which is not UTF-8: read as Windows-1252"
        );
        assert_eq!(
            warnings[0].message,
            "`<publications>` holds 3 bytes that are not UTF-8 (the first, 0xE9, at byte offset 50): read as Windows-1252"
        );
    }

    #[test]
    fn a_byte_in_a_name_or_outside_free_text_is_still_refused() {
        // The first byte outside free text is named, even after one inside.
        let in_a_name: &[u8] = b"<OpenSimDocument><Model name=\"a\"><credits>Ren\xe9</credits><MarkerSet><objects><Marker name=\"L\xe9\"/></objects></MarkerSet></Model></OpenSimDocument>";
        let offset = in_a_name
            .iter()
            .rposition(|b| *b == 0xE9)
            .expect("the byte");
        assert_eq!(decode(in_a_name), Err(Refused::OutsideFreeText { offset }));
        assert_eq!(
            decode(b"<OpenSimDocument><Model name=\"a\xe9\"><publications>x</publications></Model></OpenSimDocument>"),
            Err(Refused::OutsideFreeText { offset: 31 })
        );
        for model in [
            &b"<OpenSimDocument><Model name=\"a\"><credits>\x81</credits></Model></OpenSimDocument>"[..],
            b"<KinematicModel><credits>Ren\xe9</credits></KinematicModel>",
            b"<OpenSimDocument><Model><publications>Ren\xe9</publications>\0</Model></OpenSimDocument>",
            b"<OpenSimDocument><Model><publications>Ren\xe9</publications>",
        ] {
            assert_eq!(
                decode(model),
                Err(Refused::Plain),
                "{}",
                String::from_utf8_lossy(model)
            );
        }
    }
}
