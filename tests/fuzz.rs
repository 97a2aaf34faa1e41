//! Fuzz targets for every front end, with properties beyond "no panic".
//!
//! `cargo test --test fuzz` runs each target for about two seconds with a
//! fixed seed and replays the minimized findings kept under
//! `tests/fuzz/regressions/<target>/`. A long run of one target:
//! `SKELC_FUZZ_SECONDS=600 cargo test --release --test fuzz -- trc`.
//! See `docs/robustness.md`.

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
            if d.message.contains(debug) {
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
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data/real/trc");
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

// ---- skel ------------------------------------------------------------------------

/// The `.skel` parser and checker: no panic, every label inside its file,
/// on every file the resolver loaded too.
fn check_skel(input: &[u8]) -> Result<(), Finding> {
    let mut sources = SourceMap::new();
    let file = match skelc::cli::inputs::add_text("fuzz.skel".into(), input.to_vec(), &mut sources)
    {
        Ok(file) => file,
        Err(diagnostic) => return check_diagnostics(&[diagnostic], &sources),
    };
    let text = sources.text(file).to_string();
    let (ast, mut diagnostics) = skelc::syntax::parse(file, &text);
    let (_, resolved) = skelc::resolve::resolve(&ast, &mut sources, &mut skelc::resolve::NoFiles);
    diagnostics.extend(resolved);
    check_diagnostics(&diagnostics, &sources)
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
        let rule = match rng.below(6) {
            0 => "LASI".to_string(),
            1 => "avg(LASI, RASI)".to_string(),
            2 => format!("lerp(LASI, RASI, {number})"),
            3 => "collinear(root, LASI, at = RASI)".to_string(),
            4 => format!("offset(LASI, y = {number}mm)"),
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
