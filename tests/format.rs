//! The canonical formatter: its layout, its two properties (idempotent,
//! and the tree survives) over every `.skel` of the repository and over
//! generated skeletons, and `skelc fmt` through the real binary.

use std::path::{Path, PathBuf};
use std::process::Command;

use skelc::format::format_file;
use skelc::source::SourceMap;
use skelc::syntax::{self, ast};

fn parse(text: &str) -> (ast::File, usize) {
    let mut sources = SourceMap::new();
    let id = sources.add("f.skel", text);
    let (file, diagnostics) = syntax::parse(id, text);
    (file, diagnostics.len())
}

/// Formats `text` and checks both properties; returns the formatted text.
fn check_properties(origin: &str, text: &str) -> String {
    let mut sources = SourceMap::new();
    let id = sources.add("f.skel", text);
    let (file, diagnostics) = syntax::parse(id, text);
    let rendered: Vec<String> = diagnostics
        .iter()
        .map(|d| skelc::diagnostics::render::human(d, &sources, false))
        .collect();
    assert!(
        diagnostics.is_empty(),
        "{origin} has syntax errors: {}",
        rendered.join("")
    );
    let once = format_file(&file);
    let (again, errors) = parse(&once);
    assert_eq!(errors, 0, "the formatted {origin} does not parse:\n{once}");
    assert_eq!(
        again.without_layout(),
        file.without_layout(),
        "formatting {origin} changed its tree:\n{once}"
    );
    assert_eq!(
        format_file(&again),
        once,
        "formatting {origin} is not idempotent"
    );
    once
}

fn fixture(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/tests/fixtures/syntax/{name}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

#[test]
fn every_construct_formats_canonically() {
    let text = fixture("every_construct.skel");
    let formatted = check_properties("every_construct.skel", &text);
    insta::assert_snapshot!("every_construct", format!("{text}\n---\n{formatted}"));
}

#[test]
fn orient_statements_format_canonically() {
    let text = fixture("orient.skel");
    let formatted = check_properties("orient.skel", &text);
    // In a joint's block the `orient` comes first, on one line.
    assert!(formatted.contains(
        "        joint knee = LKNE {\n            // after the children: the formatter moves it first\n            orient aim = ankle, up = LTIB\n            joint ankle = LANK\n        }"
    ));
    insta::assert_snapshot!("orient", format!("{text}\n---\n{formatted}"));
}

#[test]
fn the_joint_centre_forms_format_canonically_and_keep_the_axes_order() {
    let text = fixture("joint_centres.skel");
    let formatted = check_properties("joint_centres.skel", &text);
    assert_eq!(formatted, text, "the fixture is written as fmt prints it");
    // The order of a frame's axes is their meaning: never reordered.
    let swapped = text.replace(
        "y = LASI - RASI, x = avg(LASI, RASI) - (SACR else avg(LPSI, RPSI))",
        "x = avg(LASI, RASI) - (SACR else avg(LPSI, RPSI)), y = LASI - RASI",
    );
    assert_ne!(swapped, text);
    assert_eq!(check_properties("the swapped frame", &swapped), swapped);
    // Spacing is canonical; parentheses are kept as written.
    let messy = "skeleton s{param  L:Length=2*(a.x+3mm)\nlet v=-(LASI-RASI)*2/ L joint a=LASI+v*1}";
    let formatted = check_properties("the messy params", messy);
    assert_eq!(
        formatted,
        "skeleton s {\n    param L: Length = 2 * (a.x + 3mm)\n    let v = -(LASI - RASI) * 2 / L\n\n    joint a = LASI + v * 1\n}\n"
    );
}

#[test]
fn a_tree_built_by_a_program_gets_the_parentheses_its_precedence_needs() {
    let (file, _) = parse("skeleton s { joint a = (a + b) * -(c - d) - (e else f).x }");
    fn strip(expr: &mut ast::Expr) {
        for child in expr.children_mut() {
            strip(child);
        }
        if let ast::ExprKind::Paren { inner } = &mut expr.kind {
            let inner = std::mem::replace(
                inner.as_mut(),
                ast::Expr {
                    kind: ast::ExprKind::Error { names: Vec::new() },
                    span: expr.span,
                },
            );
            *expr = inner;
        }
    }
    let mut file = file;
    if let ast::Item::Skeleton(s) = &mut file.items[0] {
        if let ast::Statement::Joint(j) = &mut s.body[0] {
            strip(&mut j.rule);
            assert_eq!(
                skelc::format::expr(&j.rule),
                "(a + b) * -(c - d) - (e else f).x"
            );
            return;
        }
    }
    panic!("no joint");
}

#[test]
fn the_language_reference_example_is_already_formatted() {
    let text = fixture("human_and_one_arm.skel");
    assert_eq!(check_properties("the example", &text), text);
}

#[test]
fn a_messy_file_is_laid_out() {
    let text = "skeleton s:set extends base{up=z allow unused_marker joint root=avg(LASI,RASI){joint \"knee\"=lerp( root ,LKNE , 0.5 )}\njoint  tail = offset(root,y=-2cm) under root {} }\nmarkerset set { LASI RASI \"R.ASIS\" A1 A2 A3 A4 A5 A6 A7 A8 A9 B1 B2 B3 B4 B5 B6 B7 B8 B9 C1 C2 C3 C4 C5 C6 C7 C8 }";
    let formatted = check_properties("the messy file", text);
    insta::assert_snapshot!("messy", format!("{text}\n---\n{formatted}"));
}

fn skel_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            skel_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "skel") {
            out.push(path);
        }
    }
}

#[test]
fn every_skel_file_of_the_repository_keeps_its_tree() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in ["std-skeletons", "examples", "tests"] {
        skel_files(&root.join(dir), &mut files);
    }
    let mut checked = 0;
    for path in &files {
        let Ok(text) = std::fs::read_to_string(path) else {
            // Files that are not UTF-8 on purpose (diagnostic cases).
            continue;
        };
        if parse(&text).1 > 0 {
            // Files with syntax errors on purpose (diagnostic cases).
            continue;
        }
        check_properties(&path.display().to_string(), &text);
        checked += 1;
    }
    assert!(checked >= 4, "only {checked} files were checked");
}

#[test]
fn every_skel_file_of_std_skeletons_and_examples_is_already_formatted() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in ["std-skeletons", "examples"] {
        skel_files(&root.join(dir), &mut files);
    }
    assert!(files.len() >= 5, "only {} files were found", files.len());
    let unformatted: Vec<String> = files
        .iter()
        .filter(|path| {
            let text = std::fs::read_to_string(path).unwrap();
            check_properties(&path.display().to_string(), &text) != text
        })
        .map(|path| path.display().to_string())
        .collect();
    assert!(
        unformatted.is_empty(),
        "not formatted (run `skelc fmt` on them): {unformatted:?}"
    );
}

#[test]
fn the_file_docs_stand_apart_from_the_first_item_but_use_lines() {
    // `use` lines read as part of the file's header, as in the language
    // reference's example.
    for text in [
        "//! The file.\nuse \"a\"\n",
        "//! The file.\n\n\n\nuse \"a\"\n",
    ] {
        assert_eq!(
            check_properties("the file", text),
            "//! The file.\nuse \"a\"\n"
        );
    }
    assert_eq!(
        check_properties("the file", "//! The file.\nmarkerset m { A }\n"),
        "//! The file.\n\nmarkerset m {\n    A\n}\n"
    );
    // A comment before the first item follows the blank line.
    assert_eq!(
        check_properties("the file", "//! The file.\n// About s.\nskeleton s {}\n"),
        "//! The file.\n\n// About s.\nskeleton s {}\n"
    );
    // Docs alone stay alone.
    assert_eq!(
        check_properties("the file", "//! The file.\n"),
        "//! The file.\n"
    );
}

#[test]
fn marker_sets_keep_the_authors_lines_and_wrap_only_long_ones() {
    let long: Vec<String> = (0..30).map(|i| format!("M{i}")).collect();
    let text = format!(
        "markerset s {{ LSHO LUPA LELB\n  RSHO   RUPA RELB // right arm\n\n\"Sternum\" \"R.ASIS\"\n// Long:\n{}\n}}",
        long.join(" ")
    );
    let formatted = check_properties("the marker set", &text);
    insta::assert_snapshot!("markerset_lines", format!("{text}\n---\n{formatted}"));
}

/// A small deterministic generator (a linear congruential generator), so
/// that the generated files are the same on every run.
struct Random(u64);

impl Random {
    fn below(&mut self, n: usize) -> usize {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 33) as usize) % n
    }
    fn pick<'a>(&mut self, items: &[&'a str]) -> &'a str {
        items[self.below(items.len())]
    }
}

const MARKERS: &[&str] = &["LASI", "RASI", "\"R.ASIS\"", "\"Sub:LKNE\"", "T10", "C7"];
const NUMBERS: &[&str] = &["0.15", "-3.5", "1e-3", "12", "0"];
const UNITS: &[&str] = &["mm", "cm", "m"];
const COMMENTS: &[&str] = &[
    "// a note",
    "/* block */",
    "/// doc line",
    "//! not a file doc",
];

fn point(r: &mut Random, depth: usize) -> String {
    let choice = if depth > 2 { 0 } else { r.below(7) };
    match choice {
        0 | 1 => r.pick(MARKERS).to_string(),
        2 => format!("avg({}, {})", point(r, depth + 1), point(r, depth + 1)),
        3 => format!(
            "lerp({}, {}, {})",
            point(r, depth + 1),
            point(r, depth + 1),
            r.pick(NUMBERS)
        ),
        4 => format!(
            "collinear({}, {}, at = {})",
            point(r, depth + 1),
            point(r, depth + 1),
            if r.below(2) == 0 {
                point(r, depth + 1)
            } else {
                length(r)
            }
        ),
        5 => format!("offset({}, y = {})", point(r, depth + 1), length(r)),
        _ => format!("{} else {}", r.pick(MARKERS), point(r, depth + 1)),
    }
}

fn length(r: &mut Random) -> String {
    if r.below(3) == 0 {
        format!("{}.{}", r.pick(MARKERS), r.pick(&["x", "y", "z", "up"]))
    } else {
        format!("{}{}", r.pick(NUMBERS), r.pick(UNITS))
    }
}

fn comment(r: &mut Random, indent: &str, out: &mut String) {
    if r.below(4) == 0 {
        out.push_str(&format!("{indent}{}\n", r.pick(COMMENTS)));
    }
}

fn joint(r: &mut Random, depth: usize, counter: &mut usize, out: &mut String) {
    let indent = "  ".repeat(depth);
    comment(r, &indent, out);
    *counter += 1;
    out.push_str(&format!("{indent}joint j{counter} = {}", point(r, 0)));
    let block = depth < 4 && r.below(2) == 0;
    if block {
        out.push_str(" {");
    }
    if r.below(5) == 0 {
        out.push_str(" // trailing");
    }
    if block {
        out.push('\n');
        for _ in 0..r.below(3) {
            joint(r, depth + 1, counter, out);
        }
        comment(r, &indent, out);
        out.push_str(&format!("{indent}}}\n"));
    } else {
        out.push('\n');
    }
}

fn generated_file(seed: u64) -> String {
    let mut r = Random(seed);
    let mut out = String::new();
    if r.below(2) == 0 {
        out.push_str("//! generated\n");
    }
    out.push_str("markerset set {\n");
    for _ in 0..r.below(30) {
        out.push_str(r.pick(MARKERS));
        out.push(if r.below(5) == 0 { '\n' } else { ' ' });
        comment(&mut r, "", &mut out);
    }
    out.push_str("}\n");
    for s in 0..1 + r.below(2) {
        comment(&mut r, "", &mut out);
        out.push_str(&format!("skeleton s{s} : set {{\n"));
        if r.below(2) == 0 {
            out.push_str(&format!("up = {}\n", r.pick(&["x", "y", "z"])));
        }
        let mut counter = 0;
        joint(&mut r, 1, &mut counter, &mut out);
        if s > 0 {
            out.push_str("remove j1\nremap j2 = LASI\n");
        }
        out.push_str("}\n");
    }
    out
}

#[test]
fn generated_skeletons_keep_their_tree_and_format_idempotently() {
    for seed in 0..300 {
        let text = generated_file(seed);
        check_properties(&format!("generated file {seed}:\n{text}"), &text);
    }
}

// ---- `skelc fmt` through the binary --------------------------------------

fn temp_copy(name: &str, text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    std::fs::write(&path, text).unwrap();
    (dir, path)
}

fn skelc(args: &[&str], dir: &Path) -> (i32, String, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .output()
        .unwrap();
    (
        output.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

const MESSY: &str = "skeleton s {\njoint root = avg(LASI,RASI)\n}\n";
const TIDY: &str = "skeleton s {\n    joint root = avg(LASI, RASI)\n}\n";

#[test]
fn fmt_check_lists_unformatted_files_and_changes_nothing() {
    let (dir, path) = temp_copy("messy.skel", MESSY);
    std::fs::write(dir.path().join("tidy.skel"), TIDY).unwrap();
    let (code, stdout, _) = skelc(&["fmt", "--check", "messy.skel", "tidy.skel"], dir.path());
    assert_eq!(code, 1);
    assert_eq!(stdout, "messy.skel\n");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), MESSY);
    let (code, stdout, _) = skelc(&["fmt", "--check", "tidy.skel"], dir.path());
    assert_eq!((code, stdout.as_str()), (0, ""));
}

#[test]
fn fmt_diff_prints_a_unified_diff_and_changes_nothing() {
    let (dir, path) = temp_copy("messy.skel", MESSY);
    let (code, stdout, _) = skelc(&["fmt", "--diff", "messy.skel"], dir.path());
    assert_eq!(code, 1);
    insta::assert_snapshot!("fmt_diff", format!("{MESSY}\n---\n{stdout}"));
    assert_eq!(std::fs::read_to_string(&path).unwrap(), MESSY);
}

#[test]
fn fmt_rewrites_in_place_only_what_changes() {
    let (dir, path) = temp_copy("messy.skel", MESSY);
    let tidy = dir.path().join("tidy.skel");
    std::fs::write(&tidy, TIDY).unwrap();
    let before = std::fs::metadata(&tidy).unwrap().modified().unwrap();
    let (code, stdout, stderr) = skelc(&["fmt", "messy.skel", "tidy.skel"], dir.path());
    assert_eq!((code, stdout.as_str(), stderr.as_str()), (0, "", ""));
    assert_eq!(std::fs::read_to_string(&path).unwrap(), TIDY);
    assert_eq!(
        std::fs::metadata(&tidy).unwrap().modified().unwrap(),
        before
    );
}

#[test]
fn fmt_refuses_a_file_with_syntax_errors() {
    let broken = "skeleton s {\n    joint knee = }\n";
    let (dir, path) = temp_copy("broken.skel", broken);
    let (code, stdout, stderr) = skelc(&["fmt", "broken.skel"], dir.path());
    assert_eq!(code, 1);
    assert_eq!(stdout, "");
    insta::assert_snapshot!("fmt_syntax_error", format!("{broken}\n---\n{stderr}"));
    assert_eq!(std::fs::read_to_string(&path).unwrap(), broken);
}
