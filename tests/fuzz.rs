//! Fuzz targets for every front end, with properties beyond "no panic".
//!
//! `cargo test --test fuzz` runs each target for about two seconds with a
//! fixed seed and replays the minimized findings kept under
//! `tests/fuzz/regressions/<target>/`. A long run of one target:
//! `SKELC_FUZZ_SECONDS=600 cargo test --release --test fuzz -- trc`.
//! See `docs/robustness.md`.

#[path = "c3d_support/mod.rs"]
mod c3d_support;
#[path = "eval_support/mod.rs"]
mod eval_support;
#[path = "fuzz/harness.rs"]
mod harness;

use harness::{Finding, Rng, Target};
use skelc::capture::{Frame, TrcReader};
use skelc::diagnostics::{render, Diagnostic};
use skelc::source::SourceMap;

// ---- properties shared by the targets ----------------------------------------

/// Every diagnostic has a primary label; every label lies inside the text
/// of the file it names, on character boundaries; every message is plain
/// (no Rust debug output), and rendering it in every format works.
fn check_diagnostics(diagnostics: &[Diagnostic], sources: &SourceMap) -> Result<(), Finding> {
    for d in diagnostics {
        if d.primary().is_none() {
            return Err(Finding::new(
                "label",
                format!("{}: no primary label: {}", d.code.id, d.message),
            ));
        }
        for label in &d.labels {
            if label.span.file.0 as usize >= sources.len() {
                return Err(Finding::new(
                    "label",
                    format!("{}: label in an unknown file", d.code.id),
                ));
            }
            let text = sources.text(label.span.file);
            let (start, end) = (label.span.start as usize, label.span.end as usize);
            if start > end || end > text.len() {
                return Err(Finding::new(
                    "label",
                    format!(
                        "{}: label {start}..{end} outside a text of {} bytes",
                        d.code.id,
                        text.len()
                    ),
                ));
            }
            if !text.is_char_boundary(start) || !text.is_char_boundary(end) {
                return Err(Finding::new(
                    "label",
                    format!(
                        "{}: label {start}..{end} not on character boundaries",
                        d.code.id
                    ),
                ));
            }
        }
        for debug in ["Some(", "None", "Err(", "Ok(", "\\n", "Rule::"] {
            // A message may quote the input, and the input may hold
            // anything. (Searched only when the message has the text: the
            // inputs can be large and the diagnostics many.)
            let quoted = || {
                (0..sources.len()).any(|i| {
                    sources
                        .text(skelc::source::FileId(i as u32))
                        .contains(debug)
                })
            };
            if d.message.contains(debug) && !quoted() {
                return Err(Finding::new(
                    "message",
                    format!("{}: debug text in `{}`", d.code.id, d.message),
                ));
            }
        }
    }
    for format in [
        render::Format::Human,
        render::Format::Short,
        render::Format::Json,
        render::Format::Github,
        render::Format::Sarif,
    ] {
        let _ = render::render(format, diagnostics, sources, false);
    }
    Ok(())
}

// ---- trc -----------------------------------------------------------------------

/// The TRC reader over all frames: no panic, labels inside the header or
/// row snippets, and every position and time that reaches a frame finite.
fn check_trc(input: &[u8]) -> Result<(), Finding> {
    let mut sources = SourceMap::new();
    let (mut reader, mut diagnostics) = match TrcReader::open("fuzz.trc", input, &mut sources) {
        Ok(opened) => opened,
        Err(problems) => {
            if problems.is_empty() {
                return Err(Finding::new(
                    "label",
                    "the header was refused without a diagnostic",
                ));
            }
            return check_diagnostics(&problems, &sources);
        }
    };
    let mut frame = Frame::default();
    let mut rows = 0u64;
    loop {
        match reader.next_frame(&mut frame, &mut sources) {
            Ok(true) => {
                rows += 1;
                if !frame.time.is_finite() {
                    return Err(Finding::new(
                        "nan",
                        format!("frame {} has time {}", frame.number, frame.time),
                    ));
                }
                if let Some(p) = frame.positions.iter().flatten().find(|p| !p.is_finite()) {
                    return Err(Finding::new(
                        "nan",
                        format!("frame {} has position {p}", frame.number),
                    ));
                }
                if frame.positions.len() != reader.header().markers.len() {
                    return Err(Finding::new(
                        "shape",
                        "a frame without one position per marker",
                    ));
                }
            }
            Ok(false) => break,
            Err(problem) => {
                diagnostics.push(problem);
                if diagnostics.len() > 100_000 {
                    return Err(Finding::new("unbounded", "more diagnostics than lines"));
                }
            }
        }
        if rows > 10_000_000 {
            return Err(Finding::new(
                "unbounded",
                "more rows than the input could hold",
            ));
        }
    }
    diagnostics.extend(reader.finish(&mut sources));
    check_diagnostics(&diagnostics, &sources)?;
    // The summary reads the same rows: it must agree and not panic either.
    let mut sources = SourceMap::new();
    if let Ok((reader, _)) = TrcReader::open("fuzz.trc", input, &mut sources) {
        let (_, found) = reader.summarize(&mut sources);
        check_diagnostics(&found, &sources)?;
    }
    Ok(())
}

const TRC_TOKENS: &[&str] = &[
    "\t",
    "\t\t",
    ",",
    " ",
    "PathFileType",
    "DataRate",
    "CameraRate",
    "NumFrames",
    "NumMarkers",
    "Units",
    "OrigDataRate",
    "OrigDataStartFrame",
    "OrigNumFrames",
    "Frame#",
    "Time",
    "X1",
    "Y1",
    "Z1",
    "mm",
    "m",
    "cm",
    "in",
    "\n",
    "\r\n",
    "LASI",
    "LASI\tLASI",
    "Subject01:LASI",
    "R.ASIS",
];

/// A TRC from parts: a header with hostile marker names and units, rows
/// of hostile cells, mixed separators and line ends.
fn generate_trc(rng: &mut Rng) -> Vec<u8> {
    let markers = rng.below(6);
    let end = *rng.pick(harness::LINE_ENDS);
    let sep = if rng.chance(8) { "," } else { "\t" };
    let mut out = String::new();
    if rng.chance(8) {
        out.push('\u{feff}');
    }
    out.push_str(&format!("PathFileType{sep}4{sep}(X/Y/Z){sep}fuzz.trc{end}"));
    out.push_str(&format!(
        "DataRate{sep}CameraRate{sep}NumFrames{sep}NumMarkers{sep}Units{sep}OrigDataRate{sep}OrigDataStartFrame{sep}OrigNumFrames{end}"
    ));
    let rate = if rng.chance(3) {
        rng.pick(harness::HOSTILE_NUMBERS).to_string()
    } else {
        "100".into()
    };
    let units = *rng.pick(&["mm", "m", "cm", "MM", "in", "", "mm\u{0}"]);
    let frames = 1 + rng.below(5);
    out.push_str(&format!(
        "{rate}{sep}{rate}{sep}{frames}{sep}{markers}{sep}{units}{sep}{rate}{sep}1{sep}{frames}{end}"
    ));
    let names: Vec<String> = (0..markers)
        .map(|i| match rng.below(5) {
            0 => rng.pick(harness::MEL_BREAKERS).to_string(),
            1 => "LASI".to_string(),
            2 => "x".repeat(1 + rng.below(5000)),
            _ => format!("M{i}"),
        })
        .collect();
    out.push_str(&format!("Frame#{sep}Time"));
    for name in &names {
        out.push_str(&format!("{sep}{name}{sep}{sep}"));
    }
    out.push_str(end);
    out.push_str(sep);
    for i in 1..=markers {
        out.push_str(&format!("{sep}X{i}{sep}Y{i}{sep}Z{i}"));
    }
    out.push_str(end);
    for frame in 1..=frames {
        out.push_str(&format!("{frame}{sep}{}", frame as f64 / 100.0));
        for _ in 0..3 * markers + rng.below(2) {
            let cell = if rng.chance(3) {
                rng.pick(harness::HOSTILE_NUMBERS).to_string()
            } else {
                format!("{}", (rng.next() % 20000) as f64 / 10.0 - 1000.0)
            };
            out.push_str(sep);
            out.push_str(&cell);
        }
        out.push_str(end);
    }
    out.into_bytes()
}

fn trc_target() -> Target {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/trc");
    let seeds = harness::files_in(std::path::Path::new(dir))
        .iter()
        .map(|path| harness::head(path, 40))
        .collect();
    Target {
        name: "trc",
        seeds,
        generate: generate_trc,
        tokens: TRC_TOKENS,
        check: check_trc,
    }
}

#[test]
fn trc() {
    harness::run(&trc_target());
}

#[test]
fn trc_regressions() {
    harness::replay("trc", check_trc);
}

// ---- c3d -----------------------------------------------------------------------

/// The C3D reader over all frames: no panic, labels inside the described
/// parameters, one position per point, no position that is not finite,
/// and no more frames than the input's bytes could hold.
fn check_c3d(input: &[u8]) -> Result<(), Finding> {
    let mut sources = SourceMap::new();
    let opened = skelc::capture::open(
        "fuzz.c3d",
        input,
        &mut sources,
        skelc::capture::OpenOptions::default(),
    );
    let (mut reader, mut diagnostics) = match opened {
        Ok(opened) => opened,
        Err(problems) => {
            if problems.is_empty() {
                return Err(Finding::new("label", "refused without a diagnostic"));
            }
            return check_diagnostics(&problems, &sources);
        }
    };
    let markers = reader.header().markers.len();
    let mut frame = Frame::default();
    let mut frames = 0usize;
    loop {
        match reader.next_frame(&mut frame, &mut sources) {
            Ok(true) => {
                frames += 1;
                if frame.positions.len() != markers || frame.gaps.len() != markers {
                    return Err(Finding::new(
                        "shape",
                        "a frame without one position per point",
                    ));
                }
                if let Some(p) = frame.positions.iter().flatten().find(|p| !p.is_finite()) {
                    return Err(Finding::new(
                        "nan",
                        format!("frame {} has position {p}", frame.number),
                    ));
                }
                if !frame.time.is_finite() {
                    return Err(Finding::new(
                        "nan",
                        format!("frame {} has time {}", frame.number, frame.time),
                    ));
                }
                if frames > input.len() {
                    return Err(Finding::new("unbounded", "more frames than bytes"));
                }
            }
            Ok(false) => break,
            Err(problem) => {
                diagnostics.push(problem);
                break;
            }
        }
    }
    diagnostics.extend(skelc::capture::FrameSource::finish(reader, &mut sources));
    check_diagnostics(&diagnostics, &sources)?;
    let mut sources = SourceMap::new();
    if let Ok((reader, _)) = skelc::capture::open(
        "fuzz.c3d",
        input,
        &mut sources,
        skelc::capture::OpenOptions::default(),
    ) {
        let (_, found) = reader.summarize(&mut sources);
        check_diagnostics(&found, &sources)?;
    }
    Ok(())
}

const C3D_TOKENS: &[&str] = &[
    "\x02P",
    "\x01P",
    "\x00\x00",
    "\x7f\x7f",
    "\x00\x00\x40\x3f",
    "POINT",
    "USED",
    "SCALE",
    "RATE",
    "DATA_START",
    "UNITS",
    "LABELS",
    "LABELS2",
    "FRAMES",
    "TRIAL",
    "ACTUAL_END_FIELD",
    "ANALOG",
    "T",
    "U",
    "V",
    "\x01",
    "\x7f",
];

/// A C3D from the test writer with random processor, storage, labels,
/// units, analog words and missing parameters.
fn generate_c3d(rng: &mut Rng) -> Vec<u8> {
    use c3d_support::{C3d, Proc};
    let points = rng.below(6);
    let frames = rng.below(6);
    let labels: Vec<String> = (0..points)
        .map(|i| match rng.below(5) {
            0 => String::new(),
            1 => "LASI".into(),
            2 => "Subject01:LKNE".into(),
            _ => format!("M{i}"),
        })
        .collect();
    let refs: Vec<&str> = labels.iter().map(|s| s.as_str()).collect();
    let data = (0..frames)
        .map(|_| {
            (0..points)
                .map(|_| match rng.below(6) {
                    0 => None,
                    1 => Some([0.0, 0.0, 0.0]),
                    2 => Some([f32::NAN, f32::INFINITY, 1e30]),
                    _ => Some([(rng.next() % 2000) as f32 - 1000.0, 1.5, -2.25]),
                })
                .collect()
        })
        .collect();
    let mut c3d = C3d::new(&refs, data);
    c3d.processor = *rng.pick(&[Proc::Intel, Proc::Dec, Proc::Mips]);
    c3d.scale = *rng.pick(&[-1.0, -0.01, 0.1, 0.0, 2.0]);
    c3d.rate = *rng.pick(&[100.0, 0.0, -5.0, f32::NAN, 1e-30]);
    c3d.first_frame = *rng.pick(&[1, 0, 389, 65535]);
    c3d.units = rng
        .pick(&[Some("mm"), Some("m"), None, Some(""), Some("in")])
        .map(String::from);
    c3d.analog_words = *rng.pick(&[0, 3, 16]);
    c3d.header_only = rng.chance(3);
    c3d.label_width = 1 + rng.below(12);
    c3d.bytes()
}

fn c3d_target() -> Target {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/c3d");
    let seeds = harness::files_in(std::path::Path::new(dir))
        .iter()
        .filter(|path| !path.to_string_lossy().ends_with(".json"))
        .map(|path| {
            let mut bytes = std::fs::read(path).unwrap_or_default();
            // The header, the parameters and a few frames.
            bytes.truncate(16 * 1024);
            bytes
        })
        .collect();
    Target {
        name: "c3d",
        seeds,
        generate: generate_c3d,
        tokens: C3D_TOKENS,
        check: check_c3d,
    }
}

#[test]
fn c3d() {
    harness::run(&c3d_target());
}

#[test]
fn c3d_regressions() {
    harness::replay("c3d", check_c3d);
}

// ---- skel ------------------------------------------------------------------------

/// The `.skel` parser and checker: no panic, every label inside its file,
/// on every file the resolver loaded too; and for a file without syntax
/// errors, the formatter's two properties.
fn check_skel(input: &[u8]) -> Result<(), Finding> {
    let mut sources = SourceMap::new();
    let file = match skelc::cli::inputs::add_text("fuzz.skel".into(), input.to_vec(), &mut sources)
    {
        Ok(file) => file,
        Err(diagnostic) => return check_diagnostics(&[diagnostic], &sources),
    };
    let text = sources.text(file).to_string();
    let (ast, mut diagnostics) = skelc::syntax::parse(file, &text);
    if diagnostics.is_empty() {
        check_format(&ast)?;
    }
    let (_, resolved) = skelc::resolve::resolve(&ast, &mut sources, &mut skelc::resolve::NoFiles);
    diagnostics.extend(resolved);
    check_diagnostics(&diagnostics, &sources)
}

/// `skelc fmt` on a file that parsed cleanly: the formatted text parses
/// without errors to the same tree (layout aside), and formatting it again
/// changes nothing.
fn check_format(ast: &skelc::syntax::ast::File) -> Result<(), Finding> {
    let once = skelc::format::format_file(ast);
    let mut sources = SourceMap::new();
    let id = sources.add("formatted.skel", once.clone());
    let (again, errors) = skelc::syntax::parse(id, &once);
    if let Some(error) = errors.first() {
        return Err(Finding::new(
            "fmt",
            format!(
                "the formatted file does not parse: {}: {}",
                error.code.id, error.message
            ),
        ));
    }
    if again.without_layout() != ast.without_layout() {
        return Err(Finding::new("fmt", "formatting changed the tree"));
    }
    if skelc::format::format_file(&again) != once {
        return Err(Finding::new("fmt", "formatting is not idempotent"));
    }
    Ok(())
}

const SKEL_TOKENS: &[&str] = &[
    "skeleton",
    "joint",
    "markerset",
    "use",
    "extends",
    "remove",
    "remap",
    "under",
    "up",
    "allow",
    "else",
    "avg(",
    "lerp(",
    "collinear(",
    "offset(",
    "mid(",
    "param",
    "let",
    ": Length",
    ": Number",
    "frame(origin = LASI, x = LASI - RASI, y = RKNE - LASI)",
    "local(",
    "chord(LKNE, toward = root, plane = RASI, depth = ",
    "cross(",
    "dist(",
    "sqrt(",
    "sin(",
    ".origin",
    "deg",
    "+",
    "-",
    "*",
    "/",
    ")",
    "(",
    "{",
    "}",
    "=",
    ",",
    ":",
    "at =",
    "\"",
    "\"std/markersets\"",
    "//",
    "///",
    "//!",
    "/*",
    "*/",
    "mm",
    "cm",
    "m",
    "x",
    "y",
    "z",
    "LASI",
    "root",
    "human",
    "plug_in_gait",
    "1e308",
    "NaN",
    "-0",
    "\n",
    "\r\n",
];

/// A `.skel` skeleton from parts: a random joint tree (deep or wide), rules
/// of every kind with hostile numbers and names, doc comments that try to
/// break out of a MEL comment.
fn generate_skel(rng: &mut Rng) -> Vec<u8> {
    fn joint(rng: &mut Rng, depth: usize, count: &mut usize, out: &mut String) {
        *count += 1;
        let indent = "    ".repeat(depth.min(8));
        if rng.chance(4) {
            out.push_str(&format!(
                "{indent}/// {}\n",
                rng.pick(harness::MEL_BREAKERS)
            ));
        }
        let name = match rng.below(6) {
            0 => "j".repeat(1 + rng.below(300)),
            1 => "root".to_string(),
            _ => format!("j{count}"),
        };
        let number = *rng.pick(harness::HOSTILE_NUMBERS);
        let rule = match rng.below(10) {
            0 => "LASI".to_string(),
            1 => "avg(LASI, RASI)".to_string(),
            2 => format!("lerp(LASI, RASI, {number})"),
            3 => "collinear(root, LASI, at = RASI)".to_string(),
            4 => format!("offset(LASI, y = {number}mm)"),
            6 => format!("local(f, x = w * {number}, z = -(w - 3mm) / 2)"),
            7 => format!("chord(LKNE, toward = root, plane = RASI, depth = {number}mm + w)"),
            8 => "f.origin + cross(f.x, LASI - RASI) * dist(LASI, RASI)".to_string(),
            9 => format!("(LASI else RASI) - (RASI - LASI) * sin({number}deg)"),
            _ => format!(
                "\"{}\"",
                rng.pick(harness::MEL_BREAKERS).replace('"', "\\\"")
            ),
        };
        out.push_str(&format!("{indent}joint {name} = {rule}"));
        if depth < 200 && *count < 400 && rng.chance(2) {
            out.push_str(" {\n");
            for _ in 0..1 + rng.below(3) {
                joint(rng, depth + 1, count, out);
            }
            out.push_str(&format!("{indent}}}\n"));
        } else {
            out.push('\n');
        }
    }
    let mut out = String::new();
    if rng.chance(3) {
        out.push_str("use \"std/markersets\"\n");
    }
    out.push_str(&format!(
        "//! {}\nskeleton s",
        rng.pick(harness::MEL_BREAKERS)
    ));
    if rng.chance(2) {
        out.push_str(" : plug_in_gait");
    }
    out.push_str(" {\n    up = y\n");
    // The joint-centre forms the rules above use.
    let number = *rng.pick(harness::HOSTILE_NUMBERS);
    out.push_str(&format!(
        "    param w: Length = {number}mm\n    let f = frame(origin = LASI, {} = LASI - RASI, {} = LKNE - LASI)\n",
        rng.pick(&["x", "y", "z"]),
        rng.pick(&["x", "y", "z"])
    ));
    let mut count = 0;
    joint(rng, 1, &mut count, &mut out);
    out.push_str("}\n");
    if rng.chance(3) {
        out.push_str("skeleton t extends s {\n    remove j2\n}\n");
    }
    out.into_bytes()
}

fn skel_target() -> Target {
    let mut seeds = Vec::new();
    for dir in ["std-skeletons", "examples", "tests/fuzz/corpus/skel"] {
        for path in harness::files_in(&harness::manifest_dir().join(dir)) {
            if path.extension().is_some_and(|e| e == "skel") || dir.starts_with("tests") {
                seeds.push(std::fs::read(&path).unwrap_or_default());
            }
        }
    }
    Target {
        name: "skel",
        seeds,
        generate: generate_skel,
        tokens: SKEL_TOKENS,
        check: check_skel,
    }
}

#[test]
fn skel() {
    harness::run(&skel_target());
}

#[test]
fn skel_regressions() {
    harness::replay("skel", check_skel);
}

// ---- the harness itself ------------------------------------------------------------

/// The minimizer keeps the finding and removes what does not matter.
#[test]
fn the_minimizer_keeps_only_what_the_finding_needs() {
    fn needs_xyz(input: &[u8]) -> Result<(), Finding> {
        let has = |b: u8| input.contains(&b);
        if has(b'x') && has(b'y') && has(b'z') {
            Err(Finding::new("xyz", "x, y and z"))
        } else {
            Ok(())
        }
    }
    let minimized = harness::minimize(b"aaaaxbbbbbbbbybbbbzccc", needs_xyz, "xyz");
    assert_eq!(minimized, b"xyz");
}

/// A panic inside a case is caught and becomes a finding with its place.
#[test]
fn a_panic_in_a_case_is_a_finding() {
    fn panics(input: &[u8]) -> Result<(), Finding> {
        if input.first() == Some(&b'!') {
            panic!("boom");
        }
        Ok(())
    }
    let finding = harness::run_case(panics, b"!").expect_err("a finding");
    assert_eq!(finding.kind, "panic");
    assert!(finding.detail.starts_with("boom at "), "{}", finding.detail);
    assert!(harness::run_case(panics, b"ok").is_ok());
}

// ---- xml -------------------------------------------------------------------------

/// The XML front end: no panic, labels inside the XML, and DTDs refused.
fn check_xml(input: &[u8]) -> Result<(), Finding> {
    let mut sources = SourceMap::new();
    let file = match skelc::cli::inputs::add_text("fuzz.xml".into(), input.to_vec(), &mut sources) {
        Ok(file) => file,
        Err(diagnostic) => return check_diagnostics(&[diagnostic], &sources),
    };
    let text = sources.text(file).to_string();
    let (ast, mut diagnostics) = skelc::xml::parse(file, &text, None);
    if declares_doctype(&text) && !diagnostics.iter().any(|d| d.is_error()) {
        return Err(Finding::new(
            "dtd",
            "an XML file with a DOCTYPE was accepted",
        ));
    }
    let (_, resolved) = skelc::resolve::resolve(&ast, &mut sources, &mut skelc::resolve::NoFiles);
    diagnostics.extend(resolved);
    check_diagnostics(&diagnostics, &sources)
}

/// Whether `<!DOCTYPE` appears as markup: not inside a comment, a CDATA
/// section or a processing instruction, where it is only text.
fn declares_doctype(text: &str) -> bool {
    let mut rest = text;
    loop {
        let Some(at) = rest.find('<') else {
            return false;
        };
        rest = &rest[at..];
        let skipped = [("<!--", "-->"), ("<![CDATA[", "]]>"), ("<?", "?>")]
            .iter()
            .find(|(open, _)| rest.starts_with(open));
        match skipped {
            Some((open, close)) => match rest[open.len()..].find(close) {
                Some(end) => rest = &rest[open.len() + end + close.len()..],
                None => return false,
            },
            None if rest.starts_with("<!DOCTYPE") => return true,
            None => rest = &rest[1..],
        }
    }
}

const XML_TOKENS: &[&str] = &[
    "<skeleton>",
    "</skeleton>",
    "<joint name=\"j\" rule=\"LASI\">",
    "</joint>",
    "<joint/>",
    "<allow lint=\"unused_marker\"/>",
    "&amp;",
    "&lt;",
    "&#0;",
    "&#xFFFFFFFF;",
    "&lol;",
    "<!DOCTYPE s [<!ENTITY lol \"lol\">]>",
    "<!ENTITY x SYSTEM \"file:///etc/passwd\">",
    "<?xml version=\"1.0\"?>",
    "<![CDATA[",
    "]]>",
    "<!--",
    "-->",
    "=\"",
    "\"",
    "'",
    " name=",
    " rule=",
    " up=\"y\"",
    "avg(LASI, RASI)",
    "lerp(A, B, 1e308)",
];

/// An XML skeleton: a deep or wide `<joint>` tree (Form B), hostile
/// attribute values, entities and DTDs.
fn generate_xml(rng: &mut Rng) -> Vec<u8> {
    let mut out = String::new();
    if rng.chance(4) {
        let dtd = *rng.pick(&[
            "<!DOCTYPE lolz [<!ENTITY lol \"lol\"><!ENTITY lol2 \"&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;\">]>\n",
            "<!DOCTYPE s [<!ENTITY xxe SYSTEM \"file:///etc/passwd\">]>\n",
            "<!DOCTYPE s SYSTEM \"http://localhost/s.dtd\">\n",
        ]);
        out.push_str(dtd);
    }
    out.push_str("<skeleton name=\"s\">\n");
    let depth = if rng.chance(8) {
        rng.below(5000)
    } else {
        rng.below(6)
    };
    for i in 0..depth {
        let rule = match rng.below(4) {
            0 => "LASI".to_string(),
            1 => format!("lerp(LASI, RASI, {})", rng.pick(harness::HOSTILE_NUMBERS)),
            2 => rng
                .pick(harness::MEL_BREAKERS)
                .replace('"', "&quot;")
                .replace('<', "&lt;"),
            _ => "avg(LASI, RASI)".to_string(),
        };
        out.push_str(&format!("<joint name=\"j{i}\" rule=\"{rule}\">\n"));
    }
    for _ in 0..depth {
        out.push_str("</joint>\n");
    }
    out.push_str("</skeleton>\n");
    out.into_bytes()
}

fn xml_target() -> Target {
    let mut seeds = Vec::new();
    for dir in ["tests/fixtures/xml", "tests/fuzz/corpus/xml"] {
        for path in harness::files_in(&harness::manifest_dir().join(dir)) {
            seeds.push(std::fs::read(&path).unwrap_or_default());
        }
    }
    Target {
        name: "xml",
        seeds,
        generate: generate_xml,
        tokens: XML_TOKENS,
        check: check_xml,
    }
}

#[test]
fn xml() {
    harness::run(&xml_target());
}

#[test]
fn xml_regressions() {
    harness::replay("xml", check_xml);
}

// ---- build -------------------------------------------------------------------------

/// Separates the skeleton from the capture in one build input.
const BUILD_SEPARATOR: &[u8] = b"\n#--- capture ---#\n";

/// Runs the whole pipeline in-process: parse, resolve, evaluate every
/// skeleton on the capture, emit MEL. Returns every MEL text and the
/// diagnostics with their sources.
fn build_once(input: &[u8]) -> Result<(Vec<String>, Vec<Diagnostic>, SourceMap), Finding> {
    let split = memchr::memmem::find(input, BUILD_SEPARATOR);
    let (skel, trc) = match split {
        Some(at) => (&input[..at], &input[at + BUILD_SEPARATOR.len()..]),
        None => (input, &b""[..]),
    };
    let mut sources = SourceMap::new();
    // A skeleton starting with `<` is an XML one, read with the default
    // rule table (`std/human`, as `skelc build x.xml` without `--rules`).
    let xml = skel.trim_ascii_start().starts_with(b"<");
    let name = if xml { "fuzz.xml" } else { "fuzz.skel" };
    let file = match skelc::cli::inputs::add_text(name.into(), skel.to_vec(), &mut sources) {
        Ok(file) => file,
        Err(diagnostic) => return Ok((Vec::new(), vec![diagnostic], sources)),
    };
    let text = sources.text(file).to_string();
    let (ast, mut diagnostics) = if xml {
        let (table, mut found) = skelc::xml::RuleTable::paper_human(&mut sources);
        let (ast, parsed) = skelc::xml::parse(file, &text, Some(&table));
        found.extend(parsed);
        (ast, found)
    } else {
        skelc::syntax::parse(file, &text)
    };
    let (program, resolved) =
        skelc::resolve::resolve(&ast, &mut sources, &mut skelc::resolve::NoFiles);
    diagnostics.extend(resolved);
    let mut mels = Vec::new();
    for skeleton in &program.skeletons {
        let reader = match TrcReader::open("fuzz.trc", trc, &mut sources) {
            Ok((reader, warnings)) => {
                diagnostics.extend(warnings);
                reader
            }
            Err(errors) => {
                diagnostics.extend(errors);
                break;
            }
        };
        let options = skelc::eval::Options::default();
        let params = skelc::eval::params::ParamValues::defaults(skeleton.params.len());
        let (posed, found) =
            skelc::eval::evaluate(skeleton, reader, &mut sources, &options, &params);
        diagnostics.extend(found);
        let Some(mut posed) = posed else { continue };
        posed.file_docs = program.file_docs.clone();
        for orient_xyz in [false, true] {
            let options = skelc::emit::mel::MelOptions {
                prefix: "p_".into(),
                orient_xyz,
            };
            match skelc::emit::mel::mel(&posed, &options) {
                Ok(mel) => mels.push(mel),
                Err(reason) => diagnostics_free_failure(&reason)?,
            }
        }
        if let Err(reason) = skelc::emit::json::json(&posed, "") {
            diagnostics_free_failure(&reason)?;
        }
        animate_once(
            skeleton,
            &posed,
            trc,
            &mut sources,
            &mut diagnostics,
            &mut mels,
        )?;
        program_matches_the_rule_trees(skeleton, &posed, trc, &mut sources)?;
    }
    Ok((mels, diagnostics, sources))
}

/// The animate pass's program (`eval::program`) gives the rule trees'
/// values bit for bit on every frame of the capture, one frame at a time
/// and the whole capture at once.
fn program_matches_the_rule_trees(
    skeleton: &skelc::resolve::ir::Skeleton,
    posed: &skelc::eval::PosedSkeleton,
    trc: &[u8],
    sources: &mut SourceMap,
) -> Result<(), Finding> {
    use skelc::eval::frames::{Evaluated, FrameEvaluator};
    let Ok((mut reader, _)) = TrcReader::open("fuzz.trc", trc, sources) else {
        return Ok(());
    };
    let header = reader.header().clone();
    let points = eval_support::rules_and_orient_points(skeleton);
    let mut evaluator = FrameEvaluator::new(skeleton, &points, &header, posed.space, &posed.params);
    let mut frames = Vec::new();
    let mut frame = Frame::default();
    while let Ok(true) = reader.next_frame(&mut frame, sources) {
        frames.push(frame.clone());
    }
    let mut together = vec![Evaluated::default(); frames.len()];
    evaluator.evaluate_frames(&frames, &mut together, |_| true);
    let mut one = Evaluated::default();
    for (frame, batched) in frames.iter().zip(&together) {
        evaluator.evaluate(frame, &mut one);
        let expected = eval_support::by_rule_trees(
            skeleton,
            &points,
            &header,
            &evaluator,
            posed.space,
            &posed.params,
            frame,
        );
        for (what, got) in [("one frame", &one), ("batched", batched)] {
            let same = eval_support::bits(&got.joints) == eval_support::bits(&expected.joints)
                && eval_support::bits(&got.points) == eval_support::bits(&expected.points);
            if !same {
                return Err(Finding::new(
                    "program",
                    format!(
                        "frame {} ({what}): the program gives {:?}, the rule trees {:?}",
                        frame.number, got, expected
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// `build --animate` in-process on every frame, with every emit kind: the
/// stage may refuse with diagnostics, an emitter may not refuse what it
/// accepted.
fn animate_once(
    skeleton: &skelc::resolve::ir::Skeleton,
    posed: &skelc::eval::PosedSkeleton,
    trc: &[u8],
    sources: &mut SourceMap,
    diagnostics: &mut Vec<Diagnostic>,
    mels: &mut Vec<String>,
) -> Result<(), Finding> {
    use skelc::cli::animate;
    let Ok((reader, _)) = TrcReader::open("fuzz.trc", trc, sources) else {
        return Ok(());
    };
    let header = reader.header().clone();
    let (rig, rest, warnings) = animate::rest_frames(skeleton, posed, &header);
    diagnostics.extend(warnings);
    let rest = match rest {
        Ok(rest) => rest,
        Err(errors) => {
            diagnostics.extend(errors);
            return Ok(());
        }
    };
    let options = skelc::emit::mel::MelOptions {
        prefix: "p_".into(),
        orient_xyz: true,
    };
    let oriented = skelc::emit::animation::Animation {
        rig: &rig,
        rest: &rest,
        rest_capture: None,
        animated: false,
        fps: 24,
        rate: 0.0,
    };
    match skelc::emit::mel::mel_animated(posed, &options, &oriented) {
        Ok(mel) => mels.push(mel),
        Err(reason) => diagnostics_free_failure(&reason)?,
    }
    match skelc::emit::usd::usda(posed, "chr:", &oriented) {
        Ok(text) => check_usda(&text)?,
        Err(reason) => diagnostics_free_failure(&reason)?,
    }
    let animation = skelc::emit::animation::Animation {
        animated: true,
        rate: header.data_rate,
        ..oriented
    };
    usda_once(skeleton, posed, &rig, &rest, &animation, trc, sources)?;
    for (output, prefix) in [
        (animate::Output::Mel, "p_"),
        (animate::Output::Bvh, ""),
        (animate::Output::Json, ""),
    ] {
        // Each output streams its own pass over the capture.
        let Ok((reader, _)) = TrcReader::open("fuzz.trc", trc, sources) else {
            return Ok(());
        };
        let mut text = std::io::Cursor::new(Vec::new());
        let spill = std::io::Cursor::new(Vec::new());
        let declared = header.declared_frames;
        let mut sink = match animate::sink(
            output, posed, prefix, &animation, &mut text, spill, declared,
        ) {
            Ok(sink) => sink,
            Err(reason) => return diagnostics_free_failure(&reason),
        };
        let result = animate::motion(
            skeleton,
            &rig,
            &rest,
            posed,
            reader,
            sources,
            animate::Range::All,
            false,
            output != animate::Output::Json,
            &mut *sink,
        );
        drop(sink);
        if output == animate::Output::Mel {
            diagnostics.extend(result.diagnostics);
        }
        if let Some(reason) = result.failure {
            diagnostics_free_failure(&reason)?;
        }
        if result.summary.is_none() {
            return Ok(());
        }
        let text = String::from_utf8_lossy(text.get_ref());
        if text.split_whitespace().any(|t| {
            ["NaN", "inf", "-inf", "null"].contains(&t.trim_matches(|c| c == ',' || c == ']'))
        }) {
            return Err(Finding::new(
                "emit",
                "a non-finite number in an animated output".to_string(),
            ));
        }
        if output == animate::Output::Mel {
            mels.push(text.into_owned());
        }
    }
    Ok(())
}

/// `build --animate --emit usda` in-process: the writer may refuse only
/// the capture's times (E0810), and a layer it finishes is well formed.
fn usda_once(
    skeleton: &skelc::resolve::ir::Skeleton,
    posed: &skelc::eval::PosedSkeleton,
    rig: &skelc::animate::Rig,
    rest: &skelc::animate::rest::Rest,
    animation: &skelc::emit::animation::Animation,
    trc: &[u8],
    sources: &mut SourceMap,
) -> Result<(), Finding> {
    let Ok((reader, _)) = TrcReader::open("fuzz.trc", trc, sources) else {
        return Ok(());
    };
    let mut text = std::io::Cursor::new(Vec::new());
    let spill = std::io::Cursor::new(Vec::new());
    let mut writer =
        match skelc::emit::usd::UsdWriter::new(posed, "chr:", animation, &mut text, spill) {
            Ok(writer) => writer,
            Err(reason) => return diagnostics_free_failure(&reason),
        };
    let result = skelc::cli::animate::motion(
        skeleton,
        rig,
        rest,
        posed,
        reader,
        sources,
        skelc::cli::animate::Range::All,
        false,
        true,
        &mut writer,
    );
    if let Some(reason) = result.failure {
        diagnostics_free_failure(&reason)?;
    }
    let refused = writer.not_increasing().is_some();
    drop(writer);
    if result.summary.is_some() && !refused {
        check_usda(&String::from_utf8_lossy(text.get_ref()))?;
    }
    Ok(())
}

/// A `.usda` layer's text, character by character: every string closed on
/// its line (a triple-quoted one where it ends), brackets matched outside
/// strings, and no non-finite number outside them.
fn check_usda(text: &str) -> Result<(), Finding> {
    let bad = |why: &str| Err(Finding::new("usda", why.to_string()));
    let chars: Vec<char> = text.chars().collect();
    let mut open = Vec::new();
    let mut code = String::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c == '"' {
            let triple = chars[i..].starts_with(&['"', '"', '"']);
            i += if triple { 3 } else { 1 };
            loop {
                match chars.get(i) {
                    None => return bad("a string left open"),
                    Some('\\') => i += 1,
                    Some('\n') if !triple => return bad("a line break inside a string"),
                    Some('"') if !triple || chars[i..].starts_with(&['"', '"', '"']) => {
                        i += if triple { 2 } else { 0 };
                        break;
                    }
                    Some(c) if c.is_control() && *c != '\n' => {
                        return bad("a control character inside a string")
                    }
                    _ => {}
                }
                i += 1;
            }
            code.push(' ');
        } else if c == '#' && !chars[..i].is_empty() {
            return bad("a `#` comment outside a string");
        } else {
            match c {
                '(' | '[' | '{' => open.push(c),
                ')' | ']' | '}' => {
                    let opened = open.pop();
                    let expected = [('(', ')'), ('[', ']'), ('{', '}')]
                        .iter()
                        .any(|&(o, e)| opened == Some(o) && e == c);
                    if !expected {
                        return bad("a bracket that closes nothing open");
                    }
                }
                _ => {}
            }
            code.push(c);
        }
        i += 1;
    }
    if !open.is_empty() {
        return bad("brackets left open");
    }
    for word in code.split(|c: char| !(c.is_alphanumeric() || c == '.' || c == '-')) {
        let lower = word.to_ascii_lowercase();
        let lower = lower.trim_start_matches(['-', '+']);
        if ["nan", "inf", "infinity"].contains(&lower) {
            return Err(Finding::new("nan", format!("`{word}` in the USD layer")));
        }
    }
    Ok(())
}

/// An emitter refusing a posed skeleton that eval accepted is a bug: eval
/// must have reported the problem as a diagnostic.
fn diagnostics_free_failure(reason: &str) -> Result<(), Finding> {
    Err(Finding::new(
        "emit",
        format!("the emitter refused an evaluated skeleton: {reason}"),
    ))
}

/// Where a MEL text is, character by character: code, inside a string, or
/// inside a comment. Returns the first problem: a non-finite number in
/// code, a `system` call outside strings and comments (an injection that
/// broke out), or a string or comment left open at the end.
fn check_mel(mel: &str) -> Result<(), Finding> {
    #[derive(PartialEq)]
    enum At {
        Code,
        Str,
        Line,
        Block,
    }
    let mut at = At::Code;
    let mut code = String::new();
    let chars: Vec<char> = mel.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let next = chars.get(i + 1).copied();
        match at {
            At::Code => match (c, next) {
                ('"', _) => {
                    at = At::Str;
                    code.push(' ');
                }
                ('/', Some('/')) => at = At::Line,
                ('/', Some('*')) => at = At::Block,
                _ => code.push(c),
            },
            At::Str => match c {
                '\\' => i += 1,
                '"' => at = At::Code,
                '\n' | '\r' => return Err(Finding::new("mel", "a line end inside a MEL string")),
                _ => {}
            },
            At::Line => {
                if c == '\n' {
                    at = At::Code;
                    code.push('\n');
                } else if c == '\r' || c == '\u{2028}' || c == '\u{2029}' || c == '\u{85}' {
                    return Err(Finding::new(
                        "mel",
                        "a line end other than LF inside a MEL comment",
                    ));
                }
            }
            At::Block => {
                if c == '*' && next == Some('/') {
                    at = At::Code;
                    i += 1;
                }
            }
        }
        i += 1;
    }
    if at == At::Str || at == At::Block {
        return Err(Finding::new(
            "mel",
            "a MEL string or block comment left open",
        ));
    }
    for word in code.split(|c: char| !(c.is_alphanumeric() || c == '_' || c == '.')) {
        let lower = word.to_ascii_lowercase();
        if lower == "nan" || lower == "inf" || lower == "infinity" || lower.ends_with("e+308") {
            return Err(Finding::new("nan", format!("`{word}` in the MEL code")));
        }
        if lower == "system" || lower == "eval" || lower == "python" {
            return Err(Finding::new(
                "mel",
                format!("`{word}` outside a string in the MEL"),
            ));
        }
    }
    Ok(())
}

/// The whole `build` pipeline: no panic, labels inside their files, MEL
/// identical when built twice, and MEL that is safe and finite.
fn check_build(input: &[u8]) -> Result<(), Finding> {
    let (mels, diagnostics, sources) = build_once(input)?;
    check_diagnostics(&diagnostics, &sources)?;
    for mel in &mels {
        check_mel(mel)?;
    }
    let (again, _, _) = build_once(input)?;
    if again != mels {
        return Err(Finding::new(
            "determinism",
            "two builds of the same input gave different MEL",
        ));
    }
    Ok(())
}

/// A skeleton and a capture that fit each other (same marker names), so
/// that most cases reach eval and emit.
fn generate_build(rng: &mut Rng) -> Vec<u8> {
    let names = ["LASI", "RASI", "LKNE", "RKNE"];
    let breaker = rng.pick(harness::MEL_BREAKERS).replace('\n', " ");
    let marker = |rng: &mut Rng| {
        if rng.chance(4) {
            format!("\"{}\"", breaker.replace('\\', "\\\\").replace('"', "\\\""))
        } else {
            rng.pick(&names).to_string()
        }
    };
    let number = *rng.pick(harness::HOSTILE_NUMBERS);
    let mut skel = format!("//! {breaker}\n/// {breaker}\nskeleton s {{\n");
    let a = marker(rng);
    let b = marker(rng);
    skel.push_str(&format!("    joint root = avg({a}, {b}) {{\n"));
    skel.push_str(&format!("        /// {breaker} */ {breaker}\n"));
    skel.push_str(&format!(
        "        joint knee = lerp({}, {}, {number}) {{\n",
        marker(rng),
        marker(rng)
    ));
    skel.push_str(&format!(
        "            joint toe = offset({}, y = {number}mm)\n",
        marker(rng)
    ));
    skel.push_str("        }\n        joint mid = collinear(root, knee, at = RKNE)\n");
    // An `else` whose first alternative is the hostile name, which the
    // capture lacks (the random choices of the rest stay as they were).
    let absent = breaker.replace('\\', "\\\\").replace('"', "\\\"");
    skel.push_str(&format!(
        "        joint spare = \"{absent}\" else lerp(LASI, mid, 0.25)\n"
    ));
    // The joint-centre forms, on the same hostile capture: frames, chords
    // and cross products that may be degenerate in either frame.
    let axes = *rng.pick(&[
        ["x", "y"],
        ["y", "x"],
        ["x", "z"],
        ["z", "x"],
        ["y", "z"],
        ["z", "y"],
    ]);
    let angle = if rng.chance(4) { number } else { "30" };
    skel.push_str(&format!(
        "        joint hip = local(f, x = w, y = -w / 2, z = w * sin({angle}deg)) {{\n            joint knee2 = chord({}, toward = hip, plane = {}, depth = w / 4 + {angle}mm)\n        }}\n        joint wand = f.origin + cross(f.x, {} - root) * dist({}, {})\n",
        marker(rng),
        marker(rng),
        marker(rng),
        marker(rng),
        marker(rng)
    ));
    skel.push_str("    }\n");
    skel.push_str(&format!(
        "    param w: Length = dist({}, {}) / 2\n    let f = frame(origin = root, {} = {} - root, {} = {} - root)\n}}\n",
        marker(rng),
        marker(rng),
        axes[0],
        marker(rng),
        axes[1],
        marker(rng)
    ));
    let mut trc = String::from(
        "PathFileType\t4\t(X/Y/Z)\tfuzz.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n",
    );
    let all: Vec<String> = names
        .iter()
        .map(|n| n.to_string())
        .chain([breaker.replace('\t', " ")])
        .collect();
    trc.push_str(&format!(
        "100\t100\t2\t{}\tmm\t100\t1\t2\nFrame#\tTime",
        all.len()
    ));
    for name in &all {
        trc.push_str(&format!("\t{name}\t\t"));
    }
    trc.push_str("\n\t\n");
    for frame in 1..=2 {
        trc.push_str(&format!("{frame}\t0.0{frame}"));
        for _ in 0..3 * all.len() {
            let cell = if rng.chance(6) {
                rng.pick(harness::HOSTILE_NUMBERS).to_string()
            } else {
                format!("{}", (rng.next() % 2000) as f64 - 1000.0)
            };
            trc.push('\t');
            trc.push_str(&cell);
        }
        trc.push('\n');
    }
    let mut out = skel.into_bytes();
    out.extend_from_slice(BUILD_SEPARATOR);
    out.extend_from_slice(trc.as_bytes());
    out
}

/// A small capture with the markers the generated skeletons use, for the
/// hostile skeletons below.
const HOSTILE_CAPTURE: &str = "PathFileType\t4\t(X/Y/Z)\tfuzz.trc\n\
DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n\
100\t100\t1\t2\tmm\t100\t1\t1\nFrame#\tTime\tLASI\t\t\tRASI\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\n\
1\t0\t1\t2\t3\t4\t5\t6\n";

/// Skeletons that stop in the front end, the way an outside mutation run
/// writes them: a Form A XML file 100,000 elements deep (on one line or one
/// element a line, closed or not), a `.skel` file nested 100,000 joints
/// deep, and XML entities (a billion laughs, an external entity). `build`
/// must reject each as fast as `check` does: well under the 2 s a case may
/// take (`docs/robustness.md`, section 6 of issue 14). `kind` picks the
/// skeleton (0 to 3), `depth` its depth, `one_line` whether it has line ends.
fn hostile_build_skeleton(kind: usize, depth: usize, one_line: bool) -> Vec<u8> {
    let line_end = if one_line { "" } else { "\n" };
    let mut out = String::new();
    match kind % 4 {
        // Form A XML, closed (0) or ending before its elements close (1).
        0 | 1 => {
            out.push_str("<root>");
            out.push_str(line_end);
            for _ in 0..depth {
                out.push_str("<a>");
                out.push_str(line_end);
            }
            if kind % 4 == 0 {
                for _ in 0..depth {
                    out.push_str("</a>");
                    out.push_str(line_end);
                }
                out.push_str("</root>\n");
            }
        }
        2 => {
            out.push_str("skeleton s {");
            out.push_str(line_end);
            for i in 0..depth {
                out.push_str(&format!("joint j{i} = LASI {{{line_end}"));
            }
            for _ in 0..depth {
                out.push('}');
                out.push_str(line_end);
            }
            out.push_str("}\n");
        }
        _ => {
            let laughs: String = (1..10)
                .map(|i| format!("<!ENTITY e{i} \"{}\">", format!("&e{};", i - 1).repeat(10)))
                .collect();
            out.push_str(&format!(
                "<?xml version=\"1.0\"?><!DOCTYPE root [<!ENTITY e0 \"laugh\">{laughs}\
                 <!ENTITY xxe SYSTEM \"file:///etc/passwd\">]>{line_end}<root avg=\"&e9;\">"
            ));
            for _ in 0..depth.min(5_000) {
                out.push_str(&format!("<a avg=\"&e9; &xxe;\">&e9;</a>{line_end}"));
            }
            out.push_str("</root>\n");
        }
    }
    let mut input = out.into_bytes();
    input.extend_from_slice(BUILD_SEPARATOR);
    input.extend_from_slice(HOSTILE_CAPTURE.as_bytes());
    input
}

/// Mostly skeletons that fit the capture; one case in 16 a hostile one.
fn generate_build_or_hostile(rng: &mut Rng) -> Vec<u8> {
    if rng.chance(16) {
        let depth = if rng.chance(4) {
            100_000
        } else {
            1 + rng.below(20_000)
        };
        hostile_build_skeleton(rng.below(4), depth, rng.chance(2))
    } else {
        generate_build(rng)
    }
}

fn build_target() -> Target {
    let mut rng = Rng::new(7);
    let mut seeds: Vec<Vec<u8>> = (0..8).map(|_| generate_build(&mut rng)).collect();
    // Every run starts with each kind of hostile skeleton (each seed runs
    // once as it is, under the 2 s property).
    for kind in 0..4 {
        for one_line in [true, false] {
            seeds.push(hostile_build_skeleton(kind, 100_000, one_line));
        }
    }
    for path in harness::files_in(&harness::manifest_dir().join("tests/fuzz/corpus/build")) {
        seeds.push(std::fs::read(&path).unwrap_or_default());
    }
    Target {
        name: "build",
        seeds,
        generate: generate_build_or_hostile,
        tokens: SKEL_TOKENS,
        check: check_build,
    }
}

#[test]
fn build() {
    harness::run(&build_target());
}

#[test]
fn build_regressions() {
    harness::replay("build", check_build);
}

/// The DTD property looks at markup only, not at comments that mention one.
#[test]
fn a_doctype_in_a_comment_is_not_a_declaration() {
    assert!(declares_doctype("<!DOCTYPE s []><skeleton/>"));
    assert!(declares_doctype("<!-- x --><!DOCTYPE s []><skeleton/>"));
    assert!(!declares_doctype("<skeleton><!--<!DOCTYPE--></skeleton>"));
    assert!(!declares_doctype(
        "<skeleton><![CDATA[<!DOCTYPE]]></skeleton>"
    ));
    assert!(!declares_doctype("<?pi <!DOCTYPE ?><skeleton/>"));
}

/// The MEL checker itself finds a breakout, a NaN and an open string.
#[test]
fn the_mel_check_finds_breakouts_and_non_finite_numbers() {
    assert!(check_mel("// a comment \"system(\"\njoint -p 1 2 3 -n \"a;system(x)\";\n").is_ok());
    assert_eq!(
        check_mel("joint -n \"a\";system(\"id\");\n").map_err(|f| f.kind),
        Err("mel".into())
    );
    assert_eq!(
        check_mel("joint -p nan 0 0;\n").map_err(|f| f.kind),
        Err("nan".into())
    );
    assert_eq!(
        check_mel("joint -n \"open;\n").map_err(|f| f.kind),
        Err("mel".into())
    );
    assert_eq!(
        check_mel("// x\rsystem(\"id\")\n").map_err(|f| f.kind),
        Err("mel".into())
    );
}

/// The build generator reaches the emitter, so the MEL properties are
/// checked on real MEL and not only on inputs that fail early.
#[test]
fn generated_build_inputs_reach_the_mel() {
    let mut rng = Rng::new(1);
    let reached = (0..32)
        .filter(|_| {
            let input = generate_build(&mut rng);
            build_once(&input).is_ok_and(|(mels, _, _)| !mels.is_empty())
        })
        .count();
    assert!(reached > 0, "no generated input reached the MEL");
}

/// The skel generator makes files without syntax errors often enough that
/// the formatter's properties are checked on them, not only on the seeds.
#[test]
fn generated_skel_inputs_reach_the_formatter() {
    let mut rng = Rng::new(1);
    let clean = (0..64)
        .filter(|_| {
            let input = generate_skel(&mut rng);
            let text = String::from_utf8_lossy(&input).into_owned();
            let mut sources = SourceMap::new();
            let id = sources.add("fuzz.skel", text.clone());
            skelc::syntax::parse(id, &text).1.is_empty()
        })
        .count();
    assert!(clean > 0, "no generated skeleton parsed cleanly");
}

/// The USD check of the build target refuses what breaks a layer.
#[test]
fn the_usda_check_refuses_broken_layers() {
    assert!(
        check_usda("#usda 1.0\ndef SkelRoot \"a\"\n{\n    doc = \"\"\"x\ny\"\"\"\n}\n").is_ok()
    );
    for bad in [
        "#usda 1.0\ndef SkelRoot \"a\n\"\n{\n}\n",
        "#usda 1.0\ndef SkelRoot \"a\"\n{\n",
        "#usda 1.0\ndef SkelRoot \"a\" }\n",
        "#usda 1.0\nx = [(nan, 1)]\n",
        "#usda 1.0\nx = \"a\u{1b}\"\n",
    ] {
        assert!(check_usda(bad).is_err(), "{bad:?}");
    }
}
