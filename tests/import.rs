//! `skelc import`, run as the real binary: its refusals (XML with errors,
//! a `.skel` input, an ambiguous `--rules`). What it writes is tested in
//! `tests/needs_formatter/import_format.rs` once the formatter is merged.

use std::path::Path;
use std::process::{Command, Output};

fn skelc(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .output()
        .expect("skelc runs")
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

#[test]
fn a_misspelt_rules_skeleton_gets_a_did_you_mean() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    std::fs::write(dir.path().join("legs.xml"), "<root/>\n").expect("write");
    let output = skelc(
        &["check", "legs.xml", "--rules", "std/human:humna"],
        dir.path(),
    );
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains(
            "bad `--rules`: `std/human` has no skeleton `humna`; it defines `human` and `one_arm`"
        ),
        "{stderr}"
    );
    assert!(
        stderr.contains("help: did you mean `--rules std/human:human`?"),
        "{stderr}"
    );
    // Applied, the help gives a clean check.
    let output = skelc(
        &["check", "legs.xml", "--rules", "std/human:human"],
        dir.path(),
    );
    assert_eq!(
        output.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
}
