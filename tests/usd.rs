//! `--emit usda` judged from outside:
//!
//! - Pixar's own library (`usd-core` from PyPI, in the virtual environment
//!   `.ci/run` makes in `~/.cache/skelc-ci/venv`) reads every std
//!   skeleton's layer, static and animated, and the edge cases (a
//!   `--prefix` with Maya namespaces, so names that need the mapping; a
//!   one-frame take; a capture with a gap; Z up in metres; millimetres):
//!   every validator of its registry finds nothing, and
//!   `UsdSkel.SkeletonQuery.ComputeJointWorldTransforms` gives the JSON's
//!   positions within 1e-3 scene units at rest and at every time code
//!   (`tests/usd/check.py`). Where usd-core is not installed the test says
//!   it skipped, unless `SKELC_REQUIRE_USD=1`;
//! - a small reader of USD's text format, here, checks the same edge cases
//!   without Python (balanced, every string closed, joints and samples
//!   counted), that names, file names and doc comments from the inputs read
//!   back as they were, and a small static and a small animated layer are
//!   snapshotted.

mod blender_support;
mod eval_support;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use blender_support::{skelc, skelc_bytes, STD};

// ---- the builds ----------------------------------------------------------------

/// A shoulder, elbow and wrist, with doc comments.
const ARM: &str = "//! An arm, for the USD tests.\n/// Three joints.\nskeleton arm {\n    joint shoulder = S {\n        joint elbow = E {\n            joint wrist = W\n        }\n    }\n}\n";

/// The arm's capture: the elbow bends about Z by `theta` degrees; the
/// wrist missing where `theta` is `None` (a gap).
fn arm_capture(frames: &[(i64, f64, Option<f64>)]) -> String {
    let (s, e) = ([10.0, 100.0, 5.0], [40.0, 100.0, 5.0]);
    let rows: Vec<eval_support::Row> = frames
        .iter()
        .map(|&(frame, time, theta)| {
            let w = theta.map(|t: f64| {
                let t = t.to_radians();
                [e[0] + 30.0 * t.cos(), e[1] + 30.0 * t.sin(), e[2]]
            });
            (frame, time, vec![Some(s), Some(e), w])
        })
        .collect();
    eval_support::trc("cm", &["S", "E", "W"], &rows)
}

/// A folder holding the arm and its capture (`arm.skel`, `arm.trc`).
fn arm_folder(frames: &[(i64, f64, Option<f64>)]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("arm.skel"), ARM).expect("write");
    std::fs::write(dir.path().join("arm.trc"), arm_capture(frames)).expect("write");
    dir
}

/// Four frames, the wrist missing in the third.
const WITH_GAP: &[(i64, f64, Option<f64>)] = &[
    (1, 0.0, Some(0.0)),
    (2, 0.01, Some(20.0)),
    (3, 0.02, None),
    (4, 0.03, Some(60.0)),
];

/// Every build the usd-core test judges: per std example, static and
/// animated, and the edge cases. The arm's builds run in `arm`.
fn builds(arm: &Path) -> Vec<(PathBuf, Vec<&'static str>)> {
    let mut out = Vec::new();
    for take in STD {
        out.push((take.folder(), take.build()));
        out.push((take.folder(), take.animated()));
    }
    let take = &STD[1];
    let mut namespaced = take.animated();
    namespaced.extend(["--prefix", "chr:hero_"]);
    out.push((take.folder(), namespaced));
    let mut one_frame = take.build();
    one_frame.extend(["--animate", "100..100"]);
    out.push((take.folder(), one_frame));
    let mut z_up = take.animated();
    z_up.extend(["--maya-up", "z", "--scene-unit", "m", "--fps", "30"]);
    out.push((take.folder(), z_up));
    let mut mm = take.animated();
    mm.extend(["--scene-unit", "mm"]);
    out.push((take.folder(), mm));
    let gap = vec![
        "build",
        "arm.skel",
        "--trc",
        "arm.trc",
        "--frame",
        "1",
        "--animate",
    ];
    out.push((arm.to_path_buf(), gap));
    out
}

/// `args` with `--emit usda` (or `json`), written to `path`.
fn build_into(dir: &Path, args: &[&str], emit: &str, path: &Path) {
    let mut all = args.to_vec();
    all.extend(["--emit", emit, "-o", path.to_str().expect("UTF-8 path")]);
    skelc(dir, &all);
}

// ---- Pixar's library -------------------------------------------------------------

/// The virtual environment's Python, when usd-core is installed in it.
fn usd_python() -> Option<PathBuf> {
    let cache = std::env::var_os("SKELC_CI_CACHE")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| Path::new(&h).join(".cache/skelc-ci")))?;
    let python = cache.join("venv/bin/python");
    let imports = Command::new(&python)
        .args(["-c", "import pxr.UsdSkel"])
        .output()
        .is_ok_and(|out| out.status.success());
    imports.then_some(python)
}

#[test]
fn pixars_library_validates_every_layer_and_places_the_joints_at_the_json_positions() {
    let Some(python) = usd_python() else {
        if std::env::var("SKELC_REQUIRE_USD").as_deref() == Ok("1") {
            panic!("SKELC_REQUIRE_USD=1 but usd-core is not installed in ~/.cache/skelc-ci/venv");
        }
        eprintln!("skipped: usd-core is not installed (run .ci/run to install it)");
        return;
    };
    let arm = arm_folder(WITH_GAP);
    let temp = tempfile::tempdir().expect("temp dir");
    let mut manifest = Vec::new();
    for (n, (dir, args)) in builds(arm.path()).into_iter().enumerate() {
        let usda = temp.path().join(format!("{n}.usda"));
        let json = temp.path().join(format!("{n}.json"));
        build_into(&dir, &args, "usda", &usda);
        build_into(&dir, &args, "json", &json);
        manifest.push(serde_json::json!({
            "usda": usda, "json": json, "what": format!("{args:?}"),
        }));
    }
    let list = temp.path().join("manifest.json");
    std::fs::write(&list, serde_json::to_vec(&manifest).expect("JSON")).expect("write");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/usd/check.py");
    let out = Command::new(&python)
        .arg(&script)
        .arg(&list)
        .output()
        .expect("python runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "usd-core refused a layer:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let reports: Vec<serde_json::Value> = stdout
        .lines()
        .filter_map(|l| l.strip_prefix("SKELC_USD "))
        .map(|j| serde_json::from_str(j).expect("the script's JSON"))
        .collect();
    assert_eq!(
        reports.len(),
        manifest.len(),
        "a report per layer:\n{stdout}"
    );
    let samples: u64 = reports
        .iter()
        .map(|r| r["samples"].as_u64().expect("samples"))
        .sum();
    let (worst, worst_what) = reports
        .iter()
        .map(|r| {
            (
                r["worst"].as_f64().expect("worst"),
                r["what"].as_str().expect("what"),
            )
        })
        .fold((0.0, ""), |a, b| if b.0 > a.0 { b } else { a });
    assert!(samples > 0, "the animated layers have time samples");
    eprintln!(
        "usd-core: {} layers valid, {samples} time codes, largest |USD - JSON| {worst:.3e} scene units ({worst_what})",
        reports.len()
    );
}

// ---- a reader of USD's text format ---------------------------------------------

#[derive(Debug, Clone, PartialEq)]
enum Token {
    /// A string, its escapes read.
    Str(String),
    /// A word: a name, a number, a keyword (`rotations.timeSamples`).
    Word(String),
    /// A path, `<...>`.
    Path(String),
    Punct(char),
}

/// The tokens of a `.usda` text; `Err` where it is not well formed: a
/// string left open, a bracket that does not match, or text after the
/// last closing one.
fn tokens(text: &str) -> Result<Vec<Token>, String> {
    let mut out = Vec::new();
    let mut open: Vec<char> = Vec::new();
    let chars: Vec<char> = text.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        match c {
            '#' => {
                while i < chars.len() && chars[i] != '\n' {
                    i += 1;
                }
            }
            '"' => {
                let triple = chars[i..].starts_with(&['"', '"', '"']);
                let quote = if triple { 3 } else { 1 };
                i += quote;
                let mut value = String::new();
                loop {
                    let Some(&c) = chars.get(i) else {
                        return Err("a string left open".to_string());
                    };
                    if c == '"' && (!triple || chars[i..].starts_with(&['"', '"', '"'])) {
                        i += quote - 1;
                        break;
                    }
                    if c == '\n' && !triple {
                        return Err("a line break inside a string".to_string());
                    }
                    if c == '\\' {
                        i += 1;
                        match chars.get(i) {
                            Some('n') => value.push('\n'),
                            Some('r') => value.push('\r'),
                            Some('t') => value.push('\t'),
                            Some('x') => {
                                let hex: String = chars[i + 1..i + 3].iter().collect();
                                let byte =
                                    u8::from_str_radix(&hex, 16).map_err(|e| e.to_string())?;
                                value.push(char::from(byte));
                                i += 2;
                            }
                            Some(&c) => value.push(c),
                            None => return Err("a string left open".to_string()),
                        }
                    } else {
                        value.push(c);
                    }
                    i += 1;
                }
                out.push(Token::Str(value));
            }
            '<' => {
                let end = chars[i..]
                    .iter()
                    .position(|&c| c == '>')
                    .ok_or("a path left open")?;
                out.push(Token::Path(chars[i + 1..i + end].iter().collect()));
                i += end;
            }
            '(' | '[' | '{' => {
                open.push(c);
                out.push(Token::Punct(c));
            }
            ')' | ']' | '}' => {
                let expected = match c {
                    ')' => '(',
                    ']' => '[',
                    _ => '{',
                };
                if open.pop() != Some(expected) {
                    return Err(format!("`{c}` closes nothing open"));
                }
                out.push(Token::Punct(c));
            }
            ',' | '=' | ':' => out.push(Token::Punct(c)),
            c if c.is_whitespace() => {}
            _ => {
                let start = i;
                while i < chars.len() && (chars[i].is_alphanumeric() || "_.:-+".contains(chars[i]))
                {
                    // A time sample's key ends at its `:`.
                    if chars[i] == ':' && chars[start].is_ascii_digit() {
                        break;
                    }
                    i += 1;
                }
                if i == start {
                    return Err(format!("`{c}` outside a string"));
                }
                out.push(Token::Word(chars[start..i].iter().collect()));
                continue;
            }
        }
        i += 1;
    }
    if !open.is_empty() {
        return Err(format!("{} brackets left open", open.len()));
    }
    Ok(out)
}

/// What the tests read in a layer.
#[derive(Debug, Default)]
struct Layer {
    /// The string values of `customLayerData`, the layer's doc.
    custom: BTreeMap<String, String>,
    doc: String,
    /// Every `joints` array (the skeleton's, the animation's).
    joints: Vec<Vec<String>>,
    /// `skelcJointNames`: a USD name to the joint's own.
    renamed: BTreeMap<String, String>,
    /// Per time-sampled attribute, its time codes and the values of each.
    samples: BTreeMap<String, Vec<(f64, usize)>>,
    root: String,
}

/// Reads a layer: `Err` where it is not well formed, or where an array of
/// joints or of samples holds something else.
fn read(text: &str) -> Result<Layer, String> {
    if !text.starts_with("#usda 1.0\n") {
        return Err("no `#usda 1.0` line".to_string());
    }
    let tokens = tokens(text)?;
    let mut layer = Layer::default();
    let mut in_renamed = false;
    let mut i = 0;
    while i < tokens.len() {
        let next = |k: usize| tokens.get(i + k);
        match (&tokens[i], next(1), next(2)) {
            (Token::Word(w), Some(Token::Str(key)), Some(Token::Punct('='))) if w == "string" => {
                if let Some(Token::Str(value)) = next(3) {
                    if in_renamed {
                        layer.renamed.insert(key.clone(), value.clone());
                    }
                }
            }
            (Token::Word(w), Some(Token::Word(key)), Some(Token::Punct('='))) if w == "string" => {
                if let Some(Token::Str(value)) = next(3) {
                    layer.custom.insert(key.clone(), value.clone());
                }
            }
            (Token::Word(w), Some(Token::Word(name)), _)
                if w == "dictionary" && name == "skelcJointNames" =>
            {
                in_renamed = true;
            }
            (Token::Punct('}'), _, _) => in_renamed = false,
            (Token::Word(w), Some(Token::Punct('=')), Some(Token::Str(doc))) if w == "doc" => {
                layer.doc = doc.clone();
            }
            (Token::Word(w), Some(Token::Word(kind)), Some(Token::Str(name)))
                if w == "def" && kind == "SkelRoot" =>
            {
                layer.root = name.clone();
            }
            (Token::Word(w), Some(Token::Punct('=')), Some(Token::Punct('['))) if w == "joints" => {
                let mut names = Vec::new();
                let mut k = i + 3;
                while let Some(token) = tokens.get(k) {
                    match token {
                        Token::Str(name) => names.push(name.clone()),
                        Token::Punct(',') => {}
                        Token::Punct(']') => break,
                        other => return Err(format!("{other:?} in an array of joints")),
                    }
                    k += 1;
                }
                layer.joints.push(names);
            }
            (Token::Word(w), Some(Token::Punct('=')), Some(Token::Punct('{')))
                if w.ends_with(".timeSamples") =>
            {
                let attribute = w.trim_end_matches(".timeSamples").to_string();
                let mut samples = Vec::new();
                let mut k = i + 3;
                loop {
                    match (tokens.get(k), tokens.get(k + 1), tokens.get(k + 2)) {
                        (Some(Token::Punct('}')), _, _) => break,
                        (
                            Some(Token::Word(code)),
                            Some(Token::Punct(':')),
                            Some(Token::Punct('[')),
                        ) => {
                            let code: f64 =
                                code.parse().map_err(|_| format!("time code `{code}`"))?;
                            k += 3;
                            let mut values = 0;
                            let mut depth = 0;
                            loop {
                                match tokens.get(k) {
                                    Some(Token::Punct('(')) => {
                                        depth += 1;
                                        values += 1;
                                    }
                                    Some(Token::Punct(')')) => depth -= 1,
                                    Some(Token::Punct(']')) if depth == 0 => break,
                                    Some(Token::Word(n))
                                        if n.parse::<f64>().is_ok_and(f64::is_finite) => {}
                                    Some(Token::Punct(',')) => {}
                                    other => return Err(format!("{other:?} in a sample")),
                                }
                                k += 1;
                            }
                            samples.push((code, values));
                            k += 1;
                            if tokens.get(k) == Some(&Token::Punct(',')) {
                                k += 1;
                            }
                        }
                        other => return Err(format!("{other:?} in the samples of {attribute}")),
                    }
                }
                layer.samples.insert(attribute, samples);
                i = k;
            }
            _ => {}
        }
        i += 1;
    }
    Ok(layer)
}

/// The layer of `args` with `--emit usda` in `dir`, read.
fn layer(dir: &Path, args: &[&str]) -> (String, Layer) {
    let mut all = args.to_vec();
    all.extend(["--emit", "usda"]);
    let text = String::from_utf8(skelc_bytes(dir, &all)).expect("UTF-8");
    let layer = read(&text).unwrap_or_else(|e| panic!("{args:?}: {e}\n{text}"));
    (text, layer)
}

/// The checks every layer passes: one skeleton's joints, its animation's
/// the same; per time code one value per joint, the codes increasing, the
/// rotations' and translations' the same.
fn check_layer(layer: &Layer, joints: usize, frames: Option<usize>, what: &str) {
    assert!(!layer.root.is_empty(), "{what}: a SkelRoot");
    assert_eq!(layer.joints[0].len(), joints, "{what}: joints");
    for path in &layer.joints[0] {
        for part in path.split('/') {
            assert!(
                part.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
                    && part.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'),
                "{what}: `{part}` is not a USD identifier"
            );
        }
    }
    let Some(frames) = frames else {
        assert_eq!(layer.joints.len(), 1, "{what}: no animation");
        assert!(layer.samples.is_empty(), "{what}: no samples");
        return;
    };
    assert_eq!(layer.joints.len(), 2, "{what}: the animation's joints");
    assert_eq!(layer.joints[1], layer.joints[0], "{what}: the same joints");
    let rotations = &layer.samples["rotations"];
    let translations = &layer.samples["translations"];
    assert_eq!(
        rotations.len(),
        frames,
        "{what}: a rotation sample per frame"
    );
    let codes = |s: &[(f64, usize)]| s.iter().map(|(c, _)| *c).collect::<Vec<_>>();
    assert_eq!(
        codes(rotations),
        codes(translations),
        "{what}: the same codes"
    );
    assert_eq!(rotations[0].0, 1.0, "{what}: the first key at 1");
    for pair in rotations.windows(2) {
        assert!(pair[1].0 > pair[0].0, "{what}: increasing codes");
    }
    for (_, values) in rotations.iter().chain(translations) {
        assert_eq!(*values, joints, "{what}: a value per joint");
    }
}

#[test]
fn the_edge_cases_are_well_formed_layers() {
    let take = &STD[1];
    let dir = take.folder();
    let joints = 19;

    let (_, plain) = layer(&dir, &take.animated());
    check_layer(&plain, joints, Some(31), "--animate 100..130");
    assert!(plain.renamed.is_empty(), "std joint names need no mapping");

    let mut namespaced = take.animated();
    namespaced.extend(["--prefix", "chr:hero_"]);
    let (_, layer_ns) = layer(&dir, &namespaced);
    check_layer(&layer_ns, joints, Some(31), "--prefix chr:hero_");
    assert_eq!(layer_ns.root, "chr_hero_walker");
    assert_eq!(layer_ns.renamed.len(), joints, "every name mapped");
    assert_eq!(layer_ns.renamed["chr_hero_root"], "chr:hero_root");
    assert_eq!(layer_ns.custom["prefix"], "chr:hero_");

    let mut one = take.build();
    one.extend(["--animate", "100..100"]);
    let (text, layer_one) = layer(&dir, &one);
    check_layer(&layer_one, joints, Some(1), "one frame");
    assert!(text.contains("    startTimeCode = 1\n"), "{text}");
    assert!(text.contains("    endTimeCode = 1 "), "{text}");

    let (_, still) = layer(&dir, &take.build());
    check_layer(&still, joints, None, "static");

    let arm = arm_folder(WITH_GAP);
    let gap = [
        "build",
        "arm.skel",
        "--trc",
        "arm.trc",
        "--frame",
        "1",
        "--animate",
    ];
    let (text, layer_gap) = layer(arm.path(), &gap);
    check_layer(&layer_gap, 3, Some(4), "a capture with a gap");
    // 100 Hz at 24 fps: 0.24 of a time code per frame.
    let codes: Vec<f64> = layer_gap.samples["rotations"].iter().map(|s| s.0).collect();
    assert_eq!(codes, [1.0, 1.24, 1.48, 1.72]);
    assert!(text.contains("    endTimeCode = 1.72 "), "{text}");
}

#[test]
fn names_file_names_and_docs_from_the_inputs_read_back_as_they_were() {
    let dir = tempfile::tempdir().expect("temp dir");
    let doc = "a \"\"\" quote, a \\ backslash, a } brace and a ) #comment";
    let skel = format!("/// {doc}\nskeleton arm {{\n    joint shoulder = S {{\n        joint elbow = E {{\n            joint wrist = W\n        }}\n    }}\n}}\n");
    std::fs::write(dir.path().join("arm.skel"), skel).expect("write");
    let capture = "we\"ird\\ }{ take.trc";
    std::fs::write(dir.path().join(capture), arm_capture(WITH_GAP)).expect("write");
    let args = [
        "build",
        "arm.skel",
        "--trc",
        capture,
        "--frame",
        "1",
        "--animate",
    ];
    let (_, read) = layer(dir.path(), &args);
    check_layer(&read, 3, Some(4), "hostile names");
    assert_eq!(read.custom["capture"], capture);
    assert!(read.doc.ends_with(doc), "{}", read.doc);
    assert!(
        read.doc.contains(&format!("capture: {capture}\n")),
        "{}",
        read.doc
    );
}

#[test]
fn the_reader_refuses_what_is_not_well_formed() {
    for (bad, why) in [
        ("#usda 1.0\n(\n doc = \"open\n)\n", "line break"),
        ("#usda 1.0\ndef X \"a\" {\n", "left open"),
        ("#usda 1.0\ndef X \"a\" { ) }\n", "closes nothing"),
        (
            "#usda 1.0\nx.timeSamples = { 1: [(NaN)], }\n",
            "in a sample",
        ),
    ] {
        let error = read(bad).expect_err(bad);
        assert!(error.contains(why), "{bad}: {error}");
    }
}

#[test]
fn a_small_static_and_a_small_animated_layer() {
    let arm = arm_folder(&[
        (1, 0.0, Some(0.0)),
        (2, 0.01, Some(30.0)),
        (3, 0.02, Some(60.0)),
    ]);
    let base = ["build", "arm.skel", "--trc", "arm.trc", "--frame", "1"];
    let (still, _) = layer(arm.path(), &base);
    insta::assert_snapshot!("arm_static", still);
    let mut animated = base.to_vec();
    animated.push("--animate");
    let (moving, read) = layer(arm.path(), &animated);
    check_layer(&read, 3, Some(3), "the small animated layer");
    insta::assert_snapshot!("arm_animated", moving);
}

#[test]
fn a_batch_writes_one_layer_per_capture() {
    let arm = arm_folder(WITH_GAP);
    std::fs::copy(arm.path().join("arm.trc"), arm.path().join("again.trc")).expect("copy");
    std::fs::create_dir(arm.path().join("out")).expect("mkdir");
    let args = [
        "build",
        "arm.skel",
        "--trc",
        "arm.trc",
        "again.trc",
        "--frame",
        "1",
        "--animate",
        "--emit",
        "usda",
        "-o",
        "out/{stem}.usda",
    ];
    skelc(arm.path(), &args);
    for stem in ["arm", "again"] {
        let text = std::fs::read_to_string(arm.path().join(format!("out/{stem}.usda")))
            .expect("the layer");
        let read = read(&text).expect("well formed");
        check_layer(&read, 3, Some(4), stem);
        assert_eq!(read.custom["capture"], format!("{stem}.trc"));
    }
}

#[test]
fn a_rest_pose_from_a_static_trial_is_named_in_the_provenance() {
    let arm = arm_folder(WITH_GAP);
    std::fs::copy(arm.path().join("arm.trc"), arm.path().join("static.trc")).expect("copy");
    let args = [
        "build",
        "arm.skel",
        "--trc",
        "arm.trc",
        "--rest-trc",
        "static.trc",
        "--frame",
        "1",
        "--animate",
    ];
    let (_, read) = layer(arm.path(), &args);
    check_layer(&read, 3, Some(4), "--rest-trc");
    assert_eq!(read.custom["restCapture"], "static.trc");
    assert_eq!(read.custom["capture"], "arm.trc");
    assert!(
        read.doc.contains("rest pose capture: static.trc\n"),
        "{}",
        read.doc
    );
}

#[test]
fn the_parameters_used_are_in_the_provenance() {
    let arm = arm_folder(WITH_GAP);
    // A wrist placed by two parameters: one measured on the rest pose
    // (the forearm's length), one a plain default.
    let skel = "skeleton arm {\n    param Forearm: Length = dist(E, W)\n    param Share: Number = 0.5\n    joint shoulder = S {\n        joint elbow = E {\n            joint wrist = E + (W - E) * (Share * Forearm / dist(E, W))\n        }\n    }\n}\n";
    std::fs::write(arm.path().join("arm.skel"), skel).expect("write");
    for animate in [false, true] {
        let mut args = vec!["build", "arm.skel", "--trc", "arm.trc", "--frame", "1"];
        if animate {
            args.push("--animate");
        }
        let (text, read) = layer(arm.path(), &args);
        check_layer(&read, 3, animate.then_some(4), "params");
        // The rest pose's forearm is 30 cm, given in millimetres.
        assert_eq!(read.custom["Forearm"], "300mm (default)", "{text}");
        assert_eq!(read.custom["Share"], "0.5 (default)", "{text}");
        assert!(text.contains("dictionary params = {"), "{text}");
        assert!(
            read.doc.contains("param Forearm = 300mm (default)\n"),
            "{}",
            read.doc
        );
    }
}
