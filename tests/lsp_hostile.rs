//! Hostile editing: 1,000 seeded random edits on the std files through
//! `didChange` ranges (insertions and deletions at random places, in the
//! middle of surrogate pairs, past line ends, around `\r\n` pairs, with
//! multi-byte and line-break text). The server must not panic, and every
//! range it publishes must lie inside the document as the client holds
//! it, in UTF-16 positions on character boundaries. Every 100 edits a
//! fresh document with the client's text must get the same diagnostics,
//! so the server's text is the client's.

#[path = "lsp/harness.rs"]
mod harness;

use harness::Client;
use serde_json::{json, Value};

/// A deterministic generator (64-bit LCG).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 33
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// The client's model of the text: lines as the protocol splits them.
fn lines(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut start = 0;
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'\n' || bytes[i] == b'\r' {
            out.push((start, i));
            if bytes[i] == b'\r' && bytes.get(i + 1) == Some(&b'\n') {
                i += 1;
            }
            start = i + 1;
        }
        i += 1;
    }
    out.push((start, bytes.len()));
    out
}

/// The byte offset of a (line, UTF-16 character) position, clamped as
/// the protocol says: past the line's end is its end, inside a surrogate
/// pair is the character's start, past the last line is the text's end.
fn offset(text: &str, line: usize, character: usize) -> usize {
    let all = lines(text);
    let Some(&(start, end)) = all.get(line) else {
        return text.len();
    };
    let mut units = 0;
    for (i, c) in text[start..end].char_indices() {
        if units + c.len_utf16() > character {
            return start + i;
        }
        units += c.len_utf16();
    }
    end
}

fn utf16_len(text: &str, line: usize) -> usize {
    let (start, end) = lines(text)[line];
    text[start..end].chars().map(char::len_utf16).sum()
}

/// Whether a published position names a character boundary of `text`.
fn inside(text: &str, position: &Value) -> bool {
    let line = position["line"].as_u64().unwrap_or(u64::MAX) as usize;
    let character = position["character"].as_u64().unwrap_or(u64::MAX) as usize;
    let all = lines(text);
    if line >= all.len() || character > utf16_len(text, line) {
        return false;
    }
    let (start, end) = all[line];
    let mut units = 0;
    for c in text[start..end].chars() {
        if units == character {
            return true;
        }
        units += c.len_utf16();
        if units > character {
            return false;
        }
    }
    units == character
}

const PIECES: &[&str] = &[
    "é",
    "😀",
    "\r\n",
    "\r",
    "\n",
    "{",
    "}",
    "(",
    ")",
    ",",
    "\"",
    "joint ",
    "x = ",
    "avg(",
    "LASI",
    "1.5cm",
    " ",
    "//",
    "/*",
    "*/",
    "skeleton q {",
    "use \"std/human\"\n",
    "ß\u{301}",
];

#[test]
fn a_thousand_random_edits_on_the_std_files() {
    let mut client = Client::start(&[], Value::Null);
    let mut random = Lcg(0x5eed_5ce1);
    let files: Vec<(&str, &str)> = skelc::std_skeletons::FILES.to_vec();
    let mut texts: Vec<String> = Vec::new();
    for (name, text) in &files {
        // Some CRLF files too, and a multi-byte start.
        let text = if name.len() % 2 == 0 {
            text.replace('\n', "\r\n")
        } else {
            format!("😀é{text}")
        };
        client.open(&format!("{name}.skel"), &text);
        let _ = client.diagnostics(&format!("{name}.skel"));
        texts.push(text);
    }
    for edit in 0..1_000 {
        let which = random.below(files.len());
        let name = format!("{}.skel", files[which].0);
        let text = &mut texts[which];
        let count = lines(text).len();
        let pick = |random: &mut Lcg| {
            // Mostly real lines, some past the end; characters past the line end too.
            let line = random.below(count + 2);
            let character = random.below(90);
            (line, character)
        };
        let a = pick(&mut random);
        let b = if random.below(3) == 0 {
            a
        } else {
            pick(&mut random)
        };
        let (start, end) = if (a.0, a.1) <= (b.0, b.1) {
            (a, b)
        } else {
            (b, a)
        };
        let inserted: String = if random.below(3) == 0 {
            String::new()
        } else {
            (0..1 + random.below(3))
                .map(|_| PIECES[random.below(PIECES.len())])
                .collect()
        };
        let (from, to) = (offset(text, start.0, start.1), offset(text, end.0, end.1));
        let (from, to) = (from.min(to), to.max(from));
        text.replace_range(from..to, &inserted);
        let version = edit + 2;
        client.notify(
            "textDocument/didChange",
            json!({
                "textDocument": { "uri": client.uri(&name), "version": version },
                "contentChanges": [{
                    "range": {
                        "start": { "line": start.0, "character": start.1 },
                        "end": { "line": end.0, "character": end.1 },
                    },
                    "text": inserted,
                }],
            }),
        );
        let published = client.diagnostics(&name);
        assert_eq!(published["version"], version);
        for d in published["diagnostics"].as_array().expect("a list") {
            for end in ["start", "end"] {
                assert!(
                    inside(text, &d["range"][end]),
                    "edit {edit}: {d} outside the text {text:?}"
                );
            }
        }
        if edit % 100 == 99 {
            let twin = format!("{}_twin_{edit}.skel", files[which].0);
            client.open(&twin, text);
            let fresh = client.diagnostics(&twin);
            let strip = |v: &Value| {
                v["diagnostics"]
                    .as_array()
                    .expect("a list")
                    .iter()
                    .map(|d| (d["code"].clone(), d["range"].clone()))
                    .collect::<Vec<_>>()
            };
            assert_eq!(
                strip(&fresh),
                strip(&published),
                "edit {edit}: the server's text is not the client's"
            );
        }
    }
    client.shutdown();
}
