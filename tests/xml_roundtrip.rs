//! The XML front end and `skelc import` agree: for every XML fixture,
//! building the XML and building its imported `.skel` give byte-identical
//! MEL, apart from the header line naming the input file.

use std::path::{Path, PathBuf};
use std::process::Command;

/// A real Plug-in Gait capture with every marker the fixtures use; frame 60
/// has them all.
const CAPTURE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../shared/data/real/trc/nimble_WeirdFormatTests_markers.trc"
);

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

fn skelc(args: &[&str], dir: &Path) -> Vec<u8> {
    let output = Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .output()
        .expect("skelc runs");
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
fn building_the_xml_and_its_import_give_the_same_mel() {
    let fixtures = fixtures();
    assert!(fixtures.len() >= 4, "the XML fixtures are missing");
    for xml in fixtures {
        let dir = tempfile::tempdir().expect("a temporary folder");
        let name = xml.file_stem().and_then(|s| s.to_str()).expect("a name");
        let skel = dir.path().join(format!("{name}.skel"));
        let xml_arg = xml.to_str().expect("UTF-8 path");
        let skel_arg = skel.to_str().expect("UTF-8 path");
        skelc(&["import", xml_arg, "-o", skel_arg], dir.path());
        let build = |input: &str| {
            skelc(
                &["build", input, "--trc", CAPTURE, "--frame", "60"],
                dir.path(),
            )
        };
        let from_xml = without_input_name(&build(xml_arg));
        let from_skel = without_input_name(&build(skel_arg));
        assert!(
            from_xml.contains("joint -n"),
            "no joints built:\n{from_xml}"
        );
        assert_eq!(from_xml, from_skel, "MEL differs for {name}");
    }
}

#[test]
fn the_papers_tree_builds_the_same_in_form_a_and_form_b() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/xml");
    let build = |file: &str| {
        without_input_name(&skelc(
            &["build", file, "--trc", CAPTURE, "--frame", "60"],
            &dir,
        ))
    };
    // Form A takes every rule from std/human; Form B writes them out.
    let form_a = build("paper_form_a.xml");
    assert!(form_a.contains("joint -n \"left_toe\""), "{form_a}");
    assert_eq!(form_a, build("paper_form_b.xml"));
}
