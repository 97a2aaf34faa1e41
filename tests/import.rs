//! `skelc import`, run as the real binary on every XML fixture: the `.skel`
//! it writes (snapshotted with its input), and its refusal to write when
//! the XML has errors.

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
fn import_refuses_to_write_when_the_xml_has_errors() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let input = "<root avg=\"LPSI RPSI\"><tail/></root>\n";
    std::fs::write(dir.path().join("bad.xml"), input).expect("write");
    let output = skelc(&["import", "bad.xml", "-o", "bad.skel"], dir.path());
    assert_eq!(output.status.code(), Some(1));
    assert!(!dir.path().join("bad.skel").exists());
    let stderr = String::from_utf8_lossy(&output.stderr);
    insta::assert_snapshot!(format!("{input}\n---\n{stderr}"));
}

#[test]
fn import_refuses_a_skel_file() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    std::fs::write(
        dir.path().join("rig.skel"),
        "skeleton s { joint root = SACR }\n",
    )
    .expect("write");
    let output = skelc(&["import", "rig.skel"], dir.path());
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("is not an .xml file"), "{stderr}");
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
fn rules_from_a_file_with_several_skeletons_need_its_name() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    std::fs::write(
        dir.path().join("lab.skel"),
        "skeleton one { joint root = SACR }\nskeleton two { joint root = SACR }\n",
    )
    .expect("write");
    std::fs::write(dir.path().join("legs.xml"), "<root/>\n").expect("write");
    // Without the skeleton's name the table is ambiguous: a bad argument.
    let output = skelc(&["import", "legs.xml", "--rules", "lab.skel"], dir.path());
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("defines several skeletons"), "{stderr}");
}
