//! The hostile-input table: each row is an input that a broken, foreign or
//! malicious file could hold, and the diagnostic code skelc must answer it
//! with. Large inputs are generated in code. See `docs/robustness.md`.

use std::io::{BufRead, Read};

use skelc::capture::{TrcReader, MAX_LINE_BYTES};
use skelc::diagnostics::Diagnostic;
use skelc::source::SourceMap;

/// A capture header for `markers` markers named `M1`, `M2`, ...
fn trc_header(markers: usize) -> String {
    let mut text = String::from(
        "PathFileType\t4\t(X/Y/Z)\tcap.trc\n\
         DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n",
    );
    text.push_str(&format!(
        "100\t100\t1\t{markers}\tmm\t100\t1\t1\nFrame#\tTime"
    ));
    for i in 1..=markers {
        text.push_str(&format!("\tM{i}\t\t"));
    }
    text.push_str("\n\t");
    for i in 1..=markers {
        text.push_str(&format!("\tX{i}\tY{i}\tZ{i}"));
    }
    text.push('\n');
    text
}

/// Reads a whole capture the way `skelc markers` does and returns every
/// diagnostic with the source map its labels point into.
fn read_trc(input: impl BufRead) -> (Vec<Diagnostic>, SourceMap) {
    let mut sources = SourceMap::new();
    match TrcReader::open("cap.trc", input, &mut sources) {
        Err(problems) => (problems, sources),
        Ok((reader, mut diagnostics)) => {
            let (_, found) = reader.summarize(&mut sources);
            diagnostics.extend(found);
            (diagnostics, sources)
        }
    }
}

/// A reader of `len` bytes of `fill` after `prefix`, made as it is read:
/// a line far longer than memory should hold, without holding it here.
struct Endless {
    prefix: std::io::Cursor<Vec<u8>>,
    fill: u8,
    left: u64,
}

impl Read for Endless {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.prefix.read(buf)?;
        if n > 0 {
            return Ok(n);
        }
        let n = (buf.len() as u64).min(self.left) as usize;
        buf[..n].fill(self.fill);
        self.left -= n as u64;
        Ok(n)
    }
}

fn codes(diagnostics: &[Diagnostic]) -> Vec<&'static str> {
    diagnostics.iter().map(|d| d.code.id).collect()
}

#[test]
fn a_data_row_longer_than_the_line_limit_is_refused_with_e0007() {
    let input = Endless {
        prefix: std::io::Cursor::new(format!("{}1\t0.0\t", trc_header(1)).into_bytes()),
        fill: b'7',
        left: MAX_LINE_BYTES as u64 + 10,
    };
    let (diagnostics, sources) = read_trc(std::io::BufReader::new(input));
    assert_eq!(codes(&diagnostics), ["E0007"]);
    let label = diagnostics[0].primary().expect("a primary label");
    // The label shows the start of line 6 only, not the whole line.
    assert_eq!(
        sources
            .get(label.span.file)
            .line_column(label.span.start as usize),
        (6, 1)
    );
    assert!(sources.slice(label.span).len() <= 80);
    let expected = format!("line 6 of `cap.trc` is {} bytes long", MAX_LINE_BYTES + 16);
    assert!(
        diagnostics[0].message.starts_with(&expected),
        "{}",
        diagnostics[0].message
    );
}

#[test]
fn a_header_line_longer_than_the_line_limit_is_refused_with_e0007() {
    let input = Endless {
        prefix: std::io::Cursor::new(b"PathFileType\t4\t".to_vec()),
        fill: b'x',
        left: MAX_LINE_BYTES as u64,
    };
    let (diagnostics, _) = read_trc(std::io::BufReader::new(input));
    assert_eq!(codes(&diagnostics), ["E0007"]);
    assert!(diagnostics[0].message.starts_with("line 1 of"));
}

// ---- the table -------------------------------------------------------------------

/// Which front end a row goes through.
#[derive(Debug, Clone, Copy)]
enum Via {
    /// `syntax::parse` + `resolve::resolve`, in-process.
    Skel,
    /// `xml::parse` + `resolve::resolve`, in-process.
    Xml,
    /// The TRC reader over all frames, in-process.
    Trc,
    /// The real binary: `skelc check FILE` (text checks of the CLI).
    CheckFile(&'static str),
    /// The real binary: `skelc build rig.skel --trc cap.trc` on this
    /// skeleton and the capture [`capture_for_build`].
    Build,
}

/// One hostile input and the diagnostic code it must produce.
struct Row {
    what: &'static str,
    via: Via,
    input: fn() -> Vec<u8>,
    code: &'static str,
}

fn text(s: &str) -> Vec<u8> {
    s.as_bytes().to_vec()
}

fn skel_joints(rules: &str) -> Vec<u8> {
    text(&format!("skeleton s {{\n    joint root = {rules}\n}}\n"))
}

fn deep_skel_blocks() -> Vec<u8> {
    let depth = 100_000;
    let mut s = String::from("skeleton s {\n");
    for i in 0..depth {
        s.push_str(&format!("joint j{i} = LASI {{\n"));
    }
    s.push_str(&"}\n".repeat(depth + 1));
    s.into_bytes()
}

fn deep_skel_calls() -> Vec<u8> {
    let depth = 100_000;
    skel_joints(&format!(
        "{}LASI{}",
        "avg(".repeat(depth),
        ")".repeat(depth)
    ))
}

fn many_joints() -> Vec<u8> {
    let mut s = String::from("skeleton s {\n    joint root = LASI {\n");
    for i in 0..50_000 {
        s.push_str(&format!("        joint j{i} = LASI\n"));
    }
    s.push_str("    }\n    joint j7 = RASI\n}\n");
    s.into_bytes()
}

fn trc_rows(markers: &[&str], rows: &[&str]) -> Vec<u8> {
    let mut t = String::from(
        "PathFileType\t4\t(X/Y/Z)\tcap.trc\n\
         DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n",
    );
    t.push_str(&format!(
        "100\t100\t{}\t{}\tmm\t100\t1\t{}\nFrame#\tTime",
        rows.len(),
        markers.len(),
        rows.len()
    ));
    for m in markers {
        t.push_str(&format!("\t{m}\t\t"));
    }
    t.push_str("\n\t");
    for i in 1..=markers.len() {
        t.push_str(&format!("\tX{i}\tY{i}\tZ{i}"));
    }
    t.push_str("\n\n");
    for row in rows {
        t.push_str(row);
        t.push('\n');
    }
    t.into_bytes()
}

fn one_cell(cell: &str) -> Vec<u8> {
    trc_rows(&["LASI"], &[&format!("1\t0.0\t1\t2\t{cell}")])
}

fn xml_depth(depth: usize) -> Vec<u8> {
    let mut s = String::from("<skeleton name=\"s\">\n");
    for i in 0..depth {
        s.push_str(&format!("<joint name=\"j{i}\" rule=\"LASI\">"));
    }
    s.push_str(&"</joint>".repeat(depth));
    s.push_str("\n</skeleton>\n");
    s.into_bytes()
}

const BILLION_LAUGHS: &str = "<?xml version=\"1.0\"?>\n<!DOCTYPE lolz [\n <!ENTITY lol \"lol\">\n \
    <!ENTITY lol2 \"&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;\">\n \
    <!ENTITY lol3 \"&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;\">\n]>\n\
    <skeleton name=\"s\"><joint name=\"root\" rule=\"&lol3;\"/></skeleton>\n";

const INJECTION: &str = "\\\";system(\\\"touch /tmp/skelc-pwned\\\");//";

/// The capture every build row runs against: the markers the build
/// skeletons use, two hostile names among them.
fn capture_for_build() -> Vec<u8> {
    trc_rows(
        &[
            "LASI",
            "RASI",
            "x\";system(\"touch /tmp/skelc-pwned\");//",
            "BIG",
        ],
        &[
            "1\t0.0\t1\t2\t3\t4\t5\t6\t7\t8\t9\t1e308\t1e308\t1e308",
            "2\t0.01\t-0\t-0.0\t4.9e-324\t4\t5\t6\t7\t8\t9\t1e308\t1e308\t1e308",
        ],
    )
}

const ROWS: &[Row] = &[
    // .skel: recovery. pest once measured each broken head's error line
    // from the end of the rest of the file: 40,000 broken heads took a
    // minute.
    Row {
        what: "40,000 broken joint heads, each with a block",
        via: Via::Skel,
        input: || {
            let mut text = String::from("skeleton s {\n    joint root = LASI {\n");
            for i in 0..20_000 {
                text.push_str(&format!(
                    "        joint a{i} = avg(A B) {{\n            joint b{i} = (C else D)\n        }}\n"
                ));
            }
            text.push_str("    }\n}\n");
            text.into_bytes()
        },
        code: "E0101",
    },
    // .skel: text and line ends
    Row {
        what: "invalid UTF-8 in a .skel",
        via: Via::CheckFile("rig.skel"),
        input: || b"skeleton s {\n    joint \xe9 = LASI\n}\n".to_vec(),
        code: "E0001",
    },
    Row {
        what: "a NUL byte in a .skel",
        via: Via::CheckFile("rig.skel"),
        input: || b"skeleton s {\0}\n".to_vec(),
        code: "E0006",
    },
    Row {
        what: "UTF-16 text (NUL bytes) in a .skel",
        via: Via::CheckFile("rig.skel"),
        input: || b"\xff\xfes\0k\0e\0".to_vec(),
        code: "E0001",
    },
    Row {
        what: "a BOM in the middle of a .skel",
        via: Via::Skel,
        input: || text("skeleton s {\n\u{feff}joint root = LASI\n}\n"),
        code: "E0101",
    },
    Row {
        what: "a syntax error after CRLF line ends",
        via: Via::Skel,
        input: || text("skeleton s {\r\n    joint root = \r\n}\r\n"),
        code: "E0101",
    },
    Row {
        what: "a syntax error after CR-only line ends",
        via: Via::Skel,
        input: || text("skeleton s {\r    joint root = ;\r}\r"),
        code: "E0101",
    },
    Row {
        what: "mixed line ends and an unterminated string",
        via: Via::Skel,
        input: || text("skeleton s {\r\n joint root = \"LASI\n}\r"),
        code: "E0101",
    },
    Row {
        what: "an unterminated block comment",
        via: Via::Skel,
        input: || text("skeleton s { /* joint root = LASI }\n"),
        code: "E0101",
    },
    Row {
        what: "a very long line of junk",
        via: Via::Skel,
        input: || {
            text(&format!(
                "skeleton s {{ joint root = LASI {} }}\n",
                "+".repeat(1_000_000)
            ))
        },
        code: "E0101",
    },
    // .skel: limits
    Row {
        what: "100,000 nested joint blocks",
        via: Via::Skel,
        input: deep_skel_blocks,
        code: "E0003",
    },
    Row {
        what: "100,000 nested calls",
        via: Via::Skel,
        input: deep_skel_calls,
        code: "E0003",
    },
    Row {
        what: "a 2,000-character joint name",
        via: Via::Skel,
        input: || {
            text(&format!(
                "skeleton s {{\n    joint {} = LASI\n}}\n",
                "j".repeat(2000)
            ))
        },
        code: "E0004",
    },
    Row {
        what: "a 100,000-character marker string",
        via: Via::Skel,
        input: || skel_joints(&format!("\"{}\"", "m".repeat(100_000))),
        code: "E0004",
    },
    Row {
        what: "50,000 joints and a duplicate among them",
        via: Via::Skel,
        input: many_joints,
        code: "E0205",
    },
    // .skel: numbers
    Row {
        what: "a number too large for a double",
        via: Via::Skel,
        input: || skel_joints("lerp(LASI, RASI, 1e400)"),
        code: "E0102",
    },
    Row {
        what: "NaN as a lerp fraction",
        via: Via::Skel,
        input: || skel_joints("lerp(LASI, RASI, NaN)"),
        code: "E0210",
    },
    Row {
        what: "inf as a lerp fraction",
        via: Via::Skel,
        input: || skel_joints("lerp(LASI, RASI, inf)"),
        code: "E0210",
    },
    Row {
        what: "a 1e308 length that overflows in eval",
        via: Via::Build,
        input: || {
            text("skeleton s {\n    joint root = offset(LASI, y = 1e308m) {\n        joint tip = offset(root, y = 1e308m)\n    }\n}\n")
        },
        code: "E0406",
    },
    // .skel -> MEL: injection through names, comments, numbers
    Row {
        what: "a marker name that tries to end the MEL string",
        via: Via::Build,
        input: || {
            text(&format!("/// {INJECTION}\nskeleton s {{\n    joint root = avg(LASI, \"x{INJECTION}\")\n}}\n"))
        },
        code: "",
    },
    Row {
        what: "doc comments with */, CR and U+2028",
        via: Via::Build,
        input: || {
            text("//! a */ system(\"id\"); /*\n/// \u{2028}system(\"id\");\nskeleton s {\n    /// \u{85}system(\"id\")\n    joint root = LASI\n}\n")
        },
        code: "",
    },
    Row {
        what: "a CR inside a doc comment ends it",
        via: Via::Skel,
        input: || text("/// doc\rsystem(\"id\")\nskeleton s {\n    joint root = LASI\n}\n"),
        code: "E0101",
    },
    Row {
        what: "-0 and denormal coordinates",
        via: Via::Build,
        input: || {
            text("skeleton s {\n    joint root = LASI {\n        joint next = lerp(LASI, RASI, -0)\n    }\n}\n")
        },
        code: "",
    },
    Row {
        what: "an avg of 1e308 markers that overflows",
        via: Via::Build,
        input: || {
            text("skeleton s {\n    joint root = LASI {\n        joint big = avg(BIG, BIG, BIG)\n    }\n}\n")
        },
        code: "E0406",
    },
    // .trc
    Row {
        what: "a comma-separated TRC",
        via: Via::Trc,
        input: || {
            std::fs::read(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/tests/data/trc/pyomeca_markers_commas.trc"
            ))
            .unwrap_or_default()
        },
        code: "E0302",
    },
    Row {
        what: "a row with more values than markers",
        via: Via::Trc,
        input: || trc_rows(&["LASI"], &["1\t0.0\t1\t2\t3\t4\t5"]),
        code: "E0306",
    },
    Row {
        what: "a marker named twice",
        via: Via::Trc,
        input: || trc_rows(&["LASI", "LASI"], &["1\t0.0\t1\t2\t3\t4\t5\t6"]),
        code: "E0305",
    },
    Row {
        what: "an infinite cell",
        via: Via::Trc,
        input: || one_cell("inf"),
        code: "E0307",
    },
    Row {
        what: "a -Infinity cell",
        via: Via::Trc,
        input: || one_cell("-Infinity"),
        code: "E0307",
    },
    Row {
        what: "a cell of 1e309",
        via: Via::Trc,
        input: || one_cell("1e309"),
        code: "E0307",
    },
    Row {
        what: "a decimal comma in a cell",
        via: Via::Trc,
        input: || one_cell("1,5"),
        code: "E0307",
    },
    Row {
        what: "a NUL byte in a cell",
        via: Via::Trc,
        input: || one_cell("1\u{0}"),
        code: "E0307",
    },
    Row {
        what: "an invalid UTF-8 byte in a cell",
        via: Via::Trc,
        input: || {
            let mut t = one_cell("9");
            let n = t.len();
            t[n - 2] = 0xff;
            t
        },
        code: "E0307",
    },
    Row {
        what: "a frame number that is not a number",
        via: Via::Trc,
        input: || trc_rows(&["LASI"], &["one\t0.0\t1\t2\t3"]),
        code: "E0307",
    },
    Row {
        what: "a time of NaN",
        via: Via::Trc,
        input: || trc_rows(&["LASI"], &["1\tNaN\t1\t2\t3"]),
        code: "E0307",
    },
    Row {
        what: "unknown units",
        via: Via::Trc,
        input: || {
            let t = String::from_utf8(one_cell("3")).unwrap_or_default();
            t.replacen("\tmm\t", "\tfurlongs\t", 1).into_bytes()
        },
        code: "E0304",
    },
    Row {
        what: "a header and no rows",
        via: Via::Trc,
        input: || trc_rows(&["LASI"], &[]),
        code: "E0308",
    },
    Row {
        what: "a binary file",
        via: Via::Trc,
        input: || (0..=255u8).cycle().take(4096).collect(),
        code: "E0301",
    },
    Row {
        what: "100,001 markers",
        via: Via::Trc,
        input: || {
            let names: Vec<String> = (0..100_001).map(|i| format!("M{i}")).collect();
            let refs: Vec<&str> = names.iter().map(String::as_str).collect();
            trc_rows(&refs, &[])
        },
        code: "E0005",
    },
    Row {
        what: "a 17 MB row",
        via: Via::Trc,
        input: || {
            trc_rows(
                &["LASI"],
                &[&format!("1\t0.0\t{}", "1".repeat(MAX_LINE_BYTES + 1))],
            )
        },
        code: "E0007",
    },
    Row {
        what: "a TRC with CR-only line ends",
        via: Via::Trc,
        input: || {
            String::from_utf8(one_cell("3"))
                .unwrap_or_default()
                .replace('\n', "\r")
                .into_bytes()
        },
        code: "E0303",
    },
    Row {
        what: "declared frames that do not match the rows",
        via: Via::Trc,
        input: || {
            trc_rows(&["LASI"], &["1\t0.0\t1\t2\t3"])
                .replacen_bytes(b"100\t100\t1\t", b"100\t100\t9\t")
        },
        code: "W0301",
    },
    // .xml
    Row {
        what: "billion laughs",
        via: Via::Xml,
        input: || text(BILLION_LAUGHS),
        code: "E0505",
    },
    Row {
        what: "an external entity",
        via: Via::Xml,
        input: || {
            text("<!DOCTYPE s [<!ENTITY xxe SYSTEM \"file:///etc/passwd\">]>\n<skeleton name=\"s\"><joint name=\"root\" rule=\"&xxe;\"/></skeleton>\n")
        },
        code: "E0505",
    },
    Row {
        what: "an external DTD",
        via: Via::Xml,
        input: || {
            text("<!DOCTYPE skeleton SYSTEM \"http://127.0.0.1/s.dtd\">\n<skeleton name=\"s\"/>\n")
        },
        code: "E0505",
    },
    Row {
        what: "100,000 nested XML elements",
        via: Via::Xml,
        input: || xml_depth(100_000),
        code: "E0003",
    },
    Row {
        what: "300 nested XML joints",
        via: Via::Xml,
        input: || xml_depth(300),
        code: "E0003",
    },
    Row {
        what: "a 10,000-character XML joint name",
        via: Via::Xml,
        input: || {
            text(&format!(
                "<skeleton name=\"s\"><joint name=\"{}\" rule=\"LASI\"/></skeleton>\n",
                "j".repeat(10_000)
            ))
        },
        code: "E0004",
    },
    Row {
        what: "an unclosed XML element",
        via: Via::Xml,
        input: || text("<skeleton name=\"s\"><joint name=\"root\" rule=\"LASI\">\n"),
        code: "E0501",
    },
    Row {
        what: "a character reference to NUL",
        via: Via::Xml,
        input: || {
            text("<skeleton name=\"s\"><joint name=\"root&#0;\" rule=\"LASI\"/></skeleton>\n")
        },
        code: "E0501",
    },
    Row {
        what: "an unknown XML element",
        via: Via::Xml,
        input: || text("<skeleton name=\"s\"><script>system(\"id\")</script></skeleton>\n"),
        code: "E0502",
    },
    Row {
        what: "invalid UTF-8 in an XML",
        via: Via::CheckFile("rig.xml"),
        input: || b"<skeleton name=\"\xe9\"/>\n".to_vec(),
        code: "E0001",
    },
    Row {
        what: "a NUL byte in an XML",
        via: Via::CheckFile("rig.xml"),
        input: || b"<skeleton name=\"s\"/>\0\n".to_vec(),
        code: "E0006",
    },
];

trait ReplaceBytes {
    fn replacen_bytes(self, from: &[u8], to: &[u8]) -> Vec<u8>;
}

impl ReplaceBytes for Vec<u8> {
    fn replacen_bytes(self, from: &[u8], to: &[u8]) -> Vec<u8> {
        match self.windows(from.len()).position(|w| w == from) {
            Some(at) => [&self[..at], to, &self[at + from.len()..]].concat(),
            None => self,
        }
    }
}

fn skelc_in(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .output()
        .expect("skelc runs")
}

/// The codes a row produced, after checking that every label lies in its
/// file; for build rows, the MEL is checked to be safe and finite.
fn run_row(row: &Row) -> Vec<String> {
    let input = (row.input)();
    let in_process = |diagnostics: Vec<Diagnostic>, sources: &SourceMap| {
        for d in &diagnostics {
            for label in &d.labels {
                let text = sources.text(label.span.file);
                assert!(
                    label.span.end as usize <= text.len(),
                    "{}: label outside its file",
                    row.what
                );
                assert!(
                    text.is_char_boundary(label.span.start as usize)
                        && text.is_char_boundary(label.span.end as usize)
                );
            }
        }
        diagnostics
            .iter()
            .map(|d| d.code.id.to_string())
            .collect::<Vec<_>>()
    };
    match row.via {
        Via::Trc => {
            let (diagnostics, sources) = read_trc(&input[..]);
            in_process(diagnostics, &sources)
        }
        Via::Skel | Via::Xml => {
            let mut sources = SourceMap::new();
            let file = match skelc::cli::inputs::add_text("rig".into(), input, &mut sources) {
                Ok(file) => file,
                Err(d) => return in_process(vec![d], &sources),
            };
            let text = sources.text(file).to_string();
            let (ast, mut diagnostics) = match row.via {
                Via::Skel => skelc::syntax::parse(file, &text),
                _ => skelc::xml::parse(file, &text, None),
            };
            let (_, more) =
                skelc::resolve::resolve(&ast, &mut sources, &mut skelc::resolve::NoFiles);
            diagnostics.extend(more);
            in_process(diagnostics, &sources)
        }
        Via::CheckFile(name) => {
            let dir = tempfile::tempdir().expect("a temporary directory");
            std::fs::write(dir.path().join(name), &input).expect("write");
            let out = skelc_in(dir.path(), &["check", name, "--format", "short"]);
            codes_in(&String::from_utf8_lossy(&out.stderr))
        }
        Via::Build => {
            let dir = tempfile::tempdir().expect("a temporary directory");
            std::fs::write(dir.path().join("rig.skel"), &input).expect("write");
            std::fs::write(dir.path().join("cap.trc"), capture_for_build()).expect("write");
            let out = skelc_in(
                dir.path(),
                &[
                    "build", "rig.skel", "--trc", "cap.trc", "-o", "out.mel", "--format", "short",
                ],
            );
            let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
            let found = codes_in(&stderr);
            if let Ok(mel) = std::fs::read_to_string(dir.path().join("out.mel")) {
                assert_mel_is_safe(&mel, row.what);
            } else {
                assert!(
                    !found.is_empty(),
                    "{}: no MEL and no diagnostic: {stderr}",
                    row.what
                );
            }
            found
        }
    }
}

/// `error[E0101]` and `warning[W0301]` codes in short-format output.
fn codes_in(output: &str) -> Vec<String> {
    output
        .match_indices('[')
        .filter_map(|(i, _)| output.get(i + 1..i + 6))
        .filter(|c| {
            c.len() == 5
                && (c.starts_with('E') || c.starts_with('W'))
                && c[1..].bytes().all(|b| b.is_ascii_digit())
        })
        .map(str::to_string)
        .collect()
}

/// No NaN or infinity, and nothing outside a MEL string or comment that
/// an input put there: every line is a comment or begins with a command
/// skelc writes, and quotes inside strings are escaped.
fn assert_mel_is_safe(mel: &str, what: &str) {
    for line in mel.lines() {
        let lower = line.to_ascii_lowercase();
        if line.trim_start().starts_with("//") {
            assert!(!line.contains('\r'), "{what}: CR in a comment line");
            continue;
        }
        for word in lower.split(|c: char| !c.is_ascii_alphanumeric()) {
            assert!(
                word != "nan" && word != "inf",
                "{what}: `{word}` in `{line}`"
            );
        }
        // Outside strings, no call skelc does not write.
        let mut outside = String::new();
        let mut in_string = false;
        let mut escaped = false;
        for c in line.chars() {
            if in_string {
                if escaped {
                    escaped = false;
                } else if c == '\\' {
                    escaped = true;
                } else if c == '"' {
                    in_string = false;
                }
            } else if c == '"' {
                in_string = true;
            } else {
                outside.push(c);
            }
        }
        assert!(!in_string, "{what}: a string left open in `{line}`");
        assert!(
            !outside.contains("system") && !outside.contains("//"),
            "{what}: broke out of a string: `{line}`"
        );
    }
    assert!(
        !mel.contains('\u{2028}') && !mel.contains('\u{85}'),
        "{what}: a Unicode line end in the MEL"
    );
}

#[test]
fn every_hostile_input_gets_its_diagnostic() {
    assert!(ROWS.len() >= 40);
    let mut failures = Vec::new();
    for row in ROWS {
        let found = run_row(row);
        let ok = if row.code.is_empty() {
            !found.iter().any(|c| c.starts_with('E'))
        } else {
            found.iter().any(|c| c == row.code)
        };
        if !ok {
            failures.push(format!(
                "{}: expected {:?}, got {:?}",
                row.what, row.code, found
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} rows failed:\n{}",
        failures.len(),
        ROWS.len(),
        failures.join("\n")
    );
}

#[test]
fn a_marker_named_thousands_of_times_gets_ten_errors_and_a_count() {
    let names = vec!["M0"; 5000];
    let (diagnostics, _) = read_trc(&trc_rows(&names, &["1\t0.0"])[..]);
    let duplicates: Vec<&Diagnostic> = diagnostics
        .iter()
        .filter(|d| d.code.id == "E0305")
        .collect();
    assert_eq!(duplicates.len(), 10);
    let last = duplicates.last().expect("ten");
    assert!(
        last.notes
            .iter()
            .any(|n| n == "4989 more markers are named twice; only the first 10 are shown"),
        "{:?}",
        last.notes
    );
}

/// Lines 2-5 ending in CR only are one line split by stray CRs; each CR
/// used to be an unknown key of its own, a warning showing the whole line
/// each time (1,029 warnings, 1.7 s). A CR is now a blank between keys.
#[test]
fn a_header_with_cr_only_line_ends_gets_no_warning_per_cr() {
    let input = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fuzz/regressions/trc/header-lines-ending-in-cr-only.trc"
    ))
    .expect("the regression input");
    let (diagnostics, _) = read_trc(&input[..]);
    assert!(
        !diagnostics.iter().any(|d| d.code.id == "W0302"),
        "{:?}",
        codes(&diagnostics)
    );
}

#[test]
fn thousands_of_unknown_header_keys_get_ten_warnings_and_a_count() {
    let keys: String = (0..3000).map(|i| format!("\tK{i}")).collect();
    let input = String::from_utf8(trc_rows(&["LASI"], &["1\t0.0\t1\t2\t3"]))
        .unwrap_or_default()
        .replacen("OrigNumFrames\n", &format!("OrigNumFrames{keys}\n"), 1);
    let (diagnostics, _) = read_trc(input.as_bytes());
    let unknown: Vec<&Diagnostic> = diagnostics
        .iter()
        .filter(|d| d.message.contains("unknown key"))
        .collect();
    assert_eq!(unknown.len(), 10, "{:?}", codes(&diagnostics));
    let last = unknown.last().expect("ten");
    assert!(
        last.notes
            .iter()
            .any(|n| n == "2990 more unknown keys; only the first 10 are shown"),
        "{:?}",
        last.notes
    );
}

/// A marker set naming one marker over a thousand times (a `skel` fuzz
/// slow case) used to give one E0226 per repeat: now ten and a count.
#[test]
fn a_marker_listed_thousands_of_times_in_a_set_gets_ten_errors_and_a_count() {
    let input = format!(
        "markerset p {{\n    LASI {}\n}}\n",
        vec!["SCLAV"; 3001].join(" ")
    );
    let mut sources = SourceMap::new();
    let file = sources.add("p.skel", input.clone());
    let (ast, mut diagnostics) = skelc::syntax::parse(file, &input);
    let (_, resolved) = skelc::resolve::resolve(&ast, &mut sources, &mut skelc::resolve::NoFiles);
    diagnostics.extend(resolved);
    let duplicates: Vec<&Diagnostic> = diagnostics
        .iter()
        .filter(|d| d.code.id == "E0226")
        .collect();
    assert_eq!(duplicates.len(), 10, "{:?}", codes(&diagnostics));
    let last = duplicates.last().expect("ten");
    assert!(
        last.notes
            .iter()
            .any(|n| n == "2990 more markers are listed twice in `p`; only the first 10 are shown"),
        "{:?}",
        last.notes
    );
}

/// A `///` inside a joint's rule moves above the joint with the other
/// comments found there, where it reads as a doc line: the tree keeps it
/// as one, so that `skelc fmt` keeps the tree (a `skel` fuzz finding).
#[test]
fn a_doc_comment_inside_a_rule_is_a_doc_line_of_the_joint() {
    let input = "skeleton s {\n    /// first\n    joint j = avg(LASI, // plain\n    /// second\n    RASI) /// third\n    {}\n}\n";
    let mut sources = SourceMap::new();
    let file = sources.add("s.skel", input);
    let (ast, diagnostics) = skelc::syntax::parse(file, input);
    assert!(diagnostics.is_empty(), "{:?}", codes(&diagnostics));
    let Some(skelc::syntax::ast::Item::Skeleton(skeleton)) = ast.items.first() else {
        panic!("no skeleton in {ast:?}");
    };
    let Some(skelc::syntax::ast::Statement::Joint(joint)) = skeleton.body.first() else {
        panic!("no joint in {skeleton:?}");
    };
    assert_eq!(joint.docs, ["first", "second", "third"]);
    let comments: Vec<&str> = joint.comments.iter().map(|c| c.text.as_str()).collect();
    assert_eq!(comments, ["// plain"]);
    let formatted = skelc::format::format_file(&ast);
    // A map of its own, so that both trees name file 0.
    let again_file = SourceMap::new().add("formatted.skel", formatted.clone());
    let (again, _) = skelc::syntax::parse(again_file, &formatted);
    assert_eq!(again.without_layout(), ast.without_layout(), "{formatted}");
}

/// A `//!` inside the first item's head moves to the top of the file,
/// where it reads as a file doc line: the tree keeps it as one.
#[test]
fn a_file_doc_inside_the_first_head_is_a_file_doc_line() {
    let input = "//! first\nskeleton //! second\n s {\n    joint root = LASI\n}\n";
    let mut sources = SourceMap::new();
    let file = sources.add("s.skel", input);
    let (ast, diagnostics) = skelc::syntax::parse(file, input);
    assert!(diagnostics.is_empty(), "{:?}", codes(&diagnostics));
    assert_eq!(ast.docs, ["first", "second"]);
    let formatted = skelc::format::format_file(&ast);
    let again_file = SourceMap::new().add("formatted.skel", formatted.clone());
    let (again, _) = skelc::syntax::parse(again_file, &formatted);
    assert_eq!(again.without_layout(), ast.without_layout(), "{formatted}");
}

/// Thousands of one syntax mistake on one long line (a `skel` fuzz slow
/// case: 3,507 `E0103`, each showing a 24 KB line, 2.6 s) get ten errors
/// and a count.
#[test]
fn thousands_of_one_syntax_error_get_ten_errors_and_a_count() {
    let points: Vec<String> = (0..3000)
        .map(|i| format!("offset(LASI, y = {i}hroat)"))
        .collect();
    let input = format!(
        "skeleton s {{\n    joint root = avg({})\n}}\n",
        points.join(", ")
    );
    let mut sources = SourceMap::new();
    let file = sources.add("s.skel", input.clone());
    let (_, diagnostics) = skelc::syntax::parse(file, &input);
    let units: Vec<&Diagnostic> = diagnostics
        .iter()
        .filter(|d| d.code.id == "E0103")
        .collect();
    assert_eq!(units.len(), 10, "{:?}", codes(&diagnostics));
    let last = units.last().expect("ten");
    assert!(
        last.notes.iter().any(|n| n
            == "2990 more `E0103` problems like this one are not shown; only the first 10 are"),
        "{:?}",
        last.notes
    );
}

/// A rule using one absent marker 1,550 times (a `build` fuzz slow case:
/// one `E0401` with a label per use, 3 s to render) labels ten uses and
/// counts the rest.
#[test]
fn an_absent_marker_used_thousands_of_times_labels_ten_uses() {
    let input = format!(
        "skeleton s {{\n    joint root = avg(LASI, {})\n}}\n",
        vec!["E"; 1550].join(", ")
    );
    let mut sources = SourceMap::new();
    let file = sources.add("s.skel", input.clone());
    let (ast, _) = skelc::syntax::parse(file, &input);
    let (program, _) = skelc::resolve::resolve(&ast, &mut sources, &mut skelc::resolve::NoFiles);
    let capture = trc_rows(&["LASI"], &["1\t0.0\t1\t2\t3"]);
    let (reader, _) = TrcReader::open("cap.trc", &capture[..], &mut sources)
        .unwrap_or_else(|d| panic!("{:?}", codes(&d)));
    let skeleton = program.skeletons.first().expect("a skeleton");
    let params = skelc::eval::params::ParamValues::defaults(skeleton.params.len());
    let found = skelc::eval::check_capture(skeleton, reader.header(), &params);
    let [absent] = &found[..] else {
        panic!("{:?}", codes(&found));
    };
    assert_eq!(absent.code.id, "E0401");
    // Ten uses and the capture's marker row.
    assert_eq!(absent.labels.len(), 11);
    assert!(
        absent
            .notes
            .iter()
            .any(|n| n == "`E` is used 1540 more times; only the first 10 uses are shown"),
        "{:?}",
        absent.notes
    );
}

/// A call giving one named argument thousands of times (a `build` fuzz
/// slow case: 2,751 `E0212`, each showing a 22 KB line, 2.2 s) gets one
/// `E0212` for that name.
#[test]
fn an_argument_given_thousands_of_times_gets_one_error() {
    let input = format!(
        "skeleton s {{\n    joint root = offset(LASI, {})\n}}\n",
        vec!["y = 1mm"; 3000].join(", ")
    );
    let mut sources = SourceMap::new();
    let file = sources.add("s.skel", input.clone());
    let (ast, _) = skelc::syntax::parse(file, &input);
    let (_, found) = skelc::resolve::resolve(&ast, &mut sources, &mut skelc::resolve::NoFiles);
    let repeats = found.iter().filter(|d| d.code.id == "E0212").count();
    assert_eq!(repeats, 1, "{:?}", codes(&found));
}
