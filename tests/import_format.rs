//! Tests of `skelc import`, which writes through the `.skel` formatter.
//!
//! They check: the `.skel` imported from every XML fixture (snapshots), `-o`,
//! `--rules FILE.skel:SKELETON`, and the round trip for every fixture (the
//! import parses clean, in the canonical layout, back to the XML's tree, and
//! building the XML and its import give byte-identical MEL apart from the
//! header line naming the input).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn fixtures() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/xml");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("tests/fixtures/xml exists")
        .map(|entry| entry.expect("readable directory entry").path())
        .filter(|path| path.extension().is_some_and(|e| e == "xml"))
        .collect();
    files.sort();
    files
}

fn skelc(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .output()
        .expect("skelc runs")
}

/// A real Plug-in Gait capture with every marker the fixtures use; frame 60
/// has them all.
const CAPTURE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/trc/nimble_WeirdFormatTests_markers.trc"
);

fn skelc_ok(args: &[&str], dir: &Path) -> Vec<u8> {
    let output = skelc(args, dir);
    assert!(
        output.status.success(),
        "`skelc {}` failed:\n{}",
        args.join(" "),
        String::from_utf8_lossy(&output.stderr)
    );
    output.stdout
}

/// The MEL without the line that names the skeleton file.
fn without_input_name(mel: &[u8]) -> String {
    let text = String::from_utf8(mel.to_vec()).expect("MEL is UTF-8");
    let kept: Vec<&str> = text
        .split_inclusive('\n')
        .filter(|line| !line.starts_with("// skeleton file:"))
        .collect();
    assert!(
        kept.len() + 1 == text.split_inclusive('\n').count(),
        "expected exactly one header line naming the input:\n{text}"
    );
    kept.concat()
}

#[test]
fn every_fixture_imports_to_its_snapshot() {
    let fixtures = fixtures();
    assert!(fixtures.len() >= 4, "the XML fixtures are missing");
    for path in fixtures {
        let name = path.file_stem().and_then(|s| s.to_str()).expect("a name");
        let dir = path.parent().expect("a folder");
        let file = path.file_name().and_then(|s| s.to_str()).expect("a name");
        let output = skelc(&["import", file], dir);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(
            output.status.success(),
            "`skelc import {file}` failed:\n{stderr}"
        );
        let input = std::fs::read_to_string(&path).expect("fixture readable");
        let skel = String::from_utf8_lossy(&output.stdout);
        insta::assert_snapshot!(format!("import_{name}"), format!("{input}\n---\n{skel}"));
    }
}

#[test]
fn import_writes_the_output_file() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let xml = dir.path().join("legs.xml");
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/xml/form_b_legs.xml"),
        &xml,
    )
    .expect("copy");
    let output = skelc(&["import", "legs.xml", "-o", "legs.skel"], dir.path());
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(output.stdout.is_empty());
    let written = std::fs::read_to_string(dir.path().join("legs.skel")).expect("written");
    assert!(written.contains("skeleton legs"), "{written}");
}

#[test]
fn rules_name_a_skeleton_of_a_skel_file() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    std::fs::write(
        dir.path().join("lab.skel"),
        "skeleton other { joint root = SACR }\n\nskeleton legs {\n    up = y\n    joint pelvis = avg(LASI, RASI) {\n        joint knee = LKNE\n    }\n}\n",
    )
    .expect("write");
    std::fs::write(
        dir.path().join("legs.xml"),
        "<pelvis>\n  <knee/>\n</pelvis>\n",
    )
    .expect("write");
    let output = skelc(
        &["import", "legs.xml", "--rules", "lab.skel:legs"],
        dir.path(),
    );
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    insta::assert_snapshot!(String::from_utf8_lossy(&output.stdout));
}

#[test]
fn building_the_xml_and_its_import_give_the_same_mel() {
    let fixtures = fixtures();
    assert!(fixtures.len() >= 4, "the XML fixtures are missing");
    for xml in fixtures {
        let dir = tempfile::tempdir().expect("a temporary folder");
        let name = xml.file_stem().and_then(|s| s.to_str()).expect("a name");
        let skel = dir.path().join(format!("{name}.skel"));
        let xml_arg = xml.to_str().expect("UTF-8 path");
        let skel_arg = skel.to_str().expect("UTF-8 path");
        skelc_ok(&["import", xml_arg, "-o", skel_arg], dir.path());
        let build = |input: &str| {
            skelc_ok(
                &["build", input, "--trc", CAPTURE, "--frame", "60"],
                dir.path(),
            )
        };
        let imported = std::fs::read_to_string(&skel).expect("the import is written");
        let mut sources = skelc::source::SourceMap::new();
        let skel_id = sources.add(skel_arg, &imported);
        let (skel_tree, skel_errors) = skelc::syntax::parse(skel_id, &imported);
        assert!(
            skel_errors.is_empty(),
            "the import of {name} does not parse clean:\n{imported}"
        );
        assert_eq!(
            skelc::format::format_file(&skel_tree),
            imported,
            "the import of {name} is not in the canonical layout"
        );
        let xml_text = std::fs::read_to_string(&xml).expect("fixture readable");
        let xml_id = sources.add(xml_arg, &xml_text);
        let (table, _) = skelc::xml::RuleTable::paper_human(&mut sources);
        let (mut xml_tree, _) = skelc::xml::parse(xml_id, &xml_text, Some(&table));
        // Spans are layout: the two trees are compared as one file's.
        xml_tree.file = skel_id;
        assert_eq!(
            skel_tree.without_layout(),
            xml_tree.without_layout(),
            "the import of {name} reads back as another tree"
        );
        let from_xml = without_input_name(&build(xml_arg));
        let from_skel = without_input_name(&build(skel_arg));
        assert!(
            from_xml.contains("joint -n"),
            "no joints built:\n{from_xml}"
        );
        assert_eq!(from_xml, from_skel, "MEL differs for {name}");
    }
}
